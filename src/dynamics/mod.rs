//! Crank torque and power from the loads on the wings, carried through the linkage by virtual
//! work, and the sizing of a torsion spring at the wing root ([`spring`]).
//!
//! Each wing the linkage carries is described over one crank turn, at `N` equally spaced crank
//! angles and a constant crank speed `omega` (so sample `k` is at time `k / (N f)`), by its
//! flap angle `theta`, its velocity ratio `d theta / d phi`, its angular acceleration and the
//! aerodynamic moment about its flap axis. A wing's flap angle is measured positive up about
//! its own axis, so the mirrored sides of a two-winged linkage are described alike. The crank
//! torque that keeps the crank at constant speed is, by virtual work,
//!
//! ```text
//! tau_k = sum_w (I_w theta''_w,k - M_aero,w,k - M_g,w,k) (d theta_w / d phi)_k,
//! M_g = -m g r_cg cos(theta)
//! ```
//!
//! (`m r_cg` is the wing's mass first moment about its axis).
//!
//! A wing panel hinged to another (the outer wing of a folding wing) turns about an axis that
//! moves: point `A` with velocity ratio `rho = dA / d phi` and acceleration `a_A`. With its
//! mass `m`, first moment `S` and moment of inertia `I` about that axis, the span direction
//! `s = (cos theta, sin theta)` and `n = (-sin theta, cos theta)`, and the aerodynamic force
//! `F` on it, the power balance `tau omega = dT/dt + dV/dt - P_air` divided by `omega` gives
//!
//! ```text
//! inertia: I theta'' r + m a_A . rho + S (theta'' n . rho + r a_A . n - theta'^2 s . rho)
//! gravity: g (S r cos(theta) + m rho_z)
//! aero:    -(M_aero r + F . rho)
//! ```
//!
//! with `r = d theta / d phi`, which is the fixed-axis formula above when `rho = 0`. Each of
//! the three terms can be switched off and is reported separately. The crank power is `P_k = tau_k omega`; because
//! the samples are equally spaced in time over a whole period, a mean over samples is a mean
//! over time.

pub mod drive_train;
pub mod free_flight;
mod ode;
pub mod spring;
pub mod spring_wing;
pub mod unfolding;

use crate::analysis::extrema::Signal;
use std::f64::consts::TAU;
use thiserror::Error;

/// Standard gravity, m/s^2.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// One wing driven by the linkage, sampled at the crank angles of one turn.
#[derive(Debug, Clone, PartialEq)]
pub struct WingDrive {
    /// Flap angle theta, radians, positive up.
    pub angle: Vec<f64>,
    /// Velocity ratio d theta / d phi (per radian of crank angle).
    pub ratio: Vec<f64>,
    /// Angular acceleration theta'', rad/s^2.
    pub acceleration: Vec<f64>,
    /// Aerodynamic moment about the flap axis, N m, positive in +theta.
    pub aero_moment: Vec<f64>,
    /// Moment of inertia about the flap axis, kg m^2.
    pub inertia: f64,
    /// Mass first moment `m r_cg` about the flap axis, kg m (the centre of mass lies along
    /// the wing at distance `r_cg` from the axis).
    pub mass_moment: f64,
    /// The motion of the flap axis when it is not fixed to the body (see the module notes).
    pub root: Option<RootDrive>,
}

/// The moving axis of a wing panel hinged to another, over the same samples as its
/// [`WingDrive`]; vectors are (out along the wing's side, up) in the stroke plane.
#[derive(Debug, Clone, PartialEq)]
pub struct RootDrive {
    /// d(axis position) / d phi, m per radian of crank angle.
    pub ratio: Vec<[f64; 2]>,
    /// Axis acceleration, m/s^2.
    pub acceleration: Vec<[f64; 2]>,
    /// Aerodynamic force on the panel, N.
    pub aero_force: Vec<[f64; 2]>,
    /// The panel's mass, kg.
    pub mass: f64,
}

impl WingDrive {
    /// A wing from its flap signal at each sample (value, rate and curvature with respect to
    /// crank angle, as the linkage's signals give them) at steady crank speed `crank_speed`
    /// (rad/s): `theta'' = curvature * omega^2`. The aerodynamic moment starts at zero.
    pub fn from_signals(
        signals: &[Signal],
        crank_speed: f64,
        inertia: f64,
        mass_moment: f64,
    ) -> WingDrive {
        let omega2 = crank_speed * crank_speed;
        WingDrive {
            angle: signals.iter().map(|s| s.value).collect(),
            ratio: signals.iter().map(|s| s.rate).collect(),
            acceleration: signals.iter().map(|s| s.curvature * omega2).collect(),
            aero_moment: vec![0.0; signals.len()],
            inertia,
            mass_moment,
            root: None,
        }
    }

