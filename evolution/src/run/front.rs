//! What a Pareto run records of every generation's first front: front.jsonl, one line per
//! generation (only runs with `selection.mode = "pareto"` write it).

use std::fs;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::neat::pareto_selection;
use crate::neat::population::Population;
use crate::run::folder::RunError;

/// The file of a Pareto run folder with every generation's first front.
pub const FRONT_FILE: &str = "front.jsonl";

/// One line of front.jsonl: a speciated generation's non-dominated front.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrontRecord {
    /// Generation number (0 = initial population).
    pub generation: usize,
    /// Members on each front, the first front first (they sum to the population size).
    pub front_sizes: Vec<usize>,
    /// The first front's members (indices in the generation), in increasing order.
    pub members: Vec<usize>,
    /// Their objective vectors, in the same order.
    pub objectives: Vec<Vec<f64>>,
    /// The first front's Pareto tier (see [`ParetoPoint`](crate::neat::population::ParetoPoint)): 0, the default and left out, for
    /// the abstract objectives; 1 for an embodied run's episode score parts.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub tier: u32,
}

/// Tier 0 is left out, so abstract Pareto runs write front.jsonl as before tiers existed.
fn is_zero(tier: &u32) -> bool {
    *tier == 0
}

/// The record of a speciated (evaluated) generation.
pub fn record(population: &Population) -> FrontRecord {
    let points = pareto_selection::objectives(population);
    let ranking = pareto_selection::ranking(population);
    let members = ranking.fronts.first().cloned().unwrap_or_default();
    let tiers = pareto_selection::tiers(population);
    FrontRecord {
        tier: members.first().map_or(0, |&i| tiers[i]),
        generation: population.generation,
        front_sizes: ranking.fronts.iter().map(Vec::len).collect(),
        objectives: members.iter().map(|&i| points[i].clone()).collect(),
        members,
    }
}

/// The front records of the run folder `dir`, in generation order; none when it holds no
/// front.jsonl (a scalar run).
pub fn read(dir: &Path) -> Result<Vec<FrontRecord>, RunError> {
    let path = dir.join(FRONT_FILE);
    if !path.exists() {
        return Ok(Vec::new());
    }
    let text = fs::read_to_string(&path).map_err(|error| RunError::Io {
        path: path.clone(),
        error,
    })?;
    text.lines()
        .enumerate()
        .filter(|(_, line)| !line.trim().is_empty())
        .map(|(n, line)| {
            serde_json::from_str(line).map_err(|e| RunError::Corrupt {
                path: path.clone(),
                what: "front record",
                message: format!("line {}: {e}", n + 1),
            })
        })
        .collect()
}
