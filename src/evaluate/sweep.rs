//! An operating-point sweep of one design's loads: the flight speed, the angle of attack and
//! the flapping frequency each varied in turn, the others held at the problem's values (the
//! one-at-a-time sweep of seed 000, section 5). Each operating point is a work unit
//! ([`cases`], [`point`]): evaluated in parallel and collected in order by [`sweep`], or a
//! slice of them by a sharded run.

use super::{evaluate_with_loads, EvaluationError};
use crate::analysis::Shapes;
use crate::problem::{MechanismSpec, Problem, SweepSpec};
use rayon::prelude::*;
use serde::Serialize;

/// One operating point of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct SweepPoint {
    /// `speed_m_s`, `angle_of_attack_deg` or `frequency_hz`.
    pub parameter: &'static str,
    /// Its value, in that unit.
    pub value: f64,
    /// Cycle-mean lift, N.
    pub mean_lift_N: f64,
    /// Largest lift over the cycle, N.
    pub peak_lift_N: f64,
    /// Cycle-mean thrust, N.
    pub mean_thrust_N: f64,
}

/// The operating points of `sweep`, in the order the sweep lists them: every speed, then
/// every angle of attack, then every frequency (the sweep's work units).
pub fn cases(sweep: &SweepSpec) -> Vec<(&'static str, f64)> {
    [
        ("speed_m_s", &sweep.speed_m_s),
        ("angle_of_attack_deg", &sweep.angle_of_attack_deg),
        ("frequency_hz", &sweep.frequency_hz),
    ]
    .into_iter()
    .flat_map(|(parameter, values)| values.iter().map(move |&value| (parameter, value)))
    .collect()
}

/// The work units of the sweep of `problem`: its [`cases`] when it has a sweep and loads, else
/// none.
pub fn cases_of(problem: &Problem) -> Vec<(&'static str, f64)> {
    match (&problem.sweep, &problem.loads) {
        (Some(sweep), Some(_)) => cases(sweep),
        _ => Vec::new(),
    }
}

/// One operating point `(parameter, value)` of the design `spec` of `problem` (which has
/// loads).
pub fn point(
    spec: &MechanismSpec,
    problem: &Problem,
    (parameter, value): (&'static str, f64),
) -> Result<SweepPoint, EvaluationError> {
    let Some(base) = problem.loads.as_ref() else {
        return Err(EvaluationError::Sweep(
            "an operating-point sweep needs [wing] and [flight]".into(),
        ));
    };
    let mut loads = base.clone();
    let mut settings = problem.analysis.clone();
    match parameter {
        "speed_m_s" => loads.flow.freestream = value,
        "angle_of_attack_deg" => loads.flow.angle_of_attack = value.to_radians(),
        _ => settings.frequency_hz = value,
    }
    let e = evaluate_with_loads(spec, &[], &settings, Some(&loads), Shapes::None)?;
    let l = e.loads.as_ref().expect("loads were asked for");
    Ok(SweepPoint {
        parameter,
        value,
        mean_lift_N: l.mean_lift(),
        peak_lift_N: l.peak_lift(),
        mean_thrust_N: l.mean_thrust(),
    })
}

/// Every point of `sweep` for the design `spec` of `problem`, evaluated in parallel (rayon)
/// and collected in the cases' order, so the result is the same for any number of threads:
/// empty without loads; the first failing point's error (in that order) when one fails.
pub fn sweep(
    spec: &MechanismSpec,
    problem: &Problem,
    sweep: &SweepSpec,
) -> Result<Vec<SweepPoint>, EvaluationError> {
    if problem.loads.is_none() {
        return Ok(Vec::new());
    }
    let points: Vec<Result<SweepPoint, EvaluationError>> = cases(sweep)
        .into_par_iter()
        .map(|case| point(spec, problem, case))
        .collect();
    points.into_iter().collect()
}
