//! The oracle's time tolerances.

use serde::{Deserialize, Serialize};

/// How long the robot may take to respond, and how loosely a grasp is matched to the human's reach.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OracleSettings {
    /// Seconds a situation may last before a robot that has not started the expected action is
    /// judged to have missed it. Negative or NaN counts as 0.
    pub response_time_s: f64,
    /// Seconds either side of a grasp in which the human's target counts as "at" the grasp: the
    /// robot reacts a little after the hand arrives, and the hand may have just let go. Negative
    /// or NaN counts as 0.
    pub target_tolerance_s: f64,
    /// Seconds the robot needs to call off an approach: grasping a small frame the human is
    /// reaching for is wrong only once the human has been reaching for it this long (a robot
    /// already closing on the frame when the hand appears wins the race fairly). Negative or
    /// NaN counts as 0.
    pub reaction_time_s: f64,
    /// How near (cm along the task axis) the hand must be to the frame it reaches for before
    /// the reach counts as the human's target: a frame is 10 cm wide, so within 5 cm
    /// the hand is over it. Negative or NaN counts as 0.
    pub claim_distance_cm: f64,
}

impl Default for OracleSettings {
    fn default() -> Self {
        Self {
            response_time_s: 4.0,
            target_tolerance_s: 0.75,
            reaction_time_s: 1.0,
            claim_distance_cm: 5.0,
        }
    }
}

impl OracleSettings {
    /// The response time, never negative or NaN (`f64::max` drops a NaN operand).
    pub fn response_time(&self) -> f64 {
        self.response_time_s.max(0.0)
    }

    /// The reaction time, never negative or NaN.
    pub fn reaction_time(&self) -> f64 {
        self.reaction_time_s.max(0.0)
    }

    /// The claim distance, never negative or NaN.
    pub fn claim_distance(&self) -> f64 {
        self.claim_distance_cm.max(0.0)
    }

    /// The target tolerance, never negative or NaN.
    pub fn target_tolerance(&self) -> f64 {
        self.target_tolerance_s.max(0.0)
    }
}
