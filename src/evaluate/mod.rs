//! One design, everything about it: its model, its one sampled cycle, the analysis's figure
//! table (with the loads' figures when the problem describes a wing), every constraint margin
//! and the objective. [`json`] is the stable JSON of one design, read off the figure table.

pub mod free_flight;
pub mod json;
pub mod loads;
pub mod map;
pub mod sweep;
pub mod tolerance;
pub mod unfold_sweep;

use crate::analysis::{analyze, Analysis, AnalysisError, GrashofClass, GrashofTerms, Shapes};
use crate::constraints::{Constraint, Margin};
use crate::linkage::Vec2;
use crate::model::{crank_loop, Model};
use crate::motion::Motion;
use crate::problem::{AnalysisSettings, FieldError, LoadSpec, MechanismSpec, Objective, Problem};
pub use loads::{Loads, LoadsError};

/// A design that could be evaluated.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Its dimensions as a problem file writes them.
    pub spec: MechanismSpec,
    /// Its model.
    pub model: Model,
    /// Its one sampled cycle.
    pub motion: Motion,
    /// The figure table (the loads' figures included) and the traced paths.
    pub analysis: Analysis,
    /// Aerodynamic loads, crank torque and power, when the problem describes a wing.
    pub loads: Option<Loads>,
    /// Every constraint's margins.
    pub margins: Vec<Margin>,
}

