//! Function generation by Freudenstein's equation: a four-bar whose rocker angle follows a
//! prescribed function of its crank angle at precision pairs, fitted by bounded least squares.
//!
//! Convention: ground pivots O2 at the origin and O4 at `(d, 0)`; the crank O2 -> A (length
//! `a`) at angle `phi` and the rocker O4 -> B (length `c`) at angle `psi`, both measured
//! counter-clockwise from the ground line O2 -> O4; the coupler A -> B has length `b`. Then
//! `|B - A|^2 = b^2` with `A = a (cos phi, sin phi)` and `B = (d + c cos psi, c sin psi)`
//! expands to
//!
//! ```text
//! 2 a c cos(phi - psi) = a^2 - b^2 + c^2 + d^2 + 2 d c cos psi - 2 d a cos phi,
//! K1 cos psi - K2 cos phi + K3 = cos(phi - psi),
//! K1 = d / a,  K2 = d / c,  K3 = (a^2 - b^2 + c^2 + d^2) / (2 a c),
//! ```
//!
//! linear in the K's. Over any number of pairs (at least three) the K's minimise the sum of
//! squared equation residuals within box bounds (which keep the lengths positive and in a
//! range), a convex quadratic program solved with clarabel; the solver's active set is then
//! polished by an exact least-squares solve on the free coefficients when the KKT conditions
//! confirm it. For a ground length `d` the lengths are `a = d / K1`, `c = d / K2`,
//! `b^2 = a^2 + c^2 + d^2 - 2 a c K3`. The structural error is the synthesised linkage's
//! actual rocker angle, from the project's solver on the circuit that matches the first pair,
//! minus the desired function.

use crate::convex::{Inequalities, Program, Refused};
use crate::linkage::fourbar::{Circuit, FourBar, FourBarMechanism};
use crate::linkage::{angle_of, Vec2};
use clarabel::solver::SolverStatus;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use std::f64::consts::{PI, TAU};
use thiserror::Error;

/// An input crank angle and the output rocker angle wanted there, radians, both from the
/// ground line O2 -> O4.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrecisionPoint {
    /// Crank angle `phi`, radians.
    pub input: f64,
    /// Rocker angle `psi` wanted at `phi`, radians.
    pub output: f64,
}

/// A closed interval; either end may be infinite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
}

impl Interval {
    /// The whole real line.
    pub const ALL: Interval = Interval {
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
    };

    /// The interval from `min` to `max`.
    pub fn new(min: f64, max: f64) -> Self {
        Interval { min, max }
    }
}

/// Box bounds on the Freudenstein coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoefficientBounds {
    /// Bounds on `K1 = d / a`.
    pub k1: Interval,
    /// Bounds on `K2 = d / c`.
    pub k2: Interval,
    /// Bounds on `K3 = (a^2 - b^2 + c^2 + d^2) / (2 a c)`.
    pub k3: Interval,
}

impl CoefficientBounds {
    /// No bound on any coefficient.
    pub const UNBOUNDED: CoefficientBounds = CoefficientBounds {
        k1: Interval::ALL,
        k2: Interval::ALL,
        k3: Interval::ALL,
    };

    /// Bounds that keep the crank and rocker lengths in the given ranges (positive, metres)
    /// for ground length `ground`: `K1 = d / a` in `[d / a_max, d / a_min]`, likewise `K2`
    /// from the rocker; `K3` as given.
    pub fn from_lengths(ground: f64, crank: Interval, rocker: Interval, k3: Interval) -> Self {
        let reciprocal = |r: Interval| Interval::new(ground / r.max, ground / r.min);
        CoefficientBounds {
            k1: reciprocal(crank),
            k2: reciprocal(rocker),
            k3,
        }
    }

    fn as_array(&self) -> [Interval; 3] {
        [self.k1, self.k2, self.k3]
    }
}

