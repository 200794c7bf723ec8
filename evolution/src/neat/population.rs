//! The population and one generation of NEAT for DNFs: evaluate, speciate, reproduce.

use rand::Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::config::{EvolutionConfig, StopRule};
use crate::genome::{Genome, Interface};
use crate::neat::crossover::crossover_with;
use crate::neat::evidence::Evidence;
use crate::neat::init::minimal_genome;
use crate::neat::innovation::InnovationTracker;
use crate::neat::mutation::mutate;
use crate::neat::seeds::{self, Purpose};
use crate::neat::selection;
use crate::neat::species::{choose_representatives, speciate, Species};

/// The objectives of one evaluation and their mean (the fitness NEAT selects on).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fitness {
    /// Objective scores in [0, 1].
    pub objectives: Vec<f64>,
    /// Weighted mean of the objectives.
    pub total: f64,
    /// What an evaluator that pools evidence across generations knows of the genome (None for
    /// one-off evaluations).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evidence: Option<Evidence>,
    /// What Pareto selection ranks when it is not `objectives` (None: `objectives`, tier 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pareto: Option<ParetoPoint>,
}

/// A genome's point for Pareto selection: every genome of a higher tier ranks before every
/// genome of a lower one, and genomes of one tier are sorted into fronts over `objectives`.
/// An embodied run ranks the genomes that ran episodes (tier 1) over their episode score's
/// parts, and the others (tier 0) over the pre-filter's abstract objectives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoPoint {
    /// The tier: higher ranks first.
    pub tier: u32,
    /// The objectives, every one maximised.
    pub objectives: Vec<f64>,
}

impl Fitness {
    /// A fitness from one evaluation, with no pooled evidence.
    pub fn new(objectives: Vec<f64>, total: f64) -> Fitness {
        Fitness {
            objectives,
            total,
            evidence: None,
            pareto: None,
        }
    }

    /// Whether the stop rule of `config` holds for this fitness.
    pub fn meets(&self, config: &EvolutionConfig) -> bool {
        let threshold = config.stop.objective_threshold;
        match config.stop.rule {
            StopRule::EveryObjective => {
                !self.objectives.is_empty() && self.objectives.iter().all(|&o| o >= threshold)
            }
            StopRule::Total => self.total >= threshold,
        }
    }

    /// Orders fitnesses: meeting the stop rule first, then by total.
    fn rank_key(&self, config: &EvolutionConfig) -> (bool, f64) {
        (self.meets(config), self.total)
    }
}

/// Scores genomes. The engine calls it in parallel; it must be a pure function of its inputs.
pub trait Evaluator: Sync {
    /// Evaluates `genome`, drawing any noise from `seed`.
    fn evaluate(&self, genome: &Genome, seed: u64) -> Fitness;

    /// Evaluates a generation's genomes, each with its seed, in order. The default evaluates
    /// each on its own, in parallel; an evaluator that spends an expensive stage only on the
    /// most promising genomes of a generation overrides it (the result must still depend on
    /// the genomes and seeds alone, never on the thread count).
    fn evaluate_all(&self, jobs: &[(&Genome, u64)]) -> Vec<Fitness> {
        jobs.par_iter()
            .map(|&(genome, seed)| self.evaluate(genome, seed))
            .collect()
    }

    /// Evaluates a generation's genomes as `evaluate_all` does, given what earlier evaluations
    /// learned of each (`priors[i]`: the fitness, with its evidence, of the genome `jobs[i]`
    /// continues, for a species elite carried over unchanged; `priors` is as long as `jobs`).
    /// An evaluator that pools evidence returns the pooled fitness; the default ignores the
    /// priors.
    fn evaluate_all_with_priors(
        &self,
        jobs: &[(&Genome, u64)],
        priors: &[Option<&Fitness>],
    ) -> Vec<Fitness> {
        let _ = priors;
        self.evaluate_all(jobs)
    }

    /// Whether a stop candidate's fitness, confirmations pooled in, is evidence enough to end
    /// the run (an evaluator that pools evidence can ask for a credible record; the default
    /// asks nothing beyond the stop rule).
    fn settles(&self, fitness: &Fitness) -> bool {
        let _ = fitness;
        true
    }

