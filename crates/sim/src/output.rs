//! Run outputs: the sampled time series and the summary, written atomically.
//!
//! A reader never sees a half-written file: each file is written to a temporary sibling, flushed
//! to disk and renamed over the target. A run that stops early (divergence, a signal) still
//! writes what it sampled so far. During a run the [`crate::recorder`]s write; these functions
//! write a whole series or value at once.
//!
//! How "written as produced" and "atomic" combine: a [`CsvFile`] streams its rows into the
//! hidden temporary sibling (`.NAME.tmp-PID`) and pushes them to disk at least every
//! [`CsvFile::FLUSH_INTERVAL`] of wall time, but shows the file under its final name only when
//! it is committed. A run ended by SIGINT or SIGTERM commits as usual; a run killed outright
//! (SIGKILL, power loss) leaves its rows up to the last flush in the hidden sibling, where they
//! can be recovered, and never a truncated file under the final name.

use serde::Serialize;
use std::fs::{self, File};
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A table of sampled signals: one column name per signal, one row per sample time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeSeries {
    /// Column names; the first is always `t`.
    pub columns: Vec<String>,
    /// Rows of `columns.len()` values each.
    pub rows: Vec<Vec<f64>>,
}

impl TimeSeries {
    /// An empty series with these columns.
    pub fn new(columns: Vec<String>) -> Self {
        Self {
            columns,
            rows: Vec::new(),
        }
    }

    /// The values of column `name`, if it exists.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

pub use roverdyn_io::{OutputError, ensure_dir, ensure_writable_dir, write_atomic};

/// A CSV file written row by row into a temporary sibling and renamed over the target at the
/// end. Fields are quoted where a name needs it (a comma, a quote, a line break), so no name
/// can break a column; numbers use Rust's shortest round-trip form, so the file reproduces the
/// simulated values bit for bit.
pub struct CsvFile {
    path: PathBuf,
    tmp: PathBuf,
    writer: Option<csv::Writer<BufWriter<File>>>,
    field: String,
    flush_interval: Duration,
    last_flush: Instant,
}

impl CsvFile {
    /// A CSV file at `path` (not yet created).
    pub fn new(path: impl Into<PathBuf>) -> Self {
        let path = path.into();
        let tmp = temporary_sibling(&path);
        Self {
            path,
            tmp,
            writer: None,
            field: String::new(),
            flush_interval: Self::FLUSH_INTERVAL,
            last_flush: Instant::now(),
        }
    }

    /// The longest wall time rows stay in memory before they are pushed to disk.
    pub const FLUSH_INTERVAL: Duration = Duration::from_secs(1);

    /// The same file, flushed at least every `interval` instead of [`CsvFile::FLUSH_INTERVAL`].
    pub fn flushed_every(mut self, interval: Duration) -> Self {
        self.flush_interval = interval;
        self
    }

    /// The hidden sibling the rows go to until [`CsvFile::commit`].
    pub fn temporary_path(&self) -> &Path {
        &self.tmp
    }

    fn error(&self, source: impl Into<io::Error>) -> OutputError {
        OutputError {
            path: self.path.clone(),
            source: source.into(),
        }
    }

    /// Creates the temporary file and writes the header.
    pub fn create<S: AsRef<str>>(&mut self, header: &[S]) -> Result<(), OutputError> {
        let file = File::create(&self.tmp).map_err(|e| self.error(e))?;
        let mut w = csv::WriterBuilder::new()
            .quote_style(csv::QuoteStyle::Necessary)
            .from_writer(BufWriter::new(file));
        w.write_record(header.iter().map(|h| h.as_ref()))
            .map_err(|e| self.error(io::Error::other(e)))?;
        self.writer = Some(w);
        self.last_flush = Instant::now();
        Ok(())
    }

    /// Appends one row of numbers.
    pub fn write_row(&mut self, values: &[f64]) -> Result<(), OutputError> {
        let Some(w) = self.writer.as_mut() else {
            return Err(self.error(io::Error::other("the file was not created")));
        };
        let path = &self.path;
        let fail = |e: csv::Error| OutputError {
            path: path.clone(),
            source: io::Error::other(e),
        };
        for v in values {
            self.field.clear();
            // `Display` for f64 is the shortest representation that round-trips.
            use std::fmt::Write as _;
            let _ = write!(self.field, "{v}");
            w.write_field(&self.field).map_err(fail)?;
        }
        w.write_record(None::<&[u8]>).map_err(fail)?;
        if self.last_flush.elapsed() >= self.flush_interval {
            self.flush()?;
        }
        Ok(())
    }

