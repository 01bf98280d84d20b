//! Passive unfolding of a hand wing (seed 002): an arm wing flapped by a prescribed motion,
//! and a hand wing on a wrist pin whose axis is the arm's normal, free to sweep until it meets
//! a stop. The fold is what the equation of motion gives.
//!
//! **Frames.** Body axes X forward (the flap axis), Y outboard, Z up. The arm turns about X by
//! the flap angle `phi` (positive up); its axes are `e_f = X`, the span `e_s = cos phi Y +
//! sin phi Z` and the normal `e_n = -sin phi Y + cos phi Z`. The wrist sits `L_a` out along
//! `e_s`. The hand's leading edge points along `h1 = cos theta e_s - sin theta e_f`, its chord
//! forward along `h2 = sin theta e_s + cos theta e_f`; `theta` is the fold angle, 0 fully
//! unfolded and 90 degrees folded back along the body.
//!
//! **Kinetic energy.** A point of the hand at `u` along the leading edge from the wrist and
//! `v` along the chord (forward; the membrane lies at `v < 0`) moves at
//! `phi' rho e_n + theta' (v h1 - u h2)` with `rho = L_a + u cos theta + v sin theta` its
//! distance from the flap axis. The two parts are orthogonal, so
//!
//! ```text
//! T = 1/2 phi'^2 F(theta) + 1/2 J theta'^2,   F = integral of rho^2 dm,   J = integral of (u^2 + v^2) dm
//! F(theta) = m L_a^2 + 2 L_a (S_u cos theta + S_v sin theta) + J_uu cos^2 theta
//!            + J_uv sin 2 theta + J_vv sin^2 theta
//! ```
//!
//! with the hand's mass moments about the wrist (`S_u = integral of u dm`, `J_uv = integral
//! of u v dm`, ...). There is no `theta' phi'` term, so the flap's angular acceleration does
//! not drive the fold. Lagrange's equation with the potential of gravity and the generalised
//! forces of the air, the stop and the wrist gives
//!
//! ```text
//! J theta'' = 1/2 phi'^2 F'(theta)                                   flapping (centrifugal)
//!           - S_u (sin theta g_s + cos theta g_f) + S_v (cos theta g_s - sin theta g_f)   gravity
//!           + sum over hand strips of (-u F_h2)                      aerodynamic
//!           + M_stop(theta, theta')                                   contact
//!           - k_w (theta - theta_stop) - c_w theta'                   wrist spring and damper
//! F'(theta) = 2 L_a (S_v cos theta - S_u sin theta) + (J_vv - J_uu) sin 2 theta + 2 J_uv cos 2 theta
//! ```
//!
//! where `g_s = -g cos(beta) sin(phi)` and `g_f = -g sin(beta)` are gravity along the arm and
//! along the body for a body pitched nose-up by `beta`. With the hand's mass on its leading
//! edge line (`S_v = J_uv = 0`), its centre at mid-length (`S_u = m L_h / 2`) and `J`, `J_uu`,
//! `J_vv` taken about the wrist, this is seed 002's eq. (3) term for term; the membrane behind
//! the leading edge adds the `S_v` and `J_uv` terms, which eq. (3) lacks, and the body pitch
//! adds `g_f`.
//!
//! **Air.** Each strip of the hand (and of the arm, for the wing's force) sees the flow
//! opposite its velocity in the plane across its leading edge: along the chord line
//! `-V . h2 = theta' u` and across the wing plane `-phi' rho`. The chord is twisted about the
//! leading edge by `psi = psi_0 phi' / max |phi'|` (driven out of phase with the flap, so that
//! the leading edge leads in both half-strokes). The coefficient model gives C_L and C_D at
//! the flow's angle from the chord, extended to the whole circle as
//! [`crate::aero::coefficients`] does (lift odd, drag even in the angle); drag acts along the
//! flow, lift across it. Only the force along `h2` has a moment about the wrist. A fit that
//! does not vanish at 90 degrees (Dickinson's lift is 0.10 there, a residual of the fit: a
//! plate across the flow has no lift by symmetry) makes the whole-circle extension jump at 90
//! degrees, and the untwisted hand's flow crosses 90 degrees with every change of sign of the
//! fold rate: the jump would push the hand along its own chordwise motion, a negative damper.
//! So the lift is tapered linearly to zero over the last [`LIFT_TAPER`] (5 degrees) before
//! the flow is across the chord: the force is continuous there, and within about 3 degrees
//! of it the chordwise force damps the fold. Further off the normal the fits themselves lean
//! the resultant ahead of the chord's normal (Dickinson's `C_D cos a - C_L sin a` is negative
//! from about 35 to 87 degrees off the chord, by about 0.1 against a `C_D` of 3), so while
//! the hand sweeps fast the air pushes it along its own chordwise motion: a residual of the
//! fits, which the report states with the air's share.
//!
//! **Contact.** The stop at `theta_stop` (and the folded stop at the release angle) is a
//! spring and damper acting only while the hand is past it (Kelvin-Voigt, as in Gilardi and
//! Sharf's survey). Each contact is a regime of its own: the integration is split at every
//! entry and exit, located as a root of `theta - theta_stop`, so the integrator never steps
//! across a kink. The time the fold first comes within one degree of the stop is located the
//! same way.
//!
//! Integration: ode_solvers' Dopri5 (through `dynamics::ode`, relative tolerance 1e-6), one
//! call per regime, stopped by its `solout` at the first accepted step that crosses the
//! regime's boundary. The output samples, [`SAMPLES_PER_BEAT`] per wingbeat, are read between
//! accepted steps on the quintic Hermite interpolant of fold angle, rate and acceleration;
//! [`UnfoldingRun::steps`] keeps the steps themselves.

use super::ode::advance;
use super::STANDARD_GRAVITY;
use crate::aero::coefficients::CoefficientModel;
use ode_solvers::{SVector, System};
use std::f64::consts::{FRAC_PI_2, TAU};
use std::sync::Arc;

/// Output samples per wingbeat (the integration is restarted at each).
pub const SAMPLES_PER_BEAT: usize = 64;

/// Most wingbeats one run may simulate.
pub const MAX_WINGBEATS: f64 = 50.0;

/// Most strips along the hand or the arm.
pub const MAX_STRIPS: usize = 200;

/// Most regime changes (contact entries and exits) one run may take before it is called
/// chattering.
pub const MAX_EVENTS: usize = 2_000;

/// The fold angle counts as unfolded within this of the stop, rad (one degree).
pub const UNFOLDED_WITHIN: f64 = std::f64::consts::PI / 180.0;

/// Half-width of the band below 90 degrees of flow angle over which a strip's lift is tapered
/// to zero, rad (5 degrees), and its sine.
pub const LIFT_TAPER: f64 = 5.0 * std::f64::consts::PI / 180.0;
const LIFT_TAPER_SIN: f64 = 0.087_155_742_747_658_17;

