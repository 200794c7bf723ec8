//! What recording costs: the same closed-loop episode (the deployed genome on `table1-s2l1`)
//! run plain and recorded to an MCAP file. The writer thread encodes and compresses beside the
//! episode, so on an otherwise idle machine the extra wall time is the episode thread's share.

use criterion::{criterion_group, criterion_main, Criterion};
use evolution::Genome;
use logs::episode::{record_scenario, run_plain};
use logs::EpisodeInputs;
use scenarios::Scenario;
use sim::fitness::EmbodiedSettings;

fn inputs() -> EpisodeInputs {
    let text = scenarios::genomes::builtin("paper-fig5").expect("built-in genome");
    EpisodeInputs {
        task: &sim::packing::Packing,
        genome: Genome::from_json_str(text, "paper-fig5").expect("genome"),
        scenario: Scenario::resolve("table1-s2l1").expect("scenario"),
        dnf: controller::DnfSettings::default(),
        settings: EmbodiedSettings::default(),
        seed: 1,
    }
}

fn recording(c: &mut Criterion) {
    let inputs = inputs();
    let dir =
        std::env::temp_dir().join(format!("neatfield-recording-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let file = dir.join("episode.mcap");
    let mut group = c.benchmark_group("recording");
    group.sample_size(10);
    group.bench_function("episode_plain", |b| {
        b.iter(|| run_plain(&inputs).expect("episode"))
    });
    group.bench_function("episode_recorded", |b| {
        b.iter(|| {
            let _ = std::fs::remove_file(&file);
            let recorded = record_scenario(&inputs, &file);
            recorded.result.expect("episode");
            recorded.recording.expect("recording")
        })
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, recording);
criterion_main!(benches);
