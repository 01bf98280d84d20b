//! A torsion spring at each wing root, sized by linear programming. The spring adds the moment
//! `-k (theta - theta0)` on every wing that turns about an axis fixed to the body (one spring
//! design serves every wing: mirrored sides measure their flap angles alike; the outer panel
//! of a folding wing, hinged to the inner one, has no spring of its own), so with `m = k theta0` the crank torque is affine in
//! `(k, m)`:
//!
//! ```text
//! tau_k(k, m) = tau0_k + sum_w (k theta_w,k - m) (d theta_w / d phi)_k
//! ```
//!
//! The bounds `k_min <= k <= k_max` and `theta0_min <= theta0 <= theta0_max` become linear in
//! `(k, m)` because `k >= 0`: `k theta0_min <= m <= k theta0_max`. Two objectives, each a
//! linear program solved with clarabel: the peak |tau| (epigraph `-t <= tau_k <= t`) and the
//! mean positive crank power `(1/N) sum s_k`, `s_k >= tau_k omega`, `s_k >= 0`.

use super::{CrankLoads, WingDrive};
use crate::convex::{Inequalities, Program, Refused};
use clarabel::solver::SolverStatus;
use thiserror::Error;

/// Bounds on the spring: stiffness `k`, N m/rad, and rest angle `theta0`, radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringBounds {
    /// Least stiffness `k_min`, N m/rad: finite and zero or more.
    pub stiffness_min: f64,
    /// May be `f64::INFINITY`.
    pub stiffness_max: f64,
    /// Least rest angle `theta0_min`, radians.
    pub rest_angle_min: f64,
    /// Greatest rest angle `theta0_max`, radians.
    pub rest_angle_max: f64,
}

/// What the spring is sized to minimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpringObjective {
    /// The largest |crank torque| over the turn, N m.
    PeakTorque,
    /// The mean of max(crank power, 0) over the turn, W (no storage at the drive).
    MeanPositivePower,
}

/// The best spring within the bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringDesign {
    /// What the spring was sized to minimise.
    pub objective: SpringObjective,
    /// N m/rad.
    pub stiffness: f64,
    /// Radians. Where the stiffness is zero every rest angle is optimal; the middle of the
    /// interval is reported.
    pub rest_angle: f64,
    /// The objective of this spring, recomputed from its torque curve (N m or W).
    pub value: f64,
    /// Crank torque with the spring, N m, at each sample.
    pub torque: Vec<f64>,
    /// The solver's status: `Solved` or `AlmostSolved`.
    pub status: SolverStatus,
}

/// Why a spring cannot be sized.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SpringError {
    /// The bounds are not numbers, or admit no spring.
    #[error("spring bounds are infeasible: {reason} (stiffness {} to {} N m/rad, rest angle {} to {} rad)",
        .bounds.stiffness_min, .bounds.stiffness_max, .bounds.rest_angle_min, .bounds.rest_angle_max)]
    InvalidBounds {
        /// What is wrong with them.
        reason: &'static str,
        /// The bounds given.
        bounds: SpringBounds,
    },
    /// A wing's flap angle or velocity ratio has a different number of samples from the crank
    /// loads.
    #[error("wing {wing}: {field} has {found} samples, the crank loads have {expected}")]
    LengthMismatch {
        /// Index of the wing.
        wing: usize,
        /// The field.
        field: &'static str,
        /// Its number of samples.
        found: usize,
        /// The crank loads' number of samples.
        expected: usize,
    },
    /// A wing's flap angle or velocity ratio is not finite at a sample.
    #[error("wing {wing}: {field} is not finite at sample {index}")]
    NotFinite {
        /// Index of the wing.
        wing: usize,
        /// The field.
        field: &'static str,
        /// The sample.
        index: usize,
    },
    /// The crank torque without a spring is not finite at the sample given.
    #[error("the crank torque without a spring is not finite at sample {0}")]
    BaseNotFinite(usize),
    /// No wing turns about an axis fixed to the body, so none carries a spring.
    #[error("no wings: a spring needs at least one wing turning about an axis fixed to the body")]
    NoWings,
    /// The solver did not solve the program.
    #[error("spring program not solved (solver status {status}) for stiffness {} to {} N m/rad, rest angle {} to {} rad",
        .bounds.stiffness_min, .bounds.stiffness_max, .bounds.rest_angle_min, .bounds.rest_angle_max)]
    Solver {
        /// The solver's status.
        status: SolverStatus,
        /// The bounds given.
        bounds: SpringBounds,
    },
    /// The solver refused the program's settings or data.
    #[error("spring program could not be set up: {0}")]
    Setup(#[from] Refused),
}

