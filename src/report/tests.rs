//! Tests of the report writer on a small single-crank flapping problem, with and without a
//! design search: every file is written, whole and well formed; the drawing is to equal scale;
//! `design.json` follows its contract and carries the flap and transmission extremes a dense
//! scan of the cycle finds; `report.md` reviews the design; a report replaces an earlier one
//! whole and a failed write leaves nothing.

use super::*;
use crate::linkage::fourbar::{Circuit, FourBar};
use crate::linkage::Vec2;
use crate::problem::Problem;
use curves::Curves;
use serde_json::Value;
use std::fs;
use std::sync::OnceLock;

const SEARCH: &str = r#"
name = "report_test"
description = "Single-crank flapping linkage, flap range maximised under Table 3.2 conditions."

[mechanism]
kind = "four_bar"
crank_mm = 13
coupler_mm = 64
rocker_mm = 31
ground_mm = 58
ground_angle_deg = 90
circuit = "crossed"
wing_length_mm = 120

[analysis]
steps = 180
frequency_hz = 4

[[constraints]]
kind = "longest_link"
link = "coupler"

[[constraints]]
kind = "shortest_link"
link = "crank"

[[constraints]]
kind = "grashof"
class = "crank_rocker"

[[constraints]]
kind = "transmission_angle"
min_deg = 40
max_deg = 140

[optimize]
objective = "maximize_flap_range"
seed = 3

[optimize.optimizer]
kind = "nelder_mead"
starts = 2

[[optimize.variables]]
name = "coupler_mm"
min = 13
max = 130

[[optimize.variables]]
name = "rocker_mm"
min = 13
max = 130

[[optimize.variables]]
name = "ground_mm"
min = 13
max = 130
"#;

pub(super) fn search_study() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| Study::run(&Problem::parse(SEARCH, "test.toml").unwrap()).unwrap())
}

pub(super) fn analysis_study() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| {
        let text = SEARCH
            .split("[optimize]")
            .next()
            .unwrap()
            .replace("report_test", "report_analysis");
        Study::run(&Problem::parse(&text, "test.toml").unwrap()).unwrap()
    })
}

pub(super) fn read(folder: &Path, file: &str) -> String {
    fs::read_to_string(folder.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

pub(super) fn assert_svg(text: &str, file: &str) {
    assert!(
        text.trim_start().starts_with("<svg"),
        "{file} is not an SVG"
    );
    assert!(
        text.contains("<path") || text.contains("<polyline"),
        "{file} draws no line"
    );
    assert!(text.trim_end().ends_with("</svg>"), "{file} is not closed");
    assert_clean(text, file);
}

/// No non-finite number anywhere.
pub(super) fn assert_clean(text: &str, file: &str) {
    for bad in ["NaN", "nan", "inf"] {
        let found = text.match_indices(bad).any(|(i, _)| {
            // "inf" may start an ordinary word ("information"); a number would follow a
            // digit, sign, space, quote or '='.
            let before = text[..i].chars().last().unwrap_or(' ');
            let after = text[i + bad.len()..].chars().next().unwrap_or(' ');
            !before.is_alphabetic() && !after.is_alphabetic()
        });
        assert!(!found, "{file} contains {bad}");
    }
}

/// The contents of every `<text>` element.
pub(super) fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let start = t.find('>')? + 1;
            let end = t.find("</text>")?;
            Some(t[start..end].trim().to_string())
        })
        .collect()
}

pub(super) fn no_partial(root: &Path) {
    if let Ok(entries) = fs::read_dir(root) {
        for e in entries.flatten() {
            let n = e.file_name().to_string_lossy().into_owned();
            assert!(!n.contains(".partial"), "left behind: {n}");
            assert!(!n.contains(".old-"), "left behind: {n}");
        }
    }
}

const CONTRACT_NUMBERS: [&str; 11] = [
    "flap_up_deg",
    "flap_down_deg",
    "flap_range_deg",
    "flap_up_crank_angle_deg",
    "flap_down_crank_angle_deg",
    "transmission_angle_min_deg",
    "transmission_angle_max_deg",
    "transmission_angle_min_crank_angle_deg",
    "transmission_angle_max_crank_angle_deg",
    "time_ratio",
    "downstroke_fraction",
];

