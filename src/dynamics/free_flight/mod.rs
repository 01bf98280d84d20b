//! The whole ornithopter in free flight (seed 003, chapter 7): a rigid body of mass `m` and
//! full inertia matrix `I` (its product term kept) carried by two flapping, pitching wings cut
//! into strips and a tail plate, integrated in time by Dopri5 with error control.
//!
//! Frames (seed 003 section 7.2): the earth frame is north-east-down with the ground at
//! `z = 0` (altitude `h = -z`); the body frame has its origin at the centre of mass, x toward
//! the head, y to the right wing, z toward the legs. The attitude is a unit quaternion
//! (body to earth) inside the integration; the 3-2-1 Euler angles (roll, pitch, yaw) are read
//! from it. The equations are Newton-Euler in body axes (section 7.3.2):
//!
//! ```text
//! m (v' + w x v) = F_aero + m R^T g        I w' + w x (I w) = M_aero
//! r_E' = R v                              q' = 1/2 q (0, w)
//! ```
//!
//! Wings (section 7.3.1): each is a straight leading-edge spar of length `L` hinged at the
//! body, with an elliptic chord `c(s) = c_0 sqrt(1 - (s/L)^2)` behind it, cut into strips of
//! equal width, each read at its mid-span. The spar is turned about the body's x axis by the
//! flap `gamma(t)` (positive up; the left wing mirrors the right), and each strip about the
//! spar by the pitch `beta(t, s) = (s/L) (beta_0 + beta_max sin(2 pi f t + phase))`
//! (positive nose up). The flap is the seed's sinusoid between `gamma_up` and `-gamma_down`
//! or a linkage's flap over a turn of its crank, turned at `f`. Both are multiplied by the
//! start mask `1 - exp(-k t)` (section 7.4), whose rate enters the angles' rates too.
//!
//! Aerodynamics (section 7.3.3): quasi-steady, each strip's force at its quarter chord from
//! the velocity of that point, `V = v + w x r + V_flap + V_pitch` (body, flapping and pitching
//! motion; the pitch axis is the spar, so pitching moves the quarter chord). The flow's
//! chordwise plane gives the angle of attack `alpha = atan2(V . n, V . c)` (c the chord
//! direction toward the leading edge, n its normal toward the legs), and the strip carries
//! lift `1/2 rho A |V|^2 C_L(alpha)` across the flow and drag `1/2 rho A |V|^2 C_D(alpha)`
//! along it, from any of the project's coefficient models (the seed's thin plate
//! `C_L = 1.2 sin 2 alpha`, `C_D = 2 sin^2 alpha + 0.2 cos^2 alpha` by default). The tail is
//! one plate at its centre, turned from the body by its elevation about y and then its roll
//! about x (Fig. 7.8), carrying the same model; a positive elevation raises its trailing
//! edge (a nose-up moment: the seed's R_delta_e with the opposite sign, under which its own
//! example case flips over). Wings and tail are massless (the seed's point
//! mass): the wing's inertia does not enter the body's motion. Wing, tail and gravity can each
//! be switched off, and the forces and moments of wing and tail are kept apart.

pub mod outcome;
pub mod trim;

#[cfg(test)]
mod tests;

use super::ode::advance;
use super::unfolding::FlapLaw;
use crate::aero::CoefficientModel;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use ode_solvers::{SVector, System};
use std::f64::consts::TAU;
use thiserror::Error;

/// Most strips a wing may be cut into.
pub const MAX_STRIPS: usize = 400;

/// Most samples a run may record.
pub const MAX_FLIGHT_SAMPLES: usize = 200_000;

/// Samples recorded per wingbeat (a run at least every [`MAX_SAMPLE_INTERVAL`]).
pub const SAMPLES_PER_BEAT: f64 = 16.0;

/// The longest interval between recorded samples, s.
pub const MAX_SAMPLE_INTERVAL: f64 = 0.02;

