//! The loads of an evaluated design, when its problem describes a wing and a flight
//! condition: the motion of every link that carries the wing as the linkage makes it (angle,
//! rate and acceleration from the velocity solution, sampled over one crank turn; a folding
//! wing's outer panel also with the motion of its hinge), the blade-element loads on each, the
//! crank torque that drives every wing through the linkage by virtual work, and the wing-root
//! spring sized for that torque curve.

use super::Detail;
use crate::aero::{AeroLoads, BladeElement, Planform, RootMotion, Wing, WingMotion};
use crate::analysis::extrema::Signal;
use crate::analysis::signals::LineAngle;
use crate::dynamics::spring::{size_spring, SpringDesign};
use crate::dynamics::{crank_torque, CrankLoads, RootDrive, WingDrive};
use crate::linkage::{CrankDrive, PointId, Pose, Vec2};
use crate::problem::LoadSpec;
use std::f64::consts::TAU;
use std::ops::Range;

/// Spanwise stations taken from a membrane outline.
const MEMBRANE_STATIONS: usize = 200;

/// Loads over one cycle.
#[derive(Debug, Clone)]
pub struct Loads {
    /// One wing's flap motion (of its inner panel when it folds).
    pub motion: WingMotion,
    /// One wing's aerodynamic loads, by term, with the moment about its flap axis.
    pub aero: AeroLoads,
    /// Each panel of one wing with its own loads (moments about its own axis); one panel
    /// unless the wing folds.
    pub panels: Vec<PanelLoads>,
    /// Wings driven (a mirrored pair: 2); forces and crank figures count all of them.
    pub wings: usize,
    /// Crank torque and power, `None` where the flapping is prescribed, not a linkage output.
    pub crank: Option<CrankLoads>,
    /// The crank's loads with the spring, when the problem sizes one.
    pub spring: Option<SpringDesign>,
    pub gear_ratio: f64,
}

