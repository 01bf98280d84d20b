//! Report folders on disk, written so that nothing is lost: every folder flapsynth writes
//! carries a marker ([`MARKER`]) listing its files, and only a folder with that marker and no
//! other entries is ever replaced or deleted. A report is written into a hidden sibling
//! `.<name>.partial-<pid>-<n>`, marked complete last, and renamed into place; an earlier report
//! is first renamed aside to `.<name>.old-<pid>-<n>` and deleted only once the new one stands.
//! A process killed at any step leaves either the old report in place, or the new one, or the
//! old one complete beside it; the next write ([`recover`]) puts a report moved aside back when
//! nothing replaced it and deletes the leftovers of dead processes.

use super::{File, ReportError};
pub use crate::problem::{name_problem, MAX_NAME_BYTES};
use std::ffi::OsString;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The file in every report folder that says flapsynth wrote it, and which files.
pub const MARKER: &str = ".flapsynth-report";
/// The marker's first line.
const MARKER_HEAD: &str = "flapsynth report";
/// The marker's second line while the files are being written, and once they all are.
const WRITING: &str = "writing";
const COMPLETE: &str = "complete";

/// What stands at a report folder's place.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Ownership {
    /// Nothing.
    Absent,
    /// A folder flapsynth wrote, holding nothing but the files its marker lists.
    Ours {
        /// Whether every listed file was written (the marker says complete).
        complete: bool,
    },
    /// Something else, which flapsynth leaves alone: why.
    Foreign(String),
}

/// What stands at `path`.
pub fn ownership(path: &Path) -> Ownership {
    let meta = match fs::symlink_metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ownership::Absent,
        Err(e) => return Ownership::Foreign(format!("cannot be inspected ({e})")),
    };
    if meta.file_type().is_symlink() {
        return Ownership::Foreign("is a symbolic link".into());
    }
    if !meta.is_dir() {
        return Ownership::Foreign("is a file, not a report folder".into());
    }
    let Ok(marker) = fs::read_to_string(path.join(MARKER)) else {
        return Ownership::Foreign(format!(
            "is a folder without flapsynth's {MARKER} marker, so flapsynth did not write it"
        ));
    };
    let mut lines = marker.lines();
    let state = match (lines.next(), lines.next()) {
        (Some(MARKER_HEAD), Some(state @ (WRITING | COMPLETE))) => state,
        _ => {
            return Ownership::Foreign(format!("has a {MARKER} file that flapsynth did not write"))
        }
    };
    let listed: Vec<&str> = lines.collect();
    let Ok(entries) = fs::read_dir(path) else {
        return Ownership::Foreign("cannot be listed".into());
    };
    let mut foreign: Vec<String> = Vec::new();
    let mut present: Vec<OsString> = Vec::new();
    for entry in entries {
        let Ok(entry) = entry else {
            return Ownership::Foreign("cannot be listed".into());
        };
        let file_name = entry.file_name();
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        let ours = file_name
            .to_str()
            .is_some_and(|n| n == MARKER || n == temporary_marker() || listed.contains(&n));
        if ours && is_file {
            present.push(file_name);
        } else {
            foreign.push(file_name.to_string_lossy().into_owned());
        }
    }
    if !foreign.is_empty() {
        foreign.sort();
        let shown: Vec<&str> = foreign.iter().take(3).map(String::as_str).collect();
        let more = if foreign.len() > 3 { ", ..." } else { "" };
        return Ownership::Foreign(format!(
            "holds {} entr{} flapsynth did not write ({}{more})",
            foreign.len(),
            if foreign.len() == 1 { "y" } else { "ies" },
            shown.join(", ")
        ));
    }
    let complete = state == COMPLETE
        && listed
            .iter()
            .all(|f| present.iter().any(|p| p.to_str() == Some(f)));
    Ownership::Ours { complete }
}

fn temporary_marker() -> String {
    format!("{MARKER}.tmp")
}

/// The marker's text.
fn marker_text(state: &str, files: &[File]) -> String {
    let mut text = format!("{MARKER_HEAD}\n{state}\n");
    for (name, _) in files {
        text.push_str(name);
        text.push('\n');
    }
    text
}

