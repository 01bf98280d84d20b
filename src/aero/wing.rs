//! One flapping wing as the blade-element model sees it: its span and planform (chord along
//! the span), where it sits on the flap axis, how its mass is spread, where the pitch axis
//! lies in the chord, and the law of its passive pitch twist. Geometry and mass figures
//! (area, mean chord, aspect ratio, moment of inertia and first mass moment about the flap
//! axis) are integrals in closed form over the planform.
//!
//! Distances: `y` runs along the span from the wing root (0) to the tip (`length`); the
//! distance from the flap axis is r = `root_offset` + y.

use super::AeroError;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};
use std::ops::Range;

/// Chord as a function of the distance from the root.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Planform {
    /// The same chord (m) from root to tip.
    Rectangular {
        /// Chord, m.
        chord: f64,
    },
    /// c(y) = c0 √(1 − (y/L)²): a quarter ellipse with root chord c0 (m).
    Elliptic {
        /// Root chord c0, m.
        root_chord: f64,
    },
    /// (distance from the root, chord), m, strictly increasing in distance and within the
    /// wing's length; the chord is linear between stations and zero outside the first and
    /// last station (e.g. a membrane outline).
    Stations(Vec<(f64, f64)>),
}

/// How the wing's mass is spread along the span.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MassDistribution {
    /// Equal mass per unit span (a spar-dominated wing).
    Uniform,
    /// Mass per unit span proportional to the chord (a membrane of uniform areal density).
    ProportionalToChord,
}

/// Passive pitch twist of seed 003 §7.3: β(t, y) = (y / L)(β0 + β_max sin(2π f t + φ)), the
/// twist growing linearly from the root (no twist) to the tip. β is the rotation of a strip's
/// chord about the span axis, positive leading edge up (it raises the angle of attack in
/// forward flight); t is the time of the sampled flap motion, t = 0 at its first sample.
/// With the flap motion θ = A sin 2πft, the default φ = 90° gives β_max cos 2πft: leading edge
/// up while the wing rises, down while it falls (the seed's "out of phase").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PitchLaw {
    /// β0, rad: mean twist at the tip.
    pub beta0: f64,
    /// β_max, rad: amplitude of the twist at the tip.
    pub beta_max: f64,
    /// φ, rad: phase of the twist.
    pub phase: f64,
}

impl Default for PitchLaw {
    /// No twist, with the seed's phase of 90 degrees.
    fn default() -> Self {
        PitchLaw {
            beta0: 0.0,
            beta_max: 0.0,
            phase: FRAC_PI_2,
        }
    }
}

impl PitchLaw {
    /// Twist at the tip and its first two time derivatives, (rad, rad/s, rad/s²), at time `t`
    /// for flapping at `frequency` (Hz). A strip at fraction y/L of the span has y/L times
    /// these.
    pub fn tip(&self, t: f64, frequency: f64) -> (f64, f64, f64) {
        let omega = 2.0 * PI * frequency;
        let (s, c) = (omega * t + self.phase).sin_cos();
        (
            self.beta0 + self.beta_max * s,
            self.beta_max * omega * c,
            -self.beta_max * omega * omega * s,
        )
    }
}

/// One wing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wing {
    /// Root to tip along the span, m.
    pub length: f64,
    /// Flap axis to the wing root, m (the body's half-width, or zero).
    pub root_offset: f64,
    /// Chord along the span.
    pub planform: Planform,
    /// kg.
    pub mass: f64,
    /// How the mass is spread along the span.
    pub mass_distribution: MassDistribution,
    /// Position of the pitch (twist) axis as a fraction of the chord from the leading edge:
    /// 0 is a leading-edge spar, 0.25 the quarter chord.
    pub pitch_axis: f64,
    /// The law of the passive pitch twist.
    pub pitch: PitchLaw,
}

