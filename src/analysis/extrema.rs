//! Extremes of a smooth periodic signal of crank angle: located on samples, then refined to
//! machine precision as roots of the signal's analytic rate (argmin's Brent root finder).

use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::brent::BrentRoot;
use std::f64::consts::TAU;

/// A signal's extreme value and the crank angle (radians, in [0, 2 pi)) where it occurs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremum {
    pub angle: f64,
    pub value: f64,
}

/// Both extremes of one signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub max: Extremum,
    pub min: Extremum,
}

/// The signal's rate as a function of crank angle, for the root finder.
struct Rate<'a, F: Fn(f64) -> Option<(f64, f64)>>(&'a F);

impl<F: Fn(f64) -> Option<(f64, f64)>> CostFunction for Rate<'_, F> {
    type Param = f64;
    type Output = f64;
    fn cost(&self, angle: &f64) -> Result<f64, Error> {
        (self.0)(*angle)
            .map(|(_, rate)| rate)
            .ok_or_else(|| Error::msg("not assembled"))
    }
}

/// Refine a local extreme near sample `k`: the root of the rate between the neighbouring
/// samples, or the sample itself when the rate does not change sign there.
fn refine<F>(angles: &[f64], samples: &[f64], k: usize, signal: &F) -> Extremum
where
    F: Fn(f64) -> Option<(f64, f64)>,
{
    let n = angles.len();
    let step = TAU / n as f64;
    let (lo, hi) = (angles[k] - step, angles[k] + step);
    let at_sample = Extremum {
        angle: angles[k],
        value: samples[k],
    };
    let (Some((_, r_lo)), Some((_, r_hi))) = (signal(lo), signal(hi)) else {
        return at_sample;
    };
    if r_lo * r_hi > 0.0 {
        return at_sample;
    }
    let solver = BrentRoot::new(lo, hi, 1e-14);
    let root = Executor::new(Rate(signal), solver)
        .configure(|s| s.param(angles[k]).max_iters(100))
        .run()
        .ok()
        .and_then(|r| r.state().best_param);
    match root.and_then(|a| signal(a).map(|(v, _)| (a, v))) {
        Some((angle, value)) => Extremum {
            angle: angle.rem_euclid(TAU),
            value,
        },
        None => at_sample,
    }
}

/// Global maximum and minimum of a periodic signal sampled at `angles` (equally spaced over
/// one turn), refined with `signal(angle) -> (value, rate)`.
pub fn periodic_range<F>(angles: &[f64], samples: &[f64], signal: F) -> Range
where
    F: Fn(f64) -> Option<(f64, f64)>,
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
    // Refine every local extreme whose sample is near the global one: a lower sample may hide
    // the true peak between samples.
    let near = 0.05 * (hi - lo);
    for k in 0..n {
        let (prev, here, next) = (samples[(k + n - 1) % n], samples[k], samples[(k + 1) % n]);
        if here >= prev && here >= next && here >= hi - near {
            let e = refine(angles, samples, k, &signal);
            if e.value > max.value {
                max = e;
            }
        }
        if here <= prev && here <= next && here <= lo + near {
            let e = refine(angles, samples, k, &signal);
            if e.value < min.value {
                min = e;
            }
        }
    }
    Range { max, min }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refines_between_samples() {
        // sin(x - 0.3) + 0.2 sin 2x has its extremes off the 36-sample grid.
        let f = |x: f64| {
            Some((
                (x - 0.3).sin() + 0.2 * (2.0 * x).sin(),
                (x - 0.3).cos() + 0.4 * (2.0 * x).cos(),
            ))
        };
        let angles: Vec<f64> = (0..36).map(|k| TAU * k as f64 / 36.0).collect();
        let samples: Vec<f64> = angles.iter().map(|&a| f(a).unwrap().0).collect();
        let r = periodic_range(&angles, &samples, f);
        // Dense reference search.
        let dense = (0..2_000_000)
            .map(|k| TAU * k as f64 / 2e6)
            .map(|a| f(a).unwrap().0);
        let (dmin, dmax) = dense.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        assert!((r.max.value - dmax).abs() < 1e-11);
        assert!((r.min.value - dmin).abs() < 1e-11);
        assert!(f(r.max.angle).unwrap().1.abs() < 1e-12);
    }
}
