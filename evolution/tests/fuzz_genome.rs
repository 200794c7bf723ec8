//! Bounded fuzzing of the genome reader (`text`, `values`, `read`, `validate`, `file`): shipped
//! genomes mutated (structured and textual) and random bytes, 10,000 cases, each within a
//! time bound; an accepted genome must validate, decode and read back the same, a refused one
//! must name its origin. Plus the size limits and the regressions the fuzzing found.

#[path = "fuzz_support/common.rs"]
mod fuzz;
#[path = "fuzz_support/json.rs"]
mod fuzz_json;

use evolution::genome::{MAX_COUPLINGS, MAX_FIELDS};
use evolution::Genome;
use proptest::prelude::*;
use serde_json::{json, Value};

/// The origin every case is parsed under; every refusal must name it.
const ORIGIN: &str = "fuzz-genome.json";

/// Valid shipped genomes.
const SEEDS: [&str; 7] = [
    include_str!("../../scenarios/genomes/minimal.json"),
    include_str!("../../scenarios/genomes/paper-fig5.json"),
    include_str!("../../tests/fixtures/embodied-run-champion.json"),
    include_str!("../../tests/fixtures/embodied-run-x-champion.json"),
    include_str!("../../tests/fixtures/evolved-paper-positions.json"),
    include_str!("../../tests/fixtures/evolved-leaves-small-frames.json"),
    include_str!("../../tests/fixtures/no-hand-inhibition.json"),
];

fn seed_values() -> Vec<Value> {
    SEEDS
        .iter()
        .map(|s| serde_json::from_str(s).expect("a shipped genome is JSON"))
        .collect()
}

/// What a case came to: accepted (and checked) or refused with this message.
fn outcome(text: String) -> Result<(), String> {
    fuzz::bounded("genome", move || {
        match Genome::from_json_str(&text, ORIGIN) {
            Ok(genome) => {
                assert_eq!(genome.validate(), Ok(()), "an accepted genome validates");
                genome
                    .architecture()
                    .validate()
                    .expect("an accepted genome decodes to a valid architecture");
                let again = Genome::from_json_str(&genome.to_json_pretty(), ORIGIN)
                    .expect("an accepted genome reads back");
                assert_eq!(again, genome, "an accepted genome reads back the same");
                Ok(())
            }
            Err(e) => Err(e.to_string()),
        }
    })
}

fn input() -> impl Strategy<Value = String> {
    let seeds: Vec<String> = SEEDS.iter().map(|s| s.to_string()).collect();
    prop_oneof![
        4 => fuzz_json::mutated_json(seed_values()),
        3 => fuzz::mutated_text(seeds),
        1 => fuzz::random_text(),
    ]
}

proptest! {
    #![proptest_config(fuzz::config())]

    #[test]
    fn mutated_genomes_are_read_or_refused_by_name(text in input()) {
        if let Err(message) = outcome(text) {
            prop_assert!(message.contains(ORIGIN), "refusal without its origin: {message}");
        }
    }
}

#[test]
fn every_seed_is_accepted() {
    for seed in SEEDS {
        assert_eq!(outcome(seed.to_string()), Ok(()));
    }
}

/// A genome of the three inputs, the output and `hidden` hidden fields, with `couplings`
/// couplings from hidden fields (and inputs) into hidden fields and the output.
fn genome_text(hidden: usize, couplings: usize) -> String {
    let kernel = json!({"type": "gaussian", "a": 1.0, "sigma": 2.0, "a_glob": 0.0});
    let mut fields = Vec::new();
    for id in 1..=(4 + hidden as u32) {
        let role = match id {
            1..=3 => "input",
            4 => "output",
            _ => "hidden",
        };
        fields.push(
            json!({"id": id, "role": role, "tau": 10.0, "h": -5.0, "beta": 5.0, "kernel": kernel}),
        );
    }
    let sources: Vec<u32> = (1..=3).chain(5..=(4 + hidden as u32)).collect();
    let targets: Vec<u32> = (4..=(4 + hidden as u32)).collect();
    let pairs = sources
        .iter()
        .flat_map(|&s| targets.iter().map(move |&t| (s, t)))
        .filter(|(s, t)| s != t);
    let couplings: Vec<Value> = pairs
        .take(couplings)
        .enumerate()
        .map(|(i, (s, t))| json!({"innovation": i, "source": s, "target": t, "enabled": false, "kernel": kernel}))
        .collect();
    json!({"fields": fields, "couplings": couplings}).to_string()
}

#[test]
fn a_genome_at_the_limits_is_read() {
    let genome =
        Genome::from_json_str(&genome_text(MAX_FIELDS - 4, 0), ORIGIN).expect("at the field limit");
    assert_eq!(genome.fields.len(), MAX_FIELDS);
    let genome = Genome::from_json_str(&genome_text(100, MAX_COUPLINGS), ORIGIN)
        .expect("at the coupling limit");
    assert_eq!(genome.couplings.len(), MAX_COUPLINGS);
}

#[test]
fn a_genome_of_ten_thousand_fields_or_couplings_is_refused_naming_the_limit() {
    for (text, key, limit) in [
        (genome_text(MAX_FIELDS - 3, 0), "fields", MAX_FIELDS),
        (genome_text(10_000, 0), "fields", MAX_FIELDS),
        (
            genome_text(100, MAX_COUPLINGS + 1),
            "couplings",
            MAX_COUPLINGS,
        ),
        (genome_text(110, 10_000), "couplings", MAX_COUPLINGS),
    ] {
        let message = Genome::from_json_str(&text, ORIGIN)
            .expect_err("over the limit")
            .to_string();
        assert!(message.contains(ORIGIN), "{message}");
        assert!(
            message.contains(&format!("`{key}`")) && message.contains(&format!("limit of {limit}")),
            "{message}"
        );
        // One problem, not one per gene.
        assert_eq!(message.lines().count(), 2, "{message}");
    }
}

#[test]
fn a_genome_in_memory_over_the_limit_does_not_validate() {
    let mut genome =
        Genome::from_json_str(&genome_text(MAX_FIELDS - 4, 0), ORIGIN).expect("at the limit");
    let extra = genome.fields[4].clone();
    genome.fields.push(evolution::FieldGene {
        id: MAX_FIELDS as u32 + 1,
        ..extra
    });
    let problems = genome.validate().expect_err("over the limit");
    assert!(
        problems
            .iter()
            .any(|p| p.contains(&format!("limit of {MAX_FIELDS}"))),
        "{problems:?}"
    );
}

#[test]
fn deep_nesting_and_huge_numbers_are_refused_by_name() {
    let deep = format!("{}{}", "[".repeat(100_000), "]".repeat(100_000));
    for text in [deep.as_str(), "{\"fields\": 1e999999999}", "\u{feff}", ""] {
        let message = outcome(text.to_string()).expect_err("not a genome");
        assert!(message.contains(ORIGIN), "{message}");
    }
}
