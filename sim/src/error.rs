//! Errors of the scene.

use thiserror::Error;

/// What can go wrong setting up or reading a scene. A variant that wraps another crate's error
/// says it in its message too (the recordings and reports print only this message) and returns
/// it as its source.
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
    /// A settings file cannot be read.
    #[error("cannot read scene settings {}", path.display())]
    SettingsRead {
        /// The file.
        path: std::path::PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// Scene settings are not TOML of the settings format.
    #[error("{origin}: {source}")]
    SettingsToml {
        /// The file or text they came from.
        origin: String,
        /// What the TOML reader found wrong.
        source: toml::de::Error,
    },
    /// The hand's script does not fit the layout.
    #[error("human script: {0}")]
    Script(#[from] human_model::ScriptError),
    /// A scenario could not be resolved.
    #[error("{0}")]
    Scenario(#[from] scenarios::ScenarioFileError),
    /// A random layout could not be drawn.
    #[error("{0}")]
    Layout(#[from] scenarios::LayoutError),
    /// The controller refused the architecture or an input.
    #[error("controller: {0}")]
    Controller(#[from] controller::ControllerError),
    /// The architecture lacks a field the closed loop reads or drives.
    #[error("controller: the architecture has {source}")]
    MissingField {
        /// The field id asked for.
        id: u32,
        /// The controller's refusal.
        source: controller::ControllerError,
    },
    /// The robot could not be built.
    #[error("robot: {0}")]
    Robot(#[from] robot::RobotError),
    /// The robot named by `scene.robot.model` cannot be loaded (boxed: the load's error is
    /// large, and every episode returns this type).
    #[error("scene.robot.model: {0}")]
    UrdfModel(#[source] Box<robot::LoadError>),
    /// An episode failed on another machine (a cluster worker): its message as the worker
    /// reported it, the cause having stayed there.
    #[error("{0}")]
    Remote(String),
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