    /// Evaluates a stop candidate once more, to confirm it (`prior`: its fitness with its
    /// record, when the evaluator pools evidence). The default is the evaluation selection
    /// uses; an evaluator whose selection runs a cheaper model of the task confirms in the
    /// reference model.
    fn confirm(&self, genome: &Genome, seed: u64, prior: Option<&Fitness>) -> Fitness {
        match prior {
            Some(prior) => self
                .evaluate_all_with_priors(&[(genome, seed)], &[Some(prior)])
                .remove(0),
            None => self.evaluate(genome, seed),
        }
    }

    /// Confirms several stop candidates at once, one further evaluation each (`jobs[i]`: the
    /// genome, its seed and its fitness so far). Each result must be what [`Evaluator::confirm`]
    /// gives that candidate alone; an evaluator that can run them in one batch overrides it.
    fn confirm_all(&self, jobs: &[(&Genome, u64, Option<&Fitness>)]) -> Vec<Fitness> {
        jobs.iter()
            .map(|&(genome, seed, prior)| self.confirm(genome, seed, prior))
            .collect()
    }

    /// How many stop candidates [`Evaluator::confirm_all`] is best given at once: a hint from
    /// the cores or workers at hand. Confirmation results never depend on it.
    fn confirmation_width(&self) -> usize {
        1
    }

    /// Why some evaluations could not be done at all (an evaluator whose work runs elsewhere
    /// and was lost): the generation loop then stops with this message before it records or
    /// checkpoints the generation, whose fitnesses are not real. The default never fails.
    fn failure(&self) -> Option<String> {
        None
    }
}

impl<F: Fn(&Genome, u64) -> Fitness + Sync> Evaluator for F {
    fn evaluate(&self, genome: &Genome, seed: u64) -> Fitness {
        self(genome, seed)
    }
}

/// A member of the population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Individual {
    /// The genome.
    pub genome: Genome,
    /// Its fitness, once evaluated.
    pub fitness: Option<Fitness>,
    /// The species it belongs to, once speciated.
    pub species: Option<u32>,
    /// The species of its parents (none for the initial population).
    pub parent_species: Option<u32>,
    /// For an elite carried over unchanged: its last fitness, when that holds pooled evidence
    /// for the evaluator to build on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prior: Option<Fitness>,
}

impl Individual {
    /// This member copied unchanged into the next generation of species `species`, carrying
    /// its fitness as a prior when that holds pooled evidence.
    fn carried_over(&self, species: u32) -> Individual {
        Individual {
            genome: self.genome.clone(),
            fitness: None,
            species: None,
            parent_species: Some(species),
            prior: self.fitness.clone().filter(|f| f.evidence.is_some()),
        }
    }
}

/// The best genome found so far.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Champion {
    /// The genome.
    pub genome: Genome,
    /// Its fitness.
    pub fitness: Fitness,
    /// The generation it was first evaluated in (its fitness may pool later evaluations).
    pub generation: usize,
    /// Whether it passed the stop rule on its confirmation evaluations too.
    #[serde(default)]
    pub confirmed: bool,
}

/// A genome put to confirmation, and where its confirmations draw their seeds.
struct StopCandidate {
    genome: Genome,
    /// Its fitness before its confirmations.
    before: Fitness,
    /// The seed stream and generation its confirmation seeds derive from.
    stream: u64,
    generation: usize,
    is_champion: bool,
}

/// A candidate's confirmations so far.
struct Trial {
    /// Its fitness, the confirmations so far pooled in.
    fitness: Fitness,
    /// Confirmed (true) or failed (false), once known.
    outcome: Option<bool>,
    evaluations: usize,
}

/// The whole state of a run between generations (what a checkpoint holds).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Population {
    /// Seed every random draw of the run derives from.
    pub seed: u64,
    /// Current generation (0 = the initial population).
    pub generation: usize,
    /// Members of the current generation.
    pub members: Vec<Individual>,
    /// Species of the current generation.
    pub species: Vec<Species>,
    /// Next species id.
    pub next_species_id: u32,
    /// Innovation numbers and hidden field ids handed out so far.
    pub innovations: InnovationTracker,
    /// Best total fitness so far.
    pub best_fitness: f64,
    /// Generation in which `best_fitness` last improved.
    pub last_improved: usize,
    /// Evaluations run so far.
    pub evaluations: u64,
    /// The best genome so far.
    pub champion: Option<Champion>,
    /// The compatibility threshold of the next speciation when it adapts toward a target
    /// species count (None: the configured one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub threshold: Option<f64>,
}

