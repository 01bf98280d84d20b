//! The passive hand wing (seed 002) through the problem files: the optimum against a
//! bisection, a linkage's flap driving the hand, the sweeps' thread independence, and bad
//! input refused at its line.

mod common;

use common::committed;
use flapsynth::optimize::Study;
use flapsynth::problem::Problem;

fn problem(file: &str) -> Problem {
    Problem::load(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("problems")
            .join(file),
    )
    .unwrap()
}

/// The unfold wingbeats of `problem`'s mechanism with `edits` to its keys.
fn unfold_wingbeats(problem: &Problem, edits: &[(&str, f64)]) -> Option<f64> {
    let mut spec = problem.mechanism.clone();
    for (key, value) in edits {
        spec = spec.with_parameter(key, *value).unwrap();
    }
    let e = flapsynth::evaluate::evaluate_in(&spec, problem).unwrap();
    e.figures().get("unfold_wingbeats").and_then(|f| f.si())
}

/// The smallest amplitude that unfolds within half a wingbeat sits on the constraint, and a
/// bisection on the amplitude alone at the optimum's frequency finds the same amplitude.
#[test]
fn the_half_beat_optimum_is_the_bisected_amplitude() {
    let problem = problem("unfold_in_half_beat.toml");
    let study = Study::run(&problem).unwrap();
    let search = study.search.as_ref().unwrap();
    assert!(search.best.feasible());
    let margin = common::margin(&search.best, "unfold_wingbeats_max");
    assert!(
        margin.abs() < 1e-6,
        "the constraint is active: margin {margin}"
    );
    let amplitude = search.best.spec.parameter("flap_amplitude_deg").unwrap();
    let frequency = search.best.spec.parameter("flap_frequency_hz").unwrap();
    // Bisection: at `lo` the hand needs more than half a beat, at `hi` no more.
    let beats = |a: f64| {
        unfold_wingbeats(
            &problem,
            &[("flap_amplitude_deg", a), ("flap_frequency_hz", frequency)],
        )
        .unwrap_or(f64::INFINITY)
    };
    let (mut lo, mut hi) = (10.0, 80.0);
    assert!(beats(lo) > 0.5 && beats(hi) <= 0.5);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if beats(mid) > 0.5 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    assert!(
        (amplitude - hi).abs() < 1e-3,
        "optimum {amplitude} deg vs bisection {hi} deg"
    );
}

const FOUR_BAR_FLAP: &str = r#"
[mechanism]
kind = "unfolding_wing"
flap = "linkage"
flap_frequency_hz = 14.0
fold_ratio = 2.5

[mechanism.linkage]
kind = "four_bar"
crank_mm = 13.0
coupler_mm = 64.0
rocker_mm = 31.0
ground_mm = 58.0
ground_angle_deg = 85.94
circuit = "crossed"
"#;

/// A crank-rocker's flap drives the hand: its amplitude is half the four-bar's own flap
/// range, and the hand unfolds.
#[test]
fn a_four_bar_flaps_the_hand() {
    let text = format!("name = \"four_bar_hand\"\n{FOUR_BAR_FLAP}");
    let problem = Problem::parse(&text, "four_bar_hand.toml").unwrap();
    let study = Study::analyze(&problem).unwrap();
    let figures = study.nominal.figures();
    let range = figures.get("flap_range").unwrap().si().unwrap();
    let amplitude = figures.get("flap_amplitude").unwrap().si().unwrap();
    assert!(
        (amplitude - range / 2.0).abs() < 1e-9,
        "{amplitude} vs {}",
        range / 2.0
    );
    let beats = figures.get("unfold_wingbeats").unwrap().si().unwrap();
    assert!(beats > 0.0 && beats < 3.0, "{beats}");
    // The linkage's keys are design keys of the hand's section.
    assert!(problem
        .mechanism
        .parameter_keys()
        .contains(&"linkage.crank_mm".to_string()));
}

/// The sweeps are the same for one thread and for two.
#[test]
fn the_sweeps_do_not_depend_on_the_thread_count() {
    let text = committed("seed002_fold_ratios.toml");
    assert_eq!(
        common::analyze_json_on_threads(&text, "1"),
        common::analyze_json_on_threads(&text, "2")
    );
}

fn refused_at(edits: &[(&str, &str)], needle: &str, field: &str) {
    common::assert_refused_at("seed002_unfolding.toml", edits, needle, field);
}

