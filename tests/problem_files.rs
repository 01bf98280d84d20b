//! The committed problem files, read as a user would: through the binary's `analyze --json`
//! for the seed's published figures (seed 003, sections 3.3 and 3.5), and through a search for
//! the flap-range synthesis targets.

use flapsynth::optimize::Study;
use flapsynth::problem::Problem;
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
    if json["mechanism"] == "four_bar" {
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
    let figures = search.best.figures();
    let f = figures.four_bar().unwrap();
    assert!(
        (f.flap_up_deg - 40.0).abs() <= 0.1,
        "flap up {}",
        f.flap_up_deg
    );
    assert!(
        (f.flap_down_deg - 20.0).abs() <= 0.1,
        "flap down {}",
        f.flap_down_deg
    );
    assert!(f.transmission_angle_min_deg >= 40.0 && f.transmission_angle_max_deg <= 140.0);
    assert_eq!(f.grashof, "crank-rocker");
    // The minimax optimum balances the two departures from 90 deg.
    let (low, high) = (
        90.0 - f.transmission_angle_min_deg,
        f.transmission_angle_max_deg - 90.0,
    );
    assert!((low - high).abs() < 1e-6, "departures {low} and {high}");
}