impl Wing {
    /// Check every field; the blade-element model refuses a wing that fails this.
    pub fn validate(&self) -> Result<(), AeroError> {
        positive("wing length", self.length)?;
        non_negative("wing root offset", self.root_offset)?;
        non_negative("wing mass", self.mass)?;
        if !(self.pitch_axis.is_finite() && (0.0..=1.0).contains(&self.pitch_axis)) {
            return Err(AeroError::PitchAxis(self.pitch_axis));
        }
        finite("pitch beta0", self.pitch.beta0)?;
        finite("pitch beta_max", self.pitch.beta_max)?;
        finite("pitch phase", self.pitch.phase)?;
        match &self.planform {
            Planform::Rectangular { chord } => positive("chord", *chord)?,
            Planform::Elliptic { root_chord } => positive("root chord", *root_chord)?,
            Planform::Stations(stations) => self.validate_stations(stations)?,
        }
        Ok(())
    }

    fn validate_stations(&self, stations: &[(f64, f64)]) -> Result<(), AeroError> {
        if stations.len() < 2 {
            return Err(AeroError::TooFewStations(stations.len()));
        }
        // Station distances come from file units; allow rounding at the tip.
        let tip = self.length * (1.0 + 1e-9);
        for (index, &(y, chord)) in stations.iter().enumerate() {
            if !(y.is_finite() && (0.0..=tip).contains(&y)) {
                return Err(AeroError::StationOutsideWing {
                    index,
                    position: y,
                    length: self.length,
                });
            }
            if !(chord.is_finite() && chord >= 0.0) {
                return Err(AeroError::StationChord { index, chord });
            }
            if index > 0 && y <= stations[index - 1].0 {
                return Err(AeroError::StationsNotIncreasing { index });
            }
        }
        if self.area() <= 0.0 {
            return Err(AeroError::NotPositive {
                what: "planform area",
                value: self.area(),
            });
        }
        Ok(())
    }

    /// Chord (m) at distance `y` (m) from the root; zero outside the wing.
    pub fn chord_at(&self, y: f64) -> f64 {
        let inside = (0.0..=self.length).contains(&y);
        match &self.planform {
            Planform::Rectangular { chord } if inside => *chord,
            Planform::Elliptic { root_chord } if inside => {
                let u = y / self.length;
                root_chord * (1.0 - u * u).max(0.0).sqrt()
            }
            Planform::Stations(stations) => station_chord(stations, y),
            _ => 0.0,
        }
    }

    /// ∫ y^n c(y) dy over the wing for n = 0, 1, 2 (m^(2+n)).
    fn chord_moments(&self) -> [f64; 3] {
        self.chord_moments_between(0.0, self.length)
    }

    /// ∫ y^n c(y) dy over `from <= y <= to` (clipped to the wing) for n = 0, 1, 2.
    fn chord_moments_between(&self, from: f64, to: f64) -> [f64; 3] {
        let l = self.length;
        let (a, b) = (from.max(0.0), to.min(l));
        if b <= a {
            return [0.0; 3];
        }
        match &self.planform {
            Planform::Rectangular { chord } => {
                [1, 2, 3].map(|p| chord * (b.powi(p) - a.powi(p)) / p as f64)
            }
            // With s = y / L and q = √(1 − s²), the antiderivatives of q, s q and s² q are
            // (s q + asin s) / 2, −q³ / 3 and asin s / 8 − s q (1 − 2 s²) / 8.
            Planform::Elliptic { root_chord } => {
                let antiderivatives = |y: f64| {
                    let s = (y / l).clamp(-1.0, 1.0);
                    let q = (1.0 - s * s).max(0.0).sqrt();
                    [
                        0.5 * (s * q + s.asin()),
                        -q * q * q / 3.0,
                        s.asin() / 8.0 - s * q * (1.0 - 2.0 * s * s) / 8.0,
                    ]
                };
                let (fa, fb) = (antiderivatives(a), antiderivatives(b));
                [0, 1, 2].map(|n| root_chord * l.powi(n as i32 + 1) * (fb[n] - fa[n]))
            }
            Planform::Stations(stations) => {
                // Each segment's integrand, clipped to [a, b], is a polynomial of degree <= 3:
                // Simpson is exact.
                let mut m = [0.0; 3];
                for pair in stations.windows(2) {
                    let (y0, y1) = (pair[0].0.max(a), pair[1].0.min(b));
                    if y1 <= y0 {
                        continue;
                    }
                    let (c0, c1) = (station_chord(stations, y0), station_chord(stations, y1));
                    let h = y1 - y0;
                    let ym = 0.5 * (y0 + y1);
                    let cm = 0.5 * (c0 + c1);
                    for (n, mn) in m.iter_mut().enumerate() {
                        let p = n as i32;
                        *mn +=
                            h / 6.0 * (y0.powi(p) * c0 + 4.0 * ym.powi(p) * cm + y1.powi(p) * c1);
                    }
                }
                m
            }
        }
    }

