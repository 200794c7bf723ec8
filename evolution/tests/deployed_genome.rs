//! The deployed genome of the paper loads, decodes as the reference phenotype, and round-trips.

mod common;

use common::*;
use controller::{ArchitectureSpec, KernelSpec};
use evolution::{CouplingGene, FieldGene, Genome, GenomeError, Role};
use serde_json::json;

#[test]
fn deployed_genome_matches_the_tables() {
    let g = Genome::load(fig5_path()).expect("the deployed genome loads");
    assert_eq!(
        g.fields.iter().map(|f| f.id).collect::<Vec<_>>(),
        [1, 2, 3, 4, 5]
    );
    assert_eq!(
        g.couplings.iter().map(|c| c.innovation).collect::<Vec<_>>(),
        [1, 3, 40, 92, 93, 99]
    );
    assert_eq!(g.hidden_count(), 1);
    assert_eq!(g.enabled_count(), 5);
    assert!(g.fields.iter().all(|f| f.beta == 5.0));
    let disabled = g.coupling(3).expect("innovation 3");
    assert_eq!(
        (disabled.source, disabled.target, disabled.enabled),
        (2, 4, false)
    );
    assert_eq!(
        disabled.kernel,
        KernelSpec::Gaussian {
            a: 7.14,
            sigma: 1.59,
            a_glob: 0.0
        }
    );
    let nf1 = g.field(1).expect("field 1");
    assert_eq!(nf1.role, Role::Input);
    assert_eq!(nf1.tau, 17.221122369509317);
    assert_eq!(
        nf1.kernel,
        KernelSpec::MexicanHat {
            a_exc: 7.367000102996826,
            sigma_exc: 1.3849999904632568,
            a_inh: 5.5,
            sigma_inh: 5.1020002365112305,
            a_glob: -0.025454558432102203,
        }
    );
    assert_eq!(g.field(4).map(|f| f.role), Some(Role::Output));
    assert_eq!(g.coupling_between(5, 4).map(|c| c.innovation), Some(93));
    assert_eq!(
        g.coupling(40).map(|c| c.kernel.amplitude()),
        Some(-5.300000190734863)
    );
    assert_eq!(
        g.meta().and_then(|m| m["description"].as_str()),
        Some("Deployed genome of the paper, Figure 5")
    );
    assert_eq!(g.next_hidden_id(), 6);
    assert_eq!(g.max_innovation(), Some(99));
    assert_eq!(g.validate(), Ok(()));
}

/// The tables of docs/method.md, "Deployed genome", as printed there (Rust parses float literals
/// exactly).
// The literals are copied digit for digit from those tables, not shortened.
#[allow(clippy::excessive_precision)]
fn tables() -> (Vec<FieldGene>, Vec<CouplingGene>) {
    let mh = |a_exc, sigma_exc, a_inh, sigma_inh, a_glob| KernelSpec::MexicanHat {
        a_exc,
        sigma_exc,
        a_inh,
        sigma_inh,
        a_glob,
    };
    let gauss = |a, sigma, a_glob| KernelSpec::Gaussian { a, sigma, a_glob };
    let field = |id, role, h, tau, kernel| FieldGene {
        id,
        role,
        tau,
        h,
        beta: 5.0,
        kernel,
    };
    let coupling = |innovation, source, target, enabled, kernel| CouplingGene {
        innovation,
        source,
        target,
        enabled,
        kernel,
    };
    #[rustfmt::skip]
    let fields = vec![
        field(1, Role::Input, -6.168000221252441, 17.221122369509317,
              mh(7.367000102996826, 1.3849999904632568, 5.5, 5.1020002365112305, -0.025454558432102203)),
        field(2, Role::Input, -2.698174664695392, 23.316667525757733,
              mh(11.45199966430664, 2.678999900817871, 15.604471206665039, 4.584511756896973, -0.04100000113248825)),
        field(3, Role::Input, -2.4830000400543213, 37.13809906128569, gauss(4.333866596221924, 2.325000047683716, -0.2096288800239563)),
        field(4, Role::Output, -6.171999931335449, 20.245204101521633, gauss(9.666000366210938, 2.8340001106262207, -0.4309999942779541)),
        field(5, Role::Hidden, -6.297999858856201, 8.316667525757733, gauss(4.330999851226807, 2.799999952316284, -0.19740784168243408)),
    ];
    #[rustfmt::skip]
    let couplings = vec![
        coupling(1, 1, 4, true, gauss(10.8916015625, 2.1589999198913574, -0.15000000149011612)),
        coupling(3, 2, 4, false, gauss(7.14, 1.59, 0.0)),
        coupling(40, 3, 4, true, gauss(-5.300000190734863, 2.4100000858306885, 0.0)),
        coupling(92, 2, 5, true, gauss(4.750999927520752, 1.75, 0.0)),
        coupling(93, 5, 4, true, gauss(25.340999603271484, 1.899999976158142, -0.10000000149011612)),
        coupling(99, 3, 5, true, gauss(3.3610000610351563, 2.427999973297119, 0.0)),
    ];
    (fields, couplings)
}

#[test]
fn every_value_is_the_tables_bit_for_bit() {
    let g = Genome::load(fig5_path()).expect("loads");
    let (fields, couplings) = tables();
    assert_eq!(g.fields, fields);
    assert_eq!(g.couplings, couplings);
}

#[test]
fn saving_changes_no_value() {
    let g = Genome::load(fig5_path()).expect("loads");
    let again = Genome::from_json_str(&g.to_json_pretty(), "resaved").expect("reloads");
    assert_eq!(again, g);
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(&g.to_json_pretty()).expect("JSON"),
        fig5_value()
    );
}

