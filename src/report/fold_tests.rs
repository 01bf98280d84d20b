//! Tests of the folding-wing report (with and without a design search, with and without a
//! figure-eight wing-tip path) and of the animated cycle written for every mechanism.

use super::tests::{
    analysis_study, assert_clean, assert_svg, no_partial, read, search_study, texts,
};
use super::*;
use crate::linkage::{Mechanism, PointId, Vec2};
use crate::problem::Problem;
use curves::Curves;
use serde_json::Value;
use std::sync::OnceLock;

/// A folding wing whose wing-tip path is a single loop (no crossing).
const FOLD: &str = r#"
name = "fold_test"
description = "Two-sided folding wing, fold link on the coupler."
[mechanism]
kind = "fold_wing"
half_spacing_mm = 15
crank_mm = 8
coupler_mm = 45
lever_mm = 18
ground_mm = 45
ground_angle_deg = 80
inner_wing_mm = 195
fold_anchor = "coupler"
anchor_along_mm = 55
fold_link_mm = 213
outer_link_mm = 10
outer_wing_mm = 80
outer_angle_deg = 0
coupler_branch = "left"
fold_branch = "left"
[analysis]
steps = 360
frequency_hz = 5
[[constraints]]
kind = "transmission_angle"
"#;

/// The same wing with the fold link anchored off the coupler line: its wing tip traces a
/// figure-eight. Searched over two lengths.
fn eight_text() -> String {
    FOLD.replace("fold_test", "fold_eight")
        .replace(
            "anchor_along_mm = 55",
            "anchor_along_mm = 55\nanchor_across_mm = 20",
        )
        .replace("fold_link_mm = 213", "fold_link_mm = 225")
        .replace("outer_link_mm = 10", "outer_link_mm = 20")
        + r#"
[optimize]
objective = "maximize_flap_range"
seed = 1

[optimize.optimizer]
kind = "nelder_mead"
starts = 1

[[optimize.variables]]
name = "lever_mm"
min = 14
max = 24

[[optimize.variables]]
name = "coupler_mm"
min = 40
max = 50
"#
}

/// The single-loop wing, also asked to keep the two wings 4 mm apart across the centreline.
fn fold_study() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| {
        let text = format!("{FOLD}{SIDE_CLEARANCE}");
        Study::run(&Problem::parse(&text, "fold.toml").unwrap()).unwrap()
    })
}

const SIDE_CLEARANCE: &str = r#"
[[constraints]]
kind = "side_clearance"
min_gap_mm = 4
"#;

fn eight_study() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| Study::run(&Problem::parse(&eight_text(), "eight.toml").unwrap()).unwrap())
}

/// The reported design: the optimum with a search, else the nominal.
fn reported(study: &Study) -> &Evaluation {
    study.search.as_ref().map_or(&study.nominal, |s| &s.best)
}

/// The wing-tip H1 path's shape of the reported design.
fn tip_shape(study: &Study) -> &crate::analysis::figure_eight::PathShape {
    let e = reported(study);
    let h1 = e.model.mechanism.id("H1").unwrap();
    let t = e.analysis.traces.iter().find(|t| t.point == h1).unwrap();
    t.shape.as_ref().unwrap()
}

/// The text of the element with `id` up to its closing tag.
fn element<'a>(svg: &'a str, id: &str) -> &'a str {
    let start = svg
        .find(&format!("id=\"{id}\""))
        .unwrap_or_else(|| panic!("no element {id}"));
    let rest = &svg[start..];
    let open = rest.find('>').unwrap_or(rest.len());
    if rest[..open].ends_with('/') {
        return &rest[..open];
    }
    let end = ["</circle>", "</polygon>", "</polyline>", "</text>"]
        .iter()
        .filter_map(|t| rest.find(t))
        .min()
        .unwrap_or(rest.len());
    &rest[..end]
}

