//! A mechanism as an ordered list of named points, each placed by one rule: fixed to the
//! ground, carried by a crank, closed by a dyad, or fixed to an already-placed link. Solving
//! walks the list once; velocities and accelerations follow the same order.

use super::dyad::{self, Branch, DyadFailure};
use super::{cross, direction, perp, Vec2};
use std::f64::consts::TAU;
use std::fmt;

/// Index of a point in its mechanism.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PointId(pub usize);

/// How a point is placed, given the points before it.
#[derive(Debug, Clone, PartialEq)]
pub enum Placement {
    /// A ground point.
    Fixed(Vec2),
    /// A crank pin: `pivot + radius * direction(ratio * crank_angle + phase)`. Gear-coupled
    /// cranks share the crank angle with their own ratio (-1: the opposite sense).
    Crank {
        /// The crank's ground pivot.
        pivot: PointId,
        /// Pivot to pin, m.
        radius: f64,
        /// Turns of this crank per turn of the crank angle.
        ratio: f64,
        /// Its direction at crank angle 0, rad.
        phase: f64,
    },
    /// An RRR dyad: `|x - first| = first_length`, `|x - second| = second_length`, on the given
    /// side of the directed line `first -> second`.
    Dyad {
        /// The first known point.
        first: PointId,
        /// Distance to it, m.
        first_length: f64,
        /// The second known point.
        second: PointId,
        /// Distance to it, m.
        second_length: f64,
        /// Which of the two circle intersections.
        branch: Branch,
    },
    /// A point of the rigid link through `origin` and `toward`, at `along` on the line
    /// `origin -> toward` and `across` to its left (metres).
    Rigid {
        /// The frame's origin.
        origin: PointId,
        /// The point its first axis points to.
        toward: PointId,
        /// Along `origin -> toward`, m.
        along: f64,
        /// To its left, m.
        across: f64,
    },
}

/// A rigid body: the points it carries (the ground link carries every fixed point).
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Its name.
    pub name: String,
    /// The points it carries.
    pub points: Vec<PointId>,
}

/// Crank angle, speed and acceleration (rad, rad/s, rad/s^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrankState {
    /// rad.
    pub angle: f64,
    /// rad/s.
    pub speed: f64,
    /// rad/s².
    pub acceleration: f64,
}

impl CrankState {
    /// At `angle`, turning at 1 rad/s: every velocity is then a derivative with respect to
    /// crank angle (per radian), every acceleration a second derivative.
    pub fn per_radian(angle: f64) -> Self {
        CrankState {
            angle,
            speed: 1.0,
            acceleration: 0.0,
        }
    }

    /// At `angle`, turning steadily at `speed` rad/s.
    pub fn steady(angle: f64, speed: f64) -> Self {
        CrankState {
            angle,
            speed,
            acceleration: 0.0,
        }
    }
}

/// Positions, velocities and accelerations of every point at one crank state.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Pose {
    /// m, by point.
    pub position: Vec<Vec2>,
    /// m/s (per radian of crank angle at a crank speed of 1 rad/s), by point.
    pub velocity: Vec<Vec2>,
    /// m/s², by point.
    pub acceleration: Vec<Vec2>,
}

/// Why a mechanism cannot be placed at some crank angle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AssemblyFailure {
    /// The dyad's two known points are out of its links' reach.
    Unreachable(DyadFailure),
    /// The dyad is at a toggle (its two links collinear): velocity is not defined.
    Toggle,
}

/// A point that could not be placed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AssemblyError {
    /// The point.
    pub point: PointId,
    /// Why.
    pub failure: AssemblyFailure,
}

/// A planar linkage driven by one crank angle.
#[derive(Debug, Clone, PartialEq)]
pub struct Mechanism {
    names: Vec<String>,
    placements: Vec<Placement>,
    links: Vec<Link>,
    /// Gear meshes between links (higher pairs), by link index.
    gears: Vec<(usize, usize)>,
    /// For a rigid point whose base length |toward - origin| follows from the placements:
    /// its `along` and `across` divided by that length.
    rigid_frames: Vec<Option<(f64, f64)>>,
}

