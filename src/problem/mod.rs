//! Problem files: the TOML schema (serde, unknown keys rejected), validation with errors that
//! name the field and its line, and the conversion from file units (mm, deg, Hz) to SI, done
//! once, here.

/// The design parameters of a mechanism section whose parameters are plain `f64` fields,
/// declared once with the check each must pass (`positive` for a length, `finite` for any
/// other number): their names (`PARAMETERS`), access by name (`parameter`,
/// `parameter_mut`) and `check_parameters`.
macro_rules! design_parameters {
    ($spec:ty { $($name:ident: $check:ident),* $(,)? }) => {
        impl $spec {
            pub const PARAMETERS: &'static [&'static str] = &[$(stringify!($name)),*];

            pub fn parameter(&self, name: &str) -> Option<f64> {
                match name {
                    $(stringify!($name) => Some(self.$name),)*
                    _ => None,
                }
            }

            pub(super) fn parameter_mut(&mut self, name: &str) -> Option<&mut f64> {
                match name {
                    $(stringify!($name) => Some(&mut self.$name),)*
                    _ => None,
                }
            }

            /// Each parameter passes its declared check.
            fn check_parameters(&self) -> Result<(), super::FieldError> {
                $(super::$check(stringify!($name), self.$name)?;)*
                Ok(())
            }
        }
    };
}

pub mod bat_wing;
pub mod flight;
pub mod fold_wing;
pub mod linkage;
pub mod location;
pub mod synthesis;

pub use bat_wing::BatWingSpec;
pub use flight::{FlightSpec, LoadSpec, SpringSpec, SweepSpec, WingSpec};
pub use fold_wing::FoldWingSpec;
pub use linkage::LinkageSpec;
pub use synthesis::SynthesisSpec;

use crate::constraints::Constraint;
use crate::linkage::fourbar::{AttachedPoint, Circuit, FourBar};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};

/// A validated problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub name: String,
    pub description: String,
    /// The file it came from, if any.
    pub path: Option<PathBuf>,
    pub mechanism: MechanismSpec,
    pub analysis: AnalysisSettings,
    pub constraints: Vec<Constraint>,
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

/// A mechanism's nominal dimensions in file units (`kind = "..."`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MechanismSpec {
    FourBar(FourBarSpec),
    FoldWing(FoldWingSpec),
    BatWing(BatWingSpec),
    /// Any linkage, written point by point.
    Linkage(LinkageSpec),
}

/// A four-bar flapping linkage, file units. The four lengths may be left out (read as NaN)
/// only where a `[synthesis]` section fits them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FourBarSpec {
    #[serde(default = "unset_length")]
    pub crank_mm: f64,
    #[serde(default = "unset_length")]
    pub coupler_mm: f64,
    #[serde(default = "unset_length")]
    pub rocker_mm: f64,
    #[serde(default = "unset_length")]
    pub ground_mm: f64,
    /// Direction of the ground line O2 -> O4 from horizontal (toward the wing tip), deg.
    #[serde(default)]
    pub ground_angle_deg: f64,
    #[serde(default = "default_circuit")]
    pub circuit: Circuit,
    /// Direction of the wing spar relative to the rocker line O4 -> B, deg.
    #[serde(default)]
    pub spar_offset_deg: f64,
    /// Distance from O4 to the wing-spar point T (default: the rocker length), mm.
    #[serde(default)]
    pub wing_length_mm: Option<f64>,
    #[serde(default)]
    pub coupler_points: Vec<PointSpec>,
    #[serde(default)]
    pub rocker_points: Vec<PointSpec>,
}

fn unset_length() -> f64 {
    f64::NAN
}

fn default_circuit() -> Circuit {
    Circuit::Open
}

/// A named point fixed to a link: `along_mm` on the link's line, `across_mm` to its left.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    pub name: String,
    pub along_mm: f64,
    #[serde(default)]
    pub across_mm: f64,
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

/// The design search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizeSpec {
    pub objective: Objective,
    pub variables: Vec<Variable>,
    pub optimizer: OptimizerSpec,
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
}

impl Objective {
    pub fn maximizes(self) -> bool {
        matches!(
            self,
            Objective::MaximizeFlapRange | Objective::MaximizeMeanLift
        )
    }

