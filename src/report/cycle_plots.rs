//! The plots over one cycle against crank angle, for any design: every angle output (wing
//! flap, joint angle) with the strokes shaded (`flap_angle.svg`), every size output (extent,
//! area, coordinate) one panel each (`shape.svg`), and every loop's transmission angle with the
//! allowed window, a mirrored loop dashed over its twin (`transmission_angle.svg`). The nominal
//! design is drawn thin and grey behind the optimum; the refined extremes of the figure table
//! are marked and written beside the curves.

use super::curves::{bounds, padded, Curve, Curves, Run};
use super::markdown::num;
use super::plot::{
    annotate, annotate_apart, draw_dashed, draw_line, font, group, hpos_in, key_below,
    key_height_px, mesh, mesh_xy, px, render, text_width, titled, transmission_chart, upx,
    with_key_band, Chart, CrankAxis, DrawResult, Swatch, BEST, GREY, NOMINAL, WIDTH, X_LABEL_AREA,
    Y_LABEL_AREA,
};
use super::ReportError;
use crate::analysis::Figures;
use crate::evaluate::Evaluation;
use crate::model::{Beat, Flap};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::f64::consts::TAU;

/// One design as a plot shows it.
pub struct Shown<'a> {
    /// "nominal" or "optimum".
    pub label: &'a str,
    /// The design.
    pub eval: &'a Evaluation,
    /// Its curves.
    pub curves: &'a Curves,
    /// Drawn in colour with its extremes noted (else thin and grey, behind).
    pub highlight: bool,
}

/// Curve colours of the design in front, in order (the first is the wing's flap).
const CURVE_COLOURS: [RGBColor; 5] = [
    BEST,
    RGBColor(140, 50, 170),
    RGBColor(25, 135, 60),
    RGBColor(230, 140, 20),
    RGBColor(200, 45, 45),
];

/// Loop colours in transmission plots.
const LOOP_COLOURS: [RGBColor; 6] = [
    RGBColor(31, 100, 190),
    RGBColor(200, 45, 45),
    RGBColor(25, 135, 60),
    RGBColor(230, 140, 20),
    RGBColor(140, 50, 170),
    RGBColor(20, 150, 160),
];

/// Shading of the strokes.
const DOWNSTROKE: RGBColor = RGBColor(110, 130, 170);
const UPSTROKE: RGBColor = RGBColor(200, 150, 80);

/// The design drawn in front.
fn front<'a>(shown: &'a [Shown<'a>]) -> Option<&'a Shown<'a>> {
    shown.iter().rev().find(|s| s.highlight).or(shown.last())
}

/// The downstroke as crank-angle intervals (deg, within 0..360): from `up` (flap up) to
/// `down` (flap down) in increasing crank angle, cyclically; one interval, or two when it
/// wraps past 360. The upstroke is the rest of the turn.
pub fn downstroke(up: f64, down: f64) -> Vec<(f64, f64)> {
    if !(up.is_finite() && down.is_finite()) {
        return Vec::new();
    }
    let (up, down) = (
        up.rem_euclid(TAU).to_degrees(),
        down.rem_euclid(TAU).to_degrees(),
    );
    if up <= down {
        vec![(up, down)]
    } else {
        vec![(up, 360.0), (0.0, down)]
    }
}

/// The complement of `intervals` in 0..360 (both sorted, disjoint).
pub fn complement(intervals: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut sorted = intervals.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::new();
    let mut at = 0.0;
    for &(a, b) in &sorted {
        if a > at {
            out.push((at, a));
        }
        at = at.max(b);
    }
    if at < 360.0 {
        out.push((at, 360.0));
    }
    out
}

