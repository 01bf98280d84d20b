//! Function generation through problem files: seed 003's four-bar recovered from five of its
//! own precision pairs, exact interpolation of three pairs, the structural error of the
//! sinusoidal-flap problem against an independent solve, and the binary on bad `[synthesis]`
//! sections (exit code 2, one line naming the field and its line, no report folder).

mod common;

use common::{committed, edited, flapsynth, line_containing, refused};
use flapsynth::linkage::fourbar::{Circuit, FourBar};
use flapsynth::linkage::{angle_of, Vec2};
use flapsynth::optimize::{Study, STRUCTURAL_ERROR_SAMPLES};
use flapsynth::problem::synthesis::WantedMotion;
use flapsynth::problem::{MechanismSpec, Problem};
use flapsynth::synthesis::freudenstein::{interpolate_three, PrecisionPoint};
use std::f64::consts::TAU;
use std::fs;
use std::path::Path;

/// Rocker angle O4 -> B from the ground line (deg) of `bar` at crank angle `crank_deg`, from
/// the project's solver.
fn rocker_deg(bar: &FourBar, crank_deg: f64) -> Option<f64> {
    let linkage = bar.mechanism().unwrap();
    let mut x = vec![Vec2::zeros(); linkage.mechanism.point_count()];
    linkage
        .mechanism
        .solve_positions(crank_deg.to_radians(), &mut x)
        .ok()?;
    Some((angle_of(&(x[linkage.b.0] - x[linkage.o4.0])) - bar.ground_angle).to_degrees())
}

/// `angle` (deg) shifted by whole turns to within half a turn of `reference`.
fn near(angle: f64, reference: f64) -> f64 {
    reference + (angle - reference + 180.0).rem_euclid(360.0) - 180.0
}

fn load(file: &str) -> Problem {
    Problem::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap()
}

/// Seed 003's single-crank four-bar: 13 / 64 / 31 / 58 mm, crossed circuit.
fn seed003() -> FourBar {
    FourBar::new(0.013, 0.064, 0.031, 0.058, 0.0, Circuit::Crossed)
}

#[test]
fn seed003_pairs_recover_its_four_bar() {
    let problem = load("problems/seed003_function_generation.toml");
    let spec = problem.synthesis.as_ref().unwrap();
    let WantedMotion::Pairs(pairs) = &spec.wanted else {
        panic!("explicit pairs expected");
    };
    assert_eq!(pairs.len(), 5);
    // The file's pairs are the seed linkage's rocker angles, to the digits written.
    for p in pairs {
        let want = rocker_deg(&seed003(), p.input.to_degrees()).unwrap();
        let got = p.output.to_degrees();
        assert!((got - want).abs() < 1e-9, "{got} vs {want} deg");
    }
    let study = Study::analyze(&problem).unwrap();
    let outcome = study.synthesis.as_ref().unwrap();
    let l = outcome.synthesis.lengths;
    for (got, want) in [
        (l.crank, 13.0),
        (l.coupler, 64.0),
        (l.rocker, 31.0),
        (l.ground, 58.0),
    ] {
        assert!(
            (got * 1e3 - want).abs() < 1e-6,
            "{} vs {want} mm",
            got * 1e3
        );
    }
    assert_eq!(outcome.synthesis.circuit, Circuit::Crossed);
    assert!(outcome.active_bounds.is_empty());
    // The nominal design is the synthesised one, in the mechanism's own frame.
    let MechanismSpec::FourBar(nominal) = &study.problem.mechanism else {
        panic!("a four-bar");
    };
    assert!((nominal.crank_mm - 13.0).abs() < 1e-6 && (nominal.coupler_mm - 64.0).abs() < 1e-6);
    assert_eq!(nominal.circuit, Circuit::Crossed);
    assert_eq!(nominal.ground_angle_deg, 90.0);
    // Exact pairs of a real four-bar: no structural error at them.
    assert!(outcome.max_structural_error().unwrap().to_degrees() < 1e-9);
}

