//! The four-bar flapping linkage as an instance of [`Mechanism`]: ground pivots O2 (crank) and
//! O4 (rocker), crank pin A, coupler-rocker joint B, and the wing-spar point T fixed to the
//! rocker. The crank angle is measured counter-clockwise from the ground line O2 -> O4.

use super::mechanism::{DefinitionError, Mechanism, MechanismBuilder, PointId, Pose};
use super::{angle_of, direction, line_acceleration, line_rate, pseudo_angle, Branch, Vec2};
use crate::analysis::extrema::Signal;
use serde::{Deserialize, Serialize};

/// The two assembly circuits of a four-bar. On the open circuit B lies to the left of the
/// directed line A -> O4 (coupler and ground do not cross in the usual drawing with O2 left of
/// O4 and the crank up); on the crossed circuit, to the right.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Circuit {
    Open,
    Crossed,
}

impl Circuit {
    pub fn branch(self) -> Branch {
        match self {
            Circuit::Open => Branch::Left,
            Circuit::Crossed => Branch::Right,
        }
    }
}

/// A named point fixed to the coupler (frame A -> B) or the rocker (frame O4 -> B), at
/// `along` on that line and `across` to its left, metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AttachedPoint {
    pub name: String,
    pub along: f64,
    pub across: f64,
}

/// Dimensions of a four-bar flapping linkage, SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct FourBar {
    pub crank: f64,
    pub coupler: f64,
    pub rocker: f64,
    pub ground: f64,
    /// Direction of the ground line O2 -> O4, counter-clockwise from horizontal (+x, toward
    /// the wing tip), radians.
    pub ground_angle: f64,
    pub circuit: Circuit,
    /// Direction of the wing spar O4 -> T relative to the rocker line O4 -> B, radians.
    pub spar_offset: f64,
    /// Distance O4 -> T, metres.
    pub wing_length: f64,
    pub coupler_points: Vec<AttachedPoint>,
    pub rocker_points: Vec<AttachedPoint>,
}

/// Which link of a four-bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FourBarLink {
    Crank,
    Coupler,
    Rocker,
    Ground,
}

impl FourBarLink {
    pub const ALL: [FourBarLink; 4] = [
        FourBarLink::Crank,
        FourBarLink::Coupler,
        FourBarLink::Rocker,
        FourBarLink::Ground,
    ];

    pub fn name(self) -> &'static str {
        match self {
            FourBarLink::Crank => "crank",
            FourBarLink::Coupler => "coupler",
            FourBarLink::Rocker => "rocker",
            FourBarLink::Ground => "ground",
        }
    }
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

    pub fn length(&self, link: FourBarLink) -> f64 {
        match link {
            FourBarLink::Crank => self.crank,
            FourBarLink::Coupler => self.coupler,
            FourBarLink::Rocker => self.rocker,
            FourBarLink::Ground => self.ground,
        }
    }

    /// The solver for these dimensions.
    pub fn linkage(&self) -> Result<FourBarLinkage, DefinitionError> {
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
        let mut coupler = vec!["A".to_string(), "B".to_string()];
        for p in &self.coupler_points {
            b.rigid(&p.name, "A", "B", p.along, p.across)?;
            coupler.push(p.name.clone());
        }
        let mut rocker = vec!["O4".to_string(), "B".to_string(), "T".to_string()];
        for p in &self.rocker_points {
            b.rigid(&p.name, "O4", "B", p.along, p.across)?;
            rocker.push(p.name.clone());
        }
        fn names(v: &[String]) -> Vec<&str> {
            v.iter().map(String::as_str).collect()
        }
        b.link("ground", &["O2", "O4"]);
        b.link("crank", &["O2", "A"]);
        b.link("coupler", &names(&coupler));
        b.link("rocker", &names(&rocker));
        let mechanism = b.build()?;
        // The flap angle's branch cut sits opposite the spar's direction at crank angle 0, so a
        // swing (always less than a half turn for a rocker) never crosses it.
        let mut position = vec![Vec2::zeros(); mechanism.point_count()];
        let spar_reference = match mechanism.solve_positions(0.0, &mut position) {
            Ok(()) => angle_of(&(position[tip.0] - position[o4.0])),
            Err(_) => 0.0,
        };
        Ok(FourBarLinkage {
            mechanism,
            o2,
            a,
            b: joint,
            o4,
            tip,
            coupler: self.coupler,
            rocker: self.rocker,
            spar_reference: direction(spar_reference),
        })
    }
}

/// A solved-for four-bar: the mechanism and the ids of its named joints.
#[derive(Debug, Clone)]
pub struct FourBarLinkage {
    pub mechanism: Mechanism,
    pub o2: PointId,
    pub a: PointId,
    pub b: PointId,
    pub o4: PointId,
    pub tip: PointId,
    coupler: f64,
    rocker: f64,
    /// Unit vector opposite the flap angle's branch cut.
    spar_reference: Vec2,
}

impl FourBarLinkage {
    /// Transmission angle: the angle at B between the coupler (B -> A) and the rocker
    /// (B -> O4), radians in [0, pi].
    #[inline]
    pub fn transmission_angle(&self, position: &[Vec2]) -> f64 {
        let b = position[self.b.0];
        let cos =
            (position[self.a.0] - b).dot(&(position[self.o4.0] - b)) / (self.coupler * self.rocker);
        cos.clamp(-1.0, 1.0).acos()
    }

    /// An increasing function of the transmission angle (-cos mu), for locating its extremes.
    #[inline]
    pub fn transmission_key(&self, position: &[Vec2]) -> f64 {
        let b = position[self.b.0];
        -(position[self.a.0] - b).dot(&(position[self.o4.0] - b))
    }

    /// Transmission angle with its first and second derivatives (from a solved pose).
    pub fn transmission_signal(&self, pose: &Pose) -> Signal {
        crate::analysis::signals::dyad_transmission_signal(&self.mechanism, self.b, pose)
            .expect("B is the four-bar's dyad")
    }

    /// The spar O4 -> T in the frame of the reference direction.
    #[inline]
    fn spar_from_reference(&self, position: &[Vec2]) -> Vec2 {
        let spar = position[self.tip.0] - position[self.o4.0];
        let r = self.spar_reference;
        Vec2::new(r.x * spar.x + r.y * spar.y, r.x * spar.y - r.y * spar.x)
    }

    /// Flap angle: direction of the wing spar O4 -> T above horizontal, radians, continuous
    /// over the swing (within half a turn of the spar's direction at crank angle 0).
    #[inline]
    pub fn flap_angle(&self, position: &[Vec2]) -> f64 {
        angle_of(&self.spar_reference) + angle_of(&self.spar_from_reference(position))
    }

    /// An increasing function of the flap angle, for locating its extremes.
    #[inline]
    pub fn flap_key(&self, position: &[Vec2]) -> f64 {
        pseudo_angle(&self.spar_from_reference(position))
    }

    /// Flap angle with its first and second derivatives (from a solved pose).
    pub fn flap_signal(&self, pose: &Pose) -> Signal {
        let (x, v, a) = (&pose.position, &pose.velocity, &pose.acceleration);
        let (o4, t) = (self.o4.0, self.tip.0);
        Signal {
            value: self.flap_angle(x),
            rate: line_rate(&x[o4], &x[t], &v[o4], &v[t]),
            curvature: line_acceleration(&x[o4], &x[t], &v[o4], &v[t], &a[o4], &a[t]),
        }
    }
}
