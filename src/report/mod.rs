//! Reports of a study: `report.md`, `design.json` and SVG plots, written to a temporary
//! folder and renamed into place.
//!
//! Everything is rendered in memory first ([`curves`] samples the designs, [`svg`] draws,
//! [`markdown`] and [`json`] write the text); the files then go into a hidden sibling folder
//! `out_root/.<name>.partial-<pid>-<n>` that is renamed to `out_root/<name>` only once complete.
//! An earlier report there is moved aside first and deleted after, so a reader sees either
//! the old report whole or the new one whole, and a failed run leaves no partial folder.

pub mod curves;
pub mod json;
pub mod markdown;
pub mod svg;

pub use json::design_json;

use crate::constraints::Constraint;
use crate::evaluate::{Evaluation, FourBarEvaluation};
use crate::optimize::Study;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("cannot draw {name}: {message}")]
    Plot { name: String, message: String },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Transmission-angle window of the problem (deg): its first `transmission_angle`
/// The four-bar part of an evaluation. The four-bar drawings and tables are made only for
/// four-bar studies ([`render`] dispatches on the mechanism first).
pub(crate) fn fb(e: &Evaluation) -> &FourBarEvaluation {
    e.four_bar().expect("four-bar report of a four-bar design")
}

/// constraint, else 40 to 140.
pub fn transmission_window(study: &Study) -> (f64, f64) {
    study
        .problem
        .constraints
        .iter()
        .find_map(|c| match *c {
            Constraint::TransmissionAngle { min_deg, max_deg } => Some((min_deg, max_deg)),
            _ => None,
        })
        .unwrap_or((40.0, 140.0))
}

/// Every file of the report, rendered: (file name, contents).
pub fn render(study: &Study) -> Result<Vec<(&'static str, String)>, ReportError> {
    let name = &study.problem.name;
    if study.nominal.four_bar().is_none() {
        return Err(ReportError::Plot {
            name: "report".into(),
            message: format!(
                "no report layout for a {} mechanism",
                study.problem.mechanism.kind()
            ),
        });
    }
    let nominal_curves = curves::sample(&study.nominal);
    let best = study.search.as_ref().map(|s| (s, curves::sample(&s.best)));
    let mut files = Vec::new();

    // Mechanism drawings.
    match &best {
        Some((s, c)) => {
            files.push((
                "mechanism.svg",
                svg::mechanism(
                    "mechanism.svg",
                    &s.best,
                    c,
                    &format!("{name}: optimum"),
                    false,
                )?,
            ));
            files.push((
                "mechanism_nominal.svg",
                svg::mechanism(
                    "mechanism_nominal.svg",
                    &study.nominal,
                    &nominal_curves,
                    &format!("{name}: nominal design"),
                    true,
                )?,
            ));
        }
        None => files.push((
            "mechanism.svg",
            svg::mechanism(
                "mechanism.svg",
                &study.nominal,
                &nominal_curves,
                &format!("{name}: nominal design"),
                false,
            )?,
        )),
    }

    // Angles over the cycle: the nominal in grey behind the optimum.
    let mut shown = vec![svg::Shown {
        label: "nominal",
        eval: &study.nominal,
        curves: &nominal_curves,
        highlight: best.is_none(),
    }];
    if let Some((s, c)) = &best {
        shown.push(svg::Shown {
            label: "optimum",
            eval: &s.best,
            curves: c,
            highlight: true,
        });
    }
    files.push((
        "flap_angle.svg",
        svg::flap_angle(
            "flap_angle.svg",
            &format!("{name}: flap angle over one crank turn"),
            &shown,
        )?,
    ));
    files.push((
        "transmission_angle.svg",
        svg::transmission_angle(
            "transmission_angle.svg",
            &format!("{name}: transmission angle over one crank turn"),
            &shown,
            transmission_window(study),
        )?,
    ));

    // Convergence.
    if let (Some((s, _)), Some(spec)) = (&best, &study.problem.optimize) {
        let sense = if spec.objective.maximizes() {
            -1.0
        } else {
            1.0
        };
        let mut runs: Vec<curves::Run> = Vec::new();
        let mut current: Option<usize> = None;
        for h in &s.history {
            let value = sense * h.best_merit;
            if current != Some(h.run) {
                runs.push(Vec::new());
                current = Some(h.run);
            }
            if let Some(run) = runs.last_mut() {
                if value.is_finite() {
                    run.push((h.evaluations as f64, value));
                }
            }
        }
        runs.retain(|r| !r.is_empty());
        let runs: Vec<curves::Run> = runs.iter().map(|r| curves::steps_only(r)).collect();
        let title = format!("{name}: convergence ({})", s.optimizer);
        let objective_label = "best objective (deg)";
        files.push((
            "convergence.svg",
            svg::convergence(
                "convergence.svg",
                &svg::Convergence {
                    title: &title,
                    objective_label,
                    feasible_progress: &s.feasible_progress,
                    runs,
                    evaluations: s.evaluations,
                    optimum: s.objective,
                },
            )?,
        ));
    }

    let json =
        serde_json::to_string_pretty(&design_json(study)).map_err(|e| ReportError::Plot {
            name: "design.json".into(),
            message: e.to_string(),
        })?;
    files.push(("design.json", json + "\n"));
    files.push(("report.md", markdown::render(study)));
    Ok(files)
}

