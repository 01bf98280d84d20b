//! The loads of an evaluated design, when its problem describes a wing and a flight
//! condition: the wing's flap motion as the linkage makes it (angle, rate and acceleration from
//! the velocity solution, sampled over one crank turn), the blade-element loads on it, the
//! crank torque that drives every wing through the linkage by virtual work, and the wing-root
//! spring sized for that torque curve.

use super::Detail;
use crate::aero::{AeroLoads, BladeElement, Planform, WingMotion};
use crate::analysis::extrema::Signal;
use crate::dynamics::spring::{size_spring, SpringDesign};
use crate::dynamics::{crank_torque, CrankLoads, WingDrive};
use crate::linkage::{CrankDrive, Pose, Vec2};
use crate::problem::LoadSpec;
use std::f64::consts::TAU;

/// Spanwise stations taken from a membrane outline.
const MEMBRANE_STATIONS: usize = 200;

/// Loads over one cycle.
#[derive(Debug, Clone)]
pub struct Loads {
    /// One wing's flap motion.
    pub motion: WingMotion,
    /// One wing's aerodynamic loads, by term.
    pub aero: AeroLoads,
    /// Wings driven (a mirrored pair: 2); forces and crank figures count all of them.
    pub wings: usize,
    /// Crank torque and power, `None` where the flapping is prescribed, not a linkage output.
    pub crank: Option<CrankLoads>,
    /// The crank's loads with the spring, when the problem sizes one.
    pub spring: Option<SpringDesign>,
    pub gear_ratio: f64,
}

impl Loads {
    /// Cycle-mean lift of every wing, N.
    pub fn mean_lift(&self) -> f64 {
        self.wings as f64 * self.aero.total.mean.lift
    }

    /// Largest lift of every wing at one instant, N.
    pub fn peak_lift(&self) -> f64 {
        self.wings as f64
            * self
                .aero
                .total
                .lift
                .iter()
                .copied()
                .fold(f64::MIN, f64::max)
    }

    /// Cycle-mean thrust of every wing, N.
    pub fn mean_thrust(&self) -> f64 {
        self.wings as f64 * self.aero.total.mean.thrust
    }

    /// The crank torque curve the design runs with (with the spring when there is one), N m.
    pub fn torque(&self) -> Option<&[f64]> {
        match (&self.spring, &self.crank) {
            (Some(s), _) => Some(&s.torque),
            (None, Some(c)) => Some(&c.total),
            _ => None,
        }
    }

    /// Peak |crank torque| the design runs with, N m.
    pub fn peak_torque(&self) -> Option<f64> {
        self.torque()
            .map(|t| t.iter().fold(0.0f64, |m, v| m.max(v.abs())))
    }

    /// Cycle-mean crank power the design runs with: with perfect elastic storage (all of P)
    /// and without (only P > 0), W.
    pub fn mean_powers(&self) -> Option<(f64, f64)> {
        let speed = self.crank.as_ref()?.crank_speed;
        let power: Vec<f64> = self.torque()?.iter().map(|t| t * speed).collect();
        let n = power.len().max(1) as f64;
        Some((
            power.iter().sum::<f64>() / n,
            power.iter().map(|p| p.max(0.0)).sum::<f64>() / n,
        ))
    }
}

/// The flap signal of the design's wing at `steps` crank angles (per radian of crank angle),
/// and whether the linkage drives it (`false`: prescribed flapping).
fn wing_signals(detail: &Detail, steps: usize) -> Result<(Vec<Signal>, bool), String> {
    let angles = (0..steps).map(|k| TAU * k as f64 / steps as f64);
    let mut pose = Pose::default();
    let mut solved = |mechanism: &crate::linkage::Mechanism, angle: f64| {
        mechanism
            .solve(CrankDrive::PER_RADIAN.at(angle), &mut pose)
            .map_err(|e| mechanism.describe(&e, angle))
            .map(|_| pose.clone())
    };
    match detail {
        Detail::FourBar(e) => angles
            .map(|a| solved(&e.linkage.mechanism, a).map(|p| e.linkage.flap_signal(&p)))
            .collect::<Result<_, _>>()
            .map(|s| (s, true)),
        Detail::Linkage(e) => {
            let line = e
                .analysis
                .wing
                .map(|w| w.line)
                .ok_or("loads need the linkage's wing line (mechanism.wing)")?;
            angles
                .map(|a| solved(&e.mechanism, a).map(|p| line.signal(&p)))
                .collect::<Result<_, _>>()
                .map(|s| (s, true))
        }
        Detail::BatWing(e) => {
            // The beat theta = A sin(crank - phase) is prescribed.
            let (amplitude, phase) = (e.wing.beat_amplitude, e.wing.crank_phase);
            Ok((
                angles
                    .map(|a| Signal {
                        value: amplitude * (a - phase).sin(),
                        rate: amplitude * (a - phase).cos(),
                        curvature: -amplitude * (a - phase).sin(),
                    })
                    .collect(),
                false,
            ))
        }
        Detail::FoldWing(_) => Err("loads on a folding wing are not modelled".into()),
    }
}

