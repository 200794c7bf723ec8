//! `neatfield scene`: the documented JSON, the same episode from two processes, and bad input
//! ending with a message.

use std::process::Output;

mod common;
use common::neatfield;

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

const EPISODE: [&str; 9] = [
    "scene",
    "--layout",
    "s:10,l:30,s:50",
    "--script",
    "human_model/scripts/example.json",
    "--robot-script",
    "pick:50,place",
    "--json",
    "--max-time",
];

fn episode() -> serde_json::Value {
    let mut args = EPISODE.to_vec();
    args.push("25");
    json(&neatfield(&args))
}

#[test]
fn a_scripted_episode_reports_the_documented_fields_and_repeats_across_processes() {
    let mut first = episode();
    for key in [
        "grasps",
        "placements",
        "in_container",
        "robot_hand_contacts",
        "min_robot_hand_distance_m",
        "sim_time_s",
        "wall_time_s",
        "failure",
    ] {
        assert!(first.get(key).is_some(), "no `{key}` in {first}");
    }
    assert!(first["failure"].is_null(), "{}", first["failure"]);
    // The robot packed the small frame at 50 cm.
    let packed: Vec<f64> = first["in_container"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_f64().unwrap())
        .collect();
    assert!(packed.contains(&50.0), "{packed:?}");
    assert!(first["grasps"].as_u64().unwrap() >= 1);
    let mut second = episode();
    first["wall_time_s"] = 0.into();
    second["wall_time_s"] = 0.into();
    assert_eq!(first, second, "two processes disagree");
}

#[test]
fn bad_scene_input_gets_a_message_not_a_panic() {
    let cases: [(&[&str], &str); 5] = [
        (
            &["scene", "--layout", "s:10,q:30"],
            "unknown frame type `q`",
        ),
        (&["scene", "--layout", "s:10,s:15"], "at least 12 cm"),
        (
            &["scene", "--layout", "s:10", "--script", "/no/such.json"],
            "no such file",
        ),
        (
            &["scene", "--layout", "s:10", "--robot-script", "pick:40"],
            "no frame within 3 cm",
        ),
        (
            &["scene", "--layout", "s:10", "--robot-script", "fly:3"],
            "unknown action",
        ),
    ];
    for (args, needle) in cases {
        let out = neatfield(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert!(
            stderr.contains(needle),
            "{args:?}: `{needle}` not in {stderr}"
        );
    }
}

#[test]
fn the_robot_fidelity_is_chosen_on_the_command_line_and_bench_scene_reports_both() {
    let out = neatfield(&["bench", "--scene", "--runs", "1"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    for fidelity in ["multibody", "kinematic"] {
        assert!(
            stdout
                .lines()
                .any(|l| l.trim_start().starts_with(fidelity) && l.contains("x real time")),
            "no {fidelity} figure: {stdout}"
        );
    }
    let one = neatfield(&["bench", "--scene", "--runs", "1", "--dynamics", "kinematic"]);
    let stdout = String::from_utf8_lossy(&one.stdout);
    assert!(one.status.success(), "{stdout}");
    assert!(
        stdout.contains("kinematic") && !stdout.contains("multibody"),
        "{stdout}"
    );
    // The kinematic deployed genome on a Table 1 scenario: right, packed.
    let out = neatfield(&[
        "episode",
        "--genome",
        "paper-fig5",
        "--scenario",
        "table1-s0l1",
        "--dynamics",
        "kinematic",
        "--json",
    ]);
    let report = json(&out);
    assert_eq!(report["wrong"], 0, "{report}");
    assert_eq!(report["packed"], 1, "{report}");
    let bad = neatfield(&["regress", "--genome", "paper-fig5", "--dynamics", "rigid"]);
    assert!(!bad.status.success());
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(
        stderr.contains("rigid") && stderr.contains("multibody") && stderr.contains("kinematic"),
        "{stderr}"
    );
}
