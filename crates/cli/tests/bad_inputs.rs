//! The corpus of malformed scenarios in `bad_inputs/`: each file's first line says which field
//! its error must name (`# expect: bodies[0].mass_kg`). `roverdyn run` must refuse every one
//! with exit code 2 (or 1 with a clean divergence report), a message naming the file and the
//! field, no panic, nothing that could drive the terminal, and no output left behind.

use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_inputs");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// The field named by the file's `# expect:` line (empty: the whole file).
fn expected_field(file: &Path) -> String {
    let bytes = std::fs::read(file).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    let first = text.lines().next().unwrap_or_default();
    first
        .strip_prefix("# expect:")
        .unwrap_or_else(|| panic!("{}: no `# expect:` line", file.display()))
        .trim()
        .to_string()
}

/// What is wrong with the run of one corpus file, if anything.
fn problem(file: &Path, out: &Path) -> Option<String> {
    let o = Command::new(env!("CARGO_BIN_EXE_roverdyn"))
        .arg("run")
        .arg(file)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    let name = file.file_name().unwrap().to_string_lossy();
    let field = expected_field(file);
    let diverged = o.status.code() == Some(1) && err.contains("diverged");
    if o.status.code() != Some(2) && !diverged {
        return Some(format!("exit code {:?}: {err}", o.status.code()));
    }
    if err.contains("panicked") {
        return Some(format!("panicked: {err}"));
    }
    if !err.contains(name.as_ref()) || !err.contains(&field) {
        return Some(format!(
            "the message does not name the file and `{field}`: {err}"
        ));
    }
    if err.chars().any(|c| c.is_control() && c != '\n') {
        return Some(format!("raw control characters in: {err:?}"));
    }
    let left = std::fs::read_dir(out).map_or(0, |d| d.count());
    if !diverged && left > 0 {
        return Some(format!("{left} files left in the output folder"));
    }
    None
}

#[test]
fn every_bad_input_is_refused_cleanly_naming_the_file_and_the_field() {
    let files = corpus();
    assert!(files.len() >= 100, "the corpus has {} files", files.len());
    let root = std::env::temp_dir().join(format!("roverdyn-bad-inputs-{}", std::process::id()));
    let failures: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let stem = f.file_stem().unwrap().to_string_lossy().into_owned();
            problem(f, &root.join(&stem)).map(|p| format!("{stem}: {p}"))
        })
        .collect();
    let _ = std::fs::remove_dir_all(&root);
    assert!(
        failures.is_empty(),
        "{} of {} bad inputs misbehaved:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}
