//! `report.md`: a study read as a design review. The problem, the design variables and where
//! they sit in their bounds, the analysis figures and every constraint margin for the nominal
//! design beside the optimum, the search's numbers, and the plots inline.

use super::fb;
use crate::constraints::Margin;
use crate::evaluate::Evaluation;
use crate::linkage::fourbar::Circuit;
use crate::optimize::{Study, ACTIVE_TOLERANCE};
use std::fmt::Write;

/// Plots of the report, in order: (file, caption). `nominal_mechanism` and `convergence` only
/// with a search.
pub fn plots(has_search: bool) -> Vec<(&'static str, &'static str)> {
    let mut v = vec![("mechanism.svg", "Mechanism")];
    if has_search {
        v.push(("mechanism_nominal.svg", "Nominal mechanism"));
    }
    v.push(("flap_angle.svg", "Flap angle"));
    v.push(("transmission_angle.svg", "Transmission angle"));
    if has_search {
        v.push(("convergence.svg", "Convergence"));
    }
    v
}

/// A number to `decimals` places; never "NaN" or "-0.000".
fn num(value: f64, decimals: usize) -> String {
    if !value.is_finite() {
        return "n/a".into();
    }
    let s = format!("{value:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// A number as short as it prints exactly ("4", "2.5").
fn plain(value: f64) -> String {
    if value.is_finite() {
        format!("{value}")
    } else {
        "n/a".into()
    }
}

fn deg(radians: f64) -> String {
    num(radians.to_degrees(), 3)
}

/// A margin in its unit's precision.
fn margin(value: f64, unit: &str) -> String {
    num(value, if unit == "ratio" { 4 } else { 3 })
}

/// Text safe inside a table cell.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace(['\n', '\r'], " ")
}

fn unit_of(key: &str) -> &'static str {
    if key.ends_with("_mm") {
        "mm"
    } else if key.ends_with("_deg") {
        "deg"
    } else {
        ""
    }
}

fn circuit(c: Circuit) -> &'static str {
    match c {
        Circuit::Open => "open",
        Circuit::Crossed => "crossed",
    }
}

/// The label of the constraint each margin of `eval` comes from, by margin name.
fn margin_labels(study: &Study, eval: &Evaluation) -> Vec<(String, String)> {
    study
        .problem
        .constraints
        .iter()
        .flat_map(|c| {
            c.margins(&eval.detail)
                .into_iter()
                .map(move |m| (m.name, c.label()))
        })
        .collect()
}

fn status(m: Option<&Margin>) -> &'static str {
    match m {
        None => "",
        Some(m) if !m.satisfied => "**VIOLATED**",
        Some(m) if m.is_active(ACTIVE_TOLERANCE) => "**active**",
        Some(_) => "satisfied",
    }
}

/// The whole report.
pub fn render(study: &Study) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = write_report(&mut out, study);
    out
}

