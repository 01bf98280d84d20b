//! The `[optimize]` section: the objective (or two or three objectives for a Pareto search),
//! the design variables with their bounds, and the optimiser with its settings.

use super::kinds::MechanismSpec;
use super::{field, provision, FieldError, Provision};
use crate::analysis::Figures;
use crate::model::Model;
use serde::{Deserialize, Serialize};

/// The design search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "OptimizeFile")]
pub struct OptimizeSpec {
    /// What the search maximises or minimises; with `objectives`, the first of them (the one a
    /// single-objective view of the search, such as the convergence record, follows).
    pub objective: Objective,
    /// Two or three objectives searched together for their Pareto front (`objectives = [...]`
    /// in the file); empty for a single objective.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub objectives: Vec<Objective>,
    /// The design variables and their bounds (at least one).
    pub variables: Vec<Variable>,
    /// The optimiser and its settings.
    pub optimizer: OptimizerSpec,
    /// Seed that every stochastic choice follows; default 0.
    #[serde(default)]
    pub seed: u64,
    /// Which of `objective` and `objectives` the file wrote (checked by validation).
    #[serde(skip)]
    pub(crate) written: Written,
}

/// Which of the two objective keys a file wrote.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Written {
    objective: bool,
    objectives: bool,
}

/// The `[optimize]` section as written: `objective` or `objectives`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OptimizeFile {
    objective: Option<Objective>,
    objectives: Option<Vec<Objective>>,
    variables: Vec<Variable>,
    optimizer: OptimizerSpec,
    #[serde(default)]
    seed: u64,
}

impl From<OptimizeFile> for OptimizeSpec {
    fn from(file: OptimizeFile) -> Self {
        let written = Written {
            objective: file.objective.is_some(),
            objectives: file.objectives.is_some(),
        };
        let objectives = file.objectives.unwrap_or_default();
        // Validation refuses a file with neither key, or with both; the placeholder is never
        // searched.
        let objective = file
            .objective
            .or_else(|| objectives.first().copied())
            .unwrap_or(Objective::MaximizeFlapRange);
        OptimizeSpec {
            objective,
            objectives,
            variables: file.variables,
            optimizer: file.optimizer,
            seed: file.seed,
            written,
        }
    }
}

/// The most objectives a Pareto search takes.
pub const MAX_OBJECTIVES: usize = 3;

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

/// Iterations of one SQP refinement at most, in the budget of
/// [`OptimizerSpec::evaluation_budget`] (the refinement's own limit).
pub const SQP_ITERATIONS: f64 = 80.0;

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
    /// Sequential quadratic programming from `starts` points (the nominal design when it lies
    /// inside the bounds, then seeded random ones), each start refined to its local optimum on
    /// the figures' central-difference derivatives ([`crate::optimize::sqp`]): for smooth
    /// problems whose optimum lies on curved active constraints, where it needs far fewer
    /// evaluations than a simplex or a swarm.
    Sqp {
        /// Starts (at least 1); default 12.
        #[serde(default = "default_starts")]
        starts: usize,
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
    /// NSGA-II (Deb et al. 2002) over two or three `objectives`: the Pareto front, with each
    /// reported front design refined by an epsilon-constraint SQP step when `polish`.
    Nsga2 {
        /// Designs per generation (at least 4); default 40.
        #[serde(default = "default_population")]
        population: usize,
        /// Generations after the first (at least 1); default 60.
        #[serde(default = "default_generations")]
        generations: u64,
        /// Front designs reported, spread along the front (at least 2, at most the
        /// population); default 9.
        #[serde(default = "default_front_points")]
        front_points: usize,
        /// Whether each reported front design is refined; default true.
        #[serde(default = "default_true")]
        polish: bool,
    },
}

/// NSGA-II's default population.
pub const DEFAULT_POPULATION: usize = 40;
/// NSGA-II's default generations.
pub const DEFAULT_GENERATIONS: u64 = 60;
/// The front designs reported (and polished) by default.
pub const DEFAULT_FRONT_POINTS: usize = 9;

fn default_population() -> usize {
    DEFAULT_POPULATION
}
fn default_generations() -> u64 {
    DEFAULT_GENERATIONS
}
fn default_front_points() -> usize {
    DEFAULT_FRONT_POINTS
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
            // An SQP iteration probes 2n + 1 points and tries at most a few steps.
            OptimizerSpec::Sqp { starts } => {
                starts as f64 * SQP_ITERATIONS * (2.0 * n + 4.0) + polish
            }
            OptimizerSpec::ParticleSwarm { .. } | OptimizerSpec::Gpso { .. } => {
                let swarm = self.swarm().unwrap_or_default();
                swarm.starts as f64
                    * (swarm.particles as f64 * (swarm.iterations as f64 + 1.0) + polish)
            }
            // Every generation's offspring, then each reported front design's refinement.
            OptimizerSpec::Nsga2 {
                population,
                generations,
                front_points,
                polish: refine,
            } => {
                let search = population as f64 * (generations as f64 + 1.0);
                let refinements = if refine {
                    front_points as f64 * polish
                } else {
                    0.0
                };
                search + refinements + front_points as f64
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
            OptimizerSpec::Sqp { .. } => "sqp",
            OptimizerSpec::ParticleSwarm { .. } => "particle_swarm",
            OptimizerSpec::Gpso { .. } => "gpso",
            OptimizerSpec::Nsga2 { .. } => "nsga2",
        }
    }
}

