//! The folding wing's problem-file section (`kind = "fold_wing"`): dimensions in mm and deg,
//! validation, and conversion to [`FoldWing`].

use super::{field, FieldError};
use crate::linkage::fold_wing::{FoldAnchor, FoldWing};
use crate::linkage::Branch;
use serde::{Deserialize, Serialize};

/// Where the fold link is anchored, as written in a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AnchorKind {
    Ground,
    Coupler,
}

/// A folding wing, file units. See [`FoldWing`] for the geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FoldWingSpec {
    pub half_spacing_mm: f64,
    pub crank_mm: f64,
    pub coupler_mm: f64,
    pub lever_mm: f64,
    pub ground_mm: f64,
    pub ground_angle_deg: f64,
    pub inner_wing_mm: f64,
    #[serde(default)]
    pub inner_offset_deg: f64,
    pub fold_anchor: AnchorKind,
    /// Coupler anchor: along A -> C from A, and to its left (mm).
    #[serde(default)]
    pub anchor_along_mm: f64,
    #[serde(default)]
    pub anchor_across_mm: f64,
    /// Ground anchor: distance from D and direction from horizontal.
    #[serde(default)]
    pub anchor_distance_mm: f64,
    #[serde(default)]
    pub anchor_angle_deg: f64,
    pub fold_link_mm: f64,
    pub outer_link_mm: f64,
    pub outer_wing_mm: f64,
    pub outer_angle_deg: f64,
    #[serde(default = "default_left")]
    pub coupler_branch: Branch,
    #[serde(default = "default_left")]
    pub fold_branch: Branch,
    #[serde(default)]
    pub crank_phase_deg: f64,
    /// Mean chord of the wing (reports and membrane drawing only), mm.
    #[serde(default)]
    pub chord_mm: Option<f64>,
}

fn default_left() -> Branch {
    Branch::Left
}

// The keys a design variable may set, each with the check it must pass.
design_parameters! {
    FoldWingSpec {
        half_spacing_mm: finite,
        crank_mm: positive,
        coupler_mm: positive,
        lever_mm: positive,
        ground_mm: positive,
        ground_angle_deg: finite,
        inner_wing_mm: positive,
        inner_offset_deg: finite,
        anchor_along_mm: finite,
        anchor_across_mm: finite,
        anchor_distance_mm: finite,
        anchor_angle_deg: finite,
        fold_link_mm: positive,
        outer_link_mm: positive,
        outer_wing_mm: positive,
        outer_angle_deg: finite,
        crank_phase_deg: finite,
    }
}

impl FoldWingSpec {
    pub(super) fn validate(&self) -> Result<(), FieldError> {
        self.check_parameters()?;
        if self.half_spacing_mm < 0.0 {
            return Err(field(
                "mechanism.half_spacing_mm",
                "must not be negative (the right crank pivot lies at +x)",
            ));
        }
        if self.fold_anchor == AnchorKind::Ground
            && self.anchor_distance_mm.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        {
            return Err(field(
                "mechanism.anchor_distance_mm",
                "a ground anchor needs a positive distance from D",
            ));
        }
        if let Some(c) = self.chord_mm {
            if !(c.is_finite() && c > 0.0) {
                return Err(field(
                    "mechanism.chord_mm",
                    format!("must be a positive length in mm, got {c}"),
                ));
            }
        }
        Ok(())
    }

    /// SI dimensions.
    pub fn to_fold_wing(&self) -> FoldWing {
        let (mm, deg) = (1e-3, f64::to_radians);
        FoldWing {
            half_spacing: self.half_spacing_mm * mm,
            crank: self.crank_mm * mm,
            coupler: self.coupler_mm * mm,
            lever: self.lever_mm * mm,
            ground: self.ground_mm * mm,
            ground_angle: deg(self.ground_angle_deg),
            inner_wing: self.inner_wing_mm * mm,
            inner_offset: deg(self.inner_offset_deg),
            fold_anchor: match self.fold_anchor {
                AnchorKind::Ground => FoldAnchor::Ground {
                    distance: self.anchor_distance_mm * mm,
                    angle: deg(self.anchor_angle_deg),
                },
                AnchorKind::Coupler => FoldAnchor::Coupler {
                    along: self.anchor_along_mm * mm,
                    across: self.anchor_across_mm * mm,
                },
            },
            fold_link: self.fold_link_mm * mm,
            outer_link: self.outer_link_mm * mm,
            outer_wing: self.outer_wing_mm * mm,
            outer_angle: deg(self.outer_angle_deg),
            coupler_branch: self.coupler_branch,
            fold_branch: self.fold_branch,
            crank_phase: deg(self.crank_phase_deg),
        }
    }
}
