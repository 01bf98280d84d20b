//! `flapsynth export`: the DXF read back with the `dxf` crate, every pivot distance of every
//! link against the lengths the problem file gives (by the geometry its comments state,
//! computed here from the file's numbers, not by the exporter); the layers, pin holes and
//! ground crosses; the points CSV's rigid distances and its velocities against central
//! differences of its positions; the loads CSV against the loads' figures; the optimum
//! against the run's own design; and bad input (exit code 2, one line, nothing written).

mod common;

use common::{edited, failure_line, flapsynth, line_containing};
use dxf::entities::EntityType;
use dxf::Drawing;
use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};

/// Distances are compared to this, mm: the DXF keeps 12 decimals of a millimetre and the
/// solver closes its loops to about 1e-15 m.
const TOL_MM: f64 = 1e-9;

fn problem(file: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("problems")
        .join(file)
        .to_str()
        .unwrap()
        .to_string()
}

/// The `[mechanism]` table of a committed problem file.
fn mechanism(file: &str) -> toml::Table {
    let text = common::committed(file);
    let table: toml::Table = toml::from_str(&text).unwrap();
    table["mechanism"].as_table().unwrap().clone()
}

/// A number of a `[mechanism]` table (integer or float), or `default` where it is absent.
fn num(t: &toml::Table, key: &str, default: Option<f64>) -> f64 {
    match t.get(key) {
        Some(toml::Value::Integer(i)) => *i as f64,
        Some(toml::Value::Float(f)) => *f,
        None => default.unwrap_or_else(|| panic!("no {key}")),
        Some(other) => panic!("{key}: {other:?}"),
    }
}

