//! The sections every design review (`report.md`) shares, whatever the mechanism: the problem
//! paragraph, the outcome of a search, the design variables and dimensions tables, the
//! constraint margins of the nominal design beside the optimum, the search's numbers and the
//! plots; with the number and table-cell formatting they use. Each layout adds its own
//! mechanism sentence, extra dimension rows and figures.

use crate::constraints::Margin;
use crate::evaluate::Evaluation;
use crate::optimize::{Study, ACTIVE_TOLERANCE};
use std::fmt::Write;

/// A number to `decimals` places; never "NaN" or "-0.000".
pub fn num(value: f64, decimals: usize) -> String {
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
pub fn plain(value: f64) -> String {
    if value.is_finite() {
        format!("{value}")
    } else {
        "n/a".into()
    }
}

/// An angle given in radians, in degrees to three places.
pub fn deg(radians: f64) -> String {
    num(radians.to_degrees(), 3)
}

/// A margin in its unit's precision.
fn margin(value: f64, unit: &str) -> String {
    num(value, if unit == "ratio" { 4 } else { 3 })
}

/// Text safe inside a table cell.
pub fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace(['\n', '\r'], " ")
}

/// The unit of a mechanism key, from its suffix.
pub fn unit_of(key: &str) -> &'static str {
    if key.ends_with("_mm") {
        "mm"
    } else if key.ends_with("_deg") {
        "deg"
    } else {
        ""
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

/// The title and the problem paragraph: the description, "The mechanism is {mechanism},
/// sampled ...", the objective and the file.
pub fn problem(out: &mut String, study: &Study, mechanism: &str) -> std::fmt::Result {
    let problem = &study.problem;
    writeln!(out, "# Design review: {}\n", problem.name)?;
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
        "The mechanism is {mechanism}, sampled at {} crank angles per turn at {} Hz, under {} \
         constraint{}.",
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
    writeln!(out, "{paragraph}\n")
}

/// The outcome of a search (nothing without one).
pub fn outcome(out: &mut String, study: &Study) -> std::fmt::Result {
    let (Some(s), Some(spec)) = (&study.search, &study.problem.optimize) else {
        return Ok(());
    };
    writeln!(out, "## Outcome\n")?;
    if !s.feasible {
        writeln!(
            out,
            "> **No feasible design was found.** The design reported below violates at \
             least one constraint (marked VIOLATED).\n"
        )?;
    }
    let unit = spec.objective.unit();
    let active: Vec<String> = s
        .active_constraints()
        .iter()
        .map(|m| format!("`{}`", m.name))
        .collect();
    writeln!(
        out,
        "Objective, to {}: {} {unit} at the nominal design, {} {unit} at the {} optimum. \
         Active constraints: {}.\n",
        spec.objective.describe(),
        num(study.nominal.objective(spec.objective), 3),
        num(s.objective, 3),
        if s.feasible { "feasible" } else { "infeasible" },
        if active.is_empty() {
            "none".to_string()
        } else {
            active.join(", ")
        },
    )
}

/// The designs a report shows, each with its mechanism-specific part: the nominal design,
/// then the optimum when there was a search.
pub fn designs<'a, T>(
    study: &'a Study,
    nominal: &'a T,
    best: Option<&'a T>,
) -> Vec<(&'a Evaluation, &'a T)> {
    std::iter::once((&study.nominal, nominal))
        .chain(study.search.as_ref().map(|s| &s.best).zip(best))
        .collect()
}

