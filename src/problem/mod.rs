//! Problem files: the TOML schema (serde, unknown keys rejected), validation with errors that
//! name the field and its line, and the conversion from file units (mm, deg, Hz) to SI, done
//! once, here. The `[mechanism]` section is one of the [`kinds`]; the problem is validated
//! against the model it builds, so a constraint or objective the model gives no figures for is
//! refused here.

pub mod flight;
pub mod kinds;
pub mod limits;
pub mod location;
pub mod map;
pub mod search;
pub mod simulation;
pub mod synthesis;
pub mod target_path;
pub mod templates;
pub mod tolerance;
pub mod unfold_sweep;

pub use flight::{FlightSpec, LoadSpec, SpringSpec, StripTheorySpec, SweepSpec, WingSpec};
pub use kinds::{Kind, MechanismSpec};
pub use search::{Objective, OptimizeSpec, OptimizerSpec, Swarm, Variable, FREQUENCY_VARIABLE};
pub use synthesis::SynthesisSpec;

use crate::analysis::{analyze_cycle, Figures, Value};
use crate::constraints::Constraint;
use crate::model::Model;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};

/// A validated problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Names the report folder.
    pub name: String,
    /// What the problem is about, in words.
    pub description: String,
    /// The file it came from, if any.
    pub path: Option<PathBuf>,
    /// The nominal design.
    pub mechanism: MechanismSpec,
    /// How the cycle is sampled.
    pub analysis: AnalysisSettings,
    /// What every design must satisfy.
    pub constraints: Vec<Constraint>,
    /// The design search, if any.
    pub optimize: Option<OptimizeSpec>,
    /// The wing, flight condition and spring, when the file gives them: aerodynamic loads,
    /// crank torque and power are then part of every evaluation.
    pub loads: Option<LoadSpec>,
    /// Operating points at which the reported design's loads are tabulated.
    pub sweep: Option<SweepSpec>,
    /// Function generation: the four-bar's lengths and circuit synthesised from precision
    /// pairs, replacing the mechanism's.
    pub synthesis: Option<SynthesisSpec>,
    /// A map of the reported design over two of its keys.
    pub map: Option<map::MapSpec>,
    /// Sweeps of a passive hand wing's unfolding over single keys.
    pub unfold_sweeps: Vec<unfold_sweep::UnfoldSweepSpec>,
    /// The whole ornithopter flown freely, with its trim and safe-zone chart.
    pub simulation: Option<simulation::SimulationSpec>,
    /// Manufacturing tolerances of the design's dimensions (`[tolerance]`).
    pub tolerance: Option<tolerance::ToleranceSpec>,
    /// The wanted path of a traced point, as written (its SI form is
    /// `analysis.target_path`).
    pub target_path: Option<target_path::TargetPathSpec>,
}

/// The file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ProblemFile {
    name: String,
    #[serde(default)]
    description: String,
    mechanism: MechanismSpec,
    #[serde(default)]
    analysis: AnalysisSettings,
    #[serde(default)]
    constraints: Vec<Constraint>,
    optimize: Option<OptimizeSpec>,
    wing: Option<WingSpec>,
    flight: Option<FlightSpec>,
    spring: Option<SpringSpec>,
    strip_theory: Option<StripTheorySpec>,
    motor: Option<crate::dynamics::drive_train::Motor>,
    battery: Option<crate::dynamics::drive_train::Battery>,
    sweep: Option<SweepSpec>,
    synthesis: Option<synthesis::SynthesisFile>,
    map: Option<map::MapSpec>,
    #[serde(default, rename = "unfold_sweep")]
    unfold_sweeps: Vec<unfold_sweep::UnfoldSweepSpec>,
    simulation: Option<simulation::SimulationSpec>,
    tolerance: Option<tolerance::ToleranceFile>,
    target_path: Option<target_path::TargetPathSpec>,
}

