//! Responses the robot owed but never gave: a human waiting at a large frame, or taking a small
//! one while another lies free and the robot stands idle.

use crate::layout::FrameKind;

use super::expectation::{expected, Expectation, Expected};
use super::judge::{Response, RobotResponse};
use super::label::Label;
use super::record::{EpisodeRecord, RobotEventKind, Sample};
use super::settings::OracleSettings;
use super::timeline::Timeline;

/// A maximal run of consecutive samples sharing one key: the human's frame, and when it ends.
struct Period {
    /// The frame the human targets throughout.
    object: usize,
    /// Index of the first sample.
    first: usize,
    /// Time of the first sample.
    start: f64,
    /// Time of the first sample after the run, or of the last sample if the run reaches the end.
    end: f64,
}

/// The runs of samples for which `key` gives the same frame.
fn periods(samples: &[&Sample], key: impl Fn(&Sample) -> Option<usize>) -> Vec<Period> {
    let mut periods = Vec::new();
    let mut i = 0;
    while i < samples.len() {
        let Some(object) = key(samples[i]) else {
            i += 1;
            continue;
        };
        let first = i;
        while i < samples.len() && key(samples[i]) == Some(object) {
            i += 1;
        }
        let end = samples.get(i).or(samples.last()).map_or(f64::NAN, |s| s.t);
        periods.push(Period {
            object,
            first,
            start: samples[first].t,
            end,
        });
    }
    periods
}

/// The missing responses of the record, unsorted.
pub(super) fn responses(
    record: &EpisodeRecord,
    timeline: &Timeline<'_>,
    settings: &OracleSettings,
) -> Vec<Response> {
    let mut out = cooperative(record, timeline, settings.response_time());
    out.extend(complementary(
        record,
        timeline,
        settings.response_time(),
        settings.reaction_time(),
    ));
    out
}

/// Packing's expectation in `s`.
fn packing_expectation(timeline: &Timeline<'_>, s: &Sample) -> Expectation {
    expected(timeline.kinds, &s.available, timeline.target(s))
}

/// The targeted frame's kind, if it is a frame.
fn kind_of(timeline: &Timeline<'_>, s: &Sample) -> Option<(usize, FrameKind)> {
    timeline.target(s).map(|k| (k, timeline.kinds[k]))
}

/// The robot did not start toward the large frame the human waits at within the response time
/// (counted from when it has put down any other frame it holds), or withdrew from it while the
/// human kept waiting and did not come back within the response time (a robot that starts and
/// gives up leaves the human as alone as one that never starts).
fn cooperative(record: &EpisodeRecord, timeline: &Timeline<'_>, response: f64) -> Vec<Response> {
    let key = |s: &Sample| match kind_of(timeline, s) {
        Some((k, FrameKind::Large)) if timeline.available(s, k) => Some(k),
        _ => None,
    };
    let missing = |t: f64, object: usize, reason: String| Response {
        t,
        human_target: Some(object),
        expected: Expected::Cooperative.label(),
        robot: RobotResponse::None.label(),
        object: None,
        correct: false,
        reason: Some(reason),
    };
    let mut out = Vec::new();
    for p in periods(&timeline.samples, key) {
        // A robot with another frame in its gripper finishes that skill first (the read-out
        // withdraws only an action not yet at its grasp): its response time runs from when it
        // is free, as a busy robot is excused from a complementary response.
        let free = timeline.samples[p.first..]
            .iter()
            .take_while(|s| s.t < p.end)
            .find(|s| !timeline.holding_other(s, p.object))
            .map(|s| s.t);
        let Some(start) = free else {
            continue;
        };
        if p.end - start > response && !timeline.engaged(start, start + response, |j| j == p.object)
        {
            out.push(missing(
                start + response,
                p.object,
                format!(
                    "did not join the joint carry of the large frame {}",
                    record.place(p.object)
                ),
            ));
        }
        let withdrawals = timeline.events.iter().filter(|e| {
            e.kind == (RobotEventKind::Withdraw { object: p.object })
                && e.t >= p.start
                && e.t < p.end
        });
        for w in withdrawals {
            if p.end - w.t <= response {
                continue;
            }
            let back = timeline.started(w.t, w.t + response, |j| j == p.object);
            if !back {
                out.push(missing(
                    w.t + response,
                    p.object,
                    format!(
                        "withdrew from the large frame {} the human is waiting at and did not come back",
                        record.place(p.object)
                    ),
                ));
            }
        }
    }
    out
}

