//! Free flight through the command line: the seed's example case and chart, the linkage's
//! own beat, the chart's independence of the thread count, and bad `[simulation]` input.

mod common;

use serde_json::Value;

fn json(text: &str, threads: &str) -> Value {
    serde_json::from_slice(&common::analyze_json_on_threads(text, threads)).unwrap()
}

#[test]
fn the_seed_example_flies_safely_and_trims_near_it() {
    // Seed 003 section 7.4.2: at 4 Hz with the tail at 10 deg the model levels off; here it
    // must at least be safe (the report sets its descent beside the seed's level flight).
    let v = json(&common::committed("seed003_flight_example.toml"), "2");
    let flight = &v["flight"];
    let outcome = flight["outcome"].as_str().unwrap();
    assert!(["glide", "climb"].contains(&outcome), "{outcome}");
    let trim = &flight["trim"];
    let residual = trim["residual"].as_array().unwrap();
    assert!(residual.iter().all(|r| r.as_f64().unwrap().abs() < 1e-9));
    for m in trim["modes"].as_array().unwrap() {
        assert!(m["stable"].as_bool().unwrap(), "{m}");
    }
    // The sinusoid's limits are Table 7.2's.
    let range = flight["flap_range_deg"].as_array().unwrap();
    assert!((range[0].as_f64().unwrap() + 6.2).abs() < 1e-9);
    assert!((range[1].as_f64().unwrap() - 55.34).abs() < 1e-9);
}

#[test]
fn the_linkage_beat_flies_the_four_bar_limits() {
    // The dual-crank four-bar's own flap: its limits are the kinematics' 55.340 deg up and
    // 6.209 deg down (reports/seed003_dual_crank), to the table's interpolation, 1e-3 deg.
    let text = common::edited(
        &common::committed("seed003_flight_example.toml"),
        &[
            ("flap = \"sinusoid\"", "flap = \"linkage\""),
            ("flap_up_deg = 55.34\n", ""),
            ("flap_down_deg = 6.2\n", ""),
        ],
    );
    let v = json(&text, "2");
    let range = v["flight"]["flap_range_deg"].as_array().unwrap();
    assert!(
        (range[0].as_f64().unwrap() + 6.209).abs() < 1e-3,
        "{range:?}"
    );
    assert!(
        (range[1].as_f64().unwrap() - 55.340).abs() < 1e-3,
        "{range:?}"
    );
    assert!(v["flight"]["outcome"].is_string());
}

#[test]
fn the_chart_is_row_major_and_the_same_on_any_thread_count() {
    let text = common::edited(
        &common::committed("seed003_safe_zone.toml"),
        &[
            (
                "frequencies_hz = [0, 2, 4, 6, 8, 10, 12]",
                "frequencies_hz = [0, 6, 12]",
            ),
            (
                "tail_elevations_deg = [-20, -10, 0, 10, 20, 30, 40, 50, 60, 70]",
                "tail_elevations_deg = [-20, 10, 40]",
            ),
            ("duration_s = 10.0", "duration_s = 5.0"),
        ],
    );
    let one = common::analyze_json_on_threads(&text, "1");
    let two = common::analyze_json_on_threads(&text, "2");
    assert_eq!(one, two);
    let v: Value = serde_json::from_slice(&one).unwrap();
    let cells = v["safe_zone"].as_array().unwrap();
    assert_eq!(cells.len(), 9);
    let frequencies = [0.0, 6.0, 12.0];
    let tails = [-20.0, 10.0, 40.0];
    for (k, c) in cells.iter().enumerate() {
        assert_eq!(c["frequency_hz"].as_f64().unwrap(), frequencies[k / 3]);
        assert_eq!(c["tail_elevation_deg"].as_f64().unwrap(), tails[k % 3]);
        assert!(c["outcome"].is_string());
    }
}

