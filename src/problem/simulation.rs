//! `[simulation]`: the whole ornithopter flown freely (seed 003, chapter 7): the airframe,
//! the beat (the seed's sinusoid or the mechanism's own flap), the tail setting, the throw,
//! the rules that class the outcome, the trim wanted and the safe-zone grid. File units;
//! [`SimulationSpec::ornithopter`] builds the SI model.

use super::{field, FieldError};
use crate::aero::CoefficientModel;
use crate::dynamics::free_flight::outcome::OutcomeRules;
use crate::dynamics::free_flight::trim::TrimBounds;
use crate::dynamics::free_flight::{
    inertia_problem, Airframe, Beat, FlightCoefficients, FlightState, Ornithopter, PitchLaw,
    Switches, MAX_FLIGHT_SAMPLES, MAX_STRIPS,
};
use crate::dynamics::unfolding::FlapLaw;
use crate::dynamics::STANDARD_GRAVITY;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// The flap of `model`'s primary wing, as a table over its crank's turn, when `spec` flies
/// the linkage's beat.
pub fn linkage_flap(
    spec: &SimulationSpec,
    model: &crate::model::Model,
) -> Result<Option<FlapLaw>, FieldError> {
    if spec.flap != FlapSource::Linkage {
        return Ok(None);
    }
    use crate::analysis::unfolding::{flap_table, flap_table_from, FLAP_TABLE_SAMPLES};
    let fail = |e: crate::analysis::AnalysisError| field("simulation.flap", e.to_string());
    // Start the turn where the flap rises through the middle of its range, as the seed's
    // sinusoid does at t = 0, so that the pitch leads the linkage's flap as it leads the
    // sinusoid.
    let turn = flap_table(model).map_err(fail)?;
    let (low, high) = turn.range();
    let middle = 0.5 * (low + high);
    let step = std::f64::consts::TAU / FLAP_TABLE_SAMPLES as f64;
    let mut start = 0.0;
    for k in 0..FLAP_TABLE_SAMPLES {
        let (a, b) = (
            turn.at(step * k as f64)[0],
            turn.at(step * (k + 1) as f64)[0],
        );
        if a < middle && b >= middle {
            // Newton on the interpolant from the linear estimate.
            let mut x = step * (k as f64 + (middle - a) / (b - a));
            for _ in 0..8 {
                let [v, d, _] = turn.at(x);
                if d != 0.0 {
                    x -= (v - middle) / d;
                }
            }
            start = x;
            break;
        }
    }
    let table = flap_table_from(model, start).map_err(fail)?;
    Ok(Some(FlapLaw::Table(std::sync::Arc::new(table))))
}

/// Most cells of a safe-zone chart.
pub const MAX_SAFE_ZONE_CELLS: usize = 400;

/// Most strip-evaluations one flight may cost ([`SimulationSpec::flight_work`]): about
/// 40 s on one core here; the seed's 10 s flight at 4 Hz costs 6.6e4.
pub const MAX_FLIGHT_WORK: f64 = 2e7;

/// Most strip-evaluations a safe-zone chart may cost: about 3 minutes on one core; the
/// seed's 70-cell chart costs 7.6e6.
pub const MAX_CHART_WORK: f64 = 1e8;

/// Longest flight, s.
pub const MAX_DURATION_S: f64 = 600.0;

pub use super::kinds::unfolding_wing::FlapSource;

/// Which force coefficients the strips and the tail carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CoefficientChoice {
    /// Seed 003's plate with the constants `lift_max`, `drag_90` and `drag_0`.
    Plate,
    /// The project's thin plate (`C_D,0 = 0.2` as seed 003 prints it).
    ThinPlate,
    /// Dickinson's fit.
    Dickinson,
    /// The RoboFlapper fit.
    RoboFlapper,
}

fn yes() -> bool {
    true
}

