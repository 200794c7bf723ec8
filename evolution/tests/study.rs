//! The statistics of experiments (mean, median, standard deviation, average ranks, Spearman with
//! its p-value) on known samples, and the summary of hand-made run folders written here.

use std::path::{Path, PathBuf};

use controller::KernelSpec;
use evolution::config::EvolutionConfig;
use evolution::neat::population::{Champion, Fitness, Population};
use evolution::neat::species::Species;
use evolution::run::folder::{RunFolder, RunInfo, CHECKPOINT_FILE, GENERATIONS_FILE};
use evolution::run::records::{GenerationRecord, SpeciesRecord};
use evolution::study::{
    self, load_experiment, mean, median, ranks, spearman, std_dev, RunOutcome, RunState, Stats,
    StudyError, Summary,
};
use evolution::{CouplingGene, FieldGene, Genome, Role};

fn close(a: f64, b: f64, tolerance: f64) -> bool {
    (a - b).abs() <= tolerance
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("neatfield-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn descriptive_statistics_of_known_samples() {
    assert_eq!(mean(&[1.0, 2.0, 3.0, 4.0]), Some(2.5));
    assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(2.5));
    assert_eq!(median(&[5.0, 1.0, 3.0]), Some(3.0));
    // Sum of squares 32 over n - 1 = 7.
    let s = std_dev(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).expect("std");
    assert!(close(s, (32.0f64 / 7.0).sqrt(), 1e-12), "{s}");
    assert_eq!(mean(&[]), None);
    assert_eq!(median(&[]), None);
    assert_eq!(std_dev(&[3.0]), None);
    let stats = Stats::of(&[10.0, 20.0, 30.0, 40.0]).expect("stats");
    assert_eq!(
        (stats.n, stats.mean, stats.median, stats.min, stats.max),
        (4, 25.0, 25.0, 10.0, 40.0)
    );
    assert!(close(
        stats.std.expect("std"),
        (500.0f64 / 3.0).sqrt(),
        1e-12
    ));
    assert_eq!(Stats::of(&[]), None);
}

#[test]
fn ties_share_their_average_rank() {
    assert_eq!(ranks(&[10.0, 20.0, 20.0, 30.0]), vec![1.0, 2.5, 2.5, 4.0]);
    assert_eq!(
        ranks(&[3.0, 1.0, 3.0, 3.0, 0.0]),
        vec![4.0, 2.0, 4.0, 4.0, 1.0]
    );
}

#[test]
fn spearman_of_known_samples() {
    // No ties: r = 1 - 6 sum d^2 / (n (n^2 - 1)) = 0.8; with n - 2 = 2 degrees of freedom the
    // two-sided p-value is exactly 1 - |r|.
    let s = spearman(&[1.0, 2.0, 3.0, 4.0], &[1.0, 3.0, 2.0, 4.0]).expect("spearman");
    assert_eq!(s.n, 4);
    assert!(close(s.r, 0.8, 1e-12), "{s:?}");
    assert!(close(s.p, 0.2, 1e-10), "{s:?}");
    // Ties: the Pearson correlation of average ranks, 3 / sqrt(10), not the no-ties shortcut (0.95).
    let s = spearman(&[1.0, 2.0, 2.0, 3.0], &[1.0, 2.0, 3.0, 4.0]).expect("spearman");
    assert!(close(s.r, 3.0 / 10f64.sqrt(), 1e-12), "{s:?}");
    // Three degrees of freedom: p = 1 - (2 / pi) (atan(u) + u / (1 + u^2)), u = t / sqrt(3).
    let s = spearman(&[1.0, 2.0, 3.0, 4.0, 5.0], &[2.0, 1.0, 4.0, 3.0, 5.0]).expect("spearman");
    assert!(close(s.r, 0.8, 1e-12), "{s:?}");
    let t = 0.8 * (3.0f64 / (1.0 - 0.64)).sqrt();
    let u = t / 3f64.sqrt();
    let p = 1.0 - 2.0 / std::f64::consts::PI * (u.atan() + u / (1.0 + u * u));
    assert!(close(s.p, p, 1e-10), "{s:?} vs {p}");
    // Perfect order either way; then what has no answer.
    let s = spearman(&[1.0, 2.0, 3.0], &[9.0, 5.0, 1.0]).expect("spearman");
    assert_eq!((s.r, s.p), (-1.0, 0.0));
    assert_eq!(spearman(&[1.0, 2.0], &[1.0, 2.0]), None);
    assert_eq!(spearman(&[1.0, 1.0, 1.0], &[1.0, 2.0, 3.0]), None);
    assert_eq!(spearman(&[1.0, 2.0, 3.0], &[1.0, 2.0]), None);
}

