//! The target-path part of a report, when the problem has a `[target_path]`: the Markdown
//! section (the match mode, the harmonics, the error figures and the independent check),
//! `target_path.svg` (the target over the achieved path at equal scale: the path as it is for
//! a positional match, each target joined to its nearest point; for a shape match, the path
//! carried onto the target by its best similarity alignment) and `path_error.svg` (each
//! target point's error, in the order given).

use super::curves::{bounds, mm, padded};
use super::markdown::num;
use super::plot::{
    equal_height, fine_mesh, font, group, key_rows, mark_plot_area, mm_drawing, page, px, render,
    tick_label, titled, upx, with_key_band, Swatch, BEST, CRANK, FULL_WIDTH, KEY_ROW, MARGIN,
    WIDTH, X_LABEL_AREA, Y_LABEL_AREA,
};
use super::{File, ReportError};
use crate::analysis::path_match::{Check, MatchMode, PathMatch};
use crate::evaluate::Evaluation;
use crate::linkage::Vec2;
use crate::optimize::Study;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::fmt::Write;

/// The overlay's file.
pub const OVERLAY: &str = "target_path.svg";
/// The error plot's file.
pub const ERRORS: &str = "path_error.svg";

/// The target's colour.
const TARGET: RGBColor = RGBColor(230, 140, 20);

/// The design a report shows, and its match.
fn shown(study: &Study) -> Option<(&Evaluation, &PathMatch)> {
    let e = study.search.as_ref().map_or(&study.nominal, |s| &s.best);
    Some((e, e.analysis.target.as_ref()?))
}

/// A length in mm: fixed decimals, or three significant digits when tiny.
fn small_mm(metres: f64) -> String {
    let v = metres * 1e3;
    if v != 0.0 && v.abs() < 1e-3 {
        format!("{v:.3e}")
    } else {
        num(v, 4)
    }
}

/// The achieved path as drawn (mm): as it is, or aligned onto the target.
fn drawn_path(e: &Evaluation, m: &PathMatch) -> Vec<(f64, f64)> {
    let raw = e.motion.path(m.point);
    let place = |p: &Vec2| match &m.check {
        Some(Check::Procrustes {
            scale,
            rotation,
            offset,
            ..
        }) => {
            let (s, c) = rotation.sin_cos();
            let q = Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y) * *scale + offset;
            mm(&q)
        }
        _ => mm(p),
    };
    let mut path: Vec<(f64, f64)> = raw.iter().map(place).collect();
    if let Some(&first) = path.first() {
        path.push(first);
    }
    path
}