/// Relative tolerance of the integrator.
const RTOL: f64 = 1e-6;
/// Absolute tolerance of the integrator (rad, rad/s).
const ATOL: f64 = 1e-8;

/// Mass moments of a flat hand wing about its wrist, in its own axes: `u` along the leading
/// edge from the wrist, `v` along the chord, positive forward (kg, kg m, kg m²).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MassMoments {
    /// m.
    pub mass: f64,
    /// Integral of u dm.
    pub first_u: f64,
    /// Integral of v dm.
    pub first_v: f64,
    /// Integral of u² dm.
    pub second_uu: f64,
    /// Integral of v² dm.
    pub second_vv: f64,
    /// Integral of u v dm.
    pub second_uv: f64,
}

impl MassMoments {
    /// A uniform rod of `mass` along the leading edge, from the wrist to `length`.
    pub fn leading_edge(mass: f64, length: f64) -> Self {
        MassMoments {
            mass,
            first_u: mass * length / 2.0,
            second_uu: mass * length * length / 3.0,
            ..Self::default()
        }
    }

    /// A uniform rectangle of `mass`, `length` along the span and `chord` behind the leading
    /// edge.
    pub fn membrane(mass: f64, length: f64, chord: f64) -> Self {
        MassMoments {
            mass,
            first_u: mass * length / 2.0,
            first_v: -mass * chord / 2.0,
            second_uu: mass * length * length / 3.0,
            second_vv: mass * chord * chord / 3.0,
            second_uv: -mass * length * chord / 4.0,
        }
    }

    /// A uniform chordwise rod of `mass` at `station` along the span, `chord` long behind the
    /// leading edge.
    pub fn spar(mass: f64, station: f64, chord: f64) -> Self {
        MassMoments {
            mass,
            first_u: mass * station,
            first_v: -mass * chord / 2.0,
            second_uu: mass * station * station,
            second_vv: mass * chord * chord / 3.0,
            second_uv: -mass * station * chord / 2.0,
        }
    }

    /// Both bodies together.
    pub fn plus(self, other: Self) -> Self {
        MassMoments {
            mass: self.mass + other.mass,
            first_u: self.first_u + other.first_u,
            first_v: self.first_v + other.first_v,
            second_uu: self.second_uu + other.second_uu,
            second_vv: self.second_vv + other.second_vv,
            second_uv: self.second_uv + other.second_uv,
        }
    }

    /// The moments seed 002's eq. (3) assumes for a hand of this mass, second moments and
    /// `length`: all mass on the leading-edge line (no chordwise moment, no product) with its
    /// centre at mid-length.
    pub fn as_seed_eq3(self, length: f64) -> Self {
        MassMoments {
            first_u: self.mass * length / 2.0,
            first_v: 0.0,
            second_uv: 0.0,
            ..self
        }
    }

    /// Moment of inertia about the wrist axis, kg m².
    pub fn polar(&self) -> f64 {
        self.second_uu + self.second_vv
    }

    /// `F'(theta)` alone, from the fold angle's sine `s` and cosine `c` (the equation of
    /// motion's centrifugal term).
    #[inline]
    pub fn reach_slope(&self, arm: f64, s: f64, c: f64) -> f64 {
        2.0 * arm * (self.first_v * c - self.first_u * s)
            + (self.second_vv - self.second_uu) * 2.0 * s * c
            + 2.0 * self.second_uv * (c * c - s * s)
    }

    /// `F(theta)`, the integral of the squared distance from the flap axis, with its first and
    /// second derivatives in the fold angle, for an arm of length `arm`.
    pub fn reach(&self, arm: f64, theta: f64) -> [f64; 3] {
        let (s, c) = theta.sin_cos();
        let (s2, c2) = (2.0 * s * c, c * c - s * s);
        let m = self;
        let value = m.mass * arm * arm
            + 2.0 * arm * (m.first_u * c + m.first_v * s)
            + m.second_uu * c * c
            + m.second_uv * s2
            + m.second_vv * s * s;
        let slope = 2.0 * arm * (m.first_v * c - m.first_u * s)
            + (m.second_vv - m.second_uu) * s2
            + 2.0 * m.second_uv * c2;
        let curvature = -2.0 * arm * (m.first_v * s + m.first_u * c)
            + 2.0 * (m.second_vv - m.second_uu) * c2
            - 4.0 * m.second_uv * s2;
        [value, slope, curvature]
    }
}

/// One period of a flap angle tabulated at equal phases with its first and second
/// derivatives per radian of phase (a linkage's flap), read between samples on the quintic
/// Hermite interpolant of value, slope and curvature.
#[derive(Debug, Clone, PartialEq)]
pub struct FlapTable {
    value: Vec<f64>,
    slope: Vec<f64>,
    curvature: Vec<f64>,
}

impl FlapTable {
    /// The table of `samples` (value, slope, curvature) at phases `2 pi k / n`; `None` for
    /// fewer than 8 samples or a number that is not finite.
    pub fn new(samples: &[[f64; 3]]) -> Option<Self> {
        if samples.len() < 8 || samples.iter().flatten().any(|x| !x.is_finite()) {
            return None;
        }
        Some(FlapTable {
            value: samples.iter().map(|s| s[0]).collect(),
            slope: samples.iter().map(|s| s[1]).collect(),
            curvature: samples.iter().map(|s| s[2]).collect(),
        })
    }

    /// (value, slope, curvature) at `phase` (rad, any value).
    pub fn at(&self, phase: f64) -> [f64; 3] {
        let n = self.value.len();
        let h = TAU / n as f64;
        let x = phase.rem_euclid(TAU) / h;
        let k = (x.floor() as usize).min(n - 1);
        let s = x - k as f64;
        let j = (k + 1) % n;
        let a = quintic_coefficients(
            [self.value[k], h * self.slope[k], h * h * self.curvature[k]],
            [self.value[j], h * self.slope[j], h * h * self.curvature[j]],
        );
        let value = a[0] + s * (a[1] + s * (a[2] + s * (a[3] + s * (a[4] + s * a[5]))));
        let slope = a[1] + s * (2.0 * a[2] + s * (3.0 * a[3] + s * (4.0 * a[4] + s * 5.0 * a[5])));
        let curvature = 2.0 * a[2] + s * (6.0 * a[3] + s * (12.0 * a[4] + s * 20.0 * a[5]));
        [value, slope / h, curvature / (h * h)]
    }

    /// The phase of the highest sample, refined on the interpolant (the start of the
    /// downstroke).
    fn top(&self) -> f64 {
        self.extreme(1.0)
    }

    /// The lowest and highest flap angle, refined on the interpolant, rad.
    pub fn range(&self) -> (f64, f64) {
        (
            self.at(self.extreme(-1.0))[0],
            self.at(self.extreme(1.0))[0],
        )
    }