/// The flap (spar O4 -> T above horizontal) and transmission extremes of the test's four-bar
/// (crank 13, crossed, ground at 90 deg, spar 120 mm), with coupler, rocker and ground from
/// `design`, by a dense scan of 200 000 crank angles with the positions alone: (flap up,
/// flap down depth, transmission min, transmission max), deg. The step is 3.1e-5 rad, so an
/// extreme between samples is missed by at most about f'' h^2 / 8 < 1e-9 rad.
pub(super) fn dense_scan(coupler: f64, rocker: f64, ground: f64) -> [f64; 4] {
    let mm = 1e-3;
    let mut bar = FourBar::new(
        13.0 * mm,
        coupler * mm,
        rocker * mm,
        ground * mm,
        90f64.to_radians(),
        Circuit::Crossed,
    );
    bar.wing_length = 120.0 * mm;
    let m = bar.mechanism().unwrap();
    let mut x = vec![Vec2::zeros(); m.mechanism.point_count()];
    let (mut up, mut down) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut mu_lo, mut mu_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let n = 200_000;
    for k in 0..n {
        m.mechanism
            .solve_positions(std::f64::consts::TAU * k as f64 / n as f64, &mut x)
            .unwrap();
        let spar = x[m.tip.0] - x[m.o4.0];
        let flap = spar.y.atan2(spar.x);
        up = up.max(flap);
        down = down.min(flap);
        let (ba, bo) = (x[m.a.0] - x[m.b.0], x[m.o4.0] - x[m.b.0]);
        let mu = (ba.dot(&bo) / (ba.norm() * bo.norm())).acos();
        mu_lo = mu_lo.min(mu);
        mu_hi = mu_hi.max(mu);
    }
    [up, -down, mu_lo, mu_hi].map(f64::to_degrees)
}

#[test]
fn search_report_has_every_file_and_well_formed_svgs() {
    let study = search_study();
    let dir = tempfile::tempdir().unwrap();
    let folder = write_report(study, dir.path()).unwrap();
    assert_eq!(folder, dir.path().join("report_test"));
    let svgs = [
        "mechanism.svg",
        "mechanism_nominal.svg",
        "flap_angle.svg",
        "transmission_angle.svg",
        "tip_path.svg",
        "convergence.svg",
        "animation.svg",
    ];
    for file in svgs.iter().chain(&["design.json", "report.md"]) {
        assert!(folder.join(file).is_file(), "missing {file}");
        assert_clean(&read(&folder, file), file);
    }
    for file in svgs {
        assert_svg(&read(&folder, file), file);
    }
    // A four-bar has no extent, area or coordinate to plot.
    assert!(!folder.join("shape.svg").exists());
    for file in ["mechanism.svg", "mechanism_nominal.svg"] {
        let svg = read(&folder, file);
        let labels: Vec<String> = texts(&svg)
            .iter()
            .flat_map(|t| t.split(", ").map(String::from).collect::<Vec<_>>())
            .collect();
        for joint in ["O2", "O4", "A", "B", "T"] {
            assert!(
                labels.iter().any(|l| l == joint),
                "{file} does not label {joint}"
            );
        }
        assert!(
            svg.contains("x (mm)") && svg.contains("y (mm)"),
            "{file}: axes in mm"
        );
        // The key names every link's role.
        for role in ["ground", "crank", "coupler", "rocker"] {
            assert!(
                labels.iter().any(|l| l == role),
                "{file}: no key for {role}"
            );
        }
    }
    no_partial(dir.path());
}

