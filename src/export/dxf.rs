//! The DXF drawing of one design (AutoCAD 2000 format, which most CAD and cutting software
//! reads; `$INSUNITS` millimetres), at the pose of the cycle's first sample
//! ([`super::POSE_SAMPLE`]): each link of the mechanism on a layer named after it, drawn as
//! the centre lines joining every two of its points, with a pin hole of the chosen diameter at
//! each of its pivots; the ground pivots marked by crosses on their own layer; each traced point's path over the cycle as a closed polyline on a layer of its
//! own; every point's name at its centre; and notes below the drawing (the design, the pose,
//! the units and pin diameter, each link's lengths). Generic over every kind: it reads only
//! the model's points, links and traced points. A link of many points ([`ALL_PAIRS_UP_TO`])
//! is drawn with the lines that fix it rather than every pair ([`centre_lines`]).
//!
//! Link lengths are stated in the notes rather than as DIMENSION entities: the `dxf` crate
//! writes a dimension without the block of lines and arrows that many readers draw it from.

use super::{pose_label, ExportError, POSE_SAMPLE};
use crate::evaluate::Evaluation;
use crate::linkage::{Mechanism, Placement, PointId, Vec2};
use dxf::entities::{Circle, Entity, EntityType, Line, LwPolyline, Text};
use dxf::enums::{AcadVersion, DrawingUnits, Units};
use dxf::tables::Layer;
use dxf::{Color, Drawing, LwPolylineVertex, Point};

/// The layer of the ground pivots' crosses.
pub const GROUND_PIVOTS: &str = "ground_pivots";
/// The layer of the points' names.
pub const LABELS: &str = "joint_labels";
/// The layer of the notes.
pub const NOTES: &str = "notes";
/// The prefix of a traced point's path layer: `path_T`.
pub const PATH_PREFIX: &str = "path_";

/// Longest layer name written, in bytes (DXF allows 255).
const MAX_LAYER_BYTES: usize = 200;

/// Colours (AutoCAD colour index) of the link layers, in turn.
const LINK_COLOURS: [u8; 8] = [1, 3, 5, 6, 30, 4, 2, 140];

/// The layer names this drawing uses for the links of `m`, in the order of
/// [`Mechanism::links`]: each link's name with the characters DXF refuses in a layer name
/// (`< > / \ " : ; ? * | = ' ,` and control characters) replaced by `_`, and `_2`, `_3`, ...
/// appended where that name (compared without case, as DXF compares them) is already taken
/// by an earlier link or by one of this drawing's own layers (`0`, [`GROUND_PIVOTS`],
/// [`LABELS`], [`NOTES`] and the path layers).
pub fn link_layers(e: &Evaluation) -> Vec<String> {
    Layers::of(e).links
}

/// The path layers of `e`, with the points they trace: `path_<point>` for every traced point
/// and each of its mirror twins, named as in [`link_layers`].
pub fn path_layers(e: &Evaluation) -> Vec<(String, PointId)> {
    Layers::of(e).paths
}

/// Every layer name of the drawing, claimed in one place so that none repeats.
struct Layers {
    links: Vec<String>,
    paths: Vec<(String, PointId)>,
}

impl Layers {
    fn of(e: &Evaluation) -> Layers {
        let m = &e.model.mechanism;
        let mut taken: Vec<String> = ["0", GROUND_PIVOTS, LABELS, NOTES]
            .iter()
            .map(|s| s.to_lowercase())
            .collect();
        let mut paths = Vec::new();
        for p in traced(e) {
            let name = claim(&mut taken, &format!("{PATH_PREFIX}{}", m.name(p)));
            paths.push((name, p));
        }
        let links = m
            .links()
            .iter()
            .map(|l| claim(&mut taken, &l.name))
            .collect();
        Layers { links, paths }
    }
}