#[test]
fn run_seeds_are_the_experiment_seed_plus_index() {
    assert_eq!(study::run_seed(1, 0), 1);
    assert_eq!(study::run_seed(1, 29), 30);
    assert_eq!(study::run_seed(u64::MAX, 1), 0);
    let seeds: std::collections::HashSet<u64> = (0..100).map(|i| study::run_seed(1, i)).collect();
    assert_eq!(seeds.len(), 100);
    assert_eq!(study::run_name(7), "run-007");
}

/// A run to write by hand.
struct HandMade {
    /// Generations run.
    generations: usize,
    /// Generation limit.
    limit: usize,
    /// The champion's objectives.
    objectives: Vec<f64>,
    /// The champion's hidden fields and enabled couplings.
    topology: (usize, usize),
    /// First generation with two species.
    speciation: usize,
}

const POPULATION: usize = 10;

fn config(limit: usize) -> EvolutionConfig {
    let mut config = EvolutionConfig::default();
    config.population.size = POPULATION;
    config.population.generations = limit;
    config
}

/// A valid genome with `hidden` hidden fields and `couplings` enabled couplings (and one
/// disabled one, which must not count).
fn genome(base: &Genome, hidden: usize, couplings: usize) -> Genome {
    let mut genome = base.clone();
    let output = genome.field(4).expect("output field").clone();
    let hidden_ids: Vec<u32> = (0..hidden as u32).map(|i| 5 + i).collect();
    for &id in &hidden_ids {
        genome.fields.push(FieldGene {
            id,
            role: Role::Hidden,
            ..output.clone()
        });
    }
    let sources: Vec<u32> = [1, 2, 3]
        .into_iter()
        .chain(hidden_ids.iter().copied())
        .collect();
    let targets: Vec<u32> = [4].into_iter().chain(hidden_ids.iter().copied()).collect();
    let pairs: Vec<(u32, u32)> = sources
        .iter()
        .flat_map(|&s| targets.iter().map(move |&t| (s, t)))
        .filter(|(s, t)| s != t)
        .collect();
    assert!(pairs.len() > couplings, "no room for {couplings} couplings");
    for (i, &(source, target)) in pairs.iter().take(couplings + 1).enumerate() {
        genome.couplings.push(CouplingGene {
            innovation: i as u64 + 1,
            source,
            target,
            enabled: i < couplings,
            kernel: KernelSpec::Gaussian {
                a: 5.0,
                sigma: 2.0,
                a_glob: 0.0,
            },
        });
    }
    genome
}