impl Mechanism {
    /// How many points it has.
    pub fn point_count(&self) -> usize {
        self.names.len()
    }

    /// A point's name.
    pub fn name(&self, id: PointId) -> &str {
        &self.names[id.0]
    }

    /// Every point's name, in solving order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The point named `name`.
    pub fn id(&self, name: &str) -> Option<PointId> {
        self.names.iter().position(|n| n == name).map(PointId)
    }

    /// How a point is placed.
    pub fn placement(&self, id: PointId) -> &Placement {
        &self.placements[id.0]
    }

    /// Every point's placement, in solving order.
    pub fn placements(&self) -> &[Placement] {
        &self.placements
    }

    /// The rigid links.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// For a rigid point whose base length follows from the placements: its `along` and
    /// `across` divided by that length (no square root is then needed to place it).
    pub(crate) fn rigid_frame(&self, i: usize) -> Option<(f64, f64)> {
        self.rigid_frames[i]
    }

    /// Gear meshes (higher pairs) between links, by index into [`Mechanism::links`].
    pub fn gears(&self) -> &[(usize, usize)] {
        &self.gears
    }

    /// An assembly error at `crank_angle` as an error naming the point.
    pub fn unassembled(&self, error: &AssemblyError, crank_angle: f64) -> Unassembled {
        Unassembled {
            point: self.name(error.point).to_string(),
            crank_angle,
            failure: error.failure,
            lock: None,
        }
    }

    /// Where a sweep stopped, as an error: the failing sample, and the lock position with the
    /// point that cannot reach past it when one was bracketed.
    pub fn lock_error(&self, lock: &Lock) -> Unassembled {
        Unassembled {
            lock: lock
                .onset
                .map(|(onset, error)| (onset, self.name(error.point).to_string())),
            ..self.unassembled(&lock.error, lock.sample_angle)
        }
    }

    /// The lock position between crank angle `assembles` (which does) and `fails` (which does
    /// not, with `error`), by bisection to [`LOCK_TOLERANCE`]: the last angle that assembles,
    /// and the error just past it.
    pub fn lock_onset(
        &self,
        mut assembles: f64,
        mut fails: f64,
        mut error: AssemblyError,
    ) -> (f64, AssemblyError) {
        let mut position = vec![Vec2::zeros(); self.point_count()];
        while (fails - assembles).abs() > LOCK_TOLERANCE {
            let middle = 0.5 * (assembles + fails);
            match self.solve_positions(middle, &mut position) {
                Ok(()) => assembles = middle,
                Err(e) => {
                    fails = middle;
                    error = e;
                }
            }
        }
        (assembles, error)
    }

    /// Place every point at `crank_angle`, writing into `position` (length `point_count`).
    #[inline]
    pub fn solve_positions(
        &self,
        crank_angle: f64,
        position: &mut [Vec2],
    ) -> Result<(), AssemblyError> {
        for i in 0..self.placements.len() {
            position[i] = self
                .place(i, crank_angle, position)
                .map_err(|f| AssemblyError {
                    point: PointId(i),
                    failure: AssemblyFailure::Unreachable(f),
                })?;
        }
        Ok(())
    }

    /// Positions and velocities of every point at one crank state (accelerations untouched).
    pub fn solve_velocities(
        &self,
        crank: CrankState,
        pose: &mut Pose,
    ) -> Result<(), AssemblyError> {
        let n = self.point_count();
        pose.position.resize(n, Vec2::zeros());
        pose.velocity.resize(n, Vec2::zeros());
        self.solve_positions(crank.angle, &mut pose.position)?;
        self.velocities(crank, &pose.position, &mut pose.velocity)
    }

    /// Positions, velocities and accelerations of every point at one crank state.
    pub fn solve(&self, crank: CrankState, pose: &mut Pose) -> Result<(), AssemblyError> {
        self.solve_velocities(crank, pose)?;
        pose.acceleration.resize(self.point_count(), Vec2::zeros());
        self.accelerations(
            crank,
            &pose.position,
            &pose.velocity,
            &mut pose.acceleration,
        )
    }

