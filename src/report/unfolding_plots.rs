//! The plots of a passive hand wing's unfolding ([`UnfoldingRun`]), on plotters' SVG backend
//! except the animation: the fold and flap angles of several runs against wingbeats since
//! release ([`fold_curves`]), the fold acceleration split by cause ([`fold_terms`]), an
//! animated top and front view of arm and hand ([`unfolding_animation`], SMIL, written by
//! hand), the unfold time over one swept key beside its first-principles estimate
//! ([`sweep_plot`]) and every sweep's unfold time against seed 002's `|pi_1|` with the
//! dimensional-analysis scaling fitted ([`dimensionless`]). Every key sits below its plot
//! area, and no number is written as a negative zero.

use super::curves::{bounds, padded, Run};
use super::markdown::{num, plain};
use super::plot::{
    animate_element, clip, escape, fine_mesh, font, hex, key_below, key_height_px, key_times,
    mark_plot_area, progress_bar, px, render, svg_head, titled, upx, Area, Chart, DrawResult,
    Swatch, BEST, CRANK, GREY, INK, LIGHT_GREY, PATH_COLOURS, ROLE_COLOURS, WIDTH, X_LABEL_AREA,
    Y_LABEL_AREA,
};
use super::ReportError;
use crate::dynamics::unfolding::{
    UnfoldingRun, UnfoldingSample, UnfoldingWing, SAMPLES_PER_BEAT, UNFOLDED_WITHIN,
};
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::fmt::Write;

/// Run colours in order: the nominal design's first.
const RUN_COLOURS: [RGBColor; 10] = [
    BEST,
    ROLE_COLOURS[0],
    ROLE_COLOURS[2],
    ROLE_COLOURS[3],
    PATH_COLOURS[0],
    PATH_COLOURS[1],
    ROLE_COLOURS[4],
    PATH_COLOURS[2],
    ROLE_COLOURS[5],
    PATH_COLOURS[3],
];

/// Flapping (centrifugal) term.
const FLAPPING: RGBColor = BEST;
/// Gravity term.
const GRAVITY: RGBColor = ROLE_COLOURS[2];
/// Aerodynamic term.
const AERO: RGBColor = PATH_COLOURS[0];
/// Wrist spring and damper term.
const WRIST: RGBColor = ROLE_COLOURS[3];
/// Contact term.
const CONTACT: RGBColor = CRANK;
/// The arm in the animation.
const ARM: RGBColor = ROLE_COLOURS[1];
/// The hand in the animation.
const HAND: RGBColor = ROLE_COLOURS[0];
/// Simulated unfold times in a sweep.
const SIMULATED: RGBColor = BEST;
/// First-principles estimates in a sweep.
const ESTIMATE: RGBColor = CRANK;

/// Height taken by the title and subtitle, px.
const HEADER: u32 = 62;
/// Height of the fold panel, px.
const FOLD_PANEL: u32 = 330;
/// Height of the flap panel, px.
const FLAP_PANEL: u32 = 230;
/// Height of a single-panel plot, px.
const PANEL: u32 = 470;
/// Flap curves closer than this everywhere (rad, wingbeats) are one curve.
const SAME_CURVE: f64 = 1e-9;

/// The animation's page: width, side margin and gap between the views, px.
const PAGE_WIDTH: f64 = 900.0;
const PAGE_SIDE: f64 = 20.0;
const VIEW_GAP: f64 = 40.0;
/// Tallest a view may be, px.
const MAX_VIEW_HEIGHT: f64 = 520.0;
/// Seconds on screen per wingbeat of the run.
const SECONDS_PER_WINGBEAT: f64 = 1.5;

/// A plot error naming `file`.
pub(super) fn plot_error(file: &str, message: &str) -> ReportError {
    ReportError::Plot {
        name: file.to_string(),
        message: message.to_string(),
    }
}

/// Decimals for the ticks of an axis spanning `span`: one more than its tenth needs.
fn decimals(span: f64) -> usize {
    if span.is_finite() && span > 0.0 {
        (1 - span.log10().floor() as i32).clamp(0, 9) as usize
    } else {
        2
    }
}

/// An axis tick on an axis spanning `span`, zero unsigned.
fn tick(v: f64, span: f64) -> String {
    num(v, decimals(span))
}

/// A tick of a logarithmic axis: as many decimals as its own magnitude needs.
fn log_tick(v: f64) -> String {
    let places = if v > 0.0 && v.is_finite() {
        (-(v.log10() + 1e-9).floor() as i32).clamp(0, 9) as usize
    } else {
        0
    };
    num(v, places)
}

/// `v` to `digits` significant figures (whole numbers at least), zero unsigned.
fn significant(v: f64, digits: i32) -> String {
    let places = if v != 0.0 && v.is_finite() {
        (digits - 1 - v.abs().log10().floor() as i32).clamp(0, 9) as usize
    } else {
        0
    };
    num(v, places)
}

/// How an axis writes its ticks.
type Tick<'a> = &'a dyn Fn(&f64) -> String;

/// Grid, tick labels and axis titles of any chart.
fn axes<X, Y>(
    chart: &mut ChartContext<SVGBackend, Cartesian2d<X, Y>>,
    (x_desc, y_desc): (&str, &str),
    x_tick: Tick,
    y_tick: Tick,
) -> DrawResult
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let mut mesh = chart.configure_mesh();
    fine_mesh(&mut mesh);
    mesh.x_label_formatter(x_tick)
        .y_label_formatter(y_tick)
        .label_style(font(13.0))
        .axis_desc_style(font(14.0))
        .light_line_style(RGBColor(242, 242, 242).stroke_width(upx(1)))
        .bold_line_style(RGBColor(225, 225, 225).stroke_width(upx(1)));
    if !x_desc.is_empty() {
        mesh.x_desc(x_desc);
    }
    if !y_desc.is_empty() {
        mesh.y_desc(y_desc);
    }
    mesh.draw()?;
    mark_plot_area(chart)
}

/// A linear chart on `area` over `x` by `y`, its axes described by `labels` and ticked to
/// their spans by `tick` (value, span), with `x_label_area` px under it for the x axis.
pub(super) fn linear_chart<'a, 'b>(
    area: &'a Area<'b>,
    (x, y): ((f64, f64), (f64, f64)),
    labels: (&str, &str),
    x_label_area: u32,
    tick: fn(f64, f64) -> String,
) -> Result<Chart<'a, 'b, RangedCoordf64>, Box<dyn std::error::Error>> {
    let mut chart = ChartBuilder::on(area)
        .x_label_area_size(x_label_area)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    let (x_span, y_span) = (x.1 - x.0, y.1 - y.0);
    axes(&mut chart, labels, &|v| tick(*v, x_span), &|v| {
        tick(*v, y_span)
    })?;
    Ok(chart)
}

/// The upper `height` px of `area` and the rest.
fn split_at<'a>(area: &Area<'a>, height: u32) -> (Area<'a>, Area<'a>) {
    area.split_vertically(upx(height).min(area.dim_in_pixel().1) as i32)
}

/// `value` of every sample against wingbeats since release, non-finite points left out.
fn against_beats(run: &UnfoldingRun, value: impl Fn(&UnfoldingSample) -> f64) -> Run {
    run.samples
        .iter()
        .map(|s| (s.time * run.frequency_hz, value(s)))
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect()
}