/// Writes a run folder as `neatfield evolve` would have left it.
fn write_run(dir: &Path, seed: u64, run: &HandMade) {
    let config = config(run.limit);
    let info = RunInfo {
        task: None,
        seed,
        fitness: evolution::run::FitnessKind::Abstract,
        protocol: "paper".to_string(),
        settle_early: false,
        settings: controller::DnfSettings::default(),
        version: "test".to_string(),
        prefilter: None,
        embodied_share: None,
    };
    let folder = RunFolder::create(dir, &config, &info).expect("create");
    let mut population = Population::new(&config, seed);
    let champion = genome(
        &population.members[0].genome,
        run.topology.0,
        run.topology.1,
    );
    let total = run.objectives.iter().sum::<f64>() / run.objectives.len() as f64;
    let last = run.generations - 1;
    for g in 0..run.generations {
        let sizes = if g >= run.speciation {
            vec![8, 2]
        } else {
            vec![POPULATION]
        };
        let record = GenerationRecord {
            generation: g,
            best_fitness: total * (g + 1) as f64 / run.generations as f64,
            mean_fitness: total * 0.5,
            best_objectives: run.objectives.clone(),
            success: g == last && run.objectives.iter().all(|&o| o >= 0.9),
            species: sizes.len(),
            species_sizes: sizes.clone(),
            species_ages: vec![g; sizes.len()],
            champion_hidden_fields: run.topology.0,
            champion_enabled_couplings: run.topology.1,
            evaluations: ((g + 1) * POPULATION) as u64,
            wall_time_s: 0.1,
        };
        let species: Vec<SpeciesRecord> = sizes
            .iter()
            .enumerate()
            .map(|(i, &size)| SpeciesRecord {
                generation: g,
                id: i as u32 + 1,
                size,
                best_fitness: total,
                parent: None,
            })
            .collect();
        folder.record(&record, &species).expect("record");
    }
    let fitness = Fitness::new(run.objectives.clone(), total);
    population.generation = last;
    for (i, m) in population.members.iter_mut().enumerate() {
        if i == 0 {
            m.genome = champion.clone();
        }
        m.fitness = Some(Fitness::new(
            vec![0.0; run.objectives.len()],
            if i == 0 { total } else { 0.1 },
        ));
        m.species = Some(if i < 8 { 1 } else { 2 });
    }
    population.members[0].fitness = Some(fitness.clone());
    population.species = [(1, 0..8), (2, 8..POPULATION)]
        .into_iter()
        .map(|(id, members)| Species {
            id,
            representative: champion.clone(),
            members: members.collect(),
            created: 0,
            parent: None,
            best_fitness: total,
            last_improved: last,
        })
        .collect();
    population.champion = Some(Champion {
        genome: champion,
        fitness,
        generation: last,
        confirmed: false,
    });
    folder.checkpoint(&population).expect("checkpoint");
}

fn success(generations: usize, topology: (usize, usize), speciation: usize) -> HandMade {
    HandMade {
        generations,
        limit: 50,
        objectives: vec![0.95; 7],
        topology,
        speciation,
    }
}

/// Six runs: four successes (10, 20, 30, 40 generations; sizes 10, 10, 13, 17), one failure at
/// the limit, one unfinished.
fn hand_made_experiment(dir: &Path) {
    let runs = [
        success(10, (1, 5), 3),
        success(20, (1, 5), 5),
        success(30, (2, 7), 7),
        success(40, (3, 10), 9),
        HandMade {
            generations: 50,
            limit: 50,
            objectives: vec![1.0, 1.0, 1.0, 0.5, 0.8, 0.95, 1.0],
            topology: (3, 12),
            speciation: 2,
        },
        HandMade {
            generations: 5,
            limit: 50,
            objectives: vec![0.5; 7],
            topology: (0, 2),
            speciation: 99,
        },
    ];
    for (i, run) in runs.iter().enumerate() {
        write_run(&dir.join(study::run_name(i)), study::run_seed(1, i), run);
    }
    // The failed run keeps a protocol whose checks have their own names.
    let checks: Vec<String> = ["one", "two", "three", "four", "five", "six", "seven"]
        .iter()
        .map(|n| format!("[[phases]]\nchecks = [{{ name = \"{n}\" }}]\n"))
        .collect();
    std::fs::write(
        dir.join("run-004").join(study::PROTOCOL_FILE),
        checks.concat(),
    )
    .expect("protocol");
    // Not a run folder: ignored.
    std::fs::create_dir_all(dir.join("notes")).expect("notes");
}

