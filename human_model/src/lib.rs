//! The scripted human hand of neatfield's packing scene: pure kinematics and data, no physics.
//!
//! A human packs window frames into a container next to the robot. Its hand is a capsule
//! moved kinematically along minimum-jerk paths, playing a [`Script`] of actions (reach, grasp,
//! carry to the container, release, hover, wait, leave) read from JSON or TOML or drawn at
//! random from a seed. The physics scene calls [`Hand::step`] once per step through the
//! [`HandView`] trait and applies the returned [`HandCommand`] (capsule position, attach, release).
//!
//! - [`minimum_jerk`]: one Flash–Hogan point-to-point movement;
//! - [`script`] and [`script_file`]: scripts as data, their checks and their files;
//! - [`random`]: random scripts of a plausible human;
//! - [`settings`]: every number of the hand, with defaults;
//! - [`view`]: what the hand asks the scene and what it tells it;
//! - [`hand`]: the state machine; [`event`]: its events and phases.

#![warn(missing_docs)]

pub mod error;
pub mod event;
pub mod hand;
pub mod minimum_jerk;
mod path;
pub mod random;
pub mod script;
pub mod script_file;
pub mod settings;
pub mod view;

pub use error::{ScriptError, SettingsError};
pub use event::{HandEvent, HandEventKind, HandPhase, SkipReason};
pub use hand::Hand;
pub use minimum_jerk::MinimumJerk;
pub use random::ScriptObject;
pub use script::{Action, Script};
pub use settings::{HandSettings, Interval};
pub use view::{HandCommand, HandView};
