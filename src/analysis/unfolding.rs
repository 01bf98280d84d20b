//! The figures of a passive hand wing's unfolding: the run on the model's own flap (the
//! drive's sinusoid, or the primary wing's flap tabulated over a turn of the linkage's
//! crank), the unfold time, a first-principles estimate beside it, seed 002's dimensionless
//! groups, the fold after unfolding, the stops' penetration and the mean of each
//! acceleration term while the hand unfolds.

use super::{AnalysisError, Figure, Figures};
use crate::dynamics::unfolding::{
    seed_groups, FlapLaw, FlapTable, UnfoldingRun, UnfoldingWing, UNFOLDED_WITHIN,
};
use crate::model::{Model, PassiveHand, Unit};
use std::f64::consts::TAU;
use std::sync::Arc;

/// Crank angles at which a linkage's flap is tabulated for the passive hand.
pub const FLAP_TABLE_SAMPLES: usize = 360;

/// The hand's wing with the flap it is driven by on `model`.
pub fn driven_wing(model: &Model, hand: &PassiveHand) -> Result<UnfoldingWing, AnalysisError> {
    let mut wing = (*hand.wing).clone();
    if hand.flap_from_wing {
        wing.flap = FlapLaw::Table(Arc::new(flap_table(model)?));
    }
    Ok(wing)
}

/// The model's primary wing's flap (rad, positive up) with its first and second derivatives
/// per radian of crank angle, tabulated at [`FLAP_TABLE_SAMPLES`] crank angles over a turn.
pub fn flap_table(model: &Model) -> Result<FlapTable, AnalysisError> {
    flap_table_from(model, 0.0)
}

/// [`flap_table`] with the turn starting at crank angle `start` (rad).
pub fn flap_table_from(model: &Model, start: f64) -> Result<FlapTable, AnalysisError> {
    let flap = model
        .outputs
        .primary_wing()
        .map(|w| w.flap)
        .ok_or_else(|| AnalysisError::Unfolding("the linkage has no wing to flap".into()))?;
    let mut samples = Vec::with_capacity(FLAP_TABLE_SAMPLES);
    for k in 0..FLAP_TABLE_SAMPLES {
        let angle = start + TAU * k as f64 / FLAP_TABLE_SAMPLES as f64;
        let signal = model
            .pose_at(angle)
            .and_then(|pose| flap.signal(&pose, angle))
            .ok_or_else(|| {
                AnalysisError::Unfolding(format!(
                    "the linkage cannot be placed at crank angle {:.2} deg",
                    angle.to_degrees()
                ))
            })?;
        samples.push([signal.value, signal.rate, signal.curvature]);
    }
    FlapTable::new(&samples).ok_or_else(|| {
        AnalysisError::Unfolding("the linkage's flap is not finite over the turn".into())
    })
}

/// Half the flap's range, rad.
pub(crate) fn flap_amplitude(wing: &UnfoldingWing) -> f64 {
    match &wing.flap {
        FlapLaw::Sinusoid { amplitude, .. } => *amplitude,
        FlapLaw::ConstantRate(_) => f64::NAN,
        FlapLaw::Table(table) => {
            let (lo, hi) = table.range();
            0.5 * (hi - lo)
        }
    }
}

