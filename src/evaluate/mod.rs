//! One design, everything about it: the mechanism solved over its cycle, the analysis
//! figures, every constraint margin, and the objective value. The JSON contract of
//! `analyze --json` and `design.json` is [`Figures`].

pub mod loads;
pub mod sweep;

use crate::analysis::bat::{analyze_bat_wing, BatWingAnalysis};
use crate::analysis::figure_eight::{PathShape, Sense};
use crate::analysis::fold::{analyze_fold_wing, FoldWingAnalysis};
use crate::analysis::linkage::{analyze_linkage, LinkageAnalysis, LinkageSignals};
use crate::analysis::{analyze_four_bar, mobility::mobility, FourBarAnalysis};
use crate::constraints::{Constraint, Margin};
use crate::linkage::bat_wing::{BatWing, BatWingLinkage};
use crate::linkage::fold_wing::{FoldWing, FoldWingLinkage};
use crate::linkage::fourbar::{FourBar, FourBarLinkage};
use crate::linkage::Mechanism;
use crate::problem::{AnalysisSettings, LoadSpec, MechanismSpec, Objective, Problem};
pub use loads::Loads;
use serde::Serialize;

/// A design that could be evaluated.
#[derive(Debug, Clone)]
pub struct Evaluation {
    pub spec: MechanismSpec,
    pub detail: Detail,
    pub margins: Vec<Margin>,
    /// Aerodynamic loads, crank torque and power, when the problem describes a wing.
    pub loads: Option<Loads>,
}

/// The mechanism-specific part of an evaluation.
#[derive(Debug, Clone)]
pub enum Detail {
    FourBar(FourBarEvaluation),
    FoldWing(FoldWingEvaluation),
    BatWing(BatWingEvaluation),
    Linkage(LinkageEvaluation),
}

/// A four-bar, solved and analysed.
#[derive(Debug, Clone)]
pub struct FourBarEvaluation {
    pub bar: FourBar,
    pub linkage: FourBarLinkage,
    pub analysis: FourBarAnalysis,
}

/// A folding wing, solved and analysed.
#[derive(Debug, Clone)]
pub struct FoldWingEvaluation {
    pub wing: FoldWing,
    pub linkage: FoldWingLinkage,
    pub analysis: FoldWingAnalysis,
}

/// A bat wing, solved and analysed.
#[derive(Debug, Clone)]
pub struct BatWingEvaluation {
    pub wing: BatWing,
    pub linkage: BatWingLinkage,
    pub analysis: BatWingAnalysis,
}

/// A linkage written point by point, solved and analysed.
#[derive(Debug, Clone)]
pub struct LinkageEvaluation {
    pub mechanism: Mechanism,
    pub signals: LinkageSignals,
    pub analysis: LinkageAnalysis,
}

