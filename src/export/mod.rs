//! The workshop's files of one evaluated design: its linkage as a DXF drawing in millimetres
//! ([`dxf`]), every point's cycle and the loads' cycle as CSV ([`csv`]), and the report's pose
//! drawing as SVG; all rendered in memory first, then written so that either every file lands
//! or none does, replacing no file unless asked to.

pub mod csv;
pub mod dxf;

use crate::evaluate::Evaluation;
use crate::report::{curves::Curves, drawing, ReportError};
use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Pin diameter drawn at every pivot when none is given, mm.
pub const DEFAULT_PIN_MM: f64 = 3.0;
/// Smallest pin diameter accepted, mm.
pub const MIN_PIN_MM: f64 = 0.1;
/// Largest pin diameter accepted, mm.
pub const MAX_PIN_MM: f64 = 50.0;

/// The sample of the cycle whose pose the DXF drawing shows: the first (crank angle 0 for a
/// crank turning steadily, phase 0 of an integrated or rocked cycle).
pub const POSE_SAMPLE: usize = 0;

/// A file format to export.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Format {
    /// The linkage in millimetres: a layer per link, pin holes, ground pivots, traced paths.
    Dxf,
    /// Every point's position (and velocity) at every sample; the loads' cycle beside it.
    Csv,
    /// The report's pose drawing.
    Svg,
}

/// One rendered file: its name (no folder) and its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportFile {
    /// File name, `<problem name>.dxf` and so on.
    pub name: String,
    /// What goes in it.
    pub contents: Vec<u8>,
    /// What a reader should know of it that it does not say itself (a points file without
    /// velocities says why).
    pub note: Option<String>,
}

/// What the exported files say about the design beside its geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Which design this is, for the drawings' titles ("nominal design", "optimum").
    pub design: String,
    /// Diameter of the pin holes drawn at every pivot, mm, within
    /// [`MIN_PIN_MM`]..=[`MAX_PIN_MM`].
    pub pin_mm: f64,
}

/// Why the files could not be made or written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The problem's name cannot name a file.
    #[error("the name {name:?} {why}")]
    Name {
        /// The name.
        name: String,
        /// Why not.
        why: String,
    },
    /// A pin diameter out of bounds.
    #[error(
        "--pin-mm: the pin diameter must be between {MIN_PIN_MM} and {MAX_PIN_MM} mm, got {value}"
    )]
    PinDiameter {
        /// As given, mm.
        value: f64,
    },
    /// The folder to write in (or one above it) is a file.
    #[error("--out: {path} is a file, not a folder to write exports in")]
    NotAFolder {
        /// The file.
        path: PathBuf,
    },
    /// A file of the export already stands where it would be written.
    #[error(
        "{path} already exists; flapsynth replaces no file unless told to: move it, choose \
         another --out, or pass --overwrite"
    )]
    Exists {
        /// Where.
        path: PathBuf,
    },
    /// A file or folder could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// Where.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The DXF library refused the drawing.
    #[error("cannot write the DXF drawing: {0}")]
    Dxf(String),
    /// The pose drawing could not be drawn.
    #[error("{0}")]
    Drawing(#[from] ReportError),
}

/// The files of `formats` for the design `e` of the problem named `name`, in memory:
/// `<name>.dxf`; `<name>_points.csv` and, when the design has a loads cycle,
/// `<name>_loads.csv`; `<name>.svg`. A format given twice is made once.
pub fn render(
    e: &Evaluation,
    name: &str,
    formats: &[Format],
    options: &Options,
) -> Result<Vec<ExportFile>, ExportError> {
    if let Some(why) = crate::problem::name_problem(name) {
        return Err(ExportError::Name {
            name: name.to_string(),
            why,
        });
    }
    if !(MIN_PIN_MM..=MAX_PIN_MM).contains(&options.pin_mm) {
        return Err(ExportError::PinDiameter {
            value: options.pin_mm,
        });
    }
    let mut files = Vec::new();
    let mut done: Vec<Format> = Vec::new();
    for &format in formats {
        if done.contains(&format) {
            continue;
        }
        done.push(format);
        match format {
            Format::Dxf => files.push(ExportFile {
                name: format!("{name}.dxf"),
                contents: dxf::drawing(e, &format!("{name}: {}", options.design), options.pin_mm)?,
                note: None,
            }),
            Format::Csv => {
                let points = csv::points(e);
                files.push(ExportFile {
                    name: format!("{name}_points.csv"),
                    contents: points.text.into_bytes(),
                    note: points
                        .no_velocities
                        .map(|why| format!("no velocities in it: {why}")),
                });
                if let Some(loads) = csv::loads(e) {
                    files.push(ExportFile {
                        name: format!("{name}_loads.csv"),
                        contents: loads.into_bytes(),
                        note: None,
                    });
                }
            }
            Format::Svg => {
                let file = format!("{name}.svg");
                let svg = drawing::mechanism(
                    &file,
                    e,
                    &Curves::of(e),
                    &format!("{name}: {}", options.design),
                    false,
                )?;
                files.push(ExportFile {
                    name: file,
                    contents: svg.into_bytes(),
                    note: None,
                });
            }
        }
    }
    Ok(files)
}

