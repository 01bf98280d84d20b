//! The stable JSON of one design, read off its figure table: `mechanism` (an object holding
//! the `kind`; the documents, [`crate::report::json`], give the whole mechanism there and add
//! its poses), each figure of the design as a whole under its key and unit (`flap_up_deg`),
//! with `<key>_crank_angle_deg` where it occurs at a crank angle; each breakdown as an object
//! (`mean_lift_by_term_N`); every loop in `transmission_by_loop`; the traced paths' shapes
//! (`traces`, and the first as `figure_eight`); the point names (`points`) and each area's
//! outline; the constraint margins; with loads, every sample of the cycle (`cycle`). Keys are
//! added, never renamed or removed. Every number is finite; a figure the design does not give
//! is null, and every object with a null holds `null_reasons`, which says for each such key
//! why ([`explain_nulls`]).

use super::Evaluation;
use crate::analysis::figure_eight::{PathShape, Sense};
use crate::analysis::figures::{Figure, Group, Value as FigureValue};
use crate::analysis::TOGGLE_TOLERANCE;
use crate::model::Unit;
use serde_json::{json, Map, Value};

/// A number, or null when it is not finite.
pub fn number(value: f64) -> Value {
    serde_json::Number::from_f64(value).map_or(Value::Null, Value::Number)
}

/// The key, in every JSON object that has a null, of the object that maps each null key (or
/// key of a list holding nulls) to why it is null.
pub const NULL_REASONS: &str = "null_reasons";

/// Why a number is null when nothing more is known: it was not finite.
pub const NOT_FINITE: &str = "not a finite number";

/// Write `reason` in `object`'s `null_reasons` for `key`, unless one is there.
pub fn null_reason(object: &mut Map<String, Value>, key: &str, reason: &str) {
    let reasons = object
        .entry(NULL_REASONS)
        .or_insert_with(|| Value::Object(Map::new()));
    if let Value::Object(reasons) = reasons {
        reasons
            .entry(key.to_string())
            .or_insert_with(|| Value::from(reason));
    }
}

/// Give every null in `value` a reason: each object whose key holds a null, or a list with a
/// null in it, gets [`NOT_FINITE`] in its `null_reasons` for that key unless a reason is there
/// already. Lists inside lists are explained on the key of the outermost.
pub fn explain_nulls(value: &mut Value) {
    match value {
        Value::Object(map) => {
            let unexplained: Vec<String> = map
                .iter()
                .filter(|(k, v)| k.as_str() != NULL_REASONS && holds_null(v))
                .map(|(k, _)| k.clone())
                .filter(|k| {
                    map.get(NULL_REASONS)
                        .and_then(|r| r.get(k.as_str()))
                        .is_none()
                })
                .collect();
            for (k, v) in map.iter_mut() {
                if k != NULL_REASONS {
                    explain_nulls(v);
                }
            }
            for k in unexplained {
                null_reason(map, &k, NOT_FINITE);
            }
        }
        Value::Array(items) => items.iter_mut().for_each(explain_nulls),
        _ => {}
    }
}

/// Whether `value` is null, or a list with a null among its entries (or theirs).
fn holds_null(value: &Value) -> bool {
    match value {
        Value::Null => true,
        Value::Array(items) => items
            .iter()
            .any(|v| v.is_null() || (v.is_array() && holds_null(v))),
        _ => false,
    }
}

/// Why a figure is null in the JSON, or `None` when it is not.
fn why_null(figure: &Figure) -> Option<String> {
    match &figure.value {
        FigureValue::Missing(Some(hint)) => Some(format!("not given: it needs {hint}")),
        FigureValue::Missing(None) => Some("not given by this design".into()),
        FigureValue::Number(v) if !v.is_finite() => Some(NOT_FINITE.into()),
        _ => None,
    }
}

/// A figure's value as JSON, in the unit it is shown in.
fn value(figure: &Figure) -> Value {
    match &figure.value {
        FigureValue::Number(v) if figure.unit == Unit::Count && v.is_finite() => {
            json!(*v as i64)
        }
        FigureValue::Number(v) => number(figure.unit.shown(*v)),
        FigureValue::Text(t) => Value::from(t.clone()),
        FigureValue::Missing(_) => Value::Null,
    }
}