    /// Planform area of the wing, m².
    pub fn area(&self) -> f64 {
        self.chord_moments()[0]
    }

    /// Area over length, m.
    pub fn mean_chord(&self) -> f64 {
        self.area() / self.length
    }

    /// Length over mean chord, L² / S, of this one wing. (The span² / area of the wing pair,
    /// root offsets excluded, is twice this.)
    pub fn aspect_ratio(&self) -> f64 {
        self.length * self.length / self.area()
    }

    /// The mass of the part of the wing between `span.start` and `span.end` (distances from
    /// the root, clipped to the wing) and its first and second moments about an axis
    /// perpendicular to the span at distance `axis` from the root (negative: inboard of the
    /// root). The whole wing about the flap axis is `0..length` about `-root_offset`.
    pub fn mass_properties(&self, span: Range<f64>, axis: f64) -> MassProperties {
        let (a, b) = (span.start.max(0.0), span.end.min(self.length));
        if b <= a || self.mass == 0.0 {
            return MassProperties::default();
        }
        // Mass per unit span is mu(y) = m w(y) / ∫ w over the wing, w = 1 or the chord.
        let (part, whole) = match self.mass_distribution {
            MassDistribution::Uniform => (
                [1, 2, 3].map(|p| (b.powi(p) - a.powi(p)) / p as f64),
                self.length,
            ),
            MassDistribution::ProportionalToChord => {
                (self.chord_moments_between(a, b), self.chord_moments()[0])
            }
        };
        let scale = self.mass / whole;
        // ∫ (y - axis)^n mu dy from the moments of y.
        let [m0, m1, m2] = part.map(|v| v * scale);
        MassProperties {
            mass: m0,
            first_moment: m1 - axis * m0,
            inertia: m2 - 2.0 * axis * m1 + axis * axis * m0,
        }
    }

    /// Moment of inertia of the (flat, untwisted) wing about the flap axis, kg m².
    pub fn moment_of_inertia(&self) -> f64 {
        self.mass_properties(0.0..self.length, -self.root_offset)
            .inertia
    }

    /// First mass moment about the flap axis, m · r_cg, kg m: gravity's moment on the wing at
    /// flap angle θ is −m g r_cg cos θ.
    pub fn first_mass_moment(&self) -> f64 {
        self.mass_properties(0.0..self.length, -self.root_offset)
            .first_moment
    }
}

/// The mass of a part of a wing and its moments about an axis across the span.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct MassProperties {
    /// kg.
    pub mass: f64,
    /// ∫ r dm, kg m.
    pub first_moment: f64,
    /// ∫ r² dm, kg m².
    pub inertia: f64,
}

/// Chord of a station outline at `y`: linear between stations, zero outside them.
fn station_chord(stations: &[(f64, f64)], y: f64) -> f64 {
    let (Some(first), Some(last)) = (stations.first(), stations.last()) else {
        return 0.0;
    };
    if !(first.0..=last.0).contains(&y) {
        return 0.0;
    }
    let upper = stations
        .partition_point(|s| s.0 <= y)
        .min(stations.len() - 1);
    let lower = upper.saturating_sub(1);
    let ((y0, c0), (y1, c1)) = (stations[lower], stations[upper]);
    if y1 > y0 {
        c0 + (c1 - c0) * (y - y0) / (y1 - y0)
    } else {
        c0
    }
}

