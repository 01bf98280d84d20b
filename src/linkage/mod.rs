//! Planar one-degree-of-freedom linkages: a crank at a ground pivot followed by RRR dyads and
//! rigid points, solved in closed form, in order (one circle-circle intersection per dyad).
//!
//! [`Mechanism`] is the one solver; [`fourbar::FourBar`] is an instance of it. [`Cycle`]
//! samples a mechanism over a full crank turn.

pub mod cycle;
pub mod dyad;
pub mod fourbar;
pub mod mechanism;

pub use cycle::{CrankDrive, Cycle};
pub use dyad::Branch;
pub use mechanism::{AssemblyError, Mechanism, MechanismBuilder, Placement, PointId, Pose};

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
