//! The resonant spring wing (seed 004): a wing on a shaft, turned by a motor torque through a
//! series torsion spring, with its pitch driven by a second motor. The stroke is not
//! prescribed; it is what the equation of motion gives,
//!
//! ```text
//! I theta'' = tau(t) - K theta - c theta' - s Gamma(theta', phi, phi')
//! tau = A_tau sin(omega t),   phi = A_p sin(omega t + Delta)   (or phi fixed)
//! ```
//!
//! with the drag moment `Gamma` a blade-element sum over a grid of equal rectangles of the
//! wing (the seed uses 30 squares). Element `(i, j)` sits at radius `r_i` from the stroke axis
//! and `w_j` behind the pitch axis (the leading edge), and moves along the stroke at
//! `u = r_i theta' + w_j phi' cos(phi)`; its drag and lift are
//! `1/2 rho A C(phi) u |u|` with `C_D = 1.9 - 1.5 cos(2 (pi/2 - phi))` and
//! `C_L = 1.8 sin(2 phi)`, `phi = 0` being the wing across the stroke. `s` is the drag scale
//! (the seed divides drag by ten to match its experiment; lift is not scaled) and `c` an
//! optional linear damper, so every term of the moment can be switched off on its own.
//!
//! The periodic steady state is found by Newton shooting on the one-period map: the state
//! `(theta, theta')` at `t = 0` whose image one period later is itself. The period map and its
//! Jacobian (the monodromy matrix, from the variational equations integrated alongside) come
//! from ode_solvers' Dopri5. The steady cycle is then integrated once more, sample by sample,
//! with the input work, the dissipated work, the lift impulse, the drag-moment magnitude and
//! the stroke's first Fourier coefficients as quadrature states, so cycle means are exact to
//! the integrator's tolerance rather than to the sampling.

use ode_solvers::{SVector, System};
use std::f64::consts::{PI, TAU};

/// Newton iterations of the shooting before a steady state is declared not found.
pub const MAX_NEWTON_ITERATIONS: usize = 40;

/// Relative and absolute tolerance of the integrator.
const TOLERANCE: f64 = 1e-10;

/// The shooting has converged when the change of the state over one period is below this,
/// relative to the state's own size (at least a microradian, and that times omega for the
/// rate); the cycle found must then balance its energy to [`ENERGY_TOLERANCE`].
pub const STEADY_TOLERANCE: f64 = 1e-8;

/// A steady cycle whose input and dissipated work differ by more than this share of the
/// cycle mean of `|tau theta'| + |resisting moment x theta'|` is not periodic.
pub const ENERGY_TOLERANCE: f64 = 1e-5;

/// Below this share of the cycle mean of `|tau theta'| + |resisting moment x theta'|` no
/// power is put in, and no ratio over power is given.
const POWER_FLOOR: f64 = 1e-6;

/// Most elements of the blade-element grid.
pub const MAX_ELEMENTS: usize = 10_000;

/// The pitch of the wing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pitch {
    /// `phi = amplitude sin(omega t + phase)`, rad.
    Driven {
        /// rad.
        amplitude: f64,
        /// Lead of the pitch over the torque, rad.
        phase: f64,
    },
    /// The wing held at one pitch, rad.
    Fixed(f64),
}

/// One spring wing, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringWing {
    /// Moment of inertia of everything that turns with the wing about the stroke axis, kg m².
    pub inertia: f64,
    /// Torsion spring between motor and wing, N m/rad.
    pub stiffness: f64,
    /// Motor torque amplitude, N m.
    pub torque_amplitude: f64,
    /// Torque frequency, Hz.
    pub frequency_hz: f64,
    /// The pitch law.
    pub pitch: Pitch,
    /// Radius of the wing's root edge from the stroke axis, m.
    pub root_offset: f64,
    /// Wing length along the span, m.
    pub span: f64,
    /// Wing chord, m.
    pub chord: f64,
    /// Elements along the span.
    pub span_elements: usize,
    /// Elements along the chord.
    pub chord_elements: usize,
    /// Fluid density, kg/m³.
    pub density: f64,
    /// Kinematic viscosity of the fluid, m²/s (for the Reynolds number only).
    pub kinematic_viscosity: f64,
    /// Factor on the aerodynamic drag moment (1: as modelled; 0: no aerodynamic drag).
    pub drag_scale: f64,
    /// Linear damper on the stroke, N m s/rad (0: none).
    pub linear_damping: f64,
}

