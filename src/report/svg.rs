//! The SVG plots of a report, drawn with plotters into strings: the mechanism over its cycle
//! (equal axis scaling, mm), flap angle and transmission angle against crank angle, and the
//! convergence of a search.

use super::curves::{self, bounds, padded, Curves, Run};
use super::fb;
use super::ReportError;
use crate::evaluate::Evaluation;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::f64::consts::TAU;

type DrawResult = Result<(), Box<dyn std::error::Error>>;
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type Plot<'a> = DrawingArea<SVGBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

const FONT: &str = "sans-serif";
const WIDTH: u32 = 900;
const X_LABEL_AREA: u32 = 45;
const Y_LABEL_AREA: u32 = 65;
const MARGIN: u32 = 15;

const INK: RGBColor = RGBColor(30, 30, 30);
const GREY: RGBColor = RGBColor(128, 128, 128);
const LIGHT_GREY: RGBColor = RGBColor(200, 200, 200);
const BEST: RGBColor = RGBColor(31, 100, 190);
const NOMINAL: RGBColor = RGBColor(120, 120, 120);
const CRANK: RGBColor = RGBColor(200, 45, 45);
const COUPLER: RGBColor = RGBColor(31, 100, 190);
const ROCKER: RGBColor = RGBColor(25, 135, 60);
const TIP_PATH: RGBColor = RGBColor(140, 50, 170);
const BAND: RGBColor = RGBColor(60, 170, 90);
const OTHER_LINKS: [RGBColor; 3] = [
    RGBColor(230, 140, 20),
    RGBColor(20, 150, 160),
    RGBColor(160, 100, 40),
];

/// One design as it appears in a plot.
pub struct Shown<'a> {
    pub label: &'a str,
    pub eval: &'a Evaluation,
    pub curves: &'a Curves,
    /// Draw in the design's colour with numbers written beside its extremes (else grey).
    pub highlight: bool,
}

impl Shown<'_> {
    fn color(&self) -> RGBColor {
        if self.highlight {
            BEST
        } else {
            NOMINAL
        }
    }
}

/// Render into an SVG string; plot errors name the file.
fn render(
    file: &str,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> DrawResult,
) -> Result<String, ReportError> {
    let mut svg = String::new();
    let result = {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(&root).and_then(|_| root.present().map_err(Into::into))
    };
    result.map_err(|e| ReportError::Plot {
        name: file.to_string(),
        message: e.to_string(),
    })?;
    Ok(svg)
}

fn font(size: f64) -> TextStyle<'static> {
    (FONT, size).into_font().color(&INK)
}

/// Title and subtitle lines at the top; the rest of the area below them, inside the margin.
fn titled<'a>(
    root: &Area<'a>,
    title: &str,
    subtitle: &str,
) -> Result<Area<'a>, Box<dyn std::error::Error>> {
    root.fill(&WHITE)?;
    let mut area = root.titled(title, font(20.0))?;
    if !subtitle.is_empty() {
        area = area.titled(subtitle, font(13.0).color(&GREY))?;
    }
    Ok(area.margin(0, MARGIN, MARGIN, MARGIN))
}

