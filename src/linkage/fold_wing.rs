//! The bird-like folding wing of seed 001 (section 2.3): a double-crank double-rocker with a
//! fold linkage, as an instance of [`Mechanism`]. Per side: crank O-A, coupler A-C, inner wing
//! C-D-E pivoting at the ground point D, fold link B-F, and the outer wing E-F-H hinged at E
//! with the angle FEH fixed. The fold link's anchor B is either a ground point or a point of
//! the coupler A-C (the seed's quadrilateral B-C-E-F). Anchored to the ground, the outer wing
//! follows the inner wing's angle alone, so the wing tip runs back and forth along one arc;
//! anchored to the coupler, it also follows the coupler's swing, which differs between the
//! strokes, so the tip can trace a loop such as a figure-eight. The right side (suffix 1) is driven; the
//! left side (suffix 2) is its mirror image about the body centreline x = 0, its crank geared
//! to turn the opposite way, so the two wings mirror each other at every crank angle.

use super::mechanism::{DefinitionError, Mechanism, MechanismBuilder, PointId};
use super::{direction, Branch, Vec2};
use std::f64::consts::PI;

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
    /// O-D, and the direction of O -> D from horizontal (the seed's theta_0).
    pub ground: f64,
    pub ground_angle: f64,
    /// D-E, and the angle of D -> E from the line C -> D (0: C, D and E in line).
    pub inner_wing: f64,
    pub inner_offset: f64,
    /// Where the fold link is anchored.
    pub fold_anchor: FoldAnchor,
    /// B-F.
    pub fold_link: f64,
    /// E-F.
    pub outer_link: f64,
    /// E-H, and the fixed angle FEH from E -> F to E -> H.
    pub outer_wing: f64,
    pub outer_angle: f64,
    /// Which side of A -> D the joint C takes, and of E -> B the joint F (right wing).
    pub coupler_branch: Branch,
    pub fold_branch: Branch,
    /// Crank angle at which the crank lies along O -> D is zero; this turns the crank's zero.
    pub crank_phase: f64,
}

/// The anchor B of the fold link B-F.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FoldAnchor {
    /// A ground point at `distance` from D in the direction `angle` from horizontal.
    Ground { distance: f64, angle: f64 },
    /// A point of the coupler, at `along` on the line A -> C and `across` to its left.
    Coupler { along: f64, across: f64 },
}

/// The named points of one side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Side {
    pub o: PointId,
    pub a: PointId,
    pub c: PointId,
    pub d: PointId,
    pub e: PointId,
    pub b: PointId,
    pub f: PointId,
    pub h: PointId,
}

/// The two-sided mechanism and its named points: `sides[0]` right (driven), `sides[1]` left.
#[derive(Debug, Clone)]
pub struct FoldWingLinkage {
    pub mechanism: Mechanism,
    pub sides: [Side; 2],
}

fn flip(branch: Branch) -> Branch {
    match branch {
        Branch::Left => Branch::Right,
        Branch::Right => Branch::Left,
    }
}

impl FoldWing {
    /// Build both sides. Point names carry the side: O1, A1, ... (right), O2, A2, ... (left).
    pub fn linkage(&self) -> Result<FoldWingLinkage, DefinitionError> {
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
        let mut sides = Vec::with_capacity(2);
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
            let a = b.crank(&n("A"), &n("O"), self.crank, ratio, crank_phase)?;
            let c = b.dyad(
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
            let e = b.rigid(&n("E"), &n("D"), &n("C"), along_e, across(across_e))?;
            let mut coupler = vec![n("A"), n("C")];
            if let FoldAnchor::Coupler { along, across: off } = self.fold_anchor {
                b.rigid(&n("B"), &n("A"), &n("C"), along, across(off))?;
                coupler.push(n("B"));
            }
            let f = b.dyad(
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
            let h = b.rigid(&n("H"), &n("E"), &n("F"), along_h, across(across_h))?;
            b.link(&n("crank"), &[&n("O"), &n("A")]);
            b.link(
                &n("coupler"),
                &coupler.iter().map(String::as_str).collect::<Vec<_>>(),
            );
            b.link(&n("inner_wing"), &[&n("C"), &n("D"), &n("E")]);
            b.link(&n("fold_link"), &[&n("B"), &n("F")]);
            b.link(&n("outer_wing"), &[&n("E"), &n("F"), &n("H")]);
            sides.push((a, c, e, f, h));
        }
        b.link(
            "ground",
            &ground.iter().map(String::as_str).collect::<Vec<_>>(),
        );
        b.gear("crank1", "crank2");
        let mechanism = b.build()?;
        let find = |name: &str| mechanism.id(name).expect("built above");
        let side = |s: usize, suffix: &str| {
            let (a, c, e, f, h) = sides[s];
            Side {
                o: find(&format!("O{suffix}")),
                a,
                c,
                d: find(&format!("D{suffix}")),
                e,
                b: find(&format!("B{suffix}")),
                f,
                h,
            }
        };
        let sides = [side(0, "1"), side(1, "2")];
        Ok(FoldWingLinkage { mechanism, sides })
    }
}
