//! What can go wrong while building a viewer page: every error names the file it came from.

use std::path::PathBuf;

/// A run folder could not be turned into a viewer page.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// An input file is missing, unreadable or malformed.
    #[error("{}: {reason}", path.display())]
    Input {
        /// The file.
        path: PathBuf,
        /// Why it cannot be used.
        reason: String,
    },
    /// The page could not be written.
    #[error(transparent)]
    Output(#[from] roverdyn_io::OutputError),
}

impl ViewerError {
    /// An input error on `path`.
    pub fn input(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        ViewerError::Input {
            path: path.into(),
            reason: reason.into(),
        }
    }

    /// Whether the error is about the inputs (bad input) rather than writing the page.
    pub fn is_input(&self) -> bool {
        matches!(self, ViewerError::Input { .. })
    }
}
