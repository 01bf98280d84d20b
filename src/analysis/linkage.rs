//! Figures of any linkage written point by point: its mobility, every loop's transmission angle
//! (with toggle positions), the flap limits of a declared wing line, and the paths of traced
//! points with their figure-eight shape.

use super::extrema::{periodic_range, Extremum};
use super::figure_eight::{analyze_path, PathShape};
use super::mobility::{mobility, Mobility};
use super::signals::{
    crank_loops_turn_fully, dyad_transmission_key, dyads, loop_transmissions, pose_per_radian,
    transmission_extremes, LineAngle, LoopTransmission,
};
use crate::linkage::{angle_of, Mechanism, PointId, Vec2};
use std::f64::consts::TAU;

/// What to read off a linkage besides its loops.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LinkageSignals {
    /// Points whose paths are traced.
    pub trace: Vec<PointId>,
    /// The wing spar `from -> to`, if any.
    pub wing: Option<(PointId, PointId)>,
}

/// Flap figures of a linkage's wing line, radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WingFlap {
    /// The spar's direction, measured on a branch cut opposite its direction at crank angle 0.
    pub line: LineAngle,
    /// Highest direction of the spar above horizontal.
    pub up: Extremum,
    /// Lowest, as a positive depth below horizontal.
    pub down: Extremum,
    /// Share of the turn from flap up to flap down in the crank's sense.
    pub downstroke_fraction: f64,
    /// Slower stroke's duration over the faster one's.
    pub time_ratio: f64,
}

impl WingFlap {
    pub fn range(&self) -> f64 {
        self.up.value + self.down.value
    }
}

/// A traced point's path over one turn and its shape.
#[derive(Debug, Clone, PartialEq)]
pub struct TracedPath {
    pub point: String,
    pub path: Vec<Vec2>,
    pub shape: PathShape,
}

/// Analysis of a linkage. Lengths in metres, angles in radians.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkageAnalysis {
    pub mobility: Mobility,
    pub transmission: Vec<LoopTransmission>,
    pub wing: Option<WingFlap>,
    pub traces: Vec<TracedPath>,
}

impl LinkageAnalysis {
    /// Smallest and largest transmission angle over every loop.
    pub fn transmission_extremes(&self) -> (f64, f64) {
        transmission_extremes(&self.transmission)
    }
}

/// Analyse on `steps` samples, extremes refined between samples. Fails, naming the point and
/// crank angle, where the linkage cannot be assembled, and where a crank cannot turn fully;
/// a wing line pointing inboard (-x) at crank angle 0 is refused (flap angles are defined for a
/// right wing).
pub fn analyze_linkage(
    mechanism: &Mechanism,
    signals: &LinkageSignals,
    steps: usize,
) -> Result<LinkageAnalysis, String> {
    let mut first = vec![Vec2::zeros(); mechanism.point_count()];
    mechanism
        .solve_positions(0.0, &mut first)
        .map_err(|e| mechanism.describe(&e, 0.0))?;
    let wing = match signals.wing {
        Some((from, to)) => {
            let spar = first[to.0] - first[from.0];
            if spar.x < 0.0 {
                return Err(format!(
                    "the wing line {} -> {} points inboard (-x) at crank angle 0 (direction {:.2} \
                     deg); flap angles are defined for a right wing",
                    mechanism.name(from),
                    mechanism.name(to),
                    angle_of(&spar).to_degrees()
                ));
            }
            Some(LineAngle::at(from, to, &first))
        }
        None => None,
    };
    let loops = dyads(mechanism);
    let mut angles = Vec::with_capacity(steps);
    let mut flap = Vec::with_capacity(steps);
    let mut keys = vec![Vec::with_capacity(steps); loops.len()];
    let mut paths = vec![Vec::with_capacity(steps); signals.trace.len()];
    mechanism
        .sweep_positions(steps, |_, angle, x| {
            angles.push(angle);
            if let Some(w) = &wing {
                flap.push(w.key(x));
            }
            for (k, &p) in loops.iter().enumerate() {
                keys[k].push(dyad_transmission_key(mechanism, p, x));
            }
            for (path, &p) in paths.iter_mut().zip(&signals.trace) {
                path.push(x[p.0]);
            }
        })
        .map_err(|lock| mechanism.describe_lock(&lock))?;
    // Every sample closed; a crank loop that cannot turn fully still fails between two.
    if let Some(message) = crank_loops_turn_fully(mechanism) {
        return Err(message);
    }
    let solved = |angle: f64| pose_per_radian(mechanism, angle);
    let wing = wing.map(|w| {
        let range = periodic_range(&angles, &flap, |a| solved(a).map(|p| w.signal(&p)));
        let downstroke = (range.min.angle - range.max.angle).rem_euclid(TAU);
        let upstroke = TAU - downstroke;
        WingFlap {
            line: w,
            up: range.max,
            down: Extremum {
                angle: range.min.angle,
                value: -range.min.value,
            },
            downstroke_fraction: downstroke / TAU,
            time_ratio: downstroke.max(upstroke) / downstroke.min(upstroke),
        }
    });
    let transmission = loop_transmissions(mechanism, &loops, &angles, &keys, solved);
    let traces = paths
        .into_iter()
        .zip(&signals.trace)
        .map(|(path, &p)| TracedPath {
            point: mechanism.name(p).to_string(),
            shape: analyze_path(&path),
            path,
        })
        .collect();
    Ok(LinkageAnalysis {
        mobility: mobility(mechanism),
        transmission,
        wing,
        traces,
    })
}
