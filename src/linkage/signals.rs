//! Named scalar signals of a mechanism's motion, each with its first and second derivatives
//! with respect to crank angle from a solved pose: the direction of a line between two points,
//! the angle between two lines, one coordinate of a point, the area inside a polygon of points,
//! and the transmission angle at a dyad.

use super::mechanism::{CrankState, Mechanism, Placement, PointId, Pose};
use super::{angle_of, cross, direction, line_acceleration, line_rate, pseudo_angle, Vec2};
use std::f64::consts::{PI, TAU};

/// A signal's value and its first and second derivatives with respect to crank angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Signal {
    /// The value, in the signal's own unit (rad, m, m²).
    pub value: f64,
    /// d value / d crank angle.
    pub rate: f64,
    /// d² value / d crank angle².
    pub curvature: f64,
}

impl Signal {
    /// The signal multiplied by `factor` (its derivatives too).
    pub fn scaled(self, factor: f64) -> Signal {
        Signal {
            value: factor * self.value,
            rate: factor * self.rate,
            curvature: factor * self.curvature,
        }
    }
}

/// Direction of the line `from -> to`, radians, continuous over a swing: measured on a branch
/// cut opposite `reference` (the line's direction somewhere on the swing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineAngle {
    /// The line's first point.
    pub from: PointId,
    /// The line's second point.
    pub to: PointId,
    reference: Vec2,
}

impl LineAngle {
    /// The line `from -> to` measured on a branch cut opposite `reference_angle` (rad).
    pub fn new(from: PointId, to: PointId, reference_angle: f64) -> Self {
        LineAngle {
            from,
            to,
            reference: direction(reference_angle),
        }
    }

    /// The line's direction at `position`, used as the reference.
    pub fn at(from: PointId, to: PointId, position: &[Vec2]) -> Self {
        Self::new(from, to, angle_of(&(position[to.0] - position[from.0])))
    }

    /// The same line, its reference moved to its direction at `position`.
    pub fn referenced_at(self, position: &[Vec2]) -> Self {
        Self::at(self.from, self.to, position)
    }

    fn relative(&self, position: &[Vec2]) -> Vec2 {
        let v = position[self.to.0] - position[self.from.0];
        let r = self.reference;
        Vec2::new(r.x * v.x + r.y * v.y, r.x * v.y - r.y * v.x)
    }

    /// The direction at `position`, radians, within half a turn of the reference.
    pub fn value(&self, position: &[Vec2]) -> f64 {
        angle_of(&self.reference) + angle_of(&self.relative(position))
    }

    /// An increasing function of the value, for locating extremes (no arctangent).
    pub fn key(&self, position: &[Vec2]) -> f64 {
        pseudo_angle(&self.relative(position))
    }

    /// The direction with its derivatives.
    pub fn signal(&self, pose: &Pose) -> Signal {
        let (x, v, a) = (&pose.position, &pose.velocity, &pose.acceleration);
        let (p, q) = (self.from.0, self.to.0);
        Signal {
            value: self.value(x),
            rate: line_rate(&x[p], &x[q], &v[p], &v[q]),
            curvature: line_acceleration(&x[p], &x[q], &v[p], &v[q], &a[p], &a[q]),
        }
    }
}

/// The angle of line `second` relative to line `first` (second's direction minus first's),
/// wrapped to (-pi, pi].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeAngle {
    /// The line it is measured from.
    pub first: LineAngle,
    /// The line it measures.
    pub second: LineAngle,
}

impl RelativeAngle {
    /// Both lines referenced at `position`.
    pub fn referenced_at(self, position: &[Vec2]) -> Self {
        RelativeAngle {
            first: self.first.referenced_at(position),
            second: self.second.referenced_at(position),
        }
    }

    /// The angle at `position`, radians in (-pi, pi].
    pub fn value(&self, position: &[Vec2]) -> f64 {
        let d = self.second.value(position) - self.first.value(position);
        d - TAU * ((d + PI) / TAU).floor()
    }

    /// The angle with its derivatives.
    pub fn signal(&self, pose: &Pose) -> Signal {
        let (a, b) = (self.first.signal(pose), self.second.signal(pose));
        Signal {
            value: self.value(&pose.position),
            rate: b.rate - a.rate,
            curvature: b.curvature - a.curvature,
        }
    }
}

