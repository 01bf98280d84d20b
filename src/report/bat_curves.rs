//! What the bat wing's plots draw, sampled from an evaluated design over one crank turn: the
//! span and the membrane area against crank angle, each loop's transmission angle against
//! crank angle, the path of every point, and the membrane outline at any crank angle. Report
//! units (deg, mm, mm²); unassembled samples are left out, so no value is ever non-finite.

use super::curves::{mm, positions, push_last, sample_turn, LoopCurve, Run};
use crate::analysis::bat::{membrane_area, span};
use crate::evaluate::BatWingEvaluation;
use crate::linkage::PointId;

/// One bat wing's curves over a crank turn.
#[derive(Debug, Clone, Default)]
pub struct BatCurves {
    /// Span (mm) against crank angle (deg).
    pub span: Vec<Run>,
    /// Membrane area (mm²) against crank angle (deg).
    pub area: Vec<Run>,
    /// Every loop's transmission angle, in the analysis's order.
    pub transmission: Vec<LoopCurve>,
    /// Path (mm) of every point of the mechanism, by point id.
    pub paths: Vec<Vec<Run>>,
}

impl BatCurves {
    /// The path of one point.
    pub fn path(&self, point: PointId) -> &[Run] {
        self.paths.get(point.0).map(Vec::as_slice).unwrap_or(&[])
    }
}

/// Sample the design over one crank turn.
pub fn sample(eval: &BatWingEvaluation) -> BatCurves {
    let linkage = &eval.linkage;
    let mechanism = &linkage.mechanism;
    let loops: Vec<String> = eval
        .analysis
        .transmission
        .iter()
        .map(|t| t.point.clone())
        .collect();
    let mut curves = BatCurves::default();
    let (transmission, paths) = sample_turn(
        mechanism,
        &loops,
        |_, position| {
            let s = span(linkage, position).0 * 1e3;
            let a = membrane_area(linkage, position) * 1e6;
            (s.is_finite() && a.is_finite()).then_some((s, a))
        },
        |_, crank, opens, (s, a)| {
            if opens {
                curves.span.push(Vec::new());
                curves.area.push(Vec::new());
            }
            let x = crank.to_degrees();
            push_last(&mut curves.span, (x, s));
            push_last(&mut curves.area, (x, a));
        },
    );
    curves.transmission = transmission;
    curves.paths = paths;
    curves
}

/// The membrane outline (mm, open ring: the last point joins the first) at crank angle
/// `crank` (rad); `None` where the mechanism cannot be assembled.
pub fn membrane(eval: &BatWingEvaluation, crank: f64) -> Option<Vec<(f64, f64)>> {
    let position = positions(&eval.linkage.mechanism, crank)?;
    Some(
        eval.linkage
            .outline
            .iter()
            .filter_map(|p| position.get(p.0).map(mm))
            .collect(),
    )
}
