//! What the plots draw, computed from an evaluated design: any mechanism's poses at chosen
//! crank angles, and for a four-bar the flap and transmission angles over one crank turn and
//! the paths of its points, all in report units (deg, mm); with the axis-range helpers every
//! plot uses. Samples where the mechanism cannot be assembled are left out, so every curve is
//! a list of unbroken runs and no value is ever non-finite.

use crate::analysis::signals::dyad_transmission;
use crate::evaluate::FourBarEvaluation;
use crate::linkage::{Mechanism, PointId, Vec2};
use std::f64::consts::{PI, TAU};

/// Crank-angle samples per turn for the plots (the last sample repeats the first, at 360 deg).
pub const PLOT_STEPS: usize = 720;

/// A run of consecutive assembled samples: (x, y) pairs.
pub type Run = Vec<(f64, f64)>;

/// One design's curves over a crank turn.
#[derive(Debug, Clone, Default)]
pub struct Curves {
    /// Flap angle (deg) against crank angle (deg).
    pub flap: Vec<Run>,
    /// Transmission angle (deg) against crank angle (deg).
    pub transmission: Vec<Run>,
    /// Path (mm) of every point of the mechanism, by point id.
    pub paths: Vec<Vec<Run>>,
}

/// Positions (mm) of every point at one crank angle, `None` where it cannot be assembled.
#[derive(Debug, Clone)]
pub struct Placed {
    pub crank_deg: f64,
    pub points: Option<Vec<(f64, f64)>>,
}

/// Place every point of `mechanism` at `crank` (rad); `None` if it cannot be assembled there
/// or a coordinate is not finite.
pub fn positions(mechanism: &Mechanism, crank: f64) -> Option<Vec<Vec2>> {
    let mut position = vec![Vec2::zeros(); mechanism.point_count()];
    mechanism.solve_positions(crank, &mut position).ok()?;
    position
        .iter()
        .all(|p| p.x.is_finite() && p.y.is_finite())
        .then_some(position)
}

/// A point in mm.
pub fn mm(p: &Vec2) -> (f64, f64) {
    (p.x * 1e3, p.y * 1e3)
}

/// The mechanism's pose at crank angle `crank` (rad), in mm.
pub fn pose(mechanism: &Mechanism, crank: f64) -> Placed {
    Placed {
        crank_deg: crank.to_degrees(),
        points: positions(mechanism, crank).map(|p| p.iter().map(mm).collect()),
    }
}

/// Sample a four-bar over one crank turn.
pub fn sample(eval: &FourBarEvaluation) -> Curves {
    let linkage = &eval.linkage;
    let n = linkage.mechanism.point_count();
    let mut curves = Curves {
        paths: vec![Vec::new(); n],
        ..Curves::default()
    };
    let mut open = false;
    let mut last_flap: Option<f64> = None;
    for k in 0..=PLOT_STEPS {
        let crank = TAU * k as f64 / PLOT_STEPS as f64;
        let x = crank.to_degrees();
        let Some(position) = positions(&linkage.mechanism, crank) else {
            open = false;
            continue;
        };
        // Keep the flap angle continuous across the +-180 deg cut of the spar direction.
        let mut flap = linkage.flap_angle(&position);
        if let Some(prev) = last_flap {
            flap += TAU * ((prev - flap + PI) / TAU).floor();
        }
        let mu = linkage.transmission_angle(&position).to_degrees();
        if !(flap.is_finite() && mu.is_finite()) {
            open = false;
            continue;
        }
        last_flap = Some(flap);
        if !open {
            curves.flap.push(Vec::new());
            curves.transmission.push(Vec::new());
            for path in &mut curves.paths {
                path.push(Vec::new());
            }
            open = true;
        }
        push_last(&mut curves.flap, (x, flap.to_degrees()));
        push_last(&mut curves.transmission, (x, mu));
        for (path, p) in curves.paths.iter_mut().zip(&position) {
            push_last(path, mm(p));
        }
    }
    curves
}

