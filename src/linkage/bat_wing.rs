//! The bat robot's wing skeleton of seed 000 (section 2.1, Table 1): a Watt six-bar (Watt II,
//! two four-bars in series sharing the ternary ground and the ternary humerus) that extends on
//! the downstroke and folds on the upstroke, as an instance of [`Mechanism`], with the
//! membrane's outline between body, arm and fingers.
//!
//! Wing plane: x outward along the span, y along the chord, positive toward the leading edge
//! (forward). Links and points:
//!
//! - ground (ternary): the drive crank's pivot P0 = (0, 0) at the flapping frame's origin, the
//!   shoulder P1 (the humerus pivot), the radius link's pivot P6, and the body membrane points
//!   P10 (front, beside the shoulder) and P11 (rear);
//! - crank P0-P7, turning counter-clockwise; P7 is the driving point;
//! - coupler P7-P5 (Arm2), P5 a lever point of the humerus: the first four-bar P0-P7-P5-P1;
//! - humerus (ternary) P1-P5-P2, the elbow P2 at Arm1 from the shoulder;
//! - radius link P6-P4 (Arm4), P4 a point of the forearm: the second four-bar P1-P2-P4-P6;
//! - forearm and hand (ternary, rigid) P2-P4-P3 with the wrist P3 at Arm3 from the elbow and
//!   the finger tips T1, T2, T3 at fixed spread angles from the forearm line P2 -> P3.
//!
//! Six links, seven revolute joints: F = 3 (6 - 1) - 2 x 7 = 1.
//!
//! The membrane outline runs P10, P1, P2, P3, T1, T2, T3, P11: from the body beside the
//! shoulder out along the leading edge (humerus and forearm) to the wrist, around the finger
//! tips, and back along the trailing edge to the body's rear point (the arm, hand and body
//! membranes as one surface; the seed's own outline P1 ... P6, P10 puts its P4 to P6 on the
//! trailing edge, which in this topology are joints inside the membrane).

use super::mechanism::{DefinitionError, Mechanism, MechanismBuilder, PointId};
use super::{direction, Branch, Vec2};

/// Dimensions of the bat wing, SI units (metres, radians).
#[derive(Debug, Clone, PartialEq)]
pub struct BatWing {
    /// P0-P7: the drive crank's radius.
    pub crank: f64,
    /// The shoulder P1 and the radius link's ground pivot P6 (P0 is the origin).
    pub shoulder: Vec2,
    pub radius_pivot: Vec2,
    /// Arm1 = P1-P2 (humerus), Arm2 = P7-P5 (coupler), Arm3 = P2-P3 (elbow to wrist),
    /// Arm4 = P6-P4 (radius link).
    pub arm1: f64,
    pub arm2: f64,
    pub arm3: f64,
    pub arm4: f64,
    /// P1-P5: the humerus lever the coupler drives, and the angle from P1 -> P5 to P1 -> P2
    /// (counter-clockwise).
    pub humerus_lever: f64,
    pub humerus_angle: f64,
    /// P2-P4: where the radius link holds the forearm, and the angle from P2 -> P4 to the
    /// forearm line P2 -> P3 (counter-clockwise).
    pub forearm_lever: f64,
    pub forearm_angle: f64,
    /// Finger lengths from the wrist P3 to T1, T2, T3 (Finger1, Finger2, Finger3), and their
    /// directions from the forearm line P2 -> P3 (counter-clockwise; negative: swept back).
    pub fingers: [f64; 3],
    pub finger_angles: [f64; 3],
    /// The body membrane points P10 (front) and P11 (rear).
    pub body_front: Vec2,
    pub body_rear: Vec2,
    /// Side of the directed line P7 -> P1 on which P5 lies, and of P2 -> P6 on which P4 lies.
    pub humerus_branch: Branch,
    pub radius_branch: Branch,
    /// Flapping: theta(t) = beat_amplitude sin(2 pi f t), with the crank geared to it at crank
    /// angle 2 pi f t + crank_phase (the crank angle measured from +x).
    pub beat_amplitude: f64,
    pub crank_phase: f64,
}

