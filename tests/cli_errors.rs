//! The `flapsynth` binary on bad input: every failure is one `error: ` line on standard
//! error naming the field (and its file line where the file gives one), exit code 2, no
//! panic, and nothing written under `--out`. Also the happy paths of `analyze --json`,
//! `run`, `--help` and `--version`.

mod common;

use common::{edited, failure_line, flapsynth, line_containing};
use std::fs;
use std::path::{Path, PathBuf};
use tempfile::TempDir;

/// A valid problem, small enough to optimise in a moment; each bad case changes one thing.
const GOOD: &str = r#"name = "bad_problem"
description = "A problem file with one thing wrong."

[mechanism]
kind = "four_bar"
crank_mm = 13
coupler_mm = 64
rocker_mm = 31
ground_mm = 58
ground_angle_deg = 90
circuit = "crossed"

[analysis]
steps = 90

[[constraints]]
kind = "grashof"
class = "crank_rocker"

[[constraints]]
kind = "transmission_angle"
min_deg = 40
max_deg = 140

[optimize]
objective = "maximize_flap_range"
seed = 1

[optimize.optimizer]
kind = "nelder_mead"
starts = 1
max_iterations = 200

[[optimize.variables]]
name = "coupler_mm"
min = 20
max = 100

[[optimize.variables]]
name = "rocker_mm"
min = 20
max = 100
"#;

/// The problem's name, which would name its report folder.
const NAME: &str = "bad_problem";

/// `GOOD` with each `(from, to)` replaced once; `from` must occur.
fn edit(edits: &[(&str, &str)]) -> String {
    edited(GOOD, edits)
}

/// A problem file in a fresh temporary folder, with an empty `out/` beside it.
struct Case {
    dir: TempDir,
    file: PathBuf,
}

impl Case {
    fn new(text: &str) -> Case {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("bad.toml");
        fs::write(&file, text).unwrap();
        fs::create_dir(dir.path().join("out")).unwrap();
        Case { dir, file }
    }

    fn path(&self) -> &str {
        self.file.to_str().unwrap()
    }

    fn out(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }
}

/// No report for the problem under `out`: the folder holds nothing at all (or does not
/// exist when it did not before).
fn assert_no_output(out: &Path, existed: bool, what: &str) {
    if existed {
        let entries: Vec<_> = fs::read_dir(out)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert!(entries.is_empty(), "{what}: left {entries:?} in {out:?}");
    } else {
        assert!(!out.exists(), "{what}: created {out:?}");
    }
    assert!(
        !out.join(NAME).exists(),
        "{what}: wrote {:?}",
        out.join(NAME)
    );
}

/// `text` fails under `run` (into an existing empty folder and into a new one) and under
/// `analyze`, naming every one of `names` and, when given, the line: the message then starts
/// `FILE:LINE: `.
fn assert_rejected(text: &str, names: &[&str], line: Option<usize>) {
    let case = Case::new(text);
    let out = case.out("out");
    let new_out = case.out("new_out");
    let runs: [(&str, Vec<&str>); 4] = [
        (
            "run",
            vec!["run", case.path(), "--out", out.to_str().unwrap()],
        ),
        (
            "run (new --out)",
            vec!["run", case.path(), "--out", new_out.to_str().unwrap()],
        ),
        (
            "run --quiet",
            vec![
                "run",
                case.path(),
                "--out",
                out.to_str().unwrap(),
                "--quiet",
            ],
        ),
        ("analyze", vec!["analyze", case.path()]),
    ];
    for (what, args) in runs {
        let message = failure_line(&flapsynth(&args), what);
        for name in names {
            assert!(message.contains(name), "{what}: {message:?} lacks {name:?}");
        }
        match line {
            Some(line) => {
                let prefix = format!("error: {}:{line}:", case.path());
                assert!(
                    message.starts_with(&prefix),
                    "{what}: {message:?} does not start with {prefix:?}"
                );
            }
            None => assert!(message.contains(case.path()), "{what}: {message:?}"),
        }
        assert_no_output(&out, true, what);
        assert_no_output(&new_out, false, what);
    }
    // The JSON form fails the same way, with nothing on stdout.
    failure_line(
        &flapsynth(&["analyze", case.path(), "--json"]),
        "analyze --json",
    );
}

/// A one-key change to the problem, rejected with `names` at the line of `at`.
fn assert_edit_rejected(edits: &[(&str, &str)], names: &[&str], at: &str) {
    let text = edit(edits);
    let line = line_containing(&text, at);
    assert_rejected(&text, names, Some(line));
}

