//! Evidence pooled over a genome's evaluations: when fitness is noisy, a genome that survives
//! as its species' elite is scored again each generation, and what its evaluator learned before
//! is carried along so that selection weighs everything seen of it, not one lucky draw.

use serde::{Deserialize, Serialize};

/// Pass/fail trials seen of one genome, over every evaluation its record has pooled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Evidence {
    /// Evaluations pooled.
    pub evaluations: u32,
    /// Trials run (for example episodes).
    pub trials: u64,
    /// Trials passed.
    pub successes: u64,
    /// Sum of a graded score in [0, 1] over the trials.
    pub score_sum: f64,
}

impl Evidence {
    /// This record with one more evaluation's trials added.
    pub fn add(self, trials: u64, successes: u64, score_sum: f64) -> Evidence {
        self.merged(Evidence {
            evaluations: 1,
            trials,
            successes,
            score_sum,
        })
    }

    /// Both records together (for example a champion's and its confirmation evaluations').
    pub fn merged(self, other: Evidence) -> Evidence {
        Evidence {
            evaluations: self.evaluations + other.evaluations,
            trials: self.trials + other.trials,
            successes: self.successes + other.successes,
            score_sum: self.score_sum + other.score_sum,
        }
    }

    /// The chance of the next trial passing by Laplace's rule of succession, (s + 1) / (n + 2):
    /// with no failure seen it still grows with the evidence, so a genome right in 400 trials
    /// ranks above one right in 40.
    pub fn success_estimate(&self) -> f64 {
        (self.successes as f64 + 1.0) / (self.trials as f64 + 2.0)
    }

    /// The mean graded score per trial (0 with no trial).
    pub fn mean_score(&self) -> f64 {
        if self.trials == 0 {
            0.0
        } else {
            self.score_sum / self.trials as f64
        }
    }

    /// The probability that a trial's chance of failing is below `rate`, given this record and
    /// a uniform prior on that chance (its posterior is Beta(failures + 1, successes + 1)):
    /// the chance that a binomial draw of trials + 1 at `rate` has more than `failures`
    /// successes. 0 for a rate of 0 or less, 1 for a rate of 1 or more.
    pub fn failure_rate_below(&self, rate: f64) -> f64 {
        if rate.is_nan() || rate <= 0.0 {
            return 0.0;
        }
        if rate >= 1.0 {
            return 1.0;
        }
        let failures = self.trials.saturating_sub(self.successes);
        let n = self.trials + 1;
        // P(X <= failures) for X ~ Binomial(n, rate), term by term in logarithms.
        let (ln_p, ln_q) = (rate.ln(), (-rate).ln_1p());
        let mut ln_choose = 0.0;
        let mut at_most = 0.0;
        for k in 0..=failures.min(n) {
            if k > 0 {
                ln_choose += ((n - k + 1) as f64).ln() - (k as f64).ln();
            }
            at_most += (ln_choose + k as f64 * ln_p + (n - k) as f64 * ln_q).exp();
        }
        (1.0 - at_most).clamp(0.0, 1.0)
    }

    /// Whether every trial seen passed (and there was one).
    pub fn flawless(&self) -> bool {
        self.trials > 0 && self.successes == self.trials
    }
}
