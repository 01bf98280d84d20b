//! The pose drawing of any design (`mechanism.svg`): the mechanism at eight crank angles
//! faintly and at one bold, every link in the colour of its role, the paths of the traced
//! points (their mirror twins in the same colour) over the others' light grey, each area's
//! outline where it is largest and least, and a key below. When the drive at the crank pivots
//! is small beside the whole, a second panel shows it enlarged. Equal scaling on both axes, mm;
//! every pose is a sample of the design's one cycle.

use super::curves::{bounds, mm, padded, Curves};
use super::plot::{
    clip_polygon, draw_bold_pose, draw_clipped, draw_faint_poses, draw_joint_labels, draw_joints,
    draw_key, equal_height, equal_scale, font, in_window, is_fixed, key_rows, mm_mesh, page, px,
    render, square_ring, title_line, titled, upx, DrawResult, Plot, Roles, Swatch, FULL_WIDTH,
    GREY, INK, KEY_ROW, LIGHT_GREY, MARGIN, PATH_COLOURS, WIDTH, X_LABEL_AREA, Y_LABEL_AREA,
};
use super::ReportError;
use crate::evaluate::Evaluation;
use crate::linkage::PointId;
use crate::model::Flap;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::f64::consts::TAU;

/// Area fills where an area is largest and least.
const LARGEST: RGBColor = RGBColor(100, 160, 225);
const LEAST: RGBColor = RGBColor(230, 180, 90);

/// The colour of each traced point's path, its mirror twin's the same, by point index.
pub(super) fn path_colours(e: &Evaluation) -> Vec<(PointId, RGBColor)> {
    let outputs = &e.model.outputs;
    let mut v = Vec::new();
    for (k, &p) in outputs.traces.iter().enumerate() {
        let colour = PATH_COLOURS[k % PATH_COLOURS.len()];
        v.push((p, colour));
        for &(a, b) in &outputs.mirror_pairs {
            if a == p {
                v.push((b, colour));
            }
        }
    }
    v
}

/// The sample at which the bold pose is drawn, and what it is: the primary wing at flap up,
/// a prescribed beat at mid-downstroke, else crank angle 0.
pub(super) fn bold_sample(e: &Evaluation) -> (usize, &'static str) {
    let figures = e.figures();
    match e.model.outputs.primary_wing().map(|w| w.flap) {
        Some(Flap::Line(_)) => match figures.get("flap_up").and_then(|f| f.at) {
            Some(at) if at.is_finite() => (e.motion.nearest(at), "flap up"),
            _ => (0, "crank angle 0"),
        },
        Some(Flap::Beat(_)) => match figures.si("crank_angle_mid_downstroke") {
            Some(at) => (e.motion.nearest(at), "mid-downstroke"),
            None => (0, "crank angle 0"),
        },
        _ => (0, "crank angle 0"),
    }
}

/// What one panel draws.
struct Scene<'a> {
    e: &'a Evaluation,
    curves: &'a Curves,
    roles: &'a Roles,
    faint: Vec<Vec<(f64, f64)>>,
    bold: Vec<(f64, f64)>,
    paths: Vec<(PointId, RGBColor)>,
    /// Squares: the first traced point at the wing's flap up and flap down.
    marks: Vec<(f64, f64)>,
    /// Each area's outline where it is largest and least, with its fill.
    areas: Vec<(Vec<(f64, f64)>, RGBColor)>,
}