/// The `target_path` object of a design: the traced point, the match mode, the targets and
/// what they were matched to (mm), the crank angles of a positional match (deg), each target's
/// error (mm), their RMS and largest, the order's turns or the shape error, and the
/// independent check.
pub fn target_json(m: &crate::analysis::path_match::PathMatch) -> Value {
    use crate::analysis::path_match::{Check, MatchMode};
    let mm = |v: &[crate::linkage::Vec2]| -> Value {
        v.iter()
            .map(|p| json!([number(p.x * 1e3), number(p.y * 1e3)]))
            .collect()
    };
    let mut object = Map::new();
    object.insert("point".into(), Value::from(m.name.clone()));
    let (mode, harmonics) = match m.mode {
        MatchMode::Position => ("position", None),
        MatchMode::Shape { harmonics } => ("shape", Some(harmonics)),
    };
    object.insert("match".into(), Value::from(mode));
    if let Some(h) = harmonics {
        object.insert("harmonics".into(), json!(h));
    }
    object.insert("ordered".into(), Value::Bool(m.ordered));
    object.insert("targets_mm".into(), mm(&m.targets));
    object.insert("matched_mm".into(), mm(&m.matched));
    if m.mode == MatchMode::Position {
        object.insert(
            "matched_crank_angle_deg".into(),
            m.angles.iter().map(|a| number(a.to_degrees())).collect(),
        );
    }
    object.insert(
        "errors_mm".into(),
        m.errors.iter().map(|e| number(e * 1e3)).collect(),
    );
    if !m.errors.is_empty() {
        object.insert("rms_mm".into(), number(m.rms() * 1e3));
        object.insert("max_mm".into(), number(m.max().0 * 1e3));
    }
    if let Some(turns) = m.turns {
        object.insert("order_turns".into(), json!(turns));
    }
    if let Some(e) = m.shape_error {
        object.insert("shape_error".into(), number(e));
    }
    match &m.check {
        Some(Check::DensePolyline {
            samples,
            rms,
            max,
            largest_difference,
        }) => {
            object.insert(
                "check".into(),
                json!({
                    "kind": "dense_polyline",
                    "samples": samples,
                    "rms_mm": number(rms * 1e3),
                    "max_mm": number(max * 1e3),
                    "largest_difference_mm": number(largest_difference * 1e3),
                }),
            );
        }
        Some(Check::Procrustes {
            rms,
            max,
            scale,
            rotation,
            ..
        }) => {
            object.insert(
                "check".into(),
                json!({
                    "kind": "procrustes",
                    "rms_mm": number(rms * 1e3),
                    "max_mm": number(max * 1e3),
                    "scale": number(*scale),
                    "rotation_deg": number(rotation.to_degrees()),
                }),
            );
        }
        None => {}
    }
    Value::Object(object)
}

