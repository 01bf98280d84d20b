//! Figures of the folding wing over one crank turn: the inner wing's flap limits, the outer
//! wing's fold angle (relative to the inner wing) over each stroke, the transmission angle of
//! every loop, the mirror symmetry of the two sides, and the shape of the wing-tip path.

use super::extrema::{periodic_range, Extremum};
use super::figure_eight::{analyze_path, PathShape};
use super::grashof::GrashofTerms;
use super::mobility::mobility;
pub use super::signals::LoopTransmission;
use super::signals::{
    dyad_transmission_key, dyads, loop_transmissions, transmission_extremes, LineAngle,
    RelativeAngle,
};
use crate::linkage::fold_wing::FoldWingLinkage;
use crate::linkage::{CrankDrive, Mechanism, PointId, Pose, Vec2};
use std::cell::RefCell;
use std::f64::consts::TAU;

/// Analysis of a folding wing. Angles in radians, lengths in metres; the right wing (side 1).
#[derive(Debug, Clone, PartialEq)]
pub struct FoldWingAnalysis {
    /// Highest direction of the inner wing D -> E above horizontal.
    pub inner_flap_up: Extremum,
    /// Lowest, as a positive depth below horizontal.
    pub inner_flap_down: Extremum,
    /// Outer wing E -> H relative to the inner wing D -> E (0: in line; negative: folded down).
    pub fold_min: Extremum,
    pub fold_max: Extremum,
    /// Largest |fold| while the inner wing rises, and while it falls.
    pub fold_upstroke: f64,
    pub fold_downstroke: f64,
    pub transmission: Vec<LoopTransmission>,
    pub downstroke_fraction: f64,
    pub time_ratio: f64,
    pub mobility: i64,
    /// Largest distance between a left-side point and the mirror image of its right-side twin.
    pub mirror_error: f64,
    /// Shape of the wing-tip (H1) path.
    pub tip_path: PathShape,
}

impl FoldWingAnalysis {
    /// Smallest and largest transmission angle over every loop.
    pub fn transmission_extremes(&self) -> (f64, f64) {
        transmission_extremes(&self.transmission)
    }
}

/// The signals of a folding wing, for analysis and plots.
#[derive(Debug, Clone, Copy)]
pub struct FoldSignals {
    pub inner: LineAngle,
    pub fold: RelativeAngle,
}

impl FoldSignals {
    pub fn new(linkage: &FoldWingLinkage, position: &[Vec2]) -> Self {
        let s = linkage.sides[0];
        let inner = LineAngle::at(s.d, s.e, position);
        let outer = LineAngle::at(s.e, s.h, position);
        FoldSignals {
            inner,
            fold: RelativeAngle {
                first: inner,
                second: outer,
            },
        }
    }
}

/// A dyad closed between a crank pin and a ground point makes a four-bar loop with the crank;
/// samples that all close can still miss a gap between them when that four-bar's crank cannot
/// turn fully. Returns a message for the first such loop.
fn crank_loops_turn_fully(mechanism: &Mechanism) -> Option<String> {
    use crate::linkage::Placement::{Crank, Dyad, Fixed};
    for p in dyads(mechanism) {
        let Dyad {
            first,
            first_length,
            second,
            second_length,
            ..
        } = *mechanism.placement(p)
        else {
            continue;
        };
        let (Crank { pivot, radius, .. }, Fixed(ground)) =
            (mechanism.placement(first), mechanism.placement(second))
        else {
            continue;
        };
        let Fixed(pivot_at) = *mechanism.placement(*pivot) else {
            continue;
        };
        let terms = GrashofTerms::new(
            *radius,
            first_length,
            second_length,
            (ground - pivot_at).norm(),
        );
        if !terms.class().input_turns_fully() {
            return Some(format!(
                "the crank {} cannot turn fully: the loop closed at {} forms a {} four-bar",
                mechanism.name(first),
                mechanism.name(p),
                terms.class()
            ));
        }
    }
    None
}

