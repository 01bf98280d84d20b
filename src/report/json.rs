//! The JSON documents flapsynth writes: `design.json` ([`design_json`]) and the output of
//! `flapsynth analyze --json` ([`analyze_json`]). Both carry [`SCHEMA_VERSION`] and one
//! design's figures ([`crate::evaluate::json`]) flattened at top level, with the whole
//! mechanism ([`mechanism_json`]: kind, dimensions with units, facts, points with their
//! placements, ground pivots, links) and its poses ([`poses_json`]: every point at the
//! report's sample angles). `design.json` adds the design itself, the search's numbers and
//! the nominal design's figures. The key names are a stable contract read by users' scripts,
//! checked by the JSON Schemas in the crate's `schema/` folder; every null is explained in
//! its object's `null_reasons` ([`crate::evaluate::json::explain_nulls`]).

use crate::evaluate::json::{null_reason, number};
use crate::evaluate::Evaluation;
use crate::linkage::{Branch, Placement, PointId};
use crate::model::Drive;
use crate::optimize::{Study, ACTIVE_TOLERANCE};
use crate::problem::Variable;
use serde_json::{json, Map, Value};

/// The version of the JSON contract, in every document's `schema_version`: "MAJOR.MINOR".
/// A MINOR step only adds keys (a reader of the earlier version keeps working); a MAJOR step
/// may rename or remove keys, or change what one holds.
pub const SCHEMA_VERSION: &str = "1.1";

/// The JSON object written to `design.json`.
///
/// Keys: `schema_version` ([`SCHEMA_VERSION`]); every key of
/// [`crate::evaluate::json::figures`] of the best design (the nominal one when there is no
/// search) with its `mechanism` ([`mechanism_json`]) and `poses` ([`poses_json`]); and
/// `design` (variable name -> value in file units: the search's variables, or every
/// mechanism key without a search), `objective` (number or null), `feasible`, `evaluations`
/// (1 without a search), `seed`, `optimizer` and `wall_time_s` (null without a search),
/// `active_constraints` (names of margins within [`ACTIVE_TOLERANCE`] of zero), `nominal`
/// (the nominal design's figures, mechanism and poses), with a `[sweep]`, `sweep` (the
/// reported design's loads at each operating point), with a `[synthesis]`, `synthesis`
/// ([`super::synthesis::json`]) and, with a `[tolerance]`, `tolerance` (the reported design's
/// manufacturing tolerance, [`crate::evaluate::tolerance::to_json`]).
pub fn design_json(study: &Study) -> Value {
    let best = study
        .search
        .as_ref()
        .map(|s| &s.best)
        .unwrap_or(&study.nominal);
    let mut object = figures(best, study);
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
        ("nominal", Value::Object(figures(&study.nominal, study))),
    ];
    insert_studies(&mut object, study);
    for (key, value) in extra {
        if value.is_null() && search.is_none() {
            crate::evaluate::json::null_reason(&mut object, key, "no design search");
        }
        object.insert(key.to_string(), value);
    }
    if let Some(synthesis) = &study.synthesis {
        object.insert("synthesis".into(), super::synthesis::json(synthesis));
    }
    if let Some(front) = search.and_then(|s| s.pareto.as_ref()) {
        object.insert("pareto".into(), pareto_json(study, front));
    }
    if let Some(tolerance) = &study.tolerance {
        object.insert(
            "tolerance".into(),
            crate::evaluate::tolerance::to_json(tolerance),
        );
    }
    object.insert("schema_version".into(), Value::from(SCHEMA_VERSION));
    let mut value = Value::Object(object);
    crate::evaluate::json::explain_nulls(&mut value);
    value
}

