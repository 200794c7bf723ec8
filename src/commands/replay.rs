//! `neatfield replay`: a recorded episode read back and printed (scenario, genome, duration,
//! messages per topic, decisions, events, outcome), checked by running it again, plotted, or
//! played to a live Foxglove viewer. A file cut by a crash is read up to its last complete
//! message, with a warning saying how much was recovered.

use std::path::PathBuf;

use anyhow::{bail, Result};
use logs::output::{self, Overwrite};
use logs::timeline::{decision_changes, DecisionChange};
use logs::{check_recording, Completeness, Recording};
use serde_json::{json, Value};

/// Options of `neatfield replay`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The recording (`neatfield episode --record FILE.mcap`). A file cut by a crash is read up
    /// to its last complete message (`neatfield repair` writes it as a finished file).
    #[arg(value_name = "FILE.mcap")]
    pub file: PathBuf,
    /// Print JSON: {"file", "scenario", "genome", "duration_s", "topics", "decisions", "events", "outcome"}.
    #[arg(long)]
    pub json: bool,
    /// Run the episode again from the attached genome and scenario and compare; exit 1 unless
    /// the decisions and the outcome are identical (for a cut file: unless its decisions are
    /// the re-run's first ones; it has no outcome).
    #[arg(long)]
    pub check: bool,
    /// Draw the output field's activation over time (time x position, with its colour scale),
    /// the read-out's target and the robot's actions; PNG or SVG by the extension (an existing
    /// file is replaced).
    #[arg(long, value_name = "FILE.png|FILE.svg")]
    pub plot: Option<PathBuf>,
    /// --live: play the recording to a Foxglove viewer at real time (or --speed X).
    #[command(flatten)]
    pub live: super::options::LiveOptions,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    // The plot's path is checked first: a typo in it should not wait for a re-run.
    if let Some(plot) = &args.plot {
        figures::replay::Format::of(plot)?;
        output::check(plot, Overwrite::Allowed)?;
    }
    let recording = Recording::open(&args.file)?;
    warn_if_cut(&recording);
    let speed = args.live.speed()?;
    let live = args.live.start()?;
    let report = report_json(&recording)?;
    if args.json && !args.check {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else if !args.check {
        print_report(&report);
    }
    if let Some(plot) = &args.plot {
        figures::replay::heat_map(&recording, plot)?;
        eprintln!("plotted {}", plot.display());
    }
    if let Some(server) = &live {
        let sent = logs::live::play(&recording, server, speed)?;
        eprintln!(
            "live view: played {sent} messages ({} viewer(s) connected)",
            server.clients()
        );
        super::options::hold_live(server);
    }
    if args.check {
        let check = check_recording(&recording)?;
        let verdict = json!({
            "file": recording.path.display().to_string(),
            "identical": check.identical(),
            "prefix": check.prefix,
            "recorded_decisions": check.recorded_decisions,
            "rerun_decisions": check.rerun_decisions,
            "first_difference_s": check.first_difference.map(logs::time::seconds),
            "outcome_identical": (!check.prefix).then_some(check.outcome_identical),
            "outcome_difference": check.outcome_difference,
        });
        if args.json {
            println!("{}", serde_json::to_string_pretty(&verdict)?);
        } else if check.identical() && check.prefix {
            println!(
                "identical up to the cut: the {} recorded decisions are the first {} of the re-run's {} (the cut file has no outcome to compare)",
                check.recorded_decisions, check.recorded_decisions, check.rerun_decisions
            );
        } else if check.identical() {
            println!(
                "identical: {} decisions and the outcome match the recording",
                check.recorded_decisions
            );
        } else {
            println!("DIFFERENT: {verdict}");
        }
        if !check.identical() {
            bail!(
                "the re-run episode differs from {}",
                recording.path.display()
            );
        }
    }
    Ok(())
}

/// Says on stderr how much of a cut recording was recovered.
fn warn_if_cut(r: &Recording) {
    let limit = r
        .start_metadata()
        .and_then(|m| m.get("max_time_s"))
        .map(|s| format!(" (the episode could have run to {s} s)"))
        .unwrap_or_default();
    match &r.completeness {
        Completeness::Finished => {}
        Completeness::Cut(rec) => eprintln!(
            "warning: {} was not finished (no summary: the recording was cut); recovered {} messages of the cut file ({} of them from its last, half-written chunk; {} decisions); it ends at t = {:.3} s{limit}. `neatfield repair {} -o FIXED.mcap` writes it as a finished file",
            r.path.display(),
            rec.messages,
            rec.from_open_chunk,
            r.decisions.len(),
            rec.end_s(),
            r.path.display()
        ),
        Completeness::Rebuilt(rec) => eprintln!(
            "warning: {} was rebuilt from a cut recording: it holds the {} messages recovered ({} decisions); it ends at t = {:.3} s{limit}",
            r.path.display(),
            rec.messages,
            r.decisions.len(),
            rec.end_s()
        ),
    }
}

fn change_json(c: &DecisionChange) -> Value {
    let d = &c.decision;
    json!({
        "t": c.t,
        "target_cm": d.target_cm,
        "selected_frame": d.selected_frame,
        "intent": d.intent,
        "intent_frame": d.intent_frame,
        "skill": d.skill,
        "stage": d.stage,
    })
}

