//! Files a command is about to write, checked before the work starts: a file that exists is
//! refused unless overwriting was asked for, and a missing folder is said at once, not after
//! an episode has run for nothing.

use std::fs::{File, OpenOptions};
use std::io::ErrorKind;
use std::path::{Path, PathBuf};

/// Whether an output file may replace one that exists.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Overwrite {
    /// Refuse a file that exists.
    Never,
    /// Replace it (`--force`).
    Allowed,
}

impl Overwrite {
    /// `--force` given or not.
    pub fn from_force(force: bool) -> Self {
        if force {
            Self::Allowed
        } else {
            Self::Never
        }
    }
}

/// An output file that cannot be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The file exists and overwriting was not asked for.
    #[error("{} exists (give --force to overwrite it)", path.display())]
    Exists {
        /// The file.
        path: PathBuf,
    },
    /// The path names a folder.
    #[error("{} is a folder, not a file", path.display())]
    IsFolder {
        /// The path.
        path: PathBuf,
    },
    /// The folder it would go in does not exist.
    #[error("cannot write {}: the folder {} does not exist", path.display(), folder.display())]
    NoFolder {
        /// The file.
        path: PathBuf,
        /// Its folder.
        folder: PathBuf,
    },
    /// Its folder is a file.
    #[error("cannot write {}: {} is not a folder", path.display(), folder.display())]
    FolderIsFile {
        /// The file.
        path: PathBuf,
        /// What should be its folder.
        folder: PathBuf,
    },
    /// It could not be created (no permission, say).
    #[error("cannot create {}: {reason}", path.display())]
    Create {
        /// The file.
        path: PathBuf,
        /// Why (kept out of the error chain: the message already says it).
        reason: std::io::Error,
    },
}

/// The folder `path` goes in (`.` for a bare file name).
fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Checks that `path` can be written as a new file (or replace one, if allowed), without
/// touching anything.
pub fn check(path: &Path, overwrite: Overwrite) -> Result<(), OutputError> {
    let folder = folder_of(path);
    match std::fs::metadata(folder) {
        Ok(m) if m.is_dir() => {}
        Ok(_) => {
            return Err(OutputError::FolderIsFile {
                path: path.to_path_buf(),
                folder: folder.to_path_buf(),
            })
        }
        Err(_) => {
            return Err(OutputError::NoFolder {
                path: path.to_path_buf(),
                folder: folder.to_path_buf(),
            })
        }
    }
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(OutputError::IsFolder {
            path: path.to_path_buf(),
        }),
        Ok(_) if overwrite == Overwrite::Never => Err(OutputError::Exists {
            path: path.to_path_buf(),
        }),
        _ => Ok(()),
    }
}

/// Creates `path` for writing: a new file, or (if allowed) one that replaces what is there.
pub fn create(path: &Path, overwrite: Overwrite) -> Result<File, OutputError> {
    check(path, overwrite)?;
    let mut options = OpenOptions::new();
    options.write(true);
    match overwrite {
        // create_new: a file that appeared since the check is still not overwritten.
        Overwrite::Never => options.create_new(true),
        Overwrite::Allowed => options.create(true).truncate(true),
    };
    options.open(path).map_err(|reason| match reason.kind() {
        ErrorKind::AlreadyExists => OutputError::Exists {
            path: path.to_path_buf(),
        },
        _ => OutputError::Create {
            path: path.to_path_buf(),
            reason,
        },
    })
}
