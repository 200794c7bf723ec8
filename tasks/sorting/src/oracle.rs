//! The sorting task's oracle. Asked of the robot: take a frame the human is not reaching for
//! (`take`), or nothing when none is left (`inhibition`). Wrong: a grasp of the frame the human
//! reached for throughout the reaction time before it, an approach kept past the reaction time
//! toward the frame the human is taking, a frame the robot put into the container that does not
//! take it, and a frame still on the table when the episode ends (left unsorted). Withdrawals
//! are right and counted.

use scenarios::oracle::{
    claims, EpisodeRecord, Judgement, Label, OracleSettings, Packer, Response, RobotEventKind,
    Sample, SummaryColumn, Tally, Timeline, INHIBITION, NO_RESPONSE, WITHDRAWAL,
};
use scenarios::FrameKind;

use crate::{LEFT, RIGHT};

/// Small frames the robot put into the left container.
pub const ROBOT_LEFT: &str = "robot_left";
/// Large frames the robot put into the right container.
pub const ROBOT_RIGHT: &str = "robot_right";
/// Frames the human put into their container.
pub const HUMAN_SORTED: &str = "human_sorted";
/// Robot withdrawals.
pub const ROBOT_INHIBITORY: &str = "robot_inhibitory";
/// Frames the robot put into the container that does not take them.
pub const WRONG_CONTAINER: &str = "wrong_container";

/// The tallies' keys, in order.
const COUNTS: [&str; 5] = [
    ROBOT_LEFT,
    ROBOT_RIGHT,
    HUMAN_SORTED,
    ROBOT_INHIBITORY,
    WRONG_CONTAINER,
];

/// The summary's columns (the task's Table 1).
pub const COLUMNS: [SummaryColumn; 5] = [
    (ROBOT_LEFT, "robot left"),
    (ROBOT_RIGHT, "robot right"),
    (HUMAN_SORTED, "human sorted"),
    (ROBOT_INHIBITORY, "robot inhib."),
    (WRONG_CONTAINER, "wrong cont."),
];

/// What the task asks when a frame other than the human's is free.
pub const TAKE: &str = "take";
/// What the robot did when it grasped a frame.
pub const TOOK: &str = "took";

/// The container a frame of `kind` belongs in.
pub fn container_of(kind: FrameKind) -> usize {
    match kind {
        FrameKind::Small => LEFT,
        FrameKind::Large => RIGHT,
    }
}

/// "small" or "large".
fn kind_word(kind: FrameKind) -> &'static str {
    match kind {
        FrameKind::Small => "small",
        FrameKind::Large => "large",
    }
}

/// What the task asks in `s`: take a free frame other than the human's, else nothing.
fn asked(timeline: &Timeline<'_>, s: &Sample) -> Label {
    let target = timeline.target(s);
    let free = (0..timeline.kinds.len()).any(|k| timeline.available(s, k) && Some(k) != target);
    Label::Borrowed(if free { TAKE } else { INHIBITION })
}

/// Frames sorted (each in the container that takes it, by its earliest placement), and when the
/// last of them was if every frame was.
pub fn sorted(record: &EpisodeRecord) -> (usize, Option<f64>) {
    let right: Vec<f64> = record
        .first_placements()
        .into_iter()
        .filter(|p| p.container == container_of(record.kinds[p.object]))
        .map(|p| p.t)
        .collect();
    let finished_at =
        (right.len() == record.kinds.len()).then(|| right.iter().copied().fold(0.0, f64::max));
    (right.len(), finished_at)
}

/// Judges `record` by the sorting task's logic (the packing oracle's record rules hold).
pub fn judge(record: &EpisodeRecord, settings: &OracleSettings) -> Judgement {
    let timeline = Timeline::new(record, settings.claim_distance());
    let reaction = settings.reaction_time();
    let mut counts = Tally::zeroed(&COUNTS);
    let mut responses = Vec::new();
    let kind = |k: usize| kind_word(record.kinds[k]);
    for event in &timeline.events {
        let t = event.t;
        let sample = timeline.before(t);
        let human_target = sample.and_then(|s| timeline.target(s));
        let expected = sample.map_or(Label::Borrowed(INHIBITION), |s| asked(&timeline, s));
        let (robot, object, reason) = match event.kind {
            RobotEventKind::Approach { .. } => continue,
            RobotEventKind::Withdraw { object } => {
                counts.add(ROBOT_INHIBITORY, 1);
                (WITHDRAWAL, object, None)
            }
            RobotEventKind::Grasp { object } => {
                // As packing's rule for small frames: only a reach the robot had time to see.
                let taken = timeline.reached_throughout(object, t, reaction);
                let reason = taken.then(|| {
                    format!(
                        "grasped the {} frame {} that the human is taking",
                        kind(object),
                        record.place(object)
                    )
                });
                (TOOK, object, reason)
            }
        };
        responses.push(Response {
            t,
            human_target,
            expected,
            robot: Label::Borrowed(robot),
            object: Some(object),
            correct: reason.is_none(),
            reason,
        });
    }
    for p in record.first_placements() {
        let right = p.container == container_of(record.kinds[p.object]);
        match (p.by, right) {
            (Packer::Robot, true) if p.container == LEFT => counts.add(ROBOT_LEFT, 1),
            (Packer::Robot, true) => counts.add(ROBOT_RIGHT, 1),
            (Packer::Robot, false) => {
                counts.add(WRONG_CONTAINER, 1);
                responses.push(Response {
                    t: p.t,
                    human_target: None,
                    expected: Label::Borrowed(TAKE),
                    robot: Label::Borrowed(TOOK),
                    object: Some(p.object),
                    correct: false,
                    reason: Some(format!(
                        "put the {} frame {} into the {} container",
                        kind(p.object),
                        record.place(p.object),
                        if p.container == LEFT { "left" } else { "right" }
                    )),
                });
            }
            (Packer::Human, true) => counts.add(HUMAN_SORTED, 1),
            _ => {}
        }
    }
    let claims = claims(&timeline, settings, |_| true, |s| asked(&timeline, s));
    for c in &claims {
        if let Some((t, expected)) = &c.overdue {
            responses.push(Response {
                t: *t,
                human_target: Some(c.object),
                expected: expected.clone(),
                robot: Label::Borrowed(TOOK),
                object: Some(c.object),
                correct: false,
                reason: Some(format!(
                    "kept going for the {} frame {} that the human is taking",
                    kind(c.object),
                    record.place(c.object)
                )),
            });
        }
    }
    if let Some(last) = timeline.samples.last() {
        for k in (0..record.kinds.len()).filter(|&k| timeline.available(last, k)) {
            responses.push(Response {
                t: last.t,
                human_target: timeline.target(last),
                expected: Label::Borrowed(TAKE),
                robot: Label::Borrowed(NO_RESPONSE),
                object: Some(k),
                correct: false,
                reason: Some(format!(
                    "left the {} frame {} unsorted",
                    kind(k),
                    record.place(k)
                )),
            });
        }
    }
    let yield_delays = claims.iter().map(|c| c.delay(reaction)).collect();
    Judgement::new(responses, counts, yield_delays)
}
