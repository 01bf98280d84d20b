//! Fuzzing the `flapsynth` binary with mutated problem files.
//!
//! Every committed `problems/*.toml` is mutated by a small seeded mutator
//! (`tests/fuzz/mutate.rs`: hostile values, deleted, duplicated and moved lines, key typos,
//! deleted section headers, truncation, inserted bytes (NUL, control characters, invalid
//! UTF-8), changed kinds and strings, hostile names, duplicated constraint tables without
//! their target, duplicated tables). Each case is written to a fresh temporary folder and
//! given to `flapsynth analyze FILE --json`; a sample of the cases (every file's rounds 0,
//! 3, 6, ... where round 0 is the unmutated file) is also given to
//! `flapsynth run FILE --out DIR --quiet` when `analyze` accepted it. What each run must do
//! is in `tests/fuzz/checks.rs` ([`checks::Class`]): no panic, no signal, no hang, exit 0 or 2
//! (or 3, no feasible design, for `run`), on exit 2 exactly one `error: FILE:LINE: key:
//! message` line, nothing on standard output and nothing left under `--out`, and JSON that
//! parses, has no NaN or Infinity, and explains every `null` in its object's `null_reasons`.
//! The test prints a table of the outcomes and fails with up to ten examples per failure class.
//!
//! Environment:
//! - `FLAPSYNTH_FUZZ_CASES=N`: number of cases (default [`DEFAULT_CASES`]); case `i` mutates
//!   `problems/<file i mod files>`, so every file gets the same share.
//! - `FLAPSYNTH_FUZZ_SEED=S`: base seed (default [`BASE_SEED`]); case `i`'s own seed is
//!   derived from it and `i`, so a case is reproduced by its index and the base seed alone.
//! - `FLAPSYNTH_FUZZ_ONLY=i,j,...`: run just these cases and print their full mutated text.
//! - `FLAPSYNTH_FUZZ_EXAMPLES=N`: examples printed per failure class (default [`EXAMPLES`]).
//!
//! A run case's file has its search budget shrunk before it is mutated (every budget key of
//! `[optimize.optimizer]` set small and the polish turned off, `mutate::shrink_budget`), so
//! that `run` takes a moment in a debug build; `analyze` is given the same text. A run case
//! whose mutation raised a budget key again is not run (it is long because it asks to be).
//!
//! Every failing case's text is also saved as
//! `$CARGO_TARGET_TMPDIR/fuzz-failures/case-<i>-<file>.toml`.
//!
//! A second test, [`a_search_is_deterministic`], runs one committed problem's search twice
//! (with a reduced budget) and compares the two `design.json` byte for byte, but for the wall
//! time.

#[path = "fuzz/checks.rs"]
mod checks;
mod common;
#[path = "fuzz/mutate.rs"]
mod mutate;

