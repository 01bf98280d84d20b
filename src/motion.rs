//! One sampled cycle of a model: every point's position at each sample and, when asked for,
//! its velocity and acceleration per radian of crank angle, with the crank angle and time of
//! each sample. The analysis, the loads, the report's curves and the animation all read this
//! one cycle; only the refinement of an extreme between two samples solves the linkage again.
//! A drive whose motion is integrated (the spring wing) carries its integrated cycle too, and
//! its samples' angles are phases of the cycle (`omega t`), its rates per radian of phase.

use crate::dynamics::spring_wing::{SpringCycle, SteadyStateError};
use crate::linkage::cycle::{CrankTable, CycleArrays, Rates};
use crate::linkage::mechanism::CrankState;
use crate::linkage::{Pose, Unassembled, Vec2};
use crate::model::{Drive, Model};
use std::cell::RefCell;
use std::f64::consts::TAU;
use std::sync::Arc;

thread_local! {
    /// Working arrays of the sweeps of this thread.
    static SCRATCH: RefCell<CycleArrays> = RefCell::new(CycleArrays::default());
}

/// Sample-major positions (and rates) from a sweep's point-major arrays.
type Interleaved = (Vec<Vec2>, Option<(Vec<Vec2>, Vec<Vec2>)>);

fn interleave(arrays: &CycleArrays, points: usize) -> Interleaved {
    let steps = arrays.steps();
    let gather = |x: &[f64], y: &[f64]| {
        let n = steps * points;
        let mut out = Vec::with_capacity(n);
        let spare = &mut out.spare_capacity_mut()[..n];
        for i in 0..points {
            let (x, y) = (
                &x[i * steps..(i + 1) * steps],
                &y[i * steps..(i + 1) * steps],
            );
            for k in 0..steps {
                spare[k * points + i].write(Vec2::new(x[k], y[k]));
            }
        }
        // SAFETY: the loops above wrote every one of the first `n` elements (each sample k
        // and point i once, at k * points + i < n).
        unsafe { out.set_len(n) };
        out
    };
    let position = gather(&arrays.x, &arrays.y);
    let rates = (!arrays.vx.is_empty()).then(|| {
        (
            gather(&arrays.vx, &arrays.vy),
            gather(&arrays.ax, &arrays.ay),
        )
    });
    (position, rates)
}