    /// Velocities and accelerations of every point at one crank state, from positions already
    /// solved there (`position`, as [`Mechanism::solve_positions`] or a sweep gives them).
    pub fn solve_rates(
        &self,
        crank: CrankState,
        position: &[Vec2],
        velocity: &mut [Vec2],
        acceleration: &mut [Vec2],
    ) -> Result<(), AssemblyError> {
        self.velocities(crank, position, velocity)?;
        self.accelerations(crank, position, velocity, acceleration)
    }

    /// Velocities from positions, in solving order (each dyad's two differentiated length
    /// equations share one 2 x 2 matrix).
    fn velocities(
        &self,
        crank: CrankState,
        x: &[Vec2],
        v: &mut [Vec2],
    ) -> Result<(), AssemblyError> {
        for (i, placement) in self.placements.iter().enumerate() {
            v[i] = match *placement {
                Placement::Fixed(_) => Vec2::zeros(),
                Placement::Crank { pivot, ratio, .. } => {
                    v[pivot.0] + perp(&(x[i] - x[pivot.0])) * (ratio * crank.speed)
                }
                Placement::Dyad { first, second, .. } => {
                    let (p, q) = (first.0, second.0);
                    dyad::velocity(&x[i], &x[p], &v[p], &x[q], &v[q]).ok_or(AssemblyError {
                        point: PointId(i),
                        failure: AssemblyFailure::Toggle,
                    })?
                }
                Placement::Rigid { origin, toward, .. } => {
                    let (o, t) = (origin.0, toward.0);
                    let base = x[t] - x[o];
                    let w = cross(&base, &(v[t] - v[o])) / base.norm_squared();
                    v[o] + perp(&(x[i] - x[o])) * w
                }
            };
        }
        Ok(())
    }

    /// Accelerations from positions and velocities, in solving order.
    fn accelerations(
        &self,
        crank: CrankState,
        x: &[Vec2],
        v: &[Vec2],
        a: &mut [Vec2],
    ) -> Result<(), AssemblyError> {
        for (i, placement) in self.placements.iter().enumerate() {
            a[i] = match *placement {
                Placement::Fixed(_) => Vec2::zeros(),
                Placement::Crank { pivot, ratio, .. } => {
                    let r = x[i] - x[pivot.0];
                    let w = ratio * crank.speed;
                    a[pivot.0] + perp(&r) * (ratio * crank.acceleration) - r * (w * w)
                }
                Placement::Dyad { first, second, .. } => {
                    let (p, q) = (first.0, second.0);
                    dyad::acceleration(&x[i], &v[i], &x[p], &v[p], &a[p], &x[q], &v[q], &a[q])
                        .ok_or(AssemblyError {
                            point: PointId(i),
                            failure: AssemblyFailure::Toggle,
                        })?
                }
                Placement::Rigid { origin, toward, .. } => {
                    let (o, t) = (origin.0, toward.0);
                    let base = x[t] - x[o];
                    let len2 = base.norm_squared();
                    let w = cross(&base, &(v[t] - v[o])) / len2;
                    let alpha = cross(&base, &(a[t] - a[o])) / len2;
                    let r = x[i] - x[o];
                    a[o] + perp(&r) * alpha - r * (w * w)
                }
            };
        }
        Ok(())
    }

    /// Smallest slack, metres, by which every dyad closes at `crank_angle`: the least of
    /// `reach - distance` and `distance - |difference|` over the dyads. Negative where the
    /// mechanism cannot be assembled: by how much the first failing dyad misses (points after
    /// it are then undefined). `position` is working space of length `point_count`.
    pub fn closure_slack(&self, crank_angle: f64, position: &mut [Vec2]) -> f64 {
        let mut slack = f64::INFINITY;
        for (i, placement) in self.placements.iter().enumerate() {
            if let Placement::Dyad {
                first,
                first_length,
                second,
                second_length,
                ..
            } = *placement
            {
                let d = (position[second.0] - position[first.0]).norm();
                let s = (first_length + second_length - d)
                    .min(d - (first_length - second_length).abs());
                slack = slack.min(s);
                if s < 0.0 {
                    return slack;
                }
            }
            match self.place(i, crank_angle, position) {
                Ok(p) => position[i] = p,
                Err(_) => return slack.min(0.0),
            }
        }
        slack
    }

