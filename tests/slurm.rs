//! The Slurm job scripts of `deploy/slurm/` on a running Slurm: a small study submitted with
//! `submit.sh` as a job array of shards and merged after it gives the report folder an
//! unsharded `flapsynth run` writes, file for file (the search's wall time blanked).
//!
//! Skipped, saying why, where `sbatch` is not on the `PATH` or `scontrol ping` finds no
//! controller. `deploy/slurm/local/start.sh` starts a single-node Slurm on this machine; when
//! `SLURM_CONF` is not set, the test looks for the configuration that script writes.

mod common;

use common::without_wall_time;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// The longest the test waits for the merged report folder.
const MERGE_TIMEOUT: Duration = Duration::from_secs(120);
/// Shards the study is split into.
const SHARDS: usize = 3;

/// The configuration Slurm's commands should read: `SLURM_CONF` when set, else the one
/// `deploy/slurm/local/start.sh` writes by default when it is there, else Slurm's own default.
fn slurm_conf() -> Option<PathBuf> {
    if std::env::var_os("SLURM_CONF").is_some() {
        return None;
    }
    let temporary = std::env::var_os("TMPDIR").map_or_else(|| PathBuf::from("/tmp"), PathBuf::from);
    let local = temporary.join("flapsynth-slurm-local/slurm.conf");
    local.is_file().then_some(local)
}

/// A Slurm command reading the configuration [`slurm_conf`] picks.
fn slurm_command(program: &str) -> Command {
    let mut command = Command::new(program);
    if let Some(conf) = slurm_conf() {
        command.env("SLURM_CONF", conf);
    }
    command
}

/// Why the test cannot run here, if it cannot.
fn slurm_missing() -> Option<String> {
    match slurm_command("sbatch").arg("--version").output() {
        Err(e) => return Some(format!("sbatch is not on the PATH ({e})")),
        Ok(o) if !o.status.success() => return Some("sbatch --version failed".to_string()),
        Ok(_) => {}
    }
    match slurm_command("scontrol").arg("ping").output() {
        Err(e) => Some(format!("scontrol cannot run ({e})")),
        Ok(o) => {
            let said = String::from_utf8_lossy(&o.stdout);
            if o.status.success() && said.contains("is UP") {
                None
            } else {
                Some(format!(
                    "scontrol ping finds no controller: {}{}",
                    said.trim(),
                    String::from_utf8_lossy(&o.stderr).trim()
                ))
            }
        }
    }
}

/// Every file under `folder`, as paths relative to it, sorted.
fn files_under(folder: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut pending = vec![folder.to_path_buf()];
    while let Some(dir) = pending.pop() {
        for entry in fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else {
                found.push(path.strip_prefix(folder).unwrap().to_path_buf());
            }
        }
    }
    found.sort();
    found
}

/// Each job's output file, for a failure message.
fn job_logs(dir: &Path) -> String {
    let Ok(entries) = fs::read_dir(dir) else {
        return format!("(no log directory {})", dir.display());
    };
    let mut logs: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
    logs.sort();
    logs.iter()
        .map(|p| {
            format!(
                "--- {}\n{}",
                p.display(),
                fs::read_to_string(p).unwrap_or_default()
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn a_study_sharded_on_slurm_merges_into_the_unsharded_report() {
    if let Some(why) = slurm_missing() {
        println!("skipped: {why}");
        return;
    }
    let bin = env!("CARGO_BIN_EXE_flapsynth");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let problem = dir.path().join("seed003_single_crank.toml");
    let text = common::edited(
        &common::committed("seed003_single_crank.toml"),
        &[("samples = 4000", "samples = 40")],
    );
    fs::write(&problem, text).unwrap();
    let (shards, sharded, unsharded, logs) = (
        dir.path().join("shards"),
        dir.path().join("sharded"),
        dir.path().join("unsharded"),
        dir.path().join("logs"),
    );

    let mut submit = slurm_command("bash");
    let submitted = submit
        .arg(root.join("deploy/slurm/submit.sh"))
        .arg(&problem)
        .arg(SHARDS.to_string())
        .arg(&shards)
        .arg(&sharded)
        .current_dir(dir.path())
        .env("FLAPSYNTH", bin)
        .env("LOG_DIR", &logs)
        .env("CPUS_PER_TASK", "1")
        .env("MEM", "1G")
        .env("MERGE_CPUS", "1")
        .env("MERGE_MEM", "1G")
        .output()
        .unwrap();
    assert!(
        submitted.status.success(),
        "submit.sh failed: {}{}",
        String::from_utf8_lossy(&submitted.stdout),
        String::from_utf8_lossy(&submitted.stderr)
    );

    // The unsharded run while the jobs run: 0, or 3 for an infeasible design, both with a report.
    let run = Command::new(bin)
        .arg("run")
        .arg(&problem)
        .arg("--out")
        .arg(&unsharded)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(
        matches!(run.status.code(), Some(0 | 3)),
        "the unsharded run failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );

    // The merge writes its folder aside and renames it into place: once there, it is whole.
    let merged = sharded.join("seed003_single_crank");
    let started = Instant::now();
    while !merged.is_dir() {
        assert!(
            started.elapsed() < MERGE_TIMEOUT,
            "no merged report folder {} after {MERGE_TIMEOUT:?}; the jobs' logs:\n{}",
            merged.display(),
            job_logs(&logs)
        );
        std::thread::sleep(Duration::from_millis(500));
    }

    let expected = unsharded.join("seed003_single_crank");
    let files = files_under(&expected);
    assert!(
        files.iter().any(|f| f == Path::new("design.json")),
        "the unsharded report has no design.json"
    );
    assert_eq!(
        files_under(&merged),
        files,
        "the merged folder holds other files than the unsharded one"
    );
    for file in &files {
        let (want, got) = (
            fs::read(expected.join(file)).unwrap(),
            fs::read(merged.join(file)).unwrap(),
        );
        if want == got {
            continue;
        }
        let (want, got) = (
            without_wall_time(&String::from_utf8_lossy(&want)),
            without_wall_time(&String::from_utf8_lossy(&got)),
        );
        if want != got {
            let first = want
                .lines()
                .zip(got.lines())
                .position(|(a, b)| a != b)
                .map_or_else(
                    || "their lengths".to_string(),
                    |k| format!("line {}", k + 1),
                );
            panic!(
                "{} differs between the merged and the unsharded report (first at {first})",
                file.display()
            );
        }
    }
}

#[test]
fn the_wall_time_is_all_that_is_blanked() {
    let json = "  \"seed\": 3,\n  \"wall_time_s\": 1.25,\n  \"x\": 1";
    assert_eq!(
        without_wall_time(json),
        "  \"seed\": 3,\n  \"wall_time_s\": <blanked>,\n  \"x\": 1"
    );
    let markdown = "| evaluations | 812 |\n| wall time | 1.029 s |";
    assert_eq!(
        without_wall_time(markdown),
        "| evaluations | 812 |\nwall time: <blanked>"
    );
    assert_ne!(
        without_wall_time("| wall time | 1.0 s |\n| feasible | yes |"),
        without_wall_time("| wall time | 2.0 s |\n| feasible | no |")
    );
}
