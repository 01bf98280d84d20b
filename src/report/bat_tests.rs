//! Tests of the bat-wing report of the seed wing `problems/seed000_bat_wing.toml`: every file
//! is written, the SVGs are well formed and name the joints, `report.md` quotes the analysis's
//! figures and `design.json` has the bat-wing keys, its ratios those of a dense scan.

use super::markdown::{deg, num};
use super::tests::{assert_clean, assert_svg, no_partial, read, texts};
use super::*;
use crate::problem::Problem;
use serde_json::Value;
use std::fs;
use std::sync::OnceLock;

fn bat_study() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/seed000_bat_wing.toml");
        let text = fs::read_to_string(&path).unwrap();
        Study::run(&Problem::parse(&text, "seed000_bat_wing.toml").unwrap()).unwrap()
    })
}

/// A figure of the nominal design, shown units.
fn shown(study: &Study, quantity: &str) -> f64 {
    study.nominal.figures().shown(quantity).unwrap()
}

const SVGS: [&str; 6] = [
    "mechanism.svg",
    "flap_angle.svg",
    "shape.svg",
    "transmission_angle.svg",
    "tip_path.svg",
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
fn shape_and_transmission_plots_carry_the_figures() {
    let study = bat_study();
    let files = render(study).unwrap();
    let get = |name: &str| &files.iter().find(|(f, _)| *f == name).unwrap().1;
    let shape = get("shape.svg");
    let f = |q: &str| shown(study, q);
    assert!(shape.contains(&format!("span ratio {:.3}", f("span_ratio"))));
    assert!(shape.contains(&format!("area ratio {:.3}", f("area_ratio"))));
    assert!(shape.contains(&format!("max {:.2} mm", f("span_max"))));
    assert!(shape.contains(&format!("min {:.2} mm", f("span_min"))));
    assert!(shape.contains("mid-downstroke") && shape.contains("mid-upstroke"));
    let transmission = get("transmission_angle.svg");
    let figures = study.nominal.figures();
    for name in figures.loops() {
        for (q, word) in [
            ("transmission_angle_min", "min"),
            ("transmission_angle_max", "max"),
        ] {
            let v = figures.of_loop(name, q).unwrap().shown().unwrap();
            assert!(
                transmission.contains(&format!("{name} {word} {v:.2}°")),
                "{name} {word}"
            );
        }
    }
    assert!(transmission.contains("40.0° to 140.0°"));
    // The beat is prescribed: its curve is a sine of the beat's amplitude.
    let flap = get("flap_angle.svg");
    assert!(flap.contains("mid-downstroke"));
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
    let dir = tempfile::tempdir().unwrap();
    let report = read(&write_report(study, dir.path()).unwrap(), "report.md");
    assert!(report.starts_with("# Design review: seed000_bat_wing"));
    for key in study.nominal.spec.parameter_keys() {
        assert!(report.contains(&format!("| `{key}` |")), "{key} missing");
    }
    let has = |name: &str, value: String| {
        let r = row(&report, name);
        assert!(r.contains(&value), "{name}: {r} lacks {value}");
    };
    let f = |q: &str| shown(study, q);
    has("span least (mm)", num(f("span_min"), 3));
    has("span largest (mm)", num(f("span_max"), 3));
    has("span ratio, largest to least", num(f("span_ratio"), 4));
    has("membrane area least (mm²)", num(f("area_min"), 1));
    has("membrane area largest (mm²)", num(f("area_max"), 1));
    has(
        "membrane area ratio, largest to least",
        num(f("area_ratio"), 4),
    );
    has("elbow y_P2 least (mm)", num(f("y_p2_min"), 3));
    has("elbow y_P2 largest (mm)", num(f("y_p2_max"), 3));
    has(
        "span at mid-downstroke (mm)",
        num(f("span_mid_downstroke"), 3),
    );
    has("span at mid-upstroke (mm)", num(f("span_mid_upstroke"), 3));
    has(
        "membrane area at mid-downstroke (mm²)",
        num(f("area_mid_downstroke"), 1),
    );
    has(
        "membrane area at mid-upstroke (mm²)",
        num(f("area_mid_upstroke"), 1),
    );
    let figures = study.nominal.figures();
    for name in figures.loops() {
        has(
            &format!("transmission angle at {name}, least (deg)"),
            deg(figures
                .of_loop(name, "transmission_angle_min")
                .unwrap()
                .si()
                .unwrap()),
        );
        has(
            &format!("transmission angle at {name}, largest (deg)"),
            deg(figures
                .of_loop(name, "transmission_angle_max")
                .unwrap()
                .si()
                .unwrap()),
        );
    }
    has("mobility (degrees of freedom)", "1".into());
    assert!(report.contains("## Constraints"));
    for file in SVGS.iter().filter(|f| **f != "tip_path.svg") {
        assert!(report.contains(&format!("]({file})")), "{file} not inline");
    }
    assert!(report.contains("](tip_path.svg)"));
}

#[test]
fn bat_design_json_has_the_ratios() {
    // A dense scan of 3600 crank angles, the positions alone: the span is the largest x of the
    // skeleton (P1, P5, P2, P4, P3 and the finger tips), the area the shoelace of the outline
    // P10, P1, P2, P3, T1, T2, T3, P11. Each extreme is found to within half a step,
    // (1/2) |f''| (pi / 3600)^2, under 1e-7 of these smooth signals.
    let study = bat_study();
    let m = &study.nominal.model.mechanism;
    let ids = |names: &[&str]| -> Vec<usize> { names.iter().map(|n| m.id(n).unwrap().0).collect() };
    let skeleton = ids(&["P1", "P5", "P2", "P4", "P3", "T1", "T2", "T3"]);
    let ring = ids(&["P10", "P1", "P2", "P3", "T1", "T2", "T3", "P11"]);
    let (mut span, mut area) = (
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    m.sweep_positions(3600, |_, _, x| {
        let s = skeleton
            .iter()
            .map(|&i| x[i].x)
            .fold(f64::NEG_INFINITY, f64::max);
        let a = 0.5
            * (0..ring.len())
                .map(|k| {
                    let (p, q) = (x[ring[k]], x[ring[(k + 1) % ring.len()]]);
                    p.x * q.y - q.x * p.y
                })
                .sum::<f64>()
                .abs();
        span = (span.0.min(s), span.1.max(s));
        area = (area.0.min(a), area.1.max(a));
    })
    .unwrap();
    let json = design_json(study);
    let number = |key: &str| json[key].as_f64().unwrap_or_else(|| panic!("{key}"));
    let close = |got: f64, want: f64, what: &str| {
        assert!(
            ((got - want) / want).abs() < 1e-6,
            "{what}: {got} vs {want}"
        )
    };
    close(number("span_ratio"), span.1 / span.0, "span ratio");
    close(number("area_ratio"), area.1 / area.0, "area ratio");
    close(number("span_max_mm"), span.1 * 1e3, "span max");
    close(number("area_min_mm2"), area.0 * 1e6, "area min");
    assert_eq!(json["mechanism"]["kind"], Value::from("bat_wing"));
    assert!(json["design"]["crank_mm"].is_number());
    let outline: Vec<&str> = json["membrane_outline"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(Value::as_str)
        .collect();
    assert_eq!(outline, ["P10", "P1", "P2", "P3", "T1", "T2", "T3", "P11"]);
}
