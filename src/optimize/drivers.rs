//! The optimisers: a grid (the seed's own method), multi-start Nelder-Mead, and the two swarms
//! (argmin's particle swarm and the hybrid GA / particle swarm of [`super::gpso`]), all through
//! argmin's Executor, and the Nelder-Mead polish that the grid and the swarms end with.
//!
//! In parallel (rayon), with the same result for any number of threads: the grid's points and
//! each swarm iteration's particles are evaluated together and recorded in their order
//! ([`Merit::trials_all`]); the starts of a multi-start search each run on a fork of the merit
//! with a history of their own, and are then recorded in start order ([`Merit::absorb`],
//! [`super::history::shifted`]), as if they had run one after another (no start reads what an
//! earlier one found).

use super::gpso::{Gpso, GpsoState};
use super::history::{shifted, HistoryObserver, HistoryPoint};
use super::merit::{Merit, MeritProblem};
use argmin::core::observers::ObserverMode;
use argmin::core::{Executor, Solver, State};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, PoisonError};

/// Shared state of one search: the merit function and the history all runs append to.
pub struct Search<'a> {
    /// The merit every run minimises.
    pub merit: Merit<'a>,
    /// Every iteration of every run so far.
    history: Arc<Mutex<Vec<HistoryPoint>>>,
    runs: usize,
}

/// Grid points evaluated together (then recorded in order) per batch.
const GRID_BATCH: usize = 256;

/// One start of a multi-start search, run apart: its fork of the merit (holding its trials),
/// its history numbered from its own first run and evaluation, and its runs.
struct StartOutcome<'a> {
    merit: Merit<'a>,
    history: Vec<HistoryPoint>,
    runs: usize,
}

/// The starts of a multi-start search as they finish: the next to record, those finished
/// before it, and the search's runs so far.
struct StartMerge<'a> {
    next: usize,
    waiting: BTreeMap<usize, StartOutcome<'a>>,
    runs: usize,
}

/// Simplex edge, in unit-box coordinates, of a fresh Nelder-Mead start.
const START_EDGE: f64 = 0.1;
/// Nelder-Mead stops when the standard deviation of its vertices' merits falls below this.
const MERIT_TOLERANCE: f64 = 1e-13;
/// Nelder-Mead iterations of the polish that follows the grid and the swarm.
pub const POLISH_ITERATIONS: u64 = 300;
/// Restarts of Nelder-Mead from its own result (a fresh simplex escapes a collapsed one).
const POLISH_RESTARTS: usize = 2;

impl<'a> Search<'a> {
    /// A search of `merit`, with no runs yet.
    pub fn new(merit: Merit<'a>) -> Self {
        Search {
            merit,
            history: Arc::new(Mutex::new(Vec::new())),
            runs: 0,
        }
    }

    /// Every iteration of every run so far, in order.
    pub fn history(&self) -> Vec<HistoryPoint> {
        self.history_list().clone()
    }

    fn history_list(&self) -> std::sync::MutexGuard<'_, Vec<HistoryPoint>> {
        self.history.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Optimiser runs made so far.
    pub fn runs(&self) -> usize {
        self.runs
    }

    /// A history observer for the next run (counted as one).
    pub fn observer(&mut self) -> HistoryObserver {
        self.runs += 1;
        HistoryObserver {
            run: self.runs,
            evaluations: self.merit.evaluation_counter(),
            history: self.history.clone(),
        }
    }

    /// One Nelder-Mead run from `start` with simplex edge `edge`; returns the best point.
    pub fn nelder_mead(&mut self, start: &[f64], edge: f64, max_iterations: u64) -> Vec<f64> {
        let n = start.len();
        let mut simplex = vec![start.to_vec()];
        for i in 0..n {
            let mut v = start.to_vec();
            // Step inward so the first simplex lies in the box.
            v[i] += if v[i] + edge <= 1.0 { edge } else { -edge };
            simplex.push(v);
        }
        let solver = NelderMead::new(simplex)
            .with_sd_tolerance(MERIT_TOLERANCE)
            .expect("tolerance is positive");
        let observer = self.observer();
        let result = Executor::new(MeritProblem(&self.merit), solver)
            .configure(|s| s.max_iters(max_iterations))
            .add_observer(observer, ObserverMode::Always)
            .run();
        match result {
            Ok(r) => r
                .state()
                .get_best_param()
                .cloned()
                .unwrap_or_else(|| start.to_vec()),
            Err(_) => start.to_vec(),
        }
    }

    /// Nelder-Mead from `start`, restarted from its own result with a shrinking simplex until
    /// the merit stops improving, then the constrained SQP refinement from the result.
    pub fn polish(&mut self, start: &[f64], edge: f64, max_iterations: u64) -> Vec<f64> {
        let mut best = start.to_vec();
        let mut best_merit = self.merit.trial(&best).merit;
        let mut edge = edge;
        for _ in 0..POLISH_RESTARTS {
            let x = self
                .merit
                .space
                .clamp(&self.nelder_mead(&best, edge, max_iterations));
            let m = self.merit.trial(&x).merit;
            let improved = m < best_merit - 1e-12 * best_merit.abs().max(1.0);
            if m < best_merit {
                best = x;
                best_merit = m;
            }
            if !improved {
                break;
            }
            edge *= 0.1;
        }
        super::sqp::refine(&self.merit, &best)
    }

    /// Nelder-Mead from `starts` points: the nominal design (when given) and seeded random ones.
    pub fn multi_start(
        &mut self,
        nominal: Option<Vec<f64>>,
        starts: usize,
        max_iterations: u64,
        seed: u64,
    ) {
        self.run_each_start(nominal, starts, seed, |apart, p| {
            apart.polish(p, START_EDGE, max_iterations);
        });
    }

