//! Manufacturing tolerance of one design (`[tolerance]`): Monte-Carlo builds, sensitivities
//! and the linearised prediction beside them.
//!
//! - **Builds.** Build `i` draws every toleranced dimension's deviation from its own random
//!   stream, seeded from `(seed, i)` alone ([`deviations`]), and is evaluated under the
//!   problem's constraints and loads. The builds run in parallel (rayon) and are collected in
//!   index order; every sum runs in that order and every percentile is read off a sorted copy,
//!   so the result is the same for any number of threads. A build that cannot be evaluated
//!   (it cannot be assembled over the whole turn) is a failure: counted apart, and counted as
//!   breaking every margin; the figures' statistics are those of the builds that assemble.
//! - **Statistics.** Mean; standard deviation with the `n - 1` divisor (0 for one value);
//!   percentiles by linear interpolation between order statistics at rank `(n - 1) p` (the
//!   sorted values `x_0..x_{n-1}`; Hyndman and Fan's definition 7). A margin's break fraction
//!   `p` is the fraction of all builds that break it, with the binomial standard error
//!   `sqrt(p (1 - p) / n)` and the 95 % Wilson score interval.
//! - **Sensitivities.** Of every figure and margin to every dimension: analytic where the
//!   kinematics give them in closed form (the four-bar's transmission-angle extremes, at crank
//!   angles 0 and pi, [`four_bar_transmission`]), otherwise central differences with the step
//!   [`STEP_FRACTION`] times the dimension's tolerance.
//! - **Linearised prediction.** `sigma_m^2 = sum_i (dm/dd_i)^2 sigma_i^2` and, taking the
//!   margin as normal, the break fraction `Phi(-m / sigma_m)`: an estimate independent of the
//!   builds, stated beside them with the gap in standard errors.
//!
//! - **Work units.** Each build ([`build`]) and each side of a central difference
//!   ([`difference_side`]) is a unit, read against the [`plan`] (the drawn design evaluated
//!   once); [`assemble`] makes the analysis from them in index order, so [`analyse`] computes
//!   them all in parallel and a sharded run computes a slice.
//!
//! [`robust_margins`] is what a search with `robust_k` holds: each margin less `k` linearised
//! standard deviations.

use super::{evaluate_with_loads, Evaluation, EvaluationError};
use crate::analysis::{Shapes, Value};
use crate::constraints::{Constraint, Margin};
use crate::problem::kinds::FourBarSpec;
use crate::problem::tolerance::{key_unit, Distribution, ToleranceSpec};
use crate::problem::{AnalysisSettings, MechanismSpec, Problem};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;

/// Central-difference step of a dimension, as a fraction of its tolerance.
pub const STEP_FRACTION: f64 = 1e-3;

/// The normal quantile of a two-sided 95 % interval.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// The 1st and 99th percentiles reported.
pub const PERCENTILES: [f64; 2] = [0.01, 0.99];

/// How a sensitivity was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// In closed form.
    Analytic,
    /// By central differences.
    CentralDifference,
}

/// One toleranced dimension of the design analysed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DimensionSpread {
    /// The mechanism key.
    pub key: String,
    /// Its unit.
    pub unit: &'static str,
    /// Its drawn (nominal) value in this design.
    pub drawn: f64,
    /// Its tolerance.
    pub tolerance: f64,
    /// The standard deviation of its deviation.
    pub sigma: f64,
    /// The central-difference step.
    pub step: f64,
    /// The mean of the deviations drawn.
    pub sample_mean: f64,
    /// Their standard deviation.
    pub sample_std: f64,
}

/// Statistics of one quantity over the builds that gave it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stats {
    /// Values counted.
    pub n: usize,
    /// Their mean.
    pub mean: f64,
    /// Their standard deviation (`n - 1` divisor; 0 for one value).
    pub std: f64,
    /// The 1st percentile.
    pub p01: f64,
    /// The 99th percentile.
    pub p99: f64,
    /// The least.
    pub min: f64,
    /// The largest.
    pub max: f64,
}

