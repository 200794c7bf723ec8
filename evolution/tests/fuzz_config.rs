//! Bounded fuzzing of the evolution configuration (`EvolutionConfig::from_toml` and
//! `from_toml_over` each preset): the presets mutated (structured and textual) and random
//! bytes, 10,000 cases, each within a time bound; an accepted configuration must validate and
//! read back the same from its own TOML, a refusal must name its origin.

#[path = "fuzz_support/common.rs"]
mod fuzz;
#[path = "fuzz_support/toml_tree.rs"]
mod fuzz_toml;

use evolution::config::Preset;
use evolution::EvolutionConfig;
use proptest::prelude::*;

/// The origin every case is read under; every refusal must name it.
const ORIGIN: &str = "fuzz-config.toml";

/// The presets' texts, and the paper's every key as `to_toml` writes it.
fn seeds() -> Vec<String> {
    let mut seeds: Vec<String> = Preset::ALL.iter().map(|p| p.text().to_string()).collect();
    seeds.push(EvolutionConfig::preset(Preset::Paper).to_toml());
    seeds
}

fn outcome(preset: Option<Preset>, text: String) -> Result<(), String> {
    fuzz::bounded("configuration", move || {
        let read = match preset {
            None => EvolutionConfig::from_toml(&text, ORIGIN),
            Some(p) => EvolutionConfig::from_toml_over(p, &text, ORIGIN),
        };
        match read {
            Ok(config) => {
                assert_eq!(
                    config.validate(),
                    Ok(()),
                    "an accepted configuration validates"
                );
                let again = EvolutionConfig::from_toml(&config.to_toml(), ORIGIN)
                    .expect("an accepted configuration reads back");
                assert_eq!(
                    again, config,
                    "an accepted configuration reads back the same"
                );
                Ok(())
            }
            Err(e) => Err(e.to_string()),
        }
    })
}

fn input() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => fuzz_toml::mutated_toml(seeds()),
        3 => fuzz::mutated_text(seeds()),
        1 => fuzz::random_text(),
    ]
}

fn preset() -> impl Strategy<Value = Option<Preset>> {
    prop_oneof![
        Just(None),
        proptest::sample::select(Preset::ALL.to_vec()).prop_map(Some)
    ]
}

proptest! {
    #![proptest_config(fuzz::config())]

    #[test]
    fn mutated_configurations_are_read_or_refused_by_name(preset in preset(), text in input()) {
        if let Err(message) = outcome(preset, text) {
            prop_assert!(message.contains(ORIGIN), "refusal without its origin: {message}");
        }
    }
}

#[test]
fn every_seed_is_accepted() {
    for seed in seeds() {
        assert_eq!(outcome(None, seed.clone()), Ok(()), "{seed}");
    }
}
