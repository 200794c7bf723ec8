//! What happens in a scene, as timed events (the episode report and logs are built from them).

use serde::{Deserialize, Serialize};

/// One thing that happened, at simulated time `t`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneEvent {
    /// Simulated time, s.
    pub t: f64,
    /// What happened.
    #[serde(flatten)]
    pub kind: SceneEventKind,
}

/// The kinds of scene event.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum SceneEventKind {
    /// The robot was given a skill.
    SkillStarted {
        /// The skill's name.
        skill: String,
        /// Its object, if any.
        object: Option<usize>,
    },
    /// The robot's skill finished as asked.
    SkillDone {
        /// The skill's name.
        skill: String,
    },
    /// The robot's skill could not be done.
    SkillFailed {
        /// The skill's name.
        skill: String,
        /// Why.
        reason: String,
    },
    /// The gripper closed on a frame (both pads on it).
    RobotGrasped {
        /// The frame.
        object: usize,
    },
    /// The gripper let a frame go (or lost it).
    RobotReleased {
        /// The frame.
        object: usize,
    },
    /// The hand took hold of a frame.
    HandGrasped {
        /// The frame.
        object: usize,
    },
    /// The hand let a frame go.
    HandReleased {
        /// The frame.
        object: usize,
    },
    /// A frame came to lie in the container.
    FrameInContainer {
        /// The frame.
        object: usize,
    },
    /// A frame fell off the table.
    FrameDropped {
        /// The frame.
        object: usize,
    },
    /// The robot and the hand touched.
    RobotHandContact,
    /// The physics blew up; the episode ends.
    BlowUp {
        /// What was found.
        reason: String,
    },
}