/// How the cycle is sampled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSettings {
    /// Crank-angle samples per turn (extremes are refined between samples).
    #[serde(default = "default_steps")]
    pub steps: usize,
    /// Crank turns per second, for time axes and rates.
    #[serde(default = "default_frequency")]
    pub frequency_hz: f64,
    /// The wanted path of a traced point, from the file's `[target_path]`: every evaluation
    /// matches the path against it.
    #[serde(skip)]
    pub target_path: Option<std::sync::Arc<crate::analysis::path_match::TargetPath>>,
}

/// The most samples a cycle may have.
pub const MAX_STEPS: usize = 100_000;

fn default_steps() -> usize {
    360
}

fn default_frequency() -> f64 {
    1.0
}

impl Default for AnalysisSettings {
    fn default() -> Self {
        AnalysisSettings {
            steps: default_steps(),
            frequency_hz: default_frequency(),
            target_path: None,
        }
    }
}

/// A problem-file error: the file, the line where known, the field, and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ProblemError {
    /// The file.
    pub file: String,
    /// The line of the field's value, where known.
    pub line: Option<usize>,
    /// The column (in characters) on that line, for a syntax error.
    pub column: Option<usize>,
    /// The field's path (empty for the file as a whole).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ProblemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.line, self.column) {
            (Some(line), Some(column)) => write!(f, "{}:{}:{}: ", self.file, line, column)?,
            (Some(line), None) => write!(f, "{}:{}: ", self.file, line)?,
            _ => write!(f, "{}: ", self.file)?,
        }
        if self.field.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.field, self.message)
        }
    }
}

/// A field-level complaint found during validation, before its line is looked up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct FieldError {
    /// The field's path (`mechanism.crank_mm`, `constraints[2].kind`).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

/// A complaint about `field`.
pub(crate) fn field(field: impl Into<String>, message: impl Into<String>) -> FieldError {
    FieldError {
        field: field.into(),
        message: message.into(),
    }
}

impl ProblemError {
    /// An error about `field` (a dotted path such as `mechanism` or
    /// `optimize.variables[0].min`) of the problem file `file` whose text is `text`, with the
    /// field's line when the text has it.
    pub fn at_field(
        file: impl Into<String>,
        text: &str,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> ProblemError {
        let field = field.into();
        ProblemError {
            file: file.into(),
            line: location::line_of_path(text, &field),
            column: None,
            field,
            message: message.into(),
        }
    }
}

impl Problem {
    /// Read and validate a problem file.
    pub fn load(path: &Path) -> Result<Problem, ProblemError> {
        Problem::load_with_source(path).map(|(problem, _)| problem)
    }

    /// Read and validate a problem file, and also return its text, so that later errors
    /// about the problem can name the line of a field ([`ProblemError::at_field`]).
    pub fn load_with_source(path: &Path) -> Result<(Problem, String), ProblemError> {
        let file = path.display().to_string();
        let text = read_text(path).map_err(|(line, message)| ProblemError {
            file: file.clone(),
            line,
            column: None,
            field: String::new(),
            message,
        })?;
        let mut problem = Problem::parse(&text, &file)?;
        problem.path = Some(path.to_path_buf());
        Ok((problem, text))
    }