impl Stats {
    /// The statistics of `values` (`None` when empty), sums in the given order.
    pub fn of(values: &[f64]) -> Option<Stats> {
        let n = values.len();
        if n == 0 {
            return None;
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let std = if n > 1 {
            (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        Some(Stats {
            n,
            mean,
            std,
            p01: percentile(&sorted, PERCENTILES[0]),
            p99: percentile(&sorted, PERCENTILES[1]),
            min: sorted[0],
            max: sorted[n - 1],
        })
    }
}

/// The `p` quantile of sorted, non-empty `values`: linear interpolation between the order
/// statistics at rank `(n - 1) p`.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// A fraction of builds with its binomial uncertainty.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fraction {
    /// Builds counted.
    pub count: usize,
    /// Builds in all.
    pub of: usize,
    /// `count / of`.
    pub fraction: f64,
    /// `sqrt(p (1 - p) / n)`.
    pub standard_error: f64,
    /// The 95 % Wilson score interval, lower end.
    pub wilson_low: f64,
    /// Its upper end.
    pub wilson_high: f64,
}

impl Fraction {
    /// `count` of `of` (at least one).
    pub fn new(count: usize, of: usize) -> Fraction {
        let n = of.max(1) as f64;
        let p = count as f64 / n;
        let z2 = Z_95 * Z_95;
        let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
        let half = Z_95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
        Fraction {
            count,
            of,
            fraction: p,
            standard_error: (p * (1.0 - p) / n).sqrt(),
            wilson_low: (centre - half).max(0.0),
            wilson_high: (centre + half).min(1.0),
        }
    }
}

/// The sensitivity of one quantity to one dimension, per unit of the dimension.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The sensitivity used: analytic where there is a closed form, else the central
    /// difference.
    pub value: Option<f64>,
    /// How `value` was found.
    pub method: Method,
    /// The central difference (the same as `value` unless that is analytic).
    pub central_difference: Option<f64>,
}

/// One figure over the builds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigureSpread {
    /// The figure's key.
    pub key: String,
    /// What a reader calls it.
    pub label: String,
    /// Its unit as shown.
    pub unit: String,
    /// Its value at the drawn design.
    pub nominal: f64,
    /// Over the assembled builds that gave it.
    pub stats: Option<Stats>,
    /// Assembled builds that did not give it.
    pub missing: usize,
    /// Per dimension.
    pub sensitivities: Vec<Sensitivity>,
    /// The linearised standard deviation.
    pub linear_std: Option<f64>,
}

/// One constraint margin over the builds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MarginSpread {
    /// The margin's name.
    pub name: String,
    /// Its unit.
    pub unit: &'static str,
    /// At the drawn design.
    pub nominal: f64,
    /// Over the assembled builds where it is finite.
    pub stats: Option<Stats>,
    /// Builds that break it (below zero, not a number, or not assembled).
    pub broken: Fraction,
    /// Per dimension.
    pub sensitivities: Vec<Sensitivity>,
    /// The linearised standard deviation.
    pub linear_std: Option<f64>,
    /// The linearised break fraction, `Phi(-m / sigma_m)`.
    pub linear_broken: Option<f64>,
    /// Monte-Carlo minus linearised break fraction, in standard errors of the former.
    pub gap_standard_errors: Option<f64>,
    /// With `robust_k`: the margin less `k` linearised standard deviations.
    pub robust_margin: Option<f64>,
}

/// The tolerance analysis of one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToleranceAnalysis {
    /// Which design ("nominal design", "optimum").
    pub design: String,
    /// How deviations are distributed.
    pub distribution: Distribution,
    /// The seed of the draws.
    pub seed: u64,
    /// Builds drawn.
    pub samples: usize,
    /// The toleranced dimensions.
    pub dimensions: Vec<DimensionSpread>,
    /// Builds that cannot be evaluated.
    pub unassembled: Fraction,
    /// Why the first of them cannot.
    pub first_failure: Option<String>,
    /// Every number figure of the design as a whole.
    pub figures: Vec<FigureSpread>,
    /// Every constraint margin.
    pub margins: Vec<MarginSpread>,
    /// Builds that break at least one margin (or cannot be assembled).
    pub any_broken: Fraction,
    /// The linearised bounds on that fraction: the largest single margin's, and the sum of
    /// all (at most 1).
    pub linear_any_broken: Option<(f64, f64)>,
    /// The `robust_k` of the section, if any.
    pub robust_k: Option<f64>,
}

/// The standard normal distribution function.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * puruspe::erfc(-x / std::f64::consts::SQRT_2)
}

