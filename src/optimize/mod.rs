//! Design search: a problem's design variables are searched by the chosen optimiser over the
//! penalised objective ([`merit`]); the best feasible design seen is then moved onto the
//! boundary of any constraint it had to cross ([`Study::run`]), so active constraints hold
//! exactly and an infeasible design is never reported as feasible. With two or three
//! objectives, NSGA-II finds their Pareto front instead ([`front`]), and the front's knee is
//! the design reported.

pub mod compare;
pub mod drivers;
pub mod front;
pub mod gpso;
pub mod history;
pub mod landing;
pub mod least_squares;
pub mod merit;
pub mod nsga2;
pub mod pareto;
pub mod space;
pub mod sqp;

use crate::constraints::Margin;
use crate::evaluate::{evaluate_in, Evaluation, EvaluationError};
use crate::problem::synthesis::WantedMotion;
use crate::problem::{MechanismSpec, OptimizerSpec, Problem};
use crate::synthesis::freudenstein::{StructuralErrorSample, Synthesis, SynthesisError};
use drivers::Search;
use history::HistoryPoint;
use merit::Merit;
pub use merit::{Progress, ProgressSink};
use serde::Serialize;
use space::SearchSpace;
use std::borrow::Cow;
use std::time::{Duration, Instant};

/// Margins within this distance of zero (in their own unit: deg, mm, ratio, N or a fraction) are reported
/// as active.
pub const ACTIVE_TOLERANCE: f64 = 1e-4;

/// A problem analysed, and optimised when it asks for it.
#[derive(Debug, Clone)]
pub struct Study {
    /// The problem as studied (with the synthesised four-bar, when it has a `[synthesis]`
    /// section).
    pub problem: Problem,
    /// The nominal design's evaluation.
    pub nominal: Evaluation,
    /// The design search, when the problem has an `optimize` section.
    pub search: Option<SearchResult>,
    /// The reported design's loads at the problem's sweep of operating points.
    pub sweep: Vec<crate::evaluate::sweep::SweepPoint>,
    /// The reported design's map over two of its keys, when the problem has a `[map]`.
    pub map: Option<crate::evaluate::map::Map>,
    /// The reported design's unfold sweeps, one per `[[unfold_sweep]]`.
    pub unfold_sweeps: Vec<crate::evaluate::unfold_sweep::UnfoldSweep>,
    /// The reported design flown freely, when the problem has a `[simulation]`.
    pub flight: Option<crate::evaluate::free_flight::FreeFlight>,
    /// The four-bar synthesised from the problem's `[synthesis]` section: it is the nominal
    /// design (and `problem.mechanism` carries its lengths and circuit).
    pub synthesis: Option<SynthesisOutcome>,
    /// The reported design's manufacturing tolerance, when the problem has a `[tolerance]`.
    pub tolerance: Option<crate::evaluate::tolerance::ToleranceAnalysis>,
}

/// Crank-angle samples of the structural error over a target's input range.
pub const STRUCTURAL_ERROR_SAMPLES: usize = 721;

/// A synthesised function generator and how well it does what was wanted.
#[derive(Debug, Clone)]
pub struct SynthesisOutcome {
    /// The coefficients (with their residuals, active bounds and solver status), lengths and
    /// circuit.
    pub synthesis: Synthesis,
    /// At each precision pair: the crank angle, the rocker angle wanted and the linkage's.
    pub pairs: Vec<StructuralErrorSample>,
    /// The structural error over the input range: a target sampled at
    /// [`STRUCTURAL_ERROR_SAMPLES`] equally spaced crank angles; for explicit pairs, the pairs
    /// themselves in crank-angle order (the wanted function is known nowhere else).
    pub curve: Vec<StructuralErrorSample>,
    /// The file's names of the length bounds the fit sits on (`crank_mm.min`, ...).
    pub active_bounds: Vec<&'static str>,
}

impl SynthesisOutcome {
    /// Synthesise the four-bar of `spec` and measure its structural error.
    pub fn of(spec: &crate::problem::SynthesisSpec) -> Result<SynthesisOutcome, SynthesisError> {
        let synthesis = spec.synthesize()?;
        let points = spec.precision_points();
        let pairs = synthesis.at_points(&points)?;
        let curve = match &spec.wanted {
            WantedMotion::Sine(target) => synthesis.structural_error(
                |crank| target.rocker_angle(crank),
                target.from,
                target.to,
                STRUCTURAL_ERROR_SAMPLES,
            )?,
            WantedMotion::Pairs(_) => {
                let mut sorted = pairs.clone();
                sorted.sort_by(|a, b| a.input.total_cmp(&b.input));
                sorted
            }
        };
        Ok(SynthesisOutcome {
            active_bounds: spec.active_bounds(&synthesis),
            synthesis,
            pairs,
            curve,
        })
    }