/// The section as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSpec {
    /// `sinusoid` or `linkage`.
    pub flap: FlapSource,
    /// Sinusoid only: the stroke's top above horizontal, deg.
    #[serde(default)]
    pub flap_up_deg: Option<f64>,
    /// Sinusoid only: the stroke's bottom below horizontal, deg.
    #[serde(default)]
    pub flap_down_deg: Option<f64>,
    /// Wingbeats (crank turns) per second.
    pub frequency_hz: f64,
    /// `beta_0` at the tip, deg.
    #[serde(default)]
    pub pitch_offset_deg: f64,
    /// `beta_max` at the tip, deg.
    #[serde(default)]
    pub pitch_amplitude_deg: f64,
    /// Lead of the pitch over the flap's sinusoid, deg.
    #[serde(default)]
    pub pitch_phase_deg: f64,
    /// Positive raises the tail's trailing edge (nose-up moment), deg.
    #[serde(default)]
    pub tail_elevation_deg: f64,
    /// deg.
    #[serde(default)]
    pub tail_roll_deg: f64,
    /// `k` of the start mask `1 - exp(-k t)`, 1/s (0: none).
    #[serde(default)]
    pub start_mask_rate_per_s: f64,
    /// s.
    pub duration_s: f64,
    /// m/s.
    pub initial_speed_m_s: f64,
    /// Above the horizon, deg.
    #[serde(default)]
    pub initial_path_angle_deg: f64,
    /// deg.
    #[serde(default)]
    pub initial_pitch_deg: f64,
    /// m.
    pub initial_altitude_m: f64,
    /// Relative tolerance of the integration.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// The coefficients of strips and tail.
    #[serde(default = "default_coefficients")]
    pub coefficients: CoefficientChoice,
    /// Plate: `C_L,max`.
    #[serde(default)]
    pub lift_max: Option<f64>,
    /// Plate: `C_D,90`.
    #[serde(default)]
    pub drag_90: Option<f64>,
    /// Plate: `C_D,0`.
    #[serde(default)]
    pub drag_0: Option<f64>,
    /// kg/m^3.
    pub air_density_kg_m3: f64,
    /// The wings' forces act.
    #[serde(default = "yes")]
    pub wings: bool,
    /// The tail's force acts.
    #[serde(default = "yes")]
    pub tail: bool,
    /// Gravity acts.
    #[serde(default = "yes")]
    pub gravity: bool,
    /// What the source says of this flight, set beside it in the report (at most 1000
    /// bytes).
    #[serde(default)]
    pub paper: Option<String>,
    /// The body.
    pub airframe: AirframeSpec,
    /// The classes' thresholds.
    pub outcome: OutcomeSpec,
    /// Level flight to find, if any.
    #[serde(default)]
    pub trim: Option<TrimSpec>,
    /// The chart, if any.
    #[serde(default)]
    pub safe_zone: Option<SafeZoneSpec>,
}

fn default_tolerance() -> f64 {
    1e-6
}

fn default_coefficients() -> CoefficientChoice {
    CoefficientChoice::Plate
}

/// `[simulation.airframe]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AirframeSpec {
    /// kg.
    pub mass_kg: f64,
    /// About the centre of mass, body axes, kg m^2 (three rows).
    pub inertia_kg_m2: [[f64; 3]; 3],
    /// One wing's spar, mm.
    pub wing_length_mm: f64,
    /// mm.
    pub root_chord_mm: f64,
    /// Strips per wing.
    pub strips: usize,
    /// The right wing's spar root (x ahead, y out, z down of the centre of mass), mm.
    pub hinge_mm: [f64; 3],
    /// m^2.
    pub tail_area_m2: f64,
    /// The tail's centre, mm.
    pub tail_centre_mm: [f64; 3],
}

/// `[simulation.outcome]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutcomeSpec {
    /// The run's last seconds that are judged.
    pub judge_window_s: f64,
    /// deg.
    pub max_pitch_swing_deg: f64,
    /// deg.
    pub crash_path_angle_deg: f64,
    /// m/s.
    pub climb_rate_m_s: f64,
}

/// `[simulation.trim]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrimSpec {
    /// Airspeed of the level flight, m/s.
    pub speed_m_s: f64,
    /// Highest beat frequency tried, Hz.
    pub max_frequency_hz: f64,
    /// Tail elevations tried, deg.
    pub tail_elevation_range_deg: [f64; 2],
}

/// `[simulation.safe_zone]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SafeZoneSpec {
    /// Hz (the chart's rows).
    pub frequencies_hz: Vec<f64>,
    /// deg (its columns).
    pub tail_elevations_deg: Vec<f64>,
    /// What the seed's chart shows, for the report (at most 1000 bytes).
    #[serde(default)]
    pub paper: Option<String>,
}