/// The mechanism and its named points.
#[derive(Debug, Clone)]
pub struct BatWingLinkage {
    pub mechanism: Mechanism,
    pub p0: PointId,
    pub p1: PointId,
    pub p2: PointId,
    pub p3: PointId,
    pub p4: PointId,
    pub p5: PointId,
    pub p6: PointId,
    pub p7: PointId,
    pub p10: PointId,
    pub p11: PointId,
    /// Finger tips T1, T2, T3.
    pub tips: [PointId; 3],
    /// The membrane outline, in order (closed: the last point joins the first).
    pub outline: Vec<PointId>,
    /// The wing skeleton (humerus and forearm-hand points): the span is the largest x of these.
    pub skeleton: Vec<PointId>,
}

impl BatWing {
    /// The first loop P0-P7-P5-P1 as a four-bar (crank, coupler, rocker, ground), whose
    /// Grashof class says whether the crank turns fully.
    pub fn drive_loop(&self) -> crate::analysis::GrashofTerms {
        crate::analysis::GrashofTerms::new(
            self.crank,
            self.arm2,
            self.humerus_lever,
            self.shoulder.norm(),
        )
    }

    /// The crank angle at flapping phase `2 pi f t` (radians).
    pub fn crank_angle_at_phase(&self, flap_phase: f64) -> f64 {
        flap_phase + self.crank_phase
    }

    /// The flapping angle at crank angle `crank_angle` (radians).
    pub fn flap_angle(&self, crank_angle: f64) -> f64 {
        self.beat_amplitude * (crank_angle - self.crank_phase).sin()
    }

    /// Build the six-bar. Point names: P0 ... P7, P10, P11, T1, T2, T3.
    pub fn linkage(&self) -> Result<BatWingLinkage, DefinitionError> {
        let mut b = MechanismBuilder::new();
        let p0 = b.fixed("P0", Vec2::zeros())?;
        let p1 = b.fixed("P1", self.shoulder)?;
        let p6 = b.fixed("P6", self.radius_pivot)?;
        let p10 = b.fixed("P10", self.body_front)?;
        let p11 = b.fixed("P11", self.body_rear)?;
        // The crank angle is the crank's direction from +x; the flapping phase is applied by
        // the analysis, so that an assembly error names the crank's own angle.
        let p7 = b.crank("P7", "P0", self.crank, 1.0, 0.0)?;
        let p5 = b.dyad(
            "P5",
            "P7",
            self.arm2,
            "P1",
            self.humerus_lever,
            self.humerus_branch,
        )?;
        let h = direction(self.humerus_angle) * self.arm1;
        let p2 = b.rigid("P2", "P1", "P5", h.x, h.y)?;
        let p4 = b.dyad(
            "P4",
            "P2",
            self.forearm_lever,
            "P6",
            self.arm4,
            self.radius_branch,
        )?;
        // In the frame of P2 -> P4: the wrist, then each tip from the wrist.
        let wrist = direction(self.forearm_angle) * self.arm3;
        let p3 = b.rigid("P3", "P2", "P4", wrist.x, wrist.y)?;
        let mut tips = Vec::with_capacity(3);
        for (k, (&length, &angle)) in self.fingers.iter().zip(&self.finger_angles).enumerate() {
            let tip = wrist + direction(self.forearm_angle + angle) * length;
            tips.push(b.rigid(&format!("T{}", k + 1), "P2", "P4", tip.x, tip.y)?);
        }
        b.link("ground", &["P0", "P1", "P6", "P10", "P11"]);
        b.link("crank", &["P0", "P7"]);
        b.link("coupler", &["P7", "P5"]);
        b.link("humerus", &["P1", "P5", "P2"]);
        b.link("radius", &["P6", "P4"]);
        b.link("forearm", &["P2", "P4", "P3", "T1", "T2", "T3"]);
        let mechanism = b.build()?;
        let tips = [tips[0], tips[1], tips[2]];
        Ok(BatWingLinkage {
            mechanism,
            p0,
            p1,
            p2,
            p3,
            p4,
            p5,
            p6,
            p7,
            p10,
            p11,
            tips,
            outline: vec![p10, p1, p2, p3, tips[0], tips[1], tips[2], p11],
            skeleton: vec![p1, p5, p2, p4, p3, tips[0], tips[1], tips[2]],
        })
    }
}

/// Twice the signed area enclosed by the closed polygon through `outline` (shoelace;
/// positive counter-clockwise).
pub fn twice_signed_area(outline: &[PointId], position: &[Vec2]) -> f64 {
    let n = outline.len();
    (0..n)
        .map(|i| {
            let (p, q) = (position[outline[i].0], position[outline[(i + 1) % n].0]);
            p.x * q.y - q.x * p.y
        })
        .sum()
}