/// The seed of build `index`'s random stream: SplitMix64's finaliser over the seed and the
/// index, so neighbouring builds get unrelated streams.
pub fn build_seed(seed: u64, index: u64) -> u64 {
    let mix = |mut z: u64| {
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    };
    mix(mix(seed.wrapping_add(0x9e37_79b9_7f4a_7c15)) ^ index)
}

/// The deviations of build `index`, one per dimension of `spec`, in each key's unit: normal
/// by the Box-Muller transform, or uniform on the tolerance.
pub fn deviations(spec: &ToleranceSpec, index: u64) -> Vec<f64> {
    let mut rng = StdRng::seed_from_u64(build_seed(spec.seed, index));
    spec.dimensions
        .iter()
        .map(|d| match spec.distribution {
            Distribution::Normal => {
                // u1 in (0, 1], so its logarithm is finite.
                let u1 = 1.0 - rng.random::<f64>();
                let u2 = rng.random::<f64>();
                let z = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
                spec.distribution.sigma(d.tolerance) * z
            }
            Distribution::Uniform => d.tolerance * (2.0 * rng.random::<f64>() - 1.0),
        })
        .collect()
}

/// What one design of a problem is evaluated with.
#[derive(Debug, Clone, Copy)]
pub struct Setting<'a> {
    /// The problem: constraints and loads.
    pub problem: &'a Problem,
    /// The sampling (the search's frequency, where it has one).
    pub settings: &'a AnalysisSettings,
    /// The traced paths' shapes to find.
    pub shapes: Shapes,
}

impl<'a> Setting<'a> {
    /// The setting of `problem` at `settings`, finding the shapes its constraints read.
    pub fn of(problem: &'a Problem, settings: &'a AnalysisSettings) -> Setting<'a> {
        let shapes = if problem.constraints.iter().any(|c| c.reads_path_shape()) {
            Shapes::First
        } else {
            Shapes::None
        };
        Setting {
            problem,
            settings,
            shapes,
        }
    }

    fn evaluate(&self, spec: &MechanismSpec) -> Result<Evaluation, EvaluationError> {
        evaluate_with_loads(
            spec,
            &self.problem.constraints,
            self.settings,
            self.problem.loads.as_ref(),
            self.shapes,
        )
    }
}

/// `spec` with each of `tolerance`'s dimensions moved by `deltas`.
fn moved(spec: &MechanismSpec, tolerance: &ToleranceSpec, deltas: &[f64]) -> MechanismSpec {
    let mut built = spec.clone();
    for (d, delta) in tolerance.dimensions.iter().zip(deltas) {
        if let Some(value) = built.parameter_mut(&d.key) {
            *value += delta;
        }
    }
    built
}

/// What one build gave: its figures (by the drawn design's figure list) and margins.
#[derive(Debug, Clone, PartialEq)]
pub struct Build {
    /// The figures of [`Plan::keys`], each where the build gives it finite.
    pub figures: Vec<Option<f64>>,
    /// The margins of [`Plan::margin_names`] (`-inf` for one the build does not give).
    pub margins: Vec<f64>,
}

/// The number figures of the design as a whole: (key, label, unit symbol, value).
fn number_figures(e: &Evaluation) -> Vec<(String, String, String, f64)> {
    e.figures()
        .iter()
        .filter(|f| f.group.is_none() && matches!(f.value, Value::Number(_)))
        .filter_map(|f| {
            let v = f.shown().filter(|v| v.is_finite())?;
            Some((
                f.key.to_string(),
                f.label.to_string(),
                f.unit.symbol().to_string(),
                v,
            ))
        })
        .collect()
}

/// `e`'s values of the figures `keys` and of its margins, in the order of `margin_names`.
fn read(e: &Evaluation, keys: &[String], margin_names: &[String]) -> Build {
    let figures = e.figures();
    let figure = |key: &str| {
        figures
            .iter()
            .find(|f| f.group.is_none() && f.key == key)
            .and_then(|f| f.shown())
            .filter(|v| v.is_finite())
    };
    let margin = |k: usize, name: &str| {
        let m = match e.margins.get(k) {
            Some(m) if m.name == name => Some(m),
            _ => e.margins.iter().find(|m| m.name == name),
        };
        m.map_or(f64::NEG_INFINITY, |m| m.margin)
    };
    Build {
        figures: keys.iter().map(|k| figure(k)).collect(),
        margins: margin_names
            .iter()
            .enumerate()
            .map(|(k, n)| margin(k, n))
            .collect(),
    }
}

