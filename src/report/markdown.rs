//! `report.md`: a study read as a design review, in one layout for every kind. The problem,
//! the outcome of a search, the design variables and dimensions (with the model's facts), the
//! points and links, the mobility count, every figure of the table for the nominal design
//! beside the optimum, the traced paths' shapes, the loads, every constraint margin, the
//! search's numbers and the plots; with the number and table-cell formatting they use.

use super::Shown;
use crate::analysis::figure_eight::{PathShape, Sense};
use crate::analysis::figures::{Figure, Group, Origin, Value};
use crate::constraints::Margin;
use crate::evaluate::Evaluation;
use crate::linkage::{Mechanism, Placement};
use crate::model::Unit;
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

/// The units of mechanism keys by suffix, the longer of two suffixes that end alike first.
pub const KEY_UNITS: [(&str, &str); 11] = [
    ("_mm2_per_s", "mm²/s"),
    ("_g_per_m2", "g/m²"),
    ("_g_per_m", "g/m"),
    ("_mm", "mm"),
    ("_deg", "deg"),
    ("_hz", "Hz"),
    ("_kg_m2", "kg m²"),
    ("_kg_m3", "kg/m³"),
    ("_nm_s_per_rad", "N m s/rad"),
    ("_nm_per_rad", "N m/rad"),
    ("_nm", "N m"),
];

/// The unit of a mechanism key, from its suffix ("" for a plain number).
pub fn unit_of(key: &str) -> &'static str {
    KEY_UNITS
        .iter()
        .find(|(suffix, _)| key.ends_with(suffix))
        .map_or("", |(_, unit)| unit)
}

