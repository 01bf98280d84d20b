//! The function every optimiser minimises: the objective (negated when maximised) plus an
//! exact penalty on constraint violation, evaluated on the unit box of the design space. It
//! also records every evaluation, so the best feasible design seen by any optimiser is kept.

use super::space::SearchSpace;
use crate::analysis::Shapes;
use crate::evaluate::{assembly_slack_mm, evaluate_with_loads, Evaluation};
use crate::problem::{Objective, Problem};
use argmin::core::{CostFunction, Error};
use std::cell::{Cell, RefCell};
use std::rc::Rc;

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

/// The penalised objective over the unit box.
pub struct Merit<'a> {
    /// The problem whose designs are evaluated.
    pub problem: &'a Problem,
    /// The design space.
    pub space: &'a SearchSpace,
    /// What is optimised.
    pub objective: Objective,
    /// Evaluations made so far, shared with the history observers.
    pub evaluations: Rc<Cell<usize>>,
    /// Everything seen so far.
    pub record: RefCell<Record>,
    /// Told of the search's progress every [`PROGRESS_EVERY`] evaluations and at each new
    /// best feasible design.
    pub progress: Option<&'a dyn Fn(&Progress)>,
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
            evaluations: Rc::new(Cell::new(0)),
            record: RefCell::new(Record::default()),
            progress: None,
            shapes: if problem.constraints.iter().any(|c| c.reads_path_shape()) {
                Shapes::First
            } else {
                Shapes::None
            },
        }
    }

    /// The same merit, reporting progress to `progress`.
    pub fn with_progress(mut self, progress: Option<&'a dyn Fn(&Progress)>) -> Self {
        self.progress = progress;
        self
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
        let n = self.evaluations.get() + 1;
        self.evaluations.set(n);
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
        self.remember(&trial, n);
        (trial, evaluation)
    }

    /// +1 for a minimised objective, -1 for a maximised one: merit = sense * objective + ...
    pub fn sense(&self) -> f64 {
        if self.objective.maximizes() {
            -1.0
        } else {
            1.0
        }
    }

    fn remember(&self, trial: &Trial, evaluations: usize) {
        let mut record = self.record.borrow_mut();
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
}
