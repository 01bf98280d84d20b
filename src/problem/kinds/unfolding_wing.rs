//! A flapped arm wing with a passive hand wing on a free wrist (`kind = "unfolding_wing"`,
//! seed 002). The arm flaps by the seed's sinusoid or by the flap of a linkage written in
//! the same section (`[mechanism.linkage]`, a `four_bar` or `linkage`); the hand is released
//! folded and unfolds under the flapping until it meets its stop
//! ([`crate::dynamics::unfolding`]).
//!
//! With the sinusoid the model's mechanism is the arm seen from the front (O the flap axis,
//! W the wrist, T the unfolded tip), its crank rocked by the flap; with a linkage it is the
//! linkage's own model, whose primary wing line gives the flap.

use super::{definition, design_parameters, field, within, FieldError, Kind, MechanismSpec};
use crate::aero::coefficients::CoefficientModel;
use crate::dynamics::unfolding::{
    FlapLaw, Inertia, MassMoments, UnfoldingWing, MAX_STRIPS, MAX_WINGBEATS,
};
use crate::dynamics::STANDARD_GRAVITY;
use crate::linkage::{MechanismBuilder, Vec2};
use crate::model::{Constant, Drive, Model, Outputs, PassiveHand, Unit};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Most spars a hand wing may have.
pub const MAX_SPARS: usize = 16;

/// Largest ratio of a stop's ringing rate, or a damper's decay rate, to the flap's angular
/// frequency.
pub const MAX_STIFFNESS_RATIO: f64 = 1000.0;

/// Where a flap comes from: the passive hand's arm, or a free-flying ornithopter's wings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FlapSource {
    /// The section's own sinusoid (here `flap_offset_deg + flap_amplitude_deg sin(2 pi f t)`,
    /// seed 002 eq. 4; in `[simulation]`, seed 003's between `flap_up_deg` and
    /// `flap_down_deg`).
    Sinusoid,
    /// A linkage's primary wing (here `[mechanism.linkage]`; in `[simulation]`, the
    /// mechanism's), its crank turning at the section's frequency.
    Linkage,
}

/// Which mass moments the fold equation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InertiaModel {
    /// As derived from the mass model (the membrane and spars behind the leading edge).
    Derived,
    /// Seed 002's eq. (3): all mass on the leading-edge line, centred at mid-length.
    SeedEq3,
}

