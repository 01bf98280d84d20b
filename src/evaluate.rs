//! One design, everything about it: the mechanism solved over its cycle, the analysis
//! figures, every constraint margin, and the objective value. The JSON contract of
//! `analyze --json` and `design.json` is [`Figures`].

use crate::analysis::{analyze_four_bar, mobility::mobility, FourBarAnalysis};
use crate::constraints::{Constraint, Margin};
use crate::linkage::fourbar::{FourBar, FourBarLinkage};
use crate::problem::{AnalysisSettings, MechanismSpec, Objective};
use serde::Serialize;

/// A design that could be evaluated.
#[derive(Debug, Clone)]
pub struct Evaluation {
    pub spec: MechanismSpec,
    pub bar: FourBar,
    pub linkage: FourBarLinkage,
    pub analysis: FourBarAnalysis,
    pub margins: Vec<Margin>,
}

/// Why a design could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EvaluationError {
    #[error("{0}")]
    Definition(String),
    /// It cannot be assembled over the whole turn, or has no flap limits.
    #[error("{0}")]
    Analysis(String),
}

/// Evaluate one mechanism under the given constraints.
pub fn evaluate(
    spec: &MechanismSpec,
    constraints: &[Constraint],
    settings: &AnalysisSettings,
) -> Result<Evaluation, EvaluationError> {
    let MechanismSpec::FourBar(four_bar) = spec;
    let bar = four_bar.to_four_bar();
    let linkage = bar
        .linkage()
        .map_err(|e| EvaluationError::Definition(e.to_string()))?;
    let analysis = analyze_four_bar(&bar, &linkage, settings.steps)
        .map_err(|e| EvaluationError::Analysis(e.to_string()))?;
    let margins = constraints
        .iter()
        .flat_map(|c| c.four_bar_margins(&bar, &analysis))
        .collect();
    Ok(Evaluation {
        spec: spec.clone(),
        bar,
        linkage,
        analysis,
        margins,
    })
}

/// Smallest slack by which every dyad of `spec` closes over a sampled turn, mm (negative: the
/// mechanism cannot be assembled somewhere; how far it is from closing). Lets a search steer
/// out of designs that cannot be evaluated.
pub fn assembly_slack_mm(spec: &MechanismSpec, steps: usize) -> f64 {
    let MechanismSpec::FourBar(four_bar) = spec;
    let bar = four_bar.to_four_bar();
    let Ok(linkage) = bar.linkage() else {
        return f64::NEG_INFINITY;
    };
    let m = &linkage.mechanism;
    let mut position = vec![crate::linkage::Vec2::zeros(); m.point_count()];
    let mut slack = (0..steps)
        .map(|k| {
            m.closure_slack(
                std::f64::consts::TAU * k as f64 / steps as f64,
                &mut position,
            )
        })
        .fold(f64::INFINITY, f64::min);
    // Grashof: even if every sample closed, a crank that cannot turn fully fails in between.
    let terms = crate::analysis::GrashofTerms::new(bar.crank, bar.coupler, bar.rocker, bar.ground);
    if !terms.class().input_turns_fully() {
        let to_turn = terms
            .margin_to(crate::analysis::GrashofClass::CrankRocker)
            .max(terms.margin_to(crate::analysis::GrashofClass::CrankCrank));
        slack = slack.min(to_turn.min(0.0));
    }
    slack * 1e3
}

impl Evaluation {
    pub fn feasible(&self) -> bool {
        self.margins.iter().all(|m| m.satisfied)
    }

    /// The objective's value, in its unit (deg): the largest of its terms for a minimised
    /// objective, the smallest for a maximised one.
    pub fn objective(&self, objective: Objective) -> f64 {
        let terms = self.objective_terms(objective);
        let fold = if objective.maximizes() {
            f64::min
        } else {
            f64::max
        };
        terms.iter().copied().reduce(fold).unwrap_or(f64::NAN)
    }

    /// The smooth pieces of the objective (deg). A minimax objective such as the largest
    /// departure of the transmission angle from 90 deg has several; a refinement step can then
    /// treat it in epigraph form instead of differentiating across its kink.
    pub fn objective_terms(&self, objective: Objective) -> Vec<f64> {
        match objective {
            Objective::MaximizeFlapRange => vec![self.analysis.flap_range.to_degrees()],
            Objective::MinimizeTransmissionDeviation => {
                let t = &self.analysis.transmission;
                let right = 90f64.to_radians();
                vec![
                    (right - t.min.value).to_degrees(),
                    (t.max.value - right).to_degrees(),
                ]
            }
        }
    }

    pub fn figures(&self) -> Figures {
        let a = &self.analysis;
        let deg = f64::to_degrees;
        Figures {
            mechanism: self.spec.kind().to_string(),
            flap_up_deg: deg(a.flap_up.value),
            flap_down_deg: deg(a.flap_down.value),
            flap_range_deg: deg(a.flap_range),
            flap_up_crank_angle_deg: deg(a.flap_up.angle),
            flap_down_crank_angle_deg: deg(a.flap_down.angle),
            transmission_angle_min_deg: deg(a.transmission.min.value),
            transmission_angle_max_deg: deg(a.transmission.max.value),
            transmission_angle_min_crank_angle_deg: deg(a.transmission.min.angle),
            transmission_angle_max_crank_angle_deg: deg(a.transmission.max.angle),
            time_ratio: a.time_ratio,
            downstroke_fraction: a.downstroke_fraction,
            grashof: a.grashof.name().to_string(),
            mobility: mobility(&self.linkage.mechanism).degrees_of_freedom(),
            constraints: self.margins.iter().map(MarginJson::from).collect(),
        }
    }
}

/// The stable JSON figures of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figures {
    pub mechanism: String,
    pub flap_up_deg: f64,
    pub flap_down_deg: f64,
    pub flap_range_deg: f64,
    pub flap_up_crank_angle_deg: f64,
    pub flap_down_crank_angle_deg: f64,
    pub transmission_angle_min_deg: f64,
    pub transmission_angle_max_deg: f64,
    pub transmission_angle_min_crank_angle_deg: f64,
    pub transmission_angle_max_crank_angle_deg: f64,
    pub time_ratio: f64,
    pub downstroke_fraction: f64,
    pub grashof: String,
    pub mobility: i64,
    pub constraints: Vec<MarginJson>,
}

/// One constraint in JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginJson {
    pub name: String,
    pub margin: f64,
    pub unit: String,
    pub satisfied: bool,
}

impl From<&Margin> for MarginJson {
    fn from(m: &Margin) -> Self {
        MarginJson {
            name: m.name.clone(),
            margin: m.margin,
            unit: m.unit.to_string(),
            satisfied: m.satisfied,
        }
    }
}
