//! The model of one design: its linkage (points, links, gear meshes), how it is driven, and
//! the named outputs read off its motion (wing lines, relative angles, extents, areas,
//! coordinates, mirror gaps, traced points, load panels, link roles). A kind's builder makes
//! one; nothing after this stage knows which kind it came from.

mod outputs;

pub use outputs::{
    crank_loop, Area, Beat, Coordinate, Extent, Flap, MirrorGap, Outputs, Panel, PanelLength,
    PassiveHand, RelativeAngle, Wing,
};

use crate::linkage::{Mechanism, Pose, Vec2};
use std::fmt;

/// How a model moves.
///
/// A crank-driven kind is one crank turn sampled at equally spaced crank angles. A drive
/// whose motion is integrated yields the same sampled motion, with the crank state of each
/// sample (the angle of the linkage's input) taken from the integration instead of a steady
/// turn, and each sample's phase of the cycle as its angle.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Drive {
    /// Every crank pin follows one crank angle (geared cranks with their own ratio), which
    /// turns at a steady rate: the problem's flapping frequency.
    SteadyCrank,
    /// A wing turned by a sinusoidal torque through a torsion spring (seed 004): the crank
    /// angle is the stroke, integrated to its periodic steady state at the wing's own torque
    /// frequency.
    SpringWing(std::sync::Arc<crate::dynamics::spring_wing::SpringWing>),
    /// A crank rocked to and fro, `offset + amplitude sin(omega t)` (rad), at the problem's
    /// flapping frequency: a servo, or a flap prescribed as a sinusoid. Sample `k` is at
    /// phase `2 pi k / steps`.
    Rocking {
        /// rad.
        amplitude: f64,
        /// rad.
        offset: f64,
    },
}

/// The unit a figure is kept in (SI) and the unit it is shown in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Unit {
    /// Kept in radians, shown in degrees (`_deg`).
    Angle,
    /// Kept in metres, shown in millimetres (`_mm`).
    Length,
    /// Kept in m², shown in mm² (`_mm2`).
    Area,
    /// A plain number.
    Ratio,
    /// A whole number.
    Count,
    /// Newtons (`_N`).
    Force,
    /// Watts (`_W`).
    Power,
    /// Newton metres (`_Nm`).
    Torque,
    /// Newton metres per radian (`_Nm_per_rad`).
    Stiffness,
    /// Kept in rad/s, shown in turns per minute (`_rpm`).
    Speed,
    /// Hertz (`_hz`).
    Frequency,
    /// Amperes (`_A`).
    Current,
    /// Volts (`_V`).
    Voltage,
    /// Kept in seconds, shown in minutes (`_min`).
    Duration,
    /// Seconds (`_s`).
    Seconds,
    /// Kept in kg, shown in grams (`_g`).
    Mass,
    /// Radians per second squared (`_rad_per_s2`).
    AngularAcceleration,
    /// A name, not a number.
    Name,
}

impl Unit {
    /// A value kept in this unit, in the unit it is shown in.
    pub fn shown(self, value: f64) -> f64 {
        match self {
            Unit::Angle => value.to_degrees(),
            Unit::Length => value * 1e3,
            Unit::Area => value * 1e6,
            Unit::Speed => value * 60.0 / std::f64::consts::TAU,
            Unit::Duration => value / 60.0,
            Unit::Mass => value * 1e3,
            _ => value,
        }
    }

    /// The suffix of a JSON key in this unit ("_deg"; empty for plain numbers).
    pub fn suffix(self) -> &'static str {
        match self {
            Unit::Angle => "_deg",
            Unit::Length => "_mm",
            Unit::Area => "_mm2",
            Unit::Ratio | Unit::Count | Unit::Name => "",
            Unit::Force => "_N",
            Unit::Power => "_W",
            Unit::Torque => "_Nm",
            Unit::Stiffness => "_Nm_per_rad",
            Unit::Speed => "_rpm",
            Unit::Frequency => "_hz",
            Unit::Current => "_A",
            Unit::Voltage => "_V",
            Unit::Duration => "_min",
            Unit::Seconds => "_s",
            Unit::Mass => "_g",
            Unit::AngularAcceleration => "_rad_per_s2",
        }
    }

    /// The unit as a reader writes it ("deg", "mm²"; empty for plain numbers).
    pub fn symbol(self) -> &'static str {
        match self {
            Unit::Angle => "deg",
            Unit::Length => "mm",
            Unit::Area => "mm²",
            Unit::Ratio | Unit::Count | Unit::Name => "",
            Unit::Force => "N",
            Unit::Power => "W",
            Unit::Torque => "N m",
            Unit::Stiffness => "N m/rad",
            Unit::Speed => "rpm",
            Unit::Frequency => "Hz",
            Unit::Current => "A",
            Unit::Voltage => "V",
            Unit::Duration => "min",
            Unit::Seconds => "s",
            Unit::Mass => "g",
            Unit::AngularAcceleration => "rad/s²",
        }
    }

    /// Decimals a report prints a value of this unit with.
    pub fn decimals(self) -> usize {
        match self {
            Unit::Ratio => 4,
            Unit::Count | Unit::Speed | Unit::Name => 0,
            Unit::Area | Unit::Duration => 1,
            Unit::Torque | Unit::Stiffness | Unit::Seconds | Unit::Mass => 4,
            Unit::AngularAcceleration => 1,
            _ => 3,
        }
    }
}

