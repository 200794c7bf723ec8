//! Evolving against episodes: an evaluator for the NEAT engine that gives every genome the
//! abstract seven-objective evaluation first and runs the embodied episodes only for genomes
//! that pass a pre-filter (and, with a share, are among the best of their generation); the
//! others keep a fitness below any embodied one. Both stages can run elsewhere: the episodes
//! through an [`EpisodeRunner`], the abstract evaluations through another [`Evaluator`].

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use controller::DnfSettings;
use evolution::neat::evidence::Evidence;
use evolution::neat::population::{Evaluator, Fitness, ParetoPoint};
use evolution::Genome;
use scenarios::{Protocol, Scenario};
use serde::Serialize;

use rayon::prelude::*;
use sim::fitness::{mix, EmbodiedSettings, RandomDraw, ScenarioResult};
use sim::runner::{EpisodeJob, EpisodeRunner, LocalRunner};
use sim::SceneError;

/// The seconds counted in `ns`, which starts again from 0.
fn seconds(ns: &AtomicU64) -> f64 {
    ns.swap(0, Ordering::Relaxed) as f64 * 1e-9
}

/// Adds the time since `start` to `ns`.
fn add_time(ns: &AtomicU64, start: Instant) {
    let elapsed = u64::try_from(start.elapsed().as_nanos()).unwrap_or(u64::MAX);
    ns.fetch_add(elapsed, Ordering::Relaxed);
}

/// The default runner: episodes on this process's threads.
static LOCAL_RUNNER: LocalRunner = LocalRunner;

/// How many genomes a stretch of evolution scored, and how many needed episodes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct EmbodiedCounts {
    /// Genomes evaluated.
    pub genomes: usize,
    /// Genomes that passed the pre-filter and ran episodes.
    pub embodied: usize,
    /// Genomes that ran no episode (below the pre-filter or beyond the generation's share).
    pub saved: usize,
    /// Genomes that passed the pre-filter but were beyond the generation's share.
    pub beyond_share: usize,
    /// Episodes run (those of confirmations included).
    pub episodes: usize,
    /// Of them, the episodes of stop candidates' confirmations (in `scene.robot.dynamics`; the
    /// others in `episodes.dynamics`).
    pub confirmation_episodes: usize,
    /// Batches of episodes handed to the runner in selection (its stages), and in
    /// confirmations: each waits for its slowest episode, so on many workers their number, not
    /// the episodes, bounds the wall time (docs/cluster.md).
    pub episode_batches: usize,
    /// ... in confirmations.
    pub confirmation_batches: usize,
    /// Episodes a runner wider than a stage ran ahead of it and no record read, because the
    /// genome went wrong before them (not in `episodes`).
    pub episodes_ahead_unused: usize,
    /// Wall time in the abstract stage of selection, s.
    pub abstract_s: f64,
    /// Wall time in the episodes of selection, s.
    pub episodes_s: f64,
    /// Wall time in confirmations (their abstract stage and episodes), s.
    pub confirmations_s: f64,
}

/// The fitness between the genomes that ran no episode (their abstract total, at most 1) and
/// those that did (1 + half the embodied score and success estimate, above 1): an embodied
/// run breeds a species from the genomes above it when it has two.
pub const EPISODE_FITNESS_FLOOR: f64 = 1.0;

/// The most the `episodes_right` objective gives a record with a wrong episode (scaled by its
/// share of right episodes): below the stop rule's 0.90, so such a record never stops a run.
const IMPERFECT_RECORD_CEILING: f64 = 0.89;

/// The default pre-filter: every abstract objective at least this before a genome runs
/// episodes.
pub const DEFAULT_PREFILTER: f64 = 0.75;

/// The default largest share of a generation's genomes that runs episodes.
pub const DEFAULT_EMBODIED_SHARE: f64 = 0.1;

/// Checks a share of genomes that run episodes: in (0, 1].
pub fn check_share(share: f64) -> Result<(), SceneError> {
    if share > 0.0 && share <= 1.0 {
        return Ok(());
    }
    Err(SceneError::Settings {
        origin: "embodied evaluation".to_string(),
        message: format!("the share of genomes that run episodes must be in (0, 1], not {share}"),
    })
}

