//! The `[simulation]` of the reported design: the case the file sets flown and classed, the
//! trim at the wanted speed with its modes, and the safe-zone chart, its cells flown in
//! parallel (rayon, collected in index order: the same for any thread count). A chart cell is
//! the simulation's work unit ([`chart_cells`], [`chart_cell`]); [`assemble`] flies the case
//! and the trim and puts the chart together.

use super::EvaluationError;
use crate::dynamics::free_flight::outcome::{classify, Outcome, Verdict};
use crate::dynamics::free_flight::trim::Trim;
use crate::dynamics::free_flight::{FlightRun, Ornithopter};
use crate::model::Model;
use crate::problem::simulation::{linkage_flap, SimulationSpec};
use rayon::prelude::*;
use serde_json::{json, Value};

/// One flight and its class.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightCase {
    /// Hz.
    pub frequency_hz: f64,
    /// deg.
    pub tail_elevation_deg: f64,
    /// The samples.
    pub run: FlightRun,
    /// The class and its measures.
    pub verdict: Verdict,
}

impl FlightCase {
    /// Airspeed at the end, m/s.
    pub fn final_speed(&self) -> f64 {
        self.run.samples.last().map_or(f64::NAN, |s| s.speed)
    }

    /// Highest |pitch| over the flight, deg.
    pub fn max_pitch_deg(&self) -> f64 {
        self.run
            .samples
            .iter()
            .fold(0.0f64, |m, s| m.max(s.pitch.abs()))
            .to_degrees()
    }

    /// Lowest altitude over the flight, m.
    pub fn min_altitude(&self) -> f64 {
        let low = self
            .run
            .samples
            .iter()
            .fold(f64::INFINITY, |m, s| m.min(s.altitude));
        if self.run.ground_contact.is_some() {
            0.0
        } else {
            low
        }
    }

    /// The figures every simulation gives, JSON.
    fn json(&self) -> Value {
        let mut value = json!({
            "frequency_hz": self.frequency_hz,
            "tail_elevation_deg": self.tail_elevation_deg,
            "outcome": self.verdict.outcome.name(),
            "reason": self.verdict.reason,
            "final_speed_m_s": finite(self.final_speed()),
            "mean_climb_rate_m_s": finite(self.verdict.mean_climb_rate),
            "max_pitch_deg": finite(self.max_pitch_deg()),
            "min_altitude_m": finite(self.min_altitude()),
            "pitch_swing_deg": finite(self.verdict.pitch_swing.to_degrees()),
        });
        if let (Some(t), Value::Object(o)) = (self.run.ground_contact, &mut value) {
            o.insert("ground_contact_s".into(), json!(t));
        }
        value
    }
}

fn finite(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

/// One cell of the chart (its run is not kept).
#[derive(Debug, Clone, PartialEq)]
pub struct SafeZoneCell {
    /// Hz.
    pub frequency_hz: f64,
    /// deg.
    pub tail_elevation_deg: f64,
    /// The class.
    pub outcome: Outcome,
    /// Why, in words.
    pub reason: String,
    /// m/s.
    pub final_speed_m_s: f64,
    /// m/s.
    pub mean_climb_rate_m_s: f64,
}

/// The free flight of the reported design.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeFlight {
    /// The case the section sets.
    pub case: FlightCase,
    /// Level flight, when the section asks for it: found, or why not.
    pub trim: Option<Result<Trim, String>>,
    /// The chart, row-major: each frequency, then each tail elevation.
    pub safe_zone: Vec<SafeZoneCell>,
    /// The chart's frequencies (Hz) and tail elevations (deg).
    pub axes: (Vec<f64>, Vec<f64>),
    /// The beat's lowest and highest flap, deg.
    pub flap_range_deg: (f64, f64),
}

/// The ornithopter of `spec` on `model` (whose primary wing gives the beat when the section
/// asks): what every flight of the simulation starts from.
pub fn ornithopter(spec: &SimulationSpec, model: &Model) -> Result<Ornithopter, EvaluationError> {
    let fail = |e: String| EvaluationError::Flight(e);
    let flap = linkage_flap(spec, model).map_err(|e| fail(e.message))?;
    spec.ornithopter(flap).map_err(|e| fail(e.message))
}

/// The safe-zone chart's cells (frequency Hz, tail elevation deg), row-major: each frequency,
/// then each tail elevation (the chart's work units; none without a chart).
pub fn chart_cells(spec: &SimulationSpec) -> Vec<(f64, f64)> {
    let Some(zone) = spec.safe_zone.as_ref() else {
        return Vec::new();
    };
    zone.frequencies_hz
        .iter()
        .flat_map(|&f| zone.tail_elevations_deg.iter().map(move |&e| (f, e)))
        .collect()
}

