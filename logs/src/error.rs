//! What can go wrong writing or reading a recording; every error names the file.

use std::path::PathBuf;

/// A recording that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file could not be created (it exists, no permission, no such folder).
    #[error("cannot create recording {}: {reason}", path.display())]
    Create {
        /// The file.
        path: PathBuf,
        /// Why (kept out of the error chain: the message already says it).
        reason: std::io::Error,
    },
    /// Writing failed part way (no space left, say); the file is incomplete.
    #[error("cannot write recording {}: {message} (the file is incomplete)", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        message: String,
    },
    /// The episode's inputs could not be stored.
    #[error("recording {}: {message}", path.display())]
    Inputs {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// A recording that could not be read back.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be read at all.
    #[error("cannot read recording {}: {reason}", path.display())]
    Open {
        /// The file.
        path: PathBuf,
        /// Why (kept out of the error chain: the message already says it).
        reason: std::io::Error,
    },
    /// The file is not a valid MCAP file, or is damaged or truncated.
    #[error("recording {} is not a readable MCAP file ({message}); it may be truncated or damaged", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What the MCAP reader found.
        message: String,
    },
    /// Something a recording must have is missing or unreadable.
    #[error("recording {}: {message}", path.display())]
    Content {
        /// The file.
        path: PathBuf,
        /// What is missing or wrong.
        message: String,
    },
    /// The file was cut (no summary) and not even its start could be recovered, or it is
    /// damaged before the cut.
    #[error("recording {} was not finished (no summary) and cannot be recovered: {source}", path.display())]
    Cut {
        /// The file.
        path: PathBuf,
        /// What the recovery found.
        #[source]
        source: crate::salvage::SalvageError,
    },
}
