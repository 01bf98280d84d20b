//! The folding wing (seed 001): mobility, mirror symmetry of the two sides, loop closure,
//! velocities and accelerations against finite differences, why the fold link must not be
//! anchored to the ground for a figure-eight, the gap the two wings keep across the centreline
//! against dense scans (a crossing design and a ground anchor among them), and the
//! figure-eight synthesis with the two wings kept apart across the centreline, checked at
//! 20000 crank steps.

mod common;

use common::{committed, edited, line_containing, refused};
use flapsynth::analysis::figure_eight::{analyze_path, PathShape};
use flapsynth::analysis::mobility::mobility;
use flapsynth::analysis::{analyze_cycle, Analysis, Figures, Value};
use flapsynth::constraints::Constraint;
use flapsynth::evaluate::evaluate;
use flapsynth::linkage::mechanism::CrankState;
use flapsynth::linkage::{Branch, Mechanism, PointId, Pose, Vec2};
use flapsynth::optimize::Study;
use flapsynth::problem::kinds::{FoldAnchor, FoldWing};
use flapsynth::problem::{AnalysisSettings, Problem};
use proptest::prelude::*;
use std::f64::consts::TAU;
use std::path::Path;

const MM: f64 = 1e-3;

/// The point named `name`.
fn point(m: &Mechanism, name: &str) -> PointId {
    m.id(name).unwrap_or_else(|| panic!("no point {name}"))
}

/// The joints of one side (suffix "1": right, "2": left), in the order O, A, C, D, E, B, F, H.
fn side(m: &Mechanism, suffix: &str) -> Side {
    let p = |j: &str| point(m, &format!("{j}{suffix}"));
    Side {
        o: p("O"),
        a: p("A"),
        c: p("C"),
        d: p("D"),
        e: p("E"),
        b: p("B"),
        f: p("F"),
        h: p("H"),
    }
}

/// One side's joints: crank pivot O, crank pin A, coupler-lever joint C, inner-wing pivot D,
/// elbow E, fold-link anchor B, fold-link end F, wing tip H.
#[derive(Debug, Clone, Copy)]
struct Side {
    o: PointId,
    a: PointId,
    c: PointId,
    d: PointId,
    e: PointId,
    b: PointId,
    f: PointId,
    h: PointId,
}

impl Side {
    fn joints(&self) -> [PointId; 8] {
        [
            self.o, self.a, self.c, self.d, self.e, self.b, self.f, self.h,
        ]
    }
}

/// Both sides: right (driven), then left.
fn sides(m: &Mechanism) -> [Side; 2] {
    [side(m, "1"), side(m, "2")]
}

/// The analysis of `wing` at `steps` crank steps.
fn analysis(wing: &FoldWing, steps: usize) -> Analysis {
    analyze_cycle(&wing.model().unwrap(), steps).unwrap().1
}

/// The SI number of the first figure of `quantity`.
fn si(f: &Figures, quantity: &str) -> f64 {
    f.si(quantity)
        .unwrap_or_else(|| panic!("no figure {quantity}"))
}

/// The name a text figure gives.
fn text_of<'a>(f: &'a Figures, quantity: &str) -> &'a str {
    match &f.get(quantity).map(|f| &f.value) {
        Some(Value::Text(t)) => t,
        other => panic!("{quantity}: {other:?}"),
    }
}

/// The shape of the path traced by the point named `name`.
fn traced<'a>(a: &'a Analysis, name: &str) -> &'a PathShape {
    a.traces
        .iter()
        .find(|t| t.name == name)
        .unwrap_or_else(|| panic!("{name} is not traced"))
        .shape
        .as_ref()
        .unwrap_or_else(|| panic!("{name}'s path has no shape"))
}

fn wing() -> FoldWing {
    FoldWing {
        half_spacing: 15.0 * MM,
        crank: 8.0 * MM,
        coupler: 45.0 * MM,
        lever: 18.0 * MM,
        ground: 45.0 * MM,
        ground_angle: 80f64.to_radians(),
        inner_wing: 195.0 * MM,
        inner_offset: 0.0,
        fold_anchor: FoldAnchor::Coupler {
            along: 55.0 * MM,
            across: 0.0,
        },
        fold_link: 213.0 * MM,
        outer_link: 10.0 * MM,
        outer_wing: 80.0 * MM,
        outer_angle: 105f64.to_radians(),
        coupler_branch: Branch::Left,
        fold_branch: Branch::Left,
        crank_phase: 0.0,
    }
}