/// The chord along the span of the bat wing's membrane at mid-downstroke: stations from the
/// body's side line x = 0 to the span, the chord at each the height of the outline there.
fn membrane_planform(detail: &Detail) -> Result<(f64, Planform), String> {
    let Detail::BatWing(e) = detail else {
        return Err("a membrane planform needs a bat wing".into());
    };
    let m = &e.linkage.mechanism;
    let mut position = vec![Vec2::zeros(); m.point_count()];
    let crank = e.analysis.mid_downstroke.crank_angle;
    m.solve_positions(crank, &mut position)
        .map_err(|err| m.describe(&err, crank))?;
    let ring: Vec<Vec2> = e.linkage.outline.iter().map(|p| position[p.0]).collect();
    let span = ring.iter().fold(0.0f64, |s, p| s.max(p.x));
    if span <= 0.0 {
        return Err("the membrane does not reach outboard of the body".into());
    }
    let chord_at = |x: f64| {
        let mut ys: Vec<f64> = Vec::new();
        for (k, a) in ring.iter().enumerate() {
            let b = ring[(k + 1) % ring.len()];
            if (a.x - x) * (b.x - x) <= 0.0 && a.x != b.x {
                ys.push(a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x));
            }
        }
        let (lo, hi) = ys
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &y| (l.min(y), h.max(y)));
        if hi > lo {
            hi - lo
        } else {
            0.0
        }
    };
    let stations = (0..=MEMBRANE_STATIONS)
        .map(|k| {
            let x = span * k as f64 / MEMBRANE_STATIONS as f64;
            // Stay a hair inside the ends, where the outline closes.
            let probe = x.clamp(span * 1e-9, span * (1.0 - 1e-9));
            (x, chord_at(probe))
        })
        .collect();
    Ok((span, Planform::Stations(stations)))
}

/// The phase psi of the fundamental harmonic of samples equally spaced over one period:
/// theta ~ mean + A sin(2 pi t / T + psi).
fn fundamental_phase(samples: &[f64]) -> f64 {
    let n = samples.len() as f64;
    let (sine, cosine) = samples
        .iter()
        .enumerate()
        .fold((0.0, 0.0), |(s, c), (k, v)| {
            let (sk, ck) = (TAU * k as f64 / n).sin_cos();
            (s + v * sk, c + v * ck)
        });
    cosine.atan2(sine)
}

/// The loads of one evaluated design at the crank frequency `frequency_hz`, sampled at
/// `steps` crank angles.
pub fn loads(
    detail: &Detail,
    spec: &LoadSpec,
    frequency_hz: f64,
    steps: usize,
) -> Result<Loads, String> {
    let (signals, driven) = wing_signals(detail, steps)?;
    let omega = TAU * frequency_hz;
    let motion = WingMotion {
        frequency: frequency_hz,
        angle: signals.iter().map(|s| s.value).collect(),
        rate: signals.iter().map(|s| s.rate * omega).collect(),
        acceleration: signals
            .iter()
            .map(|s| s.curvature * omega * omega)
            .collect(),
    };
    let mut wing = spec.wing.clone();
    // The pitch law's phase is relative to the flapping (seed 003: flap sin(2 pi f t), pitch
    // sin(2 pi f t + phase)); a linkage's flap starts wherever crank angle 0 puts it, so the
    // phase is shifted by that of the flap's fundamental harmonic.
    wing.pitch.phase += fundamental_phase(&motion.angle);
    if spec.membrane {
        let (span, planform) = membrane_planform(detail)?;
        wing.length = span;
        wing.planform = planform;
    }
    let model = BladeElement::new(&wing, spec.strips, spec.model, spec.aero_terms)
        .map_err(|e| format!("wing: {e}"))?;
    let aero = model
        .loads(&motion, &spec.flow)
        .map_err(|e| format!("wing: {e}"))?;
    let (crank, spring) = if driven {
        let mut drive = WingDrive::from_signals(
            &signals,
            omega,
            wing.moment_of_inertia(),
            wing.first_mass_moment(),
        );
        drive.aero_moment = aero.total.moment.clone();
        let drives = vec![drive; spec.wings];
        let crank = crank_torque(&drives, omega, spec.drive_terms).map_err(|e| e.to_string())?;
        let spring = match &spec.spring {
            Some((bounds, objective)) => Some(
                size_spring(&drives, &crank, bounds, *objective)
                    .map_err(|e| format!("spring: {e}"))?,
            ),
            None => None,
        };
        (Some(crank), spring)
    } else {
        (None, None)
    };
    Ok(Loads {
        motion,
        aero,
        wings: spec.wings,
        crank,
        spring,
        gear_ratio: spec.gear_ratio,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The phase of 0.3 + 0.5 sin(t + 0.7) + 0.1 sin(3 t) is 0.7 exactly (the harmonics are
    /// orthogonal over equally spaced samples of a period).
    #[test]
    fn fundamental_phase_of_a_shifted_sine() {
        let n = 72;
        let samples: Vec<f64> = (0..n)
            .map(|k| {
                let t = TAU * k as f64 / n as f64;
                0.3 + 0.5 * (t + 0.7).sin() + 0.1 * (3.0 * t).sin()
            })
            .collect();
        assert!((fundamental_phase(&samples) - 0.7).abs() < 1e-12);
    }
}