    /// Whether the objective reads the loads (and so needs `[wing]` and `[flight]`).
    pub fn needs_loads(self) -> bool {
        matches!(
            self,
            Objective::MinimizeMeanPositivePower
                | Objective::MinimizePeakTorque
                | Objective::MaximizeMeanLift
        )
    }

    /// Whether the objective means anything for a mechanism of this kind (the bat wing's
    /// flapping is prescribed, so it has no flap range to maximise and no crank driving it).
    pub fn applies_to(self, kind: &str) -> bool {
        match self {
            Objective::MinimizeTransmissionDeviation | Objective::MaximizeMeanLift => true,
            Objective::MaximizeFlapRange
            | Objective::MinimizeMeanPositivePower
            | Objective::MinimizePeakTorque => kind != "bat_wing",
        }
    }

    /// The objective's unit.
    pub fn unit(self) -> &'static str {
        match self {
            Objective::MaximizeFlapRange | Objective::MinimizeTransmissionDeviation => "deg",
            Objective::MinimizeMeanPositivePower => "W",
            Objective::MinimizePeakTorque => "N m",
            Objective::MaximizeMeanLift => "N",
        }
    }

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
    pub name: String,
    pub min: f64,
    pub max: f64,
}

/// The optimiser and its settings (`kind = "..."`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum OptimizerSpec {
    /// Every point of an equally spaced grid (the seed's own method), best one polished by
    /// Nelder-Mead when `polish`.
    Grid {
        #[serde(default = "default_grid_points")]
        points_per_variable: usize,
        #[serde(default = "default_true")]
        polish: bool,
    },
    /// Nelder-Mead from `starts` seeded random points.
    NelderMead {
        #[serde(default = "default_starts")]
        starts: usize,
        #[serde(default = "default_nm_iterations")]
        max_iterations: u64,
    },
    /// Particle swarm, best particle polished by Nelder-Mead when `polish`.
    ParticleSwarm {
        #[serde(default = "default_particles")]
        particles: usize,
        #[serde(default = "default_pso_iterations")]
        iterations: u64,
        #[serde(default = "default_one")]
        starts: usize,
        #[serde(default = "default_true")]
        polish: bool,
    },
    /// The hybrid genetic-algorithm / particle swarm (GPSO, adaptive inertia and mutation),
    /// best particle polished by Nelder-Mead when `polish`.
    Gpso {
        #[serde(default = "default_particles")]
        particles: usize,
        #[serde(default = "default_pso_iterations")]
        iterations: u64,
        #[serde(default = "default_one")]
        starts: usize,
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
    pub fn name(&self) -> &'static str {
        match self {
            OptimizerSpec::Grid { .. } => "grid",
            OptimizerSpec::NelderMead { .. } => "nelder_mead",
            OptimizerSpec::ParticleSwarm { .. } => "particle_swarm",
            OptimizerSpec::Gpso { .. } => "gpso",
        }
    }
}

/// A problem-file error: the file, the line where known, the field, and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct ProblemError {
    pub file: String,
    pub line: Option<usize>,
    pub field: String,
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
#[derive(Debug, Clone, PartialEq)]
pub struct FieldError {
    pub field: String,
    pub message: String,
}

