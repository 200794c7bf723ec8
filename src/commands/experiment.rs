//! `neatfield experiment`: many independent runs of one configuration, each a full run folder
//! inside the experiment folder, resumable; then summary.json, summary.md and the figures.

mod compare;
mod progress;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use evolution::study::SUMMARY_MD;
use jobs::config::Overrides;
use jobs::experiment::lines::{self, PlanCounts};
use jobs::experiment::{self as experiments, ExperimentOptions, Pool};

use super::options::{ClusterOptions, FitnessOption, SimulationOptions};
use progress::Progress;

/// Options of `neatfield experiment`. Options left out of a later invocation on the same folder
/// take the folder's values; seed, fitness, protocol, settings and configuration cannot change
/// (the generation limit and the number of runs can).
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Number of runs (default: the folder's, else the paper's 100).
    #[arg(long)]
    pub runs: Option<usize>,
    /// Experiment seed: run i gets seed seed + i, the same as `evolve --seed <seed + i>` (default: the folder's, else 1).
    #[arg(long, allow_hyphen_values = true, value_parser = super::options::parse_seed)]
    pub seed: Option<u64>,
    /// Evolution configuration: a built-in preset (paper, embodied, authors-code) or a TOML
    /// file (default: the folder's, else the paper's).
    #[arg(long, value_name = "NAME|FILE")]
    pub config: Option<PathBuf>,
    /// Population size (overrides the configuration).
    #[arg(long)]
    pub population: Option<usize>,
    /// Largest number of generations (overrides the configuration; may change between
    /// invocations: finished runs below a raised limit resume).
    #[arg(long)]
    pub generations: Option<usize>,
    /// Confirmation evaluations of a successful candidate (overrides the configuration).
    #[arg(long, value_name = "N")]
    pub confirm: Option<usize>,
    /// Evaluation protocol: built-in name (paper, paper-layouts, reference-code) or a protocol
    /// TOML file (default: the folder's, else paper; with --fitness embodied: paper-layouts).
    #[arg(long, value_name = "NAME|FILE")]
    pub protocol: Option<String>,
    /// Let the protocol's settles stop early.
    #[arg(long)]
    pub settle_early: bool,
    /// What genomes are scored by (default: the folder's, else abstract).
    #[arg(long, value_enum)]
    pub fitness: Option<FitnessOption>,
    /// Embodied fitness: the abstract score every objective must reach before episodes (0.75).
    #[arg(long)]
    pub prefilter: Option<f64>,
    /// Embodied fitness: the largest share of a generation's genomes that runs episodes (0.1).
    #[arg(long, value_name = "SHARE")]
    pub embodied_share: Option<f64>,
    /// Experiment folder (default: experiments/<timestamp>-seed<N>); give it again to resume.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Runs at once, each with its share of the threads.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    pub jobs: u64,
    /// Worker threads in all (default: all cores).
    #[arg(long, value_parser = super::options::parse_threads)]
    pub threads: Option<usize>,
    /// Print only the final summary.
    #[arg(long)]
    pub quiet: bool,
    /// Keep each finished run compact: final.json and zstd-compressed records instead of the
    /// checkpoint, which is what a study kept in a repository needs (summary, figures and resume
    /// read it; a failed run kept so cannot be extended). Finished runs already there are
    /// compacted too.
    #[arg(long)]
    pub compact: bool,
    /// Only write summary.json, summary.md and the figures of the experiment in --out from its
    /// run folders as they are now (runs not finished are listed as such); runs nothing.
    #[arg(long, requires = "out", conflicts_with_all = ["runs", "seed", "config", "population", "generations", "confirm", "protocol", "settle_early", "fitness", "prefilter", "embodied_share", "jobs", "threads"])]
    pub summarize: bool,
    /// Compare the studies in these experiment folders (two or more; a folder may hold only a
    /// summary.json) with each other and with the paper: success rate, generations, topology,
    /// speciation, with intervals and tests; writes comparison.md, comparison.json and
    /// comparison.png/svg into --out. Runs nothing.
    #[arg(long, value_name = "DIR", num_args = 2.., requires = "out", conflicts_with_all = ["summarize", "runs", "seed", "config", "population", "generations", "confirm", "protocol", "settle_early", "fitness", "prefilter", "embodied_share", "jobs", "threads", "compact"])]
    pub compare: Vec<PathBuf>,
    #[command(flatten)]
    pub simulation: SimulationOptions,
    #[command(flatten)]
    pub cluster: ClusterOptions,
    #[command(flatten)]
    pub task: super::options::TaskOption,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    if let (false, Some(out)) = (args.compare.is_empty(), &args.out) {
        return compare::compare(&args.compare, out);
    }
    if let (true, Some(dir)) = (args.summarize, &args.out) {
        if !dir.is_dir() {
            bail!("{} is not an experiment folder", dir.display());
        }
        return summarize(dir);
    }
    let dir = args.out.clone().unwrap_or_else(|| {
        jobs::names::default_experiment_dir(
            args.seed.unwrap_or(jobs::experiment::setup::DEFAULT_SEED),
        )
    });
    let options = ExperimentOptions {
        runs: args.runs,
        seed: args.seed,
        config: args.config.clone(),
        overrides: Overrides {
            population: args.population,
            generations: args.generations,
            confirm: args.confirm,
        },
        protocol: args.protocol.clone(),
        settle_early: args.settle_early,
        fitness: args.fitness.map(Into::into),
        prefilter: args.prefilter,
        embodied_share: args.embodied_share,
        settings: args
            .simulation
            .given()
            .then(|| args.simulation.settings())
            .transpose()?,
        task: args.task.task,
    };
    let (experiment, config) = experiments::resolve(&options, &dir)?;
    let plans = experiments::plan(&dir, &experiment, &config)?;
    experiment.save(&dir, &config)?;
    // Each run gets a coordinator of its own, with its own id.
    let cluster = args.cluster.coordinator_options(String::new(), true)?;
    let counts = PlanCounts::of(&plans);
    let interactive = std::io::stderr().is_terminal();
    let progress = Progress::new(
        plans.len(),
        counts.done,
        counts.successes,
        interactive,
        args.quiet,
    );
    progress.note(&lines::heading(
        &dir,
        &experiment,
        &config,
        &counts,
        args.jobs,
    ));
    for line in plans.iter().filter_map(lines::skipped_line) {
        progress.note(&line);
    }
    if args.compact {
        experiments::compact_finished(&plans, &config)?;
    }
    let result = experiments::run_all(
        &plans,
        &experiment,
        &config,
        &Pool {
            jobs: args.jobs as usize,
            threads: args.threads.unwrap_or(0),
            compact: args.compact,
            cluster,
        },
        &progress,
    );
    progress.clear();
    result?;
    summarize(&dir)
}

/// Writes summary.json, summary.md and the figures of the experiment in `dir`, and prints the
/// main figures.
pub fn summarize(dir: &Path) -> Result<()> {
    let (runs, summary) = jobs::experiment::summary::summarize(dir)?;
    let figures = figures::draw_experiment(dir, &runs, None)?;
    println!("{}", lines::summary_line(&summary));
    println!("summary: {}", dir.join(SUMMARY_MD).display());
    println!(
        "figures: {}",
        figures
            .iter()
            .map(|f| f.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}
