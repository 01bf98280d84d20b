//! The polish of a positional path match: Levenberg-Marquardt on the residuals of the target
//! points, after the global search.
//!
//! With the timing free, the squared distances the search minimises are, at the optimum, those
//! of the problem in the design variables `u` (on the unit box) and one crank angle `theta_j`
//! per target point: minimise `sum_j |P(theta_j; u) - q_j|^2`, a least-squares problem whose
//! residuals are smooth (the distances themselves are not, where they vanish). Its Jacobian has
//! the point's analytic velocity for each `theta_j` and central differences for each variable
//! (the design is rebuilt and placed at the `theta_j` alone: no cycle is sampled). The damped
//! normal equations `(J'J + lambda (diag J'J + eps I)) delta = -J'r` keep a variable that moves
//! no point (the frequency) still; steps are projected onto the box. argmin's Gauss-Newton has
//! neither the damping nor the box, so the few lines are written here. The polished design is
//! evaluated through the merit, so it is reported only if it is better there.

use super::merit::Merit;
use crate::analysis::path_match::{traced_point, MatchMode};
use crate::linkage::{CrankState, Pose, Vec2};
use nalgebra::{DMatrix, DVector};

/// Iterations at most.
const ITERATIONS: usize = 200;
/// Central-difference step in the unit box.
const STEP: f64 = 1e-6;
/// Stop once the sum of squares (mm^2) is below this.
const DONE: f64 = 1e-26;

/// The residuals (mm) of the target points at crank angles `theta` for the design at `unit`;
/// with `velocities`, their derivatives in the angles (mm per radian) written there too.
fn residuals(
    merit: &Merit,
    unit: &[f64],
    theta: &[f64],
    velocities: Option<&mut Vec<Vec2>>,
) -> Option<Vec<Vec2>> {
    let target = merit.problem.analysis.target_path.as_ref()?;
    let spec = merit.space.spec(&merit.problem.mechanism, unit);
    let model = spec.build().ok()?;
    let mechanism = &model.mechanism;
    let point = traced_point(mechanism, &model.outputs.traces, target)?;
    let mut pose = Pose::default();
    let mut out = Vec::with_capacity(theta.len());
    let mut rates = Vec::with_capacity(theta.len());
    for (t, q) in theta.iter().zip(&target.points) {
        mechanism
            .solve_velocities(CrankState::per_radian(*t), &mut pose)
            .ok()?;
        out.push((pose.position[point.0] - q) * 1e3);
        rates.push(pose.velocity[point.0] * 1e3);
    }
    if let Some(v) = velocities {
        *v = rates;
    }
    Some(out)
}

fn cost(r: &[Vec2]) -> f64 {
    r.iter().map(|v| v.norm_squared()).sum()
}

/// Polish the best design `merit` has recorded when the problem matches a target path by
/// position and the objective is its error; every design tried is recorded by the merit.
/// Returns the sum of squares (mm^2) reached, `None` where nothing was polished.
pub fn polish(merit: &Merit) -> Option<f64> {
    let target = merit.problem.analysis.target_path.as_ref()?;
    if target.mode != MatchMode::Position
        || merit.objective != crate::problem::Objective::MinimizePathError
    {
        return None;
    }
    let start = {
        let record = merit.recorded();
        record
            .best_feasible
            .clone()
            .or_else(|| record.best_merit.clone())?
    };
    let evaluation = merit.design(&start.unit).ok()?;
    let mut theta = evaluation.analysis.target.as_ref()?.angles.clone();
    let mut unit = start.unit.clone();
    let (nv, nt) = (unit.len(), theta.len());
    let mut velocities = Vec::new();
    let mut r = residuals(merit, &unit, &theta, Some(&mut velocities))?;
    let mut c = cost(&r);
    let mut lambda = 1e-3;
    for _ in 0..ITERATIONS {
        if c < DONE {
            break;
        }
        let mut jacobian = DMatrix::<f64>::zeros(2 * nt, nv + nt);
        for i in 0..nv {
            let (mut up, mut down) = (unit.clone(), unit.clone());
            up[i] = (up[i] + STEP).min(1.0);
            down[i] = (down[i] - STEP).max(0.0);
            let h = up[i] - down[i];
            if h <= 0.0 {
                continue;
            }
            let (Some(ru), Some(rd)) = (
                residuals(merit, &up, &theta, None),
                residuals(merit, &down, &theta, None),
            ) else {
                continue;
            };
            for j in 0..nt {
                let d = (ru[j] - rd[j]) / h;
                jacobian[(2 * j, i)] = d.x;
                jacobian[(2 * j + 1, i)] = d.y;
            }
        }
        for j in 0..nt {
            jacobian[(2 * j, nv + j)] = velocities[j].x;
            jacobian[(2 * j + 1, nv + j)] = velocities[j].y;
        }
        let rv = DVector::from_iterator(2 * nt, r.iter().flat_map(|v| [v.x, v.y]));
        let jtj = jacobian.transpose() * &jacobian;
        let jtr = jacobian.transpose() * rv;
        let mut improved = false;
        while lambda < 1e12 {
            let mut a = jtj.clone();
            for k in 0..nv + nt {
                a[(k, k)] += lambda * (jtj[(k, k)] + 1e-12);
            }
            let Some(step) = a.cholesky().map(|ch| ch.solve(&(-&jtr))) else {
                lambda *= 10.0;
                continue;
            };
            let next_unit: Vec<f64> = (0..nv)
                .map(|i| (unit[i] + step[i]).clamp(0.0, 1.0))
                .collect();
            let next_theta: Vec<f64> = (0..nt).map(|j| theta[j] + step[nv + j]).collect();
            let mut next_v = Vec::new();
            if let Some(next_r) = residuals(merit, &next_unit, &next_theta, Some(&mut next_v)) {
                let next_c = cost(&next_r);
                if next_c < c {
                    let small = step.amax() < 1e-15;
                    (unit, theta, r, c, velocities) =
                        (next_unit, next_theta, next_r, next_c, next_v);
                    lambda = (lambda * 0.1).max(1e-12);
                    improved = !small;
                    break;
                }
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    merit.trial(&unit);
    Some(c)
}
