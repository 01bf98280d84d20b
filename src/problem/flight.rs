//! The `[wing]`, `[flight]` and `[spring]` sections: the wing the linkage flaps (planform,
//! mass, pitch law), the flight condition and load model (air, speed, force coefficients,
//! which terms count, gear ratio, weight and body drag), and the torsion spring to size. File
//! units (mm, g, deg, m/s) are converted to SI here.

use super::{field, FieldError};
use crate::aero::{
    CoefficientModel, Flow, MassDistribution, PitchLaw, Planform, Terms as AeroTerms, Wing,
};
use crate::dynamics::spring::{bounds_status, SpringBounds, SpringObjective};
use crate::dynamics::Terms as DriveTerms;
use crate::model::{Model, PanelLength};
use clarabel::solver::SolverStatus;
use serde::{Deserialize, Serialize};

/// The wing's planform as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanformKind {
    /// Constant chord from root to tip.
    Rectangular,
    /// Elliptic chord distribution, largest at the root.
    Elliptic,
    /// The bat wing's membrane outline (its chord along the span at mid-downstroke).
    Membrane,
}

/// How the wing's mass is spread, as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MassKind {
    /// Equal mass per unit span (a spar-dominated wing).
    Uniform,
    /// Mass per unit span proportional to the chord (a membrane of uniform areal density).
    Chord,
}

/// `[wing]`, file units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WingSpec {
    /// The wing's outline.
    pub planform: PlanformKind,
    /// Root to tip, mm (the membrane planform takes the outline's own length when omitted; a
    /// folding wing's is always its links').
    #[serde(default)]
    pub length_mm: Option<f64>,
    /// Root chord (elliptic) or chord (rectangular), mm; or give `mean_chord_mm` instead.
    #[serde(default)]
    pub chord_mm: Option<f64>,
    /// Mean chord (area over length), mm: the elliptic root chord is 4 / pi times it.
    #[serde(default)]
    pub mean_chord_mm: Option<f64>,
    /// Flap axis to the wing root, mm.
    #[serde(default)]
    pub root_offset_mm: f64,
    /// Mass of one wing, g.
    #[serde(default)]
    pub mass_g: f64,
    /// How the mass is spread along the span; default uniform.
    #[serde(default = "default_mass_kind")]
    pub mass_distribution: MassKind,
    /// Pitch (twist) axis, fraction of the chord from the leading edge.
    #[serde(default = "default_pitch_axis")]
    pub pitch_axis: f64,
    /// Passive pitch law (seed 003, section 7.3.1): tip twist offset, amplitude and phase.
    #[serde(default)]
    pub pitch_offset_deg: f64,
    /// Amplitude of the tip twist, deg; default 0.
    #[serde(default)]
    pub pitch_amplitude_deg: f64,
    /// Phase of the tip twist against the flap's fundamental harmonic, deg; default 90 (leading
    /// edge up while the wing rises).
    #[serde(default = "default_pitch_phase")]
    pub pitch_phase_deg: f64,
}

fn default_mass_kind() -> MassKind {
    MassKind::Uniform
}
fn default_pitch_axis() -> f64 {
    0.25
}
fn default_pitch_phase() -> f64 {
    90.0
}