    /// The phase of the highest (`sign` 1) or lowest (-1) sample, refined by Newton steps on
    /// the interpolant's slope.
    fn extreme(&self, sign: f64) -> f64 {
        let n = self.value.len();
        let k = (0..n)
            .max_by(|&a, &b| (sign * self.value[a]).total_cmp(&(sign * self.value[b])))
            .unwrap_or(0);
        let h = TAU / n as f64;
        let mut phase = h * k as f64;
        for _ in 0..12 {
            let [_, slope, curvature] = self.at(phase);
            if sign * curvature >= 0.0 {
                break;
            }
            phase -= (slope / curvature).clamp(-h, h);
        }
        phase
    }

    /// Largest |slope| over the samples.
    fn peak_slope(&self) -> f64 {
        self.slope.iter().fold(0.0, |m, s| m.max(s.abs()))
    }

    /// Mean of the squared slope over the samples (the trapezoid rule, exact to the
    /// sampling for a periodic signal).
    fn mean_square_slope(&self) -> f64 {
        self.slope.iter().map(|s| s * s).sum::<f64>() / self.slope.len() as f64
    }
}

/// How the arm flaps.
#[derive(Debug, Clone, PartialEq)]
pub enum FlapLaw {
    /// `phi = offset + amplitude sin(omega t)` (seed 002 eq. 4 with the measured offset).
    Sinusoid {
        /// rad.
        amplitude: f64,
        /// rad.
        offset: f64,
    },
    /// `phi = rate t`: the arm spinning steadily (the closed-form checks).
    ConstantRate(f64),
    /// A linkage's flap, one period tabulated against phase.
    Table(Arc<FlapTable>),
}

impl FlapLaw {
    /// (phi, phi', phi'') at time `t` for flapping at `omega` rad/s.
    pub(crate) fn at(&self, omega: f64, t: f64) -> [f64; 3] {
        match self {
            FlapLaw::Sinusoid { amplitude, offset } => {
                let (s, c) = (omega * t).sin_cos();
                [
                    offset + amplitude * s,
                    amplitude * omega * c,
                    -amplitude * omega * omega * s,
                ]
            }
            FlapLaw::ConstantRate(rate) => [rate * t, *rate, 0.0],
            FlapLaw::Table(table) => {
                let [v, d, c] = table.at(omega * t);
                [v, d * omega, c * omega * omega]
            }
        }
    }

    /// The lowest and highest flap angle (rad); none for a flap that turns on and on.
    pub fn range(&self) -> Option<(f64, f64)> {
        match self {
            FlapLaw::Sinusoid { amplitude, offset } => {
                let a = amplitude.abs();
                Some((offset - a, offset + a))
            }
            FlapLaw::ConstantRate(_) => None,
            FlapLaw::Table(table) => Some(table.range()),
        }
    }

    /// The phase (rad) of the top of the stroke, where the downstroke starts.
    fn top_phase(&self) -> f64 {
        match self {
            FlapLaw::Sinusoid { .. } | FlapLaw::ConstantRate(_) => FRAC_PI_2,
            FlapLaw::Table(table) => table.top(),
        }
    }

    /// Largest |phi'| over a cycle, rad/s.
    fn peak_rate(&self, omega: f64) -> f64 {
        match self {
            FlapLaw::Sinusoid { amplitude, .. } => amplitude.abs() * omega,
            FlapLaw::ConstantRate(rate) => rate.abs(),
            FlapLaw::Table(table) => table.peak_slope() * omega,
        }
    }

    /// Cycle mean of phi'^2, rad²/s².
    pub fn mean_square_rate(&self, omega: f64) -> f64 {
        match self {
            FlapLaw::Sinusoid { amplitude, .. } => 0.5 * (amplitude * omega).powi(2),
            FlapLaw::ConstantRate(rate) => rate * rate,
            FlapLaw::Table(table) => table.mean_square_slope() * omega * omega,
        }
    }
}

/// Which mass moments the fold equation uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Inertia {
    /// The moments of the mass model as derived (membrane and spars behind the leading edge).
    Derived,
    /// Seed 002's eq. (3): the mass on the leading-edge line, centred at mid-length.
    SeedEq3,
}

/// A flapped arm with a passive hand wing, SI throughout.
#[derive(Debug, Clone, PartialEq)]
pub struct UnfoldingWing {
    /// Flap axis to wrist, m.
    pub arm_length: f64,
    /// Wrist to hand tip, m.
    pub hand_length: f64,
    /// Chord of arm and hand, m.
    pub chord: f64,
    /// The hand's mass moments about the wrist (as derived).
    pub hand: MassMoments,
    /// Which moments the fold equation uses.
    pub inertia: Inertia,
    /// How the arm flaps.
    pub flap: FlapLaw,
    /// Flapping frequency, Hz.
    pub frequency_hz: f64,
    /// Twist amplitude of the hand about its leading edge, rad.
    pub twist_amplitude: f64,
    /// Fold angle of the unfolded stop, rad.
    pub stop: f64,
    /// Fold angle at release, which is also the folded stop, rad.
    pub folded: f64,
    /// Stiffness of either stop, N m/rad.
    pub contact_stiffness: f64,
    /// Damping of either stop, N m s/rad.
    pub contact_damping: f64,
    /// A wrist spring pulling toward the unfolded stop, N m/rad (0: none).
    pub wrist_stiffness: f64,
    /// Viscous damping in the wrist, N m s/rad.
    pub wrist_damping: f64,
    /// Release phase, in wingbeats after the top of the stroke.
    pub release_phase: f64,
    /// Wingbeats simulated after release.
    pub wingbeats: f64,
    /// Nose-up pitch of the body, rad.
    pub body_pitch: f64,
    /// Gravitational acceleration, m/s² (0 switches gravity off).
    pub gravity: f64,
    /// Air density, kg/m³.
    pub air_density: f64,
    /// Factor on every aerodynamic force (0 switches the air off).
    pub aero_scale: f64,
    /// Lift and drag coefficients.
    pub coefficients: CoefficientModel,
    /// Strips along the hand.
    pub hand_strips: usize,
    /// Strips along the arm.
    pub arm_strips: usize,
}

/// Which side of a stop the hand is on during one piece of the integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Regime {
    Free,
    AtStop,
    AtFold,
}

/// The fold acceleration split by cause, rad/s².
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FoldTerms {
    /// From the flapping (centrifugal).
    pub flapping: f64,
    /// From gravity.
    pub gravity: f64,
    /// From the air on the hand.
    pub aero: f64,
    /// From the stops.
    pub contact: f64,
    /// From the wrist spring and damper.
    pub wrist: f64,
}

impl FoldTerms {
    /// Their sum.
    pub fn total(&self) -> f64 {
        self.flapping + self.gravity + self.aero + self.contact + self.wrist
    }
}

