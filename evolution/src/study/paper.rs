//! The paper's results (100 runs of the published configuration), for comparison.

use super::statistics::Stats;

/// Runs the paper made.
pub const RUNS: usize = 100;
/// Runs that succeeded.
pub const SUCCESSES: usize = 97;
/// Successful champions with exactly 1 hidden field and 5 enabled couplings.
pub const MINIMAL: usize = 15;
/// Successful champions below the minimal architecture.
pub const BELOW_MINIMAL: usize = 0;
/// Spearman r_s between topology size and generations to threshold (no p-value given).
pub const SPEARMAN_R: f64 = 0.73;
/// Generation of the first speciation in the traced run.
pub const FIRST_SPECIATION: usize = 9;
/// Members of the winning species at the end of the traced run, of a population of 1000.
pub const WINNING_SPECIES_SIZE: usize = 829;
/// Population of the traced run.
pub const POPULATION: usize = 1000;
/// What the paper says of its failed runs.
pub const FAILED_RUNS: &str = "3 runs, 3-4 hidden fields and 14-16 couplings, failing f4-f6";

/// Generations the successful runs took.
pub fn generations() -> Stats {
    stats(SUCCESSES, 62.58, 53.0, 35.61, 18.0, 199.0)
}

/// Hidden fields of the successful champions.
pub fn hidden_fields() -> Stats {
    stats(SUCCESSES, 1.89, 2.0, 0.80, 1.0, 4.0)
}

/// Enabled couplings of the successful champions.
pub fn enabled_couplings() -> Stats {
    stats(SUCCESSES, 9.34, 9.0, 3.38, 5.0, 17.0)
}

fn stats(n: usize, mean: f64, median: f64, std: f64, min: f64, max: f64) -> Stats {
    Stats {
        n,
        mean,
        median,
        std: Some(std),
        min,
        max,
    }
}