/// `pareto`: the reported front designs, best first objective first, each with its
/// `variables` (name -> value, file units), `objectives` (name, value, unit), `margins`
/// (name, margin, unit, satisfied), `feasible`, `refined`, `chosen` (the knee, the design the
/// rest of the document describes) and `best_of` (the objectives it is the front's best of).
fn pareto_json(study: &Study, front: &crate::optimize::front::ParetoFront) -> Value {
    let names: Vec<String> = study
        .problem
        .optimize
        .as_ref()
        .map(|o| o.variables.iter().map(|v| v.name.clone()).collect())
        .unwrap_or_default();
    let objective_name = |o: crate::problem::Objective| {
        serde_json::to_value(o)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default()
    };
    let designs: Vec<Value> = front
        .designs
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let variables: Map<String, Value> = names
                .iter()
                .zip(&d.variables)
                .map(|(n, v)| (n.clone(), number(*v)))
                .collect();
            let objectives: Vec<Value> = front
                .objectives
                .iter()
                .zip(&front.units)
                .zip(&d.objectives)
                .map(|((&o, unit), v)| json!({"name": objective_name(o), "value": number(*v), "unit": unit}))
                .collect();
            let margins = crate::evaluate::json::margins_json(&d.margins);
            let best_of: Vec<Value> = front
                .extremes
                .iter()
                .zip(&front.objectives)
                .filter(|(&e, _)| e == i)
                .map(|(_, &o)| Value::from(objective_name(o)))
                .collect();
            json!({
                "variables": variables,
                "objectives": objectives,
                "margins": margins,
                "feasible": d.feasible,
                "refined": d.refined,
                "chosen": i == front.chosen,
                "best_of": best_of,
            })
        })
        .collect();
    Value::Array(designs)
}

/// The study's work beyond the design, where the problem asks for it: `sweep`, `map`,
/// `unfold_sweeps` and the free flight's keys.
fn insert_studies(object: &mut Map<String, Value>, study: &Study) {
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
    crate::evaluate::free_flight::insert_json(object, study.flight.as_ref());
}

/// The JSON object `flapsynth analyze --json` prints: `schema_version`, the nominal design's
/// figures with its `mechanism` and `poses` (as in [`design_json`], without a search's keys),
/// and, where the problem asks for them, `sweep`, `map`, `unfold_sweeps` and the free
/// flight's keys.
pub fn analyze_json(study: &Study) -> Value {
    let mut object = figures(&study.nominal, study);
    insert_studies(&mut object, study);
    object.insert("schema_version".into(), Value::from(SCHEMA_VERSION));
    let mut value = Value::Object(object);
    crate::evaluate::json::explain_nulls(&mut value);
    value
}

/// A design's figures as a JSON object, with its whole mechanism and its poses.
fn figures(eval: &Evaluation, study: &Study) -> Map<String, Value> {
    let mut map = match eval.figures_json() {
        Value::Object(map) => map,
        _ => Map::new(),
    };
    let variables = study
        .problem
        .optimize
        .as_ref()
        .map_or(&[][..], |o| o.variables.as_slice());
    map.insert("mechanism".into(), mechanism_json(eval, variables));
    map.insert("poses".into(), poses_json(eval));
    map
}