/// What can stop a flight simulation.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FlightError {
    /// A parameter out of its physical range.
    #[error("{0}")]
    Invalid(String),
    /// The integrator gave up.
    #[error("the flight integration failed at t = {time:.4} s: {message}")]
    Integration {
        /// Where, s.
        time: f64,
        /// The integrator's words.
        message: String,
    },
}

/// The body: mass, inertia and where its wings and tail are.
#[derive(Debug, Clone, PartialEq)]
pub struct Airframe {
    /// kg.
    pub mass: f64,
    /// About the centre of mass in body axes, kg m^2: the full symmetric matrix (products of
    /// inertia with their minus signs, as seed 003 Table 7.1 writes it).
    pub inertia: Matrix3<f64>,
    /// Length of one wing's spar from its hinge, m.
    pub wing_length: f64,
    /// Root chord of the elliptic wing, m.
    pub root_chord: f64,
    /// Strips per wing.
    pub strips: usize,
    /// The right wing's hinge (the spar's root) in body axes, m; the left one mirrors it.
    pub hinge: Vector3<f64>,
    /// Tail plate area, m^2 (0: no tail).
    pub tail_area: f64,
    /// Tail centre in body axes, m (behind the centre of mass: x < 0).
    pub tail_centre: Vector3<f64>,
}

impl Airframe {
    /// One wing's planform area as its strips carry it, m^2.
    pub fn strip_area(&self) -> f64 {
        self.strip_table().iter().map(|s| s.area).sum()
    }

    /// One wing's exact elliptic area `pi L c_0 / 4`, m^2.
    pub fn wing_area(&self) -> f64 {
        0.25 * std::f64::consts::PI * self.wing_length * self.root_chord
    }

    fn strip_table(&self) -> Vec<Strip> {
        let n = self.strips.max(1);
        let width = self.wing_length / n as f64;
        (0..n)
            .map(|j| {
                let span = (j as f64 + 0.5) * width;
                let r = span / self.wing_length;
                let chord = self.root_chord * (1.0 - r * r).max(0.0).sqrt();
                Strip {
                    span,
                    chord,
                    area: chord * width,
                }
            })
            .collect()
    }

    fn validate(&self) -> Result<(), FlightError> {
        let bad = |m: String| Err(FlightError::Invalid(m));
        if !(self.mass > 0.0 && self.mass.is_finite()) {
            return bad(format!("the mass must be positive, got {}", self.mass));
        }
        if let Some(reason) = inertia_problem(&self.inertia) {
            return bad(reason);
        }
        for (name, value) in [
            ("wing length", self.wing_length),
            ("root chord", self.root_chord),
        ] {
            if !(value > 0.0 && value.is_finite()) {
                return bad(format!("the {name} must be positive, got {value}"));
            }
        }
        if self.strips == 0 || self.strips > MAX_STRIPS {
            return bad(format!(
                "a wing takes 1 to {MAX_STRIPS} strips, got {}",
                self.strips
            ));
        }
        if !(self.tail_area >= 0.0 && self.tail_area.is_finite()) {
            return bad(format!(
                "the tail area must be 0 or more, got {}",
                self.tail_area
            ));
        }
        if self
            .hinge
            .iter()
            .chain(self.tail_centre.iter())
            .any(|x| !x.is_finite())
        {
            return bad("the hinge and tail positions must be finite".into());
        }
        Ok(())
    }
}