/// `wanted` made a valid layer name not yet in `taken` (lower case), and recorded there.
fn claim(taken: &mut Vec<String>, wanted: &str) -> String {
    let mut base: String = wanted
        .chars()
        .map(|c| {
            if c.is_control() || "<>/\\\":;?*|='`,".contains(c) {
                '_'
            } else {
                c
            }
        })
        .collect();
    base = base.trim().to_string();
    if base.is_empty() {
        base = "link".into();
    }
    while base.len() > MAX_LAYER_BYTES {
        base.pop();
    }
    let mut name = base.clone();
    // At most one candidate per name taken can collide, so this ends.
    let mut k = 2;
    while taken.contains(&name.to_lowercase()) {
        name = format!("{base}_{k}");
        k += 1;
    }
    taken.push(name.to_lowercase());
    name
}

/// The traced points and their mirror twins, each once, in order.
fn traced(e: &Evaluation) -> Vec<PointId> {
    let outputs = &e.model.outputs;
    let mut v: Vec<PointId> = Vec::new();
    for &p in &outputs.traces {
        let twins = outputs
            .mirror_pairs
            .iter()
            .filter(|(a, _)| *a == p)
            .map(|&(_, b)| b);
        for q in std::iter::once(p).chain(twins) {
            if !v.contains(&q) {
                v.push(q);
            }
        }
    }
    v
}

/// The pivots of `m`: the points carried by two or more links, and the fixed points a crank
/// or dyad turns about.
pub fn pivots(m: &Mechanism) -> Vec<bool> {
    let mut carried = vec![0usize; m.point_count()];
    for link in m.links() {
        let mut seen: Vec<PointId> = Vec::with_capacity(link.points.len());
        for &p in &link.points {
            if !seen.contains(&p) {
                seen.push(p);
                if let Some(c) = carried.get_mut(p.0) {
                    *c += 1;
                }
            }
        }
    }
    let mut pivot: Vec<bool> = carried.iter().map(|&c| c >= 2).collect();
    for placement in m.placements() {
        let about: &[PointId] = match placement {
            Placement::Crank { pivot, .. } => std::slice::from_ref(pivot),
            Placement::Dyad { first, second, .. } => &[*first, *second],
            _ => &[],
        };
        for p in about {
            if is_fixed(m, *p) {
                if let Some(v) = pivot.get_mut(p.0) {
                    *v = true;
                }
            }
        }
    }
    pivot
}

fn is_fixed(m: &Mechanism, p: PointId) -> bool {
    matches!(m.placements().get(p.0), Some(Placement::Fixed(_)))
}

/// A link of at most this many points is drawn with a centre line between every two of them.
pub const ALL_PAIRS_UP_TO: usize = 16;

