//! What a physics scene records of an episode, for the judge: the human's targets and the
//! frames' availability over time, the robot's actions, and what ended up in the container.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::layout::{FrameKind, Layout};

/// One episode as the scene saw it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpisodeRecord {
    /// Kind of each frame (object k is `kinds[k]`).
    pub kinds: Vec<FrameKind>,
    /// Position of each frame on the task axis, cm (used to name frames in messages).
    pub positions_cm: Vec<f64>,
    /// The situation over time, one per control cycle or whenever something changes.
    pub samples: Vec<Sample>,
    /// What the robot did, in time order.
    pub robot: Vec<RobotEvent>,
    /// Frames that came to rest in the container.
    pub packed: Vec<Packing>,
}

/// The situation at one moment; it holds until the next sample.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// The frame the human reaches for or holds, if any.
    pub human_target: Option<usize>,
    /// Per frame: on the table (not packed, not being carried away).
    pub available: Vec<bool>,
    /// The robot is carrying out an action on some frame.
    pub robot_busy: bool,
    /// The human is working on a frame: reaching for it, grasping it, carrying it to the
    /// container or rising out of it (not waiting, hovering or leaving); the fluency metrics'
    /// human activity (docs/fluency.md).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub human_active: bool,
    /// Where the hand is seen along the task axis, cm (None: not seen, or not recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hand_cm: Option<f64>,
    /// Per frame: where it lies along the task axis, cm (empty: not recorded).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub frame_cm: Vec<f64>,
}

/// Something the robot did at a moment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotEvent {
    /// Time, s.
    pub t: f64,
    /// What it did.
    pub kind: RobotEventKind,
}

/// The robot's actions the oracle judges.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "type")]
pub enum RobotEventKind {
    /// The robot committed to a frame and started toward it.
    Approach {
        /// The frame.
        object: usize,
    },
    /// The gripper closed on a frame.
    Grasp {
        /// The frame.
        object: usize,
    },
    /// The robot abandoned an approach before grasping.
    Withdraw {
        /// The frame.
        object: usize,
    },
}

impl RobotEventKind {
    /// The frame the action concerns.
    pub fn object(self) -> usize {
        match self {
            Self::Approach { object } | Self::Grasp { object } | Self::Withdraw { object } => {
                object
            }
        }
    }
}

/// A frame came to rest in a container.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Packing {
    /// Time, s.
    pub t: f64,
    /// The frame.
    pub object: usize,
    /// Who carried it there.
    pub by: Packer,
    /// Which container (index into the scene's; left out when 0, the only one packing has).
    #[serde(default, skip_serializing_if = "is_first")]
    pub container: usize,
}

/// Whether a container index is the first's (left out of records).
fn is_first(index: &usize) -> bool {
    *index == 0
}

/// Who carried a frame into the container.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Packer {
    /// The robot alone.
    Robot,
    /// The human alone.
    Human,
    /// Both together (a joint carry).
    Both,
}

impl EpisodeRecord {
    /// An empty record for `layout`'s frames, for the scene to fill in.
    pub fn new(layout: &Layout) -> Self {
        Self {
            kinds: layout.objects.iter().map(|o| o.kind).collect(),
            positions_cm: layout.objects.iter().map(|o| o.p).collect(),
            ..Self::default()
        }
    }

    /// Every inconsistency the judge works around (see the module rules), one message each;
    /// empty for a well-formed record.
    pub fn problems(&self) -> Vec<String> {
        let n = self.kinds.len();
        let mut problems = Vec::new();
        if self.positions_cm.len() != n {
            problems.push(format!(
                "{} positions for {n} frames",
                self.positions_cm.len()
            ));
        }
        let mut last_t = f64::NEG_INFINITY;
        for (i, s) in self.samples.iter().enumerate() {
            if !s.t.is_finite() {
                problems.push(format!("sample {i}: time {} is not finite", s.t));
            } else if s.t < last_t {
                problems.push(format!("sample {i}: time {} is before {last_t}", s.t));
            } else {
                last_t = s.t;
            }
            if s.available.len() != n {
                problems.push(format!(
                    "sample {i}: availability of {} frames, the layout has {n}",
                    s.available.len()
                ));
            }
            if let Some(k) = s.human_target.filter(|&k| k >= n) {
                problems.push(format!("sample {i}: human target {k} is not a frame"));
            }
        }
        for (i, e) in self.robot.iter().enumerate() {
            if !e.t.is_finite() {
                problems.push(format!("robot event {i}: time {} is not finite", e.t));
            }
            if e.kind.object() >= n {
                problems.push(format!(
                    "robot event {i}: object {} is not a frame",
                    e.kind.object()
                ));
            }
        }
        let mut seen = BTreeSet::new();
        for (i, p) in self.packed.iter().enumerate() {
            if !p.t.is_finite() {
                problems.push(format!("packing {i}: time {} is not finite", p.t));
            }
            if p.object >= n {
                problems.push(format!("packing {i}: object {} is not a frame", p.object));
            } else if !seen.insert(p.object) {
                problems.push(format!("packing {i}: object {} is packed twice", p.object));
            }
        }
        problems
    }

    /// Each frame's earliest placement, in time order: finite times and frames of the layout
    /// only, and a later placement of the same frame (a scene glitch) left out.
    pub fn first_placements(&self) -> Vec<&Packing> {
        let mut placements: Vec<&Packing> = self
            .packed
            .iter()
            .filter(|p| p.t.is_finite() && p.object < self.kinds.len())
            .collect();
        placements.sort_by(|a, b| a.t.total_cmp(&b.t));
        let mut seen = BTreeSet::new();
        placements.retain(|p| seen.insert(p.object));
        placements
    }

    /// How a frame is named in messages: "at 10 cm", or by index when no position is recorded.
    pub fn place(&self, k: usize) -> String {
        match self.positions_cm.get(k) {
            Some(p) => format!("at {p} cm"),
            None => format!("#{k} (no position recorded)"),
        }
    }
}
