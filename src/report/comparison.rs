//! The report of an optimiser comparison ([`crate::optimize::compare`]): `comparison.svg`,
//! every run's best feasible objective against evaluations coloured by optimiser (each
//! optimiser's median run bold), over the whole search and close to the final values; and
//! `comparison.md`, the problem, each optimiser's budget, the summary table, every run and a
//! verdict derived from the numbers. Written like a design report: into a hidden sibling
//! folder, renamed into place once complete.

use super::curves::{bounds, padded, Run};
use super::markdown::{cell, num, plain};
use super::plot::{
    self, font, group, key_below, key_height_px, mesh, title_line, titled, upx, with_key_band,
    Swatch, LOOP_COLOURS,
};
use super::{File, ReportError};
use crate::optimize::compare::{Comparison, OptimizerRuns, RunRecord, REACHED, TIE};
use crate::problem::{Objective, OptimizerSpec};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Decimal places of objective values in tables and sentences.
const DECIMALS: usize = 6;

/// What an objective measures: (noun, unit, "better" comparative, "worse" comparative).
fn quantity(
    objective: Objective,
    problem: &crate::problem::Problem,
) -> (&'static str, &'static str, &'static str, &'static str) {
    let noun = match objective {
        Objective::MaximizeFlapRange => "flap range",
        Objective::MinimizeTransmissionDeviation => {
            "largest departure of the transmission angle from 90 deg"
        }
        Objective::MinimizeMeanPositivePower => "cycle-mean positive crank power",
        Objective::MinimizePeakTorque => "peak crank torque",
        Objective::MaximizeMeanLift => "cycle-mean lift",
        Objective::MinimizeElectricalPower => "cycle-mean electrical power",
        Objective::MaximizeEndurance => "endurance",
        Objective::MaximizeLiftPerPower => "lift per input power",
        Objective::MinimizeFlapAmplitude => "flap amplitude",
        Objective::MinimizeWristSpring => "wrist spring",
        Objective::MinimizePathError => "target path error",
    };
    let (more, less) = if objective.maximizes() {
        ("larger", "smaller")
    } else {
        ("smaller", "larger")
    };
    (noun, problem.objective_unit(objective), more, less)
}

/// The folder a comparison of the problem `name` is written to: `<name>_optimizers`.
pub fn folder_name(c: &Comparison) -> String {
    folder_name_of(&c.problem.name)
}

/// The comparison folder's name for the problem `name`: `<name>_optimizers`.
pub fn folder_name_of(name: &str) -> String {
    format!("{name}_optimizers")
}

/// Every file of the comparison, rendered: `comparison.svg`, `comparison.md` and the page
/// of both, `report.html`.
pub fn render(c: &Comparison) -> Result<Vec<File>, ReportError> {
    let mut files = vec![
        ("comparison.svg", svg(c)?),
        ("comparison.md", super::sources::with_sources(markdown(c))),
    ];
    files.push(super::html::file(&files, "comparison.md"));
    Ok(files)
}

/// Write the comparison to `out_root/<name>_optimizers/` ([`folder_name`]), replacing any
/// earlier one whole; returns that folder.
pub fn write(c: &Comparison, out_root: &Path) -> Result<PathBuf, ReportError> {
    let name = folder_name(c);
    if let Some(why) = super::folder::name_problem(&name) {
        return Err(ReportError::Name { name, why });
    }
    let files = render(c)?;
    super::folder::write_folder(out_root, &name, &files)
}