fn dist(a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

/// Every distance between two of `points` (local coordinates, mm), as (name, name, mm).
fn all_pairs(points: &[(&str, (f64, f64))]) -> Vec<(String, String, f64)> {
    let mut v = Vec::new();
    for (i, (a, pa)) in points.iter().enumerate() {
        for (b, pb) in &points[i + 1..] {
            v.push((a.to_string(), b.to_string(), dist(*pa, *pb)));
        }
    }
    v
}

fn polar(r: f64, deg: f64) -> (f64, f64) {
    let (s, c) = deg.to_radians().sin_cos();
    (r * c, r * s)
}

/// A link's expected pivot distances: (layer, every pair of its points with its distance).
type Links = Vec<(String, Vec<(String, String, f64)>)>;

/// The four-bar of seed 003: ground O2-O4, crank O2-A, coupler A-B, rocker O4-B with the
/// wing tip T at the wing length from O4, turned from the rocker's line by the spar offset.
fn four_bar_links(file: &str) -> Links {
    let m = mechanism(file);
    let (crank, coupler, rocker, ground) = (
        num(&m, "crank_mm", None),
        num(&m, "coupler_mm", None),
        num(&m, "rocker_mm", None),
        num(&m, "ground_mm", None),
    );
    let wing = num(&m, "wing_length_mm", Some(rocker));
    let tip = polar(wing, num(&m, "spar_offset_deg", Some(0.0)));
    four_bar_links_of(crank, coupler, rocker, ground, tip)
}

/// A four-bar's links from its four lengths and the tip T in the rocker's frame (O4 at the
/// origin, B on +x).
fn four_bar_links_of(crank: f64, coupler: f64, rocker: f64, ground: f64, tip: (f64, f64)) -> Links {
    vec![
        (
            "ground".into(),
            all_pairs(&[("O2", (0.0, 0.0)), ("O4", (ground, 0.0))]),
        ),
        (
            "crank".into(),
            all_pairs(&[("O2", (0.0, 0.0)), ("A", (crank, 0.0))]),
        ),
        (
            "coupler".into(),
            all_pairs(&[("A", (0.0, 0.0)), ("B", (coupler, 0.0))]),
        ),
        (
            "rocker".into(),
            all_pairs(&[("O4", (0.0, 0.0)), ("B", (rocker, 0.0)), ("T", tip)]),
        ),
    ]
}

/// The fold wing of seed 001, both sides: crank O-A; coupler A-C with B at (along, across)
/// in the frame A -> C; inner wing C-D-E, the lever D-C and E the inner wing's length from D
/// on the far side of C's line (turned by the inner offset); fold link B-F; outer wing
/// E-F-H with H at the outer wing's length and angle in the frame E -> F; the ground the
/// crank pivots O at +-half spacing and the inner wing pivots D at the ground length and
/// angle from them, mirrored.
fn fold_wing_links(file: &str) -> Links {
    let m = mechanism(file);
    assert_eq!(m["fold_anchor"].as_str(), Some("coupler"));
    let g = |k: &str| num(&m, k, None);
    let (h, crank, coupler, lever) = (
        g("half_spacing_mm"),
        g("crank_mm"),
        g("coupler_mm"),
        g("lever_mm"),
    );
    let (inner, offset) = (g("inner_wing_mm"), num(&m, "inner_offset_deg", Some(0.0)));
    let (along, across) = (g("anchor_along_mm"), g("anchor_across_mm"));
    let (fold, outer_link, outer, outer_angle) = (
        g("fold_link_mm"),
        g("outer_link_mm"),
        g("outer_wing_mm"),
        g("outer_angle_deg"),
    );
    let d = polar(g("ground_mm"), g("ground_angle_deg"));
    let mut links: Links = Vec::new();
    for s in ["1", "2"] {
        let n = |p: &str| format!("{p}{s}");
        let named = |pts: &[(&str, (f64, f64))]| -> Vec<(String, String, f64)> {
            all_pairs(pts)
                .into_iter()
                .map(|(a, b, l)| (n(&a), n(&b), l))
                .collect()
        };
        let e = polar(-inner, offset);
        links.push((n("crank"), named(&[("O", (0.0, 0.0)), ("A", (crank, 0.0))])));
        links.push((
            n("coupler"),
            named(&[
                ("A", (0.0, 0.0)),
                ("C", (coupler, 0.0)),
                ("B", (along, across)),
            ]),
        ));
        links.push((
            n("inner_wing"),
            named(&[("D", (0.0, 0.0)), ("C", (lever, 0.0)), ("E", e)]),
        ));
        links.push((
            n("fold_link"),
            named(&[("B", (0.0, 0.0)), ("F", (fold, 0.0))]),
        ));
        links.push((
            n("outer_wing"),
            named(&[
                ("E", (0.0, 0.0)),
                ("F", (outer_link, 0.0)),
                ("H", polar(outer, outer_angle)),
            ]),
        ));
    }
    let ground = all_pairs(&[
        ("O1", (h, 0.0)),
        ("O2", (-h, 0.0)),
        ("D1", (h + d.0, d.1)),
        ("D2", (-h - d.0, d.1)),
    ]);
    links.push(("ground".into(), ground));
    links
}

/// The Watt six-bar of seed 000: the ground points at the file's coordinates; crank P0-P7;
/// coupler P7-P5 (arm 2); humerus P1-P5-P2, the elbow P2 at arm 1 and the humerus angle in
/// the frame P1 -> P5; radius link P6-P4 (arm 4); forearm P2-P4 with the wrist P3 at arm 3
/// and the forearm angle in the frame P2 -> P4, each finger tip at its length and the
/// forearm angle plus its own from the wrist.
fn bat_wing_links(file: &str) -> Links {
    let m = mechanism(file);
    let g = |k: &str| num(&m, k, None);
    let at = |x: &str, y: &str| (g(x), g(y));
    let ground = all_pairs(&[
        ("P0", (0.0, 0.0)),
        ("P1", at("shoulder_x_mm", "shoulder_y_mm")),
        ("P6", at("radius_pivot_x_mm", "radius_pivot_y_mm")),
        ("P10", at("body_front_x_mm", "body_front_y_mm")),
        ("P11", at("body_rear_x_mm", "body_rear_y_mm")),
    ]);
    let fa = g("forearm_angle_deg");
    let wrist = polar(g("arm3_mm"), fa);
    let tip = |k: usize| {
        let f = polar(
            g(&format!("finger{k}_mm")),
            fa + g(&format!("finger{k}_angle_deg")),
        );
        (wrist.0 + f.0, wrist.1 + f.1)
    };
    vec![
        ("ground".into(), ground),
        (
            "crank".into(),
            all_pairs(&[("P0", (0.0, 0.0)), ("P7", (g("crank_mm"), 0.0))]),
        ),
        (
            "coupler".into(),
            all_pairs(&[("P7", (0.0, 0.0)), ("P5", (g("arm2_mm"), 0.0))]),
        ),
        (
            "humerus".into(),
            all_pairs(&[
                ("P1", (0.0, 0.0)),
                ("P5", (g("humerus_lever_mm"), 0.0)),
                ("P2", polar(g("arm1_mm"), g("humerus_angle_deg"))),
            ]),
        ),
        (
            "radius".into(),
            all_pairs(&[("P6", (0.0, 0.0)), ("P4", (g("arm4_mm"), 0.0))]),
        ),
        (
            "forearm".into(),
            all_pairs(&[
                ("P2", (0.0, 0.0)),
                ("P4", (g("forearm_lever_mm"), 0.0)),
                ("P3", wrist),
                ("T1", tip(1)),
                ("T2", tip(2)),
                ("T3", tip(3)),
            ]),
        ),
    ]
}

/// `flapsynth export FILE --out <fresh dir> ARGS...`, which must succeed: its folder and its
/// one line of output.
fn export(file: &str, args: &[&str]) -> (tempfile::TempDir, PathBuf, String) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut all = vec!["export", file, "--out", out.to_str().unwrap()];
    all.extend_from_slice(args);
    let output = flapsynth(&all);
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(stdout.lines().count(), 1, "{stdout:?}");
    (dir, out, stdout)
}

