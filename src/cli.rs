//! The command line's work behind `flapsynth analyze` and `flapsynth run`: loading a problem
//! file into a study, the readable summary of a design, the line printed after a run, and
//! failures as one-line messages (the file, the line where known, the field, what is wrong).

use crate::evaluate::{Figures, FoldWingFigures, FourBarFigures, LinkageFigures, MarginJson};
use crate::optimize::{Study, StudyError};
use crate::problem::{Problem, ProblemError};
use crate::report::{self, ReportError};
use std::collections::HashSet;
use std::ffi::OsString;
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
}

/// Load the problem file at `path` and make its study.
///
/// A nominal design that cannot be built or assembled over the full cycle is reported as an
/// error of the file's `mechanism` table, with that table's line.
pub fn study(path: &Path, mode: Mode) -> Result<Study, CliError> {
    study_with_progress(path, mode, None)
}

/// [`study`], telling `progress` how a design search goes.
pub fn study_with_progress(
    path: &Path,
    mode: Mode,
    progress: Option<&dyn Fn(&crate::optimize::Progress)>,
) -> Result<Study, CliError> {
    let (problem, text) = Problem::load_with_source(path)?;
    let result = match mode {
        Mode::Analyze => Study::analyze(&problem),
        Mode::Run => Study::run_with_progress(&problem, progress),
    };
    result.map_err(|e| CliError::Problem(nominal_error(path, &text, &e)))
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

/// The nominal design's figures as pretty JSON (the contract of `analyze --json`).
pub fn figures_json(study: &Study) -> String {
    let mut value = study.nominal.figures_json();
    if let (false, serde_json::Value::Object(map)) = (study.sweep.is_empty(), &mut value) {
        map.insert(
            "sweep".into(),
            serde_json::to_value(&study.sweep).unwrap_or(serde_json::Value::Null),
        );
    }
    serde_json::to_string_pretty(&value)
        .expect("figures serialise to JSON: plain numbers, strings and lists")
}

/// A readable summary of the nominal design: flap angles, transmission angle, time ratio,
/// Grashof class, mobility, and every constraint with its margin.
pub fn summary(study: &Study) -> String {
    let p = &study.problem;
    let figures = study.nominal.figures();
    let mut s = String::new();
    let _ = writeln!(s, "{} ({})", p.name, p.mechanism.kind());
    if let Some(path) = &p.path {
        let _ = writeln!(s, "  file: {}", path.display());
    }
    s.push('\n');
    let constraints = match &figures {
        Figures::FourBar(f) => {
            s.push_str(&figure_lines(f));
            &f.constraints
        }
        Figures::FoldWing(f) => {
            s.push_str(&fold_wing_lines(f));
            &f.constraints
        }
        Figures::BatWing(f) => &f.constraints,
        Figures::Linkage(f) => {
            s.push_str(&linkage_lines(f));
            &f.constraints
        }
    };
    if let Some(outcome) = &study.synthesis {
        s.push_str(&synthesis_lines(outcome));
    }
    if let Some(loads) = &study.nominal.loads {
        s.push_str(&load_lines(loads));
    }
    s.push('\n');
    s.push_str(&constraint_lines(constraints));
    s
}

fn synthesis_lines(outcome: &crate::optimize::SynthesisOutcome) -> String {
    let mut s = String::new();
    let l = &outcome.synthesis.lengths;
    let _ = writeln!(
        s,
        "  {:<20} {:.3} / {:.3} / {:.3} / {:.3} mm (crank / coupler / rocker / ground)",
        "synthesised",
        l.crank * 1e3,
        l.coupler * 1e3,
        l.rocker * 1e3,
        l.ground * 1e3
    );
    if let (Some(max), Some(rms)) = (
        outcome.max_structural_error(),
        outcome.rms_structural_error(),
    ) {
        let _ = writeln!(
            s,
            "  {:<20} {:.4} deg at most, RMS {:.4} deg",
            "structural error",
            max.to_degrees(),
            rms.to_degrees()
        );
    }
    s
}

fn load_lines(loads: &crate::evaluate::Loads) -> String {
    let mut s = String::new();
    let mut row = |label: &str, value: String| {
        let _ = writeln!(s, "  {label:<20} {value}");
    };
    row(
        "mean lift",
        format!(
            "{:.4} N (peak {:.4} N), every wing",
            loads.mean_lift(),
            loads.peak_lift()
        ),
    );
    row("mean thrust", format!("{:.4} N", loads.mean_thrust()));
    if let Some((mean, positive)) = loads.mean_powers() {
        row(
            "crank power",
            format!("{mean:.4} W mean, {positive:.4} W mean positive"),
        );
    }
    if let Some(peak) = loads.peak_torque() {
        row("peak crank torque", format!("{peak:.5} N m"));
    }
    s
}

fn linkage_lines(f: &LinkageFigures) -> String {
    let mut s = String::new();
    let mut row = |label: &str, value: String| {
        let _ = writeln!(s, "  {label:<20} {value}");
    };
    if let (Some(up), Some(down), Some(range)) = (f.flap_up_deg, f.flap_down_deg, f.flap_range_deg)
    {
        row("flap up", format!("{up:.2} deg above horizontal"));
        row("flap down", format!("{down:.2} deg below horizontal"));
        row("flap range", format!("{range:.2} deg"));
    }
    for l in &f.transmission_by_loop {
        row(
            &format!("transmission at {}", l.point),
            format!(
                "{:.2} to {:.2} deg ({:.2} deg from a toggle at crank {:.2} deg)",
                l.min_deg, l.max_deg, l.toggle_clearance_deg, l.toggle_crank_angle_deg
            ),
        );
    }
    for t in &f.traces {
        row(
            &format!("path of {}", t.point),
            if t.figure_eight.is_figure_eight {
                "a figure-eight".to_string()
            } else {
                format!(
                    "{} crossing(s), not a figure-eight",
                    t.figure_eight.crossings.len()
                )
            },
        );
    }
    row("mobility", f.mobility.to_string());
    s
}

fn fold_wing_lines(f: &FoldWingFigures) -> String {
    let mut s = String::new();
    let mut row = |label: &str, value: String| {
        let _ = writeln!(s, "  {label:<20} {value}");
    };
    row(
        "inner flap up",
        format!("{:.2} deg above horizontal", f.inner_flap_up_deg),
    );
    row(
        "inner flap down",
        format!("{:.2} deg below horizontal", f.inner_flap_down_deg),
    );
    row(
        "inner flap range",
        format!("{:.2} deg", f.inner_flap_range_deg),
    );
    row(
        "fold",
        format!(
            "{:.2} to {:.2} deg (outer wing relative to inner)",
            f.fold_min_deg, f.fold_max_deg
        ),
    );
    row(
        "fold on upstroke",
        format!("up to {:.2} deg", f.fold_upstroke_deg),
    );
    row(
        "fold on downstroke",
        format!("up to {:.2} deg", f.fold_downstroke_deg),
    );
    for l in &f.transmission_by_loop {
        row(
            &format!("transmission at {}", l.point),
            format!("{:.2} to {:.2} deg", l.min_deg, l.max_deg),
        );
    }
    row(
        "time ratio",
        format!(
            "{:.4} (downstroke {:.1} % of the cycle)",
            f.time_ratio,
            100.0 * f.downstroke_fraction
        ),
    );
    let e = &f.figure_eight;
    row(
        "wing-tip path",
        format!(
            "{} ({} crossing(s), lobes {:?} mm2, {:.1} x {:.1} mm)",
            if e.is_figure_eight {
                "figure-eight"
            } else {
                "not a figure-eight"
            },
            e.crossings.len(),
            e.lobe_areas_mm2
                .iter()
                .map(|a| (a * 10.0).round() / 10.0)
                .collect::<Vec<_>>(),
            e.width_mm,
            e.height_mm
        ),
    );
    row("mirror error", format!("{:.2e} mm", f.mirror_error_mm));
    row("mobility", format!("{} degree(s) of freedom", f.mobility));
    s
}

fn figure_lines(f: &FourBarFigures) -> String {
    let mut s = String::new();
    let mut row = |label: &str, value: String| {
        let _ = writeln!(s, "  {label:<20} {value}");
    };
    row(
        "flap up",
        format!(
            "{:.2} deg above horizontal (crank at {:.1} deg)",
            f.flap_up_deg, f.flap_up_crank_angle_deg
        ),
    );
    row(
        "flap down",
        format!(
            "{:.2} deg below horizontal (crank at {:.1} deg)",
            f.flap_down_deg, f.flap_down_crank_angle_deg
        ),
    );
    row("flap range", format!("{:.2} deg", f.flap_range_deg));
    row(
        "transmission min",
        format!(
            "{:.2} deg (crank at {:.1} deg)",
            f.transmission_angle_min_deg, f.transmission_angle_min_crank_angle_deg
        ),
    );
    row(
        "transmission max",
        format!(
            "{:.2} deg (crank at {:.1} deg)",
            f.transmission_angle_max_deg, f.transmission_angle_max_crank_angle_deg
        ),
    );
    row(
        "time ratio",
        format!(
            "{:.4} (downstroke {:.1} % of the cycle)",
            f.time_ratio,
            100.0 * f.downstroke_fraction
        ),
    );
    row("Grashof class", f.grashof.clone());
    row("mobility", format!("{} degree(s) of freedom", f.mobility));
    s
}

fn constraint_lines(constraints: &[MarginJson]) -> String {
    let mut s = String::new();
    if constraints.is_empty() {
        s.push_str("constraints: none\n");
        return s;
    }
    let violated = constraints.iter().filter(|c| !c.satisfied).count();
    let verdict = match violated {
        0 => "all satisfied".to_string(),
        n => format!("{n} violated"),
    };
    let _ = writeln!(s, "constraints ({verdict}):");
    let width = constraints.iter().map(|c| c.name.len()).max().unwrap_or(0);
    for c in constraints {
        let _ = writeln!(
            s,
            "  {:<width$}  {:>12.4} {:<5}  {}",
            c.name,
            c.margin,
            c.unit,
            if c.satisfied { "OK" } else { "VIOLATED" },
        );
    }
    s
}

/// The line printed after a run: the folder written and, for a search, its best objective,
/// feasibility and number of evaluations.
pub fn run_line(study: &Study, folder: &Path) -> String {
    let mut s = format!("wrote {}", folder.display());
    if let (Some(r), Some(spec)) = (&study.search, &study.problem.optimize) {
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

/// Write the report of `study` under `out_root` ([`report::write_report`], which writes a
/// partial folder and renames it into place). When that fails, nothing new is left for this
/// problem: a report folder or partial folder that appeared meanwhile is removed, and so is
/// `out_root` itself when it was created here and is left empty. Anything that was there
/// before (an earlier report, or one moved aside while being replaced) is kept.
pub fn write_report(study: &Study, out_root: &Path) -> Result<PathBuf, CliError> {
    let existed = out_root.exists();
    let before = entries(out_root);
    report::write_report(study, out_root).map_err(|e| {
        let name = study.problem.name.as_str();
        let partial = format!(".{name}.partial");
        for entry in entries(out_root).difference(&before) {
            let entry_name = entry.to_string_lossy();
            if entry_name == name || entry_name.starts_with(&partial) {
                let path = out_root.join(entry);
                let _ = if path.is_dir() {
                    std::fs::remove_dir_all(&path)
                } else {
                    std::fs::remove_file(&path)
                };
            }
        }
        if !existed {
            // Only succeeds when empty.
            let _ = std::fs::remove_dir(out_root);
        }
        CliError::Report(e)
    })
}

fn entries(dir: &Path) -> HashSet<OsString> {
    std::fs::read_dir(dir)
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.file_name())).collect())
        .unwrap_or_default()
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
    pub fn update(&self, progress: &crate::optimize::Progress) {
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