/// Simulate the hand's unfolding on `model` and push its figures.
pub(crate) fn unfolding_figures(
    model: &Model,
    hand: &PassiveHand,
    figures: &mut Figures,
) -> Result<UnfoldingRun, AnalysisError> {
    let wing = driven_wing(model, hand)?;
    let run = wing
        .simulate()
        .map_err(|e| AnalysisError::Unfolding(e.to_string()))?;
    let number = super::finite_figure;
    const NOT_UNFOLDED: &str =
        "a hand that comes within 1 deg of its stop in the wingbeats simulated";
    let unfolded = |key: &'static str, label: &'static str, unit: Unit, value: Option<f64>| {
        let figure = Figure::number(key, label, unit, value.unwrap_or(f64::NAN));
        match value {
            Some(v) if v.is_finite() => figure,
            _ => figure.missing(Some(NOT_UNFOLDED)),
        }
    };
    let steady_figure = |key: &'static str, label: &'static str, value: Option<f64>| {
        let figure = Figure::number(key, label, Unit::Angle, value.unwrap_or(f64::NAN));
        match value {
            Some(v) if v.is_finite() => figure,
            _ => figure.missing(Some(
                "a hand unfolded at least two wingbeats before the run ends: simulate more \
                 wingbeats",
            )),
        }
    };
    let frequency = wing.frequency_hz;
    let amplitude = flap_amplitude(&wing);
    let inverse_aspect = wing.chord / wing.hand_length;
    let (pi1, pi2) = seed_groups(
        hand.fold_ratio,
        inverse_aspect,
        wing.hand_length,
        amplitude,
        frequency,
        frequency,
    );
    let steady = run.steady_fold_range();
    let terms = run.mean_terms_while_unfolding();
    figures.extend([
        unfolded(
            "unfold_time",
            "unfold time: from release until the fold first comes within 1 deg of the stop",
            Unit::Seconds,
            run.unfold_time,
        ),
        unfolded(
            "unfold_wingbeats",
            "unfold time in wingbeats",
            Unit::Ratio,
            run.unfold_wingbeats(),
        ),
        unfolded(
            "averaged_unfold_wingbeats",
            "first-principles estimate: the cycle-mean centrifugal moment alone, by the energy \
             integral (wingbeats)",
            Unit::Ratio,
            wing.averaged_unfold_time().map(|t| t * frequency),
        ),
        number(
            "pi1",
            "Stowers & Lentink 2015 pi_1 (eq. 10) at f_fold = f_flap",
            Unit::Ratio,
            pi1,
        ),
        number(
            "pi2",
            "Stowers & Lentink 2015 pi_2 (eq. 10) at f_fold = f_flap",
            Unit::Ratio,
            pi2,
        ),
        number(
            "pi1_over_pi2",
            "pi_1 / pi_2, flapping over gravity (f_fold cancels)",
            Unit::Ratio,
            pi1 / pi2,
        ),
        steady_figure(
            "steady_fold_min",
            "smallest fold angle over the last wingbeat, the hand unfolded a wingbeat before it",
            steady.map(|r| r.0),
        ),
        steady_figure(
            "steady_fold_max",
            "largest fold angle over the last wingbeat, the hand unfolded a wingbeat before it",
            steady.map(|r| r.1),
        ),
        number(
            "stop_penetration",
            "deepest excursion past a stop",
            Unit::Angle,
            run.max_penetration,
        ),
        number(
            "stop_impacts",
            "impacts on the stops",
            Unit::Count,
            run.impacts.len() as f64,
        ),
        number(
            "unfolding_flapping_acceleration",
            "mean fold acceleration from flapping while unfolding (negative unfolds)",
            Unit::AngularAcceleration,
            terms.flapping,
        ),
        number(
            "unfolding_gravity_acceleration",
            "mean fold acceleration from gravity while unfolding",
            Unit::AngularAcceleration,
            terms.gravity,
        ),
        number(
            "unfolding_aero_acceleration",
            "mean fold acceleration from the air while unfolding",
            Unit::AngularAcceleration,
            terms.aero,
        ),
        number(
            "unfolding_wrist_acceleration",
            "mean fold acceleration from the wrist spring and damper while unfolding",
            Unit::AngularAcceleration,
            terms.wrist,
        ),
        number(
            "wing_axial_force",
            "air force of one wing along the body axis, mean over the last wingbeat",
            Unit::Force,
            run.last_beat_mean_axial_force(),
        ),
        number(
            "wrist_spring",
            "wrist spring toward the unfolded stop",
            Unit::Stiffness,
            wing.wrist_stiffness,
        ),
        number(
            "unfolded_within",
            "margin to the stop that counts as unfolded",
            Unit::Angle,
            UNFOLDED_WITHIN,
        ),
    ]);
    if hand.flap_from_wing {
        figures.push(number(
            "flap_amplitude",
            "flap amplitude, half the linkage's flap range",
            Unit::Angle,
            amplitude,
        ));
    }
    Ok(run)
}