/// The lines printed after a comparison: the folder written, each optimiser's median final
/// objective and the verdict.
pub fn summary_line(c: &Comparison, folder: &Path) -> String {
    let (noun, unit, _, _) = quantity(c.objective, &c.problem);
    let medians: Vec<String> = c
        .optimizers
        .iter()
        .map(|o| {
            format!(
                "{} {}",
                o.label,
                o.summary
                    .median
                    .map_or("(no feasible run)".to_string(), |m| num(m, DECIMALS))
            )
        })
        .collect();
    let runs: usize = c.optimizers.iter().map(|o| o.runs.len()).sum();
    let seconds: f64 = c
        .optimizers
        .iter()
        .flat_map(|o| &o.runs)
        .map(|r| r.wall_time.as_secs_f64())
        .sum();
    format!(
        "wrote {}: median {noun} ({unit}) {} over {} seed(s), {runs} runs in {} s\n{}",
        folder.display(),
        medians.join(", "),
        c.seeds.len(),
        num(seconds, 1),
        verdict(c).replace('`', "")
    )
}

// ----------------------------------------------------------------------------------------
// Markdown

/// `comparison.md`.
pub fn markdown(c: &Comparison) -> String {
    let mut out = String::new();
    let _ = write_markdown(&mut out, c);
    out
}

fn write_markdown(out: &mut String, c: &Comparison) -> std::fmt::Result {
    let p = &c.problem;
    let (noun, unit, _, _) = quantity(c.objective, &c.problem);
    writeln!(out, "# Optimiser comparison: {}\n", p.name)?;
    writeln!(out, "## Problem\n")?;
    let description = p.description.split_whitespace().collect::<Vec<_>>();
    let mut paragraph = description.join(" ");
    if !paragraph.is_empty() && !paragraph.ends_with('.') {
        paragraph.push('.');
    }
    if let Some(spec) = &p.optimize {
        let variables: Vec<String> = spec
            .variables
            .iter()
            .map(|v| format!("`{}` {} to {}", v.name, plain(v.min), plain(v.max)))
            .collect();
        write!(
            paragraph,
            " The objective is to {}, over {} design variable{} ({}), under {} constraint{}.",
            c.objective.describe(),
            variables.len(),
            if variables.len() == 1 { "" } else { "s" },
            variables.join(", "),
            p.constraints.len(),
            if p.constraints.len() == 1 { "" } else { "s" },
        )?;
    }
    if let Some(path) = &p.path {
        write!(paragraph, " Problem file: `{}`.", path.display())?;
    }
    writeln!(out, "{}\n", paragraph.trim())?;
    writeln!(
        out,
        "Each optimiser searched the problem once per seed ({}), each run a whole search as \
         `flapsynth run` makes it: the optimiser, its polish where it has one, and the landing \
         of the best design on its active constraints. The final objective of a run is that \
         of the design it reports.\n",
        seed_list(&c.seeds)
    )?;

    writeln!(out, "## Budget\n")?;
    writeln!(out, "| optimiser | settings |")?;
    writeln!(out, "| --- | --- |")?;
    for o in &c.optimizers {
        writeln!(out, "| `{}` | {} |", cell(&o.label), cell(&budget(&o.spec)))?;
    }
    writeln!(out)?;

    writeln!(out, "## Summary\n")?;
    writeln!(
        out,
        "Final {noun} ({unit}) over the feasible runs, best first in the objective's sense; \
         evaluations and wall time are means over all runs.\n"
    )?;
    writeln!(
        out,
        "| optimiser | feasible runs | best | median | worst | mean evaluations | mean wall time (s) |"
    )?;
    writeln!(out, "| --- | ---: | ---: | ---: | ---: | ---: | ---: |")?;
    let value = |v: Option<f64>| v.map_or("n/a".to_string(), |v| num(v, DECIMALS));
    for i in c.ranking() {
        let o = &c.optimizers[i];
        let s = &o.summary;
        writeln!(
            out,
            "| `{}` | {} of {} | {} | {} | {} | {} | {} |",
            cell(&o.label),
            s.feasible_runs,
            s.runs,
            value(s.best),
            value(s.median),
            value(s.worst),
            num(s.mean_evaluations, 0),
            num(s.mean_wall_time.as_secs_f64(), 3),
        )?;
    }
    writeln!(out)?;
    writeln!(out, "{}\n", verdict(c))?;

    writeln!(out, "## Runs\n")?;
    writeln!(
        out,
        "\"Reached\" is the evaluation at which the run's best feasible {noun} first came \
         within {} {unit} of its final value.\n",
        plain(REACHED)
    )?;
    writeln!(
        out,
        "| optimiser | seed | final {noun} ({unit}) | feasible | evaluations | first feasible at | reached at | wall time (s) |"
    )?;
    writeln!(
        out,
        "| --- | ---: | ---: | --- | ---: | ---: | ---: | ---: |"
    )?;
    for o in &c.optimizers {
        for (k, r) in o.runs.iter().enumerate() {
            let median = if o.summary.median_run == Some(k) {
                " (median run)"
            } else {
                ""
            };
            let at = |e: Option<usize>| e.map_or("n/a".to_string(), |e| e.to_string());
            writeln!(
                out,
                "| `{}` | {}{median} | {} | {} | {} | {} | {} | {} |",
                cell(&o.label),
                r.seed,
                num(r.objective, DECIMALS),
                if r.feasible { "yes" } else { "**no**" },
                r.evaluations,
                at(r.feasible_progress.first().map(|p| p.0)),
                at(r.reached(REACHED)),
                num(r.wall_time.as_secs_f64(), 3),
            )?;
        }
    }
    writeln!(out)?;
    writeln!(out, "## Convergence\n")?;
    writeln!(
        out,
        "![Best feasible {noun} against evaluations, every run](comparison.svg)"
    )
}