fn write_report(out: &mut String, study: &Study) -> std::fmt::Result {
    let problem = &study.problem;
    let nominal = &study.nominal;
    let search = study.search.as_ref();
    let best = search.map(|s| &s.best);

    writeln!(out, "# Design review: {}\n", problem.name)?;

    // ---- Problem
    writeln!(out, "## Problem\n")?;
    let mut paragraph = String::new();
    let description = problem
        .description
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    if !description.is_empty() {
        paragraph.push_str(&description);
        if !description.ends_with('.') {
            paragraph.push('.');
        }
        paragraph.push(' ');
    }
    write!(
        paragraph,
        "The mechanism is a four-bar flapping linkage (`{}`, {} circuit), sampled at {} crank \
         angles per turn at {} Hz, under {} constraint{}.",
        problem.mechanism.kind(),
        circuit(fb(nominal).bar.circuit),
        problem.analysis.steps,
        plain(problem.analysis.frequency_hz),
        problem.constraints.len(),
        if problem.constraints.len() == 1 {
            ""
        } else {
            "s"
        },
    )?;
    match &problem.optimize {
        Some(spec) => write!(
            paragraph,
            " The search's objective is to {}, over {} design variable{}.",
            spec.objective.describe(),
            spec.variables.len(),
            if spec.variables.len() == 1 { "" } else { "s" },
        )?,
        None => {
            paragraph.push_str(" Only the nominal design is analysed; there is no design search.")
        }
    }
    if let Some(path) = &problem.path {
        write!(paragraph, " Problem file: `{}`.", path.display())?;
    }
    writeln!(out, "{paragraph}\n")?;

    // ---- Outcome
    if let (Some(s), Some(spec)) = (search, &problem.optimize) {
        writeln!(out, "## Outcome\n")?;
        if !s.feasible {
            writeln!(
                out,
                "> **No feasible design was found.** The design reported below violates at \
                 least one constraint (marked VIOLATED).\n"
            )?;
        }
        let active: Vec<String> = s
            .active_constraints()
            .iter()
            .map(|m| format!("`{}`", m.name))
            .collect();
        writeln!(
            out,
            "Objective, to {}: {} deg at the nominal design, {} deg at the {} optimum. \
             Active constraints: {}.\n",
            spec.objective.describe(),
            num(nominal.objective(spec.objective), 3),
            num(s.objective, 3),
            if s.feasible { "feasible" } else { "infeasible" },
            if active.is_empty() {
                "none".to_string()
            } else {
                active.join(", ")
            },
        )?;
    }

    // ---- Design
    match search {
        Some(s) => {
            writeln!(out, "## Design variables\n")?;
            writeln!(
                out,
                "| variable | unit | nominal | optimum | min | max | on a bound |"
            )?;
            writeln!(out, "| --- | --- | ---: | ---: | ---: | ---: | --- |")?;
            for v in &s.variables {
                let at_nominal = nominal
                    .spec
                    .parameter(&v.name)
                    .map_or("n/a".into(), |x| num(x, 3));
                writeln!(
                    out,
                    "| `{}` | {} | {} | {} | {} | {} | {} |",
                    cell(&v.name),
                    unit_of(&v.name),
                    at_nominal,
                    num(v.value, 3),
                    num(v.min, 3),
                    num(v.max, 3),
                    match v.at_bound {
                        Some(bound) => format!("**{bound}**"),
                        None => "no".into(),
                    },
                )?;
            }
            writeln!(out)?;
            writeln!(out, "## Dimensions\n")?;
            writeln!(out, "| key | unit | nominal | optimum |")?;
            writeln!(out, "| --- | --- | ---: | ---: |")?;
            for &key in nominal.spec.parameter_names() {
                let value =
                    |e: &Evaluation| e.spec.parameter(key).map_or("n/a".into(), |x| num(x, 3));
                writeln!(
                    out,
                    "| `{key}` | {} | {} | {} |",
                    unit_of(key),
                    value(nominal),
                    value(&s.best)
                )?;
            }
            writeln!(
                out,
                "| circuit | | {} | {} |\n",
                circuit(fb(nominal).bar.circuit),
                circuit(fb(&s.best).bar.circuit)
            )?;
        }
        None => {
            writeln!(out, "## Dimensions\n")?;
            writeln!(out, "| key | unit | value |")?;
            writeln!(out, "| --- | --- | ---: |")?;
            for &key in nominal.spec.parameter_names() {
                let value = nominal
                    .spec
                    .parameter(key)
                    .map_or("n/a".into(), |x| num(x, 3));
                writeln!(out, "| `{key}` | {} | {value} |", unit_of(key))?;
            }
            writeln!(
                out,
                "| circuit | | {} |\n",
                circuit(fb(nominal).bar.circuit)
            )?;
        }
    }

    // ---- Figures
    writeln!(out, "## Analysis figures\n")?;
    let designs: Vec<&Evaluation> = std::iter::once(nominal).chain(best).collect();
    if best.is_some() {
        writeln!(out, "| figure | nominal | optimum |")?;
        writeln!(out, "| --- | ---: | ---: |")?;
    } else {
        writeln!(out, "| figure | value |")?;
        writeln!(out, "| --- | ---: |")?;
    }
    type Row = (&'static str, fn(&Evaluation) -> String);
    let rows: [Row; 10] = [
        ("flap up (deg above horizontal)", |e| {
            format!(
                "{} at crank {}",
                deg(fb(e).analysis.flap_up.value),
                deg(fb(e).analysis.flap_up.angle)
            )
        }),
        ("flap down (deg below horizontal)", |e| {
            format!(
                "{} at crank {}",
                deg(fb(e).analysis.flap_down.value),
                deg(fb(e).analysis.flap_down.angle)
            )
        }),
        ("flap range (deg)", |e| deg(fb(e).analysis.flap_range)),
        ("transmission angle min (deg)", |e| {
            let t = &fb(e).analysis.transmission.min;
            format!("{} at crank {}", deg(t.value), deg(t.angle))
        }),
        ("transmission angle max (deg)", |e| {
            let t = &fb(e).analysis.transmission.max;
            format!("{} at crank {}", deg(t.value), deg(t.angle))
        }),
        ("time ratio (slower / faster stroke)", |e| {
            num(fb(e).analysis.time_ratio, 4)
        }),
        ("downstroke fraction (of a turn)", |e| {
            num(fb(e).analysis.downstroke_fraction, 4)
        }),
        ("Grashof class", |e| {
            fb(e).analysis.grashof.name().to_string()
        }),
        ("mobility (degrees of freedom)", |e| {
            e.figures().mobility().to_string()
        }),
        ("wing-spar length O4-T (mm)", |e| {
            num(fb(e).bar.wing_length * 1e3, 3)
        }),
    ];
    for (name, value) in rows {
        let cells: Vec<String> = designs.iter().map(|e| value(e)).collect();
        writeln!(out, "| {name} | {} |", cells.join(" | "))?;
    }
    writeln!(
        out,
        "\nCrank angles are in degrees, counter-clockwise from the ground line O2 -> O4.\n"
    )?;

    // ---- Constraints
    writeln!(out, "## Constraints\n")?;
    if nominal.margins.is_empty() {
        writeln!(out, "The problem has no constraints.\n")?;
    } else {
        writeln!(
            out,
            "Margins are signed: zero or more means satisfied; within {ACTIVE_TOLERANCE:e} of \
             zero the constraint is active.\n"
        )?;
        let labels = margin_labels(study, nominal);
        let label = |name: &str| {
            labels
                .iter()
                .find(|(n, _)| n == name)
                .map_or(String::new(), |(_, l)| cell(l))
        };
        match best {
            Some(b) => {
                writeln!(
                    out,
                    "| constraint | name | unit | nominal | status | optimum | status |"
                )?;
                writeln!(out, "| --- | --- | --- | ---: | --- | ---: | --- |")?;
                for m in &nominal.margins {
                    let at_best = b.margins.iter().find(|x| x.name == m.name);
                    writeln!(
                        out,
                        "| {} | `{}` | {} | {} | {} | {} | {} |",
                        label(&m.name),
                        cell(&m.name),
                        m.unit,
                        margin(m.margin, m.unit),
                        status(Some(m)),
                        at_best.map_or("n/a".into(), |x| margin(x.margin, x.unit)),
                        status(at_best),
                    )?;
                }
            }
            None => {
                writeln!(out, "| constraint | name | unit | margin | status |")?;
                writeln!(out, "| --- | --- | --- | ---: | --- |")?;
                for m in &nominal.margins {
                    writeln!(
                        out,
                        "| {} | `{}` | {} | {} | {} |",
                        label(&m.name),
                        cell(&m.name),
                        m.unit,
                        margin(m.margin, m.unit),
                        status(Some(m)),
                    )?;
                }
            }
        }
        writeln!(out)?;
        let violated: Vec<String> = designs
            .last()
            .map(|e| {
                e.margins
                    .iter()
                    .filter(|m| !m.satisfied)
                    .map(|m| format!("`{}`", m.name))
                    .collect()
            })
            .unwrap_or_default();
        if !violated.is_empty() {
            writeln!(
                out,
                "**Unsatisfied constraints of the {} design: {}.**\n",
                if best.is_some() {
                    "reported"
                } else {
                    "nominal"
                },
                violated.join(", ")
            )?;
        }
    }

    // ---- Search
    if let (Some(s), Some(spec)) = (search, &problem.optimize) {
        writeln!(out, "## Search\n")?;
        writeln!(out, "| | |")?;
        writeln!(out, "| --- | --- |")?;
        writeln!(out, "| optimiser | `{}` |", cell(&s.optimizer))?;
        let settings = match serde_json::to_value(&spec.optimizer) {
            Ok(serde_json::Value::Object(map)) => map
                .iter()
                .filter(|(k, _)| k.as_str() != "kind")
                .map(|(k, v)| format!("{k} = {v}"))
                .collect::<Vec<_>>()
                .join(", "),
            _ => String::new(),
        };
        if !settings.is_empty() {
            writeln!(out, "| settings | {} |", cell(&settings))?;
        }
        writeln!(out, "| seed | {} |", s.seed)?;
        writeln!(out, "| runs | {} |", s.runs)?;
        writeln!(out, "| evaluations | {} |", s.evaluations)?;
        writeln!(
            out,
            "| wall time | {} s |",
            num(s.wall_time.as_secs_f64(), 3)
        )?;
        writeln!(
            out,
            "| feasible | {} |",
            if s.feasible { "yes" } else { "**no**" }
        )?;
        writeln!(out, "| objective | {} deg |", num(s.objective, 3))?;
        writeln!(out)?;
    }

    // ---- Plots
    writeln!(out, "## Plots\n")?;
    for (file, caption) in plots(search.is_some()) {
        writeln!(out, "![{caption}]({file})\n")?;
    }
    Ok(())
}
