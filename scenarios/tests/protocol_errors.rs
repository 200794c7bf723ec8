//! Malformed protocol files are rejected with messages that name the problem, never a panic.

use scenarios::{Protocol, ScenarioError};

const HEAD: &str = "name = \"t\"\n";

fn problems(text: &str) -> String {
    match Protocol::from_toml(text, "test.toml") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn not_toml_and_unknown_keys_are_parse_errors() {
    assert!(problems("name = ").contains("test.toml"));
    let e = problems(&format!("{HEAD}colour = 3\n[[phases]]\nname = \"p\"\n"));
    assert!(e.contains("colour"), "{e}");
    let e = problems(&format!("{HEAD}[[phases]]\nname = \"p\"\nchecks = [{{ name = \"f\", kind = \"bumps\", field = 4, at = [1.0], colour = 1 }}]\n"));
    assert!(e.contains("colour"), "{e}");
    let e = problems(&format!("{HEAD}[[phases]]\nname = \"p\"\nchecks = [{{ name = \"f\", kind = \"blob\", field = 4 }}]\n"));
    assert!(e.contains("blob"), "{e}");
}

#[test]
fn inconsistent_phases_are_reported_together() {
    let text = format!(
        "{HEAD}[defaults]\nsigma = -1.0\n[[phases]]\nname = \"one\"\nactions = [{{ move = \"hand\", to = 3.0 }}, {{ add = \"x\" }}, {{ add = \"y\", field = 1, at = 1.0, remove = \"y\" }}]\nchecks = [{{ name = \"f1\", kind = \"bumps\", field = 4 }}, {{ name = \"f1\", kind = \"no_bump\", field = 4, at = [3.0] }}]\n"
    );
    let e = problems(&text);
    for needle in [
        "defaults.sigma",
        "phase 1 ('one') action 1: there is no stimulus 'hand' to move",
        "action 2: adding 'x' needs `field`",
        "action 2: adding 'x' needs `at`",
        "action 3: give exactly one of",
        "check 1 ('f1'): a Bumps check needs at least one position",
        "check 2 ('f1'): objective name 'f1' is used twice",
        "a NoBump check needs no `at` positions",
    ] {
        assert!(e.contains(needle), "missing `{needle}` in:\n{e}");
    }
}

#[test]
fn non_finite_numbers_are_rejected() {
    let e = problems(&format!("{HEAD}[[phases]]\nname = \"p\"\nactions = [{{ add = \"s\", field = 1, at = nan }}]\nchecks = [{{ name = \"f\", kind = \"bumps\", field = 1, at = [inf] }}]\n"));
    assert!(e.contains("`at` = NaN must be finite"), "{e}");
    assert!(e.contains("position inf must be finite"), "{e}");
}

#[test]
fn a_protocol_without_phases_or_checks_is_rejected() {
    assert!(problems(&format!("{HEAD}phases = []\n")).contains("no phases"));
    assert!(problems(&format!("{HEAD}[[phases]]\nname = \"p\"\n")).contains("no checks"));
}

#[test]
fn unknown_names_and_missing_files_are_clear() {
    match Protocol::resolve("papr") {
        Err(ScenarioError::UnknownProtocol { name, known }) => {
            assert_eq!(name, "papr");
            assert!(known.contains("paper") && known.contains("reference-code"));
        }
        other => panic!("{other:?}"),
    }
    let e = Protocol::resolve("/nonexistent/p.toml")
        .expect_err("missing file")
        .to_string();
    assert!(e.contains("/nonexistent/p.toml"), "{e}");
}

#[test]
fn absurd_step_counts_are_rejected() {
    let e = problems(&format!("{HEAD}[defaults]\nsettle_steps = 99999999999\n[[phases]]\nname = \"p\"\nsettle = 99999999999\nchecks = [{{ name = \"f\", kind = \"no_bump\", field = 4 }}]\n"));
    assert!(e.contains("defaults.settle_steps"), "{e}");
    assert!(e.contains("phase 1 ('p'): settle"), "{e}");
}
