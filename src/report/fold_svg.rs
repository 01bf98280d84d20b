//! The folding wing's SVG plots: both wings over the cycle (equal axis scaling, mm), the
//! inner-wing flap angle and the outer-wing fold angle against time with the strokes shaded,
//! every loop's transmission angle against crank angle with the allowed band, and the
//! wing-tip path with its figure-eight analysis (crossings, lobes with area and sense, extent).
//! The primitives they draw with are in [`super::plot`].

use super::curves::{self, bounds, padded, Run};
use super::fold_curves::{complement, downstroke, lobe_outline, tip_samples, FoldCurves};
use super::plot::{
    annotate, draw_joint_labels, font, is_fixed, legend, mesh_with, render, titled, DrawResult,
    BEST, COUPLER, CRANK, GREY, INK, LIGHT_GREY, MARGIN, NOMINAL, OTHER_LINKS, ROCKER, TIP_PATH,
    WIDTH, X_LABEL_AREA, Y_LABEL_AREA,
};
use super::plot::{
    draw_bold_pose, draw_clipped, draw_dashed, draw_faint_poses, draw_joints, draw_line,
    equal_height, equal_scale, hpos_in, in_window, mm_mesh, transmission_chart,
};
use super::ReportError;
use crate::analysis::figure_eight::Sense;
use crate::evaluate::FoldWingEvaluation;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::f64::consts::TAU;

/// Path colour of the inner-wing tips E1 and E2.
const INNER_TIP: RGBColor = RGBColor(20, 150, 160);
/// Fill of the strokes.
const DOWNSTROKE: RGBColor = RGBColor(31, 100, 190);
const UPSTROKE: RGBColor = RGBColor(230, 140, 20);
/// Lobes by sense.
const CCW: RGBColor = RGBColor(31, 100, 190);
const CW: RGBColor = RGBColor(230, 140, 20);
const FOLD: RGBColor = RGBColor(140, 50, 170);
const LOOP_COLOURS: [RGBColor; 4] = [
    RGBColor(31, 100, 190),
    RGBColor(200, 45, 45),
    RGBColor(25, 135, 60),
    RGBColor(230, 140, 20),
];

/// One design as it appears in a plot.
pub struct FoldShown<'a> {
    pub label: &'a str,
    pub eval: &'a FoldWingEvaluation,
    pub curves: &'a FoldCurves,
    /// Drawn in colour with its extremes noted (else thin and grey, behind).
    pub highlight: bool,
}

fn link_color(name: &str, index: usize, monochrome: bool) -> RGBColor {
    if monochrome {
        return match name {
            "ground" => GREY,
            _ => RGBColor(90, 90, 90),
        };
    }
    match name.trim_end_matches(|c: char| c.is_ascii_digit()) {
        "ground" => GREY,
        "crank" => CRANK,
        "coupler" => COUPLER,
        "inner_wing" => ROCKER,
        "fold_link" => OTHER_LINKS[0],
        "outer_wing" => OTHER_LINKS[2],
        _ => OTHER_LINKS[index % OTHER_LINKS.len()],
    }
}

/// What a skeleton panel draws.
struct Skeleton<'a> {
    m: &'a crate::linkage::Mechanism,
    curves: &'a FoldCurves,
    faint: &'a [Vec<(f64, f64)>],
    bold: Option<&'a [(f64, f64)]>,
    /// Paths drawn in colour (point index, colour); the other moving points' light grey.
    emphasised: [(usize, RGBColor); 4],
    /// Wing tips at inner wing down, marked by squares.
    down_tips: &'a [(f64, f64)],
    tip_color: RGBColor,
    monochrome: bool,
}