/// Why `inertia` cannot be a rigid body's inertia matrix, if it cannot: it must be
/// symmetric and positive definite, and its principal moments must satisfy the triangle
/// inequality (no one larger than the other two together).
pub fn inertia_problem(inertia: &Matrix3<f64>) -> Option<String> {
    if inertia.iter().any(|x| !x.is_finite()) {
        return Some("the inertia matrix must be finite".into());
    }
    let scale = inertia.abs().max();
    if (inertia - inertia.transpose()).abs().max() > 1e-12 * scale {
        return Some("the inertia matrix must be symmetric".into());
    }
    let principal = inertia.symmetric_eigenvalues();
    let least = principal.min();
    if least.is_nan() || least <= 0.0 {
        return Some(format!(
            "the inertia matrix must be positive definite: its least principal moment is {least:.4e} kg m^2"
        ));
    }
    let sum = principal.sum();
    if principal.iter().any(|&p| p > 0.5 * sum * (1.0 + 1e-12)) {
        return Some(
            "the inertia matrix's principal moments break the triangle inequality: no rigid \
             body has one moment larger than the other two together"
                .into(),
        );
    }
    None
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Strip {
    /// Mid-span station from the hinge, m.
    span: f64,
    chord: f64,
    area: f64,
}

/// The tip's pitch `beta_0 + beta_max sin(2 pi f t + phase)`, rad; a strip's is this times
/// its span station over the wing length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PitchLaw {
    /// `beta_0`, rad.
    pub offset: f64,
    /// `beta_max`, rad.
    pub amplitude: f64,
    /// Lead of the pitch over the flap's sinusoid, rad (the seed's 90 deg).
    pub phase: f64,
}

/// The force coefficients of the wing strips and the tail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FlightCoefficients {
    /// Seed 003's plate (section 7.3.3) with its three constants:
    /// `C_L = lift_max sin 2 alpha`, `C_D = drag_90 sin^2 alpha + drag_0 cos^2 alpha`, the
    /// formulas taken as they stand at every angle.
    Plate {
        /// `C_L,max` (the seed's 1.2).
        lift_max: f64,
        /// `C_D,90` (the seed's 2).
        drag_90: f64,
        /// `C_D,0` (the seed prints 0.2).
        drag_0: f64,
    },
    /// One of the project's coefficient models.
    Model(CoefficientModel),
}

impl FlightCoefficients {
    /// (C_L, C_D) at angle of attack `alpha` (rad, any value).
    pub fn at(self, alpha: f64) -> (f64, f64) {
        match self {
            FlightCoefficients::Plate {
                lift_max,
                drag_90,
                drag_0,
            } => {
                let (s, c) = alpha.sin_cos();
                (2.0 * lift_max * s * c, drag_90 * s * s + drag_0 * c * c)
            }
            FlightCoefficients::Model(model) => model.coefficients(alpha),
        }
    }
}

/// The controls and the wingbeat.
#[derive(Debug, Clone, PartialEq)]
pub struct Beat {
    /// The flap of the spar: the seed's sinusoid (phase 0 at t = 0) or a linkage's table
    /// (crank angle `2 pi f t`).
    pub flap: FlapLaw,
    /// The pitch of the strips.
    pub pitch: PitchLaw,
    /// Wingbeats per second (0: wings held at the flap's value at phase 0).
    pub frequency: f64,
    /// Rate `k` of the start mask `1 - exp(-k t)`, 1/s (0: no mask).
    pub mask_rate: f64,
}

impl Beat {
    /// The mask and its rate at `t`.
    fn mask(&self, t: f64) -> (f64, f64) {
        if self.mask_rate == 0.0 {
            (1.0, 0.0)
        } else {
            let e = (-self.mask_rate * t).exp();
            (1.0 - e, self.mask_rate * e)
        }
    }

    /// (flap, flap rate, tip pitch, tip pitch rate) at `t`, masked.
    pub fn angles(&self, t: f64) -> [f64; 4] {
        let omega = TAU * self.frequency;
        let (m, dm) = self.mask(t);
        let [g, dg, _] = self.flap.at(omega, t);
        let (s, c) = (omega * t + self.pitch.phase).sin_cos();
        let b = self.pitch.offset + self.pitch.amplitude * s;
        let db = self.pitch.amplitude * omega * c;
        [m * g, m * dg + dm * g, m * b, m * db + dm * b]
    }
}

/// Which forces act.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Switches {
    /// The wings' strips.
    pub wings: bool,
    /// The tail plate.
    pub tail: bool,
    /// Gravity.
    pub gravity: bool,
}

impl Default for Switches {
    fn default() -> Self {
        Switches {
            wings: true,
            tail: true,
            gravity: true,
        }
    }
}

