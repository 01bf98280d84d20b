//! Optimisers compared on one problem: the problem's search run once per optimiser and seed
//! ([`compare`]), each run's final objective and convergence kept, and a summary per optimiser
//! (best, median and worst final objective, feasible runs, mean evaluations) from which the
//! optimisers are ranked. Objectives keep their own sense: a maximised one is compared by its
//! largest value, a minimised one by its smallest. The runs are made in parallel (each one
//! itself parallel inside) and collected in (optimiser, seed) order: the same comparison for
//! any number of threads, but for the wall times.

use super::{Study, StudyError};
use crate::problem::{Objective, OptimizeSpec, OptimizerSpec, Problem};
use rayon::prelude::*;
use std::cmp::Ordering;
use std::time::Duration;

/// Particles and iterations of a swarm when the problem's own optimiser is not a swarm.
pub const DEFAULT_SWARM: (usize, u64) = (40, 150);
/// Nelder-Mead starts of the default comparison.
pub const NELDER_MEAD_STARTS: usize = 12;
/// Nelder-Mead iterations per start when the problem's own optimiser is not Nelder-Mead.
pub const NELDER_MEAD_ITERATIONS: u64 = 300;
/// Final objectives closer than this (objective units) count as a tie.
pub const TIE: f64 = 1e-6;
/// A run has reached its final objective once its best feasible objective is within this of
/// it (objective units).
pub const REACHED: f64 = 1e-3;

/// Every run of every optimiser on one problem.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The problem as given (its own optimiser and seed are not used).
    pub problem: Problem,
    /// The problem's objective, which every run optimises.
    pub objective: Objective,
    /// The seeds every optimiser is run with, in order.
    pub seeds: Vec<u64>,
    /// One entry per optimiser, in the order given.
    pub optimizers: Vec<OptimizerRuns>,
}

/// One optimiser's runs, one per seed, and their summary.
#[derive(Debug, Clone)]
pub struct OptimizerRuns {
    /// The optimiser and its settings.
    pub spec: OptimizerSpec,
    /// Name in tables and legends: the optimiser's kind, numbered when the same kind is
    /// compared more than once.
    pub label: String,
    /// In the order of [`Comparison::seeds`].
    pub runs: Vec<RunRecord>,
    /// The runs in figures.
    pub summary: Summary,
}

/// One search: one optimiser with one seed.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// The optimiser's kind (`particle_swarm`, `gpso`, ...).
    pub optimizer: &'static str,
    /// The seed the run followed.
    pub seed: u64,
    /// Objective of the reported design, file units.
    pub objective: f64,
    /// Whether the reported design satisfies every constraint.
    pub feasible: bool,
    /// Designs evaluated.
    pub evaluations: usize,
    /// (evaluations, best feasible objective) at each improvement.
    pub feasible_progress: Vec<(usize, f64)>,
    /// Wall time of the search.
    pub wall_time: Duration,
}

/// One optimiser's runs in figures. Objective statistics are over the feasible runs only (an
/// infeasible design's objective says nothing about the problem) and `None` when no run was
/// feasible.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Runs made.
    pub runs: usize,
    /// Runs whose reported design is feasible.
    pub feasible_runs: usize,
    /// The best final objective, in the objective's sense.
    pub best: Option<f64>,
    /// The middle value; the mean of the two middle ones for an even count.
    pub median: Option<f64>,
    /// The worst final objective.
    pub worst: Option<f64>,
    /// Index into the runs of the median run: of the feasible runs whose final objective is
    /// within [`TIE`] of the median, the middle one by how soon it reached its final
    /// objective (see [`RunRecord::reached`]).
    pub median_run: Option<usize>,
    /// Mean evaluations per run, over every run.
    pub mean_evaluations: f64,
    /// Mean wall time per run, over every run.
    pub mean_wall_time: Duration,
}

