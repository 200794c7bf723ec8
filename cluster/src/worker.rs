//! The worker: pulls jobs from the work-queue stream, one per free thread, evaluates each with
//! the code a local run uses, publishes its result, and only then acknowledges the job. A job
//! of another build is refused (the coordinator hears why) and handed back for other workers;
//! a message that is not a job is logged and dropped.

use std::collections::HashSet;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use async_nats::jetstream::{self, consumer::PullConsumer, AckKind};
use futures_util::StreamExt;
use tokio::sync::{watch, Notify, Semaphore};

use crate::connect::{ensure_streams, runtime, NatsOptions, ACK_WAIT};
use crate::error::ClusterError;
use crate::names::{check_token, Names, WORKERS_CONSUMER};
use crate::wire::{BuildDigest, Heartbeat, Job, JobResult, Outcome, WireError};
use crate::work::execute;

/// How a worker runs.
#[derive(Debug, Clone)]
pub struct WorkerOptions {
    /// The server.
    pub nats: NatsOptions,
    /// Jobs run at once (one per thread).
    pub threads: usize,
    /// The name the coordinator shows.
    pub name: String,
    /// The build it claims (this binary's; another only to test refusals).
    pub build: BuildDigest,
    /// How often it prints what it is doing.
    pub status_every: Duration,
    /// Tests only: right after storing its Nth result, stop at once, leaving that job (and any
    /// other it holds) unacknowledged, as a worker that dies between the two would.
    pub vanish_after: Option<u64>,
}

/// What a worker did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct WorkerStats {
    /// Jobs done and acknowledged.
    pub done: u64,
    /// Jobs refused (another build or settings digest).
    pub refused: u64,
    /// Messages on the jobs subject that were not jobs.
    pub malformed: u64,
}

#[derive(Default)]
struct State {
    stats: WorkerStats,
    running: usize,
    serving: Option<String>,
    refused_runs: HashSet<String>,
    /// Results stored, acknowledged or not (for [`WorkerOptions::vanish_after`]).
    stored: u64,
}

/// Runs a worker until Ctrl-C: the running jobs finish, then it exits (a second Ctrl-C quits
/// at once; the server hands that worker's jobs to others after the ack wait).
pub fn run_worker(options: WorkerOptions) -> Result<WorkerStats, ClusterError> {
    let rt = runtime(2)?;
    rt.block_on(async {
        let client = options
            .nats
            .connect(&format!("neatfield worker {}", options.name))
            .await?;
        eprintln!(
            "worker {}: connected to {}, {} thread(s), build {}",
            options.name,
            options.nats.shown_url(),
            options.threads,
            options.build
        );
        let (tx, rx) = watch::channel(false);
        let name = options.name.clone();
        tokio::spawn(async move {
            if tokio::signal::ctrl_c().await.is_ok() {
                eprintln!("worker {name}: stopping once the running jobs are done (Ctrl-C again quits at once)");
                let _ = tx.send(true);
                if tokio::signal::ctrl_c().await.is_ok() {
                    std::process::exit(130);
                }
            }
        });
        let stats = serve(client, &options, rx).await?;
        eprintln!(
            "worker {}: stopped after {} job(s) ({} refused, {} malformed messages)",
            options.name, stats.done, stats.refused, stats.malformed
        );
        Ok(stats)
    })
}

/// Serves jobs on `client` until `stop` turns true, then waits for the running jobs.
pub async fn serve(
    client: async_nats::Client,
    options: &WorkerOptions,
    mut stop: watch::Receiver<bool>,
) -> Result<WorkerStats, ClusterError> {
    let names = options.nats.names()?;
    let js = jetstream::new(client.clone());
    let (jobs, _) = ensure_streams(&js, &names).await?;
    let consumer: PullConsumer = jobs
        .get_consumer(WORKERS_CONSUMER)
        .await
        .map_err(ClusterError::js)?;
    let threads = options.threads.max(1);
    let slots = Arc::new(Semaphore::new(threads));
    let state = Arc::new(Mutex::new(State::default()));
    let vanished = Arc::new(Notify::new());
    let reporter = tokio::spawn(report(
        client.clone(),
        names.clone(),
        options.clone(),
        state.clone(),
    ));
    loop {
        if *stop.borrow() {
            break;
        }
        let permit = tokio::select! {
            p = slots.clone().acquire_owned() => match p { Ok(p) => p, Err(_) => break },
            _ = stop.changed() => break,
            _ = vanished.notified() => return Ok(vanish(&state, &reporter)),
        };
        // One job per free thread: the ack wait starts when the server delivers a job, so a
        // worker holds none that it is not running.
        let fetched = tokio::select! {
            f = consumer.fetch().max_messages(1).expires(Duration::from_secs(1)).messages() => f,
            _ = stop.changed() => break,
            _ = vanished.notified() => return Ok(vanish(&state, &reporter)),
        };
        let mut batch = match fetched {
            Ok(b) => b,
            Err(e) => {
                eprintln!("worker {}: cannot fetch jobs: {e}", options.name);
                tokio::time::sleep(Duration::from_secs(1)).await;
                continue;
            }
        };
        match batch.next().await {
            None => {}
            Some(Err(e)) => {
                // A server restart ends a fetch with an error; the client reconnects.
                eprintln!("worker {}: fetch: {e}", options.name);
                tokio::time::sleep(Duration::from_millis(500)).await;
            }
            Some(Ok(message)) => {
                let (js, names, options, state, vanished) = (
                    js.clone(),
                    names.clone(),
                    options.clone(),
                    state.clone(),
                    vanished.clone(),
                );
                tokio::spawn(async move {
                    if handle(message, &js, &names, &options, &state).await == Handled::Vanish {
                        // notify_one keeps the wake-up if the loop is not waiting yet.
                        vanished.notify_one();
                        // The permit is kept: the loop takes no new job before it sees this.
                        std::mem::forget(permit);
                        return;
                    }
                    drop(permit);
                });
            }
        }
    }
    // The running jobs finish and are acknowledged before the worker goes.
    let _all = slots.acquire_many(threads as u32).await;
    reporter.abort();
    let _ = client.flush().await;
    let stats = state.lock().map(|s| s.stats.clone()).unwrap_or_default();
    Ok(stats)
}

