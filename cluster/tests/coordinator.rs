//! The coordinator's books against a real server (`nats-server -js` on a free loopback port):
//! each job's first result is used and any other dropped and counted, a result that cannot be
//! read is dropped (its job waiting for a readable one) rather than ending the run, a worker
//! that dies between storing a result and acknowledging its job costs a redo but no second
//! count, the streams refuse messages over the size limit, and the coordinator sizes its
//! batches by the threads its workers report.

use std::time::{Duration, Instant};

use cluster::coordinator::Dropped;
use cluster::testing::{zstd_bomb, TestPeer, TestServer};
use cluster::wire::{encode, JobId, JobResult, Outcome, Payload, MAX_MESSAGE_BYTES};
use cluster::worker::serve;
use cluster::{Accounting, BuildDigest, Coordinator, CoordinatorOptions, NatsOptions};
use cluster::{WorkerOptions, WorkerStats};
use evolution::neat::population::Fitness;
use evolution::Genome;
use scenarios::Protocol;

/// The run of these tests.
const RUN: &str = "rbooks";
/// Hang bound of every wait.
const LIMIT: Duration = Duration::from_secs(60);

fn coordinator(url: &str) -> Coordinator {
    Coordinator::connect(CoordinatorOptions {
        nats: NatsOptions::new(url),
        run: RUN.to_string(),
        local_threads: 0,
        quiet: true,
    })
    .expect("coordinator")
}

fn genome() -> Genome {
    Genome::from_json_str(
        scenarios::genomes::builtin("paper-fig5").expect("built-in genome"),
        "paper-fig5",
    )
    .expect("genome")
}

/// An abstract job of one genome with `seed`, and what a local run gives for it.
fn job(seed: u64) -> (Payload, Outcome) {
    let protocol = Protocol::resolve("paper").expect("protocol");
    let dnf = controller::DnfSettings::default();
    let local = cluster::work::abstract_fitness(&genome(), &protocol, &dnf, seed, None);
    let payload = Payload::Abstract {
        protocol,
        dnf,
        genomes: vec![genome()],
        seeds: vec![seed],
        floor: None,
    };
    (payload, Outcome::Fitness(vec![local]))
}

fn result(coordinator: &Coordinator, attempt: &str, index: u64, outcome: Outcome) -> Vec<u8> {
    encode(&JobResult {
        id: JobId {
            run: coordinator.run_id().to_string(),
            generation: 0,
            attempt: attempt.to_string(),
            index,
        },
        worker: "test".into(),
        build: BuildDigest::current(),
        outcome,
    })
    .expect("encode")
}

fn fitness(total: f64) -> Outcome {
    Outcome::Fitness(vec![Fitness::new(vec![total; 7], total)])
}

#[test]
fn each_job_counts_its_first_result_and_every_other_message_is_dropped_and_counted() {
    let server = TestServer::start();
    let coordinator = coordinator(server.url());
    let attempt = coordinator.attempt().to_string();
    let subject = format!("neatfield.results.{RUN}.{attempt}");
    let peer = TestPeer::connect(server.url()).expect("peer");
    // Stored before the jobs are published: the collector reads them all, in order, before
    // the last result it needs.
    let store = |bytes: Vec<u8>| peer.store(&subject, bytes).expect("stored");
    // Job 0: a first result, then a repeat that says otherwise.
    store(result(&coordinator, &attempt, 0, fitness(0.25)));
    store(result(&coordinator, &attempt, 0, fitness(0.75)));
    // Job 1: a refusal (no result), and a result naming the job that cannot be read.
    store(result(
        &coordinator,
        &attempt,
        1,
        Outcome::Refused("test".into()),
    ));
    let id = serde_json::json!({"run": RUN, "generation": 0, "attempt": attempt, "index": 1});
    store(serde_json::to_vec(&serde_json::json!({"id": id, "outcome": 3})).expect("JSON"));
    // A result for a job never published, one of an earlier attempt, and junk.
    store(result(&coordinator, &attempt, 7, fitness(1.0)));
    store(result(&coordinator, "aearlier", 0, fitness(1.0)));
    for junk in [
        b"junk".to_vec(),
        zstd_bomb(1 << 30, false),
        zstd_bomb(1 << 34, true),
    ] {
        store(junk);
    }
    // Job 1's result, last.
    store(result(&coordinator, &attempt, 1, fitness(0.5)));
    let (a, _) = job(1);
    let (b, _) = job(2);
    let outcomes = coordinator.run(vec![a, b]).expect("the run goes on");
    assert_eq!(outcomes, vec![fitness(0.25), fitness(0.5)]);
    assert_eq!(
        coordinator.accounting(),
        Accounting {
            published: 2,
            used: 2,
            dropped: Dropped {
                stale: 1,
                duplicates: 1,
                malformed: 5,
            },
        }
    );
    // The next batch: a late repeat of job 0 is a duplicate, not a result of job 2.
    store(result(&coordinator, &attempt, 0, fitness(0.9)));
    store(result(&coordinator, &attempt, 2, fitness(0.1)));
    let (c, _) = job(3);
    assert_eq!(coordinator.run(vec![c]).expect("run"), vec![fitness(0.1)]);
    assert_eq!(coordinator.dropped().duplicates, 2);
    assert_eq!(coordinator.finish().expect("finish").malformed, 5);
}

fn worker(url: &str, name: &str, vanish_after: Option<u64>) -> WorkerOptions {
    WorkerOptions {
        nats: NatsOptions::new(url),
        threads: 1,
        name: name.to_string(),
        build: BuildDigest::current(),
        status_every: Duration::from_secs(3600),
        vanish_after,
    }
}

