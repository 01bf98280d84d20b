//! `tip_path.svg`: every traced point's path over the cycle at equal scale, with the shape
//! the analysis found: each path's lobes shaded by sense and numbered, its self-crossings
//! marked with their coordinates, arrows in the direction of travel, the first path's extent
//! as a width-by-height box, and below the plot, each path's verdict and lobes.

use super::curves::{bounds, mm, padded};
use super::drawing::path_colours;
use super::plot::{
    equal_height, font, key_rows, mm_drawing, page, px, render, text_width, upx, Swatch, CRANK,
    FINE, FULL_WIDTH, GREY, KEY_ROW, MARGIN, TEXT_HEIGHT, WIDTH, X_LABEL_AREA,
};
use super::ReportError;
use crate::analysis::figure_eight::{Lobe, PathShape, PathSpan, Sense};
use crate::evaluate::Evaluation;
use crate::linkage::Vec2;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Lobe fills by sense.
const CCW: RGBColor = RGBColor(31, 100, 190);
const CW: RGBColor = RGBColor(230, 140, 20);

fn sense_colour(sense: Sense) -> RGBColor {
    match sense {
        Sense::CounterClockwise => CCW,
        Sense::Clockwise => CW,
    }
}

/// The point at path parameter `t` (sample steps from sample 0, see
/// [`crate::analysis::figure_eight::Crossing`]) of the closed polygon through `samples`.
fn at_param(samples: &[Vec2], t: f64) -> Vec2 {
    let n = samples.len();
    let t = t.rem_euclid(n as f64);
    let k = (t.floor() as usize).min(n - 1);
    let frac = t - k as f64;
    let (p, q) = (samples[k], samples[(k + 1) % n]);
    p + (q - p) * frac
}

/// The outline (mm) of a lobe: its spans of the closed polygon through `samples`, in
/// traversal order. Empty if `samples` is.
pub fn lobe_outline(samples: &[Vec2], lobe: &Lobe) -> Vec<(f64, f64)> {
    if samples.is_empty() {
        return Vec::new();
    }
    let mut out = Vec::new();
    for &PathSpan { start, length } in &lobe.spans {
        if !(start.is_finite() && length.is_finite() && length >= 0.0) {
            continue;
        }
        // A span covers the path once at most.
        let end = start + length.min(samples.len() as f64);
        out.push(mm(&at_param(samples, start)));
        let mut k = start.floor() + 1.0;
        while k < end {
            out.push(mm(&at_param(samples, k)));
            k += 1.0;
        }
        out.push(mm(&at_param(samples, end)));
    }
    out
}

/// Whether a path's lobes are worth showing: it has a crossing, or a lobe enclosing more than
/// a thousandth of its bounding box (a path that swings back along one arc, as a point
/// turning about a pivot does, encloses only the slivers between its samples' chords).
fn has_lobes(shape: &PathShape) -> bool {
    let bbox = shape.width * shape.height;
    !shape.crossings.is_empty() || shape.lobes.iter().any(|l| l.area > 1e-3 * bbox)
}

/// A path's shape in words.
fn verdict(shape: &PathShape) -> String {
    if shape.is_figure_eight {
        "a figure-eight".to_string()
    } else {
        match shape.crossings.len() {
            0 => "not a figure-eight: no self-crossing".to_string(),
            1 => "not a figure-eight: one crossing".to_string(),
            n => format!("not a figure-eight: {n} crossings"),
        }
    }
}

/// One traced path as drawn.
struct Traced {
    name: String,
    colour: RGBColor,
    path: Vec<(f64, f64)>,
    shape: PathShape,
    lobes: Vec<(Vec<(f64, f64)>, Sense)>,
}

