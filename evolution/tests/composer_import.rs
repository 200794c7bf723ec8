//! Import of dnf-composer files: the authors' deployed architecture, our own fixture, and
//! malformed files, which must give clear errors and never panic.

mod common;

use common::*;
use controller::KernelSpec;
use evolution::{import_composer, import_composer_file, ComposerError, Genome, Role};
use serde_json::{json, Value};

/// Enabled couplings as comparable (source, target, kernel) triples, sorted.
fn links(g: &Genome) -> Vec<(u32, u32, String)> {
    let mut l: Vec<_> = g
        .enabled_couplings()
        .map(|c| (c.source, c.target, format!("{:?}", c.kernel)))
        .collect();
    l.sort();
    l
}

fn import_value(value: &Value) -> Genome {
    import_composer(&value.to_string(), "composer.json").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_authors_file_gives_the_deployed_genome() {
    let path = authors_composer_path();
    let imported = import_composer_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let deployed = Genome::load(fig5_path()).expect("loads");
    assert_eq!(imported.fields, deployed.fields);
    assert_eq!(links(&imported), links(&deployed));
    // The file names couplings with its own innovation numbers and has no disabled coupling.
    let mut innovations: Vec<u64> = imported.couplings.iter().map(|c| c.innovation).collect();
    innovations.sort();
    assert_eq!(innovations, [24, 34, 62, 63, 64]);
    assert!(imported.couplings.iter().all(|c| c.enabled));
    let meta = imported.meta().expect("meta");
    assert_eq!(meta["noise_amplitude"], json!(0.015));
    assert_eq!(meta["format"], json!("dnf-composer"));
    assert!(meta["imported_from"]
        .as_str()
        .is_some_and(|s| s.ends_with("composer-deployed.json")));
    assert!(meta.get("import_warnings").is_none(), "{meta:?}");
    assert_eq!(imported.validate(), Ok(()));
}

#[test]
fn our_fixture_imports_field_for_field() {
    let g = import_composer_file(minimal_composer_path()).unwrap_or_else(|e| panic!("{e}"));
    let ids: Vec<(u32, Role)> = g.fields.iter().map(|f| (f.id, f.role)).collect();
    assert_eq!(
        ids,
        [
            (1, Role::Input),
            (2, Role::Input),
            (3, Role::Input),
            (4, Role::Output),
            (6, Role::Hidden)
        ]
    );
    let nf1 = g.field(1).expect("field 1");
    assert_eq!((nf1.tau, nf1.h, nf1.beta), (12.5, -4.0, 10.0));
    assert_eq!(
        nf1.kernel,
        KernelSpec::MexicanHat {
            a_exc: 9.0,
            sigma_exc: 2.0,
            a_inh: 6.5,
            sigma_inh: 4.5,
            a_glob: -0.05
        }
    );
    assert_eq!(
        g.field(6).map(|f| f.kernel),
        Some(KernelSpec::Gaussian {
            a: 4.5,
            sigma: 2.25,
            a_glob: -0.15
        })
    );
    // Sorted by innovation, all enabled.
    let couplings: Vec<(u64, u32, u32, bool)> = g
        .couplings
        .iter()
        .map(|c| (c.innovation, c.source, c.target, c.enabled))
        .collect();
    assert_eq!(
        couplings,
        [
            (7, 1, 6, true),
            (8, 6, 4, true),
            (10, 2, 6, true),
            (12, 3, 4, true)
        ]
    );
    assert_eq!(
        g.coupling(7).map(|c| c.kernel),
        Some(KernelSpec::MexicanHat {
            a_exc: 12.0,
            sigma_exc: 1.5,
            a_inh: 8.0,
            sigma_inh: 5.0,
            a_glob: 0.0
        })
    );
    assert_eq!(
        g.coupling(12).map(|c| c.kernel),
        Some(KernelSpec::Gaussian {
            a: -6.0,
            sigma: 2.75,
            a_glob: 0.0
        })
    );
    assert_eq!(
        g.meta().map(|m| m["noise_amplitude"].clone()),
        Some(json!(0.02))
    );
    assert_eq!(g.validate(), Ok(()));
    // The imported genome survives the genome format.
    assert_eq!(
        Genome::from_json_str(&g.to_json_pretty(), "t").expect("reloads"),
        g
    );
    g.architecture().validate().expect("decodes");
}

#[test]
fn stimuli_are_ignored_with_a_warning() {
    let mut v = minimal_composer_value();
    let arr = v.as_array_mut().expect("array");
    arr.push(json!({"label": [2, "gauss stimulus"], "uniqueName": "gs 1", "amplitude": 6.0, "position": 10.0,
                    "width": 3.0, "circular": true, "normalized": false, "x_max": 60, "d_x": 1.0, "inputs": null}));
    let nf1 = element(&v, "nf 1");
    v[nf1]["inputs"]
        .as_array_mut()
        .expect("inputs")
        .push(json!(["gs 1", "output"]));
    let g = import_value(&v);
    let warnings = g.meta().expect("meta")["import_warnings"].clone();
    assert!(
        warnings
            .to_string()
            .contains("(`gs 1`): stimuli are not part of a genome"),
        "{warnings}"
    );
}

#[test]
fn uneven_noise_is_recorded_per_field_with_a_warning() {
    let mut v = minimal_composer_value();
    let nn3 = element(&v, "nn 3");
    v[nn3]["amplitude"] = json!(0.05);
    let g = import_value(&v);
    let meta = g.meta().expect("meta");
    assert_eq!(meta["noise_amplitudes"]["3"], json!(0.05));
    assert_eq!(meta["noise_amplitudes"]["1"], json!(0.02));
    assert!(meta.get("noise_amplitude").is_none());
    assert!(
        meta["import_warnings"]
            .to_string()
            .contains("noise amplitudes differ"),
        "{meta:?}"
    );
}

#[test]
fn unknown_keys_are_warnings() {
    let mut v = minimal_composer_value();
    let gk2 = element(&v, "gk 2");
    v[gk2]["cutOffFactor"] = json!(5);
    let g = import_value(&v);
    assert!(g.meta().expect("meta")["import_warnings"]
        .to_string()
        .contains("unknown key `cutOffFactor` ignored"));
}

#[test]
fn not_json_or_not_an_array() {
    assert_reported(
        &composer_problems_of_text("[{"),
        &["not JSON", "line 1 column"],
    );
    assert_reported(
        &composer_problems(&json!({"elements": []})),
        &["top level must be an array of elements"],
    );
    assert_reported(
        &composer_problems(&json!([42])),
        &["elements[0]: must be an object, got 42"],
    );
}

#[test]
fn unknown_element_kinds_are_rejected() {
    let mut v = minimal_composer_value();
    v.as_array_mut()
        .expect("array")
        .push(json!({"label": [5, "field coupling"], "uniqueName": "fc"}));
    assert_reported(
        &composer_problems(&v),
        &["(`fc`)", "element kind `field coupling` is not supported"],
    );
}

#[test]
fn kernel_names_that_cannot_be_read() {
    for (from, to) in [
        ("gk cg 6 - 4 8", "gk coupling 6 to 4"),
        ("gk 2", "mhk 2"),
        ("gk 3", "gk three"),
    ] {
        let text = std::fs::read_to_string(minimal_composer_path())
            .expect("fixture")
            .replace(from, to);
        assert_reported(
            &composer_problems_of_text(&text),
            &[&format!("cannot read the kernel name `{to}`")],
        );
    }
    let text = std::fs::read_to_string(minimal_composer_path())
        .expect("fixture")
        .replace("\"nf 6\"", "\"hidden 6\"");
    assert_reported(
        &composer_problems_of_text(&text),
        &["cannot read the field name `hidden 6`"],
    );
}

#[test]
fn a_field_without_self_kernel() {
    let mut v = minimal_composer_value();
    let nf2 = element(&v, "nf 2");
    v[nf2]["inputs"] = json!([["nn 2", "output"]]);
    let p = composer_problems(&v);
    assert_reported(
        &p,
        &["(`nf 2`)", "has no self-kernel (expected `gk 2` or `mhk 2`"],
    );
    assert_reported(&p, &["(`gk 2`)", "is not among the inputs of", "`nf 2`"]);
}

#[test]
fn couplings_to_missing_fields() {
    let text = std::fs::read_to_string(minimal_composer_path())
        .expect("fixture")
        .replace("gk cg 6 - 4 8", "gk cg 9 - 4 8");
    let p = composer_problems_of_text(&text);
    assert_reported(
        &p,
        &[
            "(`gk cg 9 - 4 8`)",
            "couples from field 9, but there is no neural field `nf 9`",
        ],
    );
}

#[test]
fn names_inputs_and_listing_fields_must_agree() {
    // The kernel reads nf 2 although its name says it couples from field 3.
    let mut v = minimal_composer_value();
    let k = element(&v, "gk cg 3 - 4 12");
    v[k]["inputs"] = json!([["nf 2", "output"]]);
    assert_reported(
        &composer_problems(&v),
        &[
            "(`gk cg 3 - 4 12`)",
            "must be exactly [[\"nf 3\", \"output\"]]",
        ],
    );
    // Field 6 lists a coupling whose name says it goes into field 4.
    let mut v = minimal_composer_value();
    let nf6 = element(&v, "nf 6");
    v[nf6]["inputs"]
        .as_array_mut()
        .expect("inputs")
        .push(json!(["gk cg 3 - 4 12", "output"]));
    let p = composer_problems(&v);
    assert_reported(
        &p,
        &[
            "(`nf 6`)",
            "lists `gk cg 3 - 4 12`, whose name says it couples into field 4",
        ],
    );
    // A coupling no field lists.
    let mut v = minimal_composer_value();
    let nf4 = element(&v, "nf 4");
    v[nf4]["inputs"] = json!([
        ["gk 4", "output"],
        ["nn 4", "output"],
        ["gk cg 6 - 4 8", "output"]
    ]);
    assert_reported(
        &composer_problems(&v),
        &[
            "(`gk cg 3 - 4 12`)",
            "is not among the inputs of",
            "its target",
        ],
    );
    // A field listing a name no element has.
    let mut v = minimal_composer_value();
    v[nf4]["inputs"]
        .as_array_mut()
        .expect("inputs")
        .push(json!(["gk cg 5 - 4 3", "output"]));
    assert_reported(
        &composer_problems(&v),
        &[
            "(`nf 4`)",
            "lists `gk cg 5 - 4 3`, but no element has that name",
        ],
    );
}

#[test]
fn kernels_must_be_circular_and_normalised() {
    let mut v = minimal_composer_value();
    let gk3 = element(&v, "gk 3");
    v[gk3]["circular"] = json!(false);
    let mhk = element(&v, "mhk cg 1 - 6 7");
    v[mhk]["normalized"] = json!(false);
    let p = composer_problems(&v);
    assert_reported(
        &p,
        &[
            "(`gk 3`)",
            "`circular` is false",
            "circular (periodic) kernels only",
        ],
    );
    assert_reported(
        &p,
        &[
            "(`mhk cg 1 - 6 7`)",
            "`normalized` is false",
            "normalised kernels only",
        ],
    );
}

#[test]
fn only_the_reference_grid_is_accepted() {
    let mut v = minimal_composer_value();
    let nf1 = element(&v, "nf 1");
    v[nf1]["x_max"] = json!(100);
    let gk4 = element(&v, "gk 4");
    v[gk4]["d_x"] = json!(0.5);
    let p = composer_problems(&v);
    assert_reported(&p, &["(`nf 1`)", "`x_max` is 100", "60 samples"]);
    assert_reported(&p, &["(`gk 4`)", "`d_x` is 0.5"]);
}

#[test]
fn sigmoid_shift_must_be_zero() {
    let mut v = minimal_composer_value();
    let nf3 = element(&v, "nf 3");
    v[nf3]["activationFunction"]["x_shift"] = json!(0.5);
    let nf4 = element(&v, "nf 4");
    v[nf4]["activationFunction"]["type"] = json!("heaviside");
    let p = composer_problems(&v);
    assert_reported(
        &p,
        &[
            "(`nf 3`)",
            "`activationFunction.x_shift` is 0.5",
            "must be 0",
        ],
    );
    assert_reported(
        &p,
        &["(`nf 4`)", "`activationFunction.type` is `heaviside`"],
    );
}

#[test]
fn the_result_must_be_a_valid_genome() {
    // Without field 4 and the couplings into it, the file is consistent but no genome.
    let mut v = minimal_composer_value();
    v.as_array_mut().expect("array").retain(|e| {
        !["nf 4", "gk 4", "nn 4", "gk cg 3 - 4 12", "gk cg 6 - 4 8"]
            .contains(&e["uniqueName"].as_str().unwrap_or(""))
    });
    assert_reported(
        &composer_problems(&v),
        &["imported genome: missing field 4 (output: robot action)"],
    );
}

#[test]
fn bad_numbers_and_types_are_named() {
    let text = std::fs::read_to_string(minimal_composer_path()).expect("fixture");
    let text = text.replacen("\"tau\": 10.0", "\"tau\": NaN", 1).replacen(
        "\"width\": 2.75",
        "\"width\": -1",
        1,
    );
    let p = composer_problems_of_text(&text);
    assert_reported(&p, &["(`nf 6`)", "`tau` is NaN; numbers must be finite"]);
    assert_reported(
        &p,
        &["(`gk cg 3 - 4 12`)", "`width` must be positive, got -1"],
    );
    let mut v = minimal_composer_value();
    let nn1 = element(&v, "nn 1");
    v[nn1]["amplitude"] = json!("loud");
    let mhk1 = format!("/{}", element(&v, "mhk 1"));
    remove(&mut v, &mhk1, "widthInh");
    let p = composer_problems(&v);
    assert_reported(&p, &["(`nn 1`)", "`amplitude` must be a number"]);
    assert_reported(&p, &["(`mhk 1`)", "missing key `widthInh`"]);
}

#[test]
fn duplicate_names_and_ids() {
    let mut v = minimal_composer_value();
    let gk2 = element(&v, "gk 2");
    let copy = v[gk2].clone();
    v.as_array_mut().expect("array").push(copy);
    assert_reported(
        &composer_problems(&v),
        &["(`gk 2`)", "duplicate uniqueName"],
    );
    let nf6 = element(&v, "nf 6");
    let mut twin = v[nf6].clone();
    twin["uniqueName"] = json!("nf 06");
    v.as_array_mut().expect("array").push(twin);
    assert_reported(
        &composer_problems(&v),
        &["(`nf 06`)", "a second neural field with id 6"],
    );
}

#[test]
fn io_errors_name_the_path() {
    let missing = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("no-such-composer.json");
    assert!(
        matches!(import_composer_file(&missing), Err(ComposerError::Io { path, .. }) if path == missing)
    );
}