/// Three pairs fix K1..K3 by the 3 x 3 system: the fit is exact and the linkage passes
/// through every pair.
#[test]
fn three_pairs_are_interpolated_exactly() {
    let text = edited(
        &committed("sine_flap_synthesis.toml"),
        &[
            ("points = 7", "points = 3"),
            ("rocker_mm = { min = 25, max = 60 }\n", ""),
        ],
    );
    let problem = Problem::parse(&text, "three.toml").unwrap();
    let spec = problem.synthesis.as_ref().unwrap();
    let study = Study::analyze(&problem).unwrap();
    let outcome = study.synthesis.as_ref().unwrap();
    assert!(outcome.active_bounds.is_empty());
    let points = spec.precision_points();
    let three: [PrecisionPoint; 3] = points.clone().try_into().unwrap();
    let k = interpolate_three(&three).unwrap();
    // The same 3 x 3 system by Cramer's rule, independent of the library's solvers:
    // K1 cos(psi) - K2 cos(phi) + K3 = cos(phi - psi) at each pair.
    let rows = three.map(|p| {
        let (phi, psi) = (p.input, p.output);
        ([psi.cos(), -phi.cos(), 1.0], (phi - psi).cos())
    });
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let matrix = rows.map(|r| r.0);
    let cramer: [f64; 3] = std::array::from_fn(|c| {
        let mut m = matrix;
        for (r, row) in m.iter_mut().enumerate() {
            row[c] = rows[r].1;
        }
        det(m) / det(matrix)
    });
    for ((got, want), independent) in outcome.synthesis.fit.k.iter().zip(k).zip(cramer) {
        assert!(
            (got - want).abs() < 1e-9 * want.abs().max(1.0),
            "{got} vs {want}"
        );
        assert!(
            (got - independent).abs() < 1e-9 * independent.abs().max(1.0),
            "{got} vs {independent} (Cramer's rule)"
        );
    }
    let bar = match &study.problem.mechanism {
        MechanismSpec::FourBar(f) => f.to_four_bar(),
        _ => panic!("a four-bar"),
    };
    for (p, sample) in points.iter().zip(&outcome.pairs) {
        let (crank, want) = (p.input.to_degrees(), p.output.to_degrees());
        let got = near(rocker_deg(&bar, crank).unwrap(), want);
        assert!(
            (got - want).abs() < 1e-9,
            "crank {crank}: {got} vs {want} deg"
        );
        assert!(sample.error().unwrap().to_degrees().abs() < 1e-9);
    }
}

