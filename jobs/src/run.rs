//! One run to its end in its folder, abstract or embodied, its evaluations on this machine's
//! threads or on a cluster's workers: the protocol kept in the folder, the evaluator built,
//! the generation loop run and every generation's embodied record appended.

use std::time::Instant;

use evolution::config::{EvolutionConfig, SelectionMode};
use evolution::neat::population::{Evaluator, Fitness, Population};
use evolution::run::evolve::evolve;
use evolution::run::folder::{RunFolder, EMBODIED_FILE};
use evolution::run::records::GenerationRecord;
use evolution::run::FitnessKind;
// The protocol of a run is kept in its folder so that a resumed run scores as it started.
use evolution::study::PROTOCOL_FILE;
use evolution::Genome;
use scenarios::Protocol;

use crate::embodied_record::EmbodiedRecord;
use crate::embodied_settings::embodied_settings;
use crate::error::JobsError;
use crate::evaluator::{EmbodiedEvaluator, DEFAULT_PREFILTER};
use crate::report::generation_line;

/// Genomes per job of an abstract run through the cluster: a generation of 200 makes 25 jobs
/// of a second or two each.
pub const ABSTRACT_BATCH: usize = 8;

/// How a run in a folder ended.
pub struct RunEnd {
    /// The run folder.
    pub folder: RunFolder,
    /// Its configuration.
    pub config: EvolutionConfig,
    /// The final population.
    pub population: Population,
    /// Seconds the generations of this call took.
    pub elapsed_s: f64,
    /// Whether genomes were scored by episodes.
    pub embodied: bool,
    /// The scenario the run's task shows a genome in (its recordings).
    pub shown_scenario: &'static str,
}

/// Runs (or continues) the run of `setup` to its end on `threads` worker threads (0: all cores),
/// or with `cluster`, its evaluations on the cluster's workers. `on_start` hears the protocol
/// name and the thread count once everything is ready; `on_generation` hears each generation's
/// record, a one-line report of it and the population (after its checkpoint).
pub fn run_in_folder(
    setup: crate::setup::RunSetup,
    threads: usize,
    cluster: Option<&cluster::Coordinator>,
    on_start: impl FnOnce(&str, usize),
    mut on_generation: impl FnMut(&GenerationRecord, &str, &Population) + Send,
) -> Result<RunEnd, JobsError> {
    let crate::setup::RunSetup {
        folder,
        config,
        info,
        mut population,
        resumed,
    } = setup;
    // A resumed run evaluates exactly as it started: the protocol is the copy kept in the run
    // folder, settle-early and the settings come from run.json.
    let task = tasks::named(info.task.as_deref())?;
    let kept = folder.path(PROTOCOL_FILE);
    let mut protocol = if resumed && kept.exists() {
        Protocol::load(&kept)?
    } else {
        task.resolve_protocol(&info.protocol)?
    };
    if !resumed {
        let text = toml::to_string(&protocol).map_err(|source| JobsError::TomlWrite {
            what: "the protocol",
            source,
        })?;
        std::fs::write(&kept, text).map_err(|source| JobsError::Write {
            path: kept.clone(),
            source,
        })?;
    }
    protocol.settle_early.enabled |= info.settle_early;
    let settings = info.settings;
    let episode_settings = match info.fitness {
        FitnessKind::Abstract => None,
        // A finished run only reports its result, whatever build made it.
        FitnessKind::Embodied => Some(embodied_settings(
            task,
            &folder,
            resumed && !population.finished(&config),
        )?),
    };
    // Before 2026-12-24 an embodied Pareto run ranked the abstract objectives and two embodied
    // ones; its evaluated members carry no Pareto point, and it would continue another run.
    let pareto = config.selection.mode == SelectionMode::Pareto;
    if resumed && pareto && episode_settings.is_some() {
        let unranked = population
            .members
            .iter()
            .any(|m| m.fitness.as_ref().is_some_and(|f| f.pareto.is_none()));
        if unranked {
            return Err(JobsError::Earlier {
                folder: folder.dir().to_path_buf(),
                file: "checkpoint.json",
                key: "pareto",
                why: "its Pareto selection ranked the abstract objectives and two embodied ones, not the episode score's parts",
            });
        }
    }
    let prefilter = info.prefilter.unwrap_or(DEFAULT_PREFILTER);
    // Workers stop a staged pre-filter where this process would.
    let floor = episode_settings
        .as_ref()
        .and_then(|e| e.episodes.staged_prefilter.then_some(prefilter));
    let cluster_evaluator = cluster.map(|c| {
        cluster::ClusterEvaluator::new(c, protocol.clone(), settings, ABSTRACT_BATCH)
            .with_floor(floor)
    });
    let embodied = match episode_settings {
        None => None,
        Some(episode_settings) => {
            let evaluator = EmbodiedEvaluator::new(
                task,
                protocol.clone(),
                settings,
                episode_settings,
                prefilter,
            )?;
            let evaluator = match info.embodied_share {
                Some(share) => evaluator.with_max_share(share)?,
                None => evaluator,
            };
            let evaluator = if pareto {
                evaluator.for_pareto()
            } else {
                evaluator
            };
            Some(match (cluster, &cluster_evaluator) {
                (Some(c), Some(remote)) => evaluator.with_runner(c, Some(remote as &dyn Evaluator)),
                _ => evaluator,
            })
        }
    };
    let abstract_evaluator = |genome: &Genome, seed: u64| -> Fitness {
        cluster::work::abstract_fitness(genome, &protocol, &settings, seed, None)
    };
    if let Some(c) = cluster {
        c.set_generation(population.generation as u64);
    }
    let evaluator: &dyn Evaluator = match (&embodied, &cluster_evaluator) {
        (Some(e), _) => e,
        (None, Some(c)) => c,
        (None, None) => &abstract_evaluator,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(JobsError::Threads)?;
    on_start(&protocol.name, pool.current_num_threads());
    let start = Instant::now();
    pool.install(|| {
        evolve(
            &mut population,
            &config,
            evaluator,
            Some(&folder),
            |record, population| {
                let entry = embodied
                    .as_ref()
                    .map(|e| EmbodiedRecord::of(record.generation, &e.take_counts(), population));
                if let Some(entry) = &entry {
                    if let Err(error) = folder.append_line(EMBODIED_FILE, entry) {
                        eprintln!("warning: {error}");
                    }
                }
                let line = generation_line(record, config.population.size, entry.as_ref());
                if let Some(c) = cluster {
                    c.set_generation(record.generation as u64 + 1);
                }
                on_generation(record, &line, population);
            },
        )
    })?;
    Ok(RunEnd {
        folder,
        config,
        population,
        elapsed_s: start.elapsed().as_secs_f64(),
        embodied: embodied.is_some(),
        shown_scenario: task.shown_scenario(),
    })
}
