//! Constrained local refinement: a trust-region SQP (sequential quadratic programming) step
//! on the design's objective and margins, with finite-difference derivatives and a damped
//! BFGS model of the Lagrangian. Each step solves, with clarabel,
//!
//! ```text
//! minimise   g'd + d'Bd/2 + rho * sum(e)
//! subject to m + J d + e >= 0,  e >= 0,  0 <= x + d <= 1,  |d_i| <= radius
//! ```
//!
//! (the elastic `e` keeps the subproblem feasible far from the feasible set). Penalty
//! optimisers creep along a curved active boundary; this follows it, and converges onto the
//! active constraints rather than near them.

use super::merit::{Merit, PENALTY};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use nalgebra::{DMatrix, DVector};

/// Finite-difference step in the unit box.
const STEP: f64 = 1e-6;
const MAX_ITERATIONS: usize = 80;
/// Trust-region radius (unit box) to start with, and below which the refinement stops.
const START_RADIUS: f64 = 0.05;
const MIN_RADIUS: f64 = 1e-11;

/// Objective (times its sense) and margins at one point, with their derivatives.
struct Linearisation {
    x: Vec<f64>,
    phi: f64,
    margins: DVector<f64>,
    gradient: DVector<f64>,
    jacobian: DMatrix<f64>,
}

/// phi (objective times sense) and margins at `x`, `None` where the design cannot be built.
fn values(merit: &Merit, x: &[f64]) -> Option<(f64, DVector<f64>)> {
    let (trial, evaluation) = merit.assess(x);
    let ev = evaluation?;
    let margins = DVector::from_iterator(ev.margins.len(), ev.margins.iter().map(|m| m.margin));
    Some((merit.sense() * trial.objective?, margins))
}

fn linearise(merit: &Merit, x: &[f64]) -> Option<Linearisation> {
    let (phi, margins) = values(merit, x)?;
    let n = x.len();
    let mut gradient = DVector::zeros(n);
    let mut jacobian = DMatrix::zeros(margins.len(), n);
    for j in 0..n {
        // Central differences inside the box, one-sided at its faces.
        let up = (x[j] + STEP).min(1.0);
        let down = (x[j] - STEP).max(0.0);
        let at = |v: f64| {
            let mut p = x.to_vec();
            p[j] = v;
            values(merit, &p)
        };
        let (hi, lo) = match (at(up), at(down)) {
            (Some(h), Some(l)) => ((up, h), (down, l)),
            (Some(h), None) => ((up, h), (x[j], (phi, margins.clone()))),
            (None, Some(l)) => ((x[j], (phi, margins.clone())), (down, l)),
            (None, None) => return None,
        };
        let width = hi.0 - lo.0;
        gradient[j] = (hi.1 .0 - lo.1 .0) / width;
        jacobian.set_column(j, &((&hi.1 .1 - &lo.1 .1) / width));
    }
    Some(Linearisation {
        x: x.to_vec(),
        phi,
        margins,
        gradient,
        jacobian,
    })
}

/// The l1 merit: phi plus the penalty on violated margins.
fn l1(phi: f64, margins: &DVector<f64>) -> f64 {
    phi + PENALTY * margins.iter().map(|m| (-m).max(0.0)).sum::<f64>()
}

