//! Every rule of the genome format, each reported with the field or coupling and key at fault.

mod common;

use common::*;
use evolution::{Genome, Role};
use serde_json::json;

#[test]
fn not_json_reports_line_and_column() {
    let p = problems_of_text("{\n  \"fields\": [\n    {\"id\": 1,}\n  ]\n}");
    assert_eq!(p.len(), 1);
    assert_reported(&p, &["not JSON", "line 3 column"]);
    assert_reported(&problems_of_text(""), &["not JSON", "EOF"]);
}

#[test]
fn top_level_must_be_an_object() {
    assert_reported(
        &problems_of_text("[]"),
        &["top level must be an object", "got an array"],
    );
    assert_reported(
        &problems_of_text("42"),
        &["top level must be an object", "got 42"],
    );
}

#[test]
fn missing_top_level_keys() {
    let p = problems_of_text("{}");
    assert_reported(&p, &["missing key `fields`"]);
    assert_reported(&p, &["missing key `couplings`"]);
    assert_reported(
        &problems_after(|v| remove(v, "", "couplings")),
        &["missing key `couplings`"],
    );
}

#[test]
fn fields_and_couplings_must_be_arrays() {
    let p = problems_after(|v| {
        v["fields"] = json!({"id": 1});
        v["couplings"] = json!("none");
    });
    assert_reported(&p, &["`fields` must be an array, got an object"]);
    assert_reported(
        &p,
        &["`couplings` must be an array, got the string \"none\""],
    );
}

#[test]
fn missing_keys_name_the_field_coupling_and_key() {
    for key in ["role", "tau", "h", "beta", "kernel"] {
        let p = problems_after(|v| remove(v, "/fields/0", key));
        assert_reported(&p, &["fields[0] (id 1)", &format!("missing key `{key}`")]);
    }
    assert_reported(
        &problems_after(|v| remove(v, "/fields/2", "id")),
        &["fields[2]:", "missing key `id`"],
    );
    for key in ["source", "target", "enabled", "kernel"] {
        let p = problems_after(|v| remove(v, "/couplings/2", key));
        assert_reported(
            &p,
            &[
                "couplings[2] (innovation 40)",
                &format!("missing key `{key}`"),
            ],
        );
    }
    let p = problems_after(|v| remove(v, "/couplings/2", "innovation"));
    assert_reported(&p, &["couplings[2]:", "missing key `innovation`"]);
}

#[test]
fn missing_kernel_keys_name_the_kernel_key() {
    let p = problems_after(|v| remove(v, "/fields/3/kernel", "sigma"));
    assert_reported(&p, &["fields[3] (id 4)", "missing key `kernel.sigma`"]);
    let p = problems_after(|v| remove(v, "/fields/1/kernel", "sigma_inh"));
    assert_reported(&p, &["fields[1] (id 2)", "missing key `kernel.sigma_inh`"]);
    let p = problems_after(|v| remove(v, "/couplings/4/kernel", "a_glob"));
    assert_reported(
        &p,
        &[
            "couplings[4] (innovation 93)",
            "missing key `kernel.a_glob`",
        ],
    );
    let p = problems_after(|v| remove(v, "/couplings/0/kernel", "type"));
    assert_reported(
        &p,
        &["couplings[0] (innovation 1)", "missing key `kernel.type`"],
    );
}

#[test]
fn unknown_keys_are_reported_where_they_are() {
    let p = problems_after(|v| {
        at(v, "/fields/4")
            .as_object_mut()
            .expect("object")
            .insert("colour".into(), json!("red"));
        at(v, "/couplings/1")
            .as_object_mut()
            .expect("object")
            .insert("weight".into(), json!(1));
        at(v, "/couplings/3/kernel")
            .as_object_mut()
            .expect("object")
            .insert("sigma_exc".into(), json!(2.0));
        at(v, "/fields/0/kernel")
            .as_object_mut()
            .expect("object")
            .insert("a".into(), json!(2.0));
    });
    assert_reported(&p, &["fields[4] (id 5)", "unknown key `colour`"]);
    assert_reported(&p, &["couplings[1] (innovation 3)", "unknown key `weight`"]);
    assert_reported(
        &p,
        &[
            "couplings[3] (innovation 92)",
            "unknown key `kernel.sigma_exc`",
            "gaussian",
        ],
    );
    assert_reported(
        &p,
        &["fields[0] (id 1)", "unknown key `kernel.a`", "mexican_hat"],
    );
    assert_eq!(p.len(), 4, "{p:?}");
}

