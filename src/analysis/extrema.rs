//! Extremes of a smooth periodic signal of crank angle: located on samples, then refined to
//! machine precision as roots of the signal's rate by Newton steps on its analytic curvature
//! (both come from the linkage's velocity and acceleration solution), safeguarded by
//! bisection inside the bracket between neighbouring samples. A handful of kinematic solves
//! per extreme: the optimisers call this hundreds of thousands of times.

pub use crate::linkage::Signal;
use std::f64::consts::TAU;

/// A signal's extreme value and the crank angle (radians, in [0, 2 pi)) where it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremum {
    /// Crank angle, radians in [0, 2 pi).
    pub angle: f64,
    /// The signal's value there.
    pub value: f64,
}

/// Both extremes of one signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// The largest value.
    pub max: Extremum,
    /// The least value.
    pub min: Extremum,
}

/// Newton steps at most, per extreme.
const MAX_STEPS: usize = 60;
/// Local extremes refined at most, per side, by [`periodic_range`].
const MAX_CANDIDATES: usize = 4;
/// Bracket width, radians, at which the refinement stops.
const ANGLE_TOLERANCE: f64 = 1e-13;

/// Refine a local extreme near sample `k`: the root of the rate between the neighbouring
/// samples, or the sample itself when the rate does not change sign there. `None` if the
/// signal cannot be evaluated at the sample.
fn refine<F>(angles: &[f64], k: usize, signal: &F) -> Option<Extremum>
where
    F: Fn(f64) -> Option<Signal>,
{
    let step = TAU / angles.len() as f64;
    let at_sample = Extremum {
        angle: angles[k],
        value: signal(angles[k])?.value,
    };
    let (mut lo, mut hi) = (angles[k] - step, angles[k] + step);
    let (Some(s_lo), Some(s_hi)) = (signal(lo), signal(hi)) else {
        return Some(at_sample);
    };
    if s_lo.rate * s_hi.rate > 0.0 {
        return Some(at_sample);
    }
    // Orient the bracket so that rate(lo) <= 0 <= rate(hi).
    let flip = s_lo.rate > 0.0;
    let mut x = angles[k];
    let mut best = at_sample;
    for _ in 0..MAX_STEPS {
        let Some(s) = signal(x) else {
            return Some(best);
        };
        best = Extremum {
            angle: x,
            value: s.value,
        };
        let r = if flip { -s.rate } else { s.rate };
        if r == 0.0 {
            break;
        }
        if r < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - s.rate / s.curvature;
        if (newton - x).abs() <= ANGLE_TOLERANCE {
            break;
        }
        let inside = newton.is_finite() && newton > lo.min(hi) && newton < lo.max(hi);
        let next = if inside { newton } else { 0.5 * (lo + hi) };
        if (hi - lo).abs() <= ANGLE_TOLERANCE {
            break;
        }
        x = next;
    }
    Some(Extremum {
        angle: best.angle.rem_euclid(TAU),
        value: best.value,
    })
}

/// The local extreme of a signal near sample `k` of `angles` (equally spaced over one turn),
/// refined as [`periodic_range`] refines each candidate: the root of the signal's rate between
/// the neighbouring samples, or the sample itself when the rate does not change sign there.
/// For a signal whose global extreme is not a plain maximum or minimum of one smooth signal
/// (the largest of several, say), where the caller picks the sample and the smooth piece.
pub fn local_extremum<F>(angles: &[f64], k: usize, signal: F) -> Option<Extremum>
where
    F: Fn(f64) -> Option<Signal>,
{
    refine(angles, k, &signal)
}