#[test]
fn bad_input_is_refused_at_its_line() {
    refused_at(
        &[("fold_ratio = 2.5", "fold_ratio = 1.0")],
        "fold_ratio = 1.0",
        "mechanism.fold_ratio",
    );
    refused_at(
        &[("stop_deg = 7.0", "stop_deg = 95.0")],
        "stop_deg",
        "mechanism.stop_deg",
    );
    refused_at(
        &[("stop_deg = 7.0", "stop_deg = 0.0")],
        "stop_deg",
        "mechanism.stop_deg",
    );
    refused_at(
        &[(
            "chord_mm = 80.0",
            "chord_mm = 80.0\nleading_edge_g_per_m = -1.6",
        )],
        "leading_edge_g_per_m",
        "mechanism.leading_edge_g_per_m",
    );
    refused_at(
        &[("wingbeats = 4.0", "wingbeats = 4.0\nrelease_phase = 1.5")],
        "release_phase",
        "mechanism.release_phase",
    );
    refused_at(
        &[("values = [2.0, 2.2, 2.5]", "values = [2.0, 0.9, 2.5]")],
        "values = [2.0, 0.9, 2.5]",
        "unfold_sweep[1].values[1]",
    );
    refused_at(
        &[("key = \"gravity_scale\"", "key = \"gravity\"")],
        "key = \"gravity\"",
        "unfold_sweep[5].key",
    );
}

/// The seed-002 design (without its sweeps) with `edits`, evaluated: (unfold wingbeats,
/// impacts, penetration deg).
fn seed_design(edits: &[(&str, &str)]) -> (Option<f64>, f64, f64) {
    let text = committed("seed002_unfolding.toml");
    let cut = text.find("[[unfold_sweep]]").expect("the file has sweeps");
    let text = common::edited(&text[..cut], edits);
    let problem = Problem::parse(&text, "edited.toml").unwrap();
    let e = flapsynth::evaluate::evaluate_in(&problem.mechanism, &problem).unwrap();
    let f = e.figures();
    (
        f.get("unfold_wingbeats").and_then(|f| f.si()),
        f.get("stop_impacts").and_then(|f| f.si()).unwrap(),
        f.get("stop_penetration")
            .and_then(|f| f.si())
            .unwrap()
            .to_degrees(),
    )
}

/// Released at a top of stroke a thousandth of a degree above level (gravity then barely
/// presses the hand into its folded stop), the hand unfolds as it does a hundredth of a
/// degree lower, where gravity pulls it out.
#[test]
fn a_hand_pressed_on_its_folded_stop_still_leaves_it() {
    let (pressed, ..) = seed_design(&[("flap_offset_deg = 6.3", "flap_offset_deg = -20.399")]);
    let (free, ..) = seed_design(&[("flap_offset_deg = 6.3", "flap_offset_deg = -20.39")]);
    let (pressed, free) = (pressed.unwrap(), free.unwrap());
    assert!((pressed - free).abs() < 0.01, "{pressed} vs {free}");
}

/// The unfold time is continuous in the release phase: at -0.0412 wingbeats (where the hand
/// swings back onto its folded stop) it lies within 1e-3 of the mean of its neighbours
/// 0.0004 either side.
#[test]
fn unfold_time_is_continuous_in_the_release_phase() {
    let at = |phase: &str| {
        seed_design(&[(
            "wingbeats = 4.0",
            &format!("wingbeats = 4.0\nrelease_phase = {phase}"),
        )])
        .0
        .unwrap()
    };
    let (before, mid, after) = (at("-0.0416"), at("-0.0412"), at("-0.0408"));
    assert!(
        (mid - 0.5 * (before + after)).abs() < 1e-3,
        "{before} {mid} {after}"
    );
}

/// At 700 Hz the hand meets its unfolded stop (it is driven far past the soft stop, but the
/// contact is seen and counted).
#[test]
fn a_fast_flap_meets_its_stop() {
    let (beats, impacts, depth) =
        seed_design(&[("flap_frequency_hz = 14.0", "flap_frequency_hz = 700.0")]);
    assert!(beats.is_some());
    assert!(impacts >= 1.0, "{impacts}");
    assert!(depth > 0.0, "{depth}");
}

/// A flapped arm's cycle runs on the flap's own clock (14 Hz), not on `[analysis]`'s default
/// 1 Hz: its time step is 1 / (14 steps) s, and the tip's speed at mid-stroke is the hand
/// calculation `L A 2 pi f` of a sinusoid `offset + A sin(2 pi f t)` on a 200 mm arm.
#[test]
fn the_flapped_arm_runs_at_its_flap_frequency() {
    let p = problem("seed002_unfolding.toml");
    assert_eq!(
        p.analysis.frequency_hz, 1.0,
        "the file leaves [analysis] at its default"
    );
    let model = p.mechanism.build().unwrap();
    let motion = flapsynth::Motion::sample(&model, 120, p.analysis.frequency_hz, true).unwrap();
    assert_eq!(motion.frequency_hz(), 14.0);
    assert!((motion.time(1) - 1.0 / (14.0 * 120.0)).abs() < 1e-15);
    let tip = model.mechanism.id("T").unwrap();
    let speed = motion.pose(0).unwrap().velocity[tip.0].norm() * motion.crank_speed();
    let expected = 0.200 * 20.4f64.to_radians() * std::f64::consts::TAU * 14.0;
    assert!(
        (speed - expected).abs() < 1e-9 * expected,
        "{speed} against {expected}"
    );
}