/// The JSON object of one design.
pub fn figures(e: &Evaluation) -> Value {
    let mut object = Map::new();
    let figures = &e.analysis.figures;
    object.insert("mechanism".into(), json!({ "kind": e.spec.kind() }));
    for f in figures.iter().filter(|f| f.group.is_none()) {
        let key = format!("{}{}", f.key, f.unit.suffix());
        object.insert(key.clone(), value(f));
        let why = why_null(f);
        if let Some(why) = &why {
            null_reason(&mut object, &key, why);
        }
        if let Some(at) = f.at {
            let at_key = format!("{}_crank_angle_deg", f.key);
            object.insert(at_key.clone(), number(at.to_degrees()));
            if let (false, Some(why)) = (at.is_finite(), &why) {
                null_reason(&mut object, &at_key, why);
            }
        }
    }
    for f in figures.iter() {
        if let Some(Group::Breakdown(name)) = &f.group {
            let entry = object
                .entry(format!("{name}{}", f.unit.suffix()))
                .or_insert_with(|| Value::Object(Map::new()));
            if let Value::Object(map) = entry {
                map.insert(f.key.to_string(), value(f));
                if let Some(why) = why_null(f) {
                    null_reason(map, &f.key, &why);
                }
            }
        }
    }
    let loops: Vec<Value> = figures
        .loops()
        .into_iter()
        .map(|name| {
            let deg = |q: &str| {
                figures
                    .of_loop(name, q)
                    .and_then(Figure::si)
                    .map_or(Value::Null, |v| number(v.to_degrees()))
            };
            let toggle = figures.of_loop(name, "toggle_clearance");
            let mut entry = json!({
                "point": name,
                "min_deg": deg("transmission_angle_min"),
                "max_deg": deg("transmission_angle_max"),
                "toggle_clearance_deg": deg("toggle_clearance"),
                "toggle_crank_angle_deg": toggle
                    .and_then(|t| t.at)
                    .map_or(Value::Null, |a| number(a.to_degrees())),
                "toggle": toggle
                    .and_then(Figure::si)
                    .is_some_and(|c| c <= TOGGLE_TOLERANCE),
            });
            if let (Some(grashof), Value::Object(map)) =
                (figures.of_loop(name, "grashof"), &mut entry)
            {
                map.insert("grashof".into(), value(grashof));
            }
            entry
        })
        .collect();
    object.insert("transmission_by_loop".into(), Value::Array(loops));
    let shapes: Vec<Value> = e
        .analysis
        .traces
        .iter()
        .filter_map(|t| {
            let shape = t.shape.as_ref()?;
            Some(json!({ "point": t.name, "figure_eight": shape_json(shape) }))
        })
        .collect();
    if let Some(first) = e.analysis.traces.first().and_then(|t| t.shape.as_ref()) {
        object.insert("figure_eight".into(), shape_json(first));
    }
    object.insert("traces".into(), Value::Array(shapes));
    if let Some(m) = &e.analysis.target {
        object.insert("target_path".into(), target_json(m));
    }
    let m = &e.model.mechanism;
    object.insert("points".into(), json!(m.names()));
    for area in &e.model.outputs.areas {
        let names: Vec<&str> = area.outline.iter().map(|&p| m.name(p)).collect();
        object.insert(area.outline_key.clone(), json!(names));
    }
    object.insert("constraints".into(), margins_json(&e.margins));
    if let Some(loads) = &e.loads {
        let mut cycle = loads.cycle_json();
        if let Value::Object(map) = &mut cycle {
            if map.get("crank_torque_Nm").is_some_and(Value::is_null) {
                null_reason(
                    map,
                    "crank_torque_Nm",
                    "no crank drives the wings (a prescribed beat)",
                );
            }
        }
        object.insert("cycle".into(), cycle);
    }
    let mut value = Value::Object(object);
    explain_nulls(&mut value);
    value
}

/// A closed path's shape: whether it is a figure-eight, its crossings (mm), each lobe's area
/// (mm²) and sense, its extent (mm).
pub fn shape_json(p: &PathShape) -> Value {
    json!({
        "is_figure_eight": p.is_figure_eight,
        "crossings": p
            .crossings
            .iter()
            .map(|c| json!([number(c.point.x * 1e3), number(c.point.y * 1e3)]))
            .collect::<Vec<_>>(),
        "lobe_areas_mm2": p.lobes.iter().map(|l| number(l.area * 1e6)).collect::<Vec<_>>(),
        "lobe_senses": p
            .lobes
            .iter()
            .map(|l| match l.sense {
                Sense::CounterClockwise => "counter_clockwise",
                Sense::Clockwise => "clockwise",
            })
            .collect::<Vec<_>>(),
        "width_mm": number(p.width * 1e3),
        "height_mm": number(p.height * 1e3),
    })
}

/// Margins as JSON: each one's name, value (finite or null), unit and whether it holds.
pub fn margins_json(margins: &[crate::constraints::Margin]) -> Value {
    margins
        .iter()
        .map(|m| {
            json!({
                "name": m.name,
                "margin": number(m.margin),
                "unit": m.unit,
                "satisfied": m.satisfied,
            })
        })
        .collect()
}
