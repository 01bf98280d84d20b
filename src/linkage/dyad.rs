//! The RRR dyad: a point joined by two rigid links to two points whose motion is known.
//! Position is a circle-circle intersection; velocity and acceleration come from the two
//! differentiated length equations, a 2 x 2 linear system sharing one matrix.

use super::{cross, perp, Vec2};
use serde::{Deserialize, Serialize};

/// Which of the two circle intersections a dyad takes: the point lies to the left or to the
/// right of the directed line from its first to its second known point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Branch {
    /// Left of the line from the first known point to the second.
    Left,
    /// Right of that line.
    Right,
}

impl Branch {
    /// +1 for left, -1 for right.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Branch::Left => 1.0,
            Branch::Right => -1.0,
        }
    }

    /// The branch on which `x` lies relative to the directed line `p -> q`.
    pub fn of(p: &Vec2, q: &Vec2, x: &Vec2) -> Branch {
        if cross(&(q - p), &(x - p)) >= 0.0 {
            Branch::Left
        } else {
            Branch::Right
        }
    }
}

/// Why a dyad does not close.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DyadFailure {
    /// The two known points are farther apart than the links can reach.
    TooFar {
        /// Distance between the known points.
        distance: f64,
        /// Sum of the two link lengths.
        reach: f64,
    },
    /// The two known points are closer than the difference of the links allows.
    TooClose {
        /// Distance between the known points.
        distance: f64,
        /// Difference of the two link lengths.
        minimum: f64,
    },
}

/// Relative slack under which a dyad exactly at full stretch or full fold is still accepted
/// (the intersection height is then taken as zero).
const STRETCH_TOLERANCE: f64 = 1e-12;

/// Position of the dyad point `x` with `|x - p| = lp`, `|x - q| = lq` on `branch`.
#[inline]
pub fn position(p: &Vec2, lp: f64, q: &Vec2, lq: f64, branch: Branch) -> Result<Vec2, DyadFailure> {
    let d = q - p;
    let dist2 = d.norm_squared();
    let inv2 = 1.0 / dist2;
    // The foot of the intersection chord lies at `along * d` from p, the point at `height`
    // times the perpendicular of d from there (both as fractions of |d|, so no square root of
    // the distance is needed).
    let along = 0.5 * (lp * lp - lq * lq) * inv2 + 0.5;
    let h2 = lp * lp * inv2 - along * along;
    let height = if h2 >= 0.0 {
        h2.sqrt()
    } else if h2 >= -STRETCH_TOLERANCE * lp * lp * inv2 {
        0.0
    } else {
        let distance = dist2.sqrt();
        return Err(if distance > lp + lq || !distance.is_finite() {
            DyadFailure::TooFar {
                distance,
                reach: lp + lq,
            }
        } else {
            DyadFailure::TooClose {
                distance,
                minimum: (lp - lq).abs(),
            }
        });
    };
    Ok(p + d * along + perp(&d) * (branch.sign() * height))
}

/// Solve `[ (x-p)^T ; (x-q)^T ] u = [rp ; rq]` for `u`. `None` at a toggle (singular).
#[inline]
fn solve_shared(x: &Vec2, p: &Vec2, q: &Vec2, rp: f64, rq: f64) -> Option<Vec2> {
    let a = x - p;
    let b = x - q;
    let det = cross(&a, &b);
    let scale = a.norm() * b.norm();
    if det.abs() <= 1e-14 * scale {
        return None;
    }
    // Cramer's rule on rows a and b.
    Some(Vec2::new(
        (rp * b.y - rq * a.y) / det,
        (a.x * rq - b.x * rp) / det,
    ))
}

/// Velocity of the dyad point from the derivative of both length equations:
/// `(x - p) . (vx - vp) = 0`, `(x - q) . (vx - vq) = 0`.
#[inline]
pub fn velocity(x: &Vec2, p: &Vec2, vp: &Vec2, q: &Vec2, vq: &Vec2) -> Option<Vec2> {
    solve_shared(x, p, q, (x - p).dot(vp), (x - q).dot(vq))
}

/// Acceleration of the dyad point from the second derivative of both length equations:
/// `(x - p) . (ax - ap) + |vx - vp|^2 = 0`, and the same for `q`.
#[inline]
#[allow(clippy::too_many_arguments)]
pub fn acceleration(
    x: &Vec2,
    vx: &Vec2,
    p: &Vec2,
    vp: &Vec2,
    ap: &Vec2,
    q: &Vec2,
    vq: &Vec2,
    aq: &Vec2,
) -> Option<Vec2> {
    let rp = (x - p).dot(ap) - (vx - vp).norm_squared();
    let rq = (x - q).dot(aq) - (vx - vq).norm_squared();
    solve_shared(x, p, q, rp, rq)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intersection_keeps_both_lengths_and_branch() {
        let p = Vec2::new(0.0, 0.0);
        let q = Vec2::new(3.0, 0.0);
        let left = position(&p, 2.0, &q, 2.0, Branch::Left).unwrap();
        let right = position(&p, 2.0, &q, 2.0, Branch::Right).unwrap();
        assert!((left - Vec2::new(1.5, 7f64.sqrt() / 2.0)).norm() < 1e-15);
        assert!((right - Vec2::new(1.5, -7f64.sqrt() / 2.0)).norm() < 1e-15);
        assert_eq!(Branch::of(&p, &q, &left), Branch::Left);
    }

    #[test]
    fn unreachable_dyads_say_why() {
        let p = Vec2::new(0.0, 0.0);
        let q = Vec2::new(5.0, 0.0);
        assert!(matches!(
            position(&p, 2.0, &q, 2.0, Branch::Left),
            Err(DyadFailure::TooFar { .. })
        ));
        assert!(matches!(
            position(&p, 10.0, &q, 2.0, Branch::Left),
            Err(DyadFailure::TooClose { .. })
        ));
    }
}
