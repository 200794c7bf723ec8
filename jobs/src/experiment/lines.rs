//! The lines `neatfield experiment` prints: what the plan found, the runs skipped, each run at
//! its end, and the summary's main figures beside the paper's.

use std::path::Path;

use evolution::config::EvolutionConfig;
use evolution::study::Summary;

use super::plan::{Planned, Step};
use super::setup::Experiment;
use crate::run::RunEnd;

/// How many runs of a plan are finished (and of those successful), to resume, or new.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlanCounts {
    /// Runs at their end.
    pub done: usize,
    /// Of those, the successful ones.
    pub successes: usize,
    /// Runs to continue from a checkpoint.
    pub resumed: usize,
    /// Runs to start.
    pub new: usize,
}

impl PlanCounts {
    /// The counts of `plans`.
    pub fn of(plans: &[Planned]) -> PlanCounts {
        let count = |f: fn(&Step) -> bool| plans.iter().filter(|p| f(&p.step)).count();
        let done = count(|s| matches!(s, Step::Done { .. }));
        let resumed = count(|s| matches!(s, Step::Resume(_)));
        PlanCounts {
            done,
            successes: count(|s| matches!(s, Step::Done { success: true, .. })),
            resumed,
            new: plans.len() - done - resumed,
        }
    }
}

fn success_word(success: bool) -> &'static str {
    if success {
        "success"
    } else {
        "no success"
    }
}

/// The first line: the experiment, its configuration and what the plan found; `jobs` runs at
/// a time.
pub fn heading(
    dir: &Path,
    experiment: &Experiment,
    config: &EvolutionConfig,
    counts: &PlanCounts,
    jobs: u64,
) -> String {
    format!(
        "experiment {} (seed {}, {} runs, population {}, up to {} generations, protocol `{}`, fitness {}): {} finished, {} to resume, {} new; {} at a time",
        dir.display(),
        experiment.seed,
        experiment.runs,
        config.population.size,
        config.population.generations,
        experiment.protocol,
        experiment.fitness,
        counts.done,
        counts.resumed,
        counts.new,
        jobs
    )
}

/// The line of a run finished earlier, skipped; none for a run still to do.
pub fn skipped_line(p: &Planned) -> Option<String> {
    match p.step {
        Step::Done {
            success,
            generations,
        } => Some(format!(
            "{} (seed {}): finished earlier ({} after {generations} generations), skipped",
            p.name,
            p.seed,
            success_word(success)
        )),
        _ => None,
    }
}

/// The line of a run at its end (before the count of runs done).
pub fn finished_line(plan: &Planned, end: &RunEnd) -> String {
    let champion = match &end.population.champion {
        Some(c) => format!(
            "champion with {} hidden fields and {} enabled couplings, total {:.4}",
            c.genome.hidden_count(),
            c.genome.enabled_count(),
            c.fitness.total
        ),
        None => "no champion".to_string(),
    };
    format!(
        "{} (seed {}): {} after {} generations ({:.1} s), {champion}",
        plan.name,
        plan.seed,
        success_word(end.population.succeeded(&end.config)),
        end.population.generation + 1,
        end.elapsed_s
    )
}

/// The summary's main figures in one line, beside the paper's.
pub fn summary_line(summary: &Summary) -> String {
    let s = &summary.successes.ours;
    let mut line = format!("{} of {} runs succeeded", s.count, s.of);
    if let Some(g) = &summary.generations_to_success.ours {
        line.push_str(&format!(
            "; generations to success: mean {:.2}, median {} (paper: 97 of 100, mean 62.58, median 53)",
            g.mean, g.median
        ));
    }
    if let Some(r) = &summary.spearman.ours {
        line.push_str(&format!(
            "; Spearman r_s {:.2} (p {:.2e}; paper 0.73)",
            r.r, r.p
        ));
    }
    if !summary.unfinished_runs.is_empty() {
        line.push_str(&format!(
            "; unfinished: {}",
            summary.unfinished_runs.join(", ")
        ));
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    fn planned(name: &str, step: Step) -> Planned {
        Planned {
            name: name.to_string(),
            dir: name.into(),
            seed: 7,
            step,
        }
    }

    #[test]
    fn the_plan_is_counted_and_finished_runs_are_said_skipped() {
        let plans = [
            planned("run-000", Step::New),
            planned("run-001", Step::Resume(3)),
            planned(
                "run-002",
                Step::Done {
                    success: true,
                    generations: 12,
                },
            ),
            planned(
                "run-003",
                Step::Done {
                    success: false,
                    generations: 40,
                },
            ),
        ];
        assert_eq!(
            PlanCounts::of(&plans),
            PlanCounts {
                done: 2,
                successes: 1,
                resumed: 1,
                new: 1
            }
        );
        assert_eq!(skipped_line(&plans[0]), None);
        assert_eq!(
            skipped_line(&plans[3]).as_deref(),
            Some("run-003 (seed 7): finished earlier (no success after 40 generations), skipped")
        );
    }
}
