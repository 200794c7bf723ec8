//! `neatfield bench`: evaluations per second under the paper protocol, or the physics scene's
//! speed on its reference episode (`--scene`).

use anyhow::{Context, Result};

use super::options::{RobotOptions, SimulationOptions, TaskOption};
use jobs::genome_source::load_genome;

/// Options of `neatfield bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Evaluations per measurement.
    #[arg(long, default_value_t = 200)]
    pub evaluations: usize,
    /// Protocol to evaluate [default: the task's (packing: paper)].
    #[arg(long, value_name = "NAME|FILE")]
    pub protocol: Option<String>,
    /// Let settles stop early (the protocol's named faster variant).
    #[arg(long)]
    pub settle_early: bool,
    /// Measure the physics scene instead: the 20 s reference episode on one thread.
    #[arg(long)]
    pub scene: bool,
    /// Runs of the reference episode (the fastest is reported).
    #[arg(long, default_value_t = 5)]
    pub runs: usize,
    /// Measure closed-loop episodes instead: the deployed genome on the embodied fitness's
    /// episodes (eight Table 1 scenarios, 32 random layouts), one thread and all cores.
    #[arg(long, conflicts_with = "scene")]
    pub episodes: bool,
    #[command(flatten)]
    pub simulation: SimulationOptions,
    /// With --scene or --episodes: the robot's fidelity [default: --scene measures both,
    /// --episodes the multibody].
    #[command(flatten)]
    pub robot: RobotOptions,
    /// The task whose shipped genomes, protocol and episodes are measured (the scene's reference
    /// episode is packing's).
    #[command(flatten)]
    pub task: TaskOption,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    if args.scene {
        return scene(args.runs, &args.robot);
    }
    let task = args.task.task();
    // The task's first shipped genome is its deployed one (packing: paper-fig5).
    let genomes: Vec<&str> = task.genomes().iter().map(|(name, _)| *name).collect();
    if args.episodes {
        let name = genomes
            .first()
            .with_context(|| format!("task {} ships no genome", task.name()))?;
        let spec = load_genome(name)?.architecture();
        let mut settings = task.default_settings();
        args.robot.apply(&mut settings.scene);
        let dnf = args.simulation.settings()?;
        let speed = sim::episode_bench::measure_episodes(task, &spec, &dnf, &settings)?;
        print!("{}", speed.text());
        return Ok(());
    }
    let protocol_name = args
        .protocol
        .as_deref()
        .unwrap_or_else(|| task.default_protocol(false));
    let mut protocol = task.resolve_protocol(protocol_name)?;
    protocol.settle_early.enabled |= args.settle_early;
    let settings = args.simulation.settings()?;
    println!(
        "protocol `{}`, {} evaluations per measurement, {:?} convolution",
        protocol.name, args.evaluations, settings.convolution
    );
    for name in genomes {
        let spec = load_genome(name)?.architecture();
        let speed = jobs::bench::measure_evaluations(&spec, &protocol, &settings, args.evaluations)
            .with_context(|| format!("genome {name}"))?;
        println!("{}", speed.line(name));
    }
    Ok(())
}

/// The scene's speed on the reference episode, in each fidelity asked for (both by default).
fn scene(runs: usize, robot: &RobotOptions) -> Result<()> {
    let fidelities: Vec<sim::ArmDynamics> = match robot.dynamics {
        Some(d) => vec![d],
        None => sim::ArmDynamics::ALL.to_vec(),
    };
    let mut defaults = sim::SceneSettings::default();
    robot.apply(&mut defaults);
    println!("{}", sim::benchmark::heading(&defaults, runs));
    for fidelity in fidelities {
        let mut settings = defaults.clone();
        settings.robot.dynamics = fidelity;
        let speed = sim::benchmark::measure_benchmark_episode(&settings, runs)
            .with_context(|| format!("the {fidelity} robot"))?;
        println!("{}", speed.line(fidelity));
    }
    Ok(())
}
