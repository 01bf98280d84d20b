//! The `[optimize]` section: the objective, the design variables with their bounds, and the
//! optimiser with its settings.

use super::kinds::MechanismSpec;
use super::{field, provision, FieldError, Provision};
use crate::analysis::Figures;
use crate::model::Model;
use serde::{Deserialize, Serialize};

/// The design search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizeSpec {
    /// What the search maximises or minimises.
    pub objective: Objective,
    /// The design variables and their bounds (at least one).
    pub variables: Vec<Variable>,
    /// The optimiser and its settings.
    pub optimizer: OptimizerSpec,
    /// Seed that every stochastic choice follows; default 0.
    #[serde(default)]
    pub seed: u64,
}

/// What the search maximises or minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// Flap range, deg (maximised).
    MaximizeFlapRange,
    /// Largest departure of the transmission angle from 90 deg over the cycle (minimised).
    MinimizeTransmissionDeviation,
    /// Cycle-mean positive crank power, W (minimised; needs `[wing]` and `[flight]`).
    MinimizeMeanPositivePower,
    /// Peak crank torque, N m (minimised; needs `[wing]` and `[flight]`).
    MinimizePeakTorque,
    /// Cycle-mean lift of every wing, N (maximised; needs `[wing]` and `[flight]`).
    MaximizeMeanLift,
    /// Cycle-mean electrical power drawn from the battery's cells, W (minimised; needs a
    /// `[motor]` too).
    MinimizeElectricalPower,
    /// Flight time on the battery's usable charge, min (maximised; needs a `[motor]` and a
    /// `[battery]`).
    MaximizeEndurance,
    /// Cycle-mean lift over the power both drives of an integrated wing put in, N/W (maximised;
    /// a `spring_wing`).
    MaximizeLiftPerPower,
    /// Flap amplitude, deg (minimised; a passive hand wing's flap).
    MinimizeFlapAmplitude,
    /// Wrist spring toward the unfolded stop, N m/rad (minimised; a passive hand wing).
    MinimizeWristSpring,
    /// The traced path's error against the `[target_path]`: the RMS distance of the target
    /// points to it, mm, for a positional match; the shape error for a shape match
    /// (minimised).
    MinimizePathError,
}

impl Objective {
    /// Whether the objective is maximised (else minimised).
    pub fn maximizes(self) -> bool {
        matches!(
            self,
            Objective::MaximizeFlapRange
                | Objective::MaximizeMeanLift
                | Objective::MaximizeEndurance
                | Objective::MaximizeLiftPerPower
        )
    }

    /// Whether the objective reads the loads (and so needs `[wing]` and `[flight]`).
    pub fn needs_loads(self) -> bool {
        matches!(
            self,
            Objective::MinimizeMeanPositivePower
                | Objective::MinimizePeakTorque
                | Objective::MaximizeMeanLift
                | Objective::MinimizeElectricalPower
                | Objective::MaximizeEndurance
        )
    }

