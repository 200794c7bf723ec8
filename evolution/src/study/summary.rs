//! The summary of an experiment, built from its run folders alone.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::outcome::{RunOutcome, RunState};
use super::paper;
use super::statistics::{spearman, Spearman, Stats};

/// One of our figures beside the paper's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Compared<O, P = O> {
    /// Ours.
    pub ours: O,
    /// The paper's.
    pub paper: P,
}

/// `count` of `of`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Count {
    /// How many.
    pub count: usize,
    /// Out of how many.
    pub of: usize,
}

/// How many champions had one topology.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct TopologyCount {
    /// Hidden fields.
    pub hidden_fields: usize,
    /// Enabled couplings.
    pub enabled_couplings: usize,
    /// Champions with this topology.
    pub runs: usize,
}

/// The paper's Spearman correlation (it gives no p-value).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PaperSpearman {
    /// Successful runs it was computed over.
    pub n: usize,
    /// r_s.
    pub r: f64,
}

/// A successful run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SuccessfulRun {
    /// Run folder name.
    pub run: String,
    /// Seed of the run.
    pub seed: u64,
    /// Generations it took, the successful one included.
    pub generations: usize,
    /// Hidden fields of the champion.
    pub hidden_fields: usize,
    /// Enabled couplings of the champion.
    pub enabled_couplings: usize,
    /// Topology size: field genes plus enabled couplings.
    pub size: usize,
    /// First generation with more than one species.
    pub first_speciation: Option<usize>,
    /// Members of the winning species in the last generation.
    pub winning_species_size: Option<usize>,
    /// Population size of the run.
    pub population: usize,
}

/// An objective that stayed below the threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Shortfall {
    /// Objective name.
    pub objective: String,
    /// The champion's score.
    pub score: f64,
}

/// A run that reached the generation limit without success.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedRun {
    /// Run folder name.
    pub run: String,
    /// Seed of the run.
    pub seed: u64,
    /// Generations it ran.
    pub generations: usize,
    /// Hidden fields of its champion.
    pub hidden_fields: usize,
    /// Enabled couplings of its champion.
    pub enabled_couplings: usize,
    /// The champion's objectives below the threshold.
    pub below_threshold: Vec<Shortfall>,
}

/// Everything summary.json holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Run folders in the experiment.
    pub runs: Compared<usize>,
    /// Runs at their end (success or generation limit).
    pub finished: usize,
    /// Success threshold of every objective (of the first run).
    pub threshold: f64,
    /// Successful runs of all runs.
    pub successes: Compared<Count>,
    /// Generations the successful runs took.
    pub generations_to_success: Compared<Option<Stats>, Stats>,
    /// Hidden fields of the successful champions.
    pub hidden_fields: Compared<Option<Stats>, Stats>,
    /// Enabled couplings of the successful champions.
    pub enabled_couplings: Compared<Option<Stats>, Stats>,
    /// Successful champions with the minimal architecture (1 hidden field, 5 couplings).
    pub minimal_architecture: Compared<Count>,
    /// Successful champions below the minimal architecture.
    pub below_minimal: Compared<Count>,
    /// The most frequent topology of the successful champions.
    pub most_frequent_topology: Compared<Option<TopologyCount>, TopologyCount>,
    /// Every topology of the successful champions, most frequent first.
    pub topology_frequencies: Vec<TopologyCount>,
    /// Spearman r_s between topology size and generations, over the successful runs.
    pub spearman: Compared<Option<Spearman>, PaperSpearman>,
    /// First generation with more than one species, over the successful runs.
    pub first_speciation: Compared<Option<Stats>, usize>,
    /// Share of the population in the winning species at the end, over the successful runs.
    pub winning_species_share: Compared<Option<Stats>, f64>,
    /// The successful runs.
    pub successful_runs: Vec<SuccessfulRun>,
    /// The failed runs.
    pub failed_runs: Compared<Vec<FailedRun>, String>,
    /// Run folders not at their end yet.
    pub unfinished_runs: Vec<String>,
}

