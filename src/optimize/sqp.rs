//! Constrained local refinement: a trust-region SQP (sequential quadratic programming) step
//! on the design's objective and margins, with finite-difference derivatives and a damped
//! BFGS model of the Lagrangian. The objective enters in epigraph form, as the largest of its
//! smooth terms (one term for a plain objective, several for a minimax one). Each step solves,
//! with clarabel,
//!
//! ```text
//! minimise   t + d'Bd/2 + rho * sum(e)
//! subject to f_j + G_j d <= t,  m + J d + e >= 0,  e >= 0,  0 <= x + d <= 1,  |d_i| <= radius
//! ```
//!
//! (the elastic `e` keeps the subproblem feasible far from the feasible set). For a point of a
//! Pareto front, [`refine_holding`] adds the other objectives as margins (each held at least
//! as good as a given value): the epsilon-constraint form of the front. Penalty
//! optimisers creep along a curved active boundary; this follows it, and converges onto the
//! active constraints rather than near them.

use super::merit::{Merit, PENALTY};
use crate::problem::Objective;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use nalgebra::{DMatrix, DVector};

/// Finite-difference step in the unit box.
const STEP: f64 = 1e-6;
const MAX_ITERATIONS: usize = crate::problem::search::SQP_ITERATIONS as usize;
/// Trust-region radius (unit box) to start with, and below which the refinement stops.
const START_RADIUS: f64 = 0.05;
const MIN_RADIUS: f64 = 1e-11;

/// Objective terms (times the objective's sense) and margins at one point.
#[derive(Clone)]
struct Values {
    terms: DVector<f64>,
    margins: DVector<f64>,
}

impl Values {
    /// The objective times its sense: the largest term.
    fn phi(&self) -> f64 {
        self.terms.max()
    }

    /// The l1 merit: phi plus the penalty on violated margins.
    fn l1(&self) -> f64 {
        self.phi() + PENALTY * violation(&self.margins)
    }
}

fn violation(margins: &DVector<f64>) -> f64 {
    margins.iter().map(|m| (-m).max(0.0)).sum()
}

/// Values at a point with their derivatives.
struct Linearisation {
    x: Vec<f64>,
    at: Values,
    /// d terms / dx, one row per term.
    term_jacobian: DMatrix<f64>,
    /// d margins / dx.
    jacobian: DMatrix<f64>,
}

/// Values at `x`, `None` where the design cannot be built: the margins are the design's, then
/// one per held objective (its value's distance on the good side of the bound, in its unit).
fn values(merit: &Merit, held: &[(Objective, f64)], x: &[f64]) -> Option<Values> {
    let (_, evaluation) = merit.assess(x);
    values_of(merit, held, evaluation)
}

/// [`values`] of an evaluation already made (`None`: the design could not be built).
fn values_of(
    merit: &Merit,
    held: &[(Objective, f64)],
    evaluation: Option<crate::evaluate::Evaluation>,
) -> Option<Values> {
    let ev = evaluation?;
    let sense = merit.sense();
    let terms = ev.objective_terms(merit.objective);
    let holds = held.iter().map(|&(o, bound)| {
        let value = ev.objective(o);
        if o.maximizes() {
            value - bound
        } else {
            bound - value
        }
    });
    let margins: Vec<f64> = ev.margins.iter().map(|m| m.margin).chain(holds).collect();
    let unsound = !margins.iter().chain(&terms).all(|v| v.is_finite()) || terms.is_empty();
    if !held.is_empty() && unsound {
        return None;
    }
    Some(Values {
        terms: DVector::from_iterator(terms.len(), terms.iter().map(|t| sense * t)),
        margins: DVector::from_vec(margins),
    })
}

