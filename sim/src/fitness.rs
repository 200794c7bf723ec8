//! Embodied fitness: a score in [0, 1] from a set of closed-loop episodes, built from the
//! oracle's judgement of every robot response, the frames packed, safety around the hand and
//! the time to finish, each reported on its own.

use controller::{ArchitectureSpec, DnfSettings};
use rayon::prelude::*;
use scenarios::oracle::{Judgement, OracleSettings};
use scenarios::{Fluency, LayoutRules, Scenario};
use serde::{Deserialize, Serialize};

use crate::closed_loop::{Episode, EpisodeOutcome, LoopSettings};
use crate::error::SceneError;
use crate::settings::{ArmDynamics, SceneSettings};
use crate::task::Task;

/// How the components weigh in the total, and what counts as safe.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FitnessWeights {
    /// Weight of the fraction of correct responses.
    pub correctness: f64,
    /// Weight of the fraction of frames packed.
    pub packed: f64,
    /// Weight of safety (no contact, distance kept).
    pub safety: f64,
    /// Weight of finishing early.
    pub time: f64,
    /// Weight of giving way promptly when the human reaches for the small frame the robot is
    /// heading for: it grades how close to the oracle's reaction time the robot came, so that
    /// selection favours controllers with a margin over ones that are right only just.
    pub promptness: f64,
    /// Below this robot-hand distance safety falls linearly to 0 at contact, m.
    pub safe_distance_m: f64,
    /// Weight of the human's working share of the task time (1 - human idle time).
    #[serde(skip_serializing_if = "is_zero")]
    pub human_idle: f64,
    /// Weight of the robot's working share of the task time (1 - robot idle time).
    #[serde(skip_serializing_if = "is_zero")]
    pub robot_idle: f64,
    /// Weight of the share of the task time both work at once.
    #[serde(skip_serializing_if = "is_zero")]
    pub concurrent_activity: f64,
    /// Weight of 1 - the functional delay (the share of the task time one waits for the other).
    #[serde(skip_serializing_if = "is_zero")]
    pub functional_delay: f64,
}

/// Fluency weights default to 0 and are left out of a written configuration then, so settings
/// (and their digests) from before the fluency objectives read and write unchanged.
fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

impl FitnessWeights {
    /// The fluency objectives' weights, in the order of [`Fluency::scores`].
    pub fn fluency(&self) -> [f64; 4] {
        [
            self.human_idle,
            self.robot_idle,
            self.concurrent_activity,
            self.functional_delay,
        ]
    }
}

impl Default for FitnessWeights {
    fn default() -> Self {
        Self {
            correctness: 0.5,
            packed: 0.3,
            safety: 0.1,
            time: 0.1,
            promptness: 0.3,
            safe_distance_m: 0.05,
            human_idle: 0.0,
            robot_idle: 0.0,
            concurrent_activity: 0.0,
            functional_delay: 0.0,
        }
    }
}

/// Where the random layouts of an evaluation come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RandomDraw {
    /// The same layouts for every evaluation: seeds `random_seed`, `random_seed + 1`, ...
    Fixed,
    /// Layouts drawn from each evaluation's seed, so every genome and every generation meets
    /// new ones (still reproducible: evaluation seeds follow from the run's seed). A controller
    /// selected this way has to handle layouts it was not tuned on.
    PerEvaluation,
}

