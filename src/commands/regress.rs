//! `neatfield regress`: a genome's controller on many random layouts with random human scripts,
//! every response judged by the oracle, summed up like the paper's Table 1. Exit status 1 if
//! any response is wrong.

use std::path::PathBuf;

use anyhow::{bail, Result};
use jobs::regression::Regression;
use scenarios::fluency::render_fluency_table;
use scenarios::oracle::render_table1;
use serde_json::json;
use sim::fitness::ScenarioResult;

use super::episode::episode_json;
use super::options::{ClusterOptions, DynamicsOptions, EpisodeOptions, SimulationOptions};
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
    pub dynamics: DynamicsOptions,
    #[command(flatten)]
    pub cluster: ClusterOptions,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    if args.layouts == 0 {
        bail!("--layouts must be at least 1");
    }
    let genome = load_genome(&args.genome)?;
    let dnf = args.simulation.settings()?;
    let mut settings = args.episodes.settings()?;
    args.dynamics.apply(&mut settings.scene);
    let regression = Regression {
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
    let (scenarios, results) = (&outcome.scenarios, &outcome.results);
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
    let rows = outcome.table();
    let fluency = outcome.fluency();
    let wrong = outcome.wrong();
    let failures = outcome.failures();
    let unfinished = outcome.unfinished();
    if args.json {
        let out = json!({
            "unfinished": unfinished,
            "episodes": scenarios.iter().zip(results).map(|(s, r)| episode_json(s, r)).collect::<Vec<_>>(),
            "table": rows,
            "fluency": fluency,
            "wrong": wrong,
            "failures": failures,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        for (s, r) in scenarios.iter().zip(results) {
            let mark = if r.judgement.wrong == 0 {
                "ok"
            } else {
                "WRONG"
            };
            println!(
                "{:<11} {:<22} responses {:>2} ({}), wrong {}, packed {}/{}  {mark}",
                s.name,
                s.layout.to_string(),
                r.judgement.responses.len(),
                super::legend::response_kinds(&r.judgement),
                r.judgement.wrong,
                r.outcome.packed,
                s.layout.objects.len()
            );
            for resp in r.judgement.responses.iter().filter(|x| !x.correct) {
                println!(
                    "    {:.2} s: {}",
                    resp.t,
                    resp.reason.clone().unwrap_or_default()
                );
            }
        }
        println!("{}", render_table1(&rows));
        println!("fluency (mean ± sd per configuration; docs/fluency.md):");
        println!("{}", render_fluency_table(&fluency));
        print_skill_failures(results);
        if !unfinished.is_empty() {
            println!(
                "episodes that ended with frames left: {} ({})",
                unfinished.len(),
                unfinished.join(", ")
            );
        }
        for f in &failures {
            println!("episode failed: {f}");
        }
    }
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

/// How often the robot's skills failed (a frame dropped, a grip lost): physics trouble that the
/// controller then has to recover from, reported apart from the oracle's verdicts.
fn print_skill_failures(results: &[ScenarioResult]) {
    let mut by_skill: std::collections::BTreeMap<&str, usize> = Default::default();
    let mut episodes = 0;
    for r in results {
        let failures = r.outcome.report.skill_failures();
        episodes += usize::from(!failures.is_empty());
        for (_, skill, _) in failures {
            *by_skill.entry(skill).or_default() += 1;
        }
    }
    if episodes > 0 {
        let list: Vec<String> = by_skill.iter().map(|(s, n)| format!("{s} {n}")).collect();
        println!(
            "robot skill failures in {episodes} of {} episodes: {}",
            results.len(),
            list.join(", ")
        );
    }
}
