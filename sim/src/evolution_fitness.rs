//! Evolving against episodes: an evaluator for the NEAT engine that gives every genome the
//! abstract seven-objective evaluation first and runs the embodied episodes only for genomes
//! that pass a pre-filter (and, with a share, are among the best of their generation); the
//! others keep a fitness below any embodied one.

use std::sync::atomic::{AtomicUsize, Ordering};

use controller::DnfSettings;
use evolution::neat::evidence::Evidence;
use evolution::neat::population::{Evaluator, Fitness};
use evolution::Genome;
use scenarios::{Protocol, Scenario};
use serde::Serialize;

use crate::fitness::{embodied_fitness, mix, EmbodiedSettings, RandomDraw};
use rayon::prelude::*;

/// How many genomes a stretch of evolution scored, and how many needed episodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct EmbodiedCounts {
    /// Genomes evaluated.
    pub genomes: usize,
    /// Genomes that passed the pre-filter and ran episodes.
    pub embodied: usize,
    /// Genomes that ran no episode (below the pre-filter or beyond the generation's share).
    pub saved: usize,
    /// Genomes that passed the pre-filter but were beyond the generation's share.
    pub beyond_share: usize,
    /// Episodes run.
    pub episodes: usize,
}

/// The fitness between the genomes that ran no episode (their abstract total, at most 1) and
/// those that did (1 + half the embodied score and success estimate, above 1): an embodied
/// run breeds a species from the genomes above it when it has two.
pub const EPISODE_FITNESS_FLOOR: f64 = 1.0;

/// The most the `episodes_right` objective gives a record with a wrong episode (scaled by its
/// share of right episodes): below the stop rule's 0.90, so such a record never stops a run.
const IMPERFECT_RECORD_CEILING: f64 = 0.89;

/// The default largest share of a generation's genomes that runs episodes.
pub const DEFAULT_EMBODIED_SHARE: f64 = 0.1;

