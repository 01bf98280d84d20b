//! Tests of the bat-wing report of the seed wing `problems/seed000_bat_wing.toml`: every file
//! is written, the SVGs are well formed and name the joints, `report.md` quotes the analysis's
//! figures and `design.json` has the bat-wing keys.

use super::bat_markdown::{mm, mm2};
use super::tests::{assert_clean, assert_svg, no_partial, read, texts};
use super::*;
use crate::problem::Problem;
use serde_json::Value;
use std::sync::OnceLock;

fn bat_study() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/seed000_bat_wing.toml");
        let text = fs::read_to_string(&path).unwrap();
        Study::run(&Problem::parse(&text, "seed000_bat_wing.toml").unwrap()).unwrap()
    })
}

fn bat(study: &Study) -> &BatWingEvaluation {
    study.nominal.bat_wing().unwrap()
}

const SVGS: [&str; 4] = [
    "mechanism.svg",
    "span_area.svg",
    "transmission_angle.svg",
    "animation.svg",
];

/// Tags opened and closed in order (self-closing tags aside).
fn assert_balanced(svg: &str, file: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let end = rest[start..]
            .find('>')
            .unwrap_or_else(|| panic!("{file}: open tag"))
            + start;
        let tag = &rest[start + 1..end];
        rest = &rest[end + 1..];
        if tag.starts_with('?') || tag.starts_with('!') || tag.ends_with('/') {
            continue;
        }
        let name = tag
            .trim_start_matches('/')
            .split(|c: char| c.is_whitespace())
            .next()
            .unwrap_or("")
            .to_string();
        if tag.starts_with('/') {
            assert_eq!(
                stack.pop().as_deref(),
                Some(name.as_str()),
                "{file}: </{name}>"
            );
        } else {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "{file}: unclosed {stack:?}");
}

#[test]
fn bat_wing_report_has_every_file() {
    let dir = tempfile::tempdir().unwrap();
    let folder = write_report(bat_study(), dir.path()).unwrap();
    assert!(folder.ends_with("seed000_bat_wing"));
    for file in SVGS {
        let text = read(&folder, file);
        assert_svg(&text, file);
        assert_balanced(&text, file);
    }
    for file in ["design.json", "report.md"] {
        assert_clean(&read(&folder, file), file);
    }
    assert!(!folder.join("mechanism_nominal.svg").exists());
    assert!(!folder.join("convergence.svg").exists());
    no_partial(dir.path());
}

#[test]
fn bat_mechanism_labels_every_joint() {
    let files = render(bat_study()).unwrap();
    let svg = &files.iter().find(|(f, _)| *f == "mechanism.svg").unwrap().1;
    let labels: Vec<String> = texts(svg)
        .iter()
        .flat_map(|t| t.split(", ").map(String::from).collect::<Vec<_>>())
        .collect();
    for joint in [
        "P0", "P1", "P2", "P3", "P4", "P5", "P6", "P7", "P10", "P11", "T1", "T2", "T3",
    ] {
        assert!(labels.iter().any(|l| l == joint), "{joint} is not labelled");
    }
    assert!(svg.contains("x (mm)") && svg.contains("y (mm)"));
    // Two membranes and the multi-point links of the bold pose.
    assert!(svg.matches("<polygon").count() >= 4);
    // The animation names the joints too.
    let animation = &files.iter().find(|(f, _)| *f == "animation.svg").unwrap().1;
    for joint in ["P2", "T1", "T3"] {
        assert!(animation.contains(joint), "{joint} is not in the animation");
    }
}

#[test]
fn span_area_and_transmission_plots_carry_the_figures() {
    let study = bat_study();
    let a = &bat(study).analysis;
    let files = render(study).unwrap();
    let get = |name: &str| &files.iter().find(|(f, _)| *f == name).unwrap().1;
    let span_area = get("span_area.svg");
    assert!(span_area.contains(&format!("span ratio {:.3}", a.span_ratio)));
    assert!(span_area.contains(&format!("area ratio {:.3}", a.area_ratio)));
    assert!(span_area.contains(&format!("max {:.1} mm", a.span_max.value * 1e3)));
    assert!(span_area.contains(&format!("min {:.1} mm", a.span_min.value * 1e3)));
    assert!(span_area.contains("mid-downstroke") && span_area.contains("mid-upstroke"));
    let transmission = get("transmission_angle.svg");
    for t in &a.transmission {
        assert!(transmission.contains(&format!(
            "{} min {:.2}°",
            t.point,
            t.range.min.value.to_degrees()
        )));
        assert!(transmission.contains(&format!(
            "{} max {:.2}°",
            t.point,
            t.range.max.value.to_degrees()
        )));
    }
    assert!(transmission.contains("40.0° to 140.0°"));
}

/// The row of `report.md` whose first cell is `name`.
fn row<'a>(report: &'a str, name: &str) -> &'a str {
    report
        .lines()
        .find(|l| l.starts_with(&format!("| {name} |")))
        .unwrap_or_else(|| panic!("no row {name}"))
}

#[test]
fn bat_markdown_reviews_the_design() {
    let study = bat_study();
    let e = bat(study);
    let a = &e.analysis;
    let report = bat_markdown::render(study, e, None);
    assert!(report.starts_with("# Design review: seed000_bat_wing"));
    for &key in study.nominal.spec.parameter_names() {
        assert!(report.contains(&format!("| `{key}` |")), "{key} missing");
    }
    let has = |name: &str, value: String| {
        let r = row(&report, name);
        assert!(r.contains(&value), "{name}: {r} lacks {value}");
    };
    has("span min (mm)", mm(a.span_min.value));
    has("span max (mm)", mm(a.span_max.value));
    has("span ratio (max / min)", review::num(a.span_ratio, 4));
    has("membrane area min (mm²)", mm2(a.area_min.value));
    has("membrane area max (mm²)", mm2(a.area_max.value));
    has("area ratio (max / min)", review::num(a.area_ratio, 4));
    has("y_P2 min (mm)", mm(a.y_p2.min.value));
    has("y_P2 max (mm)", mm(a.y_p2.max.value));
    has("span at mid-downstroke (mm)", mm(a.mid_downstroke.span));
    has("span at mid-upstroke (mm)", mm(a.mid_upstroke.span));
    has(
        "membrane area at mid-downstroke (mm²)",
        mm2(a.mid_downstroke.area),
    );
    has(
        "membrane area at mid-upstroke (mm²)",
        mm2(a.mid_upstroke.area),
    );
    for t in &a.transmission {
        has(
            &format!("transmission angle at {} min (deg)", t.point),
            review::deg(t.range.min.value),
        );
        has(
            &format!("transmission angle at {} max (deg)", t.point),
            review::deg(t.range.max.value),
        );
    }
    has("mobility (degrees of freedom)", "1".into());
    assert!(report.contains("## Constraints"));
    for file in SVGS {
        assert!(report.contains(&format!("]({file})")), "{file} not inline");
    }
}

#[test]
fn bat_design_json_has_the_ratios() {
    let study = bat_study();
    let a = &bat(study).analysis;
    let json = design_json(study);
    let number = |key: &str| json[key].as_f64().unwrap_or_else(|| panic!("{key}"));
    assert!((number("span_ratio") - a.span_ratio).abs() < 1e-12);
    assert!((number("area_ratio") - a.area_ratio).abs() < 1e-12);
    assert_eq!(json["mechanism"], Value::from("bat_wing"));
    assert!(json["design"]["crank_mm"].is_number());
}
