//! How closely a traced point follows a wanted path (`[target_path]`): by position, the
//! distance of each target point to the closed path with the timing free, or by shape, the
//! distance between normalised elliptic Fourier descriptors ([`super::efd`]).
//!
//! Position. For each target point `q`, the distance to the continuous closed path
//! `P(theta)`, the crank angle `theta` at which it passes free: the nearest side of the
//! sampled polygon gives up to [`CANDIDATES`] starting angles (the local minima of the
//! distance along the polygon), each refined by safeguarded Newton steps on
//! `g(theta) = (P - q) . P'` with `g' = |P'|^2 + (P - q) . P''`, the linkage's analytic rates,
//! every step accepted only where the distance does not grow. The error of a point is then the
//! distance to the curve itself, not to its chords, to rounding. With `ordered`, the matched
//! crank angles, taken in the targets' order, must go round the turn once: the
//! `path_order_turns` figure counts the turns they make (1 in order), and a `path_error`
//! constraint requires 1.
//!
//! Shape. The achieved polygon's descriptors, normalised, against the target's normal forms
//! (both ends of its first major axis, and both directions of travel unless `ordered`): the
//! error is the least Euclidean norm of the difference over harmonics `1..=N`, a plain number
//! invariant to position, size, rotation and starting point.
//!
//! Independent checks, for reports only: a positional match is measured again against a
//! polyline of [`DENSE_FACTOR`] times as many samples; a shape match is measured as the RMS
//! distance (in the target's mm) after the best similarity alignment of the achieved path onto
//! the target (Procrustes: both resampled at the targets' arc-length fractions, the best
//! starting shift and direction searched, the scale and rotation in closed form).

use super::efd::{self, Descriptors};
use super::figures::Figure;
use crate::linkage::{CrankState, Mechanism, PointId, Pose, Vec2};
use crate::model::Unit;
use std::f64::consts::TAU;

/// Starting angles refined per target point, at most.
pub const CANDIDATES: usize = 3;
/// A positional match's dense check samples the path this many times as often as the cycle.
pub const DENSE_FACTOR: usize = 64;
/// A shape target's first-harmonic ellipse must be at least this far from a circle
/// ([`efd::axis_spread`], (a^2 - b^2) / (a^2 + b^2)): semi-axes of 10 and 10.1 mm are refused
/// (0.0099), 10 and 10.2 mm accepted (0.0198).
pub const TARGET_ROUNDNESS: f64 = 1e-2;
/// Samples of that polyline, at most (its check costs samples times target points).
pub const MAX_DENSE_SAMPLES: usize = 65_536;
/// Starting shifts tried by the Procrustes check, per direction.
const SHIFTS: usize = 720;

/// What a match compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MatchMode {
    /// The distance of each target point to the path, timing free.
    Position,
    /// Normalised elliptic Fourier descriptors of harmonics `1..=harmonics`.
    Shape {
        /// Harmonics compared.
        harmonics: usize,
    },
}

/// The wanted path of one traced point, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetPath {
    /// The traced point it applies to (`None`: the first).
    pub point: Option<String>,
    /// The target points, m (a closed path).
    pub points: Vec<Vec2>,
    /// Whether the points are in the order of travel.
    pub ordered: bool,
    /// What is compared.
    pub mode: MatchMode,
    /// The target's normal forms (shape only).
    forms: Vec<Descriptors>,
}

/// Why a target path cannot be matched.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TargetError {
    /// Fewer than four points.
    #[error("has {0} points: a target path needs at least 4")]
    TooFewPoints(usize),
    /// More harmonics than the points carry.
    #[error(
        "{harmonics} harmonics need at least {} target points (2 N + 1), the path has {points}",
        2 * harmonics + 1
    )]
    TooManyHarmonics {
        /// Harmonics asked for.
        harmonics: usize,
        /// Points given.
        points: usize,
    },
    /// The points enclose no length.
    #[error("the target points all coincide: the path has no length")]
    NoLength,
    /// The first harmonic is a circle.
    #[error(
        "the target's first harmonic is a circle or within 1 % of one, whose start and \
         orientation are undefined or swing with the smallest change: its shape cannot be \
         normalised (match its position instead)"
    )]
    Round,
}

