//! Planar one-degree-of-freedom linkages: a crank at a ground pivot followed by RRR dyads and
//! rigid points, solved in closed form, in order (one circle-circle intersection per dyad),
//! with velocities and accelerations, and the named signals read off a solved pose.
//!
//! [`Mechanism`] is the one solver; [`fourbar::FourBar`] builds an instance of it. This module
//! imports nothing else of the crate.

pub mod crank_loop;
pub mod cycle;
pub mod dyad;
pub mod fourbar;
pub mod mechanism;
pub mod mobility;
pub mod signals;

pub use dyad::Branch;
pub use mechanism::{
    AssemblyError, CrankState, DefinitionError, Link, Lock, Mechanism, MechanismBuilder, Placement,
    PointId, Pose, Unassembled,
};
pub use signals::{LineAngle, RelativeAngle, Signal};

/// Planar vector, metres (or metres per second, per second squared).
pub type Vec2 = nalgebra::Vector2<f64>;

/// z-component of the cross product of two planar vectors.
#[inline]
pub fn cross(a: &Vec2, b: &Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// `a` rotated by +90 degrees.
#[inline]
pub fn perp(a: &Vec2) -> Vec2 {
    Vec2::new(-a.y, a.x)
}

/// Unit vector at angle `angle` (radians, counter-clockwise from +x).
#[inline]
pub fn direction(angle: f64) -> Vec2 {
    let (s, c) = angle.sin_cos();
    Vec2::new(c, s)
}

/// Angle of a vector, radians in (-pi, pi].
#[inline]
pub fn angle_of(v: &Vec2) -> f64 {
    v.y.atan2(v.x)
}

/// Angular velocity of the line from `p` to `q`, given the two points' velocities.
#[inline]
pub fn line_rate(p: &Vec2, q: &Vec2, vp: &Vec2, vq: &Vec2) -> f64 {
    let r = q - p;
    cross(&r, &(vq - vp)) / r.norm_squared()
}

/// Angular acceleration of the line from `p` to `q`, given the points' velocities and
/// accelerations (the second term vanishes when `|q - p|` is constant).
#[inline]
pub fn line_acceleration(p: &Vec2, q: &Vec2, vp: &Vec2, vq: &Vec2, ap: &Vec2, aq: &Vec2) -> f64 {
    let r = q - p;
    let dv = vq - vp;
    let len2 = r.norm_squared();
    cross(&r, &(aq - ap)) / len2 - 2.0 * r.dot(&dv) * cross(&r, &dv) / (len2 * len2)
}

/// An increasing function of a vector's angle over (-pi, pi], with values in (-2, 2]: orders
/// directions as [`angle_of`] does, for the price of one division (no arctangent). Used where
/// only the order of angles matters, such as finding the samples nearest an extreme.
#[inline]
pub fn pseudo_angle(v: &Vec2) -> f64 {
    let (x, y) = (v.x, v.y);
    let sum = x.abs() + y.abs();
    if sum == 0.0 {
        return 0.0;
    }
    // Diamond angle: 0 at +x, 1 at +y, +-2 at -x, -1 at -y.
    if y >= 0.0 {
        if x >= 0.0 {
            y / sum
        } else {
            1.0 - x / sum
        }
    } else if x < 0.0 {
        -2.0 - y / sum
    } else {
        -1.0 + x / sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pseudo_angle_orders_like_the_angle() {
        let mut last = f64::NEG_INFINITY;
        for k in 1..=100_000 {
            let a = -std::f64::consts::PI + std::f64::consts::TAU * k as f64 / 100_000.0;
            let p = pseudo_angle(&direction(a));
            assert!(p > last, "not increasing at {a}");
            last = p;
        }
    }
}