/// One output sample of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnfoldingSample {
    /// Time since release, s.
    pub time: f64,
    /// Flap angle, rad.
    pub flap: f64,
    /// Flap rate, rad/s.
    pub flap_rate: f64,
    /// Hand twist, rad.
    pub twist: f64,
    /// Fold angle, rad.
    pub fold: f64,
    /// Fold rate, rad/s.
    pub fold_rate: f64,
    /// The fold acceleration by cause.
    pub terms: FoldTerms,
    /// Aerodynamic force of the whole wing (arm and hand) along the body axis X, N (the hover
    /// lift of a body held upright).
    pub axial_force: f64,
}

/// A located crossing of a stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impact {
    /// Time since release, s.
    pub time: f64,
    /// Fold rate at contact, rad/s.
    pub fold_rate: f64,
    /// The unfolded stop (else the folded one).
    pub unfolded_stop: bool,
}

/// A simulated unfolding.
#[derive(Debug, Clone, PartialEq)]
pub struct UnfoldingRun {
    /// Flapping frequency, Hz.
    pub frequency_hz: f64,
    /// The stop, rad.
    pub stop: f64,
    /// Every output sample, release first (read between the integrator's steps on their
    /// quintic Hermite interpolant).
    pub samples: Vec<UnfoldingSample>,
    /// Every step the integrator took and every located event: (time since release, fold,
    /// fold rate), the states themselves.
    pub steps: Vec<(f64, f64, f64)>,
    /// Every entry into a stop.
    pub impacts: Vec<Impact>,
    /// Time from release until the fold first comes within one degree of the stop, s.
    pub unfold_time: Option<f64>,
    /// Deepest excursion past either stop, rad.
    pub max_penetration: f64,
    /// Regime changes taken.
    pub events: usize,
}

impl UnfoldingRun {
    /// The wingbeats from release to unfolded.
    pub fn unfold_wingbeats(&self) -> Option<f64> {
        self.unfold_time.map(|t| t * self.frequency_hz)
    }

    /// Smallest and largest fold angle over the last simulated wingbeat once the hand has
    /// been unfolded for at least a wingbeat before it, rad (`None` when it has not).
    pub fn steady_fold_range(&self) -> Option<(f64, f64)> {
        let end = self.samples.last().map_or(0.0, |s| s.time);
        let unfolded = self.unfold_time?;
        (unfolded + 2.0 / self.frequency_hz <= end + 1e-12).then(|| self.last_beat_fold_range())
    }

    /// Smallest and largest fold angle over the last simulated wingbeat, rad.
    pub fn last_beat_fold_range(&self) -> (f64, f64) {
        let end = self.samples.last().map_or(0.0, |s| s.time);
        let from = end - 1.0 / self.frequency_hz - 1e-12;
        self.samples
            .iter()
            .filter(|s| s.time >= from)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s.fold), hi.max(s.fold))
            })
    }

    /// Mean of the axial force over the last simulated wingbeat, N (trapezoid rule).
    pub fn last_beat_mean_axial_force(&self) -> f64 {
        let end = self.samples.last().map_or(0.0, |s| s.time);
        let from = end - 1.0 / self.frequency_hz - 1e-12;
        let beat: Vec<_> = self.samples.iter().filter(|s| s.time >= from).collect();
        trapezoid_mean(&beat, |s| s.axial_force)
    }

    /// Mean of each fold-acceleration term from release to unfolded (or over the whole run
    /// when it never unfolds), rad/s².
    pub fn mean_terms_while_unfolding(&self) -> FoldTerms {
        let end = self
            .unfold_time
            .unwrap_or_else(|| self.samples.last().map_or(0.0, |s| s.time));
        let part: Vec<_> = self.samples.iter().filter(|s| s.time <= end).collect();
        FoldTerms {
            flapping: trapezoid_mean(&part, |s| s.terms.flapping),
            gravity: trapezoid_mean(&part, |s| s.terms.gravity),
            aero: trapezoid_mean(&part, |s| s.terms.aero),
            contact: trapezoid_mean(&part, |s| s.terms.contact),
            wrist: trapezoid_mean(&part, |s| s.terms.wrist),
        }
    }

    /// Largest |fold rate| before unfolding (or over the run), rad/s.
    pub fn peak_unfold_rate(&self) -> f64 {
        let end = self.unfold_time.unwrap_or(f64::INFINITY);
        self.samples
            .iter()
            .filter(|s| s.time <= end)
            .fold(0.0, |m, s| m.max(s.fold_rate.abs()))
    }
}

fn trapezoid_mean(samples: &[&UnfoldingSample], value: impl Fn(&UnfoldingSample) -> f64) -> f64 {
    if samples.len() < 2 {
        return samples.first().map_or(0.0, |s| value(s));
    }
    let mut area = 0.0;
    for pair in samples.windows(2) {
        area += 0.5 * (value(pair[0]) + value(pair[1])) * (pair[1].time - pair[0].time);
    }
    let span = samples[samples.len() - 1].time - samples[0].time;
    if span > 0.0 {
        area / span
    } else {
        value(samples[0])
    }
}

/// Why a run failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum UnfoldingError {
    /// The integrator gave up.
    #[error(
        "the fold could not be integrated ({0}): the stops, dampers or air are too stiff for \
         so light a hand; lower contact_stiffness_nm_per_rad, the dampers or \
         air_density_kg_m3, or make the hand heavier"
    )]
    Integration(String),
    /// The hand kept crossing a stop.
    #[error("the hand crossed a stop more than {MAX_EVENTS} times (chattering)")]
    Chattering,
    /// A number went non-finite.
    #[error("the fold angle left the finite numbers at {0:.4} s after release")]
    Diverged(f64),
}

/// Accepted steps as the integrator reports them: (time, state, its rate).
type Steps = Vec<(f64, SVector<f64, 2>, SVector<f64, 2>)>;

/// An accepted step of the integration.
#[derive(Debug, Clone, Copy)]
struct TrailPoint {
    time: f64,
    /// (theta, theta').
    state: SVector<f64, 2>,
    /// (theta', theta'').
    rate: SVector<f64, 2>,
    regime: Regime,
}

/// The fold equation with a watch on its accepted steps: each is kept, and the integration
/// stops at the first that crosses one of `levels` (level, whether crossed going down).
struct Watched<'a> {
    system: FoldSystem<'a>,
    steps: &'a std::cell::RefCell<Steps>,
    /// The last accepted step's (time, theta, theta').
    previous: (f64, f64, f64),
    levels: [Option<(f64, bool)>; 2],
}

impl System<f64, SVector<f64, 2>> for Watched<'_> {
    fn system(&self, t: f64, y: &SVector<f64, 2>, dy: &mut SVector<f64, 2>) {
        self.system.system(t, y, dy);
    }

    fn solout(&mut self, t: f64, y: &SVector<f64, 2>, dy: &SVector<f64, 2>) -> bool {
        self.steps.borrow_mut().push((t, *y, *dy));
        let (t0, y0, d0) = self.previous;
        let h = t - t0;
        self.previous = (t, y[0], y[1]);
        self.levels.iter().flatten().any(|&(level, downward)| {
            let sign = if downward { 1.0 } else { -1.0 };
            let (g0, g1) = (sign * (y0 - level), sign * (y[0] - level));
            g1 < 0.0
                || hermite_minimum(g0, g1, sign * d0 * h, sign * y[1] * h)
                    .is_some_and(|(_, v)| v < 0.0)
        })
    }
}

