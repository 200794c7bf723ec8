//! `neatfield bench`: evaluations per second under the paper protocol, or the physics scene's
//! speed on its reference episode (`--scene`).

use std::time::Instant;

use anyhow::{Context, Result};
use rayon::prelude::*;
use scenarios::Protocol;

use super::options::{DynamicsOptions, SimulationOptions};
use crate::genome_source::load_genome;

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
        return episodes(&args.simulation, &args.dynamics);
    }
    let mut protocol = Protocol::resolve(&args.protocol)?;
    protocol.settle_early.enabled |= args.settle_early;
    let settings = args.simulation.settings()?;
    let threads = rayon::current_num_threads();
    println!(
        "protocol `{}`, {} evaluations per measurement, {:?} convolution",
        protocol.name, args.evaluations, settings.convolution
    );
    for name in ["paper-fig5", "minimal"] {
        let spec = load_genome(name)?.architecture();
        let once =
            |seed: u64| scenarios::evaluate(&spec, &protocol, &settings, seed).map(|e| e.steps);
        once(0).with_context(|| format!("genome {name}"))?;
        let start = Instant::now();
        let mut steps = 0;
        for seed in 0..args.evaluations as u64 {
            steps += once(seed)?;
        }
        let single = start.elapsed().as_secs_f64();
        let start = Instant::now();
        (0..args.evaluations as u64)
            .into_par_iter()
            .try_for_each(|seed| once(seed).map(|_| ()))?;
        let parallel = start.elapsed().as_secs_f64();
        let n = args.evaluations as f64;
        println!(
            "  {name:<11} {:>4} fields, {:>5} steps/eval: 1 thread {:>8.1} eval/s ({:.3} ms/eval); {threads} threads {:>8.1} eval/s",
            spec.fields.len(),
            steps / args.evaluations as u64,
            n / single,
            1e3 * single / n,
            n / parallel
        );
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
    println!(
        "reference episode ({} s: arm, RG2, three frames, hand; {:.0} Hz x {} substeps), fastest of {runs}:",
        sim::benchmark::BENCHMARK_SECONDS,
        1.0 / defaults.physics.dt_s,
        defaults.physics.solver_iterations
    );
    for fidelity in fidelities {
        let mut settings = defaults.clone();
        settings.robot.dynamics = fidelity;
        let speed = sim::benchmark::measure_benchmark_episode(&settings, runs)
            .with_context(|| format!("the {fidelity} robot"))?;
        println!(
            "  {fidelity:<9} {:.0} physics steps/s, {:.1} us/step, {:.1}x real time on one thread",
            speed.steps_per_second,
            1e6 * speed.seconds_per_step,
            speed.real_time_factor
        );
    }
    Ok(())
}

/// Closed-loop episodes per second: the deployed genome on the embodied fitness's episodes.
fn episodes(simulation: &SimulationOptions, dynamics: &DynamicsOptions) -> Result<()> {
    let spec = load_genome("paper-fig5")?.architecture();
    let dnf = simulation.settings()?;
    let mut settings = sim::fitness::EmbodiedSettings::default();
    dynamics.apply(&mut settings.scene);
    let scenarios = settings.episodes.resolve(&settings.scene)?;
    let start = Instant::now();
    let mut simulated = 0.0;
    for (i, s) in scenarios.iter().enumerate() {
        let r = sim::fitness::run_scenario(&spec, &dnf, s, &settings, i as u64)?;
        simulated += r.outcome.report.sim_time_s;
    }
    let single = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let (_, results) = sim::fitness::embodied_fitness(&spec, &dnf, &scenarios, &settings, 0)?;
    let parallel = start.elapsed().as_secs_f64();
    let n = scenarios.len() as f64;
    println!(
        "{} episodes of the deployed genome ({:.1} simulated s on average, {} robot):",
        scenarios.len(),
        simulated / n,
        settings.scene.robot.dynamics
    );
    println!(
        "  1 thread {:.2} episodes/s ({:.3} s per episode, {:.0}x real time); {} threads {:.2} episodes/s",
        n / single,
        single / n,
        simulated / single,
        rayon::current_num_threads(),
        results.len() as f64 / parallel
    );
    println!(
        "  one embodied genome (all {} episodes): {:.2} s on 1 thread, {:.2} s on {} threads",
        scenarios.len(),
        single,
        parallel,
        rayon::current_num_threads()
    );
    Ok(())
}
