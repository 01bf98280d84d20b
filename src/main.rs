//! `flapsynth`: analyse and optimise flapping-wing mechanisms from TOML problem files.
//!
//! Thin: argument parsing and printing; the command line's own work is in `cli`, the rest in
//! the library. Every failure is one `error: ` line on standard error and exit code 2; a run
//! whose reported design is infeasible exits 3 after writing its report.

mod cli;

use clap::error::ErrorKind;
use clap::{Parser, Subcommand};
use cli::{CliError, Mode};
use flapsynth::optimize::compare::{self, CompareError};
use flapsynth::problem::{limits, Problem, ProblemError};
use flapsynth::report::comparison;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Synthesis and optimisation of flapping-wing robot mechanisms.
#[derive(Debug, Parser)]
#[command(name = "flapsynth", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Analyse a problem's nominal design and print its figures and constraint margins.
    Analyze {
        /// Problem file (TOML).
        file: PathBuf,
        /// Print the figures as one JSON object instead of a summary.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        threads: Threads,
    },
    /// Analyse a problem, optimise it when it has an [optimize] section, and write its report.
    Run {
        /// Problem file (TOML).
        file: PathBuf,
        /// Folder under which the report folder `<problem name>/` is written.
        #[arg(long, value_name = "DIR", default_value = "reports")]
        out: PathBuf,
        /// Print nothing but errors.
        #[arg(long)]
        quiet: bool,
        #[command(flatten)]
        threads: Threads,
        /// Run shard I of N (I from 0): the serial part and block I of every stage's work
        /// units, written as `DIR/<problem name>.shard-<I>-of-<N>.json` for `flapsynth merge`.
        #[arg(long, value_name = "I/N", value_parser = flapsynth::shard::parse_shard)]
        shard: Option<flapsynth::shard::Shard>,
    },
    /// Merge the shard files of one sharded run in DIR into the report `flapsynth run` writes.
    Merge {
        /// Folder holding the files `<problem name>.shard-<I>-of-<N>.json`.
        dir: PathBuf,
        /// Folder under which the report folder `<problem name>/` is written.
        #[arg(long, value_name = "DIR", default_value = "reports")]
        out: PathBuf,
        #[command(flatten)]
        threads: Threads,
    },
    /// Search a problem with particle_swarm, gpso and nelder_mead over several seeds and
    /// write the comparison.
    Compare {
        /// Problem file (TOML) with an [optimize] section.
        file: PathBuf,
        /// Runs per optimiser, with seeds counted up from the file's seed.
        #[arg(long, value_name = "N", default_value_t = 5,
              value_parser = clap::value_parser!(u64).range(1..=100))]
        seeds: u64,
        /// Folder under which the comparison folder `<problem name>_optimizers/` is written.
        #[arg(long, value_name = "DIR", default_value = "reports")]
        out: PathBuf,
        #[command(flatten)]
        threads: Threads,
    },
    /// Run two problems (typically one flight under two aerodynamic models) and write their
    /// answers side by side, term by term.
    Beside {
        /// The first problem file (TOML), with [wing] and [flight].
        file: PathBuf,
        /// The second problem file (TOML), with [wing] and [flight].
        other: PathBuf,
        /// Folder under which `<first>_beside_<second>/` is written.
        #[arg(long, value_name = "DIR", default_value = "reports")]
        out: PathBuf,
        #[command(flatten)]
        threads: Threads,
    },
    /// Write a commented starter problem file for a mechanism kind: four_bar, fold_wing,
    /// bat_wing, linkage, spring_wing or unfolding_wing.
    Init {
        /// The mechanism kind.
        kind: String,
        /// The problem's name; the file is `<NAME>.toml` (default: my_<KIND>).
        name: Option<String>,
        /// Folder the file is written in; it must exist. An existing file is never replaced.
        #[arg(long, value_name = "DIR", default_value = ".")]
        out: PathBuf,
    },
    /// Export one design for the workshop: the linkage as DXF, its cycle as CSV, or its pose
    /// drawing as SVG.
    ///
    /// DXF (`<name>.dxf`, millimetres, $INSUNITS = mm): each link on a layer named after it,
    /// drawn as centre lines between its points with pin holes at its pivots; the ground
    /// pivots crossed on layer ground_pivots; each traced point's path as a closed polyline
    /// on layer path_<point>; point names on joint_labels; notes (the design, the pose, each
    /// link's lengths) on notes. The pose drawn is the cycle's first sample: crank angle 0
    /// for a crank turning steadily, phase 0 of an integrated or rocked cycle.
    ///
    /// CSV: `<name>_points.csv`, every point's x, y (mm) and vx, vy (mm/s) at every sample
    /// with its crank angle (deg) and time (s); `<name>_loads.csv`, every per-sample loads
    /// series, when the problem has loads.
    Export {
        /// Problem file (TOML).
        file: PathBuf,
        /// Which design: the file's own, or the optimum its [optimize] search finds.
        #[arg(long, value_enum, default_value_t = DesignChoice::Nominal)]
        design: DesignChoice,
        /// What to write; several with commas (dxf,csv,svg).
        #[arg(long, value_enum, value_delimiter = ',', required = true)]
        format: Vec<FormatChoice>,
        /// Folder to write the files in, made when missing.
        #[arg(long, value_name = "DIR", default_value = ".")]
        out: PathBuf,
        /// Diameter of the DXF's pin holes, mm, from 0.1 to 50.
        #[arg(long, value_name = "MM", default_value_t = flapsynth::export::DEFAULT_PIN_MM,
              value_parser = cli::pin_mm, allow_negative_numbers = true)]
        pin_mm: f64,
        /// Replace files of the same names already in the folder.
        #[arg(long)]
        overwrite: bool,
        #[command(flatten)]
        threads: Threads,
    },
    /// Draw builds of one design within its [tolerance] section's tolerances, and write how
    /// each figure spreads and how often each constraint margin breaks.
    ///
    /// Writes `tolerance.md` and `tolerance.json` in --out (all or nothing; no file replaced
    /// without --overwrite) and prints a summary (or, with --json, the JSON).
    Tolerance {
        /// Problem file (TOML) with a [tolerance] section.
        file: PathBuf,
        /// Builds to draw (default: the section's samples).
        #[arg(long, value_name = "N",
              value_parser = clap::value_parser!(u64).range(1..=limits::MAX_TOLERANCE_SAMPLES as u64))]
        samples: Option<u64>,
        /// Which design: the file's own, or the optimum its [optimize] search finds.
        #[arg(long, value_enum, default_value_t = DesignChoice::Nominal)]
        design: DesignChoice,
        /// Folder to write the files in, made when missing.
        #[arg(long, value_name = "DIR", default_value = ".")]
        out: PathBuf,
        /// Print the analysis as one JSON object instead of a summary.
        #[arg(long)]
        json: bool,
        /// Replace files of the same names already in the folder.
        #[arg(long)]
        overwrite: bool,
        #[command(flatten)]
        threads: Threads,
    },
}