fn layer_names(d: &Drawing) -> Vec<String> {
    d.layers().map(|l| l.name.clone()).collect()
}

/// Each point's position by its label on `joint_labels`, mm.
fn labels(d: &Drawing) -> HashMap<String, (f64, f64)> {
    d.entities()
        .filter(|e| e.common.layer == "joint_labels")
        .filter_map(|e| match &e.specific {
            EntityType::Text(t) => Some((t.value.clone(), (t.location.x, t.location.y))),
            _ => None,
        })
        .collect()
}

type Segment = ((f64, f64), (f64, f64));

fn lines_on(d: &Drawing, layer: &str) -> Vec<Segment> {
    d.entities()
        .filter(|e| e.common.layer == layer)
        .filter_map(|e| match &e.specific {
            EntityType::Line(l) => Some(((l.p1.x, l.p1.y), (l.p2.x, l.p2.y))),
            _ => None,
        })
        .collect()
}

fn circles_on(d: &Drawing, layer: &str) -> Vec<((f64, f64), f64)> {
    d.entities()
        .filter(|e| e.common.layer == layer)
        .filter_map(|e| match &e.specific {
            EntityType::Circle(c) => Some(((c.center.x, c.center.y), c.radius)),
            _ => None,
        })
        .collect()
}

fn same(a: (f64, f64), b: (f64, f64)) -> bool {
    dist(a, b) < TOL_MM
}

/// Every link of `links` is a layer whose lines are exactly its pairs of points, each as
/// long as the file says.
fn assert_links(d: &Drawing, links: &Links) {
    let at = labels(d);
    let layers = layer_names(d);
    for (layer, pairs) in links {
        assert!(layers.contains(layer), "no layer {layer}: {layers:?}");
        let lines = lines_on(d, layer);
        assert_eq!(lines.len(), pairs.len(), "{layer}: lines {lines:?}");
        for (a, b, want) in pairs {
            let (pa, pb) = (at[a.as_str()], at[b.as_str()]);
            let line = lines
                .iter()
                .find(|(p, q)| (same(*p, pa) && same(*q, pb)) || (same(*p, pb) && same(*q, pa)))
                .unwrap_or_else(|| panic!("{layer}: no line {a}-{b}"));
            let got = dist(line.0, line.1);
            assert!(
                (got - want).abs() < TOL_MM,
                "{layer}: {a}-{b} is {got} mm, the file gives {want} mm"
            );
        }
    }
}

fn load_dxf(path: &Path) -> Drawing {
    Drawing::load_file(path).unwrap_or_else(|e| panic!("{path:?}: {e}"))
}

fn notes(d: &Drawing) -> Vec<String> {
    d.entities()
        .filter(|e| e.common.layer == "notes")
        .filter_map(|e| match &e.specific {
            EntityType::Text(t) => Some(t.value.clone()),
            _ => None,
        })
        .collect()
}