/// The extremes of a curve's figures worth marking: (crank angle deg, value shown, note, above).
fn extremes(figures: &Figures, curve: &Curve) -> Vec<(f64, f64, String, bool)> {
    let mut marks = Vec::new();
    let unit = curve.unit.symbol();
    let mut mark = |key: String, name: &str, sign: f64, above: bool| {
        let Some(f) = figures.by_key(&key) else {
            return;
        };
        if let (Some(v), Some(at)) = (f.shown(), f.at) {
            let x = at.rem_euclid(TAU).to_degrees();
            let note = format!("{name} {} {unit} at {}°", num(v, 2), num(x, 1));
            marks.push((x, sign * v, note.replace(" deg ", "° "), above));
        }
    };
    if let Some(prefix) = curve.key.strip_suffix("flap") {
        mark(format!("{prefix}flap_up"), "flap up", 1.0, true);
        mark(format!("{prefix}flap_down"), "flap down", -1.0, false);
    } else {
        // Named by the curve when beside others ("fold angle max"), so no note is read as
        // another curve's.
        let (max, min) = (
            format!("{} max", curve.label),
            format!("{} min", curve.label),
        );
        mark(format!("{}_max", curve.key), &max, 1.0, true);
        mark(format!("{}_min", curve.key), &min, 1.0, false);
    }
    marks
}

/// A dashed vertical line at crank angle `x` (deg) with a name at its top.
fn marker(chart: &mut Chart<CrankAxis>, x: f64, y: (f64, f64), name: &str) -> DrawResult {
    chart.draw_series([DashedPathElement::new(
        vec![(x, y.0), (x, y.1)],
        px(5),
        px(4),
        GREY.stroke_width(upx(1)),
    )])?;
    chart.draw_series([Text::new(
        name.to_string(),
        (x, y.1),
        font(12.0)
            .color(&GREY)
            .pos(Pos::new(hpos_in(x, 360.0).0, VPos::Top)),
    )])?;
    Ok(())
}

/// A prescribed beat's phases of the design in front, as (crank angle deg, name).
fn beat_phases(e: &Evaluation) -> Vec<(f64, String)> {
    match e.model.outputs.primary_wing().map(|w| w.flap) {
        Some(Flap::Beat(beat)) => Beat::PHASES
            .iter()
            .map(|(name, phase)| {
                (
                    beat.crank_angle_at(*phase).to_degrees(),
                    name.replace('_', "-"),
                )
            })
            .collect(),
        _ => Vec::new(),
    }
}