    /// Parse and validate problem-file text; `file` names it in errors, which give the field
    /// and the line of the value.
    ///
    /// ```
    /// use flapsynth::Problem;
    ///
    /// let text = r#"
    /// name = "sketch"
    /// [mechanism]
    /// kind = "four_bar"
    /// crank_mm = 13
    /// coupler_mm = 64
    /// rocker_mm = 31
    /// ground_mm = 58
    /// ground_angle_deg = 90
    /// circuit = "crossed"
    ///
    /// [[constraints]]
    /// kind = "transmission_angle"
    /// min_deg = 40
    /// max_deg = 140
    /// "#;
    /// let problem = Problem::parse(text, "sketch.toml")?;
    /// assert_eq!(problem.name, "sketch");
    ///
    /// let bad = text.replace("crank_mm = 13", "crank_mm = -13");
    /// let error = Problem::parse(&bad, "sketch.toml").unwrap_err();
    /// assert!(error.to_string().starts_with("sketch.toml:5: mechanism.crank_mm:"), "{error}");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn parse(text: &str, file: &str) -> Result<Problem, ProblemError> {
        let error = |line, column, field: String, message: &str| ProblemError {
            file: file.into(),
            line,
            column,
            field,
            message: one_line(message),
        };
        if let Err(e) = toml_edit::ImDocument::parse(text) {
            let offset = e.span().map_or(0, |s| s.start);
            let message = location::syntax_error_message(text, offset, &one_line(e.message()));
            return Err(error(
                Some(location::line_of(text, offset)),
                Some(location::column_of(text, offset)),
                location::syntax_error_key(text, offset),
                &message,
            ));
        }
        if let Some((field, line, message)) =
            location::first_refused(text, limits::number_problem, limits::list_problem)
        {
            return Err(error(Some(line), None, field, &message));
        }
        let raw: ProblemFile = serde_path_to_error::deserialize(toml::Deserializer::new(text))
            .map_err(|e| {
                // The path names array entries by index where the span covers the whole array.
                let known = location::known_path(&e.path().to_string());
                let e = e.into_inner();
                let (field, line) = match e.span() {
                    Some(s) => {
                        let (field, line) =
                            location::error_field_within(text, s, e.message(), &known);
                        (field, Some(line))
                    }
                    None => (String::new(), None),
                };
                let message = match one_line(e.message()) {
                    m if m.is_empty() => "this value is not what the key takes".to_string(),
                    m => m,
                };
                // A missing key is named by its own path, on the line of the table that lacks it.
                let (field, message) = match message
                    .strip_prefix("missing field `")
                    .and_then(|rest| rest.split_once('`'))
                {
                    Some((missing, _)) if field.is_empty() => {
                        (missing.to_string(), MISSING_KEY.to_string())
                    }
                    Some((missing, _)) => (format!("{field}.{missing}"), MISSING_KEY.to_string()),
                    None => (field, message),
                };
                error(line, None, field, &message)
            })?;
        let at = |e: FieldError| ProblemError::at_field(file, text, e.field, e.message);
        // Whether the file writes the analysis frequency, which a design with its own clock
        // would leave unread.
        let frequency_written = toml_edit::ImDocument::parse(text)
            .ok()
            .and_then(|doc| doc.get("analysis")?.get("frequency_hz").map(|_| ()))
            .is_some();
        Problem::from_file(raw, frequency_written).map_err(at)
    }