/// The exported DXF of `file` matches the file's lengths link by link, is in millimetres,
/// states its pose, and has its own layers and one closed path of `steps` vertices per
/// traced point named in `paths`.
fn check_dxf(file: &str, links: &Links, paths: &[&str]) -> Drawing {
    let name = file.trim_end_matches(".toml");
    let (_dir, out, line) = export(&problem(file), &["--format", "dxf"]);
    assert!(line.starts_with("wrote "), "{line}");
    assert!(line.contains("crank angle 0.0 deg"), "{line}");
    let d = load_dxf(&out.join(format!("{name}.dxf")));
    assert_eq!(
        d.header.default_drawing_units,
        dxf::enums::Units::Millimeters
    );
    assert_links(&d, links);
    let layers = layer_names(&d);
    for own in ["ground_pivots", "joint_labels", "notes"] {
        assert!(layers.contains(&own.to_string()), "{own}: {layers:?}");
    }
    assert!(
        notes(&d)
            .iter()
            .any(|n| n.contains("pose: crank angle 0.0 deg")),
        "{:?}",
        notes(&d)
    );
    let table: toml::Table = toml::from_str(&common::committed(file)).unwrap();
    let steps = table["analysis"]["steps"].as_integer().unwrap() as usize;
    for p in paths {
        let layer = format!("path_{p}");
        assert!(layers.contains(&layer), "{layer}: {layers:?}");
        let polylines: Vec<_> = d
            .entities()
            .filter(|e| e.common.layer == layer)
            .filter_map(|e| match &e.specific {
                EntityType::LwPolyline(l) => Some(l),
                _ => None,
            })
            .collect();
        assert_eq!(polylines.len(), 1, "{layer}");
        assert!(polylines[0].is_closed(), "{layer}");
        assert_eq!(polylines[0].vertices.len(), steps, "{layer}");
        // The path passes through the point where the pose shows it.
        let at = labels(&d)[*p];
        let first = &polylines[0].vertices[0];
        assert!(
            same((first.x, first.y), at),
            "{layer} starts at {first:?}, {p} is at {at:?}"
        );
    }
    d
}

#[test]
fn four_bar_dxf_has_the_files_lengths_pins_and_ground_crosses() {
    let file = "seed003_single_crank.toml";
    let links = four_bar_links(file);
    let d = check_dxf(file, &links, &["T"]);
    // Default pins: 3 mm, so 1.5 mm circles at each link's pivots (T is on the rocker alone).
    let at = labels(&d);
    for (layer, pivots) in [
        ("ground", vec!["O2", "O4"]),
        ("crank", vec!["O2", "A"]),
        ("coupler", vec!["A", "B"]),
        ("rocker", vec!["O4", "B"]),
    ] {
        let circles = circles_on(&d, layer);
        assert_eq!(circles.len(), pivots.len(), "{layer}: {circles:?}");
        for p in pivots {
            assert!(
                circles
                    .iter()
                    .any(|(c, r)| same(*c, at[p]) && (r - 1.5).abs() < 1e-12),
                "{layer}: no 3 mm pin at {p}"
            );
        }
    }
    // A cross of two lines over each ground pivot, centred on it.
    let crosses = lines_on(&d, "ground_pivots");
    assert_eq!(crosses.len(), 4, "{crosses:?}");
    for p in ["O2", "O4"] {
        let centred = crosses
            .iter()
            .filter(|(a, b)| same(((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0), at[p]))
            .count();
        assert_eq!(centred, 2, "{p}");
    }
}

#[test]
fn pin_diameter_is_the_one_asked_for() {
    let (_dir, out, line) = export(
        &problem("seed003_single_crank.toml"),
        &["--format", "dxf", "--pin-mm", "4.5"],
    );
    assert!(line.contains("pin holes 4.5 mm"), "{line}");
    let d = load_dxf(&out.join("seed003_single_crank.dxf"));
    let circles = circles_on(&d, "crank");
    assert_eq!(circles.len(), 2);
    assert!(
        circles.iter().all(|(_, r)| (r - 2.25).abs() < 1e-12),
        "{circles:?}"
    );
}

#[test]
fn fold_wing_dxf_has_the_files_lengths() {
    let file = "seed001_fold_wing.toml";
    check_dxf(file, &fold_wing_links(file), &["H1", "E1", "H2", "E2"]);
}

#[test]
fn bat_wing_dxf_has_the_files_lengths() {
    let file = "seed000_bat_wing.toml";
    check_dxf(file, &bat_wing_links(file), &["T1", "T2", "T3", "P2", "P3"]);
}

/// A CSV file: its header and its rows of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    for r in &rows {
        assert_eq!(r.len(), header.len());
    }
    (header, rows)
}

fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let i = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}: {header:?}"));
    rows.iter().map(|r| r[i]).collect()
}

