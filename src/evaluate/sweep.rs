//! An operating-point sweep of one design's loads: the flight speed, the angle of attack and
//! the flapping frequency each varied in turn, the others held at the problem's values (the
//! one-at-a-time sweep of seed 000, section 5).

use super::{evaluate_with_loads, EvaluationError};
use crate::analysis::Shapes;
use crate::problem::{MechanismSpec, Problem, SweepSpec};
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

/// Every point of `sweep` for the design `spec` of `problem` (which has loads).
pub fn sweep(
    spec: &MechanismSpec,
    problem: &Problem,
    sweep: &SweepSpec,
) -> Result<Vec<SweepPoint>, EvaluationError> {
    let Some(base) = problem.loads.as_ref() else {
        return Ok(Vec::new());
    };
    let mut points = Vec::new();
    let cases = [
        ("speed_m_s", &sweep.speed_m_s),
        ("angle_of_attack_deg", &sweep.angle_of_attack_deg),
        ("frequency_hz", &sweep.frequency_hz),
    ];
    for (parameter, values) in cases {
        for &value in values.iter() {
            let mut loads = base.clone();
            let mut settings = problem.analysis.clone();
            match parameter {
                "speed_m_s" => loads.flow.freestream = value,
                "angle_of_attack_deg" => loads.flow.angle_of_attack = value.to_radians(),
                _ => settings.frequency_hz = value,
            }
            let e = evaluate_with_loads(spec, &[], &settings, Some(&loads), Shapes::None)?;
            let l = e.loads.as_ref().expect("loads were asked for");
            points.push(SweepPoint {
                parameter,
                value,
                mean_lift_N: l.mean_lift(),
                peak_lift_N: l.peak_lift(),
                mean_thrust_N: l.mean_thrust(),
            });
        }
    }
    Ok(points)
}
