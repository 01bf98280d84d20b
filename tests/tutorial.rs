//! `docs/tutorial.md`, done as a reader does it: in an empty folder, each `flapsynth` command of
//! its `sh` blocks run in order, each edit it asks for ("change `A` to `B`") made to the file,
//! and each `text` block after a command held against what that command printed (a `...` line
//! stands for lines left out; the run's wall time is not compared). The `cargo` lines (the
//! install) are not run: the test runs the binary this build made.

use std::path::Path;
use std::process::Command;

/// One step of the tutorial, in reading order.
#[derive(Debug)]
enum Step {
    /// A command line, as written after `flapsynth`.
    Run(String),
    /// The output the command before it prints.
    Expect(String),
    /// Replace the first `from` in the problem file with `to`.
    Change { from: String, to: String },
}

/// The tutorial's steps: fenced `sh` lines and `text` blocks, and the edits its prose asks for.
fn steps(markdown: &str) -> Vec<Step> {
    let mut steps = Vec::new();
    let mut fence: Option<(String, String)> = None;
    for line in markdown.lines() {
        if let Some((lang, body)) = fence.as_mut() {
            if line.starts_with("```") {
                match lang.as_str() {
                    "sh" => steps.extend(
                        body.lines()
                            .filter_map(|l| l.strip_prefix("flapsynth "))
                            .map(|l| Step::Run(l.to_string())),
                    ),
                    "text" => steps.push(Step::Expect(body.clone())),
                    _ => {}
                }
                fence = None;
            } else {
                body.push_str(line);
                body.push('\n');
            }
        } else if let Some(lang) = line.strip_prefix("```") {
            fence = Some((lang.trim().to_string(), String::new()));
        } else {
            steps.extend(changes(line));
        }
    }
    steps
}

/// The edits a line of prose asks for: "change `A` to `B`", in order.
fn changes(line: &str) -> Vec<Step> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(at) = rest.find("hange `") {
        let after = &rest[at + "hange `".len()..];
        let Some(end) = after.find('`') else { break };
        let from = &after[..end];
        let Some(tail) = after[end..].strip_prefix("` to `") else {
            rest = &after[end..];
            continue;
        };
        let Some(close) = tail.find('`') else { break };
        out.push(Step::Change {
            from: from.to_string(),
            to: tail[..close].to_string(),
        });
        rest = &tail[close..];
    }
    out
}

/// Split a command line on spaces (the tutorial quotes nothing).
fn words(line: &str) -> Vec<String> {
    line.split_whitespace().map(str::to_string).collect()
}

/// The run line's wall time, `, 0.5 s)`, as `, T s)`.
fn without_wall_time(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let line = match (line.rfind(", "), line.ends_with(" s)")) {
            (Some(at), true) if line[at + 2..line.len() - 3].parse::<f64>().is_ok() => {
                format!("{}, T s)", &line[..at])
            }
            _ => line.to_string(),
        };
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// Whether `printed` holds the `expected` lines in order, a `...` line matching any run of
/// lines (none included) and every other line matching one line exactly.
fn matches(expected: &str, printed: &str) -> bool {
    let printed: Vec<&str> = printed.lines().collect();
    let expected: Vec<&str> = expected.lines().collect();
    fn go(e: &[&str], p: &[&str]) -> bool {
        match e.split_first() {
            None => p.is_empty(),
            Some((&"...", rest)) => (0..=p.len()).any(|skip| go(rest, &p[skip..])),
            Some((line, rest)) => p.first() == Some(line) && go(rest, &p[1..]),
        }
    }
    go(&expected, &printed)
}

#[test]
fn the_tutorial_runs_as_written() {
    let markdown =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/tutorial.md"))
            .unwrap();
    // Prose wraps: join each paragraph's lines so that an edit split over two lines is found.
    let joined = markdown.replace("` to\n`", "` to `");
    let steps = steps(&joined);
    let runs = steps.iter().filter(|s| matches!(s, Step::Run(_))).count();
    let edits = steps
        .iter()
        .filter(|s| matches!(s, Step::Change { .. }))
        .count();
    assert!(
        runs >= 6 && edits == 2,
        "{runs} commands, {edits} edits: {steps:?}"
    );

    let dir = tempfile::tempdir().unwrap();
    let problem = dir.path().join("my_wing.toml");
    let mut last: Option<(String, String)> = None;
    for step in &steps {
        match step {
            Step::Run(line) => {
                let output = Command::new(env!("CARGO_BIN_EXE_flapsynth"))
                    .args(words(line))
                    .current_dir(dir.path())
                    .output()
                    .unwrap();
                let printed = format!(
                    "{}{}",
                    String::from_utf8_lossy(&output.stdout),
                    String::from_utf8_lossy(&output.stderr)
                );
                last = Some((line.clone(), printed));
            }
            Step::Expect(expected) => {
                let (line, printed) = last.take().expect("an output block follows a command");
                assert!(
                    matches(&without_wall_time(expected), &without_wall_time(&printed)),
                    "flapsynth {line}\nprinted:\n{printed}\nthe tutorial shows:\n{expected}"
                );
            }
            Step::Change { from, to } => {
                let text = std::fs::read_to_string(&problem).unwrap();
                assert!(text.contains(from.as_str()), "{from:?} is not in the file");
                std::fs::write(&problem, text.replacen(from.as_str(), to, 1)).unwrap();
            }
        }
    }
    // What the tutorial says was made is there.
    for made in ["reports/my_wing/report.md", "reports/my_wing/design.json"] {
        assert!(dir.path().join(made).is_file(), "{made}");
    }
    let workshop: Vec<String> = std::fs::read_dir(dir.path().join("workshop"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(
        workshop.iter().any(|f| f.ends_with(".dxf"))
            && workshop.iter().any(|f| f.ends_with(".csv")),
        "{workshop:?}"
    );
    // The targets the tutorial promises, read from the design's own record.
    let design: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("reports/my_wing/design.json")).unwrap(),
    )
    .unwrap();
    let up = design["flap_up_deg"].as_f64().unwrap();
    let down = design["flap_down_deg"].as_f64().unwrap();
    assert!(
        (up - 35.0).abs() <= 0.1 + 1e-9 && (down - 20.0).abs() <= 0.1 + 1e-9,
        "{up} {down}"
    );
}

#[test]
fn the_output_matcher_holds_lines_in_order() {
    assert!(matches("a\n...\nc\n", "a\nb\nb\nc\n"));
    assert!(matches("a\n...\n", "a\n"));
    assert!(!matches("a\nc\n", "a\nb\nc\n"));
    assert!(!matches("c\n...\na\n", "a\nb\nc\n"));
    assert_eq!(
        without_wall_time("x (nelder_mead, 31 run(s), 0.5 s)\n"),
        "x (nelder_mead, 31 run(s), T s)\n"
    );
    let found = changes("so change `a = 1` to `a = 2`, then change `b` to `c`.");
    assert_eq!(found.len(), 2);
}