/// The points CSV of `file`: one row per sample; every link's distances constant over the
/// cycle and equal to the file's; every velocity near the central difference of its
/// positions (the tolerance below).
fn check_points_csv(file: &str, links: &Links) {
    let name = file.trim_end_matches(".toml");
    let (_dir, out, _) = export(&problem(file), &["--format", "csv"]);
    let (header, rows) = read_csv(&out.join(format!("{name}_points.csv")));
    assert_eq!(&header[..3], ["sample", "crank_angle_deg", "time_s"]);
    let table: toml::Table = toml::from_str(&common::committed(file)).unwrap();
    let steps = table["analysis"]["steps"].as_integer().unwrap() as usize;
    assert_eq!(rows.len(), steps);
    let t = column(&header, &rows, "time_s");
    let angle = column(&header, &rows, "crank_angle_deg");
    let frequency_hz = table["analysis"]["frequency_hz"].as_integer().unwrap() as f64;
    let period = 1.0 / frequency_hz;
    for k in 0..steps {
        assert!((angle[k] - 360.0 * k as f64 / steps as f64).abs() < 1e-9);
        assert!((t[k] - period * k as f64 / steps as f64).abs() < 1e-12);
    }
    let xy = |p: &str| {
        let x = column(&header, &rows, &format!("{p}_x_mm"));
        let y = column(&header, &rows, &format!("{p}_y_mm"));
        x.into_iter().zip(y).collect::<Vec<_>>()
    };
    for (layer, pairs) in links {
        for (a, b, want) in pairs {
            let (pa, pb) = (xy(a), xy(b));
            for k in 0..steps {
                let got = dist(pa[k], pb[k]);
                assert!(
                    (got - want).abs() < TOL_MM,
                    "{layer}: {a}-{b} is {got} mm at sample {k}, the file gives {want} mm"
                );
            }
        }
    }
    assert_velocities(&header, &rows, period);
}

/// Every point's velocity in a points CSV near the central difference of its positions over
/// the periodic cycle of `period` seconds.
fn assert_velocities(header: &[String], rows: &[Vec<f64>], period: f64) {
    let steps = rows.len();
    let xy = |p: &str| {
        let x = column(header, rows, &format!("{p}_x_mm"));
        let y = column(header, rows, &format!("{p}_y_mm"));
        x.into_iter().zip(y).collect::<Vec<_>>()
    };
    // Central differences over the periodic cycle: their error is h²/6 |x'''| with h one
    // sample of crank (1 deg at 360 samples, h²/6 = 5.1e-5 per radian), which for these
    // linkages' harmonics comes to at most 1.4e-4 of the point's peak speed at 360 samples
    // and 7.1e-4 at 180. The tolerance, 1e-3 of the peak speed at 360 samples, grows as h².
    let points: Vec<String> = header
        .iter()
        .filter_map(|h| h.strip_suffix("_vx_mm_per_s").map(str::to_string))
        .collect();
    assert!(!points.is_empty(), "no velocities: {header:?}");
    for p in &points {
        let x = xy(p);
        let vx = column(header, rows, &format!("{p}_vx_mm_per_s"));
        let vy = column(header, rows, &format!("{p}_vy_mm_per_s"));
        let peak = vx
            .iter()
            .zip(&vy)
            .map(|(a, b)| a.hypot(*b))
            .fold(0.0, f64::max);
        let tolerance = 1e-3 * (360.0 / steps as f64).powi(2) * peak + 1e-9;
        for k in 0..steps {
            let (prev, next) = ((k + steps - 1) % steps, (k + 1) % steps);
            let dt = 2.0 * period / steps as f64;
            let cd = ((x[next].0 - x[prev].0) / dt, (x[next].1 - x[prev].1) / dt);
            let err = dist(cd, (vx[k], vy[k]));
            assert!(
                err <= tolerance,
                "{p} at sample {k}: velocity ({}, {}) mm/s, central difference {cd:?}, \
                 {err} apart, peak speed {peak}",
                vx[k],
                vy[k]
            );
        }
    }
}

#[test]
fn four_bar_points_csv_is_rigid_and_its_velocities_are_its_positions_rates() {
    let file = "seed003_single_crank.toml";
    check_points_csv(file, &four_bar_links(file));
}

#[test]
fn four_bar_with_loads_points_csv_is_rigid_and_its_velocities_are_its_positions_rates() {
    // Its cycle carries rates for the loads: the points file takes them from there.
    let file = "seed003_min_power.toml";
    check_points_csv(file, &four_bar_links(file));
}