impl Detail {
    pub fn mechanism(&self) -> &Mechanism {
        match self {
            Detail::Linkage(e) => &e.mechanism,
            Detail::FourBar(e) => &e.linkage.mechanism,
            Detail::FoldWing(e) => &e.linkage.mechanism,
            Detail::BatWing(e) => &e.linkage.mechanism,
        }
    }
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

/// Evaluate one mechanism of `problem` (its constraints, sampling and, when it describes a
/// wing, its loads).
pub fn evaluate_in(spec: &MechanismSpec, problem: &Problem) -> Result<Evaluation, EvaluationError> {
    evaluate_with_loads(
        spec,
        &problem.constraints,
        &problem.analysis,
        problem.loads.as_ref(),
    )
}

/// Evaluate one mechanism under the given constraints, without loads.
pub fn evaluate(
    spec: &MechanismSpec,
    constraints: &[Constraint],
    settings: &AnalysisSettings,
) -> Result<Evaluation, EvaluationError> {
    evaluate_with_loads(spec, constraints, settings, None)
}

/// Evaluate one mechanism under the given constraints, with the loads of `load_spec` when
/// given.
pub fn evaluate_with_loads(
    spec: &MechanismSpec,
    constraints: &[Constraint],
    settings: &AnalysisSettings,
    load_spec: Option<&LoadSpec>,
) -> Result<Evaluation, EvaluationError> {
    let definition =
        |e: crate::linkage::mechanism::DefinitionError| EvaluationError::Definition(e.to_string());
    let detail = match spec {
        MechanismSpec::FourBar(four_bar) => {
            let bar = four_bar.to_four_bar();
            let linkage = bar.linkage().map_err(definition)?;
            let analysis = analyze_four_bar(&bar, &linkage, settings.steps)
                .map_err(|e| EvaluationError::Analysis(e.to_string()))?;
            Detail::FourBar(FourBarEvaluation {
                bar,
                linkage,
                analysis,
            })
        }
        MechanismSpec::FoldWing(fold) => {
            let wing = fold.to_fold_wing();
            let linkage = wing.linkage().map_err(definition)?;
            let analysis =
                analyze_fold_wing(&linkage, settings.steps).map_err(EvaluationError::Analysis)?;
            Detail::FoldWing(FoldWingEvaluation {
                wing,
                linkage,
                analysis,
            })
        }
        MechanismSpec::BatWing(bat) => {
            let wing = bat.to_bat_wing();
            let linkage = wing.linkage().map_err(definition)?;
            let analysis = analyze_bat_wing(&wing, &linkage, settings.steps)
                .map_err(EvaluationError::Analysis)?;
            Detail::BatWing(BatWingEvaluation {
                wing,
                linkage,
                analysis,
            })
        }
        MechanismSpec::Linkage(linkage) => {
            let mechanism = linkage
                .mechanism()
                .map_err(|e| EvaluationError::Definition(format!("{}: {}", e.field, e.message)))?;
            let id = |name: &str| mechanism.id(name);
            let signals = LinkageSignals {
                trace: linkage.trace.iter().filter_map(|n| id(n)).collect(),
                wing: linkage
                    .wing
                    .as_ref()
                    .and_then(|w| Some((id(&w.from)?, id(&w.to)?))),
            };
            let analysis = analyze_linkage(&mechanism, &signals, settings.steps)
                .map_err(EvaluationError::Analysis)?;
            Detail::Linkage(LinkageEvaluation {
                mechanism,
                signals,
                analysis,
            })
        }
    };
    let loads = load_spec
        .map(|l| loads::loads(&detail, l, settings.frequency_hz, settings.steps))
        .transpose()
        .map_err(EvaluationError::Analysis)?;
    let margins = constraints
        .iter()
        .flat_map(|c| {
            let mut m = c.margins(&detail);
            if let (Some(l), Some(spec)) = (&loads, load_spec) {
                m.extend(c.load_margins(l, spec));
            }
            m
        })
        .collect();
    Ok(Evaluation {
        spec: spec.clone(),
        detail,
        margins,
        loads,
    })
}

/// Smallest slack by which every dyad of `spec` closes over a sampled turn, mm (negative: the
/// mechanism cannot be assembled somewhere; how far it is from closing). Lets a search steer
/// out of designs that cannot be evaluated.
pub fn assembly_slack_mm(spec: &MechanismSpec, steps: usize) -> f64 {
    let (mechanism, grashof) = match spec {
        MechanismSpec::FourBar(four_bar) => {
            let bar = four_bar.to_four_bar();
            let Ok(linkage) = bar.linkage() else {
                return f64::NEG_INFINITY;
            };
            let terms =
                crate::analysis::GrashofTerms::new(bar.crank, bar.coupler, bar.rocker, bar.ground);
            (linkage.mechanism, Some(terms))
        }
        MechanismSpec::FoldWing(fold) => match fold.to_fold_wing().linkage() {
            Ok(linkage) => (linkage.mechanism, None),
            Err(_) => return f64::NEG_INFINITY,
        },
        MechanismSpec::Linkage(linkage) => match linkage.mechanism() {
            Ok(mechanism) => (mechanism, None),
            Err(_) => return f64::NEG_INFINITY,
        },
        MechanismSpec::BatWing(bat) => {
            let wing = bat.to_bat_wing();
            match wing.linkage() {
                Ok(linkage) => (linkage.mechanism, Some(wing.drive_loop())),
                Err(_) => return f64::NEG_INFINITY,
            }
        }
    };
    let mut position = vec![crate::linkage::Vec2::zeros(); mechanism.point_count()];
    let mut slack = (0..steps)
        .map(|k| {
            mechanism.closure_slack(
                std::f64::consts::TAU * k as f64 / steps as f64,
                &mut position,
            )
        })
        .fold(f64::INFINITY, f64::min);
    // Grashof: even if every sample closed, a crank that cannot turn fully fails in between.
    if let Some(terms) = grashof.filter(|t| !t.class().input_turns_fully()) {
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
        let loads = self.loads.as_ref();
        let right = 90f64.to_radians();
        let deviation = |lo: f64, hi: f64| [(right - lo).to_degrees(), (hi - right).to_degrees()];
        match (&self.detail, objective) {
            // Without loads (validation asks for them) there is nothing to minimise.
            (_, Objective::MinimizeMeanPositivePower) => loads
                .and_then(|l| l.mean_powers())
                .map(|p| p.1)
                .into_iter()
                .collect(),
            (_, Objective::MinimizePeakTorque) => {
                loads.and_then(|l| l.peak_torque()).into_iter().collect()
            }
            (_, Objective::MaximizeMeanLift) => loads.map(|l| l.mean_lift()).into_iter().collect(),
            (Detail::FourBar(e), Objective::MaximizeFlapRange) => {
                vec![e.analysis.flap_range.to_degrees()]
            }
            (Detail::FourBar(e), Objective::MinimizeTransmissionDeviation) => {
                let t = &e.analysis.transmission;
                deviation(t.min.value, t.max.value).to_vec()
            }
            (Detail::FoldWing(e), Objective::MaximizeFlapRange) => {
                let a = &e.analysis;
                vec![(a.inner_flap_up.value + a.inner_flap_down.value).to_degrees()]
            }
            (Detail::FoldWing(e), Objective::MinimizeTransmissionDeviation) => e
                .analysis
                .transmission
                .iter()
                .flat_map(|t| deviation(t.range.min.value, t.range.max.value))
                .collect(),
            // The bat wing's flapping is prescribed (theta = A sin 2 pi f t), not a linkage
            // output: the objective does not apply (validation refuses it).
            (Detail::BatWing(_), Objective::MaximizeFlapRange) => Vec::new(),
            (Detail::BatWing(e), Objective::MinimizeTransmissionDeviation) => e
                .analysis
                .transmission
                .iter()
                .flat_map(|t| deviation(t.range.min.value, t.range.max.value))
                .collect(),
            // Without a wing line there is no flap range (validation refuses the objective).
            (Detail::Linkage(e), Objective::MaximizeFlapRange) => e
                .analysis
                .wing
                .iter()
                .map(|w| w.range().to_degrees())
                .collect(),
            (Detail::Linkage(e), Objective::MinimizeTransmissionDeviation) => e
                .analysis
                .transmission
                .iter()
                .flat_map(|t| deviation(t.range.min.value, t.range.max.value))
                .collect(),
        }
    }

    /// The four-bar part, when the design is a four-bar.
    pub fn four_bar(&self) -> Option<&FourBarEvaluation> {
        match &self.detail {
            Detail::FourBar(e) => Some(e),
            _ => None,
        }
    }

    /// The folding-wing part, when the design is a folding wing.
    pub fn fold_wing(&self) -> Option<&FoldWingEvaluation> {
        match &self.detail {
            Detail::FoldWing(e) => Some(e),
            _ => None,
        }
    }

    /// The linkage part, when the design is a linkage written point by point.
    pub fn linkage(&self) -> Option<&LinkageEvaluation> {
        match &self.detail {
            Detail::Linkage(e) => Some(e),
            _ => None,
        }
    }

    /// The bat-wing part, when the design is a bat wing.
    pub fn bat_wing(&self) -> Option<&BatWingEvaluation> {
        match &self.detail {
            Detail::BatWing(e) => Some(e),
            _ => None,
        }
    }

    /// The stable JSON of this design: its [`Figures`] with, when it has loads, the
    /// [`LoadFigures`] beside them at the top level.
    pub fn figures_json(&self) -> serde_json::Value {
        let mut value = serde_json::to_value(self.figures()).unwrap_or(serde_json::Value::Null);
        if let (Some(loads), serde_json::Value::Object(map)) = (&self.loads, &mut value) {
            if let Ok(serde_json::Value::Object(extra)) =
                serde_json::to_value(LoadFigures::of(loads))
            {
                map.extend(extra);
            }
        }
        value
    }

    /// The stable JSON figures of this design.
    pub fn figures(&self) -> Figures {
        let deg = f64::to_degrees;
        let constraints = self.margins.iter().map(MarginJson::from).collect();
        let mobility = mobility(self.detail.mechanism()).degrees_of_freedom();
        match &self.detail {
            Detail::FourBar(e) => {
                let a = &e.analysis;
                Figures::FourBar(FourBarFigures {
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
                    mobility,
                    constraints,
                })
            }
            Detail::FoldWing(e) => {
                let a = &e.analysis;
                let (lo, hi) = a.transmission_extremes();
                Figures::FoldWing(FoldWingFigures {
                    mechanism: self.spec.kind().to_string(),
                    inner_flap_up_deg: deg(a.inner_flap_up.value),
                    inner_flap_down_deg: deg(a.inner_flap_down.value),
                    inner_flap_range_deg: deg(a.inner_flap_up.value + a.inner_flap_down.value),
                    fold_min_deg: deg(a.fold_min.value),
                    fold_max_deg: deg(a.fold_max.value),
                    fold_upstroke_deg: deg(a.fold_upstroke),
                    fold_downstroke_deg: deg(a.fold_downstroke),
                    transmission_angle_min_deg: deg(lo),
                    transmission_angle_max_deg: deg(hi),
                    transmission_by_loop: LoopJson::list(&a.transmission),
                    time_ratio: a.time_ratio,
                    downstroke_fraction: a.downstroke_fraction,
                    mirror_error_mm: a.mirror_error * 1e3,
                    side_gap_min_mm: a.side_gap.gap * 1e3,
                    side_gap_point: e.linkage.mechanism.name(a.side_gap.point).to_string(),
                    side_gap_crank_deg: deg(a.side_gap.angle),
                    mobility,
                    figure_eight: FigureEightJson::from(&a.tip_path),
                    constraints,
                })
            }
            Detail::Linkage(e) => {
                let a = &e.analysis;
                let (lo, hi) = a.transmission_extremes();
                let wing = a.wing.as_ref();
                Figures::Linkage(LinkageFigures {
                    mechanism: self.spec.kind().to_string(),
                    points: e.mechanism.names().to_vec(),
                    flap_up_deg: wing.map(|w| deg(w.up.value)),
                    flap_down_deg: wing.map(|w| deg(w.down.value)),
                    flap_range_deg: wing.map(|w| deg(w.range())),
                    flap_up_crank_angle_deg: wing.map(|w| deg(w.up.angle)),
                    flap_down_crank_angle_deg: wing.map(|w| deg(w.down.angle)),
                    time_ratio: wing.map(|w| w.time_ratio),
                    transmission_angle_min_deg: deg(lo),
                    transmission_angle_max_deg: deg(hi),
                    transmission_by_loop: LoopJson::list(&a.transmission),
                    traces: a
                        .traces
                        .iter()
                        .map(|t| TraceJson {
                            point: t.point.clone(),
                            figure_eight: FigureEightJson::from(&t.shape),
                        })
                        .collect(),
                    mobility,
                    constraints,
                })
            }
            Detail::BatWing(e) => {
                let a = &e.analysis;
                let (lo, hi) = a.transmission_extremes();
                let mm = |v: f64| v * 1e3;
                let mm2 = |v: f64| v * 1e6;
                let mechanism = &e.linkage.mechanism;
                // In file units as written, where the spec has them.
                let (beat_amplitude_deg, crank_phase_deg) = match &self.spec {
                    MechanismSpec::BatWing(s) => (s.beat_amplitude_deg, s.crank_phase_deg),
                    _ => (deg(e.wing.beat_amplitude), deg(e.wing.crank_phase)),
                };
                Figures::BatWing(BatWingFigures {
                    mechanism: self.spec.kind().to_string(),
                    span_min_mm: mm(a.span_min.value),
                    span_max_mm: mm(a.span_max.value),
                    span_ratio: a.span_ratio,
                    span_min_crank_angle_deg: deg(a.span_min.angle),
                    span_max_crank_angle_deg: deg(a.span_max.angle),
                    span_point: a.span_max_point.clone(),
                    area_min_mm2: mm2(a.area_min.value),
                    area_max_mm2: mm2(a.area_max.value),
                    area_ratio: a.area_ratio,
                    area_min_crank_angle_deg: deg(a.area_min.angle),
                    area_max_crank_angle_deg: deg(a.area_max.angle),
                    membrane_outline: e
                        .linkage
                        .outline
                        .iter()
                        .map(|&p| mechanism.name(p).to_string())
                        .collect(),
                    y_p2_min_mm: mm(a.y_p2.min.value),
                    y_p2_max_mm: mm(a.y_p2.max.value),
                    y_p2_range_mm: mm(a.y_p2.max.value - a.y_p2.min.value),
                    transmission_angle_min_deg: deg(lo),
                    transmission_angle_max_deg: deg(hi),
                    transmission_by_loop: LoopJson::list(&a.transmission),
                    beat_amplitude_deg,
                    crank_phase_deg,
                    crank_angle_mid_downstroke_deg: deg(a.mid_downstroke.crank_angle),
                    crank_angle_mid_upstroke_deg: deg(a.mid_upstroke.crank_angle),
                    span_mid_downstroke_mm: mm(a.mid_downstroke.span),
                    span_mid_upstroke_mm: mm(a.mid_upstroke.span),
                    area_mid_downstroke_mm2: mm2(a.mid_downstroke.area),
                    area_mid_upstroke_mm2: mm2(a.mid_upstroke.area),
                    flap_angle_at_span_max_deg: deg(e.wing.flap_angle(a.span_max.angle)),
                    flap_angle_at_span_min_deg: deg(e.wing.flap_angle(a.span_min.angle)),
                    mobility,
                    constraints,
                })
            }
        }
    }
}

/// The stable JSON figures of one design: fields flattened at the top level.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Figures {
    FourBar(FourBarFigures),
    FoldWing(FoldWingFigures),
    BatWing(BatWingFigures),
    Linkage(LinkageFigures),
}

