//! The folding wing's `report.md`: the design review of a fold-wing study. The problem, the
//! design variables and dimensions (every fold-wing key, the anchor and the branches), the
//! flap, fold, stroke and per-loop transmission figures for the nominal design beside the
//! optimum, the figure-eight analysis of the wing-tip path, the constraint margins, the
//! search and the plots (the shared sections are in [`super::review`]).

use super::review::{self, deg, num};
use crate::analysis::figure_eight::PathShape;
use crate::evaluate::FoldWingEvaluation;
use crate::linkage::fold_wing::FoldAnchor;
use crate::optimize::Study;
use std::fmt::Write;

/// Plots of the report's last section, in order: (file, caption). The nominal mechanism and
/// the convergence only with a search; the wing-tip path is shown in the figure-eight
/// section.
pub fn plots(has_search: bool) -> Vec<(&'static str, &'static str)> {
    review::plot_list(has_search, ("flap_fold.svg", "Flap and fold angles"))
}

fn anchor(a: &FoldAnchor) -> String {
    match *a {
        FoldAnchor::Ground { distance, angle } => format!(
            "ground ({} mm from D at {}°)",
            num(distance * 1e3, 3),
            deg(angle)
        ),
        FoldAnchor::Coupler { along, across } => format!(
            "coupler ({} mm along A -> C, {} mm across)",
            num(along * 1e3, 3),
            num(across * 1e3, 3)
        ),
    }
}

/// The whole report of a folding-wing study: `nominal` is the folding-wing part of the
/// nominal design, `best` that of the optimum (with a search).
pub fn render(
    study: &Study,
    nominal: &FoldWingEvaluation,
    best: Option<&FoldWingEvaluation>,
) -> String {
    review::written(|out| write_report(out, study, nominal, best))
}

