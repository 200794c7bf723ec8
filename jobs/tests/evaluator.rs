//! The embodied evaluator of `evolve --fitness embodied`: the abstract pre-filter spares genomes
//! their episodes, random layouts are fixed or drawn per evaluation, and scores are
//! deterministic.

use evolution::neat::population::Evaluator;
use evolution::Genome;
use jobs::evaluator::EmbodiedEvaluator;
use scenarios::Protocol;
use sim::fitness::{EmbodiedSettings, RandomDraw};

fn builtin(name: &str) -> Genome {
    let text = scenarios::genomes::builtin(name).expect("built-in genome");
    Genome::from_json_str(text, name).expect("valid genome")
}

/// One Table 1 scenario and two random layouts: a cheap set with both stages.
fn small_set(draw: RandomDraw) -> EmbodiedSettings {
    let mut settings = EmbodiedSettings::default();
    settings.episodes.scenarios = vec!["table1-s1l0".to_string()];
    settings.episodes.random = 2;
    settings.episodes.random_draw = draw;
    settings
}

fn evaluator(settings: EmbodiedSettings) -> EmbodiedEvaluator<'static> {
    with_prefilter(settings, 0.75)
}

fn with_prefilter(settings: EmbodiedSettings, prefilter: f64) -> EmbodiedEvaluator<'static> {
    let protocol = Protocol::resolve("paper").expect("paper protocol");
    EmbodiedEvaluator::new(
        &sim::packing::Packing,
        protocol,
        controller::DnfSettings::default(),
        settings,
        prefilter,
    )
    .expect("evaluator")
}

/// The genome without the hand's inhibition: wrong in some random layouts.
fn no_hand_inhibition() -> Genome {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/fixtures/no-hand-inhibition.json"
    ))
    .expect("fixture");
    Genome::from_json_str(&text, "no-hand-inhibition").expect("genome")
}

/// `random` random layouts and no named scenario.
fn random_only(random: usize) -> EmbodiedSettings {
    let mut settings = EmbodiedSettings::default();
    settings.episodes.scenarios = Vec::new();
    settings.episodes.random = random;
    settings
}

/// An evaluator without a pre-filter (the wrong genome fails the abstract inhibition test too).
fn unfiltered(settings: EmbodiedSettings) -> EmbodiedEvaluator<'static> {
    with_prefilter(settings, 0.0)
}

#[test]
fn random_layouts_are_fixed_or_drawn_from_the_evaluation_seed() {
    let scene = EmbodiedSettings::default().scene;
    let names = |settings: &EmbodiedSettings, seed| -> Vec<String> {
        let set = settings
            .episodes
            .random_for(&sim::packing::Packing, seed, &scene)
            .expect("scenarios");
        assert_eq!(set.len(), 2);
        set.iter().map(|s| format!("{}", s.layout)).collect()
    };
    let fixed = small_set(RandomDraw::Fixed);
    assert_eq!(names(&fixed, 1), names(&fixed, 2));
    assert_eq!(
        fixed
            .episodes
            .random_for(&sim::packing::Packing, 7, &scene)
            .expect("scenarios"),
        fixed
            .episodes
            .resolve(&sim::packing::Packing, &scene)
            .expect("scenarios")[1..]
            .to_vec()
    );
    let fresh = small_set(RandomDraw::PerEvaluation);
    assert_eq!(names(&fresh, 5), names(&fresh, 5));
    // Layouts are few (frames on a 60 cm section), so compare whole sets over many seeds.
    let sets: std::collections::HashSet<Vec<String>> =
        (0..20).map(|seed| names(&fresh, seed)).collect();
    assert!(
        sets.len() > 15,
        "only {} distinct sets of layouts",
        sets.len()
    );
}

#[test]
fn a_genome_below_the_prefilter_runs_no_episode() {
    let evaluator = evaluator(small_set(RandomDraw::PerEvaluation));
    let fitness = evaluator.evaluate(&builtin("minimal"), 3);
    let counts = evaluator.take_counts();
    assert_eq!(
        (
            counts.genomes,
            counts.embodied,
            counts.saved,
            counts.episodes
        ),
        (1, 0, 1, 0)
    );
    assert!(fitness.total <= 1.0);
    assert_eq!(fitness.objectives.len(), 9);
    assert_eq!(&fitness.objectives[7..], &[0.0, 0.0]);
}

