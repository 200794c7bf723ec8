//! Pareto selection inside NEAT's species: the configuration switch, who are elites and
//! parents, how offspring are allotted, and runs that repeat on any thread count and after a
//! resume.

use evolution::config::{EvolutionConfig, SelectionMode};
use evolution::neat::pareto_selection;
use evolution::neat::population::{Fitness, Population};
use evolution::neat::selection::select;
use evolution::neat::species::Species;
use evolution::run::evolve::evolve;
use evolution::run::folder::{RunFolder, RunInfo};
use evolution::run::front::{self, FrontRecord, FRONT_FILE};
use evolution::Genome;

/// Rewards couplings, one hidden field and a time scale near 20: three objectives that trade
/// off, with a little seed-dependent noise.
fn toy(genome: &Genome, seed: u64) -> Fitness {
    let couplings = (genome.enabled_count() as f64 / 5.0).min(1.0);
    let hidden = 1.0 / (1.0 + (genome.hidden_count() as f64 - 1.0).abs());
    let tau = 1.0 / (1.0 + (genome.fields[0].tau - 20.0).abs() / 10.0);
    let noise = (seed % 1000) as f64 * 1e-6;
    let objectives = vec![couplings, hidden, (tau + noise).min(1.0)];
    let total = objectives.iter().sum::<f64>() / 3.0;
    Fitness::new(objectives, total)
}

fn pareto(size: usize, generations: usize) -> EvolutionConfig {
    let mut c = EvolutionConfig::from_toml("[selection]\nmode = \"pareto\"\n", "pareto.toml")
        .expect("pareto configuration");
    c.population.size = size;
    c.population.generations = generations;
    c.stop.objective_threshold = 0.999;
    c
}

#[test]
fn the_default_is_scalar_and_its_dump_has_no_selection_table() {
    let paper = EvolutionConfig::default();
    assert_eq!(paper.selection.mode, SelectionMode::Scalar);
    assert!(!paper.to_toml().contains("selection"));
    let c = pareto(10, 2);
    assert_eq!(c.selection.mode, SelectionMode::Pareto);
    let text = c.to_toml();
    assert!(text.contains("[selection]\nmode = \"pareto\""), "{text}");
    assert_eq!(EvolutionConfig::from_toml(&text, "config.toml").unwrap(), c);
    let bad = EvolutionConfig::from_toml("[selection]\nmode = \"nsga\"\n", "bad.toml")
        .expect_err("an unknown mode");
    assert!(bad.to_string().contains("nsga"), "{bad}");
}

/// Six members of one species (objectives, total) whose total and Pareto orders differ.
const MEMBERS: [([f64; 2], f64); 6] = [
    ([0.9, 0.0], 0.45),   // first front, an end of it
    ([0.5, 0.5], 0.5),    // first front, the best total
    ([0.4, 0.45], 0.425), // dominated by 1
    ([0.0, 0.95], 0.475), // first front, the other end
    ([0.1, 0.1], 0.1),    // dominated by 5
    ([0.2, 0.3], 0.25),   // dominated by 1 and 2
];

/// A generation of [`MEMBERS`] grouped into species of the given members.
fn hand_made(config: &EvolutionConfig, groups: &[&[usize]]) -> Population {
    let mut population = Population::new(config, 1);
    for (m, (objectives, total)) in population.members.iter_mut().zip(MEMBERS) {
        m.fitness = Some(Fitness::new(objectives.to_vec(), total));
    }
    population.species = groups
        .iter()
        .enumerate()
        .map(|(k, members)| Species {
            id: k as u32 + 1,
            representative: population.members[members[0]].genome.clone(),
            members: members.to_vec(),
            created: 0,
            parent: None,
            best_fitness: 0.5,
            last_improved: 0,
        })
        .collect();
    for (k, members) in groups.iter().enumerate() {
        for &i in *members {
            population.members[i].species = Some(k as u32 + 1);
        }
    }
    population
}

#[test]
fn elites_and_parents_follow_the_fronts_not_the_total() {
    let mut scalar = EvolutionConfig::default();
    scalar.population.size = MEMBERS.len();
    let config = pareto(MEMBERS.len(), 2);
    let group: &[usize] = &[0, 1, 2, 3, 4, 5];
    let by_total = select(&hand_made(&scalar, &[group]), &scalar);
    let by_front = select(&hand_made(&config, &[group]), &config);
    // Scalar: the best total is the elite; the best 20% (two) parent.
    assert_eq!(by_total.species[0].elites, vec![1]);
    assert_eq!(by_total.species[0].parents, vec![1, 3]);
    // Pareto: the front's two ends (infinite crowding distance, the lower index first).
    assert_eq!(by_front.species[0].elites, vec![0]);
    assert_eq!(by_front.species[0].parents, vec![0, 3]);
    assert_eq!(by_front.species[0].offspring, MEMBERS.len() - 1);
    // Crossover: members of one front are equally fit; fronts score 1, 3/4, 2/4, 1/4.
    assert_eq!(by_front.fitness, vec![1.0, 1.0, 0.75, 1.0, 0.25, 0.5]);
}