/// Analyse on `steps` samples, extremes refined between samples.
pub fn analyze_fold_wing(
    linkage: &FoldWingLinkage,
    steps: usize,
) -> Result<FoldWingAnalysis, String> {
    let mechanism = &linkage.mechanism;
    let [right, left] = linkage.sides;
    let mut first = vec![Vec2::zeros(); mechanism.point_count()];
    mechanism
        .solve_positions(0.0, &mut first)
        .map_err(|e| mechanism.describe(&e, 0.0))?;
    let signals = FoldSignals::new(linkage, &first);
    let loops = dyads(mechanism);
    let pairs: Vec<(PointId, PointId)> = [
        (right.o, left.o),
        (right.a, left.a),
        (right.c, left.c),
        (right.d, left.d),
        (right.e, left.e),
        (right.b, left.b),
        (right.f, left.f),
        (right.h, left.h),
    ]
    .into();
    if let Some(message) = crank_loops_turn_fully(mechanism) {
        return Err(message);
    }
    let mut angles = Vec::with_capacity(steps);
    let mut flap = Vec::with_capacity(steps);
    let mut fold = Vec::with_capacity(steps);
    let mut keys = vec![Vec::with_capacity(steps); loops.len()];
    let mut tip = Vec::with_capacity(steps);
    let mut mirror_error: f64 = 0.0;
    mechanism
        .sweep_positions(steps, |_, angle, x| {
            angles.push(angle);
            flap.push(signals.inner.key(x));
            fold.push(signals.fold.value(x));
            for (k, &p) in loops.iter().enumerate() {
                keys[k].push(dyad_transmission_key(mechanism, p, x));
            }
            tip.push(x[right.h.0]);
            for &(r, l) in &pairs {
                let m = Vec2::new(-x[r.0].x, x[r.0].y);
                mirror_error = mirror_error.max((x[l.0] - m).norm());
            }
        })
        .map_err(|lock| mechanism.describe_lock(&lock))?;
    let pose = RefCell::new(Pose::default());
    let solved = |angle: f64| {
        let mut pose = pose.borrow_mut();
        mechanism
            .solve(CrankDrive::PER_RADIAN.at(angle), &mut pose)
            .ok()
            .map(|_| pose.clone())
    };
    let flap_range = periodic_range(&angles, &flap, |a| {
        solved(a).map(|p| signals.inner.signal(&p))
    });
    let fold_range = periodic_range(&angles, &fold, |a| {
        solved(a).map(|p| signals.fold.signal(&p))
    });
    let transmission = loop_transmissions(mechanism, &loops, &angles, &keys, solved);
    // Strokes: the downstroke runs from flap up to flap down in the crank's sense. The largest
    // |fold| over a stroke is at one of its two ends (the exact flap-extreme angles, which
    // belong to both strokes) or at an interior extreme of the fold, refined from the samples.
    let top = flap_range.max.angle;
    let downstroke = (flap_range.min.angle - top).rem_euclid(TAU);
    let in_downstroke = |angle: f64| (angle - top).rem_euclid(TAU) <= downstroke;
    let fold_at = |angle: f64| solved(angle).map(|p| signals.fold.signal(&p));
    let ends = [flap_range.max.angle, flap_range.min.angle]
        .map(|a| fold_at(a).map_or(0.0, |s| s.value.abs()));
    let (mut fold_up, mut fold_down) = (ends[0].max(ends[1]), ends[0].max(ends[1]));
    let n = fold.len();
    let step = TAU / n as f64;
    for k in 0..n {
        let (prev, here, next) = (fold[(k + n - 1) % n], fold[k], fold[(k + 1) % n]);
        let extreme = (here >= prev && here >= next) || (here <= prev && here <= next);
        if !extreme {
            continue;
        }
        // Newton on the fold's rate, kept within the neighbouring samples.
        let (lo, hi) = (angles[k] - step, angles[k] + step);
        let mut x = angles[k];
        for _ in 0..8 {
            let Some(s) = fold_at(x) else { break };
            let next = x - s.rate / s.curvature;
            if !(next.is_finite() && next > lo && next < hi) || (next - x).abs() < 1e-13 {
                break;
            }
            x = next;
        }
        let value = fold_at(x).map_or(here, |s| s.value).abs().max(here.abs());
        if in_downstroke(x) {
            fold_down = fold_down.max(value);
        } else {
            fold_up = fold_up.max(value);
        }
    }
    for e in [fold_range.min, fold_range.max] {
        if in_downstroke(e.angle) {
            fold_down = fold_down.max(e.value.abs());
        } else {
            fold_up = fold_up.max(e.value.abs());
        }
    }
    let upstroke = TAU - downstroke;
    Ok(FoldWingAnalysis {
        inner_flap_up: flap_range.max,
        inner_flap_down: Extremum {
            angle: flap_range.min.angle,
            value: -flap_range.min.value,
        },
        fold_min: fold_range.min,
        fold_max: fold_range.max,
        fold_upstroke: fold_up,
        fold_downstroke: fold_down,
        transmission,
        downstroke_fraction: downstroke / TAU,
        time_ratio: downstroke.max(upstroke) / downstroke.min(upstroke),
        mobility: mobility(mechanism).degrees_of_freedom(),
        mirror_error,
        tip_path: analyze_path(&tip),
    })
}