    /// Flap angular velocity `theta' = ratio * omega` at each sample, rad/s.
    pub fn velocity(&self, crank_speed: f64) -> Vec<f64> {
        self.ratio.iter().map(|r| r * crank_speed).collect()
    }

    /// Gravity moment about the flap axis at each sample, `-m g r_cg cos(theta)`, N m.
    pub fn gravity_moment(&self) -> Vec<f64> {
        self.angle
            .iter()
            .map(|t| -self.mass_moment * STANDARD_GRAVITY * t.cos())
            .collect()
    }

    fn validate(&self, wing: usize, expected: usize) -> Result<(), DynamicsError> {
        // Every per-sample field has one sample per crank angle, each of them finite.
        let samples = |field: &'static str, found: usize, bad: Option<usize>| {
            if found != expected {
                Err(DynamicsError::LengthMismatch {
                    wing,
                    field,
                    found,
                    expected,
                })
            } else if let Some(index) = bad {
                Err(DynamicsError::NotFinite {
                    wing,
                    field,
                    index: Some(index),
                })
            } else {
                Ok(())
            }
        };
        let fields: [(&'static str, &[f64]); 4] = [
            ("angle", &self.angle),
            ("ratio", &self.ratio),
            ("acceleration", &self.acceleration),
            ("aero_moment", &self.aero_moment),
        ];
        for (field, values) in fields {
            samples(
                field,
                values.len(),
                values.iter().position(|v| !v.is_finite()),
            )?;
        }
        if !self.inertia.is_finite() || !self.mass_moment.is_finite() {
            let field = if self.inertia.is_finite() {
                "mass_moment"
            } else {
                "inertia"
            };
            return Err(DynamicsError::NotFinite {
                wing,
                field,
                index: None,
            });
        }
        if self.inertia < 0.0 {
            return Err(DynamicsError::NegativeInertia {
                wing,
                inertia: self.inertia,
            });
        }
        if let Some(root) = &self.root {
            let fields: [(&'static str, &[[f64; 2]]); 3] = [
                ("root.ratio", &root.ratio),
                ("root.acceleration", &root.acceleration),
                ("root.aero_force", &root.aero_force),
            ];
            for (field, values) in fields {
                samples(
                    field,
                    values.len(),
                    values.iter().position(|v| !v.iter().all(|c| c.is_finite())),
                )?;
            }
            if !root.mass.is_finite() {
                return Err(DynamicsError::NotFinite {
                    wing,
                    field: "root.mass",
                    index: None,
                });
            }
            if root.mass < 0.0 {
                return Err(DynamicsError::NegativeMass {
                    wing,
                    mass: root.mass,
                });
            }
        }
        Ok(())
    }
}

/// Which load terms enter the crank torque.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Terms {
    /// The aerodynamic moment (and, on a moving axis, the aerodynamic force).
    pub aero: bool,
    /// The wings' inertia.
    pub inertia: bool,
    /// The wings' weight.
    pub gravity: bool,
}

impl Terms {
    /// Every term.
    pub const ALL: Terms = Terms {
        aero: true,
        inertia: true,
        gravity: true,
    };
    /// The aerodynamic term only.
    pub const AERO: Terms = Terms {
        aero: true,
        inertia: false,
        gravity: false,
    };
    /// The inertia term only.
    pub const INERTIA: Terms = Terms {
        aero: false,
        inertia: true,
        gravity: false,
    };
    /// The gravity term only.
    pub const GRAVITY: Terms = Terms {
        aero: false,
        inertia: false,
        gravity: true,
    };
}