#[test]
fn the_deployed_genome_runs_both_stages_and_scores_the_same_twice() {
    let evaluator = evaluator(small_set(RandomDraw::PerEvaluation));
    let genome = builtin("paper-fig5");
    let first = evaluator.evaluate(&genome, 11);
    let counts = evaluator.take_counts();
    assert_eq!((counts.embodied, counts.episodes), (1, 3));
    // Above every abstract-only fitness; right everywhere, so the last objective is 1.
    assert!(first.total > 1.5, "{first:?}");
    assert_eq!(first.objectives[8], 1.0, "{first:?}");
    assert_eq!(evaluator.evaluate(&genome, 11), first);
    assert_eq!(evaluator.episodes_per_genome(), 3);
}

#[test]
fn for_pareto_episode_parts_rank_above_abstract_objectives() {
    let plain = evaluator(small_set(RandomDraw::PerEvaluation));
    let pareto = evaluator(small_set(RandomDraw::PerEvaluation)).for_pareto();
    let deployed = builtin("paper-fig5");
    let minimal = builtin("minimal");
    // Scalar selection's fitness carries no point, so its runs are as before.
    assert_eq!(plain.evaluate(&deployed, 11).pareto, None);
    let ran = pareto.evaluate(&deployed, 11);
    let point = ran.pareto.clone().expect("a Pareto point");
    assert_eq!(point.tier, 1);
    assert_eq!(point.objectives.len(), 5, "{point:?}");
    assert!(point.objectives.iter().all(|v| (0.0..=1.0).contains(v)));
    // Correctness 1: the deployed genome is right in every episode.
    assert_eq!(point.objectives[0], 1.0, "{point:?}");
    // The point changes nothing else of the fitness.
    let mut without = ran.clone();
    without.pareto = None;
    assert_eq!(without, plain.evaluate(&deployed, 11));
    let below = pareto.evaluate(&minimal, 3);
    let point = below.pareto.clone().expect("a Pareto point");
    assert_eq!(point.tier, 0);
    assert_eq!(point.objectives, below.objectives[..7].to_vec());
}

#[test]
fn with_a_share_only_the_best_of_a_generation_run_episodes() {
    let settings = small_set(RandomDraw::PerEvaluation);
    let deployed = builtin("paper-fig5");
    let minimal = builtin("minimal");
    let jobs: Vec<(&Genome, u64)> = vec![
        (&minimal, 1),
        (&deployed, 2),
        (&deployed, 3),
        (&deployed, 4),
    ];
    // A share of a quarter of four genomes: one runs episodes.
    let capped = evaluator(settings.clone())
        .with_max_share(0.25)
        .expect("share");
    let results = capped.evaluate_all(&jobs);
    let counts = capped.take_counts();
    assert_eq!(results.len(), 4);
    assert_eq!(
        (
            counts.genomes,
            counts.embodied,
            counts.saved,
            counts.beyond_share
        ),
        (4, 1, 3, 2)
    );
    let ran: Vec<usize> = (0..4).filter(|&i| results[i].total > 1.0).collect();
    assert_eq!(ran.len(), 1, "{results:?}");
    assert_ne!(
        ran[0], 0,
        "the genome below the pre-filter never runs episodes"
    );
    // The chosen genome scores as it would alone; the others keep their abstract result.
    let alone = evaluator(settings.clone());
    let (genome, seed) = jobs[ran[0]];
    assert_eq!(results[ran[0]], alone.evaluate(genome, seed));
    for i in (1..4).filter(|&i| i != ran[0]) {
        assert!(results[i].total <= 1.0);
        assert_eq!(&results[i].objectives[7..], &[0.0, 0.0]);
    }
    // The same choice on one thread or two, and without a share every passing genome runs.
    let on = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        pool.install(|| capped.evaluate_all(&jobs))
    };
    assert_eq!(on(1), results);
    assert_eq!(on(2), results);
    let uncapped = evaluator(settings);
    uncapped.evaluate_all(&jobs);
    assert_eq!(uncapped.take_counts().embodied, 3);
    assert!(evaluator(small_set(RandomDraw::Fixed))
        .with_max_share(0.0)
        .is_err());
}