impl Figures {
    pub fn four_bar(&self) -> Option<&FourBarFigures> {
        match self {
            Figures::FourBar(f) => Some(f),
            _ => None,
        }
    }

    pub fn fold_wing(&self) -> Option<&FoldWingFigures> {
        match self {
            Figures::FoldWing(f) => Some(f),
            _ => None,
        }
    }

    pub fn bat_wing(&self) -> Option<&BatWingFigures> {
        match self {
            Figures::BatWing(f) => Some(f),
            _ => None,
        }
    }

    pub fn mobility(&self) -> i64 {
        match self {
            Figures::FourBar(f) => f.mobility,
            Figures::FoldWing(f) => f.mobility,
            Figures::BatWing(f) => f.mobility,
            Figures::Linkage(f) => f.mobility,
        }
    }
}

/// Figures of a four-bar.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FourBarFigures {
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

/// Figures of a folding wing (the right wing; the left mirrors it).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FoldWingFigures {
    pub mechanism: String,
    pub inner_flap_up_deg: f64,
    pub inner_flap_down_deg: f64,
    pub inner_flap_range_deg: f64,
    pub fold_min_deg: f64,
    pub fold_max_deg: f64,
    pub fold_upstroke_deg: f64,
    pub fold_downstroke_deg: f64,
    /// Over every loop of both wings.
    pub transmission_angle_min_deg: f64,
    pub transmission_angle_max_deg: f64,
    pub transmission_by_loop: Vec<LoopJson>,
    pub time_ratio: f64,
    pub downstroke_fraction: f64,
    pub mirror_error_mm: f64,
    /// Smallest gap between the two wings across the centreline over the cycle (twice the
    /// smallest x of any right-side joint; negative: they cross), the joint that sets it and
    /// the crank angle where it does (0 for a ground pivot).
    pub side_gap_min_mm: f64,
    pub side_gap_point: String,
    pub side_gap_crank_deg: f64,
    pub mobility: i64,
    pub figure_eight: FigureEightJson,
    pub constraints: Vec<MarginJson>,
}

