//! Path synthesis (`[target_path]`): a known four-bar recovered from eight points of its own
//! coupler path, the positional error against hand-computed distances and against the path's
//! own samples, the shape error's invariance to position, size, rotation, start and direction,
//! and the descriptors' symmetry for an ellipse.

use flapsynth::analysis::efd;
use flapsynth::analysis::path_match::{MatchMode, TargetPath};
use flapsynth::evaluate::evaluate_in;
use flapsynth::linkage::Vec2;
use flapsynth::optimize::Study;
use flapsynth::problem::Problem;
use std::f64::consts::TAU;
use std::path::Path;

/// The known four-bar of `problems/fourbar_coupler_path.toml` (mm): crank, coupler, rocker,
/// ground (along +x from the origin), and the coupler point's offsets along A -> B and to its
/// left.
const KNOWN: [f64; 6] = [15.0, 50.0, 45.0, 60.0, 25.0, 20.0];
/// The crank angles (deg) at which the file's targets were sampled.
const ANGLES: [f64; 8] = [0.0, 40.0, 85.0, 130.0, 180.0, 225.0, 270.0, 320.0];

/// The coupler point of the open-circuit four-bar `[a, h, b, g, along, across]` at crank angle
/// `t` (rad), by the two circles about A and O4 (B on the left of A -> O4).
fn coupler_point(d: [f64; 6], t: f64) -> (f64, f64) {
    let [a, h, b, g, along, across] = d;
    let (ax, ay) = (a * t.cos(), a * t.sin());
    let (dx, dy) = (g - ax, -ay);
    let l = dx.hypot(dy);
    let x = (h * h - b * b + l * l) / (2.0 * l);
    let y = (h * h - x * x).sqrt();
    let (ex, ey) = (dx / l, dy / l);
    let (bx, by) = (ax + ex * x - ey * y, ay + ey * x + ex * y);
    let (ux, uy) = ((bx - ax) / h, (by - ay) / h);
    (ax + ux * along - uy * across, ay + uy * along + ux * across)
}

fn load(file: &str) -> Problem {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    Problem::load(&root.join("problems").join(file)).unwrap()
}

/// The file's targets are the known four-bar's coupler points (to the 1e-12 mm they are
/// written to), the search starts at another design, and it recovers every searched dimension
/// to 1e-6 mm. Unique: the ground pivots are fixed (so no Roberts-Chebyshev cognate, which
/// stands on other pivots, qualifies), and eight points give eight equations for five unknowns.
#[test]
fn a_known_four_bar_is_recovered_from_its_own_path() {
    let problem = load("fourbar_coupler_path.toml");
    let target = problem.analysis.target_path.as_ref().unwrap();
    assert_eq!(target.points.len(), ANGLES.len());
    for (q, deg) in target.points.iter().zip(ANGLES) {
        let (x, y) = coupler_point(KNOWN, deg.to_radians());
        assert!((q.x * 1e3 - x).abs() < 1e-9 && (q.y * 1e3 - y).abs() < 1e-9);
    }
    let nominal = problem.mechanism.clone();
    let keys = [
        "crank_mm",
        "coupler_mm",
        "rocker_mm",
        "coupler_point_along_mm",
        "coupler_point_across_mm",
    ];
    let known = [KNOWN[0], KNOWN[1], KNOWN[2], KNOWN[4], KNOWN[5]];
    for (key, value) in keys.iter().zip(known) {
        let start = nominal.parameter(key).unwrap();
        assert!((start - value).abs() > 1.0, "{key} starts at the answer");
    }
    let study = Study::run(&problem).unwrap();
    let search = study.search.unwrap();
    assert!(search.feasible);
    for (key, value) in keys.iter().zip(known) {
        let found = search.best.spec.parameter(key).unwrap();
        assert!(
            (found - value).abs() < 1e-6,
            "{key}: {found} mm, known {value} mm"
        );
    }
    // The ground is not searched and stays as written.
    assert_eq!(search.best.spec.parameter("ground_mm"), Some(KNOWN[3]));
    let m = search.best.analysis.target.as_ref().unwrap();
    assert!(m.rms() < 1e-9, "{} m", m.rms());
    // The matched crank angles are the sampled ones (the crank angle is from O2 -> O4, +x).
    for (a, deg) in m.angles.iter().zip(ANGLES) {
        let d = (a.to_degrees() - deg + 180.0).rem_euclid(360.0) - 180.0;
        assert!(d.abs() < 1e-6, "{} deg, sampled {deg}", a.to_degrees());
    }
    assert_eq!(m.turns, Some(1));
}

