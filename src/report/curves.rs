//! What the plots draw, read off a design's one sampled cycle in report units (deg, mm, mm²):
//! every angle output (wing flap, joint angle) and size output (extent, area, coordinate) and
//! every loop's transmission angle against crank angle, every point's path; with the
//! axis-range helpers every plot uses. The cycle is closed: the first sample is repeated at
//! 360 deg.

use crate::evaluate::Evaluation;
use crate::linkage::signals::{dyad_transmission, dyads, signed_area};
use crate::linkage::{PointId, Vec2};
use crate::model::{Flap, Unit};
use std::f64::consts::{PI, TAU};

/// A polyline: (x, y) pairs.
pub type Run = Vec<(f64, f64)>;

/// One quantity against crank angle (deg), in the unit it is shown in.
#[derive(Debug, Clone)]
pub struct Curve {
    /// The key of its figures ("inner_flap", "fold", "span", "C1").
    pub key: String,
    /// What a reader calls it.
    pub label: String,
    /// Its unit.
    pub unit: Unit,
    /// (crank angle, value) over the closed cycle.
    pub points: Run,
}

/// One design's curves over its cycle.
#[derive(Debug, Clone, Default)]
pub struct Curves {
    /// Wing flap angles and joint angles (deg), continuous over the cycle.
    pub angles: Vec<Curve>,
    /// Extents, areas and coordinates (mm, mm²).
    pub sizes: Vec<Curve>,
    /// Each loop's transmission angle (deg), named by its dyad point.
    pub loops: Vec<Curve>,
    /// The path (mm) of every point, by point id, closed.
    pub paths: Vec<Run>,
}

/// A point in mm.
pub fn mm(p: &Vec2) -> (f64, f64) {
    (p.x * 1e3, p.y * 1e3)
}

/// `value` shifted by whole turns to within half a turn of `previous`.
fn continued(value: f64, previous: Option<f64>) -> f64 {
    match previous {
        Some(prev) => value + TAU * ((prev - value + PI) / TAU).floor(),
        None => value,
    }
}

impl Curves {
    /// The curves of an evaluated design.
    pub fn of(e: &Evaluation) -> Curves {
        let motion = &e.motion;
        let outputs = &e.model.outputs;
        let m = &e.model.mechanism;
        let steps = motion.steps();
        // Sample indices of the closed cycle, with their crank angles in degrees.
        let closed: Vec<(usize, f64)> = (0..steps)
            .map(|k| (k, motion.angle(k).to_degrees()))
            .chain(std::iter::once((0, 360.0)))
            .collect();
        let curve = |key: String, label: String, unit: Unit, read: &dyn Fn(usize) -> f64| {
            let mut previous = None;
            let points = closed
                .iter()
                .map(|&(k, x)| {
                    let mut v = read(k);
                    if unit == Unit::Angle {
                        v = continued(v, previous);
                        previous = Some(v);
                    }
                    (x, unit.shown(v))
                })
                .collect();
            Curve {
                key,
                label,
                unit,
                points,
            }
        };
        let at = |k: usize| motion.positions(k);
        let mut curves = Curves::default();
        for w in &outputs.wings {
            if matches!(w.flap, Flap::Undeclared(_)) {
                continue;
            }
            let label = format!("{}flap angle", w.prefix.replace('_', " "));
            curves.angles.push(curve(
                format!("{}flap", w.prefix),
                label,
                Unit::Angle,
                &|k| w.flap.value(at(k), motion.angle(k)).unwrap_or(0.0),
            ));
        }
        for j in &outputs.joint_angles {
            curves
                .angles
                .push(curve(j.key.clone(), j.label.clone(), Unit::Angle, &|k| {
                    j.angle.value(at(k))
                }));
        }
        for x in &outputs.extents {
            curves
                .sizes
                .push(curve(x.key.clone(), x.label.clone(), Unit::Length, &|k| {
                    x.points
                        .iter()
                        .map(|p| at(k)[p.0].x)
                        .fold(f64::NEG_INFINITY, f64::max)
                }));
        }
        for a in &outputs.areas {
            curves
                .sizes
                .push(curve(a.key.clone(), a.label.clone(), Unit::Area, &|k| {
                    signed_area(&a.outline, at(k)).abs()
                }));
        }
        for c in &outputs.coordinates {
            curves
                .sizes
                .push(curve(c.key.clone(), c.label.clone(), Unit::Length, &|k| {
                    at(k)[c.point.0][c.axis]
                }));
        }
        for p in dyads(m) {
            let name = m.name(p).to_string();
            curves.loops.push(curve(
                name.clone(),
                format!("transmission angle at {name}"),
                Unit::Angle,
                &|k| dyad_transmission(m, p, at(k)).unwrap_or(f64::NAN),
            ));
        }
        curves.paths = (0..m.point_count())
            .map(|i| closed.iter().map(|&(k, _)| mm(&at(k)[i])).collect())
            .collect();
        curves
    }

    /// The path of one point.
    pub fn path(&self, point: PointId) -> &[(f64, f64)] {
        self.paths.get(point.0).map(Vec::as_slice).unwrap_or(&[])
    }
}

/// A step-like run with its flat stretches reduced to their ends (same drawing, fewer
/// points): a point is kept when its y differs from that of a neighbour.
pub fn steps_only(run: &[(f64, f64)]) -> Run {
    let n = run.len();
    run.iter()
        .enumerate()
        .filter(|&(i, p)| i == 0 || i + 1 == n || run[i - 1].1 != p.1 || run[i + 1].1 != p.1)
        .map(|(_, p)| *p)
        .collect()
}

/// Smallest and largest of finite values; `None` when there are none.
pub fn bounds(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A finite, non-empty axis range around `bounds`, padded by `pad` of its span on each side.
pub fn padded(bounds: Option<(f64, f64)>, pad: f64) -> (f64, f64) {
    let (lo, hi) = bounds.unwrap_or((0.0, 1.0));
    let span = hi - lo;
    let span = if span.is_finite() && span > 1e-9 * (1.0 + lo.abs().max(hi.abs())) {
        span
    } else {
        1.0_f64.max(lo.abs() * 0.1)
    };
    let mid = 0.5 * (lo + hi);
    let half = 0.5 * span * (1.0 + 2.0 * pad);
    (mid - half, mid + half)
}
