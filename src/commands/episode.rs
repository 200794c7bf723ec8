//! `neatfield episode`: one closed-loop episode of a genome's controller in the physics scene,
//! judged by the task-logic oracle.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use scenarios::oracle::{Judgement, Response};
use scenarios::{Layout, LayoutRules, Scenario};
use serde_json::{json, Value};
use sim::fitness::{run_scenario, ScenarioResult};

use super::options::{hold_live, DynamicsOptions, EpisodeOptions, LiveOptions, SimulationOptions};
use super::scene::hand_script;
use crate::genome_source::load_genome;

/// Options of `neatfield episode`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Genome file in the neatfield format, or a built-in genome name (paper-fig5, minimal).
    #[arg(long, value_name = "FILE|NAME")]
    pub genome: String,
    /// A scenario file or a built-in name (table1-s1l0 ... table1-s2l2).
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
    pub dynamics: DynamicsOptions,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let overwrite = logs::output::Overwrite::from_force(args.force);
    // Before the work: an episode should not run only to find it cannot be recorded.
    if let Some(path) = &args.record {
        logs::output::check(path, overwrite)?;
    }
    let genome = load_genome(&args.genome)?;
    let dnf = args.simulation.settings()?;
    let mut settings = args.episodes.settings()?;
    args.dynamics.apply(&mut settings.scene);
    // A regression layout runs with the seed regress gave it unless --seed says otherwise.
    let seed = args
        .seed
        .or_else(|| args.scenario.as_deref().and_then(Scenario::regression_seed))
        .unwrap_or(1);
    let scenario = match (&args.scenario, &args.layout) {
        (Some(name), _) => Scenario::resolve(name)?,
        (None, Some(layout)) => {
            let rules = LayoutRules::default();
            let layout = if layout == "random" {
                Layout::random(seed, &rules)?
            } else {
                Layout::parse(layout, &rules).with_context(|| format!("--layout {layout}"))?
            };
            let script = hand_script(&args.script, seed, &layout, &settings.scene)?;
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
            run_scenario(&genome.architecture(), &dnf, &scenario, &settings, seed)?,
            None,
        )
    } else {
        let inputs = logs::EpisodeInputs {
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
        let recorded = match (&live, file) {
            (Some(server), file) => {
                let live = logs::Live {
                    server: server.clone(),
                    speed,
                    cancel: None,
                };
                logs::episode::run_live_into(&inputs, live, file)
            }
            (None, Some((file, path))) => {
                logs::episode::record_scenario_to_file(&inputs, file, path)
            }
            (None, None) => unreachable!("an episode without a recording runs above"),
        };
        // Live only, there is no file to report.
        let recording = args.record.as_ref().map(|_| recorded.recording);
        match recorded.result {
            Ok(result) => (result, recording),
            Err(e) => {
                // The file holds the episode up to the error; say so before failing.
                if let Some(Ok(stats)) = &recording {
                    report_recording(stats);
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
        print_episode(&scenario, &result);
    }
    match recording {
        Some(Ok(stats)) => report_recording(&stats),
        Some(Err(e)) => return Err(e.into()),
        None => {}
    }
    if let Some(server) = &live {
        hold_live(server);
    }
    Ok(())
}

/// Says where the recording is (on stderr, so `--json` output stays clean).
fn report_recording(stats: &logs::RecordingStats) {
    eprintln!(
        "recorded {} ({:.1} MB, {} messages, {:.2} s)",
        stats.path.display(),
        stats.bytes as f64 / 1e6,
        stats.messages,
        stats.duration_s
    );
}

/// A position in cm of object `k`, or null.
fn position(scenario: &Scenario, k: Option<usize>) -> Value {
    k.and_then(|k| scenario.layout.objects.get(k))
        .map_or(Value::Null, |o| json!(o.p))
}

/// One response in the documented JSON shape (positions in cm, not indices).
pub fn response_json(scenario: &Scenario, r: &Response) -> Value {
    json!({
        "t": r.t,
        "human_target": position(scenario, r.human_target),
        "expected": r.expected,
        "robot": r.robot,
        "object": position(scenario, r.object),
        "correct": r.correct,
        "reason": r.reason,
    })
}

/// The documented JSON of an episode.
pub fn episode_json(scenario: &Scenario, result: &ScenarioResult) -> Value {
    let j: &Judgement = &result.judgement;
    json!({
        "scenario": scenario.name,
        "layout": scenario.layout.to_string(),
        "responses": j.responses.iter().map(|r| response_json(scenario, r)).collect::<Vec<_>>(),
        "counts": j.counts,
        "wrong": j.wrong,
        "fitness": result.fitness,
        "fluency": result.fluency,
        "packed": result.outcome.packed,
        "failure": result.outcome.report.failure,
        "skill_failures": result.outcome.report.skill_failures().iter()
            .map(|(t, skill, reason)| json!({"t": t, "skill": skill, "reason": reason}))
            .collect::<Vec<_>>(),
        "robot_hand_contacts": result.outcome.report.robot_hand_contacts,
        "min_robot_hand_distance_m": result.outcome.report.min_robot_hand_distance_m,
        "sim_time_s": result.outcome.report.sim_time_s,
        "wall_time_s": result.outcome.report.wall_time_s,
    })
}

fn print_episode(scenario: &Scenario, result: &ScenarioResult) {
    println!("scenario {}: layout {}", scenario.name, scenario.layout);
    let p = |k: Option<usize>| match position(scenario, k) {
        Value::Null => "-".to_string(),
        v => format!("{v} cm"),
    };
    // Columns and their meaning: `episode --help` (super::legend::EPISODE).
    for r in &result.judgement.responses {
        println!(
            "{:>7.2} s  human -> {:<7} task asks {:<14} robot {:<36} {}{}",
            r.t,
            p(r.human_target),
            format!("{:?}", r.expected).to_lowercase(),
            super::legend::robot_did(r, &p(r.object)),
            if r.correct { "ok" } else { "WRONG" },
            r.reason
                .as_ref()
                .map(|s| format!(": {s}"))
                .unwrap_or_default()
        );
    }
    let c = &result.judgement.counts;
    println!(
        "robot cooperative {}, robot complementary {}, human small {}, robot inhibitory {}; wrong {}",
        c.robot_cooperative, c.robot_complementary, c.human_small, c.robot_inhibitory, result.judgement.wrong
    );
    let f = &result.fitness;
    println!(
        "fitness {:.3} (correct {:.3}, packed {:.3}, safety {:.3}, time {:.3}, promptness {:.3}); {} of {} frames packed",
        f.total,
        f.correctness,
        f.packed,
        f.safety,
        f.time,
        f.promptness,
        result.outcome.packed,
        scenario.layout.objects.len()
    );
    match &result.fluency {
        Some(fluency) => println!("fluency: {fluency}"),
        None => println!("fluency: not measured (the record spans no time)"),
    }
    let report = &result.outcome.report;
    println!(
        "{:.2} s simulated in {:.3} s{}",
        report.sim_time_s,
        report.wall_time_s,
        report
            .failure
            .as_ref()
            .map(|f| format!("; FAILED: {f}"))
            .unwrap_or_default()
    );
}
