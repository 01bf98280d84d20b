//! The bat wing (seed 000, the Watt six-bar of section 2.1 with Table 1's lengths): mobility,
//! every link length kept over a turn, velocities against finite differences, the span and
//! area figures against a brute-force scan, the wing extended on the downstroke and folded on
//! the upstroke, and the binary on the problem file and on a wing that cannot close.

use flapsynth::analysis::analyze_cycle;
use flapsynth::analysis::mobility::mobility;
use flapsynth::analysis::Figures;
use flapsynth::evaluate::evaluate;
use flapsynth::linkage::{CrankState, Mechanism, PointId, Pose, Vec2};
use flapsynth::model::Model;
use flapsynth::problem::kinds::BatWing;
use flapsynth::problem::{MechanismSpec, Problem};
use std::f64::consts::{PI, TAU};
use std::path::Path;
use std::process::Command;

const FILE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/problems/seed000_bat_wing.toml"
);

fn problem() -> Problem {
    Problem::load(Path::new(FILE)).unwrap()
}

fn wing() -> BatWing {
    match problem().mechanism {
        MechanismSpec::BatWing(spec) => spec.to_bat_wing(),
        other => panic!("not a bat wing: {}", other.kind()),
    }
}

fn model(w: &BatWing) -> Model {
    w.model().unwrap()
}

fn figures() -> Figures {
    let p = problem();
    let e = evaluate(&p.mechanism, &p.constraints, &p.analysis).unwrap();
    e.figures().clone()
}

/// The SI number of the first figure of `quantity`.
fn si(f: &Figures, quantity: &str) -> f64 {
    f.si(quantity)
        .unwrap_or_else(|| panic!("no figure {quantity}"))
}

/// The first figure of `quantity` in the unit it is shown in (mm, mm², deg).
fn shown(f: &Figures, quantity: &str) -> f64 {
    f.shown(quantity)
        .unwrap_or_else(|| panic!("no figure {quantity}"))
}

/// The point named `name`.
fn point(m: &Mechanism, name: &str) -> PointId {
    m.id(name).unwrap_or_else(|| panic!("no point {name}"))
}

/// The wing skeleton (humerus and forearm-hand points), whose largest x is the span.
const SKELETON: [&str; 8] = ["P1", "P5", "P2", "P4", "P3", "T1", "T2", "T3"];

/// The membrane outline, in order (closed: the last point joins the first).
const OUTLINE: [&str; 8] = ["P10", "P1", "P2", "P3", "T1", "T2", "T3", "P11"];