/// Wingbeats from release to the run's last sample.
fn beats_of(run: &UnfoldingRun) -> f64 {
    run.samples
        .last()
        .map_or(0.0, |s| s.time * run.frequency_hz)
}

/// Whether two runs flap alike: the same flap angle at the same wingbeats, sample by sample.
fn same_flap(a: &UnfoldingRun, b: &UnfoldingRun) -> bool {
    a.samples.len() == b.samples.len()
        && a.samples.iter().zip(&b.samples).all(|(p, q)| {
            (p.time * a.frequency_hz - q.time * b.frequency_hz).abs() <= SAME_CURVE
                && (p.flap - q.flap).abs() <= SAME_CURVE
        })
}

/// A horizontal line across `x` at `y`, dashed `dash` px with `gap` px gaps.
fn level_line<X>(
    chart: &mut Chart<X>,
    (x, y): ((f64, f64), f64),
    (dash, gap): (u32, u32),
    colour: RGBColor,
) -> DrawResult
where
    X: Ranged<ValueType = f64>,
{
    chart.draw_series([DashedPathElement::new(
        vec![(x.0, y), (x.1, y)],
        px(dash as i32),
        px(gap as i32),
        colour.stroke_width(upx(2)),
    )])?;
    Ok(())
}

/// A marked point: a square of `colour`, `half` px from its centre to a side, ringed in
/// white.
pub(super) fn square_mark<X>(
    chart: &mut Chart<X>,
    at: (f64, f64),
    colour: RGBColor,
    half: i32,
) -> DrawResult
where
    X: Ranged<ValueType = f64>,
{
    square_mark_on(chart, at, colour, half)
}

/// [`square_mark`] on a chart of any axes.
fn square_mark_on<X, Y>(
    chart: &mut ChartContext<SVGBackend, Cartesian2d<X, Y>>,
    at: (f64, f64),
    colour: RGBColor,
    half: i32,
) -> DrawResult
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart.draw_series([EmptyElement::at(at)
        + Rectangle::new(
            [(-half - px(2), -half - px(2)), (half + px(2), half + px(2))],
            WHITE.filled(),
        )
        + Rectangle::new([(-half, -half), (half, half)], colour.filled())])?;
    Ok(())
}

/// Fold angle (and, in a second panel below, flap angle) in degrees against wingbeats since
/// release, several runs overlaid (first run = the nominal design): the stop dashed, the
/// "unfolded" threshold one degree above it dotted, each run's unfold time marked on its
/// curve. Each run has its own colour, the nominal's bold; flap curves alike in every run are
/// drawn once ("flap (all)"). The key is below both panels.
pub fn fold_curves(
    file: &str,
    title: &str,
    runs: &[(String, &UnfoldingRun)],
) -> Result<String, ReportError> {
    if runs.is_empty() {
        return Err(plot_error(file, "no runs to draw"));
    }
    let folds: Vec<Run> = runs
        .iter()
        .map(|(_, r)| against_beats(r, |s| s.fold.to_degrees()))
        .collect();
    let flaps: Vec<Run> = runs
        .iter()
        .map(|(_, r)| against_beats(r, |s| s.flap.to_degrees()))
        .collect();
    let flap_once = runs.iter().all(|(_, r)| same_flap(runs[0].1, r));
    let end = runs.iter().map(|(_, r)| beats_of(r)).fold(0.0, f64::max);
    let x = (0.0, if end > 0.0 { end } else { 1.0 });
    // The stops of the runs, each once.
    let mut stops: Vec<f64> = Vec::new();
    for (_, r) in runs {
        if r.stop.is_finite() && !stops.iter().any(|s| (s - r.stop).abs() <= SAME_CURVE) {
            stops.push(r.stop);
        }
    }
    let threshold = UNFOLDED_WITHIN.to_degrees();
    let fold_y = padded(
        bounds(
            folds.iter().flatten().map(|p| p.1).chain(
                stops
                    .iter()
                    .flat_map(|s| [s.to_degrees(), s.to_degrees() + threshold]),
            ),
        ),
        0.05,
    );
    let flap_y = padded(bounds(flaps.iter().flatten().map(|p| p.1)), 0.08);
    let colour = |i: usize| RUN_COLOURS[i % RUN_COLOURS.len()];
    let width = |i: usize| if i == 0 { 4 } else { 2 };
    let mut key: Vec<(String, Swatch)> = runs
        .iter()
        .enumerate()
        .map(|(i, (label, r))| {
            let text = match r.unfold_wingbeats() {
                Some(w) => format!("{label}: unfolded after {} wingbeats", num(w, 2)),
                None => format!(
                    "{label}: did not unfold in {} wingbeats",
                    num(beats_of(r), 1)
                ),
            };
            (text, Swatch::Line(colour(i), width(i)))
        })
        .collect();
    let stop_text = match stops.as_slice() {
        [only] => format!("stop, {}°", num(only.to_degrees(), 1)),
        _ => "stops".to_string(),
    };
    key.push((stop_text, Swatch::Dashed(INK)));
    key.push((
        format!("unfolded: within {}° of the stop", num(threshold, 0)),
        Swatch::Dotted(GREY),
    ));
    if runs.iter().any(|(_, r)| r.unfold_wingbeats().is_some()) {
        key.push(("unfold time".to_string(), Swatch::Mark(GREY)));
    }
    if flap_once && runs.len() > 1 {
        key.push(("flap (all)".to_string(), Swatch::Line(INK, 2)));
    }
    let key_h = key_height_px(&key);
    let height = HEADER + FOLD_PANEL + FLAP_PANEL + key_h + 10;
    let subtitle = format!(
        "fold angle 0° straight out, 90° folded back along the body; released at rest at {}°",
        num(
            runs[0]
                .1
                .samples
                .first()
                .map_or(f64::NAN, |s| s.fold.to_degrees()),
            1
        )
    );
    render(file, (WIDTH, height), |root| {
        let area = titled(root, title, &subtitle)?;
        let (upper, rest) = split_at(&area, FOLD_PANEL);
        let (lower, band) = split_at(&rest, FLAP_PANEL);

        let mut chart = linear_chart(
            &upper,
            (x, fold_y),
            ("", "fold angle (deg)"),
            X_LABEL_AREA - upx(15),
            tick,
        )?;
        for stop in &stops {
            let stop = stop.to_degrees();
            level_line(&mut chart, (x, stop), (5, 3), INK)?;
            level_line(&mut chart, (x, stop + threshold), (2, 3), GREY)?;
        }
        // The nominal first and bold: a run that follows it shows inside it.
        for (i, fold) in folds.iter().enumerate() {
            chart.draw_series([PathElement::new(
                fold.clone(),
                colour(i).stroke_width(upx(width(i))),
            )])?;
        }
        for (i, (_, r)) in runs.iter().enumerate().rev() {
            if let Some(w) = r.unfold_wingbeats() {
                let at = (w, (r.stop + UNFOLDED_WITHIN).to_degrees());
                if at.0.is_finite() && at.1.is_finite() {
                    square_mark(&mut chart, at, colour(i), px(4))?;
                }
            }
        }

        let mut chart = linear_chart(
            &lower,
            (x, flap_y),
            ("wingbeats since release", "flap angle (deg)"),
            X_LABEL_AREA,
            tick,
        )?;
        if flap_y.0 < 0.0 && flap_y.1 > 0.0 {
            chart.draw_series([PathElement::new(
                vec![(x.0, 0.0), (x.1, 0.0)],
                GREY.stroke_width(upx(1)),
            )])?;
        }
        if flap_once {
            let ink = if runs.len() > 1 { INK } else { colour(0) };
            chart.draw_series([PathElement::new(flaps[0].clone(), ink.stroke_width(upx(2)))])?;
        } else {
            for (i, flap) in flaps.iter().enumerate() {
                chart.draw_series([PathElement::new(
                    flap.clone(),
                    colour(i).stroke_width(upx(width(i))),
                )])?;
            }
        }
        key_below(&band, &key)
    })
}