#[test]
fn wrong_types_are_reported_with_what_was_found() {
    let p = problems_after(|v| {
        v["fields"][0]["tau"] = json!("fast");
        v["fields"][1]["id"] = json!("two");
        v["fields"][2]["role"] = json!(3);
        v["fields"][3]["kernel"] = json!([1, 2]);
        v["fields"][4]["kernel"]["a"] = json!(null);
        v["couplings"][0]["enabled"] = json!("yes");
        v["couplings"][1]["source"] = json!(1.5);
        v["couplings"][2]["target"] = json!(-4);
        v["couplings"][3]["innovation"] = json!(1e30);
        v["couplings"][4]["kernel"]["type"] = json!(true);
    });
    assert_reported(
        &p,
        &[
            "fields[0] (id 1)",
            "`tau` must be a number, got the string \"fast\"",
        ],
    );
    assert_reported(
        &p,
        &[
            "fields[1]:",
            "`id` must be a non-negative integer, got the string \"two\"",
        ],
    );
    assert_reported(&p, &["fields[2] (id 3)", "`role` must be a string, got 3"]);
    assert_reported(
        &p,
        &[
            "fields[3] (id 4)",
            "`kernel` must be an object, got an array",
        ],
    );
    assert_reported(
        &p,
        &["fields[4] (id 5)", "`kernel.a` must be a number, got null"],
    );
    assert_reported(
        &p,
        &[
            "couplings[0] (innovation 1)",
            "`enabled` must be true or false",
        ],
    );
    assert_reported(
        &p,
        &[
            "couplings[1] (innovation 3)",
            "`source` must be a non-negative integer, got 1.5",
        ],
    );
    assert_reported(
        &p,
        &[
            "couplings[2] (innovation 40)",
            "`target` must be a non-negative integer, got -4",
        ],
    );
    assert_reported(&p, &["couplings[3]:", "`innovation`", "too large"]);
    assert_reported(
        &p,
        &[
            "couplings[4] (innovation 93)",
            "`kernel.type` must be a string, got true",
        ],
    );
}

#[test]
fn fields_and_couplings_must_be_objects() {
    let p = problems_after(|v| {
        v["fields"][4] = json!(5);
        v["couplings"][0] = json!(null);
    });
    assert_reported(&p, &["fields[4]: must be an object, got 5"]);
    assert_reported(&p, &["couplings[0]: must be an object, got null"]);
}

#[test]
fn ids_beyond_their_integer_type_are_reported() {
    let p = problems_after(|v| v["fields"][4]["id"] = json!(4_294_967_296u64));
    assert_reported(
        &p,
        &[
            "fields[4]:",
            "`id` = 4294967296 is too large (at most 4294967295)",
        ],
    );
    // Integral floats are read as integers.
    let g = Genome::from_json_str(&fig5_text().replace("\"id\": 5,", "\"id\": 5.0,"), "t")
        .expect("loads");
    assert_eq!(g.fields[4].id, 5);
}

#[test]
fn unknown_role_and_kernel_type() {
    let p = problems_after(|v| {
        v["fields"][4]["role"] = json!("sensor");
        v["couplings"][1]["kernel"]["type"] = json!("lorentz");
    });
    assert_reported(&p, &["fields[4] (id 5)", "unknown role `sensor`"]);
    assert_reported(
        &p,
        &[
            "couplings[1] (innovation 3)",
            "unknown kernel type `lorentz`",
            "`kernel.type`",
        ],
    );
}

