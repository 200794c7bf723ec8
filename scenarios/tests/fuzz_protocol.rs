//! Bounded fuzzing of the protocol reader (`Protocol::from_toml`): the shipped protocols
//! mutated (structured and textual) and random bytes, 10,000 cases, each within a time bound;
//! an accepted protocol must have no problems, stay within the step limit and read back the
//! same, a refusal must name its origin. Accepted protocols are also evaluated (fewer cases),
//! each within the bound. Plus the limits and the regressions the fuzzing found.

#[path = "../../evolution/tests/fuzz_support/common.rs"]
mod fuzz;
#[path = "../../evolution/tests/fuzz_support/toml_tree.rs"]
mod fuzz_toml;

use controller::{ArchitectureSpec, DnfSettings, FieldSpec, KernelSpec};
use proptest::prelude::*;
use scenarios::protocol::{MAX_POSITION, MIN_MOVE_STEP};
use scenarios::{Protocol, MAX_PROTOCOL_STEPS};

/// The origin every case is read under; every refusal must name it.
const ORIGIN: &str = "fuzz-protocol.toml";

/// The shipped protocols.
const SEEDS: [&str; 3] = [
    include_str!("../protocols/paper.toml"),
    include_str!("../protocols/paper-layouts.toml"),
    include_str!("../protocols/reference-code.toml"),
];

/// Accepted protocols of up to this many steps are evaluated too (a few milliseconds each).
const EVALUATED_STEPS: f64 = 50_000.0;

/// Evaluations are slower than reading: fewer cases.
const EVALUATION_CASES: u32 = 500;

fn seeds() -> Vec<String> {
    SEEDS.iter().map(|s| s.to_string()).collect()
}

fn read(text: String) -> Result<Protocol, String> {
    fuzz::bounded("protocol", move || {
        match Protocol::from_toml(&text, ORIGIN) {
            Ok(protocol) => {
                assert_eq!(protocol.problems(), Vec::<String>::new());
                assert!(protocol.euler_steps() <= MAX_PROTOCOL_STEPS as f64);
                if let Ok(again) = toml::to_string(&protocol) {
                    let again = Protocol::from_toml(&again, ORIGIN)
                        .expect("an accepted protocol reads back");
                    assert_eq!(again, protocol, "an accepted protocol reads back the same");
                }
                Ok(protocol)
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

/// Four fields of the task's ids with plain kernels and no couplings: a cheap architecture
/// that every protocol of the task can run on.
fn architecture() -> ArchitectureSpec {
    let kernel = KernelSpec::Gaussian {
        a: 1.0,
        sigma: 2.0,
        a_glob: 0.0,
    };
    ArchitectureSpec {
        fields: (1..=4)
            .map(|id| FieldSpec {
                id,
                tau: 10.0,
                h: -5.0,
                beta: 5.0,
                kernel,
            })
            .collect(),
        couplings: Vec::new(),
    }
}

proptest! {
    #![proptest_config(fuzz::config())]

    #[test]
    fn mutated_protocols_are_read_or_refused_by_name(text in input()) {
        if let Err(message) = read(text) {
            prop_assert!(message.contains(ORIGIN), "refusal without its origin: {message}");
        }
    }
}

proptest! {
    #![proptest_config(proptest::test_runner::Config { cases: EVALUATION_CASES, ..fuzz::config() })]

    #[test]
    fn accepted_protocols_evaluate_within_the_bound(text in fuzz_toml::mutated_toml(seeds())) {
        if let Ok(protocol) = read(text) {
            if protocol.euler_steps() <= EVALUATED_STEPS {
                fuzz::bounded("evaluation", move || {
                    // An evaluation may refuse (a field the architecture lacks); it must end.
                    let _ = scenarios::evaluate(&architecture(), &protocol, &DnfSettings::default(), 1);
                });
            }
        }
    }
}

#[test]
fn every_seed_is_accepted_within_the_limit() {
    for seed in SEEDS {
        let protocol = read(seed.to_string()).expect("a shipped protocol");
        println!("{}: {} Euler steps", protocol.name, protocol.euler_steps());
    }
}

/// The paper's protocol with `defaults` and its first phase's actions replaced.
fn protocol(defaults: &str, actions: &str) -> String {
    format!(
        "name = \"p\"\n[defaults]\n{defaults}\n[[phases]]\nname = \"one\"\nsettle = 0\nactions = [{actions}]\nchecks = [{{ name = \"f\", kind = \"no_bump\", field = 4 }}]\n"
    )
}

#[test]
fn a_move_that_cannot_advance_is_refused_instead_of_hanging() {
    // Found reading the move loop for the fuzzing: at 1e17 a move of 5 samples rounds to no
    // move at all (1e17 - 5 == 1e17 in f64), so the evaluation's move loop ran for ever.
    let text = protocol(
        "",
        "{ add = \"s\", field = 1, at = 1e17 }, { move = \"s\", to = 0.0 }",
    );
    let message = read(text).expect_err("refused").to_string();
    assert!(
        message.contains(ORIGIN) && message.contains(&format!("limit of {MAX_POSITION}")),
        "{message}"
    );
    // A move step too short to advance, or to end in a bounded number of steps.
    let text = protocol(
        "move_step = 1e-300",
        "{ add = \"s\", field = 1, at = 10.0 }, { move = \"s\", to = 20.0 }",
    );
    let message = read(text).expect_err("refused").to_string();
    assert!(
        message.contains(&format!("limit of {MIN_MOVE_STEP}")),
        "{message}"
    );
    // Far, with no steps after each change: still a million refreshes.
    let text = protocol(
        "move_step = 0.5\nsteps_per_move = 0",
        "{ add = \"s\", field = 1, at = -900000.0 }, { move = \"s\", to = 900000.0 }",
    );
    let message = read(text).expect_err("refused").to_string();
    assert!(
        message.contains(&format!("limit of {MAX_PROTOCOL_STEPS}")),
        "{message}"
    );
}

#[test]
fn a_protocol_of_a_million_steps_is_accepted_and_one_more_refused() {
    let at_limit = |settle: usize| {
        format!(
            "name = \"p\"\n[[phases]]\nname = \"a\"\nsettle = {}\n[[phases]]\nname = \"b\"\nsettle = {}\nchecks = [{{ name = \"f\", kind = \"no_bump\", field = 4 }}]\n",
            MAX_PROTOCOL_STEPS / 2,
            settle
        )
    };
    let protocol = read(at_limit(MAX_PROTOCOL_STEPS / 2)).expect("at the limit");
    assert_eq!(protocol.euler_steps(), MAX_PROTOCOL_STEPS as f64);
    let message = read(at_limit(MAX_PROTOCOL_STEPS / 2 + 1)).expect_err("over the limit");
    assert!(
        message.contains(ORIGIN) && message.contains(&format!("limit of {MAX_PROTOCOL_STEPS}")),
        "{message}"
    );
    // The moves count too: 10 changes of 125 steps on top of a 999,000-step settle.
    let text = String::from(
        "name = \"p\"\n[[phases]]\nname = \"a\"\nsettle = 999000\nactions = [{ add = \"s\", field = 1, at = 0.0 }, { move = \"s\", to = 50.0 }]\nchecks = [{ name = \"f\", kind = \"no_bump\", field = 4 }]\n"
    );
    let message = read(text).expect_err("over the limit");
    assert!(message.contains("runs 1000250 Euler steps"), "{message}");
}
