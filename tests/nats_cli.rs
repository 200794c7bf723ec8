//! Evaluation through NATS JetStream workers gives what a local run gives: `regress` and a
//! short abstract `evolve`, run locally and with two workers, also when a worker is killed
//! (-9) mid-generation, when the coordinator is killed and resumed, and when a worker of
//! another build refuses the jobs. Each test starts its own `nats-server -js` on a free
//! loopback port (`.ci/run` installs it when missing).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::{Mutex, OnceLock};
use std::time::{Duration, Instant};

use cluster::testing::TestServer;
use serde_json::Value;

/// The tests share two cores: one at a time.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}

fn neatfield(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run neatfield")
}

/// A worker process, killed when dropped.
struct Worker(Child, PathBuf);

impl Worker {
    fn start(url: &str, name: &str, extra: &[&str], log: &Path) -> Worker {
        let file = std::fs::File::create(log).expect("worker log");
        let child = Command::new(env!("CARGO_BIN_EXE_neatfield"))
            .args(["worker", "--nats", url, "--threads", "1", "--name", name])
            .args(["--status-every", "1"])
            .args(extra)
            .stdout(Stdio::null())
            .stderr(file)
            .spawn()
            .expect("start a worker");
        Worker(child, log.to_path_buf())
    }

    fn log(&self) -> String {
        std::fs::read_to_string(&self.1).unwrap_or_default()
    }

    fn kill(&mut self) {
        let _ = self.0.kill(); // SIGKILL
        let _ = self.0.wait();
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.kill();
    }
}

fn temp(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("neatfield-nats-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temporary folder");
    dir
}

/// `value` without its wall-clock times.
fn without_wall_times(value: &mut Value) {
    match value {
        Value::Object(map) => {
            map.retain(|k, _| !k.starts_with("wall_time"));
            map.values_mut().for_each(without_wall_times);
        }
        Value::Array(items) => items.iter_mut().for_each(without_wall_times),
        _ => {}
    }
}

fn regress(extra: &[&str]) -> (Value, Output) {
    let mut args = vec![
        "regress",
        "--genome",
        "paper-fig5",
        "--layouts",
        "20",
        "--seed",
        "7",
        "--json",
    ];
    args.extend_from_slice(extra);
    let out = neatfield(&args);
    let mut value: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "regress printed no JSON ({e}): {}",
            String::from_utf8_lossy(&out.stderr)
        )
    });
    without_wall_times(&mut value);
    (value, out)
}

#[test]
fn regress_through_two_workers_is_identical_to_a_local_run() {
    let _one = serial();
    let (local, local_out) = regress(&[]);
    let server = TestServer::start();
    let dir = temp("regress");
    let _a = Worker::start(server.url(), "wa", &[], &dir.join("a.log"));
    let _b = Worker::start(server.url(), "wb", &[], &dir.join("b.log"));
    let (remote, remote_out) = regress(&["--nats", server.url(), "--nats-timeout", "120"]);
    assert_eq!(local_out.status.code(), remote_out.status.code());
    assert_eq!(
        local,
        remote,
        "{}",
        String::from_utf8_lossy(&remote_out.stderr)
    );
}

/// The run folder's files that must be identical, wall times left out.
fn run_files(dir: &Path) -> Vec<(String, Value)> {
    let mut files = Vec::new();
    for name in ["checkpoint.json", "champion.json"] {
        let text =
            std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        files.push((name.to_string(), serde_json::from_str(&text).expect(name)));
    }
    let text = std::fs::read_to_string(dir.join("generations.jsonl")).expect("generations.jsonl");
    for (i, line) in text.lines().enumerate() {
        let mut value: Value = serde_json::from_str(line).expect("generation record");
        without_wall_times(&mut value);
        files.push((format!("generations.jsonl:{}", i + 1), value));
    }
    files
}

const EVOLVE: [&str; 8] = [
    "evolve",
    "--seed",
    "3",
    "--population",
    "200",
    "--generations",
    "6",
    "--quiet",
];

fn evolve(out: &Path, extra: &[&str]) -> Output {
    let mut args: Vec<&str> = EVOLVE.to_vec();
    let out = out.to_str().expect("UTF-8 path");
    args.extend_from_slice(&["--out", out]);
    args.extend_from_slice(extra);
    neatfield(&args)
}

/// The local run, once for every test.
fn local_run() -> &'static Vec<(String, Value)> {
    static LOCAL: OnceLock<Vec<(String, Value)>> = OnceLock::new();
    LOCAL.get_or_init(|| {
        let dir = temp("evolve-local");
        let out = evolve(&dir.join("run"), &[]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        run_files(&dir.join("run"))
    })
}

