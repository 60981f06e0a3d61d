//! Determinism: every example's `timeseries.csv` has the SHA-256 committed in
//! `determinism.sha256` beside this file, so a change that moves any number by one bit is seen.
//! An example is run by the command its header names: `roverdyn traverse` for the traverse
//! examples (a `run` that also writes `traverse.json`, and ends early only when stuck, which
//! the hash would show), `roverdyn run` for the others. The same runs then check that each
//! completed and closed its energy audit (`example_audit`) and the result numbers the
//! examples' headers state (`header_claims`).

mod common;
mod example_audit;
mod header_claims;

use common::repo;
use sha2::{Digest, Sha256};
use std::path::Path;
use std::process::Command;

/// `(hash, example)` pairs of `determinism.sha256` (`sha256sum` format).
fn committed_hashes() -> Vec<(String, String)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/determinism.sha256");
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let (hash, name) = l.split_once("  ").expect("`HASH  NAME` lines");
            (hash.to_string(), name.to_string())
        })
        .collect()
}

/// The subcommand and its quiet flag for `example`: the one its header tells the reader to run.
fn command_for(example: &Path) -> [&'static str; 2] {
    let text = std::fs::read_to_string(example).unwrap();
    if text.contains("`roverdyn traverse") {
        ["traverse", "--json"]
    } else {
        ["run", "--quiet"]
    }
}

fn hash_of_run(example: &Path, out: &Path) -> String {
    let [command, quiet] = command_for(example);
    let o = Command::new(env!("CARGO_BIN_EXE_roverdyn"))
        .arg(command)
        .arg(example)
        .arg("--out")
        .arg(out)
        .arg(quiet)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{}: {err}", example.display());
    // The examples are written to be stable: no pre-run warning may fire for them.
    assert!(!err.contains("warning"), "{}: {err}", example.display());
    // What the run printed, for the header claims on its report lines.
    std::fs::write(out.join("stdout.txt"), &o.stdout).unwrap();
    let bytes = std::fs::read(out.join("timeseries.csv")).unwrap();
    Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn every_example_reproduces_its_committed_time_series_hash() {
    let committed = committed_hashes();
    // Every mechanism example is listed, so a new one cannot slip past without a hash.
    let mut examples: Vec<String> = std::fs::read_dir(repo().join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .filter(|p| std::fs::read_to_string(p).unwrap().contains("[[bodies]]"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    examples.sort();
    let listed: Vec<String> = committed.iter().map(|(_, n)| n.clone()).collect();
    assert_eq!(
        listed, examples,
        "determinism.sha256 must list every mechanism example"
    );
    let out = std::env::temp_dir().join(format!("roverdyn-determinism-{}", std::process::id()));
    let mut moved = Vec::new();
    for (expected, name) in &committed {
        let file = repo().join("examples").join(format!("{name}.toml"));
        let got = hash_of_run(&file, &out.join(name));
        if &got != expected {
            moved.push(format!("{got}  {name} (committed {expected})"));
        }
    }
    assert!(
        moved.is_empty(),
        "the time series of these examples changed:\n{}\nIf the change is intended, put the new \
         hashes into crates/cli/tests/determinism.sha256 and say in the commit message why the \
         numbers moved.",
        moved.join("\n")
    );
    for (_, name) in &committed {
        example_audit::check(name, &out.join(name));
        header_claims::check(name, &out.join(name));
    }
    std::fs::remove_dir_all(&out).unwrap();
}