/// `[flight]`, file units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlightSpec {
    /// Flight speed, m/s (0: hover).
    #[serde(default)]
    pub speed_m_s: f64,
    /// Air density, kg/m^3; default 1.225.
    #[serde(default = "default_density")]
    pub density_kg_m3: f64,
    /// Body (stroke-plane normal) angle above the flight path, deg.
    #[serde(default)]
    pub angle_of_attack_deg: f64,
    /// The lift and drag coefficient model; default `dickinson`.
    #[serde(default = "default_model")]
    pub coefficients: CoefficientModel,
    /// Blade-element strips along the span (1..100000); default 50.
    #[serde(default = "default_strips")]
    pub strips: usize,
    /// Wings driven by the crank (a mirrored pair: 2).
    #[serde(default = "default_wings")]
    pub wings: usize,
    /// Whether the translational (quasi-steady lift and drag) term counts; default true.
    #[serde(default = "default_true")]
    pub translational: bool,
    /// Whether the rotational term (circulation from the pitch rate) counts; default true.
    #[serde(default = "default_true")]
    pub rotational: bool,
    /// Whether the added-mass term counts; default true.
    #[serde(default = "default_true")]
    pub added_mass: bool,
    /// Whether the wings' inertia enters the crank torque; default true.
    #[serde(default = "default_true")]
    pub inertia: bool,
    /// Whether the wings' weight enters the crank torque; default true.
    #[serde(default = "default_true")]
    pub gravity: bool,
    /// Motor turns per crank turn.
    #[serde(default = "default_gear")]
    pub gear_ratio: f64,
    /// Flying mass, g (its weight is what a `lift_supports_weight` constraint asks for).
    #[serde(default)]
    pub body_mass_g: f64,
    /// Body drag at the flight speed, N (what a `thrust_overcomes_drag` constraint asks for).
    #[serde(default)]
    pub body_drag_n: f64,
}

fn default_density() -> f64 {
    1.225
}
fn default_model() -> CoefficientModel {
    CoefficientModel::Dickinson
}
fn default_strips() -> usize {
    crate::aero::blade_element::DEFAULT_STRIPS
}
fn default_wings() -> usize {
    2
}
fn default_true() -> bool {
    true
}
fn default_gear() -> f64 {
    1.0
}

/// What the spring minimises, as written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpringGoal {
    /// The largest |crank torque| over the turn.
    PeakTorque,
    /// The mean positive crank power over the turn (no storage at the drive).
    MeanPositivePower,
}

/// `[spring]`, file units: a torsion spring at each wing root, sized by a linear program.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpringSpec {
    /// What the spring is sized to minimise.
    pub minimize: SpringGoal,
    /// Least stiffness, N m/rad; default 0.
    #[serde(default)]
    pub stiffness_min_nm_per_rad: f64,
    /// Greatest stiffness, N m/rad.
    pub stiffness_max_nm_per_rad: f64,
    /// Least rest angle (the flap angle at which the spring exerts no moment), deg.
    pub rest_min_deg: f64,
    /// Greatest rest angle, deg.
    pub rest_max_deg: f64,
}

/// `[sweep]`: operating points at which the design's loads are reported, each list varied with
/// the others at the `[flight]` and `[analysis]` values.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Flight speeds, m/s (each zero or positive); default none.
    #[serde(default)]
    pub speed_m_s: Vec<f64>,
    /// Body angles above the flight path, deg; default none.
    #[serde(default)]
    pub angle_of_attack_deg: Vec<f64>,
    /// Crank frequencies, Hz (each positive); default none.
    #[serde(default)]
    pub frequency_hz: Vec<f64>,
}

impl SweepSpec {
    pub(super) fn validate(&self) -> Result<(), FieldError> {
        for (key, values, positive) in [
            ("speed_m_s", &self.speed_m_s, false),
            ("angle_of_attack_deg", &self.angle_of_attack_deg, false),
            ("frequency_hz", &self.frequency_hz, true),
        ] {
            for (i, &v) in values.iter().enumerate() {
                let at = format!("sweep.{key}[{i}]");
                if key == "angle_of_attack_deg" {
                    finite(&at, v)?;
                } else {
                    check(&at, v, positive)?;
                }
            }
        }
        Ok(())
    }
}

/// The load model in SI, ready for an evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadSpec {
    /// One wing: planform, mass and pitch law.
    pub wing: Wing,
    /// The membrane planform is taken from the mechanism at evaluation.
    pub membrane: bool,
    /// The air and the flight condition.
    pub flow: Flow,
    /// The lift and drag coefficient model.
    pub model: CoefficientModel,
    /// Blade-element strips along the span.
    pub strips: usize,
    /// Wings driven by the crank.
    pub wings: usize,
    /// Which aerodynamic terms are summed.
    pub aero_terms: AeroTerms,
    /// Which loads enter the crank torque.
    pub drive_terms: DriveTerms,
    /// Motor turns per crank turn.
    pub gear_ratio: f64,
    /// N.
    pub weight: f64,
    /// N.
    pub body_drag: f64,
    /// The spring's bounds and what it minimises, when one is sized.
    pub spring: Option<(SpringBounds, SpringObjective)>,
}

