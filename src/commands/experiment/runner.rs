//! Runs the pending runs of an experiment, several at once with --jobs, each with its share of
//! the worker threads.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use anyhow::{bail, Context, Result};
use evolution::config::EvolutionConfig;
use evolution::neat::population::Population;
use evolution::run::folder::RunFolder;
use evolution::study::compact_run;

use super::super::evolve::{cluster_run_id, run_in_folder, RunSetup};
use super::super::options::ClusterOptions;
use super::plan::{Planned, Step};
use super::progress::Progress;
use super::setup::Experiment;

/// Threads of each of `jobs` concurrent runs out of `total` (0: all cores): shares as equal as
/// possible, at least one each.
pub fn thread_shares(total: usize, jobs: usize) -> Vec<usize> {
    let jobs = jobs.max(1);
    if jobs == 1 {
        // One run at a time gets what `neatfield evolve` would: `total`, or all cores.
        return vec![total];
    }
    let total = if total == 0 {
        std::thread::available_parallelism().map_or(1, |n| n.get())
    } else {
        total
    };
    (0..jobs)
        .map(|k| (total / jobs + usize::from(k < total % jobs)).max(1))
        .collect()
}

/// Runs one planned run to its end on `threads` threads.
fn run_one(
    plan: &Planned,
    experiment: &Experiment,
    config: &EvolutionConfig,
    threads: usize,
    cluster: &ClusterOptions,
    compact: bool,
    progress: &Progress,
) -> Result<()> {
    let setup = match plan.step {
        Step::New => {
            let folder = RunFolder::create(&plan.dir, config, &experiment.run_info(plan.seed))?;
            RunSetup {
                folder,
                config: config.clone(),
                info: experiment.run_info(plan.seed),
                population: Population::new(config, plan.seed),
                resumed: false,
            }
        }
        Step::Resume(_) => RunSetup::resume(&plan.dir)?,
        Step::Done { .. } => return Ok(()),
    };
    // Each run has its own coordinator (run id and attempt), on the same workers.
    let coordinator = cluster.coordinator(cluster_run_id(&setup.folder, setup.info.seed), true)?;
    let bar = progress.start(
        &plan.name,
        setup.config.population.generations,
        setup.population.generation,
    );
    let result = run_in_folder(
        setup,
        threads,
        coordinator.as_ref(),
        |_, _| {},
        |record, line, _| progress.generation(&bar, record, line),
    );
    let result = result.and_then(|end| {
        if let Some(c) = coordinator {
            c.finish()?;
        }
        Ok(end)
    });
    let end = match result {
        Ok(end) => end,
        Err(e) => {
            progress.abandon(bar);
            return Err(e);
        }
    };
    let success = end.population.succeeded(&end.config);
    let champion = match &end.population.champion {
        Some(c) => format!(
            "champion with {} hidden fields and {} enabled couplings, total {:.4}",
            c.genome.hidden_count(),
            c.genome.enabled_count(),
            c.fitness.total
        ),
        None => "no champion".to_string(),
    };
    progress.finish(
        bar,
        success,
        &format!(
            "{} (seed {}): {} after {} generations ({:.1} s), {champion}",
            plan.name,
            plan.seed,
            if success { "success" } else { "no success" },
            end.population.generation + 1,
            end.elapsed_s
        ),
    );
    if compact {
        compact_run(&plan.dir, &end.config)
            .with_context(|| format!("cannot compact {}", plan.dir.display()))?;
    }
    Ok(())
}

/// How the pending runs are run.
pub struct Pool {
    /// Runs at once.
    pub jobs: usize,
    /// Threads in all (0: all cores).
    pub threads: usize,
    /// Whether each finished run is compacted.
    pub compact: bool,
}

/// Runs every planned run that is not done, `pool.jobs` at a time out of `pool.threads`
/// threads. After an error no further run starts; the running ones finish, then every error is
/// reported.
pub fn run_all(
    plans: &[Planned],
    experiment: &Experiment,
    config: &EvolutionConfig,
    pool: &Pool,
    cluster: &ClusterOptions,
    progress: &Progress,
) -> Result<()> {
    let (jobs, threads, compact) = (pool.jobs, pool.threads, pool.compact);
    let pending: Vec<&Planned> = plans
        .iter()
        .filter(|p| !matches!(p.step, Step::Done { .. }))
        .collect();
    let shares = thread_shares(threads, jobs.min(pending.len()).max(1));
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let errors = Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for &share in &shares {
            let (next, stop, errors, pending) = (&next, &stop, &errors, &pending);
            scope.spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let Some(plan) = pending.get(next.fetch_add(1, Ordering::Relaxed)) else {
                        break;
                    };
                    if let Err(e) =
                        run_one(plan, experiment, config, share, cluster, compact, progress)
                    {
                        stop.store(true, Ordering::Relaxed);
                        if let Ok(mut errors) = errors.lock() {
                            errors.push(format!("{}: {}", plan.name, crate::said_once(&e)));
                        }
                    }
                }
            });
        }
    });
    let errors = errors.into_inner().unwrap_or_default();
    if !errors.is_empty() {
        bail!("{}", errors.join("\n"));
    }
    Ok(())
}