/// Why a function generator cannot be synthesised.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SynthesisError {
    /// Fewer than three precision points.
    #[error("at least three precision points are needed, got {0}")]
    TooFewPoints(usize),
    /// The precision point of the index given is not finite.
    #[error("precision point {0} is not finite")]
    NotFinite(usize),
    /// A coefficient's bounds are empty or not numbers.
    #[error("bounds on {coefficient}: [{min}, {max}] is empty or not a number")]
    InvalidBounds {
        /// The coefficient: K1, K2 or K3.
        coefficient: &'static str,
        /// The lower bound given.
        min: f64,
        /// The upper bound given.
        max: f64,
    },
    /// The solver did not solve the least-squares program; its status.
    #[error("Freudenstein least-squares program not solved (solver status {0})")]
    Solver(SolverStatus),
    /// The solver refused the program's settings or data.
    #[error("Freudenstein least-squares program could not be set up: {0}")]
    Setup(#[from] Refused),
    /// The ground length, m, is not positive and finite.
    #[error("ground length {0} m must be positive and finite")]
    InvalidGround(f64),
    /// A coefficient gives no positive, finite crank or rocker length.
    #[error("{coefficient} = {value} gives no positive {link} length (it must be > 0)")]
    NonPositiveLength {
        /// The coefficient: K1 or K2.
        coefficient: &'static str,
        /// The link whose length it gives: the crank or the rocker.
        link: &'static str,
        /// The coefficient's value.
        value: f64,
    },
    /// The coefficients give a coupler length squared, m^2, that is not positive and finite.
    #[error("the coefficients give a coupler length squared of {0} m^2: no such four-bar")]
    ImaginaryCoupler(f64),
    /// The synthesised four-bar is not a valid linkage.
    #[error("the synthesised four-bar is not a valid linkage: {0}")]
    Linkage(#[from] crate::linkage::DefinitionError),
    /// The four-bar assembles on neither circuit at the first precision point's crank angle
    /// (rad).
    #[error("the synthesised four-bar cannot be assembled at the first precision point (crank angle {0} rad)")]
    NotAssembled(f64),
    /// The structural-error range is not finite or has fewer than two samples.
    #[error("structural error needs a finite input range and at least two samples")]
    InvalidRange,
}

const NAMES: [&str; 3] = ["K1", "K2", "K3"];

/// The fitted coefficients.
#[derive(Debug, Clone, PartialEq)]
pub struct FreudensteinFit {
    /// K1, K2, K3.
    pub k: [f64; 3],
    /// `K1 cos psi - K2 cos phi + K3 - cos(phi - psi)` at each precision point.
    pub residuals: Vec<f64>,
    /// Which coefficients sit on a bound (lower or upper).
    pub active: [bool; 3],
    /// The solver's status: `Solved` or `AlmostSolved`.
    pub status: SolverStatus,
}

impl FreudensteinFit {
    /// Sum of squared residuals.
    pub fn residual_norm_squared(&self) -> f64 {
        self.residuals.iter().map(|r| r * r).sum()
    }
}

/// Link lengths of a four-bar, metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lengths {
    /// Crank O2 -> A, `a`.
    pub crank: f64,
    /// Coupler A -> B, `b`.
    pub coupler: f64,
    /// Rocker O4 -> B, `c`.
    pub rocker: f64,
    /// Ground O2 -> O4, `d`.
    pub ground: f64,
}

impl Lengths {
    /// The lengths of the four-bar with coefficients `k` and ground length `ground`.
    pub fn from_coefficients(k: [f64; 3], ground: f64) -> Result<Lengths, SynthesisError> {
        if !(ground.is_finite() && ground > 0.0) {
            return Err(SynthesisError::InvalidGround(ground));
        }
        for (i, link) in [(0, "crank"), (1, "rocker")] {
            if !(k[i] > 0.0 && k[i].is_finite()) {
                return Err(SynthesisError::NonPositiveLength {
                    coefficient: NAMES[i],
                    link,
                    value: k[i],
                });
            }
        }
        let (a, c, d) = (ground / k[0], ground / k[1], ground);
        let squared = a * a + c * c + d * d - 2.0 * a * c * k[2];
        if !(squared > 0.0 && squared.is_finite()) {
            return Err(SynthesisError::ImaginaryCoupler(squared));
        }
        Ok(Lengths {
            crank: a,
            coupler: squared.sqrt(),
            rocker: c,
            ground: d,
        })
    }