    /// Where point `i` goes, all points before it being placed.
    #[inline]
    fn place(&self, i: usize, crank_angle: f64, position: &[Vec2]) -> Result<Vec2, DyadFailure> {
        let crank_direction = |ratio: f64, phase: f64| direction(ratio * crank_angle + phase);
        self.place_with(i, crank_direction, position)
    }

    /// Where point `i` goes, with crank pins along `crank_direction(ratio, phase)`.
    #[inline(always)]
    fn place_with(
        &self,
        i: usize,
        crank_direction: impl Fn(f64, f64) -> Vec2,
        position: &[Vec2],
    ) -> Result<Vec2, DyadFailure> {
        Ok(match self.placements[i] {
            Placement::Fixed(at) => at,
            Placement::Crank {
                pivot,
                radius,
                ratio,
                phase,
            } => position[pivot.0] + crank_direction(ratio, phase) * radius,
            Placement::Dyad {
                first,
                first_length,
                second,
                second_length,
                branch,
            } => dyad::position(
                &position[first.0],
                first_length,
                &position[second.0],
                second_length,
                branch,
            )?,
            Placement::Rigid {
                origin,
                toward,
                along,
                across,
            } => {
                let (o, t) = (&position[origin.0], &position[toward.0]);
                match self.rigid_frames[i] {
                    // The base length is known: no square root.
                    Some((a, c)) => {
                        let d = t - o;
                        o + d * a + perp(&d) * c
                    }
                    None => rigid_point(o, t, along, across),
                }
            }
        })
    }

    /// Place every point at `steps` equally spaced crank angles over one turn, calling
    /// `visit(step, crank_angle, positions)` at each. Crank directions advance by a fixed
    /// rotation, re-anchored to exact values every [`REANCHOR`] steps, which saves a sine and
    /// cosine per crank per step. Stops at the first angle that cannot be assembled.
    pub fn sweep_positions(
        &self,
        steps: usize,
        mut visit: impl FnMut(usize, f64, &[Vec2]),
    ) -> Result<(), Lock> {
        let n = self.point_count();
        let mut position = vec![Vec2::zeros(); n];
        let delta = TAU / steps as f64;
        // Per point: current crank direction and its rotation per step (unused for non-cranks).
        let rotation: Vec<(f64, f64)> = self
            .placements
            .iter()
            .map(|p| match *p {
                Placement::Crank { ratio, .. } => (ratio * delta).sin_cos(),
                _ => (0.0, 1.0),
            })
            .collect();
        let mut current = vec![Vec2::zeros(); n];
        for k in 0..steps {
            let angle = delta * k as f64;
            for i in 0..n {
                if let Placement::Crank { ratio, phase, .. } = self.placements[i] {
                    current[i] = if k % REANCHOR == 0 {
                        direction(ratio * angle + phase)
                    } else {
                        let (s, c) = rotation[i];
                        let d = current[i];
                        Vec2::new(c * d.x - s * d.y, s * d.x + c * d.y)
                    };
                }
                let here = current[i];
                position[i] = self.place_with(i, |_, _| here, &position).map_err(|f| {
                    let error = AssemblyError {
                        point: PointId(i),
                        failure: AssemblyFailure::Unreachable(f),
                    };
                    let onset = (k > 0).then(|| self.lock_onset(angle - delta, angle, error));
                    Lock {
                        sample_angle: angle,
                        error,
                        onset,
                    }
                })?;
            }
            visit(k, angle, &position);
        }
        Ok(())
    }
}

/// Where a sweep over a turn stopped: the first sampled crank angle at which the mechanism
/// cannot be assembled, why, and, when the sample before it assembled, the crank angle between
/// the two where it locks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lock {
    /// The first crank angle sampled that cannot be assembled, rad.
    pub sample_angle: f64,
    /// Why.
    pub error: AssemblyError,
    /// The lock position: the last crank angle that assembles (to [`LOCK_TOLERANCE`]), and why
    /// the mechanism cannot pass it.
    pub onset: Option<(f64, AssemblyError)>,
}

