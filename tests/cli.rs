//! The `neatfield` command: outputs in their documented shapes, and bad input ends with a message
//! and exit status 1 or 2 (clap's usage errors), never a panic (101).

use std::path::PathBuf;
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

fn scratch(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("neatfield-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("scratch file");
    path
}

fn fails_cleanly(args: &[&str], needle: &str) {
    let out = neatfield(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let code = out.status.code().expect("exit code");
    assert!(code == 1 || code == 2, "{args:?}: exit {code}\n{stderr}");
    assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    assert!(
        stderr.contains(needle),
        "{args:?}: `{needle}` not in:\n{stderr}"
    );
}

#[test]
fn evaluate_prints_the_documented_json() {
    let v = json(&neatfield(&[
        "evaluate",
        "--genome",
        "scenarios/genomes/paper-fig5.json",
        "--json",
        "--seed",
        "9",
    ]));
    assert_eq!(v["protocol"], "paper");
    let objectives = v["objectives"].as_array().expect("objectives");
    assert_eq!(objectives.len(), 7);
    assert!(objectives
        .iter()
        .all(|o| o.as_f64().expect("number") >= 0.9));
    assert_eq!(v["success"], true);
    assert!(v["total"].as_f64().expect("total") >= 0.9);
}

#[test]
fn simulate_prints_every_field() {
    let v = json(&neatfield(&[
        "simulate",
        "--genome",
        "paper-fig5",
        "--stimulus",
        "1:10",
        "--stimulus",
        "1:50",
        "--stimulus",
        "3:10:6:3",
        "--steps",
        "500",
        "--no-noise",
        "--json",
    ]));
    assert_eq!(v["steps"], 500);
    let fields = v["fields"].as_array().expect("fields");
    assert_eq!(fields.len(), 5);
    for f in fields {
        assert_eq!(f["u"].as_array().expect("u").len(), 60);
    }
    let output = fields.iter().find(|f| f["id"] == 4).expect("output field");
    let bumps = output["bumps"].as_array().expect("bumps");
    assert_eq!(bumps.len(), 1);
    assert_eq!(bumps[0]["centroid"], 50.0);
}

#[test]
fn simulate_draws_a_plot() {
    let path = std::env::temp_dir().join(format!("neatfield-plot-{}.png", std::process::id()));
    let out = neatfield(&[
        "simulate",
        "--genome",
        "paper-fig5",
        "--stimulus",
        "1:10",
        "--steps",
        "50",
        "--plot",
        path.to_str().expect("path"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&path).expect("plot written");
    assert!(bytes.len() > 1000 && bytes.starts_with(b"\x89PNG"));
}

#[test]
fn imported_composer_file_scores_like_the_shipped_genome() {
    // The authors' published file of the deployed architecture (tests/fixtures/README.md).
    let composer = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/composer-deployed.json"
    );
    let out = std::env::temp_dir().join(format!("neatfield-import-{}.json", std::process::id()));
    let done = neatfield(&["import", composer, "-o", out.to_str().expect("path")]);
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    for seed in ["0", "4"] {
        let a = json(&neatfield(&[
            "evaluate",
            "--genome",
            out.to_str().expect("path"),
            "--json",
            "--seed",
            seed,
        ]));
        let b = json(&neatfield(&[
            "evaluate",
            "--genome",
            "paper-fig5",
            "--json",
            "--seed",
            seed,
        ]));
        assert_eq!(a["objectives"], b["objectives"]);
    }
}

#[test]
fn bad_input_gets_a_message_not_a_panic() {
    for (option, value) in [("--prefilter", "1.5"), ("--embodied-share", "0")] {
        fails_cleanly(
            &[
                "evolve",
                "--fitness",
                "embodied",
                option,
                value,
                "--out",
                "/tmp/never-made",
            ],
            option,
        );
    }
    fails_cleanly(
        &["evaluate", "--genome", "/no/such/genome.json"],
        "/no/such/genome.json",
    );
    let broken = scratch("broken.json", "{\"fields\": [");
    fails_cleanly(
        &["evaluate", "--genome", broken.to_str().expect("path")],
        "broken.json",
    );
    let nan = scratch(
        "nan.json",
        &std::fs::read_to_string("scenarios/genomes/paper-fig5.json")
            .expect("genome")
            .replacen("17.221122369509317", "NaN", 1),
    );
    fails_cleanly(
        &["evaluate", "--genome", nan.to_str().expect("path")],
        "tau",
    );
    fails_cleanly(
        &[
            "evaluate",
            "--genome",
            "paper-fig5",
            "--protocol",
            "nonsense",
        ],
        "nonsense",
    );
    let bad_protocol = scratch("bad.toml", "name = \"x\"\nphases = 3\n");
    fails_cleanly(
        &[
            "evaluate",
            "--genome",
            "paper-fig5",
            "--protocol",
            bad_protocol.to_str().expect("path"),
        ],
        "bad.toml",
    );
    fails_cleanly(
        &["evaluate", "--genome", "paper-fig5", "--seed", "-3"],
        "-3",
    );
    fails_cleanly(
        &["simulate", "--genome", "paper-fig5", "--stimulus", "1:ten"],
        "ten",
    );
    fails_cleanly(
        &["simulate", "--genome", "paper-fig5", "--stimulus", "9:10"],
        "9",
    );
    fails_cleanly(
        &[
            "simulate",
            "--genome",
            "paper-fig5",
            "--stimulus",
            "1:10:6:0",
        ],
        "sigma",
    );
    let settings = scratch("settings.toml", "dt = -5.0\n");
    fails_cleanly(
        &[
            "evaluate",
            "--genome",
            "paper-fig5",
            "--settings",
            settings.to_str().expect("path"),
        ],
        "dt",
    );
    let settings = scratch("unknown.toml", "dtt = 5.0\n");
    fails_cleanly(
        &[
            "evaluate",
            "--genome",
            "paper-fig5",
            "--settings",
            settings.to_str().expect("path"),
        ],
        "dtt",
    );
    fails_cleanly(
        &["import", "/no/such/composer.json"],
        "/no/such/composer.json",
    );
    let not_composer = scratch("not-composer.json", "{\"a\": 1}");
    fails_cleanly(
        &["import", not_composer.to_str().expect("path")],
        "not-composer.json",
    );
}

#[test]
#[cfg(unix)]
fn a_reader_that_stops_early_ends_the_program_quietly() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    // The reader is gone before the first line is printed (the simulation takes a while).
    let mut child = Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args(["simulate", "--genome", "paper-fig5", "--steps", "5000"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run neatfield");
    drop(child.stdout.take());
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .expect("stderr")
        .read_to_string(&mut stderr)
        .expect("stderr");
    let status = child.wait().expect("wait");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_ne!(status.code(), Some(101), "{stderr}");
}