/// One panel of the mechanism drawing over the ranges `x` by `y` (mm; everything cut to
/// them), `scale` mm per pixel; joint labels only where `label` holds.
fn draw_skeleton(
    plot: &super::plot::Plot,
    k: &Skeleton,
    (x, y): ((f64, f64), (f64, f64)),
    scale: f64,
    label: impl Fn((f64, f64)) -> bool,
) -> DrawResult {
    let m = k.m;
    let window = (x, y);
    let inside = |p: (f64, f64)| in_window(window, p);
    let color = |name: &str, index: usize| link_color(name, index, k.monochrome);
    // Paths of the moving points, the wing tips' emphasised (drawn last, on top).
    for (i, runs) in k.curves.paths.iter().enumerate() {
        if is_fixed(m, i) || k.emphasised.iter().any(|&(e, _)| e == i) {
            continue;
        }
        for run in runs {
            draw_clipped(plot, run, window, LIGHT_GREY.stroke_width(1))?;
        }
    }
    for &(i, color) in &k.emphasised {
        for run in k.curves.path(crate::linkage::PointId(i)) {
            draw_clipped(plot, run, window, color.stroke_width(2))?;
        }
    }
    draw_faint_poses(plot, m, k.faint, window, color)?;
    let Some(pose) = k.bold else {
        return Ok(());
    };
    // Bold pose: ground outline, links (polygons filled), pivots, joints, labels.
    draw_bold_pose(plot, m, pose, window, 0.15, color)?;
    for (n, &t) in k.down_tips.iter().enumerate().filter(|(_, t)| inside(**t)) {
        plot.draw(
            &(EmptyElement::at(t) + Rectangle::new([(-4, -4), (4, 4)], k.tip_color.filled())),
        )?;
        if n == 0 {
            plot.draw(
                &(EmptyElement::at(t)
                    + Text::new("inner wing down", (8, 8), font(12.0).color(&GREY))),
            )?;
        }
    }
    draw_joints(plot, pose, inside)?;
    draw_joint_labels(plot, m, pose, scale, |p| inside(p) && label(p))
}

