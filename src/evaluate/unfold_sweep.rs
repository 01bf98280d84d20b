//! The `[[unfold_sweep]]`s of one design: every listed value of each swept key built and
//! its hand's unfolding simulated, in parallel (rayon, collected in the sweeps' order, so the
//! result is the same for any number of threads). One value is one work unit ([`jobs`],
//! [`point`]); [`assemble`] groups the units' outcomes back into their sweeps. A unit's run is
//! all its cost: [`prepare`] rebuilds everything else about a value from the design alone.

use super::EvaluationError;
use crate::analysis::unfolding::driven_wing;
use crate::dynamics::unfolding::{seed_groups, UnfoldingRun, UnfoldingWing};
use crate::problem::unfold_sweep::UnfoldSweepSpec;
use crate::problem::MechanismSpec;
use rayon::prelude::*;
use std::sync::Arc;

/// One sweep's results.
#[derive(Debug, Clone)]
pub struct UnfoldSweep {
    /// The sweep as written.
    pub spec: UnfoldSweepSpec,
    /// One point per value that makes a valid design, in the file's order.
    pub points: Vec<UnfoldSweepPoint>,
    /// The values that do not make a valid design of the design swept (a search's optimum
    /// with a value checked against the nominal design), with why.
    pub skipped: Vec<(f64, String)>,
}

/// One design of a sweep.
#[derive(Debug, Clone)]
pub struct UnfoldSweepPoint {
    /// The key's value, file units.
    pub value: f64,
    /// The hand's wing as simulated.
    pub wing: Arc<UnfoldingWing>,
    /// The run.
    pub run: Arc<UnfoldingRun>,
    /// The first-principles estimate of the unfold time, wingbeats.
    pub averaged_wingbeats: Option<f64>,
    /// Seed 002's pi_1 and pi_2 at f_fold = f_flap.
    pub groups: (f64, f64),
}

impl UnfoldSweep {
    /// The sweep as JSON: its key, label and, per value, the unfold time (s), the unfold
    /// wingbeats, the estimate, the fold range over the last wingbeat (deg) and pi_1; a
    /// design that did not unfold has nulls, with their reason.
    pub fn to_json(&self) -> serde_json::Value {
        use super::json::{null_reason, number};
        let points: Vec<serde_json::Value> = self
            .points
            .iter()
            .map(|p| {
                let steady = p.run.steady_fold_range();
                let mut object = serde_json::Map::new();
                object.insert("value".into(), number(p.value));
                object.insert(
                    "unfold_time_s".into(),
                    p.run.unfold_time.map_or(serde_json::Value::Null, number),
                );
                object.insert(
                    "unfold_wingbeats".into(),
                    p.run
                        .unfold_wingbeats()
                        .map_or(serde_json::Value::Null, number),
                );
                object.insert(
                    "averaged_unfold_wingbeats".into(),
                    p.averaged_wingbeats.map_or(serde_json::Value::Null, number),
                );
                for (key, value) in [
                    ("steady_fold_min_deg", steady.map(|r| r.0)),
                    ("steady_fold_max_deg", steady.map(|r| r.1)),
                ] {
                    object.insert(
                        key.into(),
                        value.map_or(serde_json::Value::Null, |v| number(v.to_degrees())),
                    );
                    if value.is_none() {
                        null_reason(
                            &mut object,
                            key,
                            "the hand had not been unfolded a wingbeat before the last one",
                        );
                    }
                }
                object.insert("pi1".into(), number(p.groups.0));
                object.insert("pi2".into(), number(p.groups.1));
                for key in [
                    "unfold_time_s",
                    "unfold_wingbeats",
                    "averaged_unfold_wingbeats",
                ] {
                    if object[key].is_null() {
                        null_reason(
                            &mut object,
                            key,
                            "the hand did not come within 1 deg of its stop in the wingbeats \
                             simulated",
                        );
                    }
                }
                serde_json::Value::Object(object)
            })
            .collect();
        let skipped: Vec<serde_json::Value> = self
            .skipped
            .iter()
            .map(|(value, why)| serde_json::json!({ "value": number(*value), "reason": why }))
            .collect();
        serde_json::json!({
            "key": self.spec.key,
            "label": self.spec.title(),
            "points": points,
            "skipped": skipped,
        })
    }
}

/// The sweeps as a JSON list.
pub fn sweeps_json(sweeps: &[UnfoldSweep]) -> serde_json::Value {
    serde_json::Value::Array(sweeps.iter().map(UnfoldSweep::to_json).collect())
}

/// The work units of `sweeps`: (sweep index, value), every value of every sweep in the file's
/// order.
pub fn jobs(sweeps: &[UnfoldSweepSpec]) -> Vec<(usize, f64)> {
    sweeps
        .iter()
        .enumerate()
        .flat_map(|(i, s)| s.values.iter().map(move |&v| (i, v)))
        .collect()
}

