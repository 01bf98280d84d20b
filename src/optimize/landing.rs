//! The last step of every search: put the design exactly on the constraints and bounds it
//! presses against. A penalty optimiser stops a hair inside or outside them; here the
//! variables that are within a whisker of a bound are set onto it, the near-zero margins are
//! driven to 1e-10 by Gauss-Newton steps on the remaining variables (minimum-norm, finite-
//! difference Jacobian), and if a margin is left a rounding error below zero the design is
//! pulled back along the segment from the best feasible design seen until it holds. The
//! result is never less feasible than the best design the search saw.

use super::merit::{Merit, Trial};
use nalgebra::{DMatrix, DVector};

/// Unit-box distance under which a variable is put onto its bound.
const SNAP: f64 = 1e-4;
/// Margins (each in its own unit: deg, mm, ratio, N or a fraction) this close to zero are taken as active.
const NEAR_ACTIVE: f64 = 1e-3;
/// Objective terms this close to the extreme one count as tied (a minimax optimum).
const TIE: f64 = 1e-5;
/// Near-active margins are driven to this value rather than to zero, so that rounding in the
/// last step cannot leave one a hair below zero.
const LANDING_MARGIN: f64 = 1e-10;
/// Gauss-Newton iterations at most, and the residual at which they stop.
const NEWTON_ITERATIONS: usize = 12;
const RESIDUAL: f64 = 1e-12;
/// Finite-difference step in the unit box.
const STEP: f64 = 1e-7;
/// Bisections along the pull-back segment (resolution 2^-60).
const BISECTIONS: usize = 60;

/// The design to report, from everything `merit` has recorded.
pub fn land(merit: &Merit) -> Trial {
    let (best, feasible) = {
        let r = merit.recorded();
        (
            r.best_merit
                .clone()
                .expect("the search evaluates at least one design"),
            r.best_feasible.clone(),
        )
    };
    let settled = settle(merit, &best);
    let feasible_version = |c: Trial| -> Option<Trial> {
        if c.feasible {
            Some(c)
        } else {
            feasible
                .as_ref()
                .map(|f| pull_back(merit, f, &c))
                .filter(|t| t.feasible)
        }
    };
    let others = [feasible_version(best.clone()), feasible.clone()]
        .into_iter()
        .flatten()
        .min_by(|a, b| a.merit.total_cmp(&b.merit));
    // The settled design sits exactly on its bounds; it is kept unless another is better by
    // more than the landing margin's rounding.
    let tie = 1e-9 * (1.0 + best.merit.abs());
    match (feasible_version(settled), others) {
        (Some(s), Some(o)) if s.merit <= o.merit + tie => s,
        (Some(s), None) => s,
        (_, Some(o)) => o,
        (None, None) => best,
    }
}

/// Snap near-bound variables and drive the near-active margins of `start` to
/// [`LANDING_MARGIN`].
fn settle(merit: &Merit, start: &Trial) -> Trial {
    let mut x: Vec<f64> = start
        .unit
        .iter()
        .map(|&u| {
            if u < SNAP {
                0.0
            } else if u > 1.0 - SNAP {
                1.0
            } else {
                u
            }
        })
        .collect();
    let free: Vec<usize> = (0..x.len()).filter(|&i| x[i] > 0.0 && x[i] < 1.0).collect();
    let Ok(first) = merit.design(&x) else {
        return start.clone();
    };
    let active: Vec<usize> = (0..first.margins.len())
        .filter(|&i| first.margins[i].margin.abs() < NEAR_ACTIVE)
        .collect();
    // A minimax objective at its optimum has tied terms; keep them tied while landing.
    let terms = first.objective_terms(merit.objective);
    let top = terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let bottom = terms.iter().copied().fold(f64::INFINITY, f64::min);
    let extreme = if merit.objective.maximizes() {
        bottom
    } else {
        top
    };
    let tied: Vec<usize> = (0..terms.len())
        .filter(|&j| (terms[j] - extreme).abs() < TIE)
        .collect();
    let residual = |x: &[f64]| -> Option<DVector<f64>> {
        let ev = merit.design(x).ok()?;
        let terms = ev.objective_terms(merit.objective);
        let margins = active
            .iter()
            .map(|&i| ev.margins[i].margin - LANDING_MARGIN);
        let ties = tied.windows(2).map(|w| terms[w[1]] - terms[w[0]]);
        let values: Vec<f64> = margins.chain(ties).collect();
        Some(DVector::from_vec(values))
    };
    let equations = active.len() + tied.len().saturating_sub(1);
    if equations > 0 && !free.is_empty() {
        for _ in 0..NEWTON_ITERATIONS {
            let Some(r) = residual(&x) else { break };
            if r.amax() < RESIDUAL {
                break;
            }
            let mut jacobian = DMatrix::zeros(equations, free.len());
            for (col, &j) in free.iter().enumerate() {
                let (mut up, mut down) = (x.clone(), x.clone());
                up[j] += STEP;
                down[j] -= STEP;
                let (Some(ru), Some(rd)) = (residual(&up), residual(&down)) else {
                    return merit.trial(&x);
                };
                jacobian.set_column(col, &((ru - rd) / (2.0 * STEP)));
            }
            let Ok(step) = jacobian.svd(true, true).solve(&(-r), 1e-12) else {
                break;
            };
            for (col, &j) in free.iter().enumerate() {
                x[j] = (x[j] + step[col]).clamp(0.0, 1.0);
            }
        }
    }
    merit.trial(&x)
}

/// The last feasible point on the segment from `feasible` toward `target`.
fn pull_back(merit: &Merit, feasible: &Trial, target: &Trial) -> Trial {
    let point = |t: f64| -> Vec<f64> {
        feasible
            .unit
            .iter()
            .zip(&target.unit)
            .map(|(a, b)| a + t * (b - a))
            .collect()
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut landed = feasible.clone();
    for _ in 0..BISECTIONS {
        let mid = 0.5 * (lo + hi);
        let trial = merit.trial(&point(mid));
        if trial.feasible {
            lo = mid;
            landed = trial;
        } else {
            hi = mid;
        }
    }
    landed
}
