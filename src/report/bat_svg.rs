//! The bat wing's SVG plots: the skeleton over the cycle with the membrane at its most
//! extended and most folded poses (equal axis scaling, mm), the span and membrane area
//! against crank angle with their extremes and ratios, and both loops' transmission angles
//! against crank angle with the allowed band. The primitives they draw with are in
//! [`super::plot`]; the equal-scale helpers are shared with [`super::fold_svg`].

use super::bat_curves::{membrane, BatCurves};
use super::curves::{self, bounds, padded, Run};
use super::plot::{
    annotate, clip_polygon, draw_joint_labels, font, is_fixed, mesh, outline, render, titled,
    Chart, CrankAxis, DrawResult, BEST, COUPLER, CRANK, GREY, INK, LIGHT_GREY, MARGIN, OTHER_LINKS,
    ROCKER, TIP_PATH, WIDTH, X_LABEL_AREA, Y_LABEL_AREA,
};
use super::plot::{
    draw_bold_pose, draw_clipped, draw_faint_poses, draw_joints, draw_line, equal_height,
    equal_scale, hpos_in, in_window, loop_transmission, mm_mesh,
};
use super::ReportError;
use crate::evaluate::BatWingEvaluation;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::f64::consts::TAU;

/// Membrane fills: most extended and most folded.
const EXTENDED: RGBColor = RGBColor(31, 100, 190);
const FOLDED: RGBColor = RGBColor(230, 140, 20);
/// Paths of the elbow P2 and the wrist P3 (the finger tips': [`TIP_PATH`]).
const ELBOW: RGBColor = RGBColor(25, 135, 60);
const WRIST: RGBColor = RGBColor(20, 150, 160);
/// Area curve.
const AREA: RGBColor = RGBColor(140, 50, 170);

fn link_color(name: &str, index: usize) -> RGBColor {
    match name {
        "ground" => GREY,
        "crank" => CRANK,
        "coupler" => COUPLER,
        "humerus" => ROCKER,
        "radius" => OTHER_LINKS[0],
        "forearm" => OTHER_LINKS[2],
        _ => OTHER_LINKS[index % OTHER_LINKS.len()],
    }
}

/// Crank angle (deg, within 0..360) of an analysis angle (rad).
fn crank_deg(angle: f64) -> f64 {
    angle.rem_euclid(TAU).to_degrees()
}

