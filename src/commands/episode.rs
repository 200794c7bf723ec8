//! `neatfield episode`: one closed-loop episode of a genome's controller in the physics scene,
//! judged by the task-logic oracle.

use std::path::PathBuf;

use anyhow::{bail, Result};
use scenarios::Scenario;
use sim::episode_report::{episode_json, episode_text};
use sim::fitness::run_scenario;

use super::options::{
    hold_live, EpisodeOptions, LiveOptions, RobotOptions, SimulationOptions, TaskOption,
};
use super::scene::{hand_script, layout};
use jobs::genome_source::load_genome;

/// Options of `neatfield episode`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Genome file in the neatfield format, or a built-in genome name (paper-fig5, minimal).
    #[arg(long, value_name = "FILE|NAME")]
    pub genome: String,
    /// A scenario file or a built-in name of the genome's task (packing: table1-s1l0 ...
    /// table1-s2l2), or random-N.
    #[arg(long, value_name = "FILE|NAME", conflicts_with_all = ["layout", "script"])]
    pub scenario: Option<String>,
    /// Frames on the table ("s:10,l:30,s:50" or "random"), with --script.
    #[arg(long, value_name = "LAYOUT|random")]
    pub layout: Option<String>,
    /// The hand's script with --layout: a JSON or TOML file, "random" or "none".
    #[arg(long, value_name = "FILE|random|none", default_value = "random")]
    pub script: String,
    /// Seed of the field noise and of random layouts and scripts [default: 1, or N for the
    /// scenario random-N, so that a layout `neatfield regress` names runs as it did there].
    #[arg(long)]
    pub seed: Option<u64>,
    /// Print JSON: {"responses", "counts", "fitness", "packed", "sim_time_s", "wall_time_s"}.
    #[arg(long)]
    pub json: bool,
    /// Record the episode to a new MCAP file (open it in Foxglove; see `neatfield replay`). An
    /// existing file or a missing folder is refused before the episode runs.
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
    /// With --record: replace the file if it exists.
    #[arg(long, requires = "record")]
    pub force: bool,
    #[command(flatten)]
    pub live: LiveOptions,
    #[command(flatten)]
    pub simulation: SimulationOptions,
    #[command(flatten)]
    pub episodes: EpisodeOptions,
    #[command(flatten)]
    pub robot: RobotOptions,
    #[command(flatten)]
    pub task: TaskOption,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let overwrite = logs::output::Overwrite::from_force(args.force);
    // Before the work: an episode should not run only to find it cannot be recorded.
    if let Some(path) = &args.record {
        logs::output::check(path, overwrite)?;
    }
    let genome = load_genome(&args.genome)?;
    let task = args.task.for_genome(&genome)?;
    let dnf = args.simulation.settings()?;
    let mut settings = args.episodes.settings(task)?;
    args.robot.apply(&mut settings.scene);
    // A regression layout runs with the seed regress gave it unless --seed says otherwise.
    let seed = args
        .seed
        .or_else(|| args.scenario.as_deref().and_then(Scenario::regression_seed))
        .unwrap_or(1);
    let scenario = match (&args.scenario, &args.layout) {
        (Some(name), _) => task.resolve_scenario(name)?,
        (None, Some(text)) => {
            let layout = layout(text, seed)?;
            let script = hand_script(task, &args.script, seed, &layout, &settings.scene)?;
            Scenario {
                name: format!("{layout}"),
                layout,
                script,
            }
        }
        (None, None) => bail!("give --scenario, or --layout with --script"),
    };
    let speed = args.live.speed()?;
    let live = args.live.start()?;
    let (result, recording) = if args.record.is_none() && live.is_none() {
        (
            run_scenario(
                task,
                &genome.architecture(),
                &dnf,
                &scenario,
                &settings,
                seed,
            )?,
            None,
        )
    } else {
        let inputs = logs::EpisodeInputs {
            task,
            genome,
            scenario: scenario.clone(),
            dnf,
            settings,
            seed,
        };
        // Created now, before the episode: a file that appeared since the check is refused
        // here, not after the episode.
        let file = match &args.record {
            Some(path) => Some((logs::output::create(path, overwrite)?, path.as_path())),
            None => None,
        };
        let live = live.as_ref().map(|server| logs::Live {
            server: server.clone(),
            speed,
            cancel: None,
        });
        let recorded = logs::episode::run_live_into(&inputs, live, file);
        // Live only, there is no file to report.
        let recording = args.record.as_ref().map(|_| recorded.recording);
        match recorded.result {
            Ok(result) => (result, recording),
            Err(e) => {
                // The file holds the episode up to the error; say so before failing.
                if let Some(Ok(stats)) = &recording {
                    eprintln!("{stats}");
                }
                return Err(e.into());
            }
        }
    };
    if let Some(server) = &live {
        eprintln!(
            "live view: the episode is over ({} viewer(s) connected)",
            server.clients()
        );
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&episode_json(&scenario, &result))?
        );
    } else {
        print!("{}", episode_text(task, &scenario, &result));
    }
    match recording {
        // On stderr, so `--json` output stays clean.
        Some(Ok(stats)) => eprintln!("{stats}"),
        Some(Err(e)) => return Err(e.into()),
        None => {}
    }
    if let Some(server) = &live {
        hold_live(server);
    }
    Ok(())
}
