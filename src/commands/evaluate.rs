//! `neatfield evaluate`: the seven-objective evaluation of one genome.

use anyhow::{Context, Result};

use evolution::run::folder::{ScoredBy, SCORED_BY_KEY};
use evolution::study::PROTOCOL_FILE;

use super::options::SimulationOptions;
use jobs::genome_source::load_genome;

/// Options of `neatfield evaluate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Genome file in the neatfield format, or a built-in genome name (paper-fig5, minimal).
    #[arg(long, value_name = "FILE|NAME")]
    pub genome: String,
    /// Protocol: a built-in name of the genome's task (packing: paper, paper-layouts,
    /// reference-code) or a protocol TOML file [default: the one that scored a run's
    /// champion.json, else the task's (packing: paper)].
    #[arg(long, value_name = "NAME|FILE")]
    pub protocol: Option<String>,
    /// Seed of the field noise; the same seed gives the same scores [default: the one that
    /// scored a run's champion.json, else 0].
    #[arg(long, allow_hyphen_values = true, value_parser = super::options::parse_seed)]
    pub seed: Option<u64>,
    /// Let settles stop early once the fields have converged (the protocol's named faster variant).
    #[arg(long)]
    pub settle_early: bool,
    /// Print JSON: {"protocol", "objectives", "total", "success", ...}.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub simulation: SimulationOptions,
    #[command(flatten)]
    pub task: super::options::TaskOption,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let genome = load_genome(&args.genome)?;
    let task = args.task.for_genome(&genome)?;
    let scored = ScoredBy::of(&genome).transpose().with_context(|| {
        format!(
            "{}: `{SCORED_BY_KEY}` does not say what scored the genome",
            args.genome
        )
    })?;
    let simulation_given = args.simulation.given();
    let from_champion = scored.as_ref().filter(|_| {
        args.seed.is_none() && args.protocol.is_none() && !simulation_given && !args.settle_early
    });
    let (protocol_name, seed, settings, settle_early) = match from_champion {
        Some(s) => {
            eprintln!(
                "scored as in its run ({} of {}): protocol `{}`, noise seed {}{}",
                SCORED_BY_KEY,
                args.genome,
                s.protocol,
                s.noise_seed,
                if s.fitness.is_embodied() {
                    "; the run's total also counted episodes, which evaluate does not run"
                } else {
                    ""
                }
            );
            // The run's own copy of its protocol, when champion.json is still in its folder.
            let kept = std::path::Path::new(&args.genome).with_file_name(PROTOCOL_FILE);
            let protocol = if kept.is_file() {
                kept.display().to_string()
            } else {
                s.protocol.clone()
            };
            (protocol, s.noise_seed, s.settings, s.settle_early)
        }
        None => (
            args.protocol
                .clone()
                .unwrap_or_else(|| task.default_protocol(false).to_string()),
            args.seed.unwrap_or(0),
            args.simulation.settings()?,
            args.settle_early,
        ),
    };
    let mut protocol = task.resolve_protocol(&protocol_name)?;
    if settle_early {
        protocol.settle_early.enabled = true;
    }
    let evaluation = scenarios::evaluate(&genome.architecture(), &protocol, &settings, seed)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&evaluation.json(seed))?);
    } else {
        print!("{}", evaluation.text(&protocol.success, seed));
    }
    Ok(())
}