/// The whole mechanism of a design, for any kind:
///
/// - `kind` (`"four_bar"`, ...) and `description` (the mechanism in a phrase);
/// - `dimensions`: every key a design variable may set, by key, as
///   `{ value, unit, design_variable }` in file units (`unit` as the key's suffix says it,
///   empty for a plain number), with `min` and `max` for each of `variables`;
/// - `facts`: what is not a number (the circuit, each branch), by snake-case name;
/// - `section`: the `[mechanism]` section that gives this design, as a problem file writes it
///   (a key left at its default is left out);
/// - `points`, in solving order: each point's name and `placement` with its data in mm and
///   deg: `fixed` (`x_mm`, `y_mm`), `crank` (`pivot`, `radius_mm`, `ratio`, `phase_deg`: the
///   pin is at `pivot + radius (cos, sin)(ratio * crank angle + phase)`), `dyad` (`first`,
///   `first_mm`, `second`, `second_mm`, `branch`: `left` or `right` of the line from `first`
///   to `second`), `rigid` (`origin`, `toward`, `along_mm` on the line from `origin` to
///   `toward` and `across_mm` to its left);
/// - `ground_pivots`: the fixed points (`name`, `x_mm`, `y_mm`);
/// - `links`: each rigid body's `name` and `points`; `gears`: meshed pairs of link names.
pub fn mechanism_json(eval: &Evaluation, variables: &[Variable]) -> Value {
    let spec = &eval.spec;
    let m = &eval.model.mechanism;
    let mm = |v: f64| number(v * 1e3);
    let mut dimensions = Map::new();
    for key in spec.parameter_keys() {
        let Some(value) = spec.parameter(&key) else {
            continue;
        };
        let mut entry = Map::new();
        entry.insert("value".into(), number(value));
        entry.insert("unit".into(), Value::from(super::markdown::unit_of(&key)));
        let variable = variables.iter().find(|v| v.name == key);
        entry.insert("design_variable".into(), Value::Bool(variable.is_some()));
        if let Some(v) = variable {
            entry.insert("min".into(), number(v.min));
            entry.insert("max".into(), number(v.max));
        }
        dimensions.insert(key, Value::Object(entry));
    }
    let facts: Map<String, Value> = eval
        .model
        .facts
        .iter()
        .map(|(name, value)| (name.replace(' ', "_"), Value::from(value.as_str())))
        .collect();
    let points: Vec<Value> = m
        .placements()
        .iter()
        .enumerate()
        .map(|(i, placement)| {
            let name = m.name(PointId(i));
            match placement {
                Placement::Fixed(at) => json!({
                    "name": name,
                    "placement": "fixed",
                    "x_mm": mm(at.x),
                    "y_mm": mm(at.y),
                }),
                Placement::Crank {
                    pivot,
                    radius,
                    ratio,
                    phase,
                } => json!({
                    "name": name,
                    "placement": "crank",
                    "pivot": m.name(*pivot),
                    "radius_mm": mm(*radius),
                    "ratio": number(*ratio),
                    "phase_deg": number(phase.to_degrees()),
                }),
                Placement::Dyad {
                    first,
                    first_length,
                    second,
                    second_length,
                    branch,
                } => json!({
                    "name": name,
                    "placement": "dyad",
                    "first": m.name(*first),
                    "first_mm": mm(*first_length),
                    "second": m.name(*second),
                    "second_mm": mm(*second_length),
                    "branch": match branch {
                        Branch::Left => "left",
                        Branch::Right => "right",
                    },
                }),
                Placement::Rigid {
                    origin,
                    toward,
                    along,
                    across,
                } => json!({
                    "name": name,
                    "placement": "rigid",
                    "origin": m.name(*origin),
                    "toward": m.name(*toward),
                    "along_mm": mm(*along),
                    "across_mm": mm(*across),
                }),
            }
        })
        .collect();
    let ground_pivots: Vec<Value> = m
        .placements()
        .iter()
        .enumerate()
        .filter_map(|(i, placement)| match placement {
            Placement::Fixed(at) => Some(json!({
                "name": m.name(PointId(i)),
                "x_mm": mm(at.x),
                "y_mm": mm(at.y),
            })),
            _ => None,
        })
        .collect();
    let links: Vec<Value> = m
        .links()
        .iter()
        .map(|l| {
            let names: Vec<&str> = l.points.iter().map(|&p| m.name(p)).collect();
            json!({ "name": l.name, "points": names })
        })
        .collect();
    let link_name = |i: usize| m.links().get(i).map_or("", |l| l.name.as_str());
    let gears: Vec<Value> = m
        .gears()
        .iter()
        .map(|&(a, b)| json!([link_name(a), link_name(b)]))
        .collect();
    let mut section = serde_json::to_value(spec).unwrap_or(Value::Null);
    drop_nulls(&mut section);
    let mut object = Map::new();
    object.insert("kind".into(), Value::from(spec.kind()));
    object.insert(
        "description".into(),
        Value::from(eval.model.description.as_str()),
    );
    object.insert("dimensions".into(), Value::Object(dimensions));
    object.insert("facts".into(), Value::Object(facts));
    if section.is_null() {
        null_reason(
            &mut object,
            "section",
            "the section could not be written as JSON",
        );
    }
    object.insert("section".into(), section);
    object.insert("points".into(), Value::Array(points));
    object.insert("ground_pivots".into(), Value::Array(ground_pivots));
    object.insert("links".into(), Value::Array(links));
    object.insert("gears".into(), Value::Array(gears));
    Value::Object(object)
}

