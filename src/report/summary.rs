//! The command line's summary of a design (`flapsynth analyze`): every figure of the nominal
//! design's table with its unit and the crank angle where it occurs, the synthesis when the
//! problem fits one, and every constraint with its margin.

use super::markdown::num;
use crate::analysis::figures::{Figure, Value};
use crate::model::Unit;
use crate::optimize::Study;
use std::fmt::Write;

/// A readable summary of the nominal design.
pub fn summary(study: &Study) -> String {
    let p = &study.problem;
    let e = &study.nominal;
    let mut s = String::new();
    let _ = writeln!(s, "{} ({})", p.name, p.mechanism.kind());
    if let Some(path) = &p.path {
        let _ = writeln!(s, "  file: {}", path.display());
    }
    s.push('\n');
    let label = |f: &Figure| {
        let unit = f.unit.symbol();
        if unit.is_empty() {
            f.label.to_string()
        } else {
            format!("{} ({unit})", f.label)
        }
    };
    let figures = e.figures();
    let mut rows: Vec<(String, String)> = figures
        .iter()
        .filter(|f| f.group.is_none() && !matches!(f.value, Value::Missing(_)))
        .map(|f| (label(f), cell(f)))
        .collect();
    // One line per loop, after the extremes over every loop.
    let mut at = rows.len();
    if let Some(k) = figures
        .iter()
        .filter(|f| f.group.is_none() && !matches!(f.value, Value::Missing(_)))
        .position(|f| f.key == "transmission_angle_max")
    {
        at = k + 1;
    }
    for name in figures.loops() {
        let deg = |q: &str| {
            figures
                .of_loop(name, q)
                .and_then(Figure::shown)
                .map_or("n/a".into(), |v| num(v, 2))
        };
        let class = figures
            .of_loop(name, "grashof")
            .map_or(String::new(), |g| match &g.value {
                Value::Text(t) => format!(", a {t} loop"),
                _ => String::new(),
            });
        rows.insert(
            at,
            (
                format!("transmission at {name} (deg)"),
                format!(
                    "{} to {} ({} from a toggle){class}",
                    deg("transmission_angle_min"),
                    deg("transmission_angle_max"),
                    deg("toggle_clearance")
                ),
            ),
        );
        at += 1;
    }
    let width = rows.iter().map(|r| r.0.chars().count()).max().unwrap_or(0);
    for (name, value) in rows {
        let _ = writeln!(s, "  {name:<width$}  {value}");
    }
    if let Some(outcome) = &study.synthesis {
        let l = &outcome.synthesis.lengths;
        let _ = writeln!(
            s,
            "  synthesised  {:.3} / {:.3} / {:.3} / {:.3} mm (crank / coupler / rocker / ground)",
            l.crank * 1e3,
            l.coupler * 1e3,
            l.rocker * 1e3,
            l.ground * 1e3
        );
        if let (Some(max), Some(rms)) = (
            outcome.max_structural_error(),
            outcome.rms_structural_error(),
        ) {
            let _ = writeln!(
                s,
                "  structural error  {:.4} deg at most, RMS {:.4} deg",
                max.to_degrees(),
                rms.to_degrees()
            );
        }
    }
    s.push('\n');
    if e.margins.is_empty() {
        s.push_str("constraints: none\n");
        return s;
    }
    let violated = e.margins.iter().filter(|c| !c.satisfied).count();
    let verdict = match violated {
        0 => "all satisfied".to_string(),
        n => format!("{n} violated"),
    };
    let _ = writeln!(s, "constraints ({verdict}):");
    let width = e.margins.iter().map(|c| c.name.len()).max().unwrap_or(0);
    for c in &e.margins {
        let _ = writeln!(
            s,
            "  {:<width$}  {:>12.4} {:<5}  {}",
            c.name,
            c.margin,
            c.unit,
            if c.satisfied { "OK" } else { "VIOLATED" },
        );
    }
    s
}

/// A figure's value for the terminal: angles and lengths to two places, ratios to four, with
/// the crank angle where it occurs to one.
fn cell(f: &Figure) -> String {
    let text = match &f.value {
        Value::Text(t) => t.clone(),
        Value::Missing(_) => return "n/a".into(),
        Value::Number(_) => {
            let decimals = match f.unit {
                Unit::Ratio => 4,
                Unit::Length if f.key.as_ref() == "mirror_error" => {
                    return format!("{:.2e}", f.shown().unwrap_or(f64::NAN))
                }
                Unit::Angle | Unit::Length | Unit::Area => f.unit.decimals().saturating_sub(1),
                Unit::Force | Unit::Power => 4,
                unit => unit.decimals(),
            };
            num(f.shown().unwrap_or(f64::NAN), decimals)
        }
    };
    match f.at.filter(|a| a.is_finite()) {
        Some(at) => format!("{text} at crank angle {:.1} deg", at.to_degrees()),
        None => text,
    }
}
