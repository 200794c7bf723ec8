//! The generation loop on a cheap stand-in evaluator: population size, elitism, determinism on any
//! number of threads, and resuming from a checkpoint.

use evolution::config::EvolutionConfig;
use evolution::neat::population::{Evaluator, Fitness, Population};
use evolution::run::evolve::evolve;
use evolution::run::folder::{RunFolder, RunInfo};
use evolution::Genome;

/// Rewards couplings and one hidden field, with a little seed-dependent noise.
fn toy(genome: &Genome, seed: u64) -> Fitness {
    let couplings = (genome.enabled_count() as f64 / 5.0).min(1.0);
    let hidden = 1.0 / (1.0 + (genome.hidden_count() as f64 - 1.0).abs());
    let tau = 1.0 / (1.0 + (genome.fields[0].tau - 20.0).abs() / 10.0);
    let noise = (seed % 1000) as f64 * 1e-6;
    let objectives = vec![couplings, hidden, (tau + noise).min(1.0)];
    let total = objectives.iter().sum::<f64>() / 3.0;
    Fitness::new(objectives, total)
}

fn config(size: usize, generations: usize) -> EvolutionConfig {
    let mut c = EvolutionConfig::default();
    c.population.size = size;
    c.population.generations = generations;
    c.stop.objective_threshold = 0.999;
    c
}

fn run(threads: usize, size: usize, generations: usize) -> (Population, Vec<f64>) {
    let config = config(size, generations);
    let mut population = Population::new(&config, 7);
    let mut best = Vec::new();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        evolve(&mut population, &config, &toy, None, |record, p| {
            assert_eq!(p.members.len(), size, "the population keeps its size");
            best.push(record.best_fitness);
        })
    })
    .expect("run");
    (population, best)
}

#[test]
fn same_seed_same_run_on_one_or_two_threads() {
    let (a, best_a) = run(1, 120, 12);
    let (b, best_b) = run(2, 120, 12);
    assert_eq!(best_a, best_b);
    assert_eq!(a, b);
}

#[test]
fn the_champion_of_a_big_species_survives_unchanged() {
    let config = config(150, 30);
    let mut population = Population::new(&config, 3);
    population.evaluate(&toy);
    population.speciate(&config);
    let big: Vec<(Genome, u32)> = population
        .species
        .iter()
        .filter(|s| s.members.len() > config.reproduction.elite_min_species_size)
        .map(|s| {
            let best = *s
                .members
                .iter()
                .max_by(|&&a, &&b| {
                    let f = |i: usize| {
                        population.members[i]
                            .fitness
                            .as_ref()
                            .map_or(0.0, |f| f.total)
                    };
                    f(a).total_cmp(&f(b)).then(b.cmp(&a))
                })
                .expect("members");
            (population.members[best].genome.clone(), s.id)
        })
        .collect();
    assert!(!big.is_empty());
    population.reproduce(&config);
    for (genome, _) in big {
        assert!(
            population.members.iter().any(|m| m.genome == genome),
            "a champion was lost"
        );
    }
    assert_eq!(population.members.len(), 150);
}

#[test]
fn best_fitness_improves_on_the_toy_task() {
    let (_, best) = run(2, 150, 25);
    assert!(best.last() > best.first(), "{best:?}");
}

