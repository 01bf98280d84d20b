//! The function every optimiser minimises: the objective (negated when maximised) plus an
//! exact penalty on constraint violation, evaluated on the unit box of the design space. It
//! also records every evaluation, so the best feasible design seen by any optimiser is kept.
//!
//! Measuring a design ([`Merit::measure`]) is a pure computation; recording it
//! ([`Merit::record`]) is what counts it and updates the best designs. A batch of independent
//! designs is measured in parallel and then recorded one by one in its own order
//! ([`Merit::assess_all`]), so the record is the same for any number of threads. A
//! [`Merit::fork`] records a run of its own (one start of a multi-start search) on another
//! thread; [`Merit::absorb`] then records its trials here in order, as if they had been
//! recorded here one after another.

use super::space::SearchSpace;
use crate::analysis::Shapes;
use crate::evaluate::{assembly_slack_mm, evaluate_with_loads, Evaluation};
use crate::problem::{Objective, Problem};
use argmin::core::{CostFunction, Error, SendAlias, SyncAlias};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

/// Penalty weight per unit of violation, each violation in its constraint's own unit (deg,
/// mm, ratio, N or a fraction), summed across units. Larger than any Lagrange multiplier of
/// these problems, so the penalised minimum is the constrained one.
pub const PENALTY: f64 = 1e3;
/// Added to the merit of a design that cannot be assembled over the whole turn.
pub const UNASSEMBLED: f64 = 1e7;

/// One evaluated point of the search.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Position in the unit box.
    pub unit: Vec<f64>,
    /// The penalised objective there.
    pub merit: f64,
    /// Objective value, `None` if the design could not be evaluated.
    pub objective: Option<f64>,
    /// Whether the design satisfies every constraint.
    pub feasible: bool,
}

/// Everything the search has seen.
#[derive(Debug, Default)]
pub struct Record {
    /// The trial of lowest merit.
    pub best_merit: Option<Trial>,
    /// The feasible trial of best objective.
    pub best_feasible: Option<Trial>,
    /// (evaluations so far, best feasible objective) at each improvement.
    pub feasible_progress: Vec<(usize, f64)>,
}

/// Told of a search's progress (from whichever thread records).
pub type ProgressSink<'a> = &'a (dyn Fn(&Progress) + Sync);

/// The penalised objective over the unit box. `Send + Sync`: designs are measured on any
/// thread, and recorded under a lock.
pub struct Merit<'a> {
    /// The problem whose designs are evaluated.
    pub problem: &'a Problem,
    /// The design space.
    pub space: &'a SearchSpace,
    /// What is optimised.
    pub objective: Objective,
    /// Evaluations recorded so far, shared with the history observers.
    evaluations: Arc<AtomicUsize>,
    /// Everything recorded so far.
    record: Mutex<Record>,
    /// Every trial recorded, in order, for a fork whose trials are absorbed later.
    journal: Option<Mutex<Vec<Trial>>>,
    /// Told of the search's progress every [`PROGRESS_EVERY`] evaluations and at each new
    /// best feasible design.
    progress: Option<ProgressSink<'a>>,
    /// The traced paths whose shapes the constraints read (none, or the first).
    shapes: Shapes,
}

/// How far a search has come.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Evaluations made so far.
    pub evaluations: usize,
    /// The best feasible objective so far (file units), if any design was feasible.
    pub best_feasible: Option<f64>,
}

/// Evaluations between progress reports.
pub const PROGRESS_EVERY: usize = 50;

impl<'a> Merit<'a> {
    /// The merit of `objective` over `space` for `problem`, reporting no progress.
    pub fn new(problem: &'a Problem, space: &'a SearchSpace, objective: Objective) -> Self {
        Merit {
            problem,
            space,
            objective,
            evaluations: Arc::new(AtomicUsize::new(0)),
            record: Mutex::new(Record::default()),
            journal: None,
            progress: None,
            shapes: if problem.constraints.iter().any(|c| c.reads_path_shape()) {
                Shapes::First
            } else {
                Shapes::None
            },
        }
    }