pub(crate) fn positive(what: &'static str, value: f64) -> Result<(), AeroError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(AeroError::NotPositive { what, value })
    }
}

pub(crate) fn non_negative(what: &'static str, value: f64) -> Result<(), AeroError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(AeroError::Negative { what, value })
    }
}

pub(crate) fn finite(what: &'static str, value: f64) -> Result<(), AeroError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(AeroError::NotFinite { what, value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wing(planform: Planform, distribution: MassDistribution) -> Wing {
        Wing {
            length: 0.3,
            root_offset: 0.04,
            planform,
            mass: 0.012,
            mass_distribution: distribution,
            pitch_axis: 0.0,
            pitch: PitchLaw::default(),
        }
    }

    /// Midpoint rule with `n` cells of f over [0, L].
    fn midpoint(l: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
        let h = l / n as f64;
        (0..n).map(|k| f((k as f64 + 0.5) * h)).sum::<f64>() * h
    }

    #[test]
    fn rectangular_wing_closed_forms() {
        let w = wing(
            Planform::Rectangular { chord: 0.08 },
            MassDistribution::Uniform,
        );
        let (l, c, r0, m) = (0.3, 0.08, 0.04, 0.012);
        assert!((w.area() - l * c).abs() < 1e-15);
        assert!((w.mean_chord() - c).abs() < 1e-15);
        assert!((w.aspect_ratio() - l / c).abs() < 1e-13);
        // A uniform rod from r0 to r0 + L: I = m ((r0+L)³ − r0³) / (3L), centroid at r0 + L/2.
        let i = m * ((r0 + l).powi(3) - r0.powi(3)) / (3.0 * l);
        assert!((w.moment_of_inertia() - i).abs() < 1e-15 * i.max(1.0));
        assert!((w.first_mass_moment() - m * (r0 + l / 2.0)).abs() < 1e-16);
        // For a rectangle, chord-proportional mass is the same as uniform.
        let p = wing(
            Planform::Rectangular { chord: 0.08 },
            MassDistribution::ProportionalToChord,
        );
        assert!((p.moment_of_inertia() - i).abs() < 1e-15);
    }

    #[test]
    fn elliptic_wing_closed_forms() {
        let w = wing(
            Planform::Elliptic { root_chord: 0.1 },
            MassDistribution::ProportionalToChord,
        );
        let (l, c0, r0, m) = (0.3, 0.1, 0.04, 0.012);
        let area = PI * l * c0 / 4.0;
        assert!((w.area() - area).abs() < 1e-16);
        assert!((w.mean_chord() - PI * c0 / 4.0).abs() < 1e-16);
        assert!((w.aspect_ratio() - 4.0 * l / (PI * c0)).abs() < 1e-13);
        // Centroid of a quarter ellipse at 4L/(3π) from the root; about it, a quarter
        // ellipse's second moment gives ∫ y² dA / A = L²/4.
        let centroid = 4.0 * l / (3.0 * PI);
        assert!((w.first_mass_moment() - m * (r0 + centroid)).abs() < 1e-16);
        let i = m * (r0 * r0 + 2.0 * r0 * centroid + l * l / 4.0);
        assert!((w.moment_of_inertia() - i).abs() < 1e-16);
        // The chord function integrates to the same area (midpoint rule, error O(h^1.5) from
        // the square-root tip: below 1e-7 relative at 1e5 cells).
        let numeric = midpoint(l, 100_000, |y| w.chord_at(y));
        assert!((numeric - area).abs() < 1e-7 * area);
    }

    #[test]
    fn triangular_stations_closed_forms() {
        // Root chord c0 tapering to a point: A = c0 L / 2, centroid L/3, ∫y² dA / A = L²/6.
        let w = wing(
            Planform::Stations(vec![(0.0, 0.09), (0.3, 0.0)]),
            MassDistribution::ProportionalToChord,
        );
        let (l, c0, r0, m) = (0.3, 0.09, 0.04, 0.012);
        assert!((w.area() - c0 * l / 2.0).abs() < 1e-16);
        assert!((w.first_mass_moment() - m * (r0 + l / 3.0)).abs() < 1e-16);
        let i = m * (r0 * r0 + 2.0 * r0 * l / 3.0 + l * l / 6.0);
        assert!((w.moment_of_inertia() - i).abs() < 1e-16);
        assert!((w.chord_at(0.1) - 0.06).abs() < 1e-16);
        assert_eq!(w.chord_at(-0.01), 0.0);
        assert_eq!(w.chord_at(0.31), 0.0);
    }

    #[test]
    fn piecewise_stations_match_dense_quadrature() {
        // A membrane-like outline with a kink; its moments by a dense midpoint rule (error
        // O(h²) with the kink: below 1e-9 relative at 2e5 cells).
        let stations = vec![(0.0, 0.05), (0.1, 0.12), (0.22, 0.1), (0.3, 0.02)];
        let w = wing(
            Planform::Stations(stations),
            MassDistribution::ProportionalToChord,
        );
        let l = 0.3;
        let n = 200_000;
        let a = midpoint(l, n, |y| w.chord_at(y));
        let s1 = midpoint(l, n, |y| (0.04 + y) * w.chord_at(y));
        let s2 = midpoint(l, n, |y| (0.04 + y).powi(2) * w.chord_at(y));
        assert!((w.area() - a).abs() < 1e-9 * a);
        assert!((w.first_mass_moment() - 0.012 * s1 / a).abs() < 1e-9 * w.first_mass_moment());
        assert!((w.moment_of_inertia() - 0.012 * s2 / a).abs() < 1e-9 * w.moment_of_inertia());
    }

    /// A part of the wing about its own hinge: mass and moments against a dense midpoint rule
    /// over that part, for every planform and both distributions; and the two parts of a
    /// wing cut at a hinge add up to the whole about the flap axis (parallel axes).
    #[test]
    fn parts_of_a_wing_match_quadrature_and_add_up() {
        let (l, r0, cut) = (0.3, 0.04, 0.19);
        let planforms = [
            Planform::Rectangular { chord: 0.05 },
            Planform::Elliptic { root_chord: 0.07 },
            Planform::Stations(vec![(0.0, 0.05), (0.1, 0.12), (0.22, 0.1), (0.3, 0.02)]),
        ];
        for planform in planforms {
            for distribution in [
                MassDistribution::Uniform,
                MassDistribution::ProportionalToChord,
            ] {
                let w = wing(planform.clone(), distribution);
                let density = |y: f64| match distribution {
                    MassDistribution::Uniform => 1.0,
                    MassDistribution::ProportionalToChord => w.chord_at(y),
                };
                // Midpoint rule over [cut, L] about the hinge at the cut (the elliptic tip's
                // square-root edge limits it to about 1e-9 at 4e5 cells).
                let n = 400_000;
                let h = (l - cut) / n as f64;
                let (mut q0, mut q1, mut q2) = (0.0, 0.0, 0.0);
                for k in 0..n {
                    let y = cut + (k as f64 + 0.5) * h;
                    let d = density(y) * h;
                    q0 += d;
                    q1 += (y - cut) * d;
                    q2 += (y - cut).powi(2) * d;
                }
                let whole_density = midpoint(l, n, density);
                let scale = w.mass / whole_density;
                let outer = w.mass_properties(cut..l, cut);
                assert!((outer.mass - scale * q0).abs() < 1e-8 * outer.mass);
                assert!((outer.first_moment - scale * q1).abs() < 1e-8 * outer.first_moment);
                assert!((outer.inertia - scale * q2).abs() < 1e-8 * outer.inertia);

                // Inner part about the flap axis plus the outer part moved from the hinge
                // (at r0 + cut from the axis) to the flap axis.
                let inner = w.mass_properties(0.0..cut, -r0);
                let d = r0 + cut;
                let first = inner.first_moment + outer.first_moment + d * outer.mass;
                let inertia = inner.inertia
                    + outer.inertia
                    + 2.0 * d * outer.first_moment
                    + d * d * outer.mass;
                assert!((inner.mass + outer.mass - w.mass).abs() < 1e-15);
                assert!((first - w.first_mass_moment()).abs() < 1e-14);
                assert!((inertia - w.moment_of_inertia()).abs() < 1e-15);
            }
        }
    }

    #[test]
    fn stations_of_a_fine_ellipse_converge_to_the_ellipse() {
        let ellipse = wing(
            Planform::Elliptic { root_chord: 0.1 },
            MassDistribution::ProportionalToChord,
        );
        let n = 4000;
        let stations = (0..=n)
            .map(|k| {
                let y = 0.3 * k as f64 / n as f64;
                (y, ellipse.chord_at(y))
            })
            .collect();
        let polygon = Wing {
            planform: Planform::Stations(stations),
            ..ellipse.clone()
        };
        // Inscribed polygon: the tip's square root dominates, error O(n^-1.5) ~ 1e-5.
        assert!((polygon.area() - ellipse.area()).abs() < 2e-5 * ellipse.area());
        assert!(polygon.area() < ellipse.area());
        let di = (polygon.moment_of_inertia() - ellipse.moment_of_inertia()).abs();
        assert!(di < 3e-5 * ellipse.moment_of_inertia());
    }

    #[test]
    fn invalid_wings_are_refused() {
        let good = wing(
            Planform::Rectangular { chord: 0.08 },
            MassDistribution::Uniform,
        );
        assert!(good.validate().is_ok());
        let cases = [
            Wing {
                length: 0.0,
                ..good.clone()
            },
            Wing {
                root_offset: -1e-3,
                ..good.clone()
            },
            Wing {
                mass: f64::NAN,
                ..good.clone()
            },
            Wing {
                pitch_axis: 1.5,
                ..good.clone()
            },
            Wing {
                planform: Planform::Rectangular { chord: -0.1 },
                ..good.clone()
            },
            Wing {
                planform: Planform::Elliptic { root_chord: 0.0 },
                ..good.clone()
            },
            Wing {
                planform: Planform::Stations(vec![(0.0, 0.1)]),
                ..good.clone()
            },
            Wing {
                planform: Planform::Stations(vec![(0.0, 0.1), (0.0, 0.1)]),
                ..good.clone()
            },
            Wing {
                planform: Planform::Stations(vec![(0.0, 0.1), (0.5, 0.1)]),
                ..good.clone()
            },
            Wing {
                planform: Planform::Stations(vec![(0.0, 0.1), (0.2, -0.1)]),
                ..good.clone()
            },
            Wing {
                planform: Planform::Stations(vec![(0.0, 0.0), (0.2, 0.0)]),
                ..good.clone()
            },
            Wing {
                pitch: PitchLaw {
                    beta_max: f64::INFINITY,
                    ..PitchLaw::default()
                },
                ..good.clone()
            },
        ];
        for (k, w) in cases.iter().enumerate() {
            assert!(w.validate().is_err(), "case {k} accepted");
        }
    }

    #[test]
    fn pitch_law_derivatives_match_finite_differences() {
        let law = PitchLaw {
            beta0: 0.05,
            beta_max: 0.3,
            phase: 1.2,
        };
        let (f, t, h) = (3.0, 0.071, 1e-5);
        let (b, bd, bdd) = law.tip(t, f);
        let (bp, bdp, _) = law.tip(t + h, f);
        let (bm, bdm, _) = law.tip(t - h, f);
        let omega = 2.0 * PI * f;
        assert!((b - (0.05 + 0.3 * (omega * t + 1.2).sin())).abs() < 1e-15);
        assert!((bd - (bp - bm) / (2.0 * h)).abs() < 1e-6 * omega);
        assert!((bdd - (bdp - bdm) / (2.0 * h)).abs() < 1e-6 * omega * omega);
    }
}