/// A row of the dimensions table that is not a numeric key: its name and one cell per
/// design (nominal, then the optimum with a search).
pub type ExtraRow = (&'static str, Vec<String>);

/// The design variables (with a search) and the dimensions table: every mechanism key, then
/// `extra` rows.
pub fn design(out: &mut String, study: &Study, extra: &[ExtraRow]) -> std::fmt::Result {
    let nominal = &study.nominal;
    let cells = |cells: &[String]| cells.join(" | ");
    match &study.search {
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
            for key in nominal.spec.parameter_keys() {
                let key = key.as_str();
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
        }
        None => {
            writeln!(out, "## Dimensions\n")?;
            writeln!(out, "| key | unit | value |")?;
            writeln!(out, "| --- | --- | ---: |")?;
            for key in nominal.spec.parameter_keys() {
                let key = key.as_str();
                let value = nominal
                    .spec
                    .parameter(key)
                    .map_or("n/a".into(), |x| num(x, 3));
                writeln!(out, "| `{key}` | {} | {value} |", unit_of(key))?;
            }
        }
    }
    for (name, values) in extra {
        writeln!(out, "| {name} | | {} |", cells(values))?;
    }
    writeln!(out)
}

/// Every constraint margin of the nominal design and of the optimum, with the constraints
/// the reported design leaves unsatisfied.
pub fn constraints(out: &mut String, study: &Study) -> std::fmt::Result {
    let nominal = &study.nominal;
    let best = study.search.as_ref().map(|s| &s.best);
    writeln!(out, "## Constraints\n")?;
    if nominal.margins.is_empty() {
        return writeln!(out, "The problem has no constraints.\n");
    }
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
    let reported = best.unwrap_or(nominal);
    let violated: Vec<String> = reported
        .margins
        .iter()
        .filter(|m| !m.satisfied)
        .map(|m| format!("`{}`", m.name))
        .collect();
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
    Ok(())
}

/// The search's settings and numbers (nothing without a search).
pub fn search(out: &mut String, study: &Study) -> std::fmt::Result {
    let (Some(s), Some(spec)) = (&study.search, &study.problem.optimize) else {
        return Ok(());
    };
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
    let unit = study
        .problem
        .optimize
        .as_ref()
        .map_or("", |o| o.objective.unit());
    writeln!(out, "| objective | {} {unit} |", num(s.objective, 3))?;
    writeln!(out)
}

/// The plots inline: (file, caption) each.
pub fn plots(out: &mut String, plots: &[(&str, &str)]) -> std::fmt::Result {
    writeln!(out, "## Plots\n")?;
    for (file, caption) in plots {
        writeln!(out, "![{caption}]({file})\n")?;
    }
    Ok(())
}

/// Plots of a report's last section, in order: (file, caption). The mechanism, the nominal
/// mechanism (only with a search), `signals`, the transmission angle, the animation, and the
/// convergence (only with a search).
pub fn plot_list(
    has_search: bool,
    signals: (&'static str, &'static str),
) -> Vec<(&'static str, &'static str)> {
    let mut v = vec![("mechanism.svg", "Mechanism")];
    if has_search {
        v.push(("mechanism_nominal.svg", "Nominal mechanism"));
    }
    v.push(signals);
    v.push(("transmission_angle.svg", "Transmission angle"));
    v.push(("animation.svg", "Animation of one cycle"));
    if has_search {
        v.push(("convergence.svg", "Convergence"));
    }
    v
}

/// The name of a dyad's branch.
pub fn branch(b: crate::linkage::Branch) -> &'static str {
    match b {
        crate::linkage::Branch::Left => "left",
        crate::linkage::Branch::Right => "right",
    }
}

/// The text `write` writes (writing to a String cannot fail).
pub fn written(write: impl FnOnce(&mut String) -> std::fmt::Result) -> String {
    let mut out = String::new();
    let _ = write(&mut out);
    out
}

/// Rows of every loop's transmission extremes and closest approach to a toggle, one cell per
/// design (`loops[d]` are design d's loops, matched by dyad point).
pub fn transmission_rows(
    loops: &[&[crate::analysis::signals::LoopTransmission]],
) -> Vec<(String, Vec<String>)> {
    let Some(first) = loops.first() else {
        return Vec::new();
    };
    let mut rows = Vec::new();
    for t in first.iter() {
        let find = |d: &[crate::analysis::signals::LoopTransmission]| {
            d.iter().find(|x| x.point == t.point).cloned()
        };
        for which in ["min", "max", "toggle"] {
            let cells = loops
                .iter()
                .map(|d| {
                    find(d).map_or("n/a".into(), |x| {
                        let (value, angle) = match which {
                            "min" => (x.range.min.value, x.range.min.angle),
                            "max" => (x.range.max.value, x.range.max.angle),
                            _ => x.toggle_clearance(),
                        };
                        let text = format!("{} at crank {}", deg(value), deg(angle));
                        match which {
                            "toggle" if x.toggle().is_some() => format!("**toggle** {text}"),
                            _ => text,
                        }
                    })
                })
                .collect();
            let name = match which {
                "toggle" => format!("toggle clearance at {} (deg)", cell(&t.point)),
                _ => format!("transmission angle at {} {which} (deg)", cell(&t.point)),
            };
            rows.push((name, cells));
        }
    }
    rows
}

