//! The named outputs of a model: what the analysis reads off its motion, what the loads act
//! on, and what the report draws.

use crate::linkage::signals::{LineAngle, RelativeAngle as LinesAngle, Signal};
use crate::linkage::{Mechanism, Placement, PointId, Vec2};
use std::f64::consts::PI;

/// Everything read off a model's motion.
#[derive(Debug, Clone, Default)]
pub struct Outputs {
    /// Wings whose flap is measured; the first sets the strokes (downstroke from its flap up
    /// to its flap down in the crank's sense, upstroke the rest).
    pub wings: Vec<Wing>,
    /// Angles of one link relative to another, such as a wing's fold.
    pub joint_angles: Vec<RelativeAngle>,
    /// Reaches along +x of sets of points, such as a wing's span.
    pub extents: Vec<Extent>,
    /// Areas enclosed by polygons of points, such as a membrane.
    pub areas: Vec<Area>,
    /// Single coordinates of points, such as a morphing displacement.
    pub coordinates: Vec<Coordinate>,
    /// Gaps between sets of points and their mirror images across the centreline x = 0.
    pub gaps: Vec<MirrorGap>,
    /// Points of a two-sided mechanism with their mirror twins across x = 0 (first: the
    /// driven side).
    pub mirror_pairs: Vec<(PointId, PointId)>,
    /// Points whose paths are traced and analysed for their shape; the first is the one a
    /// figure-eight constraint reads.
    pub traces: Vec<PointId>,
    /// What the problem must declare to trace a point, when it may and has not.
    pub traces_hint: Option<&'static str>,
    /// The parts of one wing the loads act on, from root to tip.
    pub panels: Vec<Panel>,
    /// What the problem must declare for the loads, when it has no panel.
    pub panels_hint: Option<&'static str>,
    /// What each link is, for colours and legends, in the order of the mechanism's links
    /// (links beyond the list go by their own names).
    pub roles: Vec<String>,
    /// A passive hand wing on a free wrist, whose unfolding on this model's flap is
    /// simulated.
    pub passive_hand: Option<PassiveHand>,
}

/// A hand wing on a free wrist at the end of the model's arm: its unfolding is integrated
/// over the flap the model gives it.
#[derive(Debug, Clone)]
pub struct PassiveHand {
    /// The wing in SI. Its flap law is used as it stands unless `flap_from_wing`.
    pub wing: std::sync::Arc<crate::dynamics::unfolding::UnfoldingWing>,
    /// The flap is the primary wing's, tabulated over a turn of the crank at analysis.
    pub flap_from_wing: bool,
    /// Fold ratio, (arm + hand) / arm.
    pub fold_ratio: f64,
}

/// A wing whose flap angle is measured.
#[derive(Debug, Clone)]
pub struct Wing {
    /// Prefix of its figures' keys ("" or "inner_").
    pub prefix: String,
    /// What a reader calls it ("the wing spar O4 -> T").
    pub label: String,
    /// How its flap angle is obtained.
    pub flap: Flap,
    /// How to mirror a design whose wing points inboard (toward -x), for the error message.
    pub mirror_hint: Option<String>,
}

/// How a wing's flap angle is obtained.
#[derive(Debug, Clone, Copy)]
pub enum Flap {
    /// The direction of a line of the linkage above horizontal.
    Line(LineAngle),
    /// Prescribed as a function of crank angle: the linkage does not drive the wing.
    Beat(Beat),
    /// Not declared: its figures are missing, and the problem must give this for them.
    Undeclared(&'static str),
}

impl Flap {
    /// The flap angle with its derivatives at a pose (the crank angle `crank` for a beat).
    pub fn signal(&self, pose: &crate::linkage::Pose, crank: f64) -> Option<Signal> {
        match self {
            Flap::Line(line) => Some(line.signal(pose)),
            Flap::Beat(beat) => Some(beat.signal(crank)),
            Flap::Undeclared(_) => None,
        }
    }

    /// The flap angle at `position` (crank angle `crank`), radians.
    pub fn value(&self, position: &[Vec2], crank: f64) -> Option<f64> {
        match self {
            Flap::Line(line) => Some(line.value(position)),
            Flap::Beat(beat) => Some(beat.angle(crank)),
            Flap::Undeclared(_) => None,
        }
    }
}

/// A flapping beat prescribed against crank angle: theta = amplitude sin(crank - phase).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beat {
    /// rad.
    pub amplitude: f64,
    /// The crank angle at which the beat rises through zero, rad.
    pub phase: f64,
}

