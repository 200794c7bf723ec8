//! The seven-objective evaluation: the deployed genome, seeds, protocol files, settle-early.

use controller::DnfSettings;
use evolution::Genome;
use scenarios::{evaluate, Protocol};

fn deployed() -> Genome {
    Genome::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/genomes/paper-fig5.json"
    ))
    .expect("deployed genome")
}

#[test]
fn deployed_genome_scores_one_on_all_seven_objectives_for_several_seeds() {
    let protocol = Protocol::builtin("paper").expect("paper protocol");
    assert_eq!(
        protocol.objective_names(),
        ["f1", "f2", "f3", "f4", "f5", "f6", "f7"]
    );
    let spec = deployed().architecture();
    for seed in [0, 1, 2, 12345] {
        let e = evaluate(&spec, &protocol, &DnfSettings::default(), seed).expect("evaluation");
        assert_eq!(e.steps, 3500, "500 + 4 x 125 + 500 + 8 x 125 + 500 + 500");
        for o in &e.objectives {
            assert!(o.score >= 0.999, "seed {seed}: {} = {}", o.name, o.score);
        }
        assert!(e.success);
    }
}

#[test]
fn minimal_genome_fails_the_cooperative_and_complementary_objectives() {
    let protocol = Protocol::builtin("paper").expect("paper protocol");
    let text = scenarios::genomes::builtin("minimal").expect("minimal genome");
    let spec = Genome::from_json_str(text, "minimal")
        .expect("minimal")
        .architecture();
    let e = evaluate(&spec, &protocol, &DnfSettings::default(), 0).expect("evaluation");
    let s = e.scores();
    assert!(
        s[0] > 0.99 && s[1] > 0.99 && s[2] > 0.99,
        "inputs work alone: {s:?}"
    );
    assert_eq!(
        &s[3..6],
        &[0.0, 0.0, 0.0],
        "an output with no input never forms a bump"
    );
    assert_eq!(s[6], 1.0);
    assert!(!e.success);
}

#[test]
fn evaluation_is_a_pure_function_of_genome_protocol_and_seed() {
    let protocol = Protocol::builtin("reference-code").expect("protocol");
    let spec = deployed().architecture();
    let a = evaluate(&spec, &protocol, &DnfSettings::default(), 5).expect("evaluation");
    let b = evaluate(&spec, &protocol, &DnfSettings::default(), 5).expect("evaluation");
    assert_eq!(a, b);
    let c = evaluate(&spec, &protocol, &DnfSettings::default(), 6).expect("evaluation");
    assert_ne!(
        a.total.to_bits(),
        c.total.to_bits(),
        "noise differs between seeds"
    );
}

#[test]
fn shipped_protocol_files_load_and_match_their_description() {
    let paper = Protocol::builtin("paper").expect("paper");
    assert_eq!(paper.phases.len(), 4);
    assert_eq!(paper.scoring, scenarios::Scoring::default());
    assert_eq!(
        paper.success.rule,
        scenarios::protocol::SuccessRule::EveryObjective
    );
    assert!(!paper.settle_early.enabled);
    let reference = Protocol::builtin("reference-code").expect("reference-code");
    assert_eq!(
        reference.success.rule,
        scenarios::protocol::SuccessRule::Total
    );
    assert_eq!(
        (
            reference.scoring.count,
            reference.scoring.amplitude,
            reference.scoring.tolerance
        ),
        (0.45, 0.05, 0.0)
    );
    assert_eq!(reference.phases.last().and_then(|p| p.settle), Some(250));
    // The files on disk are the ones compiled in.
    let on_disk = Protocol::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/protocols/paper.toml"
    )))
    .expect("paper.toml");
    assert_eq!(on_disk, paper);
    let e = evaluate(
        &deployed().architecture(),
        &reference,
        &DnfSettings::default(),
        0,
    )
    .expect("evaluation");
    assert_eq!(e.objectives.len(), 16);
}

/// The deployed genome with every field and coupling parameter scaled by a fixed factor.
fn perturbed(scale: f64, flip: bool) -> Genome {
    let mut g = deployed();
    for f in &mut g.fields {
        f.tau *= scale;
        f.h *= if flip { 2.0 - scale } else { scale };
    }
    for c in &mut g.couplings {
        if let controller::KernelSpec::Gaussian { a, .. } = &mut c.kernel {
            *a *= scale;
        }
    }
    g
}

#[test]
fn settle_early_scores_match_full_settling_closely() {
    let full = Protocol::builtin("paper").expect("paper");
    let mut early = full.clone();
    early.settle_early.enabled = true;
    let mut genomes = vec![deployed()];
    for (scale, flip) in [
        (0.8, false),
        (0.9, true),
        (1.1, false),
        (1.25, true),
        (0.7, true),
    ] {
        genomes.push(perturbed(scale, flip));
    }
    let mut saved = 0;
    for (i, g) in genomes.iter().enumerate() {
        let spec = g.architecture();
        let a = evaluate(&spec, &full, &DnfSettings::default(), 3).expect("full");
        let b = evaluate(&spec, &early, &DnfSettings::default(), 3).expect("early");
        saved += a.steps - b.steps;
        for (x, y) in a.scores().iter().zip(b.scores()) {
            assert!(
                (x - y).abs() < 0.05,
                "genome {i}: full {:?} early {:?}",
                a.scores(),
                b.scores()
            );
        }
        assert_eq!(a.success, b.success, "genome {i}");
    }
    assert!(saved > 0, "settle-early never stopped a settle");
}