    /// Pushes the rows written so far to disk (the temporary file; see the module doc).
    fn flush(&mut self) -> Result<(), OutputError> {
        let Some(w) = self.writer.as_mut() else {
            return Ok(());
        };
        let result = w.flush().and_then(|()| w.get_ref().get_ref().sync_data());
        self.last_flush = Instant::now();
        result.map_err(|e| self.error(e))
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(&mut self) -> Result<(), OutputError> {
        let Some(w) = self.writer.take() else {
            return Err(self.error(io::Error::other("the file was not created")));
        };
        let result = (|| {
            let buffered = w
                .into_inner()
                .map_err(|e| io::Error::other(e.to_string()))?;
            let file = buffered.into_inner().map_err(|e| e.into_error())?;
            file.sync_all()?;
            fs::rename(&self.tmp, &self.path)
        })();
        result.map_err(|e| self.error(e))
    }
}

impl Drop for CsvFile {
    /// A file that was never committed leaves nothing behind.
    fn drop(&mut self) {
        if self.writer.take().is_some() {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// The hidden temporary sibling a file is written to before its rename.
fn temporary_sibling(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Writes the series as CSV with a header row ([`CsvFile`]: names quoted where
/// needed, numbers in Rust's shortest round-trip form, atomic).
pub fn write_csv(path: &Path, series: &TimeSeries) -> Result<(), OutputError> {
    let mut f = CsvFile::new(path);
    f.create(&series.columns)?;
    for row in &series.rows {
        f.write_row(row)?;
    }
    f.commit()
}

/// Writes any serialisable value as pretty JSON.
pub fn write_json(path: &Path, value: &impl Serialize) -> Result<(), OutputError> {
    write_atomic(path, |out| {
        serde_json::to_writer_pretty(&mut *out, value).map_err(io::Error::other)?;
        writeln!(out)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    #[test]
    fn csv_round_trips_values_exactly() {
        let dir = std::env::temp_dir().join(format!("roverdyn-output-{}", std::process::id()));
        ensure_dir(&dir).unwrap();
        let path = dir.join("ts.csv");
        let mut ts = TimeSeries::new(vec!["t".into(), "x".into()]);
        ts.rows.push(vec![0.0, 0.1 + 0.2]);
        ts.rows.push(vec![1e-3, -1.0 / 3.0]);
        write_csv(&path, &ts).unwrap();
        let text = fs::read_to_string(&path).unwrap();
        let back: Vec<f64> = text
            .lines()
            .nth(2)
            .unwrap()
            .split(',')
            .map(|s| s.parse().unwrap())
            .collect();
        assert_eq!(back, vec![1e-3, -1.0 / 3.0]);
        // No temporary file is left behind.
        let leftovers = fs::read_dir(&dir)
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .starts_with('.')
            })
            .count();
        assert_eq!(leftovers, 0);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn failed_write_reports_the_path() {
        let path = Path::new("/nonexistent-roverdyn-dir/x.csv");
        let err = write_csv(path, &TimeSeries::new(vec!["t".into()])).unwrap_err();
        assert!(err.to_string().contains("/nonexistent-roverdyn-dir/x.csv"));
    }

    fn temp_dir(tag: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("roverdyn-rec-{tag}-{}", std::process::id()));
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn names_that_would_break_a_column_are_quoted_and_read_back() {
        let dir = temp_dir("quote");
        let path = dir.join("ts.csv");
        let mut f = CsvFile::new(&path);
        let names = ["t", "a,b", "say \"hi\"", "two\nlines", "plain.name"];
        f.create(&names).unwrap();
        f.write_row(&[0.0, 0.1 + 0.2, -1.0 / 3.0, 1e-300, f64::MAX])
            .unwrap();
        f.commit().unwrap();
        let mut r = csv::Reader::from_path(&path).unwrap();
        let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
        assert_eq!(header, names);
        let row: Vec<f64> = r
            .records()
            .next()
            .unwrap()
            .unwrap()
            .iter()
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(row, vec![0.0, 0.1 + 0.2, -1.0 / 3.0, 1e-300, f64::MAX]);
        // Plain names stay unquoted: the header line is the names joined by commas.
        let text = fs::read_to_string(&path).unwrap();
        assert!(text.starts_with("t,\"a,b\","));
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn rows_reach_the_disk_before_the_commit() {
        let dir = temp_dir("flush");
        let mut f = CsvFile::new(dir.join("ts.csv")).flushed_every(Duration::ZERO);
        f.create(&["t", "x"]).unwrap();
        f.write_row(&[0.5, 2.0]).unwrap();
        // Another process (a reader after a kill) sees the row in the temporary file already.
        let text = fs::read_to_string(f.temporary_path()).unwrap();
        assert_eq!(text, "t,x\n0.5,2\n");
        assert!(!dir.join("ts.csv").exists());
        f.commit().unwrap();
        assert_eq!(fs::read_to_string(dir.join("ts.csv")).unwrap(), text);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_uncommitted_file_leaves_nothing_behind() {
        let dir = temp_dir("drop");
        {
            let mut f = CsvFile::new(dir.join("ts.csv"));
            f.create(&["t"]).unwrap();
            f.write_row(&[1.0]).unwrap();
        }
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 0);
        fs::remove_dir_all(&dir).unwrap();
    }
}