/// The embodied evaluator: abstract pre-filter, then closed-loop episodes.
pub struct EmbodiedEvaluator<'a> {
    task: &'static dyn sim::Task,
    protocol: Protocol,
    dnf: DnfSettings,
    /// The episodes of selection: the settings given, the arm in `episodes.dynamics`.
    settings: EmbodiedSettings,
    /// The episodes of a stop candidate's confirmations: the settings as given.
    confirm_settings: EmbodiedSettings,
    /// The named scenarios (first stage).
    named: Vec<Scenario>,
    /// The random layouts when they are the same for every evaluation.
    fixed_random: Option<Vec<Scenario>>,
    prefilter: f64,
    /// At most this share of a generation's genomes runs episodes (None: all that pass).
    max_share: Option<f64>,
    /// Whether each fitness carries the point Pareto selection ranks (see
    /// [`EmbodiedEvaluator::for_pareto`]).
    pareto: bool,
    genomes: AtomicUsize,
    embodied: AtomicUsize,
    beyond_share: AtomicUsize,
    episodes: AtomicUsize,
    confirmation_episodes: AtomicUsize,
    episode_batches: AtomicUsize,
    confirmation_batches: AtomicUsize,
    episodes_ahead_unused: AtomicUsize,
    /// Nanoseconds in the abstract stage and the episodes of selection, and in confirmations.
    abstract_ns: AtomicU64,
    episodes_ns: AtomicU64,
    confirmations_ns: AtomicU64,
    /// Who runs the episodes.
    runner: &'a dyn EpisodeRunner,
    /// Who runs the abstract stage (None: this process).
    remote_abstract: Option<&'a dyn Evaluator>,
    /// Why a runner could not run a generation's work, once it failed.
    failure: Mutex<Option<String>>,
}

/// One genome's episodes, run stage by stage.
struct EpisodePlan<'s> {
    spec: &'s controller::ArchitectureSpec,
    seed: u64,
    /// Its random layouts (fixed, or drawn from its seed).
    rest: std::borrow::Cow<'s, [Scenario]>,
    results: Vec<ScenarioResult>,
    /// Episodes after `results` already run ahead of their stage (None: could not be set up).
    ahead: std::collections::VecDeque<Option<ScenarioResult>>,
    /// Still right after every stage so far (and none failed to run).
    going: bool,
    /// An episode of it could not be set up.
    failed: bool,
}

impl EpisodePlan<'_> {
    /// Its episodes: the `named` scenarios, then its random layouts.
    fn len(&self, named: usize) -> usize {
        named + self.rest.len()
    }

    /// Where a stage of `length` episodes from its record's end stops.
    fn stage_end(&self, named: usize, length: usize) -> usize {
        self.results
            .len()
            .saturating_add(length)
            .min(self.len(named))
    }

    /// The index of its next episode not yet run.
    fn next(&self) -> usize {
        self.results.len() + self.ahead.len()
    }
}

impl<'a> EmbodiedEvaluator<'a> {
    /// An evaluator over the episodes of `settings`; a genome runs them only if every abstract
    /// objective is at least `prefilter`.
    pub fn new(
        task: &'static dyn sim::Task,
        protocol: Protocol,
        dnf: DnfSettings,
        settings: EmbodiedSettings,
        prefilter: f64,
    ) -> Result<Self, SceneError> {
        let set = &settings.episodes;
        for (key, value) in [
            ("episodes.max_failure_rate", set.max_failure_rate),
            ("episodes.confidence", set.confidence),
        ] {
            if !(value > 0.0 && value < 1.0) {
                return Err(SceneError::Settings {
                    origin: "embodied evaluation".to_string(),
                    message: format!("{key} must be in (0, 1), not {value}"),
                });
            }
        }
        if !(0.0..=1.0).contains(&prefilter) {
            return Err(SceneError::Settings {
                origin: "embodied evaluation".to_string(),
                message: format!("the pre-filter threshold must be in [0, 1], not {prefilter}"),
            });
        }
        let problems = task.problems(&settings);
        if !problems.is_empty() {
            return Err(SceneError::Settings {
                origin: format!("embodied evaluation of task `{}`", task.name()),
                message: problems.join("; "),
            });
        }
        let named = settings.episodes.named(task)?;
        // Drawn once to check the settings even when each evaluation draws its own.
        let random = settings.episodes.random_for(task, 0, &settings.scene)?;
        let fixed_random = (settings.episodes.random_draw == RandomDraw::Fixed).then_some(random);
        let confirm_settings = settings.clone();
        let mut settings = settings;
        settings.scene.robot.dynamics = settings.episodes.dynamics;
        Ok(Self {
            task,
            protocol,
            dnf,
            settings,
            confirm_settings,
            named,
            fixed_random,
            prefilter,
            max_share: None,
            pareto: false,
            genomes: AtomicUsize::new(0),
            embodied: AtomicUsize::new(0),
            beyond_share: AtomicUsize::new(0),
            episodes: AtomicUsize::new(0),
            confirmation_episodes: AtomicUsize::new(0),
            episode_batches: AtomicUsize::new(0),
            confirmation_batches: AtomicUsize::new(0),
            episodes_ahead_unused: AtomicUsize::new(0),
            abstract_ns: AtomicU64::new(0),
            episodes_ns: AtomicU64::new(0),
            confirmations_ns: AtomicU64::new(0),
            runner: &LOCAL_RUNNER,
            remote_abstract: None,
            failure: Mutex::new(None),
        })
    }