#[test]
fn the_good_problem_is_good() {
    // The bad cases differ from this one by one thing only.
    let case = Case::new(GOOD);
    let out = case.out("out");
    let output = flapsynth(&["run", case.path(), "--out", out.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    assert!(out.join(NAME).is_dir());
    // Standard error is a pipe here, not a terminal: no progress line, nothing at all.
    assert!(
        output.stderr.is_empty(),
        "{:?}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn negative_link_length() {
    assert_edit_rejected(
        &[("crank_mm = 13", "crank_mm = -13")],
        &["mechanism.crank_mm", "-13"],
        "crank_mm",
    );
    assert_edit_rejected(
        &[("rocker_mm = 31", "rocker_mm = -31")],
        &["mechanism.rocker_mm"],
        "rocker_mm",
    );
}

#[test]
fn zero_link_length() {
    assert_edit_rejected(
        &[("crank_mm = 13", "crank_mm = 0")],
        &["mechanism.crank_mm"],
        "crank_mm",
    );
    assert_edit_rejected(
        &[("ground_mm = 58", "ground_mm = 0.0")],
        &["mechanism.ground_mm"],
        "ground_mm",
    );
}

#[test]
fn nan_link_length() {
    assert_edit_rejected(
        &[("crank_mm = 13", "crank_mm = nan")],
        &["mechanism.crank_mm", "NaN"],
        "crank_mm",
    );
    assert_edit_rejected(
        &[("coupler_mm = 64", "coupler_mm = inf")],
        &["mechanism.coupler_mm"],
        "coupler_mm",
    );
}

#[test]
fn missing_link_length() {
    // Reported on the table that lacks it.
    let text = edit(&[("crank_mm = 13\n", "")]);
    let line = line_containing(&text, "[mechanism]");
    assert_rejected(&text, &["mechanism", "missing", "crank_mm"], Some(line));
}

#[test]
fn link_length_of_the_wrong_type() {
    assert_edit_rejected(
        &[("coupler_mm = 64", "coupler_mm = \"long\"")],
        &["mechanism.coupler_mm", "invalid type"],
        "coupler_mm",
    );
}

#[test]
fn variable_with_min_above_max() {
    assert_edit_rejected(
        &[("min = 20\nmax = 100", "min = 120\nmax = 100")],
        &["optimize.variables[0].min", "120"],
        "min = 120",
    );
}

#[test]
fn variable_naming_an_unknown_mechanism_key() {
    assert_edit_rejected(
        &[("name = \"rocker_mm\"", "name = \"wing_span_mm\"")],
        &["optimize.variables[1].name", "wing_span_mm"],
        "wing_span_mm",
    );
}

#[test]
fn unknown_mechanism_kind() {
    assert_edit_rejected(
        &[("kind = \"four_bar\"", "kind = \"five_bar\"")],
        &["mechanism.kind", "five_bar"],
        "five_bar",
    );
}

#[test]
fn unknown_constraint_kind() {
    assert_edit_rejected(
        &[("kind = \"grashof\"", "kind = \"wobble\"")],
        &["constraints[0].kind", "wobble"],
        "wobble",
    );
    assert_edit_rejected(
        &[("kind = \"transmission_angle\"", "kind = \"wobble\"")],
        &["constraints[1].kind", "wobble"],
        "wobble",
    );
}

#[test]
fn unknown_optimizer_kind() {
    assert_edit_rejected(
        &[("kind = \"nelder_mead\"", "kind = \"simplex\"")],
        &["optimize.optimizer.kind", "simplex"],
        "simplex",
    );
}

#[test]
fn unknown_key_at_top_level() {
    assert_edit_rejected(
        &[("[mechanism]", "colour = \"red\"\n\n[mechanism]")],
        &["colour", "unknown field"],
        "colour",
    );
}

#[test]
fn unknown_key_in_mechanism() {
    assert_edit_rejected(
        &[(
            "circuit = \"crossed\"",
            "circuit = \"crossed\"\ncolour = \"red\"",
        )],
        &["mechanism.colour", "unknown field"],
        "colour",
    );
}

#[test]
fn unknown_key_in_other_tables() {
    assert_edit_rejected(
        &[("steps = 90", "steps = 90\nspeed = 3")],
        &["analysis.speed"],
        "speed",
    );
    assert_edit_rejected(
        &[("min_deg = 40", "min_deg = 40\nmean_deg = 90")],
        &["constraints[1].mean_deg"],
        "mean_deg",
    );
    assert_edit_rejected(
        &[("starts = 1", "starts = 1\nrestarts = 2")],
        &["optimize.optimizer.restarts"],
        "restarts",
    );
}

#[test]
fn nominal_design_that_cannot_be_assembled() {
    // 40 + 20 + 20 + 50 mm: the crank outreaches the rest; the search bounds are fine.
    let text = edit(&[
        ("crank_mm = 13", "crank_mm = 40"),
        ("coupler_mm = 64", "coupler_mm = 20"),
        ("rocker_mm = 31", "rocker_mm = 20"),
        ("ground_mm = 58", "ground_mm = 50"),
    ]);
    let line = line_containing(&text, "[mechanism]");
    assert_rejected(&text, &[": mechanism: ", "assembled"], Some(line));
}

#[test]
fn file_that_does_not_exist() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no_such_problem.toml");
    let out = dir.path().join("out");
    for args in [
        vec![
            "run",
            missing.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
        vec!["analyze", missing.to_str().unwrap()],
    ] {
        let message = failure_line(&flapsynth(&args), args[0]);
        assert!(message.contains(missing.to_str().unwrap()), "{message}");
        assert!(message.contains("cannot read"), "{message}");
        assert!(!out.exists());
    }
}

#[test]
fn malformed_toml() {
    let text = edit(&[("[analysis]", "[analysis")]);
    let line = line_containing(&text, "[analysis");
    assert_rejected(&text, &["table header"], Some(line));
    let text = edit(&[("steps = 90", "steps = = 90")]);
    let line = line_containing(&text, "steps");
    assert_rejected(&text, &[], Some(line));
}

#[test]
fn report_folder_that_cannot_be_made() {
    // `--out` below a plain file: the report cannot be written, and nothing is left.
    let case = Case::new(GOOD);
    let blocker = case.out("blocker");
    fs::write(&blocker, "not a folder").unwrap();
    let out = blocker.join("reports");
    let message = failure_line(
        &flapsynth(&["run", case.path(), "--out", out.to_str().unwrap()]),
        "run",
    );
    assert!(message.contains("blocker"), "{message}");
    assert_eq!(fs::read_to_string(&blocker).unwrap(), "not a folder");
    let entries: Vec<_> = fs::read_dir(case.dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    let mut entries = entries;
    entries.sort();
    assert_eq!(entries, ["bad.toml", "blocker", "out"]);
}

#[test]
fn usage_errors_are_one_line_and_exit_2() {
    for args in [
        vec![],
        vec!["analyze"],
        vec!["run"],
        vec!["frobnicate"],
        vec!["analyze", "x.toml", "--bogus"],
        vec!["run", "x.toml", "--out"],
    ] {
        failure_line(&flapsynth(&args), &format!("{args:?}"));
    }
}

#[test]
fn analyze_json_gives_the_seed_figures() {
    let seed = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/problems/seed003_single_crank.toml"
    );
    let output = flapsynth(&["analyze", seed, "--json"]);
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    assert!(output.stderr.is_empty());
    let stdout = String::from_utf8(output.stdout).unwrap();
    // Exactly one JSON object.
    let json: serde_json::Value = serde_json::from_str(&stdout).expect("one JSON object");
    assert!(json.is_object());
    let number = |key: &str| {
        json[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{key} is not a number"))
    };
    for (key, published) in [
        ("flap_up_deg", 26.49),
        ("flap_down_deg", 28.65),
        ("flap_range_deg", 55.14),
    ] {
        let value = number(key);
        assert!((value - published).abs() < 0.01, "{key} {value}");
    }
    for key in [
        "transmission_angle_min_deg",
        "transmission_angle_max_deg",
        "time_ratio",
    ] {
        assert!(number(key).is_finite(), "{key}");
    }
    assert_eq!(json["grashof"], "crank-rocker");
    let constraints = json["constraints"].as_array().expect("constraints list");
    assert!(!constraints.is_empty());
    for c in constraints {
        assert!(c["name"].is_string(), "{c}");
        assert!(c["margin"].is_number(), "{c}");
        assert!(c["satisfied"].is_boolean(), "{c}");
    }
}

#[test]
fn analyze_prints_a_summary() {
    let seed = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/problems/seed003_single_crank.toml"
    );
    let output = flapsynth(&["analyze", seed]);
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    let stdout = String::from_utf8(output.stdout).unwrap();
    for needle in [
        "flap up",
        "26.49",
        "flap down",
        "28.65",
        "flap range",
        "55.14",
        "transmission angle, least",
        "transmission angle, largest",
        "time ratio",
        "crank-rocker",
        "mobility",
        "grashof_crank_rocker",
        "OK",
    ] {
        assert!(stdout.contains(needle), "{needle:?} not in {stdout}");
    }
    assert!(!stdout.contains("VIOLATED"));
}

#[test]
fn run_without_a_search_writes_the_report_folder() {
    let text = GOOD
        .split("[optimize]")
        .next()
        .unwrap()
        .replace("bad_problem", "plain");
    let case = Case::new(&text);
    let out = case.out("reports");
    let output = flapsynth(&["run", case.path(), "--out", out.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    let stdout = String::from_utf8(output.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    assert!(
        stdout.contains(out.join("plain").to_str().unwrap()),
        "{stdout}"
    );
    assert!(out.join("plain").is_dir());
    // Nothing else beside it (no partial folder left).
    assert_eq!(fs::read_dir(&out).unwrap().count(), 1);
}

#[test]
fn run_with_a_search_reports_the_best_design() {
    let case = Case::new(GOOD);
    let out = case.out("reports");
    let output = flapsynth(&["run", case.path(), "--out", out.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    let stdout = String::from_utf8(output.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    for needle in [
        out.join(NAME).to_str().unwrap(),
        "best objective",
        "feasible",
        "evaluations",
    ] {
        assert!(stdout.contains(needle), "{needle:?} not in {stdout}");
    }
    assert!(out.join(NAME).is_dir());
    // --quiet: nothing but errors, and an earlier report is replaced.
    let output = flapsynth(&[
        "run",
        case.path(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    assert!(output.stdout.is_empty() && output.stderr.is_empty());
    assert!(out.join(NAME).is_dir());
    assert_eq!(fs::read_dir(&out).unwrap().count(), 1);
}

#[test]
fn help_and_version() {
    for (args, needles) in [
        (vec!["--help"], vec!["Usage", "analyze", "run"]),
        (vec!["analyze", "--help"], vec!["Usage", "--json", "FILE"]),
        (vec!["run", "--help"], vec!["Usage", "--out", "--quiet"]),
        (vec!["help", "run"], vec!["Usage", "--out"]),
    ] {
        let output = flapsynth(&args);
        assert_eq!(output.status.code(), Some(0), "{args:?}: {output:?}");
        let stdout = String::from_utf8(output.stdout).unwrap();
        for needle in needles {
            assert!(
                stdout.contains(needle),
                "{args:?}: {needle:?} not in {stdout}"
            );
        }
    }
    let output = flapsynth(&["--version"]);
    assert_eq!(output.status.code(), Some(0));
    let stdout = String::from_utf8(output.stdout).unwrap();
    assert_eq!(
        stdout.trim(),
        format!("flapsynth {}", env!("CARGO_PKG_VERSION"))
    );
}

/// A valid linkage written point by point (seed 003's single-crank four-bar); each bad case
/// changes one thing.
const LINKAGE: &str = r#"name = "bad_problem"

[mechanism]
kind = "linkage"
trace = ["T"]
wing = { from = "O4", to = "T" }

[[mechanism.points]]
name = "O2"
place = "fixed"
x_mm = 0
y_mm = 0

[[mechanism.points]]
name = "O4"
place = "fixed"
x_mm = 0
y_mm = 58

[[mechanism.points]]
name = "A"
place = "crank"
pivot = "O2"
radius_mm = 13

[[mechanism.points]]
name = "B"
place = "dyad"
first = "A"
first_mm = 64
second = "O4"
second_mm = 31
branch = "right"

[[mechanism.points]]
name = "T"
place = "rigid"
origin = "O4"
toward = "B"
along_mm = 120

[[mechanism.links]]
name = "ground"
points = ["O2", "O4"]

[[mechanism.links]]
name = "crank"
points = ["O2", "A"]

[[mechanism.links]]
name = "coupler"
points = ["A", "B"]

[[mechanism.links]]
name = "rocker"
points = ["O4", "B", "T"]

[analysis]
steps = 90

[[constraints]]
kind = "transmission_angle"
min_deg = 40
max_deg = 140
"#;

fn linkage_edit(edits: &[(&str, &str)]) -> String {
    let mut text = LINKAGE.to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "{from:?} is not in the linkage text");
        text = text.replacen(from, to, 1);
    }
    text
}

#[test]
fn linkage_written_point_by_point_is_accepted() {
    let case = Case::new(LINKAGE);
    let output = flapsynth(&["analyze", case.path(), "--json"]);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

/// 1-based line of the `n`-th (from 0) line of `text` that contains `needle`.
fn nth_line_containing(text: &str, needle: &str, n: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.contains(needle))
        .nth(n)
        .map(|(i, _)| i + 1)
        .unwrap_or_else(|| panic!("fewer than {} lines contain {needle:?}", n + 1))
}

#[test]
fn linkage_with_duplicate_point_name() {
    let text = linkage_edit(&[("name = \"T\"", "name = \"B\"")]);
    let at = nth_line_containing(&text, "[[mechanism.points]]", 4);
    assert_rejected(
        &text,
        &["mechanism.points[4]", "duplicate point name 'B'"],
        Some(at),
    );
}

#[test]
fn linkage_referring_to_unknown_points() {
    let text = linkage_edit(&[("toward = \"B\"", "toward = \"Q\"")]);
    let at = nth_line_containing(&text, "[[mechanism.points]]", 4);
    assert_rejected(
        &text,
        &[
            "mechanism.points[4]",
            "point 'T' refers to unknown point 'Q'",
        ],
        Some(at),
    );
    let text = linkage_edit(&[(
        "points = [\"O4\", \"B\", \"T\"]",
        "points = [\"O4\", \"B\", \"X\"]",
    )]);
    let at = line_containing(&text, "points = [\"O4\", \"B\", \"X\"]");
    assert_rejected(
        &text,
        &[
            "mechanism.links[3].points",
            "link 'rocker' carries unknown point 'X'",
        ],
        Some(at),
    );
}

#[test]
fn linkage_whose_mobility_is_not_one() {
    // A strut from A to O4 locks the four-bar: 5 links, 6 joints, F = 0.
    let text =
        format!("{LINKAGE}\n[[mechanism.links]]\nname = \"strut\"\npoints = [\"A\", \"O4\"]\n");
    let at = nth_line_containing(&text, "[[mechanism.links]]", 0);
    assert_rejected(
        &text,
        &[
            "mechanism.links",
            "mobility 0, not 1",
            "F = 3 (5 - 1) - 2 x 6 - 0 = 0",
        ],
        Some(at),
    );
    // A second crank at O4 driving B through its own link, with no gear to the first: a
    // five-bar with two inputs, F = 2.
    let text = linkage_edit(&[
        (
            "[[mechanism.points]]\nname = \"B\"",
            "[[mechanism.points]]\nname = \"C\"\nplace = \"crank\"\npivot = \"O4\"\nradius_mm = 20\n\n[[mechanism.points]]\nname = \"B\"",
        ),
        ("second = \"O4\"\nsecond_mm = 31", "second = \"C\"\nsecond_mm = 40"),
        ("points = [\"O4\", \"B\", \"T\"]", "points = [\"C\", \"B\", \"T\"]\n\n[[mechanism.links]]\nname = \"crank2\"\npoints = [\"O4\", \"C\"]"),
        ("origin = \"O4\"", "origin = \"C\""),
    ]);
    let at = nth_line_containing(&text, "[[mechanism.links]]", 0);
    assert_rejected(&text, &["mechanism.links", "mobility 2, not 1"], Some(at));
}

#[test]
fn linkage_that_locks_names_the_crank_angle() {
    // A 40 mm crank with 20 mm coupler and rocker over a 50 mm ground locks where
    // |A - O4| = 40 mm: cos(theta) = (40^2 + 50^2 - 40^2) / (2 40 50) = 0.625, theta =
    // 51.3178 deg from the ground line O2 -> O4. The crank starts along that line (phase 90
    // deg: O4 is straight above O2), so it locks at crank angle 51.3178 deg.
    let text = linkage_edit(&[
        ("y_mm = 58", "y_mm = 50"),
        ("radius_mm = 13", "radius_mm = 40\nphase_deg = 90"),
        ("first_mm = 64", "first_mm = 20"),
        ("second_mm = 31", "second_mm = 20"),
    ]);
    let line = line_containing(&text, "[mechanism]");
    assert_rejected(
        &text,
        &[
            "point B locks at crank angle 51.3178 deg",
            "cannot turn past it",
        ],
        Some(line),
    );
}

#[test]
fn linkage_flap_constraint_needs_a_wing_line() {
    let text = linkage_edit(&[
        ("wing = { from = \"O4\", to = \"T\" }\n", ""),
        (
            "[[constraints]]\nkind = \"transmission_angle\"",
            "[[constraints]]\nkind = \"min_flap_range\"\nmin_deg = 40\n\n[[constraints]]\nkind = \"transmission_angle\"",
        ),
    ]);
    let at = line_containing(&text, "kind = \"min_flap_range\"");
    assert_rejected(
        &text,
        &["constraints[0].kind", "needs a wing line"],
        Some(at),
    );
}