    /// Validate the file as written and build its nominal model. A design that fixes its own
    /// cycle frequency (a flapped arm flaps at its section's `flap_frequency_hz`) leaves
    /// `[analysis] frequency_hz` unread, so a file that writes it (`frequency_written`) is
    /// refused: no number a file gives goes unused.
    fn from_file(raw: ProblemFile, frequency_written: bool) -> Result<Problem, FieldError> {
        let synthesis = raw
            .synthesis
            .as_ref()
            .map(|s| synthesis::synthesis_spec(s, &raw.mechanism))
            .transpose()?;
        let mut mechanism = raw.mechanism;
        if let (Some(spec), Some(four_bar)) = (&synthesis, mechanism.four_bar()) {
            // The section fits the four lengths (and the circuit): they are not written twice.
            for (key, value) in four_bar.lengths() {
                if !value.is_nan() {
                    return Err(field(
                        format!("mechanism.{key}"),
                        "the [synthesis] section fits this length: leave it out",
                    ));
                }
            }
            let fit = spec
                .synthesize()
                .map_err(|e| field("synthesis", e.to_string()))?;
            mechanism = MechanismSpec::FourBar(spec.apply(four_bar, &fit));
        }
        let mut problem = Problem {
            name: raw.name,
            description: raw.description,
            path: None,
            mechanism,
            analysis: raw.analysis,
            constraints: raw.constraints,
            optimize: raw.optimize,
            loads: None,
            sweep: raw.sweep,
            synthesis,
            map: raw.map,
            unfold_sweeps: raw.unfold_sweeps,
            simulation: raw.simulation,
            tolerance: None,
            target_path: raw.target_path,
        };
        problem.validate_settings()?;
        problem.tolerance = raw
            .tolerance
            .as_ref()
            .map(|t| {
                tolerance::tolerance_spec(
                    t,
                    &problem.mechanism,
                    problem.optimize.is_some(),
                    problem.optimize.as_ref().map_or(&[], |o| &o.variables[..]),
                )
            })
            .transpose()?;
        let model = problem.mechanism.build()?;
        if let (true, Some(clock)) = (frequency_written, model.clock_hz) {
            return Err(field(
                "analysis.frequency_hz",
                format!(
                    "this design runs at its own frequency ({clock} Hz, from [mechanism]): \
                     leave this out"
                ),
            ));
        }
        if let Some(simulation) = &problem.simulation {
            simulation.ornithopter(simulation::linkage_flap(simulation, &model)?)?;
        }
        problem.loads = match (&raw.wing, &raw.flight) {
            (Some(wing), Some(flight)) => Some(flight::load_spec(
                flight::LoadSections {
                    wing,
                    flight,
                    strip_theory: raw.strip_theory.as_ref(),
                    spring: raw.spring.as_ref(),
                    motor: raw.motor.as_ref(),
                    battery: raw.battery.as_ref(),
                },
                &model,
                problem.mechanism.kind(),
            )?),
            (None, None) if raw.spring.is_some() => {
                return Err(field(
                    "spring",
                    "a spring needs the [wing] and [flight] sections it is sized for",
                ))
            }
            (None, None) if raw.motor.is_some() || raw.battery.is_some() => {
                let at = if raw.motor.is_some() {
                    "motor"
                } else {
                    "battery"
                };
                return Err(field(
                    at,
                    "a drive train needs the [wing] and [flight] sections whose loads it drives",
                ));
            }
            (None, None) if raw.strip_theory.is_some() => {
                return Err(field(
                    "strip_theory",
                    "a [strip_theory] section needs the [wing] and [flight] it models",
                ));
            }
            (None, None) => None,
            (Some(_), None) => return Err(field("wing", "a [wing] needs a [flight] section")),
            (None, Some(_)) => return Err(field("flight", "a [flight] needs a [wing] section")),
        };
        if let Some(spec) = &problem.target_path {
            problem.analysis.target_path =
                Some(std::sync::Arc::new(target_path_of(spec, &problem, &model)?));
        }
        let (motion, mut nominal) = analyze_cycle(&model, problem.analysis.steps)
            .map_err(|e| field("mechanism", format!("nominal design: {e}")))?;
        if let Some(target) = &problem.analysis.target_path {
            crate::analysis::match_target(&model, &motion, &mut nominal, target, false);
        }
        problem.validate_against(&model, &nominal.figures)?;
        Ok(problem)
    }

    /// The file's own numbers: the name, the mechanism section, the sampling.
    fn validate_settings(&self) -> Result<(), FieldError> {
        if let Some(why) = name_problem(&self.name) {
            return Err(field("name", why));
        }
        self.mechanism.validate()?;
        if let Some(simulation) = &self.simulation {
            simulation.validate()?;
        }
        if !(3..=MAX_STEPS).contains(&self.analysis.steps) {
            return Err(field(
                "analysis.steps",
                format!(
                    "must be between 3 and {MAX_STEPS}, got {}",
                    self.analysis.steps
                ),
            ));
        }
        let f = self.analysis.frequency_hz;
        if !(f.is_finite() && f > 0.0) {
            return Err(field(
                "analysis.frequency_hz",
                format!("must be a positive frequency in Hz, got {f}"),
            ));
        }
        Ok(())
    }

