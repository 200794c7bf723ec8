//! The evolution configuration: defaults are the paper's file, unknown keys and out-of-range
//! values are rejected with messages naming the key.

use evolution::config::{
    DisabledGenes, EvolutionConfig, Preset, Range, StopRule, CODE_SURVIVAL_FRACTION, PAPER_TOML,
};
use evolution::ConfigError;

fn parse_error(text: &str) -> String {
    match EvolutionConfig::from_toml(text, "test.toml") {
        Ok(_) => panic!("expected the configuration to be rejected:\n{text}"),
        Err(e) => {
            let message = e.to_string();
            assert!(message.starts_with("test.toml: "), "{message}");
            message
        }
    }
}

fn problems(text: &str) -> Vec<String> {
    match EvolutionConfig::from_toml(text, "test.toml") {
        Err(ConfigError::Invalid { origin, problems }) => {
            assert_eq!(origin, "test.toml");
            problems
        }
        Err(e) => panic!("expected out-of-range values, got {e}"),
        Ok(_) => panic!("expected the configuration to be rejected:\n{text}"),
    }
}

#[test]
fn paper_toml_is_exactly_the_default() {
    let parsed = EvolutionConfig::from_toml(PAPER_TOML, "paper.toml").unwrap();
    assert_eq!(parsed, EvolutionConfig::default());
}

#[test]
fn paper_toml_on_disk_loads() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("paper.toml");
    assert_eq!(
        EvolutionConfig::load(&path).unwrap(),
        EvolutionConfig::default()
    );
}

#[test]
fn the_presets_on_disk_are_the_compiled_ones() {
    for preset in Preset::ALL {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(preset.file_name());
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, preset.text(), "{}", path.display());
        // Every key of a preset is one the configuration knows.
        EvolutionConfig::from_toml(preset.text(), preset.file_name()).unwrap();
    }
    assert_eq!(
        EvolutionConfig::preset(Preset::Paper),
        EvolutionConfig::default()
    );
}

#[test]
fn the_authors_code_preset_switches_on_every_documented_difference_and_nothing_else() {
    let paper = EvolutionConfig::default();
    let code = EvolutionConfig::preset(Preset::AuthorsCode);
    code.validate().unwrap();
    assert_eq!(Preset::by_name("authors-code"), Some(Preset::AuthorsCode));
    assert_eq!(code.protocol.as_deref(), Some("reference-code"));
    assert_eq!(code.stop.rule, StopRule::Total);
    assert_eq!(code.new_genome.beta, 5.0);
    assert_eq!(code.crossover.equal_fitness_non_matching, 0.5);
    let q = &code.quirks;
    assert!(
        q.signed_amplitude_clamp
            && q.add_field_copies_source
            && q.distance_counts_couplings_only
            && q.redraw_representatives
            && q.survival_fraction_bug,
        "{q:?}"
    );
    assert_eq!(code.survival_fraction(), CODE_SURVIVAL_FRACTION);
    // Undo exactly those keys and the paper's configuration is left.
    let mut undone = code.clone();
    undone.protocol = None;
    undone.stop.rule = paper.stop.rule;
    undone.new_genome.beta = paper.new_genome.beta;
    undone.crossover.equal_fitness_non_matching = paper.crossover.equal_fitness_non_matching;
    undone.quirks = paper.quirks.clone();
    assert_eq!(undone, paper);
    // A run folder's config.toml keeps the protocol and reads back equal.
    let text = code.to_toml();
    assert!(text.starts_with("protocol = \"reference-code\""), "{text}");
    assert_eq!(
        EvolutionConfig::from_toml(&text, "config.toml").unwrap(),
        code
    );
    // The paper's configuration writes no protocol key, so its run folders stay as they were.
    assert!(!paper.to_toml().contains("protocol"));
}

#[test]
fn the_embodied_preset_is_the_paper_with_the_rules_of_embodied_runs() {
    let paper = EvolutionConfig::default();
    let embodied = EvolutionConfig::preset(Preset::Embodied);
    embodied.validate().unwrap();
    let s = &embodied.speciation;
    assert_eq!((s.target_species, s.threshold_step), (10, 0.5));
    // The threshold only rises above the paper's.
    assert_eq!(s.threshold_min, paper.speciation.threshold);
    let r = &embodied.reproduction;
    assert!(r.elite_with_record);
    assert_eq!((r.clean_elites, r.parent_floor), (3, Some(1.0)));
    assert_eq!(
        (
            embodied.stop.candidates,
            embodied.stop.confirmation_evaluations
        ),
        (8, 14)
    );
    // Everything else is the paper's.
    let mut back = embodied.clone();
    back.speciation = paper.speciation.clone();
    back.reproduction = paper.reproduction.clone();
    back.stop = paper.stop.clone();
    assert_eq!(back, paper);
}

