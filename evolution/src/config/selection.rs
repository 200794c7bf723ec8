//! How NEAT ranks the members of a species for offspring, parents and elites: by the weighted
//! total of their objectives (the paper), or by Pareto dominance over the objectives themselves.

use serde::{Deserialize, Serialize};

/// What selection compares members by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SelectionMode {
    /// The weighted mean of the objectives, `Fitness::total` (the paper).
    #[default]
    Scalar,
    /// Non-dominated rank, then crowding distance, over `Fitness::objectives` (NSGA-II within
    /// NEAT's species; docs/pareto.md).
    Pareto,
}

/// Selection: scalar fitness or Pareto ranks.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct SelectionConfig {
    /// What selection compares members by (paper: scalar).
    pub mode: SelectionMode,
}

impl SelectionConfig {
    /// Whether this is the paper's selection: a configuration dump then leaves the table out,
    /// so run folders of scalar runs stay byte for byte what they were.
    pub fn is_default(&self) -> bool {
        *self == SelectionConfig::default()
    }
}