impl OptimizeSpec {
    /// Every objective searched: `objectives`, or the one `objective`.
    pub fn all_objectives(&self) -> Vec<Objective> {
        if self.objectives.is_empty() {
            vec![self.objective]
        } else {
            self.objectives.clone()
        }
    }

    /// Whether the search is for a Pareto front of several objectives.
    pub fn is_pareto(&self) -> bool {
        self.objectives.len() > 1
    }

    /// The objective keys: exactly one of `objective` and `objectives`, two or three distinct
    /// objectives in the list, and NSGA-II exactly when there is a list.
    pub(super) fn validate_keys(&self) -> Result<(), FieldError> {
        let Written {
            objective,
            objectives,
        } = self.written;
        if objective && objectives {
            return Err(field(
                "optimize.objectives",
                "give either objective = \"...\" or objectives = [...], not both",
            ));
        }
        if !objective && !objectives {
            return Err(field(
                "optimize",
                "missing field `objective` (or `objectives = [...]` for a Pareto search)",
            ));
        }
        if objectives {
            let n = self.objectives.len();
            if n < 2 {
                return Err(field(
                    "optimize.objectives",
                    format!(
                        "a Pareto search needs two or three objectives, got {n} (for one, write \
                         objective = \"...\")"
                    ),
                ));
            }
            if n > MAX_OBJECTIVES {
                return Err(field(
                    "optimize.objectives",
                    format!("a Pareto search takes at most {MAX_OBJECTIVES} objectives, got {n}"),
                ));
            }
            for (i, o) in self.objectives.iter().enumerate() {
                if self.objectives[..i].contains(o) {
                    return Err(field(
                        format!("optimize.objectives[{i}]"),
                        format!("'{}' is listed twice", o.describe()),
                    ));
                }
            }
        }
        let nsga2 = matches!(self.optimizer, OptimizerSpec::Nsga2 { .. });
        if nsga2 && !objectives {
            return Err(field(
                "optimize.optimizer.kind",
                "nsga2 searches two or three objectives: write objectives = [...] (for one \
                 objective, use gpso, particle_swarm, nelder_mead or grid)",
            ));
        }
        if objectives && !nsga2 {
            return Err(field(
                "optimize.optimizer.kind",
                format!(
                    "{} searches one objective: several objectives need kind = \"nsga2\"",
                    self.optimizer.name()
                ),
            ));
        }
        Ok(())
    }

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
        self.validate_keys()?;
        for (index, objective) in self.all_objectives().into_iter().enumerate() {
            let at = self.objective_field(index);
            let refused = |why: String| Err(field(at.clone(), why));
            if let Some(quantity) = objective.quantity().filter(|_| !objective.needs_loads()) {
                match provision(model, figures, quantity) {
                    Provision::Yes => {}
                    Provision::Missing(hint) => {
                        return refused(format!("'{}' needs {hint}", objective.describe()))
                    }
                    Provision::No => {
                        return refused(format!("does not apply to a {kind} mechanism{prescribed}"))
                    }
                }
            }
            if objective == Objective::MinimizePathError
                && figures.get("path_error_rms").is_none()
                && figures.get("shape_error").is_none()
            {
                return refused(format!(
                    "'{}' needs a [target_path] section",
                    objective.describe()
                ));
            }
            if objective.needs_crank() && !prescribed.is_empty() {
                return refused(format!("does not apply to a {kind} mechanism{prescribed}"));
            }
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
            OptimizerSpec::Sqp { starts } => {
                count(&at("starts"), starts, 1, limits::MAX_STARTS)?;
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
            OptimizerSpec::Nsga2 {
                population,
                generations,
                front_points,
                ..
            } => {
                count(&at("population"), population, 4, limits::MAX_POPULATION)?;
                count(&at("generations"), generations, 1, limits::MAX_GENERATIONS)?;
                count(&at("front_points"), front_points, 2, population)?;
            }
        }
        Ok(())
    }

    /// The file path of the objective at `index` of [`OptimizeSpec::all_objectives`].
    pub fn objective_field(&self, index: usize) -> String {
        if self.objectives.is_empty() {
            "optimize.objective".to_string()
        } else {
            format!("optimize.objectives[{index}]")
        }
    }
}