impl Population {
    /// The initial population of the default interface (three inputs, one output).
    pub fn new(config: &EvolutionConfig, seed: u64) -> Population {
        Population::for_interface(config, &Interface::default(), seed)
    }

    /// The initial population: minimal genomes of `interface` (its ports, no couplings) drawn
    /// within bounds.
    pub fn for_interface(config: &EvolutionConfig, interface: &Interface, seed: u64) -> Population {
        let members = (0..config.population.size)
            .map(|i| Individual {
                genome: minimal_genome(
                    config,
                    interface,
                    &mut seeds::rng(seed, 0, i, Purpose::Initial),
                ),
                fitness: None,
                species: None,
                parent_species: None,
                prior: None,
            })
            .collect();
        Population {
            seed,
            generation: 0,
            members,
            species: Vec::new(),
            next_species_id: 1,
            innovations: InnovationTracker::for_interface(1, interface),
            best_fitness: -1.0,
            last_improved: 0,
            evaluations: 0,
            champion: None,
            threshold: None,
        }
    }

    /// Evaluates every member not yet evaluated, in parallel; each evaluation's seed is derived
    /// from (run seed, generation, member index), so thread count never changes a result.
    pub fn evaluate(&mut self, evaluator: &dyn Evaluator) {
        let (seed, generation) = (self.seed, self.generation);
        let pending: Vec<usize> = (0..self.members.len())
            .filter(|&i| self.members[i].fitness.is_none())
            .collect();
        let jobs: Vec<(&Genome, u64)> = pending
            .iter()
            .map(|&i| {
                let seed = seeds::derive(seed, generation, i, Purpose::Evaluation);
                (&self.members[i].genome, seed)
            })
            .collect();
        let priors: Vec<Option<&Fitness>> = pending
            .iter()
            .map(|&i| self.members[i].prior.as_ref())
            .collect();
        let results = evaluator.evaluate_all_with_priors(&jobs, &priors);
        assert_eq!(results.len(), jobs.len(), "one fitness per genome");
        for (&i, fitness) in pending.iter().zip(results) {
            self.members[i].fitness = Some(fitness);
        }
        self.evaluations += pending.len() as u64;
    }

    fn total(&self, i: usize) -> f64 {
        self.members[i].fitness.as_ref().map_or(0.0, |f| f.total)
    }

    /// Groups the evaluated members into species and updates species, population and champion
    /// records.
    pub fn speciate(&mut self, config: &EvolutionConfig) {
        let genomes: Vec<&Genome> = self.members.iter().map(|m| &m.genome).collect();
        let parents: Vec<Option<u32>> = self.members.iter().map(|m| m.parent_species).collect();
        let mut rng = seeds::rng(self.seed, self.generation, 0, Purpose::Speciation);
        let s = &config.speciation;
        let threshold = self.threshold.unwrap_or(s.threshold);
        let joined = speciate(
            &genomes,
            &parents,
            &mut self.species,
            &mut self.next_species_id,
            self.generation,
            threshold,
            config,
            &mut rng,
        );
        if s.target_species > 0 {
            let count = self.species.len();
            let next = match count.cmp(&s.target_species) {
                std::cmp::Ordering::Greater => threshold + s.threshold_step,
                std::cmp::Ordering::Less => (threshold - s.threshold_step).max(s.threshold_min),
                std::cmp::Ordering::Equal => threshold,
            };
            self.threshold = Some(next);
        }
        for (m, id) in self.members.iter_mut().zip(joined) {
            m.species = Some(id);
        }
        let generation = self.generation;
        for s in 0..self.species.len() {
            let best = self.species[s]
                .members
                .iter()
                .map(|&i| self.total(i))
                .fold(-1.0, f64::max);
            let species = &mut self.species[s];
            if best > species.best_fitness {
                species.best_fitness = best;
                species.last_improved = generation;
            }
        }
        self.refresh_champion();
        if let Some(best) = self.best_index(config) {
            let fitness = self.members[best]
                .fitness
                .clone()
                .unwrap_or(Fitness::new(vec![], 0.0));
            // A pooled record that grows counts as progress: counting only genomes evaluated
            // afresh let the species holding the record stagnate while young ones took its
            // offspring, and in `evolve --fitness embodied --seed 1` the population split into
            // 200 species too small to keep an elite.
            if fitness.total > self.best_fitness {
                self.best_fitness = fitness.total;
                self.last_improved = generation;
            }
            let better = match &self.champion {
                None => true,
                Some(c) => fitness.rank_key(config) > c.fitness.rank_key(config),
            };
            if better {
                self.champion = Some(Champion {
                    genome: self.members[best].genome.clone(),
                    fitness,
                    generation,
                    confirmed: false,
                });
            }
        }
    }