fn finite_in(path: &str, value: f64, low: f64, high: f64, what: &str) -> Result<(), FieldError> {
    if value.is_finite() && value >= low && value <= high {
        Ok(())
    } else {
        Err(field(
            path,
            format!("{what}: must be from {low} to {high}, got {value}"),
        ))
    }
}

fn positive_below(path: &str, value: f64, high: f64, what: &str) -> Result<(), FieldError> {
    if value.is_finite() && value > 0.0 && value <= high {
        Ok(())
    } else {
        Err(field(
            path,
            format!("{what}: must be positive and at most {high}, got {value}"),
        ))
    }
}

/// Keys that one choice needs and the others refuse: with `needed`, each of `keys` must be
/// given and within `range`; without it, none may be. `words` is the choosing key, what
/// needs the keys, and what a key given without need is told.
fn optional_keys(
    needed: bool,
    keys: &[(&str, Option<f64>)],
    words: (&str, &str, &str),
    range: (f64, f64, &str),
) -> Result<(), FieldError> {
    let (choice, needs, unneeded) = words;
    for &(key, value) in keys {
        match (needed, value) {
            (true, None) => {
                return Err(field(
                    format!("simulation.{choice}"),
                    format!("{needs} needs {key}"),
                ))
            }
            (true, Some(v)) => {
                finite_in(&format!("simulation.{key}"), v, range.0, range.1, range.2)?
            }
            (false, Some(_)) => return Err(field(format!("simulation.{key}"), unneeded)),
            (false, None) => {}
        }
    }
    Ok(())
}

