//! Bounded fuzzing of the DNF settings (`DnfSettings::from_toml`, what a `--settings` file
//! holds): the defaults as TOML and small files mutated (structured and textual) and random
//! bytes, 10,000 cases, each within a time bound; accepted settings must validate, read back
//! the same and step an architecture, a refusal must name its origin. Plus the size limit.

#[path = "../../evolution/tests/fuzz_support/common.rs"]
mod fuzz;
#[path = "../../evolution/tests/fuzz_support/toml_tree.rs"]
mod fuzz_toml;

use controller::settings::{MAX_SIZE, MIN_SIZE};
use controller::{Architecture, ArchitectureSpec, DnfSettings, FieldSpec, KernelSpec};
use proptest::prelude::*;

/// The origin every case is read under; every refusal must name it.
const ORIGIN: &str = "fuzz-dnf.toml";

/// Steps an accepted setting is run for: enough to touch every kernel and the noise.
const STEPS: usize = 3;

fn seeds() -> Vec<String> {
    vec![
        toml::to_string(&DnfSettings::default()).expect("the defaults as TOML"),
        "size = 60\ndx = 1.0\ndt = 5.0\nconvolution = \"fft\"\n".to_string(),
        "noise = false\nbump_threshold = 0.5\nsupport_sigmas = 3.0\n".to_string(),
    ]
}

/// One field with a plain kernel.
fn one_field() -> ArchitectureSpec {
    ArchitectureSpec {
        fields: vec![FieldSpec {
            id: 1,
            tau: 10.0,
            h: -5.0,
            beta: 5.0,
            kernel: KernelSpec::Gaussian {
                a: 1.0,
                sigma: 3.0,
                a_glob: 0.0,
            },
        }],
        couplings: Vec::new(),
    }
}

fn read(text: String) -> Result<(), String> {
    fuzz::bounded("DNF settings", move || {
        match DnfSettings::from_toml(&text, ORIGIN) {
            Ok(settings) => {
                assert_eq!(settings.validate(), Ok(()));
                let again = toml::to_string(&settings).expect("settings as TOML");
                assert_eq!(DnfSettings::from_toml(&again, ORIGIN), Ok(settings));
                let mut arch =
                    Architecture::new(&one_field(), settings, 1).expect("accepted settings build");
                arch.run(STEPS);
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

proptest! {
    #![proptest_config(fuzz::config())]

    #[test]
    fn mutated_dnf_settings_are_read_or_refused_by_name(text in input()) {
        if let Err(message) = read(text) {
            prop_assert!(message.contains(ORIGIN), "refusal without its origin: {message}");
        }
    }
}

#[test]
fn every_seed_is_accepted() {
    for seed in seeds() {
        assert_eq!(read(seed.clone()), Ok(()), "{seed}");
    }
}

#[test]
fn the_field_size_limits_are_named() {
    for size in [MIN_SIZE, MAX_SIZE] {
        assert_eq!(read(format!("size = {size}\n")), Ok(()));
    }
    for size in [MIN_SIZE - 1, MAX_SIZE + 1, 1_000_000_000] {
        let message = read(format!("size = {size}\n")).expect_err("out of range");
        assert!(
            message.contains(ORIGIN) && message.contains(&format!("{MAX_SIZE}")),
            "{message}"
        );
    }
}