    /// Gives every fitness the point Pareto selection ranks: a genome that ran episodes is in
    /// tier 1 with the mean of its episode score's parts ([`sim::fitness::PART_NAMES`]) over
    /// the episodes of this evaluation; the others are in tier 0 with their abstract
    /// objectives. Without it (scalar selection) fitnesses are as before Pareto selection.
    pub fn for_pareto(mut self) -> Self {
        self.pareto = true;
        self
    }

    /// Runs the episodes on `runner` and, if given, the abstract stage on `abstract_stage`
    /// (which must score as [`scenarios::evaluate`] does): a cluster of workers. Results are
    /// the same as with the local default.
    pub fn with_runner(
        mut self,
        runner: &'a dyn EpisodeRunner,
        abstract_stage: Option<&'a dyn Evaluator>,
    ) -> Self {
        self.runner = runner;
        self.remote_abstract = abstract_stage;
        self
    }

    fn fail(&self, message: String) {
        if let Ok(mut f) = self.failure.lock() {
            f.get_or_insert(message);
        }
    }

    /// Lets at most `share` of each generation's genomes run episodes: elites with an embodied
    /// record (they always run), then, of those that pass the pre-filter, the best by abstract
    /// total, ties drawn by their evaluation seeds. Once the
    /// population has solved the abstract task nearly every genome passes the pre-filter, and
    /// the episodes of a generation would grow with the population.
    pub fn with_max_share(mut self, share: f64) -> Result<Self, SceneError> {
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
            confirmation_episodes: self.confirmation_episodes.swap(0, Ordering::Relaxed),
            episode_batches: self.episode_batches.swap(0, Ordering::Relaxed),
            confirmation_batches: self.confirmation_batches.swap(0, Ordering::Relaxed),
            episodes_ahead_unused: self.episodes_ahead_unused.swap(0, Ordering::Relaxed),
            abstract_s: seconds(&self.abstract_ns),
            episodes_s: seconds(&self.episodes_ns),
            confirmations_s: seconds(&self.confirmations_ns),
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

    /// Whether an episode was right: every response right, every frame handled, nothing failed.
    fn right(&self, r: &ScenarioResult) -> bool {
        r.judgement.wrong == 0
            && r.outcome.report.failure.is_none()
            && self.task.task_complete(&r.judgement, &r.outcome.record)
    }

    /// Runs the episodes of `genomes` (spec, seed) in stages: each genome's sequence is the
    /// named scenarios, then its random layouts (fixed or drawn from its seed), and a genome goes
    /// on to its next stage only if every episode before it was right: a genome already wrong
    /// needs no more evidence. Each stage of every genome still going is one batch for the
    /// runner, of [`stage_length`] episodes a genome. Episode seeds are the genome's seed plus
    /// the episode's index, whatever the stages. Per genome: its results, or None if an episode
    /// could not be set up.
    fn episodes(
        &self,
        genomes: &[(&controller::ArchitectureSpec, u64)],
        settings: &EmbodiedSettings,
    ) -> Result<Vec<Option<Vec<ScenarioResult>>>, String> {
        let mut plans = Vec::with_capacity(genomes.len());
        for &(spec, seed) in genomes {
            let rest =
                match &self.fixed_random {
                    Some(fixed) => std::borrow::Cow::Borrowed(fixed.as_slice()),
                    None => match self.settings.episodes.random_for(
                        self.task,
                        seed,
                        &self.settings.scene,
                    ) {
                        Ok(drawn) => std::borrow::Cow::Owned(drawn),
                        Err(_) => {
                            plans.push(EpisodePlan {
                                spec,
                                seed,
                                rest: std::borrow::Cow::Borrowed(&[][..]),
                                results: Vec::new(),
                                ahead: Default::default(),
                                going: false,
                                failed: true,
                            });
                            continue;
                        }
                    },
                };
            plans.push(EpisodePlan {
                spec,
                seed,
                rest,
                results: Vec::new(),
                ahead: Default::default(),
                going: true,
                failed: false,
            });
        }
        let named = self.named.len();
        let set = &self.settings.episodes;
        let confirmation = std::ptr::eq(settings, &self.confirm_settings);
        let batches = if confirmation {
            &self.confirmation_batches
        } else {
            &self.episode_batches
        };
        loop {
            let going = plans
                .iter()
                .filter(|p| p.going && p.results.len() < p.len(named))
                .count();
            if going == 0 {
                break;
            }
            // A confirmation is staged as if its candidate ran alone, so that confirming
            // candidates side by side gives each the record it would get on its own.
            let crowd = if confirmation { 1 } else { going };
            let length = stage_length(set.stage_size, set.stage_batch, crowd);
            let (owners, jobs) = self.stage_jobs(&plans, length, settings);
            if !jobs.is_empty() {
                batches.fetch_add(1, Ordering::Relaxed);
                let outcomes = self.runner.run_episodes(&jobs).map_err(|e| e.to_string())?;
                if outcomes.len() != jobs.len() {
                    return Err(format!(
                        "the episode runner gave {} results for {} episodes",
                        outcomes.len(),
                        jobs.len()
                    ));
                }
                // Jobs are in episode order within each genome, so each lands after the last.
                for (p, outcome) in owners.into_iter().zip(outcomes) {
                    plans[p].ahead.push_back(outcome.ok());
                }
            }
            for plan in plans.iter_mut().filter(|p| p.going) {
                let taken = plan.stage_end(named, length) - plan.results.len();
                let stage: Option<Vec<ScenarioResult>> = plan.ahead.drain(..taken).collect();
                let Some(results) = stage else {
                    plan.failed = true;
                    plan.going = false;
                    continue;
                };
                self.episodes.fetch_add(results.len(), Ordering::Relaxed);
                if confirmation {
                    self.confirmation_episodes
                        .fetch_add(results.len(), Ordering::Relaxed);
                }
                plan.going = results.iter().all(|r| self.right(r));
                plan.results.extend(results);
            }
        }
        let unused: usize = plans.iter().map(|p| p.ahead.len()).sum();
        self.episodes_ahead_unused
            .fetch_add(unused, Ordering::Relaxed);
        Ok(plans
            .into_iter()
            .map(|p| (!p.failed).then_some(p.results))
            .collect())
    }

    /// The episodes a stage still has to run, with the genome (index into `plans`) of each:
    /// every genome still going runs its next `length` episodes, less those already run
    /// ahead. A batch narrower than the runner is filled with the going genomes' later
    /// episodes, in turn, so that a wide runner is not left waiting on a lone genome's stages
    /// of 4. A stage only ever reads episodes in order and up to its end, so the records are
    /// the same whatever the runner's width; what runs ahead of a wrong episode is unused.
    fn stage_jobs<'p>(
        &'p self,
        plans: &'p [EpisodePlan<'_>],
        length: usize,
        settings: &'p EmbodiedSettings,
    ) -> (Vec<usize>, Vec<EpisodeJob<'p>>) {
        let named = self.named.len();
        let going: Vec<usize> = (0..plans.len()).filter(|&p| plans[p].going).collect();
        let mut wanted: Vec<usize> = going
            .iter()
            .map(|&p| {
                plans[p]
                    .stage_end(named, length)
                    .saturating_sub(plans[p].next())
            })
            .collect();
        let needed: usize = wanted.iter().sum();
        if needed == 0 {
            return (Vec::new(), Vec::new());
        }
        let width = self.runner.parallelism();
        let mut filled = needed;
        while filled < width {
            let before = filled;
            for (g, &p) in going.iter().enumerate() {
                if filled < width && plans[p].next() + wanted[g] < plans[p].len(named) {
                    wanted[g] += 1;
                    filled += 1;
                }
            }
            if filled == before {
                break;
            }
        }
        let mut owners = Vec::with_capacity(filled);
        let mut jobs = Vec::with_capacity(filled);
        for (g, &p) in going.iter().enumerate() {
            let plan = &plans[p];
            for index in plan.next()..plan.next() + wanted[g] {
                let scenario = match index.checked_sub(named) {
                    None => &self.named[index],
                    Some(r) => &plan.rest[r],
                };
                owners.push(p);
                jobs.push(EpisodeJob {
                    task: self.task,
                    spec: plan.spec,
                    dnf: &self.dnf,
                    scenario,
                    settings,
                    seed: plan.seed.wrapping_add(index as u64),
                });
            }
        }
        (owners, jobs)
    }

    /// Whether a record makes the genome `confidence` likely to fail fewer than
    /// `max_failure_rate` of its episodes.
    fn credible(&self, evidence: &Evidence) -> bool {
        let set = &self.settings.episodes;
        evidence.failure_rate_below(set.max_failure_rate) >= set.confidence
    }

    /// Where a staged pre-filter stops an abstract evaluation: the threshold, or None when
    /// every genome is evaluated whole.
    pub fn abstract_floor(&self) -> Option<f64> {
        self.settings
            .episodes
            .staged_prefilter
            .then_some(self.prefilter)
    }

    /// The abstract evaluation: its objectives and total, or None if it cannot run.
    fn abstract_stage(&self, spec: &controller::ArchitectureSpec, seed: u64) -> Option<Fitness> {
        let floor = self.abstract_floor();
        let evaluation =
            scenarios::evaluate_until(spec, &self.protocol, &self.dnf, seed, floor).ok()?;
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
        if self.pareto {
            fitness.pareto = Some(ParetoPoint {
                tier: ABSTRACT_TIER,
                objectives: fitness.objectives.clone(),
            });
        }
        fitness.objectives.extend([0.0, 0.0]);
        fitness
    }

    /// A genome that passed the pre-filter: its episodes (`results`, None if one could not be
    /// set up) on top of its abstract result, pooled with what `prior` (its fitness as an
    /// elite of the generation before) already knew of it when the episode set pools evidence:
    /// an episode passes when it was right; its graded score is its fitness total.
    fn with_episodes(
        &self,
        first: Fitness,
        results: Option<Vec<ScenarioResult>>,
        prior: Option<&Fitness>,
    ) -> Fitness {
        // An episode that cannot even be set up scores as a pre-filter failure.
        let Some(results) = results else {
            return self.without_episodes(Some(first));
        };
        let known = prior
            .filter(|_| self.settings.episodes.pool_evidence)
            .and_then(|p| p.evidence)
            .unwrap_or_default();
        let score_sum = results.iter().map(|r| r.fitness.total).sum::<f64>();
        let successes = results.iter().filter(|r| self.right(r)).count();
        let evidence = known.add(results.len() as u64, successes as u64, score_sum);
        let score = evidence.mean_score();
        // 1 only when every episode ever seen of the genome was right, or its record is
        // credible, so that the run's stop rule (every objective >= 0.90) asks for a record a
        // confirmation can settle.
        let right = if evidence.flawless() || self.credible(&evidence) {
            1.0
        } else {
            IMPERFECT_RECORD_CEILING * evidence.successes as f64 / evidence.trials.max(1) as f64
        };
        let pareto = self.pareto.then(|| ParetoPoint {
            tier: EPISODE_TIER,
            objectives: mean_parts(&results),
        });
        let mut objectives = first.objectives;
        objectives.extend([score, right]);
        // Selection weighs whole episodes done right as much as the graded score: one wrong
        // response among many episodes barely moves the mean of the graded components, and a
        // genome wrong somewhere is not yet a controller. The estimate of an episode's chance
        // to be right grows with the evidence, so a genome right in every episode of many
        // generations outranks a lucky newcomer.
        Fitness {
            objectives,
            total: EPISODE_FITNESS_FLOOR + 0.5 * (score + evidence.success_estimate()),
            evidence: self.settings.episodes.pool_evidence.then_some(evidence),
            pareto,
        }
    }
}

