//! Figures of the folding wing over one crank turn: the inner wing's flap limits, the outer
//! wing's fold angle (relative to the inner wing) over each stroke, the transmission angle of
//! every loop, the mirror symmetry of the two sides, the gap the two wings keep across the body
//! centreline, and the shape of the wing-tip path.

use super::extrema::{periodic_range, Extremum, Signal};
use super::figure_eight::{analyze_path, PathShape};
use super::mobility::mobility;
pub use super::signals::LoopTransmission;
use super::signals::{
    crank_loops_turn_fully, dyad_transmission_key, dyads, loop_transmissions, pose_per_radian,
    transmission_extremes, LineAngle, RelativeAngle,
};
use crate::linkage::fold_wing::FoldWingLinkage;
use crate::linkage::{Mechanism, Placement, PointId, Pose, Vec2};
use std::f64::consts::TAU;

/// Analysis of a folding wing. Angles in radians, lengths in metres; the right wing (side 1).
#[derive(Debug, Clone, PartialEq)]
pub struct FoldWingAnalysis {
    /// Highest direction of the inner wing D -> E above horizontal.
    pub inner_flap_up: Extremum,
    /// Lowest, as a positive depth below horizontal.
    pub inner_flap_down: Extremum,
    /// Outer wing E -> H relative to the inner wing D -> E (0: in line; negative: folded down).
    pub fold_min: Extremum,
    pub fold_max: Extremum,
    /// Largest |fold| while the inner wing rises, and while it falls.
    pub fold_upstroke: f64,
    pub fold_downstroke: f64,
    pub transmission: Vec<LoopTransmission>,
    pub downstroke_fraction: f64,
    pub time_ratio: f64,
    pub mobility: i64,
    /// Largest distance between a left-side point and the mirror image of its right-side twin.
    pub mirror_error: f64,
    /// How close the two wings come to each other across the centreline.
    pub side_gap: SideGap,
    /// Shape of the wing-tip (H1) path.
    pub tip_path: PathShape,
}

/// The two wings' closest approach across the body centreline x = 0 over one turn. The left
/// wing is the mirror image of the right, and every link is the convex hull of its joints (a
/// link's nearest point to the plane is one of them), so the two wings are never closer than
/// twice the smallest x of any right-side joint, and are exactly that close there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SideGap {
    /// Twice the smallest x of any right-side joint, fixed pivots included (metres; negative
    /// when the right wing reaches past the centreline, so that the wings cross).
    pub gap: f64,
    /// The right-side joint that comes nearest the centreline.
    pub point: PointId,
    /// The crank angle where it does (radians; 0 for a ground pivot, which never moves).
    pub angle: f64,
}

impl FoldWingAnalysis {
    /// Smallest and largest transmission angle over every loop.
    pub fn transmission_extremes(&self) -> (f64, f64) {
        transmission_extremes(&self.transmission)
    }
}

/// The signals of a folding wing, for analysis and plots.
#[derive(Debug, Clone, Copy)]
pub struct FoldSignals {
    pub inner: LineAngle,
    pub fold: RelativeAngle,
}

impl FoldSignals {
    pub fn new(linkage: &FoldWingLinkage, position: &[Vec2]) -> Self {
        let s = linkage.sides[0];
        let inner = LineAngle::at(s.d, s.e, position);
        let outer = LineAngle::at(s.e, s.h, position);
        FoldSignals {
            inner,
            fold: RelativeAngle {
                first: inner,
                second: outer,
            },
        }
    }
}

