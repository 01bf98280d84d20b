//! Optimisers compared on one problem: the comparison is reproducible, every run's
//! convergence curve is consistent with its result, no run beats the closed-form optimum of
//! the dual-crank problem, and `flapsynth compare` writes its folder or fails in one line.

mod common;

use common::flapsynth;
use flapsynth::optimize::compare::{better, compare, Comparison};
use flapsynth::problem::{Objective, OptimizerSpec, Problem};
use std::path::Path;
use tempfile::TempDir;

fn swarm(gpso: bool, particles: usize, iterations: u64, polish: bool) -> OptimizerSpec {
    if gpso {
        OptimizerSpec::Gpso {
            particles,
            iterations,
            starts: 1,
            polish,
        }
    } else {
        OptimizerSpec::ParticleSwarm {
            particles,
            iterations,
            starts: 1,
            polish,
        }
    }
}

/// The single-crank problem of seed 003 sampled coarsely: a small problem to search often.
fn small_problem() -> Problem {
    let mut problem = Problem::load(Path::new("problems/seed003_single_crank.toml")).unwrap();
    problem.analysis.steps = 90;
    problem
}

/// One run's numbers, floating-point values by their bits: optimiser, seed, objective,
/// feasible, evaluations, progress.
type RunNumbers = (String, u64, u64, bool, usize, Vec<(usize, u64)>);

/// Every number of a comparison but the wall times, in the order of its runs.
fn numbers(c: &Comparison) -> Vec<RunNumbers> {
    c.optimizers
        .iter()
        .flat_map(|o| {
            o.runs.iter().map(|r| {
                (
                    o.label.clone(),
                    r.seed,
                    r.objective.to_bits(),
                    r.feasible,
                    r.evaluations,
                    r.feasible_progress
                        .iter()
                        .map(|&(e, v)| (e, v.to_bits()))
                        .collect(),
                )
            })
        })
        .collect()
}

/// Each run's best feasible objective only improves, strictly, in the objective's sense, at
/// increasing evaluation counts within the run's total; a run has a curve exactly when it is
/// feasible, and the curve ends at its final objective (the landing moves the best design
/// onto its active constraints by less than 1e-6).
fn check_progress(c: &Comparison) {
    for o in &c.optimizers {
        for r in &o.runs {
            let p = &r.feasible_progress;
            assert_eq!(!p.is_empty(), r.feasible, "{} seed {}", o.label, r.seed);
            for w in p.windows(2) {
                assert!(w[0].0 < w[1].0, "{} seed {}: {w:?}", o.label, r.seed);
                assert!(
                    better(c.objective, w[1].1, w[0].1),
                    "{} seed {}: {w:?} is not an improvement",
                    o.label,
                    r.seed
                );
            }
            if let Some(&(at, last)) = p.last() {
                assert!(at <= r.evaluations);
                assert!(
                    (last - r.objective).abs() < 1e-6,
                    "{} seed {}: curve ends at {last}, final objective {}",
                    o.label,
                    r.seed,
                    r.objective
                );
            }
        }
    }
}

/// Two optimisers over two seeds, twice: the same numbers both times. The summary of two
/// feasible runs is their better, mean and worse final objective.
#[test]
fn comparison_is_reproducible() {
    let problem = small_problem();
    let optimizers = [swarm(false, 10, 12, false), swarm(true, 10, 12, false)];
    let first = compare(&problem, &optimizers, &[3, 4]).unwrap();
    let second = compare(&problem, &optimizers, &[3, 4]).unwrap();
    assert_eq!(numbers(&first), numbers(&second));
    assert_eq!(first.seeds, [3, 4]);
    assert_eq!(first.objective, Objective::MaximizeFlapRange);
    for o in &first.optimizers {
        let s = &o.summary;
        assert_eq!(s.runs, 2);
        if s.feasible_runs == 2 {
            let (a, b) = (o.runs[0].objective, o.runs[1].objective);
            assert_eq!(s.best, Some(a.max(b)));
            assert_eq!(s.worst, Some(a.min(b)));
            assert!((s.median.unwrap() - 0.5 * (a + b)).abs() < 1e-12);
        }
        let mean = (o.runs[0].evaluations + o.runs[1].evaluations) as f64 / 2.0;
        assert_eq!(s.mean_evaluations, mean);
    }
    check_progress(&first);
    // The two seeds are two different searches.
    let swarm_runs = &first.optimizers[0].runs;
    assert_ne!(
        swarm_runs[0].feasible_progress,
        swarm_runs[1].feasible_progress
    );
}