/// Checks a share of genomes that run episodes: in (0, 1].
pub fn check_share(share: f64) -> Result<(), crate::SceneError> {
    if share > 0.0 && share <= 1.0 {
        return Ok(());
    }
    Err(crate::SceneError::Settings {
        origin: "embodied evaluation".to_string(),
        message: format!("the share of genomes that run episodes must be in (0, 1], not {share}"),
    })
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
    /// At most this share of a generation's genomes runs episodes (None: all that pass).
    max_share: Option<f64>,
    genomes: AtomicUsize,
    embodied: AtomicUsize,
    beyond_share: AtomicUsize,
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
        let set = &settings.episodes;
        for (key, value) in [
            ("episodes.max_failure_rate", set.max_failure_rate),
            ("episodes.confidence", set.confidence),
        ] {
            if !(value > 0.0 && value < 1.0) {
                return Err(crate::SceneError::Settings {
                    origin: "embodied evaluation".to_string(),
                    message: format!("{key} must be in (0, 1), not {value}"),
                });
            }
        }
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
            max_share: None,
            genomes: AtomicUsize::new(0),
            embodied: AtomicUsize::new(0),
            beyond_share: AtomicUsize::new(0),
            episodes: AtomicUsize::new(0),
        })
    }

    /// Lets at most `share` of each generation's genomes run episodes: elites with an embodied
    /// record (they always run), then, of those that pass the pre-filter, the best by abstract
    /// total, ties drawn by their evaluation seeds. Once the
    /// population has solved the abstract task nearly every genome passes the pre-filter, and
    /// the episodes of a generation would grow with the population.
    pub fn with_max_share(mut self, share: f64) -> Result<Self, crate::SceneError> {
        check_share(share)?;
        self.max_share = Some(share);
        Ok(self)
    }

    /// The counts since the last call (then starts counting afresh).
    pub fn take_counts(&self) -> EmbodiedCounts {
        let genomes = self.genomes.swap(0, Ordering::Relaxed);
        let embodied = self.embodied.swap(0, Ordering::Relaxed);
        EmbodiedCounts {
            genomes,
            embodied,
            saved: genomes - embodied.min(genomes),
            beyond_share: self.beyond_share.swap(0, Ordering::Relaxed),
            episodes: self.episodes.swap(0, Ordering::Relaxed),
        }
    }

    /// Episodes per embodied genome.
    pub fn episodes_per_genome(&self) -> usize {
        self.named.len() + self.settings.episodes.random
    }

    /// The names of the fitness objectives: the protocol's, the embodied score, and whether
    /// every episode was right.
    pub fn objective_names(&self) -> Vec<String> {
        let mut names = self.protocol.objective_names();
        names.push("embodied".to_string());
        names.push("episodes_right".to_string());
        names
    }

    /// Runs the episodes in stages: the named scenarios, then the random layouts (fixed or
    /// drawn from `seed`) in stages of `episodes.stage_size`, each only if every episode before
    /// it was right: a genome already wrong needs no more evidence. Returns `prior` with the
    /// episodes run added: an episode passes when every response in it was right, every frame
    /// handled and nothing failed; its graded score is its fitness total.
    fn episodes(
        &self,
        spec: &controller::ArchitectureSpec,
        seed: u64,
        prior: Evidence,
    ) -> Result<Evidence, crate::SceneError> {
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
        let named = self.named.len();
        let right = |r: &crate::fitness::ScenarioResult| {
            r.judgement.wrong == 0
                && r.outcome.report.failure.is_none()
                && r.judgement.task_complete(&r.outcome.record.kinds)
        };
        let stage_size = match self.settings.episodes.stage_size {
            0 => rest.len().max(1),
            n => n,
        };
        // (offset of the stage's first episode, its scenarios): episode seeds are the same
        // whatever the stage size.
        let stages = std::iter::once((0, self.named.as_slice())).chain(
            rest.chunks(stage_size)
                .enumerate()
                .map(|(k, chunk)| (named + k * stage_size, chunk)),
        );
        let mut results = Vec::new();
        for (offset, stage) in stages {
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
        let score_sum = results.iter().map(|r| r.fitness.total).sum::<f64>();
        let successes = results.iter().filter(|r| right(r)).count();
        Ok(prior.add(results.len() as u64, successes as u64, score_sum))
    }

    /// Whether a record makes the genome `confidence` likely to fail fewer than
    /// `max_failure_rate` of its episodes.
    fn credible(&self, evidence: &Evidence) -> bool {
        let set = &self.settings.episodes;
        evidence.failure_rate_below(set.max_failure_rate) >= set.confidence
    }

    /// The abstract evaluation: its objectives and total, or None if it cannot run.
    fn abstract_stage(&self, spec: &controller::ArchitectureSpec, seed: u64) -> Option<Fitness> {
        let evaluation = scenarios::evaluate(spec, &self.protocol, &self.dnf, seed).ok()?;
        Some(Fitness::new(evaluation.scores(), evaluation.total))
    }

    /// Whether an abstract result earns episodes.
    fn passes(&self, first: &Fitness) -> bool {
        first.objectives.iter().all(|&o| o >= self.prefilter)
    }

    /// A genome that runs no episodes: its abstract total (at most 1, below any embodied
    /// fitness, which is 1 + score), embodied objectives 0.
    fn without_episodes(&self, first: Option<Fitness>) -> Fitness {
        let names = self.protocol.objective_names().len();
        let mut fitness = first.unwrap_or(Fitness::new(vec![0.0; names], 0.0));
        fitness.objectives.extend([0.0, 0.0]);
        fitness
    }

    /// A genome that passed the pre-filter: its episodes on top of its abstract result, pooled
    /// with what `prior` (its fitness as an elite of the generation before) already knew of it
    /// when the episode set pools evidence.
    fn with_episodes(
        &self,
        spec: &controller::ArchitectureSpec,
        first: Fitness,
        seed: u64,
        prior: Option<&Fitness>,
    ) -> Fitness {
        self.embodied.fetch_add(1, Ordering::Relaxed);
        let known = prior
            .filter(|_| self.settings.episodes.pool_evidence)
            .and_then(|p| p.evidence)
            .unwrap_or_default();
        match self.episodes(spec, seed, known) {
            Ok(evidence) => {
                let score = evidence.mean_score();
                // 1 only when every episode ever seen of the genome was right, or its record
                // is credible, so that the run's stop rule (every objective >= 0.90) asks for
                // a record a confirmation can settle.
                let right = if evidence.flawless() || self.credible(&evidence) {
                    1.0
                } else {
                    IMPERFECT_RECORD_CEILING * evidence.successes as f64
                        / evidence.trials.max(1) as f64
                };
                let mut objectives = first.objectives;
                objectives.extend([score, right]);
                // Selection weighs whole episodes done right as much as the graded score: one
                // wrong response among many episodes barely moves the mean of the graded
                // components, and a genome wrong somewhere is not yet a controller. The
                // estimate of an episode's chance to be right grows with the evidence, so a
                // genome right in every episode of many generations outranks a lucky newcomer.
                Fitness {
                    objectives,
                    total: EPISODE_FITNESS_FLOOR + 0.5 * (score + evidence.success_estimate()),
                    evidence: self.settings.episodes.pool_evidence.then_some(evidence),
                }
            }
            // An episode that cannot even be set up scores as a pre-filter failure.
            Err(_) => self.without_episodes(Some(first)),
        }
    }
}