/// Figures of a bat wing (the right wing, in its own plane). Span: the largest x of any
/// skeleton point; area: the membrane outline's shoelace; both ratios max / min.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BatWingFigures {
    pub mechanism: String,
    pub span_min_mm: f64,
    pub span_max_mm: f64,
    pub span_ratio: f64,
    pub span_min_crank_angle_deg: f64,
    pub span_max_crank_angle_deg: f64,
    /// The outermost point at the largest span.
    pub span_point: String,
    pub area_min_mm2: f64,
    pub area_max_mm2: f64,
    pub area_ratio: f64,
    pub area_min_crank_angle_deg: f64,
    pub area_max_crank_angle_deg: f64,
    /// The outline's points, in order.
    pub membrane_outline: Vec<String>,
    /// The morphing displacement y_P2 (the elbow's chordwise coordinate).
    pub y_p2_min_mm: f64,
    pub y_p2_max_mm: f64,
    pub y_p2_range_mm: f64,
    /// Over both loops.
    pub transmission_angle_min_deg: f64,
    pub transmission_angle_max_deg: f64,
    pub transmission_by_loop: Vec<LoopJson>,
    /// The beat theta = A sin(2 pi f t) and the crank angle 2 pi f t + phase it is geared to.
    pub beat_amplitude_deg: f64,
    pub crank_phase_deg: f64,
    /// Mid-downstroke (theta falling through zero) and mid-upstroke (rising through zero).
    pub crank_angle_mid_downstroke_deg: f64,
    pub crank_angle_mid_upstroke_deg: f64,
    pub span_mid_downstroke_mm: f64,
    pub span_mid_upstroke_mm: f64,
    pub area_mid_downstroke_mm2: f64,
    pub area_mid_upstroke_mm2: f64,
    /// Flapping angle where the span is largest and smallest.
    pub flap_angle_at_span_max_deg: f64,
    pub flap_angle_at_span_min_deg: f64,
    pub mobility: i64,
    pub constraints: Vec<MarginJson>,
}