/// Remove every null entry of every object in `value`: a key a section leaves at its default
/// serialises as null, and a problem file would leave it out.
fn drop_nulls(value: &mut Value) {
    match value {
        Value::Object(map) => {
            map.retain(|_, v| !v.is_null());
            map.values_mut().for_each(drop_nulls);
        }
        Value::Array(items) => items.iter_mut().for_each(drop_nulls),
        _ => {}
    }
}

/// Every point of a design at the samples of its cycle that the report's animation shows
/// ([`super::animation_samples`]: every sample, or every k-th, at most
/// [`super::animation::FRAMES`]): `samples_per_cycle`, `count` (how many poses), and for
/// each pose, in lists of `count` entries, `sample` (its index in the cycle), `phase_deg`
/// (`360 k / samples_per_cycle` of the cycle), `time_s` (from the cycle's start),
/// `crank_angle_deg` (the crank's own angle: the phase for a crank turning steadily, the
/// rocked angle of a rocking drive, the stroke of an integrated one), and `points`: by point
/// name, `x_mm` and `y_mm`.
pub fn poses_json(eval: &Evaluation) -> Value {
    let motion = &eval.motion;
    let m = &eval.model.mechanism;
    let picked = super::animation_samples(motion.steps());
    let degrees = |f: &dyn Fn(usize) -> f64| -> Vec<Value> {
        picked.iter().map(|&k| number(f(k).to_degrees())).collect()
    };
    let phase = degrees(&|k| motion.angle(k));
    let crank = degrees(&|k| crank_angle(eval, k));
    let time: Vec<Value> = picked.iter().map(|&k| number(motion.time(k))).collect();
    let points: Map<String, Value> = (0..m.point_count())
        .map(|i| {
            let along = |c: usize| -> Vec<Value> {
                picked
                    .iter()
                    .map(|&k| number(motion.positions(k)[i][c] * 1e3))
                    .collect()
            };
            (
                m.name(PointId(i)).to_string(),
                json!({ "x_mm": along(0), "y_mm": along(1) }),
            )
        })
        .collect();
    let mut object = Map::new();
    object.insert("samples_per_cycle".into(), json!(motion.steps()));
    object.insert("count".into(), json!(picked.len()));
    object.insert("sample".into(), json!(picked));
    object.insert("phase_deg".into(), Value::Array(phase));
    object.insert("time_s".into(), Value::Array(time));
    if crank.iter().any(Value::is_null) {
        null_reason(
            &mut object,
            "crank_angle_deg",
            "the integrated drive gave no stroke at this sample",
        );
    }
    object.insert("crank_angle_deg".into(), Value::Array(crank));
    object.insert("points".into(), Value::Object(points));
    Value::Object(object)
}

/// The crank's own angle at sample `k` of a design's cycle, rad: the crank angle the
/// linkage was placed at.
fn crank_angle(eval: &Evaluation, k: usize) -> f64 {
    let motion = &eval.motion;
    match &eval.model.drive {
        Drive::SteadyCrank => motion.angle(k),
        &Drive::Rocking { amplitude, offset } => offset + amplitude * motion.angle(k).sin(),
        Drive::SpringWing(_) => motion
            .integrated_cycle()
            .and_then(|c| c.stroke.get(k).copied())
            .unwrap_or(f64::NAN),
    }
}
