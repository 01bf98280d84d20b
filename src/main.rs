//! `flapsynth`: analyse and optimise flapping-wing mechanisms from TOML problem files.
//!
//! Thin: argument parsing and printing; the work is in [`flapsynth::cli`]. Every failure is
//! one `error: ` line on standard error and exit code 2.

use clap::error::ErrorKind;
use clap::{Parser, Subcommand};
use flapsynth::cli::{self, CliError, Mode};
use std::io::Write;
use std::path::PathBuf;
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
    },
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
                cli::usage_error_line("error: no command given: use analyze or run")
            );
            return ExitCode::from(2);
        }
        Err(e) => {
            eprintln!("error: {}", cli::usage_error_line(&e.to_string()));
            return ExitCode::from(2);
        }
    };
    match execute(args.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", e.one_line());
            ExitCode::from(2)
        }
    }
}

fn execute(command: Command) -> Result<(), CliError> {
    let mut stdout = std::io::stdout().lock();
    match command {
        Command::Analyze { file, json } => {
            let study = cli::study(&file, Mode::Analyze)?;
            if json {
                writeln!(stdout, "{}", cli::figures_json(&study))?;
            } else {
                write!(stdout, "{}", cli::summary(&study))?;
            }
        }
        Command::Run { file, out, quiet } => {
            let line = (!quiet).then(cli::ProgressLine::on_terminal).flatten();
            let update = |p: &flapsynth::optimize::Progress| {
                if let Some(line) = &line {
                    line.update(p);
                }
            };
            let progress: Option<&dyn Fn(&flapsynth::optimize::Progress)> =
                line.as_ref().map(|_| &update as _);
            let study = cli::study_with_progress(&file, Mode::Run, progress);
            if let Some(line) = &line {
                line.finish();
            }
            let study = study?;
            let folder = cli::write_report(&study, &out)?;
            if !quiet {
                writeln!(stdout, "{}", cli::run_line(&study, &folder))?;
            }
        }
    }
    stdout.flush()?;
    Ok(())
}