/// Side `k` of the central differences (the sensitivities' work units, `2 n` for `n`
/// dimensions): dimension `k / 2` moved up by its step for even `k`, down for odd, and the
/// figures `keys` and margins `margin_names` read off it (`None` when it cannot be evaluated).
pub fn difference_side(
    setting: &Setting,
    spec: &MechanismSpec,
    tolerance: &ToleranceSpec,
    keys: &[String],
    margin_names: &[String],
    k: usize,
) -> Option<Build> {
    let n = tolerance.dimensions.len();
    let (j, sign) = (k / 2, if k.is_multiple_of(2) { 1.0 } else { -1.0 });
    let mut deltas = vec![0.0; n];
    deltas[j] = sign * (STEP_FRACTION * tolerance.dimensions[j].tolerance);
    setting
        .evaluate(&moved(spec, tolerance, &deltas))
        .ok()
        .map(|e| read(&e, keys, margin_names))
}

/// Central-difference sensitivities of the quantities of `base` (figures first, then
/// margins) to each dimension, per unit of the dimension, from the `sides` of
/// [`difference_side`]: `[dimension][quantity]`. A side that cannot be evaluated leaves the
/// one-sided difference; none, `None`.
fn central_differences(
    tolerance: &ToleranceSpec,
    base: &Build,
    sides: &[Option<Build>],
) -> Vec<Vec<Option<f64>>> {
    let n = tolerance.dimensions.len();
    let steps: Vec<f64> = tolerance
        .dimensions
        .iter()
        .map(|d| STEP_FRACTION * d.tolerance)
        .collect();
    let values = |b: &Build| -> Vec<Option<f64>> {
        b.figures
            .iter()
            .copied()
            .chain(b.margins.iter().map(|&m| Some(m).filter(|m| m.is_finite())))
            .collect()
    };
    let middle = values(base);
    (0..n)
        .map(|j| {
            let up = sides[2 * j].as_ref().map(values);
            let down = sides[2 * j + 1].as_ref().map(values);
            (0..middle.len())
                .map(|q| {
                    let at = |s: &Option<Vec<Option<f64>>>| s.as_ref().and_then(|v| v[q]);
                    let h = steps[j];
                    let d = match (at(&up), at(&down), middle[q]) {
                        (Some(u), Some(d), _) => (u - d) / (2.0 * h),
                        (Some(u), None, Some(m)) => (u - m) / h,
                        (None, Some(d), Some(m)) => (m - d) / h,
                        _ => return None,
                    };
                    d.is_finite().then_some(d)
                })
                .collect()
        })
        .collect()
}

/// The four-bar's transmission angle at crank angles 0 and pi (deg), from the law of cosines
/// on the triangle of coupler `b`, rocker `c` and the diagonal `e = d -+ a` from the crank pin
/// to the rocker pivot: `cos mu = (b^2 + c^2 - e^2) / (2 b c)`, with its derivatives by the
/// crank, coupler, rocker and ground lengths (deg/mm). `None` where the triangle does not
/// close.
pub fn four_bar_transmission(a: f64, b: f64, c: f64, d: f64) -> Option<[(f64, [f64; 4]); 2]> {
    let angle = |e: f64, de_da: f64| -> Option<(f64, [f64; 4])> {
        let cos = (b * b + c * c - e * e) / (2.0 * b * c);
        if cos.is_nan() || cos.abs() >= 1.0 {
            return None;
        }
        // d(acos x)/dx = -1 / sqrt(1 - x^2), in degrees.
        let dmu = -(1.0 - cos * cos).sqrt().recip().to_degrees();
        let dcos_de = -e / (b * c);
        let dcos_db = 1.0 / (2.0 * c) - c / (2.0 * b * b) + e * e / (2.0 * b * b * c);
        let dcos_dc = 1.0 / (2.0 * b) - b / (2.0 * c * c) + e * e / (2.0 * b * c * c);
        Some((
            cos.acos().to_degrees(),
            [
                dmu * dcos_de * de_da,
                dmu * dcos_db,
                dmu * dcos_dc,
                dmu * dcos_de,
            ],
        ))
    };
    Some([angle(d - a, -1.0)?, angle(d + a, 1.0)?])
}

