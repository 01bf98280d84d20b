//! The `report.md` of a linkage written point by point: the problem, the points and links as
//! defined, the design variables and dimensions, the mobility count, the wing line's flap
//! figures, every loop's transmission extremes and closest approach to a toggle, the traced
//! paths' shapes, the constraint margins, the search and the plots (the shared sections are
//! in [`super::review`]).

use super::review::{self, deg, num};
use crate::evaluate::LinkageEvaluation;
use crate::optimize::Study;
use crate::problem::linkage::PointDefinition;
use crate::problem::MechanismSpec;
use std::fmt::Write;

/// Plots of the report's last section, in order: (file, caption).
pub fn plots(has_search: bool, has_wing: bool) -> Vec<(&'static str, &'static str)> {
    let mut plots = review::plot_list(has_search, ("flap_angle.svg", "Flap angle"));
    if !has_wing {
        plots.retain(|(file, _)| *file != "flap_angle.svg");
    }
    plots
}

/// The whole report of a linkage study.
pub fn render(
    study: &Study,
    nominal: &LinkageEvaluation,
    best: Option<&LinkageEvaluation>,
) -> String {
    review::written(|out| write_report(out, study, nominal, best))
}

/// How a point is placed, in words, file units.
fn placement(point: &PointDefinition) -> String {
    match point {
        PointDefinition::Fixed { x_mm, y_mm, .. } => {
            format!("ground point at ({}, {}) mm", num(*x_mm, 3), num(*y_mm, 3))
        }
        PointDefinition::Crank {
            pivot,
            radius_mm,
            phase_deg,
            ratio,
            ..
        } => format!(
            "crank pin {} mm from {pivot}, at {} × crank angle + {}°",
            num(*radius_mm, 3),
            num(*ratio, 3),
            num(*phase_deg, 3)
        ),
        PointDefinition::Dyad {
            first,
            first_mm,
            second,
            second_mm,
            branch,
            ..
        } => format!(
            "dyad: {} mm from {first} and {} mm from {second}, {} of {first} -> {second}",
            num(*first_mm, 3),
            num(*second_mm, 3),
            review::branch(*branch)
        ),
        PointDefinition::Rigid {
            origin,
            toward,
            along_mm,
            across_mm,
            ..
        } => format!(
            "on the link of {origin} and {toward}: {} mm along {origin} -> {toward}, {} mm to \
             its left",
            num(*along_mm, 3),
            num(*across_mm, 3)
        ),
    }
}

fn write_report(
    out: &mut String,
    study: &Study,
    nominal: &LinkageEvaluation,
    best: Option<&LinkageEvaluation>,
) -> std::fmt::Result {
    let search = study.search.as_ref();
    let m = &nominal.mechanism;
    let link_names: Vec<&str> = m.links().iter().map(|l| l.name.as_str()).collect();
    let mechanism = format!(
        "a linkage written point by point (`{}`: {} points; links {})",
        study.problem.mechanism.kind(),
        m.point_count(),
        link_names.join(", ")
    );
    review::problem(out, study, &mechanism)?;
    review::outcome(out, study)?;

    // The definition as written (the nominal design's).
    if let MechanismSpec::Linkage(spec) = &study.nominal.spec {
        writeln!(out, "## Points and links\n")?;
        writeln!(out, "| point | placed as |")?;
        writeln!(out, "| --- | --- |")?;
        for p in &spec.points {
            writeln!(
                out,
                "| {} | {} |",
                review::cell(p.name()),
                review::cell(&placement(p))
            )?;
        }
        writeln!(out, "\n| link | carries |")?;
        writeln!(out, "| --- | --- |")?;
        for l in &spec.links {
            writeln!(
                out,
                "| {} | {} |",
                review::cell(&l.name),
                review::cell(&l.points.join(", "))
            )?;
        }
        for g in &spec.gears {
            writeln!(out, "| {} and {} | gear mesh |", g.first, g.second)?;
        }
        writeln!(out)?;
    }
    review::design(out, study, &[])?;

    // ---- Figures
    let designs = review::designs(study, nominal, best);
    let per = |f: &dyn Fn(&LinkageEvaluation) -> String| -> Vec<String> {
        designs.iter().map(|(_, e)| f(e)).collect()
    };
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
    if designs.len() > 1 {
        writeln!(out, "| figure | nominal | optimum |")?;
        writeln!(out, "| --- | ---: | ---: |")?;
    } else {
        writeln!(out, "| figure | value |")?;
        writeln!(out, "| --- | ---: |")?;
    }
    let mut rows: Vec<(String, Vec<String>)> = Vec::new();
    if nominal.analysis.wing.is_some() {
        let wing = |f: &dyn Fn(&crate::analysis::linkage::WingFlap) -> String| {
            per(&|e| e.analysis.wing.as_ref().map_or("n/a".into(), f))
        };
        rows.push((
            "flap up (deg)".into(),
            wing(&|w| format!("{} at crank {}", deg(w.up.value), deg(w.up.angle))),
        ));
        rows.push((
            "flap down (deg)".into(),
            wing(&|w| format!("{} at crank {}", deg(w.down.value), deg(w.down.angle))),
        ));
        rows.push(("flap range (deg)".into(), wing(&|w| deg(w.range()))));
        rows.push((
            "downstroke share of the turn".into(),
            wing(&|w| num(w.downstroke_fraction, 4)),
        ));
        rows.push(("time ratio".into(), wing(&|w| num(w.time_ratio, 4))));
    }
    rows.extend(review::transmission_rows(
        &designs
            .iter()
            .map(|(_, e)| e.analysis.transmission.as_slice())
            .collect::<Vec<_>>(),
    ));
    for (name, cells) in rows {
        writeln!(out, "| {name} | {} |", cells.join(" | "))?;
    }
    writeln!(
        out,
        "\nCrank angles are in degrees, counter-clockwise. A toggle is a dyad whose two links \
         fall in line (transmission angle 0° or 180°); the clearance is how far the loop's \
         transmission angle stays from one.\n"
    )?;
    let shown = best.unwrap_or(nominal);
    for t in &shown.analysis.traces {
        writeln!(out, "### Path of {}\n", review::cell(&t.point))?;
        review::path_shape(out, &t.shape)?;
    }
    review::loads(out, study)?;
    review::constraints(out, study)?;
    review::search(out, study)?;
    review::plots(
        out,
        &plots(search.is_some(), nominal.analysis.wing.is_some()),
    )
}