/// The recording as the documented JSON.
fn report_json(r: &Recording) -> Result<Value> {
    // A cut file has no `episode` record (it is written at the end).
    let meta = match r.recovery() {
        Some(_) => r.episode_metadata().ok(),
        None => Some(r.episode_metadata()?),
    };
    let completeness = match &r.completeness {
        Completeness::Finished => json!({"state": "finished"}),
        Completeness::Cut(rec) | Completeness::Rebuilt(rec) => json!({
            "state": if matches!(r.completeness, Completeness::Cut(_)) { "cut" } else { "rebuilt" },
            "recovered_messages": rec.messages,
            "from_open_chunk": rec.from_open_chunk,
            "ends_at_s": rec.end_s(),
            "cut_file_bytes": rec.file_bytes,
        }),
    };
    // In the order things happened (stable: simultaneous events keep the file's order); the
    // oracle's verdicts are logged at the end but say when each response was.
    let mut events: Vec<&logs::reader::EventLine> = r.events.iter().collect();
    events.sort_by(|a, b| a.at.total_cmp(&b.at));
    let inputs = r.inputs()?;
    let g = &inputs.genome;
    let fields: Vec<Value> = g
        .fields
        .iter()
        .map(|f| json!({"id": f.id, "role": f.role.as_str(), "h": f.h, "tau": f.tau}))
        .collect();
    let topics: serde_json::Map<String, Value> = r
        .topics
        .iter()
        .map(|(t, i)| {
            (
                t.clone(),
                json!({"schema": i.schema, "messages": i.messages, "bytes": i.bytes}),
            )
        })
        .collect();
    Ok(json!({
        "file": r.path.display().to_string(),
        "bytes": r.size(),
        "library": r.library,
        "scenario": {
            "name": inputs.scenario.name,
            "layout": inputs.scenario.layout.to_string(),
            "seed": inputs.seed,
            "script_actions": inputs.scenario.script.actions.len(),
        },
        "genome": {
            "fields": fields,
            "couplings": g.couplings.len(),
            "enabled_couplings": g.enabled_count(),
            "hidden": g.hidden_count(),
        },
        "duration_s": logs::time::seconds(r.log_time_range.1),
        "topics": topics,
        "decisions": decision_changes(r).iter().map(change_json).collect::<Vec<_>>(),
        "events": events.iter().map(|e| json!({"t": e.t, "at": e.at, "level": e.level, "source": e.source, "text": e.text})).collect::<Vec<_>>(),
        "outcome": meta,
        "completeness": completeness,
    }))
}

fn print_report(report: &Value) {
    let s = |v: &Value| {
        v.as_str()
            .map(str::to_string)
            .unwrap_or_else(|| v.to_string())
    };
    let sc = &report["scenario"];
    println!(
        "recording {} ({} bytes, {})",
        s(&report["file"]),
        report["bytes"],
        s(&report["library"])
    );
    println!(
        "scenario {}: layout {}, seed {}",
        s(&sc["name"]),
        s(&sc["layout"]),
        sc["seed"]
    );
    let g = &report["genome"];
    let fields: Vec<String> = g["fields"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|f| format!("nf{} {}", f["id"], s(&f["role"])))
                .collect()
        })
        .unwrap_or_default();
    println!(
        "genome: {} fields ({}), {} of {} couplings enabled",
        fields.len(),
        fields.join(", "),
        g["enabled_couplings"],
        g["couplings"]
    );
    println!(
        "duration {:.2} s",
        report["duration_s"].as_f64().unwrap_or(0.0)
    );
    println!("topics:");
    if let Some(topics) = report["topics"].as_object() {
        for (t, i) in topics {
            println!(
                "  {t:<20} {:<34} {:>6} messages",
                s(&i["schema"]),
                i["messages"]
            );
        }
    }
    println!("decisions:");
    for d in report["decisions"].as_array().into_iter().flatten() {
        let frame = |v: &Value| {
            if v.is_null() {
                "-".to_string()
            } else {
                v.to_string()
            }
        };
        let target = d["target_cm"]
            .as_f64()
            .map_or("-".to_string(), |t| format!("{t:.1} cm"));
        println!(
            "  {:>7.2} s  target {:<8} selected {:<2} {:<11} {:<2} skill {:<9} {}",
            d["t"].as_f64().unwrap_or(0.0),
            target,
            frame(&d["selected_frame"]),
            s(&d["intent"]),
            frame(&d["intent_frame"]),
            s(&d["skill"]),
            s(&d["stage"])
        );
    }
    println!("events:");
    for e in report["events"].as_array().into_iter().flatten() {
        if e["level"] != "debug" {
            println!("  [{}] {}", s(&e["source"]), s(&e["text"]));
        }
    }
    let o = &report["outcome"];
    if o.is_null() {
        println!(
            "outcome: not recorded (the file was cut at t = {:.3} s)",
            report["duration_s"].as_f64().unwrap_or(0.0)
        );
        return;
    }
    println!(
        "outcome: {}; fitness {}, packed {}, responses {}, wrong {}",
        s(&o["outcome"]),
        s(&o["fitness"]),
        s(&o["packed"]),
        s(&o["responses"]),
        s(&o["wrong"])
    );
    // Recordings from before the fluency metrics have none.
    if let Some(fluency) = o["fluency"]
        .as_str()
        .and_then(|text| serde_json::from_str::<scenarios::Fluency>(text).ok())
    {
        println!("fluency: {fluency}");
    }
}
