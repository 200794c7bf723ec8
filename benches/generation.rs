//! One whole generation at population 1000 from a mid-run population: parallel evaluation under
//! the paper protocol on all cores, then speciation and reproduction.

use std::time::Instant;

use controller::DnfSettings;
use criterion::{criterion_group, criterion_main, Criterion};
use evolution::config::EvolutionConfig;
use evolution::neat::population::{Fitness, Population};
use evolution::Genome;
use scenarios::Protocol;

/// A stand-in fitness rewarding structure, to grow a mid-run topology (about two hidden fields
/// and ten couplings) without running the fields.
fn structure(genome: &Genome, _seed: u64) -> Fitness {
    let objectives = vec![
        (genome.enabled_count() as f64 / 9.0).min(1.0),
        1.0 / (1.0 + (genome.hidden_count() as f64 - 2.0).abs()),
    ];
    let total = objectives.iter().sum::<f64>() / 2.0;
    Fitness::new(objectives, total)
}

fn generation(c: &mut Criterion) {
    let mut config = EvolutionConfig::default();
    config.mutation.add_field = 0.05;
    let mut population = Population::new(&config, 11);
    for _ in 0..25 {
        population.evaluate(&structure);
        population.speciate(&config);
        population.reproduce(&config);
    }
    config = EvolutionConfig::default();
    let protocol = Protocol::builtin("paper").expect("paper protocol");
    let settings = DnfSettings::default();
    let evaluate = |genome: &Genome, seed: u64| {
        let e = scenarios::evaluate(&genome.architecture(), &protocol, &settings, seed)
            .expect("evaluation");
        Fitness::new(e.scores(), e.total)
    };
    let mut group = c.benchmark_group("generation");
    group.sample_size(10);
    group.bench_function("population 1000, paper protocol, all cores", |b| {
        b.iter_custom(|iterations| {
            let mut total = std::time::Duration::ZERO;
            let (mut evaluation, mut bookkeeping) = (0.0, 0.0);
            for _ in 0..iterations {
                let mut p = population.clone();
                let start = Instant::now();
                p.evaluate(&evaluate);
                let evaluated = start.elapsed();
                p.speciate(&config);
                p.reproduce(&config);
                let all = start.elapsed();
                evaluation += evaluated.as_secs_f64();
                bookkeeping += (all - evaluated).as_secs_f64();
                total += all;
            }
            eprintln!(
                "  evaluation {:.3} s, speciation + reproduction {:.4} s ({:.2}% of the generation)",
                evaluation / iterations as f64,
                bookkeeping / iterations as f64,
                100.0 * bookkeeping / (evaluation + bookkeeping)
            );
            total
        })
    });
    group.finish();
}

criterion_group!(benches, generation);
criterion_main!(benches);