/// How the steady state was found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyState {
    /// `(theta, theta')` at `t = 0` of the periodic cycle.
    pub start: [f64; 2],
    /// Newton iterations of the shooting taken (each integrates one period with its
    /// variational equations).
    pub iterations: usize,
    /// Change of the scaled state over one period at the answer.
    pub residual: f64,
    /// Largest modulus of the monodromy matrix's eigenvalues (below 1: the cycle attracts).
    pub floquet_multiplier: f64,
}

/// Why no steady state was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SteadyStateError {
    /// The shooting did not converge.
    #[error(
        "the periodic steady state was not found: Newton shooting on the one-period map left a \
         change of {residual:.3e} per period after {iterations} iterations"
    )]
    NotConverged {
        /// Iterations made.
        iterations: usize,
        /// The last scaled change over one period.
        residual: f64,
    },
    /// The cycle found does not balance its energy, so it is not periodic (a stroke that
    /// grows without bound, or an integration too coarse for the forcing).
    #[error(
        "the periodic steady state was not found: over the cycle found, the motor's work and \
         what drag and damper take differ by {imbalance:.3e} of the cycle's power"
    )]
    Unbalanced {
        /// The difference, relative to the cycle mean of |tau theta'| + |resisting moment x
        /// theta'|.
        imbalance: f64,
    },
    /// The integrator failed.
    #[error("the wing's equation of motion could not be integrated: {0}")]
    Integration(String),
}

/// The steady cycle, sampled, with its cycle figures.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringCycle {
    /// How it was found.
    pub steady: SteadyState,
    /// Sample times, s (`k T / steps`).
    pub time: Vec<f64>,
    /// Stroke angle, rad.
    pub stroke: Vec<f64>,
    /// Stroke rate, rad/s.
    pub stroke_rate: Vec<f64>,
    /// Stroke acceleration, rad/s².
    pub stroke_acceleration: Vec<f64>,
    /// Pitch angle, rad.
    pub pitch: Vec<f64>,
    /// Motor torque, N m.
    pub torque: Vec<f64>,
    /// Spring torque on the wing, `-K theta`, N m.
    pub spring_torque: Vec<f64>,
    /// Aerodynamic drag moment against the stroke (scaled), N m.
    pub drag_moment: Vec<f64>,
    /// Lift, N (positive up).
    pub lift: Vec<f64>,
    /// Power into the shaft, `tau theta'`, W.
    pub input_power: Vec<f64>,
    /// The cycle's figures.
    pub figures: SpringFigures,
}

/// The cycle figures of a steady spring-wing cycle, SI.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpringFigures {
    /// `sqrt(K / I) / 2 pi`, Hz.
    pub natural_frequency_hz: f64,
    /// Peak-to-peak stroke, rad.
    pub stroke_amplitude: f64,
    /// Phase by which the stroke's fundamental lags the torque, rad in (-pi, pi].
    pub stroke_phase_lag: f64,
    /// Lead of the pitch over the stroke (the imposed pitch phase plus the stroke's lag), rad
    /// in (-pi, pi]; `None` for a fixed pitch.
    pub kinematic_phase: Option<f64>,
    /// Cycle-mean lift, N.
    pub mean_lift: f64,
    /// Cycle mean of the drag moment's magnitude, N m.
    pub mean_drag_moment: f64,
    /// Cycle-mean power into the shaft, W.
    pub mean_input_power: f64,
    /// Cycle-mean power dissipated by drag and damper, W.
    pub mean_dissipated_power: f64,
    /// Mean lift over the power both drives put in (the stroke motor's, and the pitch
    /// drive's where positive), N/W (NaN when no power goes in).
    pub lift_per_power: f64,
    /// `U c / nu` with `U = 2 Phi f R_tip` the mean tip speed.
    pub reynolds_number: f64,
    /// Peak aerodynamic drag moment over peak inertial torque `I theta''`.
    pub weis_fogh_number: f64,
    /// The least power any wing could make the mean lift with, W: an ideal actuator disc
    /// over the annulus sector the wing sweeps, `|L|^1.5 / sqrt(2 rho A)`,
    /// `A = Phi (R_tip² - R_root²) / 2` (`Phi` the stroke, at most a full turn).
    pub ideal_lift_power: f64,
    /// That ideal power over the power both drives put in (the stroke's, and the pitch
    /// drive's where positive): the figure of merit. Momentum theory holds a real wing below
    /// 1; the quasi-steady coefficients do not know it, so a value near or above 1 marks a
    /// wing outside the model's trust.
    pub figure_of_merit: f64,
    /// Cycle-mean power the pitch drive puts into the fluid along the stroke, W (from the
    /// pitch-induced part `w phi' cos phi` of each element's velocity).
    pub mean_pitch_power: f64,
}

