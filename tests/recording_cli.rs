//! The recording commands' output files and messages: `episode --record` and `import -o`
//! refuse an existing file (unless --force) or a missing folder before any work; `replay
//! --plot` names the file it could not write and writes SVG too; `replay` prints its events in
//! time order and the episode's fluency; `episode --live` runs at the pace asked for.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use logs::Recording;

fn neatfield(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run neatfield")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn scratch() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("recording-cli");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("scratch folder");
        dir
    })
}

fn arg(path: &Path) -> &str {
    path.to_str().expect("a UTF-8 path")
}

/// One recording of table1-s1l0 (5.5 s), shared.
fn recording() -> &'static Path {
    static FILE: OnceLock<PathBuf> = OnceLock::new();
    FILE.get_or_init(|| {
        let path = scratch().join("s1l0.mcap");
        let out = neatfield(&[
            "episode",
            "--genome",
            "paper-fig5",
            "--scenario",
            "table1-s1l0",
            "--record",
            arg(&path),
        ]);
        assert!(out.status.success(), "{}", text(&out.stderr));
        path
    })
}

#[test]
fn episode_refuses_an_existing_recording_before_the_episode() {
    let path = scratch().join("exists.mcap");
    std::fs::write(&path, b"keep me").expect("write");
    let out = neatfield(&[
        "episode",
        "--genome",
        "paper-fig5",
        "--scenario",
        "table1-s2l1",
        "--record",
        arg(&path),
    ]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("exists.mcap exists") && err.contains("--force"),
        "{err}"
    );
    // Refused before the work: no episode was run or printed.
    assert!(text(&out.stdout).is_empty(), "{}", text(&out.stdout));
    assert_eq!(std::fs::read(&path).expect("read"), b"keep me");
}

#[test]
fn episode_refuses_a_missing_folder_before_the_episode() {
    let path = scratch().join("no-such-folder/x.mcap");
    let out = neatfield(&[
        "episode",
        "--genome",
        "paper-fig5",
        "--scenario",
        "table1-s2l1",
        "--record",
        arg(&path),
    ]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("no-such-folder") && err.contains("does not exist"),
        "{err}"
    );
    assert!(text(&out.stdout).is_empty(), "{}", text(&out.stdout));
}

#[test]
fn episode_force_replaces_a_recording() {
    let path = scratch().join("replaced.mcap");
    std::fs::write(&path, b"old").expect("write");
    let out = neatfield(&[
        "episode",
        "--genome",
        "paper-fig5",
        "--scenario",
        "table1-s1l0",
        "--record",
        arg(&path),
        "--force",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let r = Recording::open(&path).expect("a recording");
    assert_eq!(r.completeness, logs::Completeness::Finished);
}

#[test]
fn import_refuses_an_existing_output_unless_forced() {
    let composer = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/composer-deployed.json"
    );
    let out_path = scratch().join("imported.json");
    std::fs::write(&out_path, b"keep me").expect("write");
    let out = neatfield(&["import", composer, "-o", arg(&out_path)]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("imported.json exists") && err.contains("--force"),
        "{err}"
    );
    assert_eq!(std::fs::read(&out_path).expect("read"), b"keep me");
    let out = neatfield(&["import", composer, "-o", arg(&out_path), "--force"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let genome = std::fs::read_to_string(&out_path).expect("read");
    assert!(genome.contains("fields"), "{genome}");
}

#[test]
fn replay_plot_into_a_missing_folder_names_the_plot() {
    let plot = scratch().join("no-folder/x.png");
    let out = neatfield(&["replay", arg(recording()), "--plot", arg(&plot)]);
    assert!(!out.status.success());
    let err = text(&out.stderr);
    assert!(
        err.contains("no-folder/x.png") && err.contains("does not exist"),
        "{err}"
    );
    assert!(
        !err.contains("Error(") && !err.contains("recording "),
        "{err}"
    );
    let out = neatfield(&["replay", arg(recording()), "--plot", "x.gif"]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains(".png or .svg"));
}

#[test]
fn replay_plots_png_and_svg() {
    for (name, start) in [("field.png", &b"\x89PNG"[..]), ("field.svg", &b"<svg"[..])] {
        let plot = scratch().join(name);
        let out = neatfield(&["replay", arg(recording()), "--plot", arg(&plot)]);
        assert!(out.status.success(), "{name}: {}", text(&out.stderr));
        let bytes = std::fs::read(&plot).expect("plot written");
        assert!(bytes.starts_with(start), "{name}");
        if name.ends_with(".svg") {
            let svg = String::from_utf8_lossy(&bytes);
            for label in ["the output field", "u (activation)", "approach frame"] {
                assert!(svg.contains(label), "{label} not in the SVG");
            }
        }
    }
}

#[test]
fn replay_prints_events_in_time_order() {
    let out = neatfield(&["replay", arg(recording()), "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let at: Vec<f64> = report["events"]
        .as_array()
        .expect("events")
        .iter()
        .map(|e| e["at"].as_f64().expect("at"))
        .collect();
    assert!(at.len() > 3);
    assert!(at.windows(2).all(|w| w[0] <= w[1]), "{at:?}");
    // The oracle's verdicts (logged at the end) are among the events they judge.
    let texts: Vec<&str> = report["events"]
        .as_array()
        .expect("events")
        .iter()
        .filter_map(|e| e["text"].as_str())
        .collect();
    let verdict = texts
        .iter()
        .position(|t| t.contains("oracle: expected"))
        .expect("a verdict");
    assert!(
        verdict + 1 < texts.len(),
        "the verdict is not last: {texts:?}"
    );
}

#[test]
fn a_recording_carries_the_episodes_fluency() {
    let out = neatfield(&["replay", arg(recording()), "--json"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let recorded: serde_json::Value = report["outcome"]["fluency"]
        .as_str()
        .map(|s| serde_json::from_str(s).expect("fluency JSON"))
        .expect("the episode metadata has its fluency");
    let out = neatfield(&[
        "episode",
        "--genome",
        "paper-fig5",
        "--scenario",
        "table1-s1l0",
        "--json",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let episode: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    assert_eq!(recorded, episode["fluency"]);
    let out = neatfield(&["replay", arg(recording())]);
    let printed = text(&out.stdout);
    assert!(
        printed
            .lines()
            .any(|l| l.starts_with("fluency: human idle") && l.contains("functional delay")),
        "{printed}"
    );
}

#[test]
fn episode_live_runs_at_the_pace_asked_for() {
    let out = neatfield(&[
        "episode",
        "--genome",
        "paper-fig5",
        "--scenario",
        "table1-s1l0",
        "--live=0",
        "--speed",
        "4",
        "--json",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let sim = report["sim_time_s"].as_f64().expect("sim time");
    let wall = report["wall_time_s"].as_f64().expect("wall time");
    // Paced: it cannot end sooner than the simulated time at 4x (a lower bound only).
    assert!(wall >= sim / 4.0 * 0.99, "{sim} s simulated in {wall} s");
}