/// The `values` of the `<animate>` of `attribute` inside the element `id`, split at `;`.
fn animated(svg: &str, id: &str, attribute: &str) -> Vec<String> {
    let e = element(svg, id);
    let at = e
        .find(&format!("<animate attributeName=\"{attribute}\""))
        .unwrap_or_else(|| panic!("{id} does not animate {attribute}"));
    let rest = &e[at..];
    let v = rest.find("values=\"").unwrap() + 8;
    let rest = &rest[v..];
    rest[..rest.find('"').unwrap()]
        .split(';')
        .map(String::from)
        .collect()
}

/// Positions of every point at the crank angle of frame `k` of the animation of a cycle of
/// `steps` samples (equally spaced from crank angle 0), solved afresh.
fn solved(mechanism: &Mechanism, steps: usize, k: usize) -> Vec<Vec2> {
    let sample = animation_samples(steps)[k];
    let mut p = vec![Vec2::zeros(); mechanism.point_count()];
    mechanism
        .solve_positions(std::f64::consts::TAU * sample as f64 / steps as f64, &mut p)
        .unwrap();
    p
}

/// The animation of a design with a cycle of `steps` samples is well formed, animates every
/// moving link once and every moving joint, and its values at frame `k` are the solved
/// positions (mm).
fn check_animation(svg: &str, mechanism: &Mechanism, steps: usize, k: usize) {
    let frames = animation_samples(steps).len();
    assert!(frames <= animation::FRAMES);
    assert!(svg.trim_start().starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_clean(svg, "animation.svg");
    assert!(svg.contains("<animate"));
    assert!(svg.contains("repeatCount=\"indefinite\""));
    let fixed =
        |p: &PointId| matches!(mechanism.placement(*p), crate::linkage::Placement::Fixed(_));
    let moving: Vec<&crate::linkage::mechanism::Link> = mechanism
        .links()
        .iter()
        .filter(|l| !l.points.iter().all(fixed))
        .collect();
    // The main view animates each moving link once (an enlarged drive below repeats some,
    // under ids of its own).
    assert_eq!(
        svg.lines()
            .filter(|l| l.contains(" id=\"link-") && l.contains("class=\"link\""))
            .count(),
        moving.len(),
        "one animated element per moving link"
    );
    assert!(svg.matches("<animate attributeName=\"points\"").count() >= moving.len());
    let position = solved(mechanism, steps, k);
    for link in &moving {
        let id = format!("link-{}", link.name);
        let values = animated(svg, &id, "points");
        assert_eq!(values.len(), frames + 1, "{id}: a value per frame, closed");
        assert_eq!(values[0], values[frames], "{id}: the cycle closes");
        // Every point of the link at frame k, in some order.
        let pts: Vec<(f64, f64)> = values[k]
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect();
        assert_eq!(pts.len(), link.points.len(), "{id}");
        for p in &link.points {
            let want = position[p.0] * 1e3;
            assert!(
                pts.iter()
                    .any(|q| (q.0 - want.x).abs() < 1e-3 && (q.1 - want.y).abs() < 1e-3),
                "{id}: {} not at {want:?} in frame {k}",
                mechanism.name(*p)
            );
        }
    }
    for i in (0..mechanism.point_count()).map(PointId) {
        let name = mechanism.name(i);
        if fixed(&i) {
            assert!(!element(svg, &format!("joint-{name}")).contains("<animate"));
            continue;
        }
        let xs = animated(svg, &format!("joint-{name}"), "cx");
        let ys = animated(svg, &format!("joint-{name}"), "cy");
        assert_eq!(xs.len(), frames + 1);
        let (x, y): (f64, f64) = (xs[k].parse().unwrap(), ys[k].parse().unwrap());
        assert!(
            (x - position[i.0].x * 1e3).abs() < 1e-3 && (y - position[i.0].y * 1e3).abs() < 1e-3,
            "{name} at frame {k}: ({x}, {y}) vs {:?} mm",
            position[i.0] * 1e3
        );
    }
}

const FOLD_KEYS: [&str; 18] = [
    "inner_flap_up_deg",
    "inner_flap_down_deg",
    "inner_flap_range_deg",
    "fold_min_deg",
    "fold_max_deg",
    "fold_upstroke_deg",
    "fold_downstroke_deg",
    "transmission_angle_min_deg",
    "transmission_angle_max_deg",
    "time_ratio",
    "downstroke_fraction",
    "mirror_error_mm",
    "side_gap_min_mm",
    "side_gap_point",
    "side_gap_crank_deg",
    "transmission_by_loop",
    "figure_eight",
    "mobility",
];

#[test]
fn fold_wing_report_has_every_file() {
    for (study, search) in [(fold_study(), false), (eight_study(), true)] {
        let dir = tempfile::tempdir().unwrap();
        let folder = write_report(study, dir.path()).unwrap();
        let mut svgs = vec![
            "mechanism.svg",
            "flap_angle.svg",
            "transmission_angle.svg",
            "tip_path.svg",
            "animation.svg",
        ];
        if search {
            svgs.extend(["mechanism_nominal.svg", "convergence.svg"]);
        } else {
            assert!(!folder.join("mechanism_nominal.svg").exists());
            assert!(!folder.join("convergence.svg").exists());
        }
        for file in &svgs {
            let text = read(&folder, file);
            assert_svg(&text, file);
        }
        for file in ["design.json", "report.md"] {
            assert_clean(&read(&folder, file), file);
        }
        // A folding wing has no extent, area or coordinate to plot.
        assert!(!folder.join("shape.svg").exists());
        no_partial(dir.path());
    }
}

/// Both wings are drawn and every joint of both is named, in mm at equal scale.
#[test]
fn fold_mechanism_labels_both_wings() {
    for study in [fold_study(), eight_study()] {
        let files = render(study).unwrap();
        let svg = &files.iter().find(|(f, _)| *f == "mechanism.svg").unwrap().1;
        let labels: Vec<String> = texts(svg)
            .iter()
            .flat_map(|t| t.split(", ").map(String::from).collect::<Vec<_>>())
            .collect();
        for joint in ["O", "A", "C", "D", "E", "B", "F", "H"] {
            for side in ["1", "2"] {
                let name = format!("{joint}{side}");
                assert!(labels.contains(&name), "{name} is not labelled");
            }
        }
        assert!(svg.contains("x (mm)") && svg.contains("y (mm)"));
        // The outer and inner wings are filled polygons.
        assert!(svg.matches("<polygon").count() >= 4);
    }
}

#[test]
fn animation_values_are_the_solved_positions() {
    for (study, k) in [(fold_study(), 17), (eight_study(), 40)] {
        let files = render(study).unwrap();
        let svg = &files.iter().find(|(f, _)| *f == "animation.svg").unwrap().1;
        let e = reported(study);
        check_animation(svg, &e.model.mechanism, study.problem.analysis.steps, k);
        // 5 Hz: 0.2 s per cycle, slowed to 2 s, and said so.
        assert!(svg.contains("dur=\"2s\""));
        assert!(svg.contains("10x slower"), "the slowing is stated");
        for tip in ["E1", "H1", "E2", "H2"] {
            assert!(
                svg.contains(&format!("data-point=\"{tip}\"")),
                "path of {tip}"
            );
        }
    }
}

#[test]
fn four_bar_report_has_an_animation() {
    for study in [search_study(), analysis_study()] {
        let dir = tempfile::tempdir().unwrap();
        let folder = write_report(study, dir.path()).unwrap();
        let svg = read(&folder, "animation.svg");
        let e = reported(study);
        check_animation(&svg, &e.model.mechanism, study.problem.analysis.steps, 9);
        assert!(svg.contains("data-point=\"T\""));
        // 4 Hz: 0.25 s, shown at 2 s.
        assert!(svg.contains("dur=\"2s\"") && svg.contains("8x slower"));
        let md = read(&folder, "report.md");
        assert!(md.contains("![Animation of one cycle](animation.svg)"));
    }
}

#[test]
fn a_long_cycle_plays_in_real_time() {
    assert_eq!(animation::played_period(0.2), 2.0);
    assert_eq!(animation::played_period(3.5), 3.5);
    assert_eq!(animation::played_period(f64::NAN), 2.0);
    assert!(animation::caption(3.5).contains("real time"));
    let text = format!("{FOLD}{SIDE_CLEARANCE}").replace("frequency_hz = 5", "frequency_hz = 0.25");
    let study = Study::run(&Problem::parse(&text, "slow.toml").unwrap()).unwrap();
    let files = render(&study).unwrap();
    let svg = &files.iter().find(|(f, _)| *f == "animation.svg").unwrap().1;
    assert!(svg.contains("dur=\"4s\""), "4 s per cycle at 0.25 Hz");
}

/// Frames that cannot be assembled are skipped; their neighbours keep their times.
#[test]
fn animation_skips_unassembled_frames() {
    let m = &fold_study().nominal.model.mechanism;
    let mut frames: Vec<Option<Vec<Vec2>>> = (0..12)
        .map(|k| {
            let mut p = vec![Vec2::zeros(); m.point_count()];
            m.solve_positions(std::f64::consts::TAU * k as f64 / 12.0, &mut p)
                .ok()
                .map(|_| p)
        })
        .collect();
    let times: Vec<f64> = (0..12).map(|k| k as f64 / 12.0).collect();
    frames[0] = None;
    frames[5] = None;
    if let Some(p) = frames[7].as_mut() {
        p[3].x = f64::NAN;
    }
    let links: Vec<(usize, String)> = (0..m.links().len())
        .map(|i| (i, "#1F64BE".to_string()))
        .collect();
    let svg = animation::svg(&animation::Animation {
        title: "t",
        mechanism: m,
        frames: &frames,
        times: &times,
        links: &links,
        traces: &[],
        key: &[],
        period_s: 0.5,
    });
    assert_clean(&svg, "animation.svg");
    let h1 = "H1";
    let xs = animated(&svg, &format!("joint-{h1}"), "cx");
    // 9 frames kept, plus the closing value.
    assert_eq!(xs.len(), 10);
    let joint = element(&svg, &format!("joint-{h1}"));
    let kt = &joint[joint.find("keyTimes=\"").unwrap() + 10..];
    let kt: Vec<f64> = kt[..kt.find('"').unwrap()]
        .split(';')
        .map(|t| t.parse().unwrap())
        .collect();
    assert_eq!(kt.len(), 10);
    assert_eq!((kt[0], kt[9]), (0.0, 1.0));
    assert!(kt.windows(2).all(|w| w[0] <= w[1]));
    assert!((kt[1] - 2.0 / 12.0).abs() < 1e-6, "frame 2 keeps its time");
    // Nothing assembles: still an SVG, without animation.
    let none = vec![None; 12];
    let svg = animation::svg(&animation::Animation {
        title: "t",
        mechanism: m,
        frames: &none,
        times: &times,
        links: &links,
        traces: &[],
        key: &[],
        period_s: f64::NAN,
    });
    assert!(svg.trim_end().ends_with("</svg>") && !svg.contains("<animate"));
    assert_clean(&svg, "animation.svg");
}

#[test]
fn tip_path_marks_the_crossing() {
    let study = eight_study();
    let shape = tip_shape(study);
    assert!(
        shape.is_figure_eight && shape.crossings.len() == 1,
        "the test design traces a figure-eight"
    );
    let files = render(study).unwrap();
    let svg = &files.iter().find(|(f, _)| *f == "tip_path.svg").unwrap().1;
    let labels = texts(svg);
    let c = &shape.crossings[0];
    let want = format!(
        "H1 crossing 1: ({:.1}, {:.1}) mm",
        c.point.x * 1e3,
        c.point.y * 1e3
    );
    assert!(labels.contains(&want), "{want} not in {labels:?}");
    for (k, lobe) in shape.lobes.iter().enumerate() {
        let sense = match lobe.sense {
            crate::analysis::figure_eight::Sense::CounterClockwise => "counter-clockwise",
            crate::analysis::figure_eight::Sense::Clockwise => "clockwise",
        };
        let want = format!("H1 lobe {}: {:.1} mm², {sense}", k + 1, lobe.area * 1e6);
        assert!(labels.contains(&want), "{want}");
    }
    assert!(labels.contains(&format!("width {:.1} mm", shape.width * 1e3)));
    assert!(labels.contains(&format!("height {:.1} mm", shape.height * 1e3)));
    assert!(labels.iter().any(|l| l == "H1: a figure-eight"));
    // The inner-wing tip's path is drawn beside it.
    assert!(labels.iter().any(|l| l.starts_with("E1: ")));

    // A single loop: no crossing marked, its one lobe listed.
    let files = render(fold_study()).unwrap();
    let svg = &files.iter().find(|(f, _)| *f == "tip_path.svg").unwrap().1;
    let labels = texts(svg);
    assert!(tip_shape(fold_study()).crossings.is_empty());
    assert!(!labels.iter().any(|l| l.contains("crossing 1")));
    assert!(
        labels.iter().any(|l| l.starts_with("H1 lobe 1: ")),
        "{labels:?}"
    );
}

/// The lobe outlines follow the analysis: their shoelace areas are the lobes' signed areas.
#[test]
fn lobe_outlines_enclose_the_lobe_areas() {
    let study = eight_study();
    let e = reported(study);
    let samples = e.motion.path(e.model.mechanism.id("H1").unwrap());
    for lobe in &tip_shape(study).lobes {
        let outline = paths::lobe_outline(&samples, lobe);
        let n = outline.len();
        let area: f64 = (0..n)
            .map(|i| {
                let (p, q) = (outline[i], outline[(i + 1) % n]);
                p.0 * q.1 - q.0 * p.1
            })
            .sum::<f64>()
            / 2.0;
        let want = lobe.signed_area * 1e6;
        assert!(
            (area - want).abs() < 1e-3 * want.abs().max(1.0),
            "{area} vs {want} mm2"
        );
    }
}

#[test]
fn flap_angle_shades_both_strokes() {
    let study = eight_study();
    let files = render(study).unwrap();
    let svg = &files
        .iter()
        .find(|(f, _)| *f == "flap_angle.svg")
        .unwrap()
        .1;
    let labels = texts(svg);
    assert!(labels.iter().any(|l| l == "downstroke"));
    assert!(labels.iter().any(|l| l == "upstroke"));
    assert!(labels.iter().any(|l| l == "crank angle (deg)"));
    assert!(labels.iter().any(|l| l.starts_with("flap up ")));
    assert!(
        labels.iter().any(|l| l.starts_with("fold angle min ")),
        "the fold's least, named by its curve"
    );
    // One cycle: 0.2 s at 5 Hz.
    assert!(
        labels
            .iter()
            .any(|l| l.contains("one cycle lasts 0.2000 s at 5 Hz")),
        "{labels:?}"
    );
}

#[test]
fn strokes_wrap_around_the_turn() {
    use std::f64::consts::TAU;
    let d = cycle_plots::downstroke(1.0, 2.0);
    assert_eq!(d.len(), 1);
    assert!((d[0].0 - 1f64.to_degrees()).abs() < 1e-12);
    assert!((d[0].1 - 2f64.to_degrees()).abs() < 1e-12);
    let c = cycle_plots::complement(&d);
    assert_eq!(c.len(), 2);
    assert_eq!((c[0].0, c[1].1), (0.0, 360.0));
    // From 5 rad on past a whole turn to 1 rad.
    let d = cycle_plots::downstroke(5.0, 1.0 + TAU);
    assert_eq!(d.len(), 2);
    assert!((d[0].0 - 5f64.to_degrees()).abs() < 1e-12 && d[0].1 == 360.0);
    assert_eq!(d[1].0, 0.0);
    assert!((d[1].1 - 1f64.to_degrees()).abs() < 1e-9);
    assert_eq!(cycle_plots::complement(&d), vec![(d[1].1, d[0].0)]);
    assert!(cycle_plots::downstroke(f64::NAN, 1.0).is_empty());
}

#[test]
fn transmission_plot_has_every_loop_and_the_band() {
    let study = fold_study();
    let files = render(study).unwrap();
    let svg = &files
        .iter()
        .find(|(f, _)| *f == "transmission_angle.svg")
        .unwrap()
        .1;
    let labels = texts(svg);
    for l in ["C1 (and C2 dashed)", "F1 (and F2 dashed)"] {
        assert!(labels.iter().any(|t| t == l), "{l} in {labels:?}");
    }
    assert!(svg.contains("allowed 40.0° to 140.0°"));
    let c = Curves::of(&study.nominal);
    let names: Vec<&str> = c.loops.iter().map(|l| l.key.as_str()).collect();
    assert_eq!(names, ["C1", "F1", "C2", "F2"]);
    // The left wing mirrors the right.
    for (r, l) in [(0, 2), (1, 3)] {
        for (a, b) in c.loops[r].points.iter().zip(&c.loops[l].points) {
            assert!((a.1 - b.1).abs() < 1e-6);
        }
    }
}

/// The gap between the two wings across the centreline by a dense scan of 200 000 crank
/// angles: twice the smallest x of any right-side joint, the joint and the crank angle (mm,
/// name, deg). A minimum between samples is missed by at most |a_x| h^2 / 8, under 1e-9 mm.
fn dense_side_gap(e: &Evaluation) -> (f64, String, f64) {
    let m = &e.model.mechanism;
    let right: Vec<PointId> = ["O1", "A1", "C1", "D1", "E1", "B1", "F1", "H1"]
        .iter()
        .map(|n| m.id(n).unwrap())
        .collect();
    let mut x = vec![Vec2::zeros(); m.point_count()];
    let mut best = (f64::INFINITY, right[0], 0.0);
    let n = 200_000;
    for k in 0..n {
        let angle = std::f64::consts::TAU * k as f64 / n as f64;
        m.solve_positions(angle, &mut x).unwrap();
        for &p in &right {
            if x[p.0].x < best.0 {
                best = (x[p.0].x, p, angle);
            }
        }
    }
    (
        2e3 * best.0,
        m.name(best.1).to_string(),
        best.2.to_degrees(),
    )
}

#[test]
fn fold_markdown_reviews_the_design() {
    let study = eight_study();
    let s = study.search.as_ref().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let folder = write_report(study, dir.path()).unwrap();
    let md = read(&folder, "report.md");
    assert!(md.starts_with("# Design review: fold_eight"));
    assert!(md.contains("two-sided folding wing"));
    for heading in [
        "## Problem",
        "## Outcome",
        "## Design variables",
        "## Dimensions",
        "## Points and links",
        "## Analysis figures",
        "## Traced paths",
        "## Constraints",
        "## Search",
        "## Plots",
    ] {
        assert!(md.contains(heading), "{heading}");
    }
    for v in &s.variables {
        let row = md
            .lines()
            .find(|l| l.starts_with(&format!("| `{}` |", v.name)))
            .unwrap();
        assert!(row.contains(&format!("{:.3}", v.value)), "{row}");
    }
    for key in study.nominal.spec.parameter_keys() {
        let nominal = study.nominal.spec.parameter(&key).unwrap();
        let best = s.best.spec.parameter(&key).unwrap();
        let row = format!(
            "| `{key}` | {} | {nominal:.3} | {best:.3} |",
            markdown::unit_of(&key)
        );
        assert!(md.contains(&row), "{row}");
    }
    for figure in [
        "inner flap up",
        "inner flap down",
        "inner flap range",
        "fold angle least",
        "fold angle largest",
        "on the upstroke",
        "on the downstroke",
        "transmission angle at C1, least",
        "transmission angle at F1, largest",
        "transmission angle at F2, least",
        "time ratio",
        "downstroke's share",
        "mobility",
        "mirror error",
        "fold anchor",
    ] {
        assert!(md.contains(figure), "{figure}");
    }
    let shape = tip_shape(study);
    assert!(md.contains("### Path of H1"));
    assert!(md.contains("- figure-eight: **yes**"));
    let c = &shape.crossings[0];
    assert!(md.contains(&format!(
        "| 1 | {:.3} | {:.3} |",
        c.point.x * 1e3,
        c.point.y * 1e3
    )));
    for lobe in &shape.lobes {
        assert!(md.contains(&format!("{:.2}", lobe.area * 1e6)));
    }
    assert!(md.contains("counter-clockwise") && md.contains("| clockwise |"));
    assert!(md.contains(&format!(
        "{:.2} mm × {:.2} mm",
        shape.width * 1e3,
        shape.height * 1e3
    )));
    for plot in [
        "mechanism.svg",
        "mechanism_nominal.svg",
        "flap_angle.svg",
        "transmission_angle.svg",
        "tip_path.svg",
        "animation.svg",
        "convergence.svg",
    ] {
        assert!(md.contains(&format!("]({plot})")), "{plot}");
    }
    let active = s.active_constraints();
    for m in active {
        let row = md
            .lines()
            .find(|l| l.contains(&format!("| `{}` |", m.name)))
            .unwrap();
        assert!(row.trim_end().ends_with("| **active** |"), "{row}");
    }
    assert_clean(&md, "report.md");

    // Without a search: one column, no optimum.
    let dir = tempfile::tempdir().unwrap();
    let md = read(
        &write_report(fold_study(), dir.path()).unwrap(),
        "report.md",
    );
    assert!(md.contains("no design search") && !md.contains("optimum"));
    // The side gap: its figures (value, joint, crank angle) are a dense scan's, and its
    // constraint row's margin is the gap less the 4 mm asked.
    let (gap, point, crank) = dense_side_gap(&fold_study().nominal);
    let row = |start: &str| {
        md.lines()
            .find(|l| l.starts_with(start))
            .unwrap_or_else(|| panic!("no row {start}"))
            .to_string()
    };
    let g = row("| gap between the wings, least (mm) |");
    assert!(g.contains(&format!("| {gap:.3} |")), "{g} vs {gap}");
    let p = row("| gap between the wings, at point |");
    assert!(p.contains(&format!("| {point} |")), "{p}");
    let a = row("| gap between the wings, at crank angle (deg) |");
    let shown: f64 = a.split('|').nth(2).unwrap().trim().parse().unwrap();
    assert!((shown - crank).abs() < 0.01, "{a} vs {crank}");
    let row = md
        .lines()
        .find(|l| l.contains("| `side_clearance` |"))
        .expect("a side_clearance row");
    assert!(
        row.starts_with(
            "| wings at least 4 mm apart across the centreline | `side_clearance` | mm | "
        ) && row.contains(&format!("| {:.3} |", gap - 4.0)),
        "{row}"
    );
    assert!(md.contains("- figure-eight: **no**"));
    assert!(md.contains("- crossings: none"));
}

#[test]
fn fold_design_json_has_the_fold_wing_keys() {
    for study in [fold_study(), eight_study()] {
        let dir = tempfile::tempdir().unwrap();
        let folder = write_report(study, dir.path()).unwrap();
        let parsed: Value = serde_json::from_str(&read(&folder, "design.json")).unwrap();
        let built = design_json(study);
        let (gap, point, crank) = dense_side_gap(reported(study));
        for v in [&parsed, &built] {
            for key in FOLD_KEYS {
                assert!(!v[key].is_null(), "{key}");
                assert!(!v["nominal"][key].is_null(), "nominal.{key}");
            }
            assert_eq!(v["mechanism"]["kind"].as_str(), Some("fold_wing"));
            let fe = &v["figure_eight"];
            assert!(fe["is_figure_eight"].is_boolean());
            for key in ["crossings", "lobe_areas_mm2", "lobe_senses"] {
                assert!(fe[key].is_array(), "figure_eight.{key}");
            }
            assert!(fe["width_mm"].is_f64() && fe["height_mm"].is_f64());
            for key in [
                "design",
                "feasible",
                "evaluations",
                "active_constraints",
                "constraints",
            ] {
                assert!(!v[key].is_null(), "{key}");
            }
            let loops = v["transmission_by_loop"].as_array().unwrap();
            assert_eq!(loops.len(), 4);
            // The gap, refined between samples, is at most the dense scan's and within
            // 1e-6 mm of it, at the same joint and crank angle.
            let g = v["side_gap_min_mm"].as_f64().unwrap();
            assert!(g <= gap + 1e-9 && gap - g < 1e-6, "{g} vs {gap}");
            assert_eq!(v["side_gap_point"].as_str(), Some(point.as_str()));
            let at = v["side_gap_crank_deg"].as_f64().unwrap();
            assert!((at - crank).abs() < 0.01, "{at} vs {crank}");
        }
        match &study.search {
            Some(s) => {
                assert_eq!(built["objective"].as_f64(), Some(s.objective));
                assert_eq!(built["seed"].as_u64(), Some(1));
                assert_eq!(built["design"].as_object().unwrap().len(), 2);
                assert!(built["figure_eight"]["is_figure_eight"].as_bool().unwrap());
                assert_eq!(
                    built["figure_eight"]["crossings"][0]
                        .as_array()
                        .unwrap()
                        .len(),
                    2
                );
            }
            None => {
                assert!(built["objective"].is_null() && built["optimizer"].is_null());
                assert_eq!(
                    built["design"].as_object().unwrap().len(),
                    study.nominal.spec.parameter_keys().len()
                );
            }
        }
    }
}

/// Odd settings a study may carry still give a whole report without a non-finite number.
#[test]
fn odd_frequencies_still_give_clean_files() {
    for f in [f64::NAN, 0.0, -3.0, 1e-9, 1e9] {
        let mut study = fold_study().clone();
        study.problem.analysis.frequency_hz = f;
        let e = &mut study.nominal;
        e.motion = crate::motion::Motion::sample(&e.model, e.motion.steps(), f, false).unwrap();
        let files = render(&study).unwrap();
        for (file, text) in &files {
            assert_clean(text, file);
        }
    }
}

#[test]
fn polygons_are_clipped_to_the_plot() {
    let square = [(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)];
    let cut = plot::clip_polygon(&square, (1.0, 3.0), (-1.0, 1.0));
    let area: f64 = (0..cut.len())
        .map(|i| {
            let (p, q) = (cut[i], cut[(i + 1) % cut.len()]);
            p.0 * q.1 - q.0 * p.1
        })
        .sum::<f64>()
        / 2.0;
    assert!((area - 1.0).abs() < 1e-12, "{area}");
    assert!(plot::clip_polygon(&square, (5.0, 6.0), (5.0, 6.0)).is_empty());
}

/// Writes the fold-wing sample reports under target/ to look at:
/// `cargo test --lib report::fold_tests -- --ignored`.
#[test]
#[ignore]
fn write_fold_sample_reports() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/report-sample");
    for study in [fold_study(), eight_study()] {
        println!("{}", write_report(study, &root).unwrap().display());
    }
}