impl TargetPath {
    /// A target of `points` (m).
    pub fn new(
        point: Option<String>,
        points: Vec<Vec2>,
        ordered: bool,
        mode: MatchMode,
    ) -> Result<TargetPath, TargetError> {
        if points.len() < 4 {
            return Err(TargetError::TooFewPoints(points.len()));
        }
        let mut forms = Vec::new();
        if let MatchMode::Shape { harmonics } = mode {
            if points.len() < 2 * harmonics + 1 {
                return Err(TargetError::TooManyHarmonics {
                    harmonics,
                    points: points.len(),
                });
            }
            let (d, _) = efd::descriptors(&points, harmonics).ok_or(TargetError::NoLength)?;
            // Near a circle the normal form's start and orientation swing with the smallest
            // change of the path, and the shape error with them.
            if !d
                .first()
                .is_some_and(|first| efd::axis_spread(first) >= TARGET_ROUNDNESS)
            {
                return Err(TargetError::Round);
            }
            let directions = if ordered {
                vec![d]
            } else {
                vec![d.clone(), efd::reversed(&d)]
            };
            for d in directions {
                let form = efd::normalise(&d).ok_or(TargetError::Round)?;
                forms.push(efd::other_end(&form));
                forms.push(form);
            }
        }
        Ok(TargetPath {
            point,
            points,
            ordered,
            mode,
            forms,
        })
    }

    /// The shape error of the closed polygon `path` (see the module's notes), with `scratch`
    /// for its descriptors; NaN where its first harmonic is a circle or it has no length.
    pub fn shape_error_with(&self, path: &[Vec2], scratch: &mut Descriptors) -> f64 {
        let MatchMode::Shape { harmonics } = self.mode else {
            return f64::NAN;
        };
        scratch.resize(harmonics, [0.0; 4]);
        if efd::descriptors_into(path, scratch).is_none() || !efd::normalise_in_place(scratch) {
            return f64::NAN;
        }
        self.forms
            .iter()
            .map(|f| efd::distance(f, scratch))
            .fold(f64::INFINITY, f64::min)
    }

    /// [`TargetPath::shape_error_with`], allocating its scratch.
    pub fn shape_error(&self, path: &[Vec2]) -> f64 {
        self.shape_error_with(path, &mut Vec::new())
    }
}

/// An independent measure of a match.
#[derive(Debug, Clone, PartialEq)]
pub enum Check {
    /// Distances to a polyline of `samples` samples of the path.
    DensePolyline {
        /// Samples of the dense polyline.
        samples: usize,
        /// RMS distance, m.
        rms: f64,
        /// Largest distance, m.
        max: f64,
        /// Largest difference between a point's polyline distance and its refined one, m.
        largest_difference: f64,
    },
    /// The RMS distance after the best similarity alignment onto the target.
    Procrustes {
        /// RMS distance in the target's frame, m.
        rms: f64,
        /// Largest distance, m.
        max: f64,
        /// The achieved path's scale onto the target.
        scale: f64,
        /// Its rotation onto the target, rad.
        rotation: f64,
        /// The translation after scaling and turning, m: a path point `p` lies at
        /// `scale R(rotation) p + offset` aligned.
        offset: Vec2,
    },
}

/// A traced path against its target.
#[derive(Debug, Clone, PartialEq)]
pub struct PathMatch {
    /// The traced point.
    pub point: PointId,
    /// Its name.
    pub name: String,
    /// What was compared.
    pub mode: MatchMode,
    /// Whether the targets are in the order of travel.
    pub ordered: bool,
    /// The target points, m.
    pub targets: Vec<Vec2>,
    /// Per target: the path's nearest point (position), or the aligned path's point
    /// (shape, with the Procrustes check; else empty), m.
    pub matched: Vec<Vec2>,
    /// Per target: the crank angle of its nearest point (position; else empty), rad.
    pub angles: Vec<f64>,
    /// Per target: its distance to `matched`, m.
    pub errors: Vec<f64>,
    /// Turns the matched crank angles make in the targets' order (position).
    pub turns: Option<usize>,
    /// The shape error (shape).
    pub shape_error: Option<f64>,
    /// The independent check, where asked for.
    pub check: Option<Check>,
}

impl PathMatch {
    /// RMS of the per-target errors, m (NaN without any).
    pub fn rms(&self) -> f64 {
        rms(&self.errors)
    }

