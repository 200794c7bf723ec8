//! The embodied evaluator of `evolve --fitness embodied`: the abstract pre-filter spares genomes
//! their episodes, random layouts are fixed or drawn per evaluation, and scores are
//! deterministic.

use evolution::population::Evaluator;
use evolution::Genome;
use scenarios::Protocol;
use sim::evolution_fitness::EmbodiedEvaluator;
use sim::fitness::{EmbodiedSettings, RandomDraw};

fn builtin(name: &str) -> Genome {
    let text = scenarios::genomes::builtin(name).expect("built-in genome");
    Genome::from_json_str(text, name).expect("valid genome")
}

/// One Table 1 scenario and two random layouts: a cheap set with both stages.
fn small_set(draw: RandomDraw) -> EmbodiedSettings {
    let mut settings = EmbodiedSettings::default();
    settings.episodes.scenarios = vec!["table1-s1l0".to_string()];
    settings.episodes.random = 2;
    settings.episodes.random_draw = draw;
    settings
}

fn evaluator(settings: EmbodiedSettings) -> EmbodiedEvaluator {
    let protocol = Protocol::resolve("paper").expect("paper protocol");
    EmbodiedEvaluator::new(protocol, controller::DnfSettings::default(), settings, 0.75)
        .expect("evaluator")
}

#[test]
fn random_layouts_are_fixed_or_drawn_from_the_evaluation_seed() {
    let scene = EmbodiedSettings::default().scene;
    let names = |settings: &EmbodiedSettings, seed| -> Vec<String> {
        let set = settings
            .episodes
            .random_for(seed, &scene)
            .expect("scenarios");
        assert_eq!(set.len(), 2);
        set.iter().map(|s| format!("{}", s.layout)).collect()
    };
    let fixed = small_set(RandomDraw::Fixed);
    assert_eq!(names(&fixed, 1), names(&fixed, 2));
    assert_eq!(
        fixed.episodes.random_for(7, &scene).expect("scenarios"),
        fixed.episodes.resolve(&scene).expect("scenarios")[1..].to_vec()
    );
    let fresh = small_set(RandomDraw::PerEvaluation);
    assert_eq!(names(&fresh, 5), names(&fresh, 5));
    // Layouts are few (frames on a 60 cm section), so compare whole sets over many seeds.
    let sets: std::collections::HashSet<Vec<String>> =
        (0..20).map(|seed| names(&fresh, seed)).collect();
    assert!(
        sets.len() > 15,
        "only {} distinct sets of layouts",
        sets.len()
    );
}

#[test]
fn a_genome_below_the_prefilter_runs_no_episode() {
    let evaluator = evaluator(small_set(RandomDraw::PerEvaluation));
    let fitness = evaluator.evaluate(&builtin("minimal"), 3);
    let counts = evaluator.take_counts();
    assert_eq!(
        (
            counts.genomes,
            counts.embodied,
            counts.saved,
            counts.episodes
        ),
        (1, 0, 1, 0)
    );
    assert!(fitness.total <= 1.0);
    assert_eq!(fitness.objectives.len(), 9);
    assert_eq!(&fitness.objectives[7..], &[0.0, 0.0]);
}

#[test]
fn the_deployed_genome_runs_both_stages_and_scores_the_same_twice() {
    let evaluator = evaluator(small_set(RandomDraw::PerEvaluation));
    let genome = builtin("paper-fig5");
    let first = evaluator.evaluate(&genome, 11);
    let counts = evaluator.take_counts();
    assert_eq!((counts.embodied, counts.episodes), (1, 3));
    // Above every abstract-only fitness; right everywhere, so the last objective is 1.
    assert!(first.total > 1.5, "{first:?}");
    assert_eq!(first.objectives[8], 1.0, "{first:?}");
    assert_eq!(evaluator.evaluate(&genome, 11), first);
    assert_eq!(evaluator.confirmations(), 2);
    assert_eq!(evaluator.episodes_per_genome(), 3);
}