/// The centre lines of a link of `n` points, as pairs of indices into its points: every two
/// of them for up to [`ALL_PAIRS_UP_TO`] points; beyond, the line between the first two and
/// a line from each of them to every other point (2n - 3 lines that still fix the body).
pub fn centre_lines(n: usize) -> Vec<(usize, usize)> {
    if n <= ALL_PAIRS_UP_TO {
        (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .collect()
    } else {
        std::iter::once((0, 1))
            .chain((2..n).flat_map(|j| [(0, j), (1, j)]))
            .collect()
    }
}

/// The points of `link`, each once, in the link's order.
fn distinct(points: &[PointId]) -> Vec<PointId> {
    let mut v: Vec<PointId> = Vec::with_capacity(points.len());
    for &p in points {
        if !v.contains(&p) {
            v.push(p);
        }
    }
    v
}

fn mm(p: &Vec2) -> Point {
    Point::new(p.x * 1e3, p.y * 1e3, 0.0)
}

fn add(drawing: &mut Drawing, layer: &str, specific: EntityType) {
    let mut entity = Entity::new(specific);
    entity.common.layer = layer.to_string();
    drawing.add_entity(entity);
}

fn text(drawing: &mut Drawing, layer: &str, at: Point, height: f64, value: &str) {
    add(
        drawing,
        layer,
        EntityType::Text(Text {
            location: at,
            text_height: height,
            value: value.to_string(),
            ..Default::default()
        }),
    );
}

fn new_layer(drawing: &mut Drawing, name: &str, colour: u8) {
    drawing.add_layer(Layer {
        name: name.to_string(),
        color: Color::from_index(colour),
        ..Default::default()
    });
}

/// The DXF drawing of `e` (see the module notes), titled `title`, with pin holes `pin_mm` in
/// diameter, as the bytes of an ASCII DXF file.
pub fn drawing(e: &Evaluation, title: &str, pin_mm: f64) -> Result<Vec<u8>, ExportError> {
    let m = &e.model.mechanism;
    let steps = e.motion.steps();
    if steps == 0 {
        return Err(ExportError::Dxf("the cycle has no samples".into()));
    }
    // The cycle has a sample, and the first is the pose.
    let pose = e.motion.positions(POSE_SAMPLE);
    let layers = Layers::of(e);
    let pivot = pivots(m);
    let at = |p: PointId| pose.get(p.0).map(mm).unwrap_or(Point::origin());

    let mut drawing = Drawing::new();
    drawing.header.version = AcadVersion::R2000;
    drawing.header.default_drawing_units = Units::Millimeters;
    drawing.header.drawing_units = DrawingUnits::Metric;

    // Extents of everything drawn, for the notes' place and the header's extents.
    let mut lo = (f64::INFINITY, f64::INFINITY);
    let mut hi = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    let mut grow = |p: &Point| {
        lo = (lo.0.min(p.x), lo.1.min(p.y));
        hi = (hi.0.max(p.x), hi.1.max(p.y));
    };
    for p in pose {
        grow(&mm(p));
    }
    for (_, p) in &layers.paths {
        for x in e.motion.samples() {
            if let Some(q) = x.get(p.0) {
                grow(&mm(q));
            }
        }
    }
    if !(lo.0.is_finite() && hi.0.is_finite()) {
        lo = (0.0, 0.0);
        hi = (0.0, 0.0);
    }
    let extent = (hi.0 - lo.0).max(hi.1 - lo.1);
    let height = (extent / 120.0).max(0.5 * pin_mm).max(0.5);

    // Links: centre lines between every two of their points, pin holes at their pivots.
    let mut notes: Vec<String> = Vec::new();
    for (k, (link, layer)) in m.links().iter().zip(&layers.links).enumerate() {
        new_layer(&mut drawing, layer, LINK_COLOURS[k % LINK_COLOURS.len()]);
        let points = distinct(&link.points);
        let mut lengths = Vec::new();
        for (i, j) in centre_lines(points.len()) {
            let (a, b) = (points[i], points[j]);
            let (pa, pb) = (at(a), at(b));
            lengths.push(format!(
                "{}-{} {:.3}",
                m.name(a),
                m.name(b),
                ((pb.x - pa.x).powi(2) + (pb.y - pa.y).powi(2)).sqrt()
            ));
            add(&mut drawing, layer, EntityType::Line(Line::new(pa, pb)));
        }
        for &p in points.iter().filter(|p| pivot.get(p.0) == Some(&true)) {
            add(
                &mut drawing,
                layer,
                EntityType::Circle(Circle::new(at(p), 0.5 * pin_mm)),
            );
        }
        notes.push(match (lengths.is_empty(), points.first()) {
            (false, _) => format!("{layer}: {} mm", lengths.join(", ")),
            (true, Some(&p)) => format!("{layer}: one point, {}", m.name(p)),
            (true, None) => format!("{layer}: no points"),
        });
    }

    // Ground pivots: a cross over each.
    new_layer(&mut drawing, GROUND_PIVOTS, 7);
    let arm = pin_mm;
    for p in (0..m.point_count()).map(PointId) {
        if is_fixed(m, p) && pivot.get(p.0) == Some(&true) {
            let c = at(p);
            let shift = |dx: f64, dy: f64| Point::new(c.x + dx, c.y + dy, 0.0);
            add(
                &mut drawing,
                GROUND_PIVOTS,
                EntityType::Line(Line::new(shift(-arm, 0.0), shift(arm, 0.0))),
            );
            add(
                &mut drawing,
                GROUND_PIVOTS,
                EntityType::Line(Line::new(shift(0.0, -arm), shift(0.0, arm))),
            );
        }
    }

    // Each traced point's path over the cycle.
    for (k, (layer, p)) in layers.paths.iter().enumerate() {
        new_layer(&mut drawing, layer, [1, 5, 3, 6][k % 4]);
        let mut path = LwPolyline {
            vertices: e
                .motion
                .samples()
                .filter_map(|x| x.get(p.0))
                .map(|q| LwPolylineVertex {
                    x: q.x * 1e3,
                    y: q.y * 1e3,
                    ..Default::default()
                })
                .collect(),
            ..Default::default()
        };
        path.set_is_closed(true);
        add(&mut drawing, layer, EntityType::LwPolyline(path));
    }

    // Names at the points' centres.
    new_layer(&mut drawing, LABELS, 8);
    for p in (0..m.point_count()).map(PointId) {
        text(&mut drawing, LABELS, at(p), height, m.name(p));
    }

    // Notes below the drawing, one text a line.
    new_layer(&mut drawing, NOTES, 7);
    let mut lines = vec![
        format!("flapsynth export: {title}"),
        format!("pose: {}, the cycle's first sample", pose_label(e)),
        format!("dimensions in mm; pin holes {pin_mm} mm in diameter at every pivot"),
    ];
    lines.extend(notes);
    let mut y = lo.1 - 3.0 * height;
    for line in &lines {
        text(&mut drawing, NOTES, Point::new(lo.0, y, 0.0), height, line);
        y -= 1.6 * height;
    }
    drawing.header.minimum_drawing_extents = Point::new(lo.0, y, 0.0);
    drawing.header.maximum_drawing_extents = Point::new(hi.0.max(lo.0), hi.1, 0.0);

    let mut bytes = Vec::new();
    drawing
        .save(&mut bytes)
        .map_err(|e| ExportError::Dxf(e.to_string()))?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_lines_join_every_pair_of_a_small_link_and_fix_a_large_one() {
        for n in 0..=40usize {
            let lines = centre_lines(n);
            let want = if n <= ALL_PAIRS_UP_TO {
                n * n.saturating_sub(1) / 2
            } else {
                2 * n - 3
            };
            assert_eq!(lines.len(), want, "{n} points");
            let mut seen = lines.clone();
            seen.sort_unstable();
            seen.dedup();
            assert_eq!(seen.len(), lines.len(), "{n}: a line twice");
            assert!(lines.iter().all(|&(i, j)| i < j && j < n), "{n}: {lines:?}");
            // Every point has a line to at least two others (one, for a link of two points).
            for p in 0..n {
                let degree = lines.iter().filter(|&&(i, j)| i == p || j == p).count();
                assert!(
                    degree >= n.saturating_sub(1).min(2),
                    "{n}: point {p} has {degree} lines"
                );
            }
        }
    }

    #[test]
    fn layer_names_are_valid_and_distinct_without_case() {
        let mut taken: Vec<String> = vec!["0".into(), "notes".into()];
        assert_eq!(claim(&mut taken, "rocker"), "rocker");
        assert_eq!(claim(&mut taken, "Rocker"), "Rocker_2");
        assert_eq!(claim(&mut taken, "NOTES"), "NOTES_2");
        assert_eq!(claim(&mut taken, "a/b:c"), "a_b_c");
        assert_eq!(claim(&mut taken, "  "), "link");
        assert_eq!(claim(&mut taken, "0"), "0_2");
        let long = "x".repeat(300);
        assert_eq!(claim(&mut taken, &long).len(), MAX_LAYER_BYTES);
    }
}