/// The episodes an embodied fitness runs: built-in or file scenarios plus random ones.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EpisodeSet {
    /// Scenario names or files (default: the eight Table 1 configurations).
    pub scenarios: Vec<String>,
    /// Random layouts with random human scripts.
    pub random: usize,
    /// Seed of the first fixed random layout (the others follow).
    pub random_seed: u64,
    /// Whether the random layouts are fixed or drawn anew for each evaluation.
    pub random_draw: RandomDraw,
    /// Where the number of a stop candidate's confirmations once was; it is the evolution
    /// configuration's `stop.confirmation_evaluations` now (evolution/embodied.toml), and is
    /// read here only so that the settings kept in older run folders still load.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub confirmations: Option<usize>,
    /// Evolution: a genome's episodes (the named scenarios, then the random layouts) run in
    /// stages of at most this many (0: all in one stage); a genome wrong in one stage runs no
    /// further ones, as it already misses "every episode right".
    pub stage_size: usize,
    /// Evolution: the fewest episodes a stage hands the runner. Each genome still going runs
    /// `ceil(stage_batch / genomes going)` of its next episodes (at least 1, at most
    /// `stage_size`): with many genomes going each stops at its first wrong episode, while a
    /// lone genome (a stop candidate's confirmation) still fills the cores. 0: always
    /// `stage_size`. It depends on the genomes evaluated, never on the threads or workers.
    pub stage_batch: usize,
    /// Evolution: a genome's abstract pre-filter stops after the first phase with an objective
    /// below the threshold, the objectives never read scoring 0 (a genome that got further
    /// scores more): a genome already below it needs no more of the evaluation.
    pub staged_prefilter: bool,
    /// Evolution: a species elite carried over unchanged pools its new episodes with those of
    /// its earlier generations, so selection rests on everything seen of it rather than on one
    /// noisy evaluation.
    pub pool_evidence: bool,
    /// Evolution, with pooled evidence: a stop candidate ends the run only when its record,
    /// confirmations included, makes it at least `confidence` likely that it fails fewer than
    /// this share of episodes (uniform prior: 597 episodes in a row right are just enough for
    /// 0.005 at 0.95, about 950 with one wrong). The bound is strict enough that a genome wrong
    /// in one episode of 100 rarely passes (0.25% of tries), yet within reach of a controller as
    /// good as the paper's (wrong in about 3 of 1,000 random layouts).
    pub max_failure_rate: f64,
    /// ... with this posterior probability.
    pub confidence: f64,
    /// Evolution: the robot fidelity of the episodes selection runs. Kinematic (the arm follows
    /// its planned trajectory exactly) is about 3x faster and gave the same verdicts as the
    /// multibody on 400 layouts for two genomes (docs/physics.md); a stop candidate's
    /// confirmations run in `scene.robot.dynamics` (the multibody by default), as `regress`
    /// and `episode` do.
    pub dynamics: ArmDynamics,
}

impl Default for EpisodeSet {
    fn default() -> Self {
        Self {
            scenarios: scenarios::scenario::BUILTIN
                .iter()
                .map(|s| s.to_string())
                .collect(),
            random: 32,
            random_seed: 1_000,
            random_draw: RandomDraw::PerEvaluation,
            confirmations: None,
            stage_size: 8,
            stage_batch: 4,
            staged_prefilter: true,
            pool_evidence: true,
            max_failure_rate: 0.005,
            confidence: 0.95,
            dynamics: ArmDynamics::Kinematic,
        }
    }
}

impl EpisodeSet {
    /// The scenarios of `task`, built-in and the fixed random ones, in a fixed order.
    pub fn resolve(
        &self,
        task: &dyn Task,
        scene: &SceneSettings,
    ) -> Result<Vec<Scenario>, SceneError> {
        let mut all = self.named(task)?;
        all.extend(self.random_from(task, self.random_seed, scene)?);
        Ok(all)
    }

    /// The named scenarios (the task's built-in ones or files), in order.
    pub fn named(&self, task: &dyn Task) -> Result<Vec<Scenario>, SceneError> {
        self.scenarios
            .iter()
            .map(|name| Ok(task.resolve_scenario(name)?))
            .collect()
    }

    /// The random scenarios of an evaluation with this seed: the fixed ones, or ones drawn
    /// from the seed.
    pub fn random_for(
        &self,
        task: &dyn Task,
        seed: u64,
        scene: &SceneSettings,
    ) -> Result<Vec<Scenario>, SceneError> {
        match self.random_draw {
            RandomDraw::Fixed => self.random_from(task, self.random_seed, scene),
            // Mixed so that evaluation seeds that differ by one share no layouts.
            RandomDraw::PerEvaluation => self.random_from(task, mix(seed), scene),
        }
    }

    /// `random` random scenarios of `task` from seeds `first`, `first + 1`, ...
    fn random_from(
        &self,
        task: &dyn Task,
        first: u64,
        scene: &SceneSettings,
    ) -> Result<Vec<Scenario>, SceneError> {
        (0..self.random as u64)
            .map(|i| {
                Ok(task.random_scenario(
                    first.wrapping_add(i),
                    &LayoutRules::default(),
                    &scene.hand,
                )?)
            })
            .collect()
    }
}

/// SplitMix64's increment (the golden ratio in 64 bits), added before its finaliser.
const SPLITMIX64_GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;

/// SplitMix64's two finaliser multipliers.
const SPLITMIX64_MULTIPLIERS: [u64; 2] = [0xbf58_476d_1ce4_e5b9, 0x94d0_49bb_1331_11eb];

/// SplitMix64's finaliser (a bijection): well-spread layout seeds from an evaluation seed.
pub fn mix(seed: u64) -> u64 {
    let mut z = seed.wrapping_add(SPLITMIX64_GAMMA);
    z = (z ^ (z >> 30)).wrapping_mul(SPLITMIX64_MULTIPLIERS[0]);
    z = (z ^ (z >> 27)).wrapping_mul(SPLITMIX64_MULTIPLIERS[1]);
    z ^ (z >> 31)
}

