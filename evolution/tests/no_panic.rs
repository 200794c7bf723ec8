//! Whatever the input, the loader and the importer answer with a genome or with problems,
//! never with a panic; and whatever they accept is a valid, decodable genome.

mod common;

use common::*;
use evolution::{import_composer, Genome};
use proptest::prelude::*;
use serde_json::{Map, Value};

/// Keys and strings the two formats use, so that random values often look almost right.
const WORDS: [&str; 36] = [
    "fields",
    "couplings",
    "id",
    "role",
    "tau",
    "h",
    "beta",
    "kernel",
    "type",
    "a",
    "sigma",
    "a_glob",
    "a_exc",
    "sigma_exc",
    "a_inh",
    "sigma_inh",
    "innovation",
    "source",
    "target",
    "enabled",
    "gaussian",
    "mexican_hat",
    "input",
    "output",
    "hidden",
    "label",
    "uniqueName",
    "inputs",
    "nf 1",
    "gk 1",
    "mhk 1",
    "gk cg 1 - 4 2",
    "neural field",
    "gauss kernel",
    "normal noise",
    "output",
];

fn word() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => proptest::sample::select(&WORDS[..]).prop_map(str::to_string),
        1 => "[a-z ]{0,6}",
    ]
}

fn json_value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<i64>().prop_map(Value::from),
        (0u64..10).prop_map(Value::from),
        any::<f64>().prop_map(Value::from),
        word().prop_map(Value::String),
    ];
    leaf.prop_recursive(4, 48, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec((word(), inner), 0..6)
                .prop_map(|kv| Value::Object(kv.into_iter().collect::<Map<_, _>>())),
        ]
    })
}

/// Every JSON pointer inside `value`.
fn pointers(value: &Value, here: String, out: &mut Vec<String>) {
    match value {
        Value::Array(items) => items
            .iter()
            .enumerate()
            .for_each(|(i, v)| pointers(v, format!("{here}/{i}"), out)),
        Value::Object(map) => map
            .iter()
            .for_each(|(k, v)| pointers(v, format!("{here}/{k}"), out)),
        _ => {}
    }
    out.push(here);
}

/// If the loader accepts something, it must be a genome that validates and decodes.
fn check_genome_text(text: &str) {
    if let Ok(g) = Genome::from_json_str(text, "fuzz") {
        assert_eq!(g.validate(), Ok(()));
        g.architecture()
            .validate()
            .expect("an accepted genome decodes to a valid architecture");
    }
}

fn check_composer_text(text: &str) {
    if let Ok(g) = import_composer(text, "fuzz") {
        assert_eq!(g.validate(), Ok(()));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..256)) {
        let text = String::from_utf8_lossy(&bytes);
        check_genome_text(&text);
        check_composer_text(&text);
    }

    #[test]
    fn arbitrary_json_never_panics(value in json_value()) {
        let text = value.to_string();
        check_genome_text(&text);
        check_composer_text(&text);
        check_composer_text(&Value::Array(vec![value]).to_string());
    }

    #[test]
    fn edits_of_the_deployed_genome_never_panic(pick in any::<prop::sample::Index>(), replacement in json_value(), delete in any::<bool>()) {
        let mut value = fig5_value();
        let mut all = Vec::new();
        pointers(&value, String::new(), &mut all);
        let pointer = pick.get(&all).clone();
        if delete && !pointer.is_empty() {
            let (parent, key) = pointer.rsplit_once('/').expect("a parent");
            match value.pointer_mut(parent) {
                Some(Value::Object(map)) => { map.remove(key); }
                Some(Value::Array(items)) => { if let Ok(i) = key.parse::<usize>() { if i < items.len() { items.remove(i); } } }
                _ => {}
            }
        } else if let Some(slot) = value.pointer_mut(&pointer) {
            *slot = replacement;
        }
        check_genome_text(&value.to_string());
    }

    #[test]
    fn edits_of_our_composer_fixture_never_panic(pick in any::<prop::sample::Index>(), replacement in json_value()) {
        let mut value = minimal_composer_value();
        let mut all = Vec::new();
        pointers(&value, String::new(), &mut all);
        let pointer = pick.get(&all).clone();
        if let Some(slot) = value.pointer_mut(&pointer) {
            *slot = replacement;
        }
        check_composer_text(&value.to_string());
    }

    #[test]
    fn spliced_text_never_panics(at in any::<prop::sample::Index>(), junk in prop_oneof![
        Just("NaN".to_string()), Just("-Infinity".to_string()), Just("1e999".to_string()), Just("\"".to_string()),
        Just("\\".to_string()), Just("-".to_string()), "[ -~]{0,8}".prop_map(|s| s),
    ]) {
        let text = fig5_text();
        let boundaries: Vec<usize> = (0..=text.len()).filter(|&i| text.is_char_boundary(i)).collect();
        let cut = *at.get(&boundaries);
        let spliced = format!("{}{junk}{}", &text[..cut], &text[cut..]);
        check_genome_text(&spliced);
    }
}