    /// The unit of `objective` in this problem: its own, but none for the path error of a
    /// shape match (a plain number).
    pub fn objective_unit(&self, objective: Objective) -> &'static str {
        let shape = self
            .target_path
            .as_ref()
            .is_some_and(|t| t.mode == target_path::MatchKind::Shape);
        if objective == Objective::MinimizePathError && shape {
            ""
        } else {
            objective.unit()
        }
    }

    /// The cost of evaluating one design of this problem ([`limits::evaluation_cost`], with the
    /// target path's matching).
    pub fn evaluation_cost(&self) -> f64 {
        let model = self.mechanism.build().ok();
        let points = model.as_ref().map_or(0, |m| m.mechanism.point_count());
        let strips = self.loads.as_ref().map(|l| l.strips * l.wings);
        let integrated = model.as_ref().map_or(0.0, |m| {
            m.drive.integration_work(self.analysis.steps)
                + m.outputs
                    .passive_hand
                    .as_ref()
                    .map_or(0.0, |h| h.wing.work())
        });
        // A positional match measures every target against every side of the sampled path;
        // a shape match takes one descriptor step per sample.
        let matching = self.analysis.target_path.as_ref().map_or(0.0, |t| {
            let steps = self.analysis.steps as f64;
            match t.mode {
                crate::analysis::path_match::MatchMode::Position => steps * t.points.len() as f64,
                crate::analysis::path_match::MatchMode::Shape { .. } => steps,
            }
        });
        limits::evaluation_cost(self.analysis.steps, points, strips) + integrated + matching
    }

    /// The most work the problem's design search may do, in sample-evaluations (0 without a
    /// search).
    pub fn search_work(&self) -> f64 {
        self.optimize.as_ref().map_or(0.0, |opt| {
            let sorting = match opt.optimizer {
                OptimizerSpec::Nsga2 {
                    population,
                    generations,
                    ..
                } => limits::sorting_work(population, generations, opt.all_objectives().len()),
                _ => 0.0,
            };
            opt.optimizer.evaluation_budget(opt.variables.len())
                * self.evaluation_cost()
                * self.robust_factor()
                + sorting
        })
    }

    /// Evaluations one design of the search costs: 1, or with `[tolerance] robust_k` 1 plus
    /// the two of each toleranced dimension's central difference.
    pub fn robust_factor(&self) -> f64 {
        match &self.tolerance {
            Some(t) if t.robust_k.is_some() => 1.0 + 2.0 * t.dimensions.len() as f64,
            _ => 1.0,
        }
    }

    /// What the problem asks of its model: every constraint and the objective read figures
    /// the nominal design has (`figures`); the loads' constraints and objectives need `[wing]`
    /// and `[flight]`.
    fn validate_against(&self, model: &Model, figures: &Figures) -> Result<(), FieldError> {
        let kind = self.mechanism.kind();
        let sweep_points = self.sweep.as_ref().map_or(0, |s| {
            s.speed_m_s.len() + s.angle_of_attack_deg.len() + s.frequency_hz.len()
        });
        let analysis_work = self.evaluation_cost() * (1 + sweep_points) as f64;
        if analysis_work > limits::MAX_ANALYSIS_WORK {
            let at = if self.loads.is_some() {
                "flight.strips"
            } else {
                "analysis.steps"
            };
            return Err(field(
                at,
                format!(
                    "one analysis of this design (samples x (points + 4 x strips x wings), at \
                     every sweep point) is {analysis_work:.2e} sample-evaluations, more than \
                     the {:.0e} an analysis may do: lower analysis.steps or flight.strips",
                    limits::MAX_ANALYSIS_WORK
                ),
            ));
        }
        for (i, c) in self.constraints.iter().enumerate() {
            c.validate()
                .map_err(|m| field(format!("constraints[{i}]"), m.to_string()))?;
            let at = format!("constraints[{i}].kind");
            if c.needs_loads() && self.loads.is_none() {
                return Err(field(
                    at,
                    format!(
                        "'{}' needs the loads: give [wing] and [flight] sections",
                        c.label()
                    ),
                ));
            }
            if let Some(needs) = c.needs_drive_train() {
                let loads = self.loads.as_ref();
                let has_motor = loads.is_some_and(|l| l.drive_train.is_some());
                let has_battery =
                    loads.is_some_and(|l| l.drive_train.is_some_and(|d| d.battery.is_some()));
                let needs_battery = needs.contains("[battery]");
                if !has_motor || (needs_battery && !has_battery) {
                    return Err(field(at, format!("'{}' needs {needs}", c.label())));
                }
            }
            if let Constraint::PathError { max_mm, .. } = c {
                if let Some(why) = path_error_mismatch(self, max_mm.is_some()) {
                    return Err(field(at, format!("'{}' {why}", c.label())));
                }
            }
            for quantity in c.quantities() {
                match provision(model, figures, quantity) {
                    Provision::Yes => {}
                    Provision::Missing(hint) => {
                        return Err(field(at, format!("'{}' needs {hint}", c.label())))
                    }
                    Provision::No => {
                        return Err(field(
                            at,
                            format!("'{}' does not apply to a {kind} mechanism", c.label()),
                        ))
                    }
                }
            }
        }
        if let Some(opt) = &self.optimize {
            opt.validate_keys()?;
            for (index, objective) in opt.all_objectives().into_iter().enumerate() {
                let at = opt.objective_field(index);
                if objective.needs_loads() && self.loads.is_none() {
                    return Err(field(
                        at,
                        "needs the loads: give [wing] and [flight] sections",
                    ));
                }
                if let Some(needs) = objective.needs_drive_train() {
                    let train = self.loads.as_ref().and_then(|l| l.drive_train);
                    let needs_battery = needs.contains("[battery]");
                    if train.is_none()
                        || (needs_battery && train.is_some_and(|d| d.battery.is_none()))
                    {
                        return Err(field(at, format!("needs {needs}")));
                    }
                }
            }
            opt.validate(&self.mechanism, model, figures)?;
            let work = self.search_work();
            if work > limits::MAX_WORK {
                let evaluations = opt.optimizer.evaluation_budget(opt.variables.len());
                let message = match opt.optimizer {
                    OptimizerSpec::Nsga2 { .. } => format!(
                        "this search may make {evaluations:.3e} evaluations of {:.3e} \
                         sample-evaluations each and sort its generations, {work:.2e} in all, \
                         more than the {:.0e} one run may do: lower its population or \
                         generations, or analysis.steps",
                        self.evaluation_cost(),
                        limits::MAX_WORK
                    ),
                    _ => format!(
                        "this search may make {evaluations:.3e} evaluations of {:.3e} \
                         sample-evaluations each, {work:.2e} in all, more than the {:.0e} one \
                         run may do: lower its particles, iterations, starts or grid points, or \
                         analysis.steps",
                        self.evaluation_cost(),
                        limits::MAX_WORK
                    ),
                };
                return Err(field("optimize.optimizer", message));
            }
        }
        if let Some(map) = &self.map {
            map.validate(&self.mechanism)?;
            // `analyze` maps too: the map counts against one analysis' bound.
            let work = map.points() as f64 * self.evaluation_cost() * MAP_REFINEMENT_FACTOR;
            if work > limits::MAX_ANALYSIS_WORK {
                return Err(field(
                    "map.y.count",
                    format!(
                        "this map makes {} evaluations of {:.3e} sample-evaluations each \
                         (with its refinement), {work:.2e} in all, more than the {:.0e} an \
                         analysis may do: lower its counts or analysis.steps",
                        map.points(),
                        self.evaluation_cost(),
                        limits::MAX_ANALYSIS_WORK
                    ),
                ));
            }
        }
        let work =
            unfold_sweep::validate(&self.unfold_sweeps, &self.mechanism, self.analysis.steps)?;
        if work > limits::MAX_ANALYSIS_WORK {
            return Err(field(
                "unfold_sweep",
                format!(
                    "these sweeps make {} evaluations, {work:.2e} sample-evaluations in all, \
                     more than the {:.0e} an analysis may do: fewer values, wingbeats or strips",
                    unfold_sweep::points(&self.unfold_sweeps),
                    limits::MAX_ANALYSIS_WORK
                ),
            ));
        }
        if let Some(t) = &self.tolerance {
            // The builds, and the two central differences of each dimension.
            let evaluations = (t.samples + 1 + 2 * t.dimensions.len()) as f64;
            let work = evaluations * self.evaluation_cost();
            if work > limits::MAX_WORK {
                return Err(field(
                    "tolerance.samples",
                    format!(
                        "{} builds of {:.3e} sample-evaluations each are {work:.2e} in all, \
                         more than the {:.0e} one run may do: draw fewer",
                        t.samples,
                        self.evaluation_cost(),
                        limits::MAX_WORK
                    ),
                ));
            }
        }
        if let Some(sweep) = &self.sweep {
            if self.loads.is_none() {
                return Err(field(
                    "sweep",
                    "a sweep of the loads needs [wing] and [flight] sections",
                ));
            }
            sweep.validate()?;
        }
        Ok(())
    }
}