/// Why a comparison cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CompareError {
    /// The problem has no `[optimize]` section.
    #[error("the problem has no [optimize] section: there is nothing to search")]
    NoSearch,
    /// The problem searches several objectives, which the comparison's single-objective
    /// optimisers cannot.
    #[error(
        "the problem searches a Pareto front (optimize.objectives): compare ranks optimisers on \
         one objective"
    )]
    Pareto,
    /// No optimiser is given.
    #[error("no optimiser to compare")]
    NoOptimizers,
    /// No seed is given.
    #[error("no seed to run")]
    NoSeeds,
    /// An optimiser's settings would evaluate nothing.
    #[error("optimiser {optimizer}: {message}")]
    Optimizer {
        /// The optimiser's kind.
        optimizer: &'static str,
        /// What is wrong with its settings.
        message: String,
    },
    /// A run's study failed.
    #[error(transparent)]
    Study(#[from] StudyError),
}

/// Run the search of `problem` once for each optimiser in `optimizers` and each seed in
/// `seeds` (a copy of the problem with that optimiser and seed), and summarise each
/// optimiser's runs.
pub fn compare(
    problem: &Problem,
    optimizers: &[OptimizerSpec],
    seeds: &[u64],
) -> Result<Comparison, CompareError> {
    let spec = problem.optimize.as_ref().ok_or(CompareError::NoSearch)?;
    if spec.is_pareto() {
        return Err(CompareError::Pareto);
    }
    if optimizers.is_empty() {
        return Err(CompareError::NoOptimizers);
    }
    if seeds.is_empty() {
        return Err(CompareError::NoSeeds);
    }
    for o in optimizers {
        check_budget(o)?;
    }
    // Every (optimiser, seed) run in parallel, collected in their order; the first failure
    // in that order is the one reported.
    let jobs: Vec<(&OptimizerSpec, u64)> = optimizers
        .iter()
        .flat_map(|o| seeds.iter().map(move |&seed| (o, seed)))
        .collect();
    let records: Vec<Result<RunRecord, StudyError>> = jobs
        .par_iter()
        .map(|&(optimizer, seed)| run_once(problem, spec, optimizer, seed))
        .collect();
    let mut records = records.into_iter();
    let mut entries = Vec::with_capacity(optimizers.len());
    for (index, optimizer) in optimizers.iter().enumerate() {
        let runs = records
            .by_ref()
            .take(seeds.len())
            .collect::<Result<Vec<RunRecord>, StudyError>>()?;
        let summary = summarise(&runs, spec.objective);
        entries.push(OptimizerRuns {
            spec: optimizer.clone(),
            label: label(optimizers, index),
            runs,
            summary,
        });
    }
    Ok(Comparison {
        problem: problem.clone(),
        objective: spec.objective,
        seeds: seeds.to_vec(),
        optimizers: entries,
    })
}

/// One search of `problem` (searched as `spec`) with `optimizer` and `seed`.
fn run_once(
    problem: &Problem,
    spec: &OptimizeSpec,
    optimizer: &OptimizerSpec,
    seed: u64,
) -> Result<RunRecord, StudyError> {
    let mut copy = problem.clone();
    copy.optimize = Some(OptimizeSpec {
        optimizer: optimizer.clone(),
        seed,
        ..spec.clone()
    });
    let study = Study::run(&copy)?;
    let result = study
        .search
        .expect("a problem with an optimize section is searched");
    Ok(RunRecord {
        optimizer: optimizer.name(),
        seed,
        objective: result.objective,
        feasible: result.feasible,
        evaluations: result.evaluations,
        feasible_progress: result.feasible_progress,
        wall_time: result.wall_time,
    })
}

