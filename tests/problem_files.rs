//! The committed problem files, read as a user would: through the binary's `analyze --json`
//! for the seed's published figures (seed 003, sections 3.3 and 3.5), through a search for
//! the flap-range synthesis targets, and each committed report against the one its problem
//! gives today: a report that no longer matches the code is stale, and fails.

use flapsynth::optimize::Study;
use flapsynth::problem::Problem;
use flapsynth::report::design_json;
use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn analyze_json(file: &str) -> serde_json::Value {
    let path = format!("{}/{file}", env!("CARGO_MANIFEST_DIR"));
    let output = Command::new(env!("CARGO_BIN_EXE_flapsynth"))
        .args(["analyze", &path, "--json"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    serde_json::from_slice(&output.stdout).expect("one JSON object")
}

fn assert_published(file: &str, up: f64, down: f64, range: f64) {
    let json = analyze_json(file);
    for (key, published) in [
        ("flap_up_deg", up),
        ("flap_down_deg", down),
        ("flap_range_deg", range),
    ] {
        let value = json[key].as_f64().unwrap();
        assert!(
            (value - published).abs() < 0.01,
            "{file}: {key} = {value}, published {published}"
        );
    }
    assert_eq!(json["mobility"], 1);
    if json["mechanism"]["kind"] == "four_bar" {
        assert_eq!(json["grashof"], "crank-rocker");
    }
}

#[test]
fn linkage_file_gives_the_published_figures_and_loop_json() {
    assert_published("problems/seed003_linkage.toml", 26.49, 28.65, 55.14);
    // Its one loop against the four-bar section's transmission figures (the same mechanism).
    let json = analyze_json("problems/seed003_linkage.toml");
    let four_bar = analyze_json("problems/seed003_single_crank.toml");
    let b = &json["transmission_by_loop"][0];
    assert_eq!(b["point"], "B");
    for (key, theirs) in [
        ("min_deg", "transmission_angle_min_deg"),
        ("max_deg", "transmission_angle_max_deg"),
    ] {
        let (mine, theirs) = (b[key].as_f64().unwrap(), four_bar[theirs].as_f64().unwrap());
        assert!((mine - theirs).abs() < 1e-9, "{key}: {mine} vs {theirs}");
    }
    // The loop's toggle clearance is the smaller of its distances from 0 and 180 deg.
    let (lo, hi) = (
        b["min_deg"].as_f64().unwrap(),
        b["max_deg"].as_f64().unwrap(),
    );
    let clearance = b["toggle_clearance_deg"].as_f64().unwrap();
    assert!((clearance - lo.min(180.0 - hi)).abs() < 1e-12);
    assert_eq!(b["toggle"], false);
    assert_eq!(json["traces"][0]["point"], "T");
    assert_eq!(json["traces"][0]["figure_eight"]["is_figure_eight"], false);
    assert_eq!(
        json["traces"][0]["figure_eight"]["crossings"]
            .as_array()
            .unwrap()
            .len(),
        0
    );
}

/// The four-bar synthesised from five of seed 003's own precision pairs flaps as the seed's
/// single-crank design does (section 3.3).
#[test]
fn function_generation_file_gives_the_published_figures() {
    assert_published(
        "problems/seed003_function_generation.toml",
        26.49,
        28.65,
        55.14,
    );
}

/// Every committed problem loads, and its report is committed under `reports/<name>/`.
#[test]
fn every_problem_loads_and_has_its_report() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut count = 0;
    for entry in std::fs::read_dir(root.join("problems")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let problem = Problem::load(&path).unwrap_or_else(|e| panic!("{e}"));
            let report = root.join("reports").join(&problem.name);
            for file in ["report.md", "design.json"] {
                assert!(
                    report.join(file).is_file(),
                    "{} lacks {file}",
                    report.display()
                );
            }
            count += 1;
        }
    }
    assert!(count >= 12, "{count} problems");
}

#[test]
fn single_crank_file_gives_the_published_figures() {
    assert_published("problems/seed003_single_crank.toml", 26.49, 28.65, 55.14);
}

#[test]
fn dual_crank_file_gives_the_published_figures() {
    assert_published("problems/seed003_dual_crank.toml", 55.34, 6.21, 61.55);
    // The seed's dual-crank design breaks two rows of its own Table 3.4 (see the file).
    let json = analyze_json("problems/seed003_dual_crank.toml");
    let margin = |name: &str| {
        json["constraints"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["name"] == name)
            .unwrap()["margin"]
            .as_f64()
            .unwrap()
    };
    // 140 deg minus the largest transmission angle, acos((29^2 + 30^2 - 57^2) / (2 29 30)).
    let mu_max = ((29f64.powi(2) + 30f64.powi(2) - 57f64.powi(2)) / (2.0 * 29.0 * 30.0))
        .acos()
        .to_degrees();
    assert!((margin("transmission_angle_max") - (140.0 - mu_max)).abs() < 1e-9);
    // The rocker lever reaches 30 mm inboard of O4, which is 42 cos 67 deg from the mirror plane.
    let clash = 42.0 * 67f64.to_radians().cos() - 30.0;
    assert!(
        (margin("clash") - clash).abs() < 1e-9,
        "clash {}",
        margin("clash")
    );
}