#[test]
fn a_genome_wrong_in_a_stage_runs_no_further_stage() {
    let wrong = no_hand_inhibition();
    let settings = random_only(16);
    let run = |stage_size| {
        let mut settings = settings.clone();
        settings.episodes.stage_size = stage_size;
        let evaluator = unfiltered(settings);
        let fitness = evaluator.evaluate(&wrong, 5);
        (fitness, evaluator.take_counts().episodes)
    };
    let (all, episodes) = run(0);
    assert_eq!(episodes, 16, "one stage: every episode runs");
    assert!(
        all.objectives[8] < 0.9,
        "the genome is wrong somewhere: {all:?}"
    );
    let (staged, episodes) = run(4);
    assert!(
        episodes < 16 && episodes % 4 == 0,
        "{episodes} episodes in stages of 4"
    );
    assert!(staged.objectives[8] < 0.9, "{staged:?}");
    let evidence = staged.evidence.expect("evidence");
    assert_eq!(
        evidence.trials as usize, episodes,
        "the record counts the episodes run"
    );
    assert!(evidence.successes < evidence.trials, "{evidence:?}");
}

#[test]
fn genomes_in_a_crowd_stop_at_their_first_wrong_episode() {
    let wrong = no_hand_inhibition();
    let mut settings = random_only(16);
    settings.episodes.stage_size = 8;
    // Two genomes going and a batch of 2: a stage is one episode of each.
    settings.episodes.stage_batch = 2;
    let evaluator = unfiltered(settings);
    let fitnesses = evaluator.evaluate_all(&[(&wrong, 5), (&wrong, 6)]);
    let mut stopped_early = 0;
    for fitness in &fitnesses {
        let evidence = fitness.evidence.expect("evidence");
        if evidence.successes < evidence.trials {
            assert_eq!(
                evidence.trials - evidence.successes,
                1,
                "the record ends at its one wrong episode: {evidence:?}"
            );
        }
        stopped_early += usize::from(evidence.trials < 16);
    }
    assert!(
        stopped_early > 0,
        "the wrong genome stopped early: {fitnesses:?}"
    );
    let counts = evaluator.take_counts();
    assert_eq!(
        counts.episodes,
        fitnesses
            .iter()
            .map(|f| f.evidence.expect("evidence").trials as usize)
            .sum::<usize>(),
        "the counts are the records' episodes"
    );
    // One batch a stage: one episode of each genome while both go on.
    let longest = fitnesses
        .iter()
        .map(|f| f.evidence.expect("evidence").trials as usize)
        .max()
        .unwrap_or(0);
    assert!(
        counts.episode_batches >= longest.div_ceil(2) && counts.episode_batches <= longest,
        "{} batches for records of up to {longest}",
        counts.episode_batches
    );
    assert_eq!(counts.confirmation_batches, 0);
}

#[test]
fn an_elite_pools_its_episodes_and_runs_them_ahead_of_the_share() {
    let settings = small_set(RandomDraw::PerEvaluation);
    let deployed = builtin("paper-fig5");
    let single = evaluator(settings.clone());
    let first = single.evaluate(&deployed, 21);
    let evidence = first.evidence.expect("pooled evidence");
    assert_eq!((evidence.evaluations, evidence.trials), (1, 3));
    assert_eq!(evidence.successes, 3, "{first:?}");

    // Four copies, a share of one: the copy with a record runs, whatever the draw.
    let jobs: Vec<(&Genome, u64)> = (0..4).map(|i| (&deployed, 30 + i)).collect();
    let priors = [None, None, None, Some(&first)];
    let capped = evaluator(settings.clone())
        .with_max_share(0.25)
        .expect("share");
    let results = capped.evaluate_all_with_priors(&jobs, &priors);
    let pooled = results[3].evidence.expect("the elite ran episodes");
    assert_eq!((pooled.evaluations, pooled.trials), (2, 6));
    assert!((evidence.successes..=evidence.successes + 3).contains(&pooled.successes));
    assert!(results[..3]
        .iter()
        .all(|r| r.total <= 1.0 && r.evidence.is_none()));
    // More flawless evidence ranks higher than the same record once.
    if pooled.successes == pooled.trials {
        assert!(results[3].total > first.total, "{results:?}");
        assert_eq!(results[3].objectives[8], 1.0);
    }

    // A record runs its episodes even when this generation's abstract draw misses the pre-filter.
    let minimal = builtin("minimal");
    let rescued = capped.evaluate_all_with_priors(&[(&minimal, 5)], &[Some(&first)]);
    assert_eq!(rescued[0].evidence.map(|e| e.evaluations), Some(2));

    let mut off = settings;
    off.episodes.pool_evidence = false;
    let plain = evaluator(off);
    let again = plain.evaluate_all_with_priors(&jobs[3..], &priors[3..]);
    assert_eq!(
        again[0].evidence, None,
        "a set that does not pool keeps no record"
    );
}

