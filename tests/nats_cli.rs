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
    assert_same_files(local_run(), &run_files(remote), stderr);
}

/// Two runs' files (name, content) are the same, file by file.
fn assert_same_files(local: &[(String, Value)], remote: &[(String, Value)], stderr: &str) {
    assert_eq!(local.len(), remote.len(), "{stderr}");
    for ((name, a), (_, b)) in local.iter().zip(remote) {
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

/// The files of an embodied run folder that must be identical, wall times left out.
fn embodied_files(dir: &Path) -> Vec<(String, Value)> {
    let mut files = run_files(dir);
    let text = std::fs::read_to_string(dir.join("embodied.jsonl")).expect("embodied.jsonl");
    for (i, line) in text.lines().enumerate() {
        let mut value: Value = serde_json::from_str(line).expect("embodied record");
        // The generation's wall times in its stages.
        if let Value::Object(map) = &mut value {
            for key in ["abstract_s", "episodes_s", "confirmations_s"] {
                assert!(map.remove(key).is_some(), "{key} in {line}");
            }
        }
        files.push((format!("embodied.jsonl:{}", i + 1), value));
    }
    files
}

#[test]
fn embodied_evolve_through_two_workers_is_identical_to_a_local_run() {
    let _one = serial();
    let dir = temp("embodied");
    // Two Table 1 scenarios (their outcomes are over a megabyte of JSON, the server's default
    // message limit) and random layouts in stages, every genome past the pre-filter.
    let settings = dir.join("episodes.toml");
    std::fs::write(
        &settings,
        "[episodes]\nscenarios = [\"table1-s1l0\", \"table1-s2l1\"]\nrandom = 4\nstage_size = 2\n",
    )
    .expect("write");
    let run = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "evolve",
            "--fitness",
            "embodied",
            "--seed",
            "2",
            "--population",
            "30",
            "--generations",
            "3",
            "--prefilter",
            "0",
            "--confirm",
            "2",
            "--quiet",
            "--embodied",
            settings.to_str().expect("path"),
            "--out",
            out.to_str().expect("path"),
        ];
        args.extend_from_slice(extra);
        let output = neatfield(&args);
        let stderr = String::from_utf8_lossy(&output.stderr).to_string();
        assert!(output.status.success(), "{stderr}");
        (embodied_files(out), stderr)
    };
    let (local, _) = run(&dir.join("local"), &[]);
    let episodes: u64 = local
        .iter()
        .filter(|(name, _)| name.starts_with("embodied.jsonl"))
        .filter_map(|(_, v)| v["episodes"].as_u64())
        .sum();
    assert!(episodes > 0, "the run must run episodes to test them");
    let server = TestServer::start();
    let _a = Worker::start(server.url(), "wa", &[], &dir.join("a.log"));
    let _b = Worker::start(server.url(), "wb", &[], &dir.join("b.log"));
    let (remote, stderr) = run(
        &dir.join("remote"),
        &["--nats", server.url(), "--nats-timeout", "120"],
    );
    assert_same_files(&local, &remote, &stderr);
}

