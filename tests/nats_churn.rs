//! The cluster under churn, on loopback: four workers run `regress --layouts 60 --nats`, each
//! killed (-9) and restarted at seeded points of the run, and a fifth stops between storing a
//! result and acknowledging its job, while a peer publishes malformed, oversized, forged and
//! replayed messages on the jobs and results subjects. The regression must print what the
//! local run prints (less wall times), the coordinator's books must show every job's result
//! used exactly once, and whoever read a bad message must have said what was wrong with it.
//! The test starts and stops its own `nats-server -js` (`.ci/run` installs it when missing),
//! and every wait in it is bounded.

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use cluster::testing::{zstd_bomb, TestPeer, TestServer, Watch};
use cluster::wire::{self, Job, JobId, JobResult, Outcome, MAX_DECODED_BYTES, MAX_MESSAGE_BYTES};
use cluster::BuildDigest;
use serde_json::Value;

/// The regression: 60 layouts as the issue asks, the kinematic arm so that episodes are cheap.
const REGRESS: [&str; 10] = [
    "regress",
    "--genome",
    "paper-fig5",
    "--layouts",
    "60",
    "--seed",
    "11",
    "--dynamics",
    "kinematic",
    "--json",
];
/// Its jobs, one episode each.
const JOBS: u64 = 60;
/// The seed of the kill schedule.
const CHURN_SEED: u64 = 35;
/// Workers that are killed and restarted.
const WORKERS: usize = 4;
/// Kills of each worker.
const KILLS_PER_WORKER: usize = 2;
/// Kills happen once this many to this many jobs have a result (so all of them happen while
/// the run goes on, whatever the machine's speed).
const KILL_AFTER_RESULTS: (u64, u64) = (3, 50);
/// A killed worker is restarted after this many milliseconds, drawn from this range.
const RESTART_AFTER_MS: (u64, u64) = (100, 1500);
/// Genuine results the peer publishes once more (the first ones it sees).
const REPLAYED_RESULTS: usize = 3;
/// Genuine jobs the peer publishes once more.
const REPLAYED_JOBS: usize = 2;
/// The server's largest message, above the streams' limit so that the streams refuse what is
/// larger than that limit, not the server.
const SERVER_MAX_PAYLOAD: usize = 12 << 20;
/// Hang bounds, nothing here waits longer: for the coordinator's first jobs, for the regression
/// (locally and through the cluster), for the workers' reports of the bad jobs.
const FIRST_JOB_LIMIT: Duration = Duration::from_secs(30);
const RUN_LIMIT: Duration = Duration::from_secs(100);
const REPORTS_LIMIT: Duration = Duration::from_secs(30);
/// How often the churn loop looks at the run.
const TICK: Duration = Duration::from_millis(50);

/// splitmix64: the kill schedule from a seed.
struct Draw(u64);

impl Draw {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn within(&mut self, (low, high): (u64, u64)) -> u64 {
        low + self.next() % (high - low + 1)
    }
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "neatfield-nats-churn-{}-{name}",
        std::process::id()
    ));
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

fn regress_json(stdout: &[u8], stderr: &str) -> Value {
    let mut value: Value = serde_json::from_slice(stdout)
        .unwrap_or_else(|e| panic!("regress printed no JSON ({e}): {stderr}"));
    without_wall_times(&mut value);
    value
}

/// A process whose standard error goes to a file; killed (-9) when dropped.
struct Process {
    child: Child,
    log: PathBuf,
}

impl Process {
    fn spawn(args: &[&str], log: &Path, stdout: Stdio) -> Process {
        let file = std::fs::File::create(log).expect("log file");
        let child = Command::new(env!("CARGO_BIN_EXE_neatfield"))
            .args(args)
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(stdout)
            .stderr(file)
            .spawn()
            .expect("start neatfield");
        Process {
            child,
            log: log.to_path_buf(),
        }
    }

    fn log(&self) -> String {
        std::fs::read_to_string(&self.log).unwrap_or_default()
    }

    /// Its exit status, killing it if it runs for longer than `limit`.
    fn wait(&mut self, limit: Duration) -> ExitStatus {
        let start = Instant::now();
        loop {
            if let Ok(Some(status)) = self.child.try_wait() {
                return status;
            }
            if start.elapsed() > limit {
                self.kill();
                panic!("still running after {limit:?}:\n{}", self.log());
            }
            std::thread::sleep(TICK);
        }
    }

    fn exited(&mut self) -> bool {
        !matches!(self.child.try_wait(), Ok(None))
    }

    fn kill(&mut self) {
        let _ = self.child.kill(); // SIGKILL
        let _ = self.child.wait();
    }
}