#[test]
fn non_positive_time_scales_steepness_and_widths() {
    let p = problems_after(|v| {
        v["fields"][0]["tau"] = json!(0.0);
        v["fields"][1]["beta"] = json!(-5.0);
        v["fields"][0]["kernel"]["sigma_exc"] = json!(-1.0);
        v["fields"][1]["kernel"]["sigma_inh"] = json!(0);
        v["fields"][2]["kernel"]["sigma"] = json!(-2.3);
        v["couplings"][5]["kernel"]["sigma"] = json!(0.0);
    });
    assert_reported(&p, &["fields[0] (id 1)", "`tau` must be positive, got 0"]);
    assert_reported(&p, &["fields[1] (id 2)", "`beta` must be positive, got -5"]);
    assert_reported(
        &p,
        &[
            "fields[0] (id 1)",
            "`kernel.sigma_exc` must be positive, got -1",
        ],
    );
    assert_reported(
        &p,
        &[
            "fields[1] (id 2)",
            "`kernel.sigma_inh` must be positive, got 0",
        ],
    );
    assert_reported(
        &p,
        &[
            "fields[2] (id 3)",
            "`kernel.sigma` must be positive, got -2.3",
        ],
    );
    assert_reported(
        &p,
        &[
            "couplings[5] (innovation 99)",
            "`kernel.sigma` must be positive, got 0",
        ],
    );
    assert_eq!(p.len(), 6, "{p:?}");
}

#[test]
fn negative_resting_levels_and_amplitudes_are_fine() {
    let mut v = fig5_value();
    v["fields"][0]["h"] = json!(-100.0);
    v["couplings"][0]["kernel"]["a"] = json!(-3.0);
    v["couplings"][0]["kernel"]["a_glob"] = json!(0.5);
    Genome::from_json_str(&v.to_string(), "t").expect("loads");
}

#[test]
fn duplicate_field_ids() {
    let p = problems_after(|v| v["fields"][4]["id"] = json!(2));
    assert_reported(&p, &["fields[4] (id 2)", "duplicate id 2", "fields[1]"]);
}

#[test]
fn duplicate_innovations() {
    let p = problems_after(|v| v["couplings"][5]["innovation"] = json!(40));
    assert_reported(
        &p,
        &[
            "couplings[5] (innovation 40)",
            "duplicate innovation 40",
            "couplings[2]",
        ],
    );
}

#[test]
fn duplicate_source_target_pairs_even_when_disabled() {
    // couplings[1] is the disabled 2 -> 4; a second 1 -> 4 duplicates couplings[0].
    let p = problems_after(|v| v["couplings"][1]["source"] = json!(1));
    assert_reported(
        &p,
        &[
            "couplings[1] (innovation 3)",
            "duplicate coupling 1 -> 4",
            "couplings[0]",
        ],
    );
}

#[test]
fn couplings_to_or_from_missing_fields() {
    let p = problems_after(|v| {
        v["couplings"][0]["source"] = json!(9);
        v["couplings"][3]["target"] = json!(12);
    });
    assert_reported(
        &p,
        &[
            "couplings[0] (innovation 1)",
            "`source` 9 is not a field of this genome",
        ],
    );
    assert_reported(
        &p,
        &[
            "couplings[3] (innovation 92)",
            "`target` 12 is not a field of this genome",
        ],
    );
}

#[test]
fn the_output_cannot_be_a_source() {
    let p = problems_after(|v| {
        v["couplings"][4]["source"] = json!(4);
        v["couplings"][4]["target"] = json!(5);
    });
    assert_reported(
        &p,
        &[
            "couplings[4] (innovation 93)",
            "`source` 4 is the output field",
        ],
    );
}

