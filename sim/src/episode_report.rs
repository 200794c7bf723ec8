//! What `neatfield episode` says of a judged episode: the documented JSON (also each episode of
//! `neatfield regress --json`) and the text, one line per response, then the counts, the score,
//! the fluency and the times.

use std::fmt::Write;

use scenarios::oracle::Response;
use scenarios::Scenario;
use serde_json::{json, Value};

use crate::fitness::ScenarioResult;
use crate::task::Task;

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
    let j = &result.judgement;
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

/// One response as the line `neatfield episode` prints (columns: `episode --help`), in the
/// task's words.
pub fn response_line(task: &dyn Task, scenario: &Scenario, r: &Response) -> String {
    let p = |k: Option<usize>| match position(scenario, k) {
        Value::Null => "-".to_string(),
        v => format!("{v} cm"),
    };
    format!(
        "{:>7.2} s  human -> {:<7} task asks {:<14} robot {:<36} {}{}",
        r.t,
        p(r.human_target),
        r.expected,
        task.response_words(r, &p(r.object)),
        if r.correct { "ok" } else { "WRONG" },
        r.reason
            .as_ref()
            .map(|s| format!(": {s}"))
            .unwrap_or_default()
    )
}

/// The episode as the lines `neatfield episode` prints, each ending in a newline.
pub fn episode_text(task: &dyn Task, scenario: &Scenario, result: &ScenarioResult) -> String {
    let mut out = String::new();
    // Writing to a String cannot fail.
    let _ = write_episode(&mut out, task, scenario, result);
    out
}

fn write_episode(
    out: &mut String,
    task: &dyn Task,
    scenario: &Scenario,
    result: &ScenarioResult,
) -> std::fmt::Result {
    writeln!(
        out,
        "scenario {}: layout {}",
        scenario.name, scenario.layout
    )?;
    for r in &result.judgement.responses {
        writeln!(out, "{}", response_line(task, scenario, r))?;
    }
    writeln!(out, "{}", task.counts_line(&result.judgement))?;
    let f = &result.fitness;
    writeln!(
        out,
        "fitness {:.3} (correct {:.3}, packed {:.3}, safety {:.3}, time {:.3}, promptness {:.3}); {} of {} frames {}",
        f.total,
        f.correctness,
        f.packed,
        f.safety,
        f.time,
        f.promptness,
        result.outcome.packed,
        scenario.layout.objects.len(),
        task.done_word()
    )?;
    match &result.fluency {
        Some(fluency) => writeln!(out, "fluency: {fluency}")?,
        None => writeln!(out, "fluency: not measured (the record spans no time)")?,
    }
    let report = &result.outcome.report;
    writeln!(
        out,
        "{:.2} s simulated in {:.3} s{}",
        report.sim_time_s,
        report.wall_time_s,
        report
            .failure
            .as_ref()
            .map(|f| format!("; FAILED: {f}"))
            .unwrap_or_default()
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::packing::Packing;
    use scenarios::oracle::{Expected, RobotResponse};
    use scenarios::{Layout, LayoutRules};

    fn scenario() -> Scenario {
        Scenario {
            name: "s".to_string(),
            layout: Layout::parse("s:10,l:30", &LayoutRules::default()).expect("layout"),
            script: human_model::Script::none(),
        }
    }

    #[test]
    fn a_response_names_frames_by_their_positions() {
        let r = Response {
            t: 2.5,
            human_target: Some(1),
            expected: Expected::Cooperative.label(),
            robot: RobotResponse::Cooperative.label(),
            object: Some(1),
            correct: false,
            reason: Some("late".to_string()),
        };
        let json = response_json(&scenario(), &r);
        assert_eq!(json["human_target"], 30.0);
        assert_eq!(json["object"], 30.0);
        let line = response_line(&Packing, &scenario(), &r);
        assert!(
            line.starts_with("   2.50 s  human -> 30.0 cm task asks cooperative "),
            "{line}"
        );
        assert!(
            line.contains("robot grasped the large frame at 30.0 cm"),
            "{line}"
        );
        assert!(line.ends_with(" WRONG: late"), "{line}");
        let none = Response {
            human_target: None,
            object: Some(7),
            robot: RobotResponse::None.label(),
            correct: true,
            reason: None,
            ..r
        };
        assert!(response_json(&scenario(), &none)["object"].is_null());
        let line = response_line(&Packing, &scenario(), &none);
        assert!(
            line.contains("human -> -       ") && line.ends_with(" ok"),
            "{line}"
        );
    }
}
