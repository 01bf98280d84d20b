//! A two-parameter map of one design (`[map]`): every grid point evaluated (in parallel, in a
//! fixed order, so the map is the same for any thread count), and, where one axis is the
//! frequency, the frequency of largest stroke amplitude along each line refined between grid
//! points by golden-section search, so a resonance is not quantised to the grid. A line across
//! the frequency axis (its points and its refinement) is the map's work unit ([`map_line`]);
//! [`assemble`] puts the lines back into the grid.

use super::{evaluate_with_loads, Evaluation};
use crate::analysis::Shapes;
use crate::problem::map::MapSpec;
use crate::problem::{MechanismSpec, Problem};
use rayon::prelude::*;
use serde::Serialize;

/// The key a map's resonance is refined along.
pub const FREQUENCY_KEY: &str = "torque_frequency_hz";

/// Golden-section steps of each line's refinement: the bracket of two grid spacings shrinks
/// by 0.618 per step, to 3e-4 of a spacing.
const GOLDEN_STEPS: usize = 18;

/// The figures a map records at each point, by quantity (shown units).
const AMPLITUDE: &str = "stroke_amplitude";

/// A map of one design: row-major arrays (`values[iy * x.len() + ix]`), a point that could
/// not be evaluated (no steady state) `null`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct Map {
    /// The key along x.
    pub x_key: String,
    /// The key along y.
    pub y_key: String,
    /// x values, file units.
    pub x: Vec<f64>,
    /// y values, file units.
    pub y: Vec<f64>,
    /// Peak-to-peak stroke in the steady state, deg.
    pub stroke_amplitude_deg: Vec<Option<f64>>,
    /// Cycle-mean lift, N.
    pub mean_lift_N: Vec<Option<f64>>,
    /// Cycle-mean input power, W.
    pub mean_input_power_W: Vec<Option<f64>>,
    /// Lead of the pitch over the stroke, deg.
    pub kinematic_phase_deg: Vec<Option<f64>>,
    /// Points that could not be evaluated, and the first one's reason.
    pub failed_points: usize,
    /// Why the first failed point failed.
    pub first_failure: Option<String>,
    /// Along each line of the other axis (where one axis is the frequency), the refined
    /// frequency of largest stroke amplitude.
    pub resonance: Vec<Resonance>,
    /// The refined frequency of largest amplitude over the whole map, Hz.
    pub amplitude_resonance_hz: Option<f64>,
}

impl Map {
    /// The map as JSON, every null with its reason.
    pub fn to_json(&self) -> serde_json::Value {
        let mut value = serde_json::to_value(self).unwrap_or(serde_json::Value::Null);
        if let serde_json::Value::Object(object) = &mut value {
            let why = "no steady state at that point: see first_failure";
            for key in [
                "stroke_amplitude_deg",
                "mean_lift_N",
                "mean_input_power_W",
                "kinematic_phase_deg",
            ] {
                let holds_null = object
                    .get(key)
                    .and_then(|v| v.as_array())
                    .is_some_and(|a| a.iter().any(|v| v.is_null()));
                if holds_null {
                    let reason = if self.failed_points > 0 {
                        why
                    } else {
                        "the design gives no such figure (a fixed pitch has no kinematic phase)"
                    };
                    super::json::null_reason(object, key, reason);
                }
            }
            if self.amplitude_resonance_hz.is_none() {
                super::json::null_reason(
                    object,
                    "amplitude_resonance_hz",
                    "neither axis of the map is torque_frequency_hz, or no point has a stroke",
                );
            }
            if self.first_failure.is_none() {
                super::json::null_reason(object, "first_failure", "every point was evaluated");
            }
        }
        value
    }
}

/// The amplitude resonance along one line of a map.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Resonance {
    /// The other key's value on this line, file units.
    pub at: f64,
    /// The frequency of largest stroke amplitude, Hz.
    pub frequency_hz: f64,
    /// That amplitude, deg.
    pub stroke_amplitude_deg: f64,
    /// Whether it was refined between grid points (false: the largest lies at an end of the
    /// frequency range, and the end is given).
    pub refined: bool,
}

/// One point's evaluation of `spec` with `key` set to `value` (figures only).
fn evaluate_at(
    problem: &Problem,
    spec: &MechanismSpec,
    keys: [(&str, f64); 2],
) -> Result<Evaluation, String> {
    let mut point = spec.clone();
    for (key, value) in keys {
        point = point
            .with_parameter(key, value)
            .ok_or_else(|| format!("{key} is not a key of this mechanism"))?;
    }
    point.validate().map_err(|e| e.to_string())?;
    evaluate_with_loads(
        &point,
        &[],
        &problem.analysis,
        problem.loads.as_ref(),
        Shapes::None,
    )
    .map_err(|e| e.to_string())
}

