//! roverdyn-io: the one way roverdyn writes a file, atomically.
//!
//! A reader never sees a half-written output: each file is written to a temporary sibling,
//! flushed to disk and renamed over the target; on failure the temporary file is removed.

pub mod names;

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {source}")]
pub struct OutputError {
    /// The file or folder that failed.
    pub path: PathBuf,
    /// What the operating system said.
    #[source]
    pub source: io::Error,
}

/// Writes what `write` produces to `path` atomically (temporary sibling, fsync, rename).
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), OutputError> {
    let err = |source| OutputError {
        path: path.to_path_buf(),
        source,
    };
    let file_name = path
        .file_name()
        .ok_or_else(|| err(io::Error::other("not a file path")))?;
    let tmp = path.with_file_name(format!(
        ".{}.tmp-{}",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut out = BufWriter::new(File::create(&tmp)?);
        write(&mut out)?;
        let file = out.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(err)
}

/// Writes `bytes` to `path` atomically.
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_atomic(path, |out| out.write_all(bytes))
}

/// Creates the folder `dir` and its parents if needed.
pub fn ensure_dir(dir: &Path) -> Result<(), OutputError> {
    fs::create_dir_all(dir).map_err(|source| OutputError {
        path: dir.to_path_buf(),
        source,
    })
}

/// The largest text input read (a scenario, a soil or bond-graph file): 64 MiB, far more than
/// any such file needs.
pub const MAX_INPUT_TEXT_BYTES: u64 = 64 << 20;

/// Reads the text input `path`, refusing anything but a regular file of at most
/// [`MAX_INPUT_TEXT_BYTES`] first, so a device (`/dev/zero`), a pipe or a huge file given as an
/// input is an error instead of a hang or an exhausted memory.
pub fn read_input_text(path: &Path) -> io::Result<String> {
    let meta = fs::metadata(path)?;
    if !meta.is_file() {
        return Err(io::Error::other(
            "not a regular file (a device, pipe or folder)",
        ));
    }
    if meta.len() > MAX_INPUT_TEXT_BYTES {
        return Err(io::Error::other(format!(
            "{} bytes, more than the {MAX_INPUT_TEXT_BYTES} an input file may have",
            meta.len()
        )));
    }
    fs::read_to_string(path)
}

/// Creates the folder `dir` if needed and checks that a file can be created in it, so a run
/// whose outputs could not be written fails before it starts.
pub fn ensure_writable_dir(dir: &Path) -> Result<(), OutputError> {
    ensure_dir(dir)?;
    let probe = dir.join(format!(".roverdyn-write-probe-{}", std::process::id()));
    let created = File::create(&probe).map_err(|source| OutputError {
        path: dir.to_path_buf(),
        source,
    });
    let _ = fs::remove_file(&probe);
    created.map(drop)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_and_folders_are_not_read_as_inputs() {
        for path in ["/dev/zero", "/tmp"] {
            let e = read_input_text(Path::new(path)).unwrap_err().to_string();
            assert!(e.contains("not a regular file"), "{path}: {e}");
        }
    }

    #[test]
    fn a_folder_where_no_file_can_be_made_is_refused_before_the_run() {
        // /proc exists and is a folder, but nobody, not even root, can create files in it.
        let err = ensure_writable_dir(Path::new("/proc")).unwrap_err();
        assert_eq!(err.path, Path::new("/proc"));
        let dir = std::env::temp_dir().join(format!("roverdyn-io-probe-{}", std::process::id()));
        ensure_writable_dir(&dir).unwrap();
        assert_eq!(
            fs::read_dir(&dir).unwrap().count(),
            0,
            "the probe is removed"
        );
        fs::remove_dir(&dir).unwrap();
    }

    #[test]
    fn writes_whole_files_and_leaves_no_temporary_behind() {
        let dir = std::env::temp_dir().join(format!("roverdyn-io-{}", std::process::id()));
        ensure_dir(&dir).unwrap();
        let path = dir.join("a.txt");
        write_bytes_atomic(&path, b"first").unwrap();
        write_bytes_atomic(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        let failing = write_atomic(&dir.join("b.txt"), |_| Err(io::Error::other("disk full")));
        assert!(failing.unwrap_err().to_string().contains("b.txt"));
        assert!(!dir.join("b.txt").exists());
        let names: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("a.txt")]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_folder_is_reported_with_the_path() {
        let err =
            write_bytes_atomic(Path::new("/nonexistent-roverdyn-dir/x.csv"), b"").unwrap_err();
        assert!(err.to_string().contains("/nonexistent-roverdyn-dir/x.csv"));
    }
}