impl Summary {
    /// The summary of `runs`.
    pub fn of(runs: &[RunOutcome]) -> Summary {
        let successful: Vec<SuccessfulRun> = runs
            .iter()
            .filter(|r| r.state == RunState::Succeeded)
            .filter_map(|r| {
                let t = r.topology()?;
                Some(SuccessfulRun {
                    run: r.name.clone(),
                    seed: r.info.seed,
                    generations: r.generations,
                    hidden_fields: t.hidden_fields,
                    enabled_couplings: t.enabled_couplings,
                    size: t.size(),
                    first_speciation: r.first_speciation(),
                    winning_species_size: r.winning_species_size,
                    population: r.config.population.size,
                })
            })
            .collect();
        let failed: Vec<FailedRun> = runs
            .iter()
            .filter(|r| r.state == RunState::Failed)
            .map(|r| {
                let t = r.topology();
                FailedRun {
                    run: r.name.clone(),
                    seed: r.info.seed,
                    generations: r.generations,
                    hidden_fields: t.map_or(0, |t| t.hidden_fields),
                    enabled_couplings: t.map_or(0, |t| t.enabled_couplings),
                    below_threshold: r
                        .objectives_below_threshold()
                        .into_iter()
                        .map(|(objective, score)| Shortfall { objective, score })
                        .collect(),
                }
            })
            .collect();
        let column =
            |f: &dyn Fn(&SuccessfulRun) -> f64| -> Vec<f64> { successful.iter().map(f).collect() };
        let generations = column(&|r| r.generations as f64);
        let sizes = column(&|r| r.size as f64);
        let n = successful.len();
        let topologies = frequencies(&successful);
        let count = |f: &dyn Fn(&SuccessfulRun) -> bool| successful.iter().filter(|r| f(r)).count();
        let first_speciation: Vec<f64> = successful
            .iter()
            .filter_map(|r| r.first_speciation.map(|g| g as f64))
            .collect();
        let shares: Vec<f64> = successful
            .iter()
            .filter_map(|r| {
                r.winning_species_size
                    .map(|s| s as f64 / r.population.max(1) as f64)
            })
            .collect();
        let finished = runs
            .iter()
            .filter(|r| r.state != RunState::Unfinished)
            .count();
        Summary {
            runs: Compared {
                ours: runs.len(),
                paper: paper::RUNS,
            },
            finished,
            threshold: runs
                .first()
                .map_or(0.9, |r| r.config.stop.objective_threshold),
            // A run still going has neither succeeded nor failed yet.
            successes: Compared {
                ours: Count {
                    count: n,
                    of: finished,
                },
                paper: Count {
                    count: paper::SUCCESSES,
                    of: paper::RUNS,
                },
            },
            generations_to_success: Compared {
                ours: Stats::of(&generations),
                paper: paper::generations(),
            },
            hidden_fields: Compared {
                ours: Stats::of(&column(&|r| r.hidden_fields as f64)),
                paper: paper::hidden_fields(),
            },
            enabled_couplings: Compared {
                ours: Stats::of(&column(&|r| r.enabled_couplings as f64)),
                paper: paper::enabled_couplings(),
            },
            minimal_architecture: Compared {
                ours: Count {
                    count: count(&|r| r.hidden_fields == 1 && r.enabled_couplings == 5),
                    of: n,
                },
                paper: Count {
                    count: paper::MINIMAL,
                    of: paper::SUCCESSES,
                },
            },
            below_minimal: Compared {
                ours: Count {
                    count: count(&|r| r.hidden_fields < 1 || r.enabled_couplings < 5),
                    of: n,
                },
                paper: Count {
                    count: paper::BELOW_MINIMAL,
                    of: paper::SUCCESSES,
                },
            },
            most_frequent_topology: Compared {
                ours: topologies.first().copied(),
                paper: TopologyCount {
                    hidden_fields: 1,
                    enabled_couplings: 5,
                    runs: paper::MINIMAL,
                },
            },
            topology_frequencies: topologies,
            spearman: Compared {
                ours: spearman(&sizes, &generations),
                paper: PaperSpearman {
                    n: paper::SUCCESSES,
                    r: paper::SPEARMAN_R,
                },
            },
            first_speciation: Compared {
                ours: Stats::of(&first_speciation),
                paper: paper::FIRST_SPECIATION,
            },
            winning_species_share: Compared {
                ours: Stats::of(&shares),
                paper: paper::WINNING_SPECIES_SIZE as f64 / paper::POPULATION as f64,
            },
            successful_runs: successful,
            failed_runs: Compared {
                ours: failed,
                paper: paper::FAILED_RUNS.to_string(),
            },
            unfinished_runs: runs
                .iter()
                .filter(|r| r.state == RunState::Unfinished)
                .map(|r| r.name.clone())
                .collect(),
        }
    }
}

/// Topologies of the successful champions, most frequent first, then smallest first.
fn frequencies(runs: &[SuccessfulRun]) -> Vec<TopologyCount> {
    let mut counts: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for r in runs {
        *counts
            .entry((r.hidden_fields, r.enabled_couplings))
            .or_default() += 1;
    }
    let mut table: Vec<TopologyCount> = counts
        .into_iter()
        .map(|((hidden_fields, enabled_couplings), runs)| TopologyCount {
            hidden_fields,
            enabled_couplings,
            runs,
        })
        .collect();
    // The BTreeMap order breaks ties; the sort is stable.
    table.sort_by_key(|t| std::cmp::Reverse(t.runs));
    table
}