/// Everything an embodied evaluation needs besides the architecture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct EmbodiedSettings {
    /// The episodes.
    pub episodes: EpisodeSet,
    /// The weights of the components.
    pub weights: FitnessWeights,
    /// The oracle's tolerances.
    pub oracle: OracleSettings,
    /// The closed loop.
    pub control: LoopSettings,
    /// The physics scene.
    pub scene: SceneSettings,
}

/// The most episodes an embodied evaluation may run from `episodes.random`: the default is 32,
/// and a stop candidate's confirmation about a thousand, so 100,000 is room for any study while
/// a count of billions (drawn up front) is refused.
pub const MAX_RANDOM_EPISODES: usize = 100_000;

impl EmbodiedSettings {
    /// Reads settings from TOML text as an `--embodied` file or a run folder's `embodied.toml`
    /// holds them (missing keys keep their defaults) and checks them; `origin` names the text
    /// in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, SceneError> {
        let settings: Self = toml::from_str(text).map_err(|source| SceneError::SettingsToml {
            origin: origin.to_string(),
            source,
        })?;
        let problems = settings.problems();
        if problems.is_empty() {
            Ok(settings)
        } else {
            Err(SceneError::Settings {
                origin: origin.to_string(),
                message: problems.join("; "),
            })
        }
    }

    /// Every problem of the settings: the scene's, the closed loop's (with the episode's length)
    /// and the episode set's and weights' own.
    pub fn problems(&self) -> Vec<String> {
        let mut problems = self.scene.problems();
        problems.extend(self.control.problems(&self.scene.physics));
        let e = &self.episodes;
        if e.random > MAX_RANDOM_EPISODES {
            problems.push(format!(
                "episodes.random = {} is more than the limit of {MAX_RANDOM_EPISODES}",
                e.random
            ));
        }
        for (name, v) in [
            ("episodes.max_failure_rate", e.max_failure_rate),
            ("episodes.confidence", e.confidence),
        ] {
            if !(0.0..=1.0).contains(&v) {
                problems.push(format!("{name} must be in [0, 1], not {v}"));
            }
        }
        let w = &self.weights;
        for (name, v) in [
            ("correctness", w.correctness),
            ("packed", w.packed),
            ("safety", w.safety),
            ("time", w.time),
            ("promptness", w.promptness),
            ("human_idle", w.human_idle),
            ("robot_idle", w.robot_idle),
            ("concurrent_activity", w.concurrent_activity),
            ("functional_delay", w.functional_delay),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                problems.push(format!(
                    "weights.{name} must be finite and not negative, not {v}"
                ));
            }
        }
        // Safety divides by it.
        if !(w.safe_distance_m.is_finite() && w.safe_distance_m > 0.0) {
            problems.push(format!(
                "weights.safe_distance_m must be a positive number, not {}",
                w.safe_distance_m
            ));
        }
        problems
    }
}

/// The components of an embodied score, each in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct FitnessComponents {
    /// The weighted total.
    pub total: f64,
    /// Correct responses over all responses (1 with none).
    pub correctness: f64,
    /// Frames packed over frames.
    pub packed: f64,
    /// 1 with no contact and the safe distance kept.
    pub safety: f64,
    /// 1 - the time to pack everything over the time limit (0 if not everything was packed).
    pub time: f64,
    /// 1 - the mean delay in giving way to the human, as a share of the reaction time (1 when
    /// the robot never had to give way).
    pub promptness: f64,
    /// The fluency scores' weighted mean (docs/fluency.md), only when a fluency weight is set.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fluency: Option<f64>,
}

/// The names of an episode score's parts, in the order of [`FitnessComponents::parts`]
/// (`fluency` last, present only when a fluency weight is set).
pub const PART_NAMES: [&str; 6] = [
    "correctness",
    "packed",
    "safety",
    "time",
    "promptness",
    "fluency",
];

impl FitnessComponents {
    /// The parts the total weighs, in the order of [`PART_NAMES`]: the objectives of an
    /// embodied run under Pareto selection.
    pub fn parts(&self) -> Vec<f64> {
        let mut parts = vec![
            self.correctness,
            self.packed,
            self.safety,
            self.time,
            self.promptness,
        ];
        parts.extend(self.fluency);
        parts
    }
}

