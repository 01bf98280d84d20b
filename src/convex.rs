//! The project's convex programs on clarabel: minimise `x'Px / 2 + q'x` subject to linear
//! inequalities `A x <= b`, solved to tight tolerances, and why the solver refused one. The
//! Freudenstein least-squares synthesis and the spring sizing both state their programs here.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverError, SolverStatus,
};
use thiserror::Error;

/// Linear inequalities `sum_j a_ij x_j <= b_i`, row by row.
#[derive(Debug, Clone, Default)]
pub struct Inequalities {
    i: Vec<usize>,
    j: Vec<usize>,
    v: Vec<f64>,
    b: Vec<f64>,
}

impl Inequalities {
    /// Add the row `sum (a x_j) <= bound` for the `(j, a)` of `entries` (zero entries dropped).
    pub fn push(&mut self, entries: &[(usize, f64)], bound: f64) {
        let row = self.b.len();
        for &(col, value) in entries {
            if value != 0.0 {
                self.i.push(row);
                self.j.push(col);
                self.v.push(value);
            }
        }
        self.b.push(bound);
    }
}

/// A convex quadratic program over `variables` unknowns.
#[derive(Debug, Clone)]
pub struct Program {
    /// Number of unknowns.
    pub variables: usize,
    /// The upper triangle of `P` as (row, column, value) triplets (none for a linear program).
    pub quadratic: Vec<(usize, usize, f64)>,
    /// `q`, one entry per unknown.
    pub linear: Vec<f64>,
    /// The constraints.
    pub constraints: Inequalities,
    /// The solver's Karush-Kuhn-Tucker ratio tolerance, when tighter than its default.
    pub kkt_ratio_tolerance: Option<f64>,
}

/// The solver's answer: the unknowns and its status (not necessarily `Solved`).
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The unknowns at the solver's last iterate.
    pub x: Vec<f64>,
    /// How the solver ended.
    pub status: SolverStatus,
}

impl Solution {
    /// Whether the solver reached its tolerances (or nearly).
    pub fn solved(&self) -> bool {
        matches!(
            self.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        )
    }
}

/// Why the solver would not start on a program.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum Refused {
    /// The matrices and vectors do not fit together.
    #[error("bad program data: {0}")]
    Data(&'static str),
    /// The solver rejected its settings.
    #[error("solver settings rejected")]
    Settings,
}

impl Program {
    /// Solve to gap and feasibility tolerances of 1e-12, in at most 500 iterations.
    pub fn solve(self) -> Result<Solution, Refused> {
        let n = self.variables;
        let column = |pick: fn(&(usize, usize, f64)) -> usize| self.quadratic.iter().map(pick);
        let p = CscMatrix::new_from_triplets(
            n,
            n,
            column(|t| t.0).collect(),
            column(|t| t.1).collect(),
            self.quadratic.iter().map(|t| t.2).collect(),
        );
        let Inequalities { i, j, v, b } = self.constraints;
        let a = CscMatrix::new_from_triplets(b.len(), n, i, j, v);
        let defaults = DefaultSettings::default();
        let settings = DefaultSettings {
            verbose: false,
            tol_gap_abs: 1e-12,
            tol_gap_rel: 1e-12,
            tol_feas: 1e-12,
            tol_ktratio: self.kkt_ratio_tolerance.unwrap_or(defaults.tol_ktratio),
            max_iter: 500,
            ..defaults
        };
        let cones = [NonnegativeConeT(b.len())];
        let mut solver = DefaultSolver::new(&p, &self.linear, &a, &b, &cones, settings).map_err(
            |e| match e {
                SolverError::BadInputData(what) => Refused::Data(what),
                _ => Refused::Settings,
            },
        )?;
        solver.solve();
        Ok(Solution {
            x: solver.solution.x.clone(),
            status: solver.solution.status,
        })
    }
}
