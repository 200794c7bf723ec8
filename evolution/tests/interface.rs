//! A genome's interface: the default one is left out of files, another one is written, read
//! back and enforced, and NEAT grows genomes of any interface with hidden ids above its ports.

use evolution::config::EvolutionConfig;
use evolution::genome::Interface;
use evolution::neat::population::{Fitness, Population};
use evolution::{Genome, Role};

fn sorting() -> Interface {
    Interface::new(&["small", "large", "hand"], &["to-left", "to-right"]).expect("interface")
}

/// A genome of `interface` with one coupling from the first input to every output.
fn genome_text(interface: Option<&Interface>) -> String {
    let ports = interface.cloned().unwrap_or_default();
    let kernel = r#"{"type": "gaussian", "a": 1.0, "sigma": 3.0, "a_glob": 0.0}"#;
    let fields: Vec<String> = ports
        .ports()
        .iter()
        .map(|p| {
            format!(
                r#"{{"id": {}, "role": "{}", "tau": 20.0, "h": -5.0, "beta": 10.0, "kernel": {kernel}}}"#,
                p.id, p.role
            )
        })
        .collect();
    let couplings: Vec<String> = ports
        .outputs()
        .enumerate()
        .map(|(i, p)| {
            format!(
                r#"{{"innovation": {}, "source": 1, "target": {}, "enabled": true, "kernel": {kernel}}}"#,
                i + 1,
                p.id
            )
        })
        .collect();
    let head = match interface {
        Some(i) => format!(
            r#""interface": {},"#,
            serde_json::to_string(i).expect("json")
        ),
        None => String::new(),
    };
    format!(
        r#"{{{head} "fields": [{}], "couplings": [{}]}}"#,
        fields.join(","),
        couplings.join(",")
    )
}

#[test]
fn the_default_interface_is_left_out_of_a_file() {
    let genome = Genome::from_json_str(&genome_text(None), "default").expect("genome");
    assert!(genome.interface.is_default());
    assert!(!genome.to_json_pretty().contains("interface"));
}

#[test]
fn another_interface_is_written_read_back_and_enforced() {
    let interface = sorting();
    let genome = Genome::from_json_str(&genome_text(Some(&interface)), "sorting").expect("genome");
    assert_eq!(genome.interface, interface);
    assert_eq!(genome.field(5).map(|f| f.role), Some(Role::Output));
    let text = genome.to_json_pretty();
    assert!(text.contains("\"to-right\""), "{text}");
    assert_eq!(
        Genome::from_json_str(&text, "again").expect("genome"),
        genome
    );
    // The same fields under the default interface: field 5 would be hidden, not an output.
    let mut wrong: serde_json::Value =
        serde_json::from_str(&genome_text(Some(&interface))).expect("json");
    wrong.as_object_mut().expect("object").remove("interface");
    let error = Genome::from_json_value(&wrong, "wrong").expect_err("refused");
    assert!(error.to_string().contains("id 5 is a hidden id"), "{error}");
    // Missing an output of the interface.
    let mut short: serde_json::Value =
        serde_json::from_str(&genome_text(Some(&interface))).expect("json");
    short["fields"].as_array_mut().expect("fields").pop();
    short["couplings"].as_array_mut().expect("couplings").pop();
    let error = Genome::from_json_value(&short, "short").expect_err("refused");
    assert!(
        error
            .to_string()
            .contains("missing field 5 (output: to-right)"),
        "{error}"
    );
    // A malformed interface is a problem of the file, not a panic.
    let mut bad: serde_json::Value =
        serde_json::from_str(&genome_text(Some(&interface))).expect("json");
    bad["interface"][1]["id"] = serde_json::json!(9);
    let error = Genome::from_json_value(&bad, "bad").expect_err("refused");
    assert!(error.to_string().contains("`interface`"), "{error}");
}

#[test]
fn neat_grows_genomes_of_any_interface_above_its_ports() {
    let interface = sorting();
    let mut config = EvolutionConfig::default();
    config.population.size = 30;
    // Structure is rewarded, so fields and couplings are added.
    let structure = |genome: &Genome, _seed: u64| {
        let size = (genome.enabled_count() + genome.hidden_count()) as f64;
        Fitness::new(vec![size / (1.0 + size)], size / (1.0 + size))
    };
    let mut population = Population::for_interface(&config, &interface, 5);
    let mut hidden = 0;
    for _ in 0..12 {
        population.evaluate(&structure);
        population.speciate(&config);
        population.reproduce(&config);
        for member in &population.members {
            let genome = &member.genome;
            assert_eq!(genome.interface, interface);
            genome.validate().expect("a valid genome");
            for field in genome.fields_with_role(Role::Hidden) {
                assert!(field.id >= 6, "hidden field {} among the ports", field.id);
                hidden += 1;
            }
            assert_eq!(genome.fields_with_role(Role::Output).count(), 2);
        }
    }
    assert!(hidden > 0, "no hidden field was ever added");
}