    /// Largest absolute structural error over the assembled samples of the curve, radians
    /// (`None` if none assembles).
    pub fn max_structural_error(&self) -> Option<f64> {
        self.curve
            .iter()
            .filter_map(|s| s.error())
            .map(f64::abs)
            .reduce(f64::max)
    }

    /// Root-mean-square structural error over the assembled samples of the curve, radians.
    pub fn rms_structural_error(&self) -> Option<f64> {
        let errors: Vec<f64> = self.curve.iter().filter_map(|s| s.error()).collect();
        (!errors.is_empty())
            .then(|| (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt())
    }

    /// Samples of the curve at which the linkage cannot be assembled.
    pub fn unassembled_samples(&self) -> usize {
        self.curve.iter().filter(|s| s.actual.is_none()).count()
    }
}

/// `problem` with its mechanism replaced by the four-bar its `[synthesis]` section gives, and
/// that synthesis (the problem unchanged without one).
fn synthesised(
    problem: &Problem,
) -> Result<(Cow<'_, Problem>, Option<SynthesisOutcome>), StudyError> {
    let (Some(spec), Some(four_bar)) = (&problem.synthesis, problem.mechanism.four_bar()) else {
        return Ok((Cow::Borrowed(problem), None));
    };
    let outcome = SynthesisOutcome::of(spec).map_err(StudyError::Synthesis)?;
    let mut synthesised = problem.clone();
    synthesised.mechanism = MechanismSpec::FourBar(spec.apply(four_bar, &outcome.synthesis));
    Ok((Cow::Owned(synthesised), Some(outcome)))
}

/// What the design search found.
#[derive(Debug, Clone)]
pub struct SearchResult {
    /// The reported design's evaluation, with every traced path's shape.
    pub best: Evaluation,
    /// The reported design's objective, in its unit.
    pub objective: f64,
    /// Whether the reported design satisfies every constraint.
    pub feasible: bool,
    /// The reported design's variables, in the problem's order.
    pub variables: Vec<VariableValue>,
    /// The optimiser's kind, as written in files.
    pub optimizer: String,
    /// The seed every stochastic choice followed.
    pub seed: u64,
    /// Optimiser runs made, the polishing Nelder-Mead runs included.
    pub runs: usize,
    /// Designs evaluated.
    pub evaluations: usize,
    /// Wall time of the whole search.
    pub wall_time: Duration,
    /// Every iteration of every run.
    pub history: Vec<HistoryPoint>,
    /// (evaluations, best feasible objective) at each improvement.
    pub feasible_progress: Vec<(usize, f64)>,
    /// The Pareto front, for a search of several objectives (`best` is its chosen design).
    pub pareto: Option<front::ParetoFront>,
}

/// A design variable's value at the optimum, in file units.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableValue {
    /// The variable's name (a mechanism key, or the frequency).
    pub name: String,
    /// Its value, in the key's unit.
    pub value: f64,
    /// Its lower bound, in the key's unit.
    pub min: f64,
    /// Its upper bound, in the key's unit.
    pub max: f64,
    /// "lower", "upper" or none.
    pub at_bound: Option<&'static str>,
}

impl SearchResult {
    /// Margins of the best design that are active (within [`ACTIVE_TOLERANCE`] of zero).
    pub fn active_constraints(&self) -> Vec<&Margin> {
        self.best
            .margins
            .iter()
            .filter(|m| m.is_active(ACTIVE_TOLERANCE))
            .collect()
    }
}

/// Why a study cannot be run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StudyError {
    /// The nominal design cannot be evaluated.
    #[error("nominal design: {0}")]
    Nominal(EvaluationError),
    /// The reported design cannot be evaluated at one of the sweep's operating points.
    #[error("sweep: {0}")]
    Sweep(EvaluationError),
    /// The `[synthesis]` section gives no four-bar.
    #[error("synthesis: {0}")]
    Synthesis(SynthesisError),
}

