//! Any linkage written point by point (`kind = "linkage"`), as flapsynth solves every
//! mechanism: ground points, crank pins, RRR dyads and points fixed to a link, in solving
//! order, plus the rigid links that carry them and any gear meshes between links; an optional
//! wing line and traced points. Validation builds the mechanism, so a reference to an unknown
//! point, a duplicate name, a link missing where a placement assumes one, or a mobility other
//! than 1 is refused here, naming the point, link or count.

use super::{field, DesignParameters, FieldError, Kind};
use crate::linkage::mechanism::DefinitionError;
use crate::linkage::mobility::mobility;
use crate::linkage::{Branch, LineAngle, Mechanism, MechanismBuilder, Vec2};
use crate::model::{Flap, Model, Outputs, Panel, PanelLength, Wing};
use serde::{Deserialize, Serialize};

/// A linkage written point by point, file units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkageSpec {
    /// Every point, each placed from points before it.
    pub points: Vec<PointDefinition>,
    /// Rigid bodies, each listing the points it carries; the ground link carries the ground
    /// points.
    pub links: Vec<LinkDefinition>,
    /// Gear meshes between links (higher pairs).
    #[serde(default)]
    pub gears: Vec<GearDefinition>,
    /// Points whose paths the report draws and analyses; the first is the one a
    /// `figure_eight` constraint reads.
    #[serde(default)]
    pub trace: Vec<String>,
    /// The wing spar, if the linkage flaps one: flap angles are the direction of `from -> to`
    /// above horizontal (a right wing: the spar points toward +x).
    #[serde(default)]
    pub wing: Option<WingLine>,
}

/// How one point is placed (`place = "..."`), lengths in mm and angles in degrees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "place", rename_all = "snake_case", deny_unknown_fields)]
#[allow(missing_docs)]
pub enum PointDefinition {
    /// A ground point.
    Fixed { name: String, x_mm: f64, y_mm: f64 },
    /// A crank pin at `radius_mm` from `pivot`, at `ratio * crank angle + phase_deg`.
    Crank {
        name: String,
        pivot: String,
        radius_mm: f64,
        #[serde(default)]
        phase_deg: f64,
        #[serde(default = "unit_ratio")]
        ratio: f64,
    },
    /// An RRR dyad: `first_mm` from `first`, `second_mm` from `second`, on the `branch` side
    /// of the line `first -> second`.
    Dyad {
        name: String,
        first: String,
        first_mm: f64,
        second: String,
        second_mm: f64,
        branch: Branch,
    },
    /// A point of the link through `origin` and `toward`: `along_mm` on the line
    /// `origin -> toward` and `across_mm` to its left.
    Rigid {
        name: String,
        origin: String,
        toward: String,
        along_mm: f64,
        #[serde(default)]
        across_mm: f64,
    },
}

fn unit_ratio() -> f64 {
    1.0
}

/// A rigid link and the points it carries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkDefinition {
    /// The link's name.
    pub name: String,
    /// The points it carries.
    pub points: Vec<String>,
}

/// Two links that mesh as gears.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearDefinition {
    /// One link.
    pub first: String,
    /// The other.
    pub second: String,
}

/// A line between two points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WingLine {
    /// Its first point.
    pub from: String,
    /// Its second point.
    pub to: String,
}

impl PointDefinition {
    /// The point's name.
    pub fn name(&self) -> &str {
        match self {
            PointDefinition::Fixed { name, .. }
            | PointDefinition::Crank { name, .. }
            | PointDefinition::Dyad { name, .. }
            | PointDefinition::Rigid { name, .. } => name,
        }
    }

    /// The point's numbers by key, in file units.
    fn numbers_mut(&mut self) -> Vec<(&'static str, &mut f64)> {
        match self {
            PointDefinition::Fixed { x_mm, y_mm, .. } => vec![("x_mm", x_mm), ("y_mm", y_mm)],
            PointDefinition::Crank {
                radius_mm,
                phase_deg,
                ratio,
                ..
            } => vec![
                ("radius_mm", radius_mm),
                ("phase_deg", phase_deg),
                ("ratio", ratio),
            ],
            PointDefinition::Dyad {
                first_mm,
                second_mm,
                ..
            } => vec![("first_mm", first_mm), ("second_mm", second_mm)],
            PointDefinition::Rigid {
                along_mm,
                across_mm,
                ..
            } => vec![("along_mm", along_mm), ("across_mm", across_mm)],
        }
    }
}