/// How closely [`Mechanism::lock_onset`] brackets a lock position, radians of crank angle.
pub const LOCK_TOLERANCE: f64 = 1e-12;

/// Steps between exact re-evaluations of crank directions in [`Mechanism::sweep_positions`]
/// (the rotation recurrence drifts by about 1e-16 per step in between).
pub const REANCHOR: usize = 64;

/// The point at (`along`, `across`) in the frame of the line `origin -> toward`.
#[inline]
pub fn rigid_point(origin: &Vec2, toward: &Vec2, along: f64, across: f64) -> Vec2 {
    let e = (toward - origin).normalize();
    origin + e * along + perp(&e) * across
}

/// Why a mechanism definition is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DefinitionError {
    /// Two points share a name.
    #[error("duplicate point name '{0}'")]
    DuplicateName(String),
    /// A point (or link) refers to a point not placed before it.
    #[error("point '{point}' refers to unknown point '{missing}'")]
    UnknownPoint {
        /// The point (or link) that refers.
        point: String,
        /// The name it refers to.
        missing: String,
    },
    /// A length that is not a positive finite number.
    #[error("point '{point}': {what} must be a positive finite length, got {value}")]
    BadLength {
        /// The point.
        point: String,
        /// Which length.
        what: &'static str,
        /// Its value, m.
        value: f64,
    },
    /// Two links share a name.
    #[error("duplicate link name '{0}'")]
    DuplicateLink(String),
    /// A gear mesh names a link that is not declared.
    #[error("unknown link '{0}'")]
    UnknownLink(String),
    /// The declared links do not carry what a placement assumes.
    #[error("point '{point}' needs {what}")]
    MissingLink {
        /// The point.
        point: String,
        /// The link it needs.
        what: String,
    },
    /// Lengths too far apart for the solver to resolve ([`MAX_LENGTH_RATIO`]).
    #[error(
        "lengths {shortest:.3e} m (at point '{shortest_at}') and {longest:.3e} m (at point \
         '{longest_at}') are more than {MAX_LENGTH_RATIO:e} times apart: the solver cannot \
         resolve such a geometry"
    )]
    Scale {
        /// The shortest length, m.
        shortest: f64,
        /// The point it belongs to.
        shortest_at: String,
        /// The longest length, m.
        longest: f64,
        /// The point it belongs to.
        longest_at: String,
    },
    /// A number that is not finite.
    #[error("point '{point}': {what} must be finite, got {value}")]
    NotFinite {
        /// The point.
        point: String,
        /// Which number.
        what: &'static str,
        /// Its value.
        value: f64,
    },
}

/// Builds a [`Mechanism`] by name, checking every reference and length as it goes.
///
/// ```
/// use flapsynth::linkage::Branch;
/// use flapsynth::{MechanismBuilder, Vec2};
///
/// // A four-bar: ground pivots O2 and O4, crank pin A, and B closing the loop.
/// let mut b = MechanismBuilder::new();
/// b.fixed("O2", Vec2::new(0.0, 0.0))?;
/// b.fixed("O4", Vec2::new(0.0, 0.058))?;
/// b.crank("A", "O2", 0.013, 1.0, 0.0)?;
/// b.dyad("B", "A", 0.064, "O4", 0.031, Branch::Left)?;
/// b.link("ground", &["O2", "O4"]).link("crank", &["O2", "A"]);
/// b.link("coupler", &["A", "B"]).link("rocker", &["O4", "B"]);
/// let mechanism = b.build()?;
///
/// let mut at = vec![Vec2::zeros(); mechanism.point_count()];
/// // The solver's error is index-based (it is on the hot path); name it for a reader.
/// mechanism
///     .solve_positions(1.0, &mut at)
///     .map_err(|e| mechanism.unassembled(&e, 1.0))?;
/// let point = |name| at[mechanism.id(name).unwrap().0];
/// assert!(((point("B") - point("A")).norm() - 0.064).abs() < 1e-12);
/// assert!(((point("B") - point("O4")).norm() - 0.031).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Default)]
pub struct MechanismBuilder {
    names: Vec<String>,
    placements: Vec<Placement>,
    links: Vec<(String, Vec<String>)>,
    gears: Vec<(String, String)>,
}

