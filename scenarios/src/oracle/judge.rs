//! Judging a recorded episode: every robot grasp and withdrawal is a response, checked against
//! what the human was doing; situations the robot left unanswered are added as wrong responses.

use serde::{Deserialize, Serialize};

use crate::layout::FrameKind;

use super::expectation::{expected, Expected};
use super::label::{Label, NO_RESPONSE, WITHDRAWAL};
use super::missing;
use super::record::{EpisodeRecord, Packer, RobotEventKind};
use super::settings::OracleSettings;
use super::tally::Tally;
use super::timeline::Timeline;

/// Packing's Table 1 columns, the keys of its tallies in order: robot grasps of large frames
/// (every grasp, right or wrong), small frames the robot packed alone and those the human packed
/// alone (each frame once, by its earliest packing; joint carries count for neither), and robot
/// withdrawals (inhibitory responses).
pub const PACKING_COUNTS: [&str; 4] = [
    ROBOT_COOPERATIVE,
    ROBOT_COMPLEMENTARY,
    HUMAN_SMALL,
    ROBOT_INHIBITORY,
];
/// Robot grasps of large frames.
pub const ROBOT_COOPERATIVE: &str = "robot_cooperative";
/// Small frames the robot packed alone.
pub const ROBOT_COMPLEMENTARY: &str = "robot_complementary";
/// Small frames the human packed alone.
pub const HUMAN_SMALL: &str = "human_small";
/// Robot withdrawals.
pub const ROBOT_INHIBITORY: &str = "robot_inhibitory";

/// What the robot actually did in a packing response.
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

impl RobotResponse {
    /// Its name in a judgement.
    pub fn label(self) -> Label {
        Label::Borrowed(match self {
            Self::Cooperative => "cooperative",
            Self::Complementary => "complementary",
            Self::Withdrawal => WITHDRAWAL,
            Self::None => NO_RESPONSE,
        })
    }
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
    pub expected: Label,
    /// What the robot did ([`WITHDRAWAL`] and [`NO_RESPONSE`] for every task).
    pub robot: Label,
    /// The frame the robot acted on; `None` for a missing response.
    pub object: Option<usize>,
    /// Whether the response keeps the task logic.
    pub correct: bool,
    /// Why it is wrong; `None` when correct.
    pub reason: Option<String>,
}

/// The verdict on one episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Judgement {
    /// Every response, in time order.
    pub responses: Vec<Response>,
    /// The task's tallies (packing's: the Table 1 columns, [`PACKING_COUNTS`]).
    pub counts: Tally,
    /// How many responses are wrong.
    pub wrong: usize,
    /// For every approach to a small frame the human reached for while the robot was on its way,
    /// the longest the robot went on (to a withdrawal, or to a grasp) after the reach began, as
    /// a share of the reaction time (1: it did not give way within the reaction time).
    #[serde(default)]
    pub yield_delays: Vec<f64>,
}

impl Judgement {
    /// A task's verdict from its `responses` (put in time order, the wrong ones counted), its
    /// tallies and the delays behind promptness.
    pub fn new(mut responses: Vec<Response>, counts: Tally, yield_delays: Vec<f64>) -> Self {
        responses.sort_by(|a, b| a.t.total_cmp(&b.t));
        let wrong = responses.iter().filter(|r| !r.correct).count();
        Self {
            responses,
            counts,
            wrong,
            yield_delays,
        }
    }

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
}

/// The paper's Table 1 identity of a packing episode: every large frame grasped by the robot
/// once, and every small frame packed by exactly one partner.
pub fn packing_complete(judgement: &Judgement, kinds: &[FrameKind]) -> bool {
    let small = kinds.iter().filter(|&&k| k == FrameKind::Small).count();
    let c = &judgement.counts;
    c.get(ROBOT_COOPERATIVE) == kinds.len() - small
        && c.get(ROBOT_COMPLEMENTARY) + c.get(HUMAN_SMALL) == small
}

/// Judges `record` by the packing task's logic (see the module rules for malformed records).
pub fn judge(record: &EpisodeRecord, settings: &OracleSettings) -> Judgement {
    let timeline = Timeline::new(record, settings.claim_distance());
    let tolerance = settings.target_tolerance();
    let mut responses = Vec::new();
    let mut counts = Tally::zeroed(&PACKING_COUNTS);
    for event in &timeline.events {
        let t = event.t;
        let sample = timeline.before(t);
        let human_target = sample.and_then(|s| timeline.target(s));
        // With no samples at all nothing is known to be free, so nothing is asked of the robot.
        let expected = sample.map_or(Expected::Inhibition, |s| {
            expected(timeline.kinds, &s.available, timeline.target(s)).expected
        });
        let targets = |a: f64, b: f64, k: usize| {
            timeline
                .during(a, b)
                .iter()
                .any(|s| timeline.target(s) == Some(k))
        };
        let (robot, object, reason) = match event.kind {
            RobotEventKind::Approach { .. } => continue,
            RobotEventKind::Withdraw { object } => {
                counts.add(ROBOT_INHIBITORY, 1);
                (RobotResponse::Withdrawal, object, None)
            }
            RobotEventKind::Grasp { object } if record.kinds[object] == FrameKind::Large => {
                counts.add(ROBOT_COOPERATIVE, 1);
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
                let taken = timeline.reached_throughout(object, t, settings.reaction_time());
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
            expected: expected.label(),
            robot: robot.label(),
            object: Some(object),
            correct: reason.is_none(),
            reason,
        });
    }
    responses.extend(missing::responses(record, &timeline, settings));
    let claims = missing::claims(
        &timeline,
        settings,
        |k| record.kinds[k] == FrameKind::Small,
        |s| {
            expected(timeline.kinds, &s.available, timeline.target(s))
                .expected
                .label()
        },
    );
    responses.extend(missing::persistent_approaches(record, &claims));
    let reaction = settings.reaction_time();
    let yield_delays = claims.iter().map(|c| c.delay(reaction)).collect();
    add_packings(record, &mut counts);
    Judgement::new(responses, counts, yield_delays)
}

/// Counts the small frames each partner packed alone: the earliest packing of each frame counts,
/// later ones of the same frame (a scene glitch) are ignored, and joint carries of small frames
/// count for neither partner.
fn add_packings(record: &EpisodeRecord, counts: &mut Tally) {
    for p in record.first_placements() {
        if record.kinds[p.object] != FrameKind::Small {
            continue;
        }
        match p.by {
            Packer::Robot => counts.add(ROBOT_COMPLEMENTARY, 1),
            Packer::Human => counts.add(HUMAN_SMALL, 1),
            Packer::Both => {}
        }
    }
}
