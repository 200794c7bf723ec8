//! Experiments of many runs: seeds of their runs, the statistics (mean, median, standard
//! deviation, Spearman's rank correlation with its p-value) and the summary, from the run
//! folders alone.

mod beta;
mod error;
mod markdown;
mod outcome;
pub mod paper;
mod records;
mod statistics;
mod summary;

pub use beta::{ln_gamma, regularized_incomplete_beta, student_t_two_sided};
pub use error::StudyError;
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

/// The seed of run `index` of an experiment: SplitMix64 of (experiment seed + index), so the
/// same experiment seed always gives the same, well-spread run seeds.
pub fn run_seed(experiment_seed: u64, index: usize) -> u64 {
    let mut z = experiment_seed
        .wrapping_add(index as u64)
        .wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Folder name of run `index` inside an experiment folder.
pub fn run_name(index: usize) -> String {
    format!("run-{index:03}")
}
