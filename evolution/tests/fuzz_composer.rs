//! Bounded fuzzing of the dnf-composer import: the shipped composer files mutated (structured
//! and textual) and random bytes, 10,000 cases, each within a time bound; an imported genome
//! must validate and decode, a refusal must name its origin. Plus the size limit.

#[path = "fuzz_support/common.rs"]
mod fuzz;
#[path = "fuzz_support/json.rs"]
mod fuzz_json;

use evolution::{import_composer, MAX_COMPOSER_ELEMENTS};
use proptest::prelude::*;
use serde_json::Value;

/// The origin every case is imported under; every refusal must name it.
const ORIGIN: &str = "fuzz-composer.json";

/// Valid composer files: the deployed genome as the authors' tools wrote it, and ours.
const SEEDS: [&str; 2] = [
    include_str!("../../tests/fixtures/composer-deployed.json"),
    include_str!("fixtures/composer-minimal.json"),
];

fn seed_values() -> Vec<Value> {
    SEEDS
        .iter()
        .map(|s| serde_json::from_str(s).expect("a shipped composer file is JSON"))
        .collect()
}

fn outcome(text: String) -> Result<(), String> {
    fuzz::bounded("composer", move || match import_composer(&text, ORIGIN) {
        Ok(genome) => {
            assert_eq!(genome.validate(), Ok(()), "an imported genome validates");
            genome
                .architecture()
                .validate()
                .expect("an imported genome decodes to a valid architecture");
            Ok(())
        }
        Err(e) => Err(e.to_string()),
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
    fn mutated_composer_files_are_imported_or_refused_by_name(text in input()) {
        if let Err(message) = outcome(text) {
            prop_assert!(message.contains(ORIGIN), "refusal without its origin: {message}");
        }
    }
}

#[test]
fn every_seed_is_imported() {
    for seed in SEEDS {
        assert_eq!(outcome(seed.to_string()), Ok(()));
    }
}

#[test]
fn a_file_of_more_elements_than_the_limit_is_refused_naming_it() {
    let element = serde_json::json!({"label": [1, "gauss stimulus"], "uniqueName": "s"});
    for n in [MAX_COMPOSER_ELEMENTS + 1, 100_000] {
        let text = Value::Array(vec![element.clone(); n]).to_string();
        let message = outcome(text).expect_err("over the limit");
        assert!(message.contains(ORIGIN), "{message}");
        assert!(
            message.contains(&format!("limit of {MAX_COMPOSER_ELEMENTS}")),
            "{message}"
        );
    }
}