#[test]
fn rocked_arm_points_csv_gives_phase_crank_angle_and_rates() {
    // The sinusoid-driven arm of seed 002: sample k at phase 360 k / steps, the crank (the
    // arm's flap angle, the arm along +x at 0) at offset + amplitude sin(phase).
    let file = "seed002_unfolding.toml";
    let m = mechanism(file);
    let (amplitude, offset) = (
        num(&m, "flap_amplitude_deg", None),
        num(&m, "flap_offset_deg", None),
    );
    let (_dir, out, line) = export(&problem(file), &["--format", "csv,dxf"]);
    assert!(line.contains("DXF pose at cycle phase 0.0 deg"), "{line}");
    let (header, rows) = read_csv(&out.join("seed002_unfolding_points.csv"));
    assert_eq!(
        &header[..4],
        ["sample", "cycle_phase_deg", "crank_angle_deg", "time_s"]
    );
    let steps = rows.len();
    let table: toml::Table = toml::from_str(&common::committed(file)).unwrap();
    assert_eq!(
        steps as i64,
        table["analysis"]["steps"].as_integer().unwrap()
    );
    // The cycle's clock is the arm's flap, the mechanism's flap_frequency_hz (14 Hz), whatever
    // [analysis] says (it gives no frequency here: the default 1 Hz is not the clock).
    let f = num(&m, "flap_frequency_hz", None);
    assert_eq!(f, 14.0);
    let (phase, crank, t) = (
        column(&header, &rows, "cycle_phase_deg"),
        column(&header, &rows, "crank_angle_deg"),
        column(&header, &rows, "time_s"),
    );
    let (tx, ty) = (
        column(&header, &rows, "T_x_mm"),
        column(&header, &rows, "T_y_mm"),
    );
    let reach = num(&m, "wing_length_mm", None);
    for k in 0..steps {
        let p = 360.0 * k as f64 / steps as f64;
        assert!((phase[k] - p).abs() < 1e-9, "{k}");
        let want = offset + amplitude * p.to_radians().sin();
        assert!(
            (crank[k] - want).abs() < 1e-9,
            "{k}: {} against {want}",
            crank[k]
        );
        assert!((t[k] - p / 360.0 / f).abs() < 1e-12, "{k}");
        // The tip at the wing's length along the crank angle.
        assert!((tx[k].hypot(ty[k]) - reach).abs() < TOL_MM, "{k}");
        assert!((ty[k].atan2(tx[k]).to_degrees() - want).abs() < 1e-9, "{k}");
    }
    assert_velocities(&header, &rows, 1.0 / f);
}

#[test]
fn fold_wing_points_csv_is_rigid_and_its_velocities_are_its_positions_rates() {
    let file = "seed001_fold_wing.toml";
    check_points_csv(file, &fold_wing_links(file));
}

#[test]
fn bat_wing_points_csv_is_rigid_and_its_velocities_are_its_positions_rates() {
    let file = "seed000_bat_wing.toml";
    check_points_csv(file, &bat_wing_links(file));
}

/// A figure of `analyze --json`.
fn figure(json: &serde_json::Value, key: &str) -> f64 {
    json[key]
        .as_f64()
        .unwrap_or_else(|| panic!("no figure {key}"))
}

#[test]
fn loads_csv_is_written_with_loads_and_agrees_with_the_loads_figures() {
    let file = problem("seed003_min_power.toml");
    let (_dir, out, line) = export(&file, &["--format", "csv"]);
    let loads = out.join("seed003_min_power_loads.csv");
    assert!(line.contains("seed003_min_power_loads.csv"), "{line}");
    let (header, rows) = read_csv(&loads);
    assert_eq!(&header[..3], ["sample", "crank_angle_deg", "time_s"]);
    let table: toml::Table = toml::from_str(&common::committed("seed003_min_power.toml")).unwrap();
    assert_eq!(
        rows.len() as i64,
        table["analysis"]["steps"].as_integer().unwrap()
    );
    let analyzed = flapsynth(&["analyze", &file, "--json"]);
    assert!(analyzed.status.success());
    let json: serde_json::Value = serde_json::from_slice(&analyzed.stdout).unwrap();
    let mean = |name: &str| {
        let v = column(&header, &rows, name);
        v.iter().sum::<f64>() / v.len() as f64
    };
    for (col, key) in [
        ("lift_N", "mean_lift_N"),
        ("crank_power_W", "mean_crank_power_W"),
    ] {
        let (got, want) = (mean(col), figure(&json, key));
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "mean of {col} {got}, figure {key} {want}"
        );
    }
    // The crank power is the crank torque times the crank speed, 2 pi f.
    let f = table["analysis"]["frequency_hz"]
        .as_float()
        .or_else(|| {
            table["analysis"]["frequency_hz"]
                .as_integer()
                .map(|i| i as f64)
        })
        .unwrap();
    let (torque, power) = (
        column(&header, &rows, "crank_torque_Nm"),
        column(&header, &rows, "crank_power_W"),
    );
    for (t, p) in torque.iter().zip(&power) {
        assert!((t * std::f64::consts::TAU * f - p).abs() <= 1e-9 * p.abs().max(1.0));
    }
}

