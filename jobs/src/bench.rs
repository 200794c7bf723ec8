//! The speed of abstract evaluations (`neatfield bench`): one architecture scored under a
//! protocol many times, first on one thread, then on every core, as a run scores a generation.

use std::time::Instant;

use controller::{ArchitectureSpec, DnfSettings};
use rayon::prelude::*;
use scenarios::{Protocol, ScenarioError};

/// What one measurement found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EvaluationSpeed {
    /// Fields of the architecture.
    pub fields: usize,
    /// Evaluations of each run.
    pub evaluations: usize,
    /// Euler steps of the evaluations on one thread, in all.
    pub steps: u64,
    /// Wall time on one thread, s.
    pub single_s: f64,
    /// Wall time on every thread, s.
    pub parallel_s: f64,
    /// Threads of the parallel run.
    pub threads: usize,
}

/// Scores `spec` with seeds 0 to `evaluations - 1`, once after a first evaluation that fails
/// early if the architecture cannot be scored, on this thread and then on every thread.
pub fn measure_evaluations(
    spec: &ArchitectureSpec,
    protocol: &Protocol,
    settings: &DnfSettings,
    evaluations: usize,
) -> Result<EvaluationSpeed, ScenarioError> {
    let once = |seed: u64| scenarios::evaluate(spec, protocol, settings, seed).map(|e| e.steps);
    once(0)?;
    let start = Instant::now();
    let mut steps = 0;
    for seed in 0..evaluations as u64 {
        steps += once(seed)?;
    }
    let single_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    (0..evaluations as u64)
        .into_par_iter()
        .try_for_each(|seed| once(seed).map(|_| ()))?;
    let parallel_s = start.elapsed().as_secs_f64();
    Ok(EvaluationSpeed {
        fields: spec.fields.len(),
        evaluations,
        steps,
        single_s,
        parallel_s,
        threads: rayon::current_num_threads(),
    })
}

impl EvaluationSpeed {
    /// The line `neatfield bench` prints for the genome `name`.
    pub fn line(&self, name: &str) -> String {
        let n = self.evaluations as f64;
        format!(
            "  {name:<11} {:>4} fields, {:>5} steps/eval: 1 thread {:>8.1} eval/s ({:.3} ms/eval); {} threads {:>8.1} eval/s",
            self.fields,
            // No evaluations, no steps (rather than a division by zero).
            self.steps.checked_div(self.evaluations as u64).unwrap_or(0),
            n / self.single_s,
            1e3 * self.single_s / n,
            self.threads,
            n / self.parallel_s
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_gives_steps_per_evaluation_and_rates() {
        let speed = EvaluationSpeed {
            fields: 3,
            evaluations: 10,
            steps: 12_000,
            single_s: 0.5,
            parallel_s: 0.25,
            threads: 2,
        };
        assert_eq!(
            speed.line("minimal"),
            "  minimal        3 fields,  1200 steps/eval: 1 thread     20.0 eval/s (50.000 ms/eval); 2 threads     40.0 eval/s"
        );
    }
}
