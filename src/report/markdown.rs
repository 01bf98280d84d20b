//! The four-bar's `report.md`: a study read as a design review. The problem, the design
//! variables and where they sit in their bounds, the dimensions with the circuit, the flap
//! and transmission figures and every constraint margin for the nominal design beside the
//! optimum, the search's numbers, and the plots inline (the shared sections are in
//! [`super::review`]).

use super::review::{self, deg, num};
use crate::evaluate::{Evaluation, FourBarEvaluation};
use crate::linkage::fourbar::Circuit;
use crate::optimize::Study;
use std::fmt::Write;

/// Plots of the report, in order: (file, caption). `nominal_mechanism` and `convergence` only
/// with a search.
pub fn plots(has_search: bool) -> Vec<(&'static str, &'static str)> {
    review::plot_list(has_search, ("flap_angle.svg", "Flap angle"))
}

fn circuit(c: Circuit) -> &'static str {
    match c {
        Circuit::Open => "open",
        Circuit::Crossed => "crossed",
    }
}

/// The whole report of a four-bar study: `nominal` is the four-bar part of the nominal
/// design, `best` that of the optimum (with a search).
pub fn render(
    study: &Study,
    nominal: &FourBarEvaluation,
    best: Option<&FourBarEvaluation>,
) -> String {
    review::written(|out| write_report(out, study, nominal, best))
}

fn write_report(
    out: &mut String,
    study: &Study,
    nominal: &FourBarEvaluation,
    best: Option<&FourBarEvaluation>,
) -> std::fmt::Result {
    let problem = &study.problem;
    let search = study.search.as_ref();
    let mechanism = format!(
        "a four-bar flapping linkage (`{}`, {} circuit)",
        problem.mechanism.kind(),
        circuit(nominal.bar.circuit),
    );
    review::problem(out, study, &mechanism)?;
    review::outcome(out, study)?;
    let circuits = std::iter::once(nominal)
        .chain(best)
        .map(|e| circuit(e.bar.circuit).to_string())
        .collect();
    review::design(out, study, &[("circuit", circuits)])?;
    super::synthesis::section(out, study)?;

    // ---- Figures
    writeln!(out, "## Analysis figures\n")?;
    let designs = review::designs(study, nominal, best);
    if designs.len() > 1 {
        writeln!(out, "| figure | nominal | optimum |")?;
        writeln!(out, "| --- | ---: | ---: |")?;
    } else {
        writeln!(out, "| figure | value |")?;
        writeln!(out, "| --- | ---: |")?;
    }
    type Row = (&'static str, fn(&Evaluation, &FourBarEvaluation) -> String);
    let rows: [Row; 10] = [
        ("flap up (deg above horizontal)", |_, e| {
            format!(
                "{} at crank {}",
                deg(e.analysis.flap_up.value),
                deg(e.analysis.flap_up.angle)
            )
        }),
        ("flap down (deg below horizontal)", |_, e| {
            format!(
                "{} at crank {}",
                deg(e.analysis.flap_down.value),
                deg(e.analysis.flap_down.angle)
            )
        }),
        ("flap range (deg)", |_, e| deg(e.analysis.flap_range)),
        ("transmission angle min (deg)", |_, e| {
            let t = &e.analysis.transmission.min;
            format!("{} at crank {}", deg(t.value), deg(t.angle))
        }),
        ("transmission angle max (deg)", |_, e| {
            let t = &e.analysis.transmission.max;
            format!("{} at crank {}", deg(t.value), deg(t.angle))
        }),
        ("time ratio (slower / faster stroke)", |_, e| {
            num(e.analysis.time_ratio, 4)
        }),
        ("downstroke fraction (of a turn)", |_, e| {
            num(e.analysis.downstroke_fraction, 4)
        }),
        ("Grashof class", |_, e| {
            e.analysis.grashof.name().to_string()
        }),
        ("mobility (degrees of freedom)", |eval, _| {
            eval.figures().mobility().to_string()
        }),
        ("wing-spar length O4-T (mm)", |_, e| {
            num(e.bar.wing_length * 1e3, 3)
        }),
    ];
    for (name, value) in rows {
        let cells: Vec<String> = designs.iter().map(|(eval, e)| value(eval, e)).collect();
        writeln!(out, "| {name} | {} |", cells.join(" | "))?;
    }
    writeln!(
        out,
        "\nCrank angles are in degrees, counter-clockwise from the ground line O2 -> O4.\n"
    )?;

    review::loads(out, study)?;
    review::constraints(out, study)?;
    review::search(out, study)?;
    review::plots(out, &plots(search.is_some()))
}
