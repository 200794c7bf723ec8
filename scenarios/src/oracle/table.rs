//! A task's summary of many judged episodes, summed per layout configuration (small and large
//! counts) in the paper's Table 1 row order; packing's columns are Table 1's.

use std::borrow::Borrow;
use std::cmp::Reverse;
use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::layout::{FrameKind, Layout};

use super::judge::{
    Judgement, HUMAN_SMALL, ROBOT_COMPLEMENTARY, ROBOT_COOPERATIVE, ROBOT_INHIBITORY,
};
use super::record::EpisodeRecord;
use super::tally::Tally;

/// A column of a summary: its tally key and its header.
pub type SummaryColumn = (&'static str, &'static str);

/// Packing's summary columns: the paper's Table 1.
pub const PACKING_COLUMNS: [SummaryColumn; 4] = [
    (ROBOT_COOPERATIVE, "robot coop."),
    (ROBOT_COMPLEMENTARY, "robot comp."),
    (HUMAN_SMALL, "human small"),
    (ROBOT_INHIBITORY, "robot inhib."),
];

/// The configurations in the paper's row order (small, large).
const PAPER_ORDER: [(usize, usize); 8] = [
    (1, 0),
    (0, 1),
    (2, 0),
    (0, 2),
    (1, 1),
    (2, 1),
    (1, 2),
    (2, 2),
];

/// One row of a summary: the episodes of one configuration and their summed tallies.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SummaryRow {
    /// Small frames in the layout.
    pub small: usize,
    /// Large frames in the layout.
    pub large: usize,
    /// Episodes of this configuration.
    pub episodes: usize,
    /// Summed tallies.
    pub counts: Tally,
    /// Summed wrong responses.
    pub wrong: usize,
}

/// Anything that tells an episode's configuration: how many small and how many large frames.
pub trait FrameCounts {
    /// (small, large).
    fn frame_counts(&self) -> (usize, usize);
}

impl FrameCounts for [FrameKind] {
    fn frame_counts(&self) -> (usize, usize) {
        let small = self.iter().filter(|&&k| k == FrameKind::Small).count();
        (small, self.len() - small)
    }
}

impl FrameCounts for Vec<FrameKind> {
    fn frame_counts(&self) -> (usize, usize) {
        self.as_slice().frame_counts()
    }
}

impl FrameCounts for Layout {
    fn frame_counts(&self) -> (usize, usize) {
        self.counts()
    }
}

impl FrameCounts for EpisodeRecord {
    fn frame_counts(&self) -> (usize, usize) {
        self.kinds.frame_counts()
    }
}

impl FrameCounts for (usize, usize) {
    fn frame_counts(&self) -> (usize, usize) {
        *self
    }
}

impl<T: FrameCounts + ?Sized> FrameCounts for &T {
    fn frame_counts(&self) -> (usize, usize) {
        (**self).frame_counts()
    }
}

/// Where a configuration goes: the paper's rows first in its order, then the rest by total frames
/// and, within a total, more small frames first (as the paper puts 2-1 before 1-2).
pub(crate) fn row_order((small, large): (usize, usize)) -> (usize, usize, Reverse<usize>) {
    match PAPER_ORDER.iter().position(|&c| c == (small, large)) {
        Some(i) => (0, i, Reverse(0)),
        None => (1, small.saturating_add(large), Reverse(small)),
    }
}

/// Sums judged episodes per configuration, rows in the paper's order (others after it).
pub fn summary<C: FrameCounts, J: Borrow<Judgement>>(
    episodes: impl IntoIterator<Item = (C, J)>,
) -> Vec<SummaryRow> {
    let mut rows: BTreeMap<(usize, usize), SummaryRow> = BTreeMap::new();
    for (config, judgement) in episodes {
        let (small, large) = config.frame_counts();
        let judgement = judgement.borrow();
        let row = rows.entry((small, large)).or_insert(SummaryRow {
            small,
            large,
            episodes: 0,
            counts: Tally::default(),
            wrong: 0,
        });
        row.episodes += 1;
        row.counts += &judgement.counts;
        row.wrong += judgement.wrong;
    }
    let mut rows: Vec<SummaryRow> = rows.into_values().collect();
    rows.sort_by_key(|r| row_order((r.small, r.large)));
    rows
}

/// A summary as aligned text in `columns`, one line per row and a total line.
pub fn render_summary(columns: &[SummaryColumn], rows: &[SummaryRow]) -> String {
    let mut headers = vec!["small", "large", "episodes"];
    headers.extend(columns.iter().map(|(_, h)| *h));
    headers.push("wrong");
    let cells = |first: String, second: String, episodes: usize, c: &Tally, wrong: usize| {
        let mut cells = vec![first, second, episodes.to_string()];
        cells.extend(columns.iter().map(|(key, _)| c.get(key).to_string()));
        cells.push(wrong.to_string());
        cells
    };
    let mut lines: Vec<Vec<String>> = rows
        .iter()
        .map(|r| {
            let (small, large) = (r.small.to_string(), r.large.to_string());
            cells(small, large, r.episodes, &r.counts, r.wrong)
        })
        .collect();
    let mut total = Tally::default();
    for r in rows {
        total += &r.counts;
    }
    let episodes = rows.iter().map(|r| r.episodes).sum();
    let wrong = rows.iter().map(|r| r.wrong).sum();
    lines.push(cells(
        "total".into(),
        String::new(),
        episodes,
        &total,
        wrong,
    ));
    crate::text_table::right_aligned(&headers, &lines)
}
