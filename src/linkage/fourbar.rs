//! The four-bar linkage as an instance of [`Mechanism`]: ground pivots O2 (crank) and O4
//! (rocker), crank pin A, coupler-rocker joint B, and the wing-spar point T fixed to the
//! rocker, with any further points fixed to the coupler or the rocker. The crank angle is
//! measured counter-clockwise from the ground line O2 -> O4.

use super::mechanism::{DefinitionError, Mechanism, MechanismBuilder, PointId};
use super::{direction, Branch, Vec2};
use serde::{Deserialize, Serialize};

/// The two assembly circuits of a four-bar. On the open circuit B lies to the left of the
/// directed line A -> O4 (coupler and ground do not cross in the usual drawing with O2 left of
/// O4 and the crank up); on the crossed circuit, to the right.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Circuit {
    /// B left of A -> O4.
    Open,
    /// B right of A -> O4.
    Crossed,
}

impl Circuit {
    /// The dyad branch of B.
    pub fn branch(self) -> Branch {
        match self {
            Circuit::Open => Branch::Left,
            Circuit::Crossed => Branch::Right,
        }
    }

    /// "open" or "crossed".
    pub fn name(self) -> &'static str {
        match self {
            Circuit::Open => "open",
            Circuit::Crossed => "crossed",
        }
    }
}

/// A named point fixed to the coupler (frame A -> B) or the rocker (frame O4 -> B), at
/// `along` on that line and `across` to its left, metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AttachedPoint {
    /// The point's name.
    pub name: String,
    /// Along the link's line, m.
    pub along: f64,
    /// To the line's left, m.
    pub across: f64,
}

/// Dimensions of a four-bar flapping linkage, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct FourBar {
    /// O2-A, m.
    pub crank: f64,
    /// A-B, m.
    pub coupler: f64,
    /// O4-B, m.
    pub rocker: f64,
    /// O2-O4, m.
    pub ground: f64,
    /// Direction of the ground line O2 -> O4, counter-clockwise from horizontal (+x, toward
    /// the wing tip), radians.
    pub ground_angle: f64,
    /// Which side of A -> O4 the joint B takes.
    pub circuit: Circuit,
    /// Direction of the wing spar O4 -> T relative to the rocker line O4 -> B, radians.
    pub spar_offset: f64,
    /// Distance O4 -> T, metres.
    pub wing_length: f64,
    /// Points fixed to the coupler.
    pub coupler_points: Vec<AttachedPoint>,
    /// Points fixed to the rocker.
    pub rocker_points: Vec<AttachedPoint>,
}

/// A four-bar's mechanism and the ids of its named joints.
#[derive(Debug, Clone)]
pub struct FourBarMechanism {
    /// The solver.
    pub mechanism: Mechanism,
    /// Crank pivot.
    pub o2: PointId,
    /// Crank pin.
    pub a: PointId,
    /// Coupler-rocker joint.
    pub b: PointId,
    /// Rocker pivot.
    pub o4: PointId,
    /// Wing-spar point.
    pub tip: PointId,
}

impl FourBar {
    /// A plain four-bar: wing spar along the rocker, as long as the rocker.
    pub fn new(
        crank: f64,
        coupler: f64,
        rocker: f64,
        ground: f64,
        ground_angle: f64,
        circuit: Circuit,
    ) -> Self {
        FourBar {
            crank,
            coupler,
            rocker,
            ground,
            ground_angle,
            circuit,
            spar_offset: 0.0,
            wing_length: rocker,
            coupler_points: Vec::new(),
            rocker_points: Vec::new(),
        }
    }

    /// The mechanism for these dimensions: O2, O4, A, B, T, then the coupler's and the rocker's
    /// points; links ground, crank, coupler and rocker.
    pub fn mechanism(&self) -> Result<FourBarMechanism, DefinitionError> {
        let mut b = MechanismBuilder::new();
        let o2 = b.fixed("O2", Vec2::zeros())?;
        let o4 = b.fixed("O4", direction(self.ground_angle) * self.ground)?;
        let a = b.crank("A", "O2", self.crank, 1.0, self.ground_angle)?;
        let joint = b.dyad(
            "B",
            "A",
            self.coupler,
            "O4",
            self.rocker,
            self.circuit.branch(),
        )?;
        let (c, s) = (self.spar_offset.cos(), self.spar_offset.sin());
        let tip = b.rigid("T", "O4", "B", self.wing_length * c, self.wing_length * s)?;
        let mut coupler = vec!["A", "B"];
        for p in &self.coupler_points {
            b.rigid(&p.name, "A", "B", p.along, p.across)?;
            coupler.push(&p.name);
        }
        let mut rocker = vec!["O4", "B", "T"];
        for p in &self.rocker_points {
            b.rigid(&p.name, "O4", "B", p.along, p.across)?;
            rocker.push(&p.name);
        }
        b.link("ground", &["O2", "O4"]);
        b.link("crank", &["O2", "A"]);
        b.link("coupler", &coupler);
        b.link("rocker", &rocker);
        Ok(FourBarMechanism {
            mechanism: b.build()?,
            o2,
            a,
            b: joint,
            o4,
            tip,
        })
    }
}