/// The fold's equation of motion in one regime.
struct FoldSystem<'a> {
    wing: &'a UnfoldingWing,
    moments: MassMoments,
    polar: f64,
    omega: f64,
    peak_rate: f64,
    /// Sine and cosine of the body pitch.
    pitch: (f64, f64),
    regime: Regime,
}

impl System<f64, SVector<f64, 2>> for FoldSystem<'_> {
    fn system(&self, t: f64, y: &SVector<f64, 2>, dy: &mut SVector<f64, 2>) {
        dy[0] = y[1];
        dy[1] = self.terms(t, y[0], y[1]).total();
    }
}

impl FoldSystem<'_> {
    /// The same equation, by value.
    fn clone_regime(&self) -> Self {
        FoldSystem { ..*self }
    }

    /// The fold acceleration by cause at time `t` (since the flap's phase 0).
    fn terms(&self, t: f64, theta: f64, rate: f64) -> FoldTerms {
        self.terms_and_air(t, theta, rate).0
    }

    /// The same, with the air's force on the hand along the body axis X (N).
    fn terms_and_air(&self, t: f64, theta: f64, rate: f64) -> (FoldTerms, f64) {
        let w = self.wing;
        let [phi, phi_rate, _] = w.flap.at(self.omega, t);
        let m = &self.moments;
        let (s, c) = theta.sin_cos();
        let slope = m.reach_slope(w.arm_length, s, c);
        let gravity = if w.gravity != 0.0 {
            let (sb, cb) = self.pitch;
            let (g_s, g_f) = (-w.gravity * cb * phi.sin(), -w.gravity * sb);
            -m.first_u * (s * g_s + c * g_f) + m.first_v * (c * g_s - s * g_f)
        } else {
            0.0
        };
        let contact = match self.regime {
            Regime::Free => 0.0,
            // A stop pushes only while the hand is past it.
            Regime::AtStop if theta < w.stop => {
                w.contact_stiffness * (w.stop - theta) - w.contact_damping * rate
            }
            Regime::AtFold if theta > w.folded => {
                w.contact_stiffness * (w.folded - theta) - w.contact_damping * rate
            }
            _ => 0.0,
        };
        let wrist = -w.wrist_stiffness * (theta - w.stop) - w.wrist_damping * rate;
        let (aero, axial) = if w.aero_scale > 0.0 && w.air_density > 0.0 {
            w.hand_air(theta, rate, phi_rate, self.peak_rate)
        } else {
            (0.0, 0.0)
        };
        let j = self.polar;
        let terms = FoldTerms {
            flapping: 0.5 * phi_rate * phi_rate * slope / j,
            gravity: gravity / j,
            aero: aero / j,
            contact: contact / j,
            wrist: wrist / j,
        };
        (terms, axial)
    }
}

impl UnfoldingWing {
    /// A wing of `arm` and `hand` lengths and `chord` (m), its hand of `moments`, flapped by
    /// `flap` at `frequency_hz`, with the seed's stops (7 and 90 deg) held by nothing (zero
    /// contact stiffness and damping), and no gravity, air, twist, wrist spring or damper:
    /// the bare centrifugal pendulum, for a caller to switch terms on.
    pub fn bare(
        (arm, hand, chord): (f64, f64, f64),
        moments: MassMoments,
        flap: FlapLaw,
        frequency_hz: f64,
    ) -> Self {
        UnfoldingWing {
            arm_length: arm,
            hand_length: hand,
            chord,
            hand: moments,
            inertia: Inertia::Derived,
            flap,
            frequency_hz,
            twist_amplitude: 0.0,
            stop: 7f64.to_radians(),
            folded: FRAC_PI_2,
            contact_stiffness: 0.0,
            contact_damping: 0.0,
            wrist_stiffness: 0.0,
            wrist_damping: 0.0,
            release_phase: 0.0,
            wingbeats: 3.0,
            body_pitch: 0.0,
            gravity: 0.0,
            air_density: 0.0,
            aero_scale: 0.0,
            coefficients: CoefficientModel::Dickinson,
            hand_strips: 10,
            arm_strips: 5,
        }
    }

    /// The work of one run in sample-evaluations, for the problem's bounds: a few hundred
    /// integrator steps per wingbeat and some fifty evaluations per ring of a stop, each an
    /// evaluation of every strip.
    pub fn work(&self) -> f64 {
        let rings = (self.contact_stiffness / self.hand.polar()).sqrt() / self.omega();
        self.wingbeats * (2000.0 + 50.0 * TAU * rings) * (self.hand_strips + self.arm_strips) as f64
    }

    /// Flap angular frequency, rad/s.
    pub fn omega(&self) -> f64 {
        TAU * self.frequency_hz
    }

    /// The moments the fold equation uses.
    pub fn moments(&self) -> MassMoments {
        match self.inertia {
            Inertia::Derived => self.hand,
            Inertia::SeedEq3 => self.hand.as_seed_eq3(self.hand_length),
        }
    }

    /// The twist at flap rate `phi_rate` for a flap whose largest rate is `peak_rate`.
    fn twist(&self, phi_rate: f64, peak_rate: f64) -> f64 {
        if peak_rate > 0.0 {
            self.twist_amplitude * phi_rate / peak_rate
        } else {
            0.0
        }
    }

    /// Force per unit span of a strip (components along the chord direction `h2` and the wing
    /// normal) for the air's velocity relative to it `(w2, wn)` and twist `psi` given by its
    /// `(sin, cos)`, N/m: drag
    /// along the flow, lift across it, `1/2 rho |w|^2 c C`.
    fn strip_force(&self, w2: f64, wn: f64, (sp, cp): (f64, f64)) -> (f64, f64) {
        let speed2 = w2 * w2 + wn * wn;
        if speed2 == 0.0 {
            return (0.0, 0.0);
        }
        let speed = speed2.sqrt();
        // The chord (trailing to leading edge) is (cos psi, sin psi), its normal
        // (-sin psi, cos psi); alpha is the flow's angle from the chord, signed, and the
        // coefficient model's extension gives lift along the flow turned a quarter turn.
        let along = w2 * cp + wn * sp;
        let across = -w2 * sp + wn * cp;
        let (cl, cd) = self.coefficients.of_components(along, across);
        // Within LIFT_TAPER of the flow across the chord, the lift is tapered linearly to
        // zero (see the module documentation).
        let cl = cl * (along.abs() / (speed * LIFT_TAPER_SIN)).min(1.0);
        let q = 0.5 * self.air_density * self.aero_scale * speed * self.chord;
        // q w-hat |w| = q' w: drag along the flow, lift along it turned.
        (q * (cd * w2 - cl * wn), q * (cd * wn + cl * w2))
    }