    /// Freudenstein's coefficients of these lengths.
    pub fn coefficients(&self) -> [f64; 3] {
        let (a, b, c, d) = (self.crank, self.coupler, self.rocker, self.ground);
        [
            d / a,
            d / c,
            (a * a - b * b + c * c + d * d) / (2.0 * a * c),
        ]
    }
}

/// One row of the linear system: `[cos psi, -cos phi, 1] . K = cos(phi - psi)`.
fn row(p: &PrecisionPoint) -> ([f64; 3], f64) {
    (
        [p.output.cos(), -p.input.cos(), 1.0],
        (p.input - p.output).cos(),
    )
}

/// Least-squares Freudenstein coefficients for `points` within `bounds`.
pub fn fit(
    points: &[PrecisionPoint],
    bounds: &CoefficientBounds,
) -> Result<FreudensteinFit, SynthesisError> {
    if points.len() < 3 {
        return Err(SynthesisError::TooFewPoints(points.len()));
    }
    if let Some(i) = points
        .iter()
        .position(|p| !p.input.is_finite() || !p.output.is_finite())
    {
        return Err(SynthesisError::NotFinite(i));
    }
    let box_ = bounds.as_array();
    for (i, b) in box_.iter().enumerate() {
        if b.min.is_nan()
            || b.max.is_nan()
            || b.min > b.max
            || b.min == f64::INFINITY
            || b.max == f64::NEG_INFINITY
        {
            return Err(SynthesisError::InvalidBounds {
                coefficient: NAMES[i],
                min: b.min,
                max: b.max,
            });
        }
    }
    let n = points.len();
    let mut m = DMatrix::zeros(n, 3);
    let mut y = DVector::zeros(n);
    for (i, p) in points.iter().enumerate() {
        let (r, rhs) = row(p);
        for j in 0..3 {
            m[(i, j)] = r[j];
        }
        y[i] = rhs;
    }
    // minimise |M K - y|^2 / 2 = K'(M'M)K / 2 - (M'y)'K + const.
    let normal = m.transpose() * &m;
    let linear = m.transpose() * &y;
    let mut quadratic = Vec::new();
    for c in 0..3 {
        for r in 0..=c {
            quadratic.push((r, c, normal[(r, c)]));
        }
    }
    let mut constraints = Inequalities::default();
    for (j, bound) in box_.iter().enumerate() {
        if bound.max.is_finite() {
            constraints.push(&[(j, 1.0)], bound.max);
        }
        if bound.min.is_finite() {
            constraints.push(&[(j, -1.0)], -bound.min);
        }
    }
    let solution = Program {
        variables: 3,
        quadratic,
        linear: linear.iter().map(|v| -v).collect(),
        constraints,
        kkt_ratio_tolerance: None,
    }
    .solve()?;
    let status = solution.status;
    if !solution.solved() {
        return Err(SynthesisError::Solver(status));
    }
    let x = Vector3::from_column_slice(&solution.x);
    let (k, active) = polish(&m, &y, &box_, x).unwrap_or_else(|| {
        let clipped = Vector3::from_fn(|j, _| x[j].clamp(box_[j].min, box_[j].max));
        (clipped, [false; 3])
    });
    let residuals = (&m * DVector::from_column_slice(k.as_slice()) - &y)
        .iter()
        .copied()
        .collect();
    Ok(FreudensteinFit {
        k: [k[0], k[1], k[2]],
        residuals,
        active,
        status,
    })
}

