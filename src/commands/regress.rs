//! `neatfield regress`: a genome's controller on many random layouts with random human scripts,
//! every response judged by the oracle, summed up like the paper's Table 1. Exit status 1 if
//! any response is wrong.

use std::path::PathBuf;

use super::options::{ClusterOptions, EpisodeOptions, RobotOptions, SimulationOptions};
use anyhow::{bail, Result};
use jobs::genome_source::load_genome;
use jobs::regression::Regression;

/// Options of `neatfield regress`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Genome file in the neatfield format, or a built-in genome name (paper-fig5, minimal).
    #[arg(long, value_name = "FILE|NAME")]
    pub genome: String,
    /// Random layouts to run.
    #[arg(long, default_value_t = 100)]
    pub layouts: usize,
    /// Seed of the first layout (layout i uses seed + i, for its layout, script and noise).
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = super::options::parse_seed)]
    pub seed: u64,
    /// Print JSON: {"episodes": [...], "table": [...], "fluency": [...], "wrong": n}.
    #[arg(long)]
    pub json: bool,
    /// Record every episode with a wrong response or a failure to DIR/<scenario>.mcap.
    #[arg(long, value_name = "DIR")]
    pub record_failures: Option<PathBuf>,
    /// Record every episode to DIR/<scenario>.mcap.
    #[arg(long, value_name = "DIR")]
    pub record_all: Option<PathBuf>,
    #[command(flatten)]
    pub simulation: SimulationOptions,
    #[command(flatten)]
    pub episodes: EpisodeOptions,
    #[command(flatten)]
    pub robot: RobotOptions,
    #[command(flatten)]
    pub cluster: ClusterOptions,
    #[command(flatten)]
    pub task: super::options::TaskOption,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    if args.layouts == 0 {
        bail!("--layouts must be at least 1");
    }
    let genome = load_genome(&args.genome)?;
    let task = args.task.for_genome(&genome)?;
    let dnf = args.simulation.settings()?;
    let mut settings = args.episodes.settings(task)?;
    args.robot.apply(&mut settings.scene);
    let regression = Regression {
        task,
        genome,
        layouts: args.layouts,
        seed: args.seed,
        dnf,
        settings,
        record_all: args.record_all.clone(),
        record_failures: args.record_failures.clone(),
    };
    let scenarios = regression.scenarios()?;
    regression.create_folders()?;
    if args.record_all.is_some() && args.cluster.nats.is_some() {
        bail!("--record-all records every episode here: it cannot be used with --nats");
    }
    let coordinator = match args.record_all {
        Some(_) => None,
        None => args
            .cluster
            .coordinator(regression.cluster_run_id()?, args.json)?,
    };
    let outcome = regression.run(scenarios, coordinator)?;
    let recording_errors = &outcome.recording_errors;
    if args.record_all.is_some() || args.record_failures.is_some() {
        eprintln!(
            "recorded {} episode(s)",
            outcome.recorded - recording_errors.len()
        );
        for e in recording_errors {
            eprintln!("recording failed: {e}");
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&outcome.json())?);
    } else {
        print!("{}", outcome.text());
    }
    let (wrong, failures) = (outcome.wrong(), outcome.failures());
    if !recording_errors.is_empty() {
        bail!(
            "{} recording(s) could not be written",
            recording_errors.len()
        );
    }
    if wrong > 0 || !failures.is_empty() {
        bail!(
            "{wrong} wrong response(s) and {} failed episode(s) in {} layouts",
            failures.len(),
            args.layouts
        );
    }
    Ok(())
}