    /// What of the drive train the objective reads: `Some("[motor]")` or
    /// `Some("[motor] and [battery]")`, `None` for nothing.
    pub fn needs_drive_train(self) -> Option<&'static str> {
        match self {
            Objective::MinimizeElectricalPower => Some("a [motor] section"),
            Objective::MaximizeEndurance => Some("[motor] and [battery] sections"),
            _ => None,
        }
    }

    /// The figure the objective reads (`None`: the transmission angles of every loop).
    pub fn quantity(self) -> Option<&'static str> {
        match self {
            Objective::MaximizeFlapRange => Some("flap_range"),
            Objective::MinimizeTransmissionDeviation => None,
            Objective::MinimizeMeanPositivePower => Some("mean_positive_crank_power"),
            Objective::MinimizePeakTorque => Some("peak_crank_torque"),
            Objective::MaximizeMeanLift => Some("mean_lift"),
            Objective::MinimizeElectricalPower => Some("mean_electrical_power"),
            Objective::MaximizeEndurance => Some("endurance"),
            Objective::MaximizeLiftPerPower => Some("lift_per_power"),
            Objective::MinimizeFlapAmplitude => Some("flap_amplitude"),
            Objective::MinimizeWristSpring => Some("wrist_spring"),
            Objective::MinimizePathError => None,
        }
    }

    /// Whether the objective reads the crank's figures (and so needs a linkage that drives
    /// the wing).
    pub fn needs_crank(self) -> bool {
        matches!(
            self,
            Objective::MinimizeMeanPositivePower
                | Objective::MinimizePeakTorque
                | Objective::MinimizeElectricalPower
                | Objective::MaximizeEndurance
        )
    }

    /// The objective's unit.
    pub fn unit(self) -> &'static str {
        match self {
            Objective::MaximizeFlapRange | Objective::MinimizeTransmissionDeviation => "deg",
            Objective::MinimizeMeanPositivePower => "W",
            Objective::MinimizePeakTorque => "N m",
            Objective::MaximizeMeanLift => "N",
            Objective::MinimizeElectricalPower => "W",
            Objective::MaximizeEndurance => "min",
            Objective::MaximizeLiftPerPower => "N/W",
            Objective::MinimizeFlapAmplitude => "deg",
            Objective::MinimizeWristSpring => "N m/rad",
            // A positional match's; a shape match's error has no unit
            // (`Problem::objective_unit`).
            Objective::MinimizePathError => "mm",
        }
    }

    /// The objective in words, with its unit, for reports.
    pub fn describe(self) -> &'static str {
        match self {
            Objective::MaximizeFlapRange => "maximise the flap range (deg)",
            Objective::MinimizeTransmissionDeviation => {
                "minimise the largest departure of the transmission angle from 90 deg (deg)"
            }
            Objective::MinimizeMeanPositivePower => {
                "minimise the cycle-mean positive crank power (W)"
            }
            Objective::MinimizePeakTorque => "minimise the peak crank torque (N m)",
            Objective::MaximizeMeanLift => "maximise the cycle-mean lift (N)",
            Objective::MinimizeElectricalPower => {
                "minimise the cycle-mean electrical power from the battery (W)"
            }
            Objective::MaximizeEndurance => {
                "maximise the endurance on the battery's usable charge (min)"
            }
            Objective::MaximizeLiftPerPower => {
                "maximise the cycle-mean lift per watt both drives put in (N/W)"
            }
            Objective::MinimizeFlapAmplitude => "minimise the flap amplitude (deg)",
            Objective::MinimizeWristSpring => {
                "minimise the wrist spring toward the unfolded stop (N m/rad)"
            }
            Objective::MinimizePathError => {
                "minimise the traced path's error against the target path (RMS mm, or the shape error)"
            }
        }
    }
}

/// The design variable that sets the crank (flapping) frequency, `analysis.frequency_hz`,
/// rather than a mechanism key.
pub const FREQUENCY_VARIABLE: &str = "frequency_hz";

/// A design variable: a mechanism key (`coupler_mm`, `ground_angle_deg`, ...) with bounds in
/// that key's unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    /// The mechanism key, or `frequency_hz` for the crank frequency.
    pub name: String,
    /// Lower bound, in the key's unit.
    pub min: f64,
    /// Upper bound, in the key's unit; not below `min`.
    pub max: f64,
}

/// The settings `particle_swarm` and `gpso` share.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Swarm {
    /// Particles in the swarm.
    pub particles: usize,
    /// Iterations of each run.
    pub iterations: u64,
    /// Runs.
    pub starts: usize,
    /// Whether each run's best particle is polished.
    pub polish: bool,
}

/// Evaluations per design variable that a Nelder-Mead polish and the final refinement take, at
/// most, in the budget of [`OptimizerSpec::evaluation_budget`].
pub const POLISH_EVALUATIONS_PER_VARIABLE: f64 = 600.0;

