//! A 20-second reference episode (arm, gripper, three frames, the hand) on one core.

use criterion::{criterion_group, criterion_main, Criterion};
use sim::benchmark::{run_benchmark_episode, BENCHMARK_SECONDS};
use sim::SceneSettings;

fn episode(c: &mut Criterion) {
    let settings = SceneSettings::default();
    let mut group = c.benchmark_group("scene");
    group.sample_size(10);
    group.bench_function(format!("reference_episode_{BENCHMARK_SECONDS}s"), |b| {
        b.iter(|| run_benchmark_episode(&settings).expect("episode"))
    });
    group.finish();
}

criterion_group!(benches, episode);
criterion_main!(benches);
