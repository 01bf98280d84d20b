//! The command line's summary of a design (`flapsynth analyze`): every figure of the nominal
//! design's table with its unit and the crank angle where it occurs, each traced path's shape
//! (whether it is a figure-eight, by the same margin as the `figure_eight` constraint), the
//! synthesis when the problem fits one, and every constraint with its margin.

use super::markdown::num;
use crate::analysis::figure_eight::{PathShape, Sense, MIN_LOBE_FRACTION};
use crate::analysis::figures::{Figure, Value};
use crate::constraints::Constraint;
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
    for (k, trace) in e.analysis.traces.iter().enumerate() {
        if let Some(shape) = &trace.shape {
            let asked = asked_fraction(&p.constraints, k);
            rows.push((format!("path of {}", trace.name), path_shape(shape, asked)));
        }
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

/// The lobe fraction a `figure_eight` constraint asks of the `k`-th traced path: the first
/// path is the one the constraint reads, so its verdict takes the constraint's fraction and the
/// two agree; `None` for other paths or without such a constraint.
pub fn asked_fraction(constraints: &[Constraint], k: usize) -> Option<f64> {
    if k != 0 {
        return None;
    }
    constraints.iter().find_map(|c| match c {
        Constraint::FigureEight { min_lobe_fraction } => Some(*min_lobe_fraction),
        _ => None,
    })
}

/// A traced path's shape in words: whether it is a figure-eight whose smaller lobe covers
/// `asked` of its bounding box (a `figure_eight` constraint's fraction), or
/// [`MIN_LOBE_FRACTION`] when `None`, by [`PathShape::figure_eight_margin`], the margin the
/// constraint reports; why not when not; and its crossings, lobes and extent.
pub fn path_shape(shape: &PathShape, asked: Option<f64>) -> String {
    let fraction = asked.unwrap_or(MIN_LOBE_FRACTION);
    let bbox = shape.width * shape.height;
    let share = if bbox > 0.0 {
        shape.opposite_area() / bbox
    } else {
        0.0
    };
    let crossings = match shape.crossings.len() {
        0 => "no crossing".to_string(),
        1 => "1 crossing".to_string(),
        n => format!("{n} crossings"),
    };
    let verdict = if shape.figure_eight_margin(fraction) >= 0.0 {
        format!(
            "a figure-eight: {crossings}, its smaller lobe {} of its box",
            percent(share)
        )
    } else if shape.crossings.len() != 1 {
        format!("not a figure-eight: {crossings}")
    } else if shape.lobes.len() == 2 && shape.lobes[0].sense == shape.lobes[1].sense {
        let sense = match shape.lobes[0].sense {
            Sense::CounterClockwise => "counter-clockwise",
            Sense::Clockwise => "clockwise",
        };
        format!("not a figure-eight: {crossings}, but both lobes run {sense}")
    } else {
        let wanted = match asked {
            Some(_) => "the figure_eight constraint asks",
            None => "a lobe needs to count",
        };
        format!(
            "not a figure-eight: {crossings}, but its smaller lobe covers {} of its box, under \
             the {} {wanted}",
            percent(share),
            percent(fraction)
        )
    };
    let lobes = match shape.lobes.len() {
        0 => "no lobe".to_string(),
        _ => {
            let areas: Vec<String> = shape.lobes.iter().map(|l| num(l.area * 1e6, 2)).collect();
            let noun = if areas.len() == 1 { "lobe" } else { "lobes" };
            format!("{noun} {} mm²", areas.join(", "))
        }
    };
    format!(
        "{verdict} ({lobes}; {} x {} mm)",
        num(shape.width * 1e3, 1),
        num(shape.height * 1e3, 1)
    )
}

/// A fraction as a percentage to three significant figures ("0.940 %", "12.3 %").
fn percent(fraction: f64) -> String {
    let value = 100.0 * fraction;
    if !value.is_finite() || value == 0.0 {
        return format!("{} %", num(value, 0));
    }
    let digits = (2 - value.abs().log10().floor() as i32).clamp(0, 12) as usize;
    format!("{} %", num(value, digits))
}