fn field(field: impl Into<String>, message: impl Into<String>) -> FieldError {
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

    /// Parse and validate problem-file text; `file` names it in errors.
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
        let loads = match (&raw.wing, &raw.flight) {
            (Some(wing), Some(flight)) => Some(
                flight::load_spec(wing, flight, raw.spring.as_ref(), raw.mechanism.kind())
                    .map_err(at)?,
            ),
            (None, None) if raw.spring.is_some() => {
                return Err(at(field(
                    "spring",
                    "a spring needs the [wing] and [flight] sections it is sized for",
                )))
            }
            (None, None) => None,
            (Some(_), None) => return Err(at(field("wing", "a [wing] needs a [flight] section"))),
            (None, Some(_)) => {
                return Err(at(field("flight", "a [flight] needs a [wing] section")))
            }
        };
        let synthesis = raw
            .synthesis
            .as_ref()
            .map(|s| synthesis::synthesis_spec(s, raw.mechanism.kind()))
            .transpose()
            .map_err(at)?;
        let mut mechanism = raw.mechanism;
        if let (Some(spec), MechanismSpec::FourBar(four_bar)) = (&synthesis, &mechanism) {
            // The section fits the four lengths (and the circuit): they are not written twice.
            for (key, value) in four_bar.lengths() {
                if !value.is_nan() {
                    return Err(at(field(
                        format!("mechanism.{key}"),
                        "the [synthesis] section fits this length: leave it out",
                    )));
                }
            }
            let fit = spec
                .synthesize()
                .map_err(|e| at(field("synthesis", e.to_string())))?;
            mechanism = MechanismSpec::FourBar(spec.apply(four_bar, &fit));
        }
        let problem = Problem {
            name: raw.name,
            description: raw.description,
            path: None,
            mechanism,
            analysis: raw.analysis,
            constraints: raw.constraints,
            optimize: raw.optimize,
            loads,
            sweep: raw.sweep,
            synthesis,
        };
        problem
            .validate()
            .map_err(|e| ProblemError::at_field(file, text, e.field, e.message))?;
        Ok(problem)
    }

    fn validate(&self) -> Result<(), FieldError> {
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
        if !(3..=100_000).contains(&self.analysis.steps) {
            return Err(field(
                "analysis.steps",
                format!("must be between 3 and 100000, got {}", self.analysis.steps),
            ));
        }
        let f = self.analysis.frequency_hz;
        if !(f.is_finite() && f > 0.0) {
            return Err(field(
                "analysis.frequency_hz",
                format!("must be a positive frequency in Hz, got {f}"),
            ));
        }
        for (i, c) in self.constraints.iter().enumerate() {
            c.validate()
                .map_err(|m| field(format!("constraints[{i}]"), m))?;
            if let MechanismSpec::Linkage(linkage) = &self.mechanism {
                let needs = match c {
                    Constraint::FlapUp { .. }
                    | Constraint::FlapDown { .. }
                    | Constraint::MinFlapRange { .. } => linkage
                        .wing
                        .is_none()
                        .then_some("a wing line (mechanism.wing = { from = ..., to = ... })"),
                    Constraint::FigureEight { .. } => linkage
                        .trace
                        .is_empty()
                        .then_some("a traced point (mechanism.trace = [\"...\"])"),
                    _ => None,
                };
                if let Some(what) = needs {
                    return Err(field(
                        format!("constraints[{i}].kind"),
                        format!("'{}' needs {what}", c.label()),
                    ));
                }
            }
            if !c.applies_to(self.mechanism.kind()) {
                return Err(field(
                    format!("constraints[{i}].kind"),
                    format!(
                        "'{}' does not apply to a {} mechanism",
                        c.label(),
                        self.mechanism.kind()
                    ),
                ));
            }
        }
        if let Some(opt) = &self.optimize {
            opt.validate(&self.mechanism)?;
            if opt.objective.needs_loads() && self.loads.is_none() {
                return Err(field(
                    "optimize.objective",
                    "needs the loads: give [wing] and [flight] sections",
                ));
            }
        }
        if let Some((i, c)) = self
            .constraints
            .iter()
            .enumerate()
            .find(|(_, c)| c.needs_loads() && self.loads.is_none())
        {
            return Err(field(
                format!("constraints[{i}].kind"),
                format!(
                    "'{}' needs the loads: give [wing] and [flight] sections",
                    c.label()
                ),
            ));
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
        if let (Some(_), MechanismSpec::Linkage(l)) = (&self.loads, &self.mechanism) {
            if l.wing.is_none() {
                return Err(field(
                    "wing",
                    "loads need the linkage's wing line (mechanism.wing = { from, to })",
                ));
            }
        }
        Ok(())
    }
}

fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn positive(name: &str, value: f64) -> Result<f64, FieldError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(field(
            format!("mechanism.{name}"),
            format!("must be a positive length in mm, got {value}"),
        ))
    }
}

fn finite(name: &str, value: f64) -> Result<f64, FieldError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(field(
            format!("mechanism.{name}"),
            format!("must be a finite number, got {value}"),
        ))
    }
}

impl MechanismSpec {
    fn validate(&self) -> Result<(), FieldError> {
        match self {
            MechanismSpec::FourBar(spec) => spec.validate(),
            MechanismSpec::FoldWing(spec) => spec.validate(),
            MechanismSpec::BatWing(spec) => spec.validate(),
            MechanismSpec::Linkage(spec) => spec.validate(),
        }
    }