/// The robot stood idle while the human took a small frame and another small frame lay free
/// throughout the response time, or, when that frame was the only one left for the robot and
/// the robot did nothing at all, throughout the whole of a shorter reach that lasted longer
/// than the reaction time (a robot that never acts while the human packs every small frame
/// quickly is not complementary). A busy robot is excused: it cannot start a second action.
fn complementary(
    record: &EpisodeRecord,
    timeline: &Timeline<'_>,
    response: f64,
    reaction: f64,
) -> Vec<Response> {
    let key = |s: &Sample| match kind_of(timeline, s) {
        Some((k, FrameKind::Small))
            if packing_expectation(timeline, s).expected == Expected::Complementary =>
        {
            Some(k)
        }
        _ => None,
    };
    let mut out = Vec::new();
    for p in periods(&timeline.samples, key) {
        if p.end - p.start <= reaction {
            continue;
        }
        let deadline = p.start + response.min(p.end - p.start);
        // The window's samples all belong to the period (its end is the first sample after it).
        let window: Vec<&Sample> = timeline.samples[p.first..]
            .iter()
            .take_while(|s| s.t < p.end && s.t <= deadline)
            .copied()
            .collect();
        if window.iter().any(|s| s.robot_busy) {
            continue;
        }
        let allowed: Vec<Vec<usize>> = window
            .iter()
            .map(|s| packing_expectation(timeline, s).allowed)
            .collect();
        let free_throughout = allowed
            .first()
            .is_some_and(|first| first.iter().any(|j| allowed.iter().all(|a| a.contains(j))));
        // A reach shorter than the response time asks for the robot only when one small frame
        // is left for it (with several, the output field holds several bumps and the paper's
        // read-out gives no target), and only when the robot is idle: one on its way to any
        // frame, even a wrong one (judged on its own), is not standing by.
        let long = p.end - p.start > response;
        let single = allowed.iter().all(|a| a.len() == 1);
        let any_allowed = |j: usize| allowed.iter().any(|a| a.contains(&j));
        let acting = if long {
            timeline.engaged(p.start, deadline, any_allowed)
        } else {
            !single || timeline.engaged(p.start, deadline, |_| true)
        };
        if !free_throughout || acting {
            continue;
        }
        out.push(Response {
            t: deadline,
            human_target: Some(p.object),
            expected: Expected::Complementary.label(),
            robot: RobotResponse::None.label(),
            object: None,
            correct: false,
            reason: Some(format!(
                "did not take another small frame while the human took the one {}",
                record.place(p.object)
            )),
        });
    }
    out
}

/// An approach to a frame during which the human reached for that frame.
pub struct Claim {
    /// The frame.
    pub object: usize,
    /// The longest the human reached for it without a break while the robot was still on its
    /// way, s, at most the reaction time (reached only by an overdue approach).
    pub longest_s: f64,
    /// When the human had reached for it longer than the reaction time, and what the task asked
    /// for then, if it came to that in an approach that did not end in a grasp.
    pub overdue: Option<(f64, Label)>,
}

impl Claim {
    /// How long the robot went on, as a share of the `reaction` time: 1 when it did not give way
    /// within it (an overdue approach, or a grasp after it, reaches the whole reaction time).
    pub fn delay(&self, reaction: f64) -> f64 {
        if reaction <= 0.0 {
            return 1.0;
        }
        (self.longest_s / reaction).clamp(0.0, 1.0)
    }
}

/// Every approach to a frame `wanted` accepts (packing: the small ones) during which the human
/// reached for the frame: how long the robot went on after the human's reach began (up to the
/// grasp, for an approach that ended in one: a race the robot wins fairly still shows how slowly
/// it gave way). An overdue approach notes what `asked` says the task asked for then.
pub fn claims(
    timeline: &Timeline,
    settings: &OracleSettings,
    wanted: impl Fn(usize) -> bool,
    asked: impl Fn(&Sample) -> Label,
) -> Vec<Claim> {
    let reaction = settings.reaction_time();
    let mut claims = Vec::new();
    for (i, event) in timeline.events.iter().enumerate() {
        let RobotEventKind::Approach { object } = event.kind else {
            continue;
        };
        if !wanted(object) {
            continue;
        }
        let next = timeline.events.get(i + 1);
        // A grasp is judged by its own rule; only its delay is noted here.
        let grasped = next.is_some_and(|e| e.kind == RobotEventKind::Grasp { object });
        let end = next.map_or(f64::INFINITY, |e| e.t);
        let mut claim: Option<Claim> = None;
        // When the human's current reach for the frame began.
        let mut claimed_since: Option<f64> = None;
        // A reach lasts until the first sample without it, or until the approach ends.
        let note = |claim: &mut Option<Claim>, since: Option<f64>, until: f64| {
            if let (Some(c), Some(since)) = (claim.as_mut(), since) {
                if until.is_finite() {
                    c.longest_s = c.longest_s.max((until - since).min(reaction));
                }
            }
        };
        // An approach still under way when the record ends lasts to its last sample.
        let mut last = event.t;
        for s in timeline.during(event.t, end) {
            // The sample at the approach's end already shows the robot turning away: an approach
            // called off in the very cycle its reaction time ran out was called off in time.
            if s.t >= end {
                break;
            }
            last = s.t;
            if timeline.target(s) != Some(object) {
                note(&mut claim, claimed_since.take(), s.t);
                continue;
            }
            let since = *claimed_since.get_or_insert(s.t.max(event.t));
            let c = claim.get_or_insert(Claim {
                object,
                longest_s: 0.0,
                overdue: None,
            });
            if s.t - since > reaction {
                c.longest_s = reaction;
                c.overdue = (!grasped).then(|| (s.t, asked(s)));
                claimed_since = None;
                break;
            }
        }
        note(
            &mut claim,
            claimed_since,
            if end.is_finite() { end } else { last },
        );
        claims.extend(claim);
    }
    claims
}

/// Approaches that went on too long toward the small frame the human is taking: the robot kept
/// heading for frame k while the human had been reaching for k (visibly) for longer than the
/// reaction time. One response per such approach, stamped when the reaction time ran out; an
/// approach that ended in a grasp is left to the grasp's own judgement.
pub(super) fn persistent_approaches(record: &EpisodeRecord, claims: &[Claim]) -> Vec<Response> {
    claims
        .iter()
        .filter_map(|c| {
            let (t, expected) = c.overdue.clone()?;
            Some(Response {
                t,
                human_target: Some(c.object),
                expected,
                robot: RobotResponse::Complementary.label(),
                object: Some(c.object),
                correct: false,
                reason: Some(format!(
                    "kept going for the small frame {} that the human is taking",
                    record.place(c.object)
                )),
            })
        })
        .collect()
}
