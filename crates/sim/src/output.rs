//! Run outputs: the sampled time series and the summary, written atomically.
//!
//! A reader never sees a half-written file: each file is written to a temporary sibling, flushed
//! to disk and renamed over the target. A run that stops early (divergence) still writes what it
//! sampled so far. During a run the [`crate::recorder`]s write; these functions write a whole
//! series or value at once.

use serde::Serialize;
use std::io;
use std::path::Path;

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

pub use roverdyn_io::{OutputError, ensure_dir, write_atomic};

/// Writes the series as CSV with a header row ([`crate::recorder::CsvFile`]: names quoted where
/// needed, numbers in Rust's shortest round-trip form, atomic).
pub fn write_csv(path: &Path, series: &TimeSeries) -> Result<(), OutputError> {
    let mut f = crate::recorder::CsvFile::new(path);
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
}
