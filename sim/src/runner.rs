//! Who runs closed-loop episodes: this process on its rayon threads ([`LocalRunner`], the
//! default), or another runner, such as a cluster of workers on other machines. Every runner
//! must give what [`run_scenario`] gives for each episode, so results never depend on where
//! the episodes ran.

use controller::{ArchitectureSpec, DnfSettings};
use rayon::prelude::*;
use scenarios::Scenario;

use crate::error::SceneError;
use crate::fitness::{run_scenario, EmbodiedSettings, ScenarioResult};
use crate::task::Task;

/// One closed-loop episode to run: what [`run_scenario`] takes.
#[derive(Debug, Clone, Copy)]
pub struct EpisodeJob<'a> {
    /// The task.
    pub task: &'a dyn Task,
    /// The controller's architecture.
    pub spec: &'a ArchitectureSpec,
    /// The field settings.
    pub dnf: &'a DnfSettings,
    /// The layout and the human's script.
    pub scenario: &'a Scenario,
    /// Scene, control loop, oracle and weights.
    pub settings: &'a EmbodiedSettings,
    /// The episode's seed.
    pub seed: u64,
}

/// Why a runner could not run a set of episodes at all (a cluster lost, a timeout): unlike a
/// failed episode, which is a result, this ends the command.
pub type RunnerError = Box<dyn std::error::Error + Send + Sync>;

/// Runs sets of episodes.
pub trait EpisodeRunner: Sync {
    /// Runs `jobs`: one result per job, in order, each what [`run_scenario`] gives for it.
    fn run_episodes(
        &self,
        jobs: &[EpisodeJob<'_>],
    ) -> Result<Vec<Result<ScenarioResult, SceneError>>, RunnerError>;

    /// About how many episodes it runs at once: a hint for how much work to hand it in one
    /// batch, never something a result may depend on.
    fn parallelism(&self) -> usize {
        1
    }
}

/// Runs episodes in this process, in parallel on the current rayon pool.
#[derive(Debug, Clone, Copy, Default)]
pub struct LocalRunner;

impl EpisodeRunner for LocalRunner {
    fn run_episodes(
        &self,
        jobs: &[EpisodeJob<'_>],
    ) -> Result<Vec<Result<ScenarioResult, SceneError>>, RunnerError> {
        Ok(jobs
            .par_iter()
            .map(|j| run_scenario(j.task, j.spec, j.dnf, j.scenario, j.settings, j.seed))
            .collect())
    }

    fn parallelism(&self) -> usize {
        rayon::current_num_threads()
    }
}