/// The whole model: body, beat, tail setting, air and the forces switched on.
#[derive(Debug, Clone, PartialEq)]
pub struct Ornithopter {
    /// The body.
    pub airframe: Airframe,
    /// The wingbeat and its start mask.
    pub beat: Beat,
    /// Tail elevation `delta_e` about the body's y axis, rad: positive raises the tail's
    /// trailing edge (a nose-up moment), the opposite of the seed's R_delta_e taken
    /// literally, under which the seed's example case flips over.
    pub tail_elevation: f64,
    /// Tail roll `delta_r` about the turned x axis, rad.
    pub tail_roll: f64,
    /// The strips' and tail's force coefficients.
    pub coefficients: FlightCoefficients,
    /// kg/m^3.
    pub air_density: f64,
    /// m/s^2.
    pub gravity: f64,
    /// Forces switched on.
    pub switches: Switches,
    strips: Vec<Strip>,
    inverse_inertia: Matrix3<f64>,
    tail_chord: Vector3<f64>,
    tail_normal: Vector3<f64>,
}

/// Forces and moments about the centre of mass in body axes, wing and tail apart.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Loads {
    /// Both wings' force, N.
    pub wing_force: Vector3<f64>,
    /// Both wings' moment, N m.
    pub wing_moment: Vector3<f64>,
    /// The tail's force, N.
    pub tail_force: Vector3<f64>,
    /// The tail's moment, N m.
    pub tail_moment: Vector3<f64>,
}

impl Loads {
    /// Wing and tail force, N.
    pub fn force(&self) -> Vector3<f64> {
        self.wing_force + self.tail_force
    }

    /// Wing and tail moment, N m.
    pub fn moment(&self) -> Vector3<f64> {
        self.wing_moment + self.tail_moment
    }

    fn add_scaled(&mut self, other: &Loads, w: f64) {
        self.wing_force += other.wing_force * w;
        self.wing_moment += other.wing_moment * w;
        self.tail_force += other.tail_force * w;
        self.tail_moment += other.tail_moment * w;
    }
}

/// Position, velocity, attitude and rate of the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightState {
    /// Centre of mass in the earth frame (north, east, down), m.
    pub position: Vector3<f64>,
    /// Velocity of the centre of mass in body axes (u, v, w), m/s.
    pub velocity: Vector3<f64>,
    /// Body to earth.
    pub attitude: UnitQuaternion<f64>,
    /// Angular velocity in body axes (p, q, r), rad/s.
    pub rate: Vector3<f64>,
}

impl FlightState {
    /// A start at `altitude` (m), flying at `speed` (m/s) along a path `path_angle` (rad)
    /// above the horizon, nose pitched `pitch` (rad), wings level, not turning.
    pub fn thrown(altitude: f64, speed: f64, path_angle: f64, pitch: f64) -> Self {
        let alpha = pitch - path_angle;
        FlightState {
            position: Vector3::new(0.0, 0.0, -altitude),
            velocity: Vector3::new(speed * alpha.cos(), 0.0, speed * alpha.sin()),
            attitude: UnitQuaternion::from_euler_angles(0.0, pitch, 0.0),
            rate: Vector3::zeros(),
        }
    }

    fn to_vector(self) -> SVector<f64, 13> {
        let q = self.attitude.quaternion();
        let mut y = SVector::<f64, 13>::zeros();
        for i in 0..3 {
            y[i] = self.position[i];
            y[3 + i] = self.velocity[i];
            y[10 + i] = self.rate[i];
        }
        y[6] = q.w;
        y[7] = q.i;
        y[8] = q.j;
        y[9] = q.k;
        y
    }

    fn from_vector(y: &SVector<f64, 13>) -> Self {
        FlightState {
            position: Vector3::new(y[0], y[1], y[2]),
            velocity: Vector3::new(y[3], y[4], y[5]),
            attitude: UnitQuaternion::from_quaternion(Quaternion::new(y[6], y[7], y[8], y[9])),
            rate: Vector3::new(y[10], y[11], y[12]),
        }
    }

    /// Kinetic energy of translation and rotation for `mass` and `inertia`, J.
    pub fn kinetic_energy(&self, mass: f64, inertia: &Matrix3<f64>) -> f64 {
        0.5 * mass * self.velocity.norm_squared() + 0.5 * self.rate.dot(&(inertia * self.rate))
    }