/// Stops at once after [`WorkerOptions::vanish_after`] results: nothing more is acknowledged.
fn vanish(state: &Mutex<State>, reporter: &tokio::task::JoinHandle<()>) -> WorkerStats {
    reporter.abort();
    state.lock().map(|s| s.stats.clone()).unwrap_or_default()
}

/// Heartbeats every 2 s, a status line every `status_every`.
async fn report(
    client: async_nats::Client,
    names: Names,
    options: WorkerOptions,
    state: Arc<Mutex<State>>,
) {
    let start = Instant::now();
    let mut last_status = Instant::now();
    let mut reported_done = 0;
    loop {
        tokio::time::sleep(Duration::from_secs(2)).await;
        let (done, running, serving) = match state.lock() {
            Ok(s) => (s.stats.done, s.running, s.serving.clone()),
            Err(_) => return,
        };
        let beat = Heartbeat {
            worker: options.name.clone(),
            build: options.build.clone(),
            threads: options.threads,
            running,
            done,
        };
        if let Ok(bytes) = serde_json::to_vec(&beat) {
            let _ = client.publish(names.heartbeats(), bytes.into()).await;
        }
        if last_status.elapsed() >= options.status_every && done != reported_done
            || last_status.elapsed() >= options.status_every * 6
        {
            let rate = done as f64 / start.elapsed().as_secs_f64().max(1e-9);
            let serving = serving.map_or("no run yet".to_string(), |r| format!("run {r}"));
            eprintln!(
                "worker {}: {done} jobs done ({rate:.2} jobs/s), {running} running, serving {serving}",
                options.name
            );
            last_status = Instant::now();
            reported_done = done;
        }
    }
}

/// Why this worker does not run `job`, if it does not.
fn refusal(job: &Job, build: &BuildDigest) -> Option<String> {
    if &job.build != build {
        return Some(format!("runs a different build ({build})"));
    }
    let digest = job.payload.settings_digest();
    if digest != job.settings_digest {
        return Some(format!(
            "reads the job's settings differently (settings digest {digest}, the coordinator's {})",
            job.settings_digest
        ));
    }
    None
}