/// Every pair of points a rigid link or a dyad keeps at a fixed distance, with that distance.
fn fixed_distances(w: &FoldWing, m: &Mechanism) -> Vec<(usize, usize, f64)> {
    let mut v = Vec::new();
    for s in sides(m) {
        v.push((s.o.0, s.a.0, w.crank));
        v.push((s.a.0, s.c.0, w.coupler));
        v.push((s.d.0, s.c.0, w.lever));
        v.push((s.d.0, s.e.0, w.inner_wing));
        v.push((s.e.0, s.f.0, w.outer_link));
        v.push((s.b.0, s.f.0, w.fold_link));
        v.push((s.e.0, s.h.0, w.outer_wing));
    }
    v
}

#[test]
fn the_two_sided_mechanism_has_one_degree_of_freedom() {
    let model = wing().model().unwrap();
    let m = mobility(&model.mechanism);
    // 11 links (ground + 5 per side), 14 revolute joints, 1 gear mesh: 3 * 10 - 2 * 14 - 1.
    assert_eq!((m.links, m.full_joints, m.half_joints), (11, 14, 1));
    assert_eq!(m.degrees_of_freedom(), 1);
}

#[test]
fn the_wings_mirror_each_other_at_every_crank_angle() {
    let model = wing().model().unwrap();
    let m = &model.mechanism;
    let mut x = vec![Vec2::zeros(); m.point_count()];
    let [r, left] = sides(m);
    let pairs = [
        (r.a, left.a),
        (r.c, left.c),
        (r.e, left.e),
        (r.f, left.f),
        (r.h, left.h),
        (r.b, left.b),
    ];
    for k in 0..720 {
        m.solve_positions(TAU * k as f64 / 720.0, &mut x).unwrap();
        for (p, q) in pairs {
            let mirror = Vec2::new(-x[p.0].x, x[p.0].y);
            assert!(
                (x[q.0] - mirror).norm() < 1e-12,
                "step {k}: {:?} vs {:?}",
                x[q.0],
                mirror
            );
        }
    }
    assert!(si(&analysis(&wing(), 360).figures, "mirror_error") < 1e-12);
}