/// The default contenders for a problem searched as `spec`: argmin's particle swarm and the
/// hybrid GPSO, both with the problem's swarm settings (particles, iterations, starts,
/// polish) when it uses a swarm, else [`DEFAULT_SWARM`] with one polished start; and
/// Nelder-Mead from [`NELDER_MEAD_STARTS`] starts, with the problem's iteration limit when it
/// uses Nelder-Mead, else [`NELDER_MEAD_ITERATIONS`].
pub fn default_optimizers(spec: &OptimizeSpec) -> Vec<OptimizerSpec> {
    let (particles, iterations, starts, polish) = match spec.optimizer.swarm() {
        Some(s) => (s.particles, s.iterations, s.starts, s.polish),
        None => (DEFAULT_SWARM.0, DEFAULT_SWARM.1, 1, true),
    };
    let max_iterations = match spec.optimizer {
        OptimizerSpec::NelderMead { max_iterations, .. } => max_iterations,
        _ => NELDER_MEAD_ITERATIONS,
    };
    vec![
        OptimizerSpec::ParticleSwarm {
            particles,
            iterations,
            starts,
            polish,
        },
        OptimizerSpec::Gpso {
            particles,
            iterations,
            starts,
            polish,
        },
        OptimizerSpec::NelderMead {
            starts: NELDER_MEAD_STARTS,
            max_iterations,
        },
    ]
}

/// `count` consecutive seeds from `first` (wrapping past the largest seed).
pub fn consecutive_seeds(first: u64, count: u64) -> Vec<u64> {
    (0..count).map(|k| first.wrapping_add(k)).collect()
}

/// Whether `a` is a better objective value than `b` for `objective`.
pub fn better(objective: Objective, a: f64, b: f64) -> bool {
    compare_values(objective, a, b) == Ordering::Less
}

/// Order of two objective values, better first.
fn compare_values(objective: Objective, a: f64, b: f64) -> Ordering {
    if objective.maximizes() {
        b.total_cmp(&a)
    } else {
        a.total_cmp(&b)
    }
}

impl Comparison {
    /// Indices of [`Comparison::optimizers`], best first: more feasible runs first, then the
    /// better median final objective, then fewer mean evaluations.
    pub fn ranking(&self) -> Vec<usize> {
        let mut order: Vec<usize> = (0..self.optimizers.len()).collect();
        order.sort_by(|&i, &j| {
            let (a, b) = (&self.optimizers[i].summary, &self.optimizers[j].summary);
            b.feasible_runs
                .cmp(&a.feasible_runs)
                .then_with(|| match (a.median, b.median) {
                    (Some(x), Some(y)) => compare_values(self.objective, x, y),
                    _ => Ordering::Equal,
                })
                .then_with(|| a.mean_evaluations.total_cmp(&b.mean_evaluations))
        });
        order
    }

    /// Which optimiser did best, and by how much. `None` when no run of any optimiser was
    /// feasible.
    pub fn verdict(&self) -> Option<Verdict> {
        let ranking = self.ranking();
        let first = &self.optimizers[ranking[0]].summary;
        let top = first.median?;
        // Those with as many feasible runs and a median within [`TIE`] of the top one.
        let mut tied: Vec<usize> = ranking
            .iter()
            .copied()
            .filter(|&i| {
                let s = &self.optimizers[i].summary;
                s.feasible_runs == first.feasible_runs
                    && s.median.is_some_and(|m| (m - top).abs() <= TIE)
            })
            .collect();
        tied.sort_by(|&i, &j| {
            let (a, b) = (&self.optimizers[i].summary, &self.optimizers[j].summary);
            a.mean_evaluations.total_cmp(&b.mean_evaluations)
        });
        let winner = tied[0];
        let runner_up = ranking.iter().copied().find(|i| !tied.contains(i));
        let margin = runner_up.and_then(|r| {
            let m = self.optimizers[r].summary.median?;
            Some(if self.objective.maximizes() {
                top - m
            } else {
                m - top
            })
        });
        Some(Verdict {
            winner,
            tied,
            runner_up,
            median_margin: margin,
        })
    }
}

/// The outcome of a comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct Verdict {
    /// The best optimiser: among those tied for the best median, the one with the fewest mean
    /// evaluations.
    pub winner: usize,
    /// Every optimiser with as many feasible runs as the best and a median final objective
    /// within [`TIE`] of it, fewest mean evaluations first (the winner alone when it is clear).
    pub tied: Vec<usize>,
    /// The best of the others.
    pub runner_up: Option<usize>,
    /// How much better the winner's median is than the runner-up's (objective units; negative
    /// only when the runner-up has the better median from fewer feasible runs); `None` when
    /// the runner-up had no feasible run.
    pub median_margin: Option<f64>,
}

