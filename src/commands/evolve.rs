//! `neatfield evolve`: a NEAT-for-DNF run with the paper's configuration by default.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::{bail, Result};
use indicatif::{ProgressBar, ProgressStyle};
use jobs::champion_show::ChampionShow;
use jobs::config::Overrides;
use jobs::evaluator::{DEFAULT_EMBODIED_SHARE, DEFAULT_PREFILTER};
use jobs::names::cluster_run_id;
use jobs::{run_in_folder, NewRun, RunSetup};

use super::options::{ClusterOptions, EpisodeOptions, FitnessOption, SimulationOptions};

/// Options of `neatfield evolve`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Evolution configuration: a built-in preset (paper, embodied, authors-code) or a TOML file
    /// read over the preset of the fitness (evolution/paper.toml, or evolution/embodied.toml with
    /// --fitness embodied): missing keys keep the preset's values.
    #[arg(long, value_name = "NAME|FILE")]
    pub config: Option<PathBuf>,
    /// Seed of the run: the same seed gives the same run on any number of threads.
    #[arg(long, default_value_t = 1, allow_hyphen_values = true, value_parser = super::options::parse_seed)]
    pub seed: u64,
    /// Population size (overrides the configuration).
    #[arg(long)]
    pub population: Option<usize>,
    /// Largest number of generations (overrides the configuration). With --resume it extends
    /// the run: the result is exactly that of a run started with this limit.
    #[arg(long)]
    pub generations: Option<usize>,
    /// Before a run counts as a success, its candidate must also pass N further evaluations with
    /// other noise seeds (overrides stop.confirmation_evaluations; the paper: 0; an embodied
    /// run: 14, each with new random layouts).
    #[arg(long, value_name = "N")]
    pub confirm: Option<usize>,
    /// Evaluation protocol: a built-in name of the task's (packing: paper, paper-layouts,
    /// reference-code) or a protocol TOML file [default: the configuration's `protocol`, else
    /// the task's (packing: paper; with --fitness embodied: paper-layouts)].
    #[arg(long, value_name = "NAME|FILE")]
    pub protocol: Option<String>,
    /// Let the protocol's settles stop early (its named faster variant; changes scores slightly).
    #[arg(long)]
    pub settle_early: bool,
    /// What a genome is scored by: the abstract seven-objective evaluation, or closed-loop
    /// episodes (the eight Table 1 scenarios and 32 random layouts drawn for each evaluation)
    /// behind it as a pre-filter.
    #[arg(long, value_enum, default_value = "abstract")]
    pub fitness: FitnessOption,
    /// Embodied fitness: the abstract score every objective must reach before a genome runs
    /// episodes.
    #[arg(long, default_value_t = DEFAULT_PREFILTER)]
    pub prefilter: f64,
    /// Embodied fitness: the largest share of a generation's genomes that runs episodes (those
    /// that pass the pre-filter with the best abstract totals).
    #[arg(long, value_name = "SHARE", default_value_t = DEFAULT_EMBODIED_SHARE)]
    pub embodied_share: f64,
    /// Embodied fitness: a TOML file of embodied settings ([episodes], [weights], [oracle],
    /// [control], [scene]); missing keys keep the defaults. Kept in the run folder as embodied.toml.
    #[arg(long, value_name = "FILE")]
    pub embodied: Option<PathBuf>,
    /// Worker threads for evaluations (default: all cores).
    #[arg(long, value_parser = super::options::parse_threads)]
    pub threads: Option<usize>,
    /// Run folder (default: runs/<timestamp>-seed<N>).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Continue the run in DIR from its last checkpoint (its configuration, seed, protocol and
    /// settings are taken from the run folder).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["config", "seed", "population", "confirm", "out", "protocol", "settle_early", "settings", "no_noise", "convolution", "fitness", "prefilter", "embodied_share", "embodied", "task", "robot", "dynamics"])]
    pub resume: Option<PathBuf>,
    /// Record a closed-loop episode of every new best genome to DIR/champions/gen-NNNN.mcap
    /// (open them in Foxglove; recording does not change the run).
    #[arg(long)]
    pub record_champion: bool,
    /// The scenario recorded with --record-champion, or streamed with --live: a file or a
    /// built-in name of the run's task [default: the task's (packing: table1-s2l1)].
    #[arg(long, value_name = "FILE|NAME")]
    pub record_scenario: Option<String>,
    /// Serve a live view (Foxglove WebSocket) on ADDR [default: 127.0.0.1:8765]: after each
    /// generation that finds a new best genome, its episode on --record-scenario is run again
    /// and streamed at real time while the run goes on (the run is not changed).
    #[arg(
        long,
        value_name = "ADDR",
        num_args = 0..=1,
        require_equals = true,
        default_missing_value = logs::live::DEFAULT_ADDRESS
    )]
    pub live: Option<logs::LiveAddress>,
    /// Print only the final summary.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub simulation: SimulationOptions,
    #[command(flatten)]
    pub cluster: ClusterOptions,
    #[command(flatten)]
    pub task: super::options::TaskOption,
    #[command(flatten)]
    pub robot: super::options::RobotOptions,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    // The live view's port is taken first: a busy one must fail before a run folder is made.
    let live = args.live.map(super::options::start_live).transpose()?;
    let setup = match &args.resume {
        Some(dir) => {
            let mut setup = RunSetup::resume(dir)?;
            if let Some(limit) = args.generations {
                setup.extend_to(limit)?;
            }
            setup
        }
        None => {
            let fitness = args.fitness.into();
            let robot_given = args.robot.robot.is_some() || args.robot.dynamics.is_some();
            if args.fitness == FitnessOption::Abstract && (args.embodied.is_some() || robot_given) {
                bail!("--embodied, --robot and --dynamics set closed-loop episodes: they need --fitness embodied");
            }
            let task = args.task.task();
            let mut episodes = EpisodeOptions {
                embodied: args.embodied.clone(),
            }
            .settings(task)?;
            args.robot.apply(&mut episodes.scene);
            RunSetup::start(NewRun {
                task,
                seed: args.seed,
                fitness,
                config: args.config.clone(),
                overrides: Overrides {
                    population: args.population,
                    generations: args.generations,
                    confirm: args.confirm,
                },
                protocol: args.protocol.clone(),
                settle_early: args.settle_early,
                prefilter: args.prefilter,
                embodied_share: args.embodied_share,
                dnf: args.simulation.settings()?,
                episodes,
                episodes_file: args.embodied.clone(),
                out: args.out.clone(),
            })?
        }
    };
    // A new champion is shown in the episodes of the run's own settings.
    let mut show = ChampionShow::new(
        &setup,
        args.record_champion,
        args.record_scenario.as_deref(),
        live,
    )?;
    let interactive = std::io::stderr().is_terminal() && !args.quiet;
    let quiet = args.quiet;
    let heading = jobs::run_end::heading(&setup);
    let (generations, first) = (
        setup.config.population.generations,
        setup.population.generation,
    );
    // Made once the run is ready, so that an error before it leaves no bar on the screen.
    let bar: std::sync::OnceLock<ProgressBar> = std::sync::OnceLock::new();
    let coordinator = args
        .cluster
        .coordinator(cluster_run_id(&setup.folder, setup.info.seed), quiet)?;
    let end = run_in_folder(
        setup,
        args.threads.unwrap_or(0),
        coordinator.as_ref(),
        |protocol, threads| {
            if interactive {
                let b = ProgressBar::new(generations as u64);
                b.set_style(
                    ProgressStyle::with_template(
                        "{bar:30} gen {pos}/{len} {msg} [{elapsed_precise}]",
                    )
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
                );
                b.set_position(first as u64);
                let _ = bar.set(b);
            }
            if !quiet {
                eprintln!("{heading}, protocol `{protocol}`, {threads} threads)");
            }
        },
        |record, line, population| {
            match bar.get() {
                Some(bar) => {
                    bar.set_position(record.generation as u64 + 1);
                    bar.set_message(line.to_string());
                }
                None if !quiet => eprintln!("generation {:>3}: {line}", record.generation),
                None => {}
            }
            if let Some(file) = show.after_generation(population) {
                if !quiet {
                    let message = format!("recorded the new champion: {}", file.display());
                    match bar.get() {
                        Some(bar) => bar.println(message),
                        None => eprintln!("{message}"),
                    }
                }
            }
        },
    )?;
    if let Some(bar) = bar.get() {
        bar.finish_and_clear();
    }
    show.finish();
    if let Some(c) = coordinator {
        let dropped = c.finish()?;
        if !quiet && dropped.duplicates + dropped.stale > 0 {
            eprintln!(
                "cluster: {} repeated and {} stale result(s) dropped",
                dropped.duplicates, dropped.stale
            );
        }
    }
    print!("{}", end.text()?);
    Ok(())
}
