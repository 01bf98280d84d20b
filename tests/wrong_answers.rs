//! Wrong answers found by mutating the committed problem files, each pinned by tests that
//! failed before its fix:
//!
//! 1. The path shape of a point that swings back and forth along one curve (a rocker point, a
//!    wing tip whose fold follows the flap alone): chords of its two passes crossed one another
//!    and the path was reported with crossings, slivers of no area as lobes (one with its
//!    centroid far off the path), even as a figure-eight.
//! 2. The summary's verdict on the wing-tip path and the `figure_eight` constraint used two
//!    definitions of a figure-eight (and the margin let a path with two crossings pass).
//! 3. The comparison's verdict called one of two optimisers that tied on everything "best",
//!    with "0 % fewer evaluations".
//!
//! Expected values are closed forms or counts that follow from the geometry, each with its
//! tolerance stated.

mod common;

use common::{committed, edited};
use flapsynth::analysis::figure_eight::{analyze_path, PathShape, Sense, MIN_LOBE_FRACTION};
use flapsynth::constraints::figure_eight_margin;
use flapsynth::linkage::Vec2;
use flapsynth::optimize::compare::{Comparison, OptimizerRuns, RunRecord, Summary};
use flapsynth::optimize::Study;
use flapsynth::problem::{Objective, OptimizerSpec, Problem};
use flapsynth::report::comparison::verdict;
use flapsynth::report::summary::{path_shape, summary};
use std::f64::consts::{PI, SQRT_2, TAU};
use std::time::Duration;

/// `n` samples of the closed curve `f` over one period, the first at parameter `phase`.
fn sample(n: usize, phase: f64, mut f: impl FnMut(f64) -> Vec2) -> Vec<Vec2> {
    (0..n)
        .map(|k| f(phase + TAU * k as f64 / n as f64))
        .collect()
}