#[test]
fn a_file_is_read_over_its_preset() {
    let text = "[stop]\ncandidates = 2\n[population]\nsize = 50\n";
    let over = EvolutionConfig::from_toml_over(Preset::Embodied, text, "mine.toml").unwrap();
    let mut expected = EvolutionConfig::preset(Preset::Embodied);
    expected.stop.candidates = 2;
    expected.population.size = 50;
    assert_eq!(over, expected);
    // The same file over the paper's keeps the paper's rules.
    let paper = EvolutionConfig::from_toml(text, "mine.toml").unwrap();
    assert_eq!(paper.stop.confirmation_evaluations, 0);
    assert_eq!(paper.reproduction.parent_floor, None);
    // A wrong key is still reported where the file has it.
    let message =
        EvolutionConfig::from_toml_over(Preset::Embodied, "[stop]\ncandidatez = 2\n", "mine.toml")
            .unwrap_err()
            .to_string();
    assert!(
        message.starts_with("mine.toml: ")
            && message.contains("candidatez")
            && message.contains("line 2"),
        "{message}"
    );
}

#[test]
fn a_kernel_in_a_file_replaces_the_presets_whole() {
    // A Mexican hat takes none of the preset's Gaussian keys.
    let text = "[add_field.self_kernel]\ntype = \"mexican_hat\"\na_exc = 5.0\nsigma_exc = 2.0\na_inh = 2.0\nsigma_inh = 4.0\na_glob = -0.01\n";
    for preset in [Preset::Paper, Preset::Embodied] {
        let config = EvolutionConfig::from_toml_over(preset, text, "mine.toml")
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(
            matches!(
                config.add_field.self_kernel,
                controller::KernelSpec::MexicanHat { a_inh, .. } if a_inh == 2.0
            ),
            "{:?}",
            config.add_field.self_kernel
        );
        assert_eq!(
            config.add_field.input_kernel,
            EvolutionConfig::preset(preset).add_field.input_kernel
        );
    }
}

#[test]
fn default_is_valid_and_has_the_papers_values() {
    let c = EvolutionConfig::default();
    c.validate().unwrap();
    assert_eq!(c.population.size, 1000);
    assert_eq!(c.population.generations, 200);
    assert_eq!(c.speciation.threshold, 4.0);
    assert_eq!(c.speciation.small_genome_genes, 5);
    assert_eq!(c.reproduction.survival_fraction, 0.2);
    assert_eq!(c.stop.rule, StopRule::EveryObjective);
    assert_eq!(c.new_genome.beta, 10.0);
    assert_eq!(c.bounds.tau, Range::new(5.0, 50.0));
    assert_eq!(c.bounds.mexican_hat.a_glob, Range::new(-0.2, 0.0));
    assert_eq!(c.steps.mexican_hat.sigma_inh, 0.5);
    assert_eq!(c.mutation.add_field, 0.001);
    assert_eq!(c.crossover.disabled_genes, DisabledGenes::CopyChosen);
    assert_eq!(c.quirks, Default::default());
    assert_eq!(c.survival_fraction(), 0.2);
}

#[test]
fn the_empty_file_is_the_default() {
    assert_eq!(
        EvolutionConfig::from_toml("", "test.toml").unwrap(),
        EvolutionConfig::default()
    );
}

#[test]
fn to_toml_round_trips() {
    let mut c = EvolutionConfig::default();
    c.population.size = 50;
    c.stop.rule = StopRule::Total;
    c.quirks.signed_amplitude_clamp = true;
    c.crossover.disabled_genes = DisabledGenes::NeatRule;
    c.new_genome.beta = 5.0;
    let text = c.to_toml();
    assert_eq!(EvolutionConfig::from_toml(&text, "round trip").unwrap(), c);
    let d = EvolutionConfig::default();
    assert_eq!(
        EvolutionConfig::from_toml(&d.to_toml(), "round trip").unwrap(),
        d
    );
}