/// The values at `x` and their finite-difference derivatives. The point and its `2n` probes
/// (central differences inside the box, one-sided at its faces) are evaluated in parallel,
/// then recorded in the order of a column-by-column walk: `x`, then each variable's upper and
/// lower probe, stopping where that walk stops (at `x` when it cannot be built, after the
/// first variable neither of whose probes can be).
fn linearise(merit: &Merit, held: &[(Objective, f64)], x: &[f64]) -> Option<Linearisation> {
    let n = x.len();
    let probes: Vec<(f64, f64)> = x
        .iter()
        .map(|&v| ((v + STEP).min(1.0), (v - STEP).max(0.0)))
        .collect();
    let mut points = vec![x.to_vec()];
    for (j, &(up, down)) in probes.iter().enumerate() {
        for v in [up, down] {
            let mut p = x.to_vec();
            p[j] = v;
            points.push(p);
        }
    }
    let mut measured = merit.measure_all(&points).into_iter();
    let mut next = || {
        let (trial, evaluation) = measured.next().expect("one evaluation per point");
        merit.record(&trial);
        values_of(merit, held, evaluation)
    };
    let at = next()?;
    let mut term_jacobian = DMatrix::zeros(at.terms.len(), n);
    let mut jacobian = DMatrix::zeros(at.margins.len(), n);
    for (j, &(up, down)) in probes.iter().enumerate() {
        let (hi, lo) = (next(), next());
        let ((x_hi, hi), (x_lo, lo)) = match (hi, lo) {
            (Some(h), Some(l)) => ((up, h), (down, l)),
            (Some(h), None) => ((up, h), (x[j], at.clone())),
            (None, Some(l)) => ((x[j], at.clone()), (down, l)),
            (None, None) => return None,
        };
        let width = x_hi - x_lo;
        term_jacobian.set_column(j, &((&hi.terms - &lo.terms) / width));
        jacobian.set_column(j, &((&hi.margins - &lo.margins) / width));
    }
    Some(Linearisation {
        x: x.to_vec(),
        at,
        term_jacobian,
        jacobian,
    })
}

/// A solved subproblem: the step, the model's objective at it, and the multipliers of the
/// objective terms and of the margins.
struct Step {
    d: DVector<f64>,
    model_phi: f64,
    term_multipliers: DVector<f64>,
    margin_multipliers: DVector<f64>,
}

/// Sparse matrix rows of `A z <= b`, built row by row.
#[derive(Default)]
struct Rows {
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<f64>,
    b: Vec<f64>,
}

impl Rows {
    fn push(&mut self, entries: impl IntoIterator<Item = (usize, f64)>, bound: f64) {
        let row = self.b.len();
        for (col, value) in entries {
            if value != 0.0 {
                self.i.push(row);
                self.j.push(col);
                self.v.push(value);
            }
        }
        self.b.push(bound);
    }
}