#[test]
fn inputs_cannot_be_targets() {
    let p = problems_after(|v| v["couplings"][3]["target"] = json!(1));
    assert_reported(
        &p,
        &[
            "couplings[3] (innovation 92)",
            "`target` 1 is an input field",
        ],
    );
}

#[test]
fn a_field_cannot_couple_to_itself() {
    let p = problems_after(|v| v["couplings"][5]["target"] = json!(3));
    assert_reported(
        &p,
        &["couplings[5] (innovation 99)", "couples field 3 to itself"],
    );
    let p = problems_after(|v| {
        v["couplings"][4]["source"] = json!(5);
        v["couplings"][4]["target"] = json!(5);
    });
    assert_reported(
        &p,
        &["couplings[4] (innovation 93)", "couples field 5 to itself"],
    );
}

#[test]
fn ids_one_to_three_must_be_inputs() {
    let p = problems_after(|v| v["fields"][1]["role"] = json!("hidden"));
    assert_reported(
        &p,
        &[
            "fields[1] (id 2)",
            "`role` must be `input` for id 2",
            "got `hidden`",
        ],
    );
    let p = problems_after(|v| v["fields"][2]["role"] = json!("output"));
    assert_reported(&p, &["fields[2] (id 3)", "`role` must be `input` for id 3"]);
}

#[test]
fn id_four_must_be_the_output() {
    let p = problems_after(|v| v["fields"][3]["role"] = json!("hidden"));
    assert_reported(
        &p,
        &[
            "fields[3] (id 4)",
            "`role` must be `output` for id 4",
            "got `hidden`",
        ],
    );
}

#[test]
fn hidden_ids_start_at_five() {
    let p = problems_after(|v| v["fields"][4]["id"] = json!(0));
    assert_reported(
        &p,
        &[
            "fields[4] (id 0)",
            "`id` 0 is not allowed",
            "hidden fields start at 5",
        ],
    );
    // A hidden field with id 3 collides with an input id and is told so.
    let p = problems_after(|v| {
        v["fields"][2]["role"] = json!("hidden");
    });
    assert_reported(&p, &["fields[2] (id 3)", "hidden ids start at 5"]);
    let p = problems_after(|v| v["fields"][4]["role"] = json!("input"));
    assert_reported(
        &p,
        &[
            "fields[4] (id 5)",
            "`role` is `input`, but id 5 is a hidden id",
        ],
    );
}

#[test]
fn missing_inputs_or_output() {
    let p = problems_after(|v| {
        let fields = at(v, "/fields").as_array_mut().expect("array");
        fields.retain(|f| f["id"] != 2 && f["id"] != 4);
        let couplings = at(v, "/couplings").as_array_mut().expect("array");
        couplings.retain(|c| c["target"] != 4 && c["source"] != 2);
    });
    assert_reported(&p, &["missing field 2 (input: large objects)"]);
    assert_reported(&p, &["missing field 4 (output: robot action)"]);
    assert_eq!(p.len(), 2, "{p:?}");
    let p = problems_of_text(r#"{"fields": [], "couplings": []}"#);
    for id in 1..=4 {
        assert_reported(&p, &[&format!("missing field {id} (")]);
    }
}

#[test]
fn every_problem_of_a_file_is_reported() {
    let p = problems_after(|v| {
        v["fields"][0]["tau"] = json!(-1.0);
        remove(v, "/fields/1", "h");
        v["fields"][2]["kernel"]["type"] = json!("square");
        v["fields"][2]["role"] = json!("hidden");
        v["couplings"][3]["source"] = json!(4);
        v["couplings"][2]["innovation"] = json!(1);
        v["couplings"][5]["target"] = json!(8);
    });
    assert_reported(&p, &["fields[0] (id 1)", "`tau` must be positive"]);
    assert_reported(&p, &["fields[1] (id 2)", "missing key `h`"]);
    assert_reported(&p, &["fields[2] (id 3)", "unknown kernel type `square`"]);
    assert_reported(&p, &["fields[2] (id 3)", "`role` must be `input`"]);
    assert_reported(
        &p,
        &[
            "couplings[3] (innovation 92)",
            "`source` 4 is the output field",
        ],
    );
    assert_reported(
        &p,
        &["couplings[2] (innovation 1)", "duplicate innovation 1"],
    );
    assert_reported(
        &p,
        &["couplings[5] (innovation 99)", "`target` 8 is not a field"],
    );
    assert_eq!(p.len(), 7, "{p:?}");
}

#[test]
fn the_error_lists_every_problem_on_its_own_line() {
    let mut v = fig5_value();
    v["fields"][0]["tau"] = json!(-1.0);
    v["fields"][1]["beta"] = json!(0.0);
    let err = Genome::from_json_str(&v.to_string(), "genome.json").expect_err("invalid");
    let text = err.to_string();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "genome.json: invalid genome (2 problems):");
    assert!(
        lines[1].starts_with("  - fields[0] (id 1): `tau`"),
        "{text}"
    );
    assert!(
        lines[2].starts_with("  - fields[1] (id 2): `beta`"),
        "{text}"
    );
    assert_eq!(lines.len(), 3);
}