#[test]
fn a_ground_anchored_fold_link_cannot_trace_a_figure_eight() {
    // With B on the ground, H depends on the inner wing's angle alone: the tip runs back and
    // forth along one arc and the path encloses no area.
    let mut w = wing();
    w.fold_anchor = FoldAnchor::Ground {
        distance: 10.0 * MM,
        angle: 200f64.to_radians(),
    };
    w.fold_link = 195.0 * MM;
    let model = w.model().unwrap();
    let m = &model.mechanism;
    let h1 = point(m, "H1");
    let mut x = vec![Vec2::zeros(); m.point_count()];
    let mut path = Vec::new();
    for k in 0..720 {
        m.solve_positions(TAU * k as f64 / 720.0, &mut x).unwrap();
        path.push(x[h1.0]);
    }
    let shape = analyze_path(&path);
    let size = shape.width.max(shape.height);
    // Only slivers between samples of the two passes: below 1e-6 of the path's size squared
    // (0.1 mm^2 for this 0.3 m path, against lobes of some 300 mm^2 when anchored on the
    // coupler).
    assert!(
        shape.signed_area.abs() < 1e-6 * size * size,
        "encloses {}",
        shape.signed_area
    );
    assert!(!shape.is_figure_eight);
    // Anchored on the coupler (the nominal design), the same wing's tip traces a figure-eight.
    let nominal = analysis(&wing(), 360);
    assert!(traced(&nominal, "H1").is_figure_eight);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Random nearby folding wings keep every link length at every step, and their velocities
    /// and accelerations are the derivatives of their positions.
    #[test]
    fn closure_and_derivatives(
        crank in 5.0f64..10.0,
        coupler in 40.0f64..50.0,
        lever in 15.0f64..22.0,
        along in 40.0f64..60.0,
        outer_link in 8.0f64..15.0,
        angle in 0.0f64..TAU,
    ) {
        let mut w = wing();
        w.crank = crank * MM;
        w.coupler = coupler * MM;
        w.lever = lever * MM;
        w.fold_anchor = FoldAnchor::Coupler { along: along * MM, across: 0.0 };
        w.outer_link = outer_link * MM;
        let model = w.model().unwrap();
        let m = &model.mechanism;
        let distances = fixed_distances(&w, m);
        let mut x = vec![Vec2::zeros(); m.point_count()];
        let mut all_close = true;
        for k in 0..360 {
            if m.solve_positions(TAU * k as f64 / 360.0, &mut x).is_err() {
                all_close = false;
                break;
            }
            for &(p, q, len) in &distances {
                let d = (x[p] - x[q]).norm();
                prop_assert!((d - len).abs() <= 1e-9 * len, "|{p}{q}| = {d}, want {len}");
            }
        }
        prop_assume!(all_close);
        // Central differences: truncation O(h^2) with h = 1e-5 rad (velocity) and 1e-4 rad
        // (acceleration) on lengths of 0.3 m; 1e-7 m/rad and 1e-5 m/rad^2 cover both with room.
        let position = |a: f64| {
            let mut p = vec![Vec2::zeros(); m.point_count()];
            m.solve_positions(a, &mut p).ok().map(|_| p)
        };
        let (h1, h2) = (1e-5, 1e-4);
        let (Some(p0), Some(pp), Some(pm), Some(pp2), Some(pm2)) =
            (position(angle), position(angle + h1), position(angle - h1), position(angle + h2), position(angle - h2))
        else {
            return Ok(());
        };
        let mut pose = Pose::default();
        m.solve(CrankState { angle, speed: 1.0, acceleration: 0.0 }, &mut pose).unwrap();
        for i in 0..m.point_count() {
            let v = (pp[i] - pm[i]) / (2.0 * h1);
            let a = (pp2[i] - 2.0 * p0[i] + pm2[i]) / (h2 * h2);
            prop_assert!((pose.velocity[i] - v).norm() < 1e-7, "velocity of {}", m.name(PointId(i)));
            prop_assert!((pose.acceleration[i] - a).norm() < 1e-5, "acceleration of {}", m.name(PointId(i)));
        }
    }
}

#[test]
fn a_fold_wing_that_cannot_close_names_the_point_and_the_crank_angle() {
    // A 100 mm fold link cannot reach from the coupler to the outer wing, ~200 mm out.
    let text = edited(
        &committed("seed001_fold_wing.toml"),
        &[("fold_link_mm = 213", "fold_link_mm = 100")],
    );
    let refusal = refused(&text);
    assert!(
        refusal.message.contains("point F1") && refusal.message.contains("crank angle"),
        "{}",
        refusal.message
    );
    // Reported on the mechanism's table.
    let line = line_containing(&text, "[mechanism]");
    let at = format!("{}:{line}:", refusal.path);
    assert!(refusal.message.contains(&at), "{}", refusal.message);
}

#[test]
fn a_four_bar_constraint_on_a_fold_wing_is_refused() {
    let text = committed("seed001_fold_wing.toml")
        + "\n[[constraints]]\nkind = \"grashof\"\nclass = \"crank_rocker\"\n";
    // The appended constraint's index: after every one the file already has.
    let index = text.matches("[[constraints]]").count() - 1;
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, &text).unwrap();
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_flapsynth"))
        .args(["analyze", file.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains(&format!("constraints[{index}].kind")) && stderr.contains("does not apply"),
        "{stderr}"
    );
    let line = text
        .lines()
        .position(|l| l.trim() == "kind = \"grashof\"")
        .unwrap()
        + 1;
    assert!(stderr.contains(&format!("bad.toml:{line}:")), "{stderr}");
}