/// The exact minimiser for the active set the interior-point solution points to: bound
/// coefficients fixed, the others by least squares. `None` unless the result is feasible and
/// the gradient pushes every bound coefficient outward (KKT).
fn polish(
    m: &DMatrix<f64>,
    y: &DVector<f64>,
    bounds: &[Interval; 3],
    x: Vector3<f64>,
) -> Option<(Vector3<f64>, [bool; 3])> {
    let near =
        |v: f64, bound: f64| bound.is_finite() && (v - bound).abs() <= 1e-6 * (1.0 + bound.abs());
    let mut fixed = [None; 3];
    for j in 0..3 {
        if near(x[j], bounds[j].max) {
            fixed[j] = Some(bounds[j].max);
        } else if near(x[j], bounds[j].min) {
            fixed[j] = Some(bounds[j].min);
        }
    }
    let free: Vec<usize> = (0..3).filter(|&j| fixed[j].is_none()).collect();
    let mut k = Vector3::from_fn(|j, _| fixed[j].unwrap_or(0.0));
    let rhs = y - m * DVector::from_column_slice(k.as_slice());
    if !free.is_empty() {
        let reduced = DMatrix::from_fn(m.nrows(), free.len(), |r, c| m[(r, free[c])]);
        let solution = reduced.svd(true, true).solve(&rhs, 1e-14).ok()?;
        for (c, &j) in free.iter().enumerate() {
            k[j] = solution[c];
        }
    }
    let residual = m * DVector::from_column_slice(k.as_slice()) - y;
    let gradient = m.transpose() * &residual;
    let scale = 1e-9 * (m.norm() * (y.norm() + m.norm() * k.norm())).max(1e-300);
    for j in 0..3 {
        match fixed[j] {
            Some(_) if bounds[j].min == bounds[j].max => {}
            Some(v) if v == bounds[j].max && gradient[j] > scale => return None,
            Some(v) if v == bounds[j].min && gradient[j] < -scale => return None,
            None if k[j] < bounds[j].min || k[j] > bounds[j].max => return None,
            _ => {}
        }
    }
    Some((k, fixed.map(|f| f.is_some())))
}

/// A synthesised function generator.
#[derive(Debug, Clone, PartialEq)]
pub struct Synthesis {
    /// The fitted coefficients.
    pub fit: FreudensteinFit,
    /// The link lengths for the ground length given.
    pub lengths: Lengths,
    /// The assembly circuit on which the rocker angle at the first precision point is nearest
    /// the one wanted.
    pub circuit: Circuit,
}

/// One sample of the structural error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StructuralErrorSample {
    /// Crank angle, radians.
    pub input: f64,
    /// The desired rocker angle, radians.
    pub desired: f64,
    /// The linkage's rocker angle (within half a turn of the desired one), `None` where it
    /// cannot be assembled.
    pub actual: Option<f64>,
}

impl StructuralErrorSample {
    /// Actual minus desired rocker angle, radians.
    pub fn error(&self) -> Option<f64> {
        self.actual.map(|a| a - self.desired)
    }
}

/// `angle` shifted by whole turns into [reference - pi, reference + pi).
fn near_angle(angle: f64, reference: f64) -> f64 {
    let d = angle - reference;
    reference + d - TAU * ((d + PI) / TAU).floor()
}