/// A figure of a design known from its dimensions alone (a four-bar's link length, a
/// prescribed beat's amplitude), in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Constant {
    /// Its key, without the unit.
    pub key: String,
    /// What a reader calls it.
    pub label: String,
    /// Its unit.
    pub unit: Unit,
    /// Its value, SI.
    pub value: f64,
}

impl Constant {
    /// A constant figure.
    pub fn new(key: &str, label: &str, unit: Unit, value: f64) -> Self {
        Constant {
            key: key.into(),
            label: label.into(),
            unit,
            value,
        }
    }
}

/// One design as the stages after the builder see it.
#[derive(Debug, Clone)]
pub struct Model {
    /// The linkage: named points, each placed by one rule, and the links that carry them.
    pub mechanism: Mechanism,
    /// How it moves.
    pub drive: Drive,
    /// The cycle's frequency when the design itself fixes it (a flapped arm flaps at its
    /// section's frequency), Hz; `None`: the analysis's frequency. A motion's time and rates
    /// run on this clock.
    pub clock_hz: Option<f64>,
    /// What is read off its motion.
    pub outputs: Outputs,
    /// The mechanism in a phrase, for reports: "a four-bar flapping linkage (crossed circuit)".
    pub description: String,
    /// Facts of the design that are not numbers, for the dimensions table: ("circuit",
    /// "crossed").
    pub facts: Vec<(String, String)>,
    /// Figures known from the dimensions alone.
    pub constants: Vec<Constant>,
    /// What a reader of the figures should know of this mechanism (conventions, sides).
    pub notes: Vec<String>,
}

impl Model {
    /// A crank-driven model. Every line the outputs measure is referenced to its direction at
    /// crank angle 0, so that its angle is continuous over the swing (a mechanism that cannot
    /// be placed there keeps the default references, and fails when sampled).
    pub fn new(mechanism: Mechanism, mut outputs: Outputs, description: impl Into<String>) -> Self {
        let mut position = vec![Vec2::zeros(); mechanism.point_count()];
        if mechanism.solve_positions(0.0, &mut position).is_ok() {
            outputs.reference_lines(&position);
        }
        Model {
            mechanism,
            drive: Drive::SteadyCrank,
            clock_hz: None,
            outputs,
            description: description.into(),
            facts: Vec::new(),
            constants: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// The frequency a motion of this model runs at, Hz: its own clock, else `analysis_hz`.
    pub fn cycle_frequency_hz(&self, analysis_hz: f64) -> f64 {
        self.clock_hz.unwrap_or(analysis_hz)
    }

    /// The model with a note for readers of its figures.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }

    /// The model with a fact of the design added.
    pub fn with_fact(mut self, name: &str, value: impl Into<String>) -> Self {
        self.facts.push((name.into(), value.into()));
        self
    }

    /// The model with a constant figure added.
    pub fn with_constant(mut self, constant: Constant) -> Self {
        self.constants.push(constant);
        self
    }

    /// The pose at crank angle `angle` with rates per radian of crank angle; `None` where the
    /// mechanism cannot be placed.
    pub fn pose_at(&self, angle: f64) -> Option<Pose> {
        crate::linkage::signals::pose_per_radian(&self.mechanism, angle)
    }

    /// The role of each link, in the order of [`Mechanism::links`]: the outputs' roles where
    /// given, else the link's own name.
    pub fn link_roles(&self) -> Vec<&str> {
        self.mechanism
            .links()
            .iter()
            .enumerate()
            .map(|(i, link)| {
                self.outputs
                    .roles
                    .get(i)
                    .map_or(link.name.as_str(), String::as_str)
            })
            .collect()
    }
}

impl Drive {
    /// The work of integrating one cycle of `steps` samples, in sample-evaluations (0 for a
    /// crank turning steadily, whose cost the linkage's points and strips already count).
    pub fn integration_work(&self, steps: usize) -> f64 {
        match self {
            Drive::SteadyCrank | Drive::Rocking { .. } => 0.0,
            Drive::SpringWing(wing) => wing.work(steps),
        }
    }
}

impl fmt::Display for Drive {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Drive::SteadyCrank => f.write_str("a crank turning steadily"),
            Drive::SpringWing(_) => {
                f.write_str("a sinusoidal torque through a torsion spring, integrated")
            }
            Drive::Rocking { amplitude, offset } => write!(
                f,
                "a crank rocked sinusoidally, {:.3} deg about {:.3} deg",
                amplitude.to_degrees(),
                offset.to_degrees()
            ),
        }
    }
}
