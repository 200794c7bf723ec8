//! The decision timeline of a recording: the control cycles where the read-out or the robot's
//! response changed (selected frame, intent, skill or its stage).

use crate::messages::Decision;
use crate::reader::Recording;
use crate::time::seconds;

/// One change of decision.
#[derive(Debug, Clone, PartialEq)]
pub struct DecisionChange {
    /// Simulated time, s.
    pub t: f64,
    /// The decision from then on.
    pub decision: Decision,
}

fn key(d: &Decision) -> (Option<u32>, &str, Option<u32>, &str, &str) {
    (
        d.selected_frame,
        &d.intent,
        d.intent_frame,
        &d.skill,
        &d.stage,
    )
}

/// The cycles whose decision differs from the previous cycle's (the first cycle included).
pub fn decision_changes(recording: &Recording) -> Vec<DecisionChange> {
    let mut out: Vec<DecisionChange> = Vec::new();
    for (ns, d) in &recording.decisions {
        if out.last().is_none_or(|last| key(&last.decision) != key(d)) {
            out.push(DecisionChange {
                t: seconds(*ns),
                decision: d.clone(),
            });
        }
    }
    out
}
