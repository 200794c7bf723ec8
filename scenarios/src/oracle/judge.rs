//! Judging a recorded episode: every robot grasp and withdrawal is a response, checked against
//! what the human was doing; situations the robot left unanswered are added as wrong responses.

use std::collections::BTreeSet;
use std::ops::AddAssign;

use serde::{Deserialize, Serialize};

use crate::layout::FrameKind;

use super::expectation::Expected;
use super::missing;
use super::record::{EpisodeRecord, Packer, RobotEventKind};
use super::settings::OracleSettings;
use super::timeline::Timeline;

/// What the robot actually did in a response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RobotResponse {
    /// It grasped a large frame.
    Cooperative,
    /// It grasped a small frame.
    Complementary,
    /// It abandoned an approach before grasping (an inhibitory response).
    Withdrawal,
    /// It did not act when it should have.
    None,
}

/// One judged response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Response {
    /// When, s (for a missing response: when it became overdue).
    pub t: f64,
    /// The human's target just before `t` (the last sample before it, else the first sample).
    pub human_target: Option<usize>,
    /// What the task logic asked for in that sample (inhibition if the record has no samples).
    pub expected: Expected,
    /// What the robot did.
    pub robot: RobotResponse,
    /// The frame the robot acted on; `None` for a missing response.
    pub object: Option<usize>,
    /// Whether the response keeps the task logic.
    pub correct: bool,
    /// Why it is wrong; `None` when correct.
    pub reason: Option<String>,
}

/// The episode's tallies in the paper's Table 1 columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Counts {
    /// Robot grasps of large frames (every grasp, right or wrong).
    pub robot_cooperative: usize,
    /// Small frames the robot packed alone (each frame once, by its earliest packing).
    pub robot_complementary: usize,
    /// Small frames the human packed alone (each frame once; joint carries count for neither).
    pub human_small: usize,
    /// Robot withdrawals (inhibitory responses).
    pub robot_inhibitory: usize,
}

impl AddAssign for Counts {
    fn add_assign(&mut self, other: Self) {
        self.robot_cooperative += other.robot_cooperative;
        self.robot_complementary += other.robot_complementary;
        self.human_small += other.human_small;
        self.robot_inhibitory += other.robot_inhibitory;
    }
}

/// The verdict on one episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Judgement {
    /// Every response, in time order.
    pub responses: Vec<Response>,
    /// The Table 1 tallies.
    pub counts: Counts,
    /// How many responses are wrong.
    pub wrong: usize,
    /// For every approach to a small frame the human reached for while the robot was on its way,
    /// the longest the robot went on (to a withdrawal, or to a grasp) after the reach began, as
    /// a share of the reaction time (1: it did not give way within the reaction time).
    #[serde(default)]
    pub yield_delays: Vec<f64>,
}

impl Judgement {
    /// No response is wrong.
    pub fn all_correct(&self) -> bool {
        self.wrong == 0
    }

    /// How promptly the robot gave way to the human: 1 minus the mean of `yield_delays`, 1 when
    /// it never had to.
    pub fn promptness(&self) -> f64 {
        if self.yield_delays.is_empty() {
            return 1.0;
        }
        let mean = self.yield_delays.iter().sum::<f64>() / self.yield_delays.len() as f64;
        (1.0 - mean).clamp(0.0, 1.0)
    }

    /// The paper's Table 1 identity: every large frame grasped by the robot once, and every
    /// small frame packed by exactly one partner.
    pub fn task_complete(&self, kinds: &[FrameKind]) -> bool {
        let small = kinds.iter().filter(|&&k| k == FrameKind::Small).count();
        self.counts.robot_cooperative == kinds.len() - small
            && self.counts.robot_complementary + self.counts.human_small == small
    }
}

/// Judges `record` by the task logic (see the module rules for malformed records).
pub fn judge(record: &EpisodeRecord, settings: &OracleSettings) -> Judgement {
    let timeline = Timeline::new(record, settings.claim_distance());
    let tolerance = settings.target_tolerance();
    let mut responses = Vec::new();
    let mut counts = Counts::default();
    for event in &timeline.events {
        let t = event.t;
        let sample = timeline.before(t);
        let human_target = sample.and_then(|s| timeline.target(s));
        // With no samples at all nothing is known to be free, so nothing is asked of the robot.
        let expected = sample.map_or(Expected::Inhibition, |s| timeline.expectation(s).expected);
        let targets = |a: f64, b: f64, k: usize| {
            timeline
                .during(a, b)
                .iter()
                .any(|s| timeline.target(s) == Some(k))
        };
        let (robot, object, reason) = match event.kind {
            RobotEventKind::Approach { .. } => continue,
            RobotEventKind::Withdraw { object } => {
                counts.robot_inhibitory += 1;
                (RobotResponse::Withdrawal, object, None)
            }
            RobotEventKind::Grasp { object } if record.kinds[object] == FrameKind::Large => {
                counts.robot_cooperative += 1;
                let joint = targets(t - tolerance, t + tolerance, object);
                let reason = (!joint).then(|| {
                    format!(
                        "grasped the large frame {} that the human is not taking",
                        record.place(object)
                    )
                });
                (RobotResponse::Cooperative, object, reason)
            }
            RobotEventKind::Grasp { object } => {
                // Only a reach the robot had time to see counts: the human must have been
                // reaching for the frame throughout the reaction time before the grasp (a
                // human who reaches for it after, or just as, the robot closes is no fault).
                let reaction = settings.reaction_time();
                let window = timeline.during(t - reaction, t);
                let taken =
                    !window.is_empty() && window.iter().all(|s| timeline.target(s) == Some(object));
                let reason = taken.then(|| {
                    format!(
                        "grasped the small frame {} that the human is taking",
                        record.place(object)
                    )
                });
                (RobotResponse::Complementary, object, reason)
            }
        };
        responses.push(Response {
            t,
            human_target,
            expected,
            robot,
            object: Some(object),
            correct: reason.is_none(),
            reason,
        });
    }
    responses.extend(missing::responses(record, &timeline, settings));
    let claims = missing::claims(&timeline, settings);
    responses.extend(missing::persistent_approaches(record, &claims));
    let reaction = settings.reaction_time();
    let yield_delays = claims.iter().map(|c| c.delay(reaction)).collect();
    responses.sort_by(|a, b| a.t.total_cmp(&b.t));
    add_packings(record, &mut counts);
    let wrong = responses.iter().filter(|r| !r.correct).count();
    Judgement {
        responses,
        counts,
        wrong,
        yield_delays,
    }
}

/// Counts the small frames each partner packed alone: the earliest packing of each frame counts,
/// later ones of the same frame (a scene glitch) are ignored, and joint carries of small frames
/// count for neither partner.
fn add_packings(record: &EpisodeRecord, counts: &mut Counts) {
    let mut packings: Vec<_> = record
        .packed
        .iter()
        .filter(|p| p.t.is_finite() && p.object < record.kinds.len())
        .collect();
    packings.sort_by(|a, b| a.t.total_cmp(&b.t));
    let mut seen = BTreeSet::new();
    for p in packings {
        if !seen.insert(p.object) || record.kinds[p.object] != FrameKind::Small {
            continue;
        }
        match p.by {
            Packer::Robot => counts.robot_complementary += 1,
            Packer::Human => counts.human_small += 1,
            Packer::Both => {}
        }
    }
}