/// Why a message on the jobs subject is not a job this worker can run.
#[derive(Debug, thiserror::Error)]
enum BadJob {
    /// Not a job's message.
    #[error(transparent)]
    Wire(#[from] WireError),
    /// A job whose run or attempt cannot be part of a subject.
    #[error(transparent)]
    Name(#[from] ClusterError),
}

/// A job read from its message, its run and attempt usable in the results subject.
fn read_job(bytes: &[u8]) -> Result<Job, BadJob> {
    let job: Job = crate::wire::decode(bytes)?;
    check_token("run id", &job.id.run)?;
    check_token("attempt", &job.id.attempt)?;
    Ok(job)
}

/// What became of a job message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Handled {
    /// Done, refused or dropped, and acknowledged accordingly.
    Done,
    /// Its result is stored but it is left unacknowledged: the worker stops now.
    Vanish,
}

async fn handle(
    message: jetstream::Message,
    js: &jetstream::Context,
    names: &Names,
    options: &WorkerOptions,
    state: &Mutex<State>,
) -> Handled {
    let who = &options.name;
    let subject = message.subject.to_string();
    let job = match read_job(&message.payload) {
        Ok(job) => job,
        Err(error) => {
            eprintln!(
                "worker {who}: dropped a malformed job on {subject} ({} bytes): {error}",
                message.payload.len()
            );
            let _ = message.ack_with(AckKind::Term).await;
            if let Ok(mut s) = state.lock() {
                s.stats.malformed += 1;
            }
            return Handled::Done;
        }
    };
    let results = names.results(&job.id.run, &job.id.attempt);
    if let Some(reason) = refusal(&job, &options.build) {
        let first = state
            .lock()
            .map(|mut s| {
                s.stats.refused += 1;
                s.refused_runs.insert(job.id.run.clone())
            })
            .unwrap_or(false);
        if first {
            eprintln!(
                "worker {who}: refusing the jobs of run {}: this worker {reason}, the coordinator runs {}",
                job.id.run, job.build
            );
        }
        let result = JobResult {
            id: job.id,
            worker: who.clone(),
            build: options.build.clone(),
            outcome: Outcome::Refused(reason),
        };
        if let Ok(bytes) = crate::wire::encode(&result) {
            if let Ok(ack) = js.publish(results, bytes.into()).await {
                let _ = ack.await;
            }
        }
        let _ = message
            .ack_with(AckKind::Nak(Some(Duration::from_millis(500))))
            .await;
        // Leaves the job to other workers for a while.
        tokio::time::sleep(Duration::from_secs(2)).await;
        return Handled::Done;
    }
    if let Ok(mut s) = state.lock() {
        s.running += 1;
        s.serving = Some(job.id.run.clone());
    }
    let message = Arc::new(message);
    let progress = {
        let message = message.clone();
        tokio::spawn(async move {
            loop {
                tokio::time::sleep(ACK_WAIT / 4).await;
                let _ = message.ack_with(AckKind::Progress).await;
            }
        })
    };
    let id = job.id.clone();
    let payload = job.payload;
    let outcome = tokio::task::spawn_blocking(move || execute(&payload))
        .await
        .unwrap_or_else(|e| Outcome::Failed(format!("the evaluation panicked: {e}")));
    progress.abort();
    if let Ok(mut s) = state.lock() {
        s.running -= 1;
    }
    let result = JobResult {
        id: id.clone(),
        worker: who.clone(),
        build: options.build.clone(),
        outcome,
    };
    let bytes = match sendable(result) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("worker {who}: cannot encode the result of {id}: {e}");
            let _ = message.ack_with(AckKind::Term).await;
            return Handled::Done;
        }
    };
    // The result is stored before the job is acknowledged; its id is the job's, so a job done
    // twice (a worker that died between the two) is stored once.
    let publish = jetstream::message::PublishMessage::build()
        .payload(bytes.into())
        .message_id(id.to_string());
    let stored = match js.send_publish(results, publish).await {
        Ok(ack) => ack.await.map(|_| ()).map_err(|e| e.to_string()),
        Err(e) => Err(e.to_string()),
    };
    match stored {
        Ok(()) => {
            let vanish = state
                .lock()
                .map(|mut s| {
                    s.stored += 1;
                    options.vanish_after == Some(s.stored)
                })
                .unwrap_or(false);
            if vanish {
                eprintln!("worker {who}: stored the result of {id}; stopping before acknowledging the job (--vanish-after)");
                return Handled::Vanish;
            }
            let _ = message.double_ack().await;
            if let Ok(mut s) = state.lock() {
                s.stats.done += 1;
            }
        }
        Err(e) => {
            eprintln!(
                "worker {who}: cannot publish the result of {id} ({e}); handing the job back"
            );
            let _ = message.ack_with(AckKind::Nak(None)).await;
        }
    }
    Handled::Done
}

/// The message of `result`, or, when it would be more than a coordinator reads, the message of
/// a failure that says so: the job then ends with that error instead of waiting for ever.
fn sendable(result: JobResult) -> Result<Vec<u8>, WireError> {
    match crate::wire::encode(&result) {
        Err(e @ (WireError::JsonTooLarge { .. } | WireError::TooLarge { .. })) => {
            crate::wire::encode(&JobResult {
                outcome: Outcome::Failed(format!("the result is too large to send: {e}")),
                ..result
            })
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::{JobId, MAX_DECODED_BYTES};

    #[test]
    fn a_result_too_large_to_read_is_sent_as_a_failure_that_says_so() {
        let result = JobResult {
            id: JobId {
                run: "r1".into(),
                generation: 0,
                attempt: "a1".into(),
                index: 3,
            },
            worker: "w".into(),
            build: BuildDigest::current(),
            outcome: Outcome::Failed("x".repeat(MAX_DECODED_BYTES)),
        };
        let bytes = sendable(result.clone()).expect("a failure is sent");
        let sent: JobResult = crate::wire::decode(&bytes).expect("readable");
        assert_eq!(sent.id, result.id);
        match sent.outcome {
            Outcome::Failed(m) => assert!(
                m.starts_with("the result is too large to send: ") && m.contains("limit"),
                "{m}"
            ),
            other => panic!("{other:?}"),
        }
        // A result of a readable size goes as it is.
        let small = JobResult {
            outcome: Outcome::Failed("small".into()),
            ..result
        };
        let sent: JobResult =
            crate::wire::decode(&sendable(small.clone()).expect("sent")).expect("readable");
        assert_eq!(sent, small);
    }
}
