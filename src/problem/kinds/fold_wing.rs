//! The bird-like folding wing of seed 001 (section 2.3, `kind = "fold_wing"`): its section in
//! mm and deg and its model, a double-crank double-rocker with a fold linkage.
//!
//! Per side: crank O-A, coupler A-C, inner wing C-D-E pivoting at the ground point D, fold
//! link B-F, and the outer wing E-F-H hinged at E with the angle FEH fixed. The fold link's
//! anchor B is either a ground point or a point of the coupler A-C (the seed's quadrilateral
//! B-C-E-F). Anchored to the ground, the outer wing follows the inner wing's angle alone, so
//! the wing tip runs back and forth along one arc; anchored to the coupler, it also follows
//! the coupler's swing, which differs between the strokes, so the tip can trace a loop such as
//! a figure-eight. The right side (suffix 1) is driven; the left side (suffix 2) is its mirror
//! image about the body centreline x = 0, its crank geared to turn the opposite way, so the
//! two wings mirror each other at every crank angle.

use super::{branch_name, definition, design_parameters, field, FieldError, Kind};
use crate::linkage::signals::RelativeAngle as LinesAngle;
use crate::linkage::{direction, Branch, LineAngle, MechanismBuilder, Vec2};
use crate::model::{Flap, MirrorGap, Model, Outputs, Panel, PanelLength, RelativeAngle, Wing};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Where the fold link is anchored, as written in a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AnchorKind {
    /// A ground point near D.
    Ground,
    /// A point of the coupler A-C.
    Coupler,
}

/// A folding wing, file units. See [`FoldWing`] for the geometry.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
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
    /// Mean chord of the wing, mm (kept for the drawing; the loads take `[wing]`'s).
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

/// Dimensions of the folding wing, SI units (one side; the other is its mirror).
#[derive(Debug, Clone, PartialEq)]
pub struct FoldWing {
    /// Distance of the crank pivot O from the body centreline.
    pub half_spacing: f64,
    /// O-A.
    pub crank: f64,
    /// A-C.
    pub coupler: f64,
    /// D-C: the inner wing's lever on the near side of its pivot.
    pub lever: f64,
    /// O-D.
    pub ground: f64,
    /// The direction of O -> D from horizontal (the seed's theta_0).
    pub ground_angle: f64,
    /// D-E.
    pub inner_wing: f64,
    /// The angle of D -> E from the line C -> D (0: C, D and E in line).
    pub inner_offset: f64,
    /// Where the fold link is anchored.
    pub fold_anchor: FoldAnchor,
    /// B-F.
    pub fold_link: f64,
    /// E-F.
    pub outer_link: f64,
    /// E-H.
    pub outer_wing: f64,
    /// The fixed angle FEH from E -> F to E -> H.
    pub outer_angle: f64,
    /// Which side of A -> D the joint C takes (right wing).
    pub coupler_branch: Branch,
    /// Which side of E -> B the joint F takes (right wing).
    pub fold_branch: Branch,
    /// Crank angle at which the crank lies along O -> D is zero; this turns the crank's zero.
    pub crank_phase: f64,
}

/// The anchor B of the fold link B-F.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FoldAnchor {
    /// A ground point at `distance` from D in the direction `angle` from horizontal.
    Ground {
        /// m.
        distance: f64,
        /// rad.
        angle: f64,
    },
    /// A point of the coupler, at `along` on the line A -> C and `across` to its left.
    Coupler {
        /// m.
        along: f64,
        /// m.
        across: f64,
    },
}

fn flip(branch: Branch) -> Branch {
    match branch {
        Branch::Left => Branch::Right,
        Branch::Right => Branch::Left,
    }
}

/// The joints of one side, in the order the reports list them.
const JOINTS: [&str; 8] = ["O", "A", "C", "D", "E", "B", "F", "H"];

impl FoldWingSpec {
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

impl Kind for FoldWingSpec {
    fn name(&self) -> &'static str {
        "fold_wing"
    }