/// Figures of a linkage written point by point; the flap figures only with a wing line.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinkageFigures {
    pub mechanism: String,
    /// Every point, in solving order.
    pub points: Vec<String>,
    pub flap_up_deg: Option<f64>,
    pub flap_down_deg: Option<f64>,
    pub flap_range_deg: Option<f64>,
    pub flap_up_crank_angle_deg: Option<f64>,
    pub flap_down_crank_angle_deg: Option<f64>,
    pub time_ratio: Option<f64>,
    /// Over every loop.
    pub transmission_angle_min_deg: f64,
    pub transmission_angle_max_deg: f64,
    pub transmission_by_loop: Vec<LoopJson>,
    /// Each traced point's path shape.
    pub traces: Vec<TraceJson>,
    pub mobility: i64,
    pub constraints: Vec<MarginJson>,
}

/// A traced point's path shape.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TraceJson {
    pub point: String,
    pub figure_eight: FigureEightJson,
}

/// The loads' figures: every wing together; crank figures only where the linkage drives the
/// wings, the spring's only when the problem sizes one. Per-term means show where lift and
/// power come from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct LoadFigures {
    pub mean_lift_N: f64,
    pub peak_lift_N: f64,
    pub mean_thrust_N: f64,
    /// Cycle means of every wing's loads by term: translational, rotational, added_mass.
    pub mean_lift_by_term_N: std::collections::BTreeMap<&'static str, f64>,
    pub mean_thrust_by_term_N: std::collections::BTreeMap<&'static str, f64>,
    pub mean_aero_power_by_term_W: std::collections::BTreeMap<&'static str, f64>,
    /// The same by panel, for a folding wing (inner wing, outer wing).
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub mean_lift_by_panel_N: std::collections::BTreeMap<&'static str, f64>,
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub mean_thrust_by_panel_N: std::collections::BTreeMap<&'static str, f64>,
    #[serde(skip_serializing_if = "std::collections::BTreeMap::is_empty")]
    pub mean_aero_power_by_panel_W: std::collections::BTreeMap<&'static str, f64>,
    pub mean_crank_power_W: Option<f64>,
    pub mean_positive_crank_power_W: Option<f64>,
    pub peak_crank_torque_Nm: Option<f64>,
    pub rms_crank_torque_Nm: Option<f64>,
    pub motor_speed_rpm: Option<f64>,
    pub peak_motor_torque_Nm: Option<f64>,
    pub spring_stiffness_Nm_per_rad: Option<f64>,
    pub spring_rest_angle_deg: Option<f64>,
    pub peak_crank_torque_without_spring_Nm: Option<f64>,
    pub mean_positive_crank_power_without_spring_W: Option<f64>,
    /// Every sample of the cycle.
    pub cycle: LoadCycle,
}

