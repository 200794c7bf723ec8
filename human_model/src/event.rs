//! What the hand reports: timestamped events and the phase it is in.

use serde::{Deserialize, Serialize};

/// Something that happened, at the simulation time `t` of the step it happened in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HandEvent {
    /// Simulation time of the step, in seconds.
    pub t: f64,
    /// What happened.
    pub kind: HandEventKind,
}

/// The kinds of [`HandEvent`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum HandEventKind {
    /// A reach toward `object` began.
    ReachStarted {
        /// The object reached for.
        object: usize,
    },
    /// The scene attached `object` after a grasp.
    Grasped {
        /// The object grasped.
        object: usize,
    },
    /// A grasp was asked for but the scene did not attach `object` (the hand was too far away).
    GraspMissed {
        /// The object the grasp was for.
        object: usize,
    },
    /// A carry of `object` waits for the partner to hold it too.
    WaitingForPartner {
        /// The object to be carried.
        object: usize,
    },
    /// The partner did not hold `object` within `partner_timeout_s`; the hand let go of it.
    PartnerTimeout {
        /// The object not carried.
        object: usize,
    },
    /// The hand began carrying `object` to the container.
    CarryStarted {
        /// The object carried.
        object: usize,
    },
    /// The hand let go of `object`.
    Released {
        /// The object released.
        object: usize,
    },
    /// An action for `object` was not done.
    Skipped {
        /// The object the action was for.
        object: usize,
        /// Why not.
        reason: SkipReason,
    },
    /// The hand arrived above task position `p_cm`.
    Hovered {
        /// The task position, in cm.
        p_cm: f64,
    },
    /// The hand arrived at its rest point.
    Left,
    /// The script has ended; the hand stays where it is.
    Finished,
}

/// Why an action was skipped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SkipReason {
    /// The object is gone (no grasp point); the grasp, carry and release after its reach are skipped too.
    Gone,
    /// A carry or release found the hand holding nothing (after a missed grasp or a partner timeout).
    NotHeld,
    /// The scene detached the object during a carry or the wait for the partner.
    Dropped,
}

/// What the hand is doing now.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "phase", rename_all = "snake_case")]
pub enum HandPhase {
    /// Not stepped yet.
    Idle,
    /// Moving to `object`'s grasp point (including corrective segments).
    Reaching {
        /// The object reached for.
        object: usize,
    },
    /// Pausing after a reach, grasp or release.
    Dwelling,
    /// Asked the scene to attach `object`, waiting one step to learn whether it did.
    Grasping {
        /// The object grasped.
        object: usize,
    },
    /// Holding `object` still until the partner holds it too.
    WaitingForPartner {
        /// The object to be carried.
        object: usize,
    },
    /// Carrying `object` to the container.
    Carrying {
        /// The object carried.
        object: usize,
    },
    /// Moving to the hover point above `p_cm`.
    Hovering {
        /// The task position, in cm.
        p_cm: f64,
    },
    /// Rising out of the container after letting go of a frame set down in it.
    Rising,
    /// Playing a `wait` action.
    Waiting,
    /// Moving to the rest point.
    Leaving,
    /// The script has ended.
    Finished,
}
