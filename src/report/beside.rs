//! Two problems' answers side by side (`flapsynth beside`): typically one flight under two
//! aerodynamic models. Each study's reported design (its search's answer, or its nominal
//! design) with its headline figures, its lift, thrust and power term by term, each set
//! against the flight's first-principles lower bound, and what the difference is made of.

use super::markdown::num;
use super::File;
use crate::analysis::figures::{Figure, Figures, Group, Value};
use crate::evaluate::Evaluation;
use crate::optimize::Study;
use std::fmt::Write;

/// The folder the two problems `a` and `b` are written to: `<a>_beside_<b>`.
pub fn folder_name_of(a: &str, b: &str) -> String {
    format!("{a}_beside_{b}")
}

/// The files of the comparison: `beside.md` and its page, `report.html`.
pub fn render(a: &Study, b: &Study) -> Vec<File> {
    let mut files = vec![("beside.md", super::sources::with_sources(markdown(a, b)))];
    files.push(super::html::file(&files, "beside.md"));
    files
}

/// The headline figures, in order, by key.
const HEADLINE: [&str; 16] = [
    "aero_model",
    "flapping_frequency",
    "flap_range",
    "mean_lift",
    "mean_thrust",
    "mean_aero_power",
    "mean_positive_crank_power",
    "peak_crank_torque",
    "peak_motor_torque",
    "stalled_fraction",
    "mean_electrical_power",
    "peak_motor_current",
    "rms_motor_current",
    "drive_efficiency",
    "endurance",
    "lower_bound_power",
];

/// The reported design of a study.
fn reported(study: &Study) -> &Evaluation {
    study.search.as_ref().map_or(&study.nominal, |s| &s.best)
}

/// A figure's value as the reports show it.
fn shown(figure: Option<&Figure>) -> String {
    match figure.map(|f| (&f.value, f)) {
        Some((Value::Number(_), f)) => num(f.shown().unwrap_or(f64::NAN), f.unit.decimals()),
        Some((Value::Text(t), _)) => format!("`{t}`"),
        _ => "n/a".to_string(),
    }
}

/// The label of a figure with its unit (a named figure's label without the name it gives).
fn label(figure: &Figure) -> String {
    let symbol = figure.unit.symbol();
    match figure.value {
        Value::Text(_) => figure
            .label
            .split(':')
            .next()
            .unwrap_or_default()
            .to_string(),
        _ if symbol.is_empty() => figure.label.to_string(),
        _ => format!("{} ({symbol})", figure.label),
    }
}

/// The term a breakdown figure is of ("mean lift, of which circulation": "circulation").
fn term_of(figure: &Figure) -> String {
    let label: &str = figure.label.as_ref();
    label
        .split_once("of which ")
        .map_or(label, |(_, term)| term)
        .to_string()
}

/// The figures of one breakdown group (`mean_lift_by_term`, ...) of a design.
fn group<'a>(figures: &'a Figures, name: &str) -> Vec<&'a Figure> {
    figures
        .iter()
        .filter(|f| matches!(&f.group, Some(Group::Breakdown(g)) if g == name))
        .collect()
}

/// `beside.md`.
pub fn markdown(a: &Study, b: &Study) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = write_markdown(&mut out, a, b);
    out
}