/// The skeleton at six crank angles (faint) and at mid-downstroke (bold), every link of
/// `Mechanism::links()` drawn (multi-point links as light polygons), the membrane outline
/// filled at the widest and at the narrowest span, the paths of the elbow P2, the wrist P3
/// and the finger tips, and every joint labelled. Equal scaling on both axes, mm.
pub fn mechanism(
    file: &str,
    eval: &BatWingEvaluation,
    curves: &BatCurves,
    title: &str,
) -> Result<String, ReportError> {
    let linkage = &eval.linkage;
    let a = &eval.analysis;
    let m = &linkage.mechanism;
    let faint: Vec<_> = (0..6)
        .filter_map(|k| curves::pose(m, TAU * k as f64 / 6.0).points)
        .collect();
    let bold_angle = a.mid_downstroke.crank_angle;
    let bold = curves::pose(m, bold_angle)
        .points
        .or_else(|| faint.first().cloned());
    let extended = membrane(eval, a.span_max.angle);
    let folded = membrane(eval, a.span_min.angle);
    let emphasised = [
        (linkage.p2, ELBOW),
        (linkage.p3, WRIST),
        (linkage.tips[0], TIP_PATH),
        (linkage.tips[1], TIP_PATH),
        (linkage.tips[2], TIP_PATH),
    ];
    let pts = curves
        .paths
        .iter()
        .flatten()
        .flatten()
        .chain(bold.iter().flatten())
        .chain(extended.iter().flatten())
        .chain(folded.iter().flatten());
    let xs = padded(bounds(pts.clone().map(|p| p.0)), 0.06);
    let ys = padded(bounds(pts.map(|p| p.1)), 0.06);
    let overhead = 70.0 + f64::from(MARGIN + X_LABEL_AREA);
    let height = equal_height(xs, ys, overhead);
    let subtitle = format!(
        "bold: crank at {:.1}° (mid-downstroke, span {:.1} mm); faint: every 60° of crank",
        crank_deg(bold_angle),
        a.mid_downstroke.span * 1e3,
    );
    let notes = [
        (
            format!(
                "membrane at the widest span, {:.1} mm",
                a.span_max.value * 1e3
            ),
            EXTENDED,
        ),
        (
            format!(
                "membrane at the narrowest span, {:.1} mm",
                a.span_min.value * 1e3
            ),
            FOLDED,
        ),
        ("path of the elbow P2".to_string(), ELBOW),
        ("path of the wrist P3".to_string(), WRIST),
        ("paths of the finger tips T1, T2, T3".to_string(), TIP_PATH),
    ];
    render(file, (WIDTH, height), |root| {
        let area = titled(root, title, &subtitle)?;
        let (x, y, scale) = equal_scale(area.dim_in_pixel(), xs, ys);
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        mm_mesh(&mut chart)?;
        let plot = chart.plotting_area();
        let window = (x, y);
        let inside = |p: (f64, f64)| in_window(window, p);
        let line = |pts: &[(f64, f64)], style: ShapeStyle| draw_clipped(plot, pts, window, style);
        // Membranes, behind everything.
        for (ring, color) in [(&folded, FOLDED), (&extended, EXTENDED)] {
            let Some(ring) = ring else { continue };
            let cut = clip_polygon(ring, x, y);
            if cut.len() > 2 {
                plot.draw(&Polygon::new(cut, color.mix(0.14).filled()))?;
            }
            line(&outline(ring), color.mix(0.7).stroke_width(1))?;
        }
        // Paths: the other moving points light grey, the emphasised on top.
        for (i, runs) in curves.paths.iter().enumerate() {
            if is_fixed(m, i) || emphasised.iter().any(|&(e, _)| e.0 == i) {
                continue;
            }
            for run in runs {
                line(run, LIGHT_GREY.stroke_width(1))?;
            }
        }
        for &(p, color) in &emphasised {
            for run in curves.path(p) {
                line(run, color.stroke_width(2))?;
            }
        }
        draw_faint_poses(plot, m, &faint, window, link_color)?;
        let Some(pose) = &bold else {
            return Ok(());
        };
        // Bold pose: ground dashed, multi-point links as light polygons.
        draw_bold_pose(plot, m, pose, window, 0.08, link_color)?;
        draw_joints(plot, pose, inside)?;
        draw_joint_labels(plot, m, pose, scale, inside)?;
        for (k, (text, color)) in notes.iter().enumerate() {
            note(plot, text, *color, k)?;
        }
        Ok(())
    })
}

/// Line `k` of the key at the top right of a plot, with a swatch of `color`.
fn note(plot: &super::plot::Plot, text: &str, color: RGBColor, k: usize) -> DrawResult {
    let style = font(13.0).color(&INK);
    let (w, h) = plot.estimate_text_size(text, &style)?;
    let (w, h) = (w as i32, h as i32);
    let (x_range, y_range) = (plot.get_x_range(), plot.get_y_range());
    let corner = (x_range.end, y_range.end);
    let y = 8 + 18 * k as i32;
    let x0 = -w - 34;
    plot.draw(
        &(EmptyElement::at(corner)
            + Rectangle::new([(x0 - 4, y - 2), (-6, y + h + 2)], WHITE.mix(0.85).filled())
            + Rectangle::new([(x0, y + 2), (x0 + 16, y + h - 2)], color.mix(0.5).filled())
            + Text::new(text.to_string(), (x0 + 22, y), style)),
    )?;
    Ok(())
}

