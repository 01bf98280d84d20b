//! The resonant spring wing (`kind = "spring_wing"`, seed 004): a wing on a shaft turned by
//! a sinusoidal motor torque through a series torsion spring, its pitch driven in phase with
//! the torque or held fixed. Its section in file units and its model: the stroke is the
//! crank angle of a one-link mechanism (points O, the stroke axis; R, the wing root; T, the
//! wing tip, in the stroke plane seen from above), integrated to its periodic steady state by
//! [`crate::dynamics::spring_wing`].

use super::{definition, design_parameters, field, within, FieldError, Kind};
use crate::dynamics::spring_wing::{Pitch, SpringWing, MAX_ELEMENTS};
use crate::linkage::{MechanismBuilder, Vec2};
use crate::model::{Constant, Drive, Model, Outputs, Unit};
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;
use std::sync::Arc;

/// How the wing's pitch moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PitchLaw {
    /// `phi = pitch_amplitude_deg sin(omega t + pitch_phase_deg)` (eq. 2.3 of seed 004).
    Driven,
    /// Held at `fixed_pitch_deg`.
    Fixed,
}

/// A spring wing, file units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringWingSpec {
    /// Moment of inertia of everything turning with the wing about the stroke axis, kg m².
    pub inertia_kg_m2: f64,
    /// Torsion spring stiffness, N m/rad.
    pub stiffness_nm_per_rad: f64,
    /// Motor torque amplitude, N m (`tau = A sin(omega t)`).
    pub torque_amplitude_nm: f64,
    /// Torque (and pitch) frequency, Hz.
    pub torque_frequency_hz: f64,
    /// The pitch law (default driven).
    #[serde(default = "default_pitch")]
    pub pitch: PitchLaw,
    /// Amplitude of the driven pitch, deg (default 50, Table 3.1).
    #[serde(default = "default_pitch_amplitude")]
    pub pitch_amplitude_deg: f64,
    /// Lead of the driven pitch over the torque, deg (Delta of eq. 2.3).
    #[serde(default)]
    pub pitch_phase_deg: f64,
    /// The held pitch of `pitch = "fixed"`, deg (0: the wing across the stroke).
    #[serde(default)]
    pub fixed_pitch_deg: f64,
    /// Radius of the wing's root edge from the stroke axis, mm (default 80: the seed's 10 cm
    /// wing on an 18 cm span).
    #[serde(default = "default_root_offset")]
    pub root_offset_mm: f64,
    /// Wing length along the span, mm (default 100).
    #[serde(default = "default_span")]
    pub span_mm: f64,
    /// Wing chord, mm (default 33).
    #[serde(default = "default_chord")]
    pub chord_mm: f64,
    /// Blade elements along the span (default 10).
    #[serde(default = "default_span_elements")]
    pub span_elements: usize,
    /// Blade elements along the chord (default 3: with 10 along the span, the seed's 30).
    #[serde(default = "default_chord_elements")]
    pub chord_elements: usize,
    /// Fluid density, kg/m³ (default 997, water).
    #[serde(default = "default_density")]
    pub density_kg_m3: f64,
    /// Kinematic viscosity of the fluid, mm²/s (default 1.0, water; for the Reynolds number).
    #[serde(default = "default_viscosity")]
    pub kinematic_viscosity_mm2_per_s: f64,
    /// Factor on the aerodynamic drag moment (default 1; seed 004 also runs 0.1).
    #[serde(default = "one")]
    pub drag_scale: f64,
    /// A linear damper on the stroke, N m s/rad (default 0).
    #[serde(default)]
    pub linear_damping_nm_s_per_rad: f64,
}

fn default_pitch() -> PitchLaw {
    PitchLaw::Driven
}
fn default_pitch_amplitude() -> f64 {
    50.0
}
fn default_root_offset() -> f64 {
    80.0
}
fn default_span() -> f64 {
    100.0
}
fn default_chord() -> f64 {
    33.0
}
fn default_span_elements() -> usize {
    10
}
fn default_chord_elements() -> usize {
    3
}
fn default_density() -> f64 {
    997.0
}
fn default_viscosity() -> f64 {
    1.0
}
fn one() -> f64 {
    1.0
}

design_parameters!(SpringWingSpec {
    inertia_kg_m2: finite,
    stiffness_nm_per_rad: finite,
    torque_amplitude_nm: finite,
    torque_frequency_hz: finite,
    pitch_amplitude_deg: finite,
    pitch_phase_deg: finite,
    fixed_pitch_deg: finite,
    root_offset_mm: positive,
    span_mm: positive,
    chord_mm: positive,
    density_kg_m3: finite,
    kinematic_viscosity_mm2_per_s: finite,
    drag_scale: finite,
    linear_damping_nm_s_per_rad: finite,
});

impl SpringWingSpec {
    /// The wing in SI.
    pub fn wing(&self) -> SpringWing {
        SpringWing {
            inertia: self.inertia_kg_m2,
            stiffness: self.stiffness_nm_per_rad,
            torque_amplitude: self.torque_amplitude_nm,
            frequency_hz: self.torque_frequency_hz,
            pitch: match self.pitch {
                PitchLaw::Driven => Pitch::Driven {
                    amplitude: self.pitch_amplitude_deg.to_radians(),
                    phase: self.pitch_phase_deg.to_radians(),
                },
                PitchLaw::Fixed => Pitch::Fixed(self.fixed_pitch_deg.to_radians()),
            },
            root_offset: self.root_offset_mm * 1e-3,
            span: self.span_mm * 1e-3,
            chord: self.chord_mm * 1e-3,
            span_elements: self.span_elements,
            chord_elements: self.chord_elements,
            density: self.density_kg_m3,
            kinematic_viscosity: self.kinematic_viscosity_mm2_per_s * 1e-6,
            drag_scale: self.drag_scale,
            linear_damping: self.linear_damping_nm_s_per_rad,
        }
    }
}