impl SpringWing {
    /// The RoboFlapper wing of seed 004 (Table 3.1) at `frequency_hz`, its pitch driven at
    /// 50 deg amplitude `phase` (rad) ahead of the torque: I 0.013 kg m², K 0.416 N m/rad,
    /// 0.5 N m, a 100 x 33 mm wing 80 mm from its axis (18 cm span) in 30 elements, water,
    /// full drag, no damper.
    pub fn seed004(frequency_hz: f64, phase: f64) -> SpringWing {
        SpringWing {
            inertia: 0.013,
            stiffness: 0.416,
            torque_amplitude: 0.5,
            frequency_hz,
            pitch: Pitch::Driven {
                amplitude: 50f64.to_radians(),
                phase,
            },
            root_offset: 0.08,
            span: 0.10,
            chord: 0.033,
            span_elements: 10,
            chord_elements: 3,
            density: 997.0,
            kinematic_viscosity: 1.0e-6,
            drag_scale: 1.0,
            linear_damping: 0.0,
        }
    }

    /// Angular frequency of the torque, rad/s.
    pub fn omega(&self) -> f64 {
        TAU * self.frequency_hz
    }

    /// Period, s.
    pub fn period(&self) -> f64 {
        1.0 / self.frequency_hz
    }

    /// `sqrt(K / I) / 2 pi`, Hz.
    pub fn natural_frequency_hz(&self) -> f64 {
        (self.stiffness / self.inertia).sqrt() / TAU
    }

    /// Radius of the wing tip from the stroke axis, m.
    pub fn tip_radius(&self) -> f64 {
        self.root_offset + self.span
    }

    /// The work of one steady cycle sampled at `steps`, in element-evaluations, weighted to
    /// the time a crank-driven sample-evaluation takes: about six periods of shooting at a
    /// thousand right-hand sides each, and twenty per sample, three times over.
    pub fn work(&self, steps: usize) -> f64 {
        3.0 * (6000.0 + 20.0 * steps as f64) * (self.span_elements * self.chord_elements) as f64
    }

    /// Pitch angle and rate at `t`.
    fn pitch_at(&self, t: f64) -> (f64, f64) {
        match self.pitch {
            Pitch::Driven { amplitude, phase } => {
                let w = self.omega();
                let arg = w * t + phase;
                (amplitude * arg.sin(), amplitude * w * arg.cos())
            }
            Pitch::Fixed(angle) => (angle, 0.0),
        }
    }

    /// The blade-element grid: each element's radius, distance behind the pitch axis and area.
    fn grid(&self) -> Grid {
        let (ns, nc) = (self.span_elements, self.chord_elements);
        let (ds, dc) = (self.span / ns as f64, self.chord / nc as f64);
        let mut grid = Grid::default();
        for i in 0..ns {
            for j in 0..nc {
                grid.radius.push(self.root_offset + (i as f64 + 0.5) * ds);
                grid.behind.push((j as f64 + 0.5) * dc);
                grid.half_rho_area.push(0.5 * self.density * ds * dc);
            }
        }
        grid
    }

    /// The aerodynamics at stroke rate `rate` and time `t`: the (unscaled) drag moment, its
    /// derivative in the stroke rate, and the lift.
    fn aero(&self, grid: &Grid, t: f64, rate: f64) -> Aero {
        let (phi, phi_rate) = self.pitch_at(t);
        let c_d = 1.9 - 1.5 * (2.0 * (PI / 2.0 - phi)).cos();
        let c_l = 1.8 * (2.0 * phi).sin();
        let pitch_speed = phi_rate * phi.cos();
        // Sums of r q, 2 r² |u| k, q and w q, with q = k u |u| and k = rho A / 2.
        let (mut moment, mut slope, mut force, mut behind) = (0.0, 0.0, 0.0, 0.0);
        for ((&r, &w), &k) in grid
            .radius
            .iter()
            .zip(&grid.behind)
            .zip(&grid.half_rho_area)
        {
            let u = r * rate + w * pitch_speed;
            let ku = k * u.abs();
            moment += r * ku * u;
            slope += 2.0 * r * r * ku;
            force += ku * u;
            behind += w * ku * u;
        }
        Aero {
            moment: c_d * moment,
            slope: c_d * slope,
            lift: c_l * force,
            pitch_power: c_d * behind * pitch_speed,
        }
    }