impl Beat {
    /// Points of the beat that figures are read at: (key, phase of the beat). At
    /// mid-downstroke the flap angle falls through zero, at mid-upstroke it rises through it.
    pub const PHASES: [(&'static str, f64); 2] = [("mid_downstroke", PI), ("mid_upstroke", 0.0)];

    /// The flap angle at crank angle `crank`, rad.
    pub fn angle(&self, crank: f64) -> f64 {
        self.amplitude * (crank - self.phase).sin()
    }

    /// The flap angle with its derivatives per radian of crank angle.
    pub fn signal(&self, crank: f64) -> Signal {
        let (s, c) = (crank - self.phase).sin_cos();
        Signal {
            value: self.amplitude * s,
            rate: self.amplitude * c,
            curvature: -self.amplitude * s,
        }
    }

    /// The crank angle (rad, in [0, 2 pi)) at beat phase `phase`.
    pub fn crank_angle_at(&self, phase: f64) -> f64 {
        (phase + self.phase).rem_euclid(std::f64::consts::TAU)
    }
}

/// The angle of one line relative to another (second's direction minus first's), such as a
/// folding wing's outer wing relative to its inner wing.
#[derive(Debug, Clone)]
pub struct RelativeAngle {
    /// Its figures' key ("fold").
    pub key: String,
    /// What a reader calls it.
    pub label: String,
    /// The two lines.
    pub angle: LinesAngle,
}

/// The reach along +x of a set of points: the largest x of any of them, such as a wing's span
/// from the body's side line x = 0.
#[derive(Debug, Clone)]
pub struct Extent {
    /// Its figures' key ("span").
    pub key: String,
    /// What a reader calls it.
    pub label: String,
    /// The points.
    pub points: Vec<PointId>,
}

/// The area enclosed by a closed polygon of points.
#[derive(Debug, Clone)]
pub struct Area {
    /// Its figures' key ("area").
    pub key: String,
    /// What a reader calls it.
    pub label: String,
    /// The polygon, in order (the last point joins the first).
    pub outline: Vec<PointId>,
    /// The key under which the outline's point names are listed ("membrane_outline").
    pub outline_key: String,
    /// Whether the polygon is a lifting membrane, whose chord along the span can be the
    /// wing's planform.
    pub membrane: bool,
}

/// One coordinate of a point.
#[derive(Debug, Clone)]
pub struct Coordinate {
    /// Its figures' key ("y_p2").
    pub key: String,
    /// What a reader calls it.
    pub label: String,
    /// The point.
    pub point: PointId,
    /// 0: x, 1: y.
    pub axis: usize,
}

/// The gap between a set of points (with the links between them) and its mirror image across
/// the centreline x = 0: twice the smallest x of any of them.
#[derive(Debug, Clone)]
pub struct MirrorGap {
    /// Its figures' key ("side_gap").
    pub key: String,
    /// What a reader calls it.
    pub label: String,
    /// The points.
    pub points: Vec<PointId>,
}

/// A part of a wing that turns as one body, for the loads.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Its name ("wing", "inner_wing").
    pub name: String,
    /// Its angle: a line of the linkage from the panel's axis outward, or a prescribed beat.
    pub flap: Flap,
    /// How long it is.
    pub length: PanelLength,
    /// Whether its axis moves (hinged to the panel inboard of it at the line's first point).
    pub hinged: bool,
}

/// Where a panel's length comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PanelLength {
    /// The `[wing]` section's length.
    Wing,
    /// The distance between its line's points, set by the linkage.
    Line,
}

impl Outputs {
    /// Reference every measured line to its direction at `position` (crank angle 0).
    pub(super) fn reference_lines(&mut self, position: &[Vec2]) {
        let line = |flap: &mut Flap| {
            if let Flap::Line(l) = flap {
                *l = l.referenced_at(position);
            }
        };
        for w in &mut self.wings {
            line(&mut w.flap);
        }
        for p in &mut self.panels {
            line(&mut p.flap);
        }
        for a in &mut self.joint_angles {
            a.angle = a.angle.referenced_at(position);
        }
    }

    /// The wing that sets the strokes.
    pub fn primary_wing(&self) -> Option<&Wing> {
        self.wings.first()
    }

    /// The strokes' line: the primary wing's, when the linkage drives it.
    pub fn stroke_line(&self) -> Option<LineAngle> {
        match self.primary_wing()?.flap {
            Flap::Line(line) => Some(line),
            _ => None,
        }
    }

    /// Whether the linkage drives the wing the loads act on (else its beat is prescribed,
    /// and the hint says so).
    pub fn crank_drives_wing(&self) -> Result<(), &'static str> {
        match self.panels.first().map(|p| &p.flap) {
            Some(Flap::Beat(_)) => Err("its flapping is prescribed"),
            Some(Flap::Undeclared(hint)) => Err(hint),
            _ => Ok(()),
        }
    }
}

/// The four-bar a dyad closes with a crank, when it joins a crank pin to a ground point: the
/// lengths (crank, link from the pin, link from the ground point, ground) and the pin.
pub fn crank_loop(mechanism: &Mechanism, dyad: PointId) -> Option<([f64; 4], PointId)> {
    let Placement::Dyad {
        first,
        first_length,
        second,
        second_length,
        ..
    } = *mechanism.placement(dyad)
    else {
        return None;
    };
    let (pin, pin_link, ground, ground_link) =
        match (mechanism.placement(first), mechanism.placement(second)) {
            (Placement::Crank { .. }, Placement::Fixed(_)) => {
                (first, first_length, second, second_length)
            }
            (Placement::Fixed(_), Placement::Crank { .. }) => {
                (second, second_length, first, first_length)
            }
            _ => return None,
        };
    let (Placement::Crank { pivot, radius, .. }, Placement::Fixed(ground_at)) =
        (mechanism.placement(pin), mechanism.placement(ground))
    else {
        return None;
    };
    let Placement::Fixed(pivot_at) = *mechanism.placement(*pivot) else {
        return None;
    };
    Some((
        [
            *radius,
            pin_link,
            ground_link,
            (ground_at - pivot_at).norm(),
        ],
        pin,
    ))
}