/// What one work unit gives: the value's design simulated, or why the value is not a valid
/// design; an error when the design cannot be built or simulated at all.
pub type Outcome = Result<Result<UnfoldSweepPoint, String>, EvaluationError>;

/// Simulate every value of every sweep on the design `spec`.
pub fn unfold_sweeps(
    spec: &MechanismSpec,
    sweeps: &[UnfoldSweepSpec],
) -> Result<Vec<UnfoldSweep>, EvaluationError> {
    let results: Vec<Outcome> = jobs(sweeps)
        .par_iter()
        .map(|&(i, value)| point(spec, &sweeps[i].key, value))
        .collect();
    assemble(sweeps, results)
}

/// The sweeps from their units' outcomes, in the order of [`jobs`]; the first error in that
/// order when one failed.
pub fn assemble(
    sweeps: &[UnfoldSweepSpec],
    results: Vec<Outcome>,
) -> Result<Vec<UnfoldSweep>, EvaluationError> {
    let mut results = results.into_iter();
    sweeps
        .iter()
        .map(|s| {
            let (mut points, mut skipped) = (Vec::new(), Vec::new());
            for &value in &s.values {
                let outcome = results
                    .next()
                    .ok_or_else(|| EvaluationError::Sweep("a sweep value has no result".into()))?;
                match outcome? {
                    Ok(p) => points.push(p),
                    Err(why) => skipped.push((value, why)),
                }
            }
            Ok(UnfoldSweep {
                spec: s.clone(),
                points,
                skipped,
            })
        })
        .collect()
}

/// One value's design, ready to simulate: its hand's wing and what is known before the run.
#[derive(Debug, Clone)]
pub struct PreparedPoint {
    /// The key's value, file units.
    pub value: f64,
    /// The hand's wing.
    pub wing: UnfoldingWing,
    /// The first-principles estimate of the unfold time, wingbeats.
    pub averaged_wingbeats: Option<f64>,
    /// Seed 002's pi_1 and pi_2 at f_fold = f_flap.
    pub groups: (f64, f64),
}

impl PreparedPoint {
    /// The point with its hand's `run`.
    pub fn with_run(self, run: UnfoldingRun) -> UnfoldSweepPoint {
        UnfoldSweepPoint {
            value: self.value,
            averaged_wingbeats: self.averaged_wingbeats,
            groups: self.groups,
            wing: Arc::new(self.wing),
            run: Arc::new(run),
        }
    }
}

/// One value's design simulated, or why it is not a valid design.
pub fn point(spec: &MechanismSpec, key: &str, value: f64) -> Outcome {
    let prepared = match prepare(spec, key, value)? {
        Ok(p) => p,
        Err(why) => return Ok(Err(why)),
    };
    let run = prepared
        .wing
        .simulate()
        .map_err(|e| EvaluationError::Sweep(format!("{key} = {value}: {e}")))?;
    Ok(Ok(prepared.with_run(run)))
}

/// One value's design built and its hand's wing made (everything but the run), or why the
/// value is not a valid design.
pub fn prepare(
    spec: &MechanismSpec,
    key: &str,
    value: f64,
) -> Result<Result<PreparedPoint, String>, EvaluationError> {
    let design = spec
        .with_parameter(key, value)
        .ok_or_else(|| EvaluationError::Sweep(format!("'{key}' is not a key of the design")))?;
    if let Err(e) = design.validate() {
        return Ok(Err(e.to_string()));
    }
    let model = design
        .build()
        .map_err(|e| EvaluationError::Sweep(format!("{key} = {value}: {e}")))?;
    let hand = model
        .outputs
        .passive_hand
        .as_ref()
        .ok_or_else(|| EvaluationError::Sweep("the design has no passive hand wing".into()))?;
    let wing = driven_wing(&model, hand)
        .map_err(|e| EvaluationError::Sweep(format!("{key} = {value}: {e}")))?;
    let amplitude = match &wing.flap {
        crate::dynamics::unfolding::FlapLaw::Sinusoid { amplitude, .. } => *amplitude,
        _ => crate::analysis::unfolding::flap_amplitude(&wing),
    };
    let groups = seed_groups(
        hand.fold_ratio,
        wing.chord / wing.hand_length,
        wing.hand_length,
        amplitude,
        wing.frequency_hz,
        wing.frequency_hz,
    );
    Ok(Ok(PreparedPoint {
        value,
        averaged_wingbeats: wing.averaged_unfold_time().map(|t| t * wing.frequency_hz),
        groups,
        wing,
    }))
}
