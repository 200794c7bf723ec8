//! Helpers shared by the integration tests: the deployed genome, edits of it, and assertions on
//! problem lists.
#![allow(dead_code)]

use std::path::PathBuf;

use evolution::{ComposerError, Genome, GenomeError};
use serde_json::Value;

/// The deployed genome of the paper, in the genome format.
pub fn fig5_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../scenarios/genomes/paper-fig5.json")
}

/// The authors' published dnf-composer file of the deployed architecture, a fixture of the
/// repository shared with the command-line tests (tests/fixtures/README.md).
pub fn authors_composer_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/composer-deployed.json")
}

/// Our own composer-format fixture.
pub fn minimal_composer_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/composer-minimal.json")
}

/// Text of the deployed genome file.
pub fn fig5_text() -> String {
    std::fs::read_to_string(fig5_path()).expect("paper-fig5.json is readable")
}

/// The deployed genome file as a JSON value, for editing.
pub fn fig5_value() -> Value {
    serde_json::from_str(&fig5_text()).expect("paper-fig5.json is JSON")
}

/// Text of our composer fixture as a JSON value, for editing.
pub fn minimal_composer_value() -> Value {
    let text = std::fs::read_to_string(minimal_composer_path()).expect("fixture is readable");
    serde_json::from_str(&text).expect("fixture is JSON")
}

/// The problems reported for genome text (panics if the text loads).
pub fn problems_of_text(text: &str) -> Vec<String> {
    match Genome::from_json_str(text, "test.json") {
        Ok(_) => panic!("expected the genome to be rejected:\n{text}"),
        Err(GenomeError::Invalid { origin, problems }) => {
            assert_eq!(origin, "test.json");
            assert!(!problems.is_empty());
            problems
        }
        Err(e) => panic!("expected an invalid genome, got {e}"),
    }
}

/// The problems reported after `edit` is applied to the deployed genome.
pub fn problems_after(edit: impl FnOnce(&mut Value)) -> Vec<String> {
    let mut value = fig5_value();
    edit(&mut value);
    problems_of_text(&serde_json::to_string_pretty(&value).expect("serializes"))
}

/// The problems reported when importing `value` as a composer file.
pub fn composer_problems(value: &Value) -> Vec<String> {
    let text = serde_json::to_string_pretty(value).expect("serializes");
    composer_problems_of_text(&text)
}

/// The problems reported when importing composer `text`.
pub fn composer_problems_of_text(text: &str) -> Vec<String> {
    match evolution::import_composer(text, "composer.json") {
        Ok(g) => panic!("expected the import to fail, got {g:?}"),
        Err(ComposerError::Invalid { origin, problems }) => {
            assert_eq!(origin, "composer.json");
            assert!(!problems.is_empty());
            problems
        }
        Err(e) => panic!("expected an invalid composer file, got {e}"),
    }
}

/// Asserts that one problem contains every one of `parts`.
#[track_caller]
pub fn assert_reported(problems: &[String], parts: &[&str]) {
    assert!(
        problems
            .iter()
            .any(|p| parts.iter().all(|part| p.contains(part))),
        "no problem contains all of {parts:?}; problems were:\n  {}",
        problems.join("\n  ")
    );
}

/// The value at JSON pointer `pointer` of `value`, which must exist.
pub fn at<'a>(value: &'a mut Value, pointer: &str) -> &'a mut Value {
    value
        .pointer_mut(pointer)
        .unwrap_or_else(|| panic!("no {pointer} in the test value"))
}

/// Removes key `key` from the object at `pointer`.
pub fn remove(value: &mut Value, pointer: &str, key: &str) {
    at(value, pointer)
        .as_object_mut()
        .expect("an object")
        .remove(key)
        .expect("the key exists");
}

/// Index of the composer element named `name`.
pub fn element(value: &Value, name: &str) -> usize {
    value
        .as_array()
        .expect("an array")
        .iter()
        .position(|e| e["uniqueName"] == name)
        .unwrap_or_else(|| panic!("no element {name}"))
}