/// How many of its next episodes each of `going` genomes runs in a stage: enough that the stage
/// hands the runner at least `batch` episodes, at least 1 and at most `size` a genome (`size` 0:
/// every episode in one stage; `batch` 0: always `size`).
pub fn stage_length(size: usize, batch: usize, going: usize) -> usize {
    if size == 0 {
        return usize::MAX;
    }
    if batch == 0 {
        return size;
    }
    batch.div_ceil(going.max(1)).clamp(1, size)
}

/// The Pareto tier of genomes ranked by their abstract pre-filter objectives.
const ABSTRACT_TIER: u32 = 0;
/// The Pareto tier of genomes that ran episodes, above every genome that did not.
const EPISODE_TIER: u32 = 1;

/// The mean of the episodes' score parts, part by part (empty without episodes).
fn mean_parts(results: &[ScenarioResult]) -> Vec<f64> {
    let mut sum: Vec<f64> = Vec::new();
    for result in results {
        let parts = result.fitness.parts();
        sum.resize(sum.len().max(parts.len()), 0.0);
        for (s, p) in sum.iter_mut().zip(parts) {
            *s += p;
        }
    }
    let n = results.len().max(1) as f64;
    sum.into_iter().map(|s| s / n).collect()
}

impl Evaluator for EmbodiedEvaluator<'_> {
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
        self.evaluate_in(jobs, priors, &self.settings)
    }

    /// Confirmations run in the reference fidelity (`scene.robot.dynamics` as given).
    fn confirm(&self, genome: &Genome, seed: u64, prior: Option<&Fitness>) -> Fitness {
        self.confirm_all(&[(genome, seed, prior)]).remove(0)
    }

    /// As many candidates as fill the runner with one confirmation stage each.
    fn confirmation_width(&self) -> usize {
        let set = &self.settings.episodes;
        let alone = stage_length(set.stage_size, set.stage_batch, 1)
            .min(self.episodes_per_genome())
            .max(1);
        self.runner.parallelism().div_ceil(alone).max(1)
    }

    /// The candidates' next confirmations in one batch, each staged as if it ran alone.
    fn confirm_all(&self, jobs: &[(&Genome, u64, Option<&Fitness>)]) -> Vec<Fitness> {
        let start = Instant::now();
        let genomes: Vec<(&Genome, u64)> = jobs.iter().map(|&(g, seed, _)| (g, seed)).collect();
        let priors: Vec<Option<&Fitness>> = jobs.iter().map(|&(_, _, prior)| prior).collect();
        let fitnesses = self.evaluate_in(&genomes, &priors, &self.confirm_settings);
        add_time(&self.confirmations_ns, start);
        fitnesses
    }

    fn failure(&self) -> Option<String> {
        self.failure.lock().ok().and_then(|f| f.clone())
    }
}