/// The pose drawing of `e` (`title`; `monochrome` for a design shown behind another).
pub fn mechanism(
    file: &str,
    e: &Evaluation,
    curves: &Curves,
    title: &str,
    monochrome: bool,
) -> Result<String, ReportError> {
    let m = &e.model.mechanism;
    let motion = &e.motion;
    let pose = |k: usize| -> Vec<(f64, f64)> { motion.positions(k).iter().map(mm).collect() };
    let roles = Roles::of(&e.model, monochrome);
    let faint: Vec<_> = (0..8)
        .map(|k| pose(motion.nearest(TAU * k as f64 / 8.0)))
        .collect();
    let (bold_k, bold_what) = bold_sample(e);
    let mut paths = path_colours(e);
    if monochrome {
        paths
            .iter_mut()
            .for_each(|(_, c)| *c = RGBColor(90, 90, 90));
    }
    let figures = e.figures();
    let marks: Vec<(f64, f64)> = match (
        e.model.outputs.traces.first(),
        e.model.outputs.stroke_line(),
    ) {
        (Some(&tip), Some(_)) => ["flap_up", "flap_down"]
            .iter()
            .filter_map(|q| figures.get(q).and_then(|f| f.at))
            .filter(|a| a.is_finite())
            .map(|a| mm(&motion.positions(motion.nearest(a))[tip.0]))
            .collect(),
        _ => Vec::new(),
    };
    let mut areas = Vec::new();
    let mut area_key = Vec::new();
    for a in &e.model.outputs.areas {
        for (s, colour, word) in [("max", LARGEST, "largest"), ("min", LEAST, "least")] {
            let Some(f) = figures.get(&format!("{}_{s}", a.key)) else {
                continue;
            };
            let Some(at) = f.at else { continue };
            let x = motion.positions(motion.nearest(at));
            areas.push((a.outline.iter().map(|p| mm(&x[p.0])).collect(), colour));
            area_key.push((
                format!(
                    "{} at its {word}, {:.0} mm²",
                    a.label,
                    f.shown().unwrap_or(0.0)
                ),
                Swatch::Fill(colour),
            ));
        }
    }
    let scene = Scene {
        e,
        curves,
        roles: &roles,
        faint,
        bold: pose(bold_k),
        paths,
        marks,
        areas,
    };

    // The whole, and the drive at the crank pivots enlarged when it is small beside it.
    let span = |ids: &[usize]| {
        let pts = ids
            .iter()
            .flat_map(|&i| curves.paths.get(i).into_iter().flatten())
            .chain(ids.iter().filter_map(|&i| scene.bold.get(i)));
        let xs = bounds(pts.clone().map(|p| p.0));
        let ys = bounds(pts.map(|p| p.1));
        (xs, ys)
    };
    let all: Vec<usize> = (0..m.point_count()).collect();
    let (xs, ys) = span(&all);
    let area_pts = scene.areas.iter().flat_map(|(o, _)| o.iter());
    let xs = bounds(
        xs.into_iter()
            .flat_map(|(a, b)| [a, b])
            .chain(area_pts.clone().map(|p| p.0)),
    );
    let ys = bounds(
        ys.into_iter()
            .flat_map(|(a, b)| [a, b])
            .chain(area_pts.map(|p| p.1)),
    );
    let (x0, x1) = padded(xs, 0.08);
    let (y0, y1) = padded(ys, 0.1);
    let full = ((x0, x1), (y0 - 0.04 * (y1 - y0), y1));
    let drive = super::animation::drive_points(m);
    let detail = match span(&drive) {
        (Some(dx), Some(dy)) if drive.len() < m.point_count() => {
            let (dx0, dx1) = padded(Some(dx), 0.12);
            let (dy0, dy1) = padded(Some(dy), 0.12);
            let detail = ((dx0, dx1), (dy0 - 0.06 * (dy1 - dy0), dy1));
            let small = (detail.0 .1 - detail.0 .0) < 0.4 * (full.0 .1 - full.0 .0)
                && (detail.1 .1 - detail.1 .0) < 0.6 * (full.1 .1 - full.1 .0);
            small.then_some(detail)
        }
        _ => None,
    };

    let mut key: Vec<(String, Swatch)> = roles
        .key
        .iter()
        .map(|(role, c)| {
            let swatch = if *c == GREY {
                Swatch::Dashed(GREY)
            } else {
                Swatch::Line(*c, 3)
            };
            (role.clone(), swatch)
        })
        .collect();
    for (k, &p) in e.model.outputs.traces.iter().enumerate() {
        let twins: Vec<&str> = e
            .model
            .outputs
            .mirror_pairs
            .iter()
            .filter(|(a, _)| *a == p)
            .map(|(_, b)| m.name(*b))
            .collect();
        let names = std::iter::once(m.name(p))
            .chain(twins)
            .collect::<Vec<_>>()
            .join(", ");
        key.push((
            format!("path of {names}"),
            Swatch::Line(
                scene
                    .paths
                    .iter()
                    .find(|(q, _)| *q == p)
                    .map_or(PATH_COLOURS[k % PATH_COLOURS.len()], |c| c.1),
                2,
            ),
        ));
    }
    if !scene.marks.is_empty() {
        let first = m.name(e.model.outputs.traces[0]);
        key.push((
            format!("{first} at flap up and flap down"),
            Swatch::Ring(scene.paths[0].1),
        ));
    }
    key.extend(area_key);
    key.push((
        "paths of the other moving points".into(),
        Swatch::Line(LIGHT_GREY, 1),
    ));
    let key_height = key_rows(&key, FULL_WIDTH - 2 * MARGIN) as u32 * KEY_ROW + px(12) as u32;

    let overhead = 70.0 + f64::from(page(MARGIN + X_LABEL_AREA));
    let main_height = equal_height(full.0, full.1, overhead);
    let detail_height = detail.map_or(0, |(x, y)| {
        let plot_w = f64::from(page(FULL_WIDTH - 2 * MARGIN - Y_LABEL_AREA));
        (plot_w * (y.1 - y.0) / (x.1 - x.0) + 40.0 + f64::from(page(MARGIN + X_LABEL_AREA)))
            .clamp(360.0, 620.0) as u32
    });
    let height = main_height + detail_height + page(key_height);
    // An integrated drive's sample angles are phases of its cycle, not crank angles.
    let input = if motion.angles_are_phases() {
        "cycle phase"
    } else {
        "crank"
    };
    let subtitle = format!(
        "bold: {input} at {:.1}° ({bold_what}); faint: every 45° of {input}{}",
        motion.angle(bold_k).to_degrees(),
        if detail.is_some() {
            "; the drive enlarged below"
        } else {
            ""
        }
    );
    render(file, (WIDTH, height), |root| {
        let area = titled(root, title, &subtitle)?;
        let (_, h) = area.dim_in_pixel();
        let (area, key_band) = area.split_vertically(h.saturating_sub(key_height).max(1));
        let (_, key_band) = key_band.split_vertically(px(4));
        draw_key(&key_band, &key)?;
        let (top, bottom) = match detail {
            Some(_) => {
                let (_, h) = area.dim_in_pixel();
                let (t, b) = area.split_vertically(h.saturating_sub(upx(detail_height)).max(1));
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
        draw_scene(chart.plotting_area(), &scene, (x, y), scale, |p| {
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
            px(4),
            px(4),
            INK.stroke_width(upx(1)),
        ))?;
        let bottom = title_line(
            &bottom.margin(px(8), 0, 0, 0),
            "the drive at the crank pivots, enlarged (dashed box above)",
            font(13.0).color(&GREY),
        )?;
        let (x, y, scale) = equal_scale(bottom.dim_in_pixel(), dx, dy);
        let mut chart = ChartBuilder::on(&bottom)
            .x_label_area_size(X_LABEL_AREA)
            .y_label_area_size(Y_LABEL_AREA)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
        mm_mesh(&mut chart)?;
        draw_scene(chart.plotting_area(), &scene, (x, y), scale, |_| true)
    })
}

/// One panel over the ranges `x` by `y` (mm; everything cut to them), `scale` mm per pixel;
/// joint labels only where `label` holds.
fn draw_scene(
    plot: &Plot,
    k: &Scene,
    (x, y): ((f64, f64), (f64, f64)),
    scale: f64,
    label: impl Fn((f64, f64)) -> bool,
) -> DrawResult {
    let m = &k.e.model.mechanism;
    let window = (x, y);
    let inside = |p: (f64, f64)| in_window(window, p);
    for (ring, colour) in &k.areas {
        let cut = clip_polygon(ring, x, y);
        if cut.len() > 2 {
            plot.draw(&Polygon::new(cut, colour.mix(0.18).filled()))?;
        }
        draw_clipped(
            plot,
            &outline_ring(ring),
            window,
            colour.mix(0.8).stroke_width(upx(1)),
        )?;
    }
    // Paths of the moving points, the traced ones in colour on top.
    for (i, run) in k.curves.paths.iter().enumerate() {
        if is_fixed(m, i) || k.paths.iter().any(|(p, _)| p.0 == i) {
            continue;
        }
        draw_clipped(plot, run, window, LIGHT_GREY.stroke_width(upx(1)))?;
    }
    for &(p, colour) in &k.paths {
        draw_clipped(plot, k.curves.path(p), window, colour.stroke_width(upx(2)))?;
    }
    draw_faint_poses(plot, m, &k.faint, window, k.roles)?;
    draw_bold_pose(plot, m, &k.bold, window, 0.15, k.roles)?;
    draw_joints(plot, &k.bold, inside)?;
    // The traced point at flap up and flap down: a square ring around the spot, drawn over
    // the joint that may stand on it.
    if let Some(&(_, colour)) = k.paths.first() {
        for &t in k.marks.iter().filter(|t| inside(**t)) {
            plot.draw(
                &(EmptyElement::at(t)
                    + PathElement::new(square_ring(px(7)), colour.stroke_width(upx(2)))),
            )?;
        }
    }
    draw_joint_labels(plot, m, &k.bold, scale, |p| inside(p) && label(p))
}

/// A polygon's outline, closed.
fn outline_ring(ring: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut v = ring.to_vec();
    if let Some(&first) = ring.first() {
        v.push(first);
    }
    v
}
