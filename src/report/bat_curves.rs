//! What the bat wing's plots draw, sampled from an evaluated design over one crank turn: the
//! span and the membrane area against crank angle, each loop's transmission angle against
//! crank angle, the path of every point, and the membrane outline at any crank angle. Report
//! units (deg, mm, mm²); unassembled samples are left out, so no value is ever non-finite.

use super::curves::{mm, positions, push_last, Run, PLOT_STEPS};
use super::fold_curves::LoopCurve;
use crate::analysis::bat::{membrane_area, span};
use crate::analysis::signals::dyad_transmission;
use crate::evaluate::BatWingEvaluation;
use crate::linkage::PointId;
use std::f64::consts::TAU;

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
    let loops: Vec<(String, Option<PointId>)> = eval
        .analysis
        .transmission
        .iter()
        .map(|t| (t.point.clone(), mechanism.id(&t.point)))
        .collect();
    let mut curves = BatCurves {
        paths: vec![Vec::new(); mechanism.point_count()],
        transmission: loops
            .iter()
            .map(|(point, _)| LoopCurve {
                point: point.clone(),
                runs: Vec::new(),
            })
            .collect(),
        ..BatCurves::default()
    };
    let mut open = false;
    for k in 0..=PLOT_STEPS {
        let crank = TAU * k as f64 / PLOT_STEPS as f64;
        let Some(position) = positions(mechanism, crank) else {
            open = false;
            continue;
        };
        let s = span(linkage, &position).0 * 1e3;
        let a = membrane_area(linkage, &position) * 1e6;
        if !(s.is_finite() && a.is_finite()) {
            open = false;
            continue;
        }
        if !open {
            curves.span.push(Vec::new());
            curves.area.push(Vec::new());
            for l in &mut curves.transmission {
                l.runs.push(Vec::new());
            }
            for path in &mut curves.paths {
                path.push(Vec::new());
            }
            open = true;
        }
        let x = crank.to_degrees();
        push_last(&mut curves.span, (x, s));
        push_last(&mut curves.area, (x, a));
        for (l, (_, id)) in curves.transmission.iter_mut().zip(&loops) {
            let mu = id
                .and_then(|p| dyad_transmission(mechanism, p, &position))
                .map(f64::to_degrees)
                .filter(|v| v.is_finite());
            if let Some(mu) = mu {
                push_last(&mut l.runs, (x, mu));
            }
        }
        for (path, p) in curves.paths.iter_mut().zip(&position) {
            push_last(path, mm(p));
        }
    }
    for l in &mut curves.transmission {
        l.runs.retain(|r| !r.is_empty());
    }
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
