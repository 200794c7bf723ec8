//! Evaluations under the paper protocol: the deployed genome and the minimal four-field genome,
//! each convolution method, and the named settle-early variant.

use controller::{ConvolutionMethod, DnfSettings};
use criterion::{criterion_group, criterion_main, Criterion};
use evolution::Genome;
use scenarios::{evaluate, Protocol};

fn genome(name: &str) -> Genome {
    Genome::from_json_str(
        scenarios::genomes::builtin(name).expect("built-in genome"),
        name,
    )
    .expect("genome")
}

fn evaluation(c: &mut Criterion) {
    let paper = Protocol::builtin("paper").expect("paper protocol");
    let mut early = paper.clone();
    early.settle_early.enabled = true;
    let mut group = c.benchmark_group("evaluation");
    group.sample_size(30);
    for name in ["paper-fig5", "minimal"] {
        let spec = genome(name).architecture();
        for (label, method) in [
            ("direct", ConvolutionMethod::Direct),
            ("fft", ConvolutionMethod::Fft),
        ] {
            let settings = DnfSettings {
                convolution: method,
                ..DnfSettings::default()
            };
            group.bench_function(format!("{name} paper {label}"), |b| {
                let mut seed = 0;
                b.iter(|| {
                    seed += 1;
                    evaluate(&spec, &paper, &settings, seed).expect("evaluation")
                })
            });
        }
        let settings = DnfSettings::default();
        group.bench_function(format!("{name} paper direct settle-early"), |b| {
            let mut seed = 0;
            b.iter(|| {
                seed += 1;
                evaluate(&spec, &early, &settings, seed).expect("evaluation")
            })
        });
    }
    let settings = DnfSettings {
        noise: false,
        ..DnfSettings::default()
    };
    let spec = genome("paper-fig5").architecture();
    group.bench_function("paper-fig5 paper direct no-noise", |b| {
        b.iter(|| evaluate(&spec, &paper, &settings, 0).expect("evaluation"))
    });
    group.finish();
}

criterion_group!(benches, evaluation);
criterion_main!(benches);
