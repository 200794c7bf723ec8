//! `neatfield regress`: a genome's controller on many random layouts with random human scripts,
//! every response judged by the oracle, summed up like the paper's Table 1. Exit status 1 if
//! any response is wrong.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use rayon::prelude::*;
use scenarios::fluency::{fluency_rows, render_fluency_table};
use scenarios::oracle::{render_table1, table1};
use scenarios::{LayoutRules, Scenario};
use serde_json::json;
use sim::fitness::ScenarioResult;
use sim::runner::{EpisodeJob, EpisodeRunner, LocalRunner};
use sim::SceneError;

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
    /// Print JSON: {"episodes": [...], "table": [...], "wrong": n}.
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
    let spec = genome.architecture();
    let dnf = args.simulation.settings()?;
    let mut settings = args.episodes.settings()?;
    args.dynamics.apply(&mut settings.scene);
    let scenarios: Vec<Scenario> = (0..args.layouts as u64)
        .map(|i| Scenario::random(args.seed + i, &LayoutRules::default(), &settings.scene.hand))
        .collect::<Result<_, _>>()?;
    for dir in [&args.record_all, &args.record_failures]
        .into_iter()
        .flatten()
    {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let inputs = |i: usize, s: &Scenario| logs::EpisodeInputs {
        genome: genome.clone(),
        scenario: s.clone(),
        dnf,
        settings: settings.clone(),
        seed: args.seed + i as u64,
    };
    if args.record_all.is_some() && args.cluster.nats.is_some() {
        bail!("--record-all records every episode here: it cannot be used with --nats");
    }
    let runs: Vec<(Result<ScenarioResult, SceneError>, Option<String>)> = match &args.record_all {
        Some(dir) => scenarios
            .par_iter()
            .enumerate()
            .map(|(i, s)| {
                let run = logs::record_scenario(&inputs(i, s), &recording_path(dir, s));
                (run.result, run.recording.err().map(|e| e.to_string()))
            })
            .collect(),
        None => {
            // The run id tells this regression apart from others sharing the cluster, also from
            // the same regression started twice (a regression is never resumed).
            let started = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos());
            let id = serde_json::to_vec(&(
                "regress",
                std::process::id(),
                started,
                genome.to_json_value(),
                args.seed,
                args.layouts,
                &dnf,
                &settings,
            ))?;
            let coordinator = args
                .cluster
                .coordinator(cluster::coordinator::run_id(&id), args.json)?;
            let runner: &dyn EpisodeRunner = match &coordinator {
                Some(c) => c,
                None => &LocalRunner,
            };
            let jobs: Vec<EpisodeJob> = scenarios
                .iter()
                .enumerate()
                .map(|(i, s)| EpisodeJob {
                    spec: &spec,
                    dnf: &dnf,
                    scenario: s,
                    settings: &settings,
                    seed: args.seed + i as u64,
                })
                .collect();
            let results = runner
                .run_episodes(&jobs)
                .map_err(|e| anyhow::anyhow!("{e}"))?;
            if let Some(c) = coordinator {
                c.finish()?;
            }
            results.into_iter().map(|r| (r, None)).collect()
        }
    };
    let mut recording_errors: Vec<String> = Vec::new();
    let mut results = Vec::with_capacity(runs.len());
    for (result, error) in runs {
        results.push(result?);
        recording_errors.extend(error);
    }
    let mut recorded = if args.record_all.is_some() {
        results.len()
    } else {
        0
    };
    if let Some(dir) = &args.record_failures {
        let again: Vec<Option<String>> = scenarios
            .par_iter()
            .zip(&results)
            .enumerate()
            .filter(|(_, (_, r))| r.judgement.wrong > 0 || r.outcome.report.failure.is_some())
            .filter(|(_, (s, _))| {
                args.record_all.as_deref() != Some(dir.as_path())
                    || !recording_path(dir, s).exists()
            })
            .map(|(i, (s, _))| {
                logs::record_scenario(&inputs(i, s), &recording_path(dir, s))
                    .recording
                    .err()
                    .map(|e| e.to_string())
            })
            .collect();
        recorded += again.len();
        recording_errors.extend(again.into_iter().flatten());
    }
    if args.record_all.is_some() || args.record_failures.is_some() {
        eprintln!("recorded {} episode(s)", recorded - recording_errors.len());
        for e in &recording_errors {
            eprintln!("recording failed: {e}");
        }
    }
    let rows = table1(
        scenarios
            .iter()
            .zip(&results)
            .map(|(s, r)| (s.layout.clone(), r.judgement.clone())),
    );
    let fluency = fluency_rows(
        scenarios
            .iter()
            .zip(&results)
            .map(|(s, r)| (s.layout.clone(), r.fluency)),
    );
    let wrong: usize = results.iter().map(|r| r.judgement.wrong).sum();
    let failures: Vec<String> = scenarios
        .iter()
        .zip(&results)
        .filter_map(|(s, r)| {
            r.outcome
                .report
                .failure
                .as_ref()
                .map(|f| format!("{}: {f}", s.name))
        })
        .collect();
    // Frames left at the end of an episode (time limit, a frame dropped, a failure): no verdict
    // need be wrong, but the task is not done.
    let unfinished: Vec<&str> = scenarios
        .iter()
        .zip(&results)
        .filter(|(s, r)| r.outcome.packed < s.layout.objects.len())
        .map(|(s, _)| s.name.as_str())
        .collect();
    if args.json {
        let out = json!({
            "unfinished": unfinished,
            "episodes": scenarios.iter().zip(&results).map(|(s, r)| episode_json(s, r)).collect::<Vec<_>>(),
            "table": rows,
            "fluency": fluency,
            "wrong": wrong,
            "failures": failures,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        for (s, r) in scenarios.iter().zip(&results) {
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
        print_skill_failures(&results);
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

/// Where an episode's recording goes: DIR/<scenario name>.mcap.
fn recording_path(dir: &Path, scenario: &Scenario) -> PathBuf {
    let name: String = scenario
        .name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    dir.join(format!("{name}.mcap"))
}