/// Check that `files` can be written in the folder `out`: `out` and every folder above it
/// that exists is a folder, and (unless `overwrite`) no file of the export is there yet.
pub fn check(out: &Path, files: &[ExportFile], overwrite: bool) -> Result<(), ExportError> {
    for folder in out.ancestors().filter(|p| !p.as_os_str().is_empty()) {
        match fs::metadata(folder) {
            Ok(m) if !m.is_dir() => {
                return Err(ExportError::NotAFolder {
                    path: folder.to_path_buf(),
                })
            }
            Ok(_) => break,
            Err(_) => continue,
        }
    }
    for file in files {
        let path = out.join(&file.name);
        match fs::symlink_metadata(&path) {
            Ok(m) if m.is_dir() => {
                return Err(ExportError::Exists { path });
            }
            Ok(_) if !overwrite => return Err(ExportError::Exists { path }),
            _ => {}
        }
    }
    Ok(())
}

/// Write `files` in the folder `out` (made with its parents when missing), each first to a
/// hidden file beside it and then renamed into place, so that a reader never sees half a
/// file. When any of them fails, whatever this call wrote is removed again (the files it
/// had renamed into place, where none stood before, and the folders it made, when empty),
/// and nothing else is touched. Returns the files' paths.
pub fn write(
    out: &Path,
    files: &[ExportFile],
    overwrite: bool,
) -> Result<Vec<PathBuf>, ExportError> {
    check(out, files, overwrite)?;
    let made = missing_folders(out);
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ExportError::Io { path, source }
    };
    let result = (|| {
        fs::create_dir_all(out).map_err(io(out))?;
        let mut staged: Vec<(PathBuf, PathBuf)> = Vec::with_capacity(files.len());
        let staging = (|| {
            for file in files {
                let target = out.join(&file.name);
                let aside = out.join(format!(".{}.flapsynth-{}", file.name, std::process::id()));
                // Never a file that stands there already: only what this call made is
                // removed again.
                let mut f = fs::OpenOptions::new()
                    .write(true)
                    .create_new(true)
                    .open(&aside)
                    .map_err(io(&aside))?;
                staged.push((aside.clone(), target));
                f.write_all(&file.contents).map_err(io(&aside))?;
                f.sync_all().map_err(io(&aside))?;
            }
            Ok(())
        })();
        if let Err(e) = staging {
            for (aside, _) in &staged {
                let _ = fs::remove_file(aside);
            }
            return Err(e);
        }
        let existed: Vec<bool> = staged.iter().map(|(_, t)| t.exists()).collect();
        for (k, (aside, target)) in staged.iter().enumerate() {
            if let Err(source) = fs::rename(aside, target) {
                for (aside, _) in &staged[k..] {
                    let _ = fs::remove_file(aside);
                }
                for ((_, placed), &was) in staged[..k].iter().zip(&existed) {
                    if !was {
                        let _ = fs::remove_file(placed);
                    }
                }
                return Err(ExportError::Io {
                    path: target.clone(),
                    source,
                });
            }
        }
        Ok(staged.into_iter().map(|(_, t)| t).collect())
    })();
    if result.is_err() {
        // Innermost first; only empty folders go.
        for folder in &made {
            let _ = fs::remove_dir(folder);
        }
    }
    result
}

/// The folders of `out` that do not exist yet, innermost first.
fn missing_folders(out: &Path) -> Vec<PathBuf> {
    out.ancestors()
        .filter(|p| !p.as_os_str().is_empty())
        .take_while(|p| !p.exists())
        .map(Path::to_path_buf)
        .collect()
}

/// The pose of the DXF drawing, in words: "crank angle 0.0 deg" or, for a cycle whose
/// samples are phases, "cycle phase 0.0 deg".
pub fn pose_label(e: &Evaluation) -> String {
    let angle = e
        .motion
        .angles()
        .get(POSE_SAMPLE)
        .map_or(0.0, |a| a.to_degrees());
    if e.motion.angles_are_phases() {
        format!("cycle phase {angle:.1} deg")
    } else {
        format!("crank angle {angle:.1} deg")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(name: &str) -> ExportFile {
        ExportFile {
            name: name.into(),
            contents: b"x\n".to_vec(),
            note: None,
        }
    }

    #[test]
    fn write_makes_folders_and_refuses_to_replace() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("a/b");
        let files = [file("one.csv"), file("two.csv")];
        let written = write(&out, &files, false).unwrap();
        assert_eq!(written, vec![out.join("one.csv"), out.join("two.csv")]);
        assert_eq!(fs::read(out.join("two.csv")).unwrap(), b"x\n");
        // Nothing aside is left over.
        assert_eq!(fs::read_dir(&out).unwrap().count(), 2);
        let again = write(&out, &files, false);
        assert!(matches!(again, Err(ExportError::Exists { .. })));
        let replaced = [ExportFile {
            name: "one.csv".into(),
            contents: b"y\n".to_vec(),
            note: None,
        }];
        write(&out, &replaced, true).unwrap();
        assert_eq!(fs::read(out.join("one.csv")).unwrap(), b"y\n");
    }

    #[test]
    fn an_out_that_is_a_file_is_refused_and_nothing_is_made() {
        let dir = tempfile::tempdir().unwrap();
        let blocker = dir.path().join("blocker");
        fs::write(&blocker, "mine").unwrap();
        for out in [blocker.clone(), blocker.join("below")] {
            let e = write(&out, &[file("one.csv")], false);
            assert!(matches!(e, Err(ExportError::NotAFolder { .. })), "{out:?}");
        }
        assert_eq!(fs::read(&blocker).unwrap(), b"mine");
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_failed_write_leaves_nothing_behind() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("new");
        // A name no file can have (a folder separator inside) fails while staging.
        let files = [file("good.csv"), file("bad/name.csv")];
        assert!(write(&out, &files, false).is_err());
        assert!(!out.exists());
        assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