/// A wing with a passive wrist, file units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnfoldingWingSpec {
    /// Where the flap comes from (default the sinusoid).
    #[serde(default = "default_flap")]
    pub flap: FlapSource,
    /// The linkage whose primary wing flaps the arm (with `flap = "linkage"`).
    #[serde(default)]
    pub linkage: Option<Box<MechanismSpec>>,
    /// Flap amplitude of the sinusoid, deg (default 20.4, the seed's measured mean).
    #[serde(default = "default_amplitude")]
    pub flap_amplitude_deg: f64,
    /// Flap offset of the sinusoid, deg (default 6.3, the seed's measured mean).
    #[serde(default = "default_offset")]
    pub flap_offset_deg: f64,
    /// Flapping frequency, Hz (default 14).
    #[serde(default = "default_frequency")]
    pub flap_frequency_hz: f64,
    /// One wing from the flap axis to the unfolded tip, mm (default 200: the seed's 400 mm
    /// wingspan of a pair).
    #[serde(default = "default_length")]
    pub wing_length_mm: f64,
    /// Unfolded over folded span, (arm + hand) / arm (default 2.5; eq. 1).
    #[serde(default = "default_fold_ratio")]
    pub fold_ratio: f64,
    /// Chord of arm and hand, mm (default 80).
    #[serde(default = "default_chord")]
    pub chord_mm: f64,
    /// The hand's leading edge, g/m (default 1.608: a D-section carbon rod of 0.8 mm radius,
    /// 1600 kg/m³).
    #[serde(default = "default_leading_edge")]
    pub leading_edge_g_per_m: f64,
    /// The hand's membrane, g/m² (default 6.95: 5 µm Mylar, 1390 kg/m³).
    #[serde(default = "default_membrane")]
    pub membrane_g_per_m2: f64,
    /// Each chordwise spar, g/m (default 0.0985: a 0.28 mm carbon rod).
    #[serde(default = "default_spar")]
    pub spar_g_per_m: f64,
    /// Spars across the hand's chord, evenly spaced along its span (default 2).
    #[serde(default = "default_spars")]
    pub spar_count: usize,
    /// Fold angle of the unfolded stop, deg (default 7).
    #[serde(default = "default_stop")]
    pub stop_deg: f64,
    /// Fold angle at release, the folded stop, deg (default 90).
    #[serde(default = "default_folded")]
    pub folded_deg: f64,
    /// Stiffness of the stops, N m/rad (default 2).
    #[serde(default = "default_contact_stiffness")]
    pub contact_stiffness_nm_per_rad: f64,
    /// Damping of the stops, N m s/rad (default 0.004: about critical for the default
    /// hand on the default stiffness, so the hand does not rebound).
    #[serde(default = "default_contact_damping")]
    pub contact_damping_nm_s_per_rad: f64,
    /// A wrist spring (the seed's "tendon") pulling toward the unfolded stop, N m/rad
    /// (default 0).
    #[serde(default)]
    pub wrist_spring_nm_per_rad: f64,
    /// Viscous friction in the wrist, N m s/rad (default 0).
    #[serde(default)]
    pub wrist_damping_nm_s_per_rad: f64,
    /// Release, in wingbeats after the top of the stroke (the start of the downstroke), in
    /// [-0.5, 0.5] (default 0).
    #[serde(default)]
    pub release_phase: f64,
    /// Wingbeats simulated after release (default 3).
    #[serde(default = "default_wingbeats")]
    pub wingbeats: f64,
    /// Nose-up pitch of the body, deg (default 0: the body level).
    #[serde(default)]
    pub body_pitch_deg: f64,
    /// Factor on gravity (default 1; 0 switches it off).
    #[serde(default = "one")]
    pub gravity_scale: f64,
    /// Factor on every aerodynamic force (default 1; 0 switches the air off).
    #[serde(default = "one")]
    pub aero_scale: f64,
    /// Air density, kg/m³ (default 1.225).
    #[serde(default = "default_air")]
    pub air_density_kg_m3: f64,
    /// Lift and drag coefficients of the strips (default `dickinson`, seed 002 eq. 2 with
    /// its drag sign corrected).
    #[serde(default = "default_coefficients")]
    pub coefficients: CoefficientModel,
    /// Twist of the hand about its leading edge at the fastest flap, deg (default 0; the seed
    /// drives a twist out of phase with the flap and does not print its amplitude).
    #[serde(default)]
    pub twist_amplitude_deg: f64,
    /// Strips along the hand (default 8).
    #[serde(default = "default_hand_strips")]
    pub hand_strips: usize,
    /// Strips along the arm (default 4).
    #[serde(default = "default_arm_strips")]
    pub arm_strips: usize,
    /// The fold equation's mass moments (default `derived`).
    #[serde(default = "default_inertia")]
    pub inertia: InertiaModel,
}

fn default_flap() -> FlapSource {
    FlapSource::Sinusoid
}
fn default_amplitude() -> f64 {
    20.4
}
fn default_offset() -> f64 {
    6.3
}
fn default_frequency() -> f64 {
    14.0
}
fn default_length() -> f64 {
    200.0
}
fn default_fold_ratio() -> f64 {
    2.5
}
fn default_chord() -> f64 {
    80.0
}
fn default_leading_edge() -> f64 {
    1.608
}
fn default_membrane() -> f64 {
    6.95
}
fn default_spar() -> f64 {
    0.0985
}
fn default_spars() -> usize {
    2
}
fn default_stop() -> f64 {
    7.0
}
fn default_folded() -> f64 {
    90.0
}
fn default_contact_stiffness() -> f64 {
    2.0
}
fn default_contact_damping() -> f64 {
    4e-3
}
fn default_wingbeats() -> f64 {
    3.0
}
fn one() -> f64 {
    1.0
}
fn default_air() -> f64 {
    1.225
}
fn default_coefficients() -> CoefficientModel {
    CoefficientModel::Dickinson
}
fn default_hand_strips() -> usize {
    8
}
fn default_arm_strips() -> usize {
    4
}
fn default_inertia() -> InertiaModel {
    InertiaModel::Derived
}