/// Global maximum and minimum of a periodic signal sampled at `angles` (equally spaced over
/// one turn), refined with `signal(angle)`. `samples` may be any increasing function of the
/// signal's value (they only choose which samples to refine); the values returned come from
/// `signal`.
pub fn periodic_range<F>(angles: &[f64], samples: &[f64], signal: F) -> Range
where
    F: Fn(f64) -> Option<Signal>,
{
    let n = samples.len();
    let mut max = Extremum {
        angle: angles[0],
        value: f64::NEG_INFINITY,
    };
    let mut min = Extremum {
        angle: angles[0],
        value: f64::INFINITY,
    };
    let (lo, hi) = samples
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &s| {
            (a.min(s), b.max(s))
        });
    // Refine the local extremes whose samples are near the global one (a lower sample may hide
    // the true peak between samples): the few highest, so that a flat or nearly flat signal,
    // where every sample is "near", costs a handful of refinements and not one per sample.
    let near = 0.05 * (hi - lo);
    let mut peaks: Vec<usize> = Vec::new();
    let mut troughs: Vec<usize> = Vec::new();
    for k in 0..n {
        let (prev, here, next) = (samples[(k + n - 1) % n], samples[k], samples[(k + 1) % n]);
        if here >= prev && here >= next && here >= hi - near {
            peaks.push(k);
        }
        if here <= prev && here <= next && here <= lo + near {
            troughs.push(k);
        }
    }
    peaks.sort_by(|&a, &b| samples[b].total_cmp(&samples[a]));
    troughs.sort_by(|&a, &b| samples[a].total_cmp(&samples[b]));
    for &k in peaks.iter().take(MAX_CANDIDATES) {
        if let Some(e) = refine(angles, k, &signal).filter(|e| e.value > max.value) {
            max = e;
        }
    }
    for &k in troughs.iter().take(MAX_CANDIDATES) {
        if let Some(e) = refine(angles, k, &signal).filter(|e| e.value < min.value) {
            min = e;
        }
    }
    // A signal that cannot be refined anywhere keeps its best sample.
    let best_sample = |pick: fn(f64, f64) -> bool| {
        let k = (0..n).fold(0, |b, k| if pick(samples[k], samples[b]) { k } else { b });
        Extremum {
            angle: angles[k],
            value: samples[k],
        }
    };
    if !max.value.is_finite() {
        max = best_sample(|a, b| a > b);
    }
    if !min.value.is_finite() {
        min = best_sample(|a, b| a < b);
    }
    Range { max, min }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_flat_signal_costs_a_few_refinements() {
        // Every sample of a constant signal is a local maximum and minimum "near" the global
        // ones; refining each made a search that met one run for hours.
        let calls = std::cell::Cell::new(0usize);
        let f = |_: f64| {
            calls.set(calls.get() + 1);
            Some(Signal {
                value: 0.4,
                rate: 0.0,
                curvature: 0.0,
            })
        };
        let angles: Vec<f64> = (0..3600).map(|k| TAU * k as f64 / 3600.0).collect();
        let samples = vec![0.4; angles.len()];
        let r = periodic_range(&angles, &samples, f);
        assert_eq!((r.max.value, r.min.value), (0.4, 0.4));
        // At most MAX_CANDIDATES per side, each up to MAX_STEPS + 3 evaluations.
        assert!(
            calls.get() <= 2 * MAX_CANDIDATES * (MAX_STEPS + 3),
            "{}",
            calls.get()
        );
    }

    #[test]
    fn refines_between_samples() {
        // sin(x - 0.3) + 0.2 sin 2x has its extremes off the 36-sample grid.
        let f = |x: f64| {
            Some(Signal {
                value: (x - 0.3).sin() + 0.2 * (2.0 * x).sin(),
                rate: (x - 0.3).cos() + 0.4 * (2.0 * x).cos(),
                curvature: -(x - 0.3).sin() - 0.8 * (2.0 * x).sin(),
            })
        };
        let angles: Vec<f64> = (0..36).map(|k| TAU * k as f64 / 36.0).collect();
        let samples: Vec<f64> = angles.iter().map(|&a| f(a).unwrap().value).collect();
        let r = periodic_range(&angles, &samples, f);
        // Dense reference search.
        let dense = (0..2_000_000)
            .map(|k| TAU * k as f64 / 2e6)
            .map(|a| f(a).unwrap().value);
        let (dmin, dmax) = dense.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        assert!((r.max.value - dmax).abs() < 1e-11);
        assert!((r.min.value - dmin).abs() < 1e-11);
        assert!(f(r.max.angle).unwrap().rate.abs() < 1e-12);
    }
}