    /// When the champion lives on as an elite whose evaluator pools evidence, its record takes
    /// the newer, better-founded fitness (which may be lower: a lucky first draw does not keep
    /// the title once more evidence is in).
    fn refresh_champion(&mut self) {
        let Some(champion) = self.champion.as_mut() else {
            return;
        };
        let pooled = |f: &Fitness| f.evidence.map_or(0, |e| e.evaluations);
        let known = pooled(&champion.fitness);
        let newer = self
            .members
            .iter()
            .filter(|m| m.prior.is_some() && m.genome == champion.genome)
            .filter_map(|m| m.fitness.as_ref())
            .filter(|f| pooled(f) > known)
            .max_by_key(|f| pooled(f));
        if let Some(fitness) = newer {
            champion.fitness = fitness.clone();
        }
    }

    /// Index of this generation's best member: one meeting the stop rule first, then by total.
    pub fn best_index(&self, config: &EvolutionConfig) -> Option<usize> {
        self.best_among(config, |_| true)
    }

    /// Index of the best member (by [`Fitness::rank_key`], the first of equals) that `admit`
    /// lets in.
    fn best_among(
        &self,
        config: &EvolutionConfig,
        admit: impl Fn(&Individual) -> bool,
    ) -> Option<usize> {
        let key = |i: usize| {
            self.members[i]
                .fitness
                .as_ref()
                .map(|f| f.rank_key(config))
                .unwrap_or((false, -1.0))
        };
        (0..self.members.len())
            .filter(|&i| admit(&self.members[i]))
            .reduce(|a, b| if key(b) > key(a) { b } else { a })
    }

    /// Whether the run is over: it succeeded, or the last generation is done.
    pub fn finished(&self, config: &EvolutionConfig) -> bool {
        self.succeeded(config) || self.generation + 1 >= config.population.generations
    }

    /// Whether the champion meets the stop rule (and passed its confirmation evaluations, if any).
    pub fn succeeded(&self, config: &EvolutionConfig) -> bool {
        self.champion.as_ref().is_some_and(|c| {
            c.fitness.meets(config) && (config.stop.confirmation_evaluations == 0 || c.confirmed)
        })
    }

    /// Re-evaluates genomes that meet the stop rule with `stop.confirmation_evaluations`
    /// further noise seeds: the champion first, then, while none is confirmed, the best other
    /// members of the generation that meet the rule, up to `stop.candidates` genomes in all.
    ///
    /// Without evidence (abstract runs) every evaluation must pass; otherwise the champion's
    /// fitness becomes the worst of its evaluations (objective by objective), so a lucky genome
    /// no longer ends the run. With pooled evidence a candidate's evaluations run one after
    /// another, each adding to the record, until one fails the stop rule or the record meets it
    /// and the evaluator finds it evidence enough ([`Evaluator::settles`]): then it is
    /// confirmed. The candidates of a generation run side by side, one evaluation each a round
    /// ([`Evaluator::confirm_all`]), and the first in order that is confirmed wins, as if each
    /// had waited for those before it to fail. Either way the record, failures included,
    /// becomes the fitness of the candidate and of its copies in the generation, for an elite
    /// to carry on. A confirmed candidate other than the champion becomes the champion.
    pub fn confirm_champion(&mut self, evaluator: &dyn Evaluator, config: &EvolutionConfig) {
        if config.stop.confirmation_evaluations == 0
            || self.champion.as_ref().is_some_and(|c| c.confirmed)
        {
            return;
        }
        let candidates = self.stop_candidates(config);
        if candidates.iter().all(|c| c.before.evidence.is_some()) {
            let outcomes = self.confirm_together(evaluator, config, &candidates);
            for (candidate, (after, confirmed, evaluations)) in candidates.into_iter().zip(outcomes)
            {
                self.evaluations += evaluations as u64;
                self.settle_candidate(candidate, after, confirmed);
                if confirmed {
                    return;
                }
            }
        } else {
            for candidate in candidates {
                let (after, confirmed) = self.confirm(
                    evaluator,
                    config,
                    &candidate.genome,
                    &candidate.before,
                    (candidate.stream, candidate.generation),
                );
                self.settle_candidate(candidate, after, confirmed);
                if confirmed {
                    return;
                }
            }
        }
    }

