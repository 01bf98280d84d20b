//! The command line's work behind `flapsynth analyze`, `run` (and `run --shard`), `merge`,
//! `compare`, `export`, `tolerance` and `init`:
//! loading a problem file into a study, the JSON of `analyze --json`, the line printed after a
//! run, writing a report without leaving anything behind when that fails, and failures as
//! one-line messages (the file, the line where known, the field, what is wrong). The summary
//! itself is the report's ([`flapsynth::report::summary`]).

use flapsynth::optimize::{Progress, ProgressSink, Study, StudyError};
use flapsynth::problem::{Problem, ProblemError};
use flapsynth::report::{self, ReportError};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The problem file cannot be read, parsed or validated, or its nominal design cannot be
    /// assembled (then the field is `mechanism`).
    #[error("{0}")]
    Problem(#[from] ProblemError),
    #[error("{0}")]
    Report(#[from] ReportError),
    #[error("cannot write to standard output: {0}")]
    Output(#[from] std::io::Error),
    /// A command line that asks for too much.
    #[error("{0}")]
    Usage(String),
}

impl CliError {
    /// The message on one line, whitespace runs (newlines included) collapsed to one space.
    pub fn one_line(&self) -> String {
        one_line(&self.to_string())
    }
}

/// `text` with every run of whitespace (newlines included) collapsed to one space.
pub fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Which study a command makes of a problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The nominal design only.
    Analyze,
    /// The nominal design, and the design search when the file has an `[optimize]` section.
    Run,
    /// The reported design alone (the search's best when `search` and the file has an
    /// `[optimize]` section, else the nominal one), without the report's sweeps, map and
    /// free flight.
    DesignOnly {
        /// Whether to search.
        search: bool,
    },
}

/// Load the problem file at `path` and make its study.
///
/// A nominal design that cannot be built or assembled over the full cycle is reported as an
/// error of the file's `mechanism` table, with that table's line.
pub fn study(path: &Path, mode: Mode) -> Result<Study, CliError> {
    let (problem, text) = Problem::load_with_source(path)?;
    study_of(&problem, path, &text, mode, None)
}

/// The most threads `--threads` may ask for.
pub const MAX_THREADS: u64 = 1024;

/// Size rayon's global pool, which every parallel part of a command runs on, to `threads`.
pub fn use_threads(threads: u64) -> Result<(), CliError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads as usize)
        .build_global()
        .map_err(|e| CliError::Usage(format!("--threads {threads}: {e}")))
}

/// The study of `problem`, loaded from `path` whose text is `text`, telling `progress` how a
/// design search goes.
pub fn study_of(
    problem: &Problem,
    path: &Path,
    text: &str,
    mode: Mode,
    progress: Option<ProgressSink<'_>>,
) -> Result<Study, CliError> {
    let result = match mode {
        Mode::Analyze => Study::analyze(problem),
        Mode::Run => Study::run_with_progress(problem, progress),
        Mode::DesignOnly { search } => Study::design_only(problem, search),
    };
    result.map_err(|e| CliError::Problem(nominal_error(path, text, &e)))
}

/// A study error as an error of the `mechanism` table of the file `path` whose text is `text`.
pub fn nominal_error(path: &Path, text: &str, error: &StudyError) -> ProblemError {
    ProblemError::at_field(
        path.display().to_string(),
        text,
        "mechanism",
        one_line(&error.to_string()),
    )
}

/// The nominal design's figures as pretty JSON (the contract of `analyze --json`:
/// [`flapsynth::report::json::analyze_json`]).
pub fn figures_json(study: &Study) -> String {
    serde_json::to_string_pretty(&report::json::analyze_json(study))
        .expect("figures serialise to JSON: plain numbers, strings and lists")
}

/// The line printed after a run: the folder written and, for a search, its best objective,
/// feasibility and number of evaluations.
pub fn run_line(study: &Study, folder: &Path) -> String {
    let mut s = format!("wrote {}", folder.display());
    if let (Some(r), Some(front)) = (
        &study.search,
        study.search.as_ref().and_then(|r| r.pareto.as_ref()),
    ) {
        let objectives: Vec<String> = front
            .objectives
            .iter()
            .map(|&o| format!("{:.6} {}", r.best.objective(o), o.unit()))
            .collect();
        let _ = write!(
            s,
            ": Pareto front of {} designs, knee reported at {}, {}, {} evaluations ({}, {:.1} s)",
            front.designs.len(),
            objectives.join(", "),
            if r.feasible { "feasible" } else { "INFEASIBLE" },
            r.evaluations,
            r.optimizer,
            r.wall_time.as_secs_f64(),
        );
    } else if let (Some(r), Some(spec)) = (&study.search, &study.problem.optimize) {
        let _ = write!(
            s,
            ": best objective {:.6} ({}), {}, {} evaluations ({}, {} run(s), {:.1} s)",
            r.objective,
            spec.objective.describe(),
            if r.feasible { "feasible" } else { "INFEASIBLE" },
            r.evaluations,
            r.optimizer,
            r.runs,
            r.wall_time.as_secs_f64(),
        );
    }
    s
}

