//! A mechanism sampled over one full crank turn: every point's position, velocity and
//! acceleration at equally spaced crank angles, with the angles where it cannot be assembled.

use super::mechanism::{AssemblyError, CrankState, Mechanism, PointId, Pose};
use super::Vec2;
use std::f64::consts::TAU;

/// How the crank is driven. A speed of 1 rad/s makes every velocity a derivative with
/// respect to crank angle (per radian).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrankDrive {
    /// rad/s, counter-clockwise positive.
    pub speed: f64,
    /// rad/s^2.
    pub acceleration: f64,
}

impl CrankDrive {
    /// Derivatives per radian of crank angle.
    pub const PER_RADIAN: CrankDrive = CrankDrive {
        speed: 1.0,
        acceleration: 0.0,
    };

    /// Steady counter-clockwise rotation at `frequency` turns per second.
    pub fn steady(frequency_hz: f64) -> Self {
        CrankDrive {
            speed: TAU * frequency_hz,
            acceleration: 0.0,
        }
    }

    pub fn at(&self, angle: f64) -> CrankState {
        CrankState {
            angle,
            speed: self.speed,
            acceleration: self.acceleration,
        }
    }
}

/// Sampled kinematics of one crank turn.
#[derive(Debug, Clone)]
pub struct Cycle {
    drive: CrankDrive,
    angles: Vec<f64>,
    points: usize,
    position: Vec<Vec2>,
    velocity: Vec<Vec2>,
    acceleration: Vec<Vec2>,
    failures: Vec<Option<AssemblyError>>,
}

impl Cycle {
    /// Sample `steps` equally spaced crank angles from 0 (inclusive) to 2 pi (exclusive).
    pub fn sample(mechanism: &Mechanism, steps: usize, drive: CrankDrive) -> Cycle {
        let points = mechanism.point_count();
        let mut cycle = Cycle {
            drive,
            angles: Vec::with_capacity(steps),
            points,
            position: Vec::with_capacity(steps * points),
            velocity: Vec::with_capacity(steps * points),
            acceleration: Vec::with_capacity(steps * points),
            failures: Vec::with_capacity(steps),
        };
        let mut pose = Pose::default();
        for k in 0..steps {
            let angle = TAU * k as f64 / steps as f64;
            cycle.angles.push(angle);
            let result = mechanism.solve(drive.at(angle), &mut pose);
            if result.is_err() {
                pose.position.iter_mut().for_each(|p| *p = Vec2::zeros());
                pose.velocity.iter_mut().for_each(|p| *p = Vec2::zeros());
                pose.acceleration
                    .iter_mut()
                    .for_each(|p| *p = Vec2::zeros());
                pose.position.resize(points, Vec2::zeros());
                pose.velocity.resize(points, Vec2::zeros());
                pose.acceleration.resize(points, Vec2::zeros());
            }
            cycle.failures.push(result.err());
            cycle.position.extend_from_slice(&pose.position);
            cycle.velocity.extend_from_slice(&pose.velocity);
            cycle.acceleration.extend_from_slice(&pose.acceleration);
        }
        cycle
    }

    pub fn drive(&self) -> CrankDrive {
        self.drive
    }

    pub fn steps(&self) -> usize {
        self.angles.len()
    }

    /// Crank angle of step `k`, radians.
    pub fn angle(&self, k: usize) -> f64 {
        self.angles[k]
    }

    pub fn angles(&self) -> &[f64] {
        &self.angles
    }

    /// Time of step `k` from crank angle 0, seconds (`None` for a crank at rest).
    pub fn time(&self, k: usize) -> Option<f64> {
        (self.drive.speed != 0.0).then(|| self.angles[k] / self.drive.speed.abs())
    }

    pub fn is_assembled(&self, k: usize) -> bool {
        self.failures[k].is_none()
    }

    pub fn fully_assembled(&self) -> bool {
        self.failures.iter().all(Option::is_none)
    }

    /// The first step that could not be assembled, with its error.
    pub fn first_failure(&self) -> Option<(usize, AssemblyError)> {
        self.failures
            .iter()
            .enumerate()
            .find_map(|(k, f)| f.map(|f| (k, f)))
    }

    pub fn position(&self, k: usize, point: PointId) -> Option<Vec2> {
        self.is_assembled(k)
            .then(|| self.position[k * self.points + point.0])
    }

    pub fn velocity(&self, k: usize, point: PointId) -> Option<Vec2> {
        self.is_assembled(k)
            .then(|| self.velocity[k * self.points + point.0])
    }

    pub fn acceleration(&self, k: usize, point: PointId) -> Option<Vec2> {
        self.is_assembled(k)
            .then(|| self.acceleration[k * self.points + point.0])
    }

    /// All point positions at step `k` (`None` where not assembled).
    pub fn positions_at(&self, k: usize) -> Option<&[Vec2]> {
        self.is_assembled(k)
            .then(|| &self.position[k * self.points..(k + 1) * self.points])
    }

    pub fn velocities_at(&self, k: usize) -> Option<&[Vec2]> {
        self.is_assembled(k)
            .then(|| &self.velocity[k * self.points..(k + 1) * self.points])
    }

    /// The path of one point over the assembled steps.
    pub fn path(&self, point: PointId) -> Vec<Vec2> {
        (0..self.steps())
            .filter_map(|k| self.position(k, point))
            .collect()
    }

    /// Crank-angle intervals (radians, start and end sample) where the mechanism cannot be
    /// assembled, in order.
    pub fn unassembled_ranges(&self) -> Vec<(f64, f64)> {
        let mut ranges = Vec::new();
        let mut start: Option<usize> = None;
        for k in 0..self.steps() {
            match (self.is_assembled(k), start) {
                (false, None) => start = Some(k),
                (true, Some(s)) => {
                    ranges.push((self.angles[s], self.angles[k - 1]));
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(s) = start {
            ranges.push((self.angles[s], self.angles[self.steps() - 1]));
        }
        ranges
    }
}