    /// Everything acting on the stroke at `t` in state `(theta, theta')`.
    fn torques(&self, grid: &Grid, t: f64, angle: f64, rate: f64) -> Torques {
        let drive = self.torque_amplitude * (self.omega() * t).sin();
        let aero = self.aero(grid, t, rate);
        let resist = self.drag_scale * aero.moment + self.linear_damping * rate;
        let acceleration = (drive - self.stiffness * angle - resist) / self.inertia;
        Torques {
            drive,
            drag: self.drag_scale * aero.moment,
            resist,
            resist_slope: self.drag_scale * aero.slope + self.linear_damping,
            lift: aero.lift,
            pitch_power: self.drag_scale * aero.pitch_power,
            acceleration,
        }
    }

    /// The stroke of the wing without aerodynamics or damper losses other than a linear
    /// damper: the forced oscillator's steady amplitude (half peak-to-peak) and phase lag.
    pub fn linear_response(&self) -> (f64, f64) {
        let w = self.omega();
        let real = self.stiffness - self.inertia * w * w;
        let imaginary = self.linear_damping * w;
        (
            self.torque_amplitude / real.hypot(imaginary),
            imaginary.atan2(real),
        )
    }

    /// Find the periodic steady state by Newton shooting, starting from the linear response
    /// with the drag's equivalent damping left out.
    pub fn steady_state(&self) -> Result<SteadyState, SteadyStateError> {
        let (amplitude, lag) = self.linear_response();
        // Near an undamped resonance the linear guess is unbounded: start within a turn.
        let amplitude = if amplitude.is_finite() {
            amplitude.min(PI)
        } else {
            PI
        };
        let w = self.omega();
        let mut state = [-amplitude * lag.sin(), amplitude * w * lag.cos()];
        // The state's change over a period is measured against the state's own size, at
        // least a millionth of a radian (a stroke driven by the pitch alone has no torque to
        // scale by); a stroke growing without bound that passes for steady is caught by the
        // cycle's energy balance.
        let deflection = 1e-6;
        let mut residual = f64::INFINITY;
        for iteration in 1..=MAX_NEWTON_ITERATIONS {
            let (end, monodromy) = self.period_map(state)?;
            let scale = [
                state[0].abs().max(end[0].abs()).max(deflection),
                state[1].abs().max(end[1].abs()).max(deflection * w),
            ];
            let change = [end[0] - state[0], end[1] - state[1]];
            residual = (change[0] / scale[0]).hypot(change[1] / scale[1]);
            if residual < STEADY_TOLERANCE {
                return Ok(SteadyState {
                    start: state,
                    iterations: iteration,
                    residual,
                    floquet_multiplier: spectral_radius(monodromy),
                });
            }
            // Newton on F(y) = P(y) - y: (M - 1) dy = -F.
            let a = [
                [monodromy[0][0] - 1.0, monodromy[0][1]],
                [monodromy[1][0], monodromy[1][1] - 1.0],
            ];
            let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
            if !det.is_finite() || det == 0.0 {
                break;
            }
            let step = [
                -(a[1][1] * change[0] - a[0][1] * change[1]) / det,
                -(-a[1][0] * change[0] + a[0][0] * change[1]) / det,
            ];
            state = [state[0] + step[0], state[1] + step[1]];
        }
        Err(SteadyStateError::NotConverged {
            iterations: MAX_NEWTON_ITERATIONS,
            residual,
        })
    }

    /// The state one period after `start` and the monodromy matrix `d end / d start`.
    fn period_map(&self, start: [f64; 2]) -> Result<([f64; 2], [[f64; 2]; 2]), SteadyStateError> {
        let y0 = SVector::<f64, 6>::from([start[0], start[1], 1.0, 0.0, 0.0, 1.0]);
        let grid = self.grid();
        let system = Variational {
            wing: self,
            grid: &grid,
        };
        let y = advance(system, 0.0, self.period(), y0)?;
        Ok(([y[0], y[1]], [[y[2], y[4]], [y[3], y[5]]]))
    }

    /// The steady cycle at `steps` equally spaced times.
    pub fn cycle(&self, steps: usize) -> Result<SpringCycle, SteadyStateError> {
        let steady = self.steady_state()?;
        self.cycle_from(steady, steps)
    }