/// The synthesis of `problems/figure_eight_fold.toml` lands on a feasible design, and that
/// design, analysed again at 20000 crank steps instead of the file's 360, still meets every
/// constraint: the margins refined between samples (flap, fold, transmission, side clearance)
/// agree with the 360-step ones to 1e-9 of their unit, the figure-eight margin stays positive,
/// and a plain 20000-sample scan of every right-side joint's x (no refinement) never comes
/// nearer the centreline than half the minimum gap.
#[test]
fn the_figure_eight_synthesis_is_feasible_and_holds_at_20000_steps() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/figure_eight_fold.toml");
    let problem = Problem::load(&path).unwrap();
    let min_gap_mm = problem
        .constraints
        .iter()
        .find_map(|c| match c {
            Constraint::SideClearance { min_gap_mm } => Some(*min_gap_mm),
            _ => None,
        })
        .expect("the problem asks for side clearance");
    let search = Study::run(&problem).unwrap().search.unwrap();
    assert!(search.feasible && search.best.feasible());
    let names: Vec<&str> = search
        .active_constraints()
        .iter()
        .map(|m| m.name.as_str())
        .collect();
    println!(
        "objective {:.6} deg, active {names:?}, gap {:.6} mm",
        search.objective,
        si(search.best.figures(), "side_gap_min") * 1e3
    );
    let dense = AnalysisSettings {
        steps: 20_000,
        ..problem.analysis.clone()
    };
    let fine = evaluate(&search.best.spec, &problem.constraints, &dense).unwrap();
    for (coarse, fine) in search.best.margins.iter().zip(&fine.margins) {
        assert_eq!(coarse.name, fine.name);
        if fine.name == "figure_eight" {
            assert!(fine.margin > 0.0, "figure_eight {}", fine.margin);
        } else {
            assert!(
                (coarse.margin - fine.margin).abs() < 1e-9,
                "{}: {} at 360 steps, {} at 20000",
                fine.name,
                coarse.margin,
                fine.margin
            );
            assert!(fine.margin >= 0.0, "{} {}", fine.name, fine.margin);
        }
    }
    assert!(traced(&fine.analysis, "H1").is_figure_eight);
    let mechanism = &search.best.model.mechanism;
    let s = side(mechanism, "1");
    let mut x = vec![Vec2::zeros(); mechanism.point_count()];
    let mut nearest = f64::INFINITY;
    for k in 0..20_000 {
        mechanism
            .solve_positions(TAU * k as f64 / 20_000.0, &mut x)
            .unwrap();
        for p in s.joints() {
            nearest = nearest.min(x[p.0].x);
        }
    }
    assert!(2e3 * nearest >= min_gap_mm, "gap {} mm", 2e3 * nearest);
}

#[test]
fn side_clearance_on_a_four_bar_is_refused() {
    let text = committed("seed003_single_crank.toml")
        + "\n[[constraints]]\nkind = \"side_clearance\"\nmin_gap_mm = 4\n";
    let err = Problem::parse(&text, "bad.toml").unwrap_err().to_string();
    assert!(err.contains("does not apply"), "{err}");
    let negative = committed("seed001_fold_wing.toml")
        + "\n[[constraints]]\nkind = \"side_clearance\"\nmin_gap_mm = -1\n";
    let err = Problem::parse(&negative, "bad.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("min_gap_mm must be a non-negative number"),
        "{err}"
    );
}

/// A search pressed against the side clearance lands on it exactly. Growing the crank widens
/// the flap; with the inner-wing pivot at 70 deg the crank pin A1 is the joint nearest the
/// centreline, its smallest x is 15 mm - crank in closed form, so a 4 mm gap caps the crank at
/// 13 mm: the search ends there to 1e-9 mm, the margin at +1e-10 mm (never below zero).
#[test]
fn a_search_lands_exactly_on_the_side_clearance() {
    let seed = committed("seed001_fold_wing.toml");
    let mechanism = &seed[..seed.find("[[constraints]]").unwrap()];
    assert!(mechanism.contains("half_spacing_mm = 17"));
    let text = mechanism
        .replace("ground_angle_deg = 80", "ground_angle_deg = 70")
        .replace("half_spacing_mm = 17", "half_spacing_mm = 15")
        + r#"
[[constraints]]
kind = "side_clearance"
min_gap_mm = 4

[optimize]
objective = "maximize_flap_range"
seed = 1

[optimize.optimizer]
kind = "nelder_mead"
starts = 2

[[optimize.variables]]
name = "crank_mm"
min = 4
max = 15
"#;
    let problem = Problem::parse(&text, "landing.toml").unwrap();
    let search = Study::run(&problem).unwrap().search.unwrap();
    assert!(search.feasible);
    let crank = search.variables[0].value;
    assert!((crank - 13.0).abs() < 1e-9, "crank {crank} mm");
    let e = &search.best;
    let a1 = side(&e.model.mechanism, "1").a;
    assert_eq!(
        text_of(e.figures(), "side_gap_point"),
        e.model.mechanism.name(a1)
    );
    let margin = search.best.margins[0].margin;
    assert_eq!(search.best.margins[0].name, "side_clearance");
    assert!((0.0..1e-9).contains(&margin), "margin {margin} mm");
}