/// The shown value of `quantity`, when finite.
fn shown(e: &Evaluation, quantity: &str) -> Option<f64> {
    e.figures()
        .get(quantity)
        .and_then(|f| f.shown())
        .filter(|v| v.is_finite())
}

/// One point's figures: stroke amplitude, mean lift, mean input power and kinematic phase
/// (each `None` where the design gives none), or why the point could not be evaluated.
pub type PointFigures = Result<[Option<f64>; 4], String>;

/// One line of a map, its work unit: every grid point along the frequency axis at one value
/// of the other key (along x when neither axis is the frequency), and that line's refined
/// amplitude resonance.
#[derive(Debug, Clone, PartialEq)]
pub struct MapLine {
    /// The points in the order of the frequency axis (of x without one).
    pub points: Vec<PointFigures>,
    /// The refined resonance, where one axis is the frequency and some point has a stroke.
    pub resonance: Option<Resonance>,
}

/// How a map's grid is cut into lines: whether the frequency runs along x, along y or
/// neither (then the lines run along x, unrefined).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Lines {
    AlongX { refined: bool },
    AlongY,
}

impl Lines {
    fn of(map: &MapSpec) -> Lines {
        if map.y.key == FREQUENCY_KEY && map.x.key != FREQUENCY_KEY {
            Lines::AlongY
        } else {
            Lines::AlongX {
                refined: map.x.key == FREQUENCY_KEY,
            }
        }
    }

    /// (line count, points per line) of an `nx` by `ny` grid.
    fn shape(self, nx: usize, ny: usize) -> (usize, usize) {
        match self {
            Lines::AlongX { .. } => (ny, nx),
            Lines::AlongY => (nx, ny),
        }
    }

    /// The row-major index of point `k` of `line` in a grid `nx` wide.
    fn index(self, nx: usize, line: usize, k: usize) -> usize {
        match self {
            Lines::AlongX { .. } => line * nx + k,
            Lines::AlongY => k * nx + line,
        }
    }
}

/// The number of lines of `map` (its work units).
pub fn line_count(map: &MapSpec) -> usize {
    Lines::of(map)
        .shape(map.x.values().len(), map.y.values().len())
        .0
}

/// The number of points on each line of `map`.
pub fn line_length(map: &MapSpec) -> usize {
    Lines::of(map)
        .shape(map.x.values().len(), map.y.values().len())
        .1
}

/// Line `line` of the map of `spec` over `map`: its points evaluated in parallel (collected in
/// order) and then, where one axis is the frequency, its resonance refined by golden-section
/// search between the grid points beside its largest amplitude.
pub fn map_line(problem: &Problem, spec: &MechanismSpec, map: &MapSpec, line: usize) -> MapLine {
    let (x, y) = (map.x.values(), map.y.values());
    let (xk, yk) = (map.x.key.as_str(), map.y.key.as_str());
    let lines = Lines::of(map);
    let (_, length) = lines.shape(x.len(), y.len());
    let points: Vec<PointFigures> = (0..length)
        .into_par_iter()
        .map(|k| {
            let i = lines.index(x.len(), line, k);
            let (ix, iy) = (i % x.len(), i / x.len());
            evaluate_at(problem, spec, [(xk, x[ix]), (yk, y[iy])]).map(|e| {
                [
                    shown(&e, AMPLITUDE),
                    shown(&e, "mean_lift"),
                    shown(&e, "mean_input_power"),
                    shown(&e, "kinematic_phase"),
                ]
            })
        })
        .collect();
    let resonance = match lines {
        Lines::AlongX { refined: false } => None,
        Lines::AlongX { refined: true } => resonance(problem, spec, &x, (yk, y[line]), &points),
        Lines::AlongY => resonance(problem, spec, &y, (xk, x[line]), &points),
    };
    MapLine { points, resonance }
}

/// The map of `spec` (the problem's reported design) over `map`: every line computed in
/// parallel and assembled in order.
pub fn map(problem: &Problem, spec: &MechanismSpec, map: &MapSpec) -> Map {
    let lines: Vec<MapLine> = (0..line_count(map))
        .into_par_iter()
        .map(|line| map_line(problem, spec, map, line))
        .collect();
    assemble(map, lines)
}