#[test]
fn in_memory_validation_checks_numbers_and_topology() {
    let good = Genome::load(fig5_path()).expect("loads");
    let check = |edit: &dyn Fn(&mut Genome), parts: &[&str]| {
        let mut g = good.clone();
        edit(&mut g);
        let problems = g.validate().expect_err("invalid");
        assert_reported(&problems, parts);
    };
    check(
        &|g| g.fields[0].tau = f64::NAN,
        &["fields[0] (id 1)", "`tau` is NaN; numbers must be finite"],
    );
    check(
        &|g| g.fields[1].h = f64::INFINITY,
        &["fields[1] (id 2)", "`h` is inf"],
    );
    check(
        &|g| g.fields[2].beta = 0.0,
        &["fields[2] (id 3)", "`beta` must be positive"],
    );
    check(
        &|g| {
            g.couplings[0].kernel = controller::KernelSpec::Gaussian {
                a: 1.0,
                sigma: -1.0,
                a_glob: 0.0,
            }
        },
        &[
            "couplings[0] (innovation 1)",
            "`kernel.sigma` must be positive",
        ],
    );
    check(
        &|g| g.fields[4].role = Role::Input,
        &["fields[4] (id 5)", "`role` is `input`"],
    );
    check(
        &|g| g.couplings[2].target = 2,
        &["couplings[2] (innovation 40)", "`target` 2 is an input"],
    );
    check(
        &|g| g.couplings[2].innovation = 99,
        &["couplings[5] (innovation 99)", "duplicate innovation 99"],
    );
    check(
        &|g| g.fields.truncate(4),
        &["couplings[3] (innovation 92)", "`target` 5 is not a field"],
    );
    check(
        &|g| {
            g.extra.insert("fields".into(), json!([]));
        },
        &["`extra` holds a key `fields`"],
    );
}

#[test]
fn in_memory_and_file_validation_agree() {
    let good = Genome::load(fig5_path()).expect("loads");
    type Edit = Box<dyn Fn(&mut Genome)>;
    let edits: Vec<Edit> = vec![
        Box::new(|g| g.fields[0].tau = -3.0),
        Box::new(|g| g.fields[3].role = Role::Hidden),
        Box::new(|g| g.fields[4].id = 1),
        Box::new(|g| g.couplings[1].source = 1),
        Box::new(|g| g.couplings[4].source = 4),
        Box::new(|g| g.couplings[5].source = 5),
        Box::new(|g| {
            g.fields.remove(0);
        }),
    ];
    for edit in edits {
        let mut g = good.clone();
        edit(&mut g);
        let mut in_memory = g.validate().expect_err("invalid");
        let mut from_file = problems_of_text(&g.to_json_pretty());
        in_memory.sort();
        from_file.sort();
        assert_eq!(in_memory, from_file);
    }
}