#[test]
fn a_candidate_settles_only_on_a_credible_record() {
    let settings = small_set(RandomDraw::PerEvaluation);
    let deployed = builtin("paper-fig5");
    let judge = evaluator(settings.clone());
    let once = judge.evaluate(&deployed, 21);
    let e = once.evidence.expect("pooled evidence");
    assert!(e.flawless(), "{once:?}");
    // Three episodes right: a candidate (episodes_right 1) but far from evidence enough.
    assert_eq!(once.objectives[8], 1.0);
    assert!(!judge.settles(&once));
    let with_record = |trials: u64, successes: u64| {
        let mut fitness = once.clone();
        fitness.evidence = Some(evolution::neat::evidence::Evidence {
            evaluations: (trials / 50) as u32,
            trials,
            successes,
            score_sum: 0.96 * trials as f64,
        });
        fitness
    };
    // At the default 0.5%, neither 500 nor 940 episodes with one wrong are credible, nor 596
    // in a row; 597 in a row are just enough.
    assert!(!judge.settles(&with_record(500, 499)));
    assert!(!judge.settles(&with_record(940, 939)));
    assert!(!judge.settles(&with_record(596, 596)));
    assert!(judge.settles(&with_record(597, 597)));
    // A record of 1,000 episodes, one wrong: credible at 0.5%, and still a candidate.
    let credible = with_record(1_000, 999);
    assert!(judge.settles(&credible));
    let pooled = judge.evaluate_all_with_priors(&[(&deployed, 22)], &[Some(&credible)]);
    let after = pooled[0].evidence.expect("record");
    if after.trials - after.successes <= 1 {
        assert_eq!(pooled[0].objectives[8], 1.0, "{:?}", pooled[0]);
    }
    // Without pooling, confirmations only need to pass one by one.
    let mut off = settings.clone();
    off.episodes.pool_evidence = false;
    assert!(evaluator(off).settles(&once));
    // The bound and the confidence are checked.
    for (rate, confidence) in [(0.0, 0.95), (0.01, 1.0), (f64::NAN, 0.5)] {
        let mut bad = settings.clone();
        bad.episodes.max_failure_rate = rate;
        bad.episodes.confidence = confidence;
        let protocol = Protocol::resolve("paper").expect("paper protocol");
        let refused = EmbodiedEvaluator::new(
            &sim::packing::Packing,
            protocol,
            controller::DnfSettings::default(),
            bad,
            0.75,
        );
        let message = refused.err().map(|e| e.to_string()).unwrap_or_default();
        assert!(
            message.contains("episodes."),
            "{rate} {confidence}: {message}"
        );
    }
}

#[test]
fn the_embodied_preset_breeds_from_the_genomes_that_ran_episodes() {
    // Every genome that ran episodes scores above the floor, every other at most 1: the preset's
    // parent floor must be that line.
    let preset = evolution::EvolutionConfig::preset(evolution::config::Preset::Embodied);
    assert_eq!(
        preset.reproduction.parent_floor,
        Some(jobs::evaluator::EPISODE_FITNESS_FLOOR)
    );
}

/// Runs episodes locally, notes the fidelity each ran in, and tells the evaluator it runs
/// `width` at once (1 when 0).
#[derive(Default)]
struct Noting {
    seen: std::sync::Mutex<Vec<sim::ArmDynamics>>,
    width: usize,
}

