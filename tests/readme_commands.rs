//! Every command in README.md's `sh` blocks runs as written (in a short variant where it is
//! long) and ends as the README says: a new user can follow the guide from a fresh clone.
//!
//! A line is a `neatfield ...` or `cargo run --release -- ...` command (run with the built
//! binary), or a shell helper (`mkdir`, `tar`, `cd`, `ls`). The set-up's own commands and those
//! that need a server or a viewer are listed in [`NOT_RUN_HERE`] with where they are tested; a
//! command in neither is a failure, so the README cannot gain an unchecked command. A line whose
//! comment says `exits 1` must exit 1.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Commands the README shows that this test does not run, each with the test that covers it.
const NOT_RUN_HERE: &[(&str, &str)] = &[
    ("cargo test --workspace --release", "CI runs it (.ci/run)"),
    (
        "cargo install --path .",
        "installs into ~/.cargo/bin, outside the test's folder",
    ),
    ("nats-server", "tests/nats_cli.rs starts its own server"),
    (
        "neatfield worker",
        "tests/nats_cli.rs and tests/nats_churn.rs",
    ),
    ("--nats", "tests/nats_cli.rs"),
    (
        "--live",
        "tests/live.rs (a live view serves until its viewer goes)",
    ),
    (
        "screenshot.sh",
        "needs Chromium and Foxglove Studio from npm (docs/foxglove.md)",
    ),
];

/// Short variants: an option's value replaced (or the option added) so that a command the
/// README runs for minutes runs for seconds here.
fn shorten(args: &mut Vec<String>) {
    let Some(command) = args.first().cloned() else {
        return;
    };
    let set =
        |args: &mut Vec<String>, key: &str, value: &str| match args.iter().position(|a| a == key) {
            Some(i) if i + 1 < args.len() => args[i + 1] = value.to_string(),
            _ => {
                args.push(key.to_string());
                args.push(value.to_string());
            }
        };
    let resumes = args.iter().any(|a| a == "--resume");
    match command.as_str() {
        "evolve" if resumes && args.iter().any(|a| a == "--generations") => {
            set(args, "--generations", "4");
        }
        "evolve" if resumes => {}
        "evolve" => {
            set(args, "--population", "60");
            set(args, "--generations", "2");
        }
        "experiment" if !args.iter().any(|a| a == "--summarize" || a == "--compare") => {
            set(args, "--runs", "2");
            set(args, "--population", "60");
            set(args, "--generations", "2");
        }
        "regress" => set(args, "--layouts", "2"),
        "bench" if !args.iter().any(|a| a == "--scene") => set(args, "--evaluations", "5"),
        _ => {}
    }
}

/// Splits a shell line into words: spaces separate, '...' and "..." quote, `#` starts a
/// comment outside quotes.
fn words(line: &str) -> (Vec<String>, String) {
    let mut out = Vec::new();
    let mut word = String::new();
    let mut quote: Option<char> = None;
    let mut in_word = false;
    let mut chars = line.chars().peekable();
    let mut comment = String::new();
    while let Some(c) = chars.next() {
        match (quote, c) {
            (Some(q), c) if c == q => quote = None,
            (Some(_), c) => word.push(c),
            (None, '\'' | '"') => {
                quote = Some(c);
                in_word = true;
            }
            (None, '#') if !in_word => {
                comment = chars.collect();
                break;
            }
            (None, c) if c.is_whitespace() => {
                if in_word {
                    out.push(std::mem::take(&mut word));
                    in_word = false;
                }
            }
            (None, c) => {
                word.push(c);
                in_word = true;
            }
        }
    }
    if in_word {
        out.push(word);
    }
    (out, comment)
}

/// The README's `sh` lines, in order.
fn readme_lines(readme: &str) -> Vec<String> {
    let mut lines = Vec::new();
    let mut inside = false;
    for line in readme.lines() {
        let t = line.trim();
        if t.starts_with("```") {
            inside = !inside && t == "```sh";
            continue;
        }
        if inside && !t.is_empty() && !t.starts_with('#') {
            lines.push(t.to_string());
        }
    }
    lines
}

/// The checkout's folders a README command reads, linked into the scratch folder so commands
/// run as a user at the top of the checkout runs them, and write nothing into the checkout.
const LINKED: &[&str] = &["docs", "tests", "logs", "evolution", "scenarios", "robot"];

fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("neatfield-readme-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in LINKED {
        std::os::unix::fs::symlink(root.join(name), dir.join(name)).unwrap();
    }
    dir
}

#[test]
fn every_readme_command_runs_as_written() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let lines = readme_lines(&readme);
    assert!(
        lines.len() > 10,
        "README.md has only {} commands",
        lines.len()
    );
    let dir = scratch();
    let binary = env!("CARGO_BIN_EXE_neatfield");
    let mut ran = 0;
    let mut failures = Vec::new();
    for line in &lines {
        if let Some((_, why)) = NOT_RUN_HERE.iter().find(|(key, _)| line.contains(key)) {
            eprintln!("not run here ({why}): {line}");
            continue;
        }
        let (mut args, comment) = words(line);
        let expected = if comment.contains("exits 1") { 1 } else { 0 };
        let program: String = match args.first().map(String::as_str) {
            Some("neatfield") => {
                args.remove(0);
                binary.to_string()
            }
            Some("cargo")
                if args.get(1..4) == Some(&["run".into(), "--release".into(), "--".into()][..]) =>
            {
                args.drain(0..4);
                binary.to_string()
            }
            Some(helper @ ("mkdir" | "tar" | "ls" | "cp" | "gunzip")) => {
                let helper = helper.to_string();
                args.remove(0);
                helper
            }
            _ => {
                failures.push(format!("neither run nor listed in NOT_RUN_HERE: {line}"));
                continue;
            }
        };
        if program == binary {
            shorten(&mut args);
        }
        let output = Command::new(&program)
            .args(&args)
            .current_dir(&dir)
            .output()
            .unwrap_or_else(|e| panic!("cannot start {program}: {e}"));
        ran += 1;
        let code = output.status.code();
        if code != Some(expected) {
            failures.push(format!(
                "{line}\n    ran as: {program} {}\n    exit {code:?} (expected {expected})\n    stderr: {}",
                args.join(" "),
                String::from_utf8_lossy(&output.stderr)
                    .lines()
                    .rev()
                    .take(6)
                    .collect::<Vec<_>>()
                    .into_iter()
                    .rev()
                    .collect::<Vec<_>>()
                    .join("\n            ")
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        failures.is_empty(),
        "README commands failed:\n{}",
        failures.join("\n")
    );
    assert!(ran >= 10, "only {ran} README commands ran");
}

#[test]
fn the_line_splitter_keeps_quotes_and_comments_apart() {
    let (w, c) = words(r#"neatfield episode --layout "s:10,l:30" --seed 3   # exits 1 here"#);
    assert_eq!(
        w,
        [
            "neatfield",
            "episode",
            "--layout",
            "s:10,l:30",
            "--seed",
            "3"
        ]
    );
    assert_eq!(c.trim(), "exits 1 here");
    let mut args: Vec<String> = ["regress", "--layouts", "100"].map(String::from).to_vec();
    shorten(&mut args);
    assert_eq!(args, ["regress", "--layouts", "2"]);
}