/// Solve the subproblem; returns the step and the multipliers of the linearised margins.
fn subproblem(
    lin: &Linearisation,
    hessian: &DMatrix<f64>,
    radius: f64,
) -> Option<(DVector<f64>, DVector<f64>)> {
    let n = lin.x.len();
    let m = lin.margins.len();
    let vars = n + m;
    // P: upper triangle of the model Hessian over d; nothing on the elastics.
    let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    for c in 0..n {
        for r in 0..=c {
            let v = hessian[(r, c)];
            if v != 0.0 {
                pi.push(r);
                pj.push(c);
                pv.push(v);
            }
        }
    }
    let p = CscMatrix::new_from_triplets(vars, vars, pi, pj, pv);
    let mut q = vec![0.0; vars];
    q[..n].copy_from_slice(lin.gradient.as_slice());
    q[n..].iter_mut().for_each(|e| *e = PENALTY);
    // Rows of A x <= b.
    let (mut ai, mut aj, mut av, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut row = 0;
    for i in 0..m {
        // -(J d) - e <= m
        for j in 0..n {
            let v = lin.jacobian[(i, j)];
            if v != 0.0 {
                ai.push(row);
                aj.push(j);
                av.push(-v);
            }
        }
        ai.push(row);
        aj.push(n + i);
        av.push(-1.0);
        b.push(lin.margins[i]);
        row += 1;
    }
    for i in 0..m {
        // -e <= 0
        ai.push(row);
        aj.push(n + i);
        av.push(-1.0);
        b.push(0.0);
        row += 1;
    }
    for j in 0..n {
        // d <= min(radius, 1 - x), -d <= min(radius, x)
        ai.push(row);
        aj.push(j);
        av.push(1.0);
        b.push(radius.min(1.0 - lin.x[j]).max(0.0));
        row += 1;
        ai.push(row);
        aj.push(j);
        av.push(-1.0);
        b.push(radius.min(lin.x[j]).max(0.0));
        row += 1;
    }
    let a = CscMatrix::new_from_triplets(row, vars, ai, aj, av);
    let cones = [NonnegativeConeT(row)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .ok()?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok()?;
    solver.solve();
    if !matches!(
        solver.solution.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        return None;
    }
    let d = DVector::from_column_slice(&solver.solution.x[..n]);
    let multipliers = DVector::from_column_slice(&solver.solution.z[..m]);
    Some((d, multipliers))
}

/// Powell-damped BFGS update of the Lagrangian model.
fn update(hessian: &mut DMatrix<f64>, s: &DVector<f64>, y: &DVector<f64>) {
    let bs = &*hessian * s;
    let sbs = s.dot(&bs);
    if sbs <= 1e-300 {
        return;
    }
    let sy = s.dot(y);
    let theta = if sy >= 0.2 * sbs {
        1.0
    } else {
        0.8 * sbs / (sbs - sy)
    };
    let r = y * theta + &bs * (1.0 - theta);
    let sr = s.dot(&r);
    if sr <= 1e-300 {
        return;
    }
    *hessian += &r * r.transpose() / sr - &bs * bs.transpose() / sbs;
}

/// `x + d`, kept in the unit box.
fn shift(x: &[f64], d: &DVector<f64>) -> Vec<f64> {
    x.iter()
        .zip(d.iter())
        .map(|(x, d)| (x + d).clamp(0.0, 1.0))
        .collect()
}

/// Minimum-norm step `c` with `J_A c = -m_A(x + d)` over the margins active in the
/// subproblem (positive multiplier or linearised margin at zero).
fn correction(
    lin: &Linearisation,
    d: &DVector<f64>,
    lambda: &DVector<f64>,
    margins_new: &DVector<f64>,
) -> Option<DVector<f64>> {
    let predicted = &lin.margins + &lin.jacobian * d;
    let active: Vec<usize> = (0..lambda.len())
        .filter(|&i| lambda[i] > 1e-9 || predicted[i].abs() < 1e-9)
        .collect();
    if active.is_empty() {
        return None;
    }
    let rows = DMatrix::from_fn(active.len(), lin.x.len(), |r, c| {
        lin.jacobian[(active[r], c)]
    });
    let rhs = DVector::from_iterator(active.len(), active.iter().map(|&i| -margins_new[i]));
    rows.svd(true, true).solve(&rhs, 1e-12).ok()
}

/// Refine from `start` (unit box); every point tried is recorded by `merit`. Returns the last
/// accepted point.
pub fn refine(merit: &Merit, start: &[f64]) -> Vec<f64> {
    let Some(mut lin) = linearise(merit, start) else {
        return start.to_vec();
    };
    let n = start.len();
    let scale = lin.gradient.amax().max(1.0);
    let mut hessian = DMatrix::identity(n, n) * scale;
    let mut radius = START_RADIUS;
    for _ in 0..MAX_ITERATIONS {
        if radius < MIN_RADIUS {
            break;
        }
        let Some((d, lambda)) = subproblem(&lin, &hessian, radius) else {
            break;
        };
        let model_violation: f64 = (&lin.margins + &lin.jacobian * &d)
            .iter()
            .map(|m| (-m).max(0.0))
            .sum();
        let predicted = l1(lin.phi, &lin.margins)
            - (lin.phi
                + lin.gradient.dot(&d)
                + 0.5 * d.dot(&(&hessian * &d))
                + PENALTY * model_violation);
        if predicted <= 1e-15 * (1.0 + lin.phi.abs()) || d.amax() < MIN_RADIUS {
            break;
        }
        let base = l1(lin.phi, &lin.margins);
        let ratio_at = |x: &[f64]| {
            values(merit, x).map(|(phi, margins)| ((base - l1(phi, &margins)) / predicted, margins))
        };
        let x_new = shift(&lin.x, &d);
        let mut best = ratio_at(&x_new).map(|(r, m)| (r, x_new.clone(), m));
        // Second-order correction: the linearised active margins hold at x + d, the real ones
        // are off by their curvature; a minimum-norm step back onto them keeps the step long.
        if let Some((ratio, _, margins_new)) = &best {
            if *ratio < 0.75 {
                if let Some(c) = correction(&lin, &d, &lambda, margins_new) {
                    let x_c = shift(&x_new, &c);
                    if let Some((r, m)) = ratio_at(&x_c) {
                        if r > *ratio {
                            best = Some((r, x_c, m));
                        }
                    }
                }
            }
        }
        let accepted = best
            .filter(|(r, _, _)| *r >= 0.1)
            .map(|(r, x, _)| (r * predicted, x));
        match accepted.and_then(|(actual, x)| linearise(merit, &x).map(|l| (actual, l))) {
            Some((actual, next)) => {
                let grad_lagrangian =
                    |l: &Linearisation| &l.gradient - l.jacobian.transpose() * &lambda;
                let s = DVector::from_iterator(n, next.x.iter().zip(&lin.x).map(|(a, b)| a - b));
                update(
                    &mut hessian,
                    &s,
                    &(grad_lagrangian(&next) - grad_lagrangian(&lin)),
                );
                if actual >= 0.75 * predicted && d.amax() >= 0.9 * radius {
                    radius *= 2.0;
                }
                lin = next;
            }
            None => radius *= 0.25,
        }
    }
    lin.x
}
