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
}

/// The record of a speciated (evaluated) generation.
pub fn record(population: &Population) -> FrontRecord {
    let points = pareto_selection::objectives(population);
    let ranking = pareto_selection::ranking(population);
    let members = ranking.fronts.first().cloned().unwrap_or_default();
    FrontRecord {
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
