//! The speed of closed-loop episodes (`neatfield bench --episodes`): one architecture on the
//! embodied fitness's episodes, first one at a time on this thread, then all at once on every
//! core, as an embodied evaluation runs them.

use std::time::Instant;

use controller::{ArchitectureSpec, DnfSettings};

use crate::error::SceneError;
use crate::fitness::{embodied_fitness, run_scenario, EmbodiedSettings};
use crate::settings::ArmDynamics;
use crate::task::Task;

/// What one measurement found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpisodesSpeed {
    /// Episodes in the set.
    pub episodes: usize,
    /// Their simulated time in all, s.
    pub simulated_s: f64,
    /// Wall time of the episodes one after the other on one thread, s.
    pub single_s: f64,
    /// Wall time of the same set on every thread, s.
    pub parallel_s: f64,
    /// Episodes the parallel run returned.
    pub parallel_episodes: usize,
    /// Threads of the parallel run.
    pub threads: usize,
    /// The robot's fidelity.
    pub dynamics: ArmDynamics,
}

/// Runs the episodes of `settings.episodes` of `spec` once on this thread (episode i with seed
/// i), then once on every thread.
pub fn measure_episodes(
    task: &dyn Task,
    spec: &ArchitectureSpec,
    dnf: &DnfSettings,
    settings: &EmbodiedSettings,
) -> Result<EpisodesSpeed, SceneError> {
    let scenarios = settings.episodes.resolve(task, &settings.scene)?;
    let start = Instant::now();
    let mut simulated_s = 0.0;
    for (i, s) in scenarios.iter().enumerate() {
        let r = run_scenario(task, spec, dnf, s, settings, i as u64)?;
        simulated_s += r.outcome.report.sim_time_s;
    }
    let single_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let (_, results) = embodied_fitness(task, spec, dnf, &scenarios, settings, 0)?;
    let parallel_s = start.elapsed().as_secs_f64();
    Ok(EpisodesSpeed {
        episodes: scenarios.len(),
        simulated_s,
        single_s,
        parallel_s,
        parallel_episodes: results.len(),
        threads: rayon::current_num_threads(),
        dynamics: settings.scene.robot.dynamics,
    })
}

impl EpisodesSpeed {
    /// The three lines `neatfield bench --episodes` prints, each ending in a newline.
    pub fn text(&self) -> String {
        let n = self.episodes as f64;
        format!(
            "{} episodes of the deployed genome ({:.1} simulated s on average, {} robot):\n\
             \x20 1 thread {:.2} episodes/s ({:.3} s per episode, {:.0}x real time); {} threads {:.2} episodes/s\n\
             \x20 one embodied genome (all {} episodes): {:.2} s on 1 thread, {:.2} s on {} threads\n",
            self.episodes,
            self.simulated_s / n,
            self.dynamics,
            n / self.single_s,
            self.single_s / n,
            self.simulated_s / self.single_s,
            self.threads,
            self.parallel_episodes as f64 / self.parallel_s,
            self.episodes,
            self.single_s,
            self.parallel_s,
            self.threads
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_text_gives_rates_per_thread_and_the_genome_s_time() {
        let speed = EpisodesSpeed {
            episodes: 4,
            simulated_s: 40.0,
            single_s: 2.0,
            parallel_s: 1.0,
            parallel_episodes: 4,
            threads: 2,
            dynamics: ArmDynamics::Kinematic,
        };
        assert_eq!(
            speed.text(),
            "4 episodes of the deployed genome (10.0 simulated s on average, kinematic robot):\n  \
             1 thread 2.00 episodes/s (0.500 s per episode, 20x real time); 2 threads 4.00 episodes/s\n  \
             one embodied genome (all 4 episodes): 2.00 s on 1 thread, 1.00 s on 2 threads\n"
        );
    }
}