    /// The cycle from a known steady state, sampled at `steps` equally spaced times.
    pub fn cycle_from(
        &self,
        steady: SteadyState,
        steps: usize,
    ) -> Result<SpringCycle, SteadyStateError> {
        let steps = steps.max(4);
        let period = self.period();
        let dt = period / steps as f64;
        let mut y0 = SVector::<f64, 9>::zeros();
        y0[0] = steady.start[0];
        y0[1] = steady.start[1];
        let mut cycle = SpringCycle {
            steady,
            time: Vec::with_capacity(steps),
            stroke: Vec::with_capacity(steps),
            stroke_rate: Vec::with_capacity(steps),
            stroke_acceleration: Vec::with_capacity(steps),
            pitch: Vec::with_capacity(steps),
            torque: Vec::with_capacity(steps),
            spring_torque: Vec::with_capacity(steps),
            drag_moment: Vec::with_capacity(steps),
            lift: Vec::with_capacity(steps),
            input_power: Vec::with_capacity(steps),
            // Filled in from the whole cycle below.
            figures: SpringFigures::default(),
        };
        let grid = self.grid();
        let mut y = y0;
        for k in 0..steps {
            let at = k as f64 * dt;
            let f = self.torques(&grid, at, y[0], y[1]);
            cycle.time.push(at);
            cycle.stroke.push(y[0]);
            cycle.stroke_rate.push(y[1]);
            cycle.stroke_acceleration.push(f.acceleration);
            cycle.pitch.push(self.pitch_at(at).0);
            cycle.torque.push(f.drive);
            cycle.spring_torque.push(-self.stiffness * y[0]);
            cycle.drag_moment.push(f.drag);
            cycle.lift.push(f.lift);
            cycle.input_power.push(f.drive * y[1]);
            let next = if k + 1 == steps {
                period
            } else {
                (k + 1) as f64 * dt
            };
            let system = Quadrature {
                wing: self,
                grid: &grid,
            };
            y = advance(system, at, next, y)?;
        }
        let quadratures: [f64; 9] = y.into();
        let peak_to_peak = stroke_range(&cycle.time, &cycle.stroke, &cycle.stroke_rate, period);
        let peak_drag = cycle.drag_moment.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let peak_inertial = cycle
            .stroke_acceleration
            .iter()
            .fold(0.0f64, |m, v| m.max((self.inertia * v).abs()));
        // The sampled mean of |tau theta'| + |resisting moment x theta'|: the scale of the
        // cycle's power (a stroke driven by the pitch alone has no torque to scale by).
        let typical_power = (0..steps)
            .map(|k| {
                let rate = cycle.stroke_rate[k];
                let resist = cycle.drag_moment[k] + self.linear_damping * rate;
                cycle.input_power[k].abs() + (resist * rate).abs()
            })
            .sum::<f64>()
            / steps as f64;
        // A periodic cycle stores nothing: what the motor puts in, drag and damper take out.
        let imbalance = (quadratures[2] - quadratures[3]).abs() / period;
        if imbalance > ENERGY_TOLERANCE * typical_power.max(f64::MIN_POSITIVE) {
            return Err(SteadyStateError::Unbalanced {
                imbalance: imbalance / typical_power,
            });
        }
        cycle.figures = self.figures_of(
            &quadratures,
            peak_to_peak,
            peak_drag,
            peak_inertial,
            typical_power,
        );
        Ok(cycle)
    }

    /// The figures from the period's quadratures and the sampled peaks.
    fn figures_of(
        &self,
        q: &[f64; 9],
        peak_to_peak: f64,
        peak_drag: f64,
        peak_inertial: f64,
        typical_power: f64,
    ) -> SpringFigures {
        let period = self.period();
        let mean_input_power = q[2] / period;
        let mean_pitch_power = q[8] / period;
        let mean_lift = q[4] / period;
        // A ratio over a power is only given where power is put in at all: not for an
        // undamped wing, whose input is zero but for the integrator's error.
        let total_power = mean_input_power + mean_pitch_power.max(0.0);
        let powered = total_power > POWER_FLOOR * typical_power;
        // theta ~ a sin(wt - lag): (2/T) int theta sin = a cos(lag), (2/T) int theta cos =
        // -a sin(lag).
        let (s, c) = (2.0 * q[6] / period, 2.0 * q[7] / period);
        let mean_tip_speed = 2.0 * peak_to_peak * self.frequency_hz * self.tip_radius();
        let lag = (-c).atan2(s);
        let kinematic_phase = match self.pitch {
            Pitch::Driven { phase, .. } => {
                let wrapped = (phase + lag).rem_euclid(TAU);
                Some(if wrapped > PI { wrapped - TAU } else { wrapped })
            }
            Pitch::Fixed(_) => None,
        };
        let swept =
            0.5 * peak_to_peak.min(TAU) * (self.tip_radius().powi(2) - self.root_offset.powi(2));
        let ideal_lift_power = if swept > 0.0 {
            mean_lift.abs().powf(1.5) / (2.0 * self.density * swept).sqrt()
        } else {
            f64::NAN
        };
        SpringFigures {
            ideal_lift_power,
            figure_of_merit: if powered {
                ideal_lift_power / total_power
            } else {
                f64::NAN
            },
            mean_pitch_power,
            natural_frequency_hz: self.natural_frequency_hz(),
            stroke_amplitude: peak_to_peak,
            stroke_phase_lag: lag,
            kinematic_phase,
            mean_lift,
            mean_drag_moment: q[5] / period,
            mean_input_power,
            mean_dissipated_power: q[3] / period,
            lift_per_power: if powered {
                mean_lift / total_power
            } else {
                f64::NAN
            },
            reynolds_number: mean_tip_speed * self.chord / self.kinematic_viscosity,
            weis_fogh_number: if peak_inertial > 0.0 {
                peak_drag / peak_inertial
            } else {
                f64::NAN
            },
        }
    }
}