/// Messages held by a stream.
fn stored(rt: &tokio::runtime::Runtime, url: &str, stream: &str) -> u64 {
    rt.block_on(async {
        let client = NatsOptions::new(url)
            .connect("count")
            .await
            .expect("connect");
        let js = async_nats::jetstream::new(client);
        let mut stream = js.get_stream(stream).await.expect("stream");
        stream.info().await.expect("info").state.messages
    })
}

#[test]
fn a_worker_that_dies_between_storing_and_acknowledging_costs_a_redo_not_a_second_count() {
    let server = TestServer::start();
    let url = server.url().to_string();
    let coordinator = coordinator(&url);
    let rt = cluster::connect::runtime(2).expect("runtime");
    let run = |options: WorkerOptions, stop: tokio::sync::watch::Receiver<bool>| {
        rt.spawn(async move {
            let client = options.nats.connect("test worker").await.expect("connect");
            serve(client, &options, stop).await.expect("serve")
        })
    };
    // The first worker stores the first job's result and stops without acknowledging it.
    let (_keep, never) = tokio::sync::watch::channel(false);
    let vanishing = run(worker(&url, "wvanish", Some(1)), never);
    let (a, local_a) = job(4);
    let (b, local_b) = job(5);
    let (outcomes, second) = std::thread::scope(|s| {
        let running = s.spawn(|| coordinator.run(vec![a, b]));
        let first: WorkerStats = rt.block_on(vanishing).expect("the worker stops");
        assert_eq!(first.done, 0, "nothing acknowledged");
        // The second does the other job, and the first again once the server hands it back.
        let (stop, stopped) = tokio::sync::watch::channel(false);
        let second = run(worker(&url, "wsecond", None), stopped);
        let outcomes = running.join().expect("coordinator thread");
        let start = Instant::now();
        while stored(&rt, &url, "neatfield_jobs") > 0 && start.elapsed() < LIMIT {
            std::thread::sleep(Duration::from_millis(200));
        }
        stop.send(true).expect("stop");
        (outcomes, rt.block_on(second).expect("second worker"))
    });
    assert_eq!(outcomes.expect("run"), vec![local_a, local_b]);
    assert_eq!(second.done, 2, "the other job and the first one again");
    // The redone job's result has the first one's message id: the server kept one.
    assert_eq!(stored(&rt, &url, "neatfield_results"), 2);
    let books = coordinator.accounting();
    assert_eq!((books.published, books.used), (2, 2));
    assert_eq!(books.dropped, Dropped::default());
    coordinator.finish().expect("finish");
}

#[test]
fn the_streams_refuse_a_message_over_the_limit_and_older_streams_get_it() {
    let dir = std::env::temp_dir().join(format!("neatfield-limit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary folder");
    let config = dir.join("server.conf");
    // A server that takes larger messages than the streams do.
    std::fs::write(&config, format!("max_payload: {}\n", 2 * MAX_MESSAGE_BYTES)).expect("write");
    let server = TestServer::start_with(&["-c", config.to_str().expect("UTF-8")]);
    let rt = cluster::connect::runtime(1).expect("runtime");
    // A jobs stream as an older build made it, without a limit.
    rt.block_on(async {
        let client = NatsOptions::new(server.url())
            .connect("old")
            .await
            .expect("connect");
        let js = async_nats::jetstream::new(client);
        js.create_stream(async_nats::jetstream::stream::Config {
            name: "neatfield_jobs".into(),
            subjects: vec!["neatfield.jobs.>".into()],
            retention: async_nats::jetstream::stream::RetentionPolicy::WorkQueue,
            ..Default::default()
        })
        .await
        .expect("old stream");
    });
    let coordinator = coordinator(server.url());
    let peer = TestPeer::connect(server.url()).expect("peer");
    for subject in ["neatfield.jobs.rbooks.x", "neatfield.results.rbooks.x"] {
        assert!(
            peer.store(subject, vec![b'x'; MAX_MESSAGE_BYTES + 1])
                .is_err(),
            "{subject} took a message over the limit"
        );
        peer.store(subject, vec![b'x'; MAX_MESSAGE_BYTES])
            .expect("a message at the limit is stored");
    }
    coordinator.finish().expect("finish");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_coordinator_counts_the_threads_its_workers_report_and_believes_no_heartbeat_without_bound() {
    use sim::runner::EpisodeRunner;
    let server = TestServer::start();
    let url = server.url().to_string();
    let coordinator = coordinator(&url);
    assert_eq!(coordinator.parallelism(), 1, "no worker yet: at least one");
    let peer = TestPeer::connect(&url).expect("peer");
    let beat = |worker: &str, threads: usize| {
        serde_json::to_vec(&cluster::wire::Heartbeat {
            worker: worker.to_string(),
            build: BuildDigest::current(),
            threads,
            running: 0,
            done: 0,
        })
        .expect("json")
    };
    let start = Instant::now();
    while coordinator.connected_workers() < 2 && start.elapsed() < LIMIT {
        peer.publish("neatfield.workers", beat("w3", 3))
            .expect("heartbeat");
        peer.publish("neatfield.workers", beat("wbig", usize::MAX))
            .expect("heartbeat");
        std::thread::sleep(Duration::from_millis(100));
    }
    assert_eq!(coordinator.connected_workers(), 2);
    assert_eq!(coordinator.connected_threads(), 3 + 1024);
    assert_eq!(coordinator.parallelism(), 3 + 1024);
    coordinator.finish().expect("finish");
}