/// Best, median and worst of the feasible runs, feasible count, mean evaluations and time.
fn summarise(runs: &[RunRecord], objective: Objective) -> Summary {
    let mut feasible: Vec<usize> = (0..runs.len()).filter(|&i| runs[i].feasible).collect();
    feasible.sort_by(|&i, &j| compare_values(objective, runs[i].objective, runs[j].objective));
    let value = |k: usize| runs[feasible[k]].objective;
    let n = feasible.len();
    let median = match n {
        0 => None,
        _ if n % 2 == 1 => Some(value(n / 2)),
        _ => Some(0.5 * (value(n / 2 - 1) + value(n / 2))),
    };
    let count = runs.len().max(1);
    Summary {
        runs: runs.len(),
        feasible_runs: n,
        best: (n > 0).then(|| value(0)),
        median,
        worst: (n > 0).then(|| value(n - 1)),
        median_run: median.map(|m| median_run(runs, &feasible, m)),
        mean_evaluations: runs.iter().map(|r| r.evaluations as f64).sum::<f64>() / count as f64,
        mean_wall_time: runs.iter().map(|r| r.wall_time).sum::<Duration>() / count as u32,
    }
}

/// The run that stands for an optimiser: among the feasible runs (`ranked`, best first, not
/// empty) whose final objective is within [`TIE`] of the `median`, the one in the middle by
/// the evaluation at which it came within [`REACHED`] of its final objective (the earlier of
/// the two middle ones); the better middle run by objective when none is that close.
fn median_run(runs: &[RunRecord], ranked: &[usize], median: f64) -> usize {
    let mut close: Vec<(usize, usize)> = ranked
        .iter()
        .copied()
        .filter(|&i| (runs[i].objective - median).abs() <= TIE)
        .map(|i| (runs[i].reached(REACHED).unwrap_or(usize::MAX), i))
        .collect();
    if close.is_empty() {
        return ranked[(ranked.len() - 1) / 2];
    }
    close.sort();
    close[(close.len() - 1) / 2].1
}

impl RunRecord {
    /// The first evaluation at which the run's best feasible objective came within
    /// `tolerance` of the last one it recorded (`None` for a run never feasible).
    pub fn reached(&self, tolerance: f64) -> Option<usize> {
        let last = self.feasible_progress.last()?.1;
        self.feasible_progress
            .iter()
            .find(|p| (p.1 - last).abs() <= tolerance)
            .map(|p| p.0)
    }
}

/// The optimiser's kind, numbered (`gpso 2`) when the same kind appears more than once.
fn label(optimizers: &[OptimizerSpec], index: usize) -> String {
    let name = optimizers[index].name();
    let same: Vec<usize> = (0..optimizers.len())
        .filter(|&i| optimizers[i].name() == name)
        .collect();
    if same.len() == 1 {
        name.to_string()
    } else {
        let k = same.iter().position(|&i| i == index).unwrap_or(0) + 1;
        format!("{name} {k}")
    }
}

