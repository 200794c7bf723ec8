//! What a new user meets in the first hour: extending a run, reproducing a champion's score,
//! and bad options refused with a message that says what to write instead.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::neatfield;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "neatfield-first-hour-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// generations.jsonl without its wall times, which differ from run to run.
fn generations_less_wall_times(dir: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(dir.join("generations.jsonl"))
        .unwrap()
        .lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
            v.as_object_mut().unwrap().remove("wall_time_s");
            v
        })
        .collect()
}

const SMALL: &[&str] = &["--seed", "3", "--population", "60", "--quiet"];

/// A small abstract run of `generations` into `out`, which must succeed.
fn small_run(out: &Path, generations: &str) -> Output {
    let mut args = vec![
        "evolve",
        "--out",
        out.to_str().unwrap(),
        "--generations",
        generations,
    ];
    args.extend_from_slice(SMALL);
    let o = neatfield(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    o
}

#[test]
fn resume_with_more_generations_extends_a_run_to_exactly_the_longer_run() {
    let dir = scratch("extend");
    let (short, long) = (dir.join("short"), dir.join("long"));
    small_run(&short, "2");
    small_run(&long, "4");
    let o = neatfield(&[
        "evolve",
        "--resume",
        short.to_str().unwrap(),
        "--generations",
        "4",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // A resumed run reports its whole wall time, not only the extension's.
    assert!(stdout(&o).contains("s in all"), "{}", stdout(&o));
    for file in [
        "checkpoint.json",
        "champion.json",
        "config.toml",
        "species.jsonl",
    ] {
        assert_eq!(
            std::fs::read(short.join(file)).unwrap(),
            std::fs::read(long.join(file)).unwrap(),
            "{file} of the extended run differs from the straight run's"
        );
    }
    assert_eq!(
        generations_less_wall_times(&short),
        generations_less_wall_times(&long)
    );
    // Shortening is refused, and the folder is left as it was.
    let before = std::fs::read(short.join("checkpoint.json")).unwrap();
    let o = neatfield(&[
        "evolve",
        "--resume",
        short.to_str().unwrap(),
        "--generations",
        "3",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("cannot shorten"), "{}", stderr(&o));
    assert_eq!(
        before,
        std::fs::read(short.join("checkpoint.json")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn evaluate_reproduces_the_total_a_run_reports_for_its_champion() {
    let dir = scratch("reproduce");
    let out = dir.join("run");
    small_run(&out, "3");
    let champion: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("champion.json")).unwrap()).unwrap();
    let scored_by = &champion["scored_by"];
    assert_eq!(scored_by["protocol"], "paper", "{champion}");
    assert!(scored_by["noise_seed"].is_u64(), "{champion}");
    let path = out.join("champion.json");
    let o = neatfield(&["evaluate", "--genome", path.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("scored as in its run"),
        "{}",
        stderr(&o)
    );
    let evaluation: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    // Bit for bit: the same numbers, not merely close ones.
    assert_eq!(evaluation["total"], champion["fitness"]["total"]);
    assert_eq!(evaluation["objectives"], champion["fitness"]["objectives"]);
    // Another seed given on the command line is used instead, and says nothing of the run.
    let o = neatfield(&[
        "evaluate",
        "--genome",
        path.to_str().unwrap(),
        "--json",
        "--seed",
        "12345",
    ]);
    assert!(o.status.success());
    assert!(!stderr(&o).contains("scored as in its run"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn options_that_used_to_pass_silently_or_puzzle_are_refused_with_a_hint() {
    let o = neatfield(&["evolve", "--seed", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not a seed"), "{}", stderr(&o));

    let o = neatfield(&["evolve", "--threads", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("leave --threads out"), "{}", stderr(&o));

    let o = neatfield(&[
        "episode",
        "--genome",
        "paper-fig5",
        "--scenario",
        "table1-s1l0",
        "--live",
        "9000",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--live=9000"), "{}", stderr(&o));

    let o = neatfield(&[
        "simulate",
        "--genome",
        "paper-fig5",
        "--stimulus",
        "2:90",
        "--steps",
        "10",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("outside the field"), "{}", stderr(&o));
    let o = neatfield(&[
        "simulate",
        "--genome",
        "paper-fig5",
        "--stimulus",
        "2:30",
        "--steps",
        "10",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_busy_live_port_fails_before_a_run_folder_is_made() {
    let listener = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let address = listener.local_addr().unwrap();
    let dir = scratch("busy");
    let out = dir.join("run");
    let live = format!("--live={address}");
    let o = neatfield(&[
        "evolve",
        "--out",
        out.to_str().unwrap(),
        &live,
        "--population",
        "20",
        "--generations",
        "1",
    ]);
    assert!(!o.status.success());
    assert!(!out.exists(), "a run folder was left: {}", out.display());
    drop(listener);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn inspect_lines_up_its_columns() {
    let o = neatfield(&["inspect", "paper-fig5"]);
    assert!(o.status.success());
    let text = stdout(&o);
    let columns: Vec<usize> = text
        .lines()
        .filter(|l| l.trim_start().starts_with("nf"))
        .map(|l| l.find(" tau ").expect("a field line has tau"))
        .collect();
    assert_eq!(columns.len(), 5, "{text}");
    assert!(columns.windows(2).all(|w| w[0] == w[1]), "{text}");
    let arrows: Vec<usize> = text
        .lines()
        .filter(|l| l.trim_start().starts_with('#'))
        .map(|l| l.find("->").unwrap())
        .collect();
    assert!(arrows.windows(2).all(|w| w[0] == w[1]), "{text}");
}

#[test]
fn episode_and_regress_explain_their_lines() {
    for command in ["episode", "regress"] {
        let o = neatfield(&[command, "--help"]);
        assert!(o.status.success());
        let help = stdout(&o);
        assert!(help.contains("How to read the output"), "{command}: {help}");
        assert!(help.contains("withdrawal"), "{command}: {help}");
    }
    // A regress line says what its responses are, so more responses than frames reads right.
    let o = neatfield(&[
        "regress",
        "--genome",
        "paper-fig5",
        "--layouts",
        "2",
        "--seed",
        "1",
        "--dynamics",
        "kinematic",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = stdout(&o).lines().next().unwrap_or_default().to_string();
    assert!(
        first.contains("grasps") && first.contains("withdrawals") && first.contains("missing"),
        "{first}"
    );
}

#[test]
fn a_run_ends_with_the_command_that_records_its_champion() {
    let dir = scratch("record-command");
    let out = dir.join("run");
    let o = small_run(&out, "2");
    let text = stdout(&o);
    let command = text
        .lines()
        .find_map(|l| l.strip_prefix("record its episode for Foxglove: "))
        .unwrap_or_else(|| panic!("no record command in:\n{text}"));
    let words: Vec<&str> = command.split_whitespace().collect();
    assert_eq!(words[0], "neatfield", "{command}");
    // The command as printed records the champion's episode.
    let o = neatfield(&words[1..]);
    assert!(o.status.success(), "{command}: {}", stderr(&o));
    let recording = out.join("champion.mcap");
    assert!(
        std::fs::metadata(&recording).is_ok_and(|m| m.len() > 0),
        "{command} wrote no {}",
        recording.display()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_shipped_embodied_run_reports_its_result_on_resume() {
    let dir = scratch("shipped-embodied");
    let run = common::shipped_embodied_run(&dir);
    let before = std::fs::read(run.join("checkpoint.json")).expect("checkpoint");
    // Made by an earlier build, finished: it is reported, not refused, and not changed.
    let o = neatfield(&["evolve", "--resume", run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with("success after 71 generations"),
        "{}",
        stdout(&o)
    );
    assert_eq!(
        std::fs::read(run.join("checkpoint.json")).expect("checkpoint"),
        before
    );
    // Asked to go on, it says why it will not.
    let o = neatfield(&[
        "evolve",
        "--resume",
        run.to_str().unwrap(),
        "--generations",
        "300",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("nothing to extend"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}