/// Fit the coefficients, size the linkage for ground length `ground` and pick its circuit.
pub fn synthesize(
    points: &[PrecisionPoint],
    bounds: &CoefficientBounds,
    ground: f64,
) -> Result<Synthesis, SynthesisError> {
    let fit = fit(points, bounds)?;
    let lengths = Lengths::from_coefficients(fit.k, ground)?;
    let first = points[0];
    let mut best: Option<(f64, Circuit)> = None;
    for circuit in [Circuit::Open, Circuit::Crossed] {
        let candidate = Synthesis {
            fit: fit.clone(),
            lengths,
            circuit,
        };
        if let Some(psi) = candidate.output_angle(&candidate.linkage()?, first.input) {
            let miss = (near_angle(psi, first.output) - first.output).abs();
            if best.is_none_or(|(m, _)| miss < m) {
                best = Some((miss, circuit));
            }
        }
    }
    let (_, circuit) = best.ok_or(SynthesisError::NotAssembled(first.input))?;
    Ok(Synthesis {
        fit,
        lengths,
        circuit,
    })
}

impl Synthesis {
    /// The four-bar, ground line along +x from O2 (crank angle measured from it).
    pub fn four_bar(&self) -> FourBar {
        let l = &self.lengths;
        FourBar::new(l.crank, l.coupler, l.rocker, l.ground, 0.0, self.circuit)
    }

    fn linkage(&self) -> Result<FourBarMechanism, SynthesisError> {
        Ok(self.four_bar().mechanism()?)
    }

    /// Rocker angle O4 -> B at crank angle `input`, radians in (-pi, pi].
    fn output_angle(&self, linkage: &FourBarMechanism, input: f64) -> Option<f64> {
        let mut position = vec![Vec2::zeros(); linkage.mechanism.point_count()];
        linkage
            .mechanism
            .solve_positions(input, &mut position)
            .ok()?;
        Some(angle_of(&(position[linkage.b.0] - position[linkage.o4.0])))
    }

    /// The actual rocker angle against `desired` at `samples` equally spaced crank angles
    /// from `start` to `end` (both included).
    pub fn structural_error(
        &self,
        desired: impl Fn(f64) -> f64,
        start: f64,
        end: f64,
        samples: usize,
    ) -> Result<Vec<StructuralErrorSample>, SynthesisError> {
        if samples < 2 || !start.is_finite() || !end.is_finite() {
            return Err(SynthesisError::InvalidRange);
        }
        let linkage = self.linkage()?;
        Ok((0..samples)
            .map(|i| {
                let input = start + (end - start) * i as f64 / (samples - 1) as f64;
                let want = desired(input);
                StructuralErrorSample {
                    input,
                    desired: want,
                    actual: self
                        .output_angle(&linkage, input)
                        .map(|psi| near_angle(psi, want)),
                }
            })
            .collect())
    }

    /// The actual rocker angle against the wanted one at each precision point.
    pub fn at_points(
        &self,
        points: &[PrecisionPoint],
    ) -> Result<Vec<StructuralErrorSample>, SynthesisError> {
        let linkage = self.linkage()?;
        Ok(points
            .iter()
            .map(|p| StructuralErrorSample {
                input: p.input,
                desired: p.output,
                actual: self
                    .output_angle(&linkage, p.input)
                    .map(|psi| near_angle(psi, p.output)),
            })
            .collect())
    }
}

/// Chebyshev spacing of `count` precision points over `[start, end]`:
/// `x_j = (start + end) / 2 - (end - start) / 2 cos((2 j - 1) pi / (2 count))`, j = 1..count.
pub fn chebyshev_spacing(start: f64, end: f64, count: usize) -> Vec<f64> {
    (1..=count)
        .map(|j| {
            let angle = (2 * j - 1) as f64 * PI / (2 * count) as f64;
            0.5 * (start + end) - 0.5 * (end - start) * angle.cos()
        })
        .collect()
}

/// The 3 x 3 system of three precision points, solved directly (`None` if singular).
pub fn interpolate_three(points: &[PrecisionPoint; 3]) -> Option<[f64; 3]> {
    let rows = points.map(|p| row(&p));
    let a = Matrix3::from_fn(|r, c| rows[r].0[c]);
    let b = Vector3::from_fn(|r, _| rows[r].1);
    a.lu().solve(&b).map(|k| [k[0], k[1], k[2]])
}

#[cfg(test)]
mod tests;