impl SimulationSpec {
    /// Check every key: bounded numbers, a rigid body's inertia, a tail where a tail angle is
    /// set, a start above the ground, bounded counts and work.
    pub(super) fn validate(&self) -> Result<(), FieldError> {
        let s = "simulation";
        positive_below(
            &format!("{s}.duration_s"),
            self.duration_s,
            MAX_DURATION_S,
            "the flight's length (s)",
        )?;
        finite_in(
            &format!("{s}.frequency_hz"),
            self.frequency_hz,
            0.0,
            100.0,
            "beats per second",
        )?;
        optional_keys(
            self.flap == FlapSource::Sinusoid,
            &[
                ("flap_up_deg", self.flap_up_deg),
                ("flap_down_deg", self.flap_down_deg),
            ],
            (
                "flap",
                "a sinusoidal flap",
                "the linkage gives the stroke: leave this out with flap = \"linkage\"",
            ),
            (-90.0, 90.0, "the stroke's end (deg)"),
        )?;
        for (key, value) in [
            ("pitch_offset_deg", self.pitch_offset_deg),
            ("pitch_amplitude_deg", self.pitch_amplitude_deg),
            ("tail_elevation_deg", self.tail_elevation_deg),
            ("tail_roll_deg", self.tail_roll_deg),
            ("initial_path_angle_deg", self.initial_path_angle_deg),
            ("initial_pitch_deg", self.initial_pitch_deg),
        ] {
            finite_in(&format!("{s}.{key}"), value, -90.0, 90.0, "an angle (deg)")?;
        }
        finite_in(
            &format!("{s}.pitch_phase_deg"),
            self.pitch_phase_deg,
            -360.0,
            360.0,
            "a phase (deg)",
        )?;
        finite_in(
            &format!("{s}.start_mask_rate_per_s"),
            self.start_mask_rate_per_s,
            0.0,
            1000.0,
            "a rate (1/s)",
        )?;
        positive_below(
            &format!("{s}.initial_speed_m_s"),
            self.initial_speed_m_s,
            200.0,
            "the throw's speed (m/s)",
        )?;
        if self.initial_altitude_m.is_nan() || self.initial_altitude_m <= 0.0 {
            return Err(field(
                format!("{s}.initial_altitude_m"),
                format!(
                    "the flight must start above the ground (altitude > 0 m), got {}",
                    self.initial_altitude_m
                ),
            ));
        }
        positive_below(
            &format!("{s}.initial_altitude_m"),
            self.initial_altitude_m,
            1e5,
            "the start's altitude (m)",
        )?;
        finite_in(
            &format!("{s}.tolerance"),
            self.tolerance,
            1e-9,
            1e-3,
            "a relative tolerance",
        )?;
        positive_below(
            &format!("{s}.air_density_kg_m3"),
            self.air_density_kg_m3,
            100.0,
            "the air's density",
        )?;
        optional_keys(
            self.coefficients == CoefficientChoice::Plate,
            &[
                ("lift_max", self.lift_max),
                ("drag_90", self.drag_90),
                ("drag_0", self.drag_0),
            ],
            (
                "coefficients",
                "the plate",
                "only the plate takes its constants",
            ),
            (0.0, 10.0, "a force coefficient"),
        )?;
        if self.paper.as_ref().is_some_and(|p| p.len() > 1000) {
            return Err(field("simulation.paper", "at most 1000 bytes"));
        }
        let a = &self.airframe;
        let p = "simulation.airframe";
        positive_below(&format!("{p}.mass_kg"), a.mass_kg, 1000.0, "the mass (kg)")?;
        for (i, row) in a.inertia_kg_m2.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                finite_in(
                    &format!("{p}.inertia_kg_m2"),
                    *x,
                    -1e4,
                    1e4,
                    &format!("entry ({}, {})", i + 1, j + 1),
                )?;
            }
        }
        if let Some(reason) = inertia_problem(&self.inertia()) {
            return Err(field(format!("{p}.inertia_kg_m2"), reason));
        }
        positive_below(
            &format!("{p}.wing_length_mm"),
            a.wing_length_mm,
            1e5,
            "the spar's length (mm)",
        )?;
        positive_below(
            &format!("{p}.root_chord_mm"),
            a.root_chord_mm,
            1e5,
            "the root chord (mm)",
        )?;
        if a.strips == 0 || a.strips > MAX_STRIPS {
            return Err(field(
                format!("{p}.strips"),
                format!("must be 1 to {MAX_STRIPS}, got {}", a.strips),
            ));
        }
        for x in a.hinge_mm {
            finite_in(&format!("{p}.hinge_mm"), x, -1e5, 1e5, "a coordinate (mm)")?;
        }
        for x in a.tail_centre_mm {
            finite_in(
                &format!("{p}.tail_centre_mm"),
                x,
                -1e5,
                1e5,
                "a coordinate (mm)",
            )?;
        }
        finite_in(
            &format!("{p}.tail_area_m2"),
            a.tail_area_m2,
            0.0,
            1e3,
            "the tail's area (m^2)",
        )?;
        if a.tail_area_m2 == 0.0 {
            let set = [
                ("tail_elevation_deg", self.tail_elevation_deg != 0.0),
                ("tail_roll_deg", self.tail_roll_deg != 0.0),
                (
                    "safe_zone.tail_elevations_deg",
                    self.safe_zone
                        .as_ref()
                        .is_some_and(|z| z.tail_elevations_deg.iter().any(|&e| e != 0.0)),
                ),
            ];
            if let Some((key, _)) = set.iter().find(|(_, on)| *on) {
                return Err(field(
                    format!("{s}.{key}"),
                    "sets a tail angle, but the tail's area is 0 m^2: give simulation.airframe.tail_area_m2",
                ));
            }
        }
        let o = &self.outcome;
        let q = "simulation.outcome";
        positive_below(
            &format!("{q}.judge_window_s"),
            o.judge_window_s,
            self.duration_s,
            "the judged window (s), within the flight",
        )?;
        positive_below(
            &format!("{q}.max_pitch_swing_deg"),
            o.max_pitch_swing_deg,
            360.0,
            "a pitch swing (deg)",
        )?;
        positive_below(
            &format!("{q}.crash_path_angle_deg"),
            o.crash_path_angle_deg,
            90.0,
            "a path angle (deg)",
        )?;
        finite_in(
            &format!("{q}.climb_rate_m_s"),
            o.climb_rate_m_s,
            0.0,
            100.0,
            "a climb rate (m/s), 0 or more",
        )?;
        if let Some(t) = &self.trim {
            positive_below(
                "simulation.trim.speed_m_s",
                t.speed_m_s,
                200.0,
                "the trim's airspeed (m/s)",
            )?;
            positive_below(
                "simulation.trim.max_frequency_hz",
                t.max_frequency_hz,
                100.0,
                "beats per second",
            )?;
            let [lo, hi] = t.tail_elevation_range_deg;
            for v in [lo, hi] {
                finite_in(
                    "simulation.trim.tail_elevation_range_deg",
                    v,
                    -89.0,
                    89.0,
                    "a tail angle (deg)",
                )?;
            }
            if lo >= hi {
                return Err(field(
                    "simulation.trim.tail_elevation_range_deg",
                    "the range's first value must be below its second",
                ));
            }
            if self.tail_roll_deg != 0.0 {
                return Err(field(
                    "simulation.tail_roll_deg",
                    "the trim is of symmetric, longitudinal flight: with [simulation.trim] the \
                     tail's roll must be 0",
                ));
            }
            if a.tail_area_m2 == 0.0 {
                return Err(field(
                    "simulation.trim",
                    "the trim sets the tail: give simulation.airframe.tail_area_m2",
                ));
            }
        }
        let samples = self.samples_per_flight(self.frequency_hz);
        if samples > MAX_FLIGHT_SAMPLES as f64 {
            return Err(field(
                format!("{s}.duration_s"),
                format!("this flight records {samples:.0} samples, more than the {MAX_FLIGHT_SAMPLES} a run may"),
            ));
        }
        let work = self.flight_work(self.frequency_hz);
        if work > MAX_FLIGHT_WORK {
            return Err(field(
                format!("{s}.duration_s"),
                format!(
                    "this flight costs about {work:.2e} strip-evaluations (samples x strips x \
                     the tolerance's factor), more than the {MAX_FLIGHT_WORK:.0e} one flight \
                     may: a shorter flight, fewer strips or a looser tolerance"
                ),
            ));
        }
        if let Some(zone) = &self.safe_zone {
            let z = "simulation.safe_zone";
            let cells = zone.frequencies_hz.len() * zone.tail_elevations_deg.len();
            if zone.frequencies_hz.is_empty()
                || zone.tail_elevations_deg.is_empty()
                || cells > MAX_SAFE_ZONE_CELLS
            {
                return Err(field(
                    format!("{z}.frequencies_hz"),
                    format!("the chart takes 1 to {MAX_SAFE_ZONE_CELLS} cells, got {cells}"),
                ));
            }
            for &f in &zone.frequencies_hz {
                finite_in(
                    &format!("{z}.frequencies_hz"),
                    f,
                    0.0,
                    100.0,
                    "beats per second",
                )?;
            }
            for &e in &zone.tail_elevations_deg {
                finite_in(
                    &format!("{z}.tail_elevations_deg"),
                    e,
                    -90.0,
                    90.0,
                    "a tail angle (deg)",
                )?;
            }
            let work: f64 = zone
                .frequencies_hz
                .iter()
                .map(|&f| self.flight_work(f))
                .sum::<f64>()
                * zone.tail_elevations_deg.len() as f64;
            if work > MAX_CHART_WORK {
                return Err(field(
                    format!("{z}.frequencies_hz"),
                    format!(
                        "the chart costs about {work:.2e} strip-evaluations, more than the \
                         {MAX_CHART_WORK:.0e} it may: fewer cells, a shorter flight, fewer \
                         strips or a looser tolerance"
                    ),
                ));
            }
            if zone.paper.as_ref().is_some_and(|p| p.len() > 1000) {
                return Err(field(format!("{z}.paper"), "at most 1000 bytes"));
            }
        }
        Ok(())
    }

    /// A flight's cost in strip-evaluations: its samples times both wings' strips (and the
    /// tail), times Dopri5's steps growing as the tolerance's fifth root below 1e-6.
    fn flight_work(&self, frequency: f64) -> f64 {
        let strips = 2.0 * self.airframe.strips as f64 + 1.0;
        let tolerance_factor = (1e-6 / self.tolerance).powf(0.2).max(1.0);
        self.samples_per_flight(frequency) * strips * tolerance_factor
    }

    fn samples_per_flight(&self, frequency: f64) -> f64 {
        let dt = if frequency > 0.0 {
            (1.0 / (crate::dynamics::free_flight::SAMPLES_PER_BEAT * frequency))
                .min(crate::dynamics::free_flight::MAX_SAMPLE_INTERVAL)
        } else {
            crate::dynamics::free_flight::MAX_SAMPLE_INTERVAL
        };
        (self.duration_s / dt).ceil()
    }

    /// The inertia matrix as written.
    pub fn inertia(&self) -> Matrix3<f64> {
        let m = &self.airframe.inertia_kg_m2;
        Matrix3::from_fn(|i, j| m[i][j])
    }

    /// The model, its flap `linkage_flap` when the beat is the linkage's.
    pub fn ornithopter(&self, linkage_flap: Option<FlapLaw>) -> Result<Ornithopter, FieldError> {
        let mm = |v: [f64; 3]| Vector3::new(v[0], v[1], v[2]) * 1e-3;
        let a = &self.airframe;
        let airframe = Airframe {
            mass: a.mass_kg,
            inertia: self.inertia(),
            wing_length: a.wing_length_mm * 1e-3,
            root_chord: a.root_chord_mm * 1e-3,
            strips: a.strips,
            hinge: mm(a.hinge_mm),
            tail_area: a.tail_area_m2,
            tail_centre: mm(a.tail_centre_mm),
        };
        let flap = match (self.flap, linkage_flap) {
            (FlapSource::Sinusoid, _) => {
                let up = self.flap_up_deg.unwrap_or(0.0).to_radians();
                let down = self.flap_down_deg.unwrap_or(0.0).to_radians();
                FlapLaw::Sinusoid {
                    amplitude: 0.5 * (up + down),
                    offset: 0.5 * (up - down),
                }
            }
            (FlapSource::Linkage, Some(flap)) => flap,
            (FlapSource::Linkage, None) => {
                return Err(field(
                    "simulation.flap",
                    "the mechanism has no wing whose flap can be flown",
                ))
            }
        };
        let beat = Beat {
            flap,
            pitch: PitchLaw {
                offset: self.pitch_offset_deg.to_radians(),
                amplitude: self.pitch_amplitude_deg.to_radians(),
                phase: self.pitch_phase_deg.to_radians(),
            },
            frequency: self.frequency_hz,
            mask_rate: self.start_mask_rate_per_s,
        };
        let coefficients = match self.coefficients {
            CoefficientChoice::Plate => FlightCoefficients::Plate {
                lift_max: self.lift_max.unwrap_or(0.0),
                drag_90: self.drag_90.unwrap_or(0.0),
                drag_0: self.drag_0.unwrap_or(0.0),
            },
            CoefficientChoice::ThinPlate => FlightCoefficients::Model(CoefficientModel::ThinPlate),
            CoefficientChoice::Dickinson => FlightCoefficients::Model(CoefficientModel::Dickinson),
            CoefficientChoice::RoboFlapper => {
                FlightCoefficients::Model(CoefficientModel::RoboFlapper)
            }
        };
        Ornithopter::new(
            airframe,
            beat,
            self.tail_elevation_deg.to_radians(),
            self.tail_roll_deg.to_radians(),
            coefficients,
            self.air_density_kg_m3,
            STANDARD_GRAVITY,
            Switches {
                wings: self.wings,
                tail: self.tail,
                gravity: self.gravity,
            },
        )
        .map_err(|e| field("simulation", e.to_string()))
    }

    /// The throw.
    pub fn start(&self) -> FlightState {
        FlightState::thrown(
            self.initial_altitude_m,
            self.initial_speed_m_s,
            self.initial_path_angle_deg.to_radians(),
            self.initial_pitch_deg.to_radians(),
        )
    }

    /// The classes' thresholds, SI.
    pub fn rules(&self) -> OutcomeRules {
        let o = &self.outcome;
        OutcomeRules {
            judge_window: o.judge_window_s,
            max_pitch_swing: o.max_pitch_swing_deg.to_radians(),
            crash_path_angle: o.crash_path_angle_deg.to_radians(),
            climb_rate: o.climb_rate_m_s,
        }
    }

    /// Where the trim is looked for, SI.
    pub fn trim_bounds(&self) -> Option<(f64, TrimBounds)> {
        self.trim.as_ref().map(|t| {
            (
                t.speed_m_s,
                TrimBounds {
                    frequency: (0.0, t.max_frequency_hz),
                    tail_elevation: (
                        t.tail_elevation_range_deg[0].to_radians(),
                        t.tail_elevation_range_deg[1].to_radians(),
                    ),
                    pitch: (-45f64.to_radians(), 45f64.to_radians()),
                },
            )
        })
    }
}