impl Study {
    /// Whether the design the study reports satisfies every constraint: the search's best
    /// when there is a search, else the nominal design.
    pub fn reported_feasible(&self) -> bool {
        self.search
            .as_ref()
            .map_or_else(|| self.nominal.feasible(), |s| s.feasible)
    }

    /// Analyse the nominal design (first synthesised, when the problem has a `[synthesis]`
    /// section) and, when the problem has an `optimize` section, search from it.
    ///
    /// ```
    /// use flapsynth::{Problem, Study};
    ///
    /// let text = r#"
    /// name = "sketch"
    /// [mechanism]
    /// kind = "four_bar"
    /// crank_mm = 13
    /// coupler_mm = 64
    /// rocker_mm = 31
    /// ground_mm = 58
    /// ground_angle_deg = 90
    /// circuit = "crossed"
    ///
    /// [[constraints]]
    /// kind = "transmission_angle"
    /// min_deg = 40
    /// max_deg = 140
    /// "#;
    /// let study = Study::run(&Problem::parse(text, "sketch.toml")?)?;
    /// let least = study.nominal.figures().shown("transmission_angle_min").unwrap();
    /// let margin = &study.nominal.margins[0];
    /// assert_eq!(margin.name, "transmission_angle_min");
    /// assert!((margin.margin - (least - 40.0)).abs() < 1e-12 && margin.satisfied);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn run(problem: &Problem) -> Result<Study, StudyError> {
        Study::run_with_progress(problem, None)
    }

    /// [`Study::run`], telling `progress` how the search goes.
    pub fn run_with_progress(
        problem: &Problem,
        progress: Option<ProgressSink<'_>>,
    ) -> Result<Study, StudyError> {
        Study::make(problem, true, Extras::All, progress)
    }

    /// Only the nominal design (synthesised first, with a `[synthesis]` section).
    pub fn analyze(problem: &Problem) -> Result<Study, StudyError> {
        Study::make(problem, false, Extras::All, None)
    }

    /// The reported design alone: the nominal one and, when `search` is asked and the file
    /// has an `[optimize]` section, the search's best, without the sweeps, map, unfolding
    /// sweeps and free flight the report adds (what an export of the design needs).
    pub fn design_only(problem: &Problem, search: bool) -> Result<Study, StudyError> {
        Study::make(problem, search, Extras::None, None)
    }

    fn make(
        problem: &Problem,
        with_search: bool,
        extras: Extras,
        progress: Option<ProgressSink<'_>>,
    ) -> Result<Study, StudyError> {
        let (problem, synthesis) = synthesised(problem)?;
        let problem = problem.as_ref();
        let nominal = evaluate_in(&problem.mechanism, problem).map_err(StudyError::Nominal)?;
        let search = match (&problem.optimize, with_search) {
            (Some(_), true) => Some(search(problem, &nominal, progress)),
            _ => None,
        };
        let shown = search.as_ref().map_or(&nominal, |s| &s.best);
        let (sweep, map, unfold_sweeps, flight) = match extras {
            Extras::All => (
                sweep_of(problem, shown)?,
                map_of(problem, shown),
                unfold_sweeps_of(problem, shown)?,
                flight_of(problem, shown)?,
            ),
            Extras::None => (Vec::new(), None, Vec::new(), None),
        };
        let mut study = Study {
            problem: problem.clone(),
            nominal,
            search,
            sweep,
            map,
            unfold_sweeps,
            flight,
            synthesis,
            tolerance: None,
        };
        // A run's report shows it; `analyze` (no search asked) does not draw builds.
        if extras == Extras::All && with_search {
            study.tolerance = study
                .tolerance_analysis(None)
                .transpose()
                .map_err(StudyError::Nominal)?;
        }
        Ok(study)
    }

    /// The manufacturing tolerance of the reported design (the search's best, else the
    /// nominal one) with `samples` builds (the section's without), or `None` without a
    /// `[tolerance]` section.
    pub fn tolerance_analysis(
        &self,
        samples: Option<usize>,
    ) -> Option<Result<crate::evaluate::tolerance::ToleranceAnalysis, EvaluationError>> {
        use crate::evaluate::tolerance::{analyse, Setting};
        let tolerance = self.problem.tolerance.as_ref()?;
        let (settings, spec, design) = self.tolerance_design();
        let setting = Setting::of(&self.problem, &settings);
        Some(analyse(
            &setting,
            spec,
            tolerance,
            samples.unwrap_or(tolerance.samples),
            design,
        ))
    }
}