/// The dual-crank optimum, in closed form: with the ground at its 150 mm bound and both
/// transmission-angle limits active, (g - a)^2 = h^2 + b^2 - 2 h b cos 40 deg and
/// (g + a)^2 = h^2 + b^2 + 2 h b cos 40 deg give h^2 + b^2 = g^2 + a^2 and
/// h b = g a / cos 40 deg; the flap range is the rocker's swing between the two limit
/// positions (crank and coupler collinear). The exhaustive search of tests/optimum.rs
/// converges on this vertex (99.511191 deg at ground 149.99995 mm, its bisection stopping
/// short of the bound).
fn dual_crank_optimum() -> f64 {
    let (a, g) = (15.0_f64, 150.0_f64);
    let product = g * a / 40f64.to_radians().cos();
    let squares = g * g + a * a;
    let (sum, difference) = (
        (squares + 2.0 * product).sqrt(),
        (squares - 2.0 * product).sqrt(),
    );
    let (h, b) = (0.5 * (sum + difference), 0.5 * (sum - difference));
    let rocker = |d: f64| {
        ((g * g + b * b - d * d) / (2.0 * g * b))
            .acos()
            .to_degrees()
    };
    rocker(h + a) - rocker(h - a)
}

/// Short searches of the dual-crank problem by all three optimisers: no feasible run reports
/// a flap range above the closed-form optimum (+1e-6 deg), and the curves hold as above.
#[test]
fn no_run_beats_the_dual_crank_optimum() {
    let optimum = dual_crank_optimum();
    assert!((optimum - 99.511191).abs() < 1e-5, "{optimum}");
    let problem = Problem::load(Path::new("problems/seed003_dual_crank.toml")).unwrap();
    let optimizers = [
        swarm(false, 12, 15, true),
        swarm(true, 12, 15, true),
        OptimizerSpec::NelderMead {
            starts: 2,
            max_iterations: 60,
        },
    ];
    let c = compare(&problem, &optimizers, &[11, 12]).unwrap();
    check_progress(&c);
    let mut feasible = 0;
    for o in &c.optimizers {
        for r in o.runs.iter().filter(|r| r.feasible) {
            feasible += 1;
            println!("{} seed {}: {:.9} deg", o.label, r.seed, r.objective);
            assert!(
                r.objective <= optimum + 1e-6,
                "{} seed {}: {} deg beats the optimum {optimum} deg",
                o.label,
                r.seed,
                r.objective
            );
            for &(_, v) in &r.feasible_progress {
                assert!(v <= optimum + 1e-6, "{v}");
            }
        }
    }
    // The bound is only a check if runs get there: every run is feasible, and the best one
    // comes within 0.05 deg of the optimum.
    assert_eq!(feasible, 6);
    let best = c
        .optimizers
        .iter()
        .filter_map(|o| o.summary.best)
        .fold(f64::MIN, f64::max);
    assert!(optimum - best < 0.05, "best {best} deg");
}

const SMALL: &str = r#"name = "small"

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

[[constraints]]
kind = "transmission_angle"
min_deg = 40
max_deg = 140

[optimize]
objective = "maximize_flap_range"
seed = 7

[optimize.optimizer]
kind = "gpso"
particles = 6
iterations = 5
polish = false

[[optimize.variables]]
name = "coupler_mm"
min = 20
max = 100

[[optimize.variables]]
name = "rocker_mm"
min = 20
max = 100
"#;

/// `flapsynth compare` writes `<name>_optimizers/` with both files and nothing else under
/// `--out`; a file without a search, or no seeds, is one `error:` line and exit code 2 with
/// nothing written.
#[test]
fn command_line() {
    let dir = TempDir::new().unwrap();
    let file = dir.path().join("small.toml");
    std::fs::write(&file, SMALL).unwrap();
    let out = dir.path().join("out");
    let (file_arg, out_arg) = (file.to_str().unwrap(), out.to_str().unwrap());

    let ok = flapsynth(&["compare", file_arg, "--seeds", "2", "--out", out_arg]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let stdout = String::from_utf8_lossy(&ok.stdout);
    assert!(stdout.starts_with("wrote "), "{stdout}");
    assert!(stdout.contains("over 2 seed(s), 6 runs"), "{stdout}");
    let mut entries: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    entries.sort();
    assert_eq!(entries, ["small_optimizers"]);
    let folder = out.join("small_optimizers");
    let md = std::fs::read_to_string(folder.join("comparison.md")).unwrap();
    // The file's swarm settings carry over to both swarms; seeds from the file's seed.
    assert_eq!(md.matches("6 particles x 5 iterations").count(), 2, "{md}");
    assert!(md.contains("seeds 7 to 8"), "{md}");
    let svg = std::fs::read_to_string(folder.join("comparison.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));

    let no_search = dir.path().join("no_search.toml");
    let text = SMALL.split("[optimize]").next().unwrap();
    std::fs::write(&no_search, text).unwrap();
    let fresh = dir.path().join("fresh");
    for args in [
        vec!["compare", no_search.to_str().unwrap()],
        vec!["compare", file_arg, "--seeds", "0"],
    ] {
        let mut args = args;
        args.extend(["--out", fresh.to_str().unwrap()]);
        let failed = flapsynth(&args);
        assert_eq!(failed.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8_lossy(&failed.stderr);
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.starts_with("error: "), "{stderr}");
        assert!(!fresh.exists());
    }
}