/// The seeds as a range when consecutive, else listed.
fn seed_list(seeds: &[u64]) -> String {
    let consecutive = seeds.windows(2).all(|w| w[1] == w[0].wrapping_add(1));
    match seeds {
        [only] => format!("seed {only}"),
        [first, .., last] if consecutive => {
            format!("seeds {first} to {last}, {} runs each", seeds.len())
        }
        _ => format!(
            "seeds {}",
            seeds
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// An optimiser's settings in words.
fn budget(spec: &OptimizerSpec) -> String {
    let polished = |polish: bool| {
        if polish {
            ", the best particle of each start polished (Nelder-Mead, then SQP)"
        } else {
            ", not polished"
        }
    };
    let starts = |n: usize| if n == 1 { "start" } else { "starts" };
    match *spec {
        OptimizerSpec::Grid {
            points_per_variable,
            polish,
        } => format!(
            "{points_per_variable} points per variable{}",
            if polish {
                ", the best point polished (Nelder-Mead, then SQP)"
            } else {
                ", not polished"
            }
        ),
        OptimizerSpec::NelderMead {
            starts: n,
            max_iterations,
        } => format!(
            "{n} {} (the nominal design{}), at most {max_iterations} iterations per simplex, \
             each start refined by SQP",
            starts(n),
            if n > 1 {
                format!(" and {} seeded random points", n - 1)
            } else {
                String::new()
            }
        ),
        OptimizerSpec::Sqp { starts: n } => format!(
            "SQP from {n} {} (the nominal design{}), each refined to its local optimum",
            starts(n),
            if n > 1 {
                format!(" and {} seeded random points", n - 1)
            } else {
                String::new()
            }
        ),
        OptimizerSpec::ParticleSwarm {
            particles,
            iterations,
            starts: n,
            polish,
        } => format!(
            "argmin's particle swarm: {particles} particles x {iterations} iterations, {n} {}{}",
            starts(n),
            polished(polish)
        ),
        OptimizerSpec::Gpso {
            particles,
            iterations,
            starts: n,
            polish,
        } => format!(
            "hybrid GA / particle swarm: {particles} particles x {iterations} iterations, {n} {}{}",
            starts(n),
            polished(polish)
        ),
        OptimizerSpec::Nsga2 {
            population,
            generations,
            front_points,
            polish,
        } => format!(
            "NSGA-II: {population} designs x {generations} generations, {front_points} front \
             designs reported{}",
            if polish {
                ", each refined by an epsilon-constraint SQP step"
            } else {
                ", not refined"
            }
        ),
    }
}

/// Which optimiser did best and by how much, in one or two sentences. An optimiser compared
/// alone is not called best; optimisers tied on the median final objective are told apart by
/// their mean evaluations only where those differ by at least 0.5 % (a percentage that rounds
/// to a whole one): otherwise they are tied, and the sentence says so.
pub fn verdict(c: &Comparison) -> String {
    let (noun, unit, more, less) = quantity(c.objective, &c.problem);
    let Some(v) = c.verdict() else {
        return "No optimiser found a feasible design on this problem.".to_string();
    };
    let o = |i: usize| &c.optimizers[i];
    let median = |i: usize| o(i).summary.median.unwrap_or(f64::NAN);
    let evaluations = |i: usize| o(i).summary.mean_evaluations;
    let winner = o(v.winner);
    let seeds = c.seeds.len();
    let over = format!("over {seeds} seed{}", if seeds == 1 { "" } else { "s" });
    let fewest = evaluations(v.winner);
    // How many per cent fewer evaluations the winner needed than optimiser `i`, as printed.
    let fewer = |i: usize| num(100.0 * (1.0 - fewest / evaluations(i).max(1.0)), 0);
    let mut s = if c.optimizers.len() == 1 {
        format!(
            "`{}` was the only optimiser compared: median final {noun} {} {unit} {over}, {} of \
             {} runs feasible.",
            winner.label,
            num(median(v.winner), DECIMALS),
            winner.summary.feasible_runs,
            winner.summary.runs,
        )
    } else if v.tied.len() == 1 {
        format!(
            "`{}` did best on this problem: median final {noun} {} {unit} {over}, {} of {} runs \
             feasible.",
            winner.label,
            num(median(v.winner), DECIMALS),
            winner.summary.feasible_runs,
            winner.summary.runs,
        )
    } else {
        let on_the_median = format!(
            "the median final {noun} ({} {unit} {over}, within {:e} {unit} of each other)",
            num(median(v.winner), DECIMALS),
            TIE
        );
        // The tied optimisers as fast as the winner (to the printed per cent), and the rest.
        let (level, slower): (Vec<usize>, Vec<usize>) =
            v.tied.iter().partition(|&&i| fewer(i) == "0");
        let counts = |group: &[usize]| {
            let mut counts: Vec<String> = group.iter().map(|&i| num(evaluations(i), 0)).collect();
            counts.dedup();
            counts
        };
        let same = |group: &[usize]| match counts(group).as_slice() {
            [one] => format!("the same number of evaluations ({one} on average)"),
            several => format!(
                "all but the same number of evaluations ({} on average, within 0.5 %)",
                several.join(", ")
            ),
        };
        if slower.is_empty() {
            format!(
                "{} tied for best on this problem: {on_the_median}, and {}.",
                names(&v.tied, c),
                same(&level)
            )
        } else {
            let against: Vec<String> = slower
                .iter()
                .map(|&i| format!("{} for `{}`", num(evaluations(i), 0), o(i).label))
                .collect();
            let who = if level.len() == 1 {
                format!("`{}` did best on this problem: it", winner.label)
            } else {
                format!(
                    "{} did best on this problem, with {}: they",
                    names(&level, c),
                    same(&level)
                )
            };
            format!(
                "{who} tied with {} on {on_the_median} and needed {} % fewer evaluations ({} on \
                 average, against {}).",
                names(&slower, c),
                fewer(slower[0]),
                num(fewest, 0),
                against.join(", "),
            )
        }
    };
    if let Some(r) = v.runner_up {
        let runner = o(r);
        let _ = match (v.median_margin, runner.summary.median) {
            (Some(margin), Some(m))
                if runner.summary.feasible_runs == winner.summary.feasible_runs =>
            {
                write!(
                    s,
                    " The next best, `{}`, has a median of {} {unit}, {} {unit} {less}.",
                    runner.label,
                    num(m, DECIMALS),
                    num(margin, DECIMALS),
                )
            }
            (Some(margin), Some(m)) if margin.abs() <= TIE => write!(
                s,
                " The next best, `{}`, had {} of {} runs feasible, and the same median ({} \
                 {unit}).",
                runner.label,
                runner.summary.feasible_runs,
                runner.summary.runs,
                num(m, DECIMALS)
            ),
            (Some(margin), Some(m)) => write!(
                s,
                " The next best, `{}`, had {} of {} runs feasible, and a median {} {unit} {} ({} \
                 {unit}).",
                runner.label,
                runner.summary.feasible_runs,
                runner.summary.runs,
                num(margin.abs(), DECIMALS),
                if margin >= 0.0 { less } else { more },
                num(m, DECIMALS)
            ),
            _ => write!(
                s,
                " The next best, `{}`, found no feasible design.",
                runner.label
            ),
        };
    }
    s
}

/// "`a` and `b`", "`a`, `b` and `c`".
fn names(indices: &[usize], c: &Comparison) -> String {
    let labels: Vec<String> = indices
        .iter()
        .map(|&i| format!("`{}`", c.optimizers[i].label))
        .collect();
    match labels.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        Some((last, _)) => last.clone(),
        None => String::new(),
    }
}

// ----------------------------------------------------------------------------------------
// Plot

/// A run's best feasible objective as a step line from its first feasible design to its last
/// evaluation.
pub fn steps(r: &RunRecord) -> Run {
    let mut run: Run = Vec::with_capacity(2 * r.feasible_progress.len() + 1);
    for &(e, v) in r.feasible_progress.iter().filter(|p| p.1.is_finite()) {
        if let Some(&(_, previous)) = run.last() {
            run.push((e as f64, previous));
        }
        run.push((e as f64, v));
    }
    if let Some(&(e, v)) = run.last() {
        run.push(((r.evaluations as f64).max(e), v));
    }
    run
}

/// `comparison.svg`: every run over the whole search (above) and close to the final values
/// (below).
pub fn svg(c: &Comparison) -> Result<String, ReportError> {
    let (noun, unit, _, _) = quantity(c.objective, &c.problem);
    let lines: Vec<(usize, &OptimizerRuns, Vec<Run>)> = c
        .optimizers
        .iter()
        .enumerate()
        .map(|(k, o)| (k, o, o.runs.iter().map(steps).collect()))
        .collect();
    let end = lines
        .iter()
        .flat_map(|(_, _, runs)| runs.iter().flatten().map(|p| p.0))
        .chain(
            c.optimizers
                .iter()
                .flat_map(|o| o.runs.iter().map(|r| r.evaluations as f64)),
        )
        .fold(1.0, f64::max);
    let x = (0.0, end * 1.02);
    let all = padded(
        bounds(
            lines
                .iter()
                .flat_map(|(_, _, runs)| runs.iter().flatten().map(|p| p.1)),
        ),
        0.06,
    );
    let finals = bounds(
        c.optimizers
            .iter()
            .flat_map(|o| o.runs.iter())
            .filter(|r| r.feasible && r.objective.is_finite())
            .map(|r| r.objective),
    );
    let close = finals.map(|(lo, hi)| {
        let spread = (hi - lo).max(1e-3 * hi.abs().max(lo.abs()).max(1.0));
        // More room on the side the runs come from.
        if c.objective.maximizes() {
            (lo - 0.6 * spread, hi + 0.15 * spread)
        } else {
            (lo - 0.15 * spread, hi + 0.6 * spread)
        }
    });
    let y_label = format!("best feasible {noun} ({unit})");
    let title = format!("{}: optimisers compared", c.problem.name);
    let subtitle = format!(
        "best feasible objective against evaluations; thin: one run per seed ({} seeds), bold: \
         each optimiser's median run",
        c.seeds.len()
    );
    let key: Vec<(String, Swatch)> = lines
        .iter()
        .map(|(k, o, runs)| {
            let colour = LOOP_COLOURS[k % LOOP_COLOURS.len()];
            let median = o.summary.median_run.and_then(|i| runs.get(i));
            if median.is_some_and(|r| !r.is_empty()) {
                (o.label.clone(), Swatch::Line(colour, 3))
            } else {
                (
                    format!("{} (no feasible run)", o.label),
                    Swatch::Line(colour, 1),
                )
            }
        })
        .collect();
    let height = if close.is_some() { 900 } else { 520 } + key_height_px(&key);
    plot::render("comparison.svg", (plot::WIDTH, height), |root| {
        let area = titled(root, &title, &subtitle)?;
        let (area, band) = with_key_band(&area, &key);
        let panels: Vec<_> = match close {
            Some(_) => {
                let (upper, lower) = area.split_vertically(area.dim_in_pixel().1 / 2);
                vec![
                    (upper, all, "every evaluation".to_string()),
                    (
                        lower,
                        close.unwrap_or(all),
                        "close to the final values".to_string(),
                    ),
                ]
            }
            None => vec![(area, all, "every evaluation".to_string())],
        };
        for (panel, y, caption) in panels {
            let panel = title_line(&panel, &caption, font(14.0))?;
            let mut chart = ChartBuilder::on(&panel)
                .x_label_area_size(plot::X_LABEL_AREA)
                .y_label_area_size(plot::Y_LABEL_AREA)
                .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
            mesh(&mut chart, "evaluations", &y_label)?;
            let data = chart.plotting_area().strip_coord_spec();
            group(&data, "data", || {
                for (k, _, runs) in &lines {
                    let colour = LOOP_COLOURS[k % LOOP_COLOURS.len()];
                    for run in runs {
                        for piece in plot::clip(run, x, y) {
                            chart.draw_series(LineSeries::new(
                                piece,
                                colour.mix(0.4).stroke_width(upx(1)),
                            ))?;
                        }
                    }
                }
                for (k, o, runs) in &lines {
                    let style = LOOP_COLOURS[k % LOOP_COLOURS.len()].stroke_width(upx(3));
                    let median = o.summary.median_run.and_then(|i| runs.get(i));
                    for piece in median.map(|run| plot::clip(run, x, y)).unwrap_or_default() {
                        chart.draw_series(LineSeries::new(piece, style))?;
                    }
                }
                Ok(())
            })?;
        }
        key_below(&band, &key)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    fn record(progress: Vec<(usize, f64)>, evaluations: usize) -> RunRecord {
        RunRecord {
            optimizer: "gpso",
            seed: 1,
            objective: progress.last().map_or(0.0, |p| p.1),
            feasible: !progress.is_empty(),
            evaluations,
            feasible_progress: progress,
            wall_time: Duration::ZERO,
        }
    }

    /// A step line holds each value until the next improvement and runs on to the last
    /// evaluation.
    #[test]
    fn steps_hold_each_value() {
        let r = record(vec![(3, 1.0), (7, 2.5)], 10);
        assert_eq!(
            steps(&r),
            vec![(3.0, 1.0), (7.0, 1.0), (7.0, 2.5), (10.0, 2.5)]
        );
        assert!(steps(&record(Vec::new(), 5)).is_empty());
    }

    #[test]
    fn seeds_read_as_a_range() {
        assert_eq!(seed_list(&[11, 12, 13]), "seeds 11 to 13, 3 runs each");
        assert_eq!(seed_list(&[4, 9]), "seeds 4, 9");
        assert_eq!(seed_list(&[7]), "seed 7");
    }
}
