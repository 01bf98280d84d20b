//! Figures of the bat wing over one crank turn: the span and the membrane area with their
//! extremes and ratios, the morphing displacement y_P2, the transmission angle of both loops,
//! mobility, and the span and area at mid-downstroke and mid-upstroke of the flapping beat.
//!
//! Span: the largest x of any skeleton point (humerus, forearm, wrist and finger tips; the
//! shoulder P1 included), so that it is the wing's reach from the body's side line x = 0. Its
//! maximum is refined between samples (the largest refined x maximum of the points outermost
//! at some sample, each a root of that point's velocity.x); its minimum is refined on the point outermost there, and stays a
//! sampled value only where the outermost point changes at the minimum (a kink, not a root).
//! Area: the shoelace of the membrane outline, refined as a smooth signal whose rate and
//! curvature come from the points' velocities and accelerations; sampled only if the outline
//! reverses its orientation during the turn (then its absolute value has a kink).

use super::extrema::{local_extremum, periodic_range, Extremum, Range, Signal};
use super::mobility::mobility;
use super::signals::{
    dyad_transmission_key, dyads, loop_transmissions, pose_per_radian, transmission_extremes,
    LoopTransmission,
};
use crate::linkage::bat_wing::{twice_signed_area, BatWing, BatWingLinkage};
use crate::linkage::{cross, PointId, Pose, Vec2};
use std::f64::consts::{PI, TAU};

/// Span and membrane area at one crank angle (metres, square metres, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingShape {
    pub crank_angle: f64,
    /// The flapping angle there.
    pub flap_angle: f64,
    pub span: f64,
    pub area: f64,
}

/// Analysis of a bat wing. Lengths in metres, areas in square metres, angles in radians.
#[derive(Debug, Clone, PartialEq)]
pub struct BatWingAnalysis {
    /// Largest x of any skeleton point: its extremes over the turn.
    pub span_max: Extremum,
    pub span_min: Extremum,
    /// The outermost point at each span extreme.
    pub span_max_point: String,
    pub span_min_point: String,
    /// Whether the span minimum is refined (false: a sample, where the outermost point
    /// changes at the minimum).
    pub span_min_refined: bool,
    pub span_ratio: f64,
    /// Membrane area (shoelace of the outline).
    pub area_max: Extremum,
    pub area_min: Extremum,
    /// Whether the area extremes are refined (false: samples).
    pub area_refined: bool,
    pub area_ratio: f64,
    /// The morphing displacement: the elbow's chordwise coordinate y_P2.
    pub y_p2: Range,
    /// Transmission angle at each dyad: P5 (first loop, coupler and humerus lever) and P4
    /// (second loop, forearm and radius link).
    pub transmission: Vec<LoopTransmission>,
    pub mobility: i64,
    /// At flapping phase pi (theta falling through zero) and 0 (theta rising through zero).
    pub mid_downstroke: WingShape,
    pub mid_upstroke: WingShape,
}

impl BatWingAnalysis {
    /// Smallest and largest transmission angle over both loops.
    pub fn transmission_extremes(&self) -> (f64, f64) {
        transmission_extremes(&self.transmission)
    }
}

/// The span at `position` and the outermost skeleton point.
pub fn span(linkage: &BatWingLinkage, position: &[Vec2]) -> (f64, PointId) {
    linkage
        .skeleton
        .iter()
        .map(|&p| (position[p.0].x, p))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap_or((f64::NEG_INFINITY, linkage.p1))
}

/// The membrane area at `position` (unsigned).
pub fn membrane_area(linkage: &BatWingLinkage, position: &[Vec2]) -> f64 {
    0.5 * twice_signed_area(&linkage.outline, position).abs()
}