/// A map's work counted against the limit: its grid points plus the refinement of the
/// resonance along each line (at most about one more evaluation per point).
const MAP_REFINEMENT_FACTOR: f64 = 2.0;

/// What a key that must be given but is not gets said of it.
const MISSING_KEY: &str = "is required but missing";

/// The text of the problem file at `path`, or why it cannot be had (with the line, where one
/// is at fault): not there, a folder, more than [`limits::MAX_FILE_BYTES`], or not UTF-8 (a
/// binary file).
fn read_text(path: &Path) -> Result<String, (Option<usize>, String)> {
    use std::io::Read;
    let whole = |message: String| (None, message);
    let meta =
        std::fs::metadata(path).map_err(|e| whole(format!("cannot read: {}", io_reason(&e))))?;
    if meta.is_dir() {
        return Err(whole(
            "cannot read: it is a folder, not a problem file".into(),
        ));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(limits::MAX_FILE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(|e| whole(format!("cannot read: {}", io_reason(&e))))?;
    if bytes.len() as u64 > limits::MAX_FILE_BYTES {
        return Err(whole(format!(
            "cannot read: larger than {} bytes, too large for a problem file",
            limits::MAX_FILE_BYTES
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        let line = bytes_line(e.as_bytes(), e.utf8_error().valid_up_to());
        (
            Some(line),
            "not a text file: this line holds bytes that are not UTF-8, and a problem file is \
             TOML text"
                .to_string(),
        )
    })
}

/// 1-based line of byte `offset` in `bytes`.
fn bytes_line(bytes: &[u8], offset: usize) -> usize {
    bytes[..offset.min(bytes.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// An I/O error in words, without the operating system's error number.
fn io_reason(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "no such file".into(),
        std::io::ErrorKind::PermissionDenied => "permission denied".into(),
        _ => {
            let text = e.to_string();
            match text.split_once(" (os error") {
                Some((reason, _)) => reason.to_lowercase(),
                None => text,
            }
        }
    }
}

/// Whether a design gives figures of a quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Provision {
    /// It does.
    Yes,
    /// An output that would give them lacks what the problem must declare: this.
    Missing(&'static str),
    /// Not a quantity of this mechanism.
    No,
}

/// Why a path-error bound (on the RMS distance when `position`, else on the shape error) does
/// not fit `problem`'s `[target_path]`, or `None`.
pub(crate) fn path_error_mismatch(problem: &Problem, position: bool) -> Option<String> {
    let Some(target) = &problem.target_path else {
        return Some("needs a [target_path] section".into());
    };
    match (target.mode, position) {
        (target_path::MatchKind::Position, false) => Some(
            "bounds a shape error with max, but the [target_path] matches position: use max_mm"
                .into(),
        ),
        (target_path::MatchKind::Shape, true) => Some(
            "bounds an RMS distance with max_mm, but the [target_path] matches shape: use max"
                .into(),
        ),
        _ => None,
    }
}

/// The SI target of `spec` for `problem`'s design `model`: a crank that turns steadily (the
/// match solves the linkage at any crank angle over one turn), and the traced point it names.
fn target_path_of(
    spec: &target_path::TargetPathSpec,
    problem: &Problem,
    model: &Model,
) -> Result<crate::analysis::path_match::TargetPath, FieldError> {
    let target = spec.target(problem.analysis.steps)?;
    if !matches!(model.drive, crate::model::Drive::SteadyCrank) {
        return Err(field(
            "target_path",
            format!(
                "a target path is matched over one turn of a steadily turning crank; a {} \
                 design's cycle is not one",
                problem.mechanism.kind()
            ),
        ));
    }
    let traces = &model.outputs.traces;
    if crate::analysis::path_match::traced_point(&model.mechanism, traces, &target).is_none() {
        let names: Vec<&str> = traces.iter().map(|&p| model.mechanism.name(p)).collect();
        let why = match (&spec.point, names.is_empty()) {
            (_, true) => format!("a {} design traces no point", problem.mechanism.kind()),
            (Some(name), false) => format!(
                "'{name}' is not a traced point (traced: {})",
                names.join(", ")
            ),
            (None, false) => "the design has no traced point to match".to_string(),
        };
        let at = if spec.point.is_some() {
            "target_path.point"
        } else {
            "target_path"
        };
        return Err(field(at, why));
    }
    Ok(target)
}

/// Whether the design of `model`, whose figures are `figures`, gives figures of `quantity`:
/// the shape of its first traced path, or a figure of its table.
pub(crate) fn provision(model: &Model, figures: &Figures, quantity: &str) -> Provision {
    if quantity == "figure_eight" {
        return match (model.outputs.traces.is_empty(), model.outputs.traces_hint) {
            (false, _) => Provision::Yes,
            (true, Some(hint)) => Provision::Missing(hint),
            (true, None) => Provision::No,
        };
    }
    // A passive hand gives its unfolding figures, though a design that does not unfold lacks
    // them (and breaks what reads them).
    if model.outputs.passive_hand.is_some() && quantity.starts_with("unfold") {
        return Provision::Yes;
    }
    match figures.get(quantity).map(|f| &f.value) {
        None | Some(Value::Missing(None)) => Provision::No,
        Some(Value::Missing(Some(hint))) => Provision::Missing(hint),
        Some(_) => Provision::Yes,
    }
}

/// The longest problem name, bytes: the hidden working folders add about 40 bytes to it, and a
/// file name may have 255.
pub const MAX_NAME_BYTES: usize = 120;

/// Why `name` cannot name a report folder, or `None` when it can: non-empty, at most
/// [`MAX_NAME_BYTES`] bytes, no control characters, none of `/ \ : * ? " < > |`, not starting
/// with a dot and not starting or ending with white space.
pub fn name_problem(name: &str) -> Option<String> {
    if name.is_empty() {
        return Some("must not be empty (it names the report folder)".into());
    }
    if name.len() > MAX_NAME_BYTES {
        return Some(format!(
            "is {} bytes long, more than {MAX_NAME_BYTES} (it names the report folder)",
            name.len()
        ));
    }
    if let Some(c) = name.chars().find(|c| c.is_control()) {
        return Some(format!(
            "must not contain control characters such as {:?} (it names the report folder)",
            c
        ));
    }
    if let Some(c) = name.chars().find(|c| r#"/\:*?"<>|"#.contains(*c)) {
        return Some(format!(
            "must not contain '{c}' (it names the report folder, and no system allows all of / \\ : * ? \" < > | in one)"
        ));
    }
    if name.starts_with('.') {
        return Some("must not start with a dot (it names a visible report folder)".into());
    }
    if name.starts_with(char::is_whitespace) || name.ends_with(char::is_whitespace) {
        return Some("must not start or end with white space (it names the report folder)".into());
    }
    None
}

fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}
