//! The four-bar's SVG plots: the mechanism over its cycle (equal axis scaling, mm), and the
//! flap angle and transmission angle against crank angle, the nominal design beside the
//! optimum. The primitives they draw with are in [`super::plot`].

use super::curves::{self, bounds, padded, Curves};
use super::plot::{
    annotate, draw_ground_pivot, draw_joint_labels, draw_runs, font, is_fixed, legend, mesh,
    note_hpos, outline, render, titled, CrankAxis, BEST, COUPLER, CRANK, GREY, LIGHT_GREY, MARGIN,
    NOMINAL, OTHER_LINKS, ROCKER, TIP_PATH, WIDTH, X_LABEL_AREA, Y_LABEL_AREA,
};
use super::plot::{
    draw_joints, equal_height, equal_scale, mm_mesh, transmission_chart, Chart, DrawResult,
};
use super::ReportError;
use crate::evaluate::FourBarEvaluation;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::f64::consts::TAU;

/// One design as it appears in a plot.
pub struct Shown<'a> {
    pub label: &'a str,
    pub eval: &'a FourBarEvaluation,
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

/// The mechanism at eight crank angles (faint) and at flap up (bold), with the path of every
/// moving point and the wing-spar point's path emphasised. Equal scaling on both axes.
pub fn mechanism(
    file: &str,
    eval: &FourBarEvaluation,
    curves: &Curves,
    title: &str,
    monochrome: bool,
) -> Result<String, ReportError> {
    let linkage = &eval.linkage;
    let m = &linkage.mechanism;
    let faint: Vec<_> = (0..8)
        .map(|k| curves::pose(m, TAU * k as f64 / 8.0))
        .filter_map(|p| p.points)
        .collect();
    // Bold at flap up; at crank angle 0, or the first faint pose, if that cannot be placed.
    let at_flap_up = curves::pose(m, eval.analysis.flap_up.angle);
    let bold_at_flap_up = at_flap_up.points.is_some();
    let bold_note = match at_flap_up.points {
        Some(_) => format!("crank at {:.1}° (flap up)", at_flap_up.crank_deg),
        None => "crank at 0°".to_string(),
    };
    let bold = at_flap_up
        .points
        .or_else(|| curves::pose(m, 0.0).points)
        .or_else(|| faint.first().cloned());
    let tip_at = |crank: f64| {
        curves::pose(m, crank)
            .points
            .and_then(|p| p.get(linkage.tip.0).copied())
    };
    let up_tip = tip_at(eval.analysis.flap_up.angle);
    let down_tip = tip_at(eval.analysis.flap_down.angle);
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
    let (y0, y1) = (y0 - 0.04 * (y1 - y0), y1);

    let overhead = 70.0 + f64::from(MARGIN + X_LABEL_AREA);
    let height = equal_height((x0, x1), (y0, y1), overhead);

    let subtitle = format!(
        "bold: {bold_note}; faint: every 45° of crank; {}: path of the wing-spar point T, \
         squares at flap up and flap down",
        if monochrome { "dark grey" } else { "purple" }
    );
    render(file, (WIDTH, height), |root| {
        let area = titled(root, title, &subtitle)?;
        // Equal scale: widen whichever axis has fewer mm per pixel.
        let (x, y, scale) = equal_scale(area.dim_in_pixel(), (x0, x1), (y0, y1));
        let mut chart = ChartBuilder::on(&area)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        mm_mesh(&mut chart)?;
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
        draw_joints(plot, &pose, |_| true)?;
        draw_joint_labels(plot, m, &pose, scale, |_| true)?;
        Ok(())
    })
}

/// Flap angle against crank angle, extremes marked, for each design.
pub fn flap_angle(file: &str, title: &str, shown: &[Shown]) -> Result<String, ReportError> {
    let values = shown.iter().flat_map(|s| {
        let a = &s.eval.analysis;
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
            let a = &s.eval.analysis;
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
        let t = &s.eval.analysis.transmission;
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
        let mut chart = transmission_chart(&area, y, window)?;
        for s in shown {
            draw_runs(&mut chart, &s.curves.transmission, s.color(), s.label)?;
        }
        for s in shown {
            let t = &s.eval.analysis.transmission;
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

/// A marked extreme, with its numbers beside it when the design is highlighted (or alone).
fn mark<X>(chart: &mut Chart<X>, at: (f64, f64), s: &Shown, note: String, above: bool) -> DrawResult
where
    X: Ranged<ValueType = f64>,
{
    let note = s.highlight.then_some(note);
    annotate(chart, at, s.color(), note, above, note_hpos(at.0))
}