/// The section of `study`'s report on its target path (nothing without one).
pub fn section(out: &mut String, study: &Study) -> std::fmt::Result {
    let Some((_, m)) = shown(study) else {
        return Ok(());
    };
    writeln!(out, "## Target path\n")?;
    let design = if study.search.is_some() {
        "optimum"
    } else {
        "nominal"
    };
    let order = if m.ordered {
        "in the order of travel"
    } else {
        "in no particular order"
    };
    match m.mode {
        MatchMode::Position => {
            writeln!(
                out,
                "The path of {} ({design} design) against {} target points given {order}, matched \
                 by **position**: each target's distance to the closed path, the crank angle at \
                 which it is passed free, refined on the continuous path with the linkage's \
                 rates (not on the polygon of samples).\n",
                m.name,
                m.targets.len()
            )?;
            writeln!(out, "| figure | value |")?;
            writeln!(out, "| --- | ---: |")?;
            writeln!(out, "| RMS distance (mm) | {} |", small_mm(m.rms()))?;
            writeln!(out, "| largest distance (mm) | {} |", small_mm(m.max().0))?;
            if let Some(turns) = m.turns {
                writeln!(
                    out,
                    "| turns of the matched crank angles, in the targets' order | {turns} |"
                )?;
            }
            if let Some(Check::DensePolyline {
                samples,
                rms,
                max,
                largest_difference,
            }) = &m.check
            {
                writeln!(
                    out,
                    "| check: RMS distance to a polyline of {samples} samples (mm) | {} |",
                    small_mm(*rms)
                )?;
                writeln!(
                    out,
                    "| check: largest distance to that polyline (mm) | {} |",
                    small_mm(*max)
                )?;
                writeln!(
                    out,
                    "| check: largest absolute difference, polyline against refined (mm) | {} |",
                    small_mm(*largest_difference)
                )?;
            }
            writeln!(out)?;
            writeln!(
                out,
                "The check measures each target again against the chords of a path sampled \
                 {}x as densely; chords stray from the curve by about (sample spacing)² x \
                 curvature / 8, so the two agree to that.\n",
                crate::analysis::path_match::DENSE_FACTOR
            )?;
            writeln!(
                out,
                "| target | x (mm) | y (mm) | nearest x (mm) | nearest y (mm) | crank angle (deg) | distance (mm) |"
            )?;
            writeln!(out, "| ---: | ---: | ---: | ---: | ---: | ---: | ---: |")?;
            for (k, q) in m.targets.iter().enumerate() {
                let p = m
                    .matched
                    .get(k)
                    .copied()
                    .unwrap_or(Vec2::new(f64::NAN, f64::NAN));
                writeln!(
                    out,
                    "| {} | {} | {} | {} | {} | {} | {} |",
                    k + 1,
                    num(q.x * 1e3, 4),
                    num(q.y * 1e3, 4),
                    num(p.x * 1e3, 4),
                    num(p.y * 1e3, 4),
                    num(m.angles.get(k).map_or(f64::NAN, |a| a.to_degrees()), 3),
                    small_mm(m.errors.get(k).copied().unwrap_or(f64::NAN)),
                )?;
            }
            writeln!(out)?;
        }
        MatchMode::Shape { harmonics } => {
            writeln!(
                out,
                "The path of {} ({design} design) against {} target points given {order}, matched \
                 by **shape**: the elliptic Fourier descriptors of both closed polygons (Kuhl & \
                 Giardina 1982, harmonics 1 to {harmonics}), each normalised for position, size, \
                 rotation and starting point; the shape error is the Euclidean norm of their \
                 difference, least over the target's normal forms ({}).\n",
                m.name,
                m.targets.len(),
                if m.ordered {
                    "both ends of its first major axis"
                } else {
                    "both ends of its first major axis, both directions of travel"
                }
            )?;
            writeln!(out, "| figure | value |")?;
            writeln!(out, "| --- | ---: |")?;
            writeln!(
                out,
                "| shape error | {} |",
                num(m.shape_error.unwrap_or(f64::NAN), 6)
            )?;
            if let Some(Check::Procrustes {
                rms,
                max,
                scale,
                rotation,
                ..
            }) = &m.check
            {
                writeln!(
                    out,
                    "| check: RMS distance after the best similarity alignment (mm) | {} |",
                    small_mm(*rms)
                )?;
                writeln!(
                    out,
                    "| check: largest distance after it (mm) | {} |",
                    small_mm(*max)
                )?;
                writeln!(out, "| alignment's scale | {} |", num(*scale, 4))?;
                writeln!(
                    out,
                    "| alignment's rotation (deg) | {} |",
                    num(rotation.to_degrees(), 2)
                )?;
            }
            writeln!(out)?;
            writeln!(
                out,
                "The check does not use the descriptors: the path is resampled at the targets' \
                 arc-length fractions from the best starting point{}, and scaled, turned and \
                 moved onto the targets by least squares (Procrustes); its RMS is in the \
                 target's millimetres.\n",
                if m.ordered { "" } else { " and direction" }
            )?;
        }
    }
    writeln!(out, "![Target and achieved paths]({OVERLAY})\n")?;
    writeln!(out, "![Error along the target]({ERRORS})\n")
}

/// The two plots (none without a target path).
pub fn files(study: &Study) -> Result<Vec<File>, ReportError> {
    let Some((e, m)) = shown(study) else {
        return Ok(Vec::new());
    };
    let mut files = vec![(OVERLAY, overlay(study, e, m)?)];
    if !m.errors.is_empty() {
        files.push((ERRORS, errors(study, m)?));
    }
    Ok(files)
}