    /// The same merit, reporting progress to `progress`.
    pub fn with_progress(mut self, progress: Option<ProgressSink<'a>>) -> Self {
        self.progress = progress;
        self
    }

    /// A merit of the same problem, space and objective with nothing recorded and no
    /// progress reports, which keeps every trial it records for [`Merit::absorb`].
    pub fn fork(&self) -> Merit<'a> {
        Merit {
            problem: self.problem,
            space: self.space,
            objective: self.objective,
            evaluations: Arc::new(AtomicUsize::new(0)),
            record: Mutex::new(Record::default()),
            journal: Some(Mutex::new(Vec::new())),
            progress: None,
            shapes: self.shapes,
        }
    }

    /// Record here, in their order, the trials `fork` recorded (as if each had been recorded
    /// here when it was made); the evaluations recorded here before them.
    pub fn absorb(&self, fork: Merit<'_>) -> usize {
        let before = self.evaluations();
        let trials = fork
            .journal
            .map(|j| j.into_inner().unwrap_or_else(PoisonError::into_inner))
            .unwrap_or_default();
        for trial in &trials {
            self.record(trial);
        }
        before
    }

    /// Evaluations recorded so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations.load(Ordering::SeqCst)
    }

    /// The count of evaluations recorded, shared (a history observer reads it).
    pub fn evaluation_counter(&self) -> Arc<AtomicUsize> {
        self.evaluations.clone()
    }

    /// Everything recorded so far (held locked while the guard lives).
    pub fn recorded(&self) -> MutexGuard<'_, Record> {
        self.record.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Evaluate the design at `unit` (clamped into the box) without recording it.
    pub fn design(&self, unit: &[f64]) -> Result<Evaluation, crate::evaluate::EvaluationError> {
        self.design_with(unit, self.shapes)
    }

    /// [`Merit::design`] with every traced path's shape and its margins as they are (not
    /// held at `robust_k` standard deviations): the design a report shows.
    pub fn shown(&self, unit: &[f64]) -> Result<Evaluation, crate::evaluate::EvaluationError> {
        let inside = self.space.clamp(unit);
        let spec = self.space.spec(&self.problem.mechanism, &inside);
        let settings = self.space.settings(&self.problem.analysis, &inside);
        evaluate_with_loads(
            &spec,
            &self.problem.constraints,
            &settings,
            self.problem.loads.as_ref(),
            Shapes::All,
        )
    }

    fn design_with(
        &self,
        unit: &[f64],
        shapes: Shapes,
    ) -> Result<Evaluation, crate::evaluate::EvaluationError> {
        let inside = self.space.clamp(unit);
        let spec = self.space.spec(&self.problem.mechanism, &inside);
        let settings = self.space.settings(&self.problem.analysis, &inside);
        self.evaluate(&spec, &settings, shapes)
    }

    /// One design at one sampling (frequency), under the problem's constraints and loads.
    /// With `[tolerance] robust_k`, each margin is held at that many linearised standard
    /// deviations ([`crate::evaluate::tolerance::robust_margins`]).
    fn evaluate(
        &self,
        spec: &crate::problem::MechanismSpec,
        settings: &crate::problem::AnalysisSettings,
        shapes: Shapes,
    ) -> Result<Evaluation, crate::evaluate::EvaluationError> {
        let mut ev = evaluate_with_loads(
            spec,
            &self.problem.constraints,
            settings,
            self.problem.loads.as_ref(),
            shapes,
        )?;
        if let Some(tolerance) = &self.problem.tolerance {
            if let Some(k) = tolerance.robust_k {
                use crate::evaluate::tolerance::{robust_margins, Setting};
                let setting = Setting {
                    problem: self.problem,
                    settings,
                    shapes,
                };
                ev.margins = robust_margins(&setting, spec, tolerance, &ev.margins, k);
            }
        }
        Ok(ev)
    }

    /// Evaluate and record one point.
    pub fn trial(&self, unit: &[f64]) -> Trial {
        self.assess(unit).0
    }

    /// Evaluate and record one point, keeping the evaluation (`None` when the design cannot be
    /// assembled over the whole turn).
    pub fn assess(&self, unit: &[f64]) -> (Trial, Option<Evaluation>) {
        let measured = self.measure(unit);
        self.record(&measured.0);
        measured
    }

    /// Evaluate the points of `units` in parallel, then record them one by one in their
    /// order: the same record, evaluation count and progress as [`Merit::assess`] on each in
    /// turn, for any number of threads.
    pub fn assess_all(&self, units: &[Vec<f64>]) -> Vec<(Trial, Option<Evaluation>)> {
        let measured = self.measure_all(units);
        for (trial, _) in &measured {
            self.record(trial);
        }
        measured
    }

    /// [`Merit::assess_all`] keeping only the trials (each evaluation dropped where it was
    /// made).
    pub fn trials_all(&self, units: &[Vec<f64>]) -> Vec<Trial> {
        let trials: Vec<Trial> = units.par_iter().map(|u| self.measure(u).0).collect();
        for trial in &trials {
            self.record(trial);
        }
        trials
    }

    /// [`Merit::measure`] of every point of `units`, in parallel, in their order; nothing is
    /// recorded.
    pub fn measure_all(&self, units: &[Vec<f64>]) -> Vec<(Trial, Option<Evaluation>)> {
        units.par_iter().map(|u| self.measure(u)).collect()
    }

    /// Evaluate one point (clamped into the box, the distance outside penalised) without
    /// recording it: a pure computation, safe on any thread. The evaluation is `None` when
    /// the design cannot be assembled over the whole turn.
    pub fn measure(&self, unit: &[f64]) -> (Trial, Option<Evaluation>) {
        let inside = self.space.clamp(unit);
        let outside: f64 = unit.iter().zip(&inside).map(|(u, c)| (u - c).abs()).sum();
        let spec = self.space.spec(&self.problem.mechanism, &inside);
        let (trial, evaluation) = match self.evaluate(
            &spec,
            &self.space.settings(&self.problem.analysis, &inside),
            self.shapes,
        ) {
            Ok(ev) => {
                let objective = ev.objective(self.objective);
                let violation: f64 = ev.margins.iter().map(|m| (-m.margin).max(0.0)).sum();
                let trial = if objective.is_finite() && violation.is_finite() {
                    Trial {
                        unit: inside,
                        merit: self.sense() * objective + PENALTY * (violation + outside),
                        objective: Some(objective),
                        feasible: ev.feasible(),
                    }
                } else {
                    // It closes, but its objective or a margin cannot be found (a figure
                    // missing at this design, a margin's spread unknown): never feasible,
                    // never best, and worse than any design that can be judged.
                    Trial {
                        unit: inside,
                        merit: UNASSEMBLED + PENALTY * outside,
                        objective: None,
                        feasible: false,
                    }
                };
                (trial, Some(ev))
            }
            Err(_) => {
                let slack = assembly_slack_mm(&spec, self.problem.analysis.steps);
                let trial = Trial {
                    unit: inside,
                    merit: UNASSEMBLED + PENALTY * ((-slack).max(0.0) + outside),
                    objective: None,
                    feasible: false,
                };
                (trial, None)
            }
        };
        (trial, evaluation)
    }

    /// Record `trial` as the next evaluation: count it, keep it if it is the best by merit or
    /// the best feasible one (the first recorded wins a tie), and report progress.
    pub fn record(&self, trial: &Trial) {
        let mut record = self.recorded();
        let evaluations = self.evaluations.fetch_add(1, Ordering::SeqCst) + 1;
        if let Some(journal) = &self.journal {
            journal
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .push(trial.clone());
        }
        self.remember(&mut record, trial, evaluations);
    }

    /// +1 for a minimised objective, -1 for a maximised one: merit = sense * objective + ...
    pub fn sense(&self) -> f64 {
        if self.objective.maximizes() {
            -1.0
        } else {
            1.0
        }
    }

    fn remember(&self, record: &mut Record, trial: &Trial, evaluations: usize) {
        let mut improved = false;
        if record
            .best_merit
            .as_ref()
            .is_none_or(|b| trial.merit < b.merit)
        {
            record.best_merit = Some(trial.clone());
        }
        if let (true, Some(objective)) = (trial.feasible, trial.objective) {
            let better = |b: &Trial| {
                let best = b.objective.unwrap_or(f64::NAN);
                if self.objective.maximizes() {
                    objective > best
                } else {
                    objective < best
                }
            };
            if record.best_feasible.as_ref().is_none_or(better) {
                record.best_feasible = Some(trial.clone());
                record.feasible_progress.push((evaluations, objective));
                improved = true;
            }
        }
        if let Some(report) = self.progress {
            if improved || evaluations.is_multiple_of(PROGRESS_EVERY) {
                report(&Progress {
                    evaluations,
                    best_feasible: record.best_feasible.as_ref().and_then(|t| t.objective),
                });
            }
        }
    }
}