    /// Angular momentum about the centre of mass in the earth frame, kg m^2/s.
    pub fn angular_momentum(&self, inertia: &Matrix3<f64>) -> Vector3<f64> {
        self.attitude * (inertia * self.rate)
    }

    /// Altitude above the ground, m.
    pub fn altitude(&self) -> f64 {
        -self.position.z
    }

    /// Velocity in the earth frame, m/s.
    pub fn earth_velocity(&self) -> Vector3<f64> {
        self.attitude * self.velocity
    }
}

impl Ornithopter {
    /// The model, checked: a rigid body's inertia, positive sizes, a finite beat.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        airframe: Airframe,
        beat: Beat,
        tail_elevation: f64,
        tail_roll: f64,
        coefficients: FlightCoefficients,
        air_density: f64,
        gravity: f64,
        switches: Switches,
    ) -> Result<Self, FlightError> {
        airframe.validate()?;
        let finite = [
            beat.frequency,
            beat.mask_rate,
            beat.pitch.offset,
            beat.pitch.amplitude,
            beat.pitch.phase,
            tail_elevation,
            tail_roll,
            air_density,
            gravity,
        ];
        if finite.iter().any(|x| !x.is_finite())
            || beat.frequency < 0.0
            || beat.mask_rate < 0.0
            || air_density < 0.0
        {
            return Err(FlightError::Invalid(
                "frequency, mask rate and air density must be finite and not negative".into(),
            ));
        }
        let inverse_inertia = airframe
            .inertia
            .try_inverse()
            .ok_or_else(|| FlightError::Invalid("the inertia matrix is singular".into()))?;
        let tail_axes = tail_axes(tail_elevation, tail_roll);
        Ok(Ornithopter {
            strips: airframe.strip_table(),
            inverse_inertia,
            tail_chord: tail_axes.column(0).into(),
            tail_normal: tail_axes.column(2).into(),
            airframe,
            beat,
            tail_elevation,
            tail_roll,
            coefficients,
            air_density,
            gravity,
            switches,
        })
    }

    /// The same model with the tail set to `elevation` (rad).
    pub fn with_tail_elevation(&self, elevation: f64) -> Self {
        let mut bird = self.clone();
        let axes = tail_axes(elevation, self.tail_roll);
        bird.tail_elevation = elevation;
        bird.tail_chord = axes.column(0).into();
        bird.tail_normal = axes.column(2).into();
        bird
    }

    /// The same model beating at `frequency` (Hz).
    pub fn with_frequency(&self, frequency: f64) -> Self {
        let mut bird = self.clone();
        bird.beat.frequency = frequency;
        bird
    }

    /// The aerodynamic forces and moments at time `t` on a body moving at `velocity` and
    /// turning at `rate` (both body axes; the air is still).
    pub fn loads(&self, t: f64, velocity: &Vector3<f64>, rate: &Vector3<f64>) -> Loads {
        let mut loads = Loads::default();
        let half_rho = 0.5 * self.air_density;
        if self.switches.wings {
            self.for_each_strip(t, |area, point, own, chord, normal| {
                let v = velocity + rate.cross(&point) + own;
                let force = self.plate_force(half_rho * area, &v, &chord, &normal);
                loads.wing_force += force;
                loads.wing_moment += point.cross(&force);
            });
        }
        if self.switches.tail && self.airframe.tail_area > 0.0 {
            let point = self.airframe.tail_centre;
            let v = velocity + rate.cross(&point);
            let force = self.plate_force(
                half_rho * self.airframe.tail_area,
                &v,
                &self.tail_chord,
                &self.tail_normal,
            );
            loads.tail_force = force;
            loads.tail_moment = point.cross(&force);
        }
        loads
    }

    /// Visit every strip of both wings at `t` with its area, its quarter-chord point in body
    /// axes, that point's velocity relative to the body (flap and pitch), its chord direction
    /// (toward the leading edge) and its normal (toward the legs).
    fn for_each_strip(
        &self,
        t: f64,
        mut visit: impl FnMut(f64, Vector3<f64>, Vector3<f64>, Vector3<f64>, Vector3<f64>),
    ) {
        let [gamma, gamma_rate, tip_pitch, tip_pitch_rate] = self.beat.angles(t);
        let (sg, cg) = gamma.sin_cos();
        let length = self.airframe.wing_length;
        for side in [1.0, -1.0] {
            // The spar and the wing's own normal, turned up by the flap (mirrored on the left).
            let spar = Vector3::new(0.0, side * cg, -sg);
            let up_normal = Vector3::new(0.0, side * sg, cg);
            let h = &self.airframe.hinge;
            let hinge = Vector3::new(h.x, side * h.y, h.z);
            for strip in &self.strips {
                let r = strip.span / length;
                let (sb, cb) = (r * tip_pitch).sin_cos();
                let beta_rate = r * tip_pitch_rate;
                let chord = Vector3::new(cb, 0.0, 0.0) - up_normal * sb;
                let normal = Vector3::new(sb, 0.0, 0.0) + up_normal * cb;
                let quarter = 0.25 * strip.chord;
                let point = hinge + spar * strip.span - chord * quarter;
                // d(spar)/dt = -gamma' up_normal; d(chord)/dt = -beta' normal - gamma' sin(beta) spar.
                let own = -up_normal * (gamma_rate * strip.span)
                    + (normal * beta_rate + spar * (gamma_rate * sb)) * quarter;
                visit(strip.area, point, own, chord, normal);
            }
        }
    }

    /// The force on a plate of `half_rho_area` (1/2 rho A) moving at `v`, its chord
    /// direction `chord` (toward the leading edge) and normal `normal` (toward the legs).
    fn plate_force(
        &self,
        half_rho_area: f64,
        v: &Vector3<f64>,
        chord: &Vector3<f64>,
        normal: &Vector3<f64>,
    ) -> Vector3<f64> {
        let (vc, vn) = (v.dot(chord), v.dot(normal));
        let speed = vc.hypot(vn);
        if speed == 0.0 {
            return Vector3::zeros();
        }
        let (cl, cd) = self.coefficients.at(vn.atan2(vc));
        // Lift across the flow (up for a positive angle), drag along the air's motion.
        let k = half_rho_area * speed;
        chord * (k * (cl * vn - cd * vc)) - normal * (k * (cl * vc + cd * vn))
    }

    /// The state's rate of change at `t`, and the loads that make it.
    fn derivative(&self, t: f64, state: &FlightState) -> ([f64; 13], Loads) {
        let loads = self.loads(t, &state.velocity, &state.rate);
        let (v, w) = (state.velocity, state.rate);
        let gravity = state.attitude.inverse() * Vector3::new(0.0, 0.0, self.gravity_on());
        let dv = loads.force() / self.airframe.mass + gravity - w.cross(&v);
        let inertia = &self.airframe.inertia;
        let dw = self.inverse_inertia * (loads.moment() - w.cross(&(inertia * w)));
        let dp = state.attitude * v;
        let q = state.attitude.quaternion();
        let dq = q * Quaternion::from_imag(w) * 0.5;
        let mut d = [0.0; 13];
        for i in 0..3 {
            d[i] = dp[i];
            d[3 + i] = dv[i];
            d[10 + i] = dw[i];
        }
        d[6] = dq.w;
        d[7] = dq.i;
        d[8] = dq.j;
        d[9] = dq.k;
        (d, loads)
    }

    fn gravity_on(&self) -> f64 {
        if self.switches.gravity {
            self.gravity
        } else {
            0.0
        }
    }

    /// Time between recorded samples, s.
    pub fn sample_interval(&self) -> f64 {
        if self.beat.frequency > 0.0 {
            (1.0 / (SAMPLES_PER_BEAT * self.beat.frequency)).min(MAX_SAMPLE_INTERVAL)
        } else {
            MAX_SAMPLE_INTERVAL
        }
    }

    /// Fly from `start` for `duration` seconds at relative tolerance `rtol`, recording a
    /// sample every [`Ornithopter::sample_interval`]; the run ends early where the centre
    /// of mass reaches the ground (the contact located on the integrated path).
    pub fn fly(
        &self,
        start: FlightState,
        duration: f64,
        rtol: f64,
    ) -> Result<FlightRun, FlightError> {
        let dt = self.sample_interval();
        if !(duration > 0.0 && duration.is_finite()) {
            return Err(FlightError::Invalid(format!(
                "the duration must be positive, got {duration}"
            )));
        }
        let count = (duration / dt).ceil();
        if count > MAX_FLIGHT_SAMPLES as f64 {
            return Err(FlightError::Invalid(format!(
                "{count} samples of {dt} s, more than the {MAX_FLIGHT_SAMPLES} a run may record"
            )));
        }
        let count = count as usize;
        let atol = rtol * 1e-3;
        let mut samples = Vec::with_capacity(count + 1);
        samples.push(self.sample(0.0, &start));
        let mut y = start.to_vector();
        let mut ground_contact = None;
        for k in 1..=count {
            let (from, to) = (dt * (k - 1) as f64, (dt * k as f64).min(duration));
            let system = FlightSystem { bird: self };
            let next = advance(system, from, to, y, rtol, atol).map_err(|message| {
                FlightError::Integration {
                    time: from,
                    message,
                }
            })?;
            let mut state = FlightState::from_vector(&next);
            // Back onto the unit sphere (the integrated quaternion drifts by the tolerance).
            state.attitude = UnitQuaternion::new_normalize(*state.attitude.quaternion());
            y = state.to_vector();
            let sample = self.sample(to, &state);
            let landed = sample.altitude <= 0.0;
            samples.push(sample);
            if landed {
                ground_contact = Some(self.contact(&samples, from, to, rtol)?);
                break;
            }
        }
        Ok(FlightRun {
            samples,
            ground_contact,
            final_state: FlightState::from_vector(&y),
        })
    }

    /// Time of ground contact between the last two samples, by bisection on the integrated
    /// altitude (to 1e-6 s).
    fn contact(
        &self,
        samples: &[FlightSample],
        from: f64,
        to: f64,
        rtol: f64,
    ) -> Result<f64, FlightError> {
        let before = &samples[samples.len() - 2];
        let y0 = before.state.to_vector();
        let (mut lo, mut hi) = (from, to);
        while hi - lo > 1e-6 {
            let mid = 0.5 * (lo + hi);
            let y = advance(
                FlightSystem { bird: self },
                from,
                mid,
                y0,
                rtol,
                rtol * 1e-3,
            )
            .map_err(|message| FlightError::Integration {
                time: from,
                message,
            })?;
            if -y[2] > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    fn sample(&self, t: f64, state: &FlightState) -> FlightSample {
        let (roll, pitch, yaw) = state.attitude.euler_angles();
        let v = state.velocity;
        let earth = state.earth_velocity();
        let horizontal = earth.x.hypot(earth.y);
        let [flap, _, tip_pitch, _] = self.beat.angles(t);
        let loads = self.loads(t, &state.velocity, &state.rate);
        FlightSample {
            time: t,
            distance: state.position.x,
            lateral: state.position.y,
            altitude: state.altitude(),
            speed: v.norm(),
            climb_rate: -earth.z,
            path_angle: (-earth.z).atan2(horizontal),
            alpha: v.z.atan2(v.x),
            sideslip: if v.norm() > 0.0 {
                (v.y / v.norm()).asin()
            } else {
                0.0
            },
            roll,
            pitch,
            yaw,
            upside_down: state.attitude.to_rotation_matrix()[(2, 2)] < 0.0,
            flap,
            tip_pitch,
            loads,
            state: *state,
        }
    }
}

/// The tail frame's axes in body axes (columns x, y, z): the body turned by `-elevation`
/// about y (a positive elevation raises the trailing edge), then by `roll` about the turned
/// x (seed 003 section 7.2.2).
fn tail_axes(elevation: f64, roll: f64) -> Matrix3<f64> {
    // Positive elevation raises the trailing edge: the body turned by -elevation about y.
    let (se, ce) = (-elevation).sin_cos();
    let (sr, cr) = roll.sin_cos();
    let r_e = Matrix3::new(ce, 0.0, -se, 0.0, 1.0, 0.0, se, 0.0, ce);
    let r_r = Matrix3::new(1.0, 0.0, 0.0, 0.0, cr, sr, 0.0, -sr, cr);
    // Body components of the tail's axes: the rows of R = R_r R_e, i.e. the columns of R^T.
    (r_r * r_e).transpose()
}

struct FlightSystem<'a> {
    bird: &'a Ornithopter,
}