/// A step of [`write_folder_observed`], reported once done.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// The partial folder holds every file and is marked complete.
    Written,
    /// The earlier report was renamed aside.
    MovedAside,
    /// The new report was renamed into place.
    SwappedIn,
    /// The earlier report, moved aside, was deleted.
    Cleaned,
}

/// The leftovers of earlier writes of `name` under `out_root`: (path, kind "partial" or "old",
/// process id).
fn leftovers(out_root: &Path, name: &str) -> Vec<(PathBuf, &'static str, u32)> {
    let Ok(entries) = fs::read_dir(out_root) else {
        return Vec::new();
    };
    let mut found = Vec::new();
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(file_name) = file_name.to_str() else {
            continue;
        };
        let Some(rest) = file_name
            .strip_prefix('.')
            .and_then(|r| r.strip_prefix(name))
            .and_then(|r| r.strip_prefix('.'))
        else {
            continue;
        };
        for kind in ["partial", "old"] {
            let Some(ids) = rest.strip_prefix(kind).and_then(|r| r.strip_prefix('-')) else {
                continue;
            };
            let Some((pid, call)) = ids.split_once('-') else {
                continue;
            };
            if let (Ok(pid), true) = (pid.parse::<u32>(), call.parse::<u64>().is_ok()) {
                found.push((entry.path(), kind, pid));
            }
        }
    }
    found.sort();
    found
}

/// Whether process `pid` may still be running: this process, or (where `/proc` lists the
/// processes) one `/proc` lists. Where nothing lists them, only this process counts as alive.
fn alive(pid: u32) -> bool {
    pid == std::process::id()
        || (Path::new("/proc/self").exists() && Path::new("/proc").join(pid.to_string()).exists())
}

/// What [`recover`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Recovery {
    /// A report that a killed write had moved aside, put back in place.
    pub restored: Option<PathBuf>,
    /// Leftover folders of killed writes, deleted.
    pub removed: Vec<PathBuf>,
}

/// Tidy the leftovers of killed writes of the report `name` under `out_root`: when no report
/// stands at `out_root/name` and a complete earlier one was moved aside, put it back; then
/// delete every leftover of a process that is no longer running, provided flapsynth wrote it
/// (its marker, nothing else in it; or an empty folder).
pub fn recover(out_root: &Path, name: &str) -> Result<Recovery, ReportError> {
    let target = out_root.join(name);
    let mut done = Recovery::default();
    let dead: Vec<(PathBuf, &str)> = leftovers(out_root, name)
        .into_iter()
        .filter(|(_, _, pid)| !alive(*pid))
        .map(|(path, kind, _)| (path, kind))
        .collect();
    if ownership(&target) == Ownership::Absent {
        let restorable = dead.iter().find(|(path, kind)| {
            *kind == "old" && ownership(path) == Ownership::Ours { complete: true }
        });
        if let Some((path, _)) = restorable {
            fs::rename(path, &target).map_err(super::io(&target))?;
            done.restored = Some(target.clone());
        }
    }
    for (path, _) in dead {
        match ownership(&path) {
            Ownership::Ours { .. } => {
                fs::remove_dir_all(&path).map_err(super::io(&path))?;
                done.removed.push(path);
            }
            Ownership::Foreign(_) => {
                // An empty folder (a write killed before its marker) goes; anything else stays.
                if fs::remove_dir(&path).is_ok() {
                    done.removed.push(path);
                }
            }
            Ownership::Absent => {}
        }
    }
    Ok(done)
}

