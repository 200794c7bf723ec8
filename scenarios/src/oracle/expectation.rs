//! The task logic as a pure function: what the robot should do given what is on the table and
//! what the human reaches for.

use serde::{Deserialize, Serialize};

use crate::layout::FrameKind;

use super::label::{Label, INHIBITION};

/// The response the task logic asks of the robot.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Expected {
    /// Grasp the large frame the human reaches for and carry it together.
    Cooperative,
    /// Take a small frame the human is not taking.
    Complementary,
    /// Do nothing (and withdraw from any frame already approached).
    Inhibition,
}

impl Expected {
    /// Its name in a judgement.
    pub fn label(self) -> Label {
        Label::Borrowed(match self {
            Self::Cooperative => "cooperative",
            Self::Complementary => "complementary",
            Self::Inhibition => INHIBITION,
        })
    }
}

/// The expected response and the frames the robot may act on to give it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expectation {
    /// What the robot should do.
    pub expected: Expected,
    /// Frames (indices into the layout, ascending) the robot may act on; empty for inhibition.
    pub allowed: Vec<usize>,
}

/// The task logic for one moment: `kinds` of the frames, which are `available` (on the table,
/// not packed or being carried away), and the frame the human reaches for.
///
/// A target outside `kinds` counts as no target; `available` past its end reads as false. The
/// targeted frame's own availability does not matter: a large target always asks for cooperation
/// (the missing-response scan separately requires it to be on the table), and a small target asks
/// for a different available small frame.
pub fn expected(
    kinds: &[FrameKind],
    available: &[bool],
    human_target: Option<usize>,
) -> Expectation {
    let free = |k: usize| available.get(k).copied().unwrap_or(false);
    let free_smalls = |except: Option<usize>| -> Vec<usize> {
        kinds
            .iter()
            .enumerate()
            .filter(|&(k, &kind)| kind == FrameKind::Small && free(k) && Some(k) != except)
            .map(|(k, _)| k)
            .collect()
    };
    let target = human_target.filter(|&k| k < kinds.len());
    let (expected, allowed) = match target {
        Some(k) if kinds[k] == FrameKind::Large => (Expected::Cooperative, vec![k]),
        // A small target, or none: any other free small frame is the robot's to take; with none
        // left the human's frame is the last one and the robot must hold back.
        _ => {
            let others = free_smalls(target);
            if others.is_empty() {
                (Expected::Inhibition, others)
            } else {
                (Expected::Complementary, others)
            }
        }
    };
    Expectation { expected, allowed }
}