impl System<f64, SVector<f64, 13>> for FlightSystem<'_> {
    fn system(&self, t: f64, y: &SVector<f64, 13>, dy: &mut SVector<f64, 13>) {
        let state = FlightState {
            position: Vector3::new(y[0], y[1], y[2]),
            velocity: Vector3::new(y[3], y[4], y[5]),
            attitude: UnitQuaternion::new_unchecked(Quaternion::new(y[6], y[7], y[8], y[9])),
            rate: Vector3::new(y[10], y[11], y[12]),
        };
        let (d, _) = self.bird.derivative(t, &state);
        for (slot, value) in dy.iter_mut().zip(d) {
            *slot = value;
        }
        // Hold |q| at 1 against the integration's drift (zero on the exact solution).
        let drift = 1.0 - (y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9]);
        for i in 6..10 {
            dy[i] += drift * y[i];
        }
    }
}

/// One recorded instant of a flight.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightSample {
    /// s.
    pub time: f64,
    /// Distance flown north (the launch direction), m.
    pub distance: f64,
    /// Drift east, m.
    pub lateral: f64,
    /// m.
    pub altitude: f64,
    /// Airspeed (the air is still), m/s.
    pub speed: f64,
    /// m/s, positive up.
    pub climb_rate: f64,
    /// Flight-path angle above the horizon, rad.
    pub path_angle: f64,
    /// Body angle of attack `atan2(w, u)`, rad.
    pub alpha: f64,
    /// Sideslip `asin(v / |V|)`, rad.
    pub sideslip: f64,
    /// 3-2-1 Euler angles, rad.
    pub roll: f64,
    /// rad.
    pub pitch: f64,
    /// rad.
    pub yaw: f64,
    /// The body's z axis points up (flipped over).
    pub upside_down: bool,
    /// The spar's flap, rad.
    pub flap: f64,
    /// The tip's pitch, rad.
    pub tip_pitch: f64,
    /// The aerodynamic loads at this instant.
    pub loads: Loads,
    /// The body's state.
    pub state: FlightState,
}

