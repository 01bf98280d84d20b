//! `--threads`: a search's `design.json` is the same, byte for byte but for its wall time, on
//! 1, 2 and 3 threads, for every parallel driver (multi-start Nelder-Mead, argmin's particle
//! swarm, the hybrid swarm, the grid, NSGA-II with its refined front), and on one thread it is
//! the committed report's, which the serial search wrote; a comparison's runs are the same
//! on any pool; and a thread count outside 1..=1024 is a usage error.

mod common;

use common::{committed, edited, failure_line, without_wall_time};
use flapsynth::optimize::compare::{compare, RunRecord};
use flapsynth::problem::OptimizerSpec;
use flapsynth::Problem;
use std::fs;
use std::path::Path;
use std::process::Command;

/// The thread counts every search is run with.
const THREADS: [&str; 3] = ["1", "2", "3"];

/// `run` of the problem `text` (named `name` inside) on each of [`THREADS`], each into a
/// folder of its own; their `design.json`s with the wall time blanked, in that order.
fn designs_on_each_count(text: &str, name: &str) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("problem.toml");
    fs::write(&file, text).unwrap();
    THREADS
        .iter()
        .map(|threads| {
            let out = dir.path().join(format!("out{threads}"));
            let ran = Command::new(env!("CARGO_BIN_EXE_flapsynth"))
                .args([
                    "run",
                    file.to_str().unwrap(),
                    "--quiet",
                    "--threads",
                    threads,
                ])
                .arg("--out")
                .arg(&out)
                .output()
                .expect("the flapsynth binary runs");
            let stderr = String::from_utf8_lossy(&ran.stderr);
            assert!(
                matches!(ran.status.code(), Some(0) | Some(3)),
                "{name} on {threads} threads: {stderr}"
            );
            let design = out.join(name).join("design.json");
            let text = fs::read_to_string(&design).unwrap_or_else(|e| panic!("{design:?}: {e}"));
            assert!(text.contains("\"wall_time_s\""), "{name}: no wall_time_s");
            without_wall_time(&text)
        })
        .collect()
}

/// Every design of `designs` is the first, line for line (the first ten differing lines are
/// shown).
fn assert_all_same(designs: &[String], what: &str) {
    for (threads, design) in THREADS.iter().zip(designs).skip(1) {
        let differing: Vec<String> = designs[0]
            .lines()
            .zip(design.lines())
            .enumerate()
            .filter(|(_, (a, b))| a != b)
            .take(10)
            .map(|(i, (a, b))| format!("  line {}: {a:?} vs {b:?}", i + 1))
            .collect();
        assert!(
            differing.is_empty() && designs[0].lines().count() == design.lines().count(),
            "{what}: 1 thread and {threads} threads differ:\n{}",
            differing.join("\n")
        );
    }
}

/// The committed report's `design.json` of `name`, wall time blanked.
fn committed_design(name: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("reports")
        .join(name)
        .join("design.json");
    without_wall_time(&fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}")))
}

/// Multi-start Nelder-Mead (16 starts, run in parallel and merged in start order, each
/// ending in the SQP whose probes are evaluated together): the same on every count, and on
/// one thread the committed report's.
#[test]
fn nelder_mead_starts_give_the_committed_design_on_any_count() {
    let name = "seed003_single_crank";
    let designs = designs_on_each_count(&committed(&format!("{name}.toml")), name);
    assert_all_same(&designs, name);
    assert!(
        designs[0] == committed_design(name),
        "{name}: one thread does not give the committed design.json"
    );
}

/// `seed003_dual_crank` with its swarm cut to two starts of 8 particles over 10 iterations
/// (each start polished), run with `kind` as its optimiser.
fn small_dual_crank(kind: &str) -> String {
    edited(
        &committed("seed003_dual_crank.toml"),
        &[
            ("kind = \"particle_swarm\"", &format!("kind = \"{kind}\"")),
            ("particles = 40", "particles = 8"),
            ("iterations = 120", "iterations = 10"),
        ],
    )
}

/// argmin's particle swarm: each iteration's particles evaluated together.
#[test]
fn a_particle_swarm_is_the_same_on_any_count() {
    let designs = designs_on_each_count(&small_dual_crank("particle_swarm"), "seed003_dual_crank");
    assert_all_same(&designs, "particle_swarm");
}