#[test]
fn bad_simulations_are_refused_at_their_line() {
    let file = "seed003_flight_example.toml";
    common::assert_refused_at(
        file,
        &[("duration_s = 10.0", "duration_s = -1.0")],
        "duration_s = -1.0",
        "simulation.duration_s",
    );
    common::assert_refused_at(
        file,
        &[("[0.0, 0.0546, 0.0]", "[0.0, -0.0546, 0.0]")],
        "inertia_kg_m2",
        "simulation.airframe.inertia_kg_m2",
    );
    common::assert_refused_at(
        file,
        &[("tail_area_m2 = 0.3324", "tail_area_m2 = 0.0"), ("[simulation.trim]\nspeed_m_s = 9.0\nmax_frequency_hz = 12.0\ntail_elevation_range_deg = [-40.0, 70.0]\n", "")],
        "tail_elevation_deg = 10.0",
        "simulation.tail_elevation_deg",
    );
    common::assert_refused_at(
        file,
        &[("initial_altitude_m = 100.0", "initial_altitude_m = -2.0")],
        "initial_altitude_m = -2.0",
        "simulation.initial_altitude_m",
    );
    common::assert_refused_at(
        file,
        &[("flap = \"sinusoid\"", "flap = \"linkage\"")],
        "flap_up_deg = 55.34",
        "simulation.flap_up_deg",
    );
    common::assert_refused_at(
        file,
        &[("strips = 51", "strips = 100000")],
        "strips = 100000",
        "simulation.airframe.strips",
    );
    common::assert_refused_at(
        file,
        &[("tail_roll_deg = 0.0", "tail_roll_deg = 5.0")],
        "tail_roll_deg = 5.0",
        "simulation.tail_roll_deg",
    );
    // 600 s at 4 Hz on 400 strips a wing: 38,400 samples of 801 strips, 3.1e7 strip
    // evaluations, above one flight's 2e7.
    common::assert_refused_at(
        file,
        &[
            ("duration_s = 10.0", "duration_s = 600.0"),
            ("strips = 51", "strips = 400"),
        ],
        "duration_s = 600.0",
        "simulation.duration_s",
    );
    common::assert_refused_at(
        file,
        &[("judge_window_s = 4.0", "judge_window_s = 40.0")],
        "judge_window_s = 40.0",
        "simulation.outcome.judge_window_s",
    );
}

#[test]
fn the_readings_the_files_reject_have_no_level_flight() {
    // The two printed values the seed-003 files do not take: with either, the trim's 24
    // Levenberg-Marquardt starts find no level flight at 9 m/s between 0 and 12 Hz, and the
    // least residual they reach is far from a near miss (above 0.1 m/s^2).
    for edit in [
        ("tail_area_m2 = 0.3324", "tail_area_m2 = 0.03324"),
        ("drag_0 = 0.02", "drag_0 = 0.2"),
    ] {
        let text = common::edited(&common::committed("seed003_flight_example.toml"), &[edit]);
        let v = json(&text, "2");
        let trim = &v["flight"]["trim"];
        assert_eq!(trim["found"], Value::Bool(false), "{edit:?}: {trim}");
        let reason = trim["reason"].as_str().unwrap();
        let least: f64 = reason
            .split("least residual ")
            .nth(1)
            .and_then(|r| r.split(' ').next())
            .and_then(|r| r.parse().ok())
            .unwrap();
        assert!(least > 0.1, "{reason}");
    }
}

#[test]
fn the_trim_finds_level_flight_over_a_range_of_speeds() {
    // At 14 m/s an independent Levenberg-Marquardt search (unbounded, its own starts) found
    // 6.189 Hz, tail 5.78 deg, pitch 4.75 deg; the trim must find the same root.
    let text = common::edited(
        &common::committed("seed003_flight_example.toml"),
        &[("\nspeed_m_s = 9.0", "\nspeed_m_s = 14.0")],
    );
    let trim = json(&text, "2")["flight"]["trim"].clone();
    let value = |k: &str| trim[k].as_f64().unwrap_or(f64::NAN);
    assert!((value("frequency_hz") - 6.189).abs() < 1e-3, "{trim}");
    assert!((value("tail_elevation_deg") - 5.78).abs() < 1e-2, "{trim}");
    assert!((value("pitch_deg") - 4.75).abs() < 1e-2, "{trim}");
}
