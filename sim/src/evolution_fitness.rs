//! Evolving against episodes: an evaluator for the NEAT engine that gives every genome the
//! abstract seven-objective evaluation first and runs the embodied episodes only for genomes
//! that pass a pre-filter; the others keep a fitness below any embodied one.

use std::sync::atomic::{AtomicUsize, Ordering};

use controller::DnfSettings;
use evolution::population::{Evaluator, Fitness};
use evolution::Genome;
use scenarios::{Protocol, Scenario};
use serde::Serialize;

use crate::fitness::{embodied_fitness, EmbodiedSettings, RandomDraw};

/// How many genomes a stretch of evolution scored, and how many needed episodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct EmbodiedCounts {
    /// Genomes evaluated.
    pub genomes: usize,
    /// Genomes that passed the pre-filter and ran episodes.
    pub embodied: usize,
    /// Genomes the pre-filter spared an episode.
    pub saved: usize,
    /// Episodes run.
    pub episodes: usize,
}

/// The embodied evaluator: abstract pre-filter, then closed-loop episodes.
pub struct EmbodiedEvaluator {
    protocol: Protocol,
    dnf: DnfSettings,
    settings: EmbodiedSettings,
    /// The named scenarios (first stage).
    named: Vec<Scenario>,
    /// The random layouts when they are the same for every evaluation.
    fixed_random: Option<Vec<Scenario>>,
    prefilter: f64,
    genomes: AtomicUsize,
    embodied: AtomicUsize,
    episodes: AtomicUsize,
}

impl EmbodiedEvaluator {
    /// An evaluator over the episodes of `settings`; a genome runs them only if every abstract
    /// objective is at least `prefilter`.
    pub fn new(
        protocol: Protocol,
        dnf: DnfSettings,
        settings: EmbodiedSettings,
        prefilter: f64,
    ) -> Result<Self, crate::SceneError> {
        if !(0.0..=1.0).contains(&prefilter) {
            return Err(crate::SceneError::Settings {
                origin: "embodied evaluation".to_string(),
                message: format!("the pre-filter threshold must be in [0, 1], not {prefilter}"),
            });
        }
        let named = settings.episodes.named()?;
        // Drawn once to check the settings even when each evaluation draws its own.
        let random = settings.episodes.random_for(0, &settings.scene)?;
        let fixed_random = (settings.episodes.random_draw == RandomDraw::Fixed).then_some(random);
        Ok(Self {
            protocol,
            dnf,
            settings,
            named,
            fixed_random,
            prefilter,
            genomes: AtomicUsize::new(0),
            embodied: AtomicUsize::new(0),
            episodes: AtomicUsize::new(0),
        })
    }

    /// The counts since the last call (then starts counting afresh).
    pub fn take_counts(&self) -> EmbodiedCounts {
        let genomes = self.genomes.swap(0, Ordering::Relaxed);
        let embodied = self.embodied.swap(0, Ordering::Relaxed);
        EmbodiedCounts {
            genomes,
            embodied,
            saved: genomes - embodied.min(genomes),
            episodes: self.episodes.swap(0, Ordering::Relaxed),
        }
    }

    /// Episodes per embodied genome.
    pub fn episodes_per_genome(&self) -> usize {
        self.named.len() + self.settings.episodes.random
    }

    /// Further evaluations a stop candidate must pass (the episode set's `confirmations`).
    pub fn confirmations(&self) -> usize {
        self.settings.episodes.confirmations
    }

    /// The names of the fitness objectives: the protocol's, the embodied score, and whether
    /// every episode was right.
    pub fn objective_names(&self) -> Vec<String> {
        let mut names = self.protocol.objective_names();
        names.push("embodied".to_string());
        names.push("episodes_right".to_string());
        names
    }

    /// Runs the episodes in two stages (the named scenarios, then the random layouts, fixed or
    /// drawn from `seed`, only if every named one was right: a genome already wrong there
    /// needs no more evidence, and the episodes not run score 0). Returns the embodied score,
    /// the "episodes right" objective and the fraction of right episodes. The objective is 1
    /// when every response of every episode was right, every frame handled and nothing
    /// failed; otherwise 0.89 times the fraction of right episodes, so that the run's stop
    /// rule (every objective >= 0.90) asks for all of them.
    fn episodes(
        &self,
        spec: &controller::ArchitectureSpec,
        seed: u64,
    ) -> Result<(f64, f64, f64), crate::SceneError> {
        let drawn;
        let rest = match &self.fixed_random {
            Some(fixed) => fixed.as_slice(),
            None => {
                drawn = self
                    .settings
                    .episodes
                    .random_for(seed, &self.settings.scene)?;
                drawn.as_slice()
            }
        };
        let (first, named) = (self.named.as_slice(), self.named.len());
        let total = named + rest.len();
        let all = total.max(1) as f64;
        let right = |r: &crate::fitness::ScenarioResult| {
            r.judgement.wrong == 0
                && r.outcome.report.failure.is_none()
                && r.judgement.task_complete(&r.outcome.record.kinds)
        };
        let mut results = Vec::new();
        for (offset, stage) in [(0, first), (named, rest)] {
            if stage.is_empty() {
                continue;
            }
            let (_, stage_results) = embodied_fitness(
                spec,
                &self.dnf,
                stage,
                &self.settings,
                seed.wrapping_add(offset as u64),
            )?;
            self.episodes.fetch_add(stage.len(), Ordering::Relaxed);
            let stage_right = stage_results.iter().all(right);
            results.extend(stage_results);
            if !stage_right {
                break;
            }
        }
        let score = results.iter().map(|r| r.fitness.total).sum::<f64>() / all;
        let right_count = results.iter().filter(|r| right(r)).count();
        let fraction = right_count as f64 / all;
        let right = if right_count == total {
            1.0
        } else {
            0.89 * fraction
        };
        Ok((score, right, fraction))
    }
}

impl Evaluator for EmbodiedEvaluator {
    fn evaluate(&self, genome: &Genome, seed: u64) -> Fitness {
        self.genomes.fetch_add(1, Ordering::Relaxed);
        let spec = genome.architecture();
        let zero = || Fitness {
            objectives: vec![0.0; self.protocol.objective_names().len() + 2],
            total: 0.0,
        };
        let Ok(evaluation) = scenarios::evaluate(&spec, &self.protocol, &self.dnf, seed) else {
            return zero();
        };
        let mut objectives = evaluation.scores();
        if objectives.iter().any(|&o| o < self.prefilter) {
            // Below any embodied fitness (those are 1 + score): the abstract total is at most 1.
            objectives.extend([0.0, 0.0]);
            return Fitness {
                objectives,
                total: evaluation.total,
            };
        }
        self.embodied.fetch_add(1, Ordering::Relaxed);
        match self.episodes(&spec, seed) {
            Ok((score, right, fraction)) => {
                objectives.extend([score, right]);
                // Selection weighs whole episodes done right as much as the graded score: one
                // wrong response among many episodes barely moves the mean of the graded
                // components, and a genome wrong somewhere is not yet a controller.
                Fitness {
                    objectives,
                    total: 1.0 + 0.5 * (score + fraction),
                }
            }
            // An episode that cannot even be set up scores as a pre-filter failure.
            Err(_) => {
                objectives.extend([0.0, 0.0]);
                Fitness {
                    objectives,
                    total: evaluation.total,
                }
            }
        }
    }
}
