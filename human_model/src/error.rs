//! Errors of loading and validating scripts and hand settings.

use std::path::PathBuf;

/// What is wrong with a script file or with one of its actions.
#[derive(Debug, thiserror::Error)]
pub enum ScriptError {
    /// The file could not be read.
    #[error("{}: cannot read: {source}", file.display())]
    Read {
        /// The file asked for.
        file: PathBuf,
        /// Why reading failed.
        source: std::io::Error,
    },
    /// The file name does not end in `.json` or `.toml`, so its format is unknown.
    #[error("{}: unknown script format (the file name must end in .json or .toml)", file.display())]
    UnknownFormat {
        /// The file asked for.
        file: PathBuf,
    },
    /// The text is not JSON/TOML, or its top level is not `{"actions": [...]}`.
    #[error("{origin}: not a script: {message}")]
    Parse {
        /// The file (or source name) the text came from.
        origin: String,
        /// The parser's message.
        message: String,
    },
    /// One action does not parse (unknown action, unknown or missing field, wrong type).
    #[error("{origin}: action {index}: {message}")]
    Action {
        /// The file (or source name).
        origin: String,
        /// The action's index in `actions` (0-based).
        index: usize,
        /// The parser's message.
        message: String,
    },
    /// A number of an action is out of its range (a non-positive duration, NaN, ...).
    #[error("{origin}: action {index} ({action}): {field} = {value} {why}")]
    Value {
        /// The file (or source name).
        origin: String,
        /// The action's index.
        index: usize,
        /// The action's name, e.g. `reach`.
        action: &'static str,
        /// The field, e.g. `duration_s`.
        field: &'static str,
        /// The value found.
        value: f64,
        /// What the value must be.
        why: &'static str,
    },
    /// An action names an object the layout does not have.
    #[error("{origin}: action {index} ({action}): object {object} is out of range (the layout has {count} objects)")]
    ObjectOutOfRange {
        /// The file (or source name).
        origin: String,
        /// The action's index.
        index: usize,
        /// The action's name.
        action: &'static str,
        /// The object index given.
        object: usize,
        /// How many objects the layout has.
        count: usize,
    },
    /// A `grasp`, `carry_to_container` or `release` comes before any `reach`, so it has no object.
    #[error("{origin}: action {index} ({action}): no earlier `reach` says which object it is for")]
    NoObject {
        /// The file (or source name).
        origin: String,
        /// The action's index.
        index: usize,
        /// The action's name.
        action: &'static str,
    },
}

/// A hand setting that is out of its range.
#[derive(Debug, thiserror::Error)]
#[error("hand setting `{field}` = {value} {why}")]
pub struct SettingsError {
    /// The setting's name as written in a settings file.
    pub field: &'static str,
    /// The value found.
    pub value: f64,
    /// What the value must be.
    pub why: String,
}
