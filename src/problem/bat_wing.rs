//! The bat wing's problem-file section (`kind = "bat_wing"`): the Watt six-bar's dimensions
//! in mm and deg, the flapping beat it is geared to, validation, and conversion to
//! [`BatWing`].

use super::{field, FieldError};
use crate::linkage::bat_wing::BatWing;
use crate::linkage::{Branch, Vec2};
use serde::{Deserialize, Serialize};

/// A bat wing, file units. See [`BatWing`] for the geometry (wing plane: x outward along the
/// span, y forward along the chord; the crank pivot P0 at the origin).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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

impl BatWingSpec {
    pub(super) fn validate(&self) -> Result<(), FieldError> {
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