design_parameters!(UnfoldingWingSpec {
    flap_amplitude_deg: finite,
    flap_offset_deg: finite,
    flap_frequency_hz: finite,
    wing_length_mm: positive,
    fold_ratio: finite,
    chord_mm: positive,
    leading_edge_g_per_m: finite,
    membrane_g_per_m2: finite,
    spar_g_per_m: finite,
    stop_deg: finite,
    folded_deg: finite,
    contact_stiffness_nm_per_rad: finite,
    contact_damping_nm_s_per_rad: finite,
    wrist_spring_nm_per_rad: finite,
    wrist_damping_nm_s_per_rad: finite,
    release_phase: finite,
    wingbeats: finite,
    body_pitch_deg: finite,
    gravity_scale: finite,
    aero_scale: finite,
    air_density_kg_m3: finite,
    twist_amplitude_deg: finite,
} nested linkage);

impl UnfoldingWingSpec {
    /// Flap axis to wrist, m.
    pub fn arm_length(&self) -> f64 {
        self.wing_length_mm * 1e-3 / self.fold_ratio
    }

    /// Wrist to hand tip, m.
    pub fn hand_length(&self) -> f64 {
        self.wing_length_mm * 1e-3 - self.arm_length()
    }

    /// The hand's mass model: its leading edge, membrane and spars (kg, about the wrist).
    pub fn hand_mass(&self) -> MassMoments {
        let (length, chord) = (self.hand_length(), self.chord_mm * 1e-3);
        let mut hand = MassMoments::leading_edge(self.leading_edge_g_per_m * 1e-3 * length, length)
            .plus(MassMoments::membrane(
                self.membrane_g_per_m2 * 1e-3 * length * chord,
                length,
                chord,
            ));
        let spar = self.spar_g_per_m * 1e-3 * chord;
        for k in 0..self.spar_count {
            let station = length * (k + 1) as f64 / (self.spar_count + 1) as f64;
            hand = hand.plus(MassMoments::spar(spar, station, chord));
        }
        hand
    }

    /// The wing in SI, its flap the sinusoid (replaced by the linkage's at analysis).
    pub fn wing(&self) -> UnfoldingWing {
        UnfoldingWing {
            arm_length: self.arm_length(),
            hand_length: self.hand_length(),
            chord: self.chord_mm * 1e-3,
            hand: self.hand_mass(),
            inertia: match self.inertia {
                InertiaModel::Derived => Inertia::Derived,
                InertiaModel::SeedEq3 => Inertia::SeedEq3,
            },
            flap: FlapLaw::Sinusoid {
                amplitude: self.flap_amplitude_deg.to_radians(),
                offset: self.flap_offset_deg.to_radians(),
            },
            frequency_hz: self.flap_frequency_hz,
            twist_amplitude: self.twist_amplitude_deg.to_radians(),
            stop: self.stop_deg.to_radians(),
            folded: self.folded_deg.to_radians(),
            contact_stiffness: self.contact_stiffness_nm_per_rad,
            contact_damping: self.contact_damping_nm_s_per_rad,
            wrist_stiffness: self.wrist_spring_nm_per_rad,
            wrist_damping: self.wrist_damping_nm_s_per_rad,
            release_phase: self.release_phase,
            wingbeats: self.wingbeats,
            body_pitch: self.body_pitch_deg.to_radians(),
            gravity: STANDARD_GRAVITY * self.gravity_scale,
            air_density: self.air_density_kg_m3,
            aero_scale: self.aero_scale,
            coefficients: self.coefficients,
            hand_strips: self.hand_strips,
            arm_strips: self.arm_strips,
        }
    }

    /// The linkage's errors as errors of `mechanism.linkage`.
    fn nested(e: FieldError) -> FieldError {
        let rest = e.field.strip_prefix("mechanism").unwrap_or(&e.field);
        field(format!("mechanism.linkage{rest}"), e.message)
    }
}