    /// Names of the keys a design variable may set.
    pub fn parameter_names(&self) -> &'static [&'static str] {
        match self {
            MechanismSpec::FourBar(_) => &FourBarSpec::PARAMETERS,
            MechanismSpec::FoldWing(_) => FoldWingSpec::PARAMETERS,
            MechanismSpec::BatWing(_) => BatWingSpec::PARAMETERS,
            MechanismSpec::Linkage(_) => &[],
        }
    }

    /// Names of the keys a design variable may set.
    pub fn parameter_keys(&self) -> Vec<String> {
        match self {
            MechanismSpec::Linkage(spec) => spec.parameter_names(),
            _ => self
                .parameter_names()
                .iter()
                .map(|k| k.to_string())
                .collect(),
        }
    }

    /// A key's value in file units.
    pub fn parameter(&self, name: &str) -> Option<f64> {
        match self {
            MechanismSpec::FourBar(spec) => spec.parameter(name),
            MechanismSpec::FoldWing(spec) => spec.parameter(name),
            MechanismSpec::BatWing(spec) => spec.parameter(name),
            MechanismSpec::Linkage(spec) => spec.parameter(name),
        }
    }

    /// The same mechanism with one key changed.
    pub fn with_parameter(&self, name: &str, value: f64) -> Option<MechanismSpec> {
        match self {
            MechanismSpec::FourBar(spec) => {
                let mut s = spec.clone();
                *s.parameter_mut(name)? = value;
                Some(MechanismSpec::FourBar(s))
            }
            MechanismSpec::FoldWing(spec) => {
                let mut s = spec.clone();
                *s.parameter_mut(name)? = value;
                Some(MechanismSpec::FoldWing(s))
            }
            MechanismSpec::BatWing(spec) => {
                let mut s = spec.clone();
                *s.parameter_mut(name)? = value;
                Some(MechanismSpec::BatWing(s))
            }
            MechanismSpec::Linkage(spec) => {
                let mut s = spec.clone();
                *s.parameter_mut(name)? = value;
                Some(MechanismSpec::Linkage(s))
            }
        }
    }

    pub fn kind(&self) -> &'static str {
        match self {
            MechanismSpec::FourBar(_) => "four_bar",
            MechanismSpec::FoldWing(_) => "fold_wing",
            MechanismSpec::BatWing(_) => "bat_wing",
            MechanismSpec::Linkage(_) => "linkage",
        }
    }
}

impl FourBarSpec {
    pub const PARAMETERS: [&'static str; 7] = [
        "crank_mm",
        "coupler_mm",
        "rocker_mm",
        "ground_mm",
        "ground_angle_deg",
        "spar_offset_deg",
        "wing_length_mm",
    ];

    pub fn parameter(&self, name: &str) -> Option<f64> {
        Some(match name {
            "crank_mm" => self.crank_mm,
            "coupler_mm" => self.coupler_mm,
            "rocker_mm" => self.rocker_mm,
            "ground_mm" => self.ground_mm,
            "ground_angle_deg" => self.ground_angle_deg,
            "spar_offset_deg" => self.spar_offset_deg,
            "wing_length_mm" => self.wing_length_mm.unwrap_or(self.rocker_mm),
            _ => return None,
        })
    }