/// The blade-element grid, element by element.
#[derive(Debug, Default)]
struct Grid {
    radius: Vec<f64>,
    behind: Vec<f64>,
    half_rho_area: Vec<f64>,
}

/// The aerodynamic sums at one instant.
struct Aero {
    moment: f64,
    slope: f64,
    lift: f64,
    /// Power the pitch drive puts into the fluid along the stroke (unscaled), W.
    pitch_power: f64,
}

/// Everything acting on the stroke at one instant.
struct Torques {
    drive: f64,
    drag: f64,
    resist: f64,
    resist_slope: f64,
    lift: f64,
    pitch_power: f64,
    acceleration: f64,
}

/// The stroke with its variational equations: `(theta, theta', S)`, `S` the 2 x 2 sensitivity
/// of the state to its start, stored by columns.
struct Variational<'a> {
    wing: &'a SpringWing,
    grid: &'a Grid,
}

impl System<f64, SVector<f64, 6>> for Variational<'_> {
    fn system(&self, t: f64, y: &SVector<f64, 6>, dy: &mut SVector<f64, 6>) {
        let w = self.wing;
        let f = w.torques(self.grid, t, y[0], y[1]);
        dy[0] = y[1];
        dy[1] = f.acceleration;
        let (da, dr) = (-w.stiffness / w.inertia, -f.resist_slope / w.inertia);
        for col in [2, 4] {
            dy[col] = y[col + 1];
            dy[col + 1] = da * y[col] + dr * y[col + 1];
        }
    }
}

/// The stroke with the cycle's quadratures: input work, dissipated work, lift impulse, the
/// drag moment's magnitude, the stroke's first Fourier sums, and the pitch drive's work.
struct Quadrature<'a> {
    wing: &'a SpringWing,
    grid: &'a Grid,
}

impl System<f64, SVector<f64, 9>> for Quadrature<'_> {
    fn system(&self, t: f64, y: &SVector<f64, 9>, dy: &mut SVector<f64, 9>) {
        let w = self.wing;
        let f = w.torques(self.grid, t, y[0], y[1]);
        let arg = w.omega() * t;
        dy[0] = y[1];
        dy[1] = f.acceleration;
        dy[2] = f.drive * y[1];
        dy[3] = f.resist * y[1];
        dy[4] = f.lift;
        dy[5] = f.drag.abs();
        dy[6] = y[0] * arg.sin();
        dy[7] = y[0] * arg.cos();
        dy[8] = f.pitch_power;
    }
}

/// The state at `end` of the system started at `y` at `start` ([`super::ode::advance`]).
fn advance<F, const N: usize>(
    system: F,
    start: f64,
    end: f64,
    y: SVector<f64, N>,
) -> Result<SVector<f64, N>, SteadyStateError>
where
    F: System<f64, SVector<f64, N>>,
{
    super::ode::advance(system, start, end, y, TOLERANCE, TOLERANCE * 1e-2)
        .map_err(SteadyStateError::Integration)
}

/// Largest eigenvalue modulus of a 2 x 2 matrix.
fn spectral_radius(m: [[f64; 2]; 2]) -> f64 {
    let trace = m[0][0] + m[1][1];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    let disc = trace * trace / 4.0 - det;
    if disc >= 0.0 {
        let root = disc.sqrt();
        (trace / 2.0 + root).abs().max((trace / 2.0 - root).abs())
    } else {
        det.abs().sqrt()
    }
}

