//! Errors of the scene.

use thiserror::Error;

/// What can go wrong setting up or reading a scene.
#[derive(Debug, Error)]
pub enum SceneError {
    /// Scene settings are invalid.
    #[error("{origin}: {message}")]
    Settings {
        /// The file or text they came from.
        origin: String,
        /// What is wrong.
        message: String,
    },
    /// The hand's script does not fit the layout.
    #[error("human script: {0}")]
    Script(String),
    /// A scenario could not be resolved.
    #[error("{0}")]
    Scenario(String),
    /// The controller refused the architecture or an input.
    #[error("controller: {0}")]
    Controller(String),
    /// The robot could not be built.
    #[error("robot: {0}")]
    Robot(String),
    /// A robot script item is malformed or names no frame.
    #[error("robot script item {index} `{item}`: {message}")]
    RobotScript {
        /// Its position in the script, from 0.
        index: usize,
        /// The item's text.
        item: String,
        /// What is wrong.
        message: String,
    },
}