#[test]
fn the_summary_of_hand_made_run_folders() {
    let dir = scratch("summary");
    hand_made_experiment(&dir);
    let runs = load_experiment(&dir).expect("experiment");
    let states: Vec<RunState> = runs.iter().map(|r| r.state).collect();
    use RunState::*;
    assert_eq!(
        states,
        [Succeeded, Succeeded, Succeeded, Succeeded, Failed, Unfinished]
    );
    let summary = Summary::of(&runs);
    assert_eq!((summary.runs.ours, summary.runs.paper), (6, 100));
    assert_eq!(summary.finished, 5);
    // The success rate is over finished runs: the unfinished one has not failed (yet).
    assert_eq!(
        (summary.successes.ours.count, summary.successes.ours.of),
        (4, 5)
    );
    assert_eq!(summary.successes.paper.count, 97);
    let g = summary
        .generations_to_success
        .ours
        .as_ref()
        .expect("generations");
    assert_eq!(
        (g.n, g.mean, g.median, g.min, g.max),
        (4, 25.0, 25.0, 10.0, 40.0)
    );
    assert!(close(g.std.expect("std"), (500.0f64 / 3.0).sqrt(), 1e-12));
    assert_eq!(summary.generations_to_success.paper.mean, 62.58);
    assert_eq!(summary.generations_to_success.paper.median, 53.0);
    let h = summary.hidden_fields.ours.as_ref().expect("hidden");
    assert_eq!((h.mean, h.median), (1.75, 1.5));
    let c = summary.enabled_couplings.ours.as_ref().expect("couplings");
    assert_eq!((c.mean, c.median, c.min, c.max), (6.75, 6.0, 5.0, 10.0));
    assert_eq!(
        (
            summary.minimal_architecture.ours.count,
            summary.minimal_architecture.ours.of
        ),
        (2, 4)
    );
    assert_eq!(summary.minimal_architecture.paper.count, 15);
    assert_eq!(summary.below_minimal.ours.count, 0);
    let table: Vec<(usize, usize, usize)> = summary
        .topology_frequencies
        .iter()
        .map(|t| (t.hidden_fields, t.enabled_couplings, t.runs))
        .collect();
    assert_eq!(table, [(1, 5, 2), (2, 7, 1), (3, 10, 1)]);
    let most = summary.most_frequent_topology.ours.expect("most frequent");
    assert_eq!(
        (most.hidden_fields, most.enabled_couplings, most.runs),
        (1, 5, 2)
    );
    // Sizes 10, 10, 13, 17 against 10, 20, 30, 40 generations: ranks (1.5, 1.5, 3, 4) and
    // (1, 2, 3, 4), r = 3 / sqrt(10); two degrees of freedom, p = 1 - r.
    let s = summary.spearman.ours.as_ref().expect("spearman");
    assert!(close(s.r, 3.0 / 10f64.sqrt(), 1e-12), "{s:?}");
    assert!(close(s.p, 1.0 - 3.0 / 10f64.sqrt(), 1e-10), "{s:?}");
    assert_eq!(summary.spearman.paper.r, 0.73);
    let sizes: Vec<usize> = summary.successful_runs.iter().map(|r| r.size).collect();
    assert_eq!(sizes, [10, 10, 13, 17]);
    assert_eq!(summary.successful_runs[0].seed, study::run_seed(1, 0));
    assert_eq!(summary.successful_runs[0].first_speciation, Some(3));
    assert_eq!(summary.successful_runs[0].winning_species_size, Some(8));
    let f = summary
        .first_speciation
        .ours
        .as_ref()
        .expect("first speciation");
    assert_eq!(f.median, 6.0);
    assert_eq!(
        summary
            .winning_species_share
            .ours
            .as_ref()
            .expect("share")
            .median,
        0.8
    );
    // The failed run: its topology and the objectives below 0.90, by the names of its protocol.
    assert_eq!(summary.failed_runs.ours.len(), 1);
    let failed = &summary.failed_runs.ours[0];
    assert_eq!((failed.run.as_str(), failed.generations), ("run-004", 50));
    assert_eq!((failed.hidden_fields, failed.enabled_couplings), (3, 12));
    let below: Vec<(&str, f64)> = failed
        .below_threshold
        .iter()
        .map(|s| (s.objective.as_str(), s.score))
        .collect();
    assert_eq!(below, [("four", 0.5), ("five", 0.8)]);
    assert_eq!(summary.unfinished_runs, ["run-005"]);
    // summary.json round-trips; summary.md shows ours beside the paper's.
    let json = serde_json::to_string_pretty(&summary).expect("json");
    assert_eq!(
        serde_json::from_str::<Summary>(&json).expect("back"),
        summary
    );
    let value: serde_json::Value = serde_json::from_str(&json).expect("value");
    assert_eq!(value["generations_to_success"]["ours"]["median"], 25.0);
    assert_eq!(value["generations_to_success"]["paper"]["median"], 53.0);
    let md = summary.to_markdown();
    for row in [
        "| generations to success: mean | 25 | 62.58 |",
        "| generations to success: median | 25 | 53 |",
        "| minimal architecture (1 hidden, 5 couplings) | 2 of 4 (50.0%) | 15 of 97 (15.5%) |",
        "| 1 | 5 | 2 |",
        "| run-004 |",
        "four 0.500, five 0.800",
        "## Unfinished runs",
    ] {
        assert!(md.contains(row), "{row} missing from:\n{md}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn topology_counts_enabled_couplings_and_every_field_gene() {
    let base = Population::new(&config(3), 1).members[0].genome.clone();
    let t = evolution::study::Topology::of(&genome(&base, 1, 5));
    assert_eq!(
        (
            t.hidden_fields,
            t.enabled_couplings,
            t.field_genes,
            t.size()
        ),
        (1, 5, 5, 10)
    );
    assert!(t.is_minimal() && !t.is_below_minimal());
}

#[test]
fn bad_folders_are_messages_naming_the_file() {
    let dir = scratch("bad");
    // A folder that does not exist.
    let missing = dir.join("nothing-here");
    let e = load_experiment(&missing).expect_err("missing");
    assert!(
        matches!(e, StudyError::Io { .. }) && e.to_string().contains("nothing-here"),
        "{e}"
    );
    // A folder with no run folders.
    std::fs::create_dir_all(&dir).expect("dir");
    let e = load_experiment(&dir).expect_err("empty");
    assert!(matches!(e, StudyError::NoRuns(_)), "{e}");
    // A corrupt record line: file and line number.
    let run = dir.join("run-000");
    write_run(&run, 3, &success(4, (1, 5), 2));
    let path = run.join(GENERATIONS_FILE);
    let text = std::fs::read_to_string(&path).expect("records");
    let mut lines: Vec<&str> = text.lines().collect();
    lines[2] = "{\"generation\": 2, \"best_fitness\": \"high\"}";
    std::fs::write(&path, format!("{}\n", lines.join("\n"))).expect("write");
    let e = RunOutcome::load(&run).expect_err("bad line");
    let message = e.to_string();
    assert!(
        matches!(e, StudyError::BadLine { line: 3, .. }),
        "{message}"
    );
    assert!(
        message.contains("generations.jsonl") && message.contains("line 3"),
        "{message}"
    );
    // An unterminated last line is a write a kill cut short: skipped.
    let mut good = text.clone();
    good.push_str("{\"generation\": 4, \"best_fi");
    std::fs::write(&path, good).expect("write");
    assert_eq!(RunOutcome::load(&run).expect("loads").records.len(), 4);
    // A corrupt checkpoint.
    std::fs::write(run.join(CHECKPOINT_FILE), "{\"seed\": ").expect("write");
    let e = load_experiment(&dir).expect_err("checkpoint");
    assert!(matches!(e, StudyError::Corrupt { .. }), "{e}");
    assert!(e.to_string().contains("checkpoint.json"), "{e}");
    // A run folder without a checkpoint is unfinished, not an error.
    std::fs::remove_file(run.join(CHECKPOINT_FILE)).expect("remove");
    let outcome = RunOutcome::load(&run).expect("loads");
    assert_eq!(
        (outcome.state, outcome.generations),
        (RunState::Unfinished, 0)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
