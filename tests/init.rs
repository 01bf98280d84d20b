//! `flapsynth init`: every kind's starter, written by the command line, is a problem file the
//! tool accepts as it stands, named as asked, and the one the library holds.

use flapsynth::problem::templates::{starter, STARTERS};
use std::process::Command;

fn flapsynth(args: &[&str], dir: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_flapsynth"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn every_starter_is_written_and_analyses_as_it_stands() {
    let dir = tempfile::tempdir().unwrap();
    for (kind, _) in STARTERS {
        let name = format!("first_{kind}");
        let out = flapsynth(&["init", kind, &name], dir.path());
        assert_eq!(out.status.code(), Some(0), "{kind}: {out:?}");
        let file = dir.path().join(format!("{name}.toml"));
        let written = std::fs::read_to_string(&file).unwrap();
        assert_eq!(written, starter(kind, Some(&name)).unwrap().1, "{kind}");
        let analysed = flapsynth(&["analyze", &format!("{name}.toml"), "--json"], dir.path());
        assert_eq!(analysed.status.code(), Some(0), "{kind}: {analysed:?}");
        let json: serde_json::Value = serde_json::from_slice(&analysed.stdout).unwrap();
        assert!(
            json["constraints"]
                .as_array()
                .is_some_and(|c| !c.is_empty()),
            "{kind}"
        );
    }
    // The default name, in a folder given by --out.
    let sub = dir.path().join("designs");
    std::fs::create_dir(&sub).unwrap();
    let out = flapsynth(&["init", "linkage", "--out", "designs"], dir.path());
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert!(sub.join("my_linkage.toml").is_file());
}
