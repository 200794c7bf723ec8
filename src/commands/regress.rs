//! `neatfield regress`: a genome's controller on many random layouts with random human scripts,
//! every response judged by the oracle, summed up like the paper's Table 1. Exit status 1 if
//! any response is wrong.

use anyhow::{bail, Result};
use rayon::prelude::*;
use scenarios::oracle::{render_table1, table1};
use scenarios::{LayoutRules, Scenario};
use serde_json::json;
use sim::fitness::{run_scenario, EmbodiedSettings};

use super::episode::episode_json;
use super::options::SimulationOptions;
use crate::genome_source::load_genome;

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
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print JSON: {"episodes": [...], "table": [...], "wrong": n}.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub simulation: SimulationOptions,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    if args.layouts == 0 {
        bail!("--layouts must be at least 1");
    }
    let genome = load_genome(&args.genome)?;
    let spec = genome.architecture();
    let dnf = args.simulation.settings()?;
    let settings = EmbodiedSettings::default();
    let scenarios: Vec<Scenario> = (0..args.layouts as u64)
        .map(|i| Scenario::random(args.seed + i, &LayoutRules::default(), &settings.scene.hand))
        .collect::<Result<_, _>>()?;
    let results = scenarios
        .par_iter()
        .enumerate()
        .map(|(i, s)| run_scenario(&spec, &dnf, s, &settings, args.seed + i as u64))
        .collect::<Result<Vec<_>, _>>()?;
    let rows = table1(
        scenarios
            .iter()
            .zip(&results)
            .map(|(s, r)| (s.layout.clone(), r.judgement.clone())),
    );
    let wrong: usize = results.iter().map(|r| r.judgement.wrong).sum();
    let failures: Vec<String> = scenarios
        .iter()
        .zip(&results)
        .filter_map(|(s, r)| r.outcome.report.failure.as_ref().map(|f| format!("{}: {f}", s.name)))
        .collect();
    if args.json {
        let out = json!({
            "episodes": scenarios.iter().zip(&results).map(|(s, r)| episode_json(s, r)).collect::<Vec<_>>(),
            "table": rows,
            "wrong": wrong,
            "failures": failures,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        for (s, r) in scenarios.iter().zip(&results) {
            let mark = if r.judgement.wrong == 0 { "ok" } else { "WRONG" };
            println!(
                "{:<11} {:<22} responses {:>2}, wrong {}, packed {}/{}  {mark}",
                s.name,
                s.layout.to_string(),
                r.judgement.responses.len(),
                r.judgement.wrong,
                r.outcome.packed,
                s.layout.objects.len()
            );
            for resp in r.judgement.responses.iter().filter(|x| !x.correct) {
                println!("    {:.2} s: {}", resp.t, resp.reason.clone().unwrap_or_default());
            }
        }
        println!("{}", render_table1(&rows));
        for f in &failures {
            println!("episode failed: {f}");
        }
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