impl Drop for Process {
    fn drop(&mut self) {
        self.kill();
    }
}

fn worker(url: &str, name: &str, extra: &[&str], log: &Path) -> Process {
    let mut args = vec!["worker", "--nats", url, "--threads", "1", "--name", name];
    args.extend_from_slice(&["--status-every", "1"]);
    args.extend_from_slice(extra);
    Process::spawn(&args, log, Stdio::null())
}

/// One worker of the four: the incarnation running, its kill schedule, its logs.
struct Churned {
    name: String,
    running: Option<Process>,
    kills: Vec<u64>,
    restart_at: Option<Instant>,
    restart_delays: Vec<Duration>,
    logs: Vec<PathBuf>,
}

/// A malformed message and what its reader must say about it.
struct Junk {
    what: &'static str,
    bytes: Vec<u8>,
    said: String,
}

/// Messages that are not jobs or results, each with the words of the line that drops it.
fn junk(real: &[u8]) -> Vec<Junk> {
    let declared = 16u64 << 30;
    vec![
        Junk {
            what: "not JSON",
            bytes: b"not a message".to_vec(),
            said: "not the expected JSON".into(),
        },
        Junk {
            what: "empty",
            bytes: Vec::new(),
            said: "(0 bytes): not the expected JSON".into(),
        },
        Junk {
            what: "JSON of another shape",
            bytes: br#"{"id": 3, "payload": []}"#.to_vec(),
            said: "not the expected JSON".into(),
        },
        Junk {
            what: "a truncated zstd frame",
            bytes: real[..real.len() / 2].to_vec(),
            said: "not a readable zstd frame".into(),
        },
        Junk {
            what: "a zstd bomb declaring its size",
            bytes: zstd_bomb(declared, true),
            said: format!("declaring {declared} bytes, over the {MAX_DECODED_BYTES}-byte limit"),
        },
        Junk {
            what: "a zstd bomb streaming 1 GiB",
            bytes: zstd_bomb(1 << 30, false),
            said: format!("expanding past the {MAX_DECODED_BYTES}-byte limit"),
        },
    ]
}

/// The peer's side: what it stored, and the genuine messages it saw.
struct Peer {
    peer: TestPeer,
    jobs: Watch,
    results: Watch,
    real_jobs: Vec<(String, Vec<u8>)>,
    genuine: HashSet<u64>,
    replayed: usize,
    /// Bad messages stored on the run's results subjects before any worker started.
    early_results: u64,
}

impl Peer {
    /// Takes the messages seen since the last call: jobs kept for replays, results counted
    /// (distinct genuine jobs) and the first ones stored once more.
    fn look(&mut self, wait: Duration) {
        self.real_jobs.extend(
            self.jobs
                .take(wait)
                .into_iter()
                .filter(|(_, bytes)| wire::decode::<Job>(bytes).is_ok()),
        );
        for (subject, bytes) in self.results.take(Duration::ZERO) {
            let Ok(result) = wire::decode::<JobResult>(&bytes) else {
                continue;
            };
            if !result.worker.starts_with('w') || !matches!(result.outcome, Outcome::Episode(_)) {
                continue;
            }
            if self.genuine.insert(result.id.index) && self.replayed < REPLAYED_RESULTS {
                // Stored again without a message id, so the server keeps both.
                self.peer
                    .store(&subject, bytes)
                    .expect("a replayed result is stored");
                self.replayed += 1;
            }
        }
    }
}

/// Whether a line of `text` holds both `line` and `said`.
fn reported(text: &str, line: &str, said: &str) -> bool {
    text.lines().any(|l| l.contains(line) && l.contains(said))
}

/// The coordinator's books, from its closing line.
fn books(stderr: &str) -> BTreeMap<&'static str, u64> {
    let line = stderr
        .lines()
        .find(|l| l.starts_with("cluster: run ") && l.contains("job(s) published"))
        .unwrap_or_else(|| panic!("no accounting line from the coordinator:\n{stderr}"));
    let number_before = |words: &str| -> u64 {
        let at = line
            .find(words)
            .unwrap_or_else(|| panic!("`{words}` in {line}"));
        line[..at]
            .split_whitespace()
            .last()
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("a number before `{words}` in {line}"))
    };
    BTreeMap::from([
        ("published", number_before(" job(s) published")),
        ("used", number_before(" result(s) used")),
        ("repeated", number_before(" repeated result(s)")),
        ("stale", number_before(" stale result(s)")),
        ("malformed", number_before(" malformed message(s)")),
    ])
}