/// The label of the constraint each margin of `eval` comes from, by margin name.
fn margin_labels(study: &Study, eval: &Evaluation) -> Vec<(String, String)> {
    study
        .problem
        .constraints
        .iter()
        .flat_map(|c| {
            c.margins(eval.figures(), &eval.analysis.traces)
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
    let model = &study.nominal.model;
    let sampling = match &model.drive {
        crate::model::Drive::SpringWing(wing) => format!(
            "its stroke integrated and sampled at {} phases of the torque's cycle at {} Hz",
            problem.analysis.steps,
            plain(wing.frequency_hz)
        ),
        crate::model::Drive::Rocking { .. } => format!(
            "its flap sampled at {} phases of a cycle at {} Hz",
            problem.analysis.steps,
            plain(model.cycle_frequency_hz(problem.analysis.frequency_hz))
        ),
        _ => format!(
            "sampled at {} crank angles per turn at {} Hz",
            problem.analysis.steps,
            plain(model.cycle_frequency_hz(problem.analysis.frequency_hz))
        ),
    };
    write!(
        paragraph,
        "The mechanism is {mechanism}, {sampling}, under {} constraint{}.",
        problem.constraints.len(),
        if problem.constraints.len() == 1 {
            ""
        } else {
            "s"
        },
    )?;
    match &problem.optimize {
        Some(spec) if spec.is_pareto() => write!(
            paragraph,
            " The search finds the Pareto front of {} objectives ({}), over {} design variable{}.",
            spec.objectives.len(),
            spec.objectives
                .iter()
                .map(|o| o.describe())
                .collect::<Vec<_>>()
                .join("; "),
            spec.variables.len(),
            if spec.variables.len() == 1 { "" } else { "s" },
        )?,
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
    let unit = study.problem.objective_unit(spec.objective);
    let active: Vec<String> = s
        .active_constraints()
        .iter()
        .map(|m| format!("`{}`", m.name))
        .collect();
    if let Some(front) = &s.pareto {
        let objectives: Vec<String> = front
            .objectives
            .iter()
            .map(|&o| {
                format!(
                    "{}: {} {u} at the nominal design, {} {u} at the reported design",
                    o.describe(),
                    num(study.nominal.objective(o), 3),
                    num(s.best.objective(o), 3),
                    u = o.unit()
                )
            })
            .collect();
        return writeln!(
            out,
            "Objectives, searched together for their Pareto front: {}. The reported design is \
             the {} knee of the front (see Pareto front). Active constraints: {}.\n",
            objectives.join("; "),
            if s.feasible { "feasible" } else { "infeasible" },
            if active.is_empty() {
                "none".to_string()
            } else {
                active.join(", ")
            },
        );
    }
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

/// The design variables (with a search) and the dimensions table: every mechanism key, then
/// the model's facts (the circuit, the branches).
fn design(out: &mut String, study: &Study) -> std::fmt::Result {
    let nominal = &study.nominal;
    let best = study.search.as_ref().map(|s| &s.best);
    let extra: Vec<(&str, Vec<String>)> = nominal
        .model
        .facts
        .iter()
        .map(|(name, _)| {
            let cells = std::iter::once(nominal)
                .chain(best)
                .map(|e| {
                    e.model
                        .facts
                        .iter()
                        .find(|(n, _)| n == name)
                        .map_or("n/a".to_string(), |(_, v)| cell(v))
                })
                .collect();
            (name.as_str(), cells)
        })
        .collect();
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
    for (name, values) in &extra {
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
    let per_design = study.problem.robust_factor();
    if per_design > 1.0 {
        writeln!(
            out,
            "| builds solved | {} ({} per design: the design and both sides of each toleranced \
             dimension's central difference, for its margins' robust spread) |",
            s.evaluations as f64 * per_design,
            per_design
        )?;
    }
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
        .map_or("", |o| study.problem.objective_unit(o.objective));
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

/// The text `write` writes (writing to a String cannot fail).
pub fn written(write: impl FnOnce(&mut String) -> std::fmt::Result) -> String {
    let mut out = String::new();
    let _ = write(&mut out);
    out
}

/// A closed path's shape: whether it is a figure-eight (judged as a `figure_eight` constraint
/// asking `asked` of its lobes judges it, [`super::summary::path_shape`]), its extent,
/// crossings and lobes.
pub fn path_shape(out: &mut String, shape: &PathShape, asked: Option<f64>) -> std::fmt::Result {
    let fraction = asked.unwrap_or(crate::analysis::figure_eight::MIN_LOBE_FRACTION);
    writeln!(
        out,
        "- figure-eight: **{}** ({})",
        if shape.figure_eight_margin(fraction) >= 0.0 {
            "yes"
        } else {
            "no"
        },
        super::summary::path_shape(shape, asked)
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
                match l.sense {
                    Sense::CounterClockwise => "counter-clockwise",
                    Sense::Clockwise => "clockwise",
                },
                num(l.centroid.x * 1e3, 3),
                num(l.centroid.y * 1e3, 3)
            )?;
        }
        writeln!(out)?;
    }
    Ok(())
}

/// The whole report of a study.
pub fn render(study: &Study, plots: &[(&str, &str)]) -> String {
    super::sources::with_sources(written(|out| write_report(out, study, plots)))
}

fn write_report(out: &mut String, study: &Study, plots_shown: &[(&str, &str)]) -> std::fmt::Result {
    let nominal = &study.nominal;
    let mechanism = format!(
        "{} (`{}`)",
        nominal.model.description,
        study.problem.mechanism.kind()
    );
    problem(out, study, &mechanism)?;
    outcome(out, study)?;
    super::pareto::section(out, study)?;
    design(out, study)?;
    super::synthesis::section(out, study)?;
    points_and_links(out, &nominal.model.mechanism)?;
    figures(out, study)?;
    paths(out, study)?;
    super::target_path::section(out, study)?;
    loads(out, study)?;
    super::map_section::section(out, study)?;
    super::unfolding_section::section(out, study)?;
    super::flight_section::section(out, study)?;
    constraints(out, study)?;
    super::tolerance::section(out, study)?;
    search(out, study)?;
    plots(out, plots_shown)
}

/// The designs a report shows: the nominal design, then the optimum with a search.
fn designs(study: &Study) -> Vec<&Evaluation> {
    std::iter::once(&study.nominal)
        .chain(study.search.as_ref().map(|s| &s.best))
        .collect()
}

/// The header of a table with one column per design.
fn table_header(out: &mut String, study: &Study, first: &str) -> std::fmt::Result {
    if study.search.is_some() {
        writeln!(out, "| {first} | nominal | optimum |")?;
        writeln!(out, "| --- | ---: | ---: |")
    } else {
        writeln!(out, "| {first} | value |")?;
        writeln!(out, "| --- | ---: |")
    }
}

/// How a point is placed, in words, mm and deg.
fn placement(m: &Mechanism, i: usize) -> String {
    let name = |p: crate::linkage::PointId| m.name(p).to_string();
    match *m.placement(crate::linkage::PointId(i)) {
        Placement::Fixed(at) => format!(
            "ground point at ({}, {}) mm",
            num(at.x * 1e3, 3),
            num(at.y * 1e3, 3)
        ),
        Placement::Crank {
            pivot,
            radius,
            ratio,
            phase,
        } => format!(
            "crank pin {} mm from {}, at {} × crank angle + {}°",
            num(radius * 1e3, 3),
            name(pivot),
            num(ratio, 3),
            num(phase.to_degrees(), 3)
        ),
        Placement::Dyad {
            first,
            first_length,
            second,
            second_length,
            branch,
        } => format!(
            "dyad: {} mm from {} and {} mm from {}, {} of {} -> {}",
            num(first_length * 1e3, 3),
            name(first),
            num(second_length * 1e3, 3),
            name(second),
            match branch {
                crate::linkage::Branch::Left => "left",
                crate::linkage::Branch::Right => "right",
            },
            name(first),
            name(second)
        ),
        Placement::Rigid {
            origin,
            toward,
            along,
            across,
        } => format!(
            "on the link of {} and {}: {} mm along {} -> {}, {} mm to its left",
            name(origin),
            name(toward),
            num(along * 1e3, 3),
            name(origin),
            name(toward),
            num(across * 1e3, 3)
        ),
    }
}

/// The nominal design's points in solving order, each with its placement, and its links and
/// gear meshes.
fn points_and_links(out: &mut String, m: &Mechanism) -> std::fmt::Result {
    writeln!(out, "## Points and links\n")?;
    writeln!(out, "Of the nominal design, in solving order.\n")?;
    writeln!(out, "| point | placed as |")?;
    writeln!(out, "| --- | --- |")?;
    for i in 0..m.point_count() {
        writeln!(
            out,
            "| {} | {} |",
            cell(&m.names()[i]),
            cell(&placement(m, i))
        )?;
    }
    writeln!(out, "\n| link | carries |")?;
    writeln!(out, "| --- | --- |")?;
    for l in m.links() {
        let points: Vec<&str> = l.points.iter().map(|&p| m.name(p)).collect();
        writeln!(out, "| {} | {} |", cell(&l.name), cell(&points.join(", ")))?;
    }
    for &(a, b) in m.gears() {
        writeln!(
            out,
            "| {} and {} | gear mesh |",
            cell(&m.links()[a].name),
            cell(&m.links()[b].name)
        )?;
    }
    writeln!(out)
}

/// A figure's value as a table cell: the number in its unit's precision with the crank angle
/// where it occurs, a name, or "n/a".
pub fn figure_cell(f: &Figure) -> String {
    let text = match (&f.value, f.unit) {
        (Value::Text(t), _) => cell(t),
        (Value::Missing(_), _) => return "n/a".into(),
        (Value::Number(_), Unit::Length) if f.key.as_ref() == "mirror_error" => {
            format!("{:.3e}", f.shown().unwrap_or(f64::NAN))
        }
        (Value::Number(_), unit) => num(f.shown().unwrap_or(f64::NAN), unit.decimals()),
    };
    match f.at.filter(|a| a.is_finite()) {
        Some(at) => format!("{text} at crank {}", deg(at)),
        None => text,
    }
}

/// A figure's label with its unit.
fn figure_label(f: &Figure) -> String {
    let unit = f.unit.symbol();
    let of = match &f.group {
        Some(Group::Breakdown(_)) => "&nbsp;&nbsp;",
        _ => "",
    };
    if unit.is_empty() {
        format!("{of}{}", cell(&f.label))
    } else {
        format!("{of}{} ({unit})", cell(&f.label))
    }
}

/// Rows of figures of the given origins, one cell per design, in the nominal design's order.
fn figure_rows(out: &mut String, designs: &[&Evaluation], origins: &[Origin]) -> std::fmt::Result {
    let Some(first) = designs.first() else {
        return Ok(());
    };
    for f in first
        .figures()
        .iter()
        .filter(|f| origins.contains(&f.origin))
    {
        let cells: Vec<String> = designs
            .iter()
            .map(|e| {
                e.figures()
                    .iter()
                    .find(|g| g.key == f.key && g.group == f.group)
                    .map_or("n/a".into(), figure_cell)
            })
            .collect();
        writeln!(out, "| {} | {} |", figure_label(f), cells.join(" | "))?;
    }
    Ok(())
}

/// The mobility count and every figure of the analysis.
fn figures(out: &mut String, study: &Study) -> std::fmt::Result {
    let nominal = &study.nominal;
    writeln!(out, "## Analysis figures\n")?;
    let counts = nominal.analysis.mobility;
    writeln!(
        out,
        "Mobility (Gruebler-Kutzbach): {} links, {} revolute joints and {} gear meshes give F = \
         3 ({} - 1) - 2 × {} - {} = **{}**.\n",
        counts.links,
        counts.full_joints,
        counts.half_joints,
        counts.links,
        counts.full_joints,
        counts.half_joints,
        counts.degrees_of_freedom()
    )?;
    for note in &nominal.model.notes {
        writeln!(out, "{note}\n")?;
    }
    table_header(out, study, "figure")?;
    figure_rows(out, &designs(study), &[Origin::Motion, Origin::Design])?;
    writeln!(out)
}

/// Each traced path's shape, of the design shown.
fn paths(out: &mut String, study: &Study) -> std::fmt::Result {
    let shown = study.search.as_ref().map_or(&study.nominal, |s| &s.best);
    let traced: Vec<_> = shown
        .analysis
        .traces
        .iter()
        .filter_map(|t| Some((t, t.shape.as_ref()?)))
        .collect();
    if traced.is_empty() {
        return Ok(());
    }
    writeln!(out, "## Traced paths\n")?;
    writeln!(
        out,
        "The path of each traced point over one cycle ({} samples) of the {} design, cut into \
         lobes at its self-crossings; a figure-eight has exactly one crossing and two lobes of \
         opposite senses.\n",
        shown.motion.steps(),
        if study.search.is_some() {
            "optimum"
        } else {
            "nominal"
        }
    )?;
    for (k, (t, shape)) in traced.into_iter().enumerate() {
        writeln!(out, "### Path of {}\n", cell(&t.name))?;
        let asked = super::summary::asked_fraction(&study.problem.constraints, k);
        path_shape(out, shape, asked)?;
    }
    writeln!(out, "![Traced paths](tip_path.svg)\n")
}

/// The loads section: where lift, thrust and aerodynamic power come from (by term, and by
/// panel), the crank torque and power with and without the spring, the motor; the nominal
/// design beside the optimum; the operating points. Nothing without loads.
fn loads(out: &mut String, study: &Study) -> std::fmt::Result {
    if study.nominal.loads.is_none() {
        return Ok(());
    }
    writeln!(out, "## Loads and power\n")?;
    let shown = study.search.as_ref().map_or(&study.nominal, |s| &s.best);
    let model = shown.loads.as_ref().map(|l| l.model);
    writeln!(
        out,
        "Loads of every wing over one cycle by the {}, driven by the design's own flap \
         motion; each term of the model separately (cycle means), then the crank torque by \
         virtual work (aerodynamic moment, wing inertia and gravity) and its power. Positive \
         power: the crank drives the wings; the mean of P counts perfect elastic storage, the \
         mean of max(P, 0) none.\n",
        model.map_or_else(|| "aerodynamic model".to_string(), |m| m.label())
    )?;
    table_header(out, study, "figure")?;
    figure_rows(out, &designs(study), &[Origin::Loads])?;
    writeln!(out)?;
    if let Some(loads) = &shown.loads {
        power_bound(out, loads)?;
    }
    writeln!(out, "![Lift and thrust](lift_thrust.svg)\n")?;
    if shown.loads.as_ref().is_some_and(|l| l.crank.is_some()) {
        writeln!(out, "![Crank torque](crank_torque.svg)\n")?;
    }
    if !study.sweep.is_empty() {
        writeln!(
            out,
            "### Operating points\n\nThe {} design's loads with one operating parameter \
             changed at a time, the others as in `[flight]` and `[analysis]`:\n",
            if study.search.is_some() {
                "optimum"
            } else {
                "nominal"
            }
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

/// The design's powers beside the least any wing of its span could fly on, and where the
/// difference goes: the aerodynamic terms, the drive.
fn power_bound(out: &mut String, loads: &crate::evaluate::Loads) -> std::fmt::Result {
    let ideal = loads.ideal;
    let bound = ideal.total();
    if bound.is_nan() || bound <= 0.0 {
        return Ok(());
    }
    let wings = loads.wings as f64;
    writeln!(out, "### Power against a first-principles bound\n")?;
    writeln!(
        out,
        "No wing of this span flies on less than the induced power of an ideal, elliptically \
         loaded lifting line (the momentum theory of a disc of the span's diameter, \
         2 W^2 / (rho pi b^2 U) in forward flight) plus the body drag times the speed. The \
         design's powers beside that bound:\n"
    )?;
    writeln!(out, "| power | W | times the bound |")?;
    writeln!(out, "| --- | ---: | ---: |")?;
    let mut row = |label: String, value: f64| {
        writeln!(
            out,
            "| {label} | {} | {} |",
            num(value, 3),
            num(value / bound, 2)
        )
    };
    row(
        format!("ideal induced power of the {} m span", num(ideal.span, 3)),
        ideal.induced,
    )?;
    row("body drag times flight speed".to_string(), ideal.parasite)?;
    row("**lower bound**".to_string(), bound)?;
    row(
        "mean aerodynamic power into the air, every wing".to_string(),
        wings * loads.aero.total.mean.power,
    )?;
    if let Some((_, positive)) = loads.mean_powers() {
        row("mean positive crank power".to_string(), positive)?;
    }
    if let Some(drive) = &loads.drive {
        row(
            "mean electrical power from the battery".to_string(),
            drive.mean_electrical_power_w,
        )?;
    }
    writeln!(out)?;
    write!(
        out,
        "The aerodynamic power by term, largest first: {}.",
        power_shares(loads)
    )?;
    write!(out, "{}", stall_sentence(loads))?;
    if let (Some(drive), Some((_, positive))) = (&loads.drive, loads.mean_powers()) {
        write!(
            out,
            " The drive turns {} W of electrical power into {} W of positive crank work \
             (efficiency {}): the rest heats the winding, the motor's no-load losses, the \
             gearbox and the battery, and the work the wings give back is not recovered.",
            num(drive.mean_electrical_power_w, 3),
            num(positive, 3),
            num(drive.drive_efficiency, 3)
        )?;
    }
    writeln!(out, "\n")
}

/// Each term's aerodynamic power with its share of the total, largest first:
/// "separated flow 7.062 W (58 %), circulation 4.152 W (34 %), ...".
pub fn power_shares(loads: &crate::evaluate::Loads) -> String {
    let total = loads.wings as f64 * loads.aero.total.mean.power;
    loads
        .power_by_term()
        .iter()
        .map(|(term, power)| {
            let share = if total.abs() > 0.0 {
                format!(" ({} %)", num(100.0 * power / total, 0))
            } else {
                String::new()
            };
            format!("{} {} W{share}", term.label(), num(*power, 3))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// " 23.6 % of the strip area and time is past stall." for a model with a stall criterion,
/// else nothing.
pub fn stall_sentence(loads: &crate::evaluate::Loads) -> String {
    loads.aero.stall.map_or(String::new(), |stall| {
        format!(
            " {} % of the strip area and time is past stall.",
            num(100.0 * stall.fraction(), 1)
        )
    })
}

/// The plots a report shows, in order: (file, caption).
pub fn plot_list(study: &Study, shown: &Shown) -> Vec<(&'static str, &'static str)> {
    let mut v = vec![("mechanism.svg", "Mechanism")];
    if study.search.is_some() {
        v.push(("mechanism_nominal.svg", "Nominal mechanism"));
    }
    if !shown.curves.angles.is_empty() {
        v.push(("flap_angle.svg", "Flap and joint angles"));
    }
    if !shown.curves.sizes.is_empty() {
        v.push(("shape.svg", "Span, areas and coordinates"));
    }
    if !shown.curves.loops.is_empty() {
        v.push(("transmission_angle.svg", "Transmission angle"));
    }
    v.push(("animation.svg", "Animation of one cycle"));
    if study.search.is_some() {
        v.push(("convergence.svg", "Convergence"));
    }
    if study.search.as_ref().is_some_and(|s| s.pareto.is_some()) {
        v.push(("pareto.svg", "Pareto front"));
    }
    v
}
