//! How the sorting task is drawn and worded: packing's frame colours, each container tinted
//! like the frames it takes, the two outputs named for their containers.

use scenarios::oracle::{shared_did, Judgement, Response};
use scenarios::FrameKind;
use sim::packing::{HAND_COLOUR, LARGE_COLOUR, OUTPUT_COLOUR, SMALL_COLOUR};
use sim::task::{TaskLook, CONTAINER_COLOUR};

use crate::oracle::{HUMAN_SORTED, ROBOT_INHIBITORY, ROBOT_LEFT, ROBOT_RIGHT, WRONG_CONTAINER};
use crate::{Sorting, LEFT};

/// The share of a frame colour a container's grey takes on.
const CONTAINER_TINT: f64 = 0.35;

/// `a` moved `share` of the way to `b`.
fn blend(a: [f64; 4], b: [f64; 4], share: f64) -> [f64; 4] {
    let mut c = a;
    for (c, b) in c.iter_mut().zip(b).take(3) {
        *c += share * (b - *c);
    }
    c
}

impl TaskLook for Sorting {
    fn frame_colour(&self, kind: FrameKind) -> [f64; 4] {
        match kind {
            FrameKind::Small => SMALL_COLOUR,
            FrameKind::Large => LARGE_COLOUR,
        }
    }

    fn container_look(&self, index: usize) -> (String, [f64; 4]) {
        let (id, kind) = if index == LEFT {
            ("container-left", FrameKind::Small)
        } else {
            ("container-right", FrameKind::Large)
        };
        let colour = blend(CONTAINER_COLOUR, self.frame_colour(kind), CONTAINER_TINT);
        (id.to_string(), colour)
    }

    fn port_look(&self, port: usize) -> (&'static str, [f64; 4]) {
        match port {
            0 => ("small", SMALL_COLOUR),
            1 => ("large", LARGE_COLOUR),
            2 => ("hand", HAND_COLOUR),
            3 => ("to-left", OUTPUT_COLOUR),
            _ => (
                "to-right",
                blend(OUTPUT_COLOUR, LARGE_COLOUR, CONTAINER_TINT),
            ),
        }
    }

    fn grasp_note(&self, kind: FrameKind) -> &'static str {
        match kind {
            FrameKind::Small => " (for the left container)",
            FrameKind::Large => " (for the right container)",
        }
    }

    fn done_word(&self) -> &'static str {
        "sorted"
    }

    fn response_words(&self, r: &Response, frame: &str) -> String {
        shared_did(r, frame).unwrap_or_else(|| format!("took the frame at {frame}"))
    }

    fn counts_line(&self, j: &Judgement) -> String {
        let c = &j.counts;
        format!(
            "robot left {}, robot right {}, human sorted {}, robot inhibitory {}, wrong container {}; wrong {}",
            c.get(ROBOT_LEFT),
            c.get(ROBOT_RIGHT),
            c.get(HUMAN_SORTED),
            c.get(ROBOT_INHIBITORY),
            c.get(WRONG_CONTAINER),
            j.wrong
        )
    }
}