/// Equal scaling in the mechanism plot: the paths of the moving joints that are not traced
/// (light grey polylines, drawn in point order: A, then B) have the same pixel-per-mm scale
/// across as up and down, and the crank circle is drawn round.
#[test]
fn mechanism_is_drawn_to_equal_scale() {
    let study = search_study();
    let eval = &study.search.as_ref().unwrap().best;
    let c = Curves::of(eval);
    let span = |pts: &mut dyn Iterator<Item = (f64, f64)>| {
        let pts: Vec<_> = pts.collect();
        let x = curves::bounds(pts.iter().map(|p| p.0)).unwrap();
        let y = curves::bounds(pts.iter().map(|p| p.1)).unwrap();
        (x.1 - x.0, y.1 - y.0)
    };
    let svg = drawing::mechanism("m.svg", eval, &c, "t", false).unwrap();
    let drawn: Vec<(f64, f64)> = svg
        .lines()
        .filter(|l| l.contains("<polyline") && l.contains("#C8C8C8"))
        .filter_map(|line| {
            let rest = &line[line.find("points=\"")? + 8..];
            let mut pts = rest[..rest.find('"')?].split_whitespace().filter_map(|p| {
                let (x, y) = p.split_once(',')?;
                Some((x.parse().ok()?, y.parse().ok()?))
            });
            Some(span(&mut pts))
        })
        .filter(|&(w, h)| w > 0.0 && h > 0.0)
        .collect();
    let m = &eval.model.mechanism;
    let joints = [m.id("A").unwrap(), m.id("B").unwrap()];
    assert_eq!(
        drawn.len(),
        joints.len(),
        "one path per untraced moving joint"
    );
    for (joint, (w_px, h_px)) in joints.iter().zip(drawn) {
        let (w_mm, h_mm) = span(&mut c.path(*joint).iter().copied());
        assert!(w_mm > 5.0 && h_mm > 5.0);
        let (sx, sy) = (w_px / w_mm, h_px / h_mm);
        // Pixel coordinates are whole numbers: allow a pixel either way.
        assert!(
            (sx - sy).abs() <= 2.0 / w_mm.min(h_mm),
            "{sx} vs {sy} px/mm"
        );
    }
    let (w, h) = span(&mut c.path(joints[0]).iter().copied());
    assert!((w - h).abs() < 1e-3 * w, "crank circle {w} x {h} mm");
}