#[test]
fn target_flap_search_meets_its_targets() {
    let problem = Problem::load(Path::new("problems/target_flap.toml")).unwrap();
    let search = Study::run(&problem).unwrap().search.unwrap();
    assert!(search.feasible);
    let f = search.best.figures_json();
    let deg = |key: &str| f[key].as_f64().unwrap();
    assert!(
        (deg("flap_up_deg") - 40.0).abs() <= 0.1,
        "flap up {}",
        deg("flap_up_deg")
    );
    assert!(
        (deg("flap_down_deg") - 20.0).abs() <= 0.1,
        "flap down {}",
        deg("flap_down_deg")
    );
    assert!(
        deg("transmission_angle_min_deg") >= 40.0 && deg("transmission_angle_max_deg") <= 140.0
    );
    assert_eq!(f["grashof"], "crank-rocker");
    // The minimax optimum balances the two departures from 90 deg.
    let (low, high) = (
        90.0 - deg("transmission_angle_min_deg"),
        deg("transmission_angle_max_deg") - 90.0,
    );
    assert!((low - high).abs() < 1e-6, "departures {low} and {high}");
}

/// Where `fresh` differs from `committed`: a key one has and the other lacks, a different
/// string, flag or list length, or a number more than 1e-9 apart relative to the larger (or
/// 1e-12 apart, for round-off zeros). The search's wall time is skipped.
fn differences(committed: &Value, fresh: &Value, path: &str, out: &mut Vec<String>) {
    match (committed, fresh) {
        (Value::Object(a), Value::Object(b)) => {
            for key in a.keys().chain(b.keys().filter(|k| !a.contains_key(*k))) {
                if key == "wall_time_s" {
                    continue;
                }
                match (a.get(key), b.get(key)) {
                    (Some(x), Some(y)) => differences(x, y, &format!("{path}.{key}"), out),
                    (Some(_), None) => out.push(format!("{path}.{key}: no longer written")),
                    (None, _) => out.push(format!("{path}.{key}: new, not committed")),
                }
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (k, (x, y)) in a.iter().zip(b).enumerate() {
                differences(x, y, &format!("{path}[{k}]"), out);
            }
        }
        (Value::Number(a), Value::Number(b)) => {
            let (x, y) = (a.as_f64().unwrap(), b.as_f64().unwrap());
            let d = (x - y).abs();
            if d > 1e-9 * x.abs().max(y.abs()) && d > 1e-12 {
                out.push(format!("{path}: committed {x}, now {y}"));
            }
        }
        (a, b) if a != b => out.push(format!("{path}: committed {a}, now {b}")),
        _ => {}
    }
}

/// The committed `reports/<name>/design.json` of `problems/<file>.toml` is the one the problem
/// gives today.
fn assert_fresh(file: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let problem = Problem::load(&root.join("problems").join(format!("{file}.toml"))).unwrap();
    let committed = root.join("reports").join(&problem.name).join("design.json");
    let committed: Value =
        serde_json::from_str(&std::fs::read_to_string(&committed).unwrap()).unwrap();
    let fresh = design_json(&Study::run(&problem).unwrap());
    let mut found = Vec::new();
    differences(&committed, &fresh, "", &mut found);
    assert!(
        found.is_empty(),
        "reports/{}/design.json is stale (regenerate it with `flapsynth run problems/{file}.toml`): {}{}",
        problem.name,
        found[..found.len().min(8)].join("; "),
        if found.len() > 8 { "; ..." } else { "" }
    );
}

macro_rules! committed_reports_are_fresh {
    ($($test:ident: $file:literal),* $(,)?) => {
        $(
            #[test]
            fn $test() {
                assert_fresh($file);
            }
        )*

        /// Every committed problem has its freshness test above.
        #[test]
        fn every_problem_has_a_freshness_test() {
            let root = Path::new(env!("CARGO_MANIFEST_DIR"));
            let mut files: Vec<String> = std::fs::read_dir(root.join("problems"))
                .unwrap()
                .filter_map(|e| {
                    let path = e.ok()?.path();
                    (path.extension()? == "toml")
                        .then(|| path.file_stem().unwrap().to_string_lossy().into_owned())
                })
                .collect();
            files.sort();
            let mut tested = vec![$($file),*];
            tested.sort();
            assert_eq!(files, tested);
        }
    };
}

committed_reports_are_fresh! {
    fresh_figure_eight_fold: "figure_eight_fold",
    fresh_figure_eight_path: "figure_eight_path",
    fresh_fourbar_coupler_path: "fourbar_coupler_path",
    fresh_seed000_bat_lift: "seed000_bat_lift",
    fresh_seed000_bat_wing: "seed000_bat_wing",
    fresh_seed001_fold_lift: "seed001_fold_lift",
    fresh_seed001_fold_wing: "seed001_fold_wing",
    fresh_seed003_dual_crank: "seed003_dual_crank",
    fresh_seed003_flight_example: "seed003_flight_example",
    fresh_seed003_flight_linkage: "seed003_flight_linkage",
    fresh_seed003_function_generation: "seed003_function_generation",
    fresh_seed003_lift_vs_power: "seed003_lift_vs_power",
    fresh_seed003_linkage: "seed003_linkage",
    fresh_seed003_min_power: "seed003_min_power",
    fresh_seed003_min_power_thin_plate: "seed003_min_power_thin_plate",
    fresh_seed003_safe_zone: "seed003_safe_zone",
    fresh_seed002_fold_ratios: "seed002_fold_ratios",
    fresh_seed002_unfolding: "seed002_unfolding",
    fresh_seed003_single_crank: "seed003_single_crank",
    fresh_seed003_single_crank_robust: "seed003_single_crank_robust",
    fresh_seed004_spring_wing: "seed004_spring_wing",
    fresh_seed004_spring_wing_drag_tenth: "seed004_spring_wing_drag_tenth",
    fresh_seed004_spring_wing_lift_per_power: "seed004_spring_wing_lift_per_power",
    fresh_sine_flap_synthesis: "sine_flap_synthesis",
    fresh_target_flap: "target_flap",
    fresh_unfold_in_half_beat: "unfold_in_half_beat",
    fresh_unfolding_on_four_bar: "unfolding_on_four_bar",
}