    /// The air on the hand: (its moment about the wrist axis, its force along the body X), at
    /// fold `theta` and rate `rate`, flap rate `phi_rate`.
    fn hand_air(&self, theta: f64, rate: f64, phi_rate: f64, peak_rate: f64) -> (f64, f64) {
        let twist = self.twist(phi_rate, peak_rate).sin_cos();
        let n = self.hand_strips;
        let du = self.hand_length / n as f64;
        let (s, c) = theta.sin_cos();
        let lever_v = -0.25 * self.chord;
        let (mut moment, mut along) = (0.0, 0.0);
        for i in 0..n {
            let u = (i as f64 + 0.5) * du;
            let rho = self.arm_length + u * c + lever_v * s;
            let (f2, _) = self.strip_force(rate * u, -phi_rate * rho, twist);
            moment -= u * f2 * du;
            along += f2 * c * du;
        }
        (moment, along)
    }

    /// The air on the arm: its force along the body X, N.
    fn arm_air(&self, phi_rate: f64) -> f64 {
        let n = self.arm_strips;
        let dr = self.arm_length / n as f64;
        (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                self.strip_force(0.0, -phi_rate * r, (0.0, 1.0)).0 * dr
            })
            .sum()
    }

    /// The first-principles estimate of the unfold time (s): the fold driven by the
    /// cycle-mean centrifugal moment `1/2 <phi'^2> F'(theta)` alone, released at rest, its
    /// time from the energy integral `1/2 J theta'^2 = 1/2 <phi'^2> (F(theta) - F(theta_0))`.
    /// `None` when that moment does not unfold the hand all the way.
    pub fn averaged_unfold_time(&self) -> Option<f64> {
        let m = self.moments();
        let j = m.polar();
        let mean_square = self.flap.mean_square_rate(self.omega());
        let target = self.stop + UNFOLDED_WITHIN;
        let span = self.folded - target;
        if span <= 0.0 || mean_square <= 0.0 {
            return None;
        }
        let f0 = m.reach(self.arm_length, self.folded)[0];
        // theta = folded - span x^2 takes away the inverse square root at release.
        let n = 400;
        let mut total = 0.0;
        for k in 0..n {
            // Midpoint rule in x on (0, 1]; the integrand 2 span x / speed is smooth there.
            let x = (k as f64 + 0.5) / n as f64;
            let theta = self.folded - span * x * x;
            let gain = m.reach(self.arm_length, theta)[0] - f0;
            if gain <= 0.0 {
                return None;
            }
            let speed = (mean_square * gain / j).sqrt();
            total += 2.0 * span * x / speed / n as f64;
        }
        Some(total)
    }

    /// The run: released at rest at the folded angle, `release_phase` wingbeats after the top
    /// of the stroke, simulated for `wingbeats`.
    pub fn simulate(&self) -> Result<UnfoldingRun, UnfoldingError> {
        let omega = self.omega();
        let moments = self.moments();
        let period = 1.0 / self.frequency_hz;
        let release = (self.flap.top_phase() / TAU + self.release_phase) * period;
        let finish = release + self.wingbeats * period;
        let mut system = FoldSystem {
            wing: self,
            moments,
            polar: moments.polar(),
            omega,
            peak_rate: self.flap.peak_rate(omega),
            pitch: self.body_pitch.sin_cos(),
            regime: Regime::Free,
        };
        let mut run = UnfoldingRun {
            frequency_hz: self.frequency_hz,
            stop: self.stop,
            samples: Vec::new(),
            steps: Vec::new(),
            impacts: Vec::new(),
            unfold_time: None,
            max_penetration: 0.0,
            events: 0,
        };
        let threshold = self.stop + UNFOLDED_WITHIN;
        // Every accepted step: (time, state, its rate, regime).
        let mut trail: Vec<TrailPoint> = Vec::new();
        let mut now = release;
        let mut y = SVector::<f64, 2>::new(self.folded, 0.0);
        let mut restarts = 0;
        loop {
            // Each piece starts in the regime its state is in (released on the folded stop,
            // the hand is pressed against it while its acceleration points into the fold).
            system.regime = self.regime_of(&system, now, y);
            let start = trail.len();
            trail.push(self.trail_point(&system, now, y));
            let steps = self.piece(&system, now, finish, y)?;
            trail.extend(steps.into_iter().map(|(t, y, dy)| TrailPoint {
                time: t,
                state: y,
                rate: dy,
                regime: system.regime,
            }));
            // The first step of the piece that crosses its regime's boundary.
            let mut switch = None;
            for k in start + 1..trail.len() {
                let (a, b) = (trail[k - 1], trail[k]);
                if !(b.state[0].is_finite() && b.state[1].is_finite()) {
                    return Err(UnfoldingError::Diverged(b.time - release));
                }
                if run.unfold_time.is_none() && system.regime == Regime::Free {
                    if let Some((t, _)) = self.crossing(&system, a, b, threshold, true)? {
                        run.unfold_time = Some(t - release);
                    }
                }
                let found = match system.regime {
                    Regime::Free => {
                        let low = self.crossing(&system, a, b, self.stop, true)?;
                        let high = self.crossing(&system, a, b, self.folded, false)?;
                        match (low, high) {
                            (Some(l), Some(h)) if h.0 < l.0 => Some((h, Regime::AtFold)),
                            (Some(l), _) => Some((l, Regime::AtStop)),
                            (None, Some(h)) => Some((h, Regime::AtFold)),
                            (None, None) => None,
                        }
                    }
                    Regime::AtStop => self
                        .crossing(&system, a, b, self.stop, false)?
                        .map(|c| (c, Regime::Free)),
                    Regime::AtFold => self
                        .crossing(&system, a, b, self.folded, true)?
                        .map(|c| (c, Regime::Free)),
                };
                if let Some(found) = found {
                    switch = Some((k, found));
                    break;
                }
                run.max_penetration = run.max_penetration.max(self.penetration(a, b));
            }
            let Some((k, ((t, y_at), regime))) = switch else {
                // A step the watch stopped at that grazes its level without crossing it: go
                // on from there.
                let last = trail[trail.len() - 1];
                if last.time < finish {
                    restarts += 1;
                    if restarts > MAX_EVENTS {
                        return Err(UnfoldingError::Chattering);
                    }
                    now = last.time;
                    y = last.state;
                    trail.pop();
                    continue;
                }
                break;
            };
            // The piece ends on the boundary; the rest of its steps are past it.
            trail.truncate(k);
            trail.push(self.trail_point(&system, t, y_at));
            run.max_penetration = run
                .max_penetration
                .max(self.penetration(trail[k - 1], trail[k]));
            run.events += 1;
            if run.events > MAX_EVENTS {
                return Err(UnfoldingError::Chattering);
            }
            if regime != Regime::Free {
                run.impacts.push(Impact {
                    time: t - release,
                    fold_rate: y_at[1],
                    unfolded_stop: regime == Regime::AtStop,
                });
            }
            system.regime = regime;
            now = t;
            y = y_at;
            // The point on the boundary starts the next piece.
            trail.pop();
            if now >= finish {
                trail.push(self.trail_point(&system, now, y));
                break;
            }
        }
        run.samples = self.resample(&mut system, &trail, release, finish);
        run.steps = trail
            .iter()
            .map(|p| (p.time - release, p.state[0], p.state[1]))
            .collect();
        Ok(run)
    }

    /// The regime of the state `y` at `t`: past a stop, or on it and moving or pressed into
    /// it, that stop's; else free.
    fn regime_of(&self, system: &FoldSystem, t: f64, y: SVector<f64, 2>) -> Regime {
        const ON: f64 = 1e-12;
        let (theta, rate) = (y[0], y[1]);
        if theta < self.stop - ON {
            return Regime::AtStop;
        }
        if theta > self.folded + ON {
            return Regime::AtFold;
        }
        let free = || {
            let mut free = system.clone_regime();
            free.regime = Regime::Free;
            free.terms(t, theta, rate).total()
        };
        if theta - self.stop <= ON && (rate < 0.0 || (rate == 0.0 && free() < 0.0)) {
            return Regime::AtStop;
        }
        if self.folded - theta <= ON && (rate > 0.0 || (rate == 0.0 && free() > 0.0)) {
            return Regime::AtFold;
        }
        Regime::Free
    }

    /// One regime's piece from `start` towards `end`: every accepted step (time, state,
    /// rate), cut short at the first step that crosses a boundary of the regime.
    fn piece(
        &self,
        system: &FoldSystem,
        start: f64,
        end: f64,
        y: SVector<f64, 2>,
    ) -> Result<Steps, UnfoldingError> {
        if end <= start {
            return Ok(Vec::new());
        }
        let steps = std::cell::RefCell::new(Vec::new());
        let watch = Watched {
            system: system.clone_regime(),
            steps: &steps,
            previous: (start, y[0], y[1]),
            levels: match system.regime {
                Regime::Free => [Some((self.stop, true)), Some((self.folded, false))],
                Regime::AtStop => [Some((self.stop, false)), None],
                Regime::AtFold => [Some((self.folded, true)), None],
            },
        };
        advance(watch, start, end, y, RTOL, ATOL).map_err(UnfoldingError::Integration)?;
        Ok(steps.into_inner())
    }

    fn trail_point(&self, system: &FoldSystem, t: f64, y: SVector<f64, 2>) -> TrailPoint {
        let mut dy = SVector::<f64, 2>::zeros();
        system.system(t, &y, &mut dy);
        TrailPoint {
            time: t,
            state: y,
            rate: dy,
            regime: system.regime,
        }
    }

    /// The deepest excursion past a stop between two accepted steps, on their cubic
    /// Hermite interpolant.
    fn penetration(&self, a: TrailPoint, b: TrailPoint) -> f64 {
        let h = b.time - a.time;
        let (y0, y1, d0, d1) = (a.state[0], b.state[0], a.state[1] * h, b.state[1] * h);
        let low = hermite_minimum(y0, y1, d0, d1).map_or(y0.min(y1), |(_, v)| v.min(y0.min(y1)));
        let high =
            hermite_maximum(y0, y1, d0, d1, 1.0).map_or(y0.max(y1), |(_, v)| v.max(y0.max(y1)));
        (self.stop - low).max(high - self.folded).max(0.0)
    }

    /// The accepted steps read at [`SAMPLES_PER_BEAT`] equal times per wingbeat, on the
    /// quintic Hermite interpolant of fold angle, rate and acceleration between steps.
    fn resample(
        &self,
        system: &mut FoldSystem,
        trail: &[TrailPoint],
        release: f64,
        finish: f64,
    ) -> Vec<UnfoldingSample> {
        let count = ((self.wingbeats * SAMPLES_PER_BEAT as f64).ceil() as usize).max(1);
        let mut samples = Vec::with_capacity(count + 1);
        let mut k = 0;
        for i in 0..=count {
            let t = release + (finish - release) * i as f64 / count as f64;
            while k + 2 < trail.len() && trail[k + 1].time <= t {
                k += 1;
            }
            let (a, b) = (trail[k], trail[(k + 1).min(trail.len() - 1)]);
            let h = b.time - a.time;
            let state = if h > 0.0 {
                let s = ((t - a.time) / h).clamp(0.0, 1.0);
                quintic(
                    [a.state[0], a.state[1] * h, a.rate[1] * h * h],
                    [b.state[0], b.state[1] * h, b.rate[1] * h * h],
                    s,
                )
                .map_or(a.state, |[v, d]| SVector::<f64, 2>::new(v, d / h))
            } else {
                a.state
            };
            system.regime = a.regime;
            samples.push(self.sample(system, t, release, state));
        }
        samples
    }

    fn advance(
        &self,
        system: &FoldSystem,
        start: f64,
        end: f64,
        y: SVector<f64, 2>,
    ) -> Result<SVector<f64, 2>, UnfoldingError> {
        if end <= start {
            return Ok(y);
        }
        let copy = system.clone_regime();
        advance(copy, start, end, y, RTOL, ATOL).map_err(UnfoldingError::Integration)
    }

    /// The first time in `(a, b]` (two accepted steps) at which the fold angle crosses
    /// `level` going down (`downward`) or up, with the state there: seen from the end points
    /// and the cubic Hermite interpolant between them (which sees a dip and return within
    /// the step), then located by the Illinois method on re-integrations from `a`.
    fn crossing(
        &self,
        system: &FoldSystem,
        a: TrailPoint,
        b: TrailPoint,
        level: f64,
        downward: bool,
    ) -> Result<Option<(f64, SVector<f64, 2>)>, UnfoldingError> {
        let (start, end, y0, y1) = (a.time, b.time, a.state, b.state);
        // g > 0 on the side the piece starts on.
        let sign = if downward { 1.0 } else { -1.0 };
        let g = |y: &SVector<f64, 2>| sign * (y[0] - level);
        let h = end - start;
        let (g0, g1) = (g(&y0), g(&y1));
        let (d0, d1) = (sign * y0[1] * h, sign * y1[1] * h);
        // The bracket's far end: the piece's end, or the interpolant's dip below zero.
        let far = if g1 < 0.0 {
            Some(1.0)
        } else {
            hermite_minimum(g0, g1, d0, d1).and_then(|(s, v)| (v < 0.0).then_some(s))
        };
        let Some(far) = far else {
            return Ok(None);
        };
        // The near end must lie strictly on the starting side: at the start when it does,
        // else (a piece starting on the level) at the interpolant's highest point before
        // the dip.
        let (mut lo, mut g_lo) = (start, g0);
        if g0 <= 0.0 {
            let (s, _) = hermite_maximum(g0, g1, d0, d1, far).unwrap_or((0.0, g0));
            if s <= 0.0 {
                return Ok(None);
            }
            let t = start + s * h;
            let y = self.advance(system, start, t, y0)?;
            if g(&y) <= 0.0 {
                return Ok(None);
            }
            lo = t;
            g_lo = g(&y);
        }
        let mut hi = start + far * h;
        let mut y_hi = if far == 1.0 {
            y1
        } else {
            self.advance(system, start, hi, y0)?
        };
        let mut g_hi = g(&y_hi);
        if g_hi >= 0.0 {
            return Ok(None);
        }
        // Illinois: regula falsi with the stale end's value halved.
        let mut side = 0;
        for _ in 0..100 {
            if hi - lo <= 1e-13 * (1.0 + hi.abs()) || g_hi.abs() < 1e-14 {
                break;
            }
            let t = (hi - g_hi * (hi - lo) / (g_hi - g_lo)).clamp(lo, hi);
            let y = self.advance(system, start, t, y0)?;
            let gt = g(&y);
            if gt < 0.0 {
                hi = t;
                y_hi = y;
                g_hi = gt;
                if side == -1 {
                    g_lo /= 2.0;
                }
                side = -1;
            } else {
                lo = t;
                g_lo = gt;
                if side == 1 {
                    g_hi /= 2.0;
                }
                side = 1;
            }
        }
        // The state on the level (past it by at most the bracket).
        Ok(Some((hi, y_hi)))
    }

    fn sample(
        &self,
        system: &FoldSystem,
        t: f64,
        release: f64,
        y: SVector<f64, 2>,
    ) -> UnfoldingSample {
        let [phi, phi_rate, _] = self.flap.at(system.omega, t);
        let (terms, hand_axial) = system.terms_and_air(t, y[0], y[1]);
        let axial_force = if self.aero_scale > 0.0 && self.air_density > 0.0 {
            hand_axial + self.arm_air(phi_rate)
        } else {
            0.0
        };
        UnfoldingSample {
            time: t - release,
            flap: phi,
            flap_rate: phi_rate,
            twist: self.twist(phi_rate, system.peak_rate),
            fold: y[0],
            fold_rate: y[1],
            terms,
            axial_force,
        }
    }
}

