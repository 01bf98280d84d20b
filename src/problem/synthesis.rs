//! The `[synthesis]` section of a four-bar problem: Freudenstein function generation from
//! precision pairs (crank angle, rocker angle, degrees from the ground line O2 -> O4), given
//! explicitly or sampled at Chebyshev spacing from a sinusoidal target, with optional bounds on
//! the crank and rocker lengths. Validated here with field-level errors and converted to SI
//! once; the section is checked to give a four-bar at load, so that a problem whose pairs
//! admit none is a file error.
//!
//! The four-bar that the section synthesises replaces the crank, coupler, rocker and ground
//! lengths and the circuit of `[mechanism]` (which the four-bar schema still asks for); the
//! ground angle, spar offset, wing length and attached points stay the mechanism's own.

use super::kinds::{FourBarSpec, MechanismSpec};
use super::{field, FieldError};
use crate::synthesis::freudenstein::{
    self, chebyshev_spacing, CoefficientBounds, Interval, PrecisionPoint, Synthesis, SynthesisError,
};
use serde::Deserialize;

/// The section as written (mm and degrees).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SynthesisFile {
    /// What is synthesised (`function_generation`).
    pub kind: SynthesisKind,
    /// Ground length O2 -> O4 of the synthesised four-bar, mm.
    pub ground_mm: f64,
    /// Bounds on the crank length, mm (they bound K1 = ground / crank).
    pub crank_mm: Option<LengthRange>,
    /// Bounds on the rocker length, mm (they bound K2 = ground / rocker).
    pub rocker_mm: Option<LengthRange>,
    /// Explicit precision pairs.
    pub points: Option<Vec<PairFile>>,
    /// A sinusoidal rocker motion sampled at Chebyshev spacing.
    pub target: Option<SineTargetFile>,
}

/// What is synthesised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SynthesisKind {
    /// The rocker angle as a prescribed function of the crank angle.
    FunctionGeneration,
}

/// A closed range of lengths, mm.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LengthRange {
    /// Shortest allowed length, mm (positive).
    pub min: f64,
    /// Longest allowed length, mm (not below `min`).
    pub max: f64,
}

/// One precision pair, degrees counter-clockwise from the ground line O2 -> O4.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairFile {
    /// Crank angle, deg.
    pub crank_deg: f64,
    /// Rocker angle wanted at that crank angle, deg.
    pub rocker_deg: f64,
}

/// `rocker_deg = mean_deg + amplitude_deg * sin(crank_deg + phase_deg)` over crank angles
/// `from_deg` to `to_deg`, sampled at `points` Chebyshev-spaced crank angles.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineTargetFile {
    /// Mean rocker angle, deg.
    pub mean_deg: f64,
    /// Half the peak-to-peak swing.
    pub amplitude_deg: f64,
    /// Phase added to the crank angle, deg; default 0.
    #[serde(default)]
    pub phase_deg: f64,
    /// First crank angle of the range, deg; default 0.
    #[serde(default)]
    pub from_deg: f64,
    /// Last crank angle of the range, deg (above `from_deg`); default 360.
    #[serde(default = "full_turn")]
    pub to_deg: f64,
    /// Number of precision pairs sampled (3..10000).
    pub points: usize,
}

fn full_turn() -> f64 {
    360.0
}

/// A validated `[synthesis]` section, SI (metres, radians).
#[derive(Debug, Clone, PartialEq)]
pub struct SynthesisSpec {
    /// Ground length, m.
    pub ground: f64,
    /// Crank length range, m.
    pub crank: Option<Interval>,
    /// Rocker length range, m.
    pub rocker: Option<Interval>,
    /// The rocker motion wanted.
    pub wanted: WantedMotion,
}

/// The rocker motion wanted.
#[derive(Debug, Clone, PartialEq)]
pub enum WantedMotion {
    /// Explicit precision pairs (the wanted function is known only there).
    Pairs(Vec<PrecisionPoint>),
    /// A sinusoid, sampled at Chebyshev spacing for the precision pairs.
    Sine(SineTarget),
}

/// `rocker = mean + amplitude sin(crank + phase)` over crank angles `from` to `to`, radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineTarget {
    /// Mean rocker angle, rad.
    pub mean: f64,
    /// Half the peak-to-peak swing, rad.
    pub amplitude: f64,
    /// Phase added to the crank angle, rad.
    pub phase: f64,
    /// First crank angle of the range, rad.
    pub from: f64,
    /// Last crank angle of the range, rad.
    pub to: f64,
    /// Number of precision pairs.
    pub count: usize,
}

impl SineTarget {
    /// The wanted rocker angle at crank angle `crank`, radians.
    pub fn rocker_angle(&self, crank: f64) -> f64 {
        self.mean + self.amplitude * (crank + self.phase).sin()
    }
}