#[test]
fn no_loads_csv_without_loads() {
    let (_dir, out, line) = export(&problem("seed003_single_crank.toml"), &["--format", "csv"]);
    assert!(out.join("seed003_single_crank_points.csv").is_file());
    assert!(!out.join("seed003_single_crank_loads.csv").exists());
    assert!(!line.contains("loads"), "{line}");
    assert_eq!(fs::read_dir(&out).unwrap().count(), 1);
}

#[test]
fn svg_is_the_reports_pose_drawing() {
    let (_dir, out, _) = export(&problem("seed003_single_crank.toml"), &["--format", "svg"]);
    let svg = fs::read_to_string(out.join("seed003_single_crank.svg")).unwrap();
    assert!(
        svg.starts_with("<svg") || svg.starts_with("<?xml"),
        "{}",
        &svg[..80]
    );
    assert!(svg.contains("seed003_single_crank: nominal design"));
}

#[test]
fn optimum_is_the_design_the_run_reports() {
    let file = problem("seed003_single_crank.toml");
    let dir = tempfile::tempdir().unwrap();
    let reports = dir.path().join("reports");
    let run = flapsynth(&["run", &file, "--out", reports.to_str().unwrap(), "--quiet"]);
    assert!(run.status.success());
    let design: serde_json::Value = serde_json::from_str(
        &fs::read_to_string(reports.join("seed003_single_crank/design.json")).unwrap(),
    )
    .unwrap();
    let length = |k: &str| figure(&design, k);
    let (crank, coupler, rocker, ground, wing) = (
        length("crank_length_mm"),
        length("coupler_length_mm"),
        length("rocker_length_mm"),
        length("ground_length_mm"),
        length("wing_length_mm"),
    );
    // The search moved the design: the nominal 64 mm coupler is not the optimum's.
    assert!((coupler - 64.0).abs() > 1e-3, "{coupler}");
    let links = four_bar_links_of(crank, coupler, rocker, ground, (wing, 0.0));
    let (_d, out, line) = export(&file, &["--design", "optimum", "--format", "dxf"]);
    assert!(line.contains("(optimum;"), "{line}");
    let d = load_dxf(&out.join("seed003_single_crank.dxf"));
    assert_links(&d, &links);
    assert!(notes(&d)
        .iter()
        .any(|n| n.contains("seed003_single_crank: optimum")));
}

// Bad input: exit code 2, one line on standard error, nothing written.

/// A four-bar that cannot be assembled: its 40 mm crank outreaches the rest.
const UNASSEMBLED: &str = r#"name = "cannot_close"

[mechanism]
kind = "four_bar"
crank_mm = 40
coupler_mm = 20
rocker_mm = 20
ground_mm = 50
ground_angle_deg = 90
circuit = "crossed"
"#;

/// The one-line failure of `export ARGS` run in a fresh folder whose `out/` must stay
/// unmade; with the folder, to look in.
fn refused(args: &[&str], setup: impl FnOnce(&Path)) -> (String, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    setup(dir.path());
    let before = listing(dir.path());
    let out = dir.path().join("out");
    let mut all: Vec<String> = vec!["export".into()];
    all.extend(
        args.iter()
            .map(|a| a.replace("{dir}", dir.path().to_str().unwrap())),
    );
    if !args.contains(&"--out") {
        all.extend(["--out".into(), out.to_str().unwrap().to_string()]);
    }
    let all: Vec<&str> = all.iter().map(String::as_str).collect();
    let line = failure_line(&flapsynth(&all), &format!("{args:?}"));
    assert_eq!(listing(dir.path()), before, "{args:?} wrote something");
    (line, dir)
}