/// Both wings at eight crank angles (faint) and at inner flap up (bold), every link of the
/// mechanism drawn (three-point links as filled polygons), with the paths of the inner-wing
/// tips E1, E2 and the wing tips H1, H2 over the cycle. Equal scaling on both axes. When the
/// drive at the body (O, A, C, D, B of both sides) is small beside the wings, a second panel
/// below shows it enlarged, and its joints are labelled there.
pub fn mechanism(
    file: &str,
    eval: &FoldWingEvaluation,
    curves: &FoldCurves,
    title: &str,
    monochrome: bool,
) -> Result<String, ReportError> {
    let linkage = &eval.linkage;
    let m = &linkage.mechanism;
    let [right, left] = linkage.sides;
    let faint: Vec<_> = (0..8)
        .map(|k| curves::pose(m, TAU * k as f64 / 8.0))
        .filter_map(|p| p.points)
        .collect();
    let up_angle = eval.analysis.inner_flap_up.angle.rem_euclid(TAU);
    let at_up = curves::pose(m, up_angle);
    let bold_note = match at_up.points {
        Some(_) => format!("crank at {:.1}° (inner wing up)", at_up.crank_deg),
        None => "crank at 0°".to_string(),
    };
    let bold = at_up
        .points
        .or_else(|| curves::pose(m, 0.0).points)
        .or_else(|| faint.first().cloned());
    let down = curves::pose(m, eval.analysis.inner_flap_down.angle.rem_euclid(TAU)).points;
    let down_tips: Vec<(f64, f64)> = down
        .iter()
        .flat_map(|p| [p.get(right.h.0).copied(), p.get(left.h.0).copied()])
        .flatten()
        .collect();
    let (inner_color, tip_color) = if monochrome {
        (GREY, RGBColor(90, 90, 90))
    } else {
        (INNER_TIP, TIP_PATH)
    };
    let skeleton = Skeleton {
        m,
        curves,
        faint: &faint,
        bold: bold.as_deref(),
        emphasised: [
            (right.e.0, inner_color),
            (left.e.0, inner_color),
            (right.h.0, tip_color),
            (left.h.0, tip_color),
        ],
        down_tips: &down_tips,
        tip_color,
        monochrome,
    };

    let span = |ids: &[usize]| {
        let pts = ids
            .iter()
            .flat_map(|&i| curves.paths.get(i).into_iter().flatten().flatten())
            .chain(
                bold.iter()
                    .flat_map(|p| ids.iter().filter_map(|&i| p.get(i))),
            );
        let xs = bounds(pts.clone().map(|p| p.0));
        let ys = bounds(pts.map(|p| p.1));
        (xs, ys)
    };
    let all: Vec<usize> = (0..m.point_count()).collect();
    let (xs, ys) = span(&all);
    let (x0, x1) = padded(xs, 0.08);
    let (y0, y1) = padded(ys, 0.1);
    let full = ((x0, x1), (y0 - 0.04 * (y1 - y0), y1));
    let overhead = 70.0 + f64::from(MARGIN + X_LABEL_AREA);
    let main_height = equal_height(full.0, full.1, overhead);
    // The drive at the body, enlarged when it is small beside the whole.
    let drive: Vec<usize> = [right, left]
        .iter()
        .flat_map(|s| [s.o.0, s.a.0, s.c.0, s.d.0, s.b.0])
        .collect();
    let detail = match span(&drive) {
        (Some(dx), Some(dy)) => {
            let (dx0, dx1) = padded(Some(dx), 0.12);
            let (dy0, dy1) = padded(Some(dy), 0.12);
            let detail = ((dx0, dx1), (dy0 - 0.06 * (dy1 - dy0), dy1));
            let small = (detail.0 .1 - detail.0 .0) < 0.4 * (full.0 .1 - full.0 .0)
                && (detail.1 .1 - detail.1 .0) < 0.6 * (full.1 .1 - full.1 .0);
            small.then_some(detail)
        }
        _ => None,
    };
    let detail_height = detail.map_or(0, |(x, y)| {
        let plot_w = f64::from(WIDTH - 2 * MARGIN - Y_LABEL_AREA);
        (plot_w * (y.1 - y.0) / (x.1 - x.0) + 40.0 + f64::from(MARGIN + X_LABEL_AREA))
            .clamp(360.0, 620.0) as u32
    });
    let height = main_height + detail_height;

    let subtitle = format!(
        "bold: {bold_note}; faint: every 45° of crank; paths: E1, E2 {}, H1, H2 {}{}",
        if monochrome { "grey" } else { "teal" },
        if monochrome { "dark grey" } else { "purple" },
        if detail.is_some() {
            "; the drive enlarged below"
        } else {
            ""
        }
    );
    render(file, (WIDTH, height), |root| {
        let area = titled(root, title, &subtitle)?;
        let (top, bottom) = match detail {
            Some(_) => {
                let (_, h) = area.dim_in_pixel();
                let cut = h.saturating_sub(detail_height).max(1);
                let (t, b) = area.split_vertically(cut);
                (t, Some(b))
            }
            None => (area, None),
        };
        let (x, y, scale) = equal_scale(top.dim_in_pixel(), full.0, full.1);
        let mut chart = ChartBuilder::on(&top)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        mm_mesh(&mut chart)?;
        let in_detail = |p: (f64, f64)| {
            detail.is_some_and(|(dx, dy)| p.0 >= dx.0 && p.0 <= dx.1 && p.1 >= dy.0 && p.1 <= dy.1)
        };
        draw_skeleton(chart.plotting_area(), &skeleton, (x, y), scale, |p| {
            !in_detail(p)
        })?;
        let (Some(bottom), Some((dx, dy))) = (bottom, detail) else {
            return Ok(());
        };
        chart.plotting_area().draw(&DashedPathElement::new(
            vec![
                (dx.0, dy.0),
                (dx.1, dy.0),
                (dx.1, dy.1),
                (dx.0, dy.1),
                (dx.0, dy.0),
            ],
            4,
            4,
            INK.stroke_width(1),
        ))?;
        let bottom = bottom.margin(8, 0, 0, 0).titled(
            "the drive at the body, enlarged (dashed box above)",
            font(13.0).color(&GREY),
        )?;
        let (x, y, scale) = equal_scale(bottom.dim_in_pixel(), dx, dy);
        let mut chart = ChartBuilder::on(&bottom)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        mm_mesh(&mut chart)?;
        draw_skeleton(chart.plotting_area(), &skeleton, (x, y), scale, |_| true)
    })
}

