//! The record's samples and robot events cleaned and in time order, with the window queries the
//! judge needs.

use crate::layout::FrameKind;

use super::record::{EpisodeRecord, RobotEvent, RobotEventKind, Sample};

/// Finite-time samples and in-range events, each sorted by time (stably, so ties keep the
/// record's order).
pub struct Timeline<'a> {
    /// The frames' kinds.
    pub kinds: &'a [FrameKind],
    /// The samples.
    pub samples: Vec<&'a Sample>,
    /// The robot events.
    pub events: Vec<&'a RobotEvent>,
    /// How near the hand must be to the frame it heads for before the reach counts, cm.
    claim_distance_cm: f64,
}

impl<'a> Timeline<'a> {
    /// Cleans `record` by the module rules; a reach counts once the hand is within
    /// `claim_distance_cm` of its frame.
    pub fn new(record: &'a EpisodeRecord, claim_distance_cm: f64) -> Self {
        let n = record.kinds.len();
        let mut samples: Vec<&Sample> = record.samples.iter().filter(|s| s.t.is_finite()).collect();
        samples.sort_by(|a, b| a.t.total_cmp(&b.t));
        let mut events: Vec<&RobotEvent> = record
            .robot
            .iter()
            .filter(|e| e.t.is_finite() && e.kind.object() < n)
            .collect();
        events.sort_by(|a, b| a.t.total_cmp(&b.t));
        Self {
            kinds: &record.kinds,
            samples,
            events,
            claim_distance_cm,
        }
    }

    /// The human's target in `s`, dropped if it is not a frame, or if the hand is not yet near
    /// it: a partner can tell which frame the human reaches for only once the hand is over it,
    /// so the reaction time runs from there, not from the start of a long reach. A sample
    /// without positions keeps its target.
    pub fn target(&self, s: &Sample) -> Option<usize> {
        s.human_target
            .filter(|&k| k < self.kinds.len())
            .filter(|&k| match (s.hand_cm, s.frame_cm.get(k)) {
                (Some(hand), Some(&frame)) => (hand - frame).abs() <= self.claim_distance_cm,
                _ => true,
            })
    }

    /// Whether frame `k` is on the table in `s`.
    pub fn available(&self, s: &Sample, k: usize) -> bool {
        s.available.get(k).copied().unwrap_or(false)
    }

    /// The situation the robot acted in at `t`: the last sample strictly before `t` (a sample at
    /// `t` itself may already show the action's effect, e.g. the grasped frame gone), or the first
    /// sample if none precedes `t`.
    pub fn before(&self, t: f64) -> Option<&'a Sample> {
        let earlier = self.samples.partition_point(|s| s.t < t);
        self.samples.get(earlier.saturating_sub(1)).copied()
    }

    /// The samples in effect at some moment of [a, b]: the one in effect at `a` and those after it
    /// up to `b` (each holds from its time until the next sample's).
    pub fn during(&self, a: f64, b: f64) -> &[&'a Sample] {
        let upto_a = self.samples.partition_point(|s| s.t <= a);
        let upto_b = self.samples.partition_point(|s| s.t <= b);
        let start = upto_a.saturating_sub(1).min(upto_b);
        &self.samples[start..upto_b]
    }

    /// Whether the human reached for frame `k` in every sample of the `window` seconds before
    /// `t`: a reach a partner had time to see (one that starts after, or just as, the robot
    /// acts is no fault of the robot's).
    pub fn reached_throughout(&self, k: usize, t: f64, window: f64) -> bool {
        let samples = self.during(t - window, t);
        !samples.is_empty() && samples.iter().all(|s| self.target(s) == Some(k))
    }

    /// Whether the robot in `s` is still busy with a frame other than `k` that it has grasped:
    /// it cannot let that frame go to start toward `k` until the skill is done.
    pub fn holding_other(&self, s: &Sample, k: usize) -> bool {
        if !s.robot_busy {
            return false;
        }
        let upto = self.events.partition_point(|e| e.t <= s.t);
        upto > 0
            && matches!(self.events[upto - 1].kind, RobotEventKind::Grasp { object } if object != k)
    }

    /// Whether the robot went for a frame `wanted` accepts in [start, end]: it approached or
    /// grasped one in the window, or its last action before `start` was an approach or grasp of
    /// one (it was already on its way when the situation began).
    pub fn engaged(&self, start: f64, end: f64, wanted: impl Fn(usize) -> bool) -> bool {
        let before = self.events.partition_point(|e| e.t < start);
        let already = before > 0 && acts(self.events[before - 1], &wanted);
        already
            || self.events[before..]
                .iter()
                .take_while(|e| e.t <= end)
                .any(|e| acts(e, &wanted))
    }

    /// Whether the robot approached or grasped a frame `wanted` accepts after `after` (strictly)
    /// and up to `end`: a new start, whatever it was doing before.
    pub fn started(&self, after: f64, end: f64, wanted: impl Fn(usize) -> bool) -> bool {
        let first = self.events.partition_point(|e| e.t <= after);
        self.events[first..]
            .iter()
            .take_while(|e| e.t <= end)
            .any(|e| acts(e, &wanted))
    }
}

/// Whether `e` is an approach or grasp of a frame `wanted` accepts.
fn acts(e: &RobotEvent, wanted: impl Fn(usize) -> bool) -> bool {
    match e.kind {
        RobotEventKind::Approach { object } | RobotEventKind::Grasp { object } => wanted(object),
        RobotEventKind::Withdraw { .. } => false,
    }
}