/// The folding wing of `problems/seed001_fold_wing.toml`, as the side-gap tests take it.
fn seed_wing() -> FoldWing {
    wing()
}

/// A figure-eight design whose fold anchor B1 lies 19.3 mm across the coupler toward the
/// body: it swings past the centreline, so the two wings cross.
fn crossing_wing() -> FoldWing {
    FoldWing {
        crank: 9.852 * MM,
        coupler: 43.266 * MM,
        lever: 28.805 * MM,
        ground: 51.035 * MM,
        ground_angle: 69.609f64.to_radians(),
        fold_anchor: FoldAnchor::Coupler {
            along: 75.829 * MM,
            across: 19.301 * MM,
        },
        fold_link: 243.226 * MM,
        outer_link: 34.750 * MM,
        outer_angle: 103.451f64.to_radians(),
        ..seed_wing()
    }
}

/// The right wing's smallest x over `steps` equally spaced crank angles, by positions
/// alone: every right-side joint's sampled minimum, polished by golden-section search
/// between its neighbouring samples. (smallest x, joint, crank angle).
fn dense_nearest(m: &Mechanism, steps: usize) -> (f64, PointId, f64) {
    let points = side(m, "1").joints();
    let mut x = vec![Vec2::zeros(); m.point_count()];
    let mut at = |angle: f64, p: PointId| {
        m.solve_positions(angle, &mut x).unwrap();
        x[p.0].x
    };
    let h = TAU / steps as f64;
    let mut best = (f64::INFINITY, points[0], 0.0);
    for p in points {
        let (k, _) =
            (0..steps)
                .map(|k| (k, at(h * k as f64, p)))
                .fold(
                    (0, f64::INFINITY),
                    |b, (k, v)| if v < b.1 { (k, v) } else { b },
                );
        let (mut lo, mut hi) = (h * k as f64 - h, h * k as f64 + h);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..200 {
            let (u, v) = (hi - r * (hi - lo), lo + r * (hi - lo));
            if at(u, p) < at(v, p) {
                hi = v;
            } else {
                lo = u;
            }
        }
        let angle = 0.5 * (lo + hi);
        let value = at(angle, p).min(at(h * k as f64, p));
        if value < best.0 {
            best = (value, p, angle.rem_euclid(TAU));
        }
    }
    best
}