/// Every angle output against crank angle (`flap_angle.svg`), the strokes of the design in
/// front shaded, its extremes marked.
pub fn angles(file: &str, title: &str, shown: &[Shown]) -> Result<String, ReportError> {
    let Some(main) = front(shown) else {
        return Err(ReportError::Plot {
            name: file.into(),
            message: "no design to show".into(),
        });
    };
    let values = shown.iter().flat_map(|s| {
        s.curves
            .angles
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.1))
    });
    let (lo, hi) = padded(bounds(values), 0.0);
    let span = hi - lo;
    let y = (lo - 0.24 * span, hi + 0.42 * span);
    let figures = main.eval.figures();
    let strokes = match (
        main.eval.model.outputs.stroke_line(),
        figures.get("flap_up").and_then(|f| f.at),
        figures.get("flap_down").and_then(|f| f.at),
    ) {
        (Some(_), Some(up), Some(down)) => {
            let down = downstroke(up, down);
            let up = complement(&down);
            Some((down, up))
        }
        _ => None,
    };
    let names: Vec<&str> = main
        .curves
        .angles
        .iter()
        .map(|c| c.label.as_str())
        .collect();
    let subtitle = format!(
        "{}; one cycle lasts {} s at {} Hz",
        names.join("; "),
        super::markdown::num(main.eval.motion.period(), 4),
        {
            // As short as it prints, but not to sixteen places.
            let hz = main.eval.motion.frequency_hz();
            let plain = super::markdown::plain(hz);
            if plain.len() > 6 {
                num(hz, 3)
            } else {
                plain
            }
        },
    );
    let mut key: Vec<(String, Swatch)> = Vec::new();
    for s in shown.iter().filter(|s| !s.highlight) {
        for (k, c) in s.curves.angles.iter().enumerate() {
            let swatch = if k == 0 {
                Swatch::Line(NOMINAL, 1)
            } else {
                Swatch::DashedWide(NOMINAL, 1)
            };
            key.push((format!("{} ({})", c.label, s.label), swatch));
        }
    }
    for s in shown.iter().filter(|s| s.highlight) {
        let suffix = if shown.len() > 1 {
            format!(" ({})", s.label)
        } else {
            String::new()
        };
        for (k, c) in s.curves.angles.iter().enumerate() {
            let colour = CURVE_COLOURS[k % CURVE_COLOURS.len()];
            let swatch = if k == 0 {
                Swatch::Line(colour, 2)
            } else {
                Swatch::DashedWide(colour, 2)
            };
            key.push((format!("{}{suffix}", c.label), swatch));
        }
    }
    if strokes.is_some() {
        key.push(("downstroke".to_string(), Swatch::Fill(DOWNSTROKE)));
        key.push(("upstroke".to_string(), Swatch::Fill(UPSTROKE)));
    }
    render(file, (WIDTH, 540 + key_height_px(&key)), |root| {
        let area = titled(root, title, &subtitle)?;
        let (area, band) = with_key_band(&area, &key);
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(CrankAxis, y.0..y.1)?;
        mesh(&mut chart, "crank angle (deg)", "angle (deg)")?;
        if let Some((down, up)) = &strokes {
            for (intervals, colour) in [(down, DOWNSTROKE), (up, UPSTROKE)] {
                for &(a, b) in intervals {
                    chart.draw_series([Rectangle::new(
                        [(a, y.0), (b, y.1)],
                        colour.mix(0.12).filled(),
                    )])?;
                }
            }
        }
        for (x, name) in beat_phases(main.eval) {
            marker(&mut chart, x, y, &name)?;
        }
        chart.draw_series(LineSeries::new(
            [(0.0, 0.0), (360.0, 0.0)],
            GREY.stroke_width(upx(1)),
        ))?;
        let data = chart.plotting_area().strip_coord_spec();
        group(&data, "data", || {
            for s in shown.iter().filter(|s| !s.highlight) {
                let style = NOMINAL.mix(0.8).stroke_width(upx(1));
                for (k, c) in s.curves.angles.iter().enumerate() {
                    let runs = std::slice::from_ref(&c.points);
                    if k == 0 {
                        draw_line(&mut chart, runs, style)?;
                    } else {
                        draw_dashed(&mut chart, runs, style)?;
                    }
                }
            }
            for s in shown.iter().filter(|s| s.highlight) {
                for (k, c) in s.curves.angles.iter().enumerate() {
                    let style = CURVE_COLOURS[k % CURVE_COLOURS.len()].stroke_width(upx(2));
                    let runs: [Run; 1] = [c.points.clone()];
                    if k == 0 {
                        draw_line(&mut chart, &runs, style)?;
                    } else {
                        draw_dashed(&mut chart, &runs, style)?;
                    }
                }
            }
            Ok(())
        })?;
        let mut placed = Vec::new();
        for s in shown.iter().filter(|s| s.highlight) {
            for (k, c) in s.curves.angles.iter().enumerate() {
                let colour = CURVE_COLOURS[k % CURVE_COLOURS.len()];
                for (x, v, note, above) in extremes(s.eval.figures(), c) {
                    // At an edge every note goes the same way: odd curves' on the other side
                    // vertically.
                    let at_edge = !matches!(hpos_in(x, 360.0).0, HPos::Center);
                    let above = above != (at_edge && k % 2 == 1);
                    let wanted = (above, side(k, x));
                    annotate_apart(&mut chart, (x, v), colour, note, wanted, &mut placed)?;
                }
            }
        }
        key_below(&band, &key)
    })
}

/// Where the note of curve `k`'s extreme at crank angle `x` (deg) goes: away from the plot's
/// edges, else neighbouring curves' notes on opposite sides of their points, so that extremes
/// at nearby crank angles do not overlap.
fn side(k: usize, x: f64) -> (HPos, i32) {
    match (k % 2, hpos_in(x, 360.0)) {
        (_, edge @ (HPos::Left | HPos::Right, _)) => edge,
        (0, _) => (HPos::Left, px(8)),
        _ => (HPos::Right, px(-8)),
    }
}