impl SynthesisSpec {
    /// The precision pairs, in the order given (a target's in increasing crank angle).
    pub fn precision_points(&self) -> Vec<PrecisionPoint> {
        match &self.wanted {
            WantedMotion::Pairs(points) => points.clone(),
            WantedMotion::Sine(t) => chebyshev_spacing(t.from, t.to, t.count)
                .into_iter()
                .map(|input| PrecisionPoint {
                    input,
                    output: t.rocker_angle(input),
                })
                .collect(),
        }
    }

    /// The crank-angle range the wanted motion covers, radians: the target's, or the span of
    /// the explicit pairs.
    pub fn input_range(&self) -> (f64, f64) {
        match &self.wanted {
            WantedMotion::Sine(t) => (t.from, t.to),
            WantedMotion::Pairs(points) => points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    (lo.min(p.input), hi.max(p.input))
                }),
        }
    }

    /// Bounds on K1 and K2 from the length ranges (a missing range leaves its coefficient
    /// free); K3 is free.
    pub fn bounds(&self) -> CoefficientBounds {
        let reciprocal = |range: Option<Interval>| {
            range.map_or(Interval::ALL, |r| {
                Interval::new(self.ground / r.max, self.ground / r.min)
            })
        };
        CoefficientBounds {
            k1: reciprocal(self.crank),
            k2: reciprocal(self.rocker),
            k3: Interval::ALL,
        }
    }

    /// Fit, size and choose the circuit of the four-bar.
    pub fn synthesize(&self) -> Result<Synthesis, SynthesisError> {
        freudenstein::synthesize(&self.precision_points(), &self.bounds(), self.ground)
    }

    /// The file's names of the length bounds the fit sits on (`crank_mm.min`, ...): K1 at its
    /// upper bound is the crank at its shortest, and so on.
    pub fn active_bounds(&self, synthesis: &Synthesis) -> Vec<&'static str> {
        let bounds = self.bounds();
        let fit = &synthesis.fit;
        let mut active = Vec::new();
        for (j, k, names) in [
            (0, bounds.k1, ["crank_mm.min", "crank_mm.max"]),
            (1, bounds.k2, ["rocker_mm.min", "rocker_mm.max"]),
        ] {
            if !fit.active[j] {
                continue;
            }
            let value = fit.k[j];
            let near = |bound: f64| (value - bound).abs() <= 1e-9 * (1.0 + bound.abs());
            if near(k.max) {
                active.push(names[0]);
            }
            if near(k.min) {
                active.push(names[1]);
            }
        }
        active
    }

    /// `four_bar` with the synthesised lengths and circuit, mm.
    pub fn apply(&self, four_bar: &FourBarSpec, synthesis: &Synthesis) -> FourBarSpec {
        let l = &synthesis.lengths;
        FourBarSpec {
            crank_mm: l.crank * 1e3,
            coupler_mm: l.coupler * 1e3,
            rocker_mm: l.rocker * 1e3,
            ground_mm: l.ground * 1e3,
            circuit: synthesis.circuit,
            ..four_bar.clone()
        }
    }
}

fn finite(at: String, value: f64) -> Result<f64, FieldError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(field(
            at,
            format!("must be a finite angle in degrees, got {value}"),
        ))
    }
}

fn length_range(name: &str, range: &LengthRange) -> Result<Interval, FieldError> {
    let at = |k: &str| format!("synthesis.{name}.{k}");
    for (key, value) in [("min", range.min), ("max", range.max)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(field(
                at(key),
                format!("must be a positive length in mm, got {value}"),
            ));
        }
    }
    if range.min > range.max {
        return Err(field(
            at("min"),
            format!(
                "the range is empty: min {} is above max {}",
                range.min, range.max
            ),
        ));
    }
    Ok(Interval::new(range.min * 1e-3, range.max * 1e-3))
}