/// Solve the subproblem over z = (d, t, e).
fn subproblem(lin: &Linearisation, hessian: &DMatrix<f64>, radius: f64) -> Option<Step> {
    let (n, k, m) = (lin.x.len(), lin.at.terms.len(), lin.at.margins.len());
    let (t, e0) = (n, n + 1);
    let vars = n + 1 + m;
    // P: upper triangle of the model Hessian over d; nothing on t and the elastics.
    let (mut pi, mut pj, mut pv) = (Vec::new(), Vec::new(), Vec::new());
    for c in 0..n {
        for r in 0..=c {
            if hessian[(r, c)] != 0.0 {
                pi.push(r);
                pj.push(c);
                pv.push(hessian[(r, c)]);
            }
        }
    }
    let p = CscMatrix::new_from_triplets(vars, vars, pi, pj, pv);
    let mut q = vec![0.0; vars];
    q[t] = 1.0;
    q[e0..].iter_mut().for_each(|e| *e = PENALTY);
    let mut rows = Rows::default();
    for j in 0..k {
        // G_j d - t <= -f_j
        let g = (0..n).map(|c| (c, lin.term_jacobian[(j, c)]));
        rows.push(g.chain([(t, -1.0)]), -lin.at.terms[j]);
    }
    for i in 0..m {
        // -J_i d - e_i <= m_i
        let g = (0..n).map(|c| (c, -lin.jacobian[(i, c)]));
        rows.push(g.chain([(e0 + i, -1.0)]), lin.at.margins[i]);
    }
    for i in 0..m {
        rows.push([(e0 + i, -1.0)], 0.0);
    }
    for c in 0..n {
        rows.push([(c, 1.0)], radius.min(1.0 - lin.x[c]).max(0.0));
        rows.push([(c, -1.0)], radius.min(lin.x[c]).max(0.0));
    }
    let count = rows.b.len();
    let a = CscMatrix::new_from_triplets(count, vars, rows.i, rows.j, rows.v);
    let cones = [NonnegativeConeT(count)];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .ok()?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &rows.b, &cones, settings).ok()?;
    solver.solve();
    if !matches!(
        solver.solution.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    ) {
        return None;
    }
    let z = &solver.solution.z;
    let d = DVector::from_column_slice(&solver.solution.x[..n]);
    let model_phi = (&lin.at.terms + &lin.term_jacobian * &d).max();
    Some(Step {
        d,
        model_phi,
        term_multipliers: DVector::from_column_slice(&z[..k]),
        margin_multipliers: DVector::from_column_slice(&z[k..k + m]),
    })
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
    step: &Step,
    margins_new: &DVector<f64>,
) -> Option<DVector<f64>> {
    let predicted = &lin.at.margins + &lin.jacobian * &step.d;
    let lambda = &step.margin_multipliers;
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
    refine_holding(merit, start, &[])
}

/// [`refine`] with each objective of `held` kept at least as good as its value (maximised
/// ones at or above it, minimised ones at or below): the merit's own objective is improved
/// while the others hold.
pub fn refine_holding(merit: &Merit, start: &[f64], held: &[(Objective, f64)]) -> Vec<f64> {
    let Some(mut lin) = linearise(merit, held, start) else {
        return start.to_vec();
    };
    let n = start.len();
    let scale = lin.term_jacobian.amax().max(1.0);
    let mut hessian = DMatrix::identity(n, n) * scale;
    let mut radius = START_RADIUS;
    for _ in 0..MAX_ITERATIONS {
        if radius < MIN_RADIUS {
            break;
        }
        let Some(step) = subproblem(&lin, &hessian, radius) else {
            break;
        };
        let d = &step.d;
        let model_violation = violation(&(&lin.at.margins + &lin.jacobian * d));
        let base = lin.at.l1();
        let predicted =
            base - (step.model_phi + 0.5 * d.dot(&(&hessian * d)) + PENALTY * model_violation);
        if predicted <= 1e-15 * (1.0 + base.abs()) || d.amax() < MIN_RADIUS {
            break;
        }
        let ratio_at = |x: &[f64]| values(merit, held, x).map(|v| ((base - v.l1()) / predicted, v));
        let x_new = shift(&lin.x, d);
        let mut best = ratio_at(&x_new).map(|(r, v)| (r, x_new.clone(), v));
        // Second-order correction: the linearised active margins hold at x + d, the real ones
        // are off by their curvature; a minimum-norm step back onto them keeps the step long.
        if let Some((ratio, _, v)) = &best {
            if *ratio < 0.75 {
                if let Some(c) = correction(&lin, &step, &v.margins) {
                    let x_c = shift(&x_new, &c);
                    if let Some((r, v)) = ratio_at(&x_c).filter(|(r, _)| r > ratio) {
                        best = Some((r, x_c, v));
                    }
                }
            }
        }
        let accepted = best
            .filter(|(r, _, _)| *r >= 0.1)
            .map(|(r, x, _)| (r * predicted, x));
        match accepted.and_then(|(actual, x)| linearise(merit, held, &x).map(|l| (actual, l))) {
            Some((actual, next)) => {
                let grad_lagrangian = |l: &Linearisation| {
                    l.term_jacobian.transpose() * &step.term_multipliers
                        - l.jacobian.transpose() * &step.margin_multipliers
                };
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