/// Every size output against crank angle (`shape.svg`), one panel each, extremes marked, a
/// prescribed beat's phases as dashed lines.
pub fn sizes(
    file: &str,
    title: &str,
    e: &Evaluation,
    curves: &Curves,
) -> Result<String, ReportError> {
    let n = curves.sizes.len().max(1) as u32;
    let figures = e.figures();
    let ratios: Vec<String> = curves
        .sizes
        .iter()
        .filter_map(|c| {
            let r = figures.si(&format!("{}_ratio", c.key))?;
            Some(format!("{} ratio {:.3}", c.label, r))
        })
        .collect();
    let subtitle = if ratios.is_empty() {
        "largest and least values marked".to_string()
    } else {
        format!("largest to least: {}", ratios.join(", "))
    };
    let phases = beat_phases(e);
    // Every panel's y axis where the widest tick label of any leaves room for the axis title,
    // so that the panels share their crank-angle axis.
    let y_area = curves
        .sizes
        .iter()
        .map(|c| {
            let (lo, hi) = padded(bounds(c.points.iter().map(|p| p.1)), 0.0);
            let span = (hi - lo).max(1e-9);
            let y = (lo - 0.25 * span, hi + 0.3 * span);
            [y.0, y.1, 0.5 * (y.0 + y.1)]
                .iter()
                .map(|v| text_width(&super::dynamics_plots::tick(*v, y.1 - y.0), 13.0))
                .max()
                .unwrap_or(0)
        })
        .max()
        .map_or(Y_LABEL_AREA, |widest| {
            Y_LABEL_AREA.max((widest + px(42)) as u32)
        });
    render(file, (WIDTH, 110 + 330 * n), |root| {
        let area = titled(root, title, &subtitle)?;
        let panels = area.split_evenly((n as usize, 1));
        for (k, (panel, c)) in panels.iter().zip(&curves.sizes).enumerate() {
            let panel = if k > 0 {
                panel.margin(px(10), 0, 0, 0)
            } else {
                panel.clone()
            };
            let colour = CURVE_COLOURS[k % CURVE_COLOURS.len()];
            let (lo, hi) = padded(bounds(c.points.iter().map(|p| p.1)), 0.0);
            let span = (hi - lo).max(1e-9);
            let y = (lo - 0.25 * span, hi + 0.3 * span);
            let y_tick = |v: &f64| super::dynamics_plots::tick(*v, y.1 - y.0);
            let mut chart = ChartBuilder::on(&panel)
                .x_label_area_size(X_LABEL_AREA)
                .y_label_area_size(y_area)
                .build_cartesian_2d(CrankAxis, y.0..y.1)?;
            mesh_xy(
                &mut chart,
                (
                    "crank angle (deg)",
                    &format!("{} ({})", c.label, c.unit.symbol()),
                ),
                &super::plot::crank_label,
                &y_tick,
            )?;
            for (x, name) in &phases {
                marker(&mut chart, *x, y, name)?;
            }
            draw_line(
                &mut chart,
                std::slice::from_ref(&c.points),
                colour.stroke_width(upx(2)),
            )?;
            for (x, v, note, above) in extremes(figures, c) {
                annotate(
                    &mut chart,
                    (x, v),
                    colour,
                    Some(note),
                    above,
                    hpos_in(x, 360.0),
                )?;
            }
        }
        Ok(())
    })
}

/// The loop whose dyad point is the mirror twin of `name` (and is drawn dashed over it), if
/// `name` is itself a twin of a loop of the driven side.
fn twin_of<'a>(e: &'a Evaluation, name: &str) -> Option<&'a str> {
    let m = &e.model.mechanism;
    e.model
        .outputs
        .mirror_pairs
        .iter()
        .find(|(_, b)| m.name(*b) == name)
        .map(|(a, _)| m.name(*a))
}

