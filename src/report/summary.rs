//! The command line's summary of a design (`flapsynth analyze`): every figure of the nominal
//! design's table with its unit and the crank angle where it occurs, the synthesis when the
//! problem fits one, and every constraint with its margin.

use super::markdown::figure_cell;
use crate::analysis::figures::Group;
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
    let label = |f: &crate::analysis::Figure| {
        let unit = f.unit.symbol();
        let loop_name = match &f.group {
            Some(Group::Loop(name)) if !f.label.contains(name.as_str()) => format!(" ({name})"),
            _ => String::new(),
        };
        if unit.is_empty() {
            format!("{}{loop_name}", f.label)
        } else {
            format!("{}{loop_name} ({unit})", f.label)
        }
    };
    let rows: Vec<(String, String)> = e
        .figures()
        .iter()
        .filter(|f| !matches!(f.group, Some(Group::Breakdown(_))))
        .map(|f| {
            (
                label(f),
                figure_cell(f).replace(" at crank ", " at crank angle "),
            )
        })
        .collect();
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