fn write_report(
    out: &mut String,
    study: &Study,
    nominal: &FoldWingEvaluation,
    best: Option<&FoldWingEvaluation>,
) -> std::fmt::Result {
    let search = study.search.as_ref();
    let wing = &nominal.wing;
    let mechanism = format!(
        "a two-sided folding wing (`{}`: crank, coupler, inner wing, fold link and outer wing \
         per side, the left wing the mirror of the right; fold link anchored to the {}; \
         branches: coupler {}, fold {})",
        study.problem.mechanism.kind(),
        match wing.fold_anchor {
            FoldAnchor::Ground { .. } => "ground",
            FoldAnchor::Coupler { .. } => "coupler",
        },
        review::branch(wing.coupler_branch),
        review::branch(wing.fold_branch),
    );
    review::problem(out, study, &mechanism)?;
    review::outcome(out, study)?;
    let designs = review::designs(study, nominal, best);
    let per = |f: fn(&FoldWingEvaluation) -> String| -> Vec<String> {
        designs.iter().map(|(_, e)| f(e)).collect()
    };
    review::design(
        out,
        study,
        &[
            ("fold anchor", per(|e| anchor(&e.wing.fold_anchor))),
            (
                "coupler branch",
                per(|e| review::branch(e.wing.coupler_branch).into()),
            ),
            (
                "fold branch",
                per(|e| review::branch(e.wing.fold_branch).into()),
            ),
        ],
    )?;

    // ---- Figures
    writeln!(out, "## Analysis figures\n")?;
    writeln!(
        out,
        "Figures of the right wing (joints ending in 1); the left wing mirrors it (the mirror \
         error is the largest distance between a left joint and its right twin's mirror \
         image). The flap angle is the inner wing D1 -> E1 above horizontal; the fold angle is \
         the outer wing E1 -> H1 relative to the inner wing (0: in line, negative: folded \
         down). The gap between the wings is twice the smallest distance of any right-side \
         joint from the centreline x = 0 (a link comes nearest the plane at one of its joints), \
         with the joint and crank angle where it is smallest; negative, the wings cross.\n"
    )?;
    if designs.len() > 1 {
        writeln!(out, "| figure | nominal | optimum |")?;
        writeln!(out, "| --- | ---: | ---: |")?;
    } else {
        writeln!(out, "| figure | value |")?;
        writeln!(out, "| --- | ---: |")?;
    }
    let at = |value: f64, angle: f64| format!("{} at crank {}", deg(value), deg(angle));
    let mut rows: Vec<(String, Vec<String>)> = vec![
        (
            "inner flap up (deg above horizontal)".into(),
            per(|e| {
                let x = &e.analysis.inner_flap_up;
                format!("{} at crank {}", deg(x.value), deg(x.angle))
            }),
        ),
        (
            "inner flap down (deg below horizontal)".into(),
            per(|e| {
                let x = &e.analysis.inner_flap_down;
                format!("{} at crank {}", deg(x.value), deg(x.angle))
            }),
        ),
        (
            "inner flap range (deg)".into(),
            per(|e| deg(e.analysis.inner_flap_up.value + e.analysis.inner_flap_down.value)),
        ),
        (
            "fold min (deg)".into(),
            designs
                .iter()
                .map(|(_, e)| at(e.analysis.fold_min.value, e.analysis.fold_min.angle))
                .collect(),
        ),
        (
            "fold max (deg)".into(),
            designs
                .iter()
                .map(|(_, e)| at(e.analysis.fold_max.value, e.analysis.fold_max.angle))
                .collect(),
        ),
        (
            "fold on upstroke (largest \\|fold\\|, deg)".into(),
            per(|e| deg(e.analysis.fold_upstroke)),
        ),
        (
            "fold on downstroke (largest \\|fold\\|, deg)".into(),
            per(|e| deg(e.analysis.fold_downstroke)),
        ),
    ];
    rows.extend(review::transmission_rows(
        &designs
            .iter()
            .map(|(_, e)| e.analysis.transmission.as_slice())
            .collect::<Vec<_>>(),
    ));
    rows.extend([
        (
            "time ratio (slower / faster stroke)".to_string(),
            per(|e| num(e.analysis.time_ratio, 4)),
        ),
        (
            "downstroke fraction (of a turn)".to_string(),
            per(|e| num(e.analysis.downstroke_fraction, 4)),
        ),
        (
            "mobility (degrees of freedom)".to_string(),
            designs
                .iter()
                .map(|(eval, _)| eval.figures().mobility().to_string())
                .collect(),
        ),
        (
            "mirror error (mm)".to_string(),
            per(|e| format!("{:.3e}", e.analysis.mirror_error * 1e3)),
        ),
        (
            "gap between the wings across the centreline (mm)".to_string(),
            per(|e| {
                let g = &e.analysis.side_gap;
                format!(
                    "{} at {} (crank {})",
                    num(g.gap * 1e3, 3),
                    review::cell(e.linkage.mechanism.name(g.point)),
                    deg(g.angle)
                )
            }),
        ),
    ]);
    for (name, cells) in rows {
        writeln!(out, "| {name} | {} |", cells.join(" | "))?;
    }
    writeln!(
        out,
        "\nCrank angles are in degrees, counter-clockwise; at zero the right crank O1 -> A1 \
         points along O1 -> D1 turned by `crank_phase_deg`. The downstroke runs from inner \
         flap up to inner flap down in increasing crank angle.\n"
    )?;

    // ---- Figure-eight analysis
    writeln!(out, "## Figure-eight analysis\n")?;
    writeln!(
        out,
        "The path of the wing tip H1 over one crank turn ({} samples), cut into lobes at its \
         self-crossings; a figure-eight has exactly one crossing and two lobes of opposite \
         senses.\n",
        study.problem.analysis.steps
    )?;
    let shapes: Vec<(&str, &PathShape)> = match best {
        Some(b) => vec![
            ("Optimum", &b.analysis.tip_path),
            ("Nominal", &nominal.analysis.tip_path),
        ],
        None => vec![("", &nominal.analysis.tip_path)],
    };
    for (title, shape) in shapes {
        if !title.is_empty() {
            writeln!(out, "### {title}\n")?;
        }
        review::path_shape(out, shape)?;
    }
    writeln!(out, "![Wing-tip path](tip_path.svg)\n")?;

    review::loads(out, study)?;
    review::constraints(out, study)?;
    review::search(out, study)?;
    review::plots(out, &plots(search.is_some()))
}