/// A dashed vertical line at crank angle `x` (deg) with a name at its top.
fn marker(chart: &mut Chart<CrankAxis>, x: f64, y: (f64, f64), name: &str) -> DrawResult {
    chart.draw_series([DashedPathElement::new(
        vec![(x, y.0), (x, y.1)],
        5,
        4,
        GREY.stroke_width(1),
    )])?;
    chart.draw_series([Text::new(
        name.to_string(),
        (x, y.1),
        font(12.0)
            .color(&GREY)
            .pos(plotters::style::text_anchor::Pos::new(
                hpos_in(x, 360.0).0,
                plotters::style::text_anchor::VPos::Top,
            )),
    )])?;
    Ok(())
}

/// One panel of a signal against crank angle, its extremes marked.
#[allow(clippy::too_many_arguments)]
fn signal_panel(
    area: &super::plot::Area,
    runs: &[Run],
    (min, max): ((f64, f64), (f64, f64)),
    y_label: &str,
    color: RGBColor,
    unit: &str,
    decimals: usize,
    strokes: [f64; 2],
) -> DrawResult {
    let values = runs.iter().flatten().map(|p| p.1).chain([min.1, max.1]);
    let (lo, hi) = padded(bounds(values), 0.0);
    let span = (hi - lo).max(1e-9);
    let y = (lo - 0.25 * span, hi + 0.3 * span);
    let mut chart = ChartBuilder::on(area)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(CrankAxis, y.0..y.1)?;
    mesh(&mut chart, "crank angle (deg)", y_label)?;
    marker(&mut chart, strokes[0], y, "mid-downstroke")?;
    marker(&mut chart, strokes[1], y, "mid-upstroke")?;
    draw_line(&mut chart, runs, color.stroke_width(2), None)?;
    for ((x, v), name, above) in [(max, "max", true), (min, "min", false)] {
        let note = format!("{name} {v:.decimals$} {unit} at {x:.1}°");
        annotate(
            &mut chart,
            (x, v),
            color,
            Some(note),
            above,
            hpos_in(x, 360.0),
        )?;
    }
    Ok(())
}

/// The span (top) and the membrane area (bottom) against crank angle, the extremes marked,
/// mid-downstroke and mid-upstroke as dashed lines; the span and area ratios in the caption.
pub fn span_area(
    file: &str,
    title: &str,
    eval: &BatWingEvaluation,
    curves: &BatCurves,
) -> Result<String, ReportError> {
    let a = &eval.analysis;
    let subtitle = format!(
        "span: largest x of the skeleton; area: membrane outline; span ratio {:.3}, area \
         ratio {:.3} (max / min)",
        a.span_ratio, a.area_ratio
    );
    let strokes = [
        crank_deg(a.mid_downstroke.crank_angle),
        crank_deg(a.mid_upstroke.crank_angle),
    ];
    let at = |e: &crate::analysis::extrema::Extremum, k: f64| (crank_deg(e.angle), e.value * k);
    render(file, (WIDTH, 760), |root| {
        let area = titled(root, title, &subtitle)?;
        let (_, h) = area.dim_in_pixel();
        let (top, bottom) = area.split_vertically(h / 2);
        signal_panel(
            &top,
            &curves.span,
            (at(&a.span_min, 1e3), at(&a.span_max, 1e3)),
            "span (mm)",
            BEST,
            "mm",
            1,
            strokes,
        )?;
        signal_panel(
            &bottom.margin(10, 0, 0, 0),
            &curves.area,
            (at(&a.area_min, 1e6), at(&a.area_max, 1e6)),
            "membrane area (mm²)",
            AREA,
            "mm²",
            0,
            strokes,
        )
    })
}

/// Both loops' transmission angles against crank angle, with the allowed window shaded and
/// each loop's extremes marked.
pub fn transmission_angle(
    file: &str,
    title: &str,
    eval: &BatWingEvaluation,
    curves: &BatCurves,
    window: (f64, f64),
) -> Result<String, ReportError> {
    let subtitle = format!(
        "angle at each dyad joint between its two links: P5 (coupler and humerus lever), P4 \
         (forearm and radius link); shaded: allowed {:.1}° to {:.1}°",
        window.0, window.1
    );
    loop_transmission(
        file,
        title,
        &subtitle,
        &eval.analysis.transmission,
        &curves.transmission,
        window,
    )
}