fn overlay(study: &Study, e: &Evaluation, m: &PathMatch) -> Result<String, ReportError> {
    let path = drawn_path(e, m);
    let mut target: Vec<(f64, f64)> = m.targets.iter().map(mm).collect();
    let marks = target.clone();
    if let Some(&first) = target.first() {
        target.push(first);
    }
    let matched: Vec<(f64, f64)> = m.matched.iter().map(mm).collect();
    let pts = path.iter().chain(&target);
    let (x0, x1) = padded(bounds(pts.clone().map(|p| p.0)), 0.1);
    let (y0, y1) = padded(bounds(pts.map(|p| p.1)), 0.12);
    let aligned = matches!(m.check, Some(Check::Procrustes { .. }));
    // At most about 24 numbers, so that they stay apart.
    let every = m.targets.len().div_ceil(24).max(1);
    let numbered = if every == 1 {
        "numbered, joined in the order given".to_string()
    } else {
        format!("one in {every} numbered, joined in the order given")
    };
    let mut key: Vec<(String, Swatch)> = vec![
        (
            format!("target: {} points ({numbered})", m.targets.len()),
            Swatch::Dot(TARGET),
        ),
        (
            if aligned {
                format!("path of {}, carried onto the target by similarity", m.name)
            } else {
                format!("path of {}", m.name)
            },
            Swatch::Line(BEST, 2),
        ),
    ];
    if !matched.is_empty() {
        key.push((
            if aligned {
                "its points at the targets' arc-length fractions".to_string()
            } else {
                "nearest point of the path to each target".to_string()
            },
            Swatch::Dot(CRANK),
        ));
    }
    let key_height = key_rows(&key, FULL_WIDTH - 2 * MARGIN) as u32 * KEY_ROW + upx(12);
    let height = equal_height(
        (x0, x1),
        (y0, y1),
        90.0 + f64::from(page(MARGIN + X_LABEL_AREA)),
    ) + page(key_height);
    let title = format!("{}: target path of {}", study.problem.name, m.name);
    let subtitle = match m.mode {
        MatchMode::Position => format!(
            "matched by position, timing free: RMS {} mm, largest {} mm",
            small_mm(m.rms()),
            small_mm(m.max().0)
        ),
        MatchMode::Shape { harmonics } => format!(
            "matched by shape ({harmonics} harmonics): shape error {}",
            num(m.shape_error.unwrap_or(f64::NAN), 4)
        ),
    };
    render(OVERLAY, (WIDTH, height), |root| {
        let chart = mm_drawing(
            root,
            (&title, &subtitle),
            &key,
            key_height,
            ((x0, x1), (y0, y1)),
        )?;
        let plot = chart.plotting_area();
        group(&plot.strip_coord_spec(), "data", || {
            plot.draw(&PathElement::new(
                target.clone(),
                TARGET.stroke_width(upx(1)),
            ))?;
            plot.draw(&PathElement::new(path.clone(), BEST.stroke_width(upx(2))))?;
            for (q, p) in marks.iter().zip(&matched) {
                plot.draw(&PathElement::new(vec![*q, *p], CRANK.stroke_width(upx(1))))?;
                plot.draw(&(EmptyElement::at(*p) + Circle::new((0, 0), upx(3), CRANK.filled())))?;
            }
            for q in &marks {
                plot.draw(&(EmptyElement::at(*q) + Circle::new((0, 0), upx(4), TARGET.filled())))?;
            }
            // A number is left out where it would sit on one already drawn (the lemniscate's
            // crossing is passed twice).
            let apart = 0.03 * (x1 - x0).max(y1 - y0);
            let mut labelled: Vec<(f64, f64)> = Vec::new();
            for (k, q) in marks.iter().enumerate().step_by(every) {
                if labelled
                    .iter()
                    .any(|p| (p.0 - q.0).hypot(p.1 - q.1) < apart)
                {
                    continue;
                }
                labelled.push(*q);
                plot.draw(
                    &(EmptyElement::at(*q)
                        + Text::new(
                            format!("{}", k + 1),
                            (px(6), px(-6)),
                            font(12.0)
                                .color(&TARGET)
                                .pos(Pos::new(HPos::Left, VPos::Bottom)),
                        )),
                )?;
            }
            Ok(())
        })
    })
}

fn errors(study: &Study, m: &PathMatch) -> Result<String, ReportError> {
    let points: Vec<(f64, f64)> = m
        .errors
        .iter()
        .enumerate()
        .map(|(k, e)| ((k + 1) as f64, e * 1e3))
        .filter(|p| p.1.is_finite())
        .collect();
    let n = m.errors.len() as f64;
    let top = points.iter().map(|p| p.1).fold(0.0, f64::max);
    let top = if top > 0.0 { top * 1.15 } else { 1e-12 };
    let tiny = top < 1e-3;
    let what = match m.mode {
        MatchMode::Position => "distance to the path, timing free (mm)",
        MatchMode::Shape { .. } => "distance after the similarity alignment (mm)",
    };
    let key = vec![(
        format!("error of each target point of {}", m.name),
        Swatch::Line(BEST, 2),
    )];
    let title = format!("{}: error along the target path", study.problem.name);
    let subtitle = format!(
        "target points in the order given; RMS {} mm, largest {} mm",
        small_mm(m.rms()),
        small_mm(m.max().0)
    );
    render(
        ERRORS,
        (WIDTH, 440 + super::plot::key_height_px(&key)),
        |root| {
            let area = titled(root, &title, &subtitle)?;
            let (area, band) = with_key_band(&area, &key);
            let mut chart = ChartBuilder::on(&area)
                .x_label_area_size(X_LABEL_AREA)
                .y_label_area_size(Y_LABEL_AREA + px(20) as u32)
                .build_cartesian_2d(0.5..n + 0.5, 0.0..top)?;
            {
                let mut mesh = chart.configure_mesh();
                fine_mesh(&mut mesh)
                    .x_labels(m.errors.len().min(20))
                    .x_label_formatter(&|v| format!("{v:.0}"))
                    .y_label_formatter(&|v| {
                        if tiny {
                            format!("{v:.1e}")
                        } else {
                            tick_label(v)
                        }
                    })
                    .x_desc("target point")
                    .y_desc(what)
                    .draw()?;
            }
            mark_plot_area(&chart)?;
            let data = chart.plotting_area().strip_coord_spec();
            group(&data, "data", || {
                chart.draw_series(LineSeries::new(
                    points.iter().copied(),
                    BEST.stroke_width(upx(2)),
                ))?;
                chart.draw_series(
                    points
                        .iter()
                        .map(|&p| Circle::new(p, upx(3), BEST.filled())),
                )?;
                Ok(())
            })?;
            super::plot::key_below(&band, &key)
        },
    )
}
