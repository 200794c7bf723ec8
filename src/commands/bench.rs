//! `neatfield bench`: evaluations per second under the paper protocol, or the physics scene's
//! speed on its reference episode (`--scene`).

use anyhow::{Context, Result};
use scenarios::Protocol;

use super::options::{DynamicsOptions, SimulationOptions};
use jobs::genome_source::load_genome;

/// Options of `neatfield bench`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Evaluations per measurement.
    #[arg(long, default_value_t = 200)]
    pub evaluations: usize,
    /// Protocol to evaluate.
    #[arg(long, value_name = "NAME|FILE", default_value = scenarios::protocol::PAPER_PROTOCOL)]
    pub protocol: String,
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
    pub dynamics: DynamicsOptions,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    if args.scene {
        return scene(args.runs, &args.dynamics);
    }
    if args.episodes {
        let spec = load_genome("paper-fig5")?.architecture();
        let mut settings = sim::fitness::EmbodiedSettings::default();
        args.dynamics.apply(&mut settings.scene);
        let dnf = args.simulation.settings()?;
        let speed = sim::episode_bench::measure_episodes(&spec, &dnf, &settings)?;
        print!("{}", speed.text());
        return Ok(());
    }
    let mut protocol = Protocol::resolve(&args.protocol)?;
    protocol.settle_early.enabled |= args.settle_early;
    let settings = args.simulation.settings()?;
    println!(
        "protocol `{}`, {} evaluations per measurement, {:?} convolution",
        protocol.name, args.evaluations, settings.convolution
    );
    for name in ["paper-fig5", "minimal"] {
        let spec = load_genome(name)?.architecture();
        let speed = jobs::bench::measure_evaluations(&spec, &protocol, &settings, args.evaluations)
            .with_context(|| format!("genome {name}"))?;
        println!("{}", speed.line(name));
    }
    Ok(())
}

/// The scene's speed on the reference episode, in each fidelity asked for (both by default).
fn scene(runs: usize, dynamics: &DynamicsOptions) -> Result<()> {
    let fidelities: Vec<sim::ArmDynamics> = match dynamics.dynamics {
        Some(d) => vec![d.into()],
        None => sim::ArmDynamics::ALL.to_vec(),
    };
    let defaults = sim::SceneSettings::default();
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
