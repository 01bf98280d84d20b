//! Helpers shared by the integration tests: committed problem texts edited in place, the
//! lines of a text, the binary run on a file it must refuse, and a `design.json` without its
//! wall time.

#![allow(dead_code)] // each test file uses some of these

use std::path::Path;
use std::process::{Command, Output};

/// The text of a committed problem file, `problems/<file>`.
pub fn committed(file: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("problems")
            .join(file),
    )
    .unwrap_or_else(|e| panic!("problems/{file}: {e}"))
}

/// `text` with each `(from, to)` replaced once; `from` must occur.
pub fn edited(text: &str, edits: &[(&str, &str)]) -> String {
    let mut text = text.to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "{from:?} is not in the problem text");
        text = text.replacen(from, to, 1);
    }
    text
}

/// 1-based line of the first line of `text` that contains `needle`.
pub fn line_containing(text: &str, needle: &str) -> usize {
    text.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("no line contains {needle:?}"))
        + 1
}

pub fn flapsynth(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flapsynth"))
        .args(args)
        .output()
        .expect("the flapsynth binary runs")
}

/// The one line of standard error of a failed run, checked for everything every failure
/// shares: exit code 2, exactly one non-empty `error: ` line, no panic, nothing on stdout.
pub fn failure_line(output: &Output, what: &str) -> String {
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(
        output.status.code(),
        Some(2),
        "{what}: exit code, stderr: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{what}: panic: {stderr}");
    assert!(
        !stderr.contains("internal error"),
        "{what}: internal error: {stderr}"
    );
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{what}: not one line: {stderr:?}");
    assert!(
        stderr.ends_with('\n'),
        "{what}: unterminated line {stderr:?}"
    );
    let line = lines[0];
    assert!(
        line.starts_with("error: ") && line.len() > "error: ".len(),
        "{what}: {line:?}"
    );
    assert!(stdout.is_empty(), "{what}: wrote to stdout: {stdout:?}");
    line.to_string()
}

/// What the binary said of a refused file.
pub struct Refusal {
    /// The `error: ...` line.
    pub message: String,
    /// The refused file's path, as the message names it.
    pub path: String,
}

/// `text`, written to a temporary file, refused alike by `run --out DIR --quiet` and by
/// `analyze` (see [`failure_line`]), with nothing written under `DIR`.
pub fn refused(text: &str) -> Refusal {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bad.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.path().join("out");
    let path = file.to_str().unwrap().to_string();
    let run = failure_line(
        &flapsynth(&["run", &path, "--out", out.to_str().unwrap(), "--quiet"]),
        "run",
    );
    let analyze = failure_line(&flapsynth(&["analyze", &path]), "analyze");
    assert_eq!(run, analyze, "run and analyze disagree");
    assert!(!out.exists(), "run wrote {out:?}");
    Refusal { message: run, path }
}

/// The margin of the constraint `name` of an evaluated design.
pub fn margin(design: &flapsynth::evaluate::Evaluation, name: &str) -> f64 {
    design
        .margins
        .iter()
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no constraint {name}"))
        .margin
}

/// The committed problem `file` with `edits` is refused with an error that names the line of
/// the first line containing `needle` and the field `field`.
pub fn assert_refused_at(file: &str, edits: &[(&str, &str)], needle: &str, field: &str) {
    let text = edited(&committed(file), edits);
    let line = line_containing(&text, needle);
    let refusal = refused(&text);
    let expected = format!("error: {}:{line}: {field}: ", refusal.path);
    assert!(
        refusal.message.starts_with(&expected),
        "{} does not start with {expected}",
        refusal.message
    );
}

/// `analyze FILE --json` of `text` on `threads` rayon threads: its standard output.
pub fn analyze_json_on_threads(text: &str, threads: &str) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("p.toml");
    std::fs::write(&file, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_flapsynth"))
        .args(["analyze", file.to_str().unwrap(), "--json"])
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// A report's text with the search's wall time blanked wherever a report shows it: the
/// `"wall_time_s"` value of design.json and the "wall time" row of report.md and report.html,
/// the only things two runs of one study do not share. Every other line is kept as it is.
pub fn without_wall_time(text: &str) -> String {
    text.lines()
        .map(|l| {
            if let Some(k) = l.find("\"wall_time_s\":") {
                let tail = if l.trim_end().ends_with(',') { "," } else { "" };
                format!("{}\"wall_time_s\": <blanked>{tail}", &l[..k])
            } else if l.starts_with("| wall time |") || l.starts_with("<tr><td>wall time</td>") {
                "wall time: <blanked>".to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}
