//! Four-bar flapping figures: limit positions of the wing spar (flap up, flap down, range),
//! the crank angles where they occur and the time ratio between strokes, and the extremes of
//! the transmission angle over the cycle.

use super::extrema::{periodic_range, Extremum, Range, Signal};
use super::grashof::{GrashofClass, GrashofTerms};
use crate::linkage::fourbar::{FourBar, FourBarLinkage};
use crate::linkage::{CrankDrive, Pose};
use std::cell::RefCell;
use std::f64::consts::TAU;

/// Analysis of one four-bar over a full crank turn. Angles in radians.
#[derive(Debug, Clone, PartialEq)]
pub struct FourBarAnalysis {
    pub grashof: GrashofClass,
    pub grashof_terms: GrashofTerms,
    /// Highest spar angle above horizontal, and the crank angle where it occurs.
    pub flap_up: Extremum,
    /// Lowest spar angle, as a positive angle below horizontal (`value` is that depth).
    pub flap_down: Extremum,
    pub flap_range: f64,
    pub transmission: Range,
    /// Crank turn spent on the downstroke (flap up -> flap down), as a fraction of a turn.
    pub downstroke_fraction: f64,
    /// Slower stroke over faster stroke (>= 1), for a steadily turning crank.
    pub time_ratio: f64,
    /// Smallest x of the coupler-rocker joint B over the cycle, metres (how far the rocker
    /// reaches toward a mirror plane on the -x side).
    pub rocker_joint_min_x: Extremum,
}

/// Why a four-bar cannot be analysed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    #[error("{0}")]
    NotAssembled(String),
    /// The wing link turns fully (a crank-crank): it has no flap limits.
    #[error("the rocker turns fully (a {0} linkage): the wing spar has no flap limits")]
    NoFlapLimits(GrashofClass),
    /// The spar swings about a direction on the -x side: flap angles are measured for a wing
    /// pointing toward +x (a right wing), so this one must be mirrored.
    #[error("the wing spar swings about {0:.1} deg, toward -x: flap angles are measured for a wing pointing toward +x; mirror the design (ground_angle_deg -> 180 - ground_angle_deg, the other circuit)")]
    SparPointsInboard(f64),
}

/// Evaluate the flap and transmission figures on `steps` samples, refined between samples.
pub fn analyze_four_bar(
    bar: &FourBar,
    linkage: &FourBarLinkage,
    steps: usize,
) -> Result<FourBarAnalysis, AnalysisError> {
    let mechanism = &linkage.mechanism;
    let terms = GrashofTerms::new(bar.crank, bar.coupler, bar.rocker, bar.ground);
    let grashof = terms.class();
    let mut angles = Vec::with_capacity(steps);
    let mut flap = Vec::with_capacity(steps);
    let mut transmission = Vec::with_capacity(steps);
    let mut joint_x = Vec::with_capacity(steps);
    let b = linkage.b.0;
    mechanism
        .sweep_positions(steps, |_, angle, position| {
            angles.push(angle);
            flap.push(linkage.flap_key(position));
            transmission.push(linkage.transmission_key(position));
            joint_x.push(position[b].x);
        })
        .map_err(|lock| AnalysisError::NotAssembled(mechanism.describe_lock(&lock)))?;
    if !grashof.input_turns_fully() {
        // The samples all closed, yet the crank cannot turn fully: the gap lies between samples.
        return Err(AnalysisError::NotAssembled(format!(
            "the crank cannot turn fully: the lengths form a {grashof} linkage"
        )));
    }
    if grashof == GrashofClass::CrankCrank {
        return Err(AnalysisError::NoFlapLimits(grashof));
    }
    let pose = RefCell::new(Pose::default());
    let solved = |angle: f64, read: &dyn Fn(&Pose) -> Signal| {
        let mut pose = pose.borrow_mut();
        mechanism
            .solve(CrankDrive::PER_RADIAN.at(angle), &mut pose)
            .ok()
            .map(|_| read(&pose))
    };
    let flap_range = periodic_range(&angles, &flap, |a| solved(a, &|p| linkage.flap_signal(p)));
    let middle = 0.5 * (flap_range.max.value + flap_range.min.value);
    if middle.cos() < 0.0 {
        return Err(AnalysisError::SparPointsInboard(middle.to_degrees()));
    }
    let transmission = periodic_range(&angles, &transmission, |a| {
        solved(a, &|p| linkage.transmission_signal(p))
    });
    let joint_x = periodic_range(&angles, &joint_x, |a| {
        solved(a, &|p| Signal {
            value: p.position[b].x,
            rate: p.velocity[b].x,
            curvature: p.acceleration[b].x,
        })
    });
    let downstroke = (flap_range.min.angle - flap_range.max.angle).rem_euclid(TAU);
    let upstroke = TAU - downstroke;
    Ok(FourBarAnalysis {
        grashof,
        grashof_terms: terms,
        flap_up: flap_range.max,
        flap_down: Extremum {
            angle: flap_range.min.angle,
            value: -flap_range.min.value,
        },
        flap_range: flap_range.max.value - flap_range.min.value,
        transmission,
        downstroke_fraction: downstroke / TAU,
        time_ratio: downstroke.max(upstroke) / downstroke.min(upstroke),
        rocker_joint_min_x: joint_x.min,
    })
}