    /// The SQP refinement from `starts` points: the nominal design (when given) and seeded
    /// random ones (the same points [`Search::multi_start`] takes).
    pub fn multi_start_sqp(&mut self, nominal: Option<Vec<f64>>, starts: usize, seed: u64) {
        self.run_each_start(nominal, starts, seed, |apart, p| {
            super::sqp::refine(&apart.merit, p);
            apart.runs += 1;
        });
    }

    /// `run` from `starts` points, the nominal design (when given) and seeded random ones,
    /// each start on its own fork of the merit, recorded in start order.
    fn run_each_start(
        &mut self,
        nominal: Option<Vec<f64>>,
        starts: usize,
        seed: u64,
        run: impl Fn(&mut Search, &[f64]) + Sync,
    ) {
        let mut rng = StdRng::seed_from_u64(seed);
        let n = self.merit.space.dimension();
        let mut points: Vec<Vec<f64>> = nominal.into_iter().collect();
        while points.len() < starts {
            points.push((0..n).map(|_| rng.random::<f64>()).collect());
        }
        points.truncate(starts);
        // Each start runs apart; a finished start is recorded as soon as every earlier one
        // is (so progress is reported as the search goes), always in start order.
        let merit = &self.merit;
        let history = &self.history;
        let merge = Mutex::new(StartMerge {
            next: 0,
            waiting: BTreeMap::new(),
            runs: self.runs,
        });
        points.par_iter().enumerate().for_each(|(index, p)| {
            let mut apart = Search::new(merit.fork());
            run(&mut apart, p);
            let outcome = StartOutcome {
                history: apart.history(),
                runs: apart.runs,
                merit: apart.merit,
            };
            let mut guard = merge.lock().unwrap_or_else(PoisonError::into_inner);
            let merge = &mut *guard;
            merge.waiting.insert(index, outcome);
            while let Some(outcome) = merge.waiting.remove(&merge.next) {
                let evaluations_before = merit.absorb(outcome.merit);
                let runs_before = merge.runs;
                merge.runs += outcome.runs;
                merge.next += 1;
                history
                    .lock()
                    .unwrap_or_else(PoisonError::into_inner)
                    .extend(shifted(outcome.history, runs_before, evaluations_before));
            }
        });
        self.runs = merge
            .into_inner()
            .unwrap_or_else(PoisonError::into_inner)
            .runs;
    }

    /// Every point of a grid with `points` values per variable, then a polish of the best.
    pub fn grid(&mut self, points: usize, polish: bool, max_iterations: u64) {
        let n = self.merit.space.dimension();
        let total = points.pow(n as u32);
        let mut best: Option<(f64, Vec<f64>)> = None;
        let point = |index: usize| -> Vec<f64> {
            let mut rest = index;
            (0..n)
                .map(|_| {
                    let u = (rest % points) as f64 / (points - 1) as f64;
                    rest /= points;
                    u
                })
                .collect()
        };
        for first in (0..total).step_by(GRID_BATCH) {
            let units: Vec<Vec<f64>> = (first..total.min(first + GRID_BATCH)).map(point).collect();
            let trials = self.merit.trials_all(&units);
            for (unit, trial) in units.into_iter().zip(trials) {
                let m = trial.merit;
                if best.as_ref().is_none_or(|(b, _)| m < *b) {
                    best = Some((m, unit));
                }
            }
        }
        self.runs += 1;
        let evaluations = self.merit.evaluations();
        if let Some((m, x)) = best {
            let run = self.runs;
            self.history_list().push(HistoryPoint {
                run,
                iteration: 0,
                evaluations,
                best_merit: m,
            });
            if polish {
                self.polish(&x, 1.0 / (points - 1) as f64, max_iterations);
            }
        }
    }

    /// A swarm over the unit box, `starts` times with seeds `seed, seed + 1, ...`, each best
    /// particle polished when `polish`.
    #[allow(clippy::too_many_arguments)]
    pub fn swarm(
        &mut self,
        kind: Swarm,
        particles: usize,
        iterations: u64,
        starts: usize,
        polish: bool,
        seed: u64,
        max_iterations: u64,
    ) {
        let n = self.merit.space.dimension();
        for start in 0..starts {
            let bounds = (vec![0.0; n], vec![1.0; n]);
            let rng = StdRng::seed_from_u64(seed.wrapping_add(start as u64));
            let best = match kind {
                Swarm::Particle => self.run_population(
                    ParticleSwarm::new(bounds, particles).with_rng_generator(rng),
                    iterations,
                ),
                Swarm::Hybrid => self.run_population(
                    Gpso::new(bounds, particles).with_rng_generator(rng),
                    iterations,
                ),
            };
            if let (true, Some(x)) = (polish, best) {
                self.polish(
                    &self.merit.space.clamp(&x),
                    START_EDGE * 0.1,
                    max_iterations,
                );
            }
        }
    }

    /// One population solver's run, observed; its best position.
    fn run_population<S>(&mut self, solver: S, iterations: u64) -> Option<Vec<f64>>
    where
        S: for<'m, 'b> Solver<MeritProblem<'m, 'b>, GpsoState>,
    {
        let observer = self.observer();
        let result = Executor::new(MeritProblem(&self.merit), solver)
            .configure(|s| s.max_iters(iterations))
            .add_observer(observer, ObserverMode::Always)
            .run();
        result
            .ok()
            .and_then(|r| r.state().get_best_param().map(|p| p.position.clone()))
    }
}

/// Which population solver [`Search::swarm`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Swarm {
    /// argmin's particle swarm.
    Particle,
    /// The hybrid genetic-algorithm / particle swarm with adaptive inertia and mutation.
    Hybrid,
}