/// Time labels to as many decimals as a tenth of the period needs.
fn time_label(period: f64) -> impl Fn(&f64) -> String {
    let decimals = (-(period / 10.0).log10()).ceil().clamp(0.0, 6.0) as usize;
    move |x: &f64| format!("{x:.decimals$}")
}

/// Inner-wing flap angle and fold angle against time over one cycle, the downstroke and
/// upstroke of the highlighted design shaded, extremes marked.
pub fn flap_fold(
    file: &str,
    title: &str,
    shown: &[FoldShown],
    frequency_hz: f64,
) -> Result<String, ReportError> {
    let period = shown
        .iter()
        .map(|s| s.curves.period_s)
        .find(|p| p.is_finite() && *p > 0.0)
        .unwrap_or(1.0);
    let deg = f64::to_degrees;
    let values = shown.iter().flat_map(|s| {
        let a = &s.eval.analysis;
        s.curves
            .flap
            .iter()
            .chain(&s.curves.fold)
            .flatten()
            .map(|p| p.1)
            .chain([
                deg(a.inner_flap_up.value),
                -deg(a.inner_flap_down.value),
                deg(a.fold_min.value),
                deg(a.fold_max.value),
            ])
    });
    let (lo, hi) = padded(bounds(values), 0.0);
    let span = hi - lo;
    let y = (lo - 0.24 * span, hi + 0.42 * span);
    let main = shown.iter().rev().find(|s| s.highlight).or(shown.last());
    let time = |angle: f64| angle.rem_euclid(TAU) / TAU * period;
    let strokes = main.map(|s| {
        let a = &s.eval.analysis;
        let down = downstroke(a.inner_flap_up.angle, a.inner_flap_down.angle);
        let up = complement(&down);
        (down, up)
    });
    let subtitle = format!(
        "f = {} Hz: one cycle {} s, time = crank angle / (2π f); flap: inner wing D1 -> E1; \
         fold: outer wing E1 -> H1 relative to it",
        super::review::plain(frequency_hz),
        super::review::num(period, 4),
    );
    render(file, (WIDTH, 540), |root| {
        let area = titled(root, title, &subtitle)?;
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(0.0..period, y.0..y.1)?;
        mesh_with(&mut chart, "time (s)", "angle (deg)", &time_label(period))?;
        // Strokes: shaded bands with their names at the top.
        if let Some((down, up)) = &strokes {
            for (intervals, color, name) in
                [(down, DOWNSTROKE, "downstroke"), (up, UPSTROKE, "upstroke")]
            {
                for &(a, b) in intervals {
                    let (ta, tb) = (a / TAU * period, b / TAU * period);
                    chart.draw_series([Rectangle::new(
                        [(ta, y.0), (tb, y.1)],
                        color.mix(0.08).filled(),
                    )])?;
                    if tb - ta > 0.08 * period {
                        let style = font(13.0)
                            .color(&color)
                            .pos(Pos::new(HPos::Center, VPos::Bottom));
                        chart.draw_series([Text::new(
                            name.to_string(),
                            (0.5 * (ta + tb), y.0 + 0.015 * (y.1 - y.0)),
                            style,
                        )])?;
                    }
                }
            }
        }
        chart.draw_series(LineSeries::new(
            [(0.0, 0.0), (period, 0.0)],
            GREY.stroke_width(1),
        ))?;
        for s in shown.iter().filter(|s| !s.highlight) {
            let style = NOMINAL.mix(0.8).stroke_width(1);
            draw_line(&mut chart, &s.curves.flap, style, Some(s.label.to_string()))?;
            draw_dashed(&mut chart, &s.curves.fold, style)?;
        }
        for s in shown.iter().filter(|s| s.highlight) {
            let suffix = if shown.len() > 1 {
                format!(" ({})", s.label)
            } else {
                String::new()
            };
            draw_line(
                &mut chart,
                &s.curves.flap,
                BEST.stroke_width(2),
                Some(format!("inner-wing flap angle{suffix}")),
            )?;
            draw_line(
                &mut chart,
                &s.curves.fold,
                FOLD.stroke_width(2),
                Some(format!("fold angle{suffix}")),
            )?;
            let a = &s.eval.analysis;
            let marks = [
                (
                    a.inner_flap_up.angle,
                    deg(a.inner_flap_up.value),
                    BEST,
                    "flap up",
                    true,
                ),
                (
                    a.inner_flap_down.angle,
                    -deg(a.inner_flap_down.value),
                    BEST,
                    "flap down",
                    false,
                ),
                (
                    a.fold_max.angle,
                    deg(a.fold_max.value),
                    FOLD,
                    "fold max",
                    true,
                ),
                (
                    a.fold_min.angle,
                    deg(a.fold_min.value),
                    FOLD,
                    "fold min",
                    false,
                ),
            ];
            for (angle, value, color, name, above) in marks {
                let t = time(angle);
                let note = format!("{name} {value:.2}° at {t:.4} s");
                annotate(
                    &mut chart,
                    (t, value),
                    color,
                    Some(note),
                    above,
                    hpos_in(t, period),
                )?;
            }
        }
        legend(&mut chart)
    })
}