/// Keys that must be positive lengths; every other number need only be finite.
const LENGTH_KEYS: [&str; 3] = ["radius_mm", "first_mm", "second_mm"];

impl DesignParameters for LinkageSpec {
    /// `<point>.<key>` for every number of every point, e.g. `B.first_mm` or `A.phase_deg`.
    fn parameter_keys(&self) -> Vec<String> {
        let mut copy = self.clone();
        copy.points
            .iter_mut()
            .flat_map(|p| {
                let name = p.name().to_string();
                p.numbers_mut()
                    .into_iter()
                    .map(move |(key, _)| format!("{name}.{key}"))
                    .collect::<Vec<_>>()
            })
            .collect()
    }

    fn parameter(&self, name: &str) -> Option<f64> {
        let mut copy = self.clone();
        copy.parameter_mut(name).map(|v| *v)
    }

    fn parameter_mut(&mut self, name: &str) -> Option<&mut f64> {
        let (point, key) = name.rsplit_once('.')?;
        let definition = self.points.iter_mut().find(|p| p.name() == point)?;
        definition
            .numbers_mut()
            .into_iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v)
    }
}

impl Kind for LinkageSpec {
    fn name(&self) -> &'static str {
        "linkage"
    }

    fn validate(&self) -> Result<(), FieldError> {
        let mut copy = self.clone();
        for (i, point) in copy.points.iter_mut().enumerate() {
            for (key, value) in point.numbers_mut() {
                let at = format!("mechanism.points[{i}].{key}");
                if !value.is_finite() {
                    return Err(field(at, format!("must be a finite number, got {value}")));
                }
                if LENGTH_KEYS.contains(&key) && *value <= 0.0 {
                    return Err(field(
                        at,
                        format!("must be a positive length in mm, got {value}"),
                    ));
                }
            }
        }
        if !self
            .points
            .iter()
            .any(|p| matches!(p, PointDefinition::Crank { .. }))
        {
            return Err(field(
                "mechanism.points",
                "a linkage needs a crank (a point with place = \"crank\") to drive it",
            ));
        }
        let mechanism = self.mechanism()?;
        let counts = mobility(&mechanism);
        let f = counts.degrees_of_freedom();
        if f != 1 {
            return Err(field(
                "mechanism.links",
                format!(
                    "the linkage has mobility {f}, not 1: {} links, {} revolute joints and {} gear \
                     meshes give F = 3 ({} - 1) - 2 x {} - {} = {f}",
                    counts.links,
                    counts.full_joints,
                    counts.half_joints,
                    counts.links,
                    counts.full_joints,
                    counts.half_joints
                ),
            ));
        }
        for (i, name) in self.trace.iter().enumerate() {
            if mechanism.id(name).is_none() {
                return Err(field(
                    format!("mechanism.trace[{i}]"),
                    format!("unknown point '{name}'"),
                ));
            }
        }
        if let Some(wing) = &self.wing {
            for (key, name) in [("from", &wing.from), ("to", &wing.to)] {
                if mechanism.id(name).is_none() {
                    return Err(field(
                        format!("mechanism.wing.{key}"),
                        format!("unknown point '{name}'"),
                    ));
                }
            }
            if wing.from == wing.to {
                return Err(field(
                    "mechanism.wing.to",
                    "the wing line needs two different points",
                ));
            }
        }
        Ok(())
    }

    fn build(&self) -> Result<Model, FieldError> {
        let mechanism = self.mechanism()?;
        let id = |name: &str| mechanism.id(name);
        let line = self
            .wing
            .as_ref()
            .and_then(|w| Some((id(&w.from)?, id(&w.to)?, w)));
        let wing_hint = "a wing line (mechanism.wing = { from = ..., to = ... })";
        let (wing, panels) = match line {
            Some((from, to, w)) => {
                let flap = Flap::Line(LineAngle::new(from, to, 0.0));
                (
                    Wing {
                        prefix: String::new(),
                        label: format!("the wing line {} -> {}", w.from, w.to),
                        flap,
                        mirror_hint: None,
                    },
                    vec![Panel {
                        name: "wing".into(),
                        flap,
                        length: PanelLength::Wing,
                        hinged: false,
                    }],
                )
            }
            None => (
                Wing {
                    prefix: String::new(),
                    label: "the wing line".into(),
                    flap: Flap::Undeclared(wing_hint),
                    mirror_hint: None,
                },
                Vec::new(),
            ),
        };
        let links: Vec<&str> = self.links.iter().map(|l| l.name.as_str()).collect();
        let description = format!(
            "a linkage written point by point ({} points; links {})",
            self.points.len(),
            links.join(", ")
        );
        let outputs = Outputs {
            wings: vec![wing],
            traces: self.trace.iter().filter_map(|n| id(n)).collect(),
            traces_hint: Some("a traced point (mechanism.trace = [\"...\"])"),
            panels,
            panels_hint: Some("the linkage's wing line (mechanism.wing = { from, to })"),
            ..Outputs::default()
        };
        Ok(Model::new(mechanism, outputs, description).with_note(
            "Crank angles are in degrees, counter-clockwise. A toggle is a dyad whose two links \
             fall in line (transmission angle 0° or 180°); the clearance is how far the loop's \
             transmission angle stays from one.",
        ))
    }
}