/// The optimiser and its settings (`kind = "..."`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum OptimizerSpec {
    /// Every point of an equally spaced grid (the seed's own method), best one polished by
    /// Nelder-Mead when `polish`.
    Grid {
        /// Grid values per variable, bounds included (at least 2); default 21.
        #[serde(default = "default_grid_points")]
        points_per_variable: usize,
        /// Whether the best grid point is polished; default true.
        #[serde(default = "default_true")]
        polish: bool,
    },
    /// Nelder-Mead from `starts` points: the nominal design when it lies inside the bounds,
    /// then seeded random ones.
    NelderMead {
        /// Starts (at least 1); default 12.
        #[serde(default = "default_starts")]
        starts: usize,
        /// Iterations per start and per restart (at least 1); default 300.
        #[serde(default = "default_nm_iterations")]
        max_iterations: u64,
    },
    /// Particle swarm, best particle polished by Nelder-Mead when `polish`.
    ParticleSwarm {
        /// Particles in the swarm (at least 2); default 40.
        #[serde(default = "default_particles")]
        particles: usize,
        /// Iterations of each run (at least 1); default 150.
        #[serde(default = "default_pso_iterations")]
        iterations: u64,
        /// Runs, seeded `seed`, `seed + 1`, ... (at least 1); default 1.
        #[serde(default = "default_one")]
        starts: usize,
        /// Whether each run's best particle is polished; default true.
        #[serde(default = "default_true")]
        polish: bool,
    },
    /// The hybrid genetic-algorithm / particle swarm (GPSO, adaptive inertia and mutation),
    /// best particle polished by Nelder-Mead when `polish`.
    Gpso {
        /// Particles in the swarm (at least 2); default 40.
        #[serde(default = "default_particles")]
        particles: usize,
        /// Iterations of each run (at least 1); default 150.
        #[serde(default = "default_pso_iterations")]
        iterations: u64,
        /// Runs, seeded `seed`, `seed + 1`, ... (at least 1); default 1.
        #[serde(default = "default_one")]
        starts: usize,
        /// Whether each run's best particle is polished; default true.
        #[serde(default = "default_true")]
        polish: bool,
    },
}

fn default_grid_points() -> usize {
    21
}
fn default_true() -> bool {
    true
}
fn default_starts() -> usize {
    12
}
fn default_one() -> usize {
    1
}
fn default_nm_iterations() -> u64 {
    300
}
fn default_particles() -> usize {
    40
}
fn default_pso_iterations() -> u64 {
    150
}

impl OptimizerSpec {
    /// The most evaluations a search with `variables` design variables may make: the
    /// optimiser's own budget, with each start's Nelder-Mead polish (at most
    /// [`POLISH_EVALUATIONS_PER_VARIABLE`] per variable) and the final refinement.
    pub fn evaluation_budget(&self, variables: usize) -> f64 {
        let n = variables as f64;
        let polish = POLISH_EVALUATIONS_PER_VARIABLE * (n + 1.0);
        match *self {
            OptimizerSpec::Grid {
                points_per_variable,
                ..
            } => (points_per_variable as f64).powi(variables as i32) + polish,
            // A Nelder-Mead iteration costs one to n + 2 evaluations (a shrink), two on average.
            OptimizerSpec::NelderMead {
                starts,
                max_iterations,
            } => starts as f64 * (2.0 * max_iterations as f64 + n + 1.0) + polish,
            OptimizerSpec::ParticleSwarm { .. } | OptimizerSpec::Gpso { .. } => {
                let swarm = self.swarm().unwrap_or_default();
                swarm.starts as f64
                    * (swarm.particles as f64 * (swarm.iterations as f64 + 1.0) + polish)
            }
        }
    }

    /// A swarm's settings (`particle_swarm` and `gpso` share them), `None` for another
    /// optimiser.
    pub fn swarm(&self) -> Option<Swarm> {
        match *self {
            OptimizerSpec::ParticleSwarm {
                particles,
                iterations,
                starts,
                polish,
            }
            | OptimizerSpec::Gpso {
                particles,
                iterations,
                starts,
                polish,
            } => Some(Swarm {
                particles,
                iterations,
                starts,
                polish,
            }),
            _ => None,
        }
    }

    /// The optimiser's kind, as written in files.
    pub fn name(&self) -> &'static str {
        match self {
            OptimizerSpec::Grid { .. } => "grid",
            OptimizerSpec::NelderMead { .. } => "nelder_mead",
            OptimizerSpec::ParticleSwarm { .. } => "particle_swarm",
            OptimizerSpec::Gpso { .. } => "gpso",
        }
    }
}