/// The quintic on `s` in [0, 1] with value, first and second derivative (per unit `s`)
/// `start` at 0 and `end` at 1, as coefficients of `s^0 .. s^5`.
fn quintic_coefficients(start: [f64; 3], end: [f64; 3]) -> [f64; 6] {
    let ([y0, d0, c0], [y1, d1, c1]) = (start, end);
    let dy = y1 - y0;
    [
        y0,
        d0,
        c0 / 2.0,
        10.0 * dy - 6.0 * d0 - 4.0 * d1 - 1.5 * c0 + 0.5 * c1,
        -15.0 * dy + 8.0 * d0 + 7.0 * d1 + 1.5 * c0 - c1,
        6.0 * dy - 3.0 * d0 - 3.0 * d1 - 0.5 * c0 + 0.5 * c1,
    ]
}

/// That quintic's value and first derivative (per unit `s`) at `s`; `None` when not finite.
fn quintic(start: [f64; 3], end: [f64; 3], s: f64) -> Option<[f64; 2]> {
    let a = quintic_coefficients(start, end);
    let value = a[0] + s * (a[1] + s * (a[2] + s * (a[3] + s * (a[4] + s * a[5]))));
    let slope = a[1] + s * (2.0 * a[2] + s * (3.0 * a[3] + s * (4.0 * a[4] + s * 5.0 * a[5])));
    (value.is_finite() && slope.is_finite()).then_some([value, slope])
}