/// Check, before any work, that the report `name` can be written under `out_root`: a plain
/// name, nothing but a flapsynth report at its place (after [`recover`]), and a folder that
/// can be written (`out_root`, or the nearest folder above it that exists, where it would be
/// created). Returns what the recovery did.
pub fn preflight(out_root: &Path, name: &str) -> Result<Recovery, ReportError> {
    let target = out_root.join(name);
    if let Some(why) = name_problem(name) {
        return Err(ReportError::Name {
            name: name.to_string(),
            why,
        });
    }
    let mut existing = out_root;
    loop {
        match fs::metadata(existing) {
            Ok(meta) if meta.is_dir() => break,
            Ok(_) => {
                return Err(ReportError::NotAFolder {
                    path: existing.to_path_buf(),
                })
            }
            Err(_) => match existing.parent() {
                Some(parent) if !parent.as_os_str().is_empty() => existing = parent,
                _ => {
                    existing = Path::new(".");
                    break;
                }
            },
        }
    }
    let recovery = if existing == out_root {
        recover(out_root, name)?
    } else {
        Recovery::default()
    };
    if let Ownership::Foreign(why) = ownership(&target) {
        return Err(ReportError::Occupied { path: target, why });
    }
    // Prove that the folder can be written: make and remove an empty folder of our own.
    let probe = existing.join(format!(".{name}.probe-{}", std::process::id()));
    fs::create_dir(&probe).map_err(|e| ReportError::Unwritable {
        path: existing.to_path_buf(),
        reason: plain_reason(&e),
    })?;
    let _ = fs::remove_dir(&probe);
    Ok(recovery)
}

/// An I/O error in words, lower case, without the operating system's error number.
fn plain_reason(e: &std::io::Error) -> String {
    let text = e.to_string();
    let reason = text.split(" (os error").next().unwrap_or(&text);
    reason.to_lowercase()
}

/// Write `files` as the report folder `out_root/name`, replacing an earlier flapsynth report
/// there whole (see the module's description); returns the folder.
pub fn write_folder(out_root: &Path, name: &str, files: &[File]) -> Result<PathBuf, ReportError> {
    write_folder_observed(out_root, name, files, &mut |_| {})
}

/// [`write_folder`], telling `step` each step as it is done (a test stops the write there).
pub fn write_folder_observed(
    out_root: &Path,
    name: &str,
    files: &[File],
    step: &mut dyn FnMut(Step),
) -> Result<PathBuf, ReportError> {
    let target = out_root.join(name);
    if let Some(why) = name_problem(name) {
        return Err(ReportError::Name {
            name: name.to_string(),
            why,
        });
    }
    if let Some((file, _)) = files
        .iter()
        .find(|(f, _)| *f == MARKER || name_problem(f).is_some())
    {
        return Err(ReportError::Name {
            name: file.to_string(),
            why: "is not a report file name".into(),
        });
    }
    fs::create_dir_all(out_root).map_err(super::io(out_root))?;
    recover(out_root, name)?;
    if let Ownership::Foreign(why) = ownership(&target) {
        return Err(ReportError::Occupied { path: target, why });
    }
    // Unique per process and per call, so concurrent writers never share a folder.
    static CALLS: AtomicUsize = AtomicUsize::new(0);
    let pid = std::process::id();
    let call = CALLS.fetch_add(1, Ordering::Relaxed);
    let partial = out_root.join(format!(".{name}.partial-{pid}-{call}"));
    let aside = out_root.join(format!(".{name}.old-{pid}-{call}"));
    let result = write_partial(&partial, files).and_then(|()| {
        step(Step::Written);
        swap_in(&partial, &target, &aside, step)
    });
    if result.is_err() {
        if ownership(&partial) != Ownership::Absent {
            remove_ours(&partial);
        }
        if ownership(&target) == Ownership::Absent && ownership(&aside) != Ownership::Absent {
            let _ = fs::rename(&aside, &target);
        }
    }
    result.map(|()| target)
}

/// Create `folder` with its marker (writing), every file, then the marker complete (written
/// beside and renamed over, so it is never half written).
fn write_partial(folder: &Path, files: &[File]) -> Result<(), ReportError> {
    fs::create_dir(folder).map_err(super::io(folder))?;
    let marker = folder.join(MARKER);
    fs::write(&marker, marker_text(WRITING, files)).map_err(super::io(&marker))?;
    for (file, contents) in files {
        let path = folder.join(file);
        fs::write(&path, contents).map_err(super::io(&path))?;
    }
    let temporary = folder.join(temporary_marker());
    fs::write(&temporary, marker_text(COMPLETE, files)).map_err(super::io(&temporary))?;
    fs::rename(&temporary, &marker).map_err(super::io(&marker))
}