#[test]
fn credentials_in_the_url_work_and_are_never_shown() {
    let _one = serial();
    let (local, _) = regress(&[]);
    let secret = "hunter2secret";
    let server = TestServer::start_with(&["--user", "neat", "--pass", secret]);
    let dir = temp("credentials");
    let url = server
        .url()
        .replace("nats://", &format!("nats://neat:{secret}@"));
    let worker = Worker::start(&url, "wauth", &[], &dir.join("w.log"));
    let (remote, out) = regress(&["--nats", &url, "--nats-timeout", "120"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(local, remote, "{stderr}");
    assert!(
        worker.log().contains("connected to nats://***@127.0.0.1"),
        "{}",
        worker.log()
    );
    for (who, text) in [
        ("coordinator", stderr.to_string()),
        ("worker", worker.log()),
    ] {
        assert!(
            !text.contains(secret),
            "the {who} showed the password: {text}"
        );
    }
    // A wrong password: a clear error, the password masked, a non-zero exit.
    let wrong = format!("nats://neat:not{secret}@127.0.0.1:{}", server.port());
    let out = neatfield(&[
        "regress",
        "--genome",
        "paper-fig5",
        "--layouts",
        "2",
        "--nats",
        &wrong,
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("cannot connect") || stderr.contains("connect"),
        "{stderr}"
    );
    assert!(!stderr.contains(secret), "{stderr}");
}

/// A certificate authority and a server certificate for 127.0.0.1 signed by it, made with
/// `openssl` in `dir`: (ca.pem, server.pem, server.key).
fn certificates(dir: &Path) -> (PathBuf, PathBuf, PathBuf) {
    let openssl = |args: &[&str]| {
        let out = Command::new("openssl")
            .args(args)
            .current_dir(dir)
            .output()
            .expect("openssl is not installed: apt-get install -y openssl");
        assert!(
            out.status.success(),
            "openssl {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    openssl(&[
        "req",
        "-x509",
        "-newkey",
        "rsa:2048",
        "-nodes",
        "-keyout",
        "ca.key",
        "-out",
        "ca.pem",
        "-days",
        "2",
        "-subj",
        "/CN=neatfield test CA",
        "-addext",
        "basicConstraints=critical,CA:TRUE",
        "-addext",
        "keyUsage=critical,keyCertSign,cRLSign",
    ]);
    openssl(&[
        "req",
        "-newkey",
        "rsa:2048",
        "-nodes",
        "-keyout",
        "server.key",
        "-out",
        "server.csr",
        "-subj",
        "/CN=127.0.0.1",
    ]);
    std::fs::write(
        dir.join("server.ext"),
        "subjectAltName=IP:127.0.0.1\nbasicConstraints=CA:FALSE\n\
         keyUsage=digitalSignature,keyEncipherment\nextendedKeyUsage=serverAuth\n",
    )
    .expect("write");
    openssl(&[
        "x509",
        "-req",
        "-in",
        "server.csr",
        "-CA",
        "ca.pem",
        "-CAkey",
        "ca.key",
        "-CAcreateserial",
        "-out",
        "server.pem",
        "-days",
        "2",
        "-extfile",
        "server.ext",
    ]);
    (
        dir.join("ca.pem"),
        dir.join("server.pem"),
        dir.join("server.key"),
    )
}

#[test]
fn a_tls_server_is_reached_with_its_authority_and_refused_without() {
    let _one = serial();
    let (local, _) = regress(&[]);
    let dir = temp("tls");
    let (ca, cert, key) = certificates(&dir);
    let server = TestServer::start_with(&[
        "--tls",
        "--tlscert",
        cert.to_str().expect("path"),
        "--tlskey",
        key.to_str().expect("path"),
    ]);
    let url = format!("tls://127.0.0.1:{}", server.port());
    let ca = ca.to_str().expect("path");
    let _worker = Worker::start(&url, "wtls", &["--nats-ca", ca], &dir.join("w.log"));
    let (remote, out) = regress(&["--nats", &url, "--nats-ca", ca, "--nats-timeout", "120"]);
    assert_eq!(local, remote, "{}", String::from_utf8_lossy(&out.stderr));
    // Without the authority the server's certificate is not trusted: an error, not a hang.
    let out = neatfield(&[
        "regress",
        "--genome",
        "paper-fig5",
        "--layouts",
        "2",
        "--nats",
        &url,
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    assert!(stderr.contains("tls://127.0.0.1"), "{stderr}");
}

#[test]
fn the_coordinator_alone_runs_its_jobs_with_local_threads() {
    let _one = serial();
    let (local, _) = regress(&[]);
    let server = TestServer::start();
    let (remote, out) = regress(&[
        "--nats",
        server.url(),
        "--local-threads",
        "2",
        "--nats-timeout",
        "120",
    ]);
    assert_eq!(local, remote, "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn with_no_worker_the_coordinator_says_so_and_its_timeout_ends_it() {
    let _one = serial();
    let server = TestServer::start();
    let out = neatfield(&[
        "regress",
        "--genome",
        "paper-fig5",
        "--layouts",
        "3",
        "--nats",
        server.url(),
        "--nats-timeout",
        "7",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{stderr}");
    assert!(
        stderr.contains("waiting for workers: 0 connected,") && stderr.contains("jobs queued"),
        "{stderr}"
    );
    assert!(stderr.contains("--nats-timeout"), "{stderr}");
}
