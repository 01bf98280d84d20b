//! The bat robot's wing skeleton of seed 000 (section 2.1, Table 1, `kind = "bat_wing"`): its
//! section in mm and deg and its model, a Watt six-bar (Watt II, two four-bars in series
//! sharing the ternary ground and the ternary humerus) that extends on the downstroke and folds
//! on the upstroke, with the membrane's outline between body, arm and fingers. The flapping
//! beat itself is prescribed: the crank is geared to it, and the six-bar only morphs the wing.
//!
//! Wing plane: x outward along the span, y along the chord, positive toward the leading edge
//! (forward). Links and points:
//!
//! - ground (ternary): the drive crank's pivot P0 = (0, 0), the shoulder P1 (the humerus
//!   pivot), the radius link's pivot P6, and the body membrane points P10 (front, beside the
//!   shoulder) and P11 (rear);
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

use super::{branch_name, definition, design_parameters, field, FieldError, Kind};
use crate::linkage::{direction, Branch, MechanismBuilder, Vec2};
use crate::model::{
    Area, Beat, Coordinate, Extent, Flap, Model, Outputs, Panel, PanelLength, Wing,
};
use serde::{Deserialize, Serialize};

/// A bat wing, file units. See [`BatWing`] for the geometry (wing plane: x outward along the
/// span, y forward along the chord; the crank pivot P0 at the origin).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct BatWingSpec {
    /// P0-P7.
    pub crank_mm: f64,
    /// The shoulder P1 and the radius link's ground pivot P6.
    pub shoulder_x_mm: f64,
    pub shoulder_y_mm: f64,
    pub radius_pivot_x_mm: f64,
    pub radius_pivot_y_mm: f64,
    /// Arm1 = P1-P2, Arm2 = P7-P5, Arm3 = P2-P3, Arm4 = P6-P4 (seed 000, Table 1).
    pub arm1_mm: f64,
    pub arm2_mm: f64,
    pub arm3_mm: f64,
    pub arm4_mm: f64,
    /// P1-P5, and the angle from P1 -> P5 to P1 -> P2.
    pub humerus_lever_mm: f64,
    pub humerus_angle_deg: f64,
    /// P2-P4, and the angle from P2 -> P4 to P2 -> P3.
    pub forearm_lever_mm: f64,
    pub forearm_angle_deg: f64,
    /// Finger1..3: wrist P3 to tips T1..T3, and their directions from the forearm line.
    pub finger1_mm: f64,
    pub finger2_mm: f64,
    pub finger3_mm: f64,
    pub finger1_angle_deg: f64,
    pub finger2_angle_deg: f64,
    pub finger3_angle_deg: f64,
    /// Body membrane points P10 (front) and P11 (rear).
    pub body_front_x_mm: f64,
    pub body_front_y_mm: f64,
    pub body_rear_x_mm: f64,
    pub body_rear_y_mm: f64,
    /// Side of P7 -> P1 for P5, and of P2 -> P6 for P4.
    #[serde(default = "default_left")]
    pub humerus_branch: Branch,
    #[serde(default = "default_left")]
    pub radius_branch: Branch,
    /// Flapping amplitude A of theta(t) = A sin(2 pi f t), deg.
    pub beat_amplitude_deg: f64,
    /// Crank angle (from +x) at the start of the beat, theta = 0 rising: the crank is at
    /// 2 pi f t + crank_phase, deg.
    #[serde(default)]
    pub crank_phase_deg: f64,
}

fn default_left() -> Branch {
    Branch::Left
}

// The keys a design variable may set, each with the check it must pass.
design_parameters! {
    BatWingSpec {
        crank_mm: positive,
        shoulder_x_mm: finite,
        shoulder_y_mm: finite,
        radius_pivot_x_mm: finite,
        radius_pivot_y_mm: finite,
        arm1_mm: positive,
        arm2_mm: positive,
        arm3_mm: positive,
        arm4_mm: positive,
        humerus_lever_mm: positive,
        humerus_angle_deg: finite,
        forearm_lever_mm: positive,
        forearm_angle_deg: finite,
        finger1_mm: positive,
        finger2_mm: positive,
        finger3_mm: positive,
        finger1_angle_deg: finite,
        finger2_angle_deg: finite,
        finger3_angle_deg: finite,
        body_front_x_mm: finite,
        body_front_y_mm: finite,
        body_rear_x_mm: finite,
        body_rear_y_mm: finite,
        beat_amplitude_deg: finite,
        crank_phase_deg: finite,
    }
}

