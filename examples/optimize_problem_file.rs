//! Load a problem file, run its design search, print the optimum with its active constraints,
//! and write the full report (Markdown, SVG, JSON) beside it.
//!
//! Run with `cargo run --release --example optimize_problem_file -- problems/target_flap.toml`
//! (the default); the report goes to `target/example-reports/<problem name>/`.

use flapsynth::report::write_report;
use flapsynth::{Problem, Study};
use std::path::{Path, PathBuf};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("problems/target_flap.toml"), PathBuf::from);
    let problem = Problem::load(&path)?;
    let study = Study::run(&problem)?;
    let search = study
        .search
        .as_ref()
        .ok_or("the problem has no [optimize] section")?;

    let verdict = if search.feasible {
        "feasible"
    } else {
        "infeasible"
    };
    println!(
        "{}: {} optimum {:.6} ({verdict}), {} evaluations in {} runs",
        problem.name, search.optimizer, search.objective, search.evaluations, search.runs
    );
    for v in &search.variables {
        println!(
            "  {:<20} {:>10.4}  in [{}, {}]",
            v.name, v.value, v.min, v.max
        );
    }
    for margin in search.active_constraints() {
        println!(
            "  active: {} ({:+.2e} {})",
            margin.name, margin.margin, margin.unit
        );
    }
    let folder = write_report(&study, Path::new("target/example-reports"))?;
    println!("report written to {}", folder.display());
    Ok(())
}