#[test]
fn design_json_follows_the_contract() {
    let study = search_study();
    let s = study.search.as_ref().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let folder = write_report(study, dir.path()).unwrap();
    let parsed: Value = serde_json::from_str(&read(&folder, "design.json")).unwrap();
    let built = design_json(study);
    for v in [&parsed, &built] {
        for key in CONTRACT_NUMBERS {
            assert!(v[key].is_f64(), "{key} is not a number");
        }
        assert!(v["grashof"].is_string());
        assert!(v["mechanism"]["kind"].is_string());
        assert!(v["mobility"].is_i64());
        assert!(v["objective"].is_f64());
        assert!(v["feasible"].is_boolean());
        assert!(v["evaluations"].is_u64());
        assert!(v["seed"].is_u64());
        assert!(v["optimizer"].is_string());
        assert!(v["wall_time_s"].is_f64());
        assert!(v["active_constraints"]
            .as_array()
            .unwrap()
            .iter()
            .all(Value::is_string));
        let design = v["design"].as_object().unwrap();
        assert_eq!(design.len(), s.variables.len());
        for var in &s.variables {
            assert!(design[&var.name].is_f64(), "design.{}", var.name);
        }
        for c in v["constraints"].as_array().unwrap() {
            assert!(c["name"].is_string() && c["margin"].is_f64());
            assert!(c["unit"].is_string() && c["satisfied"].is_boolean());
        }
        let nominal = v["nominal"].as_object().unwrap();
        for key in CONTRACT_NUMBERS {
            assert!(nominal[key].is_f64(), "nominal.{key}");
        }
        // The extremes are those of a dense scan of the optimum (refined between samples, so
        // at least as extreme as every sample and within 1e-6 deg of the scan).
        let x = |k: &str| v["design"][k].as_f64().unwrap();
        let [up, down, lo, hi] = dense_scan(x("coupler_mm"), x("rocker_mm"), x("ground_mm"));
        let number = |k: &str| v[k].as_f64().unwrap();
        for (key, scan) in [
            ("flap_up_deg", up),
            ("flap_down_deg", down),
            ("transmission_angle_min_deg", lo),
            ("transmission_angle_max_deg", hi),
        ] {
            assert!(
                (number(key) - scan).abs() < 1e-6,
                "{key}: {} vs {scan}",
                number(key)
            );
        }
        assert!((number("flap_range_deg") - (up + down)).abs() < 2e-6);
        // The nominal design: seed 003's single crank.
        let [up, down, ..] = dense_scan(64.0, 31.0, 58.0);
        assert!((nominal["flap_up_deg"].as_f64().unwrap() - up).abs() < 1e-6);
        assert!((nominal["flap_down_deg"].as_f64().unwrap() - down).abs() < 1e-6);
    }
    // The file holds the built object to the last digit printed.
    for (key, value) in built.as_object().unwrap() {
        match value.as_f64() {
            Some(x) if key != "wall_time_s" => {
                let y = parsed[key].as_f64().unwrap();
                assert!(
                    (x - y).abs() <= 1e-12 * x.abs().max(1.0),
                    "{key}: {x} vs {y}"
                );
            }
            _ => {}
        }
    }
    assert_eq!(built["objective"].as_f64(), Some(s.objective));
    assert_eq!(built["feasible"].as_bool(), Some(s.feasible));
    assert_eq!(built["evaluations"].as_u64(), Some(s.evaluations as u64));
    assert_eq!(built["seed"].as_u64(), Some(s.seed));
    assert_eq!(built["optimizer"].as_str(), Some(s.optimizer.as_str()));
    for var in &s.variables {
        assert_eq!(built["design"][&var.name].as_f64(), Some(var.value));
    }
    let active: Vec<&str> = s
        .active_constraints()
        .iter()
        .map(|m| m.name.as_str())
        .collect();
    let listed: Vec<&str> = built["active_constraints"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert_eq!(listed, active);
}

#[test]
fn markdown_reviews_the_design() {
    let study = search_study();
    let s = study.search.as_ref().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let md = read(&write_report(study, dir.path()).unwrap(), "report.md");
    assert!(md.starts_with("# Design review: report_test"));
    assert!(md.contains("Table 3.2 conditions"), "problem description");
    assert!(md.contains("maximise the flap range"), "objective");
    assert!(md.contains("| variable | unit | nominal | optimum | min | max | on a bound |"));
    for v in &s.variables {
        let row = md
            .lines()
            .find(|l| l.starts_with(&format!("| `{}` |", v.name)))
            .unwrap_or_else(|| panic!("no row for {}", v.name));
        assert!(row.contains(&format!("{:.3}", v.value)), "{row}");
        assert!(row.contains(&format!("{:.3}", v.min)) && row.contains(&format!("{:.3}", v.max)));
        match v.at_bound {
            Some(b) => assert!(row.contains(b), "{row}"),
            None => assert!(row.ends_with("| no |"), "{row}"),
        }
    }
    let active = s.active_constraints();
    assert!(
        !active.is_empty(),
        "the flap range is limited by some constraint"
    );
    for m in active {
        let row = md
            .lines()
            .find(|l| l.contains(&format!("| `{}` |", m.name)))
            .unwrap_or_else(|| panic!("no row for {}", m.name));
        assert!(row.trim_end().ends_with("| **active** |"), "{row}");
    }
    for m in s.best.margins.iter().filter(|m| !m.satisfied) {
        assert!(
            md.contains("VIOLATED"),
            "{} unsatisfied but not marked",
            m.name
        );
    }
    for heading in [
        "## Problem",
        "## Points and links",
        "## Analysis figures",
        "## Traced paths",
        "## Constraints",
        "## Search",
        "## Plots",
    ] {
        assert!(md.contains(heading), "{heading}");
    }
    for figure in [
        "flap up",
        "flap down",
        "flap range",
        "transmission angle, least",
        "time ratio",
        "downstroke's share",
        "Grashof class",
        "mobility",
        "circuit",
    ] {
        assert!(md.contains(figure), "{figure}");
    }
    // The flap row carries the optimum's figure to three places.
    let flap_up = s.best.figures().shown("flap_up").unwrap();
    let row = md.lines().find(|l| l.starts_with("| flap up")).unwrap();
    assert!(row.contains(&format!("{flap_up:.3} at crank")), "{row}");
    assert!(md.contains("![Flap and joint angles](flap_angle.svg)"));
    assert!(md.contains("![Convergence](convergence.svg)"));
    assert!(md.contains(&format!("| seed | {} |", s.seed)));
    assert!(md.contains(&format!("| evaluations | {} |", s.evaluations)));
    assert_clean(&md, "report.md");
}

#[test]
fn analysis_only_report() {
    let study = analysis_study();
    assert!(study.search.is_none());
    let dir = tempfile::tempdir().unwrap();
    let folder = write_report(study, dir.path()).unwrap();
    for file in ["mechanism.svg", "flap_angle.svg", "transmission_angle.svg"] {
        assert_svg(&read(&folder, file), file);
    }
    assert!(!folder.join("convergence.svg").exists());
    assert!(!folder.join("mechanism_nominal.svg").exists());
    let v: Value = serde_json::from_str(&read(&folder, "design.json")).unwrap();
    assert!(v["objective"].is_null() && v["seed"].is_null() && v["optimizer"].is_null());
    assert_eq!(v["evaluations"].as_u64(), Some(1));
    assert_eq!(v["feasible"].as_bool(), Some(study.nominal.feasible()));
    let spec = &study.nominal.spec;
    for key in spec.parameter_keys() {
        assert_eq!(v["design"][&key].as_f64(), spec.parameter(&key), "{key}");
    }
    let [up, down, ..] = dense_scan(64.0, 31.0, 58.0);
    let range = v["flap_range_deg"].as_f64().unwrap();
    assert!(
        (range - (up + down)).abs() < 2e-6,
        "{range} vs {}",
        up + down
    );
    let md = read(&folder, "report.md");
    assert!(md.contains("no design search"));
    assert!(!md.contains("## Search") && !md.contains("optimum"));
    assert!(md.contains("| `crank_mm` | mm | 13.000 |"));
}
#[test]
fn second_write_replaces_the_first_whole() {
    let study = search_study();
    let dir = tempfile::tempdir().unwrap();
    let folder = write_report(study, dir.path()).unwrap();
    fs::write(folder.join("report.md"), "old").unwrap();
    let again = write_report(study, dir.path()).unwrap();
    assert_eq!(folder, again);
    assert_ne!(read(&folder, "report.md"), "old", "old report survived");
    no_partial(dir.path());
    // A file flapsynth did not write makes the folder not flapsynth's: it is left alone.
    fs::write(folder.join("planted.txt"), "mine").unwrap();
    let err = write_report(study, dir.path()).unwrap_err();
    assert!(matches!(err, ReportError::Occupied { .. }), "{err}");
    assert_eq!(read(&folder, "planted.txt"), "mine");
}

#[test]
fn unwritable_location_is_an_error_and_leaves_nothing() {
    let study = search_study();
    let dir = tempfile::tempdir().unwrap();
    // A regular file where a folder should be: no permission trick needed.
    let blocker = dir.path().join("blocker");
    fs::write(&blocker, "").unwrap();
    let err = write_report(study, &blocker.join("out")).unwrap_err();
    assert!(matches!(err, ReportError::Io { .. }), "{err}");
    let err = write_report(study, &blocker).unwrap_err();
    assert!(matches!(err, ReportError::Io { .. }), "{err}");
    no_partial(dir.path());
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn a_name_that_is_not_a_folder_name_is_refused() {
    let mut study = analysis_study().clone();
    let dir = tempfile::tempdir().unwrap();
    for name in ["", "..", "a/b", ".hidden"] {
        study.problem.name = name.into();
        assert!(write_report(&study, dir.path()).is_err(), "{name:?}");
    }
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn clipping_keeps_the_inside_pieces() {
    let run = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, 0.5)];
    let pieces = plot::clip(&run, (0.0, 3.0), (0.0, 1.0));
    assert_eq!(pieces.len(), 2);
    assert_eq!(pieces[0], vec![(0.0, 0.0), (0.5, 1.0)]);
    assert_eq!(pieces[1], vec![(1.5, 1.0), (2.0, 0.0), (3.0, 0.5)]);
    assert!(plot::clip(&[(0.0, 5.0), (1.0, 6.0)], (0.0, 1.0), (0.0, 1.0)).is_empty());
}

#[test]
fn steps_only_keeps_the_corners() {
    let run = [
        (0.0, 1.0),
        (1.0, 1.0),
        (2.0, 1.0),
        (3.0, 2.0),
        (4.0, 2.0),
        (5.0, 2.0),
    ];
    assert_eq!(
        curves::steps_only(&run),
        vec![(0.0, 1.0), (2.0, 1.0), (3.0, 2.0), (5.0, 2.0)]
    );
    assert!(curves::steps_only(&[]).is_empty());
}

/// A search that cannot satisfy its constraints still gets a whole report that says so.
#[test]
fn infeasible_search_is_reported_as_such() {
    let text = SEARCH
        .replace("report_test", "report_infeasible")
        .replace("starts = 2", "starts = 1\nmax_iterations = 60")
        .replace(
            "[optimize]",
            "[[constraints]]\nkind = \"min_flap_range\"\nmin_deg = 179\n\n[optimize]",
        );
    let study = Study::run(&Problem::parse(&text, "test.toml").unwrap()).unwrap();
    let s = study.search.as_ref().unwrap();
    assert!(!s.feasible);
    let dir = tempfile::tempdir().unwrap();
    let folder = write_report(&study, dir.path()).unwrap();
    for file in [
        "mechanism.svg",
        "flap_angle.svg",
        "transmission_angle.svg",
        "convergence.svg",
    ] {
        assert_svg(&read(&folder, file), file);
    }
    let v: Value = serde_json::from_str(&read(&folder, "design.json")).unwrap();
    assert_eq!(v["feasible"].as_bool(), Some(false));
    let md = read(&folder, "report.md");
    assert!(md.contains("No feasible design was found"));
    let row = md.lines().find(|l| l.contains("`flap_range_min`")).unwrap();
    assert!(row.trim_end().ends_with("| **VIOLATED** |"), "{row}");
    assert_clean(&md, "report.md");
}

/// Writes the seed report under target/ to look at: `cargo test --lib report -- --ignored`.
#[test]
#[ignore]
fn write_sample_reports() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/report-sample");
    let text = fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/seed003_single_crank.toml"),
    )
    .unwrap();
    let study = Study::run(&Problem::parse(&text, "seed003_single_crank.toml").unwrap()).unwrap();
    println!("{}", write_report(&study, &root).unwrap().display());
    println!(
        "{}",
        write_report(analysis_study(), &root).unwrap().display()
    );
    println!("{}", write_report(search_study(), &root).unwrap().display());
    // Extra points: a coupler point C, a spar off the rocker line; and T on B.
    let base = SEARCH.split("[optimize]").next().unwrap();
    let extra = base.replace("report_test", "report_extra_points").replace(
        "wing_length_mm = 120",
        "spar_offset_deg = 25\ncoupler_points = [{ name = \"C\", along_mm = 30, across_mm = 12 }]",
    );
    let on_b = base
        .replace("report_test", "report_tip_on_b")
        .replace("wing_length_mm = 120", "");
    for text in [extra, on_b] {
        let study = Study::run(&Problem::parse(&text, "test.toml").unwrap()).unwrap();
        println!("{}", write_report(&study, &root).unwrap().display());
    }
}

