//! What the folding wing's plots draw, sampled from an evaluated design over one crank turn:
//! the inner wing's flap angle and the outer wing's fold angle against time, each loop's
//! transmission angle against crank angle, the path of every point, the strokes (down and up)
//! as time intervals, and the wing-tip path at the analysis samples with the polygons of its
//! lobes. Report units (deg, mm, s); unassembled samples are left out, so no value is ever
//! non-finite.

pub use super::curves::LoopCurve;
use super::curves::{mm, positions, push_last, sample_turn, Run, PLOT_STEPS};
use crate::analysis::figure_eight::{Lobe, PathSpan};
use crate::analysis::fold::FoldSignals;
use crate::evaluate::FoldWingEvaluation;
use crate::linkage::{PointId, Vec2};
use std::f64::consts::{PI, TAU};

/// One folding wing's curves over a crank turn.
#[derive(Debug, Clone, Default)]
pub struct FoldCurves {
    /// The cycle's period, s (one crank turn).
    pub period_s: f64,
    /// Inner-wing flap angle, D1 -> E1 above horizontal (deg), against time (s).
    pub flap: Vec<Run>,
    /// Fold angle, E1 -> H1 relative to D1 -> E1 (deg), against time (s).
    pub fold: Vec<Run>,
    /// Every loop's transmission angle, in the analysis's order.
    pub transmission: Vec<LoopCurve>,
    /// Path (mm) of every point of the mechanism, by point id.
    pub paths: Vec<Vec<Run>>,
}

impl FoldCurves {
    /// The path of one point.
    pub fn path(&self, point: PointId) -> &[Run] {
        self.paths.get(point.0).map(Vec::as_slice).unwrap_or(&[])
    }
}

/// The period (s) of one turn at `frequency_hz`; one second when that is not a positive
/// frequency.
pub fn period(frequency_hz: f64) -> f64 {
    if frequency_hz.is_finite() && frequency_hz > 0.0 {
        1.0 / frequency_hz
    } else {
        1.0
    }
}

/// `value` shifted by whole turns to within half a turn of `previous`.
fn continued(value: f64, previous: Option<f64>) -> f64 {
    match previous {
        Some(prev) => value + TAU * ((prev - value + PI) / TAU).floor(),
        None => value,
    }
}

/// Sample the design over one crank turn at `frequency_hz`.
pub fn sample(eval: &FoldWingEvaluation, frequency_hz: f64) -> FoldCurves {
    let linkage = &eval.linkage;
    let mechanism = &linkage.mechanism;
    let period_s = period(frequency_hz);
    let loops: Vec<String> = eval
        .analysis
        .transmission
        .iter()
        .map(|t| t.point.clone())
        .collect();
    let mut curves = FoldCurves {
        period_s,
        ..FoldCurves::default()
    };
    let mut signals: Option<FoldSignals> = None;
    let (mut last_flap, mut last_fold) = (None, None);
    let (transmission, paths) = sample_turn(
        mechanism,
        &loops,
        |_, position| {
            let s = *signals.get_or_insert_with(|| FoldSignals::new(linkage, position));
            let flap = continued(s.inner.value(position), last_flap);
            let fold = continued(s.fold.value(position), last_fold);
            if !(flap.is_finite() && fold.is_finite()) {
                return None;
            }
            (last_flap, last_fold) = (Some(flap), Some(fold));
            Some((flap, fold))
        },
        |k, _, opens, (flap, fold)| {
            if opens {
                curves.flap.push(Vec::new());
                curves.fold.push(Vec::new());
            }
            let t = period_s * k as f64 / PLOT_STEPS as f64;
            push_last(&mut curves.flap, (t, flap.to_degrees()));
            push_last(&mut curves.fold, (t, fold.to_degrees()));
        },
    );
    curves.transmission = transmission;
    curves.paths = paths;
    curves
}

/// The downstroke as crank-angle intervals (rad, within 0..2 pi): from `up` (flap up) to
/// `down` (flap down) in increasing crank angle, cyclically; one interval, or two when it
/// wraps past 2 pi. The upstroke is the rest of the turn.
pub fn downstroke(up: f64, down: f64) -> Vec<(f64, f64)> {
    if !(up.is_finite() && down.is_finite()) {
        return Vec::new();
    }
    let (up, down) = (up.rem_euclid(TAU), down.rem_euclid(TAU));
    if up <= down {
        vec![(up, down)]
    } else {
        vec![(up, TAU), (0.0, down)]
    }
}

/// The complement of `intervals` in 0..2 pi (both sorted, disjoint).
pub fn complement(intervals: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut sorted = intervals.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::new();
    let mut at = 0.0;
    for &(a, b) in &sorted {
        if a > at {
            out.push((at, a));
        }
        at = at.max(b);
    }
    if at < TAU {
        out.push((at, TAU));
    }
    out
}

/// The wing-tip (H1) samples the figure-eight analysis reads: `steps` crank angles over a
/// turn from 0; `None` where the mechanism cannot be assembled.
pub fn tip_samples(eval: &FoldWingEvaluation, steps: usize) -> Vec<Option<Vec2>> {
    let mechanism = &eval.linkage.mechanism;
    let h = eval.linkage.sides[0].h;
    (0..steps)
        .map(|k| {
            positions(mechanism, TAU * k as f64 / steps as f64).and_then(|p| p.get(h.0).copied())
        })
        .collect()
}

/// The point at path parameter `t` (sample steps from sample 0, see
/// [`crate::analysis::figure_eight::Crossing`]) of the closed polygon through `samples`.
fn at_param(samples: &[Vec2], t: f64) -> Vec2 {
    let n = samples.len();
    let t = t.rem_euclid(n as f64);
    let k = (t.floor() as usize).min(n - 1);
    let frac = t - k as f64;
    let (p, q) = (samples[k], samples[(k + 1) % n]);
    p + (q - p) * frac
}

/// The outline (mm) of a lobe: its spans of the closed polygon through `samples` (all
/// assembled, so path parameters count samples), in traversal order. Empty if `samples` is.
pub fn lobe_outline(samples: &[Vec2], lobe: &Lobe) -> Vec<(f64, f64)> {
    if samples.is_empty() {
        return Vec::new();
    }
    let mut out = Vec::new();
    for &PathSpan { start, length } in &lobe.spans {
        if !(start.is_finite() && length.is_finite() && length >= 0.0) {
            continue;
        }
        // A span covers the path once at most.
        let end = start + length.min(samples.len() as f64);
        out.push(mm(&at_param(samples, start)));
        let mut k = start.floor() + 1.0;
        while k < end {
            out.push(mm(&at_param(samples, k)));
            k += 1.0;
        }
        out.push(mm(&at_param(samples, end)));
    }
    out
}