/// The hybrid swarm: each iteration's particles evaluated together.
#[test]
fn the_hybrid_swarm_is_the_same_on_any_count() {
    let designs = designs_on_each_count(&small_dual_crank("gpso"), "seed003_dual_crank");
    assert_all_same(&designs, "gpso");
}

/// The grid (5 x 5 points over the two lengths, then the polish): its points in batches.
#[test]
fn a_grid_is_the_same_on_any_count() {
    let text = edited(
        &committed("seed003_dual_crank.toml"),
        &[
            ("kind = \"particle_swarm\"", "kind = \"grid\""),
            ("particles = 40\n", "points_per_variable = 5\n"),
            ("iterations = 120\n", ""),
            ("starts = 2\n", ""),
        ],
    );
    let designs = designs_on_each_count(&text, "seed003_dual_crank");
    assert_all_same(&designs, "grid");
}

/// NSGA-II (a population of 12 over 6 generations, 4 front designs refined): each
/// generation evaluated together, the front designs refined apart and merged in order.
#[test]
fn a_pareto_search_is_the_same_on_any_count() {
    let text = edited(
        &committed("seed003_lift_vs_power.toml"),
        &[
            ("population = 40", "population = 12"),
            ("generations = 60", "generations = 6"),
            ("front_points = 9", "front_points = 4"),
        ],
    );
    let designs = designs_on_each_count(&text, "seed003_lift_vs_power");
    assert_all_same(&designs, "nsga2");
}

/// A comparison's runs (in parallel, each parallel inside) on a pool of one thread and on
/// one of three: the same records in the same order, but for their wall times.
#[test]
fn a_comparison_is_the_same_on_any_pool() {
    let text = small_dual_crank("particle_swarm");
    let problem = Problem::parse(&text, "seed003_dual_crank.toml").unwrap();
    let optimizers = [
        OptimizerSpec::ParticleSwarm {
            particles: 6,
            iterations: 5,
            starts: 1,
            polish: true,
        },
        OptimizerSpec::Gpso {
            particles: 6,
            iterations: 5,
            starts: 1,
            polish: false,
        },
        OptimizerSpec::NelderMead {
            starts: 3,
            max_iterations: 40,
        },
    ];
    let runs_on = |threads: usize| -> Vec<RunRecord> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let comparison = pool
            .install(|| compare(&problem, &optimizers, &[3, 4]))
            .unwrap();
        comparison
            .optimizers
            .into_iter()
            .flat_map(|o| o.runs)
            .map(|r| RunRecord {
                wall_time: std::time::Duration::ZERO,
                ..r
            })
            .collect()
    };
    let one = runs_on(1);
    assert_eq!(one.len(), 6);
    let seeds: Vec<u64> = one.iter().map(|r| r.seed).collect();
    assert_eq!(seeds, vec![3, 4, 3, 4, 3, 4]);
    assert_eq!(one, runs_on(3));
}

/// `--threads` outside 1..=1024, or not a number, is one usage line naming it, exit 2,
/// nothing written.
#[test]
fn a_bad_thread_count_is_a_usage_error() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("p.toml");
    fs::write(&file, committed("seed003_single_crank.toml")).unwrap();
    let out = dir.path().join("out");
    for bad in ["0", "1025", "-1", "two", ""] {
        for command in ["run", "analyze"] {
            let mut args = vec![command, file.to_str().unwrap()];
            if command == "run" {
                args.extend(["--out", out.to_str().unwrap()]);
            }
            args.extend(["--threads", bad]);
            let ran = common::flapsynth(&args);
            let line = failure_line(&ran, &format!("{command} --threads {bad:?}"));
            assert!(
                line.contains("--threads"),
                "{command} --threads {bad:?}: {line}"
            );
            assert!(!out.exists(), "{command} --threads {bad:?} wrote {out:?}");
        }
    }
    // The bounds themselves are accepted.
    for good in ["1", "1024"] {
        let ran = common::flapsynth(&["analyze", file.to_str().unwrap(), "--threads", good]);
        assert!(
            ran.status.success(),
            "--threads {good}: {}",
            String::from_utf8_lossy(&ran.stderr)
        );
    }
}