impl EmbodiedEvaluator<'_> {
    /// [`Evaluator::evaluate_all_with_priors`] with the episodes in `settings`.
    fn evaluate_in(
        &self,
        jobs: &[(&Genome, u64)],
        priors: &[Option<&Fitness>],
        settings: &EmbodiedSettings,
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
        let start = Instant::now();
        let first: Vec<(controller::ArchitectureSpec, Option<Fitness>)> = match self.remote_abstract
        {
            None => jobs
                .par_iter()
                .map(|&(genome, seed)| {
                    let spec = genome.architecture();
                    let first = self.abstract_stage(&spec, seed);
                    (spec, first)
                })
                .collect(),
            Some(remote) => {
                let scores = remote.evaluate_all(jobs);
                if let Some(message) = remote.failure() {
                    self.fail(message);
                }
                jobs.iter()
                    .zip(scores)
                    .map(|(&(genome, _), f)| (genome.architecture(), Some(f)))
                    .collect()
            }
        };
        let selection = !std::ptr::eq(settings, &self.confirm_settings);
        if selection {
            add_time(&self.abstract_ns, start);
        }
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
        let embodied: Vec<usize> = (0..jobs.len()).filter(|&i| chosen[i]).collect();
        self.embodied.fetch_add(embodied.len(), Ordering::Relaxed);
        let plans: Vec<(&controller::ArchitectureSpec, u64)> =
            embodied.iter().map(|&i| (&first[i].0, jobs[i].1)).collect();
        let start = Instant::now();
        let mut results = match self.episodes(&plans, settings) {
            Ok(r) => r,
            Err(message) => {
                // Never recorded: the generation loop stops on the failure first.
                self.fail(message);
                vec![None; plans.len()]
            }
        }
        .into_iter();
        if selection {
            add_time(&self.episodes_ns, start);
        }
        first
            .into_iter()
            .zip(chosen)
            .zip(priors)
            .map(|(((_, first), chosen), &prior)| match first {
                Some(first) if chosen => self.with_episodes(first, results.next().flatten(), prior),
                first => self.without_episodes(first),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::stage_length;

    #[test]
    fn a_stage_fills_its_batch_within_the_size() {
        // A lone genome runs the batch, a crowd one episode each, never past the size.
        assert_eq!(stage_length(8, 4, 1), 4);
        assert_eq!(stage_length(8, 4, 3), 2);
        assert_eq!(stage_length(8, 4, 100), 1);
        assert_eq!(stage_length(2, 4, 1), 2);
        assert_eq!(stage_length(8, 0, 100), 8);
        assert_eq!(stage_length(0, 4, 1), usize::MAX);
    }
}