use checks::{check_error_stderr, check_json, clip, Class, Exit};
use common::without_wall_time;
use mutate::{budget_raised, diff, mutate, shrink_budget, Pool};
use rand::rngs::StdRng;
use rand::SeedableRng;
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Cases by default: 300 rounds over the twelve committed files (3600 `analyze` runs; `run`
/// on the accepted ones of every third round, about 200), about a minute of a debug build on
/// two cores when nothing hangs, so that a few 20 s hangs still fit in three minutes.
const DEFAULT_CASES: usize = 3600;
/// The base seed of the campaign.
const BASE_SEED: u64 = 0x00F1_A95E_ED00_2024;
/// `run` is tried on every file's rounds 0, `RUN_EVERY`, 2 `RUN_EVERY`, ... when `analyze`
/// accepted the case.
const RUN_EVERY: usize = 3;
/// Time bound of `analyze` (every committed file takes well under a second in debug).
const ANALYZE_LIMIT: Duration = Duration::from_secs(20);
/// Time bound of `run`, whose search budget is shrunk first.
const RUN_LIMIT: Duration = Duration::from_secs(60);
/// Address-space limit of every child process (kB), so that a case that asks for a huge
/// allocation fails (and is counted) instead of exhausting the machine.
const MEMORY_LIMIT_KB: u64 = 4 * 1024 * 1024;
/// Examples printed per failure class (`FLAPSYNTH_FUZZ_EXAMPLES=N` changes it): one per
/// distinct message first.
const EXAMPLES: usize = 10;
/// The case file's name inside its folder, and so the `FILE` of every error line.
const CASE_FILE: &str = "case.toml";

fn env_usize(name: &str) -> Option<usize> {
    std::env::var(name).ok().and_then(|v| v.trim().parse().ok())
}

/// `problems/*.toml`, sorted by name, with their texts.
fn committed_problems() -> Vec<(String, String)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems");
    let mut files: Vec<(String, String)> = fs::read_dir(&dir)
        .expect("problems/ is readable")
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let text = fs::read_to_string(&p).expect("a committed problem is UTF-8");
            (name, text)
        })
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no problems/*.toml");
    files
}

/// A 64-bit mix (splitmix64), so that neighbouring case indexes get unrelated seeds.
fn case_seed(base: u64, index: usize) -> u64 {
    let mut z = base.wrapping_add((index as u64 + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// One finished child process.
struct Ran {
    exit: Exit,
    stdout: String,
    stderr: String,
    elapsed: Duration,
}

/// Run the binary with `args` in `cwd`, its output into files under `io` (a pipe could fill
/// and block it), killing it after `limit`. The address space is limited through `sh`'s
/// `ulimit` where there is a `/bin/sh`.
fn run_binary(args: &[&str], cwd: &Path, io: &Path, limit: Duration) -> Ran {
    let bin = env!("CARGO_BIN_EXE_flapsynth");
    let out_path = io.join("stdout");
    let err_path = io.join("stderr");
    let stdout = fs::File::create(&out_path).unwrap();
    let stderr = fs::File::create(&err_path).unwrap();
    let mut command = if Path::new("/bin/sh").exists() {
        let mut c = Command::new("/bin/sh");
        c.arg("-c")
            .arg(format!(
                "ulimit -v {MEMORY_LIMIT_KB} 2>/dev/null; exec \"$0\" \"$@\""
            ))
            .arg(bin);
        c
    } else {
        Command::new(bin)
    };
    let start = Instant::now();
    let mut child = command
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(stderr)
        .spawn()
        .expect("the flapsynth binary starts");
    let mut pause = Duration::from_millis(1);
    let exit = loop {
        match child.try_wait().expect("wait for the child") {
            Some(status) => break exit_of(status),
            None if start.elapsed() > limit => {
                let _ = child.kill();
                let _ = child.wait();
                break Exit::Hang;
            }
            None => {
                std::thread::sleep(pause);
                pause = (pause * 2).min(Duration::from_millis(20));
            }
        }
    };
    let elapsed = start.elapsed();
    let read = |p: &Path| String::from_utf8_lossy(&fs::read(p).unwrap_or_default()).into_owned();
    Ran {
        exit,
        stdout: read(&out_path),
        stderr: read(&err_path),
        elapsed,
    }
}

fn exit_of(status: std::process::ExitStatus) -> Exit {
    match status.code() {
        Some(0) => Exit::Ok,
        Some(2) => Exit::BadInput,
        Some(3) => Exit::NoFeasible,
        Some(c) => Exit::Other(c),
        None => {
            #[cfg(unix)]
            {
                use std::os::unix::process::ExitStatusExt;
                Exit::Signal(status.signal().unwrap_or(-1))
            }
            #[cfg(not(unix))]
            {
                Exit::Signal(-1)
            }
        }
    }
}

/// Every file under `dir`, relative to it.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = fs::read_dir(&d) else {
            continue;
        };
        for e in entries.filter_map(Result::ok) {
            let p = e.path();
            if p.is_dir() {
                stack.push(p.clone());
            }
            out.push(p.strip_prefix(dir).unwrap_or(&p).to_path_buf());
        }
    }
    out.sort();
    out
}

/// A command's result: how it ended and what is wrong with it.
#[derive(Debug, Clone)]
struct CommandReport {
    exit: Exit,
    failures: Vec<(Class, String)>,
    elapsed: Duration,
}

/// The checks every command shares: panics, signals, hangs, exit codes; on exit 2 the error
/// line (about the case file `text`) and standard output. `allow_no_feasible`: exit 3 is an
/// outcome.
fn common_checks(
    ran: &Ran,
    text: &[u8],
    allow_no_feasible: bool,
    failures: &mut Vec<(Class, String)>,
) {
    let first_line = ran.stderr.lines().next().unwrap_or("").to_string();
    let panicked = ran.stderr.contains("internal error")
        || ran.stderr.contains("panicked")
        || ran.exit == Exit::Other(101);
    if panicked {
        failures.push((Class::Panic, clip(ran.stderr.trim(), 400)));
    }
    match ran.exit {
        Exit::Signal(s) => failures.push((
            Class::AbortOrSignal,
            format!("signal {s}; stderr: {}", clip(ran.stderr.trim(), 300)),
        )),
        Exit::Hang => failures.push((
            Class::Hang,
            format!(
                "killed after {:.0} s; stderr: {}",
                ran.elapsed.as_secs_f64(),
                clip(&first_line, 300)
            ),
        )),
        Exit::Other(c) if c != 101 => failures.push((
            Class::OtherExitCode,
            format!("exit {c}; stderr: {}", clip(ran.stderr.trim(), 300)),
        )),
        Exit::NoFeasible if !allow_no_feasible => failures.push((
            Class::OtherExitCode,
            format!("exit 3; stderr: {}", clip(ran.stderr.trim(), 300)),
        )),
        Exit::BadInput => {
            if !panicked {
                if let Some(f) = check_error_stderr(&ran.stderr, CASE_FILE, text) {
                    failures.push(f);
                }
            }
            if !ran.stdout.is_empty() {
                failures.push((
                    Class::StdoutOnError,
                    format!(
                        "stdout {:?}; stderr: {}",
                        clip(&ran.stdout, 120),
                        clip(&first_line, 200)
                    ),
                ));
            }
        }
        _ => {}
    }
}

/// `analyze FILE --json` in `work` (which holds only the case file, whose content is `text`).
fn analyze(work: &Path, io: &Path, text: &[u8]) -> CommandReport {
    let ran = run_binary(&["analyze", CASE_FILE, "--json"], work, io, ANALYZE_LIMIT);
    let mut failures = Vec::new();
    common_checks(&ran, text, false, &mut failures);
    if ran.exit == Exit::Ok {
        failures.extend(check_json(&ran.stdout, "analyze --json"));
    }
    let written: Vec<PathBuf> = files_under(work)
        .into_iter()
        .filter(|p| p != Path::new(CASE_FILE))
        .collect();
    if !written.is_empty() {
        failures.push((
            Class::OutputLeft,
            format!("analyze wrote {written:?} ({})", ran.exit),
        ));
    }
    CommandReport {
        exit: ran.exit,
        failures,
        elapsed: ran.elapsed,
    }
}

/// `run FILE --out out --quiet` in `work` (which holds only the case file, and `out/`, empty,
/// when `out_exists`; else `out` does not exist yet).
fn run(work: &Path, io: &Path, out_exists: bool, text: &[u8]) -> CommandReport {
    let out = work.join("out");
    if out_exists {
        fs::create_dir(&out).unwrap();
    }
    let ran = run_binary(
        &["run", CASE_FILE, "--out", "out", "--quiet"],
        work,
        io,
        RUN_LIMIT,
    );
    let mut failures = Vec::new();
    common_checks(&ran, text, true, &mut failures);
    let outside: Vec<PathBuf> = files_under(work)
        .into_iter()
        .filter(|p| p != Path::new(CASE_FILE) && !p.starts_with("out"))
        .collect();
    if !outside.is_empty() {
        failures.push((
            Class::OutputLeft,
            format!("run wrote outside --out: {outside:?} ({})", ran.exit),
        ));
    }
    let in_out = files_under(&out);
    match ran.exit {
        Exit::BadInput if (out_exists && !in_out.is_empty()) || (!out_exists && out.exists()) => {
            failures.push((
                Class::OutputLeft,
                format!(
                    "exit 2 left --out ({}; {} entries: {:?}); stderr: {}",
                    if out_exists {
                        "it existed, empty"
                    } else {
                        "it did not exist"
                    },
                    in_out.len(),
                    in_out.iter().take(4).collect::<Vec<_>>(),
                    clip(ran.stderr.lines().next().unwrap_or(""), 200)
                ),
            ));
        }
        Exit::Ok | Exit::NoFeasible => {
            let designs: Vec<&PathBuf> = in_out
                .iter()
                .filter(|p| p.file_name().is_some_and(|n| n == "design.json"))
                .collect();
            if designs.is_empty() && ran.exit == Exit::Ok {
                failures.push((
                    Class::RunWithoutDesignJson,
                    format!("--out holds {in_out:?}"),
                ));
            }
            for d in designs {
                let text = fs::read_to_string(out.join(d)).unwrap_or_default();
                failures.extend(check_json(&text, &format!("out/{}", d.display())));
            }
            if ran.exit == Exit::Ok && !ran.stdout.is_empty() {
                failures.push((
                    Class::QuietPrinted,
                    format!("stdout {:?}", clip(&ran.stdout, 200)),
                ));
            }
        }
        _ => {}
    }
    CommandReport {
        exit: ran.exit,
        failures,
        elapsed: ran.elapsed,
    }
}

/// One case: its identity, its text, and what each command made of it.
#[derive(Debug, Clone)]
struct CaseReport {
    index: usize,
    seed: u64,
    file: String,
    edits: Vec<String>,
    operators: Vec<&'static str>,
    original: Vec<u8>,
    text: Vec<u8>,
    analyze: CommandReport,
    run: Option<CommandReport>,
    run_skipped: Option<String>,
}

fn run_case(
    index: usize,
    base_seed: u64,
    problems: &[(String, String)],
    pool: &Pool,
) -> CaseReport {
    let (file, original) = &problems[index % problems.len()];
    let round = index / problems.len();
    let seed = case_seed(base_seed, index);
    let run_case = round.is_multiple_of(RUN_EVERY);
    // A run case starts from the file with its search budget shrunk (see
    // `mutate::shrink_budget`), so that its run takes a moment in a debug build; `analyze`
    // gets the same text.
    let base = if run_case {
        shrink_budget(original)
    } else {
        original.clone()
    };
    let (text, edits, operators) = if round == 0 {
        (base.as_bytes().to_vec(), Vec::new(), Vec::new())
    } else {
        let m = mutate(base.as_bytes(), &mut StdRng::seed_from_u64(seed), pool);
        (m.text, m.edits, m.operators)
    };
    let dir = tempfile::tempdir().expect("a temporary folder");
    let work = dir.path().join("work");
    let io = dir.path().join("io");
    fs::create_dir(&work).unwrap();
    fs::create_dir(&io).unwrap();
    fs::write(work.join(CASE_FILE), &text).unwrap();
    let mut analyze = analyze(&work, &io, &text);
    // An unmutated committed file must be accepted; its run may find no feasible design
    // within the shrunk budget.
    if round == 0 && analyze.exit != Exit::Ok {
        analyze
            .failures
            .push((Class::OriginalRefused, format!("analyze: {}", analyze.exit)));
    }
    // An error without a key about a file that is not even TOML is told apart from one about
    // a file that is.
    let is_toml = std::str::from_utf8(&text).is_ok_and(|t| t.parse::<toml::Table>().is_ok());
    let split = |report: &mut CommandReport| {
        for (class, _) in &mut report.failures {
            if *class == Class::NoKey && !is_toml {
                *class = Class::NoKeySyntax;
            }
        }
    };
    split(&mut analyze);
    let mut run_skipped = None;
    let run = if run_case && analyze.exit == Exit::Ok {
        // A mutation that raised the budget asks for a long search: not a defect to time.
        match budget_raised(&text) {
            Some(why) => {
                run_skipped = Some(why);
                None
            }
            None => {
                // Odd cases give `run` an existing, empty `--out`; even ones none.
                let mut r = run(&work, &io, index % 2 == 1, &text);
                split(&mut r);
                if round == 0 && !matches!(r.exit, Exit::Ok | Exit::NoFeasible) {
                    r.failures
                        .push((Class::OriginalRefused, format!("run: {}", r.exit)));
                }
                Some(r)
            }
        }
    } else {
        None
    };
    CaseReport {
        index,
        seed,
        file: file.clone(),
        edits,
        operators,
        original: base.into_bytes(),
        text,
        analyze,
        run,
        run_skipped,
    }
}

fn describe_edits(edits: &[String]) -> String {
    if edits.is_empty() {
        "(unmutated)".into()
    } else {
        edits.join("; then ")
    }
}

#[test]
fn mutated_problem_files() {
    let started = Instant::now();
    let problems = committed_problems();
    let texts: Vec<String> = problems.iter().map(|(_, t)| t.clone()).collect();
    let pool = Pool::of(&texts);
    let base_seed = std::env::var("FLAPSYNTH_FUZZ_SEED")
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(BASE_SEED);
    let only: Option<Vec<usize>> = std::env::var("FLAPSYNTH_FUZZ_ONLY")
        .ok()
        .map(|v| v.split(',').filter_map(|s| s.trim().parse().ok()).collect());
    let count = env_usize("FLAPSYNTH_FUZZ_CASES").unwrap_or(DEFAULT_CASES);
    let indexes: Vec<usize> = only.clone().unwrap_or_else(|| (0..count).collect());
    let workers = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(2)
        .clamp(1, 8);
    eprintln!(
        "fuzz: {} cases over {} files, base seed {base_seed}, {workers} workers",
        indexes.len(),
        problems.len()
    );

    let next = AtomicUsize::new(0);
    let reports = Mutex::new(Vec::with_capacity(indexes.len()));
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(&index) = indexes.get(k) else { break };
                let report = run_case(index, base_seed, &problems, &pool);
                reports.lock().unwrap().push(report);
            });
        }
    });
    let mut reports = reports.into_inner().unwrap();
    reports.sort_by_key(|r| r.index);

    if only.is_some() {
        for r in &reports {
            eprintln!(
                "case {} (seed {}) of {}: {}\n--- text ---\n{}\n--- analyze: {} {:?}\n--- run: {:?}",
                r.index,
                r.seed,
                r.file,
                describe_edits(&r.edits),
                String::from_utf8_lossy(&r.text),
                r.analyze.exit,
                r.analyze.failures,
                r.run.as_ref().map(|x| (x.exit, &x.failures)),
            );
        }
    }

    // The outcome table.
    let mut exits: BTreeMap<(Exit, &str), usize> = BTreeMap::new();
    let mut classes: BTreeMap<(Class, &str), usize> = BTreeMap::new();
    // Every failure: (class, its message's signature, case, command, detail).
    let mut all: Vec<(Class, String, &CaseReport, &str, &str)> = Vec::new();
    let mut failing_cases = 0;
    let mut skipped = 0;
    let save_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    let _ = fs::remove_dir_all(&save_dir);
    for r in &reports {
        skipped += usize::from(r.run_skipped.is_some());
        let mut failed = false;
        for (command, c) in [("analyze", Some(&r.analyze)), ("run", r.run.as_ref())] {
            let Some(c) = c else { continue };
            *exits.entry((c.exit, command)).or_default() += 1;
            for (class, detail) in &c.failures {
                failed = true;
                *classes.entry((*class, command)).or_default() += 1;
                all.push((*class, signature(detail), r, command, detail));
            }
        }
        if failed {
            failing_cases += 1;
            let _ = fs::create_dir_all(&save_dir);
            let _ = fs::write(
                save_dir.join(format!("case-{}-{}", r.index, r.file)),
                &r.text,
            );
        }
    }

    let row = |label: &str, a: usize, b: usize| format!("  {label:<34} {a:>8} {b:>8}");
    let mut table = vec![format!("  {:<34} {:>8} {:>8}", "outcome", "analyze", "run")];
    for exit in exits
        .keys()
        .map(|(e, _)| *e)
        .collect::<std::collections::BTreeSet<_>>()
    {
        table.push(row(
            &exit.to_string(),
            exits.get(&(exit, "analyze")).copied().unwrap_or(0),
            exits.get(&(exit, "run")).copied().unwrap_or(0),
        ));
    }
    table.push(row("run skipped (budget raised)", 0, skipped));
    table.push(format!(
        "  {:<34} {:>8} {:>8}",
        "failure class", "analyze", "run"
    ));
    for class in Class::ALL {
        table.push(row(
            class.name(),
            classes.get(&(class, "analyze")).copied().unwrap_or(0),
            classes.get(&(class, "run")).copied().unwrap_or(0),
        ));
    }
    let slowest = reports
        .iter()
        .flat_map(|r| {
            [
                Some((r.analyze.elapsed, "analyze", r)),
                r.run.as_ref().map(|x| (x.elapsed, "run", r)),
            ]
        })
        .flatten()
        .max_by_key(|(t, _, _)| *t);
    eprintln!(
        "fuzz: {} cases, {} run, {} with failures, {:.1} s\n{}",
        reports.len(),
        reports.iter().filter(|r| r.run.is_some()).count(),
        failing_cases,
        started.elapsed().as_secs_f64(),
        table.join("\n")
    );
    if let Some((t, command, r)) = slowest {
        eprintln!(
            "fuzz: slowest: {command} of case {} ({}): {:.2} s",
            r.index,
            r.file,
            t.as_secs_f64()
        );
    }
    let mut operators: BTreeMap<&str, usize> = BTreeMap::new();
    for r in &reports {
        for op in &r.operators {
            *operators.entry(op).or_default() += 1;
        }
    }
    eprintln!("fuzz: edits by operator: {operators:?}");
    eprintln!("fuzz: errors allowed without a line or a key:");
    for exception in checks::FILE_LEVEL_EXCEPTIONS {
        eprintln!("  - {exception}");
    }

    if !all.is_empty() {
        let shown = env_usize("FLAPSYNTH_FUZZ_EXAMPLES").unwrap_or(EXAMPLES);
        let mut text = String::new();
        let mut failed_classes = Vec::new();
        for class in Class::ALL {
            let members: Vec<_> = all.iter().filter(|f| f.0 == class).collect();
            if members.is_empty() {
                continue;
            }
            failed_classes.push(class.name());
            // Distinct messages first (one example each, in case order), then the rest.
            let mut signatures: BTreeMap<&str, usize> = BTreeMap::new();
            let mut chosen = Vec::new();
            for (k, f) in members.iter().enumerate() {
                let seen = signatures.entry(f.1.as_str()).or_default();
                if *seen == 0 && chosen.len() < shown {
                    chosen.push(k);
                }
                *seen += 1;
            }
            for k in 0..members.len() {
                if chosen.len() >= shown {
                    break;
                }
                if !chosen.contains(&k) {
                    chosen.push(k);
                }
            }
            chosen.sort();
            text.push_str(&format!(
                "\n== {} ({} failures, {} distinct messages; {} shown)\n",
                class.name(),
                members.len(),
                signatures.len(),
                chosen.len()
            ));
            for &k in &chosen {
                let (_, _, r, command, detail) = members[k];
                text.push_str(&format!(
                    "    case {} (seed {}) {command} {}: {}\n      {}\n{}      saved: {}\n",
                    r.index,
                    r.seed,
                    r.file,
                    describe_edits(&r.edits),
                    detail,
                    diff(&r.original, &r.text),
                    save_dir
                        .join(format!("case-{}-{}", r.index, r.file))
                        .display()
                ));
            }
            let mut by_count: Vec<(&str, usize)> = signatures.into_iter().collect();
            by_count.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
            text.push_str("    distinct messages (count):\n");
            for (sig, n) in by_count.iter().take(40) {
                text.push_str(&format!("      {n:>6}  {sig}\n"));
            }
            if by_count.len() > 40 {
                text.push_str(&format!("      ... {} more\n", by_count.len() - 40));
            }
        }
        eprintln!("{text}");
        panic!(
            "fuzz: {failing_cases} of {} cases failed in {} class(es): {} (examples above; rerun \
             one with FLAPSYNTH_FUZZ_ONLY=<case>)",
            reports.len(),
            failed_classes.len(),
            failed_classes.join(", ")
        );
    }
}

/// A failure's detail with what varies from case to case blanked: the file location, numbers,
/// and what stands between backticks or quotes, so that failures with one cause share it.
fn signature(detail: &str) -> String {
    // A design.json is named by its report folder, which the case's name sets: leave it out.
    if let (Some(rest), true) = (
        detail.strip_prefix("out/"),
        detail.contains("design.json: "),
    ) {
        if let Some((_, after)) = rest.split_once("design.json: ") {
            return signature(&format!("design.json: {after}"));
        }
    }
    let detail = detail.split("; stderr: ").next().unwrap_or(detail);
    let detail = detail.trim_start_matches("error: ");
    let detail = detail.strip_prefix(CASE_FILE).unwrap_or(detail);
    let mut out = String::new();
    let mut skip_until: Option<char> = None;
    let mut last_digit = false;
    for c in detail.chars() {
        if let Some(end) = skip_until {
            if c == end {
                skip_until = None;
                out.push(c);
            }
            continue;
        }
        match c {
            '`' | '"' | '\'' => {
                out.push(c);
                out.push('_');
                skip_until = Some(c);
                last_digit = false;
            }
            d if d.is_ascii_digit() => {
                if !last_digit {
                    out.push('N');
                }
                last_digit = true;
            }
            _ => {
                out.push(c);
                last_digit = false;
            }
        }
    }
    clip(&out, 160)
}

/// A seeded search run twice gives the same `design.json`, byte for byte, but for the wall
/// time. `seed003_dual_crank` searches with a particle swarm (every random choice follows the
/// file's seed), with its budget reduced (two starts of 8 particles over 10 iterations, each
/// polished) to keep it short.
#[test]
fn a_search_is_deterministic() {
    let original = fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/seed003_dual_crank.toml"),
    )
    .unwrap();
    let text = original
        .replacen("particles = 40", "particles = 8", 1)
        .replacen("iterations = 120", "iterations = 10", 1);
    assert_ne!(text, original, "the budget keys are no longer in the file");
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join(CASE_FILE), &text).unwrap();
    let mut designs = Vec::new();
    for out in ["out1", "out2"] {
        let io = dir.path().join(format!("io_{out}"));
        fs::create_dir(&io).unwrap();
        let ran = run_binary(
            &["run", CASE_FILE, "--out", out, "--quiet"],
            dir.path(),
            &io,
            RUN_LIMIT,
        );
        assert_eq!(ran.exit, Exit::Ok, "run: {}", ran.stderr);
        let design = dir
            .path()
            .join(out)
            .join("seed003_dual_crank")
            .join("design.json");
        let design = fs::read_to_string(&design).unwrap_or_else(|e| panic!("{design:?}: {e}"));
        assert!(design.contains("\"wall_time_s\""), "no wall_time_s");
        designs.push(without_wall_time(&design));
    }
    if designs[0] != designs[1] {
        let differing: Vec<String> = designs[0]
            .lines()
            .zip(designs[1].lines())
            .enumerate()
            .filter(|(_, (a, b))| a != b)
            .take(10)
            .map(|(i, (a, b))| format!("  line {}: {a:?} vs {b:?}", i + 1))
            .collect();
        panic!(
            "two runs of the same seeded search differ beyond wall_time_s:\n{}",
            differing.join("\n")
        );
    }
}
