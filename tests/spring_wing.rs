//! The spring wing (seed 004) through the problem files: the map's properties, the
//! optimisation against an exhaustive search, thread-count independence, and bad input.

mod common;

use common::{committed, edited, flapsynth, refused};
use flapsynth::optimize::Study;
use flapsynth::problem::Problem;

/// A small map of the seed wing (pitch phase over a whole turn, three frequencies).
const SMALL_MAP: &str = r#"
[map]
x = { key = "pitch_phase_deg", from = -180.0, to = 180.0, count = 5 }
y = { key = "torque_frequency_hz", from = 0.5, to = 0.8, count = 4 }
"#;

fn small_map_problem() -> String {
    let text = committed("seed004_spring_wing.toml");
    let cut = text
        .find("# The thesis's sweep")
        .expect("the file has its map");
    format!("{}{SMALL_MAP}", &text[..cut])
}

/// Shifting the pitch phase by a whole turn is the same wing: the map's first and last
/// columns (-180 and +180 deg) agree to the integrator's tolerance.
#[test]
fn a_whole_turn_of_pitch_phase_repeats_the_map() {
    let problem = Problem::parse(&small_map_problem(), "small.toml").unwrap();
    let study = Study::run(&problem).unwrap();
    let map = study.map.as_ref().unwrap();
    assert_eq!(map.failed_points, 0);
    let nx = map.x.len();
    for row in 0..map.y.len() {
        let (first, last) = (row * nx, row * nx + nx - 1);
        for values in [
            &map.stroke_amplitude_deg,
            &map.mean_lift_N,
            &map.mean_input_power_W,
            &map.kinematic_phase_deg,
        ] {
            let (a, b) = (values[first].unwrap(), values[last].unwrap());
            assert!(
                (a - b).abs() <= 1e-6 * a.abs().max(1.0),
                "row {row}: {a} vs {b}"
            );
        }
    }
    // Each line's refined resonance is at least as large as every grid value on its line.
    for r in &map.resonance {
        let ix = map.x.iter().position(|&x| x == r.at).unwrap();
        for iy in 0..map.y.len() {
            let a = map.stroke_amplitude_deg[iy * nx + ix].unwrap();
            assert!(r.stroke_amplitude_deg >= a - 1e-9, "{r:?} below {a}");
        }
    }
}

/// The map is the same for one thread and for two.
#[test]
fn the_map_does_not_depend_on_the_thread_count() {
    let text = small_map_problem();
    assert_eq!(
        common::analyze_json_on_threads(&text, "1"),
        common::analyze_json_on_threads(&text, "2")
    );
}

/// The search's optimum is at least as good as the best feasible point of a dense grid over
/// the same two variables, and sits on the lift constraint.
#[test]
fn the_lift_per_power_optimum_beats_an_exhaustive_grid() {
    let problem = Problem::load(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("problems/seed004_spring_wing_lift_per_power.toml"),
    )
    .unwrap();
    let study = Study::run(&problem).unwrap();
    let search = study.search.as_ref().unwrap();
    assert!(search.best.feasible());
    let lift = common::margin(&search.best, "mean_lift_min");
    assert!(
        lift.abs() < 1e-6,
        "the lift constraint is active: margin {lift}"
    );
    let best = search.objective;
    let mut grid_best = f64::NEG_INFINITY;
    for i in 0..=24 {
        let stiffness = 0.1 + 2.9 * i as f64 / 24.0;
        for j in 0..36 {
            let phase = -180.0 + 10.0 * j as f64;
            let spec = problem
                .mechanism
                .with_parameter("stiffness_nm_per_rad", stiffness)
                .unwrap()
                .with_parameter("pitch_phase_deg", phase)
                .unwrap();
            let Ok(e) = flapsynth::evaluate::evaluate_in(&spec, &problem) else {
                continue;
            };
            if e.feasible() {
                let value = e.figures().get("lift_per_power").unwrap().si().unwrap();
                grid_best = grid_best.max(value);
            }
        }
    }
    assert!(grid_best.is_finite());
    assert!(
        best >= grid_best - 1e-9,
        "optimum {best} below the grid's best feasible {grid_best}"
    );
    // Beside the ideal actuator disc of the swept sector, the wing needs more power.
    let merit = search
        .best
        .figures()
        .get("figure_of_merit")
        .unwrap()
        .si()
        .unwrap();
    assert!(merit > 0.0 && merit < 1.0, "figure of merit {merit}");
}

fn refused_at(edits: &[(&str, &str)], needle: &str, field: &str) {
    common::assert_refused_at("seed004_spring_wing.toml", edits, needle, field);
}

#[test]
fn bad_input_is_refused_at_its_line() {
    refused_at(
        &[("inertia_kg_m2 = 0.013", "inertia_kg_m2 = 0.0")],
        "inertia_kg_m2",
        "mechanism.inertia_kg_m2",
    );
    refused_at(
        &[(
            "stiffness_nm_per_rad = 0.416",
            "stiffness_nm_per_rad = -1.0",
        )],
        "stiffness_nm_per_rad",
        "mechanism.stiffness_nm_per_rad",
    );
    refused_at(
        &[("torque_frequency_hz = 0.7", "torque_frequency_hz = 0")],
        "torque_frequency_hz = 0",
        "mechanism.torque_frequency_hz",
    );
    refused_at(&[("count = 25", "count = 1")], "count = 1", "map.x.count");
    refused_at(
        &[("span_elements = 10", "span_elements = 0")],
        "span_elements",
        "mechanism.span_elements",
    );
    refused_at(
        &[("key = \"pitch_phase_deg\"", "key = \"wing_mass_g\"")],
        "wing_mass_g",
        "map.x.key",
    );
}

/// Undamped and driven exactly at its natural frequency, the wing has no periodic steady
/// state: the file is refused (exit 2) with a line that says so, never given a result.
#[test]
fn no_steady_state_is_reported_as_such() {
    let text = edited(
        &committed("seed004_spring_wing.toml"),
        &[
            ("drag_scale = 1.0", "drag_scale = 0.0"),
            (
                "torque_frequency_hz = 0.7",
                "torque_frequency_hz = 0.9003163161571062",
            ),
        ],
    );
    let refusal = refused(&text);
    assert!(
        refusal
            .message
            .contains("the periodic steady state was not found"),
        "{}",
        refusal.message
    );
    assert!(refusal.message.contains("mechanism"), "{}", refusal.message);
}

/// `analyze --json` carries the map, every number finite.
#[test]
fn analyze_json_carries_the_map() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("small.toml");
    std::fs::write(&file, small_map_problem()).unwrap();
    let out = flapsynth(&["analyze", file.to_str().unwrap(), "--json"]);
    assert!(out.status.success());
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let map = &value["map"];
    assert_eq!(map["x_key"], "pitch_phase_deg");
    assert_eq!(map["stroke_amplitude_deg"].as_array().unwrap().len(), 20);
    assert!(map["amplitude_resonance_hz"].as_f64().unwrap() > 0.5);
    assert!(value["natural_frequency_hz"].as_f64().is_some());
    fn every_number_is_finite(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
            serde_json::Value::Array(items) => items.iter().all(every_number_is_finite),
            serde_json::Value::Object(map) => map.values().all(every_number_is_finite),
            _ => true,
        }
    }
    assert!(every_number_is_finite(&value));
}