/// Peak-to-peak of a periodic stroke sampled with its rate: every sign change of the rate is
/// an extreme, placed on the cubic Hermite interpolant of the two samples around it.
fn stroke_range(time: &[f64], angle: &[f64], rate: &[f64], period: f64) -> f64 {
    let n = angle.len();
    let (mut high, mut low) = (f64::NEG_INFINITY, f64::INFINITY);
    for k in 0..n {
        high = high.max(angle[k]);
        low = low.min(angle[k]);
        let next = if k + 1 == n { 0 } else { k + 1 };
        let h = if k + 1 == n {
            period - time[k]
        } else {
            time[next] - time[k]
        };
        let (y0, y1, d0, d1) = (angle[k], angle[next], rate[k] * h, rate[next] * h);
        if d0 * d1 >= 0.0 {
            continue;
        }
        // Hermite cubic on s in [0, 1]; its derivative is a quadratic a s² + b s + c.
        let a = 6.0 * y0 + 3.0 * d0 - 6.0 * y1 + 3.0 * d1;
        let b = -6.0 * y0 - 4.0 * d0 + 6.0 * y1 - 2.0 * d1;
        let c = d0;
        let roots = quadratic_roots(a, b, c);
        for s in roots
            .into_iter()
            .flatten()
            .filter(|s| (0.0..=1.0).contains(s))
        {
            let (s2, s3) = (s * s, s * s * s);
            let value = (2.0 * s3 - 3.0 * s2 + 1.0) * y0
                + (s3 - 2.0 * s2 + s) * d0
                + (-2.0 * s3 + 3.0 * s2) * y1
                + (s3 - s2) * d1;
            high = high.max(value);
            low = low.min(value);
        }
    }
    high - low
}