/// One coordinate of a point (0: x, 1: y) with its derivatives.
pub fn coordinate_signal(point: PointId, axis: usize, pose: &Pose) -> Signal {
    Signal {
        value: pose.position[point.0][axis],
        rate: pose.velocity[point.0][axis],
        curvature: pose.acceleration[point.0][axis],
    }
}

/// The signed area (positive counter-clockwise) of the closed polygon through `outline` at
/// `position` (shoelace).
pub fn signed_area(outline: &[PointId], position: &[Vec2]) -> f64 {
    let n = outline.len();
    0.5 * (0..n)
        .map(|i| cross(&position[outline[i].0], &position[outline[(i + 1) % n].0]))
        .sum::<f64>()
}

/// The signed area of the polygon through `outline` with its derivatives.
pub fn signed_area_signal(outline: &[PointId], pose: &Pose) -> Signal {
    let (x, v, a) = (&pose.position, &pose.velocity, &pose.acceleration);
    let n = outline.len();
    let (mut value, mut rate, mut curvature) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (p, q) = (outline[i].0, outline[(i + 1) % n].0);
        value += cross(&x[p], &x[q]);
        rate += cross(&v[p], &x[q]) + cross(&x[p], &v[q]);
        curvature += cross(&a[p], &x[q]) + 2.0 * cross(&v[p], &v[q]) + cross(&x[p], &a[q]);
    }
    Signal {
        value: 0.5 * value,
        rate: 0.5 * rate,
        curvature: 0.5 * curvature,
    }
}

/// The transmission angle at dyad point `point`: the angle between its two links (to its first
/// and to its second known point), radians in [0, pi]. `None` if `point` is not a dyad.
pub fn dyad_transmission(mechanism: &Mechanism, point: PointId, position: &[Vec2]) -> Option<f64> {
    let Placement::Dyad {
        first,
        first_length,
        second,
        second_length,
        ..
    } = *mechanism.placement(point)
    else {
        return None;
    };
    let x = position[point.0];
    let cos =
        (position[first.0] - x).dot(&(position[second.0] - x)) / (first_length * second_length);
    Some(cos.clamp(-1.0, 1.0).acos())
}

/// An increasing function of the transmission angle at a dyad (minus its cosine, unscaled).
pub fn dyad_transmission_key(mechanism: &Mechanism, point: PointId, position: &[Vec2]) -> f64 {
    match *mechanism.placement(point) {
        Placement::Dyad { first, second, .. } => {
            let x = position[point.0];
            -(position[first.0] - x).dot(&(position[second.0] - x))
        }
        _ => 0.0,
    }
}

/// The transmission angle at a dyad with its derivatives.
pub fn dyad_transmission_signal(
    mechanism: &Mechanism,
    point: PointId,
    pose: &Pose,
) -> Option<Signal> {
    let Placement::Dyad { first, second, .. } = *mechanism.placement(point) else {
        return None;
    };
    let (x, v, a) = (&pose.position, &pose.velocity, &pose.acceleration);
    let (i, p, q) = (point.0, first.0, second.0);
    let sign = cross(&(x[p] - x[i]), &(x[q] - x[i])).signum();
    let rate = line_rate(&x[i], &x[q], &v[i], &v[q]) - line_rate(&x[i], &x[p], &v[i], &v[p]);
    let curvature = line_acceleration(&x[i], &x[q], &v[i], &v[q], &a[i], &a[q])
        - line_acceleration(&x[i], &x[p], &v[i], &v[p], &a[i], &a[p]);
    Some(Signal {
        value: dyad_transmission(mechanism, point, x)?,
        rate: sign * rate,
        curvature: sign * curvature,
    })
}

/// The pose of `mechanism` at crank angle `angle` with rates per radian of crank angle (the
/// derivatives of a [`Signal`]); `None` where it cannot be solved.
pub fn pose_per_radian(mechanism: &Mechanism, angle: f64) -> Option<Pose> {
    let mut pose = Pose::default();
    let crank = CrankState::per_radian(angle);
    mechanism.solve(crank, &mut pose).ok().map(|_| pose)
}

/// Every dyad of a mechanism, in solving order: each closes one loop.
pub fn dyads(mechanism: &Mechanism) -> Vec<PointId> {
    (0..mechanism.point_count())
        .map(PointId)
        .filter(|&p| matches!(mechanism.placement(p), Placement::Dyad { .. }))
        .collect()
}
