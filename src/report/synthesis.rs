//! The function-generation part of a four-bar report, when the nominal design was synthesised
//! from a `[synthesis]` section: the Markdown section (precision pairs wanted and achieved,
//! Freudenstein's coefficients, the lengths, the active bounds, the solver status, the
//! structural error), `structural_error.svg`, and the `synthesis` object of `design.json`.

use super::curves::{bounds, padded, Run};
use super::markdown::num;
use super::plot::{
    annotate, draw_line, group, hpos_in, key_below, key_height_px, mesh_with, render, titled, upx,
    with_key_band, Swatch, BEST, CRANK, GREY, WIDTH, X_LABEL_AREA, Y_LABEL_AREA,
};
use super::{File, ReportError};
use crate::linkage::fourbar::Circuit;
use crate::optimize::{Study, SynthesisOutcome};
use crate::problem::synthesis::WantedMotion;
use crate::synthesis::freudenstein::Interval;
use plotters::prelude::*;
use serde_json::{json, Value};
use std::fmt::Write;

/// The structural-error plot's file.
pub const PLOT: &str = "structural_error.svg";

/// An angle in degrees: fixed decimals, or three significant digits when tiny.
fn small_deg(radians: f64) -> String {
    let d = radians.to_degrees();
    if d != 0.0 && d.abs() < 1e-3 {
        format!("{d:.3e}")
    } else {
        num(d, 4)
    }
}

fn optional_deg(radians: Option<f64>) -> String {
    radians.map_or_else(|| "not assembled".into(), small_deg)
}

fn circuit_name(c: Circuit) -> &'static str {
    match c {
        Circuit::Open => "open",
        Circuit::Crossed => "crossed",
    }
}

/// A coefficient's bounds as written in the report.
fn interval(i: Interval) -> String {
    if i == Interval::ALL {
        "free".into()
    } else {
        format!("{} to {}", num(i.min, 6), num(i.max, 6))
    }
}

/// The section of `study`'s report on its synthesis (nothing without one).
pub fn section(out: &mut String, study: &Study) -> std::fmt::Result {
    let (Some(outcome), Some(spec)) = (&study.synthesis, &study.problem.synthesis) else {
        return Ok(());
    };
    let s = &outcome.synthesis;
    let fit = &s.fit;
    let mm = |m: f64| num(m * 1e3, 6);
    writeln!(out, "## Function generation\n")?;
    let wanted = match &spec.wanted {
        WantedMotion::Pairs(p) => format!("{} precision pairs given explicitly", p.len()),
        WantedMotion::Sine(t) => format!(
            "{} precision pairs at Chebyshev spacing over crank angles {} to {} deg of the \
             target rocker angle {} + {} sin(crank + {}) deg",
            t.count,
            num(t.from.to_degrees(), 3),
            num(t.to.to_degrees(), 3),
            num(t.mean.to_degrees(), 3),
            num(t.amplitude.to_degrees(), 3),
            num(t.phase.to_degrees(), 3),
        ),
    };
    writeln!(
        out,
        "The nominal four-bar is synthesised by Freudenstein's equation \
         K1 cos(rocker) - K2 cos(crank) + K3 = cos(crank - rocker) from {wanted}, fitted by \
         bounded least squares on a ground of {} mm (solver status: {}; sum of squared \
         equation residuals {:.3e}). Angles are in degrees, counter-clockwise from the ground \
         line O2 -> O4; the error is the linkage's rocker angle minus the one wanted.\n",
        num(s.lengths.ground * 1e3, 3),
        fit.status,
        fit.residual_norm_squared(),
    )?;
    writeln!(
        out,
        "| pair | crank (deg) | rocker wanted (deg) | rocker achieved (deg) | error (deg) | \
         equation residual |"
    )?;
    writeln!(out, "| ---: | ---: | ---: | ---: | ---: | ---: |")?;
    for (i, (p, r)) in outcome.pairs.iter().zip(&fit.residuals).enumerate() {
        writeln!(
            out,
            "| {} | {} | {} | {} | {} | {r:.3e} |",
            i + 1,
            num(p.input.to_degrees(), 4),
            num(p.desired.to_degrees(), 6),
            p.actual
                .map_or_else(|| "not assembled".into(), |a| num(a.to_degrees(), 6)),
            optional_deg(p.error()),
        )?;
    }
    let bounds = spec.bounds();
    writeln!(out, "\n| coefficient | value | bounds |")?;
    writeln!(out, "| --- | ---: | --- |")?;
    for (name, value, b) in [
        ("K1 = ground / crank", fit.k[0], bounds.k1),
        ("K2 = ground / rocker", fit.k[1], bounds.k2),
        (
            "K3 = (crank² - coupler² + rocker² + ground²) / (2 crank rocker)",
            fit.k[2],
            bounds.k3,
        ),
    ] {
        writeln!(out, "| {name} | {} | {} |", num(value, 9), interval(b))?;
    }
    let range = |r: Option<Interval>| {
        r.map_or_else(
            || "free".to_string(),
            |r| format!("{} to {} mm", mm(r.min), mm(r.max)),
        )
    };
    writeln!(out, "\n| link | length (mm) | bounds |")?;
    writeln!(out, "| --- | ---: | --- |")?;
    for (name, value, b) in [
        ("crank O2-A", s.lengths.crank, range(spec.crank)),
        ("coupler A-B", s.lengths.coupler, "free".to_string()),
        ("rocker O4-B", s.lengths.rocker, range(spec.rocker)),
        ("ground O2-O4", s.lengths.ground, "given".to_string()),
    ] {
        writeln!(out, "| {name} | {} | {b} |", mm(value))?;
    }
    let circuit = circuit_name(s.circuit);
    writeln!(
        out,
        "\nCircuit: {circuit} (the one whose rocker angle at the first pair is nearest the one \
         wanted). Active bounds: {}.\n",
        if outcome.active_bounds.is_empty() {
            "none".to_string()
        } else {
            outcome.active_bounds.join(", ")
        }
    )?;
    let over = match &spec.wanted {
        WantedMotion::Sine(t) => format!(
            "over {} equally spaced crank angles from {} to {} deg",
            outcome.curve.len(),
            num(t.from.to_degrees(), 3),
            num(t.to.to_degrees(), 3)
        ),
        WantedMotion::Pairs(_) => "at the precision pairs (between explicit pairs the wanted \
                                   function is not known)"
            .to_string(),
    };
    write!(
        out,
        "Structural error {over}: largest {} deg, RMS {} deg",
        optional_deg(outcome.max_structural_error()),
        optional_deg(outcome.rms_structural_error()),
    )?;
    match outcome.unassembled_samples() {
        0 => writeln!(out, ".\n")?,
        n => writeln!(out, "; the linkage does not assemble at {n} of them.\n")?,
    }
    writeln!(out, "![Structural error]({PLOT})\n")
}