fn assert_same(remote: &Path, stderr: &str) {
    let local = local_run();
    let remote = run_files(remote);
    assert_eq!(local.len(), remote.len(), "{stderr}");
    for ((name, a), (_, b)) in local.iter().zip(&remote) {
        assert!(a == b, "{name} differs\n{stderr}");
    }
}

#[test]
fn abstract_evolve_through_two_workers_is_identical_to_a_local_run() {
    let _one = serial();
    local_run();
    let server = TestServer::start();
    let dir = temp("evolve-two");
    let _a = Worker::start(server.url(), "wa", &[], &dir.join("a.log"));
    let _b = Worker::start(server.url(), "wb", &[], &dir.join("b.log"));
    let out = evolve(
        &dir.join("run"),
        &["--nats", server.url(), "--nats-timeout", "120"],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert_same(&dir.join("run"), &stderr);
}

/// Waits until `done` holds, for at most `limit`.
fn wait_until(limit: Duration, mut done: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        if done() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    false
}

/// Lines of generations.jsonl written so far.
fn generations_written(run: &Path) -> usize {
    std::fs::read_to_string(run.join("generations.jsonl")).map_or(0, |t| t.lines().count())
}

#[test]
fn a_worker_killed_mid_generation_changes_nothing() {
    let _one = serial();
    local_run();
    let server = TestServer::start();
    let dir = temp("evolve-kill");
    let run = dir.join("run");
    let mut a = Worker::start(server.url(), "wa", &[], &dir.join("a.log"));
    let coordinator = Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args(EVOLVE)
        .args([
            "--out",
            run.to_str().expect("UTF-8"),
            "--nats",
            server.url(),
        ])
        .args(["--nats-timeout", "120"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start the coordinator");
    // Mid-generation: after the first generation, once the worker has done a job of the next.
    assert!(
        wait_until(Duration::from_secs(300), || generations_written(&run) >= 1),
        "no generation done: {}",
        a.log()
    );
    std::thread::sleep(Duration::from_millis(1500));
    a.kill();
    let _b = Worker::start(server.url(), "wb", &[], &dir.join("b.log"));
    let out = coordinator.wait_with_output().expect("coordinator");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert_same(&run, &stderr);
}

#[test]
fn a_coordinator_killed_and_resumed_gives_the_uninterrupted_run() {
    let _one = serial();
    local_run();
    let server = TestServer::start();
    let dir = temp("evolve-resume");
    let run = dir.join("run");
    let _a = Worker::start(server.url(), "wa", &[], &dir.join("a.log"));
    let _b = Worker::start(server.url(), "wb", &[], &dir.join("b.log"));
    let mut coordinator = Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args(EVOLVE)
        .args([
            "--out",
            run.to_str().expect("UTF-8"),
            "--nats",
            server.url(),
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("start the coordinator");
    assert!(wait_until(
        Duration::from_secs(300),
        || generations_written(&run) >= 2
    ));
    std::thread::sleep(Duration::from_millis(700));
    let _ = coordinator.kill();
    let _ = coordinator.wait();
    let resumed = neatfield(&[
        "evolve",
        "--resume",
        run.to_str().expect("UTF-8"),
        "--quiet",
        "--nats",
        server.url(),
        "--nats-timeout",
        "120",
    ]);
    let stderr = String::from_utf8_lossy(&resumed.stderr);
    assert!(resumed.status.success(), "{stderr}");
    assert_same(&run, &stderr);
}

#[test]
fn a_worker_of_another_build_is_refused_and_the_run_goes_on() {
    let _one = serial();
    let (local, _) = regress(&[]);
    let server = TestServer::start();
    let dir = temp("refused");
    let bad = Worker::start(
        server.url(),
        "w3",
        &["--claim-commit", "abc123"],
        &dir.join("bad.log"),
    );
    // The refusing worker takes the first jobs before the good one is there.
    std::thread::sleep(Duration::from_millis(500));
    let _good = Worker::start(server.url(), "wgood", &[], &dir.join("good.log"));
    let (remote, out) = regress(&["--nats", server.url(), "--nats-timeout", "120"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(local, remote, "{stderr}");
    let shown = stderr
        .matches("worker w3 runs a different build (0.1.0 abc123")
        .count();
    assert_eq!(shown, 1, "{stderr}\nworker: {}", bad.log());
}