/// Each loop's transmission angle against crank angle with the allowed window: the right
/// wing's loops solid, the left wing's (which mirror them) dashed over them; the nominal
/// design thin and grey behind a highlighted optimum.
pub fn transmission_angle(
    file: &str,
    title: &str,
    shown: &[FoldShown],
    window: (f64, f64),
) -> Result<String, ReportError> {
    let deg = f64::to_degrees;
    let values = shown.iter().flat_map(|s| {
        s.curves
            .transmission
            .iter()
            .flat_map(|l| l.runs.iter().flatten().map(|p| p.1))
            .chain(
                s.eval
                    .analysis
                    .transmission
                    .iter()
                    .flat_map(|t| [deg(t.range.min.value), deg(t.range.max.value)]),
            )
    });
    let (lo, hi) = padded(bounds(values.chain([window.0, window.1])), 0.0);
    let span = hi - lo;
    let y = (lo - 0.18 * span, hi + 0.4 * span);
    render(file, (WIDTH, 540), |root| {
        let subtitle = format!(
            "angle at each dyad joint between its two links; solid: right wing, dashed: left \
             wing (its mirror); shaded: allowed {:.1}° to {:.1}°",
            window.0, window.1
        );
        let area = titled(root, title, &subtitle)?;
        let mut chart = transmission_chart(&area, y, window)?;
        for s in shown.iter().filter(|s| !s.highlight) {
            for (k, l) in s
                .curves
                .transmission
                .iter()
                .filter(|l| !is_left(&l.point))
                .enumerate()
            {
                let label = (k == 0).then(|| s.label.to_string());
                draw_line(&mut chart, &l.runs, NOMINAL.mix(0.8).stroke_width(1), label)?;
            }
        }
        for s in shown.iter().filter(|s| s.highlight) {
            let right: Vec<&str> = s
                .curves
                .transmission
                .iter()
                .map(|l| l.point.as_str())
                .filter(|p| !is_left(p))
                .collect();
            let color_of = |point: &str| {
                let twin = mirror_twin(point);
                let k = right
                    .iter()
                    .position(|p| *p == point || Some(*p) == twin.as_deref())
                    .unwrap_or(0);
                LOOP_COLOURS[k % LOOP_COLOURS.len()]
            };
            // The left wing's first, under the right wing's.
            let (lefts, rights): (Vec<_>, Vec<_>) = s
                .curves
                .transmission
                .iter()
                .partition(|l| is_left(&l.point));
            for l in lefts.into_iter().chain(rights) {
                let color = color_of(&l.point);
                if is_left(&l.point) {
                    // Wide and pale: a halo of dashes where it lies on its right twin.
                    draw_dashed(&mut chart, &l.runs, color.mix(0.4).stroke_width(5))?;
                } else {
                    let label = match mirror_twin(&l.point) {
                        Some(twin) => format!("{} (and {twin} dashed)", l.point),
                        None => l.point.clone(),
                    };
                    draw_line(&mut chart, &l.runs, color.stroke_width(2), Some(label))?;
                }
            }
            for t in s
                .eval
                .analysis
                .transmission
                .iter()
                .filter(|t| !is_left(&t.point))
            {
                let color = color_of(&t.point);
                for (e, name, above) in [(&t.range.max, "max", true), (&t.range.min, "min", false)]
                {
                    let x = deg(e.angle.rem_euclid(TAU));
                    let v = deg(e.value);
                    let note = format!("{} {name} {v:.2}° at {x:.1}°", t.point);
                    annotate(
                        &mut chart,
                        (x, v),
                        color,
                        Some(note),
                        above,
                        hpos_in(x, 360.0),
                    )?;
                }
            }
        }
        legend(&mut chart)
    })
}

