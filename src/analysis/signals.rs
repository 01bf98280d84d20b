//! Named signals of any mechanism, with their first and second derivatives from a solved pose:
//! the direction of a line between two points, the angle between two lines, and the
//! transmission angle at a dyad.

use super::extrema::{periodic_range, Range, Signal};
use crate::linkage::{
    angle_of, cross, direction, line_acceleration, line_rate, pseudo_angle, Mechanism, Placement,
    PointId, Pose, Vec2,
};
use std::f64::consts::TAU;

/// Direction of the line `from -> to`, radians, continuous over a swing: measured on a branch
/// cut opposite `reference` (the line's direction somewhere on the swing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineAngle {
    pub from: PointId,
    pub to: PointId,
    reference: Vec2,
}

impl LineAngle {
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

    fn relative(&self, position: &[Vec2]) -> Vec2 {
        let v = position[self.to.0] - position[self.from.0];
        let r = self.reference;
        Vec2::new(r.x * v.x + r.y * v.y, r.x * v.y - r.y * v.x)
    }

    pub fn value(&self, position: &[Vec2]) -> f64 {
        angle_of(&self.reference) + angle_of(&self.relative(position))
    }

    /// An increasing function of the value, for locating extremes.
    pub fn key(&self, position: &[Vec2]) -> f64 {
        pseudo_angle(&self.relative(position))
    }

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
    pub first: LineAngle,
    pub second: LineAngle,
}

impl RelativeAngle {
    pub fn value(&self, position: &[Vec2]) -> f64 {
        let d = self.second.value(position) - self.first.value(position);
        d - TAU * ((d + std::f64::consts::PI) / TAU).floor()
    }

    pub fn signal(&self, pose: &Pose) -> Signal {
        let (a, b) = (self.first.signal(pose), self.second.signal(pose));
        Signal {
            value: self.value(&pose.position),
            rate: b.rate - a.rate,
            curvature: b.curvature - a.curvature,
        }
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
/// velocities and accelerations of [`Signal`]s); `None` where it cannot be solved.
pub fn pose_per_radian(mechanism: &Mechanism, angle: f64) -> Option<Pose> {
    let mut pose = Pose::default();
    mechanism
        .solve(crate::linkage::CrankDrive::PER_RADIAN.at(angle), &mut pose)
        .ok()
        .map(|_| pose)
}

/// Every dyad of a mechanism, in solving order.
pub fn dyads(mechanism: &Mechanism) -> Vec<PointId> {
    (0..mechanism.point_count())
        .map(PointId)
        .filter(|&p| matches!(mechanism.placement(p), Placement::Dyad { .. }))
        .collect()
}

/// The transmission angle range of one loop, named by its dyad point.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopTransmission {
    pub point: String,
    pub range: Range,
}

/// A transmission angle within this of 0 or pi (radians) is a toggle: the dyad's two links are
/// collinear, its velocity is undefined there, and the mechanism could switch branch.
pub const TOGGLE_TOLERANCE: f64 = 1e-6;

impl LoopTransmission {
    /// The loop's closest approach to a toggle over the turn: how far its transmission angle
    /// stays from 0 or pi (radians) and at which crank angle it comes closest.
    pub fn toggle_clearance(&self) -> (f64, f64) {
        let (low, high) = (&self.range.min, &self.range.max);
        if low.value <= std::f64::consts::PI - high.value {
            (low.value, low.angle)
        } else {
            (std::f64::consts::PI - high.value, high.angle)
        }
    }

    /// The crank angle at which the loop passes through a toggle, if it does.
    pub fn toggle(&self) -> Option<f64> {
        let (clearance, angle) = self.toggle_clearance();
        (clearance <= TOGGLE_TOLERANCE).then_some(angle)
    }
}

/// Each dyad's transmission-angle range over a turn: `keys[k]` are the samples (any increasing
/// function of the angle) of `loops[k]` at `angles`, refined with the poses `solved` returns.
pub fn loop_transmissions(
    mechanism: &Mechanism,
    loops: &[PointId],
    angles: &[f64],
    keys: &[Vec<f64>],
    solved: impl Fn(f64) -> Option<Pose>,
) -> Vec<LoopTransmission> {
    loops
        .iter()
        .zip(keys)
        .map(|(&p, k)| LoopTransmission {
            point: mechanism.name(p).to_string(),
            range: periodic_range(angles, k, |a| {
                solved(a).and_then(|pose| dyad_transmission_signal(mechanism, p, &pose))
            }),
        })
        .collect()
}

/// Smallest and largest transmission angle over every loop.
pub fn transmission_extremes(loops: &[LoopTransmission]) -> (f64, f64) {
    loops
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
            (lo.min(t.range.min.value), hi.max(t.range.max.value))
        })
}

/// A dyad closed between a crank pin and a ground point makes a four-bar loop with the crank;
/// samples that all close can still miss a gap between them when that four-bar's crank cannot
/// turn fully. Returns a message for the first such loop.
pub fn crank_loops_turn_fully(mechanism: &Mechanism) -> Option<String> {
    use crate::linkage::Placement::{Crank, Fixed};
    for p in dyads(mechanism) {
        let Placement::Dyad {
            first,
            first_length,
            second,
            second_length,
            ..
        } = *mechanism.placement(p)
        else {
            continue;
        };
        // The crank pin and its link, then the ground point and its link, in either order.
        let (pin, pin_link, ground, ground_link) =
            match (mechanism.placement(first), mechanism.placement(second)) {
                (Crank { .. }, Fixed(_)) => (first, first_length, second, second_length),
                (Fixed(_), Crank { .. }) => (second, second_length, first, first_length),
                _ => continue,
            };
        let (
            Crank {
                pivot,
                radius,
                ratio,
                phase,
            },
            Fixed(ground_at),
        ) = (mechanism.placement(pin), mechanism.placement(ground))
        else {
            continue;
        };
        let Fixed(pivot_at) = *mechanism.placement(*pivot) else {
            continue;
        };
        let ground_length = (ground_at - pivot_at).norm();
        let terms = super::GrashofTerms::new(*radius, pin_link, ground_link, ground_length);
        if terms.class() == super::GrashofClass::ChangePoint {
            // The dyad's links fall in line when the pin is farthest from the ground point or
            // nearest to it, whichever distance equals their sum or difference.
            let far = ground_length + radius;
            let near = (ground_length - radius).abs();
            let collinear = [pin_link + ground_link, (pin_link - ground_link).abs()];
            let gap = |d: f64| {
                collinear
                    .iter()
                    .map(|c| (c - d).abs())
                    .fold(f64::MAX, f64::min)
            };
            let away = super::super::linkage::angle_of(&(pivot_at - ground_at));
            let direction = if gap(far) <= gap(near) {
                away
            } else {
                away + std::f64::consts::PI
            };
            let crank_angle = ((direction - phase) / ratio).rem_euclid(TAU / ratio.abs());
            return Some(format!(
                "the crank {} passes a toggle at crank angle {:.2} deg: the loop closed at {} \
                 forms a change-point four-bar, whose dyad can switch branch there",
                mechanism.name(pin),
                crank_angle.to_degrees(),
                mechanism.name(p)
            ));
        }
        if !terms.class().input_turns_fully() {
            return Some(format!(
                "the crank {} cannot turn fully: the loop closed at {} forms a {} four-bar",
                mechanism.name(pin),
                mechanism.name(p),
                terms.class()
            ));
        }
    }
    None
}