/// The analytic sensitivities of a four-bar's transmission-angle extremes: for each of the
/// figures `transmission_angle_min` and `transmission_angle_max`, the closed form of
/// [`four_bar_transmission`] (or its supplement) that matches the figure's value at the drawn
/// design within 1e-6 deg, as (value, derivative by each key of the four lengths).
fn analytic_transmission(four_bar: &FourBarSpec, figure: f64) -> Option<[(&'static str, f64); 4]> {
    let angles = four_bar_transmission(
        four_bar.crank_mm,
        four_bar.coupler_mm,
        four_bar.rocker_mm,
        four_bar.ground_mm,
    )?;
    let keys = ["crank_mm", "coupler_mm", "rocker_mm", "ground_mm"];
    for (mu, grad) in angles {
        for (value, sign) in [(mu, 1.0), (180.0 - mu, -1.0)] {
            if (value - figure).abs() < 1e-6 {
                let mut out = [("", 0.0); 4];
                for (k, (key, g)) in keys.iter().zip(grad).enumerate() {
                    out[k] = (key, sign * g);
                }
                return Some(out);
            }
        }
    }
    None
}

/// What every build of one design is read against: the drawn design's number figures and
/// margins (one evaluation of the design itself).
#[derive(Debug, Clone)]
pub struct Plan {
    /// The drawn design's number figures: (key, label, unit symbol, value).
    figure_list: Vec<(String, String, String, f64)>,
    /// Their keys.
    pub keys: Vec<String>,
    /// The drawn design's margins, by name.
    pub margin_names: Vec<String>,
    /// The drawn design's own figures and margins.
    base: Build,
    /// The drawn design's margins.
    drawn_margins: Vec<Margin>,
}

/// The plan of the builds of the design `spec`: the design evaluated once.
pub fn plan(setting: &Setting, spec: &MechanismSpec) -> Result<Plan, EvaluationError> {
    let drawn = setting.evaluate(spec)?;
    let figure_list = number_figures(&drawn);
    let keys: Vec<String> = figure_list.iter().map(|f| f.0.clone()).collect();
    let margin_names: Vec<String> = drawn.margins.iter().map(|m| m.name.clone()).collect();
    let base = read(&drawn, &keys, &margin_names);
    Ok(Plan {
        figure_list,
        keys,
        margin_names,
        base,
        drawn_margins: drawn.margins,
    })
}

/// Build `index` of `spec` (a work unit): its deviations drawn ([`deviations`]), the moved
/// design evaluated and read against `plan`, or why it cannot be evaluated.
pub fn build(
    setting: &Setting,
    spec: &MechanismSpec,
    tolerance: &ToleranceSpec,
    plan: &Plan,
    index: u64,
) -> Result<Build, String> {
    let deltas = deviations(tolerance, index);
    setting
        .evaluate(&moved(spec, tolerance, &deltas))
        .map(|e| read(&e, &plan.keys, &plan.margin_names))
        .map_err(|e| e.to_string())
}

/// The number of central-difference sides of `tolerance` (two per dimension).
pub fn side_count(tolerance: &ToleranceSpec) -> usize {
    2 * tolerance.dimensions.len()
}

/// Analyse the tolerance of the design `spec` (named `design`) with `samples` builds: the
/// builds and the central differences' sides computed in parallel (collected in order), then
/// [`assemble`]d.
pub fn analyse(
    setting: &Setting,
    spec: &MechanismSpec,
    tolerance: &ToleranceSpec,
    samples: usize,
    design: &str,
) -> Result<ToleranceAnalysis, EvaluationError> {
    let plan = plan(setting, spec)?;
    let builds: Vec<Result<Build, String>> = (0..samples as u64)
        .into_par_iter()
        .map(|i| build(setting, spec, tolerance, &plan, i))
        .collect();
    let sides: Vec<Option<Build>> = (0..side_count(tolerance))
        .into_par_iter()
        .map(|k| difference_side(setting, spec, tolerance, &plan.keys, &plan.margin_names, k))
        .collect();
    Ok(assemble(
        setting, spec, tolerance, &plan, builds, &sides, design,
    ))
}

/// The tolerance analysis of the design `spec` (named `design`) from its `builds` (build `i`
/// at index `i`) and its central differences' `sides` (side `k` at index `k`).
pub fn assemble(
    setting: &Setting,
    spec: &MechanismSpec,
    tolerance: &ToleranceSpec,
    plan: &Plan,
    builds: Vec<Result<Build, String>>,
    sides: &[Option<Build>],
    design: &str,
) -> ToleranceAnalysis {
    let (keys, margin_names, base) = (&plan.keys, &plan.margin_names, &plan.base);
    let figure_list = &plan.figure_list;
    let outcomes: Vec<(Vec<f64>, Result<Build, String>)> = builds
        .into_iter()
        .enumerate()
        .map(|(i, b)| (deviations(tolerance, i as u64), b))
        .collect();
    let n = outcomes.len();
    let builds: Vec<&Build> = outcomes
        .iter()
        .filter_map(|(_, b)| b.as_ref().ok())
        .collect();
    let failed = n - builds.len();
    let first_failure = outcomes.iter().find_map(|(_, b)| b.as_ref().err().cloned());

    let sigmas = tolerance.sigmas();
    let dimensions: Vec<DimensionSpread> = tolerance
        .dimensions
        .iter()
        .enumerate()
        .map(|(j, d)| {
            let drawn: Vec<f64> = outcomes.iter().map(|(x, _)| x[j]).collect();
            let stats = Stats::of(&drawn);
            DimensionSpread {
                key: d.key.clone(),
                unit: key_unit(&d.key),
                drawn: spec.parameter(&d.key).unwrap_or(f64::NAN),
                tolerance: d.tolerance,
                sigma: sigmas[j],
                step: STEP_FRACTION * d.tolerance,
                sample_mean: stats.as_ref().map_or(f64::NAN, |s| s.mean),
                sample_std: stats.as_ref().map_or(f64::NAN, |s| s.std),
            }
        })
        .collect();

    let differences = central_differences(tolerance, base, sides);
    let mut sensitivity: Vec<Vec<Sensitivity>> = (0..keys.len() + margin_names.len())
        .map(|q| {
            differences
                .iter()
                .map(|per_dim| Sensitivity {
                    value: per_dim[q],
                    method: Method::CentralDifference,
                    central_difference: per_dim[q],
                })
                .collect()
        })
        .collect();
    // Closed forms where the kinematics give them.
    if let Some(four_bar) = spec.four_bar() {
        let mut analytic_figure = |quantity: &str| -> Option<[(&'static str, f64); 4]> {
            let q = keys.iter().position(|k| k == quantity)?;
            let grad = analytic_transmission(four_bar, base.figures[q]?)?;
            set_analytic(&mut sensitivity[q], tolerance, &grad, 1.0);
            Some(grad)
        };
        let least = analytic_figure("transmission_angle_min");
        let most = analytic_figure("transmission_angle_max");
        for c in &setting.problem.constraints {
            let Constraint::TransmissionAngle { min_deg, max_deg } = c else {
                continue;
            };
            for (name, grad, sign, reference) in [
                ("transmission_angle_min", least, 1.0, -min_deg),
                ("transmission_angle_max", most, -1.0, *max_deg),
            ] {
                let (Some(grad), Some(k)) = (grad, margin_names.iter().position(|m| m == name))
                else {
                    continue;
                };
                // The margin is the figure less its bound (or the bound less the figure):
                // checked at the drawn design before its derivative is taken from it.
                let figure = keys
                    .iter()
                    .position(|key| key == name)
                    .and_then(|q| base.figures[q]);
                let holds =
                    figure.is_some_and(|f| (sign * f + reference - base.margins[k]).abs() < 1e-9);
                if holds {
                    set_analytic(&mut sensitivity[keys.len() + k], tolerance, &grad, sign);
                }
            }
        }
    }
    let linear_std = |s: &[Sensitivity]| -> Option<f64> {
        let mut sum = 0.0;
        for (x, sigma) in s.iter().zip(&sigmas) {
            sum += (x.value? * sigma).powi(2);
        }
        Some(sum.sqrt())
    };

    let figures = figure_list
        .iter()
        .enumerate()
        .map(|(q, (key, label, unit, nominal))| {
            let values: Vec<f64> = builds.iter().filter_map(|b| b.figures[q]).collect();
            FigureSpread {
                key: key.clone(),
                label: label.clone(),
                unit: unit.clone(),
                nominal: *nominal,
                missing: builds.len() - values.len(),
                stats: Stats::of(&values),
                linear_std: linear_std(&sensitivity[q]),
                sensitivities: sensitivity[q].clone(),
            }
        })
        .collect();
    let broken_in = |k: usize, b: &Result<Build, String>| {
        b.as_ref()
            .map_or(true, |b| b.margins[k].is_nan() || b.margins[k] < 0.0)
    };
    let margins: Vec<MarginSpread> = plan
        .drawn_margins
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let values: Vec<f64> = builds
                .iter()
                .map(|b| b.margins[k])
                .filter(|v| v.is_finite())
                .collect();
            let broken = outcomes.iter().filter(|(_, b)| broken_in(k, b)).count();
            let broken = Fraction::new(broken, n);
            let s = &sensitivity[keys.len() + k];
            let sd = linear_std(s);
            let linear_broken = sd.and_then(|sd| linear_fraction(m.margin, sd));
            let gap = linear_broken.and_then(|p| {
                (broken.standard_error > 0.0).then(|| (broken.fraction - p) / broken.standard_error)
            });
            MarginSpread {
                name: m.name.clone(),
                unit: m.unit,
                nominal: m.margin,
                stats: Stats::of(&values),
                broken,
                sensitivities: s.clone(),
                linear_std: sd,
                linear_broken,
                gap_standard_errors: gap,
                robust_margin: tolerance
                    .robust_k
                    .zip(sd)
                    .map(|(k, sd)| m.margin - k * sd)
                    .filter(|r| r.is_finite()),
            }
        })
        .collect();
    let any = outcomes
        .iter()
        .filter(|(_, b)| (0..margin_names.len()).any(|k| broken_in(k, b)) || b.is_err())
        .count();
    let singles: Option<Vec<f64>> = margins.iter().map(|m| m.linear_broken).collect();
    let linear_any_broken = singles.filter(|s| !s.is_empty()).map(|s| {
        let most = s.iter().copied().fold(0.0, f64::max);
        (most, s.iter().sum::<f64>().min(1.0))
    });
    ToleranceAnalysis {
        design: design.to_string(),
        distribution: tolerance.distribution,
        seed: tolerance.seed,
        samples: n,
        dimensions,
        unassembled: Fraction::new(failed, n),
        first_failure,
        figures,
        margins,
        any_broken: Fraction::new(any, n),
        linear_any_broken,
        robust_k: tolerance.robust_k,
    }
}