/// One cell of the chart: `bird` flown at frequency `f` (Hz) with tail elevation `e` (deg).
pub fn chart_cell(
    spec: &SimulationSpec,
    bird: &Ornithopter,
    (f, e): (f64, f64),
) -> Result<SafeZoneCell, String> {
    let bird = bird.with_frequency(f).with_tail_elevation(e.to_radians());
    fly(spec, &bird).map(|c| SafeZoneCell {
        frequency_hz: f,
        tail_elevation_deg: e,
        outcome: c.verdict.outcome,
        reason: c.verdict.reason.clone(),
        final_speed_m_s: c.final_speed(),
        mean_climb_rate_m_s: c.verdict.mean_climb_rate,
    })
}

/// Fly `spec` on `model` (whose primary wing gives the beat when the section asks): the
/// chart's cells in parallel (rayon, collected in order), then [`assemble`].
pub fn free_flight(spec: &SimulationSpec, model: &Model) -> Result<FreeFlight, EvaluationError> {
    let bird = ornithopter(spec, model)?;
    let cells: Vec<Result<SafeZoneCell, String>> = chart_cells(spec)
        .par_iter()
        .map(|&cell| chart_cell(spec, &bird, cell))
        .collect();
    assemble(spec, &bird, cells)
}

/// The free flight of `bird` from its chart's cells in [`chart_cells`]' order: the case the
/// section sets flown, the trim, and the chart (the first failed cell's error, in that
/// order, when one failed).
pub fn assemble(
    spec: &SimulationSpec,
    bird: &Ornithopter,
    cells: Vec<Result<SafeZoneCell, String>>,
) -> Result<FreeFlight, EvaluationError> {
    let fail = |e: String| EvaluationError::Flight(e);
    let case = fly(spec, bird).map_err(fail)?;
    let trim = spec
        .trim_bounds()
        .map(|(speed, bounds)| bird.trim(speed, &bounds).map_err(|e| e.to_string()));
    let axes = spec
        .safe_zone
        .as_ref()
        .map_or((Vec::new(), Vec::new()), |z| {
            (z.frequencies_hz.clone(), z.tail_elevations_deg.clone())
        });
    let safe_zone = cells
        .into_iter()
        .collect::<Result<Vec<_>, _>>()
        .map_err(fail)?;
    let (low, high) = bird
        .beat
        .flap
        .range()
        .ok_or_else(|| fail("the beat's flap has no range".into()))?;
    Ok(FreeFlight {
        case,
        trim,
        safe_zone,
        axes,
        flap_range_deg: (low.to_degrees(), high.to_degrees()),
    })
}

fn fly(spec: &SimulationSpec, bird: &Ornithopter) -> Result<FlightCase, String> {
    let run = bird
        .fly(spec.start(), spec.duration_s, spec.tolerance)
        .map_err(|e| e.to_string())?;
    let verdict = classify(&run, &spec.rules());
    Ok(FlightCase {
        frequency_hz: bird.beat.frequency,
        tail_elevation_deg: bird.tail_elevation.to_degrees(),
        run,
        verdict,
    })
}

/// Put a study's free flight into a JSON document: `flight` (the case's figures and its
/// trim) and, with a chart, `safe_zone`.
pub fn insert_json(object: &mut serde_json::Map<String, Value>, flight: Option<&FreeFlight>) {
    if let Some(flight) = flight {
        let (case, zone) = free_flight_json(flight);
        object.insert("flight".into(), case);
        if let Some(zone) = zone {
            object.insert("safe_zone".into(), zone);
        }
    }
}

/// The JSON of a free flight: the case's figures with its trim, and the chart.
fn free_flight_json(flight: &FreeFlight) -> (Value, Option<Value>) {
    let mut case = flight.case.json();
    let trim = match &flight.trim {
        Some(Ok(t)) => serde_json::to_value(t).unwrap_or(Value::Null),
        Some(Err(reason)) => json!({ "found": false, "reason": reason }),
        None => Value::Null,
    };
    if let Value::Object(o) = &mut case {
        if trim.is_null() {
            super::json::null_reason(o, "trim", "no [simulation.trim] section");
        }
        o.insert("trim".into(), trim);
        o.insert(
            "flap_range_deg".into(),
            json!([flight.flap_range_deg.0, flight.flap_range_deg.1]),
        );
    }
    let zone = (!flight.safe_zone.is_empty()).then(|| {
        Value::Array(
            flight
                .safe_zone
                .iter()
                .map(|c| {
                    json!({
                        "frequency_hz": c.frequency_hz,
                        "tail_elevation_deg": c.tail_elevation_deg,
                        "outcome": c.outcome.name(),
                        "final_speed_m_s": finite(c.final_speed_m_s),
                        "mean_climb_rate_m_s": finite(c.mean_climb_rate_m_s),
                    })
                })
                .collect(),
        )
    });
    (case, zone)
}
