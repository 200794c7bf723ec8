//! What `neatfield replay` says of a recording: the documented JSON (scenario, genome, duration,
//! messages per topic, decisions, events, outcome, completeness), the same as text, and the
//! warning for a file cut by a crash. Built here, so the command line only prints it.

use std::fmt::Write;

use serde_json::{json, Value};

use crate::error::ReadError;
use crate::reader::{Completeness, EventLine, Recording};
use crate::timeline::{decision_changes, DecisionChange};

/// On stderr before the report: how much of a cut or rebuilt recording was recovered; none
/// for a finished one.
pub fn cut_warning(r: &Recording) -> Option<String> {
    let limit = r
        .start_metadata()
        .and_then(|m| m.get("max_time_s"))
        .map(|s| format!(" (the episode could have run to {s} s)"))
        .unwrap_or_default();
    match &r.completeness {
        Completeness::Finished => None,
        Completeness::Cut(rec) => Some(format!(
            "warning: {} was not finished (no summary: the recording was cut); recovered {} messages of the cut file ({} of them from its last, half-written chunk; {} decisions); it ends at t = {:.3} s{limit}. `neatfield repair {} -o FIXED.mcap` writes it as a finished file",
            r.path.display(),
            rec.messages,
            rec.from_open_chunk,
            r.decisions.len(),
            rec.end_s(),
            r.path.display()
        )),
        Completeness::Rebuilt(rec) => Some(format!(
            "warning: {} was rebuilt from a cut recording: it holds the {} messages recovered ({} decisions); it ends at t = {:.3} s{limit}",
            r.path.display(),
            rec.messages,
            r.decisions.len(),
            rec.end_s()
        )),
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

/// The recording as the documented JSON (`neatfield replay --json`).
pub fn report_json(r: &Recording) -> Result<Value, ReadError> {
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
    let mut events: Vec<&EventLine> = r.events.iter().collect();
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
        "duration_s": crate::time::seconds(r.log_time_range.1),
        "topics": topics,
        "decisions": decision_changes(r).iter().map(change_json).collect::<Vec<_>>(),
        "events": events.iter().map(|e| json!({"t": e.t, "at": e.at, "level": e.level, "source": e.source, "text": e.text})).collect::<Vec<_>>(),
        "outcome": meta,
        "completeness": completeness,
    }))
}

/// A JSON string as its text, anything else as JSON.
fn text(v: &Value) -> String {
    v.as_str()
        .map(str::to_string)
        .unwrap_or_else(|| v.to_string())
}

/// The report of [`report_json`] as the lines `neatfield replay` prints, each ending in a
/// newline.
pub fn report_text(report: &Value) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = write_report(&mut out, report);
    out
}