/// Analyse on `steps` samples, extremes refined between samples.
pub fn analyze_fold_wing(
    linkage: &FoldWingLinkage,
    steps: usize,
) -> Result<FoldWingAnalysis, String> {
    let mechanism = &linkage.mechanism;
    let [right, left] = linkage.sides;
    let mut first = vec![Vec2::zeros(); mechanism.point_count()];
    mechanism
        .solve_positions(0.0, &mut first)
        .map_err(|e| mechanism.describe(&e, 0.0))?;
    let signals = FoldSignals::new(linkage, &first);
    let loops = dyads(mechanism);
    let pairs: Vec<(PointId, PointId)> = [
        (right.o, left.o),
        (right.a, left.a),
        (right.c, left.c),
        (right.d, left.d),
        (right.e, left.e),
        (right.b, left.b),
        (right.f, left.f),
        (right.h, left.h),
    ]
    .into();
    if let Some(message) = crank_loops_turn_fully(mechanism) {
        return Err(message);
    }
    let mut angles = Vec::with_capacity(steps);
    let mut flap = Vec::with_capacity(steps);
    let mut fold = Vec::with_capacity(steps);
    let mut keys = vec![Vec::with_capacity(steps); loops.len()];
    let mut tip = Vec::with_capacity(steps);
    let mut mirror_error: f64 = 0.0;
    let right_points = [
        right.o, right.a, right.c, right.d, right.e, right.b, right.f, right.h,
    ];
    let moving: Vec<PointId> = right_points
        .into_iter()
        .filter(|&p| !matches!(mechanism.placement(p), Placement::Fixed(_)))
        .collect();
    let mut moving_x = vec![Vec::with_capacity(steps); moving.len()];
    mechanism
        .sweep_positions(steps, |_, angle, x| {
            angles.push(angle);
            flap.push(signals.inner.key(x));
            fold.push(signals.fold.value(x));
            for (k, &p) in loops.iter().enumerate() {
                keys[k].push(dyad_transmission_key(mechanism, p, x));
            }
            tip.push(x[right.h.0]);
            for (j, &p) in moving.iter().enumerate() {
                moving_x[j].push(x[p.0].x);
            }
            for &(r, l) in &pairs {
                let m = Vec2::new(-x[r.0].x, x[r.0].y);
                mirror_error = mirror_error.max((x[l.0] - m).norm());
            }
        })
        .map_err(|lock| mechanism.describe_lock(&lock))?;
    let solved = |angle: f64| pose_per_radian(mechanism, angle);
    let flap_range = periodic_range(&angles, &flap, |a| {
        solved(a).map(|p| signals.inner.signal(&p))
    });
    let fold_range = periodic_range(&angles, &fold, |a| {
        solved(a).map(|p| signals.fold.signal(&p))
    });
    let transmission = loop_transmissions(mechanism, &loops, &angles, &keys, solved);
    let side_gap = closest_to_centreline(
        mechanism,
        &right_points,
        &moving,
        &angles,
        &moving_x,
        solved,
    );
    // Strokes: the downstroke runs from flap up to flap down in the crank's sense. The largest
    // |fold| over a stroke is at one of its two ends (the exact flap-extreme angles, which
    // belong to both strokes) or at an interior extreme of the fold, refined from the samples.
    let top = flap_range.max.angle;
    let downstroke = (flap_range.min.angle - top).rem_euclid(TAU);
    let in_downstroke = |angle: f64| (angle - top).rem_euclid(TAU) <= downstroke;
    let fold_at = |angle: f64| solved(angle).map(|p| signals.fold.signal(&p));
    let ends = [flap_range.max.angle, flap_range.min.angle]
        .map(|a| fold_at(a).map_or(0.0, |s| s.value.abs()));
    let (mut fold_up, mut fold_down) = (ends[0].max(ends[1]), ends[0].max(ends[1]));
    let n = fold.len();
    let step = TAU / n as f64;
    for k in 0..n {
        let (prev, here, next) = (fold[(k + n - 1) % n], fold[k], fold[(k + 1) % n]);
        let extreme = (here >= prev && here >= next) || (here <= prev && here <= next);
        if !extreme {
            continue;
        }
        // Newton on the fold's rate, kept within the neighbouring samples.
        let (lo, hi) = (angles[k] - step, angles[k] + step);
        let mut x = angles[k];
        for _ in 0..8 {
            let Some(s) = fold_at(x) else { break };
            let next = x - s.rate / s.curvature;
            if !(next.is_finite() && next > lo && next < hi) || (next - x).abs() < 1e-13 {
                break;
            }
            x = next;
        }
        let value = fold_at(x).map_or(here, |s| s.value).abs().max(here.abs());
        if in_downstroke(x) {
            fold_down = fold_down.max(value);
        } else {
            fold_up = fold_up.max(value);
        }
    }
    for e in [fold_range.min, fold_range.max] {
        if in_downstroke(e.angle) {
            fold_down = fold_down.max(e.value.abs());
        } else {
            fold_up = fold_up.max(e.value.abs());
        }
    }
    let upstroke = TAU - downstroke;
    Ok(FoldWingAnalysis {
        inner_flap_up: flap_range.max,
        inner_flap_down: Extremum {
            angle: flap_range.min.angle,
            value: -flap_range.min.value,
        },
        fold_min: fold_range.min,
        fold_max: fold_range.max,
        fold_upstroke: fold_up,
        fold_downstroke: fold_down,
        transmission,
        downstroke_fraction: downstroke / TAU,
        time_ratio: downstroke.max(upstroke) / downstroke.min(upstroke),
        mobility: mobility(mechanism).degrees_of_freedom(),
        mirror_error,
        side_gap,
        tip_path: analyze_path(&tip),
    })
}