/// The score of one episode.
pub fn score_episode(
    outcome: &EpisodeOutcome,
    judgement: &Judgement,
    fluency: Option<&Fluency>,
    weights: &FitnessWeights,
    max_time_s: f64,
) -> FitnessComponents {
    let responses = judgement.responses.len();
    let correctness = if responses == 0 {
        1.0
    } else {
        (responses - judgement.wrong) as f64 / responses as f64
    };
    let frames = outcome.record.kinds.len().max(1);
    let packed = outcome.packed as f64 / frames as f64;
    let report = &outcome.report;
    let distance = (report.min_robot_hand_distance_m / weights.safe_distance_m).clamp(0.0, 1.0);
    let safety = if report.failure.is_some() {
        0.0
    } else {
        distance / (1.0 + report.robot_hand_contacts as f64)
    };
    let time = outcome
        .finished_at
        .map_or(0.0, |t| (1.0 - t / max_time_s).clamp(0.0, 1.0));
    let promptness = judgement.promptness();
    let mut sum =
        weights.correctness + weights.packed + weights.safety + weights.time + weights.promptness;
    let mut weighted = weights.correctness * correctness
        + weights.packed * packed
        + weights.safety * safety
        + weights.time * time
        + weights.promptness * promptness;
    let fluency_weights = weights.fluency();
    let fluency_sum: f64 = fluency_weights.iter().sum();
    // Only with a fluency weight set does the total change at all, so the default scores are
    // bit for bit those from before the fluency objectives.
    let fluency = (fluency_sum > 0.0).then(|| {
        // An episode too short to measure is not fluent.
        let scores = fluency.map_or([0.0; 4], Fluency::scores);
        let score: f64 = fluency_weights.iter().zip(scores).map(|(w, s)| w * s).sum();
        sum += fluency_sum;
        weighted += score;
        score / fluency_sum
    });
    let total = if sum > 0.0 { weighted / sum } else { 0.0 };
    FitnessComponents {
        total,
        correctness,
        packed,
        safety,
        time,
        promptness,
        fluency,
    }
}

/// One scenario's result.
#[derive(Debug, Clone, Serialize)]
pub struct ScenarioResult {
    /// The scenario's name.
    pub name: String,
    /// The episode.
    pub outcome: EpisodeOutcome,
    /// The oracle's judgement.
    pub judgement: Judgement,
    /// Its score.
    pub fitness: FitnessComponents,
    /// Its fluency (None for a record that spans no time).
    pub fluency: Option<Fluency>,
}

/// Runs one scenario of `task` in closed loop and judges it.
pub fn run_scenario(
    task: &dyn Task,
    spec: &ArchitectureSpec,
    dnf: &DnfSettings,
    scenario: &Scenario,
    settings: &EmbodiedSettings,
    seed: u64,
) -> Result<ScenarioResult, SceneError> {
    let episode = Episode::new(
        task,
        spec,
        dnf,
        &scenario.layout,
        scenario.script.clone(),
        settings.scene.clone(),
        settings.control.clone(),
        seed,
    )?;
    Ok(judged(task, &scenario.name, episode.run()?, settings))
}

/// An episode's outcome judged by the task's oracle and scored (however the episode was run).
pub fn judged(
    task: &dyn Task,
    name: &str,
    outcome: EpisodeOutcome,
    settings: &EmbodiedSettings,
) -> ScenarioResult {
    let judgement = task.judge(&outcome.record, &settings.oracle);
    let fluency = Fluency::measure(&outcome.record);
    let fitness = score_episode(
        &outcome,
        &judgement,
        fluency.as_ref(),
        &settings.weights,
        settings.control.max_time_s,
    );
    ScenarioResult {
        name: name.to_string(),
        outcome,
        judgement,
        fitness,
        fluency,
    }
}

/// The embodied score of an architecture: the mean of its episodes' components, episodes run
/// in parallel (each with its own seed, so the result does not depend on the threads).
pub fn embodied_fitness(
    task: &dyn Task,
    spec: &ArchitectureSpec,
    dnf: &DnfSettings,
    scenarios: &[Scenario],
    settings: &EmbodiedSettings,
    seed: u64,
) -> Result<(FitnessComponents, Vec<ScenarioResult>), SceneError> {
    let results: Vec<ScenarioResult> = scenarios
        .par_iter()
        .enumerate()
        .map(|(i, s)| run_scenario(task, spec, dnf, s, settings, seed.wrapping_add(i as u64)))
        .collect::<Result<_, _>>()?;
    let n = results.len().max(1) as f64;
    let mut mean = FitnessComponents::default();
    for r in &results {
        mean.total += r.fitness.total / n;
        mean.correctness += r.fitness.correctness / n;
        mean.packed += r.fitness.packed / n;
        mean.safety += r.fitness.safety / n;
        mean.time += r.fitness.time / n;
        mean.promptness += r.fitness.promptness / n;
        if let Some(f) = r.fitness.fluency {
            *mean.fluency.get_or_insert(0.0) += f / n;
        }
    }
    Ok((mean, results))
}