/// `structural_error.svg` of `study` (nothing without a synthesis).
pub fn files(study: &Study) -> Result<Vec<File>, ReportError> {
    let (Some(outcome), Some(spec)) = (&study.synthesis, &study.problem.synthesis) else {
        return Ok(Vec::new());
    };
    let deg = f64::to_degrees;
    let mut runs: Vec<Run> = vec![Vec::new()];
    for sample in &outcome.curve {
        match sample.error() {
            Some(e) => runs.last_mut().into_iter().for_each(|r| {
                r.push((deg(sample.input), deg(e)));
            }),
            None => runs.push(Vec::new()),
        }
    }
    runs.retain(|r| !r.is_empty());
    let marks: Vec<(f64, f64)> = outcome
        .pairs
        .iter()
        .filter_map(|p| p.error().map(|e| (deg(p.input), deg(e))))
        .collect();
    let (from, to) = spec.input_range();
    let x = padded(Some((deg(from), deg(to))), 0.0);
    let y = padded(
        bounds(
            runs.iter()
                .flatten()
                .chain(&marks)
                .map(|p| p.1)
                .chain([0.0]),
        ),
        0.1,
    );
    let sine = matches!(spec.wanted, WantedMotion::Sine(_));
    let title = format!(
        "{}: structural error of the synthesised four-bar",
        study.problem.name
    );
    let subtitle = format!(
        "linkage's rocker angle minus the one wanted; largest {} deg, RMS {} deg",
        optional_deg(outcome.max_structural_error()),
        optional_deg(outcome.rms_structural_error())
    );
    let mut key = Vec::new();
    if sine {
        key.push(("structural error".to_string(), Swatch::Line(BEST, 2)));
    }
    key.push(("precision pairs (numbered)".to_string(), Swatch::Dot(CRANK)));
    let svg = render(PLOT, (WIDTH, 480 + key_height_px(&key)), |root| {
        let area = titled(root, &title, &subtitle)?;
        let (area, band) = with_key_band(&area, &key);
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        mesh_with(
            &mut chart,
            "crank angle from the ground line (deg)",
            "structural error (deg)",
            &|v| format!("{v:.0}"),
        )?;
        chart.draw_series(LineSeries::new(
            [(x.0, 0.0), (x.1, 0.0)],
            GREY.stroke_width(upx(1)),
        ))?;
        if sine {
            let data = chart.plotting_area().strip_coord_spec();
            group(&data, "data", || {
                draw_line(&mut chart, &runs, BEST.stroke_width(upx(2)))
            })?;
        }
        for (i, &mark) in marks.iter().enumerate() {
            let hpos = hpos_in(mark.0 - x.0, x.1 - x.0);
            annotate(
                &mut chart,
                mark,
                CRANK,
                Some(format!("{}", i + 1)),
                i % 2 == 0,
                hpos,
            )?;
        }
        key_below(&band, &key)
    })?;
    Ok(vec![(PLOT, svg)])
}

/// The `synthesis` object of `design.json`: `k` ([K1, K2, K3]), `lengths_mm` (crank,
/// coupler, rocker, ground), `circuit`, `max_structural_error_deg` and
/// `rms_structural_error_deg` (null if nothing assembles), `active_bounds` (the file's names
/// of the length bounds the fit sits on), `status` (the solver's) and `pairs` (crank, rocker
/// wanted and achieved, error, deg).
pub fn json(outcome: &SynthesisOutcome) -> Value {
    let s = &outcome.synthesis;
    let l = &s.lengths;
    let deg = |r: Option<f64>| r.map(f64::to_degrees);
    json!({
        "k": s.fit.k,
        "lengths_mm": {
            "crank": l.crank * 1e3,
            "coupler": l.coupler * 1e3,
            "rocker": l.rocker * 1e3,
            "ground": l.ground * 1e3,
        },
        "circuit": circuit_name(s.circuit),
        "max_structural_error_deg": deg(outcome.max_structural_error()),
        "rms_structural_error_deg": deg(outcome.rms_structural_error()),
        "active_bounds": outcome.active_bounds,
        "status": s.fit.status.to_string(),
        "pairs": outcome.pairs.iter().map(|p| json!({
            "crank_deg": p.input.to_degrees(),
            "rocker_wanted_deg": p.desired.to_degrees(),
            "rocker_achieved_deg": deg(p.actual),
            "error_deg": deg(p.error()),
        })).collect::<Vec<_>>(),
    })
}