    /// Largest per-target error, m, with its target's index.
    pub fn max(&self) -> (f64, usize) {
        self.errors
            .iter()
            .enumerate()
            .fold((f64::NAN, 0), |(m, k), (i, &e)| {
                if m.is_nan() || e > m {
                    (e, i)
                } else {
                    (m, k)
                }
            })
    }

    /// The match's figures: `path_error_rms` and `path_error_max` (mm) and, ordered,
    /// `path_order_turns` for a positional match; `shape_error` for a shape match.
    pub fn figures(&self) -> Vec<Figure> {
        let number = super::finite_figure;
        match self.mode {
            MatchMode::Position => {
                let (max, k) = self.max();
                let mut v = vec![
                    number(
                        "path_error_rms",
                        "target path: RMS distance of the target points to the path (timing free)",
                        Unit::Length,
                        self.rms(),
                    ),
                    number(
                        "path_error_max",
                        "target path: largest distance of a target point to the path",
                        Unit::Length,
                        max,
                    )
                    .at(self.angles.get(k).copied().unwrap_or(f64::NAN)),
                ];
                if let (true, Some(turns)) = (self.ordered, self.turns) {
                    v.push(Figure::number(
                        "path_order_turns",
                        "target path: turns the matched crank angles make in the targets' order (1: in order)",
                        Unit::Count,
                        turns as f64,
                    ));
                }
                v
            }
            MatchMode::Shape { .. } => vec![number(
                "shape_error",
                "target path: shape error (norm of the normalised Fourier descriptors' difference)",
                Unit::Ratio,
                self.shape_error.unwrap_or(f64::NAN),
            )],
        }
    }
}

fn rms(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    (v.iter().map(|e| e * e).sum::<f64>() / v.len() as f64).sqrt()
}

/// The traced point `target` applies to among `traces` (named, or the first), or `None`.
pub fn traced_point(
    mechanism: &Mechanism,
    traces: &[PointId],
    target: &TargetPath,
) -> Option<PointId> {
    match &target.point {
        None => traces.first().copied(),
        Some(name) => traces
            .iter()
            .copied()
            .find(|&p| mechanism.name(p) == name.as_str()),
    }
}

/// Match the path of `point`, sampled at crank angles `angles` as `samples` (one turn),
/// against `target`; with `check`, the independent check too.
pub fn match_path(
    mechanism: &Mechanism,
    point: PointId,
    angles: &[f64],
    samples: &[Vec2],
    target: &TargetPath,
    check: bool,
) -> PathMatch {
    let mut m = PathMatch {
        point,
        name: mechanism.name(point).to_string(),
        mode: target.mode,
        ordered: target.ordered,
        targets: target.points.clone(),
        matched: Vec::new(),
        angles: Vec::new(),
        errors: Vec::new(),
        turns: None,
        shape_error: None,
        check: None,
    };
    match target.mode {
        MatchMode::Position => {
            let mut pose = Pose::default();
            for q in &target.points {
                let (theta, p, d) = nearest(mechanism, point, angles, samples, q, &mut pose);
                m.angles.push(theta);
                m.matched.push(p);
                m.errors.push(d);
            }
            m.turns = Some(turns(&m.angles));
            if check {
                m.check = Some(dense_check(mechanism, point, samples.len(), &m));
            }
        }
        MatchMode::Shape { .. } => {
            m.shape_error = Some(target.shape_error(samples));
            if check {
                if let Some((matched, check)) = procrustes(&target.points, samples, target.ordered)
                {
                    m.errors = matched
                        .iter()
                        .zip(&target.points)
                        .map(|(a, q)| (a - q).norm())
                        .collect();
                    m.matched = matched;
                    m.check = Some(check);
                }
            }
        }
    }
    m
}

/// Turns the angles make taken in order, cyclically: the sum of each forward gap to the next,
/// in whole turns.
pub fn turns(angles: &[f64]) -> usize {
    let n = angles.len();
    if n == 0 {
        return 0;
    }
    let total: f64 = (0..n)
        .map(|j| (angles[(j + 1) % n] - angles[j]).rem_euclid(TAU))
        .sum();
    (total / TAU).round().max(0.0) as usize
}