/// The refined gap is twice the dense scan's smallest x (20000 samples, polished) within
/// 1e-9 mm, at the same joint and crank angle, where that joint's v_x vanishes; the
/// constraint's margin is that gap less the minimum asked. The 360 samples alone would be
/// off by more than the tolerance, so the refinement is what meets it.
#[test]
fn side_gap_matches_a_dense_scan() {
    for (wing, expect_crossing) in [(seed_wing(), false), (crossing_wing(), true)] {
        let model = wing.model().unwrap();
        let m = &model.mechanism;
        let (_, a) = analyze_cycle(&model, 360).unwrap();
        let (x, point, angle) = dense_nearest(m, 20_000);
        let f = &a.figures;
        let gap = si(f, "side_gap_min");
        let gap_point = m.id(text_of(f, "side_gap_point")).unwrap();
        let gap_angle = si(f, "side_gap_crank");
        assert_eq!(gap < 0.0, expect_crossing, "gap {gap}");
        assert!(
            (gap - 2.0 * x).abs() * 1e3 < 1e-9,
            "gap {} mm, dense {} mm",
            gap * 1e3,
            2e3 * x
        );
        assert_eq!(m.name(gap_point), m.name(point));
        // The angle of a minimum is determined to about sqrt(eps) by values alone.
        assert!((gap_angle - angle).abs() < 1e-6, "{gap_angle} vs {angle}");
        let mut pose = Pose::default();
        m.solve(CrankState::per_radian(gap_angle), &mut pose)
            .unwrap();
        assert!(pose.velocity[gap_point.0].x.abs() < 1e-12);
        assert!(((2.0 * pose.position[gap_point.0].x) - gap).abs() < 1e-15);
        let coarse = (0..360)
            .map(|k| {
                m.solve(CrankState::per_radian(TAU * k as f64 / 360.0), &mut pose)
                    .unwrap();
                pose.position[gap_point.0].x
            })
            .fold(f64::INFINITY, f64::min);
        assert!((2.0 * coarse - gap) * 1e3 > 1e-9, "{}", 2.0 * coarse - gap);
        let margin = Constraint::SideClearance { min_gap_mm: 4.0 }.margins(f, &a.traces);
        assert_eq!(margin.len(), 1);
        assert_eq!(margin[0].name, "side_clearance");
        assert!((margin[0].margin - (2e3 * x - 4.0)).abs() < 1e-9);
        assert_eq!(margin[0].satisfied, 2e3 * x >= 4.0);
    }
}

/// Over a spread of designs, whichever joint comes nearest (the crank pin A1, the lever
/// joint C1 or the coupler anchor B1 among these), the refined gap is the dense scan's
/// within 1e-9 mm.
#[test]
fn side_gap_matches_dense_scans_across_designs() {
    let mut checked = 0;
    for ground_angle in [55.0f64, 70.0, 85.0] {
        for across in [-6.0, 0.0, 6.0] {
            for crank in [6.0, 8.0, 11.0] {
                let wing = FoldWing {
                    crank: crank * MM,
                    ground_angle: ground_angle.to_radians(),
                    fold_anchor: FoldAnchor::Coupler {
                        along: 55.0 * MM,
                        across: across * MM,
                    },
                    ..seed_wing()
                };
                let model = wing.model().unwrap();
                let Ok((_, a)) = analyze_cycle(&model, 360) else {
                    continue;
                };
                let gap = si(&a.figures, "side_gap_min");
                let (x, _, _) = dense_nearest(&model.mechanism, 20_000);
                assert!(
                    (gap - 2.0 * x).abs() * 1e3 < 1e-9,
                    "{ground_angle} deg, across {across} mm, crank {crank} mm: {} vs {}",
                    gap,
                    2.0 * x
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 12, "only {checked} designs assemble");
}

/// With the fold link anchored to the ground 20 mm inboard of the inner-wing pivot D1, that
/// anchor B1 is the right-side joint nearest the centreline: the gap is
/// 2 (15 + 45 cos 80 deg - 20) mm, at crank angle 0, with no refinement.
#[test]
fn a_ground_pivot_can_set_the_side_gap() {
    let wing = FoldWing {
        fold_anchor: FoldAnchor::Ground {
            distance: 20.0 * MM,
            angle: std::f64::consts::PI,
        },
        ..seed_wing()
    };
    let model = wing.model().unwrap();
    let m = &model.mechanism;
    let (_, a) = analyze_cycle(&model, 360).unwrap();
    let f = &a.figures;
    let expected = 2.0 * (15.0 + 45.0 * 80f64.to_radians().cos() - 20.0) * MM;
    let gap = si(f, "side_gap_min");
    assert!((gap - expected).abs() < 1e-15, "{gap}");
    let b1 = side(m, "1").b;
    assert_eq!(text_of(f, "side_gap_point"), m.name(b1));
    assert_eq!(si(f, "side_gap_crank"), 0.0);
    let (x, point, _) = dense_nearest(m, 20_000);
    assert_eq!(point, b1);
    assert!((2.0 * x - expected).abs() < 1e-15);
}