/// The traced paths of `e` with their shapes (`None` when no path's shape was analysed).
pub fn tip_path(file: &str, title: &str, e: &Evaluation) -> Result<Option<String>, ReportError> {
    let colours = path_colours(e);
    let traced: Vec<Traced> = e
        .analysis
        .traces
        .iter()
        .filter_map(|t| {
            let shape = t.shape.clone()?;
            let samples = e.motion.path(t.point);
            let mut path: Vec<(f64, f64)> = samples.iter().map(mm).collect();
            if let Some(&first) = path.first() {
                path.push(first);
            }
            let lobes = if has_lobes(&shape) {
                shape
                    .lobes
                    .iter()
                    .map(|l| (lobe_outline(&samples, l), l.sense))
                    .filter(|(o, _)| o.len() > 2)
                    .collect()
            } else {
                Vec::new()
            };
            let colour = colours
                .iter()
                .find(|(p, _)| *p == t.point)
                .map_or(GREY, |c| c.1);
            Some(Traced {
                name: t.name.clone(),
                colour,
                path,
                shape,
                lobes,
            })
        })
        .collect();
    if traced.is_empty() {
        return Ok(None);
    }
    let pts = traced.iter().flat_map(|t| t.path.iter());
    let (x0, x1) = padded(bounds(pts.clone().map(|p| p.0)), 0.1);
    let (y0, y1) = padded(bounds(pts.map(|p| p.1)), 0.14);
    let mut key: Vec<(String, Swatch)> = Vec::new();
    for t in &traced {
        key.push((
            format!("{}: {}", t.name, verdict(&t.shape)),
            Swatch::Line(t.colour, 2),
        ));
        for (k, l) in t
            .shape
            .lobes
            .iter()
            .enumerate()
            .filter(|_| has_lobes(&t.shape))
        {
            let sense = match l.sense {
                Sense::CounterClockwise => "counter-clockwise",
                Sense::Clockwise => "clockwise",
            };
            key.push((
                format!(
                    "{} lobe {}: {:.1} mm², {sense}",
                    t.name,
                    k + 1,
                    l.area * 1e6
                ),
                Swatch::Fill(sense_colour(l.sense)),
            ));
        }
    }
    let key_height = key_rows(&key, FULL_WIDTH - 2 * MARGIN) as u32 * KEY_ROW + upx(12);
    let height = equal_height(
        (x0, x1),
        (y0, y1),
        90.0 + f64::from(page(MARGIN + X_LABEL_AREA)),
    ) + page(key_height);
    let first = &traced[0];
    let subtitle = format!(
        "arrows in the direction of travel; lobes shaded by sense (blue counter-clockwise, \
         orange clockwise); dashed: the extent of {}",
        first.name
    );
    render(file, (WIDTH, height), |root| {
        let chart = mm_drawing(
            root,
            (title, &subtitle),
            &key,
            key_height,
            ((x0, x1), (y0, y1)),
        )?;
        let plot = chart.plotting_area();
        for t in &traced {
            for (polygon, sense) in &t.lobes {
                plot.draw(&Polygon::new(
                    polygon.clone(),
                    sense_colour(*sense).mix(0.2).filled(),
                ))?;
            }
        }
        // The first path's extent.
        let fx = bounds(first.path.iter().map(|p| p.0));
        let fy = bounds(first.path.iter().map(|p| p.1));
        if let (Some((bx0, bx1)), Some((by0, by1))) = (fx, fy) {
            plot.draw(&DashedPathElement::new(
                vec![(bx0, by0), (bx1, by0), (bx1, by1), (bx0, by1), (bx0, by0)],
                px(5),
                px(4),
                GREY.stroke_width(upx(1)),
            ))?;
            let style = |h, v| font(13.0).color(&GREY).pos(Pos::new(h, v));
            plot.draw(
                &(EmptyElement::at((0.5 * (bx0 + bx1), by0))
                    + Text::new(
                        format!("width {:.1} mm", first.shape.width * 1e3),
                        (0, px(5)),
                        style(HPos::Center, VPos::Top),
                    )),
            )?;
            // Beside the box on whichever side has more room.
            let right = x1 - bx1 >= bx0 - x0;
            let (at, offset, h) = if right {
                (bx1, px(6), HPos::Left)
            } else {
                (bx0, px(-6), HPos::Right)
            };
            plot.draw(
                &(EmptyElement::at((at, 0.5 * (by0 + by1)))
                    + Text::new(
                        format!("height {:.1} mm", first.shape.height * 1e3),
                        (offset, 0),
                        style(h, VPos::Center),
                    )),
            )?;
        }
        for t in &traced {
            plot.draw(&PathElement::new(
                t.path.clone(),
                t.colour.stroke_width(upx(2)),
            ))?;
            // Arrowheads along the path, pointing the way it is travelled.
            let run = &t.path;
            let every = (run.len() / 10).max(2);
            for k in (every / 2..run.len().saturating_sub(1)).step_by(every) {
                let (p, q) = (run[k], run[k + 1]);
                let (dx, dy) = (q.0 - p.0, -(q.1 - p.1));
                let d = dx.hypot(dy);
                if !(d > 0.0 && d.is_finite()) {
                    continue;
                }
                let (ux, uy) = (dx / d, dy / d);
                let fine = f64::from(FINE);
                let at = |a: f64, b: f64| {
                    (
                        ((a * ux - b * uy) * fine).round() as i32,
                        ((a * uy + b * ux) * fine).round() as i32,
                    )
                };
                let head = vec![at(7.0, 0.0), at(-5.0, 5.0), at(-5.0, -5.0)];
                plot.draw(&(EmptyElement::at(p) + Polygon::new(head, t.colour.filled())))?;
            }
            // Lobe numbers at their centroids.
            for (k, lobe) in t
                .shape
                .lobes
                .iter()
                .enumerate()
                .filter(|_| has_lobes(&t.shape))
            {
                let c = (lobe.centroid.x * 1e3, lobe.centroid.y * 1e3);
                if !(c.0.is_finite() && c.1.is_finite()) {
                    continue;
                }
                let colour = sense_colour(lobe.sense);
                plot.draw(
                    &(EmptyElement::at(c)
                        + Circle::new((0, 0), upx(9), WHITE.mix(0.85).filled())
                        + Circle::new((0, 0), upx(9), colour.stroke_width(upx(1)))
                        + Text::new(
                            format!("{}", k + 1),
                            (0, 0),
                            font(12.0)
                                .color(&colour)
                                .pos(Pos::new(HPos::Center, VPos::Center)),
                        )),
                )?;
            }
            for (k, c) in t.shape.crossings.iter().enumerate() {
                let p = (c.point.x * 1e3, c.point.y * 1e3);
                if !(p.0.is_finite() && p.1.is_finite()) {
                    continue;
                }
                plot.draw(
                    &(EmptyElement::at(p)
                        + Circle::new((0, 0), upx(6), CRANK.stroke_width(upx(2)))),
                )?;
                plot.draw(&(EmptyElement::at(p) + Circle::new((0, 0), upx(2), CRANK.filled())))?;
                let label = format!(
                    "{} crossing {}: ({}, {}) mm",
                    t.name,
                    k + 1,
                    super::markdown::num(p.0, 1),
                    super::markdown::num(p.1, 1)
                );
                let style = font(13.0)
                    .color(&CRANK)
                    .pos(Pos::new(HPos::Left, VPos::Bottom));
                let (w, h) = (text_width(&label, 13.0), TEXT_HEIGHT);
                plot.draw(
                    &(EmptyElement::at(p)
                        + Rectangle::new(
                            [(px(8), px(-11) - h), (px(14) + w, px(-7))],
                            WHITE.mix(0.85).filled(),
                        )
                        + Text::new(label, (px(11), px(-9)), style)),
                )?;
            }
            // The point's name at the start of its path.
            if let Some(&p) = t.path.first() {
                plot.draw(
                    &(EmptyElement::at(p)
                        + Circle::new((0, 0), upx(3), t.colour.filled())
                        + Text::new(
                            t.name.clone(),
                            (px(-6), px(-6)),
                            font(14.0)
                                .color(&t.colour)
                                .pos(Pos::new(HPos::Right, VPos::Bottom)),
                        )),
                )?;
            }
        }
        Ok(())
    })
    .map(Some)
}