/// Check before any work that the report of `problem` (read from `path`, text `text`) can be
/// written under `out_root` as `folder_name` ([`report::folder::preflight`], which also tidies
/// what a killed run left there). A folder flapsynth did not write at the report's place, or a
/// name that cannot name a folder, is an error of the file's `name`.
pub fn preflight(
    path: &Path,
    text: &str,
    out_root: &Path,
    folder_name: &str,
) -> Result<(), CliError> {
    report::folder::preflight(out_root, folder_name)
        .map(|_| ())
        .map_err(|e| output_error(path, text, e))
}

/// A report that cannot be written: an error of the file's `name` when the name or what
/// stands at the report's place is the cause, else the report's own error.
pub fn output_error(path: &Path, text: &str, error: ReportError) -> CliError {
    match error {
        ReportError::Name { .. } | ReportError::Occupied { .. } => {
            CliError::Problem(ProblemError::at_field(
                path.display().to_string(),
                text,
                "name",
                one_line(&error.to_string()),
            ))
        }
        other => CliError::Report(other),
    }
}

/// Write the report of `study` under `out_root` ([`report::write_report`]: marked, written
/// aside and renamed into place, nothing left behind when it fails). When it fails and
/// `out_root` was created here, it is removed again if empty.
pub fn write_report(study: &Study, out_root: &Path) -> Result<PathBuf, ReportError> {
    let existed = out_root.exists();
    report::write_report(study, out_root).inspect_err(|_| {
        if !existed {
            // Only succeeds when empty.
            let _ = std::fs::remove_dir(out_root);
        }
    })
}

/// Write the starter problem of `kind` named `name` ([`flapsynth::problem::templates`]) as
/// `<name>.toml` in the folder `out`, and return its path. The folder must exist, and a file
/// already there is never replaced: either is a usage error, and nothing is written.
pub fn write_starter(kind: &str, name: Option<&str>, out: &Path) -> Result<PathBuf, CliError> {
    use flapsynth::problem::templates::starter;
    use std::io::Write as _;
    let (name, text) = starter(kind, name).map_err(|e| CliError::Usage(format!("init: {e}")))?;
    if !out.is_dir() {
        return Err(CliError::Usage(format!(
            "--out: {} is not an existing folder to write the starter in",
            out.display()
        )));
    }
    let file_name = format!("{name}.toml");
    let path = if out == Path::new(".") {
        PathBuf::from(file_name)
    } else {
        out.join(file_name)
    };
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&path)
        .map_err(|e| {
            let why = if e.kind() == std::io::ErrorKind::AlreadyExists {
                "exists already, and init never replaces a file".to_string()
            } else {
                one_line(&e.to_string())
            };
            CliError::Usage(format!("init: {}: {why}", path.display()))
        })?;
    if let Err(e) = file
        .write_all(text.as_bytes())
        .and_then(|()| file.sync_all())
    {
        // The file was created here: take it away again rather than leave half of it.
        drop(file);
        let _ = std::fs::remove_file(&path);
        return Err(CliError::Usage(format!(
            "init: {}: {}",
            path.display(),
            one_line(&e.to_string())
        )));
    }
    Ok(path)
}

/// A command-line usage error rendered by the argument parser (several lines: the error,
/// tips, usage) as one line: the error and its details, without tips and usage, pointing to
/// `--help`.
pub fn usage_error_line(rendered: &str) -> String {
    let kept: Vec<&str> = rendered
        .lines()
        .map(str::trim)
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
        .filter(|l| !l.is_empty() && !l.starts_with("tip:"))
        .collect();
    let text = one_line(&kept.join(" "));
    let text = text.strip_prefix("error:").unwrap_or(&text).trim();
    let text = if text.is_empty() {
        "invalid command line"
    } else {
        text
    };
    format!("{text} (see 'flapsynth --help')")
}

/// Make a panic end the process like any other failure: one `error: ` line on standard error
/// (with the panic's message and place) and exit code 2.
pub fn install_panic_hook() {
    std::panic::set_hook(Box::new(|info| {
        let message = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown cause".to_string());
        let place = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        eprintln!("error: internal error{place}: {}", one_line(&message));
        std::process::exit(2);
    }));
}