impl Kind for SpringWingSpec {
    fn name(&self) -> &'static str {
        "spring_wing"
    }

    fn validate(&self) -> Result<(), FieldError> {
        self.check_parameters()?;
        within(
            "inertia_kg_m2",
            self.inertia_kg_m2,
            0.0,
            1e6,
            true,
            "a moment of inertia (kg m²)",
        )?;
        within(
            "stiffness_nm_per_rad",
            self.stiffness_nm_per_rad,
            0.0,
            1e9,
            true,
            "a spring stiffness (N m/rad)",
        )?;
        within(
            "torque_amplitude_nm",
            self.torque_amplitude_nm,
            0.0,
            1e9,
            false,
            "a torque (N m)",
        )?;
        within(
            "torque_frequency_hz",
            self.torque_frequency_hz,
            0.0,
            1e4,
            true,
            "a frequency (Hz)",
        )?;
        within(
            "pitch_amplitude_deg",
            self.pitch_amplitude_deg,
            0.0,
            90.0,
            false,
            "an angle (deg)",
        )?;
        within(
            "pitch_phase_deg",
            self.pitch_phase_deg,
            -3600.0,
            3600.0,
            false,
            "a phase (deg)",
        )?;
        within(
            "fixed_pitch_deg",
            self.fixed_pitch_deg,
            -90.0,
            90.0,
            false,
            "an angle (deg)",
        )?;
        within(
            "density_kg_m3",
            self.density_kg_m3,
            0.0,
            1e5,
            true,
            "a density (kg/m³)",
        )?;
        within(
            "kinematic_viscosity_mm2_per_s",
            self.kinematic_viscosity_mm2_per_s,
            0.0,
            1e9,
            true,
            "a kinematic viscosity (mm²/s)",
        )?;
        within("drag_scale", self.drag_scale, 0.0, 1e6, false, "a factor")?;
        within(
            "linear_damping_nm_s_per_rad",
            self.linear_damping_nm_s_per_rad,
            0.0,
            1e9,
            false,
            "a damping (N m s/rad)",
        )?;
        for (key, count) in [
            ("span_elements", self.span_elements),
            ("chord_elements", self.chord_elements),
        ] {
            if !(1..=MAX_ELEMENTS).contains(&count) {
                return Err(field(
                    format!("mechanism.{key}"),
                    format!("must be a count of 1 to {MAX_ELEMENTS} blade elements, got {count}"),
                ));
            }
        }
        if self.span_elements * self.chord_elements > MAX_ELEMENTS {
            return Err(field(
                "mechanism.chord_elements",
                format!(
                    "span_elements x chord_elements is {}, more than the {MAX_ELEMENTS} blade \
                     elements a wing may have",
                    self.span_elements * self.chord_elements
                ),
            ));
        }
        Ok(())
    }

    fn build(&self) -> Result<Model, FieldError> {
        let wing = self.wing();
        let mut builder = MechanismBuilder::new();
        builder.fixed("O", Vec2::zeros()).map_err(definition)?;
        // Seen from above, the wing at stroke 0 points along +y; the stroke turns it
        // counter-clockwise.
        builder
            .crank("R", "O", wing.root_offset, 1.0, FRAC_PI_2)
            .map_err(definition)?;
        builder
            .rigid("T", "O", "R", wing.tip_radius(), 0.0)
            .map_err(definition)?;
        builder
            .link("ground", &["O"])
            .link("wing", &["O", "R", "T"]);
        let mechanism = builder.build().map_err(definition)?;
        let outputs = Outputs::default();
        let natural = wing.natural_frequency_hz();
        let mut model = Model::new(
            mechanism,
            outputs,
            format!(
                "a spring wing: {:.0} x {:.0} mm wing {:.0} mm from its stroke axis, turned by a \
                 {} N m torque at {} Hz through a {} N m/rad spring",
                self.span_mm,
                self.chord_mm,
                self.root_offset_mm,
                self.torque_amplitude_nm,
                self.torque_frequency_hz,
                self.stiffness_nm_per_rad
            ),
        )
        .with_constant(Constant::new(
            "natural_frequency",
            "natural frequency sqrt(K/I)/2 pi",
            Unit::Frequency,
            natural,
        ))
        .with_constant(Constant::new(
            "torque_frequency",
            "torque frequency",
            Unit::Frequency,
            self.torque_frequency_hz,
        ))
        .with_fact(
            "pitch",
            match self.pitch {
                PitchLaw::Driven => format!(
                    "driven, {:.3} deg amplitude, {:.3} deg ahead of the torque",
                    self.pitch_amplitude_deg, self.pitch_phase_deg
                ),
                PitchLaw::Fixed => format!("fixed at {:.3} deg", self.fixed_pitch_deg),
            },
        )
        .with_fact(
            "blade elements",
            format!("{} x {}", self.span_elements, self.chord_elements),
        )
        .with_note(
            "The stroke is integrated, not prescribed: the crank angle of this model is the \
             stroke angle, and sample k is at phase 2 pi k / steps of the torque's cycle. Pitch \
             0 is the wing across the stroke (C_D = 3.4, C_L = 0).",
        );
        model.drive = Drive::SpringWing(Arc::new(wing));
        Ok(model)
    }
}
