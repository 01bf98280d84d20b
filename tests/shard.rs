//! Sharded runs through the binary: `flapsynth run FILE --shard I/N` on every shard and
//! `flapsynth merge` give the report folder an unsharded `flapsynth run FILE` writes, file for
//! file and byte for byte (but for the search's wall time), for every kind of parallel stage
//! and for shard counts above the stages' unit counts; and bad shards, bad sets and bad
//! `--shard` values are refused on one line, exit code 2, with nothing written.

mod common;

use common::{committed, edited, failure_line, flapsynth, without_wall_time};
use std::fs;
use std::path::{Path, PathBuf};

/// A temporary folder holding the problem `text` as `<name>.toml`; returns the folder and the
/// file's path.
fn problem_in_temp(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join(format!("{name}.toml"));
    fs::write(&file, text).unwrap();
    (dir, file)
}

fn run(args: &[&str]) -> (Option<i32>, String) {
    let out = flapsynth(args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    (out.status.code(), stderr)
}

/// The files of `folder` (names sorted, hidden ones included).
fn files_of(folder: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(folder)
        .unwrap_or_else(|e| panic!("{}: {e}", folder.display()))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Every file of `merged` is byte-identical to the same file of `whole` (the wall time
/// blanked), and the two hold the same files.
fn assert_same_folder(whole: &Path, merged: &Path) {
    let names = files_of(whole);
    assert_eq!(names, files_of(merged), "the folders hold other files");
    assert!(names.iter().any(|n| n == "design.json"), "{names:?}");
    for name in names {
        let (a, b) = (
            fs::read(whole.join(&name)).unwrap(),
            fs::read(merged.join(&name)).unwrap(),
        );
        if a == b {
            continue;
        }
        let blanked = |bytes: &[u8]| without_wall_time(&String::from_utf8_lossy(bytes));
        assert!(
            matches!(name.as_str(), "design.json" | "report.md" | "report.html"),
            "{name} differs"
        );
        assert_eq!(
            blanked(&a),
            blanked(&b),
            "{name} differs beyond the wall time"
        );
    }
}

/// The unit count of every stage of a set's shard files, and the results they hold in all.
fn stage_units(shards: &Path) -> Vec<(String, u64, u64)> {
    let mut totals: Vec<(String, u64, u64)> = Vec::new();
    for name in files_of(shards) {
        let text = fs::read_to_string(shards.join(name)).unwrap();
        let file: serde_json::Value = serde_json::from_str(&text).unwrap();
        for (stage, slice) in file["stages"].as_object().unwrap() {
            let units = slice["units"].as_u64().unwrap();
            let held = slice["results"].as_array().unwrap().len() as u64;
            match totals.iter_mut().find(|t| &t.0 == stage) {
                Some(t) => {
                    assert_eq!(t.1, units, "{stage}: every shard counts the same units");
                    t.2 += held;
                }
                None => totals.push((stage.clone(), units, held)),
            }
        }
    }
    totals
}

/// The problem `text` (named `name` inside) run whole and in `counts` shards, each set merged:
/// every merge writes the whole run's folder, with its exit code (`code`). `stage` is the
/// stage the problem is there for: its units are asserted to be spread over the shards.
fn assert_sharding_is_invisible(name: &str, text: &str, stage: &str, counts: &[usize], code: i32) {
    let (dir, file) = problem_in_temp(name, text);
    let file = file.to_str().unwrap();
    let root = dir.path();
    let whole = root.join("whole");
    let (status, stderr) = run(&["run", file, "--out", whole.to_str().unwrap(), "--quiet"]);
    assert_eq!(status, Some(code), "whole run: {stderr}");
    for &count in counts {
        let shards = root.join(format!("shards-{count}"));
        for index in 0..count {
            let shard = format!("{index}/{count}");
            let out = flapsynth(&[
                "run",
                file,
                "--shard",
                &shard,
                "--out",
                shards.to_str().unwrap(),
            ]);
            assert_eq!(
                out.status.code(),
                Some(0),
                "shard {shard}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let expected = shards.join(format!("{name}.shard-{index}-of-{count}.json"));
            assert_eq!(
                String::from_utf8_lossy(&out.stdout).trim(),
                format!("wrote {}", expected.display())
            );
        }
        let units = stage_units(&shards);
        let of_stage = units.iter().find(|u| u.0 == stage).unwrap();
        assert!(of_stage.1 > 0, "{name} has no {stage} units: {units:?}");
        for (s, total, held) in &units {
            assert_eq!(total, held, "{s}: the shards hold every unit once");
        }
        let merged = root.join(format!("merged-{count}"));
        let (status, stderr) = run(&[
            "merge",
            shards.to_str().unwrap(),
            "--out",
            merged.to_str().unwrap(),
        ]);
        assert_eq!(status, Some(code), "merge of {count}: {stderr}");
        assert_same_folder(&whole.join(name), &merged.join(name));
    }
}

/// The largest unit count of any stage of `name`'s shards of 1.
fn most_units(name: &str, text: &str) -> usize {
    let (dir, file) = problem_in_temp(name, text);
    let shards = dir.path().join("one");
    let (status, stderr) = run(&[
        "run",
        file.to_str().unwrap(),
        "--shard",
        "0/1",
        "--out",
        shards.to_str().unwrap(),
    ]);
    assert_eq!(status, Some(0), "{stderr}");
    stage_units(&shards)
        .iter()
        .map(|u| u.1 as usize)
        .max()
        .unwrap()
}

/// 1, 2 and 3 shards, and one more shard than the largest stage has units (so that some
/// shards hold nothing of it).
fn counts_for(name: &str, text: &str) -> Vec<usize> {
    vec![1, 2, 3, most_units(name, text) + 1]
}

/// The spring wing's `[map]`, shrunk to five pitch phases by four frequencies (five lines
/// across the frequency axis, each refined by golden section).
#[test]
fn a_sharded_map_is_the_whole_map() {
    let text = committed("seed004_spring_wing.toml");
    let cut = text
        .find("# The thesis's sweep")
        .expect("the file has its map");
    let text = format!(
        "{}\n[map]\nx = {{ key = \"pitch_phase_deg\", from = -180.0, to = 180.0, count = 5 }}\n\
         y = {{ key = \"torque_frequency_hz\", from = 0.5, to = 0.8, count = 4 }}\n",
        &text[..cut]
    );
    let counts = counts_for("seed004_spring_wing", &text);
    assert_sharding_is_invisible("seed004_spring_wing", &text, "map", &counts, 0);
}

/// Seed 002's eight `[[unfold_sweep]]`s, 31 values in all.
#[test]
fn sharded_unfold_sweeps_are_the_whole_sweeps() {
    let text = committed("seed002_unfolding.toml");
    let counts = counts_for("seed002_unfolding", &text);
    assert_sharding_is_invisible("seed002_unfolding", &text, "unfold_sweep", &counts, 0);
}

/// The safe-zone chart, shrunk to two frequencies by three tail elevations over 4 s flights.
#[test]
fn a_sharded_safe_zone_chart_is_the_whole_chart() {
    let text = edited(
        &committed("seed003_safe_zone.toml"),
        &[
            ("duration_s = 10.0", "duration_s = 4.0"),
            ("judge_window_s = 4.0", "judge_window_s = 2.0"),
            (
                "frequencies_hz = [0, 2, 4, 6, 8, 10, 12]",
                "frequencies_hz = [2, 6]",
            ),
            (
                "tail_elevations_deg = [-20, -10, 0, 10, 20, 30, 40, 50, 60, 70]",
                "tail_elevations_deg = [-10, 20, 50]",
            ),
        ],
    );
    assert_sharding_is_invisible("seed003_safe_zone", &text, "safe_zone", &[1, 2, 3, 7], 0);
}

/// The single crank's search (four starts) and `[tolerance]`, shrunk to 20 builds (and 10
/// central-difference sides, two for each of its five lengths).
#[test]
fn sharded_tolerance_builds_are_the_whole_analysis() {
    let text = edited(
        &committed("seed003_single_crank.toml"),
        &[
            ("samples = 4000", "samples = 20"),
            ("starts = 16", "starts = 4"),
        ],
    );
    assert_sharding_is_invisible(
        "seed003_single_crank",
        &text,
        "tolerance_builds",
        &[1, 2, 3, 21],
        0,
    );
}

/// Seed 000's operating-point sweep: five speeds, five angles of attack, five frequencies.
#[test]
fn a_sharded_sweep_is_the_whole_sweep() {
    let text = committed("seed000_bat_lift.toml");
    assert_sharding_is_invisible("seed000_bat_lift", &text, "sweep", &[1, 2, 3, 16], 0);
}

/// A problem without a parallel stage still gets its shard files (without units), and the
/// merge renders the report; an infeasible nominal design exits 3 from the merge as from the
/// run.
#[test]
fn a_problem_without_parallel_stages_merges_to_its_report() {
    let text = committed("seed003_linkage.toml");
    let name = "seed003_linkage";
    let (dir, file) = problem_in_temp(name, &text);
    let shards = dir.path().join("shards");
    for shard in ["0/2", "1/2"] {
        let (status, stderr) = run(&[
            "run",
            file.to_str().unwrap(),
            "--shard",
            shard,
            "--out",
            shards.to_str().unwrap(),
        ]);
        assert_eq!(status, Some(0), "{stderr}");
    }
    assert!(stage_units(&shards).iter().all(|u| u.1 == 0 && u.2 == 0));
    let whole = dir.path().join("whole");
    let (code, stderr) = run(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        whole.to_str().unwrap(),
        "--quiet",
    ]);
    let merged = dir.path().join("merged");
    let (merge_code, merge_stderr) = run(&[
        "merge",
        shards.to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ]);
    assert_eq!(merge_code, code, "{stderr} / {merge_stderr}");
    assert_same_folder(&whole.join(name), &merged.join(name));

    // With a constraint the nominal design breaks, both exit 3 and still match.
    let infeasible = format!(
        "{text}\n[[constraints]]\nkind = \"transmission_angle\"\nmin_deg = 89\nmax_deg = 91\n"
    );
    let (dir, file) = problem_in_temp(name, &infeasible);
    let shards = dir.path().join("shards");
    let (status, stderr) = run(&[
        "run",
        file.to_str().unwrap(),
        "--shard",
        "0/1",
        "--out",
        shards.to_str().unwrap(),
    ]);
    assert_eq!(
        status,
        Some(0),
        "a shard exits 0 even for an infeasible design: {stderr}"
    );
    let whole = dir.path().join("whole");
    let merged = dir.path().join("merged");
    assert_eq!(
        run(&[
            "run",
            file.to_str().unwrap(),
            "--out",
            whole.to_str().unwrap(),
            "--quiet"
        ])
        .0,
        Some(3)
    );
    assert_eq!(
        run(&[
            "merge",
            shards.to_str().unwrap(),
            "--out",
            merged.to_str().unwrap()
        ])
        .0,
        Some(3)
    );
    assert_same_folder(&whole.join(name), &merged.join(name));
}

/// Writes the shards `indices` of `count` of the problem `text` (named `name`) into `shards`.
fn write_shards(file: &Path, shards: &Path, indices: &[usize], count: usize) {
    for index in indices {
        let shard = format!("{index}/{count}");
        let (status, stderr) = run(&[
            "run",
            file.to_str().unwrap(),
            "--shard",
            &shard,
            "--out",
            shards.to_str().unwrap(),
        ]);
        assert_eq!(status, Some(0), "{stderr}");
    }
}

/// A merge of `shards` that must fail: exit 2, one line containing every one of `needles`,
/// and no report folder (nor its `--out`) written.
fn assert_merge_refused(shards: &Path, needles: &[&str], what: &str) {
    let out_root = shards.parent().unwrap().join(format!("out-{what}"));
    let output = flapsynth(&[
        "merge",
        shards.to_str().unwrap(),
        "--out",
        out_root.to_str().unwrap(),
    ]);
    let line = failure_line(&output, what);
    for needle in needles {
        assert!(line.contains(needle), "{what}: {needle:?} not in {line:?}");
    }
    assert!(
        !out_root.exists(),
        "{what}: {} was written",
        out_root.display()
    );
}

#[test]
fn incomplete_or_mixed_shard_sets_are_refused() {
    let name = "seed003_linkage";
    let (dir, file) = problem_in_temp(name, &committed("seed003_linkage.toml"));
    let root = dir.path();

    let missing = root.join("missing");
    write_shards(&file, &missing, &[0, 2], 3);
    assert_merge_refused(
        &missing,
        &[
            "shard 1 of 3 is missing",
            &format!("{name}.shard-1-of-3.json"),
        ],
        "missing",
    );

    let duplicated = root.join("duplicated");
    write_shards(&file, &duplicated, &[0, 1], 2);
    fs::copy(
        duplicated.join(format!("{name}.shard-0-of-2.json")),
        duplicated.join("copy.shard-0-of-2.json"),
    )
    .unwrap();
    assert_merge_refused(
        &duplicated,
        &["copy.shard-0-of-2.json", "both shard 0 of 2"],
        "duplicated",
    );

    let mixed_counts = root.join("mixed_counts");
    write_shards(&file, &mixed_counts, &[0], 2);
    write_shards(&file, &mixed_counts, &[1], 3);
    assert_merge_refused(
        &mixed_counts,
        &["shard-1-of-3.json", "is a shard of 3 shards"],
        "counts",
    );

    let two_problems = root.join("two_problems");
    write_shards(&file, &two_problems, &[0, 1], 2);
    let other_text = committed("seed003_linkage.toml").replacen(
        &format!("name = \"{name}\""),
        "name = \"another_linkage\"",
        1,
    );
    assert_ne!(other_text, committed("seed003_linkage.toml"));
    let other = root.join("another_linkage.toml");
    fs::write(&other, other_text).unwrap();
    write_shards(&other, &two_problems, &[0, 1], 2);
    assert_merge_refused(
        &two_problems,
        &[
            "another_linkage.shard-",
            "merge one problem's shards at a time",
        ],
        "two problems",
    );

    let corrupt = root.join("corrupt");
    write_shards(&file, &corrupt, &[0, 1], 2);
    let victim = corrupt.join(format!("{name}.shard-1-of-2.json"));
    let text = fs::read_to_string(&victim).unwrap();
    fs::write(&victim, &text[..text.len() / 2]).unwrap();
    assert_merge_refused(
        &corrupt,
        &["shard-1-of-2.json", "is not a flapsynth shard file"],
        "corrupt",
    );

    // A shard whose block is not its own (its first unit moved) is refused too.
    let edited_block = root.join("edited_block");
    write_shards(&file, &edited_block, &[0, 1], 2);
    let victim = edited_block.join(format!("{name}.shard-1-of-2.json"));
    let text = fs::read_to_string(&victim).unwrap();
    let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
    value["stages"]["sweep"]["units"] = serde_json::json!(4);
    fs::write(&victim, value.to_string()).unwrap();
    assert_merge_refused(
        &edited_block,
        &["shard-1-of-2.json", "is not a whole shard"],
        "block",
    );

    let empty = root.join("empty");
    fs::create_dir(&empty).unwrap();
    assert_merge_refused(&empty, &["holds no shard file"], "empty");
}

#[test]
fn bad_shard_arguments_are_refused_before_any_work() {
    let name = "seed003_linkage";
    let (dir, file) = problem_in_temp(name, &committed("seed003_linkage.toml"));
    for (shard, needle) in [
        ("3/3", "I must be below N"),
        ("0/0", "N must be from 1"),
        ("x", "is not I/N"),
        ("1/x", "whole numbers"),
        ("0/10001", "N must be from 1 to 10000"),
    ] {
        let out_root = dir.path().join("never");
        let output = flapsynth(&[
            "run",
            file.to_str().unwrap(),
            "--shard",
            shard,
            "--out",
            out_root.to_str().unwrap(),
        ]);
        let line = failure_line(&output, shard);
        assert!(line.contains("--shard"), "{shard}: {line}");
        assert!(line.contains(needle), "{shard}: {line}");
        assert!(!out_root.exists(), "{shard}: something was written");
    }

    // A file that is not a shard at the shard file's place is never replaced.
    let shards = dir.path().join("shards");
    fs::create_dir(&shards).unwrap();
    let place = shards.join(format!("{name}.shard-0-of-1.json"));
    fs::write(&place, "my notes").unwrap();
    let output = flapsynth(&[
        "run",
        file.to_str().unwrap(),
        "--shard",
        "0/1",
        "--out",
        shards.to_str().unwrap(),
    ]);
    let line = failure_line(&output, "occupied");
    assert!(line.contains("is not a flapsynth shard file"), "{line}");
    assert_eq!(fs::read_to_string(&place).unwrap(), "my notes");
    assert_eq!(files_of(&shards), vec![format!("{name}.shard-0-of-1.json")]);

    // A shard file flapsynth wrote is replaced by the next run of that shard.
    fs::remove_file(&place).unwrap();
    write_shards(&file, &shards, &[0], 1);
    write_shards(&file, &shards, &[0], 1);
    assert_eq!(files_of(&shards), vec![format!("{name}.shard-0-of-1.json")]);
}