/// The sinusoidal flap: the structural error reported is the one an independent solve of
/// the nominal four-bar (in the mechanism's frame, ground line vertical) gives against the
/// sine, sample by sample; seven pairs cannot all be met, so it is not zero at them.
#[test]
fn sine_flap_structural_error_matches_an_independent_solve() {
    let problem = load("problems/sine_flap_synthesis.toml");
    let study = Study::analyze(&problem).unwrap();
    let outcome = study.synthesis.as_ref().unwrap();
    let bar = match &study.problem.mechanism {
        MechanismSpec::FourBar(f) => f.to_four_bar(),
        _ => panic!("a four-bar"),
    };
    assert_eq!(bar.ground_angle, 90f64.to_radians());
    let wanted = |crank: f64| -90.0 + 27.5 * (crank + 110.0).to_radians().sin();
    let n = STRUCTURAL_ERROR_SAMPLES;
    let errors: Vec<f64> = (0..n)
        .map(|i| {
            let crank = 360.0 * i as f64 / (n - 1) as f64;
            let want = wanted(crank);
            near(rocker_deg(&bar, crank).unwrap(), want) - want
        })
        .collect();
    let max = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let rms = (errors.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt();
    let reported = outcome.max_structural_error().unwrap().to_degrees();
    assert!((reported - max).abs() < 1e-9, "{reported} vs {max}");
    let reported_rms = outcome.rms_structural_error().unwrap().to_degrees();
    assert!((reported_rms - rms).abs() < 1e-9, "{reported_rms} vs {rms}");
    assert_eq!(outcome.pairs.len(), 7);
    let worst_pair = outcome
        .pairs
        .iter()
        .map(|p| p.error().unwrap().to_degrees().abs())
        .fold(0.0, f64::max);
    assert!(worst_pair > 1e-3 && worst_pair <= max + 1e-12);
    // The rocker bound the fit sits on holds exactly.
    assert_eq!(outcome.active_bounds, vec!["rocker_mm.min"]);
    assert!((outcome.synthesis.lengths.rocker - 0.025).abs() < 1e-15);
    assert!((outcome.curve.last().unwrap().input - TAU).abs() < 1e-12);
}

// ---------------------------------------------------------------------------------------
// The binary on bad sections

/// A valid synthesis problem (seed 003's pairs); each bad case changes one thing.
const GOOD: &str = r#"name = "bad_synthesis"

[mechanism]
kind = "four_bar"
ground_angle_deg = 90

[analysis]
steps = 90

[synthesis]
kind = "function_generation"
ground_mm = 58
crank_mm = { min = 5, max = 40 }
rocker_mm = { min = 10, max = 60 }
points = [
  { crank_deg = 0, rocker_deg = -66.556193351816 },
  { crank_deg = 72, rocker_deg = -101.765288910834 },
  { crank_deg = 144, rocker_deg = -118.606240994087 },
  { crank_deg = 216, rocker_deg = -105.879298578726 },
  { crank_deg = 288, rocker_deg = -75.965232791493 },
]
"#;

const NAME: &str = "bad_synthesis";

/// `text` is refused by `run` and `analyze` alike, nothing written, with one line that
/// starts `error: FILE:LINE: FIELD: `.
fn assert_rejected(text: &str, field: &str, line: usize) {
    let refusal = refused(text);
    let prefix = format!("error: {}:{line}: {field}: ", refusal.path);
    assert!(
        refusal.message.starts_with(&prefix),
        "{:?} does not start with {prefix:?}",
        refusal.message
    );
}

#[test]
fn the_good_problem_runs() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("good.toml");
    fs::write(&file, GOOD).unwrap();
    let out = dir.path().join("out");
    let output = flapsynth(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    let json: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join(NAME).join("design.json")).unwrap())
            .unwrap();
    let lengths = &json["synthesis"]["lengths_mm"];
    for (key, want) in [("crank", 13.0), ("coupler", 64.0), ("rocker", 31.0)] {
        assert!(
            (lengths[key].as_f64().unwrap() - want).abs() < 1e-6,
            "{key}"
        );
    }
    assert_eq!(json["synthesis"]["status"], "Solved");
    assert!(out.join(NAME).join("structural_error.svg").exists());
}

#[test]
fn fewer_than_three_pairs_are_refused() {
    let text = edited(
        GOOD,
        &[
            (
                "  { crank_deg = 144, rocker_deg = -118.606240994087 },\n",
                "",
            ),
            (
                "  { crank_deg = 216, rocker_deg = -105.879298578726 },\n",
                "",
            ),
            (
                "  { crank_deg = 288, rocker_deg = -75.965232791493 },\n",
                "",
            ),
        ],
    );
    assert_rejected(
        &text,
        "synthesis.points",
        line_containing(&text, "points = ["),
    );
    let target = strip_pairs(&GOOD.replace(
        "points = [\n",
        "target = { mean_deg = -90, amplitude_deg = 27.5, points = 2 }\n",
    ));
    assert_rejected(
        &target,
        "synthesis.target.points",
        line_containing(&target, "target = "),
    );
}