impl LinkageSpec {
    /// The mechanism in SI units; a definition error names the field it comes from.
    pub fn mechanism(&self) -> Result<Mechanism, FieldError> {
        let (mm, deg) = (1e-3, f64::to_radians);
        let mut builder = MechanismBuilder::new();
        let at_point =
            |i: usize, e: DefinitionError| field(format!("mechanism.points[{i}]"), e.to_string());
        for (i, point) in self.points.iter().enumerate() {
            let placed = match point {
                PointDefinition::Fixed { name, x_mm, y_mm } => {
                    builder.fixed(name, Vec2::new(x_mm * mm, y_mm * mm))
                }
                PointDefinition::Crank {
                    name,
                    pivot,
                    radius_mm,
                    phase_deg,
                    ratio,
                } => builder.crank(name, pivot, radius_mm * mm, *ratio, deg(*phase_deg)),
                PointDefinition::Dyad {
                    name,
                    first,
                    first_mm,
                    second,
                    second_mm,
                    branch,
                } => builder.dyad(name, first, first_mm * mm, second, second_mm * mm, *branch),
                PointDefinition::Rigid {
                    name,
                    origin,
                    toward,
                    along_mm,
                    across_mm,
                } => builder.rigid(name, origin, toward, along_mm * mm, across_mm * mm),
            };
            placed.map_err(|e| at_point(i, e))?;
        }
        for link in &self.links {
            let points: Vec<&str> = link.points.iter().map(String::as_str).collect();
            builder.link(&link.name, &points);
        }
        for gear in &self.gears {
            builder.gear(&gear.first, &gear.second);
        }
        builder.build().map_err(|e| self.locate(e))
    }

    /// The field a whole-mechanism definition error belongs to.
    fn locate(&self, error: DefinitionError) -> FieldError {
        let point_index = |name: &str| self.points.iter().position(|p| p.name() == name);
        let link_index = |name: &str| self.links.iter().position(|l| l.name == name);
        if let DefinitionError::UnknownPoint { point, missing } = &error {
            if let Some(i) = link_index(point) {
                return field(
                    format!("mechanism.links[{i}].points"),
                    format!("link '{point}' carries unknown point '{missing}'"),
                );
            }
        }
        let at = match &error {
            DefinitionError::UnknownPoint { point, .. } => {
                point_index(point).map(|i| format!("mechanism.points[{i}]"))
            }
            DefinitionError::DuplicateLink(name) => self
                .links
                .iter()
                .rposition(|l| &l.name == name)
                .map(|i| format!("mechanism.links[{i}].name")),
            DefinitionError::UnknownLink(name) => self
                .gears
                .iter()
                .position(|g| &g.first == name || &g.second == name)
                .map(|i| format!("mechanism.gears[{i}]")),
            DefinitionError::MissingLink { point, .. } => {
                point_index(point).map(|i| format!("mechanism.points[{i}]"))
            }
            _ => None,
        };
        field(at.unwrap_or_else(|| "mechanism".into()), error.to_string())
    }
}