/// The merit as an argmin problem, borrowed for one solver run.
pub struct MeritProblem<'m, 'a>(pub &'m Merit<'a>);

impl CostFunction for MeritProblem<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, unit: &Vec<f64>) -> Result<f64, Error> {
        Ok(self.0.trial(unit).merit)
    }

    /// A swarm's particles, evaluated in parallel and recorded in their order
    /// ([`Merit::trials_all`]).
    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, Error>
    where
        P: std::borrow::Borrow<Vec<f64>> + SyncAlias,
        f64: SendAlias,
        Self: SyncAlias,
    {
        let units: Vec<Vec<f64>> = params.iter().map(|p| p.borrow().clone()).collect();
        Ok(self.0.trials_all(&units).iter().map(|t| t.merit).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(merit: f64, objective: Option<f64>, feasible: bool) -> Trial {
        Trial {
            unit: vec![merit],
            merit,
            objective,
            feasible,
        }
    }

    /// Two starts recorded apart and absorbed in start order leave the record a search that
    /// recorded every trial here in that order would have: by hand, with a maximised
    /// objective (merit = -objective + penalty) and ties that the first recorded wins.
    #[test]
    fn absorbed_forks_record_as_if_recorded_in_order() {
        let text = include_str!("../../problems/seed003_single_crank.toml");
        let problem = Problem::parse(text, "seed003_single_crank.toml").unwrap();
        let spec = problem.optimize.as_ref().unwrap();
        assert!(spec.objective.maximizes());
        let space = SearchSpace::new(&spec.variables);
        let merit = Merit::new(&problem, &space, spec.objective);
        // Evaluation 1, here: feasible, objective 3.
        merit.record(&trial(-3.0, Some(3.0), true));
        // Evaluations 2 and 3, the first start: an infeasible design of merit -4 (the best
        // merit from here on), then a feasible one of objective 3.5.
        let first = merit.fork();
        first.record(&trial(-4.0, Some(5.0), false));
        first.record(&trial(-3.5, Some(3.5), true));
        // Evaluations 4 to 6, the second start: a merit tying -4 (not kept), a feasible
        // objective 3.5 tying the best (not kept), then 3.75.
        let second = merit.fork();
        second.record(&trial(-4.0, Some(4.0), false));
        second.record(&trial(-3.5, Some(3.5), true));
        second.record(&trial(-3.75, Some(3.75), true));
        // Apart, each start counts from 1.
        assert_eq!(first.evaluations(), 2);
        assert_eq!(
            second.recorded().feasible_progress,
            vec![(2, 3.5), (3, 3.75)]
        );
        assert_eq!(merit.absorb(first), 1);
        assert_eq!(merit.absorb(second), 3);
        assert_eq!(merit.evaluations(), 6);
        let record = merit.recorded();
        assert_eq!(record.best_merit, Some(trial(-4.0, Some(5.0), false)));
        assert_eq!(record.best_feasible, Some(trial(-3.75, Some(3.75), true)));
        assert_eq!(
            record.feasible_progress,
            vec![(1, 3.0), (3, 3.5), (6, 3.75)]
        );
    }
}
