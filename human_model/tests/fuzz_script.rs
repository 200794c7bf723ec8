//! Bounded fuzzing of the hand-script reader (`Script::from_json_str`, `Script::from_toml_str`):
//! the shipped example script mutated (structured and textual) in both formats and random
//! bytes, 10,000 cases each, each within a time bound; an accepted script must pass its checks
//! and read back the same, a refusal must name its origin.

#[path = "../../evolution/tests/fuzz_support/common.rs"]
mod fuzz;
#[path = "../../evolution/tests/fuzz_support/json.rs"]
mod fuzz_json;
#[path = "../../evolution/tests/fuzz_support/toml_tree.rs"]
mod fuzz_toml;

use human_model::Script;
use proptest::prelude::*;

/// The origin every case is read under; every refusal must name it.
const ORIGIN: &str = "fuzz-script";

/// The shipped example, and a script of every action with every field.
const JSON_SEEDS: [&str; 2] = [
    include_str!("../scripts/example.json"),
    r#"{"actions": [
        {"action": "hover", "p_cm": 12.5, "duration_s": 0.8, "offset_m": [0.01, -0.02, 0.0]},
        {"action": "reach", "object": 2, "duration_s": 1.2, "offset_m": [0.0, 0.01, 0.0]},
        {"action": "grasp"}, {"action": "carry_to_container"}, {"action": "release"},
        {"action": "wait", "seconds": 2.0}, {"action": "leave", "duration_s": 1.0, "offset_m": [0.0, 0.0, 0.05]}]}"#,
];

/// The same scripts in TOML.
fn toml_seeds() -> Vec<String> {
    JSON_SEEDS
        .iter()
        .map(|s| {
            let script = Script::from_json_str(s, ORIGIN).expect("a seed script");
            toml::to_string(&script).expect("a script as TOML")
        })
        .collect()
}

#[derive(Debug, Clone, Copy)]
enum Format {
    Json,
    Toml,
}

fn read(format: Format, text: String) -> Result<(), String> {
    fuzz::bounded("script", move || {
        let read = match format {
            Format::Json => Script::from_json_str(&text, ORIGIN),
            Format::Toml => Script::from_toml_str(&text, ORIGIN),
        };
        match read {
            Ok(script) => {
                let json = serde_json::to_string(&script).expect("a script as JSON");
                let again =
                    Script::from_json_str(&json, ORIGIN).expect("an accepted script reads back");
                assert_eq!(again, script, "an accepted script reads back the same");
                Ok(())
            }
            Err(e) => Err(e.to_string()),
        }
    })
}

fn input() -> impl Strategy<Value = (Format, String)> {
    let json: Vec<serde_json::Value> = JSON_SEEDS
        .iter()
        .map(|s| serde_json::from_str(s).expect("JSON seed"))
        .collect();
    let texts: Vec<String> = JSON_SEEDS.iter().map(|s| s.to_string()).collect();
    prop_oneof![
        4 => fuzz_json::mutated_json(json).prop_map(|t| (Format::Json, t)),
        3 => fuzz::mutated_text(texts).prop_map(|t| (Format::Json, t)),
        4 => fuzz_toml::mutated_toml(toml_seeds()).prop_map(|t| (Format::Toml, t)),
        3 => fuzz::mutated_text(toml_seeds()).prop_map(|t| (Format::Toml, t)),
        1 => fuzz::random_text().prop_map(|t| (Format::Json, t)),
        1 => fuzz::random_text().prop_map(|t| (Format::Toml, t)),
    ]
}

proptest! {
    #![proptest_config(fuzz::config())]

    #[test]
    fn mutated_scripts_are_read_or_refused_by_name((format, text) in input()) {
        if let Err(message) = read(format, text) {
            prop_assert!(message.contains(ORIGIN), "refusal without its origin: {message}");
        }
    }
}

#[test]
fn every_seed_is_accepted() {
    for seed in JSON_SEEDS {
        assert_eq!(read(Format::Json, seed.to_string()), Ok(()));
    }
    for seed in toml_seeds() {
        assert_eq!(read(Format::Toml, seed), Ok(()));
    }
}