/// Validate the section of a `kind` mechanism, convert it to SI, and check that it gives a
/// four-bar.
pub fn synthesis_spec(
    file: &SynthesisFile,
    mechanism: &MechanismSpec,
) -> Result<SynthesisSpec, FieldError> {
    if mechanism.four_bar().is_none() {
        return Err(field(
            "synthesis",
            format!(
                "function generation synthesises a four_bar mechanism, not a {} one",
                mechanism.kind()
            ),
        ));
    }
    let SynthesisKind::FunctionGeneration = file.kind;
    if !(file.ground_mm.is_finite() && file.ground_mm > 0.0) {
        return Err(field(
            "synthesis.ground_mm",
            format!("must be a positive length in mm, got {}", file.ground_mm),
        ));
    }
    let crank = file
        .crank_mm
        .as_ref()
        .map(|r| length_range("crank_mm", r))
        .transpose()?;
    let rocker = file
        .rocker_mm
        .as_ref()
        .map(|r| length_range("rocker_mm", r))
        .transpose()?;
    let wanted = match (&file.points, &file.target) {
        (Some(_), Some(_)) => {
            return Err(field(
                "synthesis.target",
                "give either precision points or a target, not both",
            ))
        }
        (None, None) => {
            return Err(field(
                "synthesis",
                "give the precision pairs (points = [{ crank_deg, rocker_deg }, ...]) or a \
                 target (target = { mean_deg, amplitude_deg, points, ... })",
            ))
        }
        (Some(points), None) => {
            if points.len() < 3 {
                return Err(field(
                    "synthesis.points",
                    format!(
                        "at least three precision pairs are needed, got {}",
                        points.len()
                    ),
                ));
            }
            let mut pairs = Vec::with_capacity(points.len());
            for (i, p) in points.iter().enumerate() {
                let at = |k: &str| format!("synthesis.points[{i}].{k}");
                pairs.push(PrecisionPoint {
                    input: finite(at("crank_deg"), p.crank_deg)?.to_radians(),
                    output: finite(at("rocker_deg"), p.rocker_deg)?.to_radians(),
                });
            }
            WantedMotion::Pairs(pairs)
        }
        (None, Some(t)) => {
            let at = |k: &str| format!("synthesis.target.{k}");
            for (key, value) in [
                ("mean_deg", t.mean_deg),
                ("amplitude_deg", t.amplitude_deg),
                ("phase_deg", t.phase_deg),
                ("from_deg", t.from_deg),
                ("to_deg", t.to_deg),
            ] {
                finite(at(key), value)?;
            }
            if t.from_deg >= t.to_deg {
                return Err(field(
                    at("to_deg"),
                    format!(
                        "the range is empty: to_deg {} is not above from_deg {}",
                        t.to_deg, t.from_deg
                    ),
                ));
            }
            if t.points < 3 {
                return Err(field(
                    at("points"),
                    format!(
                        "at least three precision pairs are needed, got {}",
                        t.points
                    ),
                ));
            }
            if t.points > 10_000 {
                return Err(field(
                    at("points"),
                    format!("at most 10000 precision pairs, got {}", t.points),
                ));
            }
            WantedMotion::Sine(SineTarget {
                mean: t.mean_deg.to_radians(),
                amplitude: t.amplitude_deg.to_radians(),
                phase: t.phase_deg.to_radians(),
                from: t.from_deg.to_radians(),
                to: t.to_deg.to_radians(),
                count: t.points,
            })
        }
    };
    let spec = SynthesisSpec {
        ground: file.ground_mm * 1e-3,
        crank,
        rocker,
        wanted,
    };
    spec.synthesize().map_err(|e| {
        field(
            "synthesis",
            format!("the precision pairs give no four-bar: {e}"),
        )
    })?;
    Ok(spec)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(crank: Option<(f64, f64)>, rocker: Option<(f64, f64)>) -> SynthesisSpec {
        let range = |r: Option<(f64, f64)>| r.map(|(a, b)| Interval::new(a, b));
        SynthesisSpec {
            ground: 0.058,
            crank: range(crank),
            rocker: range(rocker),
            wanted: WantedMotion::Pairs(Vec::new()),
        }
    }

    /// K1 = d / a: a crank of 5 to 40 mm on a 58 mm ground bounds K1 to [1.45, 11.6]; a
    /// missing range leaves the coefficient free.
    #[test]
    fn length_ranges_bound_the_reciprocal_coefficients() {
        let b = spec(Some((0.005, 0.040)), None).bounds();
        assert!((b.k1.min - 1.45).abs() < 1e-12 && (b.k1.max - 11.6).abs() < 1e-12);
        assert_eq!(b.k2, Interval::ALL);
        assert_eq!(b.k3, Interval::ALL);
    }

    /// Chebyshev pairs of a sine target over 0..360 deg with 4 points sit at
    /// 180 (1 - cos((2j - 1) 22.5 deg)) deg and carry the sine's value there.
    #[test]
    fn a_sine_target_is_sampled_at_chebyshev_crank_angles() {
        let target = SineTarget {
            mean: 1.0,
            amplitude: 0.5,
            phase: 0.25,
            from: 0.0,
            to: std::f64::consts::TAU,
            count: 4,
        };
        let s = SynthesisSpec {
            wanted: WantedMotion::Sine(target),
            ..spec(None, None)
        };
        let points = s.precision_points();
        for (j, p) in points.iter().enumerate() {
            let want =
                (180.0 * (1.0 - ((2 * j + 1) as f64 * 22.5f64).to_radians().cos())).to_radians();
            assert!((p.input - want).abs() < 1e-12);
            assert!((p.output - (1.0 + 0.5 * (want + 0.25).sin())).abs() < 1e-12);
        }
        assert_eq!(s.input_range(), (0.0, std::f64::consts::TAU));
    }
}