fn write_markdown(out: &mut String, a: &Study, b: &Study) -> std::fmt::Result {
    let (name_a, name_b) = (&a.problem.name, &b.problem.name);
    let (ea, eb) = (reported(a), reported(b));
    let (fa, fb) = (&ea.analysis.figures, &eb.analysis.figures);
    writeln!(out, "# `{name_a}` beside `{name_b}`\n")?;
    for (name, study) in [(name_a, a), (name_b, b)] {
        let what = match (&study.search, &study.problem.optimize) {
            (Some(s), Some(spec)) => format!(
                "the answer of its search, {} design: to {}, {} {}",
                if s.feasible {
                    "a feasible"
                } else {
                    "an infeasible"
                },
                spec.objective.describe(),
                num(s.objective, 3),
                study.problem.objective_unit(spec.objective)
            ),
            _ => "its nominal design".to_string(),
        };
        writeln!(out, "- `{name}`: {what}.")?;
    }
    writeln!(out)?;

    writeln!(out, "## The answers\n")?;
    writeln!(out, "| figure | `{name_a}` | `{name_b}` |")?;
    writeln!(out, "| --- | ---: | ---: |")?;
    for key in HEADLINE {
        let (x, y) = (fa.by_key(key), fb.by_key(key));
        if let Some(f) = x.or(y) {
            writeln!(out, "| {} | {} | {} |", label(f), shown(x), shown(y))?;
        }
    }
    let ratio = |e: &Evaluation| {
        let loads = e.loads.as_ref()?;
        let bound = loads.ideal.total();
        let (_, positive) = loads.mean_powers()?;
        (bound > 0.0).then(|| positive / bound)
    };
    writeln!(
        out,
        "| positive crank power over the lower bound | {} | {} |\n",
        ratio(ea).map_or("n/a".into(), |r| num(r, 2)),
        ratio(eb).map_or("n/a".into(), |r| num(r, 2))
    )?;

    writeln!(out, "## Term by term\n")?;
    writeln!(
        out,
        "Each model's terms, every wing together (cycle means); a term the other model does \
         not have is n/a there.\n"
    )?;
    for (title, name) in [
        ("Mean lift (N)", "mean_lift_by_term"),
        ("Mean thrust (N)", "mean_thrust_by_term"),
        ("Mean aerodynamic power (W)", "mean_aero_power_by_term"),
    ] {
        let (ga, gb) = (group(fa, name), group(fb, name));
        writeln!(out, "| {title} | `{name_a}` | `{name_b}` |")?;
        writeln!(out, "| --- | ---: | ---: |")?;
        let mut keys: Vec<&str> = ga.iter().map(|f| f.key.as_ref()).collect();
        keys.extend(
            gb.iter()
                .map(|f| f.key.as_ref())
                .filter(|k| !ga.iter().any(|f| f.key.as_ref() == *k)),
        );
        for key in keys {
            let x = ga.iter().find(|f| f.key.as_ref() == key).copied();
            let y = gb.iter().find(|f| f.key.as_ref() == key).copied();
            let term = x.or(y).map(term_of).unwrap_or_default();
            writeln!(out, "| {term} | {} | {} |", shown(x), shown(y))?;
        }
        writeln!(out)?;
    }

    writeln!(out, "## What the difference is made of\n")?;
    for (name, e, other) in [(name_a, ea, b), (name_b, eb, a)] {
        let Some(loads) = &e.loads else {
            writeln!(out, "- `{name}` has no loads.")?;
            continue;
        };
        let aero = loads.wings as f64 * loads.aero.total.mean.power;
        write!(
            out,
            "- `{name}` ({}): {} W into the air against a lower bound of {} W (ideal induced \
             power {} W of the {} m span, body drag times speed {} W); by term, {}.",
            loads.model.label(),
            num(aero, 3),
            num(loads.ideal.total(), 3),
            num(loads.ideal.induced, 3),
            num(loads.ideal.span, 3),
            num(loads.ideal.parasite, 3),
            super::markdown::power_shares(loads)
        )?;
        write!(out, "{}", super::markdown::stall_sentence(loads))?;
        if let Some(drive) = &loads.drive {
            write!(
                out,
                " The drive draws {} W from the battery (peak motor current {} A of the \
                 motor's {} A).",
                num(drive.mean_electrical_power_w, 3),
                num(drive.peak_motor_current_a, 2),
                num(drive.motor_peak_current_limit_a, 2)
            )?;
        } else if let (Some(train), Some(torque), Some(crank)) =
            (drive_train_of(other), loads.torque(), &loads.crank)
        {
            // The other problem's drive train on this design's crank torque.
            if let Ok(cycle) = train.run(torque, crank.crank_speed) {
                write!(
                    out,
                    " Driven by `{}`'s motor, gearbox and battery it would need a peak motor \
                     current of {} A (the motor's {} A) and {} W from the battery.",
                    other.problem.name,
                    num(cycle.peak_motor_current_a, 2),
                    num(cycle.motor_peak_current_limit_a, 2),
                    num(cycle.mean_electrical_power_w, 3)
                )?;
            }
        }
        writeln!(out)?;
    }
    writeln!(out)
}

/// The drive train a study's problem describes, if any.
fn drive_train_of(study: &Study) -> Option<crate::dynamics::drive_train::DriveTrain> {
    study.problem.loads.as_ref()?.drive_train
}