#[test]
fn a_species_without_a_first_front_member_keeps_no_elite() {
    let mut config = pareto(MEMBERS.len(), 2);
    config.reproduction.elite_min_species_size = 0;
    let population = hand_made(&config, &[&[0, 1, 3], &[2, 4, 5]]);
    let selection = select(&population, &config);
    let ranking = pareto_selection::ranking(&population);
    assert_eq!(ranking.rank, vec![0, 0, 1, 0, 3, 2]);
    // The first species' best (an end of the front) is kept; the second has none on it.
    assert_eq!(selection.species[0].elites, vec![0]);
    assert!(selection.species[1].elites.is_empty());
    // Shares: mean front scores 1 and (3/4 + 1/4 + 2/4) / 3 = 1/2, so 4 and 2 of 6.
    let counts: Vec<usize> = selection
        .species
        .iter()
        .map(|p| p.elites.len() + p.offspring)
        .collect();
    assert_eq!(counts, vec![4, 2]);
}

#[test]
fn every_elite_of_a_real_generation_is_on_the_first_front() {
    let config = pareto(150, 5);
    let mut population = Population::new(&config, 3);
    population.evaluate(&toy);
    population.speciate(&config);
    let ranking = pareto_selection::ranking(&population);
    let selection = select(&population, &config);
    let mut placed = 0;
    for (species, plan) in population.species.iter().zip(&selection.species) {
        assert!(plan.elites.iter().all(|&e| ranking.first_front(e)));
        assert!(!plan.parents.is_empty());
        // Parents are the best of the species by the crowded comparison.
        let mut ranked = species.members.clone();
        ranked.sort_by(|&a, &b| ranking.order(a, b));
        assert_eq!(plan.parents, ranked[..plan.parents.len()]);
        placed += plan.elites.len() + plan.offspring;
    }
    assert_eq!(placed, 150);
    assert!(selection.species.iter().any(|p| !p.elites.is_empty()));
}

/// A Pareto run of the toy task on `threads` threads: its last population and front records.
fn run(threads: usize) -> (Population, Vec<f64>) {
    let config = pareto(80, 8);
    let mut population = Population::new(&config, 7);
    let mut best = Vec::new();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool");
    pool.install(|| {
        evolve(&mut population, &config, &toy, None, |record, p| {
            assert_eq!(p.members.len(), 80, "the population keeps its size");
            best.push(record.best_fitness);
        })
    })
    .expect("run");
    (population, best)
}

#[test]
fn a_pareto_run_is_the_same_on_one_or_two_threads() {
    let (a, best_a) = run(1);
    let (b, best_b) = run(2);
    assert_eq!(best_a, best_b);
    assert_eq!(a, b);
    // And not the scalar run: the switch changes selection.
    let mut scalar = pareto(80, 8);
    scalar.selection = Default::default();
    let mut c = Population::new(&scalar, 7);
    evolve(&mut c, &scalar, &toy, None, |_, _| {}).expect("scalar run");
    assert_ne!(a.members, c.members);
}

#[test]
fn a_resumed_pareto_run_ends_as_the_uninterrupted_one() {
    let base = std::env::temp_dir().join(format!("neatfield-pareto-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let config = pareto(60, 8);
    let info = RunInfo {
        task: None,
        seed: 5,
        fitness: evolution::run::FitnessKind::Abstract,
        protocol: "toy".into(),
        settle_early: false,
        settings: Default::default(),
        version: "test".into(),
        prefilter: None,
        embodied_share: None,
    };
    let whole = base.join("whole");
    let folder = RunFolder::create(&whole, &config, &info).expect("folder");
    let mut population = Population::new(&config, 5);
    evolve(&mut population, &config, &toy, Some(&folder), |_, _| {}).expect("run");
    // Interrupted after generation 3, then resumed from the folder alone.
    let parts = base.join("parts");
    let folder = RunFolder::create(&parts, &config, &info).expect("folder");
    let mut first = Population::new(&config, 5);
    let mut short = config.clone();
    short.population.generations = 4;
    evolve(&mut first, &short, &toy, Some(&folder), |_, _| {}).expect("first part");
    // A front line after the checkpoint, as a kill before the checkpoint leaves it.
    std::fs::OpenOptions::new()
        .append(true)
        .open(parts.join(FRONT_FILE))
        .and_then(|mut f| std::io::Write::write_all(&mut f, b"{\"generation\": 4, \"front"))
        .expect("append");
    let (folder, config_back, _, mut resumed) = RunFolder::open(&parts).expect("open");
    assert_eq!(config_back, config);
    evolve(&mut resumed, &config_back, &toy, Some(&folder), |_, _| {}).expect("resumed");
    assert_eq!(resumed, population);
    let fronts: Vec<FrontRecord> = front::read(&whole).expect("fronts");
    assert_eq!(fronts.len(), 8);
    assert_eq!(fronts, front::read(&parts).expect("fronts"));
    for f in &fronts {
        assert_eq!(f.front_sizes.iter().sum::<usize>(), 60);
        assert_eq!(f.members.len(), f.front_sizes[0]);
        assert_eq!(f.objectives.len(), f.members.len());
    }
    for file in ["species.jsonl", "champion.json", "checkpoint.json"] {
        assert_eq!(
            std::fs::read(whole.join(file)).expect("file"),
            std::fs::read(parts.join(file)).expect("file"),
            "{file}"
        );
    }
    let _ = std::fs::remove_dir_all(&base);
}