/// The loads at each sampled crank angle (every wing together; the moment about one wing's
/// root, positive in +flap).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct LoadCycle {
    pub crank_angle_deg: Vec<f64>,
    pub flap_angle_deg: Vec<f64>,
    pub lift_N: Vec<f64>,
    pub thrust_N: Vec<f64>,
    pub drag_N: Vec<f64>,
    pub root_moment_Nm: Vec<f64>,
    pub aero_power_W: Vec<f64>,
    /// With the spring when there is one; absent where no crank drives the wings.
    pub crank_torque_Nm: Option<Vec<f64>>,
}

impl LoadFigures {
    pub fn of(l: &Loads) -> LoadFigures {
        let wings = l.wings as f64;
        let by = |f: fn(&crate::aero::CycleMeans) -> f64| {
            [
                ("translational", &l.aero.translational),
                ("rotational", &l.aero.rotational),
                ("added_mass", &l.aero.added_mass),
            ]
            .into_iter()
            .map(|(name, t)| (name, wings * f(&t.mean)))
            .collect()
        };
        let by_panel = |f: fn(&crate::aero::CycleMeans) -> f64| {
            l.panels
                .iter()
                .filter(|_| l.panels.len() > 1)
                .map(|p| (p.name, wings * f(&p.aero.total.mean)))
                .collect()
        };
        let powers = l.mean_powers();
        let rms = l
            .torque()
            .map(|t| (t.iter().map(|v| v * v).sum::<f64>() / t.len().max(1) as f64).sqrt());
        let speed = l.crank.as_ref().map(|c| c.crank_speed);
        LoadFigures {
            mean_lift_N: l.mean_lift(),
            peak_lift_N: l.peak_lift(),
            mean_thrust_N: l.mean_thrust(),
            mean_lift_by_term_N: by(|m| m.lift),
            mean_thrust_by_term_N: by(|m| m.thrust),
            mean_aero_power_by_term_W: by(|m| m.power),
            mean_lift_by_panel_N: by_panel(|m| m.lift),
            mean_thrust_by_panel_N: by_panel(|m| m.thrust),
            mean_aero_power_by_panel_W: by_panel(|m| m.power),
            mean_crank_power_W: powers.map(|p| p.0),
            mean_positive_crank_power_W: powers.map(|p| p.1),
            peak_crank_torque_Nm: l.peak_torque(),
            rms_crank_torque_Nm: rms,
            motor_speed_rpm: speed.map(|w| w * l.gear_ratio * 60.0 / std::f64::consts::TAU),
            peak_motor_torque_Nm: l.peak_torque().map(|t| t / l.gear_ratio),
            spring_stiffness_Nm_per_rad: l.spring.as_ref().map(|s| s.stiffness),
            spring_rest_angle_deg: l.spring.as_ref().map(|s| s.rest_angle.to_degrees()),
            peak_crank_torque_without_spring_Nm: l
                .spring
                .as_ref()
                .and(l.crank.as_ref())
                .map(|c| c.peak_torque()),
            mean_positive_crank_power_without_spring_W: l
                .spring
                .as_ref()
                .and(l.crank.as_ref())
                .map(|c| c.mean_positive_power()),
            cycle: {
                let t = &l.aero.total;
                let n = t.lift.len().max(1) as f64;
                let all = |v: &[f64]| v.iter().map(|x| wings * x).collect::<Vec<_>>();
                LoadCycle {
                    crank_angle_deg: (0..t.lift.len()).map(|k| 360.0 * k as f64 / n).collect(),
                    flap_angle_deg: l.motion.angle.iter().map(|a| a.to_degrees()).collect(),
                    lift_N: all(&t.lift),
                    thrust_N: all(&t.thrust),
                    drag_N: all(&t.drag),
                    root_moment_Nm: t.moment.clone(),
                    aero_power_W: all(&t.power),
                    crank_torque_Nm: l.torque().map(<[f64]>::to_vec),
                }
            },
        }
    }
}

