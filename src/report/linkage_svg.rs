//! The SVG plots of a linkage written point by point: the mechanism over the cycle with the
//! paths of its traced points (equal axis scaling, mm), the wing line's flap angle against
//! crank angle when it declares one, and every loop's transmission angle (drawn by
//! [`super::plot::loop_transmission`]).

use super::curves::{self, bounds, padded};
use super::linkage_curves::LinkageCurves;
use super::plot::{
    annotate, draw_bold_pose, draw_clipped, draw_faint_poses, draw_joint_labels, draw_joints,
    draw_line, equal_height, equal_scale, hpos_in, in_window, is_fixed, legend, mesh, mm_mesh,
    render, titled, CrankAxis, BEST, GREY, LIGHT_GREY, LOOP_COLOURS, MARGIN, NOMINAL, OTHER_LINKS,
    WIDTH, X_LABEL_AREA, Y_LABEL_AREA,
};
use super::ReportError;
use crate::evaluate::LinkageEvaluation;
use plotters::prelude::*;
use std::f64::consts::TAU;

fn link_color(name: &str, index: usize) -> RGBColor {
    match name {
        "ground" => GREY,
        _ => OTHER_LINKS[index % OTHER_LINKS.len()],
    }
}

/// The crank angle (rad) of the bold pose: flap up with a wing line, else 0.
fn bold_angle(eval: &LinkageEvaluation) -> f64 {
    eval.analysis.wing.map_or(0.0, |w| w.up.angle)
}

/// The linkage at eight crank angles (faint) and bold at flap up (or crank angle 0 without a
/// wing line), every declared link drawn, the paths of all moving points in light grey and of
/// the traced points in colour, every joint labelled.
pub fn mechanism(
    file: &str,
    eval: &LinkageEvaluation,
    curves: &LinkageCurves,
    title: &str,
    monochrome: bool,
) -> Result<String, ReportError> {
    let m = &eval.mechanism;
    let faint: Vec<_> = (0..8)
        .filter_map(|k| curves::pose(m, TAU * k as f64 / 8.0).points)
        .collect();
    let angle = bold_angle(eval);
    let bold = curves::pose(m, angle)
        .points
        .or_else(|| faint.first().cloned());
    let traced: Vec<(usize, RGBColor)> = eval
        .signals
        .trace
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let color = if monochrome {
                NOMINAL
            } else {
                LOOP_COLOURS[(k + 4) % LOOP_COLOURS.len()]
            };
            (p.0, color)
        })
        .collect();
    let pts = curves
        .paths
        .iter()
        .flatten()
        .flatten()
        .chain(bold.iter().flatten());
    let xs = padded(bounds(pts.clone().map(|p| p.0)), 0.06);
    let ys = padded(bounds(pts.map(|p| p.1)), 0.06);
    let overhead = 70.0 + f64::from(MARGIN + X_LABEL_AREA);
    let height = equal_height(xs, ys, overhead);
    let what = if eval.analysis.wing.is_some() {
        "flap up"
    } else {
        "crank angle 0"
    };
    let traced_names: Vec<&str> = eval.signals.trace.iter().map(|&p| m.name(p)).collect();
    let subtitle = format!(
        "bold: crank at {:.1}° ({what}); faint: every 45° of crank; coloured: paths of {}",
        angle.rem_euclid(TAU).to_degrees(),
        if traced_names.is_empty() {
            "no traced point".to_string()
        } else {
            traced_names.join(", ")
        }
    );
    let color_of = |name: &str, index: usize| {
        if monochrome && name != "ground" {
            NOMINAL
        } else {
            link_color(name, index)
        }
    };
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
        for (i, runs) in curves.paths.iter().enumerate() {
            if is_fixed(m, i) || traced.iter().any(|&(t, _)| t == i) {
                continue;
            }
            for run in runs {
                draw_clipped(plot, run, window, LIGHT_GREY.stroke_width(1))?;
            }
        }
        for &(p, color) in &traced {
            for run in curves.path(crate::linkage::PointId(p)) {
                draw_clipped(plot, run, window, color.stroke_width(2))?;
            }
        }
        draw_faint_poses(plot, m, &faint, window, color_of)?;
        let Some(pose) = &bold else {
            return Ok(());
        };
        draw_bold_pose(plot, m, pose, window, 0.12, color_of)?;
        draw_joints(plot, pose, inside)?;
        draw_joint_labels(plot, m, pose, scale, inside)
    })
}

/// The wing line's flap angle against crank angle, with its refined limits marked: the
/// nominal design thin and grey behind the optimum.
pub fn flap_angle(
    file: &str,
    title: &str,
    shown: &[(&str, &LinkageEvaluation, &LinkageCurves, bool)],
) -> Result<String, ReportError> {
    let deg = f64::to_degrees;
    let values = shown.iter().flat_map(|(_, e, c, _)| {
        c.flap.iter().flatten().map(|p| p.1).chain(
            e.analysis
                .wing
                .iter()
                .flat_map(|w| [deg(w.up.value), -deg(w.down.value)]),
        )
    });
    let (lo, hi) = padded(bounds(values), 0.0);
    let span = hi - lo;
    let y = (lo - 0.15 * span, hi + 0.3 * span);
    render(file, (WIDTH, 500), |root| {
        let area = titled(
            root,
            title,
            "direction of the wing line above horizontal; marked: refined flap limits",
        )?;
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(CrankAxis, y.0..y.1)?;
        mesh(&mut chart, "crank angle (deg)", "flap angle (deg)")?;
        for &(label, e, c, highlight) in shown {
            let style = if highlight {
                BEST.stroke_width(2)
            } else {
                NOMINAL.mix(0.8).stroke_width(1)
            };
            draw_line(&mut chart, &c.flap, style, Some(label.to_string()))?;
            let Some(w) = e.analysis.wing.filter(|_| highlight) else {
                continue;
            };
            for (x, v, name, above) in [
                (w.up.angle, deg(w.up.value), "up", true),
                (w.down.angle, -deg(w.down.value), "down", false),
            ] {
                let x = x.rem_euclid(TAU).to_degrees();
                let note = format!("flap {name} {:.2}° at {x:.1}°", v.abs());
                annotate(
                    &mut chart,
                    (x, v),
                    BEST,
                    Some(note),
                    above,
                    hpos_in(x, 360.0),
                )?;
            }
        }
        legend(&mut chart)
    })
}