#[test]
fn random_evolved_genomes_evaluate_to_scores_in_the_unit_interval() {
    use evolution::config::EvolutionConfig;
    use evolution::neat::seeds::{rng, Purpose};
    let mut config = EvolutionConfig::default();
    config.mutation.add_field = 0.2;
    config.mutation.add_coupling = 0.6;
    let mut protocol = Protocol::builtin("paper").expect("paper");
    protocol.settle_early.enabled = true;
    let mut innovations = evolution::InnovationTracker::new(1);
    for i in 0..24 {
        let mut r = rng(99, 0, i, Purpose::Initial);
        let mut genome = evolution::neat::init::minimal_genome(
            &config,
            &evolution::genome::Interface::default(),
            &mut r,
        );
        for _ in 0..12 {
            evolution::neat::mutation::mutate(&mut genome, &config, &mut innovations, &mut r);
        }
        assert!(genome.validate().is_ok());
        let e = evaluate(
            &genome.architecture(),
            &protocol,
            &DnfSettings::default(),
            i as u64,
        )
        .expect("evaluation");
        assert_eq!(e.objectives.len(), 7);
        for o in &e.objectives {
            assert!(
                (0.0..=1.0).contains(&o.score),
                "genome {i}: {} = {}",
                o.name,
                o.score
            );
        }
        assert!(e.total.is_finite());
    }
}

#[test]
fn paper_layouts_repeat_the_paper_protocol_and_catch_a_genome_that_learnt_its_positions() {
    let paper = Protocol::builtin("paper").expect("paper");
    let layouts = Protocol::builtin("paper-layouts").expect("paper-layouts");
    let names = layouts.objective_names();
    assert_eq!(names.len(), 4 * 7);
    assert_eq!(names[0], "L1 f1");
    assert_eq!(names[27], "L4 f7");
    // A genome of an earlier embodied run, evolved against the paper's protocol: it meets all
    // seven objectives there but answers only at the positions 10, 30 and 50.
    let learnt = Genome::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/evolved-paper-positions.json"
    ))
    .expect("fixture");
    let dnf = DnfSettings::default();
    for (genome, what, general) in [
        (deployed(), "deployed", true),
        (learnt, "evolved on the paper's layout", false),
    ] {
        let spec = genome.architecture();
        let on_paper = evaluate(&spec, &paper, &dnf, 3).expect("paper");
        let on_layouts = evaluate(&spec, &layouts, &dnf, 3).expect("paper-layouts");
        assert!(on_paper.success, "{what}: {:?}", on_paper.scores());
        // Layout 1 is the paper's protocol step for step: the same noise, the same scores.
        assert_eq!(
            on_paper.scores(),
            on_layouts.scores()[..7],
            "{what}: layout 1 is the paper's protocol"
        );
        let below: Vec<&str> = on_layouts
            .objectives
            .iter()
            .filter(|o| o.score < 0.75)
            .map(|o| o.name.as_str())
            .collect();
        if general {
            assert!(on_layouts.success, "the deployed genome fails {below:?}");
        } else {
            assert!(!on_layouts.success);
            // What it misses are complementary responses on the other layouts.
            assert!(
                !below.is_empty()
                    && below
                        .iter()
                        .all(|n| !n.starts_with("L1") && (n.ends_with("f5") || n.ends_with("f6"))),
                "{below:?}"
            );
        }
    }
}

#[test]
fn a_staged_evaluation_stops_after_the_first_layout_below_its_floor_and_scores_the_rest_zero() {
    let protocol = Protocol::builtin("paper-layouts").expect("protocol");
    let settings = DnfSettings::default();
    // The deployed genome meets every objective: staged or not, the same evaluation.
    let spec = deployed().architecture();
    let whole = evaluate(&spec, &protocol, &settings, 4).expect("evaluation");
    let staged =
        scenarios::evaluate_until(&spec, &protocol, &settings, 4, Some(0.75)).expect("staged");
    assert_eq!(whole, staged);
    // Without the hand's inhibition the genome misses an objective somewhere: up to that
    // phase the objectives are the whole evaluation's, after it 0, in fewer steps.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/no-hand-inhibition.json"
    ))
    .expect("fixture");
    let spec = Genome::from_json_str(&text, "no-hand-inhibition")
        .expect("genome")
        .architecture();
    let whole = evaluate(&spec, &protocol, &settings, 4).expect("evaluation");
    let staged =
        scenarios::evaluate_until(&spec, &protocol, &settings, 4, Some(0.75)).expect("staged");
    let first_miss = whole
        .objectives
        .iter()
        .position(|o| o.score < 0.75)
        .expect("the genome misses an objective");
    // The stop comes at the end of the stage (layout) of the first miss.
    let mut end = 0;
    for phase in &protocol.phases {
        if phase.begins_stage && end > first_miss {
            break;
        }
        end += phase.checks.len();
    }
    assert!(
        end < whole.objectives.len(),
        "the miss is before the last phase"
    );
    assert_eq!(staged.objectives[..end], whole.objectives[..end]);
    assert!(staged.objectives[end..].iter().all(|o| o.score == 0.0));
    assert_eq!(staged.objectives.len(), whole.objectives.len());
    assert!(
        staged.steps < whole.steps,
        "{} >= {}",
        staged.steps,
        whole.steps
    );
    assert!(staged.total <= whole.total && !staged.success);
    // No floor: the whole evaluation.
    let none = scenarios::evaluate_until(&spec, &protocol, &settings, 4, None).expect("whole");
    assert_eq!(none, whole);
}
