//! Pareto selection from the command line: a run with `docs/study/configs/pareto.toml` is the
//! same on one and two threads and after a SIGKILL and `--resume`, records its fronts and has
//! them drawn by `neatfield plot`; a scalar run writes neither.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::neatfield;

/// The preset of Pareto runs, relative to the repository root (the tests' working folder).
const PARETO: &str = "docs/study/configs/pareto.toml";
/// The files of a run folder that must match byte for byte between two equal runs
/// (generations.jsonl differs in its wall times only and is compared without them).
const SAME_BYTES: [&str; 6] = [
    "config.toml",
    "run.json",
    "species.jsonl",
    "front.jsonl",
    "champion.json",
    "checkpoint.json",
];
/// How long a run killed mid-way may take to put its first generations on disk.
const KILL_DEADLINE: Duration = Duration::from_secs(120);

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("neatfield-pareto-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "stdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// `evolve` options of a small run into `dir`: seed, size and generations, Pareto or not.
fn options(dir: &Path, pareto: bool, size: &str, generations: &str) -> Vec<String> {
    let mut args: Vec<String> = [
        "evolve",
        "--seed",
        "3",
        "--population",
        size,
        "--generations",
        generations,
        "--quiet",
        "--settle-early",
        "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    args.push(dir.display().to_string());
    if pareto {
        args.extend(["--config".to_string(), PARETO.to_string()]);
    }
    args
}

fn run(args: &[String], threads: &str) -> Output {
    let mut all: Vec<&str> = args.iter().map(String::as_str).collect();
    all.extend(["--threads", threads]);
    neatfield(&all)
}

/// generations.jsonl without the wall-time fields.
fn records(dir: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(dir.join("generations.jsonl"))
        .expect("generations.jsonl")
        .lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).expect("a JSON line");
            v["wall_time_s"] = serde_json::Value::Null;
            v
        })
        .collect()
}

fn assert_same_run(a: &Path, b: &Path) {
    assert_eq!(records(a), records(b));
    for file in SAME_BYTES {
        assert_eq!(
            std::fs::read(a.join(file)).unwrap_or_else(|e| panic!("{file}: {e}")),
            std::fs::read(b.join(file)).unwrap_or_else(|e| panic!("{file}: {e}")),
            "{file} differs"
        );
    }
}

#[test]
fn a_pareto_run_repeats_on_one_and_two_threads_and_plots_its_front() {
    let one = scratch("one");
    let two = scratch("two");
    let args = |dir: &Path| options(dir, true, "40", "3");
    ok(&run(&args(&one), "1"));
    ok(&run(&args(&two), "2"));
    assert_same_run(&one, &two);
    let config = std::fs::read_to_string(one.join("config.toml")).expect("config.toml");
    assert!(
        config.contains("[selection]\nmode = \"pareto\""),
        "{config}"
    );
    let fronts: Vec<serde_json::Value> = std::fs::read_to_string(one.join("front.jsonl"))
        .expect("front.jsonl")
        .lines()
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect();
    assert_eq!(fronts.len(), 3);
    for (g, f) in fronts.iter().enumerate() {
        assert_eq!(f["generation"], g);
        let sizes: u64 = f["front_sizes"]
            .as_array()
            .expect("sizes")
            .iter()
            .filter_map(serde_json::Value::as_u64)
            .sum();
        assert_eq!(sizes, 40);
        assert_eq!(f["objectives"][0].as_array().expect("a vector").len(), 7);
    }
    let out = ok(&neatfield(&["plot", one.to_str().expect("path")]));
    assert!(out.contains("front.png"), "{out}");
    let svg = std::fs::read_to_string(one.join("front.svg")).expect("front.svg");
    for text in [
        "f1: ",
        "f7: ",
        "generation 0:",
        "generation 2:",
        "First fronts",
    ] {
        assert!(svg.contains(text), "no `{text}` in front.svg");
    }
    let _ = std::fs::remove_dir_all(&one);
    let _ = std::fs::remove_dir_all(&two);
}

/// Removes every `pareto` key from `value`; how many it removed.
fn strip_pareto(value: &mut serde_json::Value) -> usize {
    match value {
        serde_json::Value::Object(map) => {
            let here = usize::from(map.remove("pareto").is_some());
            here + map.values_mut().map(strip_pareto).sum::<usize>()
        }
        serde_json::Value::Array(items) => items.iter_mut().map(strip_pareto).sum(),
        _ => 0,
    }
}