/// Why a design could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EvaluationError {
    /// Its dimensions do not make a mechanism.
    #[error("{0}")]
    Definition(#[from] FieldError),
    /// It cannot be placed somewhere on the cycle, or its integrated drive has no steady
    /// state.
    #[error("{0}")]
    Motion(#[from] crate::motion::MotionError),
    /// Its figures cannot be found.
    #[error("{0}")]
    Analysis(#[from] AnalysisError),
    /// Its loads cannot be found.
    #[error("{0}")]
    Loads(#[from] LoadsError),
    /// A design of an unfold sweep cannot be simulated.
    #[error("unfold sweep: {0}")]
    Sweep(String),
    /// The free flight cannot be simulated.
    #[error("simulation: {0}")]
    Flight(String),
}

/// Evaluate one mechanism of `problem` (its constraints, sampling and, when it describes a
/// wing, its loads), with every traced path's shape.
pub fn evaluate_in(spec: &MechanismSpec, problem: &Problem) -> Result<Evaluation, EvaluationError> {
    evaluate_with_loads(
        spec,
        &problem.constraints,
        &problem.analysis,
        problem.loads.as_ref(),
        Shapes::All,
    )
}

/// Evaluate one mechanism under the given constraints, without loads, with every traced
/// path's shape.
pub fn evaluate(
    spec: &MechanismSpec,
    constraints: &[Constraint],
    settings: &AnalysisSettings,
) -> Result<Evaluation, EvaluationError> {
    evaluate_with_loads(spec, constraints, settings, None, Shapes::All)
}

/// Evaluate one mechanism under the given constraints, with the loads of `load_spec` when
/// given and the shapes of the traced paths `shapes` asks for.
pub fn evaluate_with_loads(
    spec: &MechanismSpec,
    constraints: &[Constraint],
    settings: &AnalysisSettings,
    load_spec: Option<&LoadSpec>,
    shapes: Shapes,
) -> Result<Evaluation, EvaluationError> {
    let model = spec.build()?;
    let motion = Motion::sample(
        &model,
        settings.steps,
        settings.frequency_hz,
        load_spec.is_some(),
    )?;
    let mut analysis = analyze(&model, &motion, shapes)?;
    if let Some(target) = &settings.target_path {
        crate::analysis::match_target(
            &model,
            &motion,
            &mut analysis,
            target,
            shapes == Shapes::All,
        );
    }
    let loads = load_spec
        .map(|l| loads::loads(&model, &motion, &analysis.figures, l))
        .transpose()?;
    if let (Some(loads), Some(spec)) = (&loads, load_spec) {
        let figures = loads.figures(spec).into_iter();
        analysis
            .figures
            .extend(figures.map(|f| f.from(crate::analysis::Origin::Loads)));
    }
    let margins = constraints
        .iter()
        .flat_map(|c| c.margins(&analysis.figures, &analysis.traces))
        .collect();
    Ok(Evaluation {
        spec: spec.clone(),
        model,
        motion,
        analysis,
        loads,
        margins,
    })
}

/// Smallest slack by which every dyad of `spec` closes over a sampled turn, mm (negative: the
/// mechanism cannot be assembled somewhere; how far it is from closing). Every crank loop
/// whose crank cannot turn fully counts too, by its margin to a class that turns. Lets a
/// search steer out of designs that cannot be evaluated.
pub fn assembly_slack_mm(spec: &MechanismSpec, steps: usize) -> f64 {
    let Ok(model) = spec.build() else {
        return f64::NEG_INFINITY;
    };
    let mechanism = &model.mechanism;
    let mut position = vec![Vec2::zeros(); mechanism.point_count()];
    let mut slack = (0..steps)
        .map(|k| {
            mechanism.closure_slack(
                std::f64::consts::TAU * k as f64 / steps as f64,
                &mut position,
            )
        })
        .fold(f64::INFINITY, f64::min);
    // Even if every sample closed, a crank that cannot turn fully fails in between.
    for p in crate::linkage::signals::dyads(mechanism) {
        let Some(([a, h, b, g], _)) = crank_loop(mechanism, p) else {
            continue;
        };
        let terms = GrashofTerms::new(a, h, b, g);
        if !terms.class().input_turns_fully() {
            let to_turn = terms
                .margin_to(GrashofClass::CrankRocker)
                .max(terms.margin_to(GrashofClass::CrankCrank));
            slack = slack.min(to_turn.min(0.0));
        }
    }
    slack * 1e3
}

impl Evaluation {
    /// Whether every margin is satisfied.
    pub fn feasible(&self) -> bool {
        self.margins.iter().all(|m| m.satisfied)
    }

    /// The figure table.
    pub fn figures(&self) -> &crate::analysis::Figures {
        &self.analysis.figures
    }

    /// The objective's value, in its unit: the largest of its terms for a minimised objective,
    /// the smallest for a maximised one.
    pub fn objective(&self, objective: Objective) -> f64 {
        let terms = self.objective_terms(objective);
        let fold = if objective.maximizes() {
            f64::min
        } else {
            f64::max
        };
        terms.iter().copied().reduce(fold).unwrap_or(f64::NAN)
    }

    /// The smooth pieces of the objective, in its unit. A minimax objective such as the largest
    /// departure of the transmission angle from 90 deg has several (two per loop); a
    /// refinement step can then treat it in epigraph form instead of differentiating across
    /// its kink.
    pub fn objective_terms(&self, objective: Objective) -> Vec<f64> {
        let figures = &self.analysis.figures;
        if objective == Objective::MinimizePathError {
            let value = ["path_error_rms", "shape_error"]
                .iter()
                .find_map(|q| figures.get(q))
                .map_or(f64::NAN, |f| f.shown().unwrap_or(f64::NAN));
            return vec![value];
        }
        match objective.quantity() {
            Some(quantity) => {
                let value = figures.get(quantity).and_then(|f| f.shown());
                value.into_iter().collect()
            }
            None => {
                let right = 90f64.to_radians();
                figures
                    .loops()
                    .into_iter()
                    .flat_map(|name| {
                        let si = |q: &str| {
                            figures
                                .of_loop(name, q)
                                .and_then(|f| f.si())
                                .unwrap_or(f64::NAN)
                        };
                        [
                            (right - si("transmission_angle_min")).to_degrees(),
                            (si("transmission_angle_max") - right).to_degrees(),
                        ]
                    })
                    .collect()
            }
        }
    }

    /// The stable JSON of this design ([`json::figures`]).
    pub fn figures_json(&self) -> serde_json::Value {
        json::figures(self)
    }
}
