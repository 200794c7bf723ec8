//! Bounded fuzzing of the cluster's messages as a worker and a coordinator read them
//! (`wire::decode` of a `Job` and of a `JobResult`), zstd-compressed and plain: real jobs and
//! results mutated (structured, then sent plain or compressed; or their compressed bytes
//! edited) and random bytes, 10,000 cases each, each within a time bound; an accepted message
//! must encode and decode back the same, a refused one must say why.

#[path = "../../evolution/tests/fuzz_support/common.rs"]
mod fuzz;
#[path = "../../evolution/tests/fuzz_support/json.rs"]
mod fuzz_json;

use std::sync::OnceLock;

use cluster::wire::{self, BuildDigest, Job, JobId, JobResult, Outcome, Payload, WireScenario};
use controller::DnfSettings;
use evolution::neat::population::Fitness;
use evolution::Genome;
use proptest::prelude::*;
use scenarios::{Protocol, Scenario};
use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;
use sim::fitness::EmbodiedSettings;

/// A short episode, so that a result holding its outcome stays small enough to compress in
/// every case.
const EPISODE_S: f64 = 1.0;

fn genome() -> Genome {
    Genome::from_json_str(
        include_str!("../../scenarios/genomes/paper-fig5.json"),
        "paper-fig5",
    )
    .expect("the deployed genome")
}

fn id(index: u64) -> JobId {
    JobId {
        run: "run1".into(),
        generation: 3,
        attempt: "a1".into(),
        index,
    }
}

fn job(payload: Payload) -> Job {
    Job {
        id: id(0),
        build: BuildDigest::current(),
        settings_digest: payload.settings_digest(),
        payload,
    }
}

fn short_settings() -> EmbodiedSettings {
    let mut settings = EmbodiedSettings::default();
    settings.control.max_time_s = EPISODE_S;
    settings
}

/// A job of each payload.
fn jobs() -> Vec<Value> {
    let scenario = Scenario::builtin("table1-s2l1").expect("a Table 1 scenario");
    let jobs = [
        job(Payload::Abstract {
            protocol: Protocol::builtin("paper").expect("the paper's protocol"),
            dnf: DnfSettings::default(),
            genomes: vec![genome()],
            seeds: vec![7],
            floor: Some(0.5),
        }),
        job(Payload::Episode {
            task: None,
            spec: genome().architecture(),
            dnf: DnfSettings::default(),
            scenario: WireScenario::from(&scenario),
            settings: Box::new(short_settings()),
            seed: 11,
        }),
    ];
    jobs.iter()
        .map(|j| serde_json::to_value(j).expect("a job as JSON"))
        .collect()
}

/// A result of each outcome, one of them a real (short) episode's.
fn results() -> Vec<Value> {
    let scenario = Scenario::builtin("table1-s1l0").expect("a Table 1 scenario");
    let episode = sim::fitness::run_scenario(
        &sim::packing::Packing,
        &genome().architecture(),
        &DnfSettings::default(),
        &scenario,
        &short_settings(),
        1,
    )
    .expect("a short episode")
    .outcome;
    let result = |outcome| JobResult {
        id: id(1),
        worker: "w1".into(),
        build: BuildDigest::current(),
        outcome,
    };
    [
        result(Outcome::Fitness(vec![Fitness::new(vec![0.5, 1.0], 0.75)])),
        result(Outcome::Episode(Box::new(episode))),
        result(Outcome::Failed("no field 4".into())),
        result(Outcome::Refused("another build".into())),
    ]
    .iter()
    .map(|r| serde_json::to_value(r).expect("a result as JSON"))
    .collect()
}

fn job_seeds() -> &'static Vec<Value> {
    static SEEDS: OnceLock<Vec<Value>> = OnceLock::new();
    SEEDS.get_or_init(jobs)
}

fn result_seeds() -> &'static Vec<Value> {
    static SEEDS: OnceLock<Vec<Value>> = OnceLock::new();
    SEEDS.get_or_init(results)
}

/// zstd's fastest level: the cases need compressed messages, not small ones.
const FUZZ_LEVEL: i32 = 1;

fn compress(bytes: &[u8]) -> Vec<u8> {
    zstd::bulk::compress(bytes, FUZZ_LEVEL).expect("compressible")
}

/// Messages: a mutated seed sent plain or compressed, a seed's compressed bytes edited, or
/// random bytes (plain, or behind zstd's magic number).
fn messages(seeds: &'static [Value]) -> impl Strategy<Value = Vec<u8>> {
    let texts: Vec<Vec<u8>> = seeds
        .iter()
        .map(|v| serde_json::to_vec(v).expect("JSON"))
        .collect();
    let frames: Vec<Vec<u8>> = texts.iter().map(|t| compress(t)).collect();
    prop_oneof![
        3 => (fuzz_json::mutated_json(seeds.to_vec()), any::<bool>())
            .prop_map(|(text, zstd)| if zstd { compress(text.as_bytes()) } else { text.into_bytes() }),
        2 => (0..frames.len(), fuzz::text_edits()).prop_map(move |(i, edits)| fuzz::apply_bytes(&frames[i], &edits)),
        2 => (0..texts.len(), fuzz::text_edits()).prop_map(move |(i, edits)| fuzz::apply_bytes(&texts[i], &edits)),
        1 => prop::collection::vec(any::<u8>(), 0..512),
        1 => prop::collection::vec(any::<u8>(), 0..512).prop_map(|b| [&[0x28, 0xb5, 0x2f, 0xfd][..], &b].concat()),
    ]
}

/// Decodes `bytes` as a `T`: accepted, it must encode and decode back the same.
fn read<T>(what: &'static str, bytes: Vec<u8>) -> Result<(), String>
where
    T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug + Send + 'static,
{
    fuzz::bounded(what, move || match wire::decode::<T>(&bytes) {
        Ok(value) => {
            let again = wire::encode(&value)
                .map_err(|e| e.to_string())
                .expect("an accepted message encodes");
            let back: T = wire::decode(&again)
                .map_err(|e| e.to_string())
                .expect("and decodes");
            assert_eq!(back, value, "an accepted message decodes back the same");
            Ok(())
        }
        Err(e) => Err(e.to_string()),
    })
}

proptest! {
    #![proptest_config(fuzz::config())]

    #[test]
    fn mutated_jobs_are_read_or_refused_with_a_reason(bytes in messages(job_seeds())) {
        if let Err(message) = read::<Job>("job", bytes) {
            prop_assert!(!message.trim().is_empty());
        }
    }

    #[test]
    fn mutated_results_are_read_or_refused_with_a_reason(bytes in messages(result_seeds())) {
        if let Err(message) = read::<JobResult>("result", bytes) {
            prop_assert!(!message.trim().is_empty());
        }
    }
}

#[test]
fn every_seed_is_read_plain_and_compressed() {
    for seed in job_seeds() {
        let text = serde_json::to_vec(seed).expect("JSON");
        assert_eq!(read::<Job>("job", text.clone()), Ok(()));
        assert_eq!(read::<Job>("job", compress(&text)), Ok(()));
    }
    for seed in result_seeds() {
        let text = serde_json::to_vec(seed).expect("JSON");
        assert_eq!(read::<JobResult>("result", text.clone()), Ok(()));
        assert_eq!(read::<JobResult>("result", compress(&text)), Ok(()));
    }
}