    fn validate(&self) -> Result<(), FieldError> {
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

    fn build(&self) -> Result<Model, FieldError> {
        self.to_fold_wing().model().map_err(definition)
    }
}

impl FoldWing {
    /// The model of both sides. Point names carry the side: O1, A1, ... (right), O2, A2, ...
    /// (left).
    pub fn model(&self) -> Result<Model, crate::linkage::DefinitionError> {
        let mut b = MechanismBuilder::new();
        let o = Vec2::new(self.half_spacing, 0.0);
        let d = o + direction(self.ground_angle) * self.ground;
        let mirror = |p: Vec2| Vec2::new(-p.x, p.y);
        let mut ground = Vec::new();
        let mut fixed = vec![("O", o), ("D", d)];
        if let FoldAnchor::Ground { distance, angle } = self.fold_anchor {
            fixed.push(("B", d + direction(angle) * distance));
        }
        for (name, p) in fixed {
            for (suffix, q) in [("1", p), ("2", mirror(p))] {
                b.fixed(&format!("{name}{suffix}"), q)?;
                ground.push(format!("{name}{suffix}"));
            }
        }
        let phase = self.ground_angle + self.crank_phase;
        for (suffix, mirrored) in [("1", false), ("2", true)] {
            let n = |p: &str| format!("{p}{suffix}");
            // Mirroring about x = 0 reverses orientation: the crank turns the other way, each
            // dyad takes the other side, and offsets across a line change sign.
            let (ratio, crank_phase) = if mirrored {
                (-1.0, PI - phase)
            } else {
                (1.0, phase)
            };
            let side_of = |br: Branch| if mirrored { flip(br) } else { br };
            let across = |v: f64| if mirrored { -v } else { v };
            b.crank(&n("A"), &n("O"), self.crank, ratio, crank_phase)?;
            b.dyad(
                &n("C"),
                &n("A"),
                self.coupler,
                &n("D"),
                self.lever,
                side_of(self.coupler_branch),
            )?;
            let (along_e, across_e) = (
                -self.inner_wing * self.inner_offset.cos(),
                -self.inner_wing * self.inner_offset.sin(),
            );
            b.rigid(&n("E"), &n("D"), &n("C"), along_e, across(across_e))?;
            let mut coupler = vec![n("A"), n("C")];
            if let FoldAnchor::Coupler { along, across: off } = self.fold_anchor {
                b.rigid(&n("B"), &n("A"), &n("C"), along, across(off))?;
                coupler.push(n("B"));
            }
            b.dyad(
                &n("F"),
                &n("E"),
                self.outer_link,
                &n("B"),
                self.fold_link,
                side_of(self.fold_branch),
            )?;
            let (along_h, across_h) = (
                self.outer_wing * self.outer_angle.cos(),
                self.outer_wing * self.outer_angle.sin(),
            );
            b.rigid(&n("H"), &n("E"), &n("F"), along_h, across(across_h))?;
            b.link(&n("crank"), &[&n("O"), &n("A")]);
            let coupler: Vec<&str> = coupler.iter().map(String::as_str).collect();
            b.link(&n("coupler"), &coupler);
            b.link(&n("inner_wing"), &[&n("C"), &n("D"), &n("E")]);
            b.link(&n("fold_link"), &[&n("B"), &n("F")]);
            b.link(&n("outer_wing"), &[&n("E"), &n("F"), &n("H")]);
        }
        let ground: Vec<&str> = ground.iter().map(String::as_str).collect();
        b.link("ground", &ground);
        b.gear("crank1", "crank2");
        let mechanism = b.build()?;
        let id = |name: String| mechanism.id(&name).expect("built above");
        let side = |suffix: &str| JOINTS.map(|j| id(format!("{j}{suffix}")));
        let (right, left) = (side("1"), side("2"));
        let [_, _, _, d1, e1, _, _, h1] = right;
        let inner = LineAngle::new(d1, e1, 0.0);
        let outer = LineAngle::new(e1, h1, 0.0);
        let roles = mechanism
            .links()
            .iter()
            .map(|l| {
                l.name
                    .trim_end_matches(|c: char| c.is_ascii_digit())
                    .replace('_', " ")
            })
            .collect();
        let outputs = Outputs {
            wings: vec![Wing {
                prefix: "inner_".into(),
                label: "the inner wing D1 -> E1".into(),
                flap: Flap::Line(inner),
                mirror_hint: None,
            }],
            joint_angles: vec![RelativeAngle {
                key: "fold".into(),
                label: "fold angle".into(),
                angle: LinesAngle {
                    first: inner,
                    second: outer,
                },
            }],
            gaps: vec![MirrorGap {
                key: "side_gap".into(),
                label: "gap between the wings".into(),
                points: right.to_vec(),
            }],
            mirror_pairs: right.into_iter().zip(left).collect(),
            traces: vec![h1, e1],
            panels: vec![
                Panel {
                    name: "inner_wing".into(),
                    flap: Flap::Line(inner),
                    length: PanelLength::Line,
                    hinged: false,
                },
                Panel {
                    name: "outer_wing".into(),
                    flap: Flap::Line(outer),
                    length: PanelLength::Line,
                    hinged: true,
                },
            ],
            roles,
            ..Outputs::default()
        };
        let anchor = match self.fold_anchor {
            FoldAnchor::Ground { distance, angle } => format!(
                "ground ({:.3} mm from D at {:.3}°)",
                distance * 1e3,
                angle.to_degrees()
            ),
            FoldAnchor::Coupler { along, across } => format!(
                "coupler ({:.3} mm along A -> C, {:.3} mm across)",
                along * 1e3,
                across * 1e3
            ),
        };
        let description = format!(
            "a two-sided folding wing (crank, coupler, inner wing, fold link and outer wing per \
             side, the left wing the mirror of the right; fold link anchored to the {}; \
             branches: coupler {}, fold {})",
            match self.fold_anchor {
                FoldAnchor::Ground { .. } => "ground",
                FoldAnchor::Coupler { .. } => "coupler",
            },
            branch_name(self.coupler_branch),
            branch_name(self.fold_branch),
        );
        Ok(Model::new(mechanism, outputs, description)
            .with_note(
                "Figures of the right wing (joints ending in 1); the left wing mirrors it (the \
                 mirror error is the largest distance between a left joint and its right twin's \
                 mirror image). The flap angle is the inner wing D1 -> E1 above horizontal; the \
                 fold angle is the outer wing E1 -> H1 relative to the inner wing (0: in line, \
                 negative: folded down). The gap between the wings is twice the smallest \
                 distance of any right-side joint from the centreline x = 0 (a link comes nearest \
                 the plane at one of its joints); negative, the wings cross.",
            )
            .with_note(
                "Crank angles are in degrees, counter-clockwise; at zero the right crank O1 -> A1 \
                 points along O1 -> D1 turned by `crank_phase_deg`. The downstroke runs from \
                 inner flap up to inner flap down in increasing crank angle.",
            )
            .with_fact("fold anchor", anchor)
            .with_fact("coupler branch", branch_name(self.coupler_branch))
            .with_fact("fold branch", branch_name(self.fold_branch)))
    }
}