/// Dimensions of the bat wing, SI units (metres, radians).
#[derive(Debug, Clone, PartialEq)]
#[allow(missing_docs)]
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

impl BatWingSpec {
    /// SI dimensions.
    pub fn to_bat_wing(&self) -> BatWing {
        let (mm, deg) = (1e-3, f64::to_radians);
        let point = |x: f64, y: f64| Vec2::new(x * mm, y * mm);
        BatWing {
            crank: self.crank_mm * mm,
            shoulder: point(self.shoulder_x_mm, self.shoulder_y_mm),
            radius_pivot: point(self.radius_pivot_x_mm, self.radius_pivot_y_mm),
            arm1: self.arm1_mm * mm,
            arm2: self.arm2_mm * mm,
            arm3: self.arm3_mm * mm,
            arm4: self.arm4_mm * mm,
            humerus_lever: self.humerus_lever_mm * mm,
            humerus_angle: deg(self.humerus_angle_deg),
            forearm_lever: self.forearm_lever_mm * mm,
            forearm_angle: deg(self.forearm_angle_deg),
            fingers: [self.finger1_mm, self.finger2_mm, self.finger3_mm].map(|l| l * mm),
            finger_angles: [
                self.finger1_angle_deg,
                self.finger2_angle_deg,
                self.finger3_angle_deg,
            ]
            .map(deg),
            body_front: point(self.body_front_x_mm, self.body_front_y_mm),
            body_rear: point(self.body_rear_x_mm, self.body_rear_y_mm),
            humerus_branch: self.humerus_branch,
            radius_branch: self.radius_branch,
            beat_amplitude: deg(self.beat_amplitude_deg),
            crank_phase: deg(self.crank_phase_deg),
        }
    }
}

impl Kind for BatWingSpec {
    fn name(&self) -> &'static str {
        "bat_wing"
    }

    fn validate(&self) -> Result<(), FieldError> {
        self.check_parameters()?;
        let a = self.beat_amplitude_deg;
        if !(a.is_finite() && (0.0..=90.0).contains(&a)) {
            return Err(field(
                "mechanism.beat_amplitude_deg",
                format!("must be between 0 and 90 deg, got {a}"),
            ));
        }
        if self.shoulder_x_mm == 0.0 && self.shoulder_y_mm == 0.0 {
            return Err(field(
                "mechanism.shoulder_x_mm",
                "the shoulder P1 must not coincide with the crank pivot P0 at the origin",
            ));
        }
        if self.radius_pivot_x_mm == self.shoulder_x_mm
            && self.radius_pivot_y_mm == self.shoulder_y_mm
        {
            return Err(field(
                "mechanism.radius_pivot_x_mm",
                "the radius link's pivot P6 must not coincide with the shoulder P1",
            ));
        }
        Ok(())
    }

    fn build(&self) -> Result<Model, FieldError> {
        self.to_bat_wing().model().map_err(definition)
    }
}