#[test]
fn regress_under_churn_and_bad_messages_is_the_local_run_with_every_job_counted_once() {
    let began = Instant::now();
    let dir = temp("run");
    let stdout = std::fs::File::create(dir.join("local.json")).expect("stdout file");
    let mut local = Process::spawn(&REGRESS, &dir.join("local.log"), stdout.into());
    let local_status = local.wait(RUN_LIMIT);
    let local_json = regress_json(
        &std::fs::read(dir.join("local.json")).expect("local.json"),
        &local.log(),
    );

    let config = dir.join("server.conf");
    std::fs::write(&config, format!("max_payload: {SERVER_MAX_PAYLOAD}\n")).expect("write");
    let server = TestServer::start_with(&["-c", config.to_str().expect("UTF-8 path")]);
    let url = server.url().to_string();
    let peer = TestPeer::connect(&url).expect("the peer connects");
    let mut peer = Peer {
        jobs: peer.watch("neatfield.jobs.>").expect("watch jobs"),
        results: peer.watch("neatfield.results.>").expect("watch results"),
        peer,
        real_jobs: Vec::new(),
        genuine: HashSet::new(),
        replayed: 0,
        early_results: 0,
    };

    // The coordinator publishes its 60 jobs before any worker runs.
    let stdout = std::fs::File::create(dir.join("regress.json")).expect("stdout file");
    let mut args: Vec<&str> = REGRESS.to_vec();
    args.extend_from_slice(&["--nats", &url, "--nats-timeout", "60"]);
    let mut coordinator = Process::spawn(&args, &dir.join("coordinator.log"), stdout.into());
    let start = Instant::now();
    while (peer.real_jobs.len() as u64) < JOBS && start.elapsed() < FIRST_JOB_LIMIT {
        peer.look(TICK);
    }
    assert_eq!(
        peer.real_jobs.len() as u64,
        JOBS,
        "the coordinator published no jobs: {}",
        coordinator.log()
    );
    let (jobs_subject, real_job) = peer.real_jobs[0].clone();
    let id: JobId = wire::decode::<Job>(&real_job).expect("a real job").id;
    let results_subject = jobs_subject.replacen(".jobs.", ".results.", 1);

    // Wave 1, stored before any worker starts: junk on the run's jobs and results subjects (so
    // the coordinator reads every bad result before the last genuine one), and one other's.
    let bad = junk(&real_job);
    let other_results = format!("neatfield.results.{}.apeer", id.run);
    for subject in [&jobs_subject, &results_subject, &other_results] {
        for j in &bad {
            peer.peer
                .store(subject, j.bytes.clone())
                .unwrap_or_else(|e| panic!("{} on {subject}: {e}", j.what));
            if subject != &jobs_subject {
                peer.early_results += 1;
            }
        }
    }
    // A result naming a real job whose outcome is not one, and a well-formed one for a job
    // never published: dropped, while the real job waits for its real result.
    let claiming = serde_json::to_vec(&serde_json::json!({
        "id": id, "worker": "peer", "outcome": {"nonsense": 1}
    }))
    .expect("JSON");
    let forged = |index: u64, attempt: &str| {
        wire::encode(&JobResult {
            id: JobId {
                index,
                attempt: attempt.to_string(),
                ..id.clone()
            },
            worker: "peer".into(),
            build: BuildDigest::current(),
            outcome: Outcome::Failed("forged".into()),
        })
        .expect("encode")
    };
    for (bytes, what) in [
        (claiming, "a result claiming a real job"),
        (forged(JOBS + 1000, &id.attempt), "a result for no job"),
    ] {
        peer.peer
            .store(&results_subject, bytes)
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        peer.early_results += 1;
    }
    // A well-formed result of another attempt of the run: stale.
    let stale_subject = format!("neatfield.results.{}.aold", id.run);
    peer.peer
        .store(&stale_subject, forged(0, "aold"))
        .expect("a stale result is stored");
    // Larger than the streams take: refused by the server, so no receiver ever holds it.
    for subject in [&jobs_subject, &results_subject] {
        let oversized = vec![b'x'; MAX_MESSAGE_BYTES + 1];
        assert!(
            peer.peer.store(subject, oversized).is_err(),
            "the server stored a message over the streams' limit on {subject}"
        );
    }
    // Genuine jobs once more: done again, their results stored once (the job id is the result's
    // message id).
    for (subject, bytes) in &peer.real_jobs[..REPLAYED_JOBS] {
        peer.peer
            .store(subject, bytes.clone())
            .expect("a replayed job");
    }

    // The workers: four churned, one that stops between storing its first result and
    // acknowledging the job.
    let mut draw = Draw(CHURN_SEED);
    let mut churned: Vec<Churned> = (0..WORKERS)
        .map(|i| {
            let name = format!("w{i}");
            let log = dir.join(format!("{name}-0.log"));
            let mut kills: Vec<u64> = (0..KILLS_PER_WORKER)
                .map(|_| draw.within(KILL_AFTER_RESULTS))
                .collect();
            kills.sort_unstable();
            let restart_delays = (0..kills.len())
                .map(|_| Duration::from_millis(draw.within(RESTART_AFTER_MS)))
                .collect();
            Churned {
                running: Some(worker(&url, &name, &[], &log)),
                name,
                kills,
                restart_at: None,
                restart_delays,
                logs: vec![log],
            }
        })
        .collect();
    let vanishing_log = dir.join("wv.log");
    let mut vanishing = worker(&url, "wv", &["--vanish-after", "1"], &vanishing_log);

    // The churn, until the coordinator is done.
    let mut killed = 0;
    let start = Instant::now();
    while !coordinator.exited() {
        assert!(
            start.elapsed() < RUN_LIMIT,
            "the run did not end within {RUN_LIMIT:?}:\n{}",
            coordinator.log()
        );
        peer.look(TICK);
        let done = peer.genuine.len() as u64;
        for w in &mut churned {
            let incarnation = w.logs.len() - 1;
            match (&mut w.running, w.restart_at) {
                (Some(p), _) if w.kills.get(incarnation).is_some_and(|&k| done >= k) => {
                    p.kill();
                    w.running = None;
                    w.restart_at = Some(Instant::now() + w.restart_delays[incarnation]);
                    killed += 1;
                }
                (None, Some(at)) if Instant::now() >= at => {
                    let log = dir.join(format!("{}-{}.log", w.name, w.logs.len()));
                    w.running = Some(worker(&url, &w.name, &[], &log));
                    w.restart_at = None;
                    w.logs.push(log);
                }
                _ => {}
            }
        }
    }
    let stderr = coordinator.log();
    let output = coordinator.wait(RUN_LIMIT);
    let remote_stdout = std::fs::read(dir.join("regress.json")).expect("regress.json");
    let remote_json = regress_json(&remote_stdout, &stderr);
    assert_eq!(
        local_status.code(),
        output.code(),
        "exit status differs:\n{stderr}"
    );
    assert!(local_json == remote_json, "the results differ:\n{stderr}");
    assert_eq!(killed, WORKERS * KILLS_PER_WORKER, "kills done");

    // The books: every job published had exactly one result used; every bad result stored
    // before the first genuine one was read and dropped, so was the stale one, and so were the
    // replayed results.
    let books = books(&stderr);
    assert_eq!(books["published"], JOBS, "{stderr}");
    assert_eq!(books["used"], JOBS, "{stderr}");
    assert!(
        books["malformed"] >= peer.early_results,
        "{books:?}\n{stderr}"
    );
    assert!(books["stale"] >= 1, "{books:?}\n{stderr}");
    assert!(
        books["repeated"] >= REPLAYED_RESULTS as u64,
        "{books:?}\n{stderr}"
    );
    // The coordinator named what was wrong with each bad result.
    for j in &bad {
        assert!(
            reported(&stderr, "dropped a malformed result on", &j.said),
            "the coordinator said nothing of {}: {stderr}",
            j.what
        );
    }
    assert!(
        stderr.contains(&format!("dropped a malformed result claiming job {id} on")),
        "{stderr}"
    );
    assert!(
        stderr.contains("which this attempt never published"),
        "{stderr}"
    );

    // The worker that stopped before acknowledging did store a result.
    assert!(
        vanishing
            .log()
            .contains("stopping before acknowledging the job"),
        "{}",
        vanishing.log()
    );
    vanishing.kill();

    // The workers name every bad job; those queued behind the real jobs are read by the last
    // incarnations after the run.
    let worker_logs = || -> String {
        churned
            .iter()
            .flat_map(|w| &w.logs)
            .chain([&vanishing_log])
            .map(|p| std::fs::read_to_string(p).unwrap_or_default())
            .collect()
    };
    let start = Instant::now();
    let missing = |logs: &str| -> Vec<&'static str> {
        bad.iter()
            .filter(|j| !reported(logs, "dropped a malformed job on", &j.said))
            .map(|j| j.what)
            .collect()
    };
    while !missing(&worker_logs()).is_empty() && start.elapsed() < REPORTS_LIMIT {
        std::thread::sleep(TICK);
    }
    let logs = worker_logs();
    assert!(
        missing(&logs).is_empty(),
        "no worker reported {:?}:\n{logs}",
        missing(&logs)
    );
    eprintln!(
        "churn: {killed} kills, {} worker starts, books {books:?}, {:.1} s",
        churned.iter().map(|w| w.logs.len()).sum::<usize>() + 1,
        began.elapsed().as_secs_f64()
    );
}