    /// The generation's stop candidates in the order they are tried: the champion if it meets
    /// the stop rule, then the best other members that do, each genome once, up to
    /// `stop.candidates` in all.
    fn stop_candidates(&self, config: &EvolutionConfig) -> Vec<StopCandidate> {
        let mut candidates: Vec<StopCandidate> = Vec::new();
        if let Some(c) = self.champion.as_ref().filter(|c| c.fitness.meets(config)) {
            candidates.push(StopCandidate {
                genome: c.genome.clone(),
                before: c.fitness.clone(),
                stream: self.seed,
                generation: c.generation,
                is_champion: true,
            });
        }
        let mut tried: Vec<Genome> = candidates.iter().map(|c| c.genome.clone()).collect();
        while candidates.len() < config.stop.candidates.max(1) {
            let Some(i) = self.next_candidate(config, &tried) else {
                break;
            };
            let m = &self.members[i];
            // Each candidate other than the champion draws its confirmations from a stream of
            // its own, so that one hard layout does not fail every candidate of a generation.
            candidates.push(StopCandidate {
                genome: m.genome.clone(),
                before: m.fitness.clone().unwrap_or(Fitness::new(vec![], 0.0)),
                stream: seeds::derive(self.seed, self.generation, i, Purpose::Candidate),
                generation: self.generation,
                is_champion: false,
            });
            tried.push(m.genome.clone());
        }
        candidates
    }

    /// Runs the confirmations of candidates with records side by side (the first
    /// [`Evaluator::confirmation_width`] unresolved ones), a round at a time, until the outcome is
    /// known: every candidate failed, or one is confirmed and all before it failed. Candidates
    /// after a confirmed one stop. Per candidate: its fitness after its
    /// confirmations, whether it was confirmed, and how many evaluations it ran (those after
    /// the winner are never used).
    fn confirm_together(
        &self,
        evaluator: &dyn Evaluator,
        config: &EvolutionConfig,
        candidates: &[StopCandidate],
    ) -> Vec<(Fitness, bool, usize)> {
        let extra = config.stop.confirmation_evaluations;
        let mut trials: Vec<Trial> = candidates
            .iter()
            .map(|c| Trial {
                fitness: c.before.clone(),
                outcome: None,
                evaluations: 0,
            })
            .collect();
        loop {
            let winner = trials.iter().position(|t| t.outcome == Some(true));
            let limit = winner.unwrap_or(trials.len());
            // The first unresolved candidates, as many as the evaluator takes at once: those
            // after them are needed only if these fail.
            let running: Vec<usize> = (0..limit)
                .filter(|&i| trials[i].outcome.is_none())
                .take(evaluator.confirmation_width().max(1))
                .collect();
            if running.is_empty() {
                break;
            }
            let seeds: Vec<u64> = running
                .iter()
                .map(|&i| {
                    let c = &candidates[i];
                    // A genome whose record grew since a failed confirmation meets fresh seeds.
                    let pooled = c.before.evidence.map_or(1, |e| e.evaluations as usize);
                    let first = pooled.saturating_sub(1) * extra;
                    seeds::derive(
                        c.stream,
                        c.generation,
                        first + trials[i].evaluations,
                        Purpose::Confirmation,
                    )
                })
                .collect();
            let jobs: Vec<(&Genome, u64, Option<&Fitness>)> = running
                .iter()
                .zip(&seeds)
                .map(|(&i, &seed)| (&candidates[i].genome, seed, Some(&trials[i].fitness)))
                .collect();
            let results = evaluator.confirm_all(&jobs);
            for (&i, mut next) in running.iter().zip(results) {
                let trial = &mut trials[i];
                // An evaluation that could not run keeps the record it was given.
                if next.evidence.is_none() {
                    next.evidence = trial.fitness.evidence;
                }
                trial.fitness = next;
                trial.evaluations += 1;
                if !trial.fitness.meets(config) {
                    trial.outcome = Some(false);
                } else if evaluator.settles(&trial.fitness) {
                    trial.outcome = Some(true);
                } else if trial.evaluations >= extra {
                    trial.outcome = Some(false);
                }
            }
        }
        trials
            .into_iter()
            .map(|t| (t.fitness, t.outcome == Some(true), t.evaluations))
            .collect()
    }