/// The signed membrane area (positive counter-clockwise) with its first and second
/// derivatives, from the outline's positions, velocities and accelerations.
fn signed_area_signal(outline: &[PointId], pose: &Pose) -> Signal {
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

/// One coordinate of a point as a signal (0: x, 1: y).
fn coordinate_signal(point: PointId, axis: usize, pose: &Pose) -> Signal {
    Signal {
        value: pose.position[point.0][axis],
        rate: pose.velocity[point.0][axis],
        curvature: pose.acceleration[point.0][axis],
    }
}

/// Analyse on `steps` samples, extremes refined between samples.
pub fn analyze_bat_wing(
    wing: &BatWing,
    linkage: &BatWingLinkage,
    steps: usize,
) -> Result<BatWingAnalysis, String> {
    let mechanism = &linkage.mechanism;
    let loops = dyads(mechanism);
    let skeleton = &linkage.skeleton;
    let mut angles = Vec::with_capacity(steps);
    let mut spans = Vec::with_capacity(steps);
    let mut outermost = Vec::with_capacity(steps);
    let mut xs = vec![Vec::with_capacity(steps); skeleton.len()];
    let mut areas = Vec::with_capacity(steps);
    let mut y_p2 = Vec::with_capacity(steps);
    let mut keys = vec![Vec::with_capacity(steps); loops.len()];
    mechanism
        .sweep_positions(steps, |_, angle, x| {
            angles.push(angle);
            let mut best = (f64::NEG_INFINITY, 0);
            for (j, &p) in skeleton.iter().enumerate() {
                xs[j].push(x[p.0].x);
                if x[p.0].x > best.0 {
                    best = (x[p.0].x, j);
                }
            }
            spans.push(best.0);
            outermost.push(best.1);
            areas.push(0.5 * twice_signed_area(&linkage.outline, x));
            y_p2.push(x[linkage.p2.0].y);
            for (k, &p) in loops.iter().enumerate() {
                keys[k].push(dyad_transmission_key(mechanism, p, x));
            }
        })
        .map_err(|lock| mechanism.describe_lock(&lock))?;
    // Every sample closing does not rule out a gap between samples: the drive loop's crank
    // must be able to turn fully.
    let drive = wing.drive_loop().class();
    if !drive.input_turns_fully() {
        return Err(format!(
            "the crank P0-P7 cannot turn fully: the loop P0-P7-P5-P1 is a {} four-bar",
            drive.name()
        ));
    }
    let solved = |angle: f64| pose_per_radian(mechanism, angle);

    // Span maximum: the largest refined maximum of every point that is outermost somewhere.
    let mut span_max = Extremum {
        angle: 0.0,
        value: f64::NEG_INFINITY,
    };
    let mut span_max_point = skeleton[0];
    for j in 0..skeleton.len() {
        if !outermost.contains(&j) {
            continue;
        }
        let p = skeleton[j];
        let range = periodic_range(&angles, &xs[j], |a| {
            solved(a).map(|pose| coordinate_signal(p, 0, &pose))
        });
        if range.max.value > span_max.value {
            span_max = range.max;
            span_max_point = p;
        }
    }

    // Span minimum: at every local minimum of the sampled span near the lowest, refine the
    // outermost point's x and keep it while that point stays outermost.
    let n = spans.len();
    let (lo, hi) = spans
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &s| {
            (a.min(s), b.max(s))
        });
    let near = 0.05 * (hi - lo);
    let mut span_min = Extremum {
        angle: 0.0,
        value: f64::INFINITY,
    };
    let mut span_min_point = skeleton[0];
    let mut span_min_refined = false;
    let mut position = vec![Vec2::zeros(); mechanism.point_count()];
    for k in 0..n {
        let (prev, here, next) = (spans[(k + n - 1) % n], spans[k], spans[(k + 1) % n]);
        if !(here <= prev && here <= next && here <= lo + near) {
            continue;
        }
        let p = skeleton[outermost[k]];
        let mut candidate = (
            Extremum {
                angle: angles[k],
                value: here,
            },
            p,
            false,
        );
        let refined = local_extremum(&angles, k, |a| {
            solved(a).map(|pose| coordinate_signal(p, 0, &pose))
        });
        if let Some(e) = refined.filter(|e| e.value <= here) {
            let still_outermost = mechanism.solve_positions(e.angle, &mut position).is_ok()
                && span(linkage, &position).0 <= e.value;
            if still_outermost {
                candidate = (e, p, true);
            }
        }
        if candidate.0.value < span_min.value {
            (span_min, span_min_point, span_min_refined) = candidate;
        }
    }

    // Area: refined as one smooth signal while the outline keeps its orientation.
    let orientation = areas[0].signum();
    let area_refined = areas.iter().all(|a| a.signum() == orientation && *a != 0.0);
    let (area_max, area_min) = if area_refined {
        let oriented: Vec<f64> = areas.iter().map(|a| a * orientation).collect();
        let range = periodic_range(&angles, &oriented, |a| {
            solved(a).map(|pose| {
                let s = signed_area_signal(&linkage.outline, &pose);
                Signal {
                    value: orientation * s.value,
                    rate: orientation * s.rate,
                    curvature: orientation * s.curvature,
                }
            })
        });
        (range.max, range.min)
    } else {
        let sampled = |better: fn(f64, f64) -> bool| {
            let mut best = Extremum {
                angle: angles[0],
                value: areas[0].abs(),
            };
            for (&angle, a) in angles.iter().zip(&areas) {
                if better(a.abs(), best.value) {
                    best = Extremum {
                        angle,
                        value: a.abs(),
                    };
                }
            }
            best
        };
        (sampled(|a, b| a > b), sampled(|a, b| a < b))
    };

    let y_p2 = periodic_range(&angles, &y_p2, |a| {
        solved(a).map(|pose| coordinate_signal(linkage.p2, 1, &pose))
    });
    let transmission = loop_transmissions(mechanism, &loops, &angles, &keys, solved);

    let mut shape_at = |flap_phase: f64| -> Result<WingShape, String> {
        let angle = wing.crank_angle_at_phase(flap_phase).rem_euclid(TAU);
        mechanism
            .solve_positions(angle, &mut position)
            .map_err(|e| mechanism.describe(&e, angle))?;
        Ok(WingShape {
            crank_angle: angle,
            flap_angle: wing.flap_angle(angle),
            span: span(linkage, &position).0,
            area: membrane_area(linkage, &position),
        })
    };
    let mid_downstroke = shape_at(PI)?;
    let mid_upstroke = shape_at(0.0)?;
    if !(span_min.value > 0.0 && area_min.value > 0.0) {
        return Err(format!(
            "the wing folds to a span of {:.3} mm and a membrane area of {:.3} mm2: no span or area ratio",
            span_min.value * 1e3,
            area_min.value * 1e6
        ));
    }
    Ok(BatWingAnalysis {
        span_ratio: span_max.value / span_min.value,
        span_max,
        span_min,
        span_max_point: mechanism.name(span_max_point).to_string(),
        span_min_point: mechanism.name(span_min_point).to_string(),
        span_min_refined,
        area_ratio: area_max.value / area_min.value,
        area_max,
        area_min,
        area_refined,
        y_p2,
        transmission,
        mobility: mobility(mechanism).degrees_of_freedom(),
        mid_downstroke,
        mid_upstroke,
    })
}