impl Evaluator for EmbodiedEvaluator {
    fn evaluate(&self, genome: &Genome, seed: u64) -> Fitness {
        // One genome alone is always within its share.
        let mut one = self.evaluate_all_with_priors(&[(genome, seed)], &[None]);
        one.remove(0)
    }

    fn evaluate_all(&self, jobs: &[(&Genome, u64)]) -> Vec<Fitness> {
        self.evaluate_all_with_priors(jobs, &vec![None; jobs.len()])
    }

    /// Without pooled evidence a candidate's confirmations only need to pass one by one.
    fn settles(&self, fitness: &Fitness) -> bool {
        !self.settings.episodes.pool_evidence || fitness.evidence.is_some_and(|e| self.credible(&e))
    }

    fn evaluate_all_with_priors(
        &self,
        jobs: &[(&Genome, u64)],
        priors: &[Option<&Fitness>],
    ) -> Vec<Fitness> {
        assert_eq!(priors.len(), jobs.len(), "one prior per genome");
        self.genomes.fetch_add(jobs.len(), Ordering::Relaxed);
        // An elite with an embodied record runs its episodes whatever its abstract draw and
        // whatever the share: its record is what selection for robustness rests on, and there
        // is one per species at most, far fewer than the share.
        let record: Vec<bool> = priors
            .iter()
            .map(|p| {
                self.settings.episodes.pool_evidence && p.is_some_and(|p| p.evidence.is_some())
            })
            .collect();
        let first: Vec<(controller::ArchitectureSpec, Option<Fitness>)> = jobs
            .par_iter()
            .map(|&(genome, seed)| {
                let spec = genome.architecture();
                let first = self.abstract_stage(&spec, seed);
                (spec, first)
            })
            .collect();
        let mut passed: Vec<usize> = (0..jobs.len())
            .filter(|&i| {
                first[i]
                    .1
                    .as_ref()
                    .is_some_and(|f| record[i] || self.passes(f))
            })
            .collect();
        let mut chosen = vec![false; jobs.len()];
        match self.max_share {
            None => passed.iter().for_each(|&i| chosen[i] = true),
            Some(share) => {
                // Records first, then the best abstract total; ties (many genomes score 1 once
                // the abstract task is solved) in an order drawn from their seeds, so the
                // choice is arbitrary but fixed.
                passed.sort_by(|&a, &b| {
                    let total = |i: usize| first[i].1.as_ref().map_or(0.0, |f| f.total);
                    record[b]
                        .cmp(&record[a])
                        .then_with(|| total(b).total_cmp(&total(a)))
                        .then_with(|| mix(jobs[a].1).cmp(&mix(jobs[b].1)))
                        .then(a.cmp(&b))
                });
                let budget = ((share * jobs.len() as f64).ceil() as usize).max(1);
                let mut taken = 0;
                for &i in &passed {
                    if record[i] || taken < budget {
                        chosen[i] = true;
                        taken += 1;
                    }
                }
                self.beyond_share
                    .fetch_add(passed.len() - taken, Ordering::Relaxed);
            }
        }
        first
            .into_par_iter()
            .zip(jobs.par_iter())
            .zip(chosen.into_par_iter())
            .zip(priors.par_iter())
            .map(
                |((((spec, first), &(_, seed)), chosen), &prior)| match first {
                    Some(first) if chosen => self.with_episodes(&spec, first, seed, prior),
                    first => self.without_episodes(first),
                },
            )
            .collect()
    }
}
