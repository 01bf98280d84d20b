//! A crank loop in closed form: a dyad closing on a crank pin and a ground point is a
//! four-bar (crank, coupler, rocker, ground), wherever it stands in a mechanism. Its
//! transmission angle depends only on the pin's distance to the rocker pivot, so it is extreme
//! with the crank along the ground line (crank angles 0 and pi from it); a crank-rocker's
//! rocker is at its limits with crank and coupler collinear (stretched out and folded back).
//! The analysis takes these instead of locating and refining extremes on samples; the
//! property tests hold them to the refined extremes of the general solver.

use super::dyad::{self, Branch};
use super::mechanism::{Mechanism, Placement};
use super::{angle_of, direction, PointId, Vec2};
use std::f64::consts::TAU;

/// A four-bar loop of a mechanism: the dyad point `dyad` joined to the crank pin `pin` and
/// to the ground point `rocker_pivot`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrankLoop {
    /// The dyad point (the coupler-rocker joint).
    pub dyad: PointId,
    /// The crank pin.
    pub pin: PointId,
    /// The ground point the rocker turns about.
    pub rocker_pivot: PointId,
    /// Crank pivot to pin, m.
    pub crank: f64,
    /// Pin to dyad point, m.
    pub coupler: f64,
    /// Rocker pivot to dyad point, m.
    pub rocker: f64,
    /// Crank pivot to rocker pivot, m.
    pub ground: f64,
    crank_pivot_at: Vec2,
    rocker_pivot_at: Vec2,
    ratio: f64,
    phase: f64,
    /// The dyad's branch, relative to its first known point -> its second.
    branch: Branch,
    pin_first: bool,
}

impl CrankLoop {
    /// The loop closed at `dyad`, when its two known points are a crank pin (of a crank on a
    /// ground pivot) and a ground point.
    pub fn of(mechanism: &Mechanism, dyad: PointId) -> Option<CrankLoop> {
        let Placement::Dyad {
            first,
            first_length,
            second,
            second_length,
            branch,
        } = *mechanism.placement(dyad)
        else {
            return None;
        };
        let (pin, coupler, rocker_pivot, rocker, pin_first) =
            match (mechanism.placement(first), mechanism.placement(second)) {
                (Placement::Crank { .. }, Placement::Fixed(_)) => {
                    (first, first_length, second, second_length, true)
                }
                (Placement::Fixed(_), Placement::Crank { .. }) => {
                    (second, second_length, first, first_length, false)
                }
                _ => return None,
            };
        let (
            &Placement::Crank {
                pivot,
                radius,
                ratio,
                phase,
            },
            &Placement::Fixed(rocker_pivot_at),
        ) = (mechanism.placement(pin), mechanism.placement(rocker_pivot))
        else {
            return None;
        };
        let Placement::Fixed(crank_pivot_at) = *mechanism.placement(pivot) else {
            return None;
        };
        Some(CrankLoop {
            dyad,
            pin,
            rocker_pivot,
            crank: radius,
            coupler,
            rocker,
            ground: (rocker_pivot_at - crank_pivot_at).norm(),
            crank_pivot_at,
            rocker_pivot_at,
            ratio,
            phase,
            branch,
            pin_first,
        })
    }

    /// The four lengths (crank, coupler, rocker, ground), m.
    pub fn lengths(&self) -> [f64; 4] {
        [self.crank, self.coupler, self.rocker, self.ground]
    }

    /// The crank angle (radians in [0, 2 pi)) at which the crank points along `direction`
    /// (radians), for a crank turning once per turn of the crank angle; `None` for any other
    /// ratio.
    fn crank_angle_toward(&self, direction: f64) -> Option<f64> {
        let turn = if self.ratio == 1.0 {
            direction - self.phase
        } else if self.ratio == -1.0 {
            self.phase - direction
        } else {
            return None;
        };
        // A turn a rounding short of a whole one is the crank angle 0.
        let angle = turn.rem_euclid(TAU);
        Some(if TAU - angle <= 1e-12 { 0.0 } else { angle })
    }

    /// The transmission angle (radians) with the pin at distance `d` from the rocker pivot,
    /// by the law of cosines.
    pub fn transmission_at_distance(&self, d: f64) -> f64 {
        let (h, b) = (self.coupler, self.rocker);
        ((h * h + b * b - d * d) / (2.0 * h * b))
            .clamp(-1.0, 1.0)
            .acos()
    }

    /// The least and the largest transmission angle with the crank angles where they occur:
    /// the pin nearest the rocker pivot and farthest from it. `None` unless the crank turns
    /// once per turn of the crank angle (the loop's reach over a whole turn is the caller's
    /// to check).
    pub fn transmission_extremes(&self) -> Option<[(f64, f64); 2]> {
        let toward = angle_of(&(self.rocker_pivot_at - self.crank_pivot_at));
        let nearest = self.crank_angle_toward(toward)?;
        let farthest = self.crank_angle_toward(toward + std::f64::consts::PI)?;
        let (r, g) = (self.crank, self.ground);
        Some([
            (nearest, self.transmission_at_distance((g - r).abs())),
            (farthest, self.transmission_at_distance(g + r)),
        ])
    }

    /// The crank angles of the two limit positions of the rocker, stretched out (crank and
    /// coupler in line, the dyad point at crank + coupler from the crank pivot) and folded
    /// back (at coupler - crank): of the two crank angles at which each is possible, the one
    /// on this loop's branch. `None` unless the crank is the shortest of the crank, coupler
    /// and rocker and turns once per turn of the crank angle, or where the limit position
    /// cannot be placed.
    pub fn limit_angles(&self) -> Option<[f64; 2]> {
        if self.crank > self.coupler || self.crank > self.rocker {
            return None;
        }
        let reach = [self.coupler + self.crank, self.coupler - self.crank];
        let mut angles = [0.0; 2];
        for (angle, (reach, sense)) in angles.iter_mut().zip(reach.into_iter().zip([1.0, -1.0])) {
            let mut best: Option<(f64, f64)> = None;
            for side in [Branch::Left, Branch::Right] {
                let Ok(at) = dyad::position(
                    &self.crank_pivot_at,
                    reach,
                    &self.rocker_pivot_at,
                    self.rocker,
                    side,
                ) else {
                    continue;
                };
                // Stretched out, the pin points at the dyad point; folded back, away from it.
                let candidate =
                    self.crank_angle_toward(angle_of(&((at - self.crank_pivot_at) * sense)))?;
                let Some(placed) = self.dyad_at(candidate) else {
                    continue;
                };
                let miss = (placed - at).norm();
                if best.is_none_or(|(m, _)| miss < m) {
                    best = Some((miss, candidate));
                }
            }
            *angle = best?.1;
        }
        Some(angles)
    }

    /// The dyad point at crank angle `angle`, on the loop's branch.
    fn dyad_at(&self, angle: f64) -> Option<Vec2> {
        let pin = self.crank_pivot_at + direction(self.ratio * angle + self.phase) * self.crank;
        let (p, lp, q, lq) = if self.pin_first {
            (pin, self.coupler, self.rocker_pivot_at, self.rocker)
        } else {
            (self.rocker_pivot_at, self.rocker, pin, self.coupler)
        };
        dyad::position(&p, lp, &q, lq, self.branch).ok()
    }
}