/// Why crank or motor loads cannot be computed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// There is no wing, or the first wing has no samples.
    #[error("no samples: at least one wing sampled at one crank angle or more is needed")]
    NoSamples,
    /// A wing's per-sample field has a different number of samples from the first wing's flap
    /// angle.
    #[error("wing {wing}: {field} has {found} samples, expected {expected}")]
    LengthMismatch {
        /// Index of the wing.
        wing: usize,
        /// The field.
        field: &'static str,
        /// Its number of samples.
        found: usize,
        /// The number of samples of the first wing's flap angle.
        expected: usize,
    },
    /// A wing's field is not finite.
    #[error("wing {wing}: {field} is not finite{}", .index.map(|i| format!(" at sample {i}")).unwrap_or_default())]
    NotFinite {
        /// Index of the wing.
        wing: usize,
        /// The field.
        field: &'static str,
        /// The sample, or `None` for a field with one value per wing.
        index: Option<usize>,
    },
    /// A wing's moment of inertia is negative.
    #[error("wing {wing}: moment of inertia {inertia} kg m^2 is negative")]
    NegativeInertia {
        /// Index of the wing.
        wing: usize,
        /// The moment of inertia given, kg m^2.
        inertia: f64,
    },
    /// A hinged panel's mass (`root.mass`) is negative.
    #[error("wing {wing}: root.mass {mass} kg is negative")]
    NegativeMass {
        /// Index of the wing.
        wing: usize,
        /// The mass given, kg.
        mass: f64,
    },
    /// The crank speed, rad/s, is zero or not finite.
    #[error("crank speed {0} rad/s must be finite and non-zero")]
    CrankSpeed(f64),
    /// The gear ratio is not positive and finite.
    #[error("gear ratio {0} must be finite and positive")]
    GearRatio(f64),
    /// The transmission efficiency is not in (0, 1].
    #[error("gear efficiency {0} must be in (0, 1]")]
    Efficiency(f64),
}

/// Crank torque over one turn, total and by term (N m, positive driving the crank in +phi),
/// at constant crank speed. A term that was switched off is all zeros.
#[derive(Debug, Clone, PartialEq)]
pub struct CrankLoads {
    /// rad/s, counter-clockwise positive.
    pub crank_speed: f64,
    /// The terms included.
    pub terms: Terms,
    /// Aerodynamic torque at each sample, N m.
    pub aero: Vec<f64>,
    /// Inertial torque at each sample, N m.
    pub inertia: Vec<f64>,
    /// Gravity torque at each sample, N m.
    pub gravity: Vec<f64>,
    /// Total torque at each sample, N m: the sum of the terms included.
    pub total: Vec<f64>,
}

/// Crank torque by virtual work over the samples of one turn (see the module notes).
pub fn crank_torque(
    wings: &[WingDrive],
    crank_speed: f64,
    terms: Terms,
) -> Result<CrankLoads, DynamicsError> {
    if !crank_speed.is_finite() || crank_speed == 0.0 {
        return Err(DynamicsError::CrankSpeed(crank_speed));
    }
    let steps = wings.first().map_or(0, |w| w.angle.len());
    if steps == 0 {
        return Err(DynamicsError::NoSamples);
    }
    for (i, wing) in wings.iter().enumerate() {
        wing.validate(i, steps)?;
    }
    let mut aero = vec![0.0; steps];
    let mut inertia = vec![0.0; steps];
    let mut gravity = vec![0.0; steps];
    for wing in wings {
        let weight = wing.mass_moment * STANDARD_GRAVITY;
        for k in 0..steps {
            let r = wing.ratio[k];
            if terms.aero {
                aero[k] -= wing.aero_moment[k] * r;
            }
            if terms.inertia {
                inertia[k] += wing.inertia * wing.acceleration[k] * r;
            }
            if terms.gravity {
                // -M_g * ratio with M_g = -m g r_cg cos(theta).
                gravity[k] += weight * wing.angle[k].cos() * r;
            }
            if let Some(root) = &wing.root {
                let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
                let (st, ct) = wing.angle[k].sin_cos();
                let (span, normal) = ([ct, st], [-st, ct]);
                let (rho, a) = (root.ratio[k], root.acceleration[k]);
                let theta_rate = r * crank_speed;
                if terms.aero {
                    aero[k] -= dot(root.aero_force[k], rho);
                }
                if terms.inertia {
                    inertia[k] += root.mass * dot(a, rho)
                        + wing.mass_moment
                            * (wing.acceleration[k] * dot(normal, rho) + r * dot(a, normal)
                                - theta_rate * theta_rate * dot(span, rho));
                }
                if terms.gravity {
                    gravity[k] += STANDARD_GRAVITY * root.mass * rho[1];
                }
            }
        }
    }
    let total = (0..steps)
        .map(|k| aero[k] + inertia[k] + gravity[k])
        .collect();
    Ok(CrankLoads {
        crank_speed,
        terms,
        aero,
        inertia,
        gravity,
        total,
    })
}

fn peak(values: &[f64]) -> f64 {
    values.iter().fold(0.0, |m, v| m.max(v.abs()))
}

