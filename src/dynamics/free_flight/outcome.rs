//! The classes of seed 003's safe-zone chart (section 7.4.1), decided from a flight's samples
//! by rules a file states:
//!
//! 1. **flip**: at any sample the body's z axis points up (`cos(roll) cos(pitch) < 0`);
//! 2. **crash**: the centre of mass reaches the ground, or over the judged window (the run's
//!    last `judge_window` seconds) the path descends steeper than `crash_path_angle` (a dive,
//!    or a stalled fall);
//! 3. **pitch oscillation**: over the window the pitch swings (highest less lowest) more than
//!    `max_pitch_swing`;
//! 4. otherwise safe: **climb** when the window's mean climb rate exceeds `climb_rate`, else
//!    **glide**.
//!
//! The rules are tried in that order; the first that holds names the outcome.

use super::FlightRun;
use serde::Serialize;

/// The thresholds of the classes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutcomeRules {
    /// The last part of the run that is judged, s.
    pub judge_window: f64,
    /// Largest pitch swing (highest less lowest) in the window that is not an oscillation of
    /// dangerous amplitude, rad.
    pub max_pitch_swing: f64,
    /// Steepest mean descent in the window that is still a glide, rad (positive).
    pub crash_path_angle: f64,
    /// Mean climb rate in the window above which a safe flight climbs, m/s.
    pub climb_rate: f64,
}

/// A flight's class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Safe, gaining height.
    Climb,
    /// Safe, not gaining height.
    Glide,
    /// The pitch swings with dangerous amplitude.
    PitchOscillation,
    /// Turned upside down.
    Flip,
    /// Met the ground, or dives.
    Crash,
}

impl Outcome {
    /// The class as the JSON writes it.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Climb => "climb",
            Outcome::Glide => "glide",
            Outcome::PitchOscillation => "pitch_oscillation",
            Outcome::Flip => "flip",
            Outcome::Crash => "crash",
        }
    }

    /// Climbs and glides are safe.
    pub fn is_safe(self) -> bool {
        matches!(self, Outcome::Climb | Outcome::Glide)
    }

    /// Every class, safe first.
    pub const ALL: [Outcome; 5] = [
        Outcome::Climb,
        Outcome::Glide,
        Outcome::PitchOscillation,
        Outcome::Flip,
        Outcome::Crash,
    ];
}

/// The outcome and the measures it was decided on.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// The class.
    pub outcome: Outcome,
    /// Which rule decided, in words.
    pub reason: String,
    /// Mean climb rate over the window, m/s.
    pub mean_climb_rate: f64,
    /// Mean path angle over the window, rad.
    pub mean_path_angle: f64,
    /// Pitch swing over the window, rad.
    pub pitch_swing: f64,
}

/// The class of `run` under `rules`.
pub fn classify(run: &FlightRun, rules: &OutcomeRules) -> Verdict {
    let samples = &run.samples;
    let last = samples.last().expect("a run records its start");
    let from = last.time - rules.judge_window;
    let window: Vec<_> = samples.iter().filter(|s| s.time >= from).collect();
    let first = window.first().copied().unwrap_or(last);
    let span = last.time - first.time;
    let rise = last.altitude - first.altitude;
    let mean_climb_rate = if span > 0.0 { rise / span } else { 0.0 };
    let run_along = (last.distance - first.distance).hypot(last.lateral - first.lateral);
    let mean_path_angle = if span > 0.0 {
        rise.atan2(run_along)
    } else {
        0.0
    };
    let (low, high) = window
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), s| {
            (l.min(s.pitch), h.max(s.pitch))
        });
    let pitch_swing = if high >= low { high - low } else { 0.0 };
    let verdict = |outcome, reason: String| Verdict {
        outcome,
        reason,
        mean_climb_rate,
        mean_path_angle,
        pitch_swing,
    };
    if let Some(flipped) = samples.iter().find(|s| s.upside_down) {
        return verdict(
            Outcome::Flip,
            format!("upside down at {:.2} s", flipped.time),
        );
    }
    if let Some(t) = run.ground_contact {
        return verdict(Outcome::Crash, format!("met the ground at {t:.2} s"));
    }
    if mean_path_angle < -rules.crash_path_angle {
        return verdict(
            Outcome::Crash,
            format!(
                "descends at {:.1} deg, steeper than {:.1} deg",
                -mean_path_angle.to_degrees(),
                rules.crash_path_angle.to_degrees()
            ),
        );
    }
    if pitch_swing > rules.max_pitch_swing {
        return verdict(
            Outcome::PitchOscillation,
            format!(
                "pitch swings {:.1} deg, more than {:.1} deg",
                pitch_swing.to_degrees(),
                rules.max_pitch_swing.to_degrees()
            ),
        );
    }
    if mean_climb_rate > rules.climb_rate {
        verdict(
            Outcome::Climb,
            format!("climbs at {mean_climb_rate:.2} m/s"),
        )
    } else {
        let reason = if mean_climb_rate > 0.0 {
            format!(
                "climbs at {mean_climb_rate:.2} m/s, not above the {:.2} m/s of a climb",
                rules.climb_rate
            )
        } else {
            format!("descends at {:.2} m/s", -mean_climb_rate)
        };
        verdict(Outcome::Glide, reason)
    }
}