/// A progress line on standard error while a search runs: evaluations, the best feasible
/// objective so far and the elapsed time. Hidden unless standard error is a terminal.
pub struct ProgressLine {
    bar: indicatif::ProgressBar,
}

impl ProgressLine {
    /// A line on standard error when it is a terminal, else `None` (nothing is drawn).
    pub fn on_terminal() -> Option<ProgressLine> {
        use std::io::IsTerminal;
        if !std::io::stderr().is_terminal() {
            return None;
        }
        let bar = indicatif::ProgressBar::new_spinner();
        let style = indicatif::ProgressStyle::with_template("{spinner} {elapsed_precise} {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_spinner());
        bar.set_style(style);
        bar.enable_steady_tick(std::time::Duration::from_millis(120));
        Some(ProgressLine { bar })
    }

    /// Show how far the search has come.
    pub fn update(&self, progress: &Progress) {
        let best = progress
            .best_feasible
            .map_or("no feasible design yet".to_string(), |b| {
                format!("best feasible objective {b:.4}")
            });
        self.bar.set_message(format!(
            "searching: {} evaluations, {best}",
            progress.evaluations
        ));
    }

    /// Remove the line.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Parse `--pin-mm`: a number of millimetres within the export's bounds.
pub fn pin_mm(text: &str) -> Result<f64, String> {
    use flapsynth::export::{MAX_PIN_MM, MIN_PIN_MM};
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("{text:?} is not a number of millimetres"))?;
    if (MIN_PIN_MM..=MAX_PIN_MM).contains(&value) {
        Ok(value)
    } else {
        Err(format!(
            "the pin diameter must be between {MIN_PIN_MM} and {MAX_PIN_MM} mm, got {value}"
        ))
    }
}

/// An export that cannot be made or written, from the problem file `path` (text `text`): an
/// error of the file's `name` when the name cannot name a file, else the export's own error
/// on one line.
pub fn export_error(path: &Path, text: &str, error: flapsynth::export::ExportError) -> CliError {
    match error {
        flapsynth::export::ExportError::Name { .. } => CliError::Problem(ProblemError::at_field(
            path.display().to_string(),
            text,
            "name",
            one_line(&error.to_string()),
        )),
        other => CliError::Usage(one_line(&other.to_string())),
    }
}

/// The line printed after an export: the files written, which design, for a DXF its pose
/// and pin diameter, and what the files' notes say.
pub fn export_line(
    e: &flapsynth::Evaluation,
    design: &str,
    files: &[flapsynth::export::ExportFile],
    written: &[PathBuf],
    options: &flapsynth::export::Options,
) -> String {
    let paths: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    let mut s = format!("wrote {} ({design}", paths.join(", "));
    let violated = e.margins.iter().filter(|m| !m.satisfied).count();
    if violated > 0 {
        let _ = write!(
            s,
            ", INFEASIBLE: {violated} constraint margin(s) below zero"
        );
    }
    if files.iter().any(|f| f.name.ends_with(".dxf")) {
        let _ = write!(
            s,
            "; DXF pose at {}; pin holes {} mm",
            flapsynth::export::pose_label(e),
            options.pin_mm
        );
    }
    for f in files {
        if let Some(note) = &f.note {
            let _ = write!(s, "; {}: {note}", f.name);
        }
    }
    s.push(')');
    s
}

/// The files `flapsynth tolerance` writes.
pub const TOLERANCE_FILES: [&str; 2] = ["tolerance.md", "tolerance.json"];

/// A tolerance analysis of `samples` builds of `problem` within the work one run may do.
pub fn tolerance_work(problem: &Problem, samples: usize) -> Result<(), CliError> {
    use flapsynth::problem::limits;
    let work = samples as f64 * problem.evaluation_cost();
    if work > limits::MAX_WORK {
        return Err(CliError::Usage(format!(
            "--samples {samples}: the builds are {work:.2e} sample-evaluations, more than the \
             {:.0e} one run may do: draw fewer",
            limits::MAX_WORK
        )));
    }
    Ok(())
}

/// Before any work: the files `names` can be written in `out`.
pub fn tolerance_check(
    path: &Path,
    text: &str,
    out: &Path,
    names: &[&str],
    overwrite: bool,
) -> Result<(), CliError> {
    let files: Vec<flapsynth::export::ExportFile> = names
        .iter()
        .map(|n| flapsynth::export::ExportFile {
            name: n.to_string(),
            contents: Vec::new(),
            note: None,
        })
        .collect();
    flapsynth::export::check(out, &files, overwrite).map_err(|e| export_error(path, text, e))
}

/// The tolerance analysis of the study's design with `samples` builds, its failure an error of
/// the file's `tolerance` section.
pub fn tolerance_of(
    study: &Study,
    samples: usize,
    path: &Path,
    text: &str,
) -> Result<flapsynth::evaluate::tolerance::ToleranceAnalysis, CliError> {
    match study.tolerance_analysis(Some(samples)) {
        Some(Ok(analysis)) => Ok(analysis),
        Some(Err(e)) => Err(CliError::Problem(nominal_error(
            path,
            text,
            &StudyError::Nominal(e),
        ))),
        None => Err(CliError::Usage(format!(
            "tolerance: {} has no [tolerance] section",
            path.display()
        ))),
    }
}

/// `tolerance.md` and `tolerance.json` of `analysis`, in memory.
pub fn tolerance_files(
    study: &Study,
    analysis: &flapsynth::evaluate::tolerance::ToleranceAnalysis,
) -> Vec<flapsynth::export::ExportFile> {
    let markdown = report::tolerance::document(&study.problem.name, analysis);
    let mut json = report::tolerance::json(study, analysis);
    json.push('\n');
    vec![
        flapsynth::export::ExportFile {
            name: TOLERANCE_FILES[0].into(),
            contents: markdown.into_bytes(),
            note: None,
        },
        flapsynth::export::ExportFile {
            name: TOLERANCE_FILES[1].into(),
            contents: json.into_bytes(),
            note: None,
        },
    ]
}

/// Shard `shard` of the problem file `file`, written in `out` ([`flapsynth::shard`]); returns
/// the file written. Where the shard file would go is checked before any work.
pub fn run_shard(
    file: &Path,
    out: &Path,
    shard: flapsynth::shard::Shard,
) -> Result<PathBuf, CliError> {
    let (problem, text) = Problem::load_with_source(file)?;
    flapsynth::shard::preflight(out, &problem.name, shard)
        .map_err(|e| shard_error(file, &text, e))?;
    let written = flapsynth::shard::run_shard(&problem, &file.display().to_string(), &text, shard)
        .map_err(|e| CliError::Problem(nominal_error(file, &text, &e)))?;
    flapsynth::shard::write_shard(out, &problem.name, &written)
        .map_err(|e| shard_error(file, &text, e))
}

/// The report of the shards in `dir`, merged and written under `out` as `flapsynth run` writes
/// it; returns the study and the folder written.
pub fn merge(dir: &Path, out: &Path) -> Result<(Study, PathBuf), CliError> {
    use flapsynth::shard::MergeError;
    let set = flapsynth::shard::read_shards(dir).map_err(|e| CliError::Usage(e.to_string()))?;
    let path = PathBuf::from(set.problem_path());
    let text = set.problem_text().to_string();
    let mut problem = Problem::parse(&text, set.problem_path())?;
    problem.path = Some(path.clone());
    preflight(&path, &text, out, &problem.name)?;
    let study = flapsynth::shard::merge(&problem, set).map_err(|e| match e {
        MergeError::Study(e) => CliError::Problem(nominal_error(&path, &text, &e)),
        other => CliError::Usage(other.to_string()),
    })?;
    let folder = write_report(&study, out).map_err(|e| output_error(&path, &text, e))?;
    Ok((study, folder))
}

/// A shard file that cannot be written: an error of the problem file's `name` when the name
/// or what stands at the shard file's place is the cause.
fn shard_error(path: &Path, text: &str, error: flapsynth::shard::ShardError) -> CliError {
    use flapsynth::shard::ShardError;
    match error {
        ShardError::Name { .. } | ShardError::Occupied { .. } => {
            CliError::Problem(ProblemError::at_field(
                path.display().to_string(),
                text,
                "name",
                one_line(&error.to_string()),
            ))
        }
        other => CliError::Usage(other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn usage_errors_fold_to_one_line() {
        let rendered = "error: unexpected argument '--bogus' found\n\n  tip: to pass '--bogus' as a value, use '-- --bogus'\n\nUsage: flapsynth analyze [OPTIONS] <FILE>\n\nFor more information, try '--help'.\n";
        assert_eq!(
            usage_error_line(rendered),
            "unexpected argument '--bogus' found (see 'flapsynth --help')"
        );
        let rendered = "error: the following required arguments were not provided:\n  <FILE>\n\nUsage: flapsynth analyze <FILE>\n";
        assert_eq!(
            usage_error_line(rendered),
            "the following required arguments were not provided: <FILE> (see 'flapsynth --help')"
        );
    }

    #[test]
    fn one_line_collapses_newlines() {
        assert_eq!(one_line("a\n  b\tc\n"), "a b c");
    }
}