/// One loop's transmission-angle range.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopJson {
    pub point: String,
    pub min_deg: f64,
    pub max_deg: f64,
    /// How far the transmission angle stays from 0 or 180 deg, and at which crank angle it
    /// comes closest.
    pub toggle_clearance_deg: f64,
    pub toggle_crank_angle_deg: f64,
    /// Whether the loop passes through a toggle (clearance within 1e-6 rad).
    pub toggle: bool,
}

impl LoopJson {
    pub fn list(loops: &[crate::analysis::signals::LoopTransmission]) -> Vec<LoopJson> {
        loops
            .iter()
            .map(|t| LoopJson {
                point: t.point.clone(),
                min_deg: t.range.min.value.to_degrees(),
                max_deg: t.range.max.value.to_degrees(),
                toggle_clearance_deg: t.toggle_clearance().0.to_degrees(),
                toggle_crank_angle_deg: t.toggle_clearance().1.to_degrees(),
                toggle: t.toggle().is_some(),
            })
            .collect()
    }
}

/// The wing-tip path's shape.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigureEightJson {
    pub is_figure_eight: bool,
    /// Crossing points, [x, y] in mm.
    pub crossings: Vec<[f64; 2]>,
    pub lobe_areas_mm2: Vec<f64>,
    /// "counter_clockwise" or "clockwise", one per lobe.
    pub lobe_senses: Vec<String>,
    pub width_mm: f64,
    pub height_mm: f64,
}

impl From<&PathShape> for FigureEightJson {
    fn from(p: &PathShape) -> Self {
        FigureEightJson {
            is_figure_eight: p.is_figure_eight,
            crossings: p
                .crossings
                .iter()
                .map(|c| [c.point.x * 1e3, c.point.y * 1e3])
                .collect(),
            lobe_areas_mm2: p.lobes.iter().map(|l| l.area * 1e6).collect(),
            lobe_senses: p
                .lobes
                .iter()
                .map(|l| match l.sense {
                    Sense::CounterClockwise => "counter_clockwise".to_string(),
                    Sense::Clockwise => "clockwise".to_string(),
                })
                .collect(),
            width_mm: p.width * 1e3,
            height_mm: p.height * 1e3,
        }
    }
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
