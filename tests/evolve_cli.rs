//! `neatfield evolve` and `neatfield inspect` from the command line: the run folder, identical
//! records on one and two threads, resuming, and bad options.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod common;
use common::neatfield;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("neatfield-evolve-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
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

fn evolve(dir: &Path, threads: &str, generations: &str) -> Output {
    neatfield(&[
        "evolve",
        "--seed",
        "3",
        "--population",
        "40",
        "--generations",
        generations,
        "--threads",
        threads,
        "--quiet",
        "--settle-early",
        "--out",
        dir.to_str().expect("path"),
    ])
}

#[test]
fn a_small_run_writes_its_folder_and_repeats_on_any_thread_count() {
    let one = scratch("one");
    let two = scratch("two");
    let out = evolve(&one, "1", "3");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("champion:"));
    for file in [
        "config.toml",
        "run.json",
        "generations.jsonl",
        "species.jsonl",
        "champion.json",
        "checkpoint.json",
    ] {
        assert!(one.join(file).exists(), "{file} missing");
    }
    let protocol = std::fs::read_to_string(one.join("protocol.toml")).expect("protocol.toml");
    assert!(
        protocol.contains("name = \"paper\""),
        "an abstract run uses the paper's protocol"
    );
    assert!(evolve(&two, "2", "3").status.success());
    let a = records(&one);
    assert_eq!(a.len(), 3);
    assert_eq!(a, records(&two));
    // The champion is a genome that evaluate accepts.
    let champion = one.join("champion.json");
    let out = neatfield(&[
        "evaluate",
        "--genome",
        champion.to_str().expect("path"),
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A folder holding a run is not overwritten by a new one.
    let out = evolve(&one, "1", "3");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--resume"));
    let _ = std::fs::remove_dir_all(&one);
    let _ = std::fs::remove_dir_all(&two);
}

#[test]
fn resuming_a_finished_part_continues_to_the_same_records() {
    let whole = scratch("whole");
    let part = scratch("part");
    assert!(evolve(&whole, "2", "4").status.success());
    assert!(evolve(&part, "2", "2").status.success());
    // Raise the generation limit of the stopped run, as a user continuing it would.
    let config = part.join("config.toml");
    let text = std::fs::read_to_string(&config)
        .expect("config")
        .replace("generations = 2", "generations = 4");
    std::fs::write(&config, text).expect("config");
    let out = neatfield(&[
        "evolve",
        "--resume",
        part.to_str().expect("path"),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(records(&whole), records(&part));
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&part);
}

#[test]
fn inspect_prints_topology_and_dot() {
    let out = neatfield(&["inspect", "paper-fig5"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("5 fields (1 hidden), 6 couplings (5 enabled)"),
        "{text}"
    );
    let out = neatfield(&["inspect", "paper-fig5", "--dot"]);
    let dot = String::from_utf8_lossy(&out.stdout);
    assert!(dot.starts_with("digraph"));
    assert_eq!(dot.matches("->").count(), 6);
    assert_eq!(
        dot.matches("style=dashed").count(),
        1,
        "the disabled 2 -> 4 coupling"
    );
}

#[test]
fn bad_evolve_options_are_messages() {
    for (args, needle) in [
        (
            vec![
                "evolve",
                "--population",
                "0",
                "--out",
                "/tmp/neatfield-never",
            ],
            "population",
        ),
        (
            vec!["evolve", "--config", "/no/such/config.toml"],
            "/no/such/config.toml",
        ),
        (vec!["evolve", "--resume", "/no/such/run"], "/no/such/run"),
        (vec!["evolve", "--threads", "many"], "many"),
    ] {
        let out = neatfield(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            matches!(out.status.code(), Some(1) | Some(2)),
            "{args:?}: {stderr}"
        );
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
    assert!(!Path::new("/tmp/neatfield-never/checkpoint.json").exists());
}

#[test]
fn a_run_killed_mid_generation_resumes_to_the_same_end() {
    let whole = scratch("kill-whole");
    let killed = scratch("kill-part");
    let args = |dir: &Path| {
        vec![
            "evolve".to_string(),
            "--seed".into(),
            "8".into(),
            "--population".into(),
            "60".into(),
            "--generations".into(),
            "6".into(),
            "--quiet".into(),
            "--settle-early".into(),
            "--out".into(),
            dir.display().to_string(),
        ]
    };
    let out = Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args(args(&whole))
        .output()
        .expect("run");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut child = Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args(args(&killed))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("spawn");
    // SIGKILL once two generations are on disk, wherever the run then is.
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    loop {
        let lines = std::fs::read_to_string(killed.join("generations.jsonl"))
            .map_or(0, |t| t.lines().count());
        if lines >= 2 || std::time::Instant::now() > deadline {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.kill().expect("kill");
    let _ = child.wait();
    let out = neatfield(&[
        "evolve",
        "--resume",
        killed.to_str().expect("path"),
        "--quiet",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(records(&whole), records(&killed));
    assert_eq!(
        std::fs::read_to_string(whole.join("champion.json")).expect("champion"),
        std::fs::read_to_string(killed.join("champion.json")).expect("champion")
    );
    let _ = std::fs::remove_dir_all(&whole);
    let _ = std::fs::remove_dir_all(&killed);
}

/// A two-generation run on two threads into `dir`, with `options` (seed, population, ...).
fn small_run(dir: &Path, options: &[&str]) -> Output {
    let path = dir.to_str().expect("path");
    let mut args = vec![
        "evolve",
        "--generations",
        "2",
        "--threads",
        "2",
        "--quiet",
        "--settle-early",
        "--out",
        path,
    ];
    args.extend_from_slice(options);
    neatfield(&args)
}

/// The champions' recordings of a run folder: names and modification times.
fn champion_files(dir: &Path) -> Vec<(String, std::time::SystemTime)> {
    let mut files: Vec<_> = std::fs::read_dir(dir.join("champions"))
        .expect("champions/")
        .map(|e| {
            let e = e.expect("entry");
            let modified = e.metadata().expect("metadata").modified().expect("mtime");
            (e.file_name().to_string_lossy().into_owned(), modified)
        })
        .collect();
    files.sort();
    files
}

#[test]
fn record_champion_records_each_new_best_once_and_the_recording_replays() {
    let dir = scratch("record-champion");
    let path = dir.to_str().expect("path");
    let out = small_run(
        &dir,
        &[
            "--seed",
            "3",
            "--population",
            "30",
            "--record-champion",
            "--record-scenario",
            "table1-s1l0",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let first = champion_files(&dir);
    // Generation 0 always finds a champion; every file names a generation of the run.
    assert_eq!(first[0].0, "gen-0000.mcap");
    for (name, _) in &first {
        let n: usize = name
            .strip_prefix("gen-")
            .and_then(|s| s.strip_suffix(".mcap"))
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| panic!("unexpected file {name}"));
        assert!(n < 2, "{name}");
    }
    // Continuing the run records only champions found after it: earlier files stay untouched.
    let config = dir.join("config.toml");
    let text = std::fs::read_to_string(&config)
        .expect("config")
        .replace("generations = 2", "generations = 3");
    std::fs::write(&config, text).expect("config");
    let out = neatfield(&["evolve", "--resume", path, "--quiet", "--record-champion"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let after = champion_files(&dir);
    assert!(after.len() >= first.len());
    assert_eq!(&after[..first.len()], &first[..]);
    let (last, _) = after.last().expect("a recording");
    let file = dir.join("champions").join(last);
    let out = neatfield(&["replay", file.to_str().expect("path"), "--check"]);
    assert!(
        out.status.success(),
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_embodied_run_counts_what_the_prefilter_spared_and_confirms_by_default() {
    let default = evolution::EvolutionConfig::preset(evolution::config::Preset::Embodied)
        .stop
        .confirmation_evaluations;
    assert!(default > 0, "an embodied run confirms by default");
    for (confirm, expected) in [(None, default), (Some("0"), 0)] {
        let dir = scratch(&format!("embodied-{expected}"));
        let mut args = vec!["--fitness", "embodied", "--seed", "2", "--population", "20"];
        if let Some(n) = confirm {
            args.extend(["--confirm", n]);
        }
        let out = small_run(&dir, &args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(dir.join("embodied.jsonl")).expect("embodied.jsonl");
        let lines: Vec<serde_json::Value> = text
            .lines()
            .map(|l| serde_json::from_str(l).expect("JSON line"))
            .collect();
        assert_eq!(lines.len(), 2);
        for line in &lines {
            assert_eq!(line["genomes"], 20);
            let (embodied, saved) = (line["embodied"].as_u64(), line["saved"].as_u64());
            assert_eq!(embodied.zip(saved).map(|(e, s)| e + s), Some(20), "{line}");
            // The default share: at most a tenth of the 20 genomes run episodes.
            assert!(embodied.is_some_and(|e| e <= 2), "{line}");
            assert!(line["beyond_share"].is_u64(), "{line}");
        }
        let info = std::fs::read_to_string(dir.join("run.json")).expect("run.json");
        assert!(info.contains("\"embodied_share\": 0.1"), "{info}");
        // The episode settings are kept in the folder, whole.
        let kept = std::fs::read_to_string(dir.join("embodied.toml")).expect("embodied.toml");
        let kept: sim::fitness::EmbodiedSettings = toml::from_str(&kept).expect("settings");
        assert_eq!(kept, sim::fitness::EmbodiedSettings::default());
        // A damaged copy, or one from before welded grasps, stops a resume with the file named,
        // the checkpoint untouched.
        let checkpoint = std::fs::read(dir.join("checkpoint.json")).expect("checkpoint");
        let text = std::fs::read_to_string(dir.join("embodied.toml")).expect("embodied.toml");
        let earlier: String = text
            .lines()
            .filter(|l| !l.starts_with("weld_grasp"))
            .map(|l| format!("{l}\n"))
            .collect();
        assert_ne!(earlier, text);
        // One whose selection ran the multibody arm (before episodes.dynamics).
        let multibody: String = text
            .lines()
            .filter(|l| *l != "dynamics = \"kinematic\"")
            .map(|l| format!("{l}\n"))
            .collect();
        assert_ne!(multibody, text);
        for (copy, says) in [
            ("[episodes\n", "embodied.toml"),
            (earlier.as_str(), "earlier"),
            (multibody.as_str(), "no episodes.dynamics"),
        ] {
            std::fs::write(dir.join("embodied.toml"), copy).expect("write");
            // Asked to go on: a finished run is only reported, whatever build made it.
            let out = Command::new(env!("CARGO_BIN_EXE_neatfield"))
                .args([
                    "evolve",
                    "--resume",
                    dir.to_str().expect("path"),
                    "--generations",
                    "50",
                ])
                .output()
                .expect("run");
            assert!(!out.status.success());
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert!(stderr.contains(says), "{stderr}");
            assert_eq!(
                std::fs::read(dir.join("checkpoint.json")).ok(),
                Some(checkpoint.clone())
            );
        }
        let config = std::fs::read_to_string(dir.join("config.toml")).expect("config.toml");
        assert!(
            config.contains(&format!("confirmation_evaluations = {expected}")),
            "{config}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn an_embodied_run_takes_its_episode_settings_from_a_file() {
    let dir = scratch("embodied-file");
    let file = scratch("embodied-file-settings").with_extension("toml");
    std::fs::write(
        &file,
        "[episodes]\nrandom = 2\n[weights]\npromptness = 0.5\n",
    )
    .expect("write");
    let file_arg = file.to_str().expect("path");
    let out = small_run(
        &dir,
        &[
            "--fitness",
            "embodied",
            "--population",
            "20",
            "--embodied",
            file_arg,
            "--confirm",
            "1",
            // Every genome passes the pre-filter, so the share's genomes run episodes.
            "--prefilter",
            "0",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Each generation logs its champion's pooled record: at least one episode (a genome stops
    // at its first wrong one; the 2 random ones run only after the 8 Table 1 ones are right).
    let text = std::fs::read_to_string(dir.join("embodied.jsonl")).expect("embodied.jsonl");
    for line in text.lines() {
        let line: serde_json::Value = serde_json::from_str(line).expect("JSON line");
        let (episodes, right) = (
            line["champion_episodes"].as_u64(),
            line["champion_right"].as_u64(),
        );
        assert!(episodes.is_some_and(|n| n >= 1), "{line}");
        assert!(right.zip(episodes).is_some_and(|(r, n)| r <= n), "{line}");
        assert!(line["champion_confirmed"].is_boolean(), "{line}");
    }
    let kept = std::fs::read_to_string(dir.join("embodied.toml")).expect("embodied.toml");
    let kept: sim::fitness::EmbodiedSettings = toml::from_str(&kept).expect("settings");
    assert_eq!(
        (kept.episodes.random, kept.weights.promptness),
        (2, 0.5),
        "the file's keys are kept"
    );
    assert_eq!(
        kept.oracle,
        sim::fitness::EmbodiedSettings::default().oracle
    );
    let config = std::fs::read_to_string(dir.join("config.toml")).expect("config.toml");
    assert!(config.contains("confirmation_evaluations = 1"), "{config}");
    assert!(config.contains("elite_with_record = true"), "{config}");
    let config: evolution::EvolutionConfig = toml::from_str(&config).expect("config");
    // Clean records live on, species breed from genomes that ran episodes, and several
    // candidates a generation go to confirmation.
    assert_eq!(
        (
            config.reproduction.clean_elites,
            config.reproduction.parent_floor,
            config.stop.candidates
        ),
        (3, Some(1.0), 8)
    );
    // The threshold adapts to keep the species few, never below the paper's 4.0.
    assert_eq!(
        (
            config.speciation.target_species,
            config.speciation.threshold_min,
            config.speciation.threshold_step
        ),
        (10, 4.0, 0.5)
    );
    // Its pre-filter is the paper's objectives on four layouts, unless the run names a protocol.
    let protocol = std::fs::read_to_string(dir.join("protocol.toml")).expect("protocol.toml");
    let protocol: scenarios::Protocol = toml::from_str(&protocol).expect("protocol");
    assert_eq!(protocol.name, "paper-layouts");
    // A misspelt key and --embodied without embodied fitness are messages, and make no folder.
    std::fs::write(&file, "[weights]\npromptnes = 1\n").expect("write");
    for (options, says) in [
        (
            vec!["--fitness", "embodied", "--embodied", file_arg],
            "promptnes",
        ),
        (vec!["--embodied", file_arg], "--fitness embodied"),
    ] {
        let other = scratch("embodied-file-bad");
        let out = small_run(&other, &options);
        assert!(!out.status.success());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(says), "{stderr}");
        assert!(!other.exists(), "no run folder for a refused run");
    }
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&file);
}

#[test]
fn an_episode_file_that_sets_the_confirmations_is_refused_with_where_they_went() {
    let dir = scratch("embodied-old-confirmations");
    let file = scratch("embodied-old-confirmations-settings").with_extension("toml");
    std::fs::write(&file, "[episodes]\nconfirmations = 3\n").expect("write");
    let out = small_run(
        &dir,
        &[
            "--fitness",
            "embodied",
            "--embodied",
            file.to_str().expect("path"),
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    assert!(
        stderr.contains("episodes.confirmations")
            && stderr.contains("stop.confirmation_evaluations"),
        "{stderr}"
    );
    assert!(!dir.join("checkpoint.json").exists());
    let _ = std::fs::remove_file(&file);
}

#[test]
fn an_embodied_run_records_its_champions_in_its_own_episode_settings() {
    let dir = scratch("record-champion-embodied");
    let file = scratch("record-champion-embodied-settings").with_extension("toml");
    // Episodes end after 4 s of simulated time instead of the default 60 s.
    std::fs::write(
        &file,
        "[control]\nmax_time_s = 4.0\n[episodes]\nscenarios = [\"table1-s1l0\"]\nrandom = 0\n",
    )
    .expect("write");
    let out = small_run(
        &dir,
        &[
            "--fitness",
            "embodied",
            "--population",
            "20",
            "--embodied",
            file.to_str().expect("path"),
            "--confirm",
            "0",
            "--record-champion",
            "--record-scenario",
            "table1-s1l0",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let recording = dir.join("champions").join("gen-0000.mcap");
    let out = neatfield(&["replay", recording.to_str().expect("path"), "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let replay: serde_json::Value = serde_json::from_slice(&out.stdout).expect("replay JSON");
    let duration = replay["duration_s"].as_f64().expect("duration_s");
    assert!(
        duration <= 4.1,
        "recorded {duration} s, not the run's 4 s episodes"
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&file);
}

#[test]
fn a_configuration_file_can_let_settles_stop_early() {
    let dir = scratch("settle-config");
    std::fs::create_dir_all(&dir).expect("scratch");
    let config = dir.join("early.toml");
    std::fs::write(&config, "settle_early = true\n").expect("config");
    let run = |name: &str, with_config: bool| {
        let out = dir.join(name);
        let mut args = vec![
            "evolve",
            "--seed",
            "3",
            "--population",
            "20",
            "--generations",
            "1",
            "--quiet",
            "--out",
            out.to_str().expect("path"),
        ];
        if with_config {
            args.extend(["--config", config.to_str().expect("path")]);
        }
        let o = neatfield(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let info: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).expect("run.json"))
                .expect("JSON");
        info["settle_early"].clone()
    };
    assert_eq!(run("given", true), serde_json::Value::Bool(true));
    assert_eq!(run("default", false), serde_json::Value::Bool(false));
    let _ = std::fs::remove_dir_all(&dir);
}