/// Write the report of `study` to `out_root/<problem name>/`, replacing any earlier one
/// whole; returns that folder.
pub fn write_report(study: &Study, out_root: &Path) -> Result<PathBuf, ReportError> {
    let name = &study.problem.name;
    let target = out_root.join(name);
    if name.is_empty()
        || name.starts_with('.')
        || name.contains(['/', '\\'])
        || Path::new(name).components().count() != 1
    {
        return Err(ReportError::Io {
            path: target,
            source: std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "the problem name must be a plain folder name",
            ),
        });
    }
    let files = render(study)?;
    fs::create_dir_all(out_root).map_err(io(out_root))?;
    // Unique per process and per call, so concurrent writers never share a folder.
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let pid = std::process::id();
    let call = CALLS.fetch_add(1, Ordering::Relaxed);
    let partial = out_root.join(format!(".{name}.partial-{pid}-{call}"));
    remove(&partial).map_err(io(&partial))?;
    let result = write_all(&partial, &files).and_then(|()| swap_in(&partial, &target, pid, call));
    if result.is_err() {
        let _ = remove(&partial);
    }
    result.map(|()| target)
}

/// Create `folder` and write every file into it.
fn write_all(folder: &Path, files: &[(&str, String)]) -> Result<(), ReportError> {
    fs::create_dir(folder).map_err(io(folder))?;
    for (file, contents) in files {
        let path = folder.join(file);
        fs::write(&path, contents).map_err(io(&path))?;
    }
    Ok(())
}

/// Rename the finished `partial` folder to `target`, an existing `target` moved aside first
/// and deleted after (put back if the new one cannot be renamed in).
fn swap_in(partial: &Path, target: &Path, pid: u32, call: usize) -> Result<(), ReportError> {
    let exists = fs::symlink_metadata(target).is_ok();
    if !exists {
        return fs::rename(partial, target).map_err(io(target));
    }
    let file_name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let aside = target.with_file_name(format!(".{file_name}.old-{pid}-{call}"));
    remove(&aside).map_err(io(&aside))?;
    fs::rename(target, &aside).map_err(io(target))?;
    if let Err(e) = fs::rename(partial, target) {
        let _ = fs::rename(&aside, target);
        return Err(io(target)(e));
    }
    // The new report is in place; an old one that cannot be deleted is only clutter.
    let _ = remove(&aside);
    Ok(())
}

/// Remove a file or folder if it exists.
fn remove(path: &Path) -> std::io::Result<()> {
    match fs::symlink_metadata(path) {
        Ok(meta) if meta.is_dir() => fs::remove_dir_all(path),
        Ok(_) => fs::remove_file(path),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests;
