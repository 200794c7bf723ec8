//! Bare NaN / Infinity (as Python's json writes them) and numbers beyond f64 are reported as
//! non-finite values of their key, not as an opaque parse error.

mod common;

use common::*;

/// The deployed genome's text with the first occurrence of `from` replaced by `to`.
fn fig5_with(from: &str, to: &str) -> String {
    let text = fig5_text();
    assert!(text.contains(from), "{from} not in the file");
    text.replacen(from, to, 1)
}

#[test]
fn bare_nan_is_reported_by_field_and_key() {
    let p = problems_of_text(&fig5_with("\"tau\": 17.221122369509317", "\"tau\": NaN"));
    assert_eq!(
        p,
        ["fields[0] (id 1): `tau` is NaN; numbers must be finite"]
    );
}

#[test]
fn bare_infinities_are_reported_in_kernels_and_couplings() {
    let text = fig5_with("\"a_exc\": 7.367000102996826", "\"a_exc\": Infinity").replacen(
        "\"a_glob\": -0.15000000149011612",
        "\"a_glob\": -Infinity",
        1,
    );
    let p = problems_of_text(&text);
    assert_reported(
        &p,
        &[
            "fields[0] (id 1)",
            "`kernel.a_exc` is Infinity; numbers must be finite",
        ],
    );
    assert_reported(
        &p,
        &[
            "couplings[0] (innovation 1)",
            "`kernel.a_glob` is -Infinity; numbers must be finite",
        ],
    );
    assert_eq!(p.len(), 2);
}

#[test]
fn numbers_too_large_for_f64_are_reported() {
    let p = problems_of_text(&fig5_with("\"h\": -6.168000221252441", "\"h\": -1e999"));
    assert_eq!(
        p,
        ["fields[0] (id 1): `h` is -1e999, too large for a 64-bit float; numbers must be finite"]
    );
}

#[test]
fn non_finite_ids_are_reported_too() {
    let p = problems_of_text(&fig5_with("\"innovation\": 40", "\"innovation\": NaN"));
    assert_reported(&p, &["couplings[2]:", "`innovation` is NaN"]);
    let p = problems_of_text(&fig5_with("\"role\": \"input\"", "\"role\": NaN"));
    assert_reported(
        &p,
        &["fields[0] (id 1)", "`role` must be a string, got NaN"],
    );
}

#[test]
fn non_finite_values_in_extra_keys_are_reported() {
    let text = fig5_with(
        "\"noise_amplitude\": 0.015",
        "\"noise_amplitude\": NaN, \"scores\": [1.0, Infinity]",
    );
    let p = problems_of_text(&text);
    assert_reported(&p, &["`meta.noise_amplitude` is NaN"]);
    assert_reported(&p, &["`meta.scores[1]` is Infinity"]);
}

#[test]
fn the_words_inside_strings_are_just_text() {
    let text = fig5_with("Deployed genome", "NaN Infinity -Infinity \\\" NaN");
    let g = evolution::Genome::from_json_str(&text, "t").expect("loads");
    let description = g
        .meta()
        .and_then(|m| m["description"].as_str())
        .expect("a description");
    assert!(description.starts_with("NaN Infinity -Infinity \" NaN"));
}

#[test]
fn parse_errors_after_a_bare_nan_point_at_the_original_column() {
    let line = "{\"fields\": [{\"tau\": NaN, oops}], \"couplings\": []}";
    let p = problems_of_text(line);
    let column = line.find("oops").expect("oops") + 1;
    assert_eq!(p.len(), 1);
    assert_reported(&p, &["not JSON", &format!("line 1 column {column}")]);
}
