//! `design.json`: the best design's figures ([`crate::evaluate::json`]) flattened at top
//! level, with the design itself, the search's numbers and the nominal design's figures. The
//! key names are a stable contract read by users' scripts; every null is explained in its
//! object's `null_reasons` ([`crate::evaluate::json::explain_nulls`]).

use crate::evaluate::json::number;
use crate::evaluate::Evaluation;
use crate::optimize::{Study, ACTIVE_TOLERANCE};
use serde_json::{json, Map, Value};

/// The JSON object written to `design.json`.
///
/// Keys: every key of [`crate::evaluate::json::figures`] of the best design (the nominal one when
/// there is no search), and `design` (variable name -> value in file units: the search's
/// variables, or every mechanism key without a search), `objective` (number or null),
/// `feasible`, `evaluations` (1 without a search), `seed`, `optimizer` and `wall_time_s`
/// (null without a search), `active_constraints` (names of margins within
/// [`ACTIVE_TOLERANCE`] of zero), `nominal` (the nominal design's figures), with a
/// `[sweep]`, `sweep` (the reported design's loads at each operating point) and, with a
/// `[synthesis]`, `synthesis` ([`super::synthesis::json`]).
pub fn design_json(study: &Study) -> Value {
    let best = study
        .search
        .as_ref()
        .map(|s| &s.best)
        .unwrap_or(&study.nominal);
    let mut object = figures(best);
    let design: Map<String, Value> = match &study.search {
        Some(search) => search
            .variables
            .iter()
            .map(|v| (v.name.clone(), number(v.value)))
            .collect(),
        None => {
            let spec = &study.nominal.spec;
            spec.parameter_keys()
                .into_iter()
                .filter_map(|name| {
                    let value = spec.parameter(&name)?;
                    Some((name, number(value)))
                })
                .collect()
        }
    };
    let active: Vec<Value> = match &study.search {
        Some(search) => search
            .active_constraints()
            .into_iter()
            .map(|m| Value::from(m.name.clone()))
            .collect(),
        None => study
            .nominal
            .margins
            .iter()
            .filter(|m| m.is_active(ACTIVE_TOLERANCE))
            .map(|m| Value::from(m.name.clone()))
            .collect(),
    };
    let search = study.search.as_ref();
    let extra = [
        ("design", Value::Object(design)),
        (
            "objective",
            search.map_or(Value::Null, |s| number(s.objective)),
        ),
        (
            "feasible",
            Value::Bool(search.map_or_else(|| study.nominal.feasible(), |s| s.feasible)),
        ),
        ("evaluations", json!(search.map_or(1, |s| s.evaluations))),
        ("seed", search.map_or(Value::Null, |s| json!(s.seed))),
        (
            "optimizer",
            search.map_or(Value::Null, |s| Value::from(s.optimizer.clone())),
        ),
        (
            "wall_time_s",
            search.map_or(Value::Null, |s| number(s.wall_time.as_secs_f64())),
        ),
        ("active_constraints", Value::Array(active)),
        ("nominal", Value::Object(figures(&study.nominal))),
    ];
    if !study.sweep.is_empty() {
        object.insert(
            "sweep".into(),
            serde_json::to_value(&study.sweep).unwrap_or(Value::Null),
        );
    }
    if let Some(map) = &study.map {
        object.insert("map".into(), map.to_json());
    }
    if !study.unfold_sweeps.is_empty() {
        object.insert(
            "unfold_sweeps".into(),
            crate::evaluate::unfold_sweep::sweeps_json(&study.unfold_sweeps),
        );
    }
    crate::evaluate::free_flight::insert_json(&mut object, study.flight.as_ref());
    for (key, value) in extra {
        if value.is_null() && search.is_none() {
            crate::evaluate::json::null_reason(&mut object, key, "no design search");
        }
        object.insert(key.to_string(), value);
    }
    if let Some(synthesis) = &study.synthesis {
        object.insert("synthesis".into(), super::synthesis::json(synthesis));
    }
    let mut value = Value::Object(object);
    crate::evaluate::json::explain_nulls(&mut value);
    value
}

/// A design's figures as a JSON object.
fn figures(eval: &Evaluation) -> Map<String, Value> {
    match eval.figures_json() {
        Value::Object(map) => map,
        _ => Map::new(),
    }
}
