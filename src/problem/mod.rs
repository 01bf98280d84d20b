//! Problem files: the TOML schema (serde, unknown keys rejected), validation with errors that
//! name the field and its line, and the conversion from file units (mm, deg, Hz) to SI, done
//! once, here. The `[mechanism]` section is one of the [`kinds`]; the problem is validated
//! against the model it builds, so a constraint or objective the model gives no figures for is
//! refused here.

pub mod flight;
pub mod kinds;
pub mod location;
pub mod search;
pub mod synthesis;

pub use flight::{FlightSpec, LoadSpec, SpringSpec, SweepSpec, WingSpec};
pub use kinds::{Kind, MechanismSpec};
pub use search::{Objective, OptimizeSpec, OptimizerSpec, Variable, FREQUENCY_VARIABLE};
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
    sweep: Option<SweepSpec>,
    synthesis: Option<synthesis::SynthesisFile>,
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
    /// The field's path (empty for the file as a whole).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ProblemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: ", self.file, line)?,
            None => write!(f, "{}: ", self.file)?,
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
        let text = std::fs::read_to_string(path).map_err(|e| ProblemError {
            file: file.clone(),
            line: None,
            field: String::new(),
            message: format!("cannot read: {e}"),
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
        let raw: ProblemFile = toml::from_str(text).map_err(|e| {
            let (field, line) = match e.span() {
                Some(s) => {
                    let (field, line) = location::error_field(text, s, e.message());
                    (field, Some(line))
                }
                None => (String::new(), None),
            };
            ProblemError {
                file: file.into(),
                line,
                field,
                message: one_line(e.message()),
            }
        })?;
        let at = |e: FieldError| ProblemError::at_field(file, text, e.field, e.message);
        Problem::from_file(raw).map_err(at)
    }

    /// Validate the file as written and build its nominal model.
    fn from_file(raw: ProblemFile) -> Result<Problem, FieldError> {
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
        };
        problem.validate_settings()?;
        let model = problem.mechanism.build()?;
        problem.loads = match (&raw.wing, &raw.flight) {
            (Some(wing), Some(flight)) => Some(flight::load_spec(
                wing,
                flight,
                raw.spring.as_ref(),
                &model,
                problem.mechanism.kind(),
            )?),
            (None, None) if raw.spring.is_some() => {
                return Err(field(
                    "spring",
                    "a spring needs the [wing] and [flight] sections it is sized for",
                ))
            }
            (None, None) => None,
            (Some(_), None) => return Err(field("wing", "a [wing] needs a [flight] section")),
            (None, Some(_)) => return Err(field("flight", "a [flight] needs a [wing] section")),
        };
        let (_, nominal) = analyze_cycle(&model, problem.analysis.steps)
            .map_err(|e| field("mechanism", format!("nominal design: {e}")))?;
        problem.validate_against(&model, &nominal.figures)?;
        Ok(problem)
    }

    /// The file's own numbers: the name, the mechanism section, the sampling.
    fn validate_settings(&self) -> Result<(), FieldError> {
        if self.name.trim().is_empty()
            || self.name.contains(['/', '\\'])
            || self.name.starts_with('.')
        {
            return Err(field(
                "name",
                "must be a plain, non-empty name (it names the report folder)",
            ));
        }
        self.mechanism.validate()?;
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

    /// What the problem asks of its model: every constraint and the objective read figures
    /// the nominal design has (`figures`); the loads' constraints and objectives need `[wing]`
    /// and `[flight]`.
    fn validate_against(&self, model: &Model, figures: &Figures) -> Result<(), FieldError> {
        let kind = self.mechanism.kind();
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
            if opt.objective.needs_loads() && self.loads.is_none() {
                return Err(field(
                    "optimize.objective",
                    "needs the loads: give [wing] and [flight] sections",
                ));
            }
            opt.validate(&self.mechanism, model, figures)?;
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
    match figures.get(quantity).map(|f| &f.value) {
        None | Some(Value::Missing(None)) => Provision::No,
        Some(Value::Missing(Some(hint))) => Provision::Missing(hint),
        Some(_) => Provision::Yes,
    }
}

fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}
