//! `neatfield evaluate`: the seven-objective evaluation of one genome.

use anyhow::Result;
use scenarios::Protocol;
use serde_json::json;

use super::options::SimulationOptions;
use crate::genome_source::load_genome;

/// Options of `neatfield evaluate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Genome file in the neatfield format, or a built-in genome name (paper-fig5, minimal).
    #[arg(long, value_name = "FILE|NAME")]
    pub genome: String,
    /// Protocol: a built-in name (paper, paper-layouts, reference-code) or a protocol TOML file.
    #[arg(long, value_name = "NAME|FILE", default_value = scenarios::protocol::PAPER_PROTOCOL)]
    pub protocol: String,
    /// Seed of the field noise; the same seed gives the same scores.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Let settles stop early once the fields have converged (the protocol's named faster variant).
    #[arg(long)]
    pub settle_early: bool,
    /// Print JSON: {"protocol", "objectives", "total", "success", ...}.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub simulation: SimulationOptions,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let genome = load_genome(&args.genome)?;
    let mut protocol = Protocol::resolve(&args.protocol)?;
    if args.settle_early {
        protocol.settle_early.enabled = true;
    }
    let settings = args.simulation.settings()?;
    let evaluation = scenarios::evaluate(&genome.architecture(), &protocol, &settings, args.seed)?;
    if args.json {
        let out = json!({
            "protocol": evaluation.protocol,
            "objectives": evaluation.scores(),
            "objective_names": evaluation.objectives.iter().map(|o| o.name.clone()).collect::<Vec<_>>(),
            "total": evaluation.total,
            "success": evaluation.success,
            "seed": args.seed,
            "steps": evaluation.steps,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "protocol `{}`, seed {}, {} Euler steps",
        evaluation.protocol, args.seed, evaluation.steps
    );
    let threshold = protocol.success.threshold;
    for objective in &evaluation.objectives {
        let mark = if objective.score >= threshold {
            "ok"
        } else {
            "below"
        };
        println!("  {:<48} {:.4}  {mark}", objective.name, objective.score);
    }
    let rule = match protocol.success.rule {
        scenarios::protocol::SuccessRule::EveryObjective => {
            format!("every objective >= {threshold:.2}")
        }
        scenarios::protocol::SuccessRule::Total => format!("total >= {threshold:.2}"),
    };
    println!(
        "total {:.4}; success: {} ({rule})",
        evaluation.total,
        if evaluation.success { "yes" } else { "no" }
    );
    Ok(())
}