/// The interior minimum `(s, value)` of the cubic Hermite interpolant on `s` in (0, 1) of end
/// values `y0, y1` and end slopes `d0, d1` (per unit `s`).
fn hermite_minimum(y0: f64, y1: f64, d0: f64, d1: f64) -> Option<(f64, f64)> {
    hermite_extremes(y0, y1, d0, d1)
        .into_iter()
        .flatten()
        .filter(|&(_, _, second)| second > 0.0)
        .map(|(s, v, _)| (s, v))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// The interior maximum before `limit` of the same interpolant.
fn hermite_maximum(y0: f64, y1: f64, d0: f64, d1: f64, limit: f64) -> Option<(f64, f64)> {
    hermite_extremes(y0, y1, d0, d1)
        .into_iter()
        .flatten()
        .filter(|&(s, _, second)| second < 0.0 && s < limit)
        .map(|(s, v, _)| (s, v))
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

/// The stationary points `(s, value, second derivative)` of the cubic Hermite interpolant
/// inside (0, 1).
fn hermite_extremes(y0: f64, y1: f64, d0: f64, d1: f64) -> [Option<(f64, f64, f64)>; 2] {
    // p(s) = y0 + d0 s + b s^2 + a s^3.
    let a = 2.0 * y0 + d0 - 2.0 * y1 + d1;
    let b = -3.0 * y0 - 2.0 * d0 + 3.0 * y1 - d1;
    let value = |s: f64| y0 + s * (d0 + s * (b + s * a));
    let second = |s: f64| 2.0 * b + 6.0 * a * s;
    // p'(s) = 3 a s^2 + 2 b s + d0.
    let mut roots = [None, None];
    if a.abs() < 1e-300 {
        if b != 0.0 {
            roots[0] = Some(-d0 / (2.0 * b));
        }
    } else {
        let disc = b * b - 3.0 * a * d0;
        if disc >= 0.0 {
            let r = disc.sqrt();
            roots[0] = Some((-b - r) / (3.0 * a));
            roots[1] = Some((-b + r) / (3.0 * a));
        }
    }
    roots.map(|root| {
        root.filter(|s| *s > 0.0 && *s < 1.0)
            .map(|s| (s, value(s), second(s)))
    })
}

/// Seed 002's dimensionless groups (eq. 10) for a hand of fold ratio `fold_ratio`, inverse
/// aspect ratio `inverse_aspect` (chord over hand length, eq. 8) and length `hand_length`
/// (m), flapping at `amplitude` (rad) and `flap_hz`, with the folding frequency `fold_hz`:
/// `(pi_1, pi_2)` as printed.
pub fn seed_groups(
    fold_ratio: f64,
    inverse_aspect: f64,
    hand_length: f64,
    amplitude: f64,
    flap_hz: f64,
    fold_hz: f64,
) -> (f64, f64) {
    use std::f64::consts::PI;
    let a2 = inverse_aspect * inverse_aspect;
    let shape = 3.0 * a2 + 11.0;
    let bracket = fold_ratio / (fold_ratio - 1.0) + 11.0 / 18.0 - a2 / 6.0;
    let pi1 = -576.0 * amplitude * amplitude / (shape * PI) * bracket * (flap_hz / fold_hz).powi(2);
    let pi2 = 144.0 * STANDARD_GRAVITY / (PI.powi(3) * fold_hz * fold_hz * hand_length * shape);
    (pi1, pi2)
}

#[cfg(test)]
mod tests;