impl OptimizeSpec {
    pub(super) fn validate(
        &self,
        mechanism: &MechanismSpec,
        model: &Model,
        figures: &Figures,
    ) -> Result<(), FieldError> {
        let kind = mechanism.kind();
        let prescribed = model
            .outputs
            .crank_drives_wing()
            .err()
            .map_or(String::new(), |hint| format!(" ({hint})"));
        let refused = |why: String| Err(field("optimize.objective", why));
        if let Some(quantity) = self
            .objective
            .quantity()
            .filter(|_| !self.objective.needs_loads())
        {
            match provision(model, figures, quantity) {
                Provision::Yes => {}
                Provision::Missing(hint) => {
                    return refused(format!("'{}' needs {hint}", self.objective.describe()))
                }
                Provision::No => {
                    return refused(format!("does not apply to a {kind} mechanism{prescribed}"))
                }
            }
        }
        if self.objective == Objective::MinimizePathError
            && figures.get("path_error_rms").is_none()
            && figures.get("shape_error").is_none()
        {
            return refused(format!(
                "'{}' needs a [target_path] section",
                self.objective.describe()
            ));
        }
        if self.objective.needs_crank() && !prescribed.is_empty() {
            return refused(format!("does not apply to a {kind} mechanism{prescribed}"));
        }
        if self.variables.is_empty() {
            return Err(field(
                "optimize.variables",
                "name at least one design variable",
            ));
        }
        for (i, v) in self.variables.iter().enumerate() {
            let at = |k: &str| format!("optimize.variables[{i}].{k}");
            if v.name == FREQUENCY_VARIABLE {
                if !(v.min.is_finite() && v.min > 0.0) {
                    return Err(field(
                        at("min"),
                        format!("a flapping frequency must be positive, got {}", v.min),
                    ));
                }
            } else if mechanism.parameter(&v.name).is_none() {
                return Err(field(
                    at("name"),
                    format!(
                        "unknown design variable '{}' (one of: {}, {FREQUENCY_VARIABLE})",
                        v.name,
                        mechanism.parameter_keys().join(", ")
                    ),
                ));
            }
            if self.variables[..i].iter().any(|w| w.name == v.name) {
                return Err(field(at("name"), format!("'{}' is listed twice", v.name)));
            }
            if !v.min.is_finite() {
                return Err(field(at("min"), format!("must be finite, got {}", v.min)));
            }
            if !v.max.is_finite() {
                return Err(field(at("max"), format!("must be finite, got {}", v.max)));
            }
            if v.min > v.max {
                return Err(field(
                    at("min"),
                    format!("lower bound {} is above upper bound {}", v.min, v.max),
                ));
            }
            // Each bound must itself be a valid value of the key (a length bound positive, ...).
            for (bound, value) in [("min", v.min), ("max", v.max)] {
                if let Some(spec) = mechanism.with_parameter(&v.name, value) {
                    spec.validate().map_err(|e| {
                        field(
                            at(bound),
                            format!("{} at this bound: {}", v.name, e.message),
                        )
                    })?;
                }
            }
        }
        use super::limits::{self, count};
        let at = |k: &str| format!("optimize.optimizer.{k}");
        match self.optimizer {
            OptimizerSpec::Grid {
                points_per_variable,
                ..
            } => {
                count(
                    &at("points_per_variable"),
                    points_per_variable,
                    2,
                    limits::MAX_GRID_POINTS_PER_VARIABLE,
                )?;
                let total = (points_per_variable as f64).powi(self.variables.len() as i32);
                if total > limits::MAX_GRID_POINTS {
                    return Err(field(
                        at("points_per_variable"),
                        format!(
                            "{total:.0} grid points is more than {:.0} million",
                            limits::MAX_GRID_POINTS / 1e6
                        ),
                    ));
                }
            }
            OptimizerSpec::NelderMead {
                starts,
                max_iterations,
            } => {
                count(&at("starts"), starts, 1, limits::MAX_STARTS)?;
                count(
                    &at("max_iterations"),
                    max_iterations,
                    1,
                    limits::MAX_ITERATIONS,
                )?;
            }
            OptimizerSpec::ParticleSwarm { .. } | OptimizerSpec::Gpso { .. } => {
                let swarm = self.optimizer.swarm().unwrap_or_default();
                count(&at("particles"), swarm.particles, 2, limits::MAX_PARTICLES)?;
                count(
                    &at("iterations"),
                    swarm.iterations,
                    1,
                    limits::MAX_ITERATIONS,
                )?;
                count(&at("starts"), swarm.starts, 1, limits::MAX_STARTS)?;
            }
        }
        Ok(())
    }
}