#[test]
fn an_embodied_pareto_run_ranks_the_episode_score_parts() {
    let one = scratch("embodied-one");
    let two = scratch("embodied-two");
    std::fs::create_dir_all(&one).expect("scratch folder");
    // One Table 1 episode per genome, and every genome runs it (no pre-filter, no share).
    let episodes = one.join("episodes.toml");
    std::fs::write(
        &episodes,
        "[episodes]\nscenarios = [\"table1-s1l0\"]\nrandom = 0\n",
    )
    .expect("episodes file");
    let args = |dir: &Path| {
        let mut a = options(&dir.join("run"), true, "8", "2");
        a.extend(
            [
                "--fitness",
                "embodied",
                "--prefilter",
                "0",
                "--embodied-share",
                "1",
                "--embodied",
                episodes.to_str().expect("path"),
            ]
            .map(String::from),
        );
        a
    };
    ok(&run(&args(&one), "1"));
    ok(&run(&args(&two), "2"));
    assert_same_run(&one.join("run"), &two.join("run"));
    let fronts = std::fs::read_to_string(one.join("run/front.jsonl")).expect("front.jsonl");
    for line in fronts.lines() {
        let f: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
        // Every genome ran its episode: one tier, over the five parts of the episode score.
        assert_eq!(f["tier"], 1, "{line}");
        assert!(!f["front_sizes"].as_array().expect("sizes").is_empty());
        for point in f["objectives"].as_array().expect("points") {
            assert_eq!(point.as_array().expect("a vector").len(), 5, "{line}");
        }
    }
    let out = ok(&neatfield(&[
        "plot",
        one.join("run").to_str().expect("path"),
    ]));
    assert!(out.contains("front.png"), "{out}");
    let svg = std::fs::read_to_string(one.join("run/front.svg")).expect("front.svg");
    for text in ["episode correctness", "episode promptness"] {
        assert!(svg.contains(text), "no `{text}` in front.svg");
    }
    // A folder whose members carry no Pareto point was ranked by an earlier build: refused.
    let checkpoint = two.join("run/checkpoint.json");
    let text = std::fs::read_to_string(&checkpoint).expect("checkpoint.json");
    let mut value: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let stripped = strip_pareto(&mut value);
    assert!(stripped > 0, "no Pareto point in checkpoint.json");
    std::fs::write(&checkpoint, value.to_string()).expect("checkpoint.json");
    let resumed = neatfield(&[
        "evolve",
        "--resume",
        two.join("run").to_str().expect("path"),
        "--generations",
        "3",
        "--quiet",
    ]);
    assert!(!resumed.status.success());
    let stderr = String::from_utf8_lossy(&resumed.stderr);
    assert!(stderr.contains("no pareto in checkpoint.json"), "{stderr}");
    let _ = std::fs::remove_dir_all(&one);
    let _ = std::fs::remove_dir_all(&two);
}

#[test]
fn a_pareto_run_killed_mid_way_resumes_to_the_same_run() {
    let whole = scratch("kill-whole");
    let killed = scratch("kill-part");
    ok(&run(&options(&whole, true, "60", "6"), "2"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args(options(&killed, true, "60", "6"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn");
    // SIGKILL once two generations are on disk, wherever the run then is.
    let deadline = Instant::now() + KILL_DEADLINE;
    loop {
        let lines =
            std::fs::read_to_string(killed.join("front.jsonl")).map_or(0, |t| t.lines().count());
        if lines >= 2 || Instant::now() > deadline {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().expect("kill");
    let _ = child.wait();
    let killed_at =
        std::fs::read_to_string(killed.join("generations.jsonl")).map_or(0, |t| t.lines().count());
    assert!(killed_at < 6, "the run ended before it was killed");
    ok(&neatfield(&[
        "evolve",
        "--resume",
        killed.to_str().expect("path"),
        "--quiet",
    ]));
    assert_same_run(&whole, &killed);
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&killed);
}

#[test]
fn a_scalar_run_records_no_front_and_plots_none() {
    let dir = scratch("scalar");
    ok(&run(&options(&dir, false, "30", "2"), "2"));
    assert!(!dir.join("front.jsonl").exists());
    let config = std::fs::read_to_string(dir.join("config.toml")).expect("config.toml");
    assert!(!config.contains("selection"), "{config}");
    let out = ok(&neatfield(&["plot", dir.to_str().expect("path")]));
    assert!(
        out.contains("fitness.png") && !out.contains("front"),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