/// A plot is drawn on a grid finer than the page (its viewBox ten times its size), so a curve
/// keeps positions between whole pixels; its key is a marked group and its plot area a marked
/// rectangle, with no marker text left behind; ticks and notes never read "-0".
#[test]
fn plots_are_finer_than_the_page_and_mark_their_keys() {
    let key = vec![("a line".to_string(), plot::Swatch::Line(plot::BEST, 2))];
    let svg = plot::render("t.svg", (300, 200), |root| {
        let (area, band) = plot::with_key_band(root, &key);
        let mut chart = plotters::prelude::ChartBuilder::on(&area)
            .x_label_area_size(plot::X_LABEL_AREA)
            .y_label_area_size(plot::Y_LABEL_AREA)
            .build_cartesian_2d(plot::CrankAxis, -1.0..1.0)?;
        plot::mesh(&mut chart, "x", "y")?;
        plot::draw_line(
            &mut chart,
            &[vec![(0.0, -0.5), (100.0, 0.013), (360.0, 0.5)]],
            plotters::style::Color::stroke_width(&plot::BEST, plot::upx(2)),
        )?;
        plot::key_below(&band, &key)
    })
    .unwrap();
    assert!(svg.starts_with(r#"<svg width="300" height="200" viewBox="0 0 3000 2000""#));
    assert_eq!(svg.matches(r#"<g class="legend">"#).count(), 1);
    assert_eq!(svg.matches(r#"<rect class="plot-area""#).count(), 1);
    assert!(!svg.contains("flapsynth-markup"));
    // Tick labels: plotters would write "-0.0" for the zero of this axis.
    let labels = texts(&svg);
    assert!(labels.iter().any(|t| t == "0.0"), "{labels:?}");
    assert!(!labels.iter().any(|t| t.starts_with("-0.0")), "{labels:?}");
    assert_eq!(plot::unsigned_zero("-0.000".into()), "0.000");
    assert_eq!(plot::unsigned_zero("-0.5".into()), "-0.5");
    assert_eq!(plot::tick_label(&-1e-17), "0.0");
}
