//! Runs the pending runs of an experiment, several at once with --jobs, each with its share of
//! the worker threads.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use evolution::config::EvolutionConfig;
use evolution::run::folder::CHECKPOINT_FILE;
use evolution::run::records::GenerationRecord;
use evolution::study::compact_run;

use super::plan::{Planned, Step};
use super::setup::Experiment;
use crate::error::{said_once, JobsError};
use crate::names::cluster_run_id;
use crate::run::{run_in_folder, RunEnd};
use crate::setup::RunSetup;

/// Who hears how the runs of an experiment go (a progress display).
pub trait Progress: Sync {
    /// What it keeps of one running run.
    type Run: Send + Sync;
    /// A run starts at `generation` of at most `generations`.
    fn start(&self, name: &str, generations: usize, generation: usize) -> Self::Run;
    /// A run finished a generation; `line` reports it.
    fn generation(&self, run: &Self::Run, record: &GenerationRecord, line: &str);
    /// A run reached its end.
    fn finish(&self, run: Self::Run, plan: &Planned, end: &RunEnd);
    /// A run stopped with an error.
    fn abandon(&self, run: Self::Run);
}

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
fn run_one<P: Progress>(
    plan: &Planned,
    experiment: &Experiment,
    config: &EvolutionConfig,
    threads: usize,
    pool: &Pool,
    progress: &P,
) -> Result<(), JobsError> {
    let setup = match plan.step {
        Step::New => RunSetup::create(
            &plan.dir,
            config.clone(),
            experiment.run_info(plan.seed),
            None,
        )?,
        Step::Resume(_) => RunSetup::resume(&plan.dir)?,
        Step::Done { .. } => return Ok(()),
    };
    // Each run has its own coordinator (run id and attempt), on the same workers.
    let coordinator = match &pool.cluster {
        Some(options) => Some(cluster::Coordinator::connect(
            cluster::CoordinatorOptions {
                run: cluster_run_id(&setup.folder, setup.info.seed),
                quiet: true,
                ..options.clone()
            },
        )?),
        None => None,
    };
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
    progress.finish(bar, plan, &end);
    if pool.compact {
        compact_run(&plan.dir, &end.config).map_err(|source| JobsError::Compact {
            dir: plan.dir.clone(),
            source,
        })?;
    }
    Ok(())
}

/// Keeps every finished run of `plans` that still has its checkpoint compact.
pub fn compact_finished(plans: &[Planned], config: &EvolutionConfig) -> Result<(), JobsError> {
    for p in plans.iter().filter(|p| matches!(p.step, Step::Done { .. })) {
        if p.dir.join(CHECKPOINT_FILE).exists() {
            compact_run(&p.dir, config).map_err(|source| JobsError::Compact {
                dir: p.dir.clone(),
                source,
            })?;
        }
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
    /// Evaluation on a cluster's workers: the coordinators' options (each run gets its own id).
    pub cluster: Option<cluster::CoordinatorOptions>,
}

/// Runs every planned run that is not done, `pool.jobs` at a time out of `pool.threads`
/// threads. After an error no further run starts; the running ones finish, then every error is
/// reported.
pub fn run_all<P: Progress>(
    plans: &[Planned],
    experiment: &Experiment,
    config: &EvolutionConfig,
    pool: &Pool,
    progress: &P,
) -> Result<(), JobsError> {
    let (jobs, threads) = (pool.jobs, pool.threads);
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
                    if let Err(e) = run_one(plan, experiment, config, share, pool, progress) {
                        stop.store(true, Ordering::Relaxed);
                        if let Ok(mut errors) = errors.lock() {
                            errors.push(format!("{}: {}", plan.name, said_once(&e)));
                        }
                    }
                }
            });
        }
    });
    let errors = errors.into_inner().unwrap_or_default();
    if !errors.is_empty() {
        return Err(JobsError::Runs(errors));
    }
    Ok(())
}