/// Why a cycle could not be sampled.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MotionError {
    /// The linkage cannot be placed somewhere on the cycle.
    #[error(transparent)]
    Unassembled(#[from] Unassembled),
    /// An integrated drive has no periodic steady state (or could not be integrated).
    #[error(transparent)]
    SteadyState(#[from] SteadyStateError),
}

/// The sampled cycle.
#[derive(Debug, Clone)]
pub struct Motion {
    angles: Vec<f64>,
    frequency_hz: f64,
    points: usize,
    position: Vec<Vec2>,
    /// Velocity and acceleration per radian of crank angle, when sampled.
    rates: Option<(Vec<Vec2>, Vec<Vec2>)>,
    /// The integrated cycle of a dynamic drive.
    integrated: Option<Arc<SpringCycle>>,
    /// The angles are phases of a cycle, not crank angles.
    phases: bool,
}

impl Motion {
    /// Sample `model` over one cycle at `steps` samples, driven at `frequency_hz`; with
    /// `rates`, every point's velocity and acceleration too. Fails at the first sample where
    /// the mechanism cannot be placed (naming the lock position when it brackets one) or, for
    /// rates, sits at a toggle.
    ///
    /// ```
    /// use flapsynth::linkage::fourbar::{Circuit, FourBar};
    /// use flapsynth::problem::kinds::four_bar;
    /// use flapsynth::Motion;
    ///
    /// let bar = FourBar::new(0.013, 0.064, 0.031, 0.058, 1.5, Circuit::Crossed);
    /// let model = four_bar::model(&bar)?;
    /// let motion = Motion::sample(&model, 90, 8.0, true)?;
    /// assert_eq!(motion.steps(), 90);
    /// assert!((motion.period() - 0.125).abs() < 1e-15);
    /// // The crank pin A runs on its circle about O2 at every sample.
    /// let (o2, a) = (model.mechanism.id("O2").unwrap(), model.mechanism.id("A").unwrap());
    /// for at in motion.samples() {
    ///     assert!(((at[a.0] - at[o2.0]).norm() - 0.013).abs() < 1e-15);
    /// }
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn sample(
        model: &Model,
        steps: usize,
        frequency_hz: f64,
        rates: bool,
    ) -> Result<Motion, MotionError> {
        let frequency_hz = model.cycle_frequency_hz(frequency_hz);
        match &model.drive {
            Drive::SteadyCrank => Ok(Self::steady_crank(model, steps, frequency_hz, rates)?),
            Drive::SpringWing(wing) => {
                let cycle = wing.cycle(steps)?;
                Ok(Self::integrated(model, cycle, wing.omega(), rates)?)
            }
            &Drive::Rocking { amplitude, offset } => {
                let cranks = (0..steps).map(|k| {
                    let (s, c) = (TAU * k as f64 / steps as f64).sin_cos();
                    CrankState {
                        angle: offset + amplitude * s,
                        speed: amplitude * c,
                        acceleration: -amplitude * s,
                    }
                });
                Ok(Self::placed(model, cranks, steps, frequency_hz, rates)?)
            }
        }
    }

    /// The linkage placed at each sample of an integrated cycle, the stroke as its crank
    /// angle: sample `k` at phase `2 pi k / steps`, rates per radian of phase.
    fn integrated(
        model: &Model,
        cycle: SpringCycle,
        omega: f64,
        rates: bool,
    ) -> Result<Motion, Unassembled> {
        let steps = cycle.time.len();
        let cranks = (0..steps).map(|k| CrankState {
            angle: cycle.stroke[k],
            speed: cycle.stroke_rate[k] / omega,
            acceleration: cycle.stroke_acceleration[k] / (omega * omega),
        });
        let mut motion = Self::placed(model, cranks, steps, omega / TAU, rates)?;
        motion.angles = cycle.time.iter().map(|t| omega * t).collect();
        motion.integrated = Some(Arc::new(cycle));
        Ok(motion)
    }

    /// The linkage placed at `steps` crank states that are phases `2 pi k / steps` of a
    /// cycle at `frequency_hz`, rates per radian of phase.
    fn placed(
        model: &Model,
        cranks: impl Iterator<Item = CrankState>,
        steps: usize,
        frequency_hz: f64,
        rates: bool,
    ) -> Result<Motion, Unassembled> {
        let mechanism = &model.mechanism;
        let points = mechanism.point_count();
        let mut motion = Motion {
            angles: (0..steps).map(|k| TAU * k as f64 / steps as f64).collect(),
            frequency_hz,
            points,
            position: Vec::with_capacity(steps * points),
            rates: rates.then(|| {
                (
                    Vec::with_capacity(steps * points),
                    Vec::with_capacity(steps * points),
                )
            }),
            integrated: None,
            phases: true,
        };
        let mut pose = Pose::default();
        for crank in cranks {
            mechanism
                .solve(crank, &mut pose)
                .map_err(|e| mechanism.unassembled(&e, crank.angle))?;
            motion.position.extend_from_slice(&pose.position);
            if let Some((velocity, acceleration)) = motion.rates.as_mut() {
                velocity.extend_from_slice(&pose.velocity);
                acceleration.extend_from_slice(&pose.acceleration);
            }
        }
        Ok(motion)
    }

    /// Whether the samples' angles are phases of a cycle rather than the crank's own angle
    /// (an integrated or rocking drive).
    pub fn angles_are_phases(&self) -> bool {
        self.phases
    }

    /// The integrated cycle of a dynamic drive (`None` for a crank turning steadily).
    pub fn integrated_cycle(&self) -> Option<&SpringCycle> {
        self.integrated.as_deref()
    }

    /// A crank turning steadily: `steps` equally spaced crank angles from 0, every point
    /// placed over the whole turn at once ([`Mechanism::sweep_arrays`], over the crank table
    /// shared by every design of this sample count), with its rates per radian when asked.
    /// Where that fails, the point-by-point solver names the failing sample and lock.
    ///
    /// [`Mechanism::sweep_arrays`]: crate::linkage::Mechanism::sweep_arrays
    fn steady_crank(
        model: &Model,
        steps: usize,
        frequency_hz: f64,
        rates: bool,
    ) -> Result<Motion, Unassembled> {
        let mechanism = &model.mechanism;
        let points = mechanism.point_count();
        let table = CrankTable::shared(steps);
        let wanted = if rates {
            Rates::Accelerations
        } else {
            Rates::None
        };
        let swept = SCRATCH.with(|scratch| {
            let mut arrays = scratch.borrow_mut();
            mechanism
                .sweep_arrays(&table, wanted, &mut arrays)
                .ok()
                .map(|()| interleave(&arrays, points))
        });
        let Some((position, rates)) = swept else {
            return Self::sample_by_sample(model, steps, frequency_hz, rates);
        };
        Ok(Motion {
            angles: table.angles().to_vec(),
            frequency_hz,
            points,
            position,
            rates,
            integrated: None,
            phases: false,
        })
    }

    /// A steady crank's cycle solved sample by sample, where the sweep failed: the first
    /// sample that cannot be placed (with the lock position a sweep brackets) or that sits at
    /// a toggle is named; a design the sweep refused only by rounding at its tolerances is
    /// sampled this way.
    fn sample_by_sample(
        model: &Model,
        steps: usize,
        frequency_hz: f64,
        rates: bool,
    ) -> Result<Motion, Unassembled> {
        let mechanism = &model.mechanism;
        if let Err(lock) = mechanism.sweep_positions(steps, |_, _, _| {}) {
            return Err(mechanism.lock_error(&lock));
        }
        let cranks = (0..steps).map(|k| CrankState::per_radian(TAU * k as f64 / steps as f64));
        let mut motion = Self::placed(model, cranks, steps, frequency_hz, rates)?;
        motion.phases = false;
        Ok(motion)
    }

    /// Samples in the cycle.
    pub fn steps(&self) -> usize {
        self.angles.len()
    }

    /// Crank angle of every sample, radians.
    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// Crank angle of sample `k`, radians.
    pub fn angle(&self, k: usize) -> f64 {
        self.angles[k]
    }

    /// Cycles per second.
    pub fn frequency_hz(&self) -> f64 {
        self.frequency_hz
    }

    /// The crank's speed, rad/s.
    pub fn crank_speed(&self) -> f64 {
        TAU * self.frequency_hz
    }

    /// One cycle, s.
    pub fn period(&self) -> f64 {
        1.0 / self.frequency_hz
    }

    /// Time of sample `k` from the start of the cycle, s.
    pub fn time(&self, k: usize) -> f64 {
        self.angles[k] / self.crank_speed()
    }

    /// The position of every point at sample `k`, m.
    pub fn positions(&self, k: usize) -> &[Vec2] {
        &self.position[k * self.points..(k + 1) * self.points]
    }

    /// The positions of every point at each sample, in order.
    pub fn samples(&self) -> std::slice::ChunksExact<'_, Vec2> {
        self.position.chunks_exact(self.points.max(1))
    }

    /// The path of one point over the cycle, m.
    pub fn path(&self, point: crate::linkage::PointId) -> Vec<Vec2> {
        self.samples().map(|x| x[point.0]).collect()
    }

    /// Whether velocities and accelerations were sampled.
    pub fn has_rates(&self) -> bool {
        self.rates.is_some()
    }

    /// The pose at sample `k`, rates per radian of crank angle (`None` without rates).
    pub fn pose(&self, k: usize) -> Option<Pose> {
        let (velocity, acceleration) = self.rates.as_ref()?;
        let range = k * self.points..(k + 1) * self.points;
        Some(Pose {
            position: self.position[range.clone()].to_vec(),
            velocity: velocity[range.clone()].to_vec(),
            acceleration: acceleration[range].to_vec(),
        })
    }

    /// The sample whose crank angle is nearest `angle` (radians, any turn).
    pub fn nearest(&self, angle: f64) -> usize {
        let n = self.steps();
        ((angle.rem_euclid(TAU) / TAU * n as f64).round() as usize) % n.max(1)
    }
}