impl BatWing {
    /// The model: the six-bar (points P0 ... P7, P10, P11, T1, T2, T3), the prescribed beat,
    /// the span of the skeleton, the membrane's area and the morphing displacement y_P2.
    pub fn model(&self) -> Result<Model, crate::linkage::DefinitionError> {
        let mut b = MechanismBuilder::new();
        b.fixed("P0", Vec2::zeros())?;
        b.fixed("P1", self.shoulder)?;
        b.fixed("P6", self.radius_pivot)?;
        b.fixed("P10", self.body_front)?;
        b.fixed("P11", self.body_rear)?;
        // The crank angle is the crank's direction from +x; the beat's phase is the
        // outputs', so that an assembly error names the crank's own angle.
        b.crank("P7", "P0", self.crank, 1.0, 0.0)?;
        b.dyad(
            "P5",
            "P7",
            self.arm2,
            "P1",
            self.humerus_lever,
            self.humerus_branch,
        )?;
        let h = direction(self.humerus_angle) * self.arm1;
        b.rigid("P2", "P1", "P5", h.x, h.y)?;
        b.dyad(
            "P4",
            "P2",
            self.forearm_lever,
            "P6",
            self.arm4,
            self.radius_branch,
        )?;
        // In the frame of P2 -> P4: the wrist, then each tip from the wrist.
        let wrist = direction(self.forearm_angle) * self.arm3;
        b.rigid("P3", "P2", "P4", wrist.x, wrist.y)?;
        for (k, (&length, &angle)) in self.fingers.iter().zip(&self.finger_angles).enumerate() {
            let tip = wrist + direction(self.forearm_angle + angle) * length;
            b.rigid(&format!("T{}", k + 1), "P2", "P4", tip.x, tip.y)?;
        }
        b.link("ground", &["P0", "P1", "P6", "P10", "P11"]);
        b.link("crank", &["P0", "P7"]);
        b.link("coupler", &["P7", "P5"]);
        b.link("humerus", &["P1", "P5", "P2"]);
        b.link("radius", &["P6", "P4"]);
        b.link("forearm", &["P2", "P4", "P3", "T1", "T2", "T3"]);
        let mechanism = b.build()?;
        let ids = |names: &[&str]| -> Vec<_> {
            names
                .iter()
                .map(|n| mechanism.id(n).expect("built above"))
                .collect()
        };
        let beat = Beat {
            amplitude: self.beat_amplitude,
            phase: self.crank_phase,
        };
        let p2 = ids(&["P2"])[0];
        let outputs = Outputs {
            wings: vec![Wing {
                prefix: String::new(),
                label: "the prescribed beat".into(),
                flap: Flap::Beat(beat),
                mirror_hint: None,
            }],
            extents: vec![Extent {
                key: "span".into(),
                label: "span".into(),
                points: ids(&["P1", "P5", "P2", "P4", "P3", "T1", "T2", "T3"]),
            }],
            areas: vec![Area {
                key: "area".into(),
                label: "membrane area".into(),
                outline: ids(&["P10", "P1", "P2", "P3", "T1", "T2", "T3", "P11"]),
                outline_key: "membrane_outline".into(),
                membrane: true,
            }],
            coordinates: vec![Coordinate {
                key: "y_p2".into(),
                label: "elbow y_P2".into(),
                point: p2,
                axis: 1,
            }],
            traces: ids(&["T1", "T2", "T3", "P2", "P3"]),
            panels: vec![Panel {
                name: "wing".into(),
                flap: Flap::Beat(beat),
                length: PanelLength::Wing,
                hinged: false,
            }],
            roles: [
                "ground",
                "crank",
                "coupler",
                "humerus",
                "radius link",
                "forearm and hand",
            ]
            .map(String::from)
            .to_vec(),
            ..Outputs::default()
        };
        let description = format!(
            "a Watt six-bar bat wing (ground, crank P0-P7, coupler P7-P5, humerus P1-P5-P2, \
             radius link P6-P4 and forearm with hand P2-P4-P3-T1-T2-T3; branches: humerus {}, \
             radius {}) with the membrane outline P10, P1, P2, P3, T1, T2, T3, P11, flapping \
             on a prescribed beat of {:.1}° amplitude",
            branch_name(self.humerus_branch),
            branch_name(self.radius_branch),
            self.beat_amplitude.to_degrees(),
        );
        Ok(Model::new(mechanism, outputs, description)
            .with_note(
                "The span is the largest x of any skeleton point (the wing's reach from the \
                 body's side line x = 0); the membrane area is that enclosed by the outline; \
                 y_P2, the elbow's chordwise coordinate, is the morphing displacement. \
                 Mid-downstroke is the flapping angle falling through zero, mid-upstroke rising \
                 through zero.",
            )
            .with_note(
                "Crank angles are in degrees, counter-clockwise from +x (the crank P0 -> P7); the \
                 flapping angle is `beat_amplitude_deg` × sin(crank − `crank_phase_deg`).",
            )
            .with_fact("humerus branch", branch_name(self.humerus_branch))
            .with_fact("radius branch", branch_name(self.radius_branch)))
    }
}
