//! The evolution's own bookkeeping on a mid-run population of 1000: speciation and reproduction
//! (evaluation excluded; `neatfield bench` and the evaluation benchmark measure that part).

use criterion::{criterion_group, criterion_main, Criterion};
use evolution::config::{EvolutionConfig, SelectionMode};
use evolution::neat::population::{Fitness, Population};
use evolution::Genome;

/// A cheap stand-in fitness that rewards structure, so the population grows couplings and hidden
/// fields as a real run does.
fn toy(genome: &Genome, seed: u64) -> Fitness {
    let couplings = (genome.enabled_count() as f64 / 9.0).min(1.0);
    let hidden = 1.0 / (1.0 + (genome.hidden_count() as f64 - 2.0).abs());
    let jitter = (seed % 997) as f64 * 1e-5;
    let objectives = vec![couplings, hidden, 0.5 + jitter];
    let total = objectives.iter().sum::<f64>() / 3.0;
    Fitness::new(objectives, total)
}

/// The same stand-in over seven objectives, as many as the paper's protocol, for Pareto selection,
/// whose sorting cost grows with the objectives.
fn toy_seven(genome: &Genome, seed: u64) -> Fitness {
    let size = genome.enabled_count() as f64 + genome.hidden_count() as f64;
    let mut objectives = toy(genome, seed).objectives;
    for k in 1..=4 {
        objectives.push(((size * k as f64 + (seed % 89) as f64) % 7.0) / 7.0);
    }
    let total = objectives.iter().sum::<f64>() / objectives.len() as f64;
    Fitness::new(objectives, total)
}

fn mid_run() -> (Population, EvolutionConfig) {
    let mut config = EvolutionConfig::default();
    // Structural mutations more often than the paper's, to reach a mid-run topology in few generations.
    config.mutation.add_field = 0.05;
    let mut population = Population::new(&config, 11);
    for _ in 0..30 {
        population.evaluate(&toy);
        population.speciate(&config);
        population.reproduce(&config);
    }
    population.evaluate(&toy);
    config.mutation.add_field = EvolutionConfig::default().mutation.add_field;
    (population, config)
}

fn bookkeeping(c: &mut Criterion) {
    let (population, config) = mid_run();
    let hidden: usize = population
        .members
        .iter()
        .map(|m| m.genome.hidden_count())
        .sum();
    let couplings: usize = population
        .members
        .iter()
        .map(|m| m.genome.enabled_count())
        .sum();
    eprintln!(
        "mid-run population: {} genomes, {:.2} hidden fields and {:.2} enabled couplings on average",
        population.members.len(),
        hidden as f64 / population.members.len() as f64,
        couplings as f64 / population.members.len() as f64
    );
    let mut group = c.benchmark_group("generation");
    group.sample_size(20);
    group.bench_function("speciate, population 1000", |b| {
        b.iter_batched(
            || population.clone(),
            |mut p| p.speciate(&config),
            criterion::BatchSize::LargeInput,
        )
    });
    let mut speciated = population.clone();
    speciated.speciate(&config);
    eprintln!("species: {}", speciated.species.len());
    group.bench_function("reproduce, population 1000", |b| {
        b.iter_batched(
            || speciated.clone(),
            |mut p| p.reproduce(&config),
            criterion::BatchSize::LargeInput,
        )
    });
    let mut pareto = config.clone();
    pareto.selection.mode = SelectionMode::Pareto;
    let mut seven = population.clone();
    seven.evaluate(&toy_seven);
    seven.speciate(&pareto);
    for (name, selection) in [("scalar", &config), ("Pareto", &pareto)] {
        let id = format!("reproduce, population 1000, {name} over 7 objectives");
        group.bench_function(id, |b| {
            b.iter_batched(
                || seven.clone(),
                |mut p| p.reproduce(selection),
                criterion::BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, bookkeeping);
criterion_main!(benches);
