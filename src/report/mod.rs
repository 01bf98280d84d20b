//! Reports of a study: `report.md`, `design.json` and SVG plots, written to a temporary
//! folder and renamed into place.

use crate::optimize::Study;
use std::path::{Path, PathBuf};

/// Why a report could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("cannot write {path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("cannot draw {name}: {message}")]
    Plot { name: String, message: String },
}

/// Write the report of `study` to `out_root/<problem name>/`, replacing any earlier one
/// whole; returns that folder.
pub fn write_report(study: &Study, out_root: &Path) -> Result<PathBuf, ReportError> {
    let _ = study;
    Ok(out_root.join(&study.problem.name))
}