/// The span at `x`: the largest x of any skeleton point.
fn span(m: &Mechanism, x: &[Vec2]) -> f64 {
    SKELETON
        .iter()
        .map(|&n| x[point(m, n).0].x)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The membrane area at `x`: shoelace of P10, P1, P2, P3, T1, T2, T3, P11, written out.
fn membrane_area(m: &Mechanism, x: &[Vec2]) -> f64 {
    let ring = OUTLINE.map(|n| point(m, n));
    let twice: f64 = (0..ring.len())
        .map(|i| {
            let (a, b) = (x[ring[i].0], x[ring[(i + 1) % ring.len()].0]);
            a.x * b.y - b.x * a.y
        })
        .sum();
    0.5 * twice.abs()
}

/// Distance between two points of one rigid frame, at (`along`, `across`) polar offsets
/// `(length, angle)` from the frame's origin.
fn chord(a: (f64, f64), b: (f64, f64)) -> f64 {
    let p = Vec2::new(a.0 * a.1.cos(), a.0 * a.1.sin());
    let q = Vec2::new(b.0 * b.1.cos(), b.0 * b.1.sin());
    (p - q).norm()
}

/// Every pair of points a link or a dyad keeps at a fixed distance, named, with the distance
/// the dimensions give.
fn fixed_distances(w: &BatWing, m: &Mechanism) -> Vec<(String, usize, usize, f64)> {
    let l = Points::of(m);
    let mut v = vec![
        ("crank P0-P7".to_string(), l.p0.0, l.p7.0, w.crank),
        ("Arm2 P7-P5".into(), l.p7.0, l.p5.0, w.arm2),
        (
            "humerus lever P1-P5".into(),
            l.p1.0,
            l.p5.0,
            w.humerus_lever,
        ),
        ("Arm1 P1-P2".into(), l.p1.0, l.p2.0, w.arm1),
        (
            "humerus P5-P2".into(),
            l.p5.0,
            l.p2.0,
            chord((w.humerus_lever, 0.0), (w.arm1, w.humerus_angle)),
        ),
        (
            "forearm lever P2-P4".into(),
            l.p2.0,
            l.p4.0,
            w.forearm_lever,
        ),
        ("Arm4 P6-P4".into(), l.p6.0, l.p4.0, w.arm4),
        ("Arm3 P2-P3".into(), l.p2.0, l.p3.0, w.arm3),
        (
            "forearm P4-P3".into(),
            l.p4.0,
            l.p3.0,
            chord((w.forearm_lever, 0.0), (w.arm3, w.forearm_angle)),
        ),
    ];
    for k in 0..3 {
        v.push((
            format!("Finger{} P3-T{}", k + 1, k + 1),
            l.p3.0,
            l.tips[k].0,
            w.fingers[k],
        ));
    }
    v
}

/// The six-bar's points, by name.
struct Points {
    p0: PointId,
    p1: PointId,
    p2: PointId,
    p3: PointId,
    p4: PointId,
    p5: PointId,
    p6: PointId,
    p7: PointId,
    tips: [PointId; 3],
}

impl Points {
    fn of(m: &Mechanism) -> Points {
        let p = |n: &str| point(m, n);
        Points {
            p0: p("P0"),
            p1: p("P1"),
            p2: p("P2"),
            p3: p("P3"),
            p4: p("P4"),
            p5: p("P5"),
            p6: p("P6"),
            p7: p("P7"),
            tips: [p("T1"), p("T2"), p("T3")],
        }
    }
}

#[test]
fn the_watt_six_bar_has_one_degree_of_freedom() {
    let model = model(&wing());
    let m = mobility(&model.mechanism);
    // Ground, crank, coupler, humerus, radius link, forearm; P0, P7, P5, P1, P2, P6, P4.
    assert_eq!((m.links, m.full_joints, m.half_joints), (6, 7, 0));
    assert_eq!(m.degrees_of_freedom(), 1);
    assert_eq!(figures().si("mobility"), Some(1.0));
}

#[test]
fn every_link_length_is_kept_over_a_turn() {
    let w = wing();
    let model = model(&w);
    let m = &model.mechanism;
    let pairs = fixed_distances(&w, m);
    let check = |x: &[Vec2], at: &str| {
        for (name, i, j, length) in &pairs {
            let d = (x[*i] - x[*j]).norm();
            assert!(
                ((d - length) / length).abs() < 1e-9,
                "{name}: {d} instead of {length} at {at}"
            );
        }
    };
    let mut x = vec![Vec2::zeros(); m.point_count()];
    for k in 0..360 {
        let angle = TAU * k as f64 / 360.0;
        m.solve_positions(angle, &mut x).unwrap();
        check(&x, &format!("crank angle {angle}"));
    }
    let mut steps = 0;
    m.sweep_positions(360, |k, _, x| {
        check(x, &format!("sweep step {k}"));
        steps += 1;
    })
    .unwrap();
    assert_eq!(steps, 360);
}

#[test]
fn velocities_agree_with_central_differences() {
    // Per radian of crank angle: a 1e-5 rad step leaves a truncation error of about
    // h^2 / 6 |x'''| < 1e-10 m and rounding of about 1e-16 m / h = 1e-11 m (the differences
    // seen are below 1e-10 m). The tolerance, 1e-8 m per radian, is a ten-millionth of the
    // tip's largest speed (about 0.12 m per radian).
    let w = wing();
    let model = model(&w);
    let m = &model.mechanism;
    let l = Points::of(m);
    let h = 1e-5;
    let mut pose = Pose::default();
    let (mut plus, mut minus) = (
        vec![Vec2::zeros(); m.point_count()],
        vec![Vec2::zeros(); m.point_count()],
    );
    for k in 0..360 {
        let angle = TAU * k as f64 / 360.0 + 0.1;
        m.solve(CrankState::per_radian(angle), &mut pose).unwrap();
        m.solve_positions(angle + h, &mut plus).unwrap();
        m.solve_positions(angle - h, &mut minus).unwrap();
        for (name, p) in [("P2", l.p2), ("P3", l.p3), ("T1", l.tips[0])] {
            let fd = (plus[p.0] - minus[p.0]) / (2.0 * h);
            let v = pose.velocity[p.0];
            assert!(
                (v - fd).norm() < 1e-8,
                "velocity of {name} at crank angle {angle}: {v:?} vs {fd:?}"
            );
        }
    }
}

#[test]
fn span_and_area_figures_match_a_brute_force_scan() {
    // 3600 samples find each extreme to within half a step: (1/2) |f''| (pi / 3600)^2, under
    // 1e-7 of the value for these smooth signals. The refined figures are at least as extreme
    // as every sample, and within 1e-6 (relative) of the scan.
    let w = wing();
    let model = model(&w);
    let m = &model.mechanism;
    let skeleton = SKELETON.map(|n| point(m, n));
    let ring = OUTLINE.map(|n| point(m, n));
    let f = figures();
    let (mut span_lo, mut span_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut area_lo, mut area_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    m.sweep_positions(3600, |_, _, x| {
        let s = x
            .iter()
            .enumerate()
            .filter(|(i, _)| skeleton.iter().any(|p| p.0 == *i))
            .map(|(_, p)| p.x)
            .fold(f64::NEG_INFINITY, f64::max);
        // Shoelace of P10, P1, P2, P3, T1, T2, T3, P11, written out.
        let twice: f64 = (0..ring.len())
            .map(|i| {
                let (a, b) = (x[ring[i].0], x[ring[(i + 1) % ring.len()].0]);
                a.x * b.y - b.x * a.y
            })
            .sum();
        let a = 0.5 * twice.abs();
        span_lo = span_lo.min(s);
        span_hi = span_hi.max(s);
        area_lo = area_lo.min(a);
        area_hi = area_hi.max(a);
    })
    .unwrap();
    let close = |figure: f64, scan: f64, what: &str| {
        assert!(
            ((figure - scan) / scan).abs() < 1e-6,
            "{what}: figure {figure}, scan {scan}"
        );
    };
    let (span_max_mm, span_min_mm) = (shown(&f, "span_max"), shown(&f, "span_min"));
    let (area_max_mm2, area_min_mm2) = (shown(&f, "area_max"), shown(&f, "area_min"));
    let (span_ratio, area_ratio) = (si(&f, "span_ratio"), si(&f, "area_ratio"));
    close(span_max_mm, span_hi * 1e3, "span max");
    close(span_min_mm, span_lo * 1e3, "span min");
    close(area_max_mm2, area_hi * 1e6, "area max");
    close(area_min_mm2, area_lo * 1e6, "area min");
    close(span_ratio, span_hi / span_lo, "span ratio");
    close(area_ratio, area_hi / area_lo, "area ratio");
    let slack = 1e-9;
    assert!(span_max_mm >= span_hi * 1e3 - slack && span_min_mm <= span_lo * 1e3 + slack);
    assert!(area_max_mm2 >= area_hi * 1e6 - slack && area_min_mm2 <= area_lo * 1e6 + slack);
    // The design's intent: a substantial fold, both loops well away from toggle.
    assert!((1.3..1.8).contains(&span_ratio), "{span_ratio}");
    assert!(area_ratio > 1.2, "{area_ratio}");
    assert!(
        shown(&f, "transmission_angle_min") > 30.0 && shown(&f, "transmission_angle_max") < 150.0
    );
    assert_eq!(f.loops().len(), 2, "{:?}", f.loops());
    assert!(shown(&f, "y_p2_max") - shown(&f, "y_p2_min") > 20.0);
}

#[test]
fn the_wing_is_extended_at_mid_downstroke_and_folded_at_mid_upstroke() {
    let w = wing();
    let model = model(&w);
    let m = &model.mechanism;
    let mut x = vec![Vec2::zeros(); m.point_count()];
    // theta = A sin(2 pi f t) falls through zero at 2 pi f t = pi, rises through it at 0; the
    // crank is at 2 pi f t + crank_phase.
    let crank_angle_at_phase = |flap_phase: f64| flap_phase + w.crank_phase;
    let mut at = |flap_phase: f64| {
        let angle = crank_angle_at_phase(flap_phase);
        m.solve_positions(angle, &mut x).unwrap();
        (span(m, &x), membrane_area(m, &x))
    };
    let (down_span, down_area) = at(PI);
    let (up_span, up_area) = at(0.0);
    assert!(down_span > 1.3 * up_span, "{down_span} vs {up_span}");
    assert!(down_area > 1.3 * up_area, "{down_area} vs {up_area}");
    // The model's flap angle (the prescribed beat) vanishes there.
    let flap = model.outputs.wings[0].flap;
    let mid_down = crank_angle_at_phase(PI);
    m.solve_positions(mid_down, &mut x).unwrap();
    assert!(flap.value(&x, mid_down).unwrap().abs() < 1e-12);
    // The analysis reports the same, at the same crank angles, and its extremes lie within
    // 10 deg of crank angle of the mid-strokes.
    let (_, a) = analyze_cycle(&model, 360).unwrap();
    let a = &a.figures;
    let same_angle =
        |figure: f64, expected: f64| ((figure - expected + PI).rem_euclid(TAU) - PI).abs() < 1e-12;
    assert!(same_angle(si(a, "crank_angle_mid_downstroke"), mid_down));
    assert!(same_angle(
        si(a, "crank_angle_mid_upstroke"),
        crank_angle_at_phase(0.0)
    ));
    assert!((si(a, "span_mid_downstroke") - down_span).abs() < 1e-12);
    assert!((si(a, "span_mid_upstroke") - up_span).abs() < 1e-12);
    let off = |e: f64, mid: f64| ((e - mid + PI).rem_euclid(TAU) - PI).abs().to_degrees();
    let at_of = |q: &str| a.at(q).unwrap_or_else(|| panic!("no crank angle of {q}"));
    assert!(off(at_of("span_max"), si(a, "crank_angle_mid_downstroke")) < 10.0);
    assert!(off(at_of("span_min"), si(a, "crank_angle_mid_upstroke")) < 10.0);
    let f = figures();
    assert!(shown(&f, "span_mid_downstroke") > shown(&f, "span_mid_upstroke"));
    assert!(shown(&f, "area_mid_downstroke") > shown(&f, "area_mid_upstroke"));
}

#[test]
fn analyze_prints_the_span_and_area_ratios() {
    let output = Command::new(env!("CARGO_BIN_EXE_flapsynth"))
        .args(["analyze", FILE, "--json"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0), "{output:?}");
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let f = figures();
    for (key, value) in [
        ("span_ratio", si(&f, "span_ratio")),
        ("area_ratio", si(&f, "area_ratio")),
    ] {
        let printed = json[key].as_f64().unwrap_or_else(|| panic!("no {key}"));
        assert!(
            (printed - value).abs() < 1e-12,
            "{key}: {printed} vs {value}"
        );
    }
    assert_eq!(json["mechanism"]["kind"], "bat_wing");
    assert_eq!(json["mobility"], 1);
}

#[test]
fn a_bat_wing_that_cannot_close_names_the_point_and_the_crank_angle() {
    // A 10 mm radius link cannot reach from its pivot to the forearm, over 100 mm away.
    let text = std::fs::read_to_string(FILE)
        .unwrap()
        .replace("arm4_mm = 132", "arm4_mm = 10");
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, &text).unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_flapsynth"))
        .args(["analyze", file.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(output.stdout.is_empty());
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("point P4") && stderr.contains("crank angle"),
        "{stderr}"
    );
}

#[test]
fn flap_range_objectives_do_not_apply_to_a_bat_wing() {
    let text = std::fs::read_to_string(FILE).unwrap()
        + "\n[optimize]\nobjective = \"maximize_flap_range\"\n\n[optimize.optimizer]\n\
           kind = \"nelder_mead\"\n\n[[optimize.variables]]\nname = \"crank_mm\"\nmin = 10\nmax = 20\n";
    let err = Problem::parse(&text, "bat.toml").unwrap_err();
    assert_eq!(err.field, "optimize.objective", "{err}");
    let ok = text.replace("maximize_flap_range", "minimize_transmission_deviation");
    let p = Problem::parse(&ok, "bat.toml").unwrap();
    let e = evaluate(&p.mechanism, &p.constraints, &p.analysis).unwrap();
    let terms = e.objective_terms(p.optimize.unwrap().objective);
    // Two loops, each departing from 90 deg below and above.
    assert_eq!(terms.len(), 4);
}