/// Every path under `dir` with its contents (files) or nothing (folders).
fn listing(dir: &Path) -> Vec<(PathBuf, Option<Vec<u8>>)> {
    let mut v = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d).unwrap() {
            let p = entry.unwrap().path();
            if p.is_dir() {
                stack.push(p.clone());
                v.push((p, None));
            } else {
                let bytes = fs::read(&p).unwrap();
                v.push((p, Some(bytes)));
            }
        }
    }
    v.sort();
    v
}

#[test]
fn a_design_that_cannot_be_assembled_is_an_error_of_its_mechanism() {
    let (line, dir) = refused(&["{dir}/bad.toml", "--format", "dxf,csv"], |d| {
        fs::write(d.join("bad.toml"), UNASSEMBLED).unwrap()
    });
    let at = line_containing(UNASSEMBLED, "[mechanism]");
    let file = dir.path().join("bad.toml");
    assert!(
        line.contains(&format!("{}:{at}: mechanism: ", file.display())),
        "{line}"
    );
    assert!(line.contains("assembled"), "{line}");
}

#[test]
fn an_unknown_format_is_a_usage_error() {
    let (line, _) = refused(
        &[&problem("seed003_single_crank.toml"), "--format", "stl"],
        |_| {},
    );
    assert!(
        line.contains("'stl'") && line.contains("--format"),
        "{line}"
    );
}

#[test]
fn an_out_that_is_a_file_is_refused_and_left_alone() {
    let (line, _) = refused(
        &[
            &problem("seed003_single_crank.toml"),
            "--format",
            "dxf",
            "--out",
            "{dir}/taken",
        ],
        |d| fs::write(d.join("taken"), "not a folder").unwrap(),
    );
    assert!(
        line.contains("--out") && line.contains("is a file"),
        "{line}"
    );
}

#[test]
fn an_existing_export_is_replaced_only_when_asked() {
    let file = problem("seed003_single_crank.toml");
    let (line, dir) = refused(&[&file, "--format", "csv"], |d| {
        fs::create_dir(d.join("out")).unwrap();
        fs::write(d.join("out/seed003_single_crank_points.csv"), "mine").unwrap();
    });
    assert!(
        line.contains("already exists") && line.contains("--overwrite"),
        "{line}"
    );
    let out = dir.path().join("out");
    let replaced = flapsynth(&[
        "export",
        &file,
        "--format",
        "csv",
        "--out",
        out.to_str().unwrap(),
        "--overwrite",
    ]);
    assert!(replaced.status.success());
    let text = fs::read_to_string(out.join("seed003_single_crank_points.csv")).unwrap();
    assert!(text.starts_with("sample,"));
    assert_eq!(
        fs::read_dir(&out).unwrap().count(),
        1,
        "a staging file was left"
    );
}

#[test]
fn optimum_without_a_search_is_a_usage_error() {
    let (line, _) = refused(
        &[
            &problem("seed001_fold_wing.toml"),
            "--design",
            "optimum",
            "--format",
            "dxf",
        ],
        |_| {},
    );
    assert!(
        line.contains("--design optimum") && line.contains("[optimize]"),
        "{line}"
    );
}

#[test]
fn a_pin_out_of_bounds_is_a_usage_error() {
    for pin in ["0", "-3", "51", "NaN", "three"] {
        let (line, _) = refused(
            &[
                &problem("seed003_single_crank.toml"),
                "--format",
                "dxf",
                "--pin-mm",
                pin,
            ],
            |_| {},
        );
        assert!(line.contains("--pin-mm"), "{pin}: {line}");
    }
}

#[test]
fn no_command_names_export() {
    let line = failure_line(&flapsynth(&[]), "no command");
    assert!(line.contains("beside, export, tolerance or init"), "{line}");
}

#[test]
fn an_unwritable_name_is_an_error_of_the_files_name() {
    // A design that assembles, under a name no file can have.
    let text = edited(
        UNASSEMBLED,
        &[("name = \"cannot_close\"", "name = \"a/b\"")],
    );
    let text = edited(
        &text,
        &[
            ("crank_mm = 40", "crank_mm = 13"),
            ("coupler_mm = 20", "coupler_mm = 64"),
            ("rocker_mm = 20", "rocker_mm = 31"),
            ("ground_mm = 50", "ground_mm = 58"),
        ],
    );
    let (line, dir) = refused(&["{dir}/named.toml", "--format", "dxf"], |d| {
        fs::write(d.join("named.toml"), &text).unwrap()
    });
    let file = dir.path().join("named.toml");
    assert!(
        line.contains(&format!("{}:1: name: ", file.display())),
        "{line}"
    );
}