/// The [`SideGap`] of the right-side joints `points`, from the sampled x (`moving_x`, over
/// `angles`) of those that move (`moving`). A moving joint's smallest x is refined between
/// samples as the root of its analytic v_x, so the gap is exact and smooth in the dimensions.
/// Only joints whose sampled minimum could be the overall one are refined: between samples a
/// minimum lies at most M h^2 / 8 below the nearest sample (h the sample spacing, M the largest
/// |a_x|), and M h^2 is estimated from the samples' second differences; the window allowed is
/// eight times that.
fn closest_to_centreline(
    mechanism: &Mechanism,
    points: &[PointId],
    moving: &[PointId],
    angles: &[f64],
    moving_x: &[Vec<f64>],
    solved: impl Fn(f64) -> Option<Pose>,
) -> SideGap {
    let mut nearest = (f64::INFINITY, points[0], 0.0);
    for &p in points {
        if let Placement::Fixed(at) = *mechanism.placement(p) {
            if at.x < nearest.0 {
                nearest = (at.x, p, 0.0);
            }
        }
    }
    let sampled: Vec<(f64, usize, f64)> = moving_x
        .iter()
        .map(|x| {
            let n = x.len();
            let (k, min) = x
                .iter()
                .copied()
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |b, (k, v)| if v < b.1 { (k, v) } else { b },
                );
            let bend = (0..n)
                .map(|k| (x[(k + 1) % n] - 2.0 * x[k] + x[(k + n - 1) % n]).abs())
                .fold(0.0, f64::max);
            (min, k, bend)
        })
        .collect();
    let lowest = sampled.iter().map(|s| s.0).fold(nearest.0, f64::min);
    for (j, &(min, k, bend)) in sampled.iter().enumerate() {
        if min - bend > lowest {
            continue;
        }
        let p = moving[j].0;
        let refined = periodic_range(angles, &moving_x[j], |a| {
            solved(a).map(|pose| Signal {
                value: pose.position[p].x,
                rate: pose.velocity[p].x,
                curvature: pose.acceleration[p].x,
            })
        })
        .min;
        let (value, angle) = if refined.value <= min {
            (refined.value, refined.angle)
        } else {
            (min, angles[k])
        };
        if value < nearest.0 {
            nearest = (value, moving[j], angle);
        }
    }
    SideGap {
        gap: 2.0 * nearest.0,
        point: nearest.1,
        angle: nearest.2,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::Constraint;
    use crate::linkage::fold_wing::{FoldAnchor, FoldWing};
    use crate::linkage::Branch;
    use crate::linkage::CrankDrive;

    const MM: f64 = 1e-3;

    /// The folding wing of `problems/seed001_fold_wing.toml`.
    fn seed_wing() -> FoldWing {
        FoldWing {
            half_spacing: 15.0 * MM,
            crank: 8.0 * MM,
            coupler: 45.0 * MM,
            lever: 18.0 * MM,
            ground: 45.0 * MM,
            ground_angle: 80f64.to_radians(),
            inner_wing: 195.0 * MM,
            inner_offset: 0.0,
            fold_anchor: FoldAnchor::Coupler {
                along: 55.0 * MM,
                across: 0.0,
            },
            fold_link: 213.0 * MM,
            outer_link: 10.0 * MM,
            outer_wing: 80.0 * MM,
            outer_angle: 105f64.to_radians(),
            coupler_branch: Branch::Left,
            fold_branch: Branch::Left,
            crank_phase: 0.0,
        }
    }

    /// A figure-eight design whose fold anchor B1 lies 19.3 mm across the coupler toward the
    /// body: it swings past the centreline, so the two wings cross.
    fn crossing_wing() -> FoldWing {
        FoldWing {
            crank: 9.852 * MM,
            coupler: 43.266 * MM,
            lever: 28.805 * MM,
            ground: 51.035 * MM,
            ground_angle: 69.609f64.to_radians(),
            fold_anchor: FoldAnchor::Coupler {
                along: 75.829 * MM,
                across: 19.301 * MM,
            },
            fold_link: 243.226 * MM,
            outer_link: 34.750 * MM,
            outer_angle: 103.451f64.to_radians(),
            ..seed_wing()
        }
    }

    /// The right wing's smallest x over `steps` equally spaced crank angles, by positions
    /// alone: every right-side joint's sampled minimum, polished by golden-section search
    /// between its neighbouring samples. (smallest x, joint, crank angle).
    fn dense_nearest(linkage: &FoldWingLinkage, steps: usize) -> (f64, PointId, f64) {
        let m = &linkage.mechanism;
        let s = linkage.sides[0];
        let points = [s.o, s.a, s.c, s.d, s.e, s.b, s.f, s.h];
        let mut x = vec![Vec2::zeros(); m.point_count()];
        let mut at = |angle: f64, p: PointId| {
            m.solve_positions(angle, &mut x).unwrap();
            x[p.0].x
        };
        let h = TAU / steps as f64;
        let mut best = (f64::INFINITY, points[0], 0.0);
        for p in points {
            let (k, _) = (0..steps).map(|k| (k, at(h * k as f64, p))).fold(
                (0, f64::INFINITY),
                |b, (k, v)| if v < b.1 { (k, v) } else { b },
            );
            let (mut lo, mut hi) = (h * k as f64 - h, h * k as f64 + h);
            let r = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..200 {
                let (u, v) = (hi - r * (hi - lo), lo + r * (hi - lo));
                if at(u, p) < at(v, p) {
                    hi = v;
                } else {
                    lo = u;
                }
            }
            let angle = 0.5 * (lo + hi);
            let value = at(angle, p).min(at(h * k as f64, p));
            if value < best.0 {
                best = (value, p, angle.rem_euclid(TAU));
            }
        }
        best
    }

    /// The refined gap is twice the dense scan's smallest x (20000 samples, polished) within
    /// 1e-9 mm, at the same joint and crank angle, where that joint's v_x vanishes; the
    /// constraint's margin is that gap less the minimum asked. The 360 samples alone would be
    /// off by more than the tolerance, so the refinement is what meets it.
    #[test]
    fn side_gap_matches_a_dense_scan() {
        for (wing, expect_crossing) in [(seed_wing(), false), (crossing_wing(), true)] {
            let linkage = wing.linkage().unwrap();
            let a = analyze_fold_wing(&linkage, 360).unwrap();
            let (x, point, angle) = dense_nearest(&linkage, 20_000);
            let g = a.side_gap;
            assert_eq!(g.gap < 0.0, expect_crossing, "gap {}", g.gap);
            assert!(
                (g.gap - 2.0 * x).abs() * 1e3 < 1e-9,
                "gap {} mm, dense {} mm",
                g.gap * 1e3,
                2e3 * x
            );
            assert_eq!(g.point, point);
            // The angle of a minimum is determined to about sqrt(eps) by values alone.
            assert!((g.angle - angle).abs() < 1e-6, "{} vs {angle}", g.angle);
            let mut pose = Pose::default();
            linkage
                .mechanism
                .solve(CrankDrive::PER_RADIAN.at(g.angle), &mut pose)
                .unwrap();
            assert!(pose.velocity[g.point.0].x.abs() < 1e-12);
            assert!(((2.0 * pose.position[g.point.0].x) - g.gap).abs() < 1e-15);
            let coarse = (0..360)
                .map(|k| {
                    linkage
                        .mechanism
                        .solve(CrankDrive::PER_RADIAN.at(TAU * k as f64 / 360.0), &mut pose)
                        .unwrap();
                    pose.position[g.point.0].x
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                (2.0 * coarse - g.gap) * 1e3 > 1e-9,
                "{}",
                2.0 * coarse - g.gap
            );
            let margin = Constraint::SideClearance { min_gap_mm: 4.0 }.fold_wing_margins(&a);
            assert_eq!(margin.len(), 1);
            assert_eq!(margin[0].name, "side_clearance");
            assert!((margin[0].margin - (2e3 * x - 4.0)).abs() < 1e-9);
            assert_eq!(margin[0].satisfied, 2e3 * x >= 4.0);
        }
    }

    /// Over a spread of designs, whichever joint comes nearest (the crank pin A1, the lever
    /// joint C1 or the coupler anchor B1 among these), the refined gap is the dense scan's
    /// within 1e-9 mm.
    #[test]
    fn side_gap_matches_dense_scans_across_designs() {
        let mut checked = 0;
        for ground_angle in [55.0f64, 70.0, 85.0] {
            for across in [-6.0, 0.0, 6.0] {
                for crank in [6.0, 8.0, 11.0] {
                    let wing = FoldWing {
                        crank: crank * MM,
                        ground_angle: ground_angle.to_radians(),
                        fold_anchor: FoldAnchor::Coupler {
                            along: 55.0 * MM,
                            across: across * MM,
                        },
                        ..seed_wing()
                    };
                    let linkage = wing.linkage().unwrap();
                    let Ok(a) = analyze_fold_wing(&linkage, 360) else {
                        continue;
                    };
                    let (x, _, _) = dense_nearest(&linkage, 20_000);
                    assert!(
                        (a.side_gap.gap - 2.0 * x).abs() * 1e3 < 1e-9,
                        "{ground_angle} deg, across {across} mm, crank {crank} mm: {} vs {}",
                        a.side_gap.gap,
                        2.0 * x
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked >= 12, "only {checked} designs assemble");
    }

    /// With the fold link anchored to the ground 20 mm inboard of the inner-wing pivot D1, that
    /// anchor B1 is the right-side joint nearest the centreline: the gap is
    /// 2 (15 + 45 cos 80 deg - 20) mm, at crank angle 0, with no refinement.
    #[test]
    fn a_ground_pivot_can_set_the_side_gap() {
        let wing = FoldWing {
            fold_anchor: FoldAnchor::Ground {
                distance: 20.0 * MM,
                angle: std::f64::consts::PI,
            },
            ..seed_wing()
        };
        let linkage = wing.linkage().unwrap();
        let a = analyze_fold_wing(&linkage, 360).unwrap();
        let expected = 2.0 * (15.0 + 45.0 * 80f64.to_radians().cos() - 20.0) * MM;
        assert!(
            (a.side_gap.gap - expected).abs() < 1e-15,
            "{}",
            a.side_gap.gap
        );
        assert_eq!(a.side_gap.point, linkage.sides[0].b);
        assert_eq!(a.side_gap.angle, 0.0);
        let (x, point, _) = dense_nearest(&linkage, 20_000);
        assert_eq!(point, linkage.sides[0].b);
        assert!((2.0 * x - expected).abs() < 1e-15);
    }
}