/// Every loop's transmission angle against crank angle with the allowed `window` (deg): a
/// loop mirroring another dashed over it in the same colour; the nominal design thin and
/// grey behind a highlighted optimum; every driven-side loop's extremes marked.
pub fn transmission(
    file: &str,
    title: &str,
    shown: &[Shown],
    window: (f64, f64),
) -> Result<String, ReportError> {
    let values = shown.iter().flat_map(|s| {
        s.curves
            .loops
            .iter()
            .flat_map(|l| l.points.iter().map(|p| p.1))
    });
    let (lo, hi) = padded(bounds(values.chain([window.0, window.1])), 0.0);
    let span = hi - lo;
    let y = (lo - 0.18 * span, hi + 0.4 * span);
    let mirrored = front(shown).is_some_and(|s| !s.eval.model.outputs.mirror_pairs.is_empty());
    let subtitle = format!(
        "angle at each dyad joint between its two links{}; shaded: allowed {:.1}° to {:.1}°",
        if mirrored {
            "; a mirrored loop dashed over its twin"
        } else {
            ""
        },
        window.0,
        window.1
    );
    // One colour per driven-side loop of the design in front; a mirror twin shares it.
    let loop_colour = |s: &Shown, name: &str| {
        let own = twin_of(s.eval, name).unwrap_or(name);
        let k = s
            .curves
            .loops
            .iter()
            .map(|l| l.key.as_str())
            .filter(|n| twin_of(s.eval, n).is_none())
            .position(|p| p == own)
            .unwrap_or(0);
        LOOP_COLOURS[k % LOOP_COLOURS.len()]
    };
    let mut key: Vec<(String, Swatch)> = Vec::new();
    for s in shown.iter().filter(|s| !s.highlight) {
        key.push((s.label.to_string(), Swatch::Line(NOMINAL, 1)));
    }
    for s in shown.iter().filter(|s| s.highlight) {
        for l in s.curves.loops.iter() {
            if twin_of(s.eval, &l.key).is_some() {
                continue;
            }
            let twin = s
                .curves
                .loops
                .iter()
                .find(|t| twin_of(s.eval, &t.key) == Some(l.key.as_str()));
            let label = match twin {
                Some(t) => format!("{} (and {} dashed)", l.key, t.key),
                None => l.key.clone(),
            };
            key.push((label, Swatch::Line(loop_colour(s, &l.key), 2)));
        }
    }
    key.push((
        "allowed window".to_string(),
        Swatch::Fill(super::plot::BAND),
    ));
    render(file, (WIDTH, 540 + key_height_px(&key)), |root| {
        let area = titled(root, title, &subtitle)?;
        let (area, band) = with_key_band(&area, &key);
        let mut chart = transmission_chart(&area, y, window)?;
        let data = chart.plotting_area().strip_coord_spec();
        group(&data, "data", || {
            for s in shown.iter().filter(|s| !s.highlight) {
                let driven = s
                    .curves
                    .loops
                    .iter()
                    .filter(|l| twin_of(s.eval, &l.key).is_none());
                for l in driven {
                    draw_line(
                        &mut chart,
                        std::slice::from_ref(&l.points),
                        NOMINAL.mix(0.8).stroke_width(upx(1)),
                    )?;
                }
            }
            for s in shown.iter().filter(|s| s.highlight) {
                // The mirrored loops first, wide and pale, under their twins.
                let (twins, own): (Vec<_>, Vec<_>) = s
                    .curves
                    .loops
                    .iter()
                    .partition(|l| twin_of(s.eval, &l.key).is_some());
                for l in &twins {
                    draw_dashed(
                        &mut chart,
                        std::slice::from_ref(&l.points),
                        loop_colour(s, &l.key).mix(0.4).stroke_width(upx(5)),
                    )?;
                }
                for l in &own {
                    draw_line(
                        &mut chart,
                        std::slice::from_ref(&l.points),
                        loop_colour(s, &l.key).stroke_width(upx(2)),
                    )?;
                }
            }
            Ok(())
        })?;
        let mut placed = Vec::new();
        for s in shown.iter().filter(|s| s.highlight) {
            let own = s
                .curves
                .loops
                .iter()
                .filter(|l| twin_of(s.eval, &l.key).is_none());
            for (k, l) in own.enumerate() {
                let colour = loop_colour(s, &l.key);
                let figures = s.eval.figures();
                for (quantity, name, above) in [
                    ("transmission_angle_max", "max", true),
                    ("transmission_angle_min", "min", false),
                ] {
                    let Some(f) = figures.of_loop(&l.key, quantity) else {
                        continue;
                    };
                    let (Some(v), Some(at)) = (f.shown(), f.at) else {
                        continue;
                    };
                    let x = at.rem_euclid(TAU).to_degrees();
                    let note = format!("{} {name} {}° at {}°", l.key, num(v, 2), num(x, 1));
                    let wanted = (above, side(k + 1, x));
                    annotate_apart(&mut chart, (x, v), colour, note, wanted, &mut placed)?;
                }
            }
        }
        key_below(&band, &key)
    })
}