/// Replace the sensitivities to the four lengths by the closed form `grad` times `sign`; the
/// other dimensions of a four-bar (its ground angle, spar offset and wing length) do not move
/// a transmission angle at all.
fn set_analytic(
    row: &mut [Sensitivity],
    tolerance: &ToleranceSpec,
    grad: &[(&'static str, f64); 4],
    sign: f64,
) {
    for (s, d) in row.iter_mut().zip(&tolerance.dimensions) {
        s.value = Some(
            grad.iter()
                .find(|(key, _)| *key == d.key)
                .map_or(0.0, |(_, g)| sign * g),
        );
        s.method = Method::Analytic;
    }
}

/// `Phi(-m / sigma)`: the fraction of normal builds of mean margin `m` and standard deviation
/// `sigma` below zero (a margin that does not move breaks always or never).
pub fn linear_fraction(m: f64, sigma: f64) -> Option<f64> {
    if !m.is_finite() || !sigma.is_finite() {
        return None;
    }
    Some(if sigma > 0.0 {
        normal_cdf(-m / sigma)
    } else if m < 0.0 {
        1.0
    } else {
        0.0
    })
}

/// The margins `margins` of the design `spec` (evaluated in `setting`) each less `k` of its
/// linearised standard deviations under `tolerance`, from central differences of the margins
/// (two more evaluations per dimension, one after the other): what a robust search holds at
/// zero.
pub fn robust_margins(
    setting: &Setting,
    spec: &MechanismSpec,
    tolerance: &ToleranceSpec,
    margins: &[Margin],
    k: f64,
) -> Vec<Margin> {
    let names: Vec<String> = margins.iter().map(|m| m.name.clone()).collect();
    let base = Build {
        figures: Vec::new(),
        margins: margins.iter().map(|m| m.margin).collect(),
    };
    let sides: Vec<Option<Build>> = (0..side_count(tolerance))
        .map(|k| difference_side(setting, spec, tolerance, &[], &names, k))
        .collect();
    let differences = central_differences(tolerance, &base, &sides);
    let sigmas = tolerance.sigmas();
    margins
        .iter()
        .enumerate()
        .map(|(q, m)| {
            let variance: Option<f64> = differences
                .iter()
                .zip(&sigmas)
                .map(|(per_dim, s)| per_dim[q].map(|d| (d * s).powi(2)))
                .sum();
            // A margin whose spread cannot be found is held as not met.
            let held = variance.map_or(f64::NEG_INFINITY, |v| m.margin - k * v.sqrt());
            Margin::new(m.name.clone(), held, m.unit)
        })
        .collect()
}

/// The JSON of an analysis: its fields, every null with its reason.
pub fn to_json(analysis: &ToleranceAnalysis) -> serde_json::Value {
    let mut value = serde_json::to_value(analysis).unwrap_or(serde_json::Value::Null);
    if let serde_json::Value::Object(object) = &mut value {
        if analysis.first_failure.is_none() {
            super::json::null_reason(object, "first_failure", "every build was assembled");
        }
        if analysis.robust_k.is_none() {
            super::json::null_reason(object, "robust_k", "the section sets no robust_k");
        }
        if analysis.linear_any_broken.is_none() {
            super::json::null_reason(
                object,
                "linear_any_broken",
                "a margin's linearised break fraction is unknown",
            );
        }
    }
    super::json::explain_nulls(&mut value);
    value
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let sorted = [0.0, 1.0, 2.0, 3.0, 4.0];
        assert_eq!(percentile(&sorted, 0.0), 0.0);
        assert_eq!(percentile(&sorted, 1.0), 4.0);
        // Rank (5 - 1) 0.3 = 1.2: 1 + 0.2 (2 - 1).
        assert!((percentile(&sorted, 0.3) - 1.2).abs() < 1e-15);
        assert_eq!(percentile(&[7.0], 0.99), 7.0);
    }

    #[test]
    fn fractions_carry_their_binomial_uncertainty() {
        // 50 of 100: sqrt(0.25 / 100) = 0.05; Wilson: centre 0.5, half-width
        // 1.96 / (1 + 1.96^2 / 100) sqrt(0.0025 + 1.96^2 / 40000) = 0.0962.
        let f = Fraction::new(50, 100);
        assert!((f.standard_error - 0.05).abs() < 1e-15);
        assert!((f.wilson_low - (0.5 - 0.0962)).abs() < 2e-4, "{f:?}");
        assert!((f.wilson_high - (0.5 + 0.0962)).abs() < 2e-4, "{f:?}");
        let none = Fraction::new(0, 10);
        assert_eq!(none.wilson_low, 0.0);
        // z^2 / (n + z^2) with n = 10.
        assert!((none.wilson_high - Z_95 * Z_95 / (10.0 + Z_95 * Z_95)).abs() < 1e-12);
    }

    #[test]
    fn the_normal_distribution_function_has_its_known_values() {
        assert!((normal_cdf(0.0) - 0.5).abs() < 1e-15);
        assert!((normal_cdf(-3.0) - 0.001_349_898_031_630_094_6).abs() < 1e-12);
        assert!((normal_cdf(Z_95) - 0.975).abs() < 1e-12);
    }

    /// The closed-form derivatives of the transmission angle against central differences of
    /// the closed form itself (step 1e-6 mm: error below 1e-6 deg/mm).
    #[test]
    fn transmission_derivatives_match_central_differences() {
        let lengths = [13.0, 130.0, 17.7, 130.0];
        let base = four_bar_transmission(lengths[0], lengths[1], lengths[2], lengths[3]).unwrap();
        for k in 0..4 {
            let h = 1e-6;
            let at = |s: f64| {
                let mut l = lengths;
                l[k] += s;
                four_bar_transmission(l[0], l[1], l[2], l[3]).unwrap()
            };
            let (up, down) = (at(h), at(-h));
            for side in 0..2 {
                let numeric = (up[side].0 - down[side].0) / (2.0 * h);
                assert!(
                    (numeric - base[side].1[k]).abs() < 1e-6,
                    "length {k}, side {side}: {numeric} vs {}",
                    base[side].1[k]
                );
            }
        }
        // Sarda's optimum sits on 40 deg at crank angle 0: (130^2 + 17.694^2 - 117^2) /
        // (2 130 17.694) = cos 40 deg within a hundredth of a degree.
        let optimum = four_bar_transmission(13.0, 130.0, 17.694, 130.0).unwrap();
        assert!((optimum[0].0 - 40.0).abs() < 0.01, "{}", optimum[0].0);
    }
}
