//! Experiments of many runs: seeds of their runs, the statistics (mean, median, standard
//! deviation, Spearman's rank correlation with its p-value) and the summary, from the run
//! folders alone.

mod beta;
mod compact;
mod compare;
mod error;
mod hypothesis;
mod markdown;
mod outcome;
pub mod paper;
mod records;
mod statistics;
mod summary;

pub use beta::{ln_gamma, regularized_incomplete_beta, student_t_two_sided};
pub use compact::{
    compact_run, compressed, read_records_text, FinalState, COMPRESSED_SUFFIX, FINAL_FILE,
    MAX_RECORDS_BYTES,
};
pub use compare::{Comparison, PairTests, StudyRow};
pub use error::StudyError;
pub use hypothesis::{
    fisher_exact, mann_whitney_u, mean_interval, median_interval, normal_upper_tail,
    student_t_quantile_95, wilson_interval, Interval, TestResult, Z_95,
};
pub use outcome::{
    is_run_folder, load_experiment, run_dirs, RunOutcome, RunState, Topology, PROTOCOL_FILE,
};
pub use records::{read_generations, read_lines, read_species};
pub use statistics::{mean, median, pearson, ranks, spearman, std_dev, Spearman, Stats};
pub use summary::{
    Compared, Count, FailedRun, PaperSpearman, Shortfall, SuccessfulRun, Summary, TopologyCount,
};

/// Summary file names inside an experiment folder.
pub const SUMMARY_JSON: &str = "summary.json";
/// The summary as Markdown tables.
pub const SUMMARY_MD: &str = "summary.md";

/// The seed of run `index` of an experiment: the experiment seed + index, so run i of
/// `experiment --seed S` is exactly `evolve --seed S+i` (each run mixes its seed before use).
pub fn run_seed(experiment_seed: u64, index: usize) -> u64 {
    experiment_seed.wrapping_add(index as u64)
}

/// Folder name of run `index` inside an experiment folder.
pub fn run_name(index: usize) -> String {
    format!("run-{index:03}")
}