impl MechanismBuilder {
    /// An empty mechanism.
    pub fn new() -> Self {
        Self::default()
    }

    fn find(&self, point: &str, name: &str) -> Result<PointId, DefinitionError> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(PointId)
            .ok_or_else(|| DefinitionError::UnknownPoint {
                point: point.into(),
                missing: name.into(),
            })
    }

    fn push(&mut self, name: &str, placement: Placement) -> Result<PointId, DefinitionError> {
        if self.names.iter().any(|n| n == name) {
            return Err(DefinitionError::DuplicateName(name.into()));
        }
        self.names.push(name.into());
        self.placements.push(placement);
        Ok(PointId(self.names.len() - 1))
    }

    fn length(point: &str, what: &'static str, value: f64) -> Result<f64, DefinitionError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(DefinitionError::BadLength {
                point: point.into(),
                what,
                value,
            })
        }
    }

    fn finite(point: &str, what: &'static str, value: f64) -> Result<f64, DefinitionError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(DefinitionError::NotFinite {
                point: point.into(),
                what,
                value,
            })
        }
    }

    /// A ground point at `at` (m).
    pub fn fixed(&mut self, name: &str, at: Vec2) -> Result<PointId, DefinitionError> {
        Self::finite(name, "x", at.x)?;
        Self::finite(name, "y", at.y)?;
        self.push(name, Placement::Fixed(at))
    }

    /// A crank pin at `radius` (m) from the ground point `pivot`, at `ratio` times the crank
    /// angle plus `phase` (rad).
    pub fn crank(
        &mut self,
        name: &str,
        pivot: &str,
        radius: f64,
        ratio: f64,
        phase: f64,
    ) -> Result<PointId, DefinitionError> {
        let pivot = self.find(name, pivot)?;
        let radius = Self::length(name, "crank radius", radius)?;
        let ratio = Self::finite(name, "crank ratio", ratio)?;
        let phase = Self::finite(name, "crank phase", phase)?;
        self.push(
            name,
            Placement::Crank {
                pivot,
                radius,
                ratio,
                phase,
            },
        )
    }

    /// A dyad point at `first_length` from `first` and `second_length` from `second` (m), on
    /// the `branch` side of `first -> second`.
    pub fn dyad(
        &mut self,
        name: &str,
        first: &str,
        first_length: f64,
        second: &str,
        second_length: f64,
        branch: Branch,
    ) -> Result<PointId, DefinitionError> {
        let first = self.find(name, first)?;
        let second = self.find(name, second)?;
        let first_length = Self::length(name, "first link length", first_length)?;
        let second_length = Self::length(name, "second link length", second_length)?;
        self.push(
            name,
            Placement::Dyad {
                first,
                first_length,
                second,
                second_length,
                branch,
            },
        )
    }

    /// A point of the link through `origin` and `toward`: `along` that line and `across` to
    /// its left (m).
    pub fn rigid(
        &mut self,
        name: &str,
        origin: &str,
        toward: &str,
        along: f64,
        across: f64,
    ) -> Result<PointId, DefinitionError> {
        let origin = self.find(name, origin)?;
        let toward = self.find(name, toward)?;
        let along = Self::finite(name, "along", along)?;
        let across = Self::finite(name, "across", across)?;
        self.push(
            name,
            Placement::Rigid {
                origin,
                toward,
                along,
                across,
            },
        )
    }

    /// Declare that two links mesh as gears (a higher pair, for mobility).
    pub fn gear(&mut self, first: &str, second: &str) -> &mut Self {
        self.gears.push((first.into(), second.into()));
        self
    }

    /// Declare a rigid link carrying the named points (used for mobility and reports).
    pub fn link(&mut self, name: &str, points: &[&str]) -> &mut Self {
        self.links
            .push((name.into(), points.iter().map(|p| p.to_string()).collect()));
        self
    }

    /// Check every reference and that the declared links carry what the placements assume:
    /// a crank pin shares a link with its pivot; a dyad point shares one link with each of its
    /// two known points, and they are different links; a rigid point shares a link with both
    /// points of its frame.
    pub fn build(self) -> Result<Mechanism, DefinitionError> {
        let mut names_seen = std::collections::HashSet::new();
        let mut links = Vec::with_capacity(self.links.len());
        for (name, points) in &self.links {
            if !names_seen.insert(name.as_str()) {
                return Err(DefinitionError::DuplicateLink(name.clone()));
            }
            let ids = points
                .iter()
                .map(|p| self.find(name, p))
                .collect::<Result<Vec<_>, _>>()?;
            links.push(Link {
                name: name.clone(),
                points: ids,
            });
        }
        let link_of = |name: &str| {
            links
                .iter()
                .position(|l| l.name == name)
                .ok_or_else(|| DefinitionError::UnknownLink(name.into()))
        };
        let mut gears = Vec::with_capacity(self.gears.len());
        for (a, b) in &self.gears {
            gears.push((link_of(a)?, link_of(b)?));
        }
        let carrying = |points: &[PointId]| -> Vec<usize> {
            (0..links.len())
                .filter(|&l| points.iter().all(|p| links[l].points.contains(p)))
                .collect()
        };
        let missing = |i: usize, what: String| DefinitionError::MissingLink {
            point: self.names[i].clone(),
            what,
        };
        for (i, placement) in self.placements.iter().enumerate() {
            let here = PointId(i);
            let name = |p: PointId| self.names[p.0].clone();
            match *placement {
                Placement::Fixed(_) => {}
                Placement::Crank { pivot, .. } => {
                    if carrying(&[here, pivot]).is_empty() {
                        return Err(missing(
                            i,
                            format!("a link joining it to its pivot {}", name(pivot)),
                        ));
                    }
                }
                Placement::Dyad { first, second, .. } => {
                    let (a, b) = (carrying(&[here, first]), carrying(&[here, second]));
                    if a.is_empty() {
                        return Err(missing(i, format!("a link joining it to {}", name(first))));
                    }
                    if b.is_empty() {
                        return Err(missing(i, format!("a link joining it to {}", name(second))));
                    }
                    if a.iter().all(|l| b.contains(l)) && b.iter().all(|l| a.contains(l)) {
                        return Err(missing(
                            i,
                            format!("two different links to {} and {} (one rigid link cannot close a dyad)", name(first), name(second)),
                        ));
                    }
                }
                Placement::Rigid { origin, toward, .. } => {
                    if carrying(&[here, origin, toward]).is_empty() {
                        return Err(missing(
                            i,
                            format!(
                                "a link carrying it with {} and {}",
                                name(origin),
                                name(toward)
                            ),
                        ));
                    }
                }
            }
        }
        check_scale(&self.names, &self.placements)?;
        let rigid_frames = (0..self.placements.len())
            .map(|i| match self.placements[i] {
                Placement::Rigid {
                    origin,
                    toward,
                    along,
                    across,
                } => base_length(&self.placements, origin, toward).map(|l| (along / l, across / l)),
                _ => None,
            })
            .collect();
        Ok(Mechanism {
            names: self.names,
            placements: self.placements,
            links,
            gears,
            rigid_frames,
        })
    }
}