/// The threads a command computes on.
#[derive(Debug, Clone, Copy, clap::Args)]
struct Threads {
    /// Threads to compute on, from 1 to 1024 (default: every core, or RAYON_NUM_THREADS).
    /// Any count gives the same results.
    #[arg(long, value_name = "N", allow_negative_numbers = true,
          value_parser = clap::value_parser!(u64).range(1..=cli::MAX_THREADS))]
    threads: Option<u64>,
}

impl Command {
    /// The `--threads` given to a command that computes.
    fn threads(&self) -> Option<u64> {
        match self {
            Command::Analyze { threads, .. }
            | Command::Run { threads, .. }
            | Command::Merge { threads, .. }
            | Command::Compare { threads, .. }
            | Command::Beside { threads, .. }
            | Command::Export { threads, .. }
            | Command::Tolerance { threads, .. } => threads.threads,
            Command::Init { .. } => None,
        }
    }
}

/// Which design `export` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum DesignChoice {
    /// The file's own dimensions.
    Nominal,
    /// The best design of the file's [optimize] search.
    Optimum,
}

/// A file format `export` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum FormatChoice {
    /// `<name>.dxf`: the linkage in mm.
    Dxf,
    /// `<name>_points.csv` (and `<name>_loads.csv` with loads): the cycle.
    Csv,
    /// `<name>.svg`: the report's pose drawing.
    Svg,
}