impl Study {
    /// The design a tolerance analysis draws builds of: its sampling (at the search's
    /// frequency, where the search sets one), the design (the search's best, else the nominal
    /// one) and what it is called.
    pub fn tolerance_design(
        &self,
    ) -> (
        crate::problem::AnalysisSettings,
        &MechanismSpec,
        &'static str,
    ) {
        let mut settings = self.problem.analysis.clone();
        match &self.search {
            Some(search) => {
                for v in &search.variables {
                    if v.name == crate::problem::FREQUENCY_VARIABLE {
                        settings.frequency_hz = v.value;
                    }
                }
                (settings, &search.best.spec, "optimum")
            }
            None => (settings, &self.nominal.spec, "nominal design"),
        }
    }
}

/// Whether a study adds the report's sweeps, map, unfolding sweeps and free flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Extras {
    All,
    None,
}

/// The problem's free flight of the design `shown`.
fn flight_of(
    problem: &Problem,
    shown: &Evaluation,
) -> Result<Option<crate::evaluate::free_flight::FreeFlight>, StudyError> {
    problem
        .simulation
        .as_ref()
        .map(|spec| crate::evaluate::free_flight::free_flight(spec, &shown.model))
        .transpose()
        .map_err(StudyError::Nominal)
}

/// The problem's unfold sweeps of the design `shown`.
fn unfold_sweeps_of(
    problem: &Problem,
    shown: &Evaluation,
) -> Result<Vec<crate::evaluate::unfold_sweep::UnfoldSweep>, StudyError> {
    crate::evaluate::unfold_sweep::unfold_sweeps(&shown.spec, &problem.unfold_sweeps)
        .map_err(StudyError::Nominal)
}

/// The problem's map of the design `shown` (`None` without a `[map]`).
fn map_of(problem: &Problem, shown: &Evaluation) -> Option<crate::evaluate::map::Map> {
    let spec = problem.map.as_ref()?;
    Some(crate::evaluate::map::map(problem, &shown.spec, spec))
}

/// The problem's sweep of operating points for the design `shown` (empty without one).
fn sweep_of(
    problem: &Problem,
    shown: &Evaluation,
) -> Result<Vec<crate::evaluate::sweep::SweepPoint>, StudyError> {
    match &problem.sweep {
        Some(s) => {
            crate::evaluate::sweep::sweep(&shown.spec, problem, s).map_err(StudyError::Sweep)
        }
        None => Ok(Vec::new()),
    }
}

fn search(
    problem: &Problem,
    nominal: &Evaluation,
    progress: Option<ProgressSink<'_>>,
) -> SearchResult {
    let spec = problem
        .optimize
        .as_ref()
        .expect("search needs an optimize section");
    let started = Instant::now();
    let space = SearchSpace::new(&spec.variables);
    let mut search =
        Search::new(Merit::new(problem, &space, spec.objective).with_progress(progress));
    let nominal_unit = space.nominal_unit(&problem.mechanism, problem.analysis.frequency_hz);
    match spec.optimizer {
        OptimizerSpec::Grid {
            points_per_variable,
            polish,
        } => search.grid(points_per_variable, polish, drivers::POLISH_ITERATIONS),
        OptimizerSpec::NelderMead {
            starts,
            max_iterations,
        } => search.multi_start(nominal_unit, starts, max_iterations, spec.seed),
        OptimizerSpec::Sqp { starts } => search.multi_start_sqp(nominal_unit, starts, spec.seed),
        OptimizerSpec::ParticleSwarm {
            particles,
            iterations,
            starts,
            polish,
        } => search.swarm(
            drivers::Swarm::Particle,
            particles,
            iterations,
            starts,
            polish,
            spec.seed,
            drivers::POLISH_ITERATIONS,
        ),
        OptimizerSpec::Gpso {
            particles,
            iterations,
            starts,
            polish,
        } => search.swarm(
            drivers::Swarm::Hybrid,
            particles,
            iterations,
            starts,
            polish,
            spec.seed,
            drivers::POLISH_ITERATIONS,
        ),
        OptimizerSpec::Nsga2 {
            population,
            generations,
            front_points,
            polish,
        } => {
            let settings = front::FrontSettings {
                population,
                generations,
                front_points,
                refine: polish,
                seed: spec.seed,
            };
            let pareto = front::pareto_search(&mut search, &spec.all_objectives(), settings);
            return pareto_result(problem, spec, nominal, &space, search, pareto, started);
        }
    }
    // A positional path match is a least-squares problem: its residuals are polished before
    // landing.
    least_squares::polish(&search.merit);
    let best = landing::land(&search.merit);
    let merit = &search.merit;
    let record = merit.recorded();
    let evaluation = merit.shown(&best.unit).unwrap_or_else(|_| nominal.clone());
    let history = search.history();
    SearchResult {
        objective: evaluation.objective(spec.objective),
        feasible: best.feasible && evaluation.feasible(),
        variables: variable_values(&space, &best.unit),
        best: evaluation,
        optimizer: spec.optimizer.name().to_string(),
        seed: spec.seed,
        runs: search.runs(),
        evaluations: merit.evaluations(),
        wall_time: started.elapsed(),
        history,
        feasible_progress: record.feasible_progress.clone(),
        pareto: None,
    }
}