/// The settings a search needs to evaluate anything at all.
fn check_budget(optimizer: &OptimizerSpec) -> Result<(), CompareError> {
    let refuse = |message: &str| {
        Err(CompareError::Optimizer {
            optimizer: optimizer.name(),
            message: message.to_string(),
        })
    };
    match *optimizer {
        OptimizerSpec::Grid {
            points_per_variable,
            ..
        } if points_per_variable < 2 => refuse("a grid needs at least 2 points per variable"),
        OptimizerSpec::NelderMead {
            starts,
            max_iterations,
        } if starts == 0 || max_iterations == 0 => {
            refuse("needs at least one start and one iteration")
        }
        OptimizerSpec::Sqp { starts: 0 } => refuse("needs at least one start"),
        OptimizerSpec::ParticleSwarm { .. } | OptimizerSpec::Gpso { .. }
            if optimizer
                .swarm()
                .is_some_and(|s| s.particles < 2 || s.iterations == 0 || s.starts == 0) =>
        {
            refuse("needs at least 2 particles, one iteration and one start")
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(seed: u64, objective: f64, feasible: bool, evaluations: usize) -> RunRecord {
        RunRecord {
            optimizer: "gpso",
            seed,
            objective,
            feasible,
            evaluations,
            feasible_progress: Vec::new(),
            wall_time: Duration::from_millis(10 * seed),
        }
    }

    /// Maximised: best is the largest feasible value, the infeasible run's larger value is
    /// ignored; median of {3, 5, 9, 4} is (4 + 5) / 2, the median run the better middle one.
    #[test]
    fn summary_keeps_the_objective_sense() {
        let runs = [
            run(1, 3.0, true, 100),
            run(2, 5.0, true, 200),
            run(3, 50.0, false, 300),
            run(4, 9.0, true, 400),
            run(5, 4.0, true, 500),
        ];
        let max = summarise(&runs, Objective::MaximizeFlapRange);
        assert_eq!(max.feasible_runs, 4);
        assert_eq!(
            (max.best, max.median, max.worst),
            (Some(9.0), Some(4.5), Some(3.0))
        );
        assert_eq!(max.median_run, Some(1));
        assert_eq!(max.mean_evaluations, 300.0);
        assert_eq!(max.mean_wall_time, Duration::from_millis(30));
        let min = summarise(&runs, Objective::MinimizeTransmissionDeviation);
        assert_eq!(
            (min.best, min.median, min.worst),
            (Some(3.0), Some(4.5), Some(9.0))
        );
        assert_eq!(min.median_run, Some(4));
        let none = summarise(&runs[2..3], Objective::MaximizeFlapRange);
        assert_eq!(
            (none.best, none.median, none.median_run),
            (None, None, None)
        );
    }

    /// Three runs tied on the median: the representative one is the middle by the evaluation
    /// at which it came within 1e-3 of its final value (50, 120, 300 -> the one at 120).
    #[test]
    fn median_run_of_tied_runs_is_the_middle_by_speed() {
        let with = |seed, progress: Vec<(usize, f64)>| RunRecord {
            objective: progress.last().map_or(0.0, |p| p.1),
            feasible_progress: progress,
            ..run(seed, 0.0, true, 400)
        };
        let runs = [
            with(1, vec![(10, 8.0), (300, 9.9995), (390, 10.0)]),
            with(2, vec![(50, 10.0)]),
            with(3, vec![(40, 9.0), (120, 10.0)]),
            with(4, vec![(40, 7.0)]),
        ];
        assert_eq!(runs[0].reached(1e-3), Some(300));
        assert_eq!(runs[1].reached(1e-3), Some(50));
        let s = summarise(&runs[..3], Objective::MaximizeFlapRange);
        assert_eq!(s.median, Some(10.0));
        assert_eq!(s.median_run, Some(2));
        // A fourth, worse run: the median of 7, 10, 10, 10 is still 10, held by the same three.
        let s = summarise(&runs, Objective::MaximizeFlapRange);
        assert_eq!(s.median, Some(10.0));
        assert_eq!(s.median_run, Some(2));
    }

    #[test]
    fn repeated_kinds_are_numbered() {
        let nm = |starts| OptimizerSpec::NelderMead {
            starts,
            max_iterations: 10,
        };
        let gpso = OptimizerSpec::Gpso {
            particles: 4,
            iterations: 2,
            starts: 1,
            polish: false,
        };
        let list = [nm(1), gpso, nm(2)];
        let labels: Vec<String> = (0..3).map(|i| label(&list, i)).collect();
        assert_eq!(labels, ["nelder_mead 1", "gpso", "nelder_mead 2"]);
        assert!(check_budget(&nm(0)).is_err());
        assert_eq!(consecutive_seeds(u64::MAX, 2), [u64::MAX, 0]);
    }
}
