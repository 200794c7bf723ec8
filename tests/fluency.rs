//! The fluency metrics on real closed-loop episodes: what the packing task implies of them, their
//! place in the episode score (none by default), and in `episode --json` and `regress --json`.

use evolution::Genome;
use scenarios::{RobotEventKind, Scenario};
use sim::fitness::{run_scenario, EmbodiedSettings, ScenarioResult};

mod common;
use common::neatfield;

fn deployed() -> Genome {
    let text = scenarios::genomes::builtin("paper-fig5").expect("built-in genome");
    Genome::from_json_str(text, "paper-fig5").expect("valid genome")
}

fn run(name: &str, settings: &EmbodiedSettings) -> ScenarioResult {
    let scenario = Scenario::builtin(name).expect("built-in scenario");
    run_scenario(
        &sim::packing::Packing,
        &deployed().architecture(),
        &Default::default(),
        &scenario,
        settings,
        1,
    )
    .expect("episode")
}

#[test]
fn a_joint_carry_is_concurrent_activity_and_the_wait_for_it_human_idle_time() {
    // One large frame: the human waits with it until the robot holds it, then both carry it.
    let r = run("table1-s0l1", &EmbodiedSettings::default());
    assert_eq!(r.judgement.wrong, 0, "{:?}", r.judgement);
    let f = r.fluency.expect("a measurable episode");
    assert!(f.concurrent_activity > 0.0, "{f:?}");
    assert!(f.human_idle > 0.0 && f.human_idle < 1.0, "{f:?}");
    assert!(f.robot_idle < 1.0, "{f:?}");
    for share in [
        f.human_idle,
        f.robot_idle,
        f.concurrent_activity,
        f.functional_delay,
    ] {
        assert!((0.0..=1.0).contains(&share), "{f:?}");
    }
    // Concurrent time is time neither is idle: it cannot exceed either's active share.
    assert!(f.concurrent_activity <= 1.0 - f.human_idle + 1e-12, "{f:?}");
    assert!(f.concurrent_activity <= 1.0 - f.robot_idle + 1e-12, "{f:?}");
    let packed_at = r.outcome.finished_at.expect("the frame is packed");
    let first = r.outcome.record.samples[0].t;
    assert!((f.task_time_s - (packed_at - first)).abs() < 1e-9, "{f:?}");
}

#[test]
fn a_robot_that_never_approaches_is_idle_all_the_task() {
    for name in scenarios::scenario::BUILTIN {
        let r = run(name, &EmbodiedSettings::default());
        let approached = r
            .outcome
            .record
            .robot
            .iter()
            .any(|e| matches!(e.kind, RobotEventKind::Approach { .. }));
        let f = r.fluency.expect("a measurable episode");
        if !approached {
            assert_eq!(f.robot_idle, 1.0, "{name}: {f:?}");
            assert_eq!(f.concurrent_activity, 0.0, "{name}: {f:?}");
        }
    }
}

#[test]
fn fluency_weighs_in_only_when_given_a_weight() {
    let default = run("table1-s0l1", &EmbodiedSettings::default());
    assert_eq!(default.fitness.fluency, None);
    let written = toml::to_string(&EmbodiedSettings::default()).expect("settings serialize");
    assert!(!written.contains("concurrent_activity"), "{written}");
    let mut weighted = EmbodiedSettings::default();
    weighted.weights.concurrent_activity = 1.0;
    weighted.weights.functional_delay = 1.0;
    let r = run("table1-s0l1", &weighted);
    let f = r.fluency.expect("measured");
    let component = r.fitness.fluency.expect("a fluency weight is set");
    let expected = (f.concurrent_activity + 1.0 - f.functional_delay) / 2.0;
    assert!(
        (component - expected).abs() < 1e-12,
        "{component} vs {expected}"
    );
    let w = &weighted.weights;
    let base = w.correctness + w.packed + w.safety + w.time + w.promptness;
    let total = (default.fitness.total * base + 2.0 * component) / (base + 2.0);
    assert!(
        (r.fitness.total - total).abs() < 1e-12,
        "{} vs {total}",
        r.fitness.total
    );
    let back: EmbodiedSettings =
        toml::from_str(&toml::to_string(&weighted).expect("serialize")).expect("read back");
    assert_eq!(back, weighted);
}

#[test]
fn episode_and_regress_report_fluency_as_json() {
    let out = neatfield(&[
        "episode",
        "--genome",
        "paper-fig5",
        "--scenario",
        "table1-s1l1",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    for key in [
        "task_time_s",
        "human_idle",
        "robot_idle",
        "concurrent_activity",
        "functional_delay",
    ] {
        assert!(v["fluency"][key].is_f64(), "{key}: {}", v["fluency"]);
    }
    let out = neatfield(&[
        "regress",
        "--genome",
        "paper-fig5",
        "--layouts",
        "3",
        "--seed",
        "1",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let rows = v["fluency"].as_array().expect("fluency rows");
    let total = rows.last().expect("a total row");
    assert!(total["small"].is_null(), "{total}");
    assert_eq!(total["episodes"], 3, "{total}");
    let per_row: u64 = rows[..rows.len() - 1]
        .iter()
        .map(|r| r["episodes"].as_u64().unwrap_or(0))
        .sum();
    assert_eq!(per_row, 3);
    let out = neatfield(&["regress", "--genome", "paper-fig5", "--layouts", "2"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("human idle %"), "{text}");
}