/// A left-wing point ("C2"), whose loop mirrors a right-wing one.
fn is_left(point: &str) -> bool {
    point.ends_with('2')
}

/// The other wing's name of a point ("C1" <-> "C2").
fn mirror_twin(point: &str) -> Option<String> {
    let base = point
        .strip_suffix('1')
        .or_else(|| point.strip_suffix('2'))?;
    Some(if point.ends_with('1') {
        format!("{base}2")
    } else {
        format!("{base}1")
    })
}

/// The wing-tip path H1 (and the inner-wing tip's path E1) at equal scale, with the
/// figure-eight analysis of H1's path: each lobe shaded by sense and numbered, the lobes
/// listed with area and sense, the crossings marked with their coordinates, arrows along the
/// path in the direction of travel, and the extent as a width by height box.
pub fn tip_path(
    file: &str,
    title: &str,
    eval: &FoldWingEvaluation,
    curves: &FoldCurves,
    steps: usize,
) -> Result<String, ReportError> {
    let right = eval.linkage.sides[0];
    let shape = &eval.analysis.tip_path;
    let samples: Option<Vec<_>> = tip_samples(eval, steps.max(3)).into_iter().collect();
    let lobes: Vec<(Vec<(f64, f64)>, &crate::analysis::figure_eight::Lobe)> = match &samples {
        Some(s) => shape
            .lobes
            .iter()
            .map(|l| (lobe_outline(s, l), l))
            .filter(|(o, _)| o.len() > 2)
            .collect(),
        None => Vec::new(),
    };
    let tip: Vec<&Run> = curves.path(right.h).iter().collect();
    let inner: Vec<&Run> = curves.path(right.e).iter().collect();
    let pts = tip.iter().chain(&inner).flat_map(|r| r.iter());
    let (x0, x1) = padded(bounds(pts.clone().map(|p| p.0)), 0.1);
    let (y0, y1) = padded(bounds(pts.map(|p| p.1)), 0.14);
    let height = equal_height((x0, x1), (y0, y1), 90.0 + f64::from(MARGIN + X_LABEL_AREA));
    // The extent of H1's path (mm).
    let tip_x = bounds(tip.iter().flat_map(|r| r.iter().map(|p| p.0)));
    let tip_y = bounds(tip.iter().flat_map(|r| r.iter().map(|p| p.1)));
    let verdict = if shape.is_figure_eight {
        "a figure-eight".to_string()
    } else {
        match shape.crossings.len() {
            0 => "not a figure-eight: no self-crossing".to_string(),
            1 => "not a figure-eight: one crossing".to_string(),
            n => format!("not a figure-eight: {n} crossings"),
        }
    };
    let subtitle = "wing tip H1 (purple, arrows in the direction of travel) and inner-wing \
                    tip E1 (teal); lobes of H1's path shaded: blue counter-clockwise, orange \
                    clockwise";
    render(file, (WIDTH, height), |root| {
        let area = titled(root, title, subtitle)?;
        let ((x0, x1), (y0, y1), _) = equal_scale(area.dim_in_pixel(), (x0, x1), (y0, y1));
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        mm_mesh(&mut chart)?;
        let plot = chart.plotting_area();
        for (polygon, lobe) in &lobes {
            let color = match lobe.sense {
                Sense::CounterClockwise => CCW,
                Sense::Clockwise => CW,
            };
            plot.draw(&Polygon::new(polygon.clone(), color.mix(0.2).filled()))?;
        }
        // Extent box.
        if let (Some((bx0, bx1)), Some((by0, by1))) = (tip_x, tip_y) {
            plot.draw(&DashedPathElement::new(
                vec![(bx0, by0), (bx1, by0), (bx1, by1), (bx0, by1), (bx0, by0)],
                5,
                4,
                GREY.stroke_width(1),
            ))?;
            let width = format!("width {:.1} mm", shape.width * 1e3);
            let height = format!("height {:.1} mm", shape.height * 1e3);
            plot.draw(
                &(EmptyElement::at((0.5 * (bx0 + bx1), by0))
                    + Text::new(
                        width,
                        (0, 5),
                        font(13.0)
                            .color(&GREY)
                            .pos(Pos::new(HPos::Center, VPos::Top)),
                    )),
            )?;
            plot.draw(
                &(EmptyElement::at((bx1, 0.5 * (by0 + by1)))
                    + Text::new(
                        height,
                        (6, 0),
                        font(13.0)
                            .color(&GREY)
                            .pos(Pos::new(HPos::Left, VPos::Center)),
                    )),
            )?;
        }
        for run in &inner {
            plot.draw(&PathElement::new(run.to_vec(), INNER_TIP.stroke_width(2)))?;
        }
        for run in &tip {
            plot.draw(&PathElement::new(run.to_vec(), TIP_PATH.stroke_width(2)))?;
            // Arrowheads along the path, pointing the way it is travelled.
            let every = (run.len() / 10).max(2);
            for k in (every / 2..run.len().saturating_sub(1)).step_by(every) {
                let (p, q) = (run[k], run[k + 1]);
                let (dx, dy) = (q.0 - p.0, -(q.1 - p.1));
                let d = dx.hypot(dy);
                if !(d > 0.0 && d.is_finite()) {
                    continue;
                }
                let (ux, uy) = (dx / d, dy / d);
                let at = |a: f64, b: f64| {
                    (
                        (a * ux - b * uy).round() as i32,
                        (a * uy + b * ux).round() as i32,
                    )
                };
                let head = vec![at(7.0, 0.0), at(-5.0, 5.0), at(-5.0, -5.0)];
                plot.draw(&(EmptyElement::at(p) + Polygon::new(head, TIP_PATH.filled())))?;
            }
        }
        // Lobe numbers at their centroids.
        for (k, lobe) in shape.lobes.iter().enumerate() {
            let c = (lobe.centroid.x * 1e3, lobe.centroid.y * 1e3);
            if !(c.0.is_finite() && c.1.is_finite()) {
                continue;
            }
            let color = match lobe.sense {
                Sense::CounterClockwise => CCW,
                Sense::Clockwise => CW,
            };
            plot.draw(
                &(EmptyElement::at(c)
                    + Circle::new((0, 0), 9, WHITE.mix(0.85).filled())
                    + Circle::new((0, 0), 9, color.stroke_width(1))
                    + Text::new(
                        format!("{}", k + 1),
                        (0, 0),
                        font(12.0)
                            .color(&color)
                            .pos(Pos::new(HPos::Center, VPos::Center)),
                    )),
            )?;
        }
        // Crossings.
        for (k, c) in shape.crossings.iter().enumerate() {
            let p = (c.point.x * 1e3, c.point.y * 1e3);
            if !(p.0.is_finite() && p.1.is_finite()) {
                continue;
            }
            plot.draw(&(EmptyElement::at(p) + Circle::new((0, 0), 6, CRANK.stroke_width(2))))?;
            plot.draw(&(EmptyElement::at(p) + Circle::new((0, 0), 2, CRANK.filled())))?;
            let label = format!("crossing {}: ({:.1}, {:.1}) mm", k + 1, p.0, p.1);
            let style = font(13.0)
                .color(&CRANK)
                .pos(Pos::new(HPos::Left, VPos::Bottom));
            let (w, h) = plot.estimate_text_size(&label, &style)?;
            let (w, h) = (w as i32, h as i32);
            plot.draw(
                &(EmptyElement::at(p)
                    + Rectangle::new([(8, -11 - h), (14 + w, -7)], WHITE.mix(0.85).filled())
                    + Text::new(label, (11, -9), style)),
            )?;
        }
        // Joint names at the start of the paths.
        for (id, runs, color) in [(right.h, &tip, TIP_PATH), (right.e, &inner, INNER_TIP)] {
            if let Some(&p) = runs.first().and_then(|r| r.first()) {
                let name = eval.linkage.mechanism.name(id).to_string();
                plot.draw(
                    &(EmptyElement::at(p)
                        + Circle::new((0, 0), 3, color.filled())
                        + Text::new(
                            name,
                            (-6, -6),
                            font(14.0)
                                .color(&color)
                                .pos(Pos::new(HPos::Right, VPos::Bottom)),
                        )),
                )?;
            }
        }
        // The lobes listed, top left.
        let mut lines: Vec<(String, RGBColor)> = shape
            .lobes
            .iter()
            .enumerate()
            .map(|(k, l)| {
                let (sense, color) = match l.sense {
                    Sense::CounterClockwise => ("counter-clockwise (ccw)", CCW),
                    Sense::Clockwise => ("clockwise (cw)", CW),
                };
                (
                    format!("lobe {}: {:.1} mm², {sense}", k + 1, l.area * 1e6),
                    color,
                )
            })
            .collect();
        lines.insert(0, (format!("H1 path: {verdict}"), INK));
        for (k, (text, color)) in lines.into_iter().enumerate() {
            root_text(plot, text, color, k)?;
        }
        Ok(())
    })
}

/// A line of the legend block at the top left of a plot, line `k`.
fn root_text(plot: &super::plot::Plot, text: String, color: RGBColor, k: usize) -> DrawResult {
    let style = font(13.0).color(&color);
    let y = 8 + 18 * k as i32;
    let (w, h) = plot.estimate_text_size(&text, &style)?;
    let (x_range, y_range) = (plot.get_x_range(), plot.get_y_range());
    let corner = (x_range.start, y_range.end);
    plot.draw(
        &(EmptyElement::at(corner)
            + Rectangle::new(
                [(6, y - 2), (14 + w as i32, y + h as i32 + 2)],
                WHITE.mix(0.85).filled(),
            )
            + Text::new(text, (10, y), style)),
    )?;
    Ok(())
}
