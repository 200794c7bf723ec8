//! `neatfield experiment` and `neatfield plot` from the command line: a tiny experiment, its runs
//! equal to `neatfield evolve` runs of the derived seeds, finished runs skipped, a run resumed
//! under a raised generation limit, the figures at their pixel sizes, and bad input.

use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::neatfield;
use evolution::study::run_seed;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "neatfield-experiment-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// A configuration small enough for a run in well under a second.
fn tiny_config(dir: &Path, generations: usize) -> PathBuf {
    let path = dir.join(format!("tiny-{generations}.toml"));
    std::fs::write(
        &path,
        format!("[population]\nsize = 20\ngenerations = {generations}\n"),
    )
    .expect("config");
    path
}

fn path(p: &Path) -> &str {
    p.to_str().expect("path")
}

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "stdout:\n{}\nstderr:\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn fails(out: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains(needle), "`{needle}` not in: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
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

fn experiment(out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["experiment", "--out", path(out), "--settle-early"];
    args.extend_from_slice(extra);
    neatfield(&args)
}

fn evolve(out: &Path, seed: u64, config: &Path, generations: &str) -> Output {
    neatfield(&[
        "evolve",
        "--seed",
        &seed.to_string(),
        "--config",
        path(config),
        "--generations",
        generations,
        "--settle-early",
        "--quiet",
        "--out",
        path(out),
    ])
}

/// Width and height of a PNG, from its IHDR chunk.
fn png_size(file: &Path) -> (u32, u32) {
    let bytes = std::fs::read(file).expect("png");
    assert!(bytes.len() > 2000, "{} is nearly empty", file.display());
    assert_eq!(&bytes[1..4], b"PNG", "{}", file.display());
    let word =
        |at: usize| u32::from_be_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]]);
    (word(16), word(20))
}

/// Width and height of an SVG, from its root element.
fn svg_size(file: &Path) -> (u32, u32) {
    let text = std::fs::read_to_string(file).expect("svg");
    assert!(
        text.len() > 2000 && text.contains("</svg>"),
        "{} is nearly empty",
        file.display()
    );
    let attribute = |name: &str| -> u32 {
        let start = text.find(&format!(" {name}=\"")).expect(name) + name.len() + 3;
        let end = start + text[start..].find('"').expect("quote");
        text[start..end].parse().expect("a number")
    };
    (attribute("width"), attribute("height"))
}

fn assert_figures(dir: &Path, figures: &[(&str, (u32, u32))]) {
    for &(stem, size) in figures {
        assert_eq!(
            png_size(&dir.join(format!("{stem}.png"))),
            size,
            "{stem}.png"
        );
        assert_eq!(
            svg_size(&dir.join(format!("{stem}.svg"))),
            size,
            "{stem}.svg"
        );
    }
}

const RUN_FIGURES: [(&str, (u32, u32)); 2] = [("species", (900, 500)), ("fitness", (1100, 500))];
const EXPERIMENT_FIGURES: [(&str, (u32, u32)); 4] = [
    ("topology", (800, 600)),
    ("generations", (800, 500)),
    ("species", (900, 500)),
    ("fitness", (1100, 500)),
];

