//! Four-bar flapping figures: limit positions of the wing spar (flap up, flap down, range),
//! the crank angles where they occur and the time ratio between strokes, and the extremes of
//! the transmission angle over the cycle.

use super::extrema::{periodic_range, Extremum, Range};
use super::grashof::{GrashofClass, GrashofTerms};
use crate::linkage::fourbar::{FourBar, FourBarLinkage};
use crate::linkage::{CrankDrive, Pose, Vec2};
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
}

/// Why a four-bar cannot be analysed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    #[error("{0}")]
    NotAssembled(String),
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
    let mut position = vec![Vec2::zeros(); mechanism.point_count()];
    let mut angles = Vec::with_capacity(steps);
    let mut flap = Vec::with_capacity(steps);
    let mut transmission = Vec::with_capacity(steps);
    for k in 0..steps {
        let angle = TAU * k as f64 / steps as f64;
        mechanism
            .solve_positions(angle, &mut position)
            .map_err(|e| AnalysisError::NotAssembled(mechanism.describe(&e, angle)))?;
        angles.push(angle);
        flap.push(linkage.flap_angle(&position));
        transmission.push(linkage.transmission_angle(&position));
    }
    if !grashof.input_turns_fully() {
        // The samples all closed, yet the crank cannot turn fully: the gap lies between samples.
        return Err(AnalysisError::NotAssembled(format!(
            "the crank cannot turn fully: the lengths form a {grashof} linkage"
        )));
    }
    let pose = std::cell::RefCell::new(Pose::default());
    let solved = |angle: f64, read: &dyn Fn(&Pose) -> (f64, f64)| {
        let mut pose = pose.borrow_mut();
        mechanism
            .solve(CrankDrive::PER_RADIAN.at(angle), &mut pose)
            .ok()
            .map(|_| read(&pose))
    };
    let flap_range = periodic_range(&angles, &flap, |a| {
        solved(a, &|p| {
            (
                linkage.flap_angle(&p.position),
                linkage.flap_rate(&p.position, &p.velocity),
            )
        })
    });
    let transmission = periodic_range(&angles, &transmission, |a| {
        solved(a, &|p| {
            (
                linkage.transmission_angle(&p.position),
                linkage.transmission_rate(&p.position, &p.velocity),
            )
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
    })
}