/// The fold-acceleration terms of one run (flapping, gravity, aero, contact, wrist; a term
/// that is zero throughout is left out) and their total, rad/s², against wingbeats since
/// release. The y range is 1.3 times the largest |value| of the flapping, gravity, aero and
/// wrist terms: the contact and total curves are cut to it, and the subtitle gives the largest
/// contact value when its peaks are cut. The unfold time is a vertical line.
pub fn fold_terms(file: &str, title: &str, run: &UnfoldingRun) -> Result<String, ReportError> {
    // (name, colour, value, whether it sets the y range)
    type Term = (&'static str, RGBColor, fn(&UnfoldingSample) -> f64, bool);
    let terms: [Term; 5] = [
        (
            "flapping (centrifugal)",
            FLAPPING,
            |s| s.terms.flapping,
            true,
        ),
        ("gravity", GRAVITY, |s| s.terms.gravity, true),
        ("air on the hand", AERO, |s| s.terms.aero, true),
        ("wrist spring and damper", WRIST, |s| s.terms.wrist, true),
        (
            "contact with the stops",
            CONTACT,
            |s| s.terms.contact,
            false,
        ),
    ];
    let shown: Vec<(&str, RGBColor, Run, bool)> = terms
        .iter()
        .map(|&(name, colour, value, ranged)| (name, colour, against_beats(run, value), ranged))
        .filter(|(_, _, r, _)| r.iter().any(|p| p.1 != 0.0))
        .collect();
    let total = against_beats(run, |s| s.terms.total());
    let largest = |r: &Run| r.iter().fold(0.0_f64, |m, p| m.max(p.1.abs()));
    let mut limit = 1.3
        * shown
            .iter()
            .filter(|t| t.3)
            .map(|t| largest(&t.2))
            .fold(0.0, f64::max);
    if !(limit > 0.0 && limit.is_finite()) {
        limit = 1.05 * largest(&total);
    }
    if !(limit > 0.0 && limit.is_finite()) {
        limit = 1.0;
    }
    let y = (-limit, limit);
    let end = beats_of(run);
    let x = (0.0, if end > 0.0 { end } else { 1.0 });
    // The contact value of largest magnitude, signed.
    let contact_peak = run
        .samples
        .iter()
        .map(|s| s.terms.contact)
        .filter(|v| v.is_finite())
        .fold(0.0_f64, |m, v| if v.abs() > m.abs() { v } else { m });
    let mut subtitle = format!(
        "fold acceleration by cause, flapping at {} Hz, {SAMPLES_PER_BEAT} samples per wingbeat",
        num(run.frequency_hz, 1)
    );
    if contact_peak.abs() > limit {
        subtitle.push_str(&format!(
            "; contact peaks are clipped (largest contact term {} rad/s²)",
            significant(contact_peak, 3)
        ));
    }
    let mut key: Vec<(String, Swatch)> = shown
        .iter()
        .map(|(name, colour, _, _)| (name.to_string(), Swatch::Line(*colour, 2)))
        .collect();
    key.push(("total".to_string(), Swatch::Line(INK, 4)));
    let unfold = run.unfold_wingbeats().filter(|w| w.is_finite());
    if let Some(w) = unfold {
        key.push((
            format!("unfolded after {} wingbeats", num(w, 2)),
            Swatch::Dashed(GREY),
        ));
    }
    let key_h = key_height_px(&key);
    render(file, (WIDTH, HEADER + PANEL + key_h + 10), |root| {
        let area = titled(root, title, &subtitle)?;
        let (plot, band) = split_at(&area, PANEL);
        let mut chart = linear_chart(
            &plot,
            (x, y),
            ("wingbeats since release", "fold acceleration (rad/s²)"),
            X_LABEL_AREA,
            tick,
        )?;
        chart.draw_series([PathElement::new(
            vec![(x.0, 0.0), (x.1, 0.0)],
            GREY.stroke_width(upx(1)),
        )])?;
        if let Some(w) = unfold {
            chart.draw_series([DashedPathElement::new(
                vec![(w, y.0), (w, y.1)],
                px(5),
                px(3),
                GREY.stroke_width(upx(2)),
            )])?;
        }
        // The total first and bold: a term equal to it shows inside it.
        for piece in clip(&total, x, y) {
            chart.draw_series([PathElement::new(piece, INK.stroke_width(upx(4)))])?;
        }
        for (_, colour, r, _) in &shown {
            for piece in clip(r, x, y) {
                chart.draw_series([PathElement::new(piece, colour.stroke_width(upx(2)))])?;
            }
        }
        key_below(&band, &key)
    })
}

/// A point of the hand at `u` along its leading edge from the wrist and `v` along its chord
/// (forward positive) at flap `phi` and fold `theta`, in body axes (X forward, Y outboard,
/// Z up): `R_x(phi) [L_a Y + R_z(theta) (v X + u Y)]`.
fn hand_point(arm: f64, phi: f64, theta: f64, u: f64, v: f64) -> [f64; 3] {
    let (st, ct) = theta.sin_cos();
    let x = ct * v - st * u;
    let y = st * v + ct * u + arm;
    let (sp, cp) = phi.sin_cos();
    [x, cp * y, sp * y]
}

/// A point of the arm at `r` along its span and `v` along its chord, at flap `phi`.
fn arm_point(phi: f64, r: f64, v: f64) -> [f64; 3] {
    let (sp, cp) = phi.sin_cos();
    [v, cp * r, sp * r]
}

/// One frame of the animation in body axes (m): the corners of the arm and of the hand, the
/// leading edge's root and tip first, then the trailing edge's tip and root (so `hand[0]` is
/// the wrist and `hand[1]` the hand's tip).
struct Pose {
    arm: [[f64; 3]; 4],
    hand: [[f64; 3]; 4],
}

impl Pose {
    fn of(wing: &UnfoldingWing, s: &UnfoldingSample) -> Pose {
        let (a, h, c) = (wing.arm_length, wing.hand_length, wing.chord);
        let (phi, theta) = (s.flap, s.fold);
        Pose {
            arm: [
                arm_point(phi, 0.0, 0.0),
                arm_point(phi, a, 0.0),
                arm_point(phi, a, -c),
                arm_point(phi, 0.0, -c),
            ],
            hand: [
                hand_point(a, phi, theta, 0.0, 0.0),
                hand_point(a, phi, theta, h, 0.0),
                hand_point(a, phi, theta, h, -c),
                hand_point(a, phi, theta, 0.0, -c),
            ],
        }
    }

    fn finite(&self) -> bool {
        self.arm
            .iter()
            .chain(&self.hand)
            .flatten()
            .all(|v| v.is_finite())
    }
}

/// A view of the animation: which body axis is drawn up the page, and where the view lies on
/// the page.
struct View {
    /// Index of the body axis drawn up the page (0: X, 2: Z); Y is always across.
    up: usize,
    /// Page position of the view's left edge and top edge, px.
    left: f64,
    top: f64,
    /// Body-axis values at the view's left edge and top edge, m.
    y_left: f64,
    up_top: f64,
    /// Y runs to the left (the top view seen from above), from `y_right` at the right edge.
    flip: bool,
    y_right: f64,
    /// px per m.
    scale: f64,
}

impl View {
    /// The page position of a point in body axes, px.
    fn page(&self, p: &[f64; 3]) -> (f64, f64) {
        let across = if self.flip {
            self.y_right - p[1]
        } else {
            p[1] - self.y_left
        };
        (
            self.left + self.scale * across,
            self.top + self.scale * (self.up_top - p[self.up]),
        )
    }

    /// Points in body axes as an SVG points list.
    fn points(&self, ps: &[[f64; 3]]) -> String {
        ps.iter()
            .map(|p| {
                let (x, y) = self.page(p);
                format!("{},{}", num(x, 1), num(y, 1))
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The length of a scale bar: the longest of 1, 2 and 5 times a power of ten, from ten to
/// the `lowest` up to 5000, not longer than `most`; `fallback` when none is.
pub(super) fn scale_bar_length(most: f64, lowest: i32, fallback: f64) -> f64 {
    let mut best = fallback;
    for power in lowest..4 {
        for step in [1.0, 2.0, 5.0] {
            let length = step * 10f64.powi(power);
            if length <= most {
                best = length;
            }
        }
    }
    best
}

/// A scale bar `bar_px` long ending at `right`, its ends raised, 5 px above the baseline
/// `text_y` of its `label`, which is written to its left; page positions to `decimals`.
pub(super) fn write_scale_bar(
    out: &mut String,
    (right, text_y): (f64, f64),
    bar_px: f64,
    decimals: usize,
    label: &str,
) -> std::fmt::Result {
    let ink = hex(INK);
    let bar_y = text_y - 5.0;
    writeln!(
        out,
        r#"<polyline class="scale-bar" points="{a},{} {a},{y} {b},{y} {b},{}" fill="none" stroke="{ink}" stroke-width="2"/>"#,
        num(bar_y - 5.0, decimals),
        num(bar_y - 5.0, decimals),
        a = num(right - bar_px, decimals),
        b = num(right, decimals),
        y = num(bar_y, decimals)
    )?;
    writeln!(
        out,
        r#"<text x="{}" y="{}" font-family="sans-serif" font-size="13" text-anchor="end" fill="{ink}">{label}</text>"#,
        num(right - bar_px - 8.0, decimals),
        num(text_y, 1),
    )
}

/// A reading of an animation, `text` with class `class` at (`x`, `y`), shown while its frame
/// at `at` (a fraction of the loop of `dur`) is the nearest: from halfway after the reading
/// `before` (from the start without one) to halfway before the one `after` (to the end).
pub(super) fn write_reading(
    out: &mut String,
    (class, text): (&str, &str),
    (x, y): (f64, f64),
    dur: &str,
    (before, at, after): (Option<f64>, f64, Option<f64>),
) -> std::fmt::Result {
    let from = before.map_or(0.0, |b| 0.5 * (b + at));
    let to = after.map_or(1.0, |a| 0.5 * (at + a));
    let (values, keys) = match (before.is_none(), after.is_none()) {
        (true, _) => ("visible;hidden".to_string(), format!("0;{}", num(to, 5))),
        (false, true) => ("hidden;visible".to_string(), format!("0;{}", num(from, 5))),
        _ => (
            "hidden;visible;hidden".to_string(),
            format!("0;{};{}", num(from, 5), num(to, 5)),
        ),
    };
    writeln!(
        out,
        r#"<text class="{class}" x="{}" y="{}" font-family="sans-serif" font-size="14" fill="{}" visibility="{}">{text}<animate attributeName="visibility" dur="{dur}" repeatCount="indefinite" calcMode="discrete" keyTimes="{keys}" values="{values}"/></text>"#,
        num(x, 1),
        num(y, 1),
        hex(INK),
        if before.is_none() {
            "visible"
        } else {
            "hidden"
        },
    )
}

/// An animated (SMIL, looping) top view and front view of arm and hand over the run, side by
/// side at one equal scale: every second sample is a frame, played at 1.5 s per wingbeat.
/// The body axes are right-handed with X forward and Z up, so Y outboard is the left wing:
/// seen from above with X forward up the page it reaches to the left, and seen from ahead
/// (the front view, looking aft along -X, Z up) to the right. The arm and the hand are translucent outlines in their own
/// colours with their leading edges bold, the hand tip's path is faint, the flap axis is
/// dash-dotted (seen end on in the front view) and the body a grey bar along X. Below the
/// views: the run's progress, the wingbeats and fold angle of the frame shown, a scale bar in
/// mm and a key.
pub fn unfolding_animation(
    file: &str,
    title: &str,
    wing: &UnfoldingWing,
    run: &UnfoldingRun,
) -> Result<String, ReportError> {
    let n = run.samples.len();
    let mut picked: Vec<usize> = (0..n).step_by(2).collect();
    if n > 0 && picked.last() != Some(&(n - 1)) {
        picked.push(n - 1);
    }
    let frames: Vec<(&UnfoldingSample, Pose)> = picked
        .iter()
        .map(|&k| (&run.samples[k], Pose::of(wing, &run.samples[k])))
        .filter(|(s, p)| p.finite() && s.time.is_finite() && s.fold.is_finite())
        .collect();
    if frames.len() < 2 {
        return Err(plot_error(
            file,
            "the run has fewer than two drawable samples",
        ));
    }
    let mut out = String::new();
    write_animation(&mut out, title, wing, run, &frames)
        .map_err(|e| plot_error(file, &e.to_string()))?;
    Ok(out)
}

fn write_animation(
    out: &mut String,
    title: &str,
    wing: &UnfoldingWing,
    run: &UnfoldingRun,
    frames: &[(&UnfoldingSample, Pose)],
) -> std::fmt::Result {
    let f_hz = run.frequency_hz;
    let c = wing.chord;
    let body = ([-1.25 * c, 0.0, 0.0], [0.25 * c, 0.0, 0.0]);
    // Extents in body axes over every frame, the body and the flap axis included.
    let all = || {
        frames
            .iter()
            .flat_map(|(_, p)| p.arm.iter().chain(&p.hand))
            .chain([&body.0, &body.1])
    };
    let range = |axis: usize| {
        let (lo, hi) = padded(bounds(all().map(|p| p[axis]).chain([0.0])), 0.06);
        (lo, hi)
    };
    let (y, x, z) = (range(1), range(0), range(2));
    let view_w = 0.5 * (PAGE_WIDTH - 2.0 * PAGE_SIDE - VIEW_GAP);
    let scale = (view_w / (y.1 - y.0)).min(MAX_VIEW_HEIGHT / (x.1 - x.0).max(z.1 - z.0));
    let view_h = scale * (x.1 - x.0).max(z.1 - z.0);
    let view_top = HEADER as f64 + 28.0;
    // Each view centred in its box.
    let centred = |left: f64, up: usize, r: (f64, f64), flip: bool| View {
        up,
        left: left + 0.5 * (view_w - scale * (y.1 - y.0)),
        top: view_top,
        y_left: y.0,
        up_top: 0.5 * (r.0 + r.1) + 0.5 * view_h / scale,
        flip,
        y_right: y.1,
        scale,
    };
    let views = [
        centred(PAGE_SIDE, 0, x, true),
        centred(PAGE_SIDE + view_w + VIEW_GAP, 2, z, false),
    ];
    let footer_top = view_top + view_h + 14.0;
    let height = footer_top + 76.0;
    let beats = |s: &UnfoldingSample| s.time * f_hz;
    let (t0, t1) = (beats(frames[0].0), beats(frames[frames.len() - 1].0));
    let played = (SECONDS_PER_WINGBEAT * (t1 - t0)).max(SECONDS_PER_WINGBEAT);
    let dur = format!("{}s", plain((played * 1e3).round() / 1e3));
    let times: Vec<f64> = frames
        .iter()
        .map(|(s, _)| ((beats(s) - t0) / (t1 - t0)).clamp(0.0, 1.0))
        .collect();
    let key_times = key_times(&times, 5);
    let animate =
        |attribute: &str, values: String| animate_element(attribute, &dur, &key_times, &values);
    let unfold = match run.unfold_wingbeats() {
        Some(w) => format!("unfolded after {} wingbeats", num(w, 2)),
        None => "did not unfold".to_string(),
    };
    let caption = format!(
        "{} wingbeats at {} Hz since release, {unfold}; shown at {} s per wingbeat, looping",
        num(t1 - t0, 1),
        num(f_hz, 1),
        num(SECONDS_PER_WINGBEAT, 1)
    );
    let (ink, grey, light) = (hex(INK), hex(GREY), hex(LIGHT_GREY));
    svg_head(
        out,
        (PAGE_WIDTH, height),
        title,
        &format!("{title}: {caption}"),
        &[(&caption, 48)],
    )?;
    let names = [
        "top view, from above: X forward up, Y outboard to the left",
        "front view, looking aft: Z up, Y outboard to the right",
    ];
    let (arm_c, hand_c) = (hex(ARM), hex(HAND));
    for (k, (view, name)) in views.iter().zip(names).enumerate() {
        let left = PAGE_SIDE + k as f64 * (view_w + VIEW_GAP);
        writeln!(
            out,
            r#"<text x="{}" y="{}" font-family="sans-serif" font-size="14" text-anchor="middle" fill="{ink}">{name}</text>"#,
            num(left + 0.5 * view_w, 1),
            num(view_top - 10.0, 1)
        )?;
        writeln!(
            out,
            r#"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="{light}" stroke-width="1"/>"#,
            num(left, 1),
            num(view_top, 1),
            num(view_w, 1),
            num(view_h, 1)
        )?;
        // The flap axis and the body.
        if view.up == 0 {
            let (ax, top) = view.page(&[x.1, 0.0, 0.0]);
            let (_, bottom) = view.page(&[x.0, 0.0, 0.0]);
            writeln!(
                out,
                r#"<line class="flap-axis" x1="{ax}" y1="{}" x2="{ax}" y2="{}" stroke="{grey}" stroke-width="1" stroke-dasharray="9 3 2 3"/>"#,
                num(top, 1),
                num(bottom, 1),
                ax = num(ax, 1)
            )?;
            let ((bx, by0), (_, by1)) = (view.page(&body.0), view.page(&body.1));
            writeln!(
                out,
                r#"<line class="body" x1="{bx}" y1="{}" x2="{bx}" y2="{}" stroke="{grey}" stroke-width="7" stroke-linecap="round"/>"#,
                num(by0, 1),
                num(by1, 1),
                bx = num(bx, 1)
            )?;
        } else {
            let (ox, oy) = view.page(&[0.0, 0.0, 0.0]);
            writeln!(
                out,
                r#"<circle class="body" cx="{}" cy="{}" r="8" fill="{grey}"/>"#,
                num(ox, 1),
                num(oy, 1)
            )?;
            writeln!(
                out,
                r##"<circle class="flap-axis" cx="{}" cy="{}" r="4" fill="#FFFFFF" stroke="{ink}" stroke-width="1.5"/>"##,
                num(ox, 1),
                num(oy, 1)
            )?;
        }
        // The hand tip's path over the run.
        let tip: Vec<[f64; 3]> = frames.iter().map(|(_, p)| p.hand[1]).collect();
        writeln!(
            out,
            r#"<polyline class="tip-path" points="{}" fill="none" stroke="{hand_c}" stroke-opacity="0.35" stroke-width="1.2"/>"#,
            view.points(&tip)
        )?;
        let outline = |shape: &dyn Fn(&Pose) -> Vec<[f64; 3]>| {
            frames
                .iter()
                .map(|(_, p)| view.points(&shape(p)))
                .collect::<Vec<_>>()
                .join(";")
        };
        let first = &frames[0].1;
        for (part, colour, shape) in [
            (
                "arm",
                &arm_c,
                (|p: &Pose| p.arm.to_vec()) as fn(&Pose) -> Vec<[f64; 3]>,
            ),
            ("hand", &hand_c, |p: &Pose| p.hand.to_vec()),
        ] {
            writeln!(
                out,
                r#"<polygon class="{part}" points="{}" fill="{colour}" fill-opacity="0.22" stroke="{colour}" stroke-width="1.5" stroke-linejoin="round">"#,
                view.points(&shape(first))
            )?;
            writeln!(out, "{}", animate("points", outline(&shape)))?;
            writeln!(out, "</polygon>")?;
        }
        for (part, colour, edge) in [
            (
                "arm",
                &arm_c,
                (|p: &Pose| p.arm[..2].to_vec()) as fn(&Pose) -> Vec<[f64; 3]>,
            ),
            ("hand", &hand_c, |p: &Pose| p.hand[..2].to_vec()),
        ] {
            writeln!(
                out,
                r#"<polyline class="{part}-leading-edge" points="{}" fill="none" stroke="{colour}" stroke-width="4" stroke-linecap="round">"#,
                view.points(&edge(first))
            )?;
            writeln!(out, "{}", animate("points", outline(&edge)))?;
            writeln!(out, "</polyline>")?;
        }
        // The wrist pin.
        let coordinate = |axis: usize| {
            frames
                .iter()
                .map(|(_, p)| {
                    let q = view.page(&p.hand[0]);
                    num(if axis == 0 { q.0 } else { q.1 }, 1)
                })
                .collect::<Vec<_>>()
                .join(";")
        };
        let (wx, wy) = view.page(&first.hand[0]);
        writeln!(
            out,
            r##"<circle class="wrist" cx="{}" cy="{}" r="3.5" fill="#FFFFFF" stroke="{ink}" stroke-width="1.5">"##,
            num(wx, 1),
            num(wy, 1)
        )?;
        writeln!(out, "{}", animate("cx", coordinate(0)))?;
        writeln!(out, "{}", animate("cy", coordinate(1)))?;
        writeln!(out, "</circle>")?;
    }

    // The run's progress.
    let bar_w = PAGE_WIDTH - 2.0 * PAGE_SIDE;
    progress_bar(out, (PAGE_SIDE, footer_top), bar_w, &dur, &grey)?;
    // The frame's wingbeats and fold angle: one text per frame, shown from halfway after the
    // frame before to halfway before the next.
    let text_y = footer_top + 27.0;
    for (i, (s, _)) in frames.iter().enumerate() {
        let text = format!(
            "wingbeats since release {}, fold {}°",
            num(beats(s) - t0, 2),
            num(s.fold.to_degrees(), 1)
        );
        write_reading(
            out,
            ("status", &text),
            (PAGE_SIDE, text_y),
            &dur,
            (
                i.checked_sub(1).map(|j| times[j]),
                times[i],
                times.get(i + 1).copied(),
            ),
        )?;
    }
    // The scale bar, at the right.
    let bar_mm = scale_bar_length(0.25 * view_w / (scale * 1e-3), -1, 1.0);
    let bar_px = bar_mm * 1e-3 * scale;
    let label = format!("{} mm", num(bar_mm, if bar_mm < 1.0 { 1 } else { 0 }));
    write_scale_bar(out, (PAGE_WIDTH - PAGE_SIDE, text_y), bar_px, 1, &label)?;
    // The key.
    let key_y = footer_top + 52.0;
    let mut at = PAGE_SIDE;
    let entries: [(&str, String, &str); 4] = [
        ("arm (leading edge bold)", arm_c.clone(), "fill"),
        ("hand (leading edge bold)", hand_c.clone(), "fill"),
        ("path of the hand's tip", hand_c.clone(), "path"),
        ("flap axis X and body", grey.clone(), "axis"),
    ];
    for (text, colour, kind) in entries {
        match kind {
            "fill" => writeln!(
                out,
                r#"<rect x="{}" y="{}" width="24" height="10" fill="{colour}" fill-opacity="0.22" stroke="{colour}" stroke-width="1.5"/>"#,
                num(at, 1),
                num(key_y - 9.0, 1)
            )?,
            "path" => writeln!(
                out,
                r#"<line x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="{colour}" stroke-opacity="0.35" stroke-width="1.5"/>"#,
                num(at, 1),
                num(at + 24.0, 1),
                y = num(key_y - 4.0, 1)
            )?,
            _ => writeln!(
                out,
                r#"<line x1="{}" y1="{y}" x2="{}" y2="{y}" stroke="{colour}" stroke-width="1" stroke-dasharray="9 3 2 3"/>"#,
                num(at, 1),
                num(at + 24.0, 1),
                y = num(key_y - 4.0, 1)
            )?,
        }
        writeln!(
            out,
            r#"<text x="{}" y="{}" font-family="sans-serif" font-size="13" fill="{ink}">{}</text>"#,
            num(at + 32.0, 1),
            num(key_y, 1),
            escape(text)
        )?;
        at += 32.0
            + f64::from(super::plot::text_width(text, 13.0 * 1.24)) / f64::from(super::plot::FINE)
            + 24.0;
    }
    writeln!(out, "</svg>")
}

/// A point of a sweep: (value, simulated unfold wingbeats, estimate).
type SweepPoint = (f64, Option<f64>, Option<f64>);

/// One sweep: the simulated unfold time (wingbeats, solid with round markers) and the
/// first-principles estimate (dashed with square markers) against the swept value. A point
/// without a value is left out (its line broken there), and the subtitle says how many.
/// `points`: (value in the key's unit, simulated unfold wingbeats if it unfolded, estimate if
/// any).
pub fn sweep_plot(
    file: &str,
    title: &str,
    x_label: &str,
    points: &[(f64, Option<f64>, Option<f64>)],
) -> Result<String, ReportError> {
    let mut sorted: Vec<SweepPoint> = points.iter().copied().filter(|p| p.0.is_finite()).collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Runs of consecutive points that have a value; the rest left out.
    let runs_of = |pick: fn(&SweepPoint) -> Option<f64>| {
        let mut runs: Vec<Run> = vec![Vec::new()];
        for p in &sorted {
            match pick(p).filter(|v| v.is_finite()) {
                Some(v) => {
                    if let Some(run) = runs.last_mut() {
                        run.push((p.0, v));
                    }
                }
                None => {
                    if runs.last().is_some_and(|r| !r.is_empty()) {
                        runs.push(Vec::new());
                    }
                }
            }
        }
        runs.retain(|r| !r.is_empty());
        runs
    };
    let simulated = runs_of(|p| p.1);
    let estimate = runs_of(|p| p.2);
    let missing = |pick: fn(&SweepPoint) -> Option<f64>| {
        sorted
            .iter()
            .filter(|p| !pick(p).is_some_and(f64::is_finite))
            .count()
    };
    let (no_run, no_estimate) = (missing(|p| p.1), missing(|p| p.2));
    let x = padded(bounds(sorted.iter().map(|p| p.0)), 0.05);
    let top =
        bounds(simulated.iter().chain(&estimate).flatten().map(|p| p.1)).map_or(1.0, |(_, hi)| hi);
    let y = (0.0, if top > 0.0 { 1.1 * top } else { 1.0 });
    let mut notes = vec![format!(
        "{} points; estimate: the cycle-mean centrifugal moment alone, by the energy integral",
        sorted.len()
    )];
    if no_run > 0 {
        notes.push(format!(
            "{no_run} of them did not unfold within the simulated wingbeats (left out)"
        ));
    }
    if no_estimate > 0 {
        notes.push(format!("{no_estimate} without an estimate (left out)"));
    }
    let subtitle = notes.join("; ");
    let key = vec![
        (
            "simulated unfold time".to_string(),
            Swatch::Line(SIMULATED, 2),
        ),
        (
            "first-principles estimate".to_string(),
            Swatch::Dashed(ESTIMATE),
        ),
    ];
    let key_h = key_height_px(&key);
    render(file, (WIDTH, HEADER + PANEL + key_h + 10), |root| {
        let area = titled(root, title, &subtitle)?;
        let (plot, band) = split_at(&area, PANEL);
        let mut chart = linear_chart(
            &plot,
            (x, y),
            (x_label, "unfold time (wingbeats)"),
            X_LABEL_AREA,
            tick,
        )?;
        for run in &estimate {
            chart.draw_series([DashedPathElement::new(
                run.clone(),
                px(7),
                px(4),
                ESTIMATE.stroke_width(upx(2)),
            )])?;
            for &p in run {
                square_mark(&mut chart, p, ESTIMATE, px(3))?;
            }
        }
        for run in &simulated {
            chart.draw_series([PathElement::new(
                run.clone(),
                SIMULATED.stroke_width(upx(2)),
            )])?;
            chart.draw_series(run.iter().map(|&p| {
                EmptyElement::at(p)
                    + Circle::new((0, 0), upx(6), WHITE.filled())
                    + Circle::new((0, 0), upx(4), SIMULATED.filled())
            }))?;
        }
        key_below(&band, &key)
    })
}

/// The constant `C` of `wingbeats = C / sqrt(|pi_1|)` by least squares through the origin in
/// `1 / sqrt(|pi_1|)`; `None` without a point.
fn scaling_constant(points: &[(f64, f64)]) -> Option<f64> {
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(sxy, sxx), &(p, w)| {
        let s = 1.0 / p.sqrt();
        (sxy + s * w, sxx + s * s)
    });
    (sxx > 0.0).then(|| sxy / sxx).filter(|c| c.is_finite())
}

/// A logarithmic axis from `.0` to `.1` (both positive), ticked at 1, 2 and 5 times the
/// powers of ten in it (every integer multiple where it spans little, fewer where it spans
/// many decades), light grid lines at every integer multiple.
#[derive(Clone)]
struct LogAxis(f64, f64);

impl LogAxis {
    /// The multiples of `factors` times the powers of ten inside the axis, increasing.
    fn multiples(&self, factors: &[f64], every_decade: i32) -> Vec<f64> {
        let (lo, hi) = (self.0.min(self.1), self.0.max(self.1));
        if !(lo > 0.0 && hi.is_finite()) {
            return Vec::new();
        }
        let (first, last) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
        (first..=last)
            .filter(|k| k.rem_euclid(every_decade.max(1)) == 0)
            .flat_map(|k| factors.iter().map(move |m| m * 10f64.powi(k)))
            .filter(|v| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9))
            .collect()
    }
}

impl Ranged for LogAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let t = if *value > 0.0 {
            (value / self.0).ln() / (self.1 / self.0).ln()
        } else {
            -1.0
        };
        let t = if t.is_finite() {
            t.clamp(-1.0, 2.0)
        } else {
            0.0
        };
        limit.0 + (t * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        let most = hint.max_num_points();
        let every: Vec<f64> = (1..10).map(f64::from).collect();
        if hint.weight().allow_light_points() {
            let light = self.multiples(&every, 1);
            if light.len() <= most {
                return light;
            }
        }
        let fine = self.multiples(&[1.0, 2.0, 5.0], 1);
        if fine.len() < 4 {
            let all = self.multiples(&every, 1);
            if all.len() <= most {
                return all;
            }
        }
        if fine.len() <= most {
            return fine;
        }
        (1..12)
            .map(|every_decade| self.multiples(&[1.0], every_decade))
            .find(|ticks| ticks.len() <= most.max(2))
            .unwrap_or_default()
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.0..self.1
    }
}

/// What the scatter of [`dimensionless`] draws.
struct Scatter<'a> {
    /// (|pi_1|, wingbeats, colour).
    points: &'a [(f64, f64, RGBColor)],
    /// The fitted curve.
    fit: &'a Run,
}

fn draw_scatter<X, Y>(
    chart: &mut ChartContext<SVGBackend, Cartesian2d<X, Y>>,
    s: &Scatter,
    ticks: (Tick, Tick),
) -> DrawResult
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    axes(
        chart,
        (
            "|π₁| (Stowers & Lentink 2015 eq. 10, f_fold = f_flap)",
            "unfold time (wingbeats)",
        ),
        ticks.0,
        ticks.1,
    )?;
    chart.draw_series([DashedPathElement::new(
        s.fit.clone(),
        px(7),
        px(4),
        INK.stroke_width(upx(2)),
    )])?;
    for &(p, w, colour) in s.points {
        square_mark_on(chart, (p, w), colour, px(4))?;
    }
    Ok(())
}

