//! The packaging scene in rapier3d: the iiwa 14 with its RG2 (from our URDF), a table with the
//! 60 cm task section, window frames, a container and a scripted human hand, stepped together.
//!
//! - [`settings`]: every number of the scene, as data;
//! - [`furniture`], [`frames`]: the fixed parts and the frames;
//! - [`scene`]: the world, stepped with the robot's skills and the hand's script;
//! - [`robot_script`], [`scripted`], [`scene_text`]: controller-less episodes and their reports;
//! - [`hand_script`]: the hand's script from a file, at random, or none;
//! - [`events`]: what happened, when;
//! - [`perception`], [`closed_loop`]: the camera and the DNF-driven episodes;
//! - [`fitness`]: embodied fitness from a set of judged episodes; [`episode_report`]: a judged
//!   episode as JSON and text;
//! - [`runner`]: who runs a set of episodes (this process, or workers elsewhere);
//! - [`benchmark`]: the reference episode the speed figures are measured on; [`episode_bench`]:
//!   the speed of closed-loop episodes.

#![warn(missing_docs)]

pub mod benchmark;
pub mod closed_loop;
pub mod episode_bench;
pub mod episode_report;
pub mod error;
pub mod events;
pub mod fitness;
pub mod frames;
pub mod furniture;
pub mod hand_script;
pub mod packing;
pub mod perception;
pub mod robot_script;
pub mod runner;
pub mod scene;
pub mod scene_text;
pub mod scripted;
pub mod settings;
pub mod task;

pub use error::SceneError;
pub use events::{SceneEvent, SceneEventKind};
pub use hand_script::{hand_script, HandScriptError};
pub use robot_script::RobotScript;
pub use scene::{FrameState, Scene};
pub use scripted::{run_scripted, SceneReport, ScriptedOptions};
pub use settings::{ArmDynamics, SceneSettings};
pub use task::{Task, DEFAULT_TASK};