impl SpringBounds {
    fn check(&self) -> Result<(), SpringError> {
        let reason = if self.stiffness_min.is_nan()
            || self.stiffness_max.is_nan()
            || !self.rest_angle_min.is_finite()
            || !self.rest_angle_max.is_finite()
        {
            Some("bounds must be numbers, the rest angles finite")
        } else if !self.stiffness_min.is_finite() || self.stiffness_min < 0.0 {
            Some("the least stiffness must be finite and >= 0")
        } else if self.stiffness_min > self.stiffness_max {
            Some("the least stiffness exceeds the greatest")
        } else if self.rest_angle_min > self.rest_angle_max {
            Some("the rest-angle interval is empty")
        } else {
            None
        };
        match reason {
            Some(reason) => Err(SpringError::InvalidBounds {
                reason,
                bounds: *self,
            }),
            None => Ok(()),
        }
    }
}

/// The spring's torque coefficients at each sample: `tau_k = tau0_k + k s_k - m r_k` with
/// `s_k = sum_w theta r` and `r_k = sum_w ratio`.
struct Coefficients {
    base: Vec<f64>,
    stiffness: Vec<f64>,
    moment: Vec<f64>,
}

fn coefficients(wings: &[WingDrive], base: &CrankLoads) -> Result<Coefficients, SpringError> {
    let steps = base.steps();
    if wings.iter().all(|w| w.root.is_some()) {
        return Err(SpringError::NoWings);
    }
    if let Some(k) = base.total.iter().position(|t| !t.is_finite()) {
        return Err(SpringError::BaseNotFinite(k));
    }
    let mut stiffness = vec![0.0; steps];
    let mut moment = vec![0.0; steps];
    for (w, wing) in wings.iter().enumerate() {
        if wing.root.is_some() {
            continue;
        }
        for (field, values) in [("angle", &wing.angle), ("ratio", &wing.ratio)] {
            if values.len() != steps {
                return Err(SpringError::LengthMismatch {
                    wing: w,
                    field,
                    found: values.len(),
                    expected: steps,
                });
            }
            if let Some(index) = values.iter().position(|v| !v.is_finite()) {
                return Err(SpringError::NotFinite {
                    wing: w,
                    field,
                    index,
                });
            }
        }
        for k in 0..steps {
            stiffness[k] += wing.angle[k] * wing.ratio[k];
            moment[k] += wing.ratio[k];
        }
    }
    Ok(Coefficients {
        base: base.total.clone(),
        stiffness,
        moment,
    })
}

const STIFFNESS: usize = 0;
const MOMENT: usize = 1;