fn rms(values: &[f64]) -> f64 {
    (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt()
}

fn mean(values: impl ExactSizeIterator<Item = f64>) -> f64 {
    let n = values.len();
    values.sum::<f64>() / n as f64
}

impl CrankLoads {
    /// Number of samples over the turn.
    pub fn steps(&self) -> usize {
        self.total.len()
    }

    /// One crank turn, seconds.
    pub fn period(&self) -> f64 {
        TAU / self.crank_speed.abs()
    }

    /// Time of sample `k` from crank angle 0, seconds.
    pub fn time(&self, k: usize) -> f64 {
        self.period() * k as f64 / self.steps() as f64
    }

    /// Crank power `P_k = tau_k omega`, W.
    pub fn power(&self) -> Vec<f64> {
        self.total.iter().map(|t| t * self.crank_speed).collect()
    }

    /// Largest |tau| over the samples, N m.
    pub fn peak_torque(&self) -> f64 {
        peak(&self.total)
    }

    /// Root mean square torque, N m.
    pub fn rms_torque(&self) -> f64 {
        rms(&self.total)
    }

    /// Mean crank power, W: what the drive supplies when every joule the wings give back is
    /// stored elastically and returned.
    pub fn mean_power(&self) -> f64 {
        mean(self.total.iter().map(|t| t * self.crank_speed))
    }

    /// Mean of max(P, 0), W: what the drive supplies when the energy the wings give back is
    /// lost (no storage).
    pub fn mean_positive_power(&self) -> f64 {
        mean(self.total.iter().map(|t| (t * self.crank_speed).max(0.0)))
    }

    /// Work done on the crank over one turn, J (mean power times period).
    pub fn cycle_work(&self) -> f64 {
        self.mean_power() * self.period()
    }

    /// Loads at the motor shaft through a lossless reduction `gear_ratio` (motor turns per
    /// crank turn; seed 003 uses 27): torque `tau / G`, speed `G omega`.
    pub fn motor(&self, gear_ratio: f64) -> Result<MotorLoads, DynamicsError> {
        self.motor_with_efficiency(gear_ratio, 1.0)
    }

    /// Loads at the motor shaft through a reduction `gear_ratio` with transmission efficiency
    /// `efficiency` in (0, 1]. Where the motor drives the wings (P > 0) it supplies
    /// `tau / (G eta)`; where the wings drive the motor back (P < 0), friction takes its share
    /// of the returned power too and the motor sees `tau eta / G`.
    pub fn motor_with_efficiency(
        &self,
        gear_ratio: f64,
        efficiency: f64,
    ) -> Result<MotorLoads, DynamicsError> {
        if !gear_ratio.is_finite() || gear_ratio <= 0.0 {
            return Err(DynamicsError::GearRatio(gear_ratio));
        }
        if !(efficiency > 0.0 && efficiency <= 1.0) {
            return Err(DynamicsError::Efficiency(efficiency));
        }
        let gearbox = drive_train::Gearbox {
            ratio: gear_ratio,
            efficiency,
        };
        // The gearbox takes torque positive where the motor drives; a crank turning backwards
        // is driven by negative torque.
        let direction = if self.crank_speed < 0.0 { -1.0 } else { 1.0 };
        let torque = self
            .total
            .iter()
            .map(|&t| direction * gearbox.motor_torque(direction * t))
            .collect();
        Ok(MotorLoads {
            gear_ratio,
            efficiency,
            speed: self.crank_speed * gear_ratio,
            torque,
        })
    }
}

/// Torque and speed at the motor shaft over one crank turn.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorLoads {
    /// Reduction `G`, motor turns per crank turn.
    pub gear_ratio: f64,
    /// Transmission efficiency `eta`, in (0, 1] (1 for a lossless reduction).
    pub efficiency: f64,
    /// Motor shaft speed, rad/s.
    pub speed: f64,
    /// Motor shaft torque at each crank sample, N m.
    pub torque: Vec<f64>,
}

impl MotorLoads {
    /// Motor shaft speed, revolutions per minute.
    pub fn speed_rpm(&self) -> f64 {
        self.speed * 60.0 / TAU
    }

    /// Largest |motor shaft torque| over the samples, N m.
    pub fn peak_torque(&self) -> f64 {
        peak(&self.torque)
    }

    /// Root mean square motor shaft torque, N m.
    pub fn rms_torque(&self) -> f64 {
        rms(&self.torque)
    }

    /// Mean motor shaft power, W.
    pub fn mean_power(&self) -> f64 {
        mean(self.torque.iter().map(|t| t * self.speed))
    }

    /// Mean of the motor shaft's max(P, 0), W.
    pub fn mean_positive_power(&self) -> f64 {
        mean(self.torque.iter().map(|t| (t * self.speed).max(0.0)))
    }
}

#[cfg(test)]
mod tests;
