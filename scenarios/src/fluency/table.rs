//! Fluency summed up like Table 1: per layout configuration, the mean and spread of each metric.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::oracle::{row_order, FrameCounts};

use super::Fluency;

/// Mean and standard deviation (sample, n - 1; 0 for a single episode) of one metric.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spread {
    /// The mean.
    pub mean: f64,
    /// The sample standard deviation.
    pub sd: f64,
}

impl Spread {
    fn of(values: &[f64]) -> Spread {
        let n = values.len();
        if n == 0 {
            return Spread::default();
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            let ss: f64 = values.iter().map(|v| (v - mean).powi(2)).sum();
            (ss / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        Spread { mean, sd }
    }
}

/// One configuration's fluency: episodes with a measurable record, and each metric's spread.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluencyRow {
    /// Small frames in the layout (None on the total row).
    pub small: Option<usize>,
    /// Large frames in the layout (None on the total row).
    pub large: Option<usize>,
    /// Episodes measured.
    pub episodes: usize,
    /// Task time, s.
    pub task_time_s: Spread,
    /// Human idle time, share of the task time.
    pub human_idle: Spread,
    /// Robot idle time, share of the task time.
    pub robot_idle: Spread,
    /// Concurrent activity, share of the task time.
    pub concurrent_activity: Spread,
    /// Functional delay, share of the task time.
    pub functional_delay: Spread,
}

impl FluencyRow {
    fn of(small: Option<usize>, large: Option<usize>, episodes: &[Fluency]) -> FluencyRow {
        let metric = |f: fn(&Fluency) -> f64| -> Spread {
            Spread::of(&episodes.iter().map(f).collect::<Vec<_>>())
        };
        FluencyRow {
            small,
            large,
            episodes: episodes.len(),
            task_time_s: metric(|f| f.task_time_s),
            human_idle: metric(|f| f.human_idle),
            robot_idle: metric(|f| f.robot_idle),
            concurrent_activity: metric(|f| f.concurrent_activity),
            functional_delay: metric(|f| f.functional_delay),
        }
    }
}

/// The fluency of every measured episode, per configuration in Table 1's row order, then a
/// total row over them all. Episodes without a measure (None) are left out.
pub fn fluency_rows<C: FrameCounts>(
    episodes: impl IntoIterator<Item = (C, Option<Fluency>)>,
) -> Vec<FluencyRow> {
    let mut groups: BTreeMap<(usize, usize), Vec<Fluency>> = BTreeMap::new();
    let mut all = Vec::new();
    for (config, fluency) in episodes {
        if let Some(f) = fluency {
            groups.entry(config.frame_counts()).or_default().push(f);
            all.push(f);
        }
    }
    let mut keys: Vec<(usize, usize)> = groups.keys().copied().collect();
    keys.sort_by_key(|&k| row_order(k));
    let mut rows: Vec<FluencyRow> = keys
        .into_iter()
        .map(|(small, large)| FluencyRow::of(Some(small), Some(large), &groups[&(small, large)]))
        .collect();
    rows.push(FluencyRow::of(None, None, &all));
    rows
}

/// The rows as aligned text: shares as percent, mean ± standard deviation.
pub fn render_fluency_table(rows: &[FluencyRow]) -> String {
    const HEADERS: [&str; 8] = [
        "small",
        "large",
        "episodes",
        "task time s",
        "human idle %",
        "robot idle %",
        "concurrent %",
        "func. delay %",
    ];
    let percent = |s: Spread| format!("{:.1} ± {:.1}", 100.0 * s.mean, 100.0 * s.sd);
    let lines: Vec<[String; 8]> = rows
        .iter()
        .map(|r| {
            let count = |c: Option<usize>| c.map_or(String::new(), |c| c.to_string());
            [
                r.small.map_or("total".to_string(), |s| s.to_string()),
                count(r.large),
                r.episodes.to_string(),
                format!("{:.1} ± {:.1}", r.task_time_s.mean, r.task_time_s.sd),
                percent(r.human_idle),
                percent(r.robot_idle),
                percent(r.concurrent_activity),
                percent(r.functional_delay),
            ]
        })
        .collect();
    let rows: Vec<Vec<String>> = lines.into_iter().map(Vec::from).collect();
    crate::text_table::right_aligned(&HEADERS, &rows)
}