/// The sense of traversal of a lobe, in words.
pub fn sense(s: crate::analysis::figure_eight::Sense) -> &'static str {
    match s {
        crate::analysis::figure_eight::Sense::CounterClockwise => "counter-clockwise",
        crate::analysis::figure_eight::Sense::Clockwise => "clockwise",
    }
}

/// A closed path's shape: whether it is a figure-eight, its extent, crossings and lobes.
pub fn path_shape(
    out: &mut String,
    shape: &crate::analysis::figure_eight::PathShape,
) -> std::fmt::Result {
    writeln!(
        out,
        "- figure-eight: **{}**",
        if shape.is_figure_eight { "yes" } else { "no" }
    )?;
    writeln!(
        out,
        "- width × height: {} mm × {} mm",
        num(shape.width * 1e3, 2),
        num(shape.height * 1e3, 2)
    )?;
    if shape.crossings.is_empty() {
        writeln!(out, "- crossings: none")?;
    } else {
        writeln!(out, "- crossings: {}", shape.crossings.len())?;
    }
    writeln!(out, "- lobes: {}\n", shape.lobes.len())?;
    if !shape.crossings.is_empty() {
        writeln!(out, "| crossing | x (mm) | y (mm) |")?;
        writeln!(out, "| ---: | ---: | ---: |")?;
        for (k, c) in shape.crossings.iter().enumerate() {
            writeln!(
                out,
                "| {} | {} | {} |",
                k + 1,
                num(c.point.x * 1e3, 3),
                num(c.point.y * 1e3, 3)
            )?;
        }
        writeln!(out)?;
    }
    if !shape.lobes.is_empty() {
        writeln!(
            out,
            "| lobe | area (mm²) | sense | centroid x (mm) | centroid y (mm) |"
        )?;
        writeln!(out, "| ---: | ---: | --- | ---: | ---: |")?;
        for (k, l) in shape.lobes.iter().enumerate() {
            writeln!(
                out,
                "| {} | {} | {} | {} | {} |",
                k + 1,
                num(l.area * 1e6, 2),
                sense(l.sense),
                num(l.centroid.x * 1e3, 3),
                num(l.centroid.y * 1e3, 3)
            )?;
        }
        writeln!(out)?;
    }
    Ok(())
}

