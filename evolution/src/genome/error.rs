//! Errors of the evolution crate: every problem of a file at once, or the I/O failure.

use std::path::PathBuf;

use thiserror::Error;

/// Why a genome could not be loaded or saved.
#[derive(Debug, Error)]
pub enum GenomeError {
    /// The text is not a valid genome; `problems` lists every problem found, not just the first.
    #[error("{origin}: invalid genome ({} problem{}):{}", problems.len(), plural(problems.len()), bullets(problems))]
    Invalid {
        /// File name, or `<text>` when the genome came from a string.
        origin: String,
        /// One message per problem, each naming the field, coupling and key at fault.
        problems: Vec<String>,
    },
    /// Reading or writing the file failed.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file (or its temporary sibling, when saving).
        path: PathBuf,
        /// What the operating system said.
        #[source]
        error: std::io::Error,
    },
}

impl GenomeError {
    /// The problems of an invalid genome (empty for an I/O error).
    pub fn problems(&self) -> &[String] {
        match self {
            GenomeError::Invalid { problems, .. } => problems,
            GenomeError::Io { .. } => &[],
        }
    }
}

/// Why a list of ports is not an interface.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum InterfaceError {
    /// Ports must be numbered 1, 2, ... in order.
    #[error("port `{name}` has id {id}, but ports are numbered 1, 2, ... in order: it must be {expected}")]
    Id {
        /// The port's name.
        name: String,
        /// Its id.
        id: u32,
        /// The id its place gives it.
        expected: u32,
    },
    /// A port is an input or an output.
    #[error("port `{0}` is hidden, but ports are inputs or outputs")]
    Hidden(String),
    /// Every port has a name.
    #[error("port {0} has no name")]
    Unnamed(u32),
    /// Names are distinct.
    #[error("two ports are named `{0}`")]
    Duplicate(String),
    /// A task drives at least one input and reads at least one output.
    #[error(
        "an interface needs an input and an output, not {inputs} input(s) and {outputs} output(s)"
    )]
    Empty {
        /// How many inputs it has.
        inputs: usize,
        /// How many outputs.
        outputs: usize,
    },
    /// Inputs come first.
    #[error("the inputs must come before the outputs")]
    Order,
}

/// Why a dnf-composer file could not be imported.
#[derive(Debug, Error)]
pub enum ComposerError {
    /// The file cannot be turned into a valid genome; `problems` lists every problem found.
    #[error("{origin}: cannot import dnf-composer file ({} problem{}):{}", problems.len(), plural(problems.len()), bullets(problems))]
    Invalid {
        /// File name, or whatever name the caller gave the text.
        origin: String,
        /// One message per problem, each naming the element at fault.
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

impl ComposerError {
    /// The problems of an unimportable file (empty for an I/O error).
    pub fn problems(&self) -> &[String] {
        match self {
            ComposerError::Invalid { problems, .. } => problems,
            ComposerError::Io { .. } => &[],
        }
    }
}

pub(crate) fn plural(n: usize) -> &'static str {
    if n == 1 {
        ""
    } else {
        "s"
    }
}

/// Every problem on its own line, so a long list stays readable in a terminal.
pub(crate) fn bullets(problems: &[String]) -> String {
    problems.iter().map(|p| format!("\n  - {p}")).collect()
}
