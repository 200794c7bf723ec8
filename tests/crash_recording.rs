//! A recording process killed (SIGKILL) mid-episode: `replay` reads the cut file up to its
//! last complete message and says how much it recovered, `replay --check` confirms that prefix
//! against a new run, and `repair` writes a finished file (summary and index) that this crate's
//! reader reads whole.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

use logs::{Completeness, Recording};

/// The cut file must hold more than the inputs and a few chunks before the kill, bytes
/// (a whole table1-s2l1 recording is about 5.9 MB).
const GROWN: u64 = 1_500_000;
/// How often the file's size is looked at.
const POLL: Duration = Duration::from_millis(5);

fn neatfield(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args(args)
        .output()
        .expect("run neatfield")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn scratch() -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("crash-recording");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

/// Records table1-s2l1 into `path` and kills the process once the file has grown.
fn record_and_kill(path: &Path) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args([
            "episode",
            "--genome",
            "paper-fig5",
            "--scenario",
            "table1-s2l1",
        ])
        .arg("--record")
        .arg(path)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start the episode");
    loop {
        if std::fs::metadata(path).is_ok_and(|m| m.len() > GROWN) {
            break;
        }
        if let Some(status) = child.try_wait().expect("wait") {
            panic!("the episode ended ({status}) before its file reached {GROWN} bytes");
        }
        std::thread::sleep(POLL);
    }
    // Child::kill sends SIGKILL: no handler runs, the file is left as the crash leaves it.
    child.kill().expect("kill");
    let status = child.wait().expect("wait");
    use std::os::unix::process::ExitStatusExt;
    assert_eq!(status.signal(), Some(9), "{status}");
}

#[test]
fn a_recording_killed_mid_episode_is_recovered_checked_and_repaired() {
    let dir = scratch();
    let cut = dir.join("cut.mcap");
    record_and_kill(&cut);
    let bytes = std::fs::read(&cut).expect("the cut file");
    assert!(
        !logs::salvage::is_finished(&bytes),
        "the file was finished before the kill"
    );
    let cut_arg = cut.to_str().expect("path");

    // replay: the prefix, with how much was recovered.
    let out = neatfield(&["replay", cut_arg]);
    let err = text(&out.stderr);
    assert!(out.status.success(), "{err}");
    let recovered: u64 = err
        .split("recovered ")
        .nth(1)
        .and_then(|s| s.split(" messages of the cut file").next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no count of the messages recovered: {err}"));
    assert!(recovered > 0, "{err}");
    assert!(err.contains("it ends at t = "), "{err}");
    assert!(
        text(&out.stdout).contains("outcome: not recorded"),
        "{}",
        text(&out.stdout)
    );

    // replay --check: the recovered decisions are the first ones of a new run.
    let out = neatfield(&["replay", cut_arg, "--check"]);
    let said = text(&out.stdout);
    assert!(out.status.success(), "{said}{}", text(&out.stderr));
    assert!(said.contains("identical up to the cut"), "{said}");

    // repair: a finished file, read whole by this crate's reader.
    let fixed = dir.join("fixed.mcap");
    let fixed_arg = fixed.to_str().expect("path");
    let out = neatfield(&["repair", cut_arg, "-o", fixed_arg]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let r = Recording::open(&fixed).expect("the repaired file");
    let Completeness::Rebuilt(recovery) = &r.completeness else {
        panic!("not a rebuilt file: {:?}", r.completeness);
    };
    assert_eq!(recovery.messages, recovered);
    let index = r.index().expect("summary and index");
    assert!(index.chunks > 0, "{index:?}");
    assert_eq!(index.counted_messages, recovered, "{index:?}");
    assert_eq!(index.indexed_messages, recovered, "{index:?}");
    // Every message readable: each topic decodes as the raw bytes it is.
    let read: u64 = r.topics.values().map(|t| t.messages).sum();
    assert_eq!(read, recovered);
    assert!(r.inputs().is_ok());

    // The cut file is left as it was, and an existing output is not overwritten.
    assert!(std::fs::read(&cut).expect("cut") == bytes);
    let again = neatfield(&["repair", cut_arg, "-o", fixed_arg]);
    assert!(!again.status.success());
    assert!(
        text(&again.stderr).contains("exists"),
        "{}",
        text(&again.stderr)
    );
    let onto_itself = neatfield(&["repair", cut_arg, "-o", cut_arg, "--force"]);
    assert!(!onto_itself.status.success());
    assert!(std::fs::read(&cut).expect("cut") == bytes);
}
