//! Why an evolution configuration could not be loaded.

use std::path::PathBuf;

use thiserror::Error;

use crate::genome::error::{bullets, plural};

/// Why an evolution configuration could not be loaded.
#[derive(Debug, Error)]
pub enum ConfigError {
    /// Not TOML, an unknown key or a value of the wrong type; the message names the key and line.
    #[error("{origin}: {message}")]
    Parse {
        /// File name, or whatever name the caller gave the text.
        origin: String,
        /// What the TOML reader said.
        message: String,
    },
    /// Well-formed but out of range; `problems` lists every problem, each naming its key path.
    #[error("{origin}: invalid configuration ({} problem{}):{}", problems.len(), plural(problems.len()), bullets(problems))]
    Invalid {
        /// File name, or whatever name the caller gave the text.
        origin: String,
        /// One message per problem, e.g. "bounds.tau: min 50 > max 5".
        problems: Vec<String>,
    },
    /// Reading the file failed.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        error: std::io::Error,
    },
}

impl ConfigError {
    /// The problems of an out-of-range configuration (empty otherwise).
    pub fn problems(&self) -> &[String] {
        match self {
            ConfigError::Invalid { problems, .. } => problems,
            _ => &[],
        }
    }
}