/// Append to the last run.
pub fn push_last(runs: &mut [Run], value: (f64, f64)) {
    if let Some(run) = runs.last_mut() {
        run.push(value);
    }
}

impl Curves {
    /// The path of one point.
    pub fn path(&self, point: PointId) -> &[Run] {
        self.paths.get(point.0).map(Vec::as_slice).unwrap_or(&[])
    }
}

/// A step-like run with its flat stretches reduced to their ends (same drawing, fewer
/// points): a point is kept when its y differs from that of a neighbour.
pub fn steps_only(run: &[(f64, f64)]) -> Run {
    let n = run.len();
    run.iter()
        .enumerate()
        .filter(|&(i, p)| i == 0 || i + 1 == n || run[i - 1].1 != p.1 || run[i + 1].1 != p.1)
        .map(|(_, p)| *p)
        .collect()
}

/// Smallest and largest of finite values; `None` when there are none.
pub fn bounds(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A finite, non-empty axis range around `bounds`, padded by `pad` of its span on each side.
pub fn padded(bounds: Option<(f64, f64)>, pad: f64) -> (f64, f64) {
    let (lo, hi) = bounds.unwrap_or((0.0, 1.0));
    let span = hi - lo;
    let span = if span.is_finite() && span > 1e-9 * (1.0 + lo.abs().max(hi.abs())) {
        span
    } else {
        1.0_f64.max(lo.abs() * 0.1)
    };
    let mid = 0.5 * (lo + hi);
    let half = 0.5 * span * (1.0 + 2.0 * pad);
    (mid - half, mid + half)
}

/// One loop's transmission angle over the turn.
#[derive(Debug, Clone, Default)]
pub struct LoopCurve {
    /// The loop's dyad point ("C1", "F2", ...).
    pub point: String,
    /// Transmission angle (deg) against crank angle (deg).
    pub runs: Vec<Run>,
}

/// Every point's path and each loop's transmission angle over one crank turn of
/// `mechanism`, sampled at [`PLOT_STEPS`]; where it fails to assemble, or `signal` (of the
/// crank angle and the positions) gives `None`, the sample is left out and the runs end.
/// `record` gets each kept sample (step, crank angle, whether it opens new runs, the value).
pub(super) fn sample_turn<S>(
    mechanism: &Mechanism,
    loops: &[String],
    mut signal: impl FnMut(f64, &[Vec2]) -> Option<S>,
    mut record: impl FnMut(usize, f64, bool, S),
) -> (Vec<LoopCurve>, Vec<Vec<Run>>) {
    let ids: Vec<Option<PointId>> = loops.iter().map(|p| mechanism.id(p)).collect();
    let mut transmission: Vec<LoopCurve> = loops
        .iter()
        .map(|point| LoopCurve {
            point: point.clone(),
            runs: Vec::new(),
        })
        .collect();
    let mut paths: Vec<Vec<Run>> = vec![Vec::new(); mechanism.point_count()];
    let mut open = false;
    for k in 0..=PLOT_STEPS {
        let crank = TAU * k as f64 / PLOT_STEPS as f64;
        let Some(position) = positions(mechanism, crank) else {
            open = false;
            continue;
        };
        let Some(value) = signal(crank, &position) else {
            open = false;
            continue;
        };
        let opens = !open;
        if opens {
            for l in &mut transmission {
                l.runs.push(Vec::new());
            }
            for path in &mut paths {
                path.push(Vec::new());
            }
            open = true;
        }
        record(k, crank, opens, value);
        for (l, id) in transmission.iter_mut().zip(&ids) {
            let mu = id
                .and_then(|p| dyad_transmission(mechanism, p, &position))
                .map(f64::to_degrees)
                .filter(|v| v.is_finite());
            if let Some(mu) = mu {
                push_last(&mut l.runs, (crank.to_degrees(), mu));
            }
        }
        for (path, p) in paths.iter_mut().zip(&position) {
            push_last(path, mm(p));
        }
    }
    for l in &mut transmission {
        l.runs.retain(|r| !r.is_empty());
    }
    (transmission, paths)
}