/// The search result of a Pareto search: its chosen design shown (never reported feasible
/// unless its evaluation is), the front beside it.
fn pareto_result(
    problem: &Problem,
    spec: &crate::problem::OptimizeSpec,
    nominal: &Evaluation,
    space: &SearchSpace,
    search: Search,
    pareto: front::ParetoFront,
    started: Instant,
) -> SearchResult {
    let merit = &search.merit;
    let chosen = pareto.designs.get(pareto.chosen);
    let unit = chosen.map_or_else(
        || {
            space
                .nominal_unit(&problem.mechanism, problem.analysis.frequency_hz)
                .unwrap_or_else(|| vec![0.5; space.dimension()])
        },
        |d| d.unit.clone(),
    );
    let evaluation = merit.shown(&unit).unwrap_or_else(|_| nominal.clone());
    let feasible = chosen.is_some_and(|d| d.feasible) && evaluation.feasible();
    let history = search.history();
    let progress = merit.recorded().feasible_progress.clone();
    SearchResult {
        objective: evaluation.objective(spec.objective),
        feasible,
        variables: variable_values(space, &unit),
        best: evaluation,
        optimizer: spec.optimizer.name().to_string(),
        seed: spec.seed,
        runs: search.runs(),
        evaluations: merit.evaluations(),
        wall_time: started.elapsed(),
        history,
        feasible_progress: progress,
        pareto: Some(pareto),
    }
}

/// The variables at `unit`, in file units, with the bound each sits on.
fn variable_values(space: &SearchSpace, unit: &[f64]) -> Vec<VariableValue> {
    let values = space.values(unit);
    space
        .variables
        .iter()
        .zip(values)
        .map(|(v, value)| {
            let span = (v.max - v.min).abs().max(1e-12);
            let at_bound = if (value - v.min).abs() <= 1e-6 * span {
                Some("lower")
            } else if (v.max - value).abs() <= 1e-6 * span {
                Some("upper")
            } else {
                None
            };
            VariableValue {
                name: v.name.clone(),
                value,
                min: v.min,
                max: v.max,
                at_bound,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    /// The progress a search reports counts its evaluations in order and ends on the best
    /// feasible objective it found; a study without a search reports nothing.
    #[test]
    fn progress_follows_the_search() {
        let text = include_str!("../../problems/seed003_single_crank.toml");
        let problem = Problem::parse(text, "seed003_single_crank.toml").unwrap();
        let seen = Mutex::new(Vec::<Progress>::new());
        let report = |p: &Progress| seen.lock().unwrap().push(*p);
        let study = Study::run_with_progress(&problem, Some(&report)).unwrap();
        let seen = seen.into_inner().unwrap();
        let search = study.search.unwrap();
        assert!(seen.len() >= search.evaluations / merit::PROGRESS_EVERY);
        assert!(seen.windows(2).all(|w| w[0].evaluations < w[1].evaluations));
        assert!(seen.last().unwrap().evaluations <= search.evaluations);
        let best = seen
            .iter()
            .filter_map(|p| p.best_feasible)
            .fold(f64::MIN, f64::max);
        // The landing may move the optimum onto its active constraints by less than 1e-6 deg.
        assert!(
            (best - search.objective).abs() < 1e-6,
            "{best} vs {}",
            search.objective
        );

        let mut analysis_only = problem.clone();
        analysis_only.optimize = None;
        let quiet = Mutex::new(0);
        let count = |_: &Progress| *quiet.lock().unwrap() += 1;
        Study::run_with_progress(&analysis_only, Some(&count)).unwrap();
        assert_eq!(quiet.into_inner().unwrap(), 0);
    }
}
