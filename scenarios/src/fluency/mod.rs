//! Human-robot fluency, the objective metrics of Hoffman (2019, "Evaluating fluency in
//! human-robot collaboration", IEEE THMS 49(3)): human idle time, robot idle time, concurrent
//! activity and functional delay, each a share of the task time, measured on an episode record.
//! Definitions and how they map onto the packing task: docs/fluency.md.

mod table;

use serde::{Deserialize, Serialize};

use crate::oracle::EpisodeRecord;

pub use table::{fluency_rows, render_fluency_table, FluencyRow, Spread};

/// The four metrics of one episode, each a share of the task time in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fluency {
    /// From the first sample to the task's end, s: the last frame packed, or the record's last
    /// sample when some frame never was.
    pub task_time_s: f64,
    /// Share of the task time the human was not working on a frame (H-IDLE).
    pub human_idle: f64,
    /// Share of the task time the robot was not working on a frame (R-IDLE).
    pub robot_idle: f64,
    /// Share of the task time both worked at once (C-ACT).
    pub concurrent_activity: f64,
    /// Share of the task time between one agent's activity ending and the other's starting,
    /// with both idle in between (F-DEL).
    pub functional_delay: f64,
}

/// Who was active over one stretch of the record.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Activity {
    human: bool,
    robot: bool,
}

impl Activity {
    fn anyone(self) -> bool {
        self.human || self.robot
    }
}

impl Fluency {
    /// The metrics of `record`, or None when it spans no time (fewer than one sample before the
    /// task's end). Each sample holds until the next (the record's rule); the human is active
    /// while `human_active`, the robot while `robot_busy`.
    pub fn measure(record: &EpisodeRecord) -> Option<Fluency> {
        let first = record.samples.first()?.t;
        let end = task_end(record)?;
        let task_time = end - first;
        if !task_time.is_finite() || task_time <= 0.0 {
            return None;
        }
        let mut human_idle = 0.0;
        let mut robot_idle = 0.0;
        let mut concurrent = 0.0;
        let mut delay = 0.0;
        // The agents whose activity ended into the current all-idle gap, and its length so far.
        let mut gap: Option<(Activity, f64)> = None;
        let mut previous: Option<Activity> = None;
        for (i, s) in record.samples.iter().enumerate() {
            let until = record.samples.get(i + 1).map_or(end, |n| n.t).min(end);
            let span = until - s.t;
            if !span.is_finite() || span <= 0.0 {
                continue;
            }
            let now = Activity {
                human: s.human_active,
                robot: s.robot_busy,
            };
            if !now.human {
                human_idle += span;
            }
            if !now.robot {
                robot_idle += span;
            }
            if now.human && now.robot {
                concurrent += span;
            }
            match (now.anyone(), previous) {
                (false, Some(before)) if before.anyone() => gap = Some((before, span)),
                (false, _) => {
                    if let Some((_, length)) = gap.as_mut() {
                        *length += span;
                    }
                }
                (true, _) => {
                    if let Some((enders, length)) = gap.take() {
                        let other_starts =
                            (enders.human && now.robot) || (enders.robot && now.human);
                        if other_starts {
                            delay += length;
                        }
                    }
                }
            }
            previous = Some(now);
        }
        Some(Fluency {
            task_time_s: task_time,
            human_idle: human_idle / task_time,
            robot_idle: robot_idle / task_time,
            concurrent_activity: concurrent / task_time,
            functional_delay: delay / task_time,
        })
    }

    /// The metrics as scores in [0, 1] where more is more fluent, in the order
    /// (human idle, robot idle, concurrent activity, functional delay): the embodied fitness's
    /// optional fluency objectives.
    pub fn scores(&self) -> [f64; 4] {
        [
            1.0 - self.human_idle,
            1.0 - self.robot_idle,
            self.concurrent_activity,
            1.0 - self.functional_delay,
        ]
    }
}

impl std::fmt::Display for Fluency {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "human idle {:.1}%, robot idle {:.1}%, concurrent {:.1}%, functional delay {:.1}% of {:.2} s",
            100.0 * self.human_idle,
            100.0 * self.robot_idle,
            100.0 * self.concurrent_activity,
            100.0 * self.functional_delay,
            self.task_time_s
        )
    }
}

/// Where the task ends: the last frame packed when every frame was, else the last sample.
fn task_end(record: &EpisodeRecord) -> Option<f64> {
    let all_packed = !record.kinds.is_empty() && record.packed.len() == record.kinds.len();
    if all_packed {
        record.packed.iter().map(|p| p.t).reduce(f64::max)
    } else {
        record.samples.last().map(|s| s.t)
    }
}