#[test]
fn partial_files_override_only_their_keys() {
    let c = EvolutionConfig::from_toml(
        "[population]\nsize = 30\n[bounds.gaussian]\nsigma = { min = 2, max = 4 }\n[quirks]\nsurvival_fraction_bug = true\n",
        "test.toml",
    )
    .unwrap();
    assert_eq!(c.population.size, 30);
    assert_eq!(c.population.generations, 200);
    assert_eq!(c.bounds.gaussian.sigma, Range::new(2.0, 4.0));
    assert_eq!(c.bounds.gaussian.amplitude, Range::new(1.0, 30.0));
    assert_eq!(c.survival_fraction(), CODE_SURVIVAL_FRACTION);
}

#[test]
fn unknown_keys_are_rejected_by_name() {
    let m = parse_error("[speciation]\nthreshhold = 3.0\n");
    assert!(m.contains("threshhold"), "{m}");
    let m = parse_error("[mutaton]\ntoggle = 0.1\n");
    assert!(m.contains("mutaton"), "{m}");
    let m = parse_error("[bounds]\ntau = { min = 1, max = 2, step = 3 }\n");
    assert!(m.contains("step"), "{m}");
    let m = parse_error("[quirks]\ncopy_everything = true\n");
    assert!(m.contains("copy_everything"), "{m}");
    let m = parse_error(
        "[add_field.input_kernel]\ntype = \"gaussian\"\na = 5\nsigma = 2\na_glob = 0\nwidth = 3\n",
    );
    assert!(m.contains("width"), "{m}");
}

#[test]
fn wrong_types_and_bad_enums_are_rejected() {
    let m = parse_error("[population]\nsize = -3\n");
    assert!(m.contains("size") || m.contains("line 2"), "{m}");
    let m = parse_error("[stop]\nrule = \"most_objectives\"\n");
    assert!(m.contains("most_objectives"), "{m}");
    let m = parse_error("[population\n");
    assert!(!m.is_empty());
}

#[test]
fn out_of_range_values_are_rejected_by_key_path() {
    let p = problems("[bounds]\ntau = { min = 50, max = 5 }\n");
    assert_eq!(p, ["bounds.tau: min 50 > max 5"]);

    let p = problems("[mutation]\ntoggle = 1.5\nadd_coupling = -0.1\n");
    assert!(
        p.iter()
            .any(|m| m.starts_with("mutation.toggle:") && m.contains("1.5")),
        "{p:?}"
    );
    assert!(
        p.iter().any(|m| m.starts_with("mutation.add_coupling:")),
        "{p:?}"
    );

    let p = problems("[population]\nsize = 0\n");
    assert!(p[0].starts_with("population.size:"), "{p:?}");

    let p = problems("[new_genome]\nbeta = 0\n");
    assert!(p[0].starts_with("new_genome.beta:"), "{p:?}");

    let p = problems("[bounds.gaussian]\nsigma = { min = 0, max = 5 }\n");
    assert!(p[0].starts_with("bounds.gaussian.sigma:"), "{p:?}");

    let p = problems("[bounds.mexican_hat]\na_exc = { min = -5, max = 20 }\n");
    assert!(p[0].starts_with("bounds.mexican_hat.a_exc:"), "{p:?}");

    let p = problems("[field_mutation]\nkernel = 0.5\n");
    assert!(
        p.iter()
            .any(|m| m.starts_with("field_mutation:") && m.contains("sum to 1")),
        "{p:?}"
    );

    let p = problems("[speciation]\nthreshold = nan\n");
    assert!(p[0].starts_with("speciation.threshold:"), "{p:?}");

    let p = problems("[stop]\ncandidates = 0\n");
    assert!(p[0].starts_with("stop.candidates:"), "{p:?}");

    let p = problems("[reproduction]\nparent_floor = nan\n");
    assert!(p[0].starts_with("reproduction.parent_floor:"), "{p:?}");

    let p = problems("[steps]\ntau = inf\n");
    assert!(p[0].starts_with("steps.tau:"), "{p:?}");

    let p =
        problems("[add_field.input_kernel]\ntype = \"gaussian\"\na = 5\nsigma = -2\na_glob = 0\n");
    assert!(p[0].starts_with("add_field.input_kernel.sigma:"), "{p:?}");
}

#[test]
fn every_problem_is_reported_at_once() {
    let p = problems(
        "[population]\nsize = 0\ngenerations = 0\n[crossover]\nequal_fitness_non_matching = 2\n",
    );
    assert_eq!(p.len(), 3, "{p:?}");
}

#[test]
fn a_missing_file_is_an_io_error() {
    let e = EvolutionConfig::load("/nonexistent/evolution.toml").unwrap_err();
    assert!(matches!(e, ConfigError::Io { .. }));
    assert!(e.to_string().contains("/nonexistent/evolution.toml"));
}