impl Kind for UnfoldingWingSpec {
    fn name(&self) -> &'static str {
        "unfolding_wing"
    }

    fn validate(&self) -> Result<(), FieldError> {
        self.check_parameters()?;
        within(
            "flap_amplitude_deg",
            self.flap_amplitude_deg,
            0.0,
            90.0,
            true,
            "a flap amplitude (deg)",
        )?;
        within(
            "flap_offset_deg",
            self.flap_offset_deg,
            -90.0,
            90.0,
            false,
            "a flap offset (deg)",
        )?;
        if self.flap == FlapSource::Sinusoid
            && self.flap_offset_deg.abs() + self.flap_amplitude_deg > 90.0
        {
            return Err(field(
                "mechanism.flap_amplitude_deg",
                format!(
                    "with flap_offset_deg {} the flap would pass the vertical: amplitude plus \
                     |offset| must be at most 90 deg, got {}",
                    self.flap_offset_deg,
                    self.flap_amplitude_deg + self.flap_offset_deg.abs()
                ),
            ));
        }
        within(
            "flap_frequency_hz",
            self.flap_frequency_hz,
            0.01,
            1000.0,
            false,
            "a flapping frequency (Hz)",
        )?;
        within(
            "wing_length_mm",
            self.wing_length_mm,
            1.0,
            1e5,
            false,
            "a wing length (mm)",
        )?;
        if !(self.fold_ratio > 1.0 && self.fold_ratio <= 100.0) {
            return Err(field(
                "mechanism.fold_ratio",
                format!(
                    "must be a fold ratio (arm + hand) / arm above 1 (a hand to fold) and at \
                     most 100, got {}",
                    self.fold_ratio
                ),
            ));
        }
        within("chord_mm", self.chord_mm, 0.0, 1e5, true, "a chord (mm)")?;
        for (key, value, what) in [
            (
                "leading_edge_g_per_m",
                self.leading_edge_g_per_m,
                "a mass per length (g/m)",
            ),
            (
                "membrane_g_per_m2",
                self.membrane_g_per_m2,
                "a mass per area (g/m²)",
            ),
            ("spar_g_per_m", self.spar_g_per_m, "a mass per length (g/m)"),
        ] {
            within(key, value, 0.0, 1e6, false, what)?;
        }
        if self.spar_count > MAX_SPARS {
            return Err(field(
                "mechanism.spar_count",
                format!("must be at most {MAX_SPARS} spars, got {}", self.spar_count),
            ));
        }
        if self.leading_edge_g_per_m + self.membrane_g_per_m2 == 0.0 {
            return Err(field(
                "mechanism.leading_edge_g_per_m",
                "the hand has no mass: give its leading edge or membrane a density",
            ));
        }
        if !(self.stop_deg > 0.0 && self.stop_deg < 90.0) {
            return Err(field(
                "mechanism.stop_deg",
                format!(
                    "must be an unfolded stop angle in (0, 90) deg, got {}",
                    self.stop_deg
                ),
            ));
        }
        if !(self.folded_deg > self.stop_deg + 1.0 && self.folded_deg <= 150.0) {
            return Err(field(
                "mechanism.folded_deg",
                format!(
                    "must be a folded angle more than 1 deg past the stop ({} deg) and at most \
                     150 deg, got {}",
                    self.stop_deg, self.folded_deg
                ),
            ));
        }
        for (key, value, what) in [
            (
                "contact_stiffness_nm_per_rad",
                self.contact_stiffness_nm_per_rad,
                "a stiffness (N m/rad)",
            ),
            (
                "contact_damping_nm_s_per_rad",
                self.contact_damping_nm_s_per_rad,
                "a damping (N m s/rad)",
            ),
            (
                "wrist_spring_nm_per_rad",
                self.wrist_spring_nm_per_rad,
                "a stiffness (N m/rad)",
            ),
            (
                "wrist_damping_nm_s_per_rad",
                self.wrist_damping_nm_s_per_rad,
                "a damping (N m s/rad)",
            ),
        ] {
            within(key, value, 0.0, 1e3, false, what)?;
        }
        if self.contact_stiffness_nm_per_rad == 0.0 {
            return Err(field(
                "mechanism.contact_stiffness_nm_per_rad",
                "must be above 0: a stop without stiffness does not stop the hand",
            ));
        }
        // The stops and dampers against the hand's own inertia: a stop that rings thousands
        // of times a wingbeat (or a damper that stops the hand within a thousandth of one)
        // is too stiff to integrate in the time a run may take.
        let inertia = self.hand_mass().polar();
        let omega = std::f64::consts::TAU * self.flap_frequency_hz;
        let rings = (self.contact_stiffness_nm_per_rad / inertia).sqrt() / omega;
        if rings > MAX_STIFFNESS_RATIO {
            return Err(field(
                "mechanism.contact_stiffness_nm_per_rad",
                format!(
                    "on a hand of {inertia:.3e} kg m² the stop's natural frequency would be \
                     {rings:.0} times the flap's, more than {MAX_STIFFNESS_RATIO:.0}: lower the \
                     stiffness or make the hand heavier"
                ),
            ));
        }
        for (key, damping) in [
            (
                "contact_damping_nm_s_per_rad",
                self.contact_damping_nm_s_per_rad,
            ),
            (
                "wrist_damping_nm_s_per_rad",
                self.wrist_damping_nm_s_per_rad,
            ),
        ] {
            let rate = damping / inertia / omega;
            if rate > MAX_STIFFNESS_RATIO {
                return Err(field(
                    format!("mechanism.{key}"),
                    format!(
                        "on a hand of {inertia:.3e} kg m² this damper's rate (damping over \
                         inertia) would be {rate:.0} times the flap's angular frequency, more \
                         than {MAX_STIFFNESS_RATIO:.0}: lower it or make the hand heavier"
                    ),
                ));
            }
        }
        if !(-0.5..=0.5).contains(&self.release_phase) {
            return Err(field(
                "mechanism.release_phase",
                format!(
                    "must be a release phase within one cycle, [-0.5, 0.5] wingbeats from the \
                     top of the stroke, got {}",
                    self.release_phase
                ),
            ));
        }
        within(
            "wingbeats",
            self.wingbeats,
            0.0,
            MAX_WINGBEATS,
            true,
            "a number of wingbeats",
        )?;
        within(
            "body_pitch_deg",
            self.body_pitch_deg,
            -90.0,
            90.0,
            false,
            "a body pitch (deg)",
        )?;
        within(
            "gravity_scale",
            self.gravity_scale,
            0.0,
            10.0,
            false,
            "a factor",
        )?;
        within("aero_scale", self.aero_scale, 0.0, 10.0, false, "a factor")?;
        within(
            "air_density_kg_m3",
            self.air_density_kg_m3,
            0.0,
            2000.0,
            false,
            "a fluid density (kg/m³)",
        )?;
        within(
            "twist_amplitude_deg",
            self.twist_amplitude_deg,
            -90.0,
            90.0,
            false,
            "a twist amplitude (deg)",
        )?;
        for (key, count) in [
            ("hand_strips", self.hand_strips),
            ("arm_strips", self.arm_strips),
        ] {
            if !(1..=MAX_STRIPS).contains(&count) {
                return Err(field(
                    format!("mechanism.{key}"),
                    format!("must be a count of 1 to {MAX_STRIPS} strips, got {count}"),
                ));
            }
        }
        match (self.flap, &self.linkage) {
            (FlapSource::Sinusoid, Some(_)) => Err(field(
                "mechanism.linkage",
                "is given but flap is \"sinusoid\": write flap = \"linkage\" to flap the arm \
                 with it",
            )),
            (FlapSource::Linkage, None) => Err(field(
                "mechanism.flap",
                "is \"linkage\" but there is no [mechanism.linkage] section to flap the arm",
            )),
            (FlapSource::Linkage, Some(linkage)) => match linkage.as_ref() {
                MechanismSpec::FourBar(_) | MechanismSpec::Linkage(_) => {
                    linkage.validate().map_err(Self::nested)
                }
                other => Err(field(
                    "mechanism.linkage.kind",
                    format!(
                        "must be \"four_bar\" or \"linkage\" (a crank-driven flap), got \"{}\"",
                        other.kind()
                    ),
                )),
            },
            (FlapSource::Sinusoid, None) => Ok(()),
        }
    }

    fn build(&self) -> Result<Model, FieldError> {
        let wing = self.wing();
        let (arm, hand) = (wing.arm_length, wing.hand_length);
        let mass = wing.hand.mass;
        let mut model = match &self.linkage {
            Some(linkage) if self.flap == FlapSource::Linkage => {
                let model = linkage.build().map_err(Self::nested)?;
                if model.outputs.primary_wing().is_none() {
                    return Err(field(
                        "mechanism.linkage",
                        "has no wing whose flap could drive the arm",
                    ));
                }
                model
            }
            _ => {
                let mut builder = MechanismBuilder::new();
                builder.fixed("O", Vec2::zeros()).map_err(definition)?;
                // Seen from the front: the arm out along +x at flap 0, the crank angle the
                // flap angle.
                builder.crank("W", "O", arm, 1.0, 0.0).map_err(definition)?;
                builder
                    .rigid("T", "O", "W", arm + hand, 0.0)
                    .map_err(definition)?;
                builder.link("ground", &["O"]).link("arm", &["O", "W", "T"]);
                let mechanism = builder.build().map_err(definition)?;
                let mut model = Model::new(
                    mechanism,
                    Outputs::default(),
                    "an arm wing flapped as a sinusoid",
                );
                model.drive = Drive::Rocking {
                    amplitude: self.flap_amplitude_deg.to_radians(),
                    offset: self.flap_offset_deg.to_radians(),
                };
                model
                    .with_constant(Constant::new(
                        "flap_amplitude",
                        "flap amplitude (the sinusoid's)",
                        Unit::Angle,
                        self.flap_amplitude_deg.to_radians(),
                    ))
                    .with_constant(Constant::new(
                        "flap_offset",
                        "flap offset (the sinusoid's)",
                        Unit::Angle,
                        self.flap_offset_deg.to_radians(),
                    ))
            }
        };
        model.description = format!(
            "a {:.0} mm wing with a passive hand wing (fold ratio {}, {:.0} mm arm, {:.0} mm \
             hand, {:.0} mm chord) flapped {} at {} Hz",
            self.wing_length_mm,
            self.fold_ratio,
            arm * 1e3,
            hand * 1e3,
            self.chord_mm,
            match self.flap {
                FlapSource::Sinusoid => "as a sinusoid",
                FlapSource::Linkage => "by its linkage",
            },
            self.flap_frequency_hz
        );
        model.outputs.passive_hand = Some(PassiveHand {
            wing: Arc::new(wing),
            flap_from_wing: self.flap == FlapSource::Linkage,
            fold_ratio: self.fold_ratio,
        });
        // The arm flaps at the section's frequency, whatever [analysis] says.
        model.clock_hz = Some(self.flap_frequency_hz);
        let model = model
            .with_constant(Constant::new(
                "hand_mass",
                "hand wing mass (leading edge, membrane, spars)",
                Unit::Mass,
                mass,
            ))
            .with_constant(Constant::new(
                "fold_ratio",
                "fold ratio (arm + hand) / arm (eq. 1)",
                Unit::Ratio,
                self.fold_ratio,
            ))
            .with_constant(Constant::new(
                "aspect_ratio",
                "hand-wing aspect ratio, hand length / chord (eq. 8)",
                Unit::Ratio,
                hand / (self.chord_mm * 1e-3),
            ))
            .with_fact("hand mass shares", {
                let h = self.hand_length();
                let c = self.chord_mm * 1e-3;
                let le = self.leading_edge_g_per_m * 1e-3 * h;
                let membrane = self.membrane_g_per_m2 * 1e-3 * h * c;
                format!(
                    "leading edge {:.1} %, membrane {:.1} %, spars {:.1} % (Stowers & Lentink 2015 eq. 9 \
                         assumes 66.7, 16.7, 16.7)",
                    100.0 * le / mass,
                    100.0 * membrane / mass,
                    100.0 * (mass - le - membrane) / mass
                )
            })
            .with_fact(
                "fold equation",
                match self.inertia {
                    InertiaModel::Derived => "derived (membrane and spars behind the leading edge)",
                    InertiaModel::SeedEq3 => "Stowers & Lentink 2015 eq. (3) (mass on the leading-edge line)",
                },
            )
            .with_note(
                "Fold angle 0 is the hand straight out from the arm, 90 deg folded back along \
                 the body; the hand is released at rest on its folded stop and unfolds until \
                 its stop. Unfolded means the fold first within 1 deg of the stop.",
            );
        Ok(model)
    }
}
