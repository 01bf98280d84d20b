//! The bat wing's `report.md`: the design review of a bat-wing study. The problem, the
//! design variables and dimensions (every bat-wing key and the branches), the span, membrane
//! area, morphing displacement y_P2, mid-stroke and per-loop transmission figures for the
//! nominal design beside the optimum, the constraint margins, the search and the plots (the
//! shared sections are in [`super::review`]).

use super::review::{self, deg, num};
use crate::analysis::extrema::Extremum;
use crate::evaluate::BatWingEvaluation;
use crate::optimize::Study;
use std::fmt::Write;

/// Plots of the report's last section, in order: (file, caption). The nominal mechanism and
/// the convergence only with a search.
pub fn plots(has_search: bool) -> Vec<(&'static str, &'static str)> {
    review::plot_list(has_search, ("span_area.svg", "Span and membrane area"))
}

/// A length (m) in mm to three places.
pub fn mm(value: f64) -> String {
    num(value * 1e3, 3)
}

/// An area (m²) in mm² to one place.
pub fn mm2(value: f64) -> String {
    num(value * 1e6, 1)
}

/// The whole report of a bat-wing study: `nominal` is the bat-wing part of the nominal
/// design, `best` that of the optimum (with a search).
pub fn render(
    study: &Study,
    nominal: &BatWingEvaluation,
    best: Option<&BatWingEvaluation>,
) -> String {
    review::written(|out| write_report(out, study, nominal, best))
}

fn write_report(
    out: &mut String,
    study: &Study,
    nominal: &BatWingEvaluation,
    best: Option<&BatWingEvaluation>,
) -> std::fmt::Result {
    let search = study.search.as_ref();
    let wing = &nominal.wing;
    let outline: Vec<&str> = nominal
        .linkage
        .outline
        .iter()
        .map(|&p| nominal.linkage.mechanism.name(p))
        .collect();
    let mechanism = format!(
        "a Watt six-bar bat wing (`{}`: ground, crank P0-P7, coupler P7-P5, humerus P1-P5-P2, \
         radius link P6-P4 and forearm with hand P2-P4-P3-T1-T2-T3; branches: humerus {}, \
         radius {}) with the membrane outline {}",
        study.problem.mechanism.kind(),
        review::branch(wing.humerus_branch),
        review::branch(wing.radius_branch),
        outline.join(", "),
    );
    review::problem(out, study, &mechanism)?;
    review::outcome(out, study)?;
    let designs = review::designs(study, nominal, best);
    let per = |f: &dyn Fn(&BatWingEvaluation) -> String| -> Vec<String> {
        designs.iter().map(|(_, e)| f(e)).collect()
    };
    review::design(
        out,
        study,
        &[
            (
                "humerus branch",
                per(&|e| review::branch(e.wing.humerus_branch).into()),
            ),
            (
                "radius branch",
                per(&|e| review::branch(e.wing.radius_branch).into()),
            ),
        ],
    )?;

    // ---- Figures
    writeln!(out, "## Analysis figures\n")?;
    writeln!(
        out,
        "The span is the largest x of any skeleton point (the wing's reach from the body's \
         side line x = 0); the membrane area is that enclosed by the outline; y_P2, the \
         elbow's chordwise coordinate, is the morphing displacement. Mid-downstroke is the \
         flapping angle falling through zero, mid-upstroke rising through zero.\n"
    )?;
    if designs.len() > 1 {
        writeln!(out, "| figure | nominal | optimum |")?;
        writeln!(out, "| --- | ---: | ---: |")?;
    } else {
        writeln!(out, "| figure | value |")?;
        writeln!(out, "| --- | ---: |")?;
    }
    let at = |value: String, e: &Extremum| format!("{value} at crank {}", deg(e.angle));
    let mut rows: Vec<(String, Vec<String>)> = vec![
        (
            "span min (mm)".into(),
            per(&|e| {
                let a = &e.analysis;
                format!(
                    "{} ({})",
                    at(mm(a.span_min.value), &a.span_min),
                    a.span_min_point
                )
            }),
        ),
        (
            "span max (mm)".into(),
            per(&|e| {
                let a = &e.analysis;
                format!(
                    "{} ({})",
                    at(mm(a.span_max.value), &a.span_max),
                    a.span_max_point
                )
            }),
        ),
        (
            "span ratio (max / min)".into(),
            per(&|e| num(e.analysis.span_ratio, 4)),
        ),
        (
            "membrane area min (mm²)".into(),
            per(&|e| at(mm2(e.analysis.area_min.value), &e.analysis.area_min)),
        ),
        (
            "membrane area max (mm²)".into(),
            per(&|e| at(mm2(e.analysis.area_max.value), &e.analysis.area_max)),
        ),
        (
            "area ratio (max / min)".into(),
            per(&|e| num(e.analysis.area_ratio, 4)),
        ),
        (
            "y_P2 min (mm)".into(),
            per(&|e| at(mm(e.analysis.y_p2.min.value), &e.analysis.y_p2.min)),
        ),
        (
            "y_P2 max (mm)".into(),
            per(&|e| at(mm(e.analysis.y_p2.max.value), &e.analysis.y_p2.max)),
        ),
        (
            "y_P2 range (mm)".into(),
            per(&|e| mm(e.analysis.y_p2.max.value - e.analysis.y_p2.min.value)),
        ),
        (
            "span at mid-downstroke (mm)".into(),
            per(&|e| {
                let s = &e.analysis.mid_downstroke;
                format!("{} at crank {}", mm(s.span), deg(s.crank_angle))
            }),
        ),
        (
            "span at mid-upstroke (mm)".into(),
            per(&|e| {
                let s = &e.analysis.mid_upstroke;
                format!("{} at crank {}", mm(s.span), deg(s.crank_angle))
            }),
        ),
        (
            "membrane area at mid-downstroke (mm²)".into(),
            per(&|e| mm2(e.analysis.mid_downstroke.area)),
        ),
        (
            "membrane area at mid-upstroke (mm²)".into(),
            per(&|e| mm2(e.analysis.mid_upstroke.area)),
        ),
    ];
    rows.extend(review::transmission_rows(
        &designs
            .iter()
            .map(|(_, e)| e.analysis.transmission.as_slice())
            .collect::<Vec<_>>(),
    ));
    rows.push((
        "mobility (degrees of freedom)".into(),
        designs
            .iter()
            .map(|(eval, _)| eval.figures().mobility().to_string())
            .collect(),
    ));
    for (name, cells) in rows {
        writeln!(out, "| {name} | {} |", cells.join(" | "))?;
    }
    writeln!(
        out,
        "\nCrank angles are in degrees, counter-clockwise from +x (the crank P0 -> P7); the \
         flapping angle is `beat_amplitude_deg` × sin(crank − `crank_phase_deg`).\n"
    )?;

    review::loads(out, study)?;
    review::constraints(out, study)?;
    review::search(out, study)?;
    review::plots(out, &plots(search.is_some()))
}