/// Simulated unfold wingbeats against |pi_1| over every sweep point, markers coloured by
/// sweep, with the dimensional-analysis scaling `wingbeats = C / sqrt(|pi_1|)` fitted by least
/// squares through the origin in `1 / sqrt(|pi_1|)` (C in the key). Both axes are logarithmic
/// when |pi_1| spans a decade, else linear. `points`: (|pi_1|, wingbeats, sweep label).
pub fn dimensionless(
    file: &str,
    title: &str,
    points: &[(f64, f64, String)],
) -> Result<String, ReportError> {
    let kept: Vec<&(f64, f64, String)> = points
        .iter()
        .filter(|p| p.0.is_finite() && p.0 > 0.0 && p.1.is_finite() && p.1 > 0.0)
        .collect();
    let mut labels: Vec<&str> = Vec::new();
    for p in &kept {
        if !labels.contains(&p.2.as_str()) {
            labels.push(&p.2);
        }
    }
    let colour_of = |label: &str| {
        let i = labels.iter().position(|l| *l == label).unwrap_or(0);
        RUN_COLOURS[i % RUN_COLOURS.len()]
    };
    let coloured: Vec<(f64, f64, RGBColor)> =
        kept.iter().map(|p| (p.0, p.1, colour_of(&p.2))).collect();
    let pairs: Vec<(f64, f64)> = kept.iter().map(|p| (p.0, p.1)).collect();
    let fit_c = scaling_constant(&pairs);
    let (p_lo, p_hi) = bounds(pairs.iter().map(|p| p.0)).unwrap_or((0.1, 1.0));
    let logarithmic = p_hi >= 10.0 * p_lo;
    let (x, y) = if logarithmic {
        let w = bounds(pairs.iter().map(|p| p.1)).unwrap_or((1.0, 10.0));
        let w = (
            w.0.min(fit_c.map_or(w.0, |c| c / p_hi.sqrt())),
            w.1.max(fit_c.map_or(w.1, |c| c / p_lo.sqrt())),
        );
        ((p_lo / 1.3, p_hi * 1.3), (w.0 / 1.25, w.1 * 1.25))
    } else {
        let x = padded(Some((p_lo, p_hi)), 0.06);
        let x = (x.0.max(0.5 * p_lo), x.1);
        let top = bounds(pairs.iter().map(|p| p.1)).map_or(1.0, |b| b.1);
        let top = fit_c.map_or(top, |c| top.max(c / x.0.sqrt()));
        (x, (0.0, 1.1 * top))
    };
    let fit: Run = fit_c.map_or_else(Vec::new, |c| {
        (0..=120)
            .map(|k| {
                let t = k as f64 / 120.0;
                let p = if logarithmic {
                    x.0 * (x.1 / x.0).powf(t)
                } else {
                    x.0 + (x.1 - x.0) * t
                };
                (p, c / p.sqrt())
            })
            .filter(|q| q.1 >= y.0 && q.1 <= y.1)
            .collect()
    });
    let mut key: Vec<(String, Swatch)> = labels
        .iter()
        .map(|l| (l.to_string(), Swatch::Mark(colour_of(l))))
        .collect();
    key.push((
        match fit_c {
            Some(c) => format!(
                "fit: wingbeats = C / √|π₁|, C = {} (least squares)",
                significant(c, 3)
            ),
            None => "no points to fit".to_string(),
        },
        Swatch::Dashed(INK),
    ));
    let subtitle = format!(
        "{} points of {} sweeps that unfolded; {} axes",
        kept.len(),
        labels.len(),
        if logarithmic { "logarithmic" } else { "linear" }
    );
    let key_h = key_height_px(&key);
    let scatter = Scatter {
        points: &coloured,
        fit: &fit,
    };
    render(file, (WIDTH, HEADER + PANEL + key_h + 10), |root| {
        let area = titled(root, title, &subtitle)?;
        let (plot, band) = split_at(&area, PANEL);
        let mut builder = ChartBuilder::on(&plot);
        builder
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA);
        if logarithmic {
            let mut chart = builder.build_cartesian_2d(LogAxis(x.0, x.1), LogAxis(y.0, y.1))?;
            draw_scatter(&mut chart, &scatter, (&|v| log_tick(*v), &|v| log_tick(*v)))?;
        } else {
            let mut chart = builder.build_cartesian_2d(x.0..x.1, y.0..y.1)?;
            let (x_span, y_span) = (x.1 - x.0, y.1 - y.0);
            draw_scatter(
                &mut chart,
                &scatter,
                (&|v| tick(*v, x_span), &|v| tick(*v, y_span)),
            )?;
        }
        key_below(&band, &key)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::unfolding::{FlapLaw, MassMoments};
    use std::f64::consts::FRAC_PI_2;

    const ARM_LENGTH: f64 = 0.08;
    const HAND_LENGTH: f64 = 0.12;
    const CHORD: f64 = 0.08;

    fn wing() -> UnfoldingWing {
        let hand = MassMoments::leading_edge(2e-4, HAND_LENGTH).plus(MassMoments::membrane(
            7e-5,
            HAND_LENGTH,
            CHORD,
        ));
        let flap = FlapLaw::Sinusoid {
            amplitude: 0.35,
            offset: 0.1,
        };
        let mut wing = UnfoldingWing::bare((ARM_LENGTH, HAND_LENGTH, CHORD), hand, flap, 14.0);
        wing.contact_stiffness = 2.0;
        wing.contact_damping = 4e-3;
        wing
    }

    fn run() -> UnfoldingRun {
        wing().simulate().unwrap()
    }

    /// Starts as SVG, names its title, holds only finite numbers and no negative zero.
    fn check(svg: &str, title: &str) {
        assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"));
        assert!(svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains(title), "{title}");
        assert!(!svg.contains("NaN") && !svg.contains("inf"));
        for bad in [
            ">-0<", ">-0.0<", ">-0.00<", "\"-0.0\"", " -0.0 ", ",-0.0 ", "=\"-0\"",
        ] {
            assert!(!svg.contains(bad), "{bad}");
        }
    }

    #[test]
    fn fold_curves_overlay_runs_and_draw_a_shared_flap_once() {
        let nominal = run();
        let mut stiff = wing();
        stiff.hand = MassMoments::leading_edge(3e-4, HAND_LENGTH);
        let other = stiff.simulate().unwrap();
        let runs = vec![
            ("nominal".to_string(), &nominal),
            ("heavier leading edge".to_string(), &other),
        ];
        let svg = fold_curves("fold.svg", "hand wing: fold angle", &runs).unwrap();
        check(&svg, "hand wing: fold angle");
        for label in [
            "fold angle (deg)",
            "flap angle (deg)",
            "wingbeats since release",
            "nominal: unfolded after",
            "flap (all)",
            "stop, 7.0°",
        ] {
            assert!(svg.contains(label), "{label}");
        }
        let single = fold_curves("fold.svg", "one run", &runs[..1]).unwrap();
        check(&single, "one run");
        assert!(!single.contains("flap (all)"));
        assert!(fold_curves("fold.svg", "none", &[]).is_err());
    }

    #[test]
    fn fold_terms_clip_the_contact_spikes() {
        let r = run();
        let svg = fold_terms("terms.svg", "hand wing: fold terms", &r).unwrap();
        check(&svg, "hand wing: fold terms");
        assert!(svg.contains("flapping (centrifugal)"));
        assert!(svg.contains("total"));
        // Gravity, air and wrist are switched off: zero throughout, left out.
        assert!(!svg.contains("gravity") && !svg.contains("wrist"));
        if r.samples.iter().any(|s| s.terms.contact != 0.0) {
            assert!(svg.contains("contact with the stops"));
        }
    }

    #[test]
    fn the_animation_moves_both_views() {
        let (w, r) = (wing(), run());
        let svg = unfolding_animation("unfolding.svg", "hand wing: unfolding", &w, &r).unwrap();
        check(&svg, "hand wing: unfolding");
        assert!(svg.contains("top view") && svg.contains("front view"));
        assert!(svg.contains(" mm</text>"));
        // Two views, each animating two outlines, two leading edges and the wrist.
        assert_eq!(svg.matches("<animate attributeName=\"points\"").count(), 8);
        assert!(svg.len() < 400_000, "{} bytes", svg.len());
        assert!(svg.contains("dur=\"4.5s\""));
    }

    #[test]
    fn the_hand_lies_where_its_rotations_put_it() {
        // Straight out and flat: the tip at arm + hand along Y.
        let p = hand_point(ARM_LENGTH, 0.0, 0.0, HAND_LENGTH, 0.0);
        assert!((p[1] - 0.2).abs() < 1e-12 && p[0].abs() < 1e-12 && p[2].abs() < 1e-12);
        // Folded back: the tip behind the wrist; flapped up a quarter turn: Y becomes Z.
        let p = hand_point(ARM_LENGTH, 0.0, FRAC_PI_2, HAND_LENGTH, 0.0);
        assert!((p[0] + HAND_LENGTH).abs() < 1e-12 && (p[1] - ARM_LENGTH).abs() < 1e-12);
        let p = arm_point(FRAC_PI_2, ARM_LENGTH, -CHORD);
        assert!((p[2] - ARM_LENGTH).abs() < 1e-12 && p[1].abs() < 1e-12 && p[0] == -CHORD);
    }

    #[test]
    fn sweep_plots_leave_out_missing_points() {
        let points = [
            (10.0, Some(2.5), Some(2.0)),
            (12.0, None, Some(1.8)),
            (14.0, Some(1.9), None),
            (16.0, Some(1.6), Some(1.5)),
        ];
        let svg = sweep_plot("sweep.svg", "sweep: frequency", "frequency (Hz)", &points).unwrap();
        check(&svg, "sweep: frequency");
        assert!(svg.contains("did not unfold within the simulated wingbeats"));
        assert!(svg.contains("frequency (Hz)"));
        let full = [(1.0, Some(2.0), Some(1.0)), (2.0, Some(1.0), Some(0.5))];
        let svg = sweep_plot("sweep.svg", "sweep: full", "x", &full).unwrap();
        assert!(!svg.contains("did not unfold"));
        check(&svg, "sweep: full");
    }

    #[test]
    fn the_scaling_fit_goes_through_the_origin() {
        let c = 1.7;
        let exact: Vec<(f64, f64)> = [0.5, 2.0, 8.0, 30.0]
            .iter()
            .map(|&p: &f64| (p, c / p.sqrt()))
            .collect();
        assert!((scaling_constant(&exact).unwrap() - c).abs() < 1e-12);
        assert_eq!(scaling_constant(&[]), None);
        let points: Vec<(f64, f64, String)> = exact
            .iter()
            .enumerate()
            .map(|(i, &(p, w))| (p, w * (1.0 + 0.02 * i as f64), format!("sweep {}", i % 2)))
            .collect();
        let svg = dimensionless("pi.svg", "hand wing: dimensionless", &points).unwrap();
        check(&svg, "hand wing: dimensionless");
        assert!(svg.contains("logarithmic") && svg.contains("C = "));
        let narrow: Vec<(f64, f64, String)> = [(2.0, 1.2), (3.0, 1.0), (4.0, 0.85)]
            .iter()
            .map(|&(p, w)| (p, w, "frequency".to_string()))
            .collect();
        let svg = dimensionless("pi.svg", "narrow", &narrow).unwrap();
        check(&svg, "narrow");
        assert!(svg.contains("linear"));
    }

    #[test]
    fn ticks_write_no_negative_zero() {
        assert_eq!(tick(-1e-12, 1.0), "0.0");
        assert_eq!(tick(-20.0, 100.0), "-20");
        assert_eq!(significant(-0.0001, 3), "-0.000100");
        assert_eq!(significant(-1e-12, 3), "0.000000000");
        assert_eq!(log_tick(0.05), "0.05");
        assert_eq!(log_tick(20.0), "20");
        assert_eq!(log_tick(1.0), "1");
    }
}
