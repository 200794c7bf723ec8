//! Which runs of an experiment are still to do: new, to resume, or finished and skipped.

use std::path::{Path, PathBuf};

use evolution::config::EvolutionConfig;
use evolution::run::folder::{RunFolder, RunInfo, CHECKPOINT_FILE, CONFIG_FILE};
use evolution::study::{run_name, run_seed, RunOutcome, RunState, FINAL_FILE};

use super::setup::{config_difference, same_but_generations, write, Experiment};
use crate::error::JobsError;

/// What one run needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Step {
    /// Start it (no checkpoint yet).
    New,
    /// Continue it from the checkpoint of this generation.
    Resume(usize),
    /// Nothing: it is at its end, successful or not, after this many generations.
    Done {
        /// Whether its champion meets the stop rule.
        success: bool,
        /// Generations it ran.
        generations: usize,
    },
}

/// One run of the experiment and what it needs.
#[derive(Debug, Clone)]
pub struct Planned {
    /// Folder name.
    pub name: String,
    /// Run folder.
    pub dir: PathBuf,
    /// Seed of the run.
    pub seed: u64,
    /// What it needs.
    pub step: Step,
}

/// What makes a run folder not one of the experiment's, in words.
struct Problem(String);

/// Whether two run descriptions describe the same run (the version that wrote them aside).
fn same_run(a: &RunInfo, b: &RunInfo) -> bool {
    let mut b = b.clone();
    b.version.clone_from(&a.version);
    *a == b
}

/// The step of a compacted run (final.json, no checkpoint): done, unless the generation limit was
/// raised past a failed run's end, which needs the checkpoint compaction removed. Why it does
/// not fit the experiment, if it does not.
fn compacted_step(
    dir: &Path,
    name: &str,
    experiment: &Experiment,
    seed: u64,
    config: &EvolutionConfig,
) -> Result<Step, Problem> {
    let outcome = RunOutcome::load(dir).map_err(|e| Problem(format!("{name}: {e}")))?;
    let expected = experiment.run_info(seed);
    if !same_run(&expected, &outcome.info) {
        return Err(Problem(format!(
            "{name}: this compacted run (seed {}, protocol {}) is not run {seed} of this experiment (protocol {}, and its settings)",
            outcome.info.seed, outcome.info.protocol, expected.protocol
        )));
    }
    if !same_but_generations(&outcome.config, config) {
        return Err(Problem(format!(
            "{name}: the compacted run's configuration differs from the experiment's in more than population.generations: {}",
            config_difference(&outcome.config, config)
        )));
    }
    let success = outcome.state == RunState::Succeeded;
    if !success && config.population.generations > outcome.generations {
        return Err(Problem(format!(
            "{name}: failed after {} generations and was compacted (its checkpoint removed), so it cannot run to {}",
            outcome.generations, config.population.generations
        )));
    }
    Ok(Step::Done {
        success,
        generations: outcome.generations,
    })
}

/// The plan for runs 0..experiment.runs in `dir`. Every run folder already there is checked
/// first (seed, fitness, protocol, settings, configuration); all problems are reported at once
/// and nothing changes unless there are none. Then each existing run's generation limit
/// follows the experiment's.
pub fn plan(
    dir: &Path,
    experiment: &Experiment,
    config: &EvolutionConfig,
) -> Result<Vec<Planned>, JobsError> {
    let mut plans = Vec::new();
    let mut problems = Vec::new();
    let mut rewrite = Vec::new();
    for index in 0..experiment.runs {
        let name = run_name(index);
        let run_dir = dir.join(&name);
        let seed = run_seed(experiment.seed, index);
        let mut step = Step::New;
        if !run_dir.join(CHECKPOINT_FILE).exists() && run_dir.join(FINAL_FILE).exists() {
            match compacted_step(&run_dir, &name, experiment, seed, config) {
                Ok(done) => step = done,
                Err(Problem(e)) => problems.push(e),
            }
        } else if run_dir.join(CHECKPOINT_FILE).exists() {
            match RunFolder::open(&run_dir) {
                Err(e) => problems.push(format!("{name}: cannot resume: {e}")),
                Ok((folder, run_config, info, population)) => {
                    let expected = experiment.run_info(seed);
                    if !same_run(&expected, &info) {
                        problems.push(format!(
                            "{}: this run (seed {}, fitness {}, protocol {}) is not run {index} of this experiment (seed {seed}, fitness {}, protocol {}, and its settings)",
                            folder.path("run.json").display(),
                            info.seed,
                            info.fitness,
                            info.protocol,
                            expected.fitness,
                            expected.protocol
                        ));
                    } else if !same_but_generations(&run_config, config) {
                        problems.push(format!(
                            "{}: the run's configuration differs from the experiment's in more than population.generations: {}",
                            folder.path(CONFIG_FILE).display(),
                            config_difference(&run_config, config)
                        ));
                    }
                    if run_config != *config {
                        rewrite.push(folder.path(CONFIG_FILE));
                    }
                    step = if population.finished(config) {
                        Step::Done {
                            success: population.succeeded(config),
                            generations: population.generation + 1,
                        }
                    } else {
                        Step::Resume(population.generation)
                    };
                }
            }
        }
        plans.push(Planned {
            name,
            dir: run_dir,
            seed,
            step,
        });
    }
    if !problems.is_empty() {
        return Err(JobsError::Plan {
            dir: dir.to_path_buf(),
            problems,
        });
    }
    for path in rewrite {
        write(&path, &config.to_toml())?;
    }
    Ok(plans)
}
