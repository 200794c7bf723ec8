//! `--task` on the command line: a run folder keeps its task, a genome brings its own, a
//! recording names it, and a task that does not fit is refused with a message.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::neatfield;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("neatfield-tasks-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn refused(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "accepted: {stderr}");
    assert!(stderr.contains(needle), "no `{needle}` in: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("read")).expect("JSON")
}

#[test]
fn a_sorting_run_keeps_its_task_and_grows_genomes_of_its_ports() {
    let dir = scratch("evolve");
    let run = dir.join("run");
    let run_s = run.to_str().expect("path");
    ok(&neatfield(&[
        "evolve",
        "--task",
        "sorting",
        "--seed",
        "2",
        "--population",
        "30",
        "--generations",
        "2",
        "--quiet",
        "--out",
        run_s,
    ]));
    let info = json(&run.join("run.json"));
    assert_eq!(info["task"], "sorting");
    assert_eq!(info["protocol"], "sorting");
    let champion = json(&run.join("champion.json"));
    let ports: Vec<&str> = champion["interface"]
        .as_array()
        .expect("the sorting interface is written")
        .iter()
        .map(|p| p["name"].as_str().expect("name"))
        .collect();
    assert_eq!(ports, ["small", "large", "hand", "to-left", "to-right"]);
    // Resumed, it goes on as the sorting run it is.
    ok(&neatfield(&[
        "evolve",
        "--resume",
        run_s,
        "--generations",
        "3",
        "--quiet",
    ]));
    assert_eq!(json(&run.join("run.json"))["task"], "sorting");
    let generations = std::fs::read_to_string(run.join("generations.jsonl")).expect("records");
    assert_eq!(generations.lines().count(), 3);
    // A packing run names no task, as before tasks.
    let packing = dir.join("packing");
    ok(&neatfield(&[
        "evolve",
        "--seed",
        "2",
        "--population",
        "30",
        "--generations",
        "1",
        "--quiet",
        "--out",
        packing.to_str().expect("path"),
    ]));
    assert!(json(&packing.join("run.json")).get("task").is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_genome_brings_its_task_and_another_task_is_refused() {
    // The shipped sorting genome is judged by the sorting protocol without --task.
    let text = ok(&neatfield(&["evaluate", "--genome", "sorting-minimal"]));
    assert!(text.contains("protocol `sorting`"), "{text}");
    assert!(text.contains("f14"), "{text}");
    refused(
        &neatfield(&[
            "regress",
            "--genome",
            "sorting-minimal",
            "--task",
            "packing",
            "--layouts",
            "1",
        ]),
        "does not fit the genome",
    );
    refused(
        &neatfield(&[
            "episode",
            "--genome",
            "paper-fig5",
            "--task",
            "sorting",
            "--scenario",
            "sorting-s1l0",
        ]),
        "is task packing's",
    );
    refused(
        &neatfield(&["evolve", "--task", "nope", "--generations", "1"]),
        "no task named `nope`",
    );
    refused(
        &neatfield(&[
            "episode",
            "--genome",
            "sorting-minimal",
            "--scenario",
            "table1-s1l0",
        ]),
        "sorting-s1l0",
    );
}

#[test]
fn a_sorting_recording_names_its_task_draws_both_containers_and_replays_identically() {
    let dir = scratch("record");
    let file = dir.join("s.mcap");
    let path = file.to_str().expect("path");
    let text = ok(&neatfield(&[
        "episode",
        "--genome",
        "sorting-minimal",
        "--scenario",
        "sorting-s1l1",
        "--record",
        path,
    ]));
    assert!(text.contains("frames sorted"), "{text}");
    let check = neatfield(&["replay", path, "--check"]);
    assert!(ok(&check).contains("identical"), "{}", ok(&check));
    let report: serde_json::Value =
        serde_json::from_str(&ok(&neatfield(&["replay", path, "--json"]))).expect("JSON");
    let dump = report.to_string();
    assert!(
        dump.contains("\"task\":\"sorting\""),
        "the metadata names the task"
    );
    let recording = logs::Recording::open(&file).expect("recording");
    let table: Vec<(u64, foxglove::messages::SceneUpdate)> = recording
        .decode_topic(logs::topics::TABLE)
        .expect("decodes");
    let (_, first) = table.first().expect("a /scene/table message");
    let ids: Vec<&str> = first.entities.iter().map(|e| e.id.as_str()).collect();
    assert_eq!(
        ids,
        ["table", "pedestal", "container-left", "container-right"]
    );
    let _ = std::fs::remove_dir_all(&dir);
}