/// Real roots of `a s² + b s + c`.
fn quadratic_roots(a: f64, b: f64, c: f64) -> [Option<f64>; 2] {
    if a.abs() < 1e-14 * (b.abs() + c.abs()) {
        return [(b != 0.0).then(|| -c / b), None];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return [None, None];
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    [Some(q / a), (q != 0.0).then(|| c / q)]
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    fn seed(frequency: f64, phase: f64) -> SpringWing {
        SpringWing::seed004(frequency, phase)
    }

    fn linear(frequency: f64, damping: f64) -> SpringWing {
        SpringWing {
            drag_scale: 0.0,
            linear_damping: damping,
            ..seed(frequency, 0.0)
        }
    }

    #[test]
    fn natural_frequency_is_sqrt_k_over_i() {
        let w = seed(0.5, 0.0);
        let expected = (0.416f64 / 0.013).sqrt() / (2.0 * PI);
        assert!((w.natural_frequency_hz() - expected).abs() < 1e-15);
        assert!((expected - 0.900_316).abs() < 1e-6);
    }

    /// With the drag replaced by a viscous damper the stroke is the forced damped oscillator's:
    /// amplitude `A / sqrt((K - I w²)² + (c w)²)` and lag `atan2(c w, K - I w²)`, to 1e-6.
    #[test]
    fn a_linear_damper_gives_the_closed_form_response() {
        for (f, c) in [(0.3, 0.02), (0.9, 0.02), (1.2, 0.05), (0.9003, 0.005)] {
            let wing = linear(f, c);
            let cycle = wing.cycle(360).unwrap();
            let w = TAU * f;
            let (k, i) = (0.416, 0.013);
            let amplitude = 0.5 / ((k - i * w * w).powi(2) + (c * w).powi(2)).sqrt();
            let lag = (c * w).atan2(k - i * w * w);
            let got = cycle.figures;
            assert!(
                (got.stroke_amplitude / (2.0 * amplitude) - 1.0).abs() < 1e-6,
                "{f} Hz: {} vs {}",
                got.stroke_amplitude,
                2.0 * amplitude
            );
            assert!((got.stroke_phase_lag - lag).abs() < 1e-6, "{f} Hz lag");
            // A linear map: one Newton step lands on it.
            assert!(cycle.steady.iterations <= 2, "{:?}", cycle.steady);
            assert!(cycle.steady.floquet_multiplier < 1.0);
        }
    }

    /// Over a steady cycle the spring and the inertia store no energy: the work of the motor
    /// equals what drag and damper dissipate, to 1e-6.
    #[test]
    fn input_work_equals_dissipated_work() {
        for (f, phase, scale, damping) in [
            (0.7, 0.0, 1.0, 0.0),
            (0.5, PI / 2.0, 1.0, 0.01),
            (1.1, -PI / 2.0, 0.1, 0.0),
        ] {
            let wing = SpringWing {
                drag_scale: scale,
                linear_damping: damping,
                ..seed(f, phase)
            };
            let fig = wing.cycle(360).unwrap().figures;
            let relative = (fig.mean_input_power - fig.mean_dissipated_power).abs()
                / fig.mean_input_power.abs();
            assert!(relative < 1e-6, "{f} Hz {phase}: {relative:e}");
            assert!(fig.mean_input_power > 0.0);
        }
    }

    /// Shifting the pitch phase by a whole turn changes nothing.
    #[test]
    fn a_whole_turn_of_pitch_phase_is_the_same_wing() {
        let a = seed(0.8, 0.7).cycle(180).unwrap().figures;
        let b = seed(0.8, 0.7 + TAU).cycle(180).unwrap().figures;
        assert!((a.stroke_amplitude - b.stroke_amplitude).abs() < 1e-8);
        assert!((a.mean_lift - b.mean_lift).abs() < 1e-8 * a.mean_lift.abs().max(1e-3));
    }

    /// The quadrature mean of the input power matches the sampled mean to the sampling error.
    #[test]
    fn sampled_and_integrated_means_agree() {
        let cycle = seed(0.7, 1.0).cycle(2000).unwrap();
        let sampled = cycle.input_power.iter().sum::<f64>() / 2000.0;
        let exact = cycle.figures.mean_input_power;
        assert!((sampled / exact - 1.0).abs() < 1e-4, "{sampled} vs {exact}");
        let lift = cycle.lift.iter().sum::<f64>() / 2000.0;
        assert!(
            (lift - cycle.figures.mean_lift).abs()
                < 1e-4 * cycle.lift.iter().fold(0.0f64, |m, v| m.max(v.abs()))
        );
    }

    /// The monodromy matrix of the variational equations is the one-period map's Jacobian:
    /// against central differences of the map itself (steps 1e-5 of the state), to 1e-5.
    #[test]
    fn the_monodromy_matrix_is_the_period_maps_jacobian() {
        for wing in [
            seed(0.7, PI / 2.0),
            SpringWing {
                drag_scale: 0.1,
                linear_damping: 0.01,
                ..seed(1.1, -1.0)
            },
        ] {
            let start = wing.steady_state().unwrap().start;
            let (_, monodromy) = wing.period_map(start).unwrap();
            for column in 0..2 {
                let h = 1e-5 * start[column].abs().max(1e-3);
                let mut up = start;
                let mut down = start;
                up[column] += h;
                down[column] -= h;
                let (a, _) = wing.period_map(up).unwrap();
                let (b, _) = wing.period_map(down).unwrap();
                for row in 0..2 {
                    let difference = (a[row] - b[row]) / (2.0 * h);
                    let scale = monodromy[row][column].abs().max(1e-2);
                    assert!(
                        (difference - monodromy[row][column]).abs() < 1e-5 * scale.max(1.0),
                        "M[{row}][{column}]: {} against {difference}",
                        monodromy[row][column]
                    );
                }
            }
        }
    }

    /// Well below resonance the stroke follows the torque (lag near 0), so a pitch a quarter
    /// period ahead of the torque is a quarter period ahead of the stroke: the wing pushes the
    /// fluid down and lifts (seed 004, section 3.3); a quarter period behind, the same lift
    /// downward. The two are mirror images but for the trailing edge's motion (eq. 3.3), so
    /// they agree in size within a few per cent.
    #[test]
    fn a_pitch_ahead_of_the_stroke_lifts() {
        let ahead = seed(0.2, PI / 2.0).cycle(180).unwrap().figures;
        let behind = seed(0.2, -PI / 2.0).cycle(180).unwrap().figures;
        assert!(
            ahead.stroke_phase_lag.abs() < 0.2,
            "{}",
            ahead.stroke_phase_lag
        );
        assert!(ahead.mean_lift > 0.0 && behind.mean_lift < 0.0);
        let ratio = -ahead.mean_lift / behind.mean_lift;
        assert!((ratio - 1.0).abs() < 0.05, "{ratio}");
    }

    /// A stroke driven only by the pitch (no torque) is still a periodic cycle, and an
    /// undamped wing driven at its natural frequency has none.
    #[test]
    fn steady_states_with_and_without_a_torque_scale() {
        let pitch_only = SpringWing {
            torque_amplitude: 0.0,
            ..seed(0.7, 0.0)
        };
        let cycle = pitch_only.cycle(90).unwrap();
        assert!(cycle.figures.stroke_amplitude > 0.0);
        let resonant = SpringWing {
            drag_scale: 0.0,
            ..seed(0.0, 0.0)
        };
        let resonant = SpringWing {
            frequency_hz: resonant.natural_frequency_hz(),
            ..resonant
        };
        assert!(resonant.cycle(90).is_err());
    }

    #[test]
    fn hermite_extremes_of_a_sine() {
        let n = 24;
        let t: Vec<f64> = (0..n).map(|k| k as f64 / n as f64).collect();
        let y: Vec<f64> = t.iter().map(|t| (TAU * t + 0.3).sin()).collect();
        let d: Vec<f64> = t.iter().map(|t| TAU * (TAU * t + 0.3).cos()).collect();
        let range = stroke_range(&t, &y, &d, 1.0);
        assert!((range - 2.0).abs() < 1e-5, "{range}");
    }
}