#[test]
fn save_then_load_gives_an_equal_genome_with_extra_keys() {
    let mut g = Genome::load(fig5_path()).expect("loads");
    g.extra.insert("fitness".into(), json!([0.93, 0.91, 1.0]));
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("round-trip");
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("fig5.json");
    g.save(&path).expect("saves");
    let back = Genome::load(&path).expect("loads back");
    assert_eq!(back, g);
    assert_eq!(back.extra.keys().collect::<Vec<_>>(), ["meta", "fitness"]);
    // Saving leaves no temporary file behind.
    let names: Vec<_> = std::fs::read_dir(&dir)
        .expect("lists")
        .map(|e| e.expect("entry").file_name())
        .collect();
    assert_eq!(names, [std::ffi::OsString::from("fig5.json")]);
}

#[test]
fn extra_keys_in_any_order_survive_a_text_round_trip() {
    let mut v = fig5_value();
    let obj = v.as_object_mut().expect("object");
    obj.insert("zeta".into(), json!({"nested": [1, 2.5, null, "x"]}));
    obj.insert("alpha".into(), json!(true));
    let g = Genome::from_json_str(&v.to_string(), "test").expect("loads");
    let again = Genome::from_json_str(&g.to_json_pretty(), "test").expect("reloads");
    assert_eq!(again, g);
    assert_eq!(
        again.extra.keys().collect::<Vec<_>>(),
        ["meta", "zeta", "alpha"]
    );
}

#[test]
fn saving_an_invalid_genome_writes_nothing() {
    let mut g = Genome::load(fig5_path()).expect("loads");
    g.fields[0].tau = f64::NAN;
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("never-written.json");
    let err = g.save(&path).expect_err("refuses");
    assert!(
        err.problems()
            .iter()
            .any(|p| p.contains("fields[0] (id 1): `tau` is NaN")),
        "{err}"
    );
    assert!(!path.exists());
}

#[test]
fn io_errors_name_the_path() {
    let missing = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("no-such-dir/genome.json");
    match Genome::load(&missing) {
        Err(GenomeError::Io { path, .. }) => assert_eq!(path, missing),
        other => panic!("expected an I/O error, got {other:?}"),
    }
    let g = Genome::load(fig5_path()).expect("loads");
    let err = g.save(&missing).expect_err("no such folder");
    assert!(matches!(err, GenomeError::Io { .. }), "{err}");
    assert!(err.to_string().contains("no-such-dir"), "{err}");
}

#[test]
fn non_utf8_files_are_reported_not_panicked_on() {
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("latin1.json");
    std::fs::write(&path, b"{\"fields\": \"\xe9\"}").expect("writes");
    let err = Genome::load(&path).expect_err("rejects");
    assert_reported(err.problems(), &["not UTF-8", "offset 12"]);
}

#[test]
fn decoding_gives_the_reference_phenotype() {
    let g = Genome::load(fig5_path()).expect("loads");
    let arch: ArchitectureSpec = g.architecture();
    arch.validate().expect("a valid architecture");
    assert_eq!(
        arch.fields.iter().map(|f| f.id).collect::<Vec<_>>(),
        [1, 2, 3, 4, 5]
    );
    for (spec, gene) in arch.fields.iter().zip(&g.fields) {
        assert_eq!(
            (spec.tau, spec.h, spec.beta, spec.kernel),
            (gene.tau, gene.h, gene.beta, gene.kernel)
        );
    }
    // Enabled couplings only, in genome order, ids turned into indices (field id k is index k - 1).
    let links: Vec<_> = arch
        .couplings
        .iter()
        .map(|c| (c.source, c.target))
        .collect();
    assert_eq!(links, [(0, 3), (2, 3), (1, 4), (4, 3), (2, 4)]);
    assert_eq!(arch.couplings[1].kernel, g.coupling(40).expect("40").kernel);
    assert_eq!(g.checked_architecture().expect("valid"), arch);
}

#[test]
fn decoding_maps_ids_to_indices_whatever_the_order() {
    let mut g = Genome::load(fig5_path()).expect("loads");
    g.fields.reverse();
    let arch = g.architecture();
    assert_eq!(
        arch.fields.iter().map(|f| f.id).collect::<Vec<_>>(),
        [5, 4, 3, 2, 1]
    );
    for (c, gene) in arch.couplings.iter().zip(g.enabled_couplings()) {
        assert_eq!(arch.fields[c.source].id, gene.source);
        assert_eq!(arch.fields[c.target].id, gene.target);
    }
}

#[test]
fn decoding_an_unvalidated_genome_skips_dangling_couplings() {
    let mut g = Genome::load(fig5_path()).expect("loads");
    g.couplings[0].target = 77;
    assert_eq!(g.architecture().couplings.len(), 4);
    let err = g.checked_architecture().expect_err("invalid");
    assert_reported(
        err.problems(),
        &["couplings[0] (innovation 1)", "`target` 77 is not a field"],
    );
}

#[test]
fn serde_goes_through_the_same_validation() {
    let g: Genome = serde_json::from_str(&fig5_text()).expect("deserializes");
    assert_eq!(g, Genome::load(fig5_path()).expect("loads"));
    assert_eq!(serde_json::to_value(&g).expect("serializes"), fig5_value());
    let mut bad = fig5_value();
    bad["fields"][0]["tau"] = json!(-1.0);
    let err = serde_json::from_value::<Genome>(bad).expect_err("rejects");
    assert!(
        err.to_string()
            .contains("fields[0] (id 1): `tau` must be positive"),
        "{err}"
    );
}