    fn parameter_mut(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "crank_mm" => &mut self.crank_mm,
            "coupler_mm" => &mut self.coupler_mm,
            "rocker_mm" => &mut self.rocker_mm,
            "ground_mm" => &mut self.ground_mm,
            "ground_angle_deg" => &mut self.ground_angle_deg,
            "spar_offset_deg" => &mut self.spar_offset_deg,
            "wing_length_mm" => {
                let current = self.wing_length_mm.unwrap_or(self.rocker_mm);
                self.wing_length_mm.insert(current)
            }
            _ => return None,
        })
    }

    /// The four link lengths with their keys.
    fn lengths(&self) -> [(&'static str, f64); 4] {
        [
            ("crank_mm", self.crank_mm),
            ("coupler_mm", self.coupler_mm),
            ("rocker_mm", self.rocker_mm),
            ("ground_mm", self.ground_mm),
        ]
    }

    fn validate(&self) -> Result<(), FieldError> {
        for (key, value) in self.lengths() {
            if value.is_nan() {
                return Err(field(
                    format!("mechanism.{key}"),
                    "missing or NaN: give the length in mm (or a [synthesis] section that \
                     fits it)",
                ));
            }
            positive(key, value)?;
        }
        finite("ground_angle_deg", self.ground_angle_deg)?;
        finite("spar_offset_deg", self.spar_offset_deg)?;
        if let Some(w) = self.wing_length_mm {
            positive("wing_length_mm", w)?;
        }
        let mut names = vec!["O2", "O4", "A", "B", "T"]
            .into_iter()
            .map(String::from)
            .collect::<Vec<_>>();
        for (list, points) in [
            ("coupler_points", &self.coupler_points),
            ("rocker_points", &self.rocker_points),
        ] {
            for (i, p) in points.iter().enumerate() {
                let at = |k: &str| format!("mechanism.{list}[{i}].{k}");
                if names.contains(&p.name) {
                    return Err(field(
                        at("name"),
                        format!("duplicate point name '{}'", p.name),
                    ));
                }
                names.push(p.name.clone());
                if !p.along_mm.is_finite() {
                    return Err(field(at("along_mm"), "must be finite"));
                }
                if !p.across_mm.is_finite() {
                    return Err(field(at("across_mm"), "must be finite"));
                }
            }
        }
        Ok(())
    }

    /// SI dimensions.
    pub fn to_four_bar(&self) -> FourBar {
        let mm = 1e-3;
        let points = |v: &[PointSpec]| {
            v.iter()
                .map(|p| AttachedPoint {
                    name: p.name.clone(),
                    along: p.along_mm * mm,
                    across: p.across_mm * mm,
                })
                .collect()
        };
        FourBar {
            crank: self.crank_mm * mm,
            coupler: self.coupler_mm * mm,
            rocker: self.rocker_mm * mm,
            ground: self.ground_mm * mm,
            ground_angle: self.ground_angle_deg.to_radians(),
            circuit: self.circuit,
            spar_offset: self.spar_offset_deg.to_radians(),
            wing_length: self.wing_length_mm.unwrap_or(self.rocker_mm) * mm,
            coupler_points: points(&self.coupler_points),
            rocker_points: points(&self.rocker_points),
        }
    }
}

impl OptimizeSpec {
    fn validate(&self, mechanism: &MechanismSpec) -> Result<(), FieldError> {
        if !self.objective.applies_to(mechanism.kind()) {
            return Err(field(
                "optimize.objective",
                format!(
                    "does not apply to a {} mechanism (its flapping is prescribed)",
                    mechanism.kind()
                ),
            ));
        }
        if let MechanismSpec::Linkage(linkage) = mechanism {
            if self.objective == Objective::MaximizeFlapRange && linkage.wing.is_none() {
                return Err(field(
                    "optimize.objective",
                    "a flap range needs a wing line (mechanism.wing = { from = ..., to = ... })",
                ));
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
        let bad = |k: &str, m: String| Err(field(format!("optimize.optimizer.{k}"), m));
        match self.optimizer {
            OptimizerSpec::Grid {
                points_per_variable,
                ..
            } => {
                let total = (points_per_variable as f64).powi(self.variables.len() as i32);
                if points_per_variable < 2 {
                    return bad(
                        "points_per_variable",
                        format!("must be at least 2, got {points_per_variable}"),
                    );
                }
                if total > 5e7 {
                    return bad(
                        "points_per_variable",
                        format!("{total:.0} grid points is more than 50 million"),
                    );
                }
            }
            OptimizerSpec::NelderMead {
                starts,
                max_iterations,
            } => {
                if starts == 0 {
                    return bad("starts", "must be at least 1".into());
                }
                if max_iterations == 0 {
                    return bad("max_iterations", "must be at least 1".into());
                }
            }
            OptimizerSpec::ParticleSwarm {
                particles,
                iterations,
                starts,
                ..
            }
            | OptimizerSpec::Gpso {
                particles,
                iterations,
                starts,
                ..
            } => {
                if particles < 2 {
                    return bad("particles", format!("must be at least 2, got {particles}"));
                }
                if iterations == 0 {
                    return bad("iterations", "must be at least 1".into());
                }
                if starts == 0 {
                    return bad("starts", "must be at least 1".into());
                }
            }
        }
        Ok(())
    }
}