fn check(at: &str, value: f64, positive: bool) -> Result<f64, FieldError> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(value)
    } else {
        let what = if positive {
            "a positive number"
        } else {
            "zero or positive"
        };
        Err(field(at, format!("must be {what}, got {value}")))
    }
}

fn finite(at: &str, value: f64) -> Result<f64, FieldError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(field(at, format!("must be finite, got {value}")))
    }
}

/// Validate the three sections together, against the `model` of the `kind` mechanism whose
/// wing they describe, and convert them to SI.
pub fn load_spec(
    wing: &WingSpec,
    flight: &FlightSpec,
    spring: Option<&SpringSpec>,
    model: &Model,
    kind: &str,
) -> Result<LoadSpec, FieldError> {
    let (mm, deg) = (1e-3, f64::to_radians);
    let panels = &model.outputs.panels;
    if panels.is_empty() {
        let hint = model
            .outputs
            .panels_hint
            .unwrap_or("a wing the linkage flaps");
        return Err(field("wing", format!("loads need {hint}")));
    }
    let membrane = wing.planform == PlanformKind::Membrane;
    if membrane && !model.outputs.areas.iter().any(|a| a.membrane) {
        return Err(field(
            "wing.planform",
            format!("a membrane planform needs a mechanism with a membrane outline (a bat_wing), not {kind}"),
        ));
    }
    // A wing whose panels' lengths are their links' has its span set by the linkage.
    let linked = panels.iter().any(|p| p.length == PanelLength::Line);
    let length = match (wing.length_mm, membrane || linked) {
        (Some(_), _) if linked => {
            let names: Vec<&str> = panels.iter().map(|p| p.name.as_str()).collect();
            return Err(field(
                "wing.length_mm",
                format!(
                    "this {kind}'s wing length is its panels' ({}), set by the linkage: leave it \
                     out",
                    names.join(", ")
                ),
            ));
        }
        (Some(l), _) => check("wing.length_mm", l, true)? * mm,
        (None, true) => 0.0,
        (None, false) => return Err(field("wing.length_mm", "give the wing's length in mm")),
    };
    let chord = match (wing.chord_mm, wing.mean_chord_mm, membrane) {
        (_, _, true) => 0.0,
        (Some(_), Some(_), false) => {
            return Err(field(
                "wing.mean_chord_mm",
                "give chord_mm or mean_chord_mm, not both",
            ))
        }
        (Some(c), None, false) => check("wing.chord_mm", c, true)? * mm,
        (None, Some(c), false) => {
            let mean = check("wing.mean_chord_mm", c, true)? * mm;
            match wing.planform {
                PlanformKind::Elliptic => mean * 4.0 / std::f64::consts::PI,
                _ => mean,
            }
        }
        (None, None, false) => return Err(field("wing.chord_mm", "give the wing's chord in mm")),
    };
    let planform = match wing.planform {
        PlanformKind::Rectangular => Planform::Rectangular { chord },
        PlanformKind::Elliptic => Planform::Elliptic { root_chord: chord },
        PlanformKind::Membrane => Planform::Stations(Vec::new()),
    };
    let pitch_axis = wing.pitch_axis;
    if !(pitch_axis.is_finite() && (0.0..=1.0).contains(&pitch_axis)) {
        return Err(field(
            "wing.pitch_axis",
            format!("must be a fraction of the chord in [0, 1], got {pitch_axis}"),
        ));
    }
    let model_wing = Wing {
        length,
        root_offset: check("wing.root_offset_mm", wing.root_offset_mm, false)? * mm,
        planform,
        mass: check("wing.mass_g", wing.mass_g, false)? * 1e-3,
        mass_distribution: match wing.mass_distribution {
            MassKind::Uniform => MassDistribution::Uniform,
            MassKind::Chord => MassDistribution::ProportionalToChord,
        },
        pitch_axis,
        pitch: PitchLaw {
            beta0: deg(finite("wing.pitch_offset_deg", wing.pitch_offset_deg)?),
            beta_max: deg(finite(
                "wing.pitch_amplitude_deg",
                wing.pitch_amplitude_deg,
            )?),
            phase: deg(finite("wing.pitch_phase_deg", wing.pitch_phase_deg)?),
        },
    };
    if flight.strips == 0 || flight.strips > 100_000 {
        return Err(field(
            "flight.strips",
            format!("must be between 1 and 100000, got {}", flight.strips),
        ));
    }
    super::limits::count("flight.wings", flight.wings, 1, super::limits::MAX_WINGS)?;
    let flow = Flow {
        density: check("flight.density_kg_m3", flight.density_kg_m3, true)?,
        freestream: check("flight.speed_m_s", flight.speed_m_s, false)?,
        angle_of_attack: deg(finite(
            "flight.angle_of_attack_deg",
            flight.angle_of_attack_deg,
        )?),
    };
    let spring = match spring {
        None => None,
        Some(s) => {
            let k_min = check(
                "spring.stiffness_min_nm_per_rad",
                s.stiffness_min_nm_per_rad,
                false,
            )?;
            let k_max = check(
                "spring.stiffness_max_nm_per_rad",
                s.stiffness_max_nm_per_rad,
                false,
            )?;
            let rest_min = finite("spring.rest_min_deg", s.rest_min_deg)?;
            let rest_max = finite("spring.rest_max_deg", s.rest_max_deg)?;
            let bounds = SpringBounds {
                stiffness_min: k_min,
                stiffness_max: k_max,
                rest_angle_min: deg(rest_min),
                rest_angle_max: deg(rest_max),
            };
            // The bounds are judged by the program that sizes the spring.
            let status = bounds_status(&bounds)
                .map_err(|e| field("spring", format!("the spring program: {e}")))?;
            if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
                let (at, what) = if k_min > k_max {
                    (
                        "spring.stiffness_min_nm_per_rad",
                        format!("{k_min} is above stiffness_max_nm_per_rad {k_max}"),
                    )
                } else if rest_min > rest_max {
                    (
                        "spring.rest_min_deg",
                        format!(
                            "{rest_min} is above rest_max_deg {rest_max} with a stiffness of at \
                             least {k_min} N m/rad"
                        ),
                    )
                } else {
                    ("spring", "these bounds".to_string())
                };
                return Err(field(
                    at,
                    format!("{what}: the spring program is infeasible (solver status {status:?})"),
                ));
            }
            if rest_min > rest_max {
                // Feasible only at zero stiffness, where the rest angle does not matter.
                return Err(field(
                    "spring.rest_min_deg",
                    format!(
                        "{rest_min} is above rest_max_deg {rest_max}: no rest angle to choose \
                         (the spring program admits only zero stiffness)"
                    ),
                ));
            }
            Some((
                bounds,
                match s.minimize {
                    SpringGoal::PeakTorque => SpringObjective::PeakTorque,
                    SpringGoal::MeanPositivePower => SpringObjective::MeanPositivePower,
                },
            ))
        }
    };
    Ok(LoadSpec {
        wing: model_wing,
        membrane,
        flow,
        model: flight.coefficients,
        strips: flight.strips,
        wings: flight.wings,
        aero_terms: AeroTerms {
            translational: flight.translational,
            rotational: flight.rotational,
            added_mass: flight.added_mass,
        },
        drive_terms: DriveTerms {
            aero: true,
            inertia: flight.inertia,
            gravity: flight.gravity,
        },
        gear_ratio: check("flight.gear_ratio", flight.gear_ratio, true)?,
        weight: check("flight.body_mass_g", flight.body_mass_g, false)?
            * 1e-3
            * crate::dynamics::STANDARD_GRAVITY,
        body_drag: check("flight.body_drag_n", flight.body_drag_n, false)?,
        spring,
    })
}
