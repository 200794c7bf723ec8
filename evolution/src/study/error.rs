//! What can go wrong reading run folders for a study; every message names the file.

use std::path::PathBuf;

use thiserror::Error;

use crate::run::folder::RunError;

/// What went wrong reading a run or experiment folder.
#[derive(Debug, Error)]
pub enum StudyError {
    /// A file or folder could not be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What the system said.
        error: std::io::Error,
    },
    /// A file holds something other than what neatfield writes.
    #[error("{path} is not a valid {what}: {message}")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What it should hold.
        what: &'static str,
        /// Why it does not.
        message: String,
    },
    /// One line of a JSON-lines file is not a valid record.
    #[error("{path}, line {line}: not a valid {what}: {message}")]
    BadLine {
        /// The file.
        path: PathBuf,
        /// Line number, from 1.
        line: usize,
        /// What the line should hold.
        what: &'static str,
        /// Why it does not.
        message: String,
    },
    /// The folder is neither a run folder nor holds any.
    #[error("{0} is not a run folder (no run.json) and holds no run folders")]
    NoRuns(PathBuf),
    /// A run's evaluations could not be done (its workers lost).
    #[error("evaluation failed: {0}")]
    Evaluation(String),
}

impl From<RunError> for StudyError {
    fn from(error: RunError) -> Self {
        match error {
            RunError::Io { path, error } => StudyError::Io { path, error },
            RunError::Corrupt {
                path,
                what,
                message,
            } => StudyError::Corrupt {
                path,
                what,
                message,
            },
            RunError::Exists(path) => StudyError::Corrupt {
                path,
                what: "new run folder",
                message: "it already holds a run".to_string(),
            },
            RunError::Evaluation(message) => StudyError::Evaluation(message),
        }
    }
}