/// The loads section: where lift, thrust and aerodynamic power come from (by term), the crank
/// torque and power with and without the spring, the motor through the gear ratio; the
/// nominal design beside the optimum. Nothing without loads.
pub fn loads(out: &mut String, study: &Study) -> std::fmt::Result {
    let Some(nominal) = study.nominal.loads.as_ref() else {
        return Ok(());
    };
    let best = study.search.as_ref().and_then(|s| s.best.loads.as_ref());
    let designs: Vec<&crate::evaluate::Loads> = std::iter::once(nominal).chain(best).collect();
    writeln!(out, "## Loads and power\n")?;
    writeln!(
        out,
        "Quasi-steady blade-element loads of every wing over one cycle, driven by the linkage's \
         own flap motion; each term of the model separately (cycle means), then the crank \
         torque by virtual work (aerodynamic moment, wing inertia and gravity) and its power. \
         Positive power: the crank drives the wings; the mean of P counts perfect elastic \
         storage, the mean of max(P, 0) none.\n"
    )?;
    if designs.len() > 1 {
        writeln!(out, "| figure | nominal | optimum |")?;
        writeln!(out, "| --- | ---: | ---: |")?;
    } else {
        writeln!(out, "| figure | value |")?;
        writeln!(out, "| --- | ---: |")?;
    }
    let row = |out: &mut String,
               name: &str,
               f: &dyn Fn(&crate::evaluate::Loads) -> Option<f64>,
               decimals: usize| {
        let cells: Vec<String> = designs
            .iter()
            .map(|l| f(l).map_or("n/a".into(), |v| num(v, decimals)))
            .collect();
        writeln!(out, "| {name} | {} |", cells.join(" | "))
    };
    use crate::aero::Term;
    // The three model terms' share of a cycle-mean force, every wing together.
    let by_term = |out: &mut String, pick: fn(&crate::aero::CycleMeans) -> f64| {
        [
            (Term::Translational, "translational"),
            (Term::Rotational, "rotational"),
            (Term::AddedMass, "added mass"),
        ]
        .into_iter()
        .try_for_each(|(term, name)| {
            row(
                out,
                &format!("&nbsp;&nbsp;of which {name} (N)"),
                &|l| Some(l.wings as f64 * pick(&l.aero.term(term).mean)),
                3,
            )
        })
    };
    // A folding wing's panels' shares, every wing together.
    let by_panel = |out: &mut String, unit: &str, pick: fn(&crate::aero::CycleMeans) -> f64| {
        if nominal.panels.len() < 2 {
            return Ok(());
        }
        (0..nominal.panels.len()).try_for_each(|i| {
            row(
                out,
                &format!(
                    "&nbsp;&nbsp;of which {} ({unit})",
                    nominal.panels[i].name.replace('_', " ")
                ),
                &|l| {
                    l.panels
                        .get(i)
                        .map(|p| l.wings as f64 * pick(&p.aero.total.mean))
                },
                3,
            )
        })
    };
    row(out, "mean lift (N)", &|l| Some(l.mean_lift()), 3)?;
    by_term(out, |m| m.lift)?;
    by_panel(out, "N", |m| m.lift)?;
    row(out, "peak lift (N)", &|l| Some(l.peak_lift()), 3)?;
    row(out, "mean thrust (N)", &|l| Some(l.mean_thrust()), 3)?;
    by_term(out, |m| m.thrust)?;
    by_panel(out, "N", |m| m.thrust)?;
    row(
        out,
        "mean aerodynamic power (W)",
        &|l| Some(l.wings as f64 * l.aero.total.mean.power),
        3,
    )?;
    by_panel(out, "W", |m| m.power)?;
    row(
        out,
        "mean crank power (W)",
        &|l| l.mean_powers().map(|p| p.0),
        3,
    )?;
    row(
        out,
        "mean positive crank power (W)",
        &|l| l.mean_powers().map(|p| p.1),
        3,
    )?;
    row(out, "peak crank torque (N m)", &|l| l.peak_torque(), 4)?;
    row(
        out,
        "peak crank torque without the spring (N m)",
        &|l| {
            l.spring
                .as_ref()
                .and(l.crank.as_ref())
                .map(|c| c.peak_torque())
        },
        4,
    )?;
    row(
        out,
        "mean positive crank power without the spring (W)",
        &|l| {
            l.spring
                .as_ref()
                .and(l.crank.as_ref())
                .map(|c| c.mean_positive_power())
        },
        3,
    )?;
    row(
        out,
        "spring stiffness (N m/rad)",
        &|l| l.spring.as_ref().map(|s| s.stiffness),
        4,
    )?;
    row(
        out,
        "spring rest angle (deg)",
        &|l| l.spring.as_ref().map(|s| s.rest_angle.to_degrees()),
        3,
    )?;
    row(
        out,
        "flapping frequency (Hz)",
        &|l| Some(l.motion.frequency),
        3,
    )?;
    row(
        out,
        "motor speed (rpm)",
        &|l| {
            l.crank
                .as_ref()
                .map(|c| c.crank_speed * l.gear_ratio * 60.0 / std::f64::consts::TAU)
        },
        0,
    )?;
    row(
        out,
        "peak motor torque (N m)",
        &|l| l.peak_torque().map(|t| t / l.gear_ratio),
        5,
    )?;
    writeln!(out)?;
    let shown = best.unwrap_or(nominal);
    writeln!(out, "![Lift and thrust](lift_thrust.svg)\n")?;
    if shown.crank.is_some() {
        writeln!(out, "![Crank torque](crank_torque.svg)\n")?;
    }
    if !study.sweep.is_empty() {
        writeln!(
            out,
            "### Operating points\n\nThe {} design's loads with one operating parameter \
             changed at a time, the others as in `[flight]` and `[analysis]`:\n",
            if best.is_some() { "optimum" } else { "nominal" }
        )?;
        writeln!(
            out,
            "| parameter | value | mean lift (N) | peak lift (N) | mean thrust (N) |"
        )?;
        writeln!(out, "| --- | ---: | ---: | ---: | ---: |")?;
        for p in &study.sweep {
            writeln!(
                out,
                "| `{}` | {} | {} | {} | {} |",
                p.parameter,
                num(p.value, 2),
                num(p.mean_lift_N, 3),
                num(p.peak_lift_N, 3),
                num(p.mean_thrust_N, 3)
            )?;
        }
        writeln!(out)?;
    }
    Ok(())
}