/// Uniform numbers in [-1, 1), xorshift from `seed`.
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        2.0 * ((state >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}

/// Each lobe's centroid lies in the path's bounding box (the lobe is a region of the plane
/// the path encloses, so its centroid lies within the path's extent).
fn assert_centroids_in_box(path: &[Vec2], shape: &PathShape, what: &str) {
    let (lo, hi) = path
        .iter()
        .fold((path[0], path[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
    for lobe in &shape.lobes {
        let c = lobe.centroid;
        assert!(
            c.x >= lo.x && c.x <= hi.x && c.y >= lo.y && c.y <= hi.y,
            "{what}: centroid {c:?} of a lobe of {} m^2 outside {lo:?}..{hi:?}",
            lobe.area
        );
    }
}

// ----------------------------------------------------------------------------------------
// 1. Paths that swing back and forth

/// A point on an arm of radius 0.12 m swinging about 10 deg by `swing` deg either way, out
/// and back at different speeds (the crank-angle parametrisation `t + skew sin t`), so the
/// samples of the way back fall between those of the way out; each sample moved along the
/// arm by `noise` times the radius, uniformly at random. The point only ever lies on one arc:
/// the path encloses no area and has no crossing, however its passes interleave.
fn swing(n: usize, swing: f64, skew: f64, noise: f64, seed: u64) -> Vec<Vec2> {
    let mut u = uniform(seed);
    sample(n, 0.3, |t| {
        let s = t + skew * t.sin();
        let angle = (10.0 + swing * s.cos()).to_radians();
        let r = 0.12 * (1.0 + noise * u());
        Vec2::new(r * angle.cos(), r * angle.sin())
    })
}

/// Before: 62 crossings and 63 lobes at 3600 samples with 1e-6 noise on a 10 deg swing, 8 on
/// a 47.5 deg one, 4 crossings and 5 lobes with 1e-7; lobes of 1e-16 m^2 with centroids up to
/// 1.2 m off a 0.12 m arc. Every case must have no crossing and no lobe, so no figure-eight
/// (margin exactly minus the fraction asked).
#[test]
fn an_arc_swung_out_and_back_neither_crosses_nor_encloses() {
    let mut cases = 0;
    for n in [90, 360, 3600, 20000] {
        for noise in [0.0, 1e-12, 1e-9, 1e-7, 1e-6] {
            for (amplitude, skew) in [(10.0, 0.7), (30.0, 0.2), (47.5, 0.5)] {
                for seed in 0..3 {
                    let path = swing(n, amplitude, skew, noise, seed);
                    let shape = analyze_path(&path);
                    let what = format!("n {n}, noise {noise:e}, swing {amplitude}, seed {seed}");
                    assert_centroids_in_box(&path, &shape, &what);
                    assert!(
                        shape.crossings.is_empty(),
                        "{what}: {} crossings",
                        shape.crossings.len()
                    );
                    assert!(
                        shape.lobes.is_empty(),
                        "{what}: lobes {:?} m^2",
                        shape.lobes.iter().map(|l| l.area).collect::<Vec<_>>()
                    );
                    assert!(!shape.is_figure_eight, "{what}");
                    assert_eq!(shape.figure_eight_margin(0.01), -0.01, "{what}");
                    cases += 1;
                }
            }
        }
    }
    assert_eq!(cases, 180);
}

/// A fold wing whose fold link is anchored to the ground: the outer wing then follows the
/// inner wing's angle alone (`tests/fold_wing.rs`), so the tip H1 runs back and forth along
/// one curve and encloses nothing. Before, at 360 steps: one crossing at (240.9, -32.8) mm and
/// "lobes" of 0.028 and 0.031 mm^2 of opposite senses, reported as a figure-eight; two
/// crossings (0.022, 0.009, 0.036 mm^2) with the anchor 18 mm from D and a 203 mm link; at 90
/// steps three.
#[test]
fn a_ground_anchored_fold_wing_tip_retraces_one_curve() {
    let seed = committed("seed001_fold_wing.toml");
    for (link, distance, angle, steps, before) in [
        ("200", "15", "180", "360", 1),
        ("203", "18", "180", "360", 2),
        ("200", "15", "190", "90", 3),
        ("200", "15", "180", "3600", 1),
    ] {
        let text = edited(
            &seed,
            &[
                (
                    "fold_anchor = \"coupler\"",
                    &format!(
                        "fold_anchor = \"ground\"\nanchor_distance_mm = {distance}\n\
                         anchor_angle_deg = {angle}"
                    ),
                ),
                ("fold_link_mm = 213", &format!("fold_link_mm = {link}")),
                ("steps = 360", &format!("steps = {steps}")),
            ],
        );
        let problem = Problem::parse(&text, "ground_anchor.toml").unwrap();
        let study = Study::analyze(&problem).unwrap();
        let e = &study.nominal;
        let what = format!("link {link} mm, anchor {distance} mm at {angle} deg, {steps} steps");
        for trace in &e.analysis.traces {
            let shape = trace.shape.as_ref().unwrap();
            assert_centroids_in_box(&e.motion.path(trace.point), shape, &what);
            assert!(
                shape.crossings.is_empty() && shape.lobes.is_empty(),
                "{what}, {}: {} crossings (before: {before}), lobes {:?} m^2",
                trace.name,
                shape.crossings.len(),
                shape.lobes.iter().map(|l| l.area).collect::<Vec<_>>()
            );
            assert!(!shape.is_figure_eight, "{what}");
        }
        let margin = e.margins.iter().find(|m| m.name == "figure_eight").unwrap();
        assert_eq!(margin.margin, -0.01, "{what}");
    }
}

/// Points that turn about one pivot, traced through other links, finely sampled: the fold
/// wing with its fold link anchored on the coupler exactly at C (so the outer wing is rigid
/// with the inner one, and the tip turns about D) at 50000 steps, and the seed-003 spar tip
/// (a rocker point) 31 mm out at 100000 steps. Before: one crossing each, with a "lobe" of
/// 0 mm^2 (fold wing) or 5e-10 mm^2 (spar).
#[test]
fn finely_sampled_rocker_points_have_no_crossing() {
    let fold = edited(
        &committed("figure_eight_fold.toml"),
        &[
            ("anchor_along_mm = 55", "anchor_along_mm = 45"),
            ("steps = 360", "steps = 50000"),
        ],
    );
    let spar = edited(
        &committed("seed003_linkage.toml"),
        &[
            ("along_mm = 120", "along_mm = 31"),
            ("steps = 360", "steps = 100000"),
        ],
    );
    for (text, point) in [(fold, "H1"), (spar, "T")] {
        let problem = Problem::parse(&text, "rocker.toml").unwrap();
        let study = Study::analyze(&problem).unwrap();
        let e = &study.nominal;
        let trace = e.analysis.traces.iter().find(|t| t.name == point).unwrap();
        let shape = trace.shape.as_ref().unwrap();
        assert!(
            shape.crossings.is_empty() && shape.lobes.is_empty(),
            "{point}: {} crossings, lobes {:?} m^2",
            shape.crossings.len(),
            shape.lobes.iter().map(|l| l.area).collect::<Vec<_>>()
        );
    }
}

/// Bernoulli's lemniscate of half-width `a` squashed across by `squash`.
fn lemniscate(a: f64, squash: f64) -> impl Fn(f64) -> Vec2 {
    move |t| {
        let (s, c) = t.sin_cos();
        let d = 1.0 + s * s;
        Vec2::new(a * c / d, squash * a * s * c / d)
    }
}

/// Thin loops are still found. The lemniscate squashed to 2 % of its height: its strands
/// cross at 2 atan(0.02) = 2.3 deg (past the 0.57 deg at which segments graze), each lobe
/// encloses 0.02 a^2 / 2 (the lemniscate's a^2 / 2, times the squash: an affine map scales
/// every polygon's area alike, so the sampled lobes keep the unsquashed ones' relative
/// error, which is h^2-small: 2e-6 at 3600 samples, 100 times that at 360, checked to 1e-3
/// and 2e-5), and its centroids are at x = +-pi sqrt(2) a / 8, y = 0. An ellipse of aspect
/// 1e-3 sampled 360 times is one lobe of exactly (n / 2) a b sin(2 pi / n), the affine image
/// of a regular n-gon.
#[test]
fn thin_loops_are_still_found() {
    let (a, squash) = (0.05, 0.02);
    for (n, tolerance) in [(360, 1e-3), (3600, 2e-5)] {
        let path = sample(n, 0.37 * TAU / n as f64, lemniscate(a, squash));
        let shape = analyze_path(&path);
        assert_centroids_in_box(&path, &shape, "thin lemniscate");
        assert!(shape.is_figure_eight, "n {n}");
        assert_eq!(shape.crossings.len(), 1);
        assert_eq!(shape.lobes.len(), 2);
        for lobe in &shape.lobes {
            let expected = squash * a * a / 2.0;
            assert!(
                (lobe.area - expected).abs() < tolerance * expected,
                "n {n}: {} against {expected}",
                lobe.area
            );
            assert!((lobe.centroid.x.abs() - PI * SQRT_2 * a / 8.0).abs() < tolerance * a);
            assert!(lobe.centroid.y.abs() < 1e-9 * a);
        }
        assert_ne!(shape.lobes[0].sense, shape.lobes[1].sense);
    }
    let (a, b, n) = (0.05, 5e-5, 360);
    let path = sample(n, 0.0, |t| Vec2::new(a * t.cos(), b * t.sin()));
    let shape = analyze_path(&path);
    assert!(shape.crossings.is_empty());
    assert_eq!(shape.lobes.len(), 1);
    let polygon = n as f64 / 2.0 * a * b * (TAU / n as f64).sin();
    assert!((shape.lobes[0].area - polygon).abs() < 1e-12 * polygon);
    assert_eq!(shape.lobes[0].sense, Sense::CounterClockwise);
    assert!(shape.lobes[0].centroid.norm() < 1e-9 * a);
}

/// A lopsided figure-eight: the lemniscate scaled by g(t) = exp(3 cos t), so one lobe is some
/// e^12 times the other (the smaller 1.5e-5 of the box). For p = g L, p x p' = g^2 (L x L'),
/// and for the lemniscate L x L' = a^2 cos^3 t / (1 + sin^2 t)^2, so each lobe's area is
/// (1/2) integral of g^2 a^2 |cos^3 t| / (1 + sin^2 t)^2 over its half of the turn (the right
/// one, cos t > 0, counter-clockwise): Simpson's rule on 20000 intervals, exact to 1e-12.
/// The sampled lobes are within h^2 of that (checked to 2e-3 at 360 samples, 2e-5 at 3600).
#[test]
fn a_small_second_lobe_is_still_found() {
    let (a, k) = (0.05, 3.0);
    let g = |t: f64| (k * t.cos()).exp();
    let lobe = |from: f64| {
        let m = 20000;
        let step = PI / m as f64;
        let f = |t: f64| {
            let (s, c) = t.sin_cos();
            0.5 * g(t).powi(2) * a * a * (c * c * c).abs() / (1.0 + s * s).powi(2)
        };
        (0..=m)
            .map(|i| {
                let w = if i == 0 || i == m {
                    1.0
                } else if i % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * f(from + step * i as f64)
            })
            .sum::<f64>()
            * step
            / 3.0
    };
    let (right, left) = (lobe(-PI / 2.0), lobe(PI / 2.0));
    for (n, tolerance) in [(360, 2e-3), (3600, 2e-5)] {
        let path = sample(n, 0.37 * TAU / n as f64, |t| lemniscate(a, 1.0)(t) * g(t));
        let shape = analyze_path(&path);
        assert_centroids_in_box(&path, &shape, "lopsided lemniscate");
        assert!(shape.is_figure_eight, "n {n}");
        let mut lobes = shape.lobes.clone();
        lobes.sort_by(|p, q| q.area.total_cmp(&p.area));
        assert_eq!(lobes.len(), 2);
        let bbox = shape.width * shape.height;
        assert!(left / bbox < 2e-5 && left / bbox > 1e-5, "{}", left / bbox);
        for (lobe, expected, sense) in [
            (&lobes[0], right, Sense::CounterClockwise),
            (&lobes[1], left, Sense::Clockwise),
        ] {
            assert!(
                (lobe.area - expected).abs() < tolerance * expected,
                "n {n}: {} against {expected}",
                lobe.area
            );
            assert_eq!(lobe.sense, sense);
        }
    }
}

// ----------------------------------------------------------------------------------------
// 2. One definition of a figure-eight

/// The figure-eight fold wing moved within its search bounds to a design whose wing-tip path
/// crosses itself once, with lobes of 2596.6 and 836.3 mm^2 of opposite senses in a 228.7 x
/// 389.2 mm box: the smaller covers 0.940 % of it, under the 1 % the constraint asks, so its
/// margin is -0.000604. Before, the path was called a figure-eight all the same (the analysis
/// counted any lobe over 1e-6 of the box). The summary's verdict on the first traced path
/// must be the constraint's: not a figure-eight here, a figure-eight at the committed nominal
/// design (margin +0.0107).
#[test]
fn the_summary_and_the_figure_eight_constraint_agree() {
    let nominal = committed("figure_eight_fold.toml");
    let moved = edited(
        &nominal,
        &[
            ("crank_mm = 8", "crank_mm = 7.748090278601021"),
            ("coupler_mm = 45", "coupler_mm = 51.15108136856942"),
            ("lever_mm = 18", "lever_mm = 12.348635543629385"),
            ("ground_mm = 45", "ground_mm = 55.08985916170294"),
            (
                "ground_angle_deg = 80",
                "ground_angle_deg = 72.59941265688282",
            ),
            (
                "anchor_along_mm = 55",
                "anchor_along_mm = 80.45471041847361",
            ),
            (
                "anchor_across_mm = 0",
                "anchor_across_mm = -4.683419663689307",
            ),
            ("fold_link_mm = 213", "fold_link_mm = 198.29348768366089"),
            ("outer_link_mm = 10", "outer_link_mm = 21.591921209043"),
            (
                "outer_angle_deg = 105",
                "outer_angle_deg = 112.92277198854482",
            ),
        ],
    );
    for (text, eight, expected) in [(moved, false, -0.000604), (nominal, true, 0.0107)] {
        let problem = Problem::parse(&text, "figure_eight_fold.toml").unwrap();
        let study = Study::analyze(&problem).unwrap();
        let e = &study.nominal;
        let shape = e.analysis.traces[0].shape.as_ref().unwrap();
        let margin = e.margins.iter().find(|m| m.name == "figure_eight").unwrap();
        // One crossing, two lobes of opposite senses: the margin is the smaller lobe's share
        // of the box less 1 %.
        assert_eq!(shape.crossings.len(), 1);
        assert_ne!(shape.lobes[0].sense, shape.lobes[1].sense);
        let smaller = shape.lobes[0].area.min(shape.lobes[1].area);
        let share = smaller / (shape.width * shape.height);
        assert!((margin.margin - (share - 0.01)).abs() < 1e-12);
        assert!((margin.margin - expected).abs() < 5e-5, "{}", margin.margin);
        assert_eq!(margin.satisfied, eight);
        let text = summary(&study);
        let line = text
            .lines()
            .find(|l| l.trim_start().starts_with("path of H1"))
            .unwrap_or_else(|| panic!("no path line in {text}"));
        if eight {
            assert!(line.contains("a figure-eight: 1 crossing"), "{line}");
            assert!(!line.contains("not a figure-eight"), "{line}");
        } else {
            assert!(line.contains("not a figure-eight"), "{line}");
            assert!(
                line.contains("0.940 %") && line.contains("1.00 %"),
                "{line}"
            );
        }
    }
}

/// The 1:3 Lissajous figure x = s cos t, y = s sin 3t crosses itself twice and has three
/// lobes, 3 sqrt(3) / 8 s^2 at the sides and twice that in the middle, of alternating senses:
/// it encloses 3 sqrt(3) / 4 s^2 in opposite senses (its signed area is zero), 3 sqrt(3) / 16
/// = 0.32 of its 2s x 2s box. Before, the margin was that less twice the fraction, 0.305 for
/// 1 %: satisfied by a path that is no figure-eight. Now no path with other than one crossing
/// satisfies it: minus the fraction for each crossing past the first. The lemniscate's margin
/// is its lobe, a^2 / 2, over its 2a x a / sqrt(2) box, 1 / (2 sqrt 2), less the fraction
/// (to its sampling: areas within 2e-5, the box within a h^2).
#[test]
fn only_one_crossing_makes_a_figure_eight() {
    let s = 0.02;
    let shape = analyze_path(&sample(3600, 0.37 * TAU / 3600.0, |t| {
        Vec2::new(s * t.cos(), s * (3.0 * t).sin())
    }));
    assert_eq!(shape.crossings.len(), 2);
    assert_eq!(shape.lobes.len(), 3);
    let opposite = 3.0 * 3f64.sqrt() / 16.0;
    assert!((shape.opposite_area() / (shape.width * shape.height) - opposite).abs() < 2e-5);
    for fraction in [0.01, MIN_LOBE_FRACTION] {
        assert_eq!(figure_eight_margin(&shape, fraction), -fraction);
        assert_eq!(shape.figure_eight_margin(fraction), -fraction);
    }
    assert!(!shape.is_figure_eight);
    assert!(
        path_shape(&shape, Some(0.01)).starts_with("not a figure-eight: 2 crossings"),
        "{}",
        path_shape(&shape, Some(0.01))
    );

    let a = 0.05;
    let eight = analyze_path(&sample(3600, 0.37 * TAU / 3600.0, lemniscate(a, 1.0)));
    let expected = 1.0 / (2.0 * SQRT_2) - 0.01;
    assert!((figure_eight_margin(&eight, 0.01) - expected).abs() < 2e-5);
    assert!(eight.is_figure_eight);
    assert!(path_shape(&eight, Some(0.01)).starts_with("a figure-eight: 1 crossing"));
    // Asked for more than its smaller lobe covers, it is not one.
    assert!(figure_eight_margin(&eight, 0.4) < 0.0);
    assert!(path_shape(&eight, Some(0.4)).starts_with("not a figure-eight: 1 crossing, but"));
}

// ----------------------------------------------------------------------------------------
// 3. The comparison's verdict

/// The problem of a comparison (its search is not run here).
fn small_problem() -> Problem {
    let text = r#"name = "small"

[mechanism]
kind = "four_bar"
crank_mm = 13
coupler_mm = 64
rocker_mm = 31
ground_mm = 58
ground_angle_deg = 90
circuit = "crossed"

[analysis]
steps = 60

[[constraints]]
kind = "grashof"
class = "crank_rocker"

[optimize]
objective = "maximize_flap_range"
seed = 7

[optimize.optimizer]
kind = "gpso"
particles = 6
iterations = 5

[[optimize.variables]]
name = "coupler_mm"
min = 20
max = 100
"#;
    Problem::parse(text, "small.toml").unwrap()
}

/// An optimiser's runs: one per objective, each feasible or not, each with `evaluations`.
fn runs_of(
    spec: OptimizerSpec,
    label: &str,
    objectives: &[(f64, bool)],
    evaluations: usize,
) -> OptimizerRuns {
    let runs: Vec<RunRecord> = objectives
        .iter()
        .enumerate()
        .map(|(k, &(objective, feasible))| RunRecord {
            optimizer: spec.name(),
            seed: k as u64,
            objective,
            feasible,
            evaluations,
            feasible_progress: if feasible {
                vec![(evaluations, objective)]
            } else {
                Vec::new()
            },
            wall_time: Duration::from_millis(100),
        })
        .collect();
    let mut feasible: Vec<f64> = runs
        .iter()
        .filter(|r| r.feasible)
        .map(|r| r.objective)
        .collect();
    feasible.sort_by(|a, b| b.total_cmp(a));
    let n = feasible.len();
    let median = match n {
        0 => None,
        _ if n % 2 == 1 => Some(feasible[n / 2]),
        _ => Some(0.5 * (feasible[n / 2 - 1] + feasible[n / 2])),
    };
    let summary = Summary {
        runs: runs.len(),
        feasible_runs: n,
        best: feasible.first().copied(),
        median,
        worst: feasible.last().copied(),
        median_run: runs.iter().position(|r| r.feasible),
        mean_evaluations: evaluations as f64,
        mean_wall_time: Duration::from_millis(100),
    };
    OptimizerRuns {
        label: label.to_string(),
        spec,
        runs,
        summary,
    }
}

fn comparison(optimizers: Vec<OptimizerRuns>, seeds: usize) -> Comparison {
    Comparison {
        problem: small_problem(),
        objective: Objective::MaximizeFlapRange,
        seeds: (0..seeds as u64).collect(),
        optimizers,
    }
}

fn swarm() -> OptimizerSpec {
    OptimizerSpec::ParticleSwarm {
        particles: 56,
        iterations: 24,
        starts: 3,
        polish: true,
    }
}

fn gpso() -> OptimizerSpec {
    OptimizerSpec::Gpso {
        particles: 56,
        iterations: 24,
        starts: 3,
        polish: true,
    }
}

fn nelder_mead() -> OptimizerSpec {
    OptimizerSpec::NelderMead {
        starts: 12,
        max_iterations: 300,
    }
}

/// Two optimisers with the same median flap range (to 1e-9 deg, within the 1e-6 deg tie) and
/// the same 4072 evaluations: before, "`particle_swarm` did best ... needed 0 % fewer
/// evaluations (4072 on average, against 4072 for `gpso`)". Neither did better: they tied.
/// With 4080 against 4072 (0.2 % apart, 0 % as printed) they tie too, the counts both given.
#[test]
fn optimisers_equal_in_everything_are_tied() {
    let runs = [(99.5111970, true), (99.5111975, true), (99.5111960, true)];
    let close = [
        (99.5111970, true),
        (99.5111975, true),
        (99.5111960 + 1e-9, true),
    ];
    for (other, counts) in [
        (4072, "the same number of evaluations (4072 on average)"),
        (
            4080,
            "all but the same number of evaluations (4072, 4080 on average, within 0.5 %)",
        ),
    ] {
        let c = comparison(
            vec![
                runs_of(swarm(), "particle_swarm", &runs, 4072),
                runs_of(gpso(), "gpso", &close, other),
            ],
            3,
        );
        let text = verdict(&c);
        assert!(!text.contains("did best"), "{text}");
        assert!(!text.contains(" 0 %"), "{text}");
        assert!(
            text.starts_with("`particle_swarm` and `gpso` tied for best on this problem"),
            "{text}"
        );
        assert!(text.contains(counts), "{text}");
        assert!(text.contains("99.511197 deg over 3 seeds"), "{text}");
    }
}

/// Tied on the median, apart in evaluations: 4072 against 5090 is 100 (1 - 4072 / 5090) =
/// 20 % fewer. With two optimisers level at 4072 and a third at 5090, the two did best
/// together. One seed is "1 seed".
#[test]
fn fewer_evaluations_decide_a_tie_only_when_they_differ() {
    let runs = [(99.5111970, true)];
    let c = comparison(
        vec![
            runs_of(swarm(), "particle_swarm", &runs, 5090),
            runs_of(gpso(), "gpso", &runs, 4072),
        ],
        1,
    );
    let text = verdict(&c);
    assert!(
        text.starts_with("`gpso` did best on this problem: it tied with `particle_swarm`"),
        "{text}"
    );
    assert!(text.contains("over 1 seed,"), "{text}");
    assert!(
        text.contains(
            "needed 20 % fewer evaluations (4072 on average, against 5090 for `particle_swarm`)"
        ),
        "{text}"
    );

    let c = comparison(
        vec![
            runs_of(swarm(), "particle_swarm", &runs, 4072),
            runs_of(gpso(), "gpso", &runs, 4072),
            runs_of(nelder_mead(), "nelder_mead", &runs, 5090),
        ],
        1,
    );
    let text = verdict(&c);
    assert!(
        text.starts_with(
            "`particle_swarm` and `gpso` did best on this problem, with the same number of \
             evaluations (4072 on average): they tied with `nelder_mead`"
        ),
        "{text}"
    );
    assert!(
        text.contains("20 % fewer evaluations (4072 on average, against 5090 for `nelder_mead`)")
    );
}

/// An optimiser compared alone is not "best" of anything; a runner-up with fewer feasible
/// runs but the same median has "the same median", not one "0.000000 deg smaller".
#[test]
fn no_best_among_one_and_no_zero_margin() {
    let c = comparison(
        vec![runs_of(gpso(), "gpso", &[(99.5, true), (99.4, true)], 3000)],
        2,
    );
    let text = verdict(&c);
    assert!(!text.contains("best"), "{text}");
    assert!(
        text.starts_with("`gpso` was the only optimiser compared: median final flap range 99.450000 deg over 2 seeds, 2 of 2 runs feasible."),
        "{text}"
    );

    let c = comparison(
        vec![
            runs_of(gpso(), "gpso", &[(99.5, true), (99.5, true)], 3000),
            runs_of(
                swarm(),
                "particle_swarm",
                &[(99.5, true), (80.0, false)],
                3000,
            ),
        ],
        2,
    );
    let text = verdict(&c);
    assert!(
        text.starts_with("`gpso` did best on this problem"),
        "{text}"
    );
    assert!(
        text.ends_with(
            "The next best, `particle_swarm`, had 1 of 2 runs feasible, and the same median \
             (99.500000 deg)."
        ),
        "{text}"
    );
    assert!(!text.contains("0.000000"), "{text}");
}