/// The map over `map` from its lines, in line order (one per [`line_count`]).
pub fn assemble(map: &MapSpec, lines: Vec<MapLine>) -> Map {
    let (x, y) = (map.x.values(), map.y.values());
    let shape = Lines::of(map);
    let mut grid: Vec<Option<PointFigures>> = vec![None; x.len() * y.len()];
    let mut resonance = Vec::new();
    for (line, l) in lines.into_iter().enumerate() {
        for (k, p) in l.points.into_iter().enumerate() {
            grid[shape.index(x.len(), line, k)] = Some(p);
        }
        resonance.extend(l.resonance);
    }
    let points: Vec<PointFigures> = grid
        .into_iter()
        .map(|p| p.unwrap_or_else(|| Err("the point was not computed".into())))
        .collect();
    let column = |j: usize| -> Vec<Option<f64>> {
        points
            .iter()
            .map(|p| p.as_ref().ok().and_then(|v| v[j]))
            .collect()
    };
    let failed_points = points.iter().filter(|p| p.is_err()).count();
    let first_failure = points.iter().find_map(|p| p.as_ref().err().cloned());
    let amplitude_resonance_hz = resonance
        .iter()
        .max_by(|a, b| a.stroke_amplitude_deg.total_cmp(&b.stroke_amplitude_deg))
        .map(|r| r.frequency_hz);
    Map {
        x_key: map.x.key.clone(),
        y_key: map.y.key.clone(),
        stroke_amplitude_deg: column(0),
        mean_lift_N: column(1),
        mean_input_power_W: column(2),
        kinematic_phase_deg: column(3),
        x,
        y,
        failed_points,
        first_failure,
        resonance,
        amplitude_resonance_hz,
    }
}

/// The refined amplitude resonance of one line across the frequency axis (`frequencies`), at
/// `(other_key, other)`, from the line's `points` (none when no point has a stroke).
fn resonance(
    problem: &Problem,
    spec: &MechanismSpec,
    frequencies: &[f64],
    (other_key, other): (&str, f64),
    points: &[PointFigures],
) -> Option<Resonance> {
    let (best, peak) = points
        .iter()
        .enumerate()
        .filter_map(|(k, p)| p.as_ref().ok().and_then(|v| v[0]).map(|a| (k, a)))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    let base = Resonance {
        at: other,
        frequency_hz: frequencies[best],
        stroke_amplitude_deg: peak,
        refined: false,
    };
    if best == 0 || best + 1 == frequencies.len() {
        return Some(base);
    }
    let amplitude_at = |f: f64| {
        evaluate_at(problem, spec, [(FREQUENCY_KEY, f), (other_key, other)])
            .ok()
            .and_then(|e| shown(&e, AMPLITUDE))
            .unwrap_or(f64::NEG_INFINITY)
    };
    let (f, a) = golden_maximum(
        amplitude_at,
        frequencies[best - 1],
        frequencies[best + 1],
        (frequencies[best], peak),
    );
    Some(Resonance {
        frequency_hz: f,
        stroke_amplitude_deg: a,
        refined: true,
        ..base
    })
}

/// The maximum of `f` on `[low, high]` by golden-section search, never below the `known`
/// point.
fn golden_maximum(
    f: impl Fn(f64) -> f64,
    mut low: f64,
    mut high: f64,
    known: (f64, f64),
) -> (f64, f64) {
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let mut a = high - ratio * (high - low);
    let mut b = low + ratio * (high - low);
    let (mut fa, mut fb) = (f(a), f(b));
    let mut best = known;
    for _ in 0..GOLDEN_STEPS {
        if fa >= fb {
            high = b;
            b = a;
            fb = fa;
            a = high - ratio * (high - low);
            fa = f(a);
        } else {
            low = a;
            a = b;
            fa = fb;
            b = low + ratio * (high - low);
            fb = f(b);
        }
        for (x, v) in [(a, fa), (b, fb)] {
            if v > best.1 {
                best = (x, v);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::golden_maximum;

    #[test]
    fn golden_section_finds_a_parabola_peak() {
        let (x, v) = golden_maximum(
            |x| 3.0 - (x - 0.731).powi(2),
            0.6,
            0.9,
            (0.7, 3.0 - 0.031f64.powi(2)),
        );
        assert!((x - 0.731).abs() < 1e-4, "{x}");
        assert!((v - 3.0).abs() < 1e-8);
    }
}