/// Rename the finished `partial` folder to `target`; an existing `target` (a flapsynth report,
/// checked by the caller) is renamed to `aside` first and deleted once the new one stands.
fn swap_in(
    partial: &Path,
    target: &Path,
    aside: &Path,
    step: &mut dyn FnMut(Step),
) -> Result<(), ReportError> {
    if ownership(target) == Ownership::Absent {
        fs::rename(partial, target).map_err(super::io(target))?;
        step(Step::SwappedIn);
        return Ok(());
    }
    fs::rename(target, aside).map_err(super::io(target))?;
    step(Step::MovedAside);
    fs::rename(partial, target).map_err(super::io(target))?;
    step(Step::SwappedIn);
    // The new report stands; an old one that cannot be deleted is only clutter, which the
    // next write tidies.
    remove_ours(aside);
    step(Step::Cleaned);
    Ok(())
}

/// Delete `folder` if flapsynth wrote it.
fn remove_ours(folder: &Path) {
    if matches!(ownership(folder), Ownership::Ours { .. }) {
        let _ = fs::remove_dir_all(folder);
    } else {
        let _ = fs::remove_dir(folder);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn files(tag: &str) -> Vec<File> {
        vec![
            ("report.md", format!("report {tag}\n")),
            ("design.json", format!("{{\"tag\": \"{tag}\"}}\n")),
        ]
    }

    fn read(folder: &Path) -> String {
        fs::read_to_string(folder.join("report.md")).unwrap()
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn refuses_to_replace_what_it_did_not_write() {
        let dir = tempfile::tempdir().unwrap();
        let theirs = dir.path().join("problems");
        fs::create_dir(&theirs).unwrap();
        fs::write(theirs.join("my_design.toml"), "name = \"x\"\n").unwrap();
        let err = write_folder(dir.path(), "problems", &files("new")).unwrap_err();
        assert!(matches!(err, ReportError::Occupied { .. }), "{err}");
        assert!(err
            .to_string()
            .contains("without flapsynth's .flapsynth-report marker"));
        assert_eq!(names(&theirs), ["my_design.toml"]);
        assert!(preflight(dir.path(), "problems").is_err());
        // A report of ours with a file added by hand is refused too, naming the file.
        let ours = write_folder(dir.path(), "mine", &files("a")).unwrap();
        fs::write(ours.join("notes.txt"), "keep me").unwrap();
        let err = write_folder(dir.path(), "mine", &files("b")).unwrap_err();
        assert!(err
            .to_string()
            .contains("1 entry flapsynth did not write (notes.txt)"));
        assert_eq!(read(&ours), "report a\n");
        // A file at the place of the folder is not touched.
        fs::write(dir.path().join("plain"), "data").unwrap();
        assert!(write_folder(dir.path(), "plain", &files("c")).is_err());
        assert_eq!(
            fs::read_to_string(dir.path().join("plain")).unwrap(),
            "data"
        );
    }

    #[test]
    fn replaces_its_own_report_whole() {
        let dir = tempfile::tempdir().unwrap();
        let folder = write_folder(dir.path(), "x", &files("a")).unwrap();
        assert_eq!(ownership(&folder), Ownership::Ours { complete: true });
        let again = write_folder(dir.path(), "x", &files("b")).unwrap();
        assert_eq!(read(&again), "report b\n");
        assert_eq!(names(dir.path()), ["x"]);
        assert_eq!(names(&again), [MARKER, "design.json", "report.md"]);
    }

    /// Stop a rerun after each step, as a kill would (nothing runs after the stop), and check
    /// that a report is never lost: the old one stands, or the new one does, or the old one is
    /// complete beside the place and the next write puts it back or replaces it.
    #[test]
    fn a_kill_at_any_step_loses_no_report() {
        let steps = [
            Step::Written,
            Step::MovedAside,
            Step::SwappedIn,
            Step::Cleaned,
        ];
        for (k, &stop) in steps.iter().enumerate() {
            let dir = tempfile::tempdir().unwrap();
            let target = write_folder(dir.path(), "x", &files("old")).unwrap();
            let killed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                write_folder_observed(dir.path(), "x", &files("new"), &mut |s| {
                    if s == stop {
                        panic!("killed after {s:?}");
                    }
                })
            }));
            assert!(killed.is_err(), "step {k}: the write must stop at {stop:?}");
            let stands = match ownership(&target) {
                Ownership::Ours { complete: true } => Some(read(&target)),
                Ownership::Absent => None,
                other => panic!("step {k}: {other:?} at the report's place"),
            };
            let expected_there = match stop {
                Step::Written => Some("report old\n"),
                Step::MovedAside => None,
                Step::SwappedIn | Step::Cleaned => Some("report new\n"),
            };
            assert_eq!(stands.as_deref(), expected_there, "step {k}");
            // The kill's leftovers belong to this (living) process: recovery spares them, as it
            // spares a running writer's. Pretend the writer died by renaming them to a dead pid.
            let dead_pid = u32::MAX;
            for (path, kind, _) in leftovers(dir.path(), "x") {
                let dead = dir.path().join(format!(".x.{kind}-{dead_pid}-0"));
                fs::rename(path, dead).unwrap();
            }
            let recovery = recover(dir.path(), "x").unwrap();
            let after = read(&target);
            match stop {
                Step::MovedAside => {
                    assert_eq!(after, "report old\n", "the old report is put back");
                    assert_eq!(recovery.restored.as_deref(), Some(target.as_path()));
                }
                Step::Written => assert_eq!(after, "report old\n"),
                _ => assert_eq!(after, "report new\n"),
            }
            assert_eq!(names(dir.path()), ["x"], "step {k}: leftovers cleaned");
            // And a write after it works as ever.
            write_folder(dir.path(), "x", &files("third")).unwrap();
            assert_eq!(read(&target), "report third\n");
            assert_eq!(names(dir.path()), ["x"]);
        }
    }

    #[test]
    fn leftovers_of_others_are_left_alone() {
        let dir = tempfile::tempdir().unwrap();
        // Named like a leftover of a dead process, but not written by flapsynth.
        let odd = dir.path().join(format!(".x.partial-{}-0", u32::MAX));
        fs::create_dir(&odd).unwrap();
        fs::write(odd.join("thesis.tex"), "mine").unwrap();
        write_folder(dir.path(), "x", &files("a")).unwrap();
        assert!(odd.join("thesis.tex").exists());
        // An empty one (a write killed before its marker) is removed.
        let empty = dir.path().join(format!(".x.partial-{}-1", u32::MAX));
        fs::create_dir(&empty).unwrap();
        let recovery = recover(dir.path(), "x").unwrap();
        assert_eq!(recovery.removed, std::slice::from_ref(&empty));
        assert!(!empty.exists());
    }

    #[test]
    fn names_are_checked() {
        assert!(name_problem("seed003_single_crank").is_none());
        assert!(name_problem("wing 2 (v3)").is_none());
        for bad in [
            "", ".hidden", "a/b", "a\\b", "a\nb", "a\tb", "a\0b", " a", "a:b",
        ] {
            assert!(name_problem(bad).is_some(), "{bad:?}");
        }
        assert!(name_problem(&"n".repeat(MAX_NAME_BYTES)).is_none());
        assert!(name_problem(&"n".repeat(MAX_NAME_BYTES + 1)).is_some());
    }

    #[test]
    fn preflight_refuses_a_file_and_an_unwritable_folder() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("file");
        fs::write(&file, "x").unwrap();
        assert!(matches!(
            preflight(&file, "x"),
            Err(ReportError::NotAFolder { .. })
        ));
        assert!(matches!(
            preflight(&file.join("deeper"), "x"),
            Err(ReportError::NotAFolder { .. })
        ));
        // A folder that does not exist yet is fine when its parent can be written, and is not
        // created by the check.
        let later = dir.path().join("later/reports");
        preflight(&later, "x").unwrap();
        assert!(!dir.path().join("later").exists());
        assert_eq!(names(dir.path()), ["file"]);
    }
}
