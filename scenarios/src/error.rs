//! Errors of the scenarios crate.

use thiserror::Error;

/// What can go wrong loading or running a protocol.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// A protocol file could not be read.
    #[error("cannot read protocol {path}: {message}")]
    Io { path: String, message: String },
    /// A protocol is not valid TOML of the protocol format.
    #[error("protocol {origin}: {message}")]
    Parse { origin: String, message: String },
    /// A protocol parsed but is inconsistent.
    #[error("protocol {origin} is invalid:\n  - {}", problems.join("\n  - "))]
    Invalid {
        origin: String,
        problems: Vec<String>,
    },
    /// No built-in protocol has that name.
    #[error("no protocol file or built-in protocol named `{name}` (built-in: {known})")]
    UnknownProtocol { name: String, known: String },
    /// The architecture lacks a field the protocol uses.
    #[error("protocol `{protocol}` uses field {field}, which the architecture does not have")]
    MissingField { protocol: String, field: u32 },
    /// The controller refused an input.
    #[error(transparent)]
    Controller(#[from] controller::ControllerError),
}