/// The largest ratio of two of a mechanism's lengths (crank radii, dyad lengths, distances
/// between ground points, rigid points' offsets) that it may have: past it, the squared lengths
/// the dyads subtract lose every digit of the shorter one, and the solver cannot resolve the
/// geometry.
pub const MAX_LENGTH_RATIO: f64 = 1e6;

/// Refuse a mechanism whose longest and shortest lengths are more than [`MAX_LENGTH_RATIO`]
/// apart (zero offsets, such as a point on a line, do not count).
fn check_scale(names: &[String], placements: &[Placement]) -> Result<(), DefinitionError> {
    let mut lengths: Vec<(f64, usize)> = Vec::new();
    let fixed: Vec<(usize, Vec2)> = placements
        .iter()
        .enumerate()
        .filter_map(|(i, p)| match p {
            Placement::Fixed(at) => Some((i, *at)),
            _ => None,
        })
        .collect();
    for (k, &(i, a)) in fixed.iter().enumerate() {
        for &(_, b) in &fixed[k + 1..] {
            lengths.push(((b - a).norm(), i));
        }
    }
    for (i, placement) in placements.iter().enumerate() {
        match *placement {
            Placement::Fixed(_) => {}
            Placement::Crank { radius, .. } => lengths.push((radius, i)),
            Placement::Dyad {
                first_length,
                second_length,
                ..
            } => lengths.extend([(first_length, i), (second_length, i)]),
            Placement::Rigid { along, across, .. } => lengths.push((along.hypot(across), i)),
        }
    }
    lengths.retain(|(l, _)| *l > 0.0);
    let shortest = lengths.iter().min_by(|a, b| a.0.total_cmp(&b.0));
    let longest = lengths.iter().max_by(|a, b| a.0.total_cmp(&b.0));
    if let (Some(&(short, at_short)), Some(&(long, at_long))) = (shortest, longest) {
        if long.is_nan() || long > MAX_LENGTH_RATIO * short {
            return Err(DefinitionError::Scale {
                shortest: short,
                shortest_at: names[at_short].clone(),
                longest: long,
                longest_at: names[at_long].clone(),
            });
        }
    }
    Ok(())
}