/// A problem of the four-bar of `KNOWN` (its ground 60 mm along +x) with `target`.
fn four_bar_problem(along: f64, across: f64, target: &str) -> Problem {
    let [a, h, b, g, ..] = KNOWN;
    let text = format!(
        "name = \"p\"\n\n[mechanism]\nkind = \"four_bar\"\ncrank_mm = {a}\ncoupler_mm = {h}\n\
         rocker_mm = {b}\nground_mm = {g}\ncircuit = \"open\"\nspar_offset_deg = 180\n\
         coupler_points = [{{ name = \"P\", along_mm = {along}, across_mm = {across} }}]\n\n\
         [analysis]\nsteps = 90\n\n[target_path]\n{target}\n"
    );
    Problem::parse(&text, "p.toml").unwrap()
}

/// A coupler point at A itself runs on the crank circle, radius 15 mm about the origin: a
/// target at distance r from the origin is |r - 15| mm from the path, passed at the crank
/// angle of its own direction. The polygon of 90 samples alone would be off by up to
/// 15 (1 - cos 2 deg) = 9 um; the refinement is not.
#[test]
fn distances_to_a_circle_are_the_hand_computed_ones() {
    let targets = [
        (30.0, 40.0),
        (3.0, 4.0),
        (-9.0, 12.0),
        (0.0, -20.0),
        (10.3, -1.7),
    ];
    let points: Vec<String> = targets.iter().map(|(x, y)| format!("[{x}, {y}]")).collect();
    let problem = four_bar_problem(
        0.0,
        0.0,
        &format!("match = \"position\"\npoints = [{}]", points.join(", ")),
    );
    let e = evaluate_in(&problem.mechanism, &problem).unwrap();
    let m = e.analysis.target.as_ref().unwrap();
    for (k, &(x, y)) in targets.iter().enumerate() {
        let r = f64::hypot(x, y);
        let want = (r - 15.0).abs();
        assert!(
            (m.errors[k] * 1e3 - want).abs() < 1e-10,
            "target {k}: {} mm, by hand {want} mm",
            m.errors[k] * 1e3
        );
        let angle = f64::atan2(y, x).rem_euclid(TAU);
        let d = (m.angles[k] - angle + 0.5 * TAU).rem_euclid(TAU) - 0.5 * TAU;
        assert!(
            d.abs() < 1e-9,
            "target {k}: {} rad, by hand {angle}",
            m.angles[k]
        );
    }
    let rms = (targets
        .iter()
        .map(|&(x, y)| (f64::hypot(x, y) - 15.0).powi(2))
        .sum::<f64>()
        / targets.len() as f64)
        .sqrt();
    let figure = e.figures().shown("path_error_rms").unwrap();
    assert!((figure - rms).abs() < 1e-10, "{figure} vs {rms}");
}

/// Targets that are points of the path itself (the known four-bar's coupler points at crank
/// angles between the samples, from the closed form) are at distance 0 from it, to rounding;
/// their order given backwards makes the matched crank angles go round seven times, and an
/// ordered `path_error` constraint then fails on its `path_order` margin alone.
#[test]
fn points_of_the_path_are_on_it() {
    let angles: Vec<f64> = (0..8).map(|k| 7.3 + 45.0 * k as f64).collect();
    let points: Vec<String> = angles
        .iter()
        .map(|deg| {
            let (x, y) = coupler_point(KNOWN, deg.to_radians());
            format!("[{x:.15}, {y:.15}]")
        })
        .collect();
    let forward = four_bar_problem(
        KNOWN[4],
        KNOWN[5],
        &format!(
            "match = \"position\"\nordered = true\npoints = [{}]",
            points.join(", ")
        ),
    );
    let e = evaluate_in(&forward.mechanism, &forward).unwrap();
    let m = e.analysis.target.as_ref().unwrap();
    assert!(m.max().0 < 1e-14, "{} m", m.max().0);
    assert_eq!(m.turns, Some(1));
    let backward: Vec<String> = points.iter().rev().cloned().collect();
    let text = format!(
        "match = \"position\"\nordered = true\npoints = [{}]\n\n[[constraints]]\nkind = \"path_error\"\nmax_mm = 0.001",
        backward.join(", ")
    );
    let reversed = four_bar_problem(KNOWN[4], KNOWN[5], &text);
    let e = evaluate_in(&reversed.mechanism, &reversed).unwrap();
    assert_eq!(e.analysis.target.as_ref().unwrap().turns, Some(7));
    let margin = |name: &str| e.margins.iter().find(|m| m.name == name).unwrap().margin;
    assert!(margin("path_error") > 0.0);
    assert_eq!(margin("path_order"), -6.0);
}