fn main() -> ExitCode {
    cli::install_panic_hook();
    let args = match Cli::try_parse() {
        Ok(args) => args,
        Err(e) if !e.use_stderr() => {
            // --help and --version: printed on standard output, exit 0.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            eprintln!(
                "error: {}",
                cli::usage_error_line(
                    "error: no command given: use analyze, run, merge, compare, beside, export, tolerance or init"
                )
            );
            return ExitCode::from(EXIT_BAD_INPUT);
        }
        Err(e) => {
            eprintln!("error: {}", cli::usage_error_line(&e.to_string()));
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    match execute(args.command) {
        Ok(Outcome::Done) => ExitCode::SUCCESS,
        Ok(Outcome::NoFeasibleDesign) => ExitCode::from(EXIT_NO_FEASIBLE_DESIGN),
        Err(e) => {
            eprintln!("error: {}", e.one_line());
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}

/// How a command that ran ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Outcome {
    /// It did what was asked.
    Done,
    /// `run` wrote its report, but the design it reports violates a constraint: the search
    /// found no feasible design, or (without a search) the nominal design is infeasible.
    NoFeasibleDesign,
}

/// Exit code of bad input: a problem file, command line or output place that cannot be used.
const EXIT_BAD_INPUT: u8 = 2;
/// Exit code of a run whose reported design is not feasible.
const EXIT_NO_FEASIBLE_DESIGN: u8 = 3;

fn execute(command: Command) -> Result<Outcome, CliError> {
    if let Some(threads) = command.threads() {
        cli::use_threads(threads)?;
    }
    let mut stdout = std::io::stdout().lock();
    let mut outcome = Outcome::Done;
    match command {
        Command::Analyze { file, json, .. } => {
            let study = cli::study(&file, Mode::Analyze)?;
            if json {
                writeln!(stdout, "{}", cli::figures_json(&study))?;
            } else {
                write!(stdout, "{}", flapsynth::report::summary::summary(&study))?;
            }
        }
        Command::Run {
            file,
            out,
            quiet,
            shard: Some(shard),
            ..
        } => {
            let written = cli::run_shard(&file, &out, shard)?;
            if !quiet {
                writeln!(stdout, "wrote {}", written.display())?;
            }
        }
        Command::Merge { dir, out, .. } => {
            let (study, folder) = cli::merge(&dir, &out)?;
            writeln!(stdout, "{}", cli::run_line(&study, &folder))?;
            if !study.reported_feasible() {
                outcome = Outcome::NoFeasibleDesign;
            }
        }
        Command::Run {
            file,
            out,
            quiet,
            shard: None,
            ..
        } => {
            let (problem, text) = Problem::load_with_source(&file)?;
            cli::preflight(&file, &text, &out, &problem.name)?;
            let line = (!quiet).then(cli::ProgressLine::on_terminal).flatten();
            let update = |p: &flapsynth::optimize::Progress| {
                if let Some(line) = &line {
                    line.update(p);
                }
            };
            let progress: Option<flapsynth::optimize::ProgressSink<'_>> =
                line.as_ref().map(|_| &update as _);
            let study = cli::study_of(&problem, &file, &text, Mode::Run, progress);
            if let Some(line) = &line {
                line.finish();
            }
            let study = study?;
            let folder =
                cli::write_report(&study, &out).map_err(|e| cli::output_error(&file, &text, e))?;
            if !quiet {
                writeln!(stdout, "{}", cli::run_line(&study, &folder))?;
            }
            if !study.reported_feasible() {
                outcome = Outcome::NoFeasibleDesign;
            }
        }
        Command::Compare {
            file, seeds, out, ..
        } => {
            let (problem, text) = Problem::load_with_source(&file)?;
            let spec = problem
                .optimize
                .as_ref()
                .ok_or_else(|| compare_error(&file, &text, CompareError::NoSearch))?;
            if spec.is_pareto() {
                return Err(compare_error(&file, &text, CompareError::Pareto));
            }
            let optimizers = compare::default_optimizers(spec);
            let budget: f64 = optimizers
                .iter()
                .map(|o| o.evaluation_budget(spec.variables.len()))
                .sum();
            let work = seeds as f64 * budget * problem.evaluation_cost() * problem.robust_factor();
            if work > limits::MAX_WORK {
                return Err(CliError::Usage(format!(
                    "--seeds {seeds}: the comparison may do {work:.2e} sample-evaluations, more \
                     than the {:.0e} one run may do: give fewer seeds or a smaller search",
                    limits::MAX_WORK
                )));
            }
            cli::preflight(
                &file,
                &text,
                &out,
                &comparison::folder_name_of(&problem.name),
            )?;
            let comparison = compare::compare(
                &problem,
                &optimizers,
                &compare::consecutive_seeds(spec.seed, seeds),
            )
            .map_err(|e| compare_error(&file, &text, e))?;
            let folder = comparison::write(&comparison, &out)
                .map_err(|e| cli::output_error(&file, &text, e))?;
            writeln!(stdout, "{}", comparison::summary_line(&comparison, &folder))?;
        }
        Command::Beside {
            file, other, out, ..
        } => {
            let mut studies = Vec::with_capacity(2);
            let mut texts = Vec::with_capacity(2);
            for path in [&file, &other] {
                let (problem, text) = Problem::load_with_source(path)?;
                if problem.loads.is_none() {
                    return Err(CliError::Problem(ProblemError::at_field(
                        path.display().to_string(),
                        &text,
                        "flight",
                        "beside compares loads: the problem needs [wing] and [flight]".to_string(),
                    )));
                }
                texts.push(text);
                studies.push(problem);
            }
            let name =
                flapsynth::report::beside::folder_name_of(&studies[0].name, &studies[1].name);
            cli::preflight(&file, &texts[0], &out, &name)?;
            // The two studies at once; the first one's error is reported first.
            let (a, b) = rayon::join(
                || cli::study_of(&studies[0], &file, &texts[0], Mode::Run, None),
                || cli::study_of(&studies[1], &other, &texts[1], Mode::Run, None),
            );
            let (a, b) = (a?, b?);
            let files = flapsynth::report::beside::render(&a, &b);
            let folder = flapsynth::report::folder::write_folder(&out, &name, &files)
                .map_err(|e| cli::output_error(&file, &texts[0], e))?;
            writeln!(stdout, "wrote {}", folder.join("beside.md").display())?;
        }
        Command::Init { kind, name, out } => {
            let path = cli::write_starter(&kind, name.as_deref(), &out)?;
            writeln!(
                stdout,
                "wrote {0}: edit it, then `flapsynth analyze {0}` and `flapsynth run {0}`",
                path.display()
            )?;
        }
        Command::Export {
            file,
            design,
            format,
            out,
            pin_mm,
            overwrite,
            ..
        } => {
            use flapsynth::export::{self, Format, Options};
            let (problem, text) = Problem::load_with_source(&file)?;
            let mode = match design {
                DesignChoice::Nominal => Mode::DesignOnly { search: false },
                DesignChoice::Optimum if problem.optimize.is_none() => {
                    return Err(CliError::Usage(format!(
                        "--design optimum: {} has no [optimize] section to search: export its \
                         nominal design (--design nominal, the default) or add one",
                        file.display()
                    )));
                }
                DesignChoice::Optimum => Mode::DesignOnly { search: true },
            };
            // Before the work: an --out that cannot hold the files.
            export::check(&out, &[], overwrite).map_err(|e| cli::export_error(&file, &text, e))?;
            let study = cli::study_of(&problem, &file, &text, mode, None)?;
            let (e, label) = match &study.search {
                Some(s) => (&s.best, "optimum"),
                None => (&study.nominal, "nominal design"),
            };
            let formats: Vec<Format> = format
                .iter()
                .map(|f| match f {
                    FormatChoice::Dxf => Format::Dxf,
                    FormatChoice::Csv => Format::Csv,
                    FormatChoice::Svg => Format::Svg,
                })
                .collect();
            let options = Options {
                design: label.to_string(),
                pin_mm,
            };
            let files = export::render(e, &study.problem.name, &formats, &options)
                .map_err(|err| cli::export_error(&file, &text, err))?;
            let written = export::write(&out, &files, overwrite)
                .map_err(|err| cli::export_error(&file, &text, err))?;
            writeln!(
                stdout,
                "{}",
                cli::export_line(e, label, &files, &written, &options)
            )?;
        }
        Command::Tolerance {
            file,
            samples,
            design,
            out,
            json,
            overwrite,
            ..
        } => {
            let (problem, text) = Problem::load_with_source(&file)?;
            let Some(section) = &problem.tolerance else {
                return Err(CliError::Usage(format!(
                    "tolerance: {} has no [tolerance] section: add one with the dimensions' \
                     tolerances",
                    file.display()
                )));
            };
            let search = match design {
                DesignChoice::Nominal => false,
                DesignChoice::Optimum if problem.optimize.is_none() => {
                    return Err(CliError::Usage(format!(
                        "--design optimum: {} has no [optimize] section to search: analyse its \
                         nominal design (--design nominal, the default) or add one",
                        file.display()
                    )));
                }
                DesignChoice::Optimum => true,
            };
            let samples = samples.map_or(section.samples, |n| n as usize);
            cli::tolerance_work(&problem, samples)?;
            let names = cli::TOLERANCE_FILES;
            cli::tolerance_check(&file, &text, &out, &names, overwrite)?;
            let study = cli::study_of(&problem, &file, &text, Mode::DesignOnly { search }, None)?;
            let analysis = cli::tolerance_of(&study, samples, &file, &text)?;
            let files = cli::tolerance_files(&study, &analysis);
            let written = flapsynth::export::write(&out, &files, overwrite)
                .map_err(|e| cli::export_error(&file, &text, e))?;
            if json {
                let document = files
                    .iter()
                    .find(|f| f.name == cli::TOLERANCE_FILES[1])
                    .map_or(&[][..], |f| &f.contents[..]);
                writeln!(stdout, "{}", String::from_utf8_lossy(document).trim_end())?;
            } else {
                write!(
                    stdout,
                    "{}",
                    flapsynth::report::tolerance::summary(&study.problem.name, &analysis)
                )?;
                let paths: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
                writeln!(stdout, "wrote {}", paths.join(", "))?;
            }
        }
    }
    stdout.flush()?;
    Ok(outcome)
}

/// A comparison that cannot be made, as an error of the problem file `path` (text `text`):
/// a nominal design that cannot be assembled names the `mechanism` table, anything else the
/// `optimize` section.
fn compare_error(path: &Path, text: &str, error: CompareError) -> CliError {
    CliError::Problem(match error {
        CompareError::Study(e) => cli::nominal_error(path, text, &e),
        other => ProblemError::at_field(
            path.display().to_string(),
            text,
            "optimize",
            other.to_string(),
        ),
    })
}