/// The fixed distance between two points when the placements alone fix it: one is a crank
/// pin or dyad point tied to the other by a link, or both are ground points.
fn base_length(placements: &[Placement], origin: PointId, toward: PointId) -> Option<f64> {
    let tied = |point: PointId, other: PointId| match placements[point.0] {
        Placement::Crank { pivot, radius, .. } if pivot == other => Some(radius),
        Placement::Dyad {
            first,
            first_length,
            ..
        } if first == other => Some(first_length),
        Placement::Dyad {
            second,
            second_length,
            ..
        } if second == other => Some(second_length),
        _ => None,
    };
    match (&placements[origin.0], &placements[toward.0]) {
        (Placement::Fixed(a), Placement::Fixed(b)) => Some((b - a).norm()),
        _ => tied(toward, origin).or_else(|| tied(origin, toward)),
    }
    .filter(|l| *l > 0.0)
}

/// A mechanism that cannot be placed: which point, at which crank angle and why; with, when a
/// sweep bracketed it, the lock position the crank cannot turn past and the point that locks.
#[derive(Debug, Clone, PartialEq)]
pub struct Unassembled {
    /// The point that cannot be placed.
    pub point: String,
    /// The crank angle tried, radians.
    pub crank_angle: f64,
    /// Why.
    pub failure: AssemblyFailure,
    /// The last crank angle that assembles (radians) and the point that locks there.
    pub lock: Option<(f64, String)>,
}

impl fmt::Display for Unassembled {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some((onset, point)) = &self.lock {
            write!(
                f,
                "point {point} locks at crank angle {:.4} deg and the crank cannot turn past it (",
                onset.to_degrees()
            )?;
        }
        let (name, at) = (&self.point, self.crank_angle.to_degrees());
        match self.failure {
            AssemblyFailure::Unreachable(DyadFailure::TooFar { distance, reach }) => write!(
                f,
                "point {name} cannot be assembled at crank angle {at:.2} deg: its links reach \
                 {:.3} mm but the joints are {:.3} mm apart",
                reach * 1e3,
                distance * 1e3
            ),
            AssemblyFailure::Unreachable(DyadFailure::TooClose { distance, minimum }) => write!(
                f,
                "point {name} cannot be assembled at crank angle {at:.2} deg: its joints are \
                 {:.3} mm apart, closer than the {:.3} mm its links allow",
                distance * 1e3,
                minimum * 1e3
            ),
            AssemblyFailure::Toggle => {
                write!(
                    f,
                    "point {name} is at a toggle position at crank angle {at:.2} deg"
                )
            }
        }?;
        if self.lock.is_some() {
            f.write_str(")")?;
        }
        Ok(())
    }
}

impl std::error::Error for Unassembled {}

impl fmt::Display for AssemblyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "point #{} cannot be assembled ({:?})",
            self.point.0, self.failure
        )
    }
}