/// Solve the program over x = (k, m, t) or (k, m, s_0 .. s_N-1) without checking the bounds
/// first: the solver's verdict on them is returned as it is. Returns (k, m, status).
fn solve_program(
    c: &Coefficients,
    crank_speed: f64,
    bounds: &SpringBounds,
    objective: SpringObjective,
) -> Result<(f64, f64, SolverStatus), SpringError> {
    let steps = c.base.len();
    let mut rows = Inequalities::default();
    let mut q = vec![0.0, 0.0];
    match objective {
        SpringObjective::PeakTorque => {
            let t = 2;
            q.push(1.0);
            for k in 0..steps {
                let (s, r, b) = (c.stiffness[k], c.moment[k], c.base[k]);
                // tau_k <= t and -tau_k <= t.
                rows.push(&[(STIFFNESS, s), (MOMENT, -r), (t, -1.0)], -b);
                rows.push(&[(STIFFNESS, -s), (MOMENT, r), (t, -1.0)], b);
            }
        }
        SpringObjective::MeanPositivePower => {
            let w = crank_speed;
            for k in 0..steps {
                let s_k = 2 + k;
                q.push(1.0 / steps as f64);
                let (s, r, b) = (c.stiffness[k], c.moment[k], c.base[k]);
                // omega tau_k <= s_k and 0 <= s_k.
                rows.push(&[(STIFFNESS, w * s), (MOMENT, -w * r), (s_k, -1.0)], -w * b);
                rows.push(&[(s_k, -1.0)], 0.0);
            }
        }
    }
    rows.push(&[(STIFFNESS, -1.0)], -bounds.stiffness_min);
    if bounds.stiffness_max.is_finite() {
        rows.push(&[(STIFFNESS, 1.0)], bounds.stiffness_max);
    }
    // k theta0_min <= m <= k theta0_max.
    rows.push(&[(STIFFNESS, bounds.rest_angle_min), (MOMENT, -1.0)], 0.0);
    rows.push(&[(STIFFNESS, -bounds.rest_angle_max), (MOMENT, 1.0)], 0.0);
    let solution = Program {
        variables: q.len(),
        quadratic: Vec::new(),
        linear: q,
        constraints: rows,
        kkt_ratio_tolerance: Some(1e-10),
    }
    .solve()?;
    if !solution.solved() {
        return Err(SpringError::Solver {
            status: solution.status,
            bounds: *bounds,
        });
    }
    Ok((solution.x[STIFFNESS], solution.x[MOMENT], solution.status))
}

/// The solver's verdict on the bounds alone, for a cycle that needs no torque: `Solved` when
/// some spring meets them, `PrimalInfeasible` when none does. The bounds are not checked
/// first, so that a file's bounds can be judged by the same program that sizes the spring.
pub fn bounds_status(bounds: &SpringBounds) -> Result<SolverStatus, SpringError> {
    let idle = Coefficients {
        base: vec![0.0],
        stiffness: vec![0.0],
        moment: vec![0.0],
    };
    match solve_program(&idle, 1.0, bounds, SpringObjective::PeakTorque) {
        Ok((_, _, status)) | Err(SpringError::Solver { status, .. }) => Ok(status),
        Err(e) => Err(e),
    }
}

/// Crank torque with a spring of stiffness `k` and rest angle `rest_angle`.
fn sprung_torque(c: &Coefficients, k: f64, rest_angle: f64) -> Vec<f64> {
    (0..c.base.len())
        .map(|i| c.base[i] + k * (c.stiffness[i] - rest_angle * c.moment[i]))
        .collect()
}

/// The spring within `bounds` that minimises `objective` for the crank loads `base` (the
/// torque without a spring, whichever terms it includes) of the linkage driving `wings`.
pub fn size_spring(
    wings: &[WingDrive],
    base: &CrankLoads,
    bounds: &SpringBounds,
    objective: SpringObjective,
) -> Result<SpringDesign, SpringError> {
    bounds.check()?;
    let c = coefficients(wings, base)?;
    let (k, m, status) = solve_program(&c, base.crank_speed, bounds, objective)?;
    // The interior-point solution meets the bounds to the solver's tolerance; report a spring
    // that meets them exactly, and its own objective.
    let stiffness = k.clamp(bounds.stiffness_min, bounds.stiffness_max);
    let rest_angle = if stiffness > 0.0 {
        (m / stiffness).clamp(bounds.rest_angle_min, bounds.rest_angle_max)
    } else {
        0.5 * (bounds.rest_angle_min + bounds.rest_angle_max)
    };
    let torque = sprung_torque(&c, stiffness, rest_angle);
    let sprung = CrankLoads {
        total: torque.clone(),
        ..base.clone()
    };
    let value = match objective {
        SpringObjective::PeakTorque => sprung.peak_torque(),
        SpringObjective::MeanPositivePower => sprung.mean_positive_power(),
    };
    Ok(SpringDesign {
        objective,
        stiffness,
        rest_angle,
        value,
        torque,
        status,
    })
}

#[cfg(test)]
mod tests;