#[test]
fn a_tiny_experiment_runs_summarizes_and_skips_its_finished_runs() {
    let dir = scratch("tiny");
    let config = tiny_config(&dir, 3);
    let out = dir.join("experiment");
    let first = experiment(
        &out,
        &[
            "--runs",
            "2",
            "--config",
            path(&config),
            "--jobs",
            "2",
            "--threads",
            "2",
        ],
    );
    let stderr = ok(&first);
    assert!(
        stderr.contains("0 finished, 0 to resume, 2 new"),
        "{stderr}"
    );
    assert!(stderr.contains("run-001 generation   2:"), "{stderr}");
    let stdout = String::from_utf8_lossy(&first.stdout);
    assert!(stdout.contains("of 2 runs succeeded"), "{stdout}");
    // Each run is a full run folder, the same as `neatfield evolve` with the derived seed.
    for i in 0..2 {
        let run = out.join(format!("run-00{i}"));
        for file in [
            "config.toml",
            "run.json",
            "generations.jsonl",
            "species.jsonl",
            "champion.json",
            "checkpoint.json",
            "protocol.toml",
        ] {
            assert!(run.join(file).exists(), "run-00{i}/{file} missing");
        }
        let info: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(run.join("run.json")).expect("run.json"))
                .expect("json");
        assert_eq!(info["seed"].as_u64(), Some(run_seed(1, i)));
        assert_eq!(records(&run).len(), 3);
        let alone = dir.join(format!("alone-{i}"));
        ok(&evolve(&alone, run_seed(1, i), &config, "3"));
        assert_eq!(records(&run), records(&alone), "run-00{i}");
    }
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
    )
    .expect("json");
    assert_eq!(summary["runs"]["ours"], 2);
    assert_eq!(summary["runs"]["paper"], 100);
    assert_eq!(summary["successes"]["paper"]["count"], 97);
    assert_eq!(summary["finished"], 2);
    let md = std::fs::read_to_string(out.join("summary.md")).expect("summary.md");
    assert!(
        md.contains("| generations to success: mean |") && md.contains("62.58"),
        "{md}"
    );
    assert_figures(&out, &EXPERIMENT_FIGURES);
    // Again: both runs are finished, so nothing is redone (the records keep their wall times).
    let before = std::fs::read(out.join("run-000/generations.jsonl")).expect("records");
    let second = experiment(&out, &[]);
    let stderr = ok(&second);
    assert!(
        stderr.contains("2 finished, 0 to resume, 0 new"),
        "{stderr}"
    );
    assert!(
        stderr.contains("run-000 (seed") && stderr.contains("skipped"),
        "{stderr}"
    );
    assert!(!stderr.contains("generation   0:"), "{stderr}");
    assert_eq!(
        std::fs::read(out.join("run-000/generations.jsonl")).expect("records"),
        before
    );
    // The seed, protocol and configuration of an experiment cannot change.
    fails(&experiment(&out, &["--seed", "2"]), "seed");
    fails(
        &experiment(&out, &["--protocol", "reference-code"]),
        "protocol",
    );
    fails(&experiment(&out, &["--population", "30"]), "size = 30");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_experiment_resumes_a_run_folder_under_a_raised_generation_limit() {
    let dir = scratch("resume");
    let config = tiny_config(&dir, 3);
    let out = dir.join("experiment");
    // Run 0 of the experiment made beforehand with `neatfield evolve`, stopped at 2 generations.
    let run = out.join("run-000");
    ok(&evolve(&run, run_seed(1, 0), &config, "2"));
    assert_eq!(records(&run).len(), 2);
    let before = std::fs::read_to_string(run.join("generations.jsonl")).expect("records");
    let result = experiment(
        &out,
        &["--runs", "2", "--config", path(&config), "--threads", "1"],
    );
    let stderr = ok(&result);
    assert!(
        stderr.contains("0 finished, 1 to resume, 1 new"),
        "{stderr}"
    );
    // Resumed, not redone: its first two records are the very lines it had, and the whole is
    // what an uninterrupted 3-generation run writes.
    let after = std::fs::read_to_string(run.join("generations.jsonl")).expect("records");
    assert!(after.starts_with(&before), "records were rewritten");
    assert!(!stderr.contains("run-000 generation   1:"), "{stderr}");
    assert!(stderr.contains("run-000 generation   2:"), "{stderr}");
    let whole = dir.join("whole");
    ok(&evolve(&whole, run_seed(1, 0), &config, "3"));
    assert_eq!(records(&run), records(&whole));
    assert_eq!(
        std::fs::read_to_string(run.join("champion.json")).expect("champion"),
        std::fs::read_to_string(whole.join("champion.json")).expect("champion")
    );
    assert!(std::fs::read_to_string(run.join("config.toml"))
        .expect("config")
        .contains("generations = 3"));
    assert_eq!(records(&out.join("run-001")).len(), 3);
    // A folder whose run is not this experiment's run 0 is refused, naming its run.json.
    let other = dir.join("other");
    ok(&evolve(&other.join("run-000"), 12345, &config, "2"));
    fails(
        &experiment(&other, &["--runs", "1", "--config", path(&config)]),
        "run-000/run.json",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plot_draws_png_and_svg_at_their_sizes() {
    let dir = scratch("plot");
    let config = tiny_config(&dir, 2);
    let out = dir.join("experiment");
    ok(&experiment(
        &out,
        &[
            "--runs",
            "1",
            "--config",
            path(&config),
            "--quiet",
            "--threads",
            "1",
        ],
    ));
    for (stem, _) in EXPERIMENT_FIGURES {
        for ext in ["png", "svg"] {
            std::fs::remove_file(out.join(format!("{stem}.{ext}"))).expect("figure");
        }
    }
    let result = neatfield(&["plot", path(&out)]);
    ok(&result);
    assert_eq!(String::from_utf8_lossy(&result.stdout).lines().count(), 10);
    assert_figures(&out, &EXPERIMENT_FIGURES);
    let run = out.join("run-000");
    ok(&neatfield(&["plot", path(&run)]));
    assert_figures(&run, &RUN_FIGURES);
    fails(
        &neatfield(&["plot", path(&out), "--run", "run-009"]),
        "run-009",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_is_a_message() {
    let dir = scratch("bad");
    fails(&neatfield(&["plot", "/no/such/folder"]), "/no/such/folder");
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).expect("empty");
    fails(&neatfield(&["plot", path(&empty)]), "holds no run folders");
    fails(&experiment(&dir.join("zero"), &["--runs", "0"]), "--runs");
    fails(
        &experiment(&dir.join("x"), &["--config", "/no/such/config.toml"]),
        "/no/such/config.toml",
    );
    let corrupt = dir.join("corrupt");
    std::fs::create_dir_all(&corrupt).expect("corrupt");
    std::fs::write(corrupt.join("experiment.json"), "{\"seed\": 1").expect("write");
    fails(&experiment(&corrupt, &[]), "experiment.json");
    // A run folder with a corrupt record: plotting names the file and line.
    let config = tiny_config(&dir, 2);
    let run = dir.join("run");
    ok(&evolve(&run, 5, &config, "2"));
    std::fs::write(run.join("generations.jsonl"), "{\"generation\": 0}\n").expect("write");
    fails(
        &neatfield(&["plot", path(&run)]),
        "generations.jsonl, line 1",
    );
    let _ = std::fs::remove_dir_all(&dir);
}