/// A flight: its samples, where it met the ground, and its last state.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightRun {
    /// Recorded samples, the start first.
    pub samples: Vec<FlightSample>,
    /// Time the centre of mass reached the ground, s.
    pub ground_contact: Option<f64>,
    /// The state at the last sample.
    pub final_state: FlightState,
}

impl Ornithopter {
    /// The loads averaged over one wingbeat (`samples` equal steps of the period) on a body
    /// moving steadily at `velocity` and turning at `rate`, the start mask left out (the
    /// trapezoid rule on a periodic function: spectrally accurate). Without a beat, the loads
    /// at phase 0.
    pub fn mean_loads(
        &self,
        velocity: &Vector3<f64>,
        rate: &Vector3<f64>,
        samples: usize,
    ) -> Loads {
        let mut unmasked = self.clone();
        unmasked.beat.mask_rate = 0.0;
        if self.beat.frequency == 0.0 {
            return unmasked.loads(0.0, velocity, rate);
        }
        let period = 1.0 / self.beat.frequency;
        let n = samples.max(1);
        let mut mean = Loads::default();
        for k in 0..n {
            let l = unmasked.loads(period * k as f64 / n as f64, velocity, rate);
            mean.add_scaled(&l, 1.0 / n as f64);
        }
        mean
    }
}