/// Cut a polyline to the rectangle `x` by `y`, keeping the pieces inside.
pub fn clip(run: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<Run> {
    let mut pieces: Vec<Run> = Vec::new();
    let mut current: Run = Vec::new();
    let inside = |p: (f64, f64)| p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1;
    if run.len() == 1 && inside(run[0]) {
        return vec![run.to_vec()];
    }
    for w in run.windows(2) {
        let (p, q) = (w[0], w[1]);
        let Some((a, b)) = clip_segment(p, q, x, y) else {
            if !current.is_empty() {
                pieces.push(std::mem::take(&mut current));
            }
            continue;
        };
        if current.last() != Some(&a) {
            if !current.is_empty() {
                pieces.push(std::mem::take(&mut current));
            }
            current.push(a);
        }
        current.push(b);
        if b != q {
            pieces.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        pieces.push(current);
    }
    pieces
}

/// Liang-Barsky clipping of the segment `p -> q`.
fn clip_segment(
    p: (f64, f64),
    q: (f64, f64),
    x: (f64, f64),
    y: (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (denominator, numerator) in [
        (-dx, p.0 - x.0),
        (dx, x.1 - p.0),
        (-dy, p.1 - y.0),
        (dy, y.1 - p.1),
    ] {
        if denominator == 0.0 {
            if numerator < 0.0 {
                return None;
            }
        } else {
            let t = numerator / denominator;
            if denominator < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 || !(t0.is_finite() && t1.is_finite()) {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            p
        } else if t == 1.0 {
            q
        } else {
            (p.0 + t * dx, p.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

// ----------------------------------------------------------------------------------------
// Mechanism

fn link_color(name: &str, index: usize, monochrome: bool) -> RGBColor {
    if monochrome {
        return match name {
            "ground" => GREY,
            _ => RGBColor(90, 90, 90),
        };
    }
    match name {
        "ground" => GREY,
        "crank" => CRANK,
        "coupler" => COUPLER,
        "rocker" => ROCKER,
        _ => OTHER_LINKS[index % OTHER_LINKS.len()],
    }
}

/// The outline of a rigid link through `points`: a segment, or the polygon through its points
/// in order of angle about their centroid (closed).
fn outline(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    if points.len() <= 2 {
        return points.to_vec();
    }
    let n = points.len() as f64;
    let c = (
        points.iter().map(|p| p.0).sum::<f64>() / n,
        points.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| {
        let ka = (a.1 - c.1).atan2(a.0 - c.0);
        let kb = (b.1 - c.1).atan2(b.0 - c.0);
        ka.total_cmp(&kb)
    });
    sorted.push(sorted[0]);
    sorted
}

/// The mechanism at eight crank angles (faint) and at flap up (bold), with the path of every
/// moving point and the wing-spar point's path emphasised. Equal scaling on both axes.
pub fn mechanism(
    file: &str,
    eval: &Evaluation,
    curves: &Curves,
    title: &str,
    monochrome: bool,
) -> Result<String, ReportError> {
    let linkage = &fb(eval).linkage;
    let m = &linkage.mechanism;
    let faint: Vec<_> = (0..8)
        .map(|k| curves::pose(eval, TAU * k as f64 / 8.0))
        .filter_map(|p| p.points)
        .collect();
    // Bold at flap up; at crank angle 0, or the first faint pose, if that cannot be placed.
    let at_flap_up = curves::pose(eval, fb(eval).analysis.flap_up.angle);
    let bold_at_flap_up = at_flap_up.points.is_some();
    let bold_note = match at_flap_up.points {
        Some(_) => format!("crank at {:.1}° (flap up)", at_flap_up.crank_deg),
        None => "crank at 0°".to_string(),
    };
    let bold = at_flap_up
        .points
        .or_else(|| curves::pose(eval, 0.0).points)
        .or_else(|| faint.first().cloned());
    let tip_at = |crank: f64| {
        curves::pose(eval, crank)
            .points
            .and_then(|p| p.get(linkage.tip.0).copied())
    };
    let up_tip = tip_at(fb(eval).analysis.flap_up.angle);
    let down_tip = tip_at(fb(eval).analysis.flap_down.angle);
    let tip_color = if monochrome { GREY } else { TIP_PATH };

    let all_points = curves
        .paths
        .iter()
        .flatten()
        .flatten()
        .chain(faint.iter().flatten())
        .chain(bold.iter().flatten());
    let xs = bounds(all_points.clone().map(|p| p.0));
    let ys = bounds(all_points.map(|p| p.1));
    let (x0, x1) = padded(xs, 0.1);
    let (y0, y1) = padded(ys, 0.1);
    // Room below for the ground symbols.
    let (mut x0, mut x1, mut y0, mut y1) = (x0, x1, y0 - 0.04 * (y1 - y0), y1);

    let plot_w = f64::from(WIDTH - 2 * MARGIN - Y_LABEL_AREA);
    let overhead = 70.0 + f64::from(MARGIN + X_LABEL_AREA);
    let height = (plot_w * (y1 - y0) / (x1 - x0) + overhead).clamp(420.0, 1100.0) as u32;

    let subtitle = format!(
        "bold: {bold_note}; faint: every 45° of crank; {}: path of the wing-spar point T, \
         squares at flap up and flap down",
        if monochrome { "dark grey" } else { "purple" }
    );
    render(file, (WIDTH, height), |root| {
        let area = titled(root, title, &subtitle)?;
        let (w, h) = area.dim_in_pixel();
        let pw = f64::from(w.saturating_sub(Y_LABEL_AREA).max(1));
        let ph = f64::from(h.saturating_sub(X_LABEL_AREA).max(1));
        // Equal scale: widen whichever axis has fewer mm per pixel.
        let scale = ((x1 - x0) / pw).max((y1 - y0) / ph);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        (x0, x1) = (cx - 0.5 * scale * pw, cx + 0.5 * scale * pw);
        (y0, y1) = (cy - 0.5 * scale * ph, cy + 0.5 * scale * ph);
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x0..x1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc("x (mm)")
            .y_desc("y (mm)")
            .label_style(font(13.0))
            .axis_desc_style(font(14.0))
            .light_line_style(RGBColor(240, 240, 240))
            .bold_line_style(RGBColor(225, 225, 225))
            .draw()?;
        let plot = chart.plotting_area();

        // Paths of the moving points.
        for (i, runs) in curves.paths.iter().enumerate() {
            if is_fixed(m, i) {
                continue;
            }
            let (color, width) = if i == linkage.tip.0 {
                (tip_color, 2)
            } else {
                (LIGHT_GREY, 1)
            };
            for run in runs {
                plot.draw(&PathElement::new(run.clone(), color.stroke_width(width)))?;
            }
        }
        // Faint poses.
        for pose in &faint {
            for (index, link) in m.links().iter().enumerate() {
                if link.name == "ground" {
                    continue;
                }
                let pts: Vec<_> = link
                    .points
                    .iter()
                    .filter_map(|p| pose.get(p.0).copied())
                    .collect();
                let color = link_color(&link.name, index, monochrome);
                plot.draw(&PathElement::new(
                    outline(&pts),
                    color.mix(0.3).stroke_width(1),
                ))?;
            }
        }
        let Some(pose) = bold else {
            return Ok(());
        };
        // Bold pose: ground line, links, ground pivots, joints, labels.
        for (index, link) in m.links().iter().enumerate() {
            let pts: Vec<_> = link
                .points
                .iter()
                .filter_map(|p| pose.get(p.0).copied())
                .collect();
            let color = link_color(&link.name, index, monochrome);
            if link.name == "ground" {
                plot.draw(&DashedPathElement::new(
                    outline(&pts),
                    6,
                    4,
                    GREY.stroke_width(1),
                ))?;
                continue;
            }
            if pts.len() > 2 {
                plot.draw(&Polygon::new(outline(&pts), color.mix(0.15).filled()))?;
            }
            plot.draw(&PathElement::new(outline(&pts), color.stroke_width(3)))?;
        }
        for link in m.links().iter().filter(|l| l.name == "ground") {
            for p in link.points.iter().filter_map(|p| pose.get(p.0).copied()) {
                draw_ground_pivot(plot, p)?;
            }
        }
        // The bold pose's T already marks flap up when drawn there.
        let up_label = (!bold_at_flap_up).then_some("flap up");
        for (tip, label) in [(up_tip, up_label), (down_tip, Some("flap down"))] {
            let Some(t) = tip else { continue };
            plot.draw(
                &(EmptyElement::at(t) + Rectangle::new([(-4, -4), (4, 4)], tip_color.filled())),
            )?;
            if let Some(label) = label {
                plot.draw(
                    &(EmptyElement::at(t) + Text::new(label, (8, 8), font(12.0).color(&GREY))),
                )?;
            }
        }
        for &p in &pose {
            plot.draw(&(EmptyElement::at(p) + Circle::new((0, 0), 4, WHITE.filled())))?;
            plot.draw(&(EmptyElement::at(p) + Circle::new((0, 0), 4, INK.stroke_width(2))))?;
        }
        for JointLabel {
            at: anchor,
            text,
            direction: (dx, dy),
        } in joint_labels(eval, &pose, scale)
        {
            let (h, v) = (
                if dx > 0.35 {
                    HPos::Left
                } else if dx < -0.35 {
                    HPos::Right
                } else {
                    HPos::Center
                },
                if dy > 0.35 {
                    VPos::Bottom
                } else if dy < -0.35 {
                    VPos::Top
                } else {
                    VPos::Center
                },
            );
            let offset = ((dx * 10.0).round() as i32, (-dy * 10.0).round() as i32);
            plot.draw(
                &(EmptyElement::at(anchor)
                    + Text::new(text, offset, font(15.0).pos(Pos::new(h, v)))),
            )?;
        }
        Ok(())
    })
}

/// A ground point (drawn as a ground pivot; its path is a single spot).
fn is_fixed(m: &crate::linkage::Mechanism, i: usize) -> bool {
    matches!(
        m.placements().get(i),
        Some(crate::linkage::Placement::Fixed(_))
    )
}

/// A ground pivot: a small triangle under the joint standing on a hatched base.
fn draw_ground_pivot(plot: &Plot, p: (f64, f64)) -> DrawResult {
    let triangle = vec![(0, 0), (-9, 15), (9, 15)];
    plot.draw(&(EmptyElement::at(p) + Polygon::new(triangle.clone(), LIGHT_GREY.filled())))?;
    let mut closed = triangle;
    closed.push((0, 0));
    plot.draw(&(EmptyElement::at(p) + PathElement::new(closed, INK.stroke_width(1))))?;
    plot.draw(
        &(EmptyElement::at(p) + PathElement::new(vec![(-14, 15), (14, 15)], INK.stroke_width(2))),
    )?;
    for x in (-12..=14).step_by(6) {
        plot.draw(
            &(EmptyElement::at(p)
                + PathElement::new(vec![(x, 15), (x - 5, 21)], INK.stroke_width(1))),
        )?;
    }
    Ok(())
}

/// A joint's name (or the names of joints drawn on one spot) and where it goes.
struct JointLabel {
    /// The joint, mm.
    at: (f64, f64),
    text: String,
    /// Unit direction from the joint to the label, y up.
    direction: (f64, f64),
}

/// Where each joint's name goes: points that fall on the same spot share one label; the label
/// sits on the side facing away from the links at the joint (a unit direction, y up), and
/// beside (not under) a ground pivot, whose symbol hangs below it.
fn joint_labels(eval: &Evaluation, pose: &[(f64, f64)], mm_per_px: f64) -> Vec<JointLabel> {
    let m = &fb(eval).linkage.mechanism;
    let same = 6.0 * mm_per_px;
    let fixed = |i: usize| is_fixed(m, i);
    let mut groups: Vec<(usize, Vec<usize>)> = Vec::new();
    for i in 0..pose.len().min(m.point_count()) {
        let p = pose[i];
        match groups.iter_mut().find(|(first, _)| {
            let q = pose[*first];
            (p.0 - q.0).hypot(p.1 - q.1) <= same
        }) {
            Some((_, members)) => members.push(i),
            None => groups.push((i, vec![i])),
        }
    }
    groups
        .into_iter()
        .map(|(first, members)| {
            let p = pose[first];
            let mut away = (0.0, 0.0);
            for link in m.links() {
                if !link.points.iter().any(|id| members.contains(&id.0)) {
                    continue;
                }
                for q in link.points.iter().filter(|id| !members.contains(&id.0)) {
                    let Some(q) = pose.get(q.0) else { continue };
                    let (dx, dy) = (p.0 - q.0, p.1 - q.1);
                    let d = dx.hypot(dy);
                    if d > same {
                        away = (away.0 + dx / d, away.1 + dy / d);
                    }
                }
            }
            let mut n = away.0.hypot(away.1);
            if n < 1e-6 {
                away = (1.0, 1.0);
                n = 2f64.sqrt();
            }
            let mut dir = (away.0 / n, away.1 / n);
            if members.iter().any(|&i| fixed(i)) {
                // Beside the pivot, slightly raised, away from its links horizontally.
                let side = if dir.0 < 0.0 { -1.0 } else { 1.0 };
                dir = (side * 1.4, 0.5);
            }
            let names: Vec<&str> = members.iter().map(|&i| m.names()[i].as_str()).collect();
            JointLabel {
                at: p,
                text: names.join(", "),
                direction: dir,
            }
        })
        .collect()
}

// ----------------------------------------------------------------------------------------
// Curves against crank angle

/// Crank angle, 0 to 360 deg, ticked every 45 deg (every 15 deg for light grid lines).
#[derive(Clone)]
pub struct CrankAxis;

impl Ranged for CrankAxis {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let t = (value / 360.0).clamp(-1.0, 2.0);
        limit.0 + (t * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        let most = hint.max_num_points();
        let step = if hint.weight().allow_light_points() && most >= 25 {
            15.0
        } else if most >= 9 {
            45.0
        } else if most >= 5 {
            90.0
        } else {
            180.0
        };
        let n = (360.0 / step) as usize;
        (0..=n).map(|k| step * k as f64).collect()
    }

    fn range(&self) -> std::ops::Range<f64> {
        0.0..360.0
    }
}

/// Crank angles and evaluation counts are labelled as whole numbers.
fn crank_label(x: &f64) -> String {
    format!("{x:.0}")
}

/// Where to anchor a note beside a point at crank angle `x` (deg): away from the plot edges.
fn note_hpos(x: f64) -> (HPos, i32) {
    if x < 50.0 {
        (HPos::Left, 6)
    } else if x > 310.0 {
        (HPos::Right, -6)
    } else {
        (HPos::Center, 0)
    }
}

/// Flap angle against crank angle, extremes marked, for each design.
pub fn flap_angle(file: &str, title: &str, shown: &[Shown]) -> Result<String, ReportError> {
    let values = shown.iter().flat_map(|s| {
        let a = &fb(s.eval).analysis;
        s.curves.flap.iter().flatten().map(|p| p.1).chain([
            a.flap_up.value.to_degrees(),
            -a.flap_down.value.to_degrees(),
        ])
    });
    let b = bounds(values);
    let (lo, hi) = padded(b, 0.0);
    let span = hi - lo;
    let y = (lo - 0.18 * span, hi + 0.4 * span);
    render(file, (WIDTH, 520), |root| {
        let area = titled(
            root,
            title,
            "flap angle of the wing spar O4 -> T above horizontal",
        )?;
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(CrankAxis, y.0..y.1)?;
        mesh(&mut chart, "crank angle (deg)", "flap angle (deg)")?;
        chart.draw_series(LineSeries::new(
            [(0.0, 0.0), (360.0, 0.0)],
            GREY.stroke_width(1),
        ))?;
        for s in shown {
            draw_runs(&mut chart, &s.curves.flap, s.color(), s.label)?;
        }
        for s in shown {
            let a = &fb(s.eval).analysis;
            let up = (a.flap_up.angle.to_degrees(), a.flap_up.value.to_degrees());
            let down = (
                a.flap_down.angle.to_degrees(),
                -a.flap_down.value.to_degrees(),
            );
            mark(
                &mut chart,
                up,
                s,
                format!("flap up {:.3}° at {:.1}°", up.1, up.0),
                true,
            )?;
            mark(
                &mut chart,
                down,
                s,
                format!("flap down {:.3}° at {:.1}°", -down.1, down.0),
                false,
            )?;
        }
        legend(&mut chart)
    })
}

/// Transmission angle against crank angle with the allowed window, extremes marked.
pub fn transmission_angle(
    file: &str,
    title: &str,
    shown: &[Shown],
    window: (f64, f64),
) -> Result<String, ReportError> {
    let values = shown.iter().flat_map(|s| {
        let t = &fb(s.eval).analysis.transmission;
        s.curves
            .transmission
            .iter()
            .flatten()
            .map(|p| p.1)
            .chain([t.min.value.to_degrees(), t.max.value.to_degrees()])
    });
    let b = bounds(values.chain([window.0, window.1]));
    let (lo, hi) = padded(b, 0.0);
    let span = hi - lo;
    let y = (lo - 0.15 * span, hi + 0.35 * span);
    render(file, (WIDTH, 520), |root| {
        let subtitle = format!(
            "angle at B between coupler and rocker; shaded: allowed {:.1}° to {:.1}°",
            window.0, window.1
        );
        let area = titled(root, title, &subtitle)?;
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(CrankAxis, y.0..y.1)?;
        mesh(&mut chart, "crank angle (deg)", "transmission angle (deg)")?;
        let band = (window.0.max(y.0), window.1.min(y.1));
        if band.0 < band.1 {
            chart.draw_series([Rectangle::new(
                [(0.0, band.0), (360.0, band.1)],
                BAND.mix(0.12).filled(),
            )])?;
        }
        for limit in [window.0, window.1] {
            if limit >= y.0 && limit <= y.1 {
                chart.draw_series(LineSeries::new(
                    [(0.0, limit), (360.0, limit)],
                    BAND.stroke_width(2),
                ))?;
            }
        }
        for s in shown {
            draw_runs(&mut chart, &s.curves.transmission, s.color(), s.label)?;
        }
        for s in shown {
            let t = &fb(s.eval).analysis.transmission;
            let max = (t.max.angle.to_degrees(), t.max.value.to_degrees());
            let min = (t.min.angle.to_degrees(), t.min.value.to_degrees());
            mark(
                &mut chart,
                max,
                s,
                format!("max {:.3}° at {:.1}°", max.1, max.0),
                true,
            )?;
            mark(
                &mut chart,
                min,
                s,
                format!("min {:.3}° at {:.1}°", min.1, min.0),
                false,
            )?;
        }
        legend(&mut chart)
    })
}

type Chart<'a, 'b, X> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<X, RangedCoordf64>>;

fn mesh<X>(chart: &mut Chart<X>, x: &str, y: &str) -> DrawResult
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_label_formatter(&crank_label)
        .x_desc(x)
        .y_desc(y)
        .label_style(font(13.0))
        .axis_desc_style(font(14.0))
        .light_line_style(RGBColor(242, 242, 242))
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()?;
    Ok(())
}

fn draw_runs<X>(chart: &mut Chart<X>, runs: &[Run], color: RGBColor, label: &str) -> DrawResult
where
    X: Ranged<ValueType = f64>,
{
    for (k, run) in runs.iter().enumerate() {
        let series =
            chart.draw_series(LineSeries::new(run.iter().copied(), color.stroke_width(2)))?;
        if k == 0 {
            series.label(label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(2))
            });
        }
    }
    Ok(())
}

/// A marked extreme, with its numbers beside it when the design is highlighted (or alone).
fn mark<X>(chart: &mut Chart<X>, at: (f64, f64), s: &Shown, note: String, above: bool) -> DrawResult
where
    X: Ranged<ValueType = f64>,
{
    if !(at.0.is_finite() && at.1.is_finite()) {
        return Ok(());
    }
    let color = s.color();
    chart.draw_series([EmptyElement::at(at) + Circle::new((0, 0), 5, color.filled())])?;
    if s.highlight {
        let (h, dx) = note_hpos(at.0);
        let (v, dy) = if above {
            (VPos::Bottom, -9)
        } else {
            (VPos::Top, 9)
        };
        let style = font(13.0).color(&color).pos(Pos::new(h, v));
        // A pale box behind the note keeps it legible over grid and limit lines.
        let (w, t) = chart.plotting_area().estimate_text_size(&note, &style)?;
        let (w, t) = (w as i32, t as i32);
        let x0 = match h {
            HPos::Left => dx,
            HPos::Right => dx - w,
            HPos::Center => dx - w / 2,
        };
        let y0 = match v {
            VPos::Bottom => dy - t,
            VPos::Top => dy,
            VPos::Center => dy - t / 2,
        };
        chart.draw_series([EmptyElement::at(at)
            + Rectangle::new(
                [(x0 - 3, y0 - 2), (x0 + w + 3, y0 + t + 2)],
                WHITE.mix(0.85).filled(),
            )])?;
        chart.draw_series([EmptyElement::at(at) + Text::new(note, (dx, dy), style)])?;
    }
    Ok(())
}

fn legend<'a, 'b: 'a, X>(chart: &mut Chart<'a, 'b, X>) -> DrawResult
where
    X: Ranged<ValueType = f64>,
{
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.9))
        .border_style(LIGHT_GREY)
        .label_font(font(13.0))
        .draw()?;
    Ok(())
}

// ----------------------------------------------------------------------------------------
// Convergence

/// What the convergence plot shows: all in objective units (deg), the sign of the objective.
pub struct Convergence<'a> {
    pub title: &'a str,
    pub objective_label: &'a str,
    /// (evaluations, best feasible objective) at each improvement.
    pub feasible_progress: &'a [(usize, f64)],
    /// Per run: (evaluations, best objective-equivalent merit) over its iterations.
    pub runs: Vec<Run>,
    pub evaluations: usize,
    /// The reported optimum.
    pub optimum: f64,
}

/// Best feasible objective against evaluations as a step line, each run's best merit faint
/// behind it (cut to the axis range: penalised merits can be far off), the optimum marked.
pub fn convergence(file: &str, c: &Convergence) -> Result<String, ReportError> {
    let progress: Vec<(f64, f64)> = c
        .feasible_progress
        .iter()
        .map(|&(e, o)| (e as f64, o))
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let end = c.evaluations.max(1) as f64;
    let end = progress.iter().map(|p| p.0).fold(end, f64::max);
    let mut step: Run = Vec::new();
    for (i, &(e, o)) in progress.iter().enumerate() {
        if i > 0 {
            step.push((e, progress[i - 1].1));
        }
        step.push((e, o));
    }
    if let Some(&(_, last)) = progress.last() {
        step.push((end, last));
    }
    let mut b = bounds(progress.iter().map(|p| p.1).chain([c.optimum]));
    if b.is_none() {
        // No feasible design seen: fall back to where each run ended.
        b = bounds(
            c.runs
                .iter()
                .filter_map(|r| r.last().map(|p| p.1))
                .filter(|v| v.abs() < 1e6),
        );
    }
    let (lo, hi) = padded(b, 0.0);
    let span = hi - lo;
    let y = (lo - 0.15 * span, hi + 0.35 * span);
    let x = (0.0, end * 1.02);
    render(file, (WIDTH, 520), |root| {
        let area = titled(
            root,
            c.title,
            "step: best feasible objective so far; faint: best merit of each run (penalised)",
        )?;
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        mesh(&mut chart, "evaluations", c.objective_label)?;
        let mut labelled = false;
        for run in &c.runs {
            for piece in clip(run, x, y) {
                let s =
                    chart.draw_series(LineSeries::new(piece, GREY.mix(0.45).stroke_width(1)))?;
                if !labelled {
                    s.label("best merit of each run").legend(|(x, y)| {
                        PathElement::new(vec![(x, y), (x + 22, y)], GREY.mix(0.45).stroke_width(1))
                    });
                    labelled = true;
                }
            }
        }
        let mut labelled = false;
        for piece in clip(&step, x, y) {
            let s = chart.draw_series(LineSeries::new(piece, BEST.stroke_width(2)))?;
            if !labelled {
                s.label("best feasible objective").legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], BEST.stroke_width(2))
                });
                labelled = true;
            }
        }
        if c.optimum.is_finite() && c.optimum >= y.0 && c.optimum <= y.1 {
            let at = (end, c.optimum);
            chart
                .draw_series([EmptyElement::at(at) + Circle::new((0, 0), 5, CRANK.filled())])?
                .label(format!("reported optimum {:.3}", c.optimum))
                .legend(|(x, y)| Circle::new((x + 11, y), 5, CRANK.filled()));
        }
        legend(&mut chart)
    })
}