/// `text` without the pair lines.
fn strip_pairs(text: &str) -> String {
    text.lines()
        .filter(|l| !l.starts_with("  { crank_deg") && *l != "]")
        .map(|l| format!("{l}\n"))
        .collect()
}

#[test]
fn a_non_finite_angle_is_refused() {
    let text = edited(
        GOOD,
        &[("rocker_deg = -101.765288910834", "rocker_deg = nan")],
    );
    assert_rejected(
        &text,
        "synthesis.points[1].rocker_deg",
        line_containing(&text, "nan"),
    );
    let text = edited(GOOD, &[("crank_deg = 144", "crank_deg = inf")]);
    assert_rejected(
        &text,
        "synthesis.points[2].crank_deg",
        line_containing(&text, "inf"),
    );
}

#[test]
fn an_empty_bound_interval_is_refused() {
    let text = edited(
        GOOD,
        &[(
            "crank_mm = { min = 5, max = 40 }",
            "crank_mm = { min = 40, max = 5 }",
        )],
    );
    assert_rejected(
        &text,
        "synthesis.crank_mm.min",
        line_containing(&text, "crank_mm = { min = 40"),
    );
}

#[test]
fn a_section_on_another_mechanism_is_refused() {
    let fold = committed("seed001_fold_wing.toml");
    let section = &GOOD[GOOD.find("[synthesis]").unwrap()..];
    let text = format!("{fold}\n{section}");
    assert_rejected(&text, "synthesis", line_containing(&text, "[synthesis]"));
}

#[test]
fn both_pairs_and_a_target_are_refused() {
    let text = edited(
        GOOD,
        &[(
            "points = [",
            "target = { mean_deg = -90, amplitude_deg = 27.5, points = 7 }\npoints = [",
        )],
    );
    assert_rejected(
        &text,
        "synthesis.target",
        line_containing(&text, "target = "),
    );
}

#[test]
fn neither_pairs_nor_a_target_is_refused() {
    let text = strip_pairs(&GOOD.replace("points = [\n", ""));
    assert!(!text.contains("crank_deg"));
    assert_rejected(&text, "synthesis", line_containing(&text, "[synthesis]"));
}

/// Three pairs on Freudenstein's equation with K = (-2, 1, 0), by hand: at crank 0,
/// -3 cos(rocker) = 1; at crank 90, tan(rocker) = -2 with cos(rocker) < 0; at crank 180,
/// cos(rocker) = 1. The fit is exact, and K1 = ground / crank < 0 is no four-bar.
#[test]
fn pairs_that_give_no_four_bar_are_refused() {
    let text = strip_pairs(&edited(
        GOOD,
        &[
            ("crank_mm = { min = 5, max = 40 }\n", ""),
            ("rocker_mm = { min = 10, max = 60 }\n", ""),
            (
                "points = [\n",
                "points = [{ crank_deg = 0, rocker_deg = 109.47122063449069 }, \
                 { crank_deg = 90, rocker_deg = 116.56505117707799 }, \
                 { crank_deg = 180, rocker_deg = 0 }]\n",
            ),
        ],
    ));
    assert_rejected(&text, "synthesis", line_containing(&text, "[synthesis]"));
}

/// The section fits the four lengths: writing one in `[mechanism]` as well is refused, and a
/// four-bar with neither its lengths nor a `[synthesis]` section is told to give them.
#[test]
fn lengths_come_from_the_section_or_the_mechanism_not_both() {
    let twice = edited(
        GOOD,
        &[(
            "ground_angle_deg = 90",
            "ground_angle_deg = 90\ncoupler_mm = 60",
        )],
    );
    let line = line_containing(&twice, "coupler_mm = 60");
    assert_rejected(&twice, "mechanism.coupler_mm", line);
    let section = GOOD.find("[synthesis]").unwrap();
    let neither = GOOD[..section].to_string();
    let err = Problem::parse(&neither, "neither.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("mechanism.crank_mm") && err.contains("give the length in mm"),
        "{err}"
    );
}