#[test]
fn a_resumed_run_ends_as_the_uninterrupted_one() {
    let base = std::env::temp_dir().join(format!("neatfield-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let config = config(100, 10);
    let info = RunInfo {
        task: None,
        seed: 5,
        fitness: evolution::run::FitnessKind::Abstract,
        protocol: "toy".into(),
        settle_early: false,
        settings: Default::default(),
        version: "test".into(),
        prefilter: None,
        embodied_share: None,
    };
    // Uninterrupted.
    let whole = base.join("whole");
    let folder = RunFolder::create(&whole, &config, &info).expect("folder");
    let mut population = Population::new(&config, 5);
    evolve(&mut population, &config, &toy, Some(&folder), |_, _| {}).expect("run");
    // Interrupted after generation 3, then resumed from the folder alone.
    let parts = base.join("parts");
    let folder = RunFolder::create(&parts, &config, &info).expect("folder");
    let mut first = Population::new(&config, 5);
    let mut short = config.clone();
    short.population.generations = 4;
    evolve(&mut first, &short, &toy, Some(&folder), |_, _| {}).expect("first part");
    // A half-written line after the checkpoint, as a kill during an append leaves it.
    std::fs::OpenOptions::new()
        .append(true)
        .open(parts.join("generations.jsonl"))
        .and_then(|mut f| std::io::Write::write_all(&mut f, b"{\"generation\": 4, \"best"))
        .expect("append");
    let (folder, config_back, info_back, mut resumed) = RunFolder::open(&parts).expect("open");
    assert_eq!(config_back, config);
    assert_eq!(info_back, info);
    evolve(&mut resumed, &config_back, &toy, Some(&folder), |_, _| {}).expect("resumed");
    assert_eq!(resumed, population);
    let strip = |dir: &std::path::Path| -> Vec<serde_json::Value> {
        std::fs::read_to_string(dir.join("generations.jsonl"))
            .expect("generations")
            .lines()
            .map(|l| {
                let mut v: serde_json::Value = serde_json::from_str(l).expect("line");
                v["wall_time_s"] = serde_json::Value::Null;
                v
            })
            .collect()
    };
    assert_eq!(strip(&whole), strip(&parts));
    assert_eq!(
        std::fs::read_to_string(whole.join("champion.json")).expect("champion"),
        std::fs::read_to_string(parts.join("champion.json")).expect("champion")
    );
    let _ = std::fs::remove_dir_all(&base);
}

/// Passes the stop rule only under noise seeds whose lowest bit is clear: a lucky evaluation.
fn lucky(_genome: &Genome, seed: u64) -> Fitness {
    let score = if seed & 1 == 0 { 1.0 } else { 0.5 };
    Fitness::new(vec![score], score)
}

#[test]
fn without_confirmation_one_lucky_evaluation_ends_the_run() {
    let mut c = config(20, 4);
    c.stop.objective_threshold = 0.9;
    let mut population = Population::new(&c, 2);
    evolve(&mut population, &c, &lucky, None, |_, _| {}).expect("run");
    assert!(population.succeeded(&c));
    assert_eq!(
        population.generation, 0,
        "a lucky member of the first generation stops the run"
    );
}

/// Runs seed 2 to its end; the population and the `success` of every generation's record.
fn run_recording_successes(
    c: &EvolutionConfig,
    evaluator: &dyn Evaluator,
) -> (Population, Vec<bool>) {
    let mut population = Population::new(c, 2);
    let mut successes = Vec::new();
    evolve(&mut population, c, evaluator, None, |r, _| {
        successes.push(r.success)
    })
    .expect("run");
    (population, successes)
}

#[test]
fn confirmation_rejects_a_lucky_champion_and_accepts_a_robust_one() {
    let mut c = config(20, 4);
    c.stop.objective_threshold = 0.9;
    c.stop.confirmation_evaluations = 12;
    let (population, successes) = run_recording_successes(&c, &lucky);
    assert_eq!(
        successes,
        vec![false; 4],
        "a candidate that fails its confirmations is no success in generations.jsonl either"
    );
    assert!(
        !population.succeeded(&c),
        "twelve more coin flips all landing well is a 1 in 4096 chance"
    );
    assert_eq!(
        population.generation, 3,
        "the run goes on to its last generation"
    );
    let champion = population.champion.as_ref().expect("champion");
    assert!(!champion.confirmed);
    assert!(
        champion.fitness.total < 0.9,
        "the champion keeps its worst evaluation"
    );
    let confirmations = population.evaluations - 4 * 20;
    assert!(
        confirmations >= 12 && confirmations.is_multiple_of(12),
        "{confirmations} confirmation evaluations"
    );

    let robust = |_: &Genome, _: u64| Fitness::new(vec![1.0], 1.0);
    let (population, successes) = run_recording_successes(&c, &robust);
    assert_eq!(
        successes,
        vec![true],
        "the confirmed generation is the success"
    );
    assert!(population.succeeded(&c));
    assert!(population.champion.as_ref().is_some_and(|ch| ch.confirmed));
    assert_eq!(population.evaluations, 20 + 12);
}