    /// Keeps what a candidate's confirmations showed: its record for its copies in the
    /// generation, and the champion's state.
    fn settle_candidate(&mut self, candidate: StopCandidate, after: Fitness, confirmed: bool) {
        let StopCandidate {
            genome,
            before,
            generation,
            is_champion,
            ..
        } = candidate;
        if before.evidence.is_some() {
            for m in &mut self.members {
                if m.fitness.as_ref() == Some(&before) && m.genome == genome {
                    m.fitness = Some(after.clone());
                }
            }
        }
        // Without evidence a confirmed genome keeps the fitness it was picked on.
        let fitness = if confirmed && before.evidence.is_none() {
            before
        } else {
            after
        };
        if is_champion {
            if let Some(c) = self.champion.as_mut() {
                c.confirmed = confirmed;
                c.fitness = fitness;
            }
        } else if confirmed {
            self.champion = Some(Champion {
                genome,
                fitness,
                generation,
                confirmed: true,
            });
        }
    }

    /// The best member meeting the stop rule whose genome is neither the champion's nor among
    /// those `tried`.
    fn next_candidate(&self, config: &EvolutionConfig, tried: &[Genome]) -> Option<usize> {
        let champion = self.champion.as_ref().map(|c| &c.genome);
        self.best_among(config, |m| {
            m.fitness.as_ref().is_some_and(|f| f.meets(config))
                && Some(&m.genome) != champion
                && !tried.contains(&m.genome)
        })
    }

    /// Runs the confirmation evaluations of `genome` without evidence, all at once, their seeds
    /// drawn from `(stream, generation)` (the run's seed and the generation the champion was
    /// first evaluated in, or a candidate's own): the worst of them and `before`, objective by
    /// objective, and whether every one met the stop rule.
    fn confirm(
        &mut self,
        evaluator: &dyn Evaluator,
        config: &EvolutionConfig,
        genome: &Genome,
        before: &Fitness,
        (seed, generation): (u64, usize),
    ) -> (Fitness, bool) {
        let extra = config.stop.confirmation_evaluations;
        let seed_of = |i: usize| seeds::derive(seed, generation, i, Purpose::Confirmation);
        let results: Vec<Fitness> = (0..extra)
            .into_par_iter()
            .map(|i| evaluator.confirm(genome, seed_of(i), None))
            .collect();
        self.evaluations += extra as u64;
        let mut worst = before.clone();
        for f in &results {
            for (w, &o) in worst.objectives.iter_mut().zip(&f.objectives) {
                *w = w.min(o);
            }
            worst.total = worst.total.min(f.total);
        }
        (worst, results.iter().all(|f| f.meets(config)))
    }

    /// Breeds the next generation from the speciated current one, as the configured selection
    /// plans it ([`selection::select`]).
    pub fn reproduce(&mut self, config: &EvolutionConfig) {
        let generation = self.generation;
        let selection = selection::select(self, config);
        self.innovations.begin_generation();
        let mut next = Vec::with_capacity(config.population.size);
        for (species, plan) in self.species.iter().zip(&selection.species) {
            for &elite in &plan.elites {
                next.push(self.members[elite].carried_over(species.id));
            }
            let parents = &plan.parents;
            for _ in 0..plan.offspring {
                let mut rng = seeds::rng(self.seed, generation, next.len(), Purpose::Offspring);
                let mut child = if parents.len() == 1 {
                    self.members[parents[0]].genome.clone()
                } else {
                    // Two distinct survivors at random.
                    let ia = rng.random_range(0..parents.len());
                    let mut ib = rng.random_range(0..parents.len() - 1);
                    if ib >= ia {
                        ib += 1;
                    }
                    let (a, b) = (parents[ia], parents[ib]);
                    crossover_with(
                        &self.members[a].genome,
                        selection.fitness[a],
                        &self.members[b].genome,
                        selection.fitness[b],
                        &config.crossover,
                        &mut rng,
                    )
                };
                mutate(&mut child, config, &mut self.innovations, &mut rng);
                next.push(Individual {
                    genome: child,
                    fitness: None,
                    species: None,
                    parent_species: Some(species.id),
                    prior: None,
                });
            }
        }
        let genomes: Vec<&Genome> = self.members.iter().map(|m| &m.genome).collect();
        let mut rng = seeds::rng(self.seed, generation, 1, Purpose::Speciation);
        choose_representatives(&mut self.species, &genomes, &mut rng);
        self.members = next;
        self.generation += 1;
    }
}