/// A closed curve with no symmetry, sampled at `n` points.
fn blob(n: usize) -> Vec<Vec2> {
    (0..n)
        .map(|k| {
            let t = TAU * k as f64 / n as f64;
            Vec2::new(
                3.0 * t.cos() + 0.4 * (2.0 * t).sin() + 0.1 * (3.0 * t).cos(),
                1.5 * t.sin() + 0.3 * (2.0 * t).cos(),
            )
        })
        .collect()
}

/// The shape error of a polygon moved, turned, scaled and started at another vertex is zero to
/// rounding; travelled backwards, it is zero too for an unordered target and not for an
/// ordered one; another shape is far from it.
#[test]
fn shape_error_is_invariant_to_a_similarity_and_the_start() {
    let shape = blob(120);
    let unordered = TargetPath::new(
        None,
        shape.clone(),
        false,
        MatchMode::Shape { harmonics: 10 },
    )
    .unwrap();
    let ordered = TargetPath::new(
        None,
        shape.clone(),
        true,
        MatchMode::Shape { harmonics: 10 },
    )
    .unwrap();
    let (s, c) = 2.1f64.sin_cos();
    let mut moved: Vec<Vec2> = shape
        .iter()
        .map(|p| {
            Vec2::new(
                40.0 + 0.02 * (c * p.x - s * p.y),
                -7.0 + 0.02 * (s * p.x + c * p.y),
            )
        })
        .collect();
    moved.rotate_left(37);
    let e = unordered.shape_error(&moved);
    assert!(e < 1e-12, "{e}");
    assert!(ordered.shape_error(&moved) < 1e-12);
    moved.reverse();
    assert!(unordered.shape_error(&moved) < 1e-12);
    assert!(
        ordered.shape_error(&moved) > 1e-2,
        "{}",
        ordered.shape_error(&moved)
    );
    let other: Vec<Vec2> = shape.iter().map(|p| Vec2::new(p.x, 2.0 * p.y)).collect();
    assert!(unordered.shape_error(&other) > 1e-2);
}

/// An ellipse sampled at an even count of equal parameter steps from the end of its a axis is
/// symmetric about both axes: x(T - t) = x(t) and y(T - t) = -y(t) make every b_n and c_n zero,
/// and x(t + T/2) = -x(t), y(t + T/2) = -y(t) every even harmonic. A circle's (b = a) first
/// harmonic is the regular polygon's circle, radius a (K sin(pi/K) / pi)^2.
#[test]
fn an_ellipse_has_the_harmonics_its_symmetry_allows() {
    let text = "match = \"shape\"\nharmonics = 9\nellipse = { centre_mm = [0, 0], semi_axes_mm = [30, 12], samples = 96 }";
    let problem = four_bar_problem(KNOWN[4], KNOWN[5], text);
    let target = problem.analysis.target_path.as_ref().unwrap();
    assert_eq!(target.points.len(), 96);
    let (d, _) = efd::descriptors(&target.points, 9).unwrap();
    for (k, [a, b, c, e]) in d.iter().copied().enumerate() {
        let n = k + 1;
        assert!(
            b.abs() < 1e-14 && c.abs() < 1e-14,
            "harmonic {n}: b {b}, c {c}"
        );
        if n % 2 == 0 {
            assert!(
                a.abs() < 1e-14 && e.abs() < 1e-14,
                "harmonic {n}: a {a}, d {e}"
            );
        }
    }
    let k = 96.0;
    let circle: Vec<Vec2> = (0..96)
        .map(|i| {
            let t = TAU * i as f64 / k;
            Vec2::new(0.03 * t.cos(), 0.03 * t.sin())
        })
        .collect();
    let (d, _) = efd::descriptors(&circle, 3).unwrap();
    let radius = 0.03 * (k * (std::f64::consts::PI / k).sin() / std::f64::consts::PI).powi(2);
    assert!((d[0][0] - radius).abs() < 1e-15 && (d[0][3] - radius).abs() < 1e-15);
    assert!(d[1].iter().chain(&d[2]).all(|v| v.abs() < 1e-15));
}

/// The committed figure-eight problem's fold wing follows the lemniscate's shape better than
/// its starting design, and the Procrustes check agrees with the descriptors' verdict.
#[test]
fn the_fold_wing_tip_takes_the_figure_eight() {
    let problem = load("figure_eight_path.toml");
    let study = Study::run(&problem).unwrap();
    let search = study.search.unwrap();
    let best = search.best.analysis.target.as_ref().unwrap();
    let nominal = study.nominal.analysis.target.as_ref().unwrap();
    assert!(best.shape_error.unwrap() < nominal.shape_error.unwrap());
    assert!(
        best.rms() < nominal.rms(),
        "{} vs {}",
        best.rms(),
        nominal.rms()
    );
}
