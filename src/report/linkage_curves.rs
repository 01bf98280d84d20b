//! What a linkage's plots draw, sampled from an evaluated design over one crank turn: the wing
//! line's flap angle (when the linkage declares one), each loop's transmission angle and the
//! path of every point. Report units (deg, mm); unassembled samples are left out.

use super::curves::{push_last, sample_turn, LoopCurve, Run};
use crate::evaluate::LinkageEvaluation;
use crate::linkage::PointId;

/// One linkage's curves over a crank turn.
#[derive(Debug, Clone, Default)]
pub struct LinkageCurves {
    /// Flap angle of the wing line (deg) against crank angle (deg); empty without a wing line.
    pub flap: Vec<Run>,
    /// Every loop's transmission angle, in the analysis's order.
    pub transmission: Vec<LoopCurve>,
    /// Path (mm) of every point of the mechanism, by point id.
    pub paths: Vec<Vec<Run>>,
}

impl LinkageCurves {
    /// The path of one point.
    pub fn path(&self, point: PointId) -> &[Run] {
        self.paths.get(point.0).map(Vec::as_slice).unwrap_or(&[])
    }
}

/// Sample the design over one crank turn.
pub fn sample(eval: &LinkageEvaluation) -> LinkageCurves {
    let loops: Vec<String> = eval
        .analysis
        .transmission
        .iter()
        .map(|t| t.point.clone())
        .collect();
    let mut flap = Vec::new();
    let wing = eval.analysis.wing.map(|w| w.line);
    let (transmission, paths) = sample_turn(
        &eval.mechanism,
        &loops,
        |_, position| Some(wing.as_ref().map(|w| w.value(position).to_degrees())),
        |_, crank, opens, value| {
            if let Some(v) = value.filter(|v| v.is_finite()) {
                if opens || flap.is_empty() {
                    flap.push(Vec::new());
                }
                push_last(&mut flap, (crank.to_degrees(), v));
            }
        },
    );
    flap.retain(|r: &Run| !r.is_empty());
    LinkageCurves {
        flap,
        transmission,
        paths,
    }
}