/// The loads on one panel of a wing.
#[derive(Debug, Clone)]
pub struct PanelLoads {
    pub name: &'static str,
    /// Root to tip, m.
    pub length: f64,
    pub aero: AeroLoads,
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

/// One rigid part of a wing as the linkage moves it, sampled at the crank angles of one turn.
struct Panel {
    name: &'static str,
    /// The panel's angle (per radian of crank angle).
    signals: Vec<Signal>,
    /// Where the panel lies along the wing's span (0 at the wing root) and the distance of
    /// its axis from the root.
    span: Range<f64>,
    axis: f64,
    /// A moving axis: its position relative to the flap axis, its velocity per radian and its
    /// acceleration per radian squared, each (out, up), at every sample.
    hinge: Option<[Vec<[f64; 2]>; 3]>,
}

/// The panels of the design's wing, and whether the linkage drives them (`false`: prescribed
/// flapping). The wing's span, when the linkage sets it, is returned too.
fn panels(
    detail: &Detail,
    wing: &Wing,
    steps: usize,
) -> Result<(Vec<Panel>, bool, Option<f64>), String> {
    let angles = || (0..steps).map(|k| TAU * k as f64 / steps as f64);
    let mut pose = Pose::default();
    let mut poses = |mechanism: &crate::linkage::Mechanism| -> Result<Vec<Pose>, String> {
        angles()
            .map(|angle| {
                mechanism
                    .solve(CrankDrive::PER_RADIAN.at(angle), &mut pose)
                    .map_err(|e| mechanism.describe(&e, angle))
                    .map(|_| pose.clone())
            })
            .collect()
    };
    let whole = |signals: Vec<Signal>| Panel {
        name: "wing",
        signals,
        span: 0.0..wing.length,
        axis: -wing.root_offset,
        hinge: None,
    };
    match detail {
        Detail::FourBar(e) => {
            let signals = poses(&e.linkage.mechanism)?
                .iter()
                .map(|p| e.linkage.flap_signal(p))
                .collect();
            Ok((vec![whole(signals)], true, None))
        }
        Detail::Linkage(e) => {
            let line = e
                .analysis
                .wing
                .map(|w| w.line)
                .ok_or("loads need the linkage's wing line (mechanism.wing)")?;
            let signals = poses(&e.mechanism)?
                .iter()
                .map(|p| line.signal(p))
                .collect();
            Ok((vec![whole(signals)], true, None))
        }
        Detail::BatWing(e) => {
            // The beat theta = A sin(crank - phase) is prescribed.
            let (amplitude, phase) = (e.wing.beat_amplitude, e.wing.crank_phase);
            let signals = angles()
                .map(|a| Signal {
                    value: amplitude * (a - phase).sin(),
                    rate: amplitude * (a - phase).cos(),
                    curvature: -amplitude * (a - phase).sin(),
                })
                .collect();
            Ok((vec![whole(signals)], false, None))
        }
        Detail::FoldWing(e) => {
            // The right wing (the left mirrors it): the inner wing D-E turns about the body's
            // flap axis at D, the outer wing E-H about the hinge E.
            let side = e.linkage.sides[0];
            let poses = poses(&e.linkage.mechanism)?;
            let distance = |p: PointId, q: PointId| {
                let x = &poses[0].position;
                (x[q.0] - x[p.0]).norm()
            };
            let (inner, outer) = (distance(side.d, side.e), distance(side.e, side.h));
            let offset = wing.root_offset;
            if offset >= inner {
                return Err(format!(
                    "wing.root_offset_mm {} mm reaches past the inner wing ({} mm)",
                    offset * 1e3,
                    inner * 1e3
                ));
            }
            let hinge = inner - offset;
            let line = |from: PointId, to: PointId| {
                let reference = LineAngle::at(from, to, &poses[0].position);
                poses.iter().map(|p| reference.signal(p)).collect()
            };
            let (d, e) = (side.d, side.e);
            let track = |of: &dyn Fn(&Pose) -> Vec2| -> Vec<[f64; 2]> {
                poses.iter().map(of).map(|v| [v.x, v.y]).collect()
            };
            let hinge_track = [
                track(&|p| p.position[e.0] - p.position[d.0]),
                track(&|p| p.velocity[e.0]),
                track(&|p| p.acceleration[e.0]),
            ];
            Ok((
                vec![
                    Panel {
                        name: "inner_wing",
                        signals: line(side.d, side.e),
                        span: 0.0..hinge,
                        axis: -offset,
                        hinge: None,
                    },
                    Panel {
                        name: "outer_wing",
                        signals: line(side.e, side.h),
                        span: hinge..hinge + outer,
                        axis: hinge,
                        hinge: Some(hinge_track),
                    },
                ],
                true,
                Some(hinge + outer),
            ))
        }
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
    let mut wing = spec.wing.clone();
    if spec.membrane {
        let (span, planform) = membrane_planform(detail)?;
        wing.length = span;
        wing.planform = planform;
    }
    let (panels, driven, span) = panels(detail, &wing, steps)?;
    if let Some(span) = span {
        wing.length = span;
    }
    let omega = TAU * frequency_hz;
    let motion_of = |panel: &Panel| WingMotion {
        frequency: frequency_hz,
        angle: panel.signals.iter().map(|s| s.value).collect(),
        rate: panel.signals.iter().map(|s| s.rate * omega).collect(),
        acceleration: panel
            .signals
            .iter()
            .map(|s| s.curvature * omega * omega)
            .collect(),
        root: panel
            .hinge
            .as_ref()
            .map(|[_, velocity, acceleration]| RootMotion {
                velocity: scaled(velocity, omega),
                acceleration: scaled(acceleration, omega * omega),
            }),
    };
    let motions: Vec<WingMotion> = panels.iter().map(motion_of).collect();
    // The pitch law's phase is relative to the flapping (seed 003: flap sin(2 pi f t), pitch
    // sin(2 pi f t + phase)); a linkage's flap starts wherever crank angle 0 puts it, so the
    // phase is shifted by that of the flap's fundamental harmonic.
    wing.pitch.phase += fundamental_phase(&motions[0].angle);
    let mut panel_loads = Vec::with_capacity(panels.len());
    let mut drives = Vec::with_capacity(panels.len());
    for (panel, motion) in panels.iter().zip(&motions) {
        let length = panel.span.end - panel.span.start;
        // The strips are shared out along the span.
        let strips = ((spec.strips as f64 * length / wing.length).round() as usize).max(1);
        let model = BladeElement::panel(
            &wing,
            panel.span.clone(),
            panel.axis,
            strips,
            spec.model,
            spec.aero_terms,
        )
        .map_err(|e| format!("wing: {e}"))?;
        let aero = model
            .loads(motion, &spec.flow)
            .map_err(|e| format!("wing: {e}"))?;
        let mass = wing.mass_properties(panel.span.clone(), panel.axis);
        let mut drive =
            WingDrive::from_signals(&panel.signals, omega, mass.inertia, mass.first_moment);
        drive.aero_moment = aero.total.moment.clone();
        // Body (y, z) is the mechanism's (out, up).
        drive.root = panel
            .hinge
            .as_ref()
            .map(|[_, ratio, acceleration]| RootDrive {
                ratio: ratio.clone(),
                acceleration: scaled(acceleration, omega * omega),
                aero_force: aero.total.stroke_plane_forces(&spec.flow),
                mass: mass.mass,
            });
        drives.push(drive);
        panel_loads.push(PanelLoads {
            name: panel.name,
            length,
            aero,
        });
    }
    let aero = AeroLoads::combine(
        &panels
            .iter()
            .zip(&panel_loads)
            .map(|(panel, loads)| (&loads.aero, panel.hinge.as_ref().map(|h| h[0].as_slice())))
            .collect::<Vec<_>>(),
        &spec.flow,
    );
    let (crank, spring) = if driven {
        let drives: Vec<WingDrive> = (0..spec.wings).flat_map(|_| drives.clone()).collect();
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
        motion: motions.into_iter().next().expect("a wing has a panel"),
        aero,
        panels: panel_loads,
        wings: spec.wings,
        crank,
        spring,
        gear_ratio: spec.gear_ratio,
    })
}

fn scaled(values: &[[f64; 2]], factor: f64) -> Vec<[f64; 2]> {
    values
        .iter()
        .map(|[a, b]| [a * factor, b * factor])
        .collect()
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