fn write_report(out: &mut String, report: &Value) -> std::fmt::Result {
    let s = text;
    let sc = &report["scenario"];
    writeln!(
        out,
        "recording {} ({} bytes, {})",
        s(&report["file"]),
        report["bytes"],
        s(&report["library"])
    )?;
    writeln!(
        out,
        "scenario {}: layout {}, seed {}",
        s(&sc["name"]),
        s(&sc["layout"]),
        sc["seed"]
    )?;
    let g = &report["genome"];
    let fields: Vec<String> = g["fields"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|f| format!("nf{} {}", f["id"], s(&f["role"])))
                .collect()
        })
        .unwrap_or_default();
    writeln!(
        out,
        "genome: {} fields ({}), {} of {} couplings enabled",
        fields.len(),
        fields.join(", "),
        g["enabled_couplings"],
        g["couplings"]
    )?;
    let duration = report["duration_s"].as_f64().unwrap_or(0.0);
    writeln!(out, "duration {duration:.2} s")?;
    writeln!(out, "topics:")?;
    if let Some(topics) = report["topics"].as_object() {
        for (t, i) in topics {
            writeln!(
                out,
                "  {t:<20} {:<34} {:>6} messages",
                s(&i["schema"]),
                i["messages"]
            )?;
        }
    }
    writeln!(out, "decisions:")?;
    let frame = |v: &Value| {
        if v.is_null() {
            "-".to_string()
        } else {
            v.to_string()
        }
    };
    for d in report["decisions"].as_array().into_iter().flatten() {
        let target = d["target_cm"]
            .as_f64()
            .map_or("-".to_string(), |t| format!("{t:.1} cm"));
        writeln!(
            out,
            "  {:>7.2} s  target {:<8} selected {:<2} {:<11} {:<2} skill {:<9} {}",
            d["t"].as_f64().unwrap_or(0.0),
            target,
            frame(&d["selected_frame"]),
            s(&d["intent"]),
            frame(&d["intent_frame"]),
            s(&d["skill"]),
            s(&d["stage"])
        )?;
    }
    writeln!(out, "events:")?;
    for e in report["events"].as_array().into_iter().flatten() {
        if e["level"] != "debug" {
            writeln!(out, "  [{}] {}", s(&e["source"]), s(&e["text"]))?;
        }
    }
    let o = &report["outcome"];
    if o.is_null() {
        return writeln!(
            out,
            "outcome: not recorded (the file was cut at t = {duration:.3} s)"
        );
    }
    writeln!(
        out,
        "outcome: {}; fitness {}, packed {}, responses {}, wrong {}",
        s(&o["outcome"]),
        s(&o["fitness"]),
        s(&o["packed"]),
        s(&o["responses"]),
        s(&o["wrong"])
    )?;
    // Recordings from before the fluency metrics have none.
    if let Some(fluency) = o["fluency"]
        .as_str()
        .and_then(|text| serde_json::from_str::<scenarios::Fluency>(text).ok())
    {
        writeln!(out, "fluency: {fluency}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn report(outcome: Value) -> Value {
        json!({
            "file": "a.mcap",
            "bytes": 10,
            "library": "neatfield",
            "scenario": {"name": "table1-s1l0", "layout": "s:10", "seed": 1},
            "genome": {"fields": [{"id": 1, "role": "input"}], "couplings": 2, "enabled_couplings": 1},
            "duration_s": 1.5,
            "topics": {"/a": {"schema": "s", "messages": 3}},
            "decisions": [{"t": 0.25, "target_cm": null, "selected_frame": 2, "intent": "none",
                           "intent_frame": null, "skill": "home", "stage": "idle"}],
            "events": [{"level": "debug", "source": "x", "text": "hidden"},
                       {"level": "info", "source": "oracle", "text": "shown"}],
            "outcome": outcome,
        })
    }

    #[test]
    fn the_text_holds_every_part_and_leaves_debug_events_out() {
        let text = report_text(&report(json!({"outcome": "done", "fitness": "0.9",
            "packed": "1", "responses": "1", "wrong": "0"})));
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "recording a.mcap (10 bytes, neatfield)");
        assert_eq!(lines[1], "scenario table1-s1l0: layout s:10, seed 1");
        assert_eq!(
            lines[2],
            "genome: 1 fields (nf1 input), 1 of 2 couplings enabled"
        );
        assert_eq!(lines[3], "duration 1.50 s");
        assert!(text.contains("target -        selected 2 "), "{text}");
        assert!(text.contains("  [oracle] shown\n") && !text.contains("hidden"));
        assert!(text.ends_with("outcome: done; fitness 0.9, packed 1, responses 1, wrong 0\n"));
    }

    #[test]
    fn a_recording_is_said_in_megabytes() {
        let stats = crate::RecordingStats {
            path: "a.mcap".into(),
            bytes: 2_500_000,
            messages: 7,
            duration_s: 1.234,
        };
        assert_eq!(
            stats.to_string(),
            "recorded a.mcap (2.5 MB, 7 messages, 1.23 s)"
        );
    }

    #[test]
    fn a_cut_file_says_it_has_no_outcome() {
        let text = report_text(&report(Value::Null));
        assert!(
            text.ends_with("outcome: not recorded (the file was cut at t = 1.500 s)\n"),
            "{text}"
        );
    }
}