impl sim::runner::EpisodeRunner for Noting {
    fn run_episodes(
        &self,
        jobs: &[sim::runner::EpisodeJob<'_>],
    ) -> Result<Vec<Result<sim::fitness::ScenarioResult, sim::SceneError>>, sim::runner::RunnerError>
    {
        if let Ok(mut seen) = self.seen.lock() {
            seen.extend(jobs.iter().map(|j| j.settings.scene.robot.dynamics));
        }
        sim::runner::LocalRunner.run_episodes(jobs)
    }

    fn parallelism(&self) -> usize {
        self.width.max(1)
    }
}

#[test]
fn selection_runs_the_kinematic_arm_and_confirmations_the_multibody() {
    let mut settings = small_set(RandomDraw::Fixed);
    settings.episodes.random = 0;
    assert_eq!(settings.episodes.dynamics, sim::ArmDynamics::Kinematic);
    assert_eq!(settings.scene.robot.dynamics, sim::ArmDynamics::Multibody);
    let protocol = Protocol::resolve("paper").expect("paper protocol");
    let noting = Noting::default();
    let evaluator = EmbodiedEvaluator::new(
        &sim::packing::Packing,
        protocol,
        controller::DnfSettings::default(),
        settings,
        0.0,
    )
    .expect("evaluator")
    .with_runner(&noting, None);
    let genome = builtin("paper-fig5");
    let taken = |noting: &Noting| std::mem::take(&mut *noting.seen.lock().expect("lock"));
    let selected = evaluator.evaluate(&genome, 3);
    assert_eq!(taken(&noting), vec![sim::ArmDynamics::Kinematic]);
    let confirmed = evaluator.confirm(&genome, 3, Some(&selected));
    assert_eq!(taken(&noting), vec![sim::ArmDynamics::Multibody]);
    // The confirmation's episode is pooled into the record it was given.
    let trials = |f: &evolution::neat::population::Fitness| f.evidence.map(|e| e.trials);
    assert_eq!(trials(&selected), Some(1));
    assert_eq!(trials(&confirmed), Some(2));
}

#[test]
fn candidates_confirmed_side_by_side_get_the_records_they_get_alone() {
    let wrong = no_hand_inhibition();
    let deployed = builtin("paper-fig5");
    let mut settings = random_only(16);
    settings.episodes.stage_size = 8;
    // Alone a candidate runs stages of 4; in a crowd of two it would run stages of 2.
    settings.episodes.stage_batch = 4;
    settings.scene.robot.dynamics = sim::ArmDynamics::Kinematic;
    let evaluator = unfiltered(settings);
    let selected = evaluator.evaluate_all(&[(&wrong, 5), (&deployed, 6)]);
    let together = evaluator.confirm_all(&[
        (&wrong, 11, Some(&selected[0])),
        (&deployed, 12, Some(&selected[1])),
    ]);
    let alone = [
        evaluator.confirm(&wrong, 11, Some(&selected[0])),
        evaluator.confirm(&deployed, 12, Some(&selected[1])),
    ];
    assert_eq!(together, alone);
    let added = |i: usize| {
        together[i].evidence.expect("record").trials - selected[i].evidence.expect("record").trials
    };
    assert!(
        added(0) % 4 == 0 && added(0) <= 16,
        "the wrong genome ran whole stages of 4: {}",
        added(0)
    );
}

#[test]
fn a_wide_runner_runs_ahead_of_the_stages_and_gets_the_same_records() {
    let wrong = no_hand_inhibition();
    let deployed = builtin("paper-fig5");
    let mut settings = random_only(16);
    settings.episodes.stage_size = 4;
    settings.episodes.stage_batch = 4;
    settings.scene.robot.dynamics = sim::ArmDynamics::Kinematic;
    let run = |width: usize| {
        let runner = Noting {
            width,
            ..Noting::default()
        };
        let evaluator = EmbodiedEvaluator::new(
            &sim::packing::Packing,
            Protocol::resolve("paper").expect("paper protocol"),
            controller::DnfSettings::default(),
            settings.clone(),
            0.0,
        )
        .expect("evaluator")
        .with_runner(&runner, None);
        let selected = evaluator.evaluate_all(&[(&wrong, 5), (&deployed, 6)]);
        let confirmed = evaluator.confirm(&wrong, 5, None);
        (selected, confirmed, evaluator.take_counts())
    };
    let (narrow_selected, narrow_confirmed, narrow) = run(1);
    let (wide_selected, wide_confirmed, wide) = run(12);
    assert_eq!(wide_selected, narrow_selected);
    assert_eq!(wide_confirmed, narrow_confirmed);
    assert_eq!(
        wide.episodes, narrow.episodes,
        "the records read the same episodes"
    );
    let trials = narrow_confirmed.evidence.expect("record").trials;
    assert!(trials < 16, "the wrong genome stops early alone: {trials}");
    assert_eq!(
        narrow.episodes_ahead_unused, 0,
        "a narrow runner runs no episode ahead"
    );
    assert!(
        wide.episodes_ahead_unused > 0,
        "episodes run ahead of the wrong genome's last stage are unused"
    );
    assert!(
        wide.confirmation_batches < narrow.confirmation_batches
            && wide.episode_batches < narrow.episode_batches,
        "wide: {wide:?}, narrow: {narrow:?}"
    );
}