/// Nearest point of the segment `a`-`b` to `q`: (fraction along it, squared distance).
fn on_segment(a: &Vec2, b: &Vec2, q: &Vec2) -> (f64, f64) {
    let d = b - a;
    let l2 = d.norm_squared();
    let s = if l2 > 0.0 {
        ((q - a).dot(&d) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (s, (a + d * s - q).norm_squared())
}

/// The point of the closed path nearest `q`: (crank angle, point, distance), refined on the
/// continuous path from the polygon's local minima.
fn nearest(
    mechanism: &Mechanism,
    point: PointId,
    angles: &[f64],
    samples: &[Vec2],
    q: &Vec2,
    pose: &mut Pose,
) -> (f64, Vec2, f64) {
    let n = samples.len();
    let gap = |k: usize| {
        if n == 1 {
            TAU
        } else {
            (angles[(k + 1) % n] - angles[k]).rem_euclid(TAU)
        }
    };
    let segments: Vec<(f64, f64)> = (0..n)
        .map(|k| on_segment(&samples[k], &samples[(k + 1) % n], q))
        .collect();
    let mut minima: Vec<usize> = (0..n)
        .filter(|&k| {
            let d = segments[k].1;
            d <= segments[(k + n - 1) % n].1 && d <= segments[(k + 1) % n].1
        })
        .collect();
    minima.sort_by(|&a, &b| segments[a].1.total_cmp(&segments[b].1));
    minima.truncate(CANDIDATES);
    // The polygon's chords can pass nearer a point than the curve does (inside a bend), so
    // its distances serve only where no refinement succeeds.
    let better = |best: &Option<(f64, Vec2, f64)>, c: &(f64, Vec2, f64)| {
        best.as_ref().is_none_or(|b| c.2 < b.2)
    };
    let (mut best, mut polyline) = (None, None);
    for &k in &minima {
        let (s, d2) = segments[k];
        let theta = angles[k] + s * gap(k);
        let on_chord = (
            theta,
            samples[k] + (samples[(k + 1) % n] - samples[k]) * s,
            d2.sqrt(),
        );
        if better(&polyline, &on_chord) {
            polyline = Some(on_chord);
        }
        if let Some(refined) = refine(mechanism, point, q, theta, gap(k).max(1e-9), pose) {
            if better(&best, &refined) {
                best = Some(refined);
            }
        }
    }
    best.or(polyline).map_or(
        (f64::NAN, Vec2::new(f64::NAN, f64::NAN), f64::NAN),
        |(t, p, d)| (t.rem_euclid(TAU), p, d),
    )
}

/// Safeguarded Newton steps on the squared distance from `q` to the path near `theta`, steps
/// at most `width`; `None` where the mechanism cannot be placed at `theta`.
fn refine(
    mechanism: &Mechanism,
    point: PointId,
    q: &Vec2,
    theta: f64,
    width: f64,
    pose: &mut Pose,
) -> Option<(f64, Vec2, f64)> {
    let mut at = |t: f64| -> Option<(Vec2, Vec2, Vec2)> {
        mechanism.solve(CrankState::per_radian(t), pose).ok()?;
        let i = point.0;
        Some((pose.position[i], pose.velocity[i], pose.acceleration[i]))
    };
    let (mut t, (mut p, mut v, mut a)) = (theta, at(theta)?);
    let mut d2 = (p - q).norm_squared();
    for _ in 0..50 {
        let r = p - q;
        let g = r.dot(&v);
        let h = v.norm_squared() + r.dot(&a);
        let mut step = if h > 0.0 { -g / h } else { -g.signum() * width };
        step = step.clamp(-width, width);
        if step == 0.0 || !step.is_finite() {
            break;
        }
        let mut accepted = false;
        for _ in 0..40 {
            if let Some((p1, v1, a1)) = at(t + step) {
                let d1 = (p1 - q).norm_squared();
                if d1 <= d2 {
                    (t, p, v, a, d2) = (t + step, p1, v1, a1, d1);
                    accepted = true;
                    break;
                }
            }
            step *= 0.5;
        }
        if !accepted || step.abs() < 1e-15 {
            break;
        }
    }
    Some((t, p, d2.sqrt()))
}

/// The positional match measured again on a polyline of `DENSE_FACTOR * steps` samples (at
/// most [`MAX_DENSE_SAMPLES`]).
fn dense_check(mechanism: &Mechanism, point: PointId, steps: usize, m: &PathMatch) -> Check {
    let samples = (DENSE_FACTOR * steps.max(1)).min(MAX_DENSE_SAMPLES);
    let mut position = vec![Vec2::zeros(); mechanism.point_count()];
    let path: Vec<Vec2> = (0..samples)
        .filter_map(|k| {
            let t = TAU * k as f64 / samples as f64;
            mechanism.solve_positions(t, &mut position).ok()?;
            Some(position[point.0])
        })
        .collect();
    let distances: Vec<f64> = m
        .targets
        .iter()
        .map(|q| {
            (0..path.len())
                .map(|k| on_segment(&path[k], &path[(k + 1) % path.len()], q).1)
                .fold(f64::INFINITY, f64::min)
                .sqrt()
        })
        .collect();
    let largest_difference = distances
        .iter()
        .zip(&m.errors)
        .map(|(d, e)| (d - e).abs())
        .fold(0.0, f64::max);
    Check::DensePolyline {
        samples: path.len(),
        rms: rms(&distances),
        max: distances.iter().copied().fold(0.0, f64::max),
        largest_difference,
    }
}

/// Arc-length fractions of the closed polygon's vertices, with its perimeter.
fn fractions(points: &[Vec2]) -> Option<(Vec<f64>, f64)> {
    let n = points.len();
    let mut cumulative = Vec::with_capacity(n);
    let mut t = 0.0;
    for k in 0..n {
        cumulative.push(t);
        t += (points[(k + 1) % n] - points[k]).norm();
    }
    (t > 0.0 && t.is_finite()).then(|| (cumulative.iter().map(|c| c / t).collect(), t))
}

/// The point at arc-length fraction `s` of the closed polygon (`at` its vertices' fractions).
fn at_fraction(points: &[Vec2], at: &[f64], s: f64) -> Vec2 {
    let n = points.len();
    let s = s.rem_euclid(1.0);
    let k = at.partition_point(|&f| f <= s).saturating_sub(1);
    let (from, to) = (at[k], if k + 1 < n { at[k + 1] } else { 1.0 });
    let w = if to > from {
        (s - from) / (to - from)
    } else {
        0.0
    };
    points[k] + (points[(k + 1) % n] - points[k]) * w
}

/// The best similarity alignment of `path` onto `targets`: the path resampled at the targets'
/// arc-length fractions from a starting shift (and, unordered, in either direction), scaled
/// and turned onto them by complex least squares. The aligned points and the check.
pub fn procrustes(targets: &[Vec2], path: &[Vec2], ordered: bool) -> Option<(Vec<Vec2>, Check)> {
    let (s_target, _) = fractions(targets)?;
    let (s_path, _) = fractions(path)?;
    let m = targets.len() as f64;
    let centre = targets.iter().fold(Vec2::zeros(), |a, b| a + b) / m;
    let z: Vec<Vec2> = targets.iter().map(|t| t - centre).collect();
    // The residual of aligning the resampled path: (sum of squares, aligned points, scale, turn).
    let fit = |shift: f64, sign: f64| {
        let w: Vec<Vec2> = s_target
            .iter()
            .map(|s| at_fraction(path, &s_path, shift + sign * s))
            .collect();
        let mean = w.iter().fold(Vec2::zeros(), |a, b| a + b) / m;
        let w: Vec<Vec2> = w.iter().map(|v| v - mean).collect();
        let ww: f64 = w.iter().map(|v| v.norm_squared()).sum();
        if ww <= 0.0 {
            return None;
        }
        // Complex s = sum conj(w) z / sum |w|^2.
        let (re, im) = w.iter().zip(&z).fold((0.0, 0.0), |(re, im), (w, z)| {
            (re + w.x * z.x + w.y * z.y, im + w.x * z.y - w.y * z.x)
        });
        let (sr, si) = (re / ww, im / ww);
        let aligned: Vec<Vec2> = w
            .iter()
            .map(|w| Vec2::new(sr * w.x - si * w.y, si * w.x + sr * w.y) + centre)
            .collect();
        // Summed directly: zz - |sum conj(w) z|^2 / ww cancels to rounding near a fit.
        let ss: f64 = aligned
            .iter()
            .zip(targets)
            .map(|(a, q)| (a - q).norm_squared())
            .sum();
        // aligned = s (p - mean) + centre = s p + (centre - s mean).
        let offset = centre - Vec2::new(sr * mean.x - si * mean.y, si * mean.x + sr * mean.y);
        Some((ss, aligned, sr.hypot(si), si.atan2(sr), offset))
    };
    let signs: &[f64] = if ordered { &[1.0] } else { &[1.0, -1.0] };
    let mut best: Option<(f64, f64, f64)> = None;
    for &sign in signs {
        for k in 0..SHIFTS {
            let shift = k as f64 / SHIFTS as f64;
            if let Some((ss, ..)) = fit(shift, sign) {
                if best.is_none_or(|b| ss < b.0) {
                    best = Some((ss, shift, sign));
                }
            }
        }
    }
    let (_, mut shift, sign) = best?;
    // Golden section on the shift within a step either side.
    let h = 1.0 / SHIFTS as f64;
    let cost = |s: f64| fit(s, sign).map_or(f64::INFINITY, |f| f.0);
    let (mut lo, mut hi) = (shift - h, shift + h);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut f1, mut f2) = (cost(x1), cost(x2));
    for _ in 0..60 {
        if f1 <= f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - g * (hi - lo);
            f1 = cost(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + g * (hi - lo);
            f2 = cost(x2);
        }
    }
    if f1.min(f2) < cost(shift) {
        shift = if f1 <= f2 { x1 } else { x2 };
    }
    let (_, aligned, scale, rotation, offset) = fit(shift, sign)?;
    let errors: Vec<f64> = aligned
        .iter()
        .zip(targets)
        .map(|(a, q)| (a - q).norm())
        .collect();
    let check = Check::Procrustes {
        rms: rms(&errors),
        max: errors.iter().copied().fold(0.0, f64::max),
        scale,
        rotation,
        offset,
    };
    Some((aligned, check))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An ellipse 0.5 % from a circle is refused as a shape target, one 3 % from it is not:
    /// by hand, (a^2 - b^2) / (a^2 + b^2) is 0.0050 for 10.05 and 10 mm, 0.0296 for 10.3 and
    /// 10 mm, either side of the 1 % bound.
    #[test]
    fn a_shape_target_near_a_circle_is_refused() {
        let ellipse = |a: f64| -> Vec<Vec2> {
            (0..72)
                .map(|k| {
                    let t = TAU * k as f64 / 72.0;
                    Vec2::new(a * t.cos(), 10.0 * t.sin())
                })
                .collect()
        };
        let shape = MatchMode::Shape { harmonics: 8 };
        let near = TargetPath::new(None, ellipse(10.05), true, shape);
        assert!(matches!(near, Err(TargetError::Round)), "{near:?}");
        assert!(TargetPath::new(None, ellipse(10.3), true, shape).is_ok());
    }

    #[test]
    fn turns_count_the_order() {
        assert_eq!(turns(&[0.1, 1.0, 2.0, 4.0]), 1);
        assert_eq!(turns(&[0.1, 4.0, 2.0, 1.0]), 3);
        assert_eq!(turns(&[6.0, 0.5, 1.0, 3.0]), 1);
    }

    /// Procrustes of a path onto a turned, scaled, shifted copy of itself leaves nothing.
    #[test]
    fn procrustes_undoes_a_similarity() {
        let path: Vec<Vec2> = (0..90)
            .map(|k| {
                let t = TAU * k as f64 / 90.0;
                Vec2::new(3.0 * t.cos(), t.sin() + 0.2 * (2.0 * t).cos())
            })
            .collect();
        let (s, c) = 0.4f64.sin_cos();
        let mut targets: Vec<Vec2> = path
            .iter()
            .map(|p| Vec2::new(1.0 + 2.0 * (c * p.x - s * p.y), 2.0 * (s * p.x + c * p.y)))
            .collect();
        targets.rotate_left(4);
        let (_, check) = procrustes(&targets, &path, true).unwrap();
        let Check::Procrustes { rms, scale, .. } = check else {
            panic!()
        };
        assert!(rms < 1e-9, "{rms}");
        assert!((scale - 2.0).abs() < 1e-6, "{scale}");
    }
}
