//! The coordinator: publishes a generation's jobs, collects their results (each job's first
//! result counts; a repeat from a redelivery, a result of an earlier attempt of the run, and a
//! message that is no readable result are dropped and counted, the last with a line saying
//! why), and hands them back in order, so the command goes on exactly as it would locally. It serves the engine through [`ClusterEvaluator`] and sim through
//! [`sim::runner::EpisodeRunner`].

use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use async_nats::jetstream::{self, consumer::PullConsumer};
use controller::DnfSettings;
use evolution::neat::population::{Evaluator, Fitness};
use evolution::Genome;
use futures_util::StreamExt;
use scenarios::Protocol;
use sim::fitness::{judged, ScenarioResult};
use sim::runner::{EpisodeJob, EpisodeRunner, RunnerError};
use sim::SceneError;
use tokio::sync::watch;

use crate::connect::{ensure_streams, runtime, NatsOptions};
use crate::error::ClusterError;
use crate::names::{check_token, Names};
use crate::wire::{digest, BuildDigest, Heartbeat, Job, JobId, JobResult, Outcome, Payload};
use crate::worker::{serve, WorkerOptions};

/// A worker is counted as connected while its last heartbeat is younger than this (workers
/// beat every few seconds).
const WORKER_SILENCE: Duration = Duration::from_secs(6);

/// The most threads one worker's heartbeat is believed to have: a message is not trusted to
/// size the coordinator's batches without bound.
const MAX_WORKER_THREADS: usize = 1024;

/// When a worker was last heard from, and the threads it said it runs.
#[derive(Debug, Clone, Copy)]
struct Seen {
    at: Instant,
    threads: usize,
}

/// How a coordinator runs.
#[derive(Debug, Clone)]
pub struct CoordinatorOptions {
    /// The server.
    pub nats: NatsOptions,
    /// The run: the same for every attempt of it (a run folder resumed keeps its id).
    pub run: String,
    /// Threads on which the coordinator runs jobs itself (0: it only coordinates).
    pub local_threads: usize,
    /// Print nothing but warnings.
    pub quiet: bool,
}

/// What the collector dropped.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Dropped {
    /// Results of an earlier attempt of the run.
    pub stale: u64,
    /// Second results of a job.
    pub duplicates: u64,
    /// Messages on the results subject that were not results (or not readable ones), and
    /// results for jobs this attempt never published.
    pub malformed: u64,
}

impl Dropped {
    /// Anything dropped at all.
    pub fn any(&self) -> bool {
        self.stale + self.duplicates + self.malformed > 0
    }
}

/// The coordinator's books: every job published is answered by exactly one result used.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Accounting {
    /// Jobs published.
    pub published: u64,
    /// Results used, at most one per job.
    pub used: u64,
    /// What was dropped.
    pub dropped: Dropped,
}

struct Inner {
    js: jetstream::Context,
    collector: PullConsumer,
    next_index: u64,
    refused_shown: HashSet<String>,
    published: u64,
    used: u64,
    dropped: Dropped,
}

impl Inner {
    fn accounting(&self) -> Accounting {
        Accounting {
            published: self.published,
            used: self.used,
            dropped: self.dropped,
        }
    }
}

/// A connection to the cluster for one attempt of one run.
pub struct Coordinator {
    rt: tokio::runtime::Runtime,
    names: Names,
    run: String,
    attempt: String,
    build: BuildDigest,
    generation: AtomicU64,
    timeout: Option<Duration>,
    quiet: bool,
    inner: Mutex<Inner>,
    workers: Arc<Mutex<HashMap<String, Seen>>>,
    local: Option<(watch::Sender<bool>, tokio::task::JoinHandle<()>)>,
    /// The threads of `local`.
    local_threads: usize,
}

/// Results fetched at once: a fetch holds them all, so a peer's largest messages make the
/// coordinator hold at most 32 x `MAX_MESSAGE_BYTES` (256 MiB); real results, tens of
/// kilobytes each, cost one round trip per 32.
const COLLECT_BATCH: usize = 32;

/// A token that differs between any two starts of a coordinator.
fn new_attempt() -> String {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let seed = format!("{nanos}-{}", std::process::id());
    format!("a{}", &digest(seed.as_bytes())[..10])
}

/// A run id from anything that tells runs apart (12 hex digits).
pub fn run_id(what: &[u8]) -> String {
    format!("r{}", &digest(what)[..12])
}

/// `n` with thousands separated by commas.
fn thousands(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

impl Coordinator {
    /// Connects, creates the streams and consumers if missing, drops the queued jobs of
    /// earlier attempts of the run, and starts the local worker threads if any.
    pub fn connect(options: CoordinatorOptions) -> Result<Self, ClusterError> {
        check_token("run id", &options.run)?;
        let names = options.nats.names()?;
        let rt = runtime(2)?;
        let attempt = new_attempt();
        let build = BuildDigest::current();
        let workers: Arc<Mutex<HashMap<String, Seen>>> = Default::default();
        let (client, inner) = rt.block_on(async {
            let client = options.nats.connect("neatfield coordinator").await?;
            let js = jetstream::new(client.clone());
            let (jobs, results) = ensure_streams(&js, &names).await?;
            // Jobs an earlier coordinator of this run left queued would only make stale results.
            jobs.purge()
                .filter(names.run_jobs(&options.run))
                .await
                .map_err(ClusterError::js)?;
            let collector = results
                .create_consumer(jetstream::consumer::pull::Config {
                    durable_name: Some(names.collector(&options.run)),
                    filter_subject: names.run_results(&options.run),
                    ack_policy: jetstream::consumer::AckPolicy::Explicit,
                    max_ack_pending: -1,
                    ..Default::default()
                })
                .await
                .map_err(ClusterError::js)?;
            let mut beats = client
                .subscribe(names.heartbeats())
                .await
                .map_err(ClusterError::js)?;
            let seen = workers.clone();
            tokio::spawn(async move {
                while let Some(m) = beats.next().await {
                    if let Ok(beat) = serde_json::from_slice::<Heartbeat>(&m.payload) {
                        if let Ok(mut w) = seen.lock() {
                            let threads = beat.threads.clamp(1, MAX_WORKER_THREADS);
                            w.insert(
                                beat.worker,
                                Seen {
                                    at: Instant::now(),
                                    threads,
                                },
                            );
                        }
                    }
                }
            });
            Ok::<_, ClusterError>((
                client,
                Inner {
                    js,
                    collector,
                    next_index: 0,
                    refused_shown: HashSet::new(),
                    published: 0,
                    used: 0,
                    dropped: Dropped::default(),
                },
            ))
        })?;
        let local = (options.local_threads > 0).then(|| {
            let (tx, rx) = watch::channel(false);
            let worker = WorkerOptions {
                nats: options.nats.clone(),
                threads: options.local_threads,
                name: "coordinator".to_string(),
                build: build.clone(),
                status_every: Duration::from_secs(3600),
                vanish_after: None,
            };
            let handle = rt.spawn(async move {
                if let Err(e) = serve(client, &worker, rx).await {
                    eprintln!("the coordinator's own worker stopped: {e}");
                }
            });
            (tx, handle)
        });
        Ok(Self {
            rt,
            names,
            run: options.run,
            attempt,
            build,
            generation: AtomicU64::new(0),
            timeout: options.nats.timeout,
            quiet: options.quiet,
            inner: Mutex::new(inner),
            workers,
            local,
            local_threads: options.local_threads,
        })
    }

    /// The run id.
    pub fn run_id(&self) -> &str {
        &self.run
    }

    /// This attempt.
    pub fn attempt(&self) -> &str {
        &self.attempt
    }

    /// Sets the generation the next jobs belong to.
    pub fn set_generation(&self, generation: u64) {
        self.generation.store(generation, Ordering::Relaxed);
    }

    /// What the collector dropped so far.
    pub fn dropped(&self) -> Dropped {
        self.accounting().dropped
    }

    /// Jobs published, results used and messages dropped so far.
    pub fn accounting(&self) -> Accounting {
        self.inner
            .lock()
            .map(|i| i.accounting())
            .unwrap_or_default()
    }

    /// Workers heard from in the last 6 s.
    pub fn connected_workers(&self) -> usize {
        self.sum_over_connected(|_| 1)
    }

    /// The threads of the workers heard from lately.
    pub fn connected_threads(&self) -> usize {
        self.sum_over_connected(|s| s.threads)
    }

    /// `of` summed over the workers heard from lately.
    fn sum_over_connected(&self, of: impl Fn(&Seen) -> usize) -> usize {
        self.workers.lock().map_or(0, |w| {
            w.values()
                .filter(|s| s.at.elapsed() < WORKER_SILENCE)
                .map(of)
                .sum()
        })
    }

    /// Runs `payloads` on the cluster: one outcome per payload, in order.
    pub fn run(&self, payloads: Vec<Payload>) -> Result<Vec<Outcome>, ClusterError> {
        if payloads.is_empty() {
            return Ok(Vec::new());
        }
        let mut inner = self
            .inner
            .lock()
            .map_err(|_| ClusterError::Options("the coordinator's state is poisoned".into()))?;
        let base = inner.next_index;
        inner.next_index += payloads.len() as u64;
        let generation = self.generation.load(Ordering::Relaxed);
        self.rt
            .block_on(self.run_async(&mut inner, base, generation, payloads))
    }

    async fn run_async(
        &self,
        inner: &mut Inner,
        base: u64,
        generation: u64,
        payloads: Vec<Payload>,
    ) -> Result<Vec<Outcome>, ClusterError> {
        let n = payloads.len();
        let subject = self.names.jobs(&self.run, &self.attempt);
        let mut pending = Vec::new();
        for (i, payload) in payloads.into_iter().enumerate() {
            let job = Job {
                id: JobId {
                    run: self.run.clone(),
                    generation,
                    attempt: self.attempt.clone(),
                    index: base + i as u64,
                },
                build: self.build.clone(),
                settings_digest: payload.settings_digest(),
                payload,
            };
            let bytes = crate::wire::encode(&job).map_err(ClusterError::Encode)?;
            let message = jetstream::message::PublishMessage::build()
                .payload(bytes.into())
                .message_id(job.id.to_string());
            pending.push(
                inner
                    .js
                    .send_publish(subject.clone(), message)
                    .await
                    .map_err(ClusterError::js)?,
            );
            // PubAcks awaited in windows: each unawaited one holds a permit of the client.
            if pending.len() == 256 {
                for ack in pending.drain(..) {
                    ack.await.map_err(ClusterError::js)?;
                }
            }
        }
        for ack in pending.drain(..) {
            ack.await.map_err(ClusterError::js)?;
        }
        inner.published += n as u64;
        let mut outcomes: Vec<Option<Outcome>> = vec![None; n];
        let mut waiting = n;
        let started = inner.dropped;
        let mut last_result = Instant::now();
        let mut last_notice = Instant::now();
        while waiting > 0 {
            let mut batch = inner
                .collector
                .fetch()
                .max_messages(COLLECT_BATCH)
                .expires(Duration::from_secs(1))
                .messages()
                .await
                .map_err(ClusterError::js)?;
            while let Some(message) = batch.next().await {
                let message = match message {
                    Ok(m) => m,
                    Err(e) => {
                        eprintln!("results: {e}");
                        continue;
                    }
                };
                let _ = message.ack().await;
                let result = match crate::wire::decode::<JobResult>(&message.payload) {
                    Ok(r) => r,
                    Err(e) => {
                        // Dropped, never fatal: a worker of this build writes what this build
                        // reads (and sends a failure instead of a result too large to read), so
                        // an unreadable message came from elsewhere; its job's real result is
                        // still to come.
                        inner.dropped.malformed += 1;
                        let claimed = crate::wire::decode::<Named>(&message.payload)
                            .map(|Named { id }| format!(" claiming job {id}"))
                            .unwrap_or_default();
                        eprintln!(
                            "dropped a malformed result{claimed} on {} ({} bytes): {e}",
                            message.subject,
                            message.payload.len()
                        );
                        continue;
                    }
                };
                if result.id.run != self.run || result.id.attempt != self.attempt {
                    inner.dropped.stale += 1;
                    continue;
                }
                if result.id.index >= inner.next_index {
                    inner.dropped.malformed += 1;
                    eprintln!(
                        "dropped a result from {} for job {}, which this attempt never published",
                        result.worker, result.id
                    );
                    continue;
                }
                // An index before this batch is a late repeat of an earlier batch's job.
                let slot = result
                    .id
                    .index
                    .checked_sub(base)
                    .filter(|&i| i < n as u64)
                    .map(|i| i as usize);
                match (result.outcome, slot) {
                    (Outcome::Refused(reason), _) => {
                        if inner.refused_shown.insert(result.worker.clone()) {
                            eprintln!(
                                "worker {} {reason}, not using it (this build: {})",
                                result.worker, self.build
                            );
                        }
                    }
                    (outcome, Some(i)) if outcomes[i].is_none() => {
                        outcomes[i] = Some(outcome);
                        inner.used += 1;
                        waiting -= 1;
                        last_result = Instant::now();
                    }
                    _ => inner.dropped.duplicates += 1,
                }
            }
            if waiting > 0 && last_result.elapsed() >= Duration::from_secs(5) {
                let connected = self.connected_workers();
                if let Some(timeout) = self.timeout {
                    if last_result.elapsed() >= timeout {
                        return Err(ClusterError::Timeout {
                            seconds: timeout.as_secs_f64(),
                            waiting,
                            workers: connected,
                        });
                    }
                }
                if last_notice.elapsed() >= Duration::from_secs(5) {
                    eprintln!(
                        "waiting for workers: {connected} connected, {} jobs queued",
                        thousands(waiting)
                    );
                    last_notice = Instant::now();
                }
            }
        }
        let stale = inner.dropped.stale - started.stale;
        if stale > 0 && !self.quiet {
            eprintln!("dropped {stale} stale result(s) of an earlier attempt of this run");
        }
        Ok(outcomes.into_iter().flatten().collect())
    }

    /// Ends the attempt: stops the local worker threads, removes the run's collector and its
    /// stored results.
    pub fn finish(mut self) -> Result<Dropped, ClusterError> {
        if let Some((stop, handle)) = self.local.take() {
            let _ = stop.send(true);
            let _ = self.rt.block_on(handle);
        }
        let inner = self
            .inner
            .get_mut()
            .map_err(|_| ClusterError::Options("the coordinator's state is poisoned".into()))?;
        let books = inner.accounting();
        let dropped = books.dropped;
        if dropped.any() {
            // Said whatever --quiet: these messages came from a faulty or hostile peer, or a
            // worker that died between storing a result and acknowledging its job.
            eprintln!(
                "cluster: run {}: {} job(s) published, {} result(s) used; dropped {} repeated result(s), {} stale result(s) and {} malformed message(s)",
                self.run, books.published, books.used, dropped.duplicates, dropped.stale, dropped.malformed
            );
        }
        self.rt.block_on(async {
            let results = inner
                .js
                .get_stream(self.names.results_stream())
                .await
                .map_err(ClusterError::js)?;
            results
                .delete_consumer(&self.names.collector(&self.run))
                .await
                .map_err(ClusterError::js)?;
            results
                .purge()
                .filter(self.names.run_results(&self.run))
                .await
                .map_err(ClusterError::js)?;
            Ok::<_, ClusterError>(())
        })?;
        Ok(dropped)
    }
}

impl Drop for Coordinator {
    fn drop(&mut self) {
        if let Some((stop, _)) = self.local.take() {
            let _ = stop.send(true);
        }
    }
}

impl EpisodeRunner for Coordinator {
    fn run_episodes(
        &self,
        jobs: &[EpisodeJob<'_>],
    ) -> Result<Vec<Result<ScenarioResult, SceneError>>, RunnerError> {
        let payloads = jobs
            .iter()
            .map(|j| Payload::Episode {
                task: (j.task.name() != sim::DEFAULT_TASK).then(|| j.task.name().to_string()),
                spec: j.spec.clone(),
                dnf: *j.dnf,
                scenario: j.scenario.into(),
                settings: Box::new(j.settings.clone()),
                seed: j.seed,
            })
            .collect();
        let outcomes = self.run(payloads)?;
        jobs.iter()
            .zip(outcomes)
            .map(|(job, outcome)| match outcome {
                Outcome::Episode(o) => {
                    Ok(Ok(judged(job.task, &job.scenario.name, *o, job.settings)))
                }
                // What the local run's error would have said.
                Outcome::Failed(message) => Ok(Err(SceneError::Remote(message))),
                other => Err(format!("a worker answered an episode with {other:?}").into()),
            })
            .collect()
    }

    /// The threads of the workers heard from lately and the coordinator's own.
    fn parallelism(&self) -> usize {
        (self.connected_threads() + self.local_threads).max(1)
    }
}

/// The abstract evaluator through the cluster: a generation's genomes in jobs of `batch`.
pub struct ClusterEvaluator<'a> {
    coordinator: &'a Coordinator,
    protocol: Protocol,
    dnf: DnfSettings,
    batch: usize,
    floor: Option<f64>,
    failure: Mutex<Option<String>>,
}

impl<'a> ClusterEvaluator<'a> {
    /// Evaluates with `protocol` and `dnf`, `batch` genomes per job.
    pub fn new(
        coordinator: &'a Coordinator,
        protocol: Protocol,
        dnf: DnfSettings,
        batch: usize,
    ) -> Self {
        Self {
            coordinator,
            protocol,
            dnf,
            batch: batch.max(1),
            floor: None,
            failure: Mutex::new(None),
        }
    }

    /// Stops each evaluation at `floor` (a staged pre-filter), as the local evaluator does.
    pub fn with_floor(mut self, floor: Option<f64>) -> Self {
        self.floor = floor;
        self
    }

    fn fail(&self, message: String) {
        if let Ok(mut f) = self.failure.lock() {
            f.get_or_insert(message);
        }
    }

    fn try_all(&self, jobs: &[(&Genome, u64)]) -> Result<Vec<Fitness>, String> {
        let payloads: Vec<Payload> = jobs
            .chunks(self.batch)
            .map(|chunk| Payload::Abstract {
                protocol: self.protocol.clone(),
                dnf: self.dnf,
                genomes: chunk.iter().map(|(g, _)| (*g).clone()).collect(),
                seeds: chunk.iter().map(|&(_, s)| s).collect(),
                floor: self.floor,
            })
            .collect();
        let sizes: Vec<usize> = payloads.iter().map(Payload::size).collect();
        let outcomes = self.coordinator.run(payloads).map_err(|e| e.to_string())?;
        let mut all = Vec::with_capacity(jobs.len());
        for (outcome, size) in outcomes.into_iter().zip(sizes) {
            match outcome {
                Outcome::Fitness(f) if f.len() == size => all.extend(f),
                other => {
                    return Err(format!(
                        "a worker answered abstract evaluations with {other:?}"
                    ))
                }
            }
        }
        Ok(all)
    }
}

impl Evaluator for ClusterEvaluator<'_> {
    fn evaluate(&self, genome: &Genome, seed: u64) -> Fitness {
        self.evaluate_all(&[(genome, seed)]).remove(0)
    }

    fn evaluate_all(&self, jobs: &[(&Genome, u64)]) -> Vec<Fitness> {
        let failed = self.failure.lock().map_or(true, |f| f.is_some());
        let result = if failed {
            Err(String::new())
        } else {
            self.try_all(jobs)
        };
        result.unwrap_or_else(|e| {
            if !e.is_empty() {
                self.fail(e);
            }
            // Never recorded: the generation loop stops on the failure first.
            let zero = Fitness::new(vec![0.0; self.protocol.objective_names().len()], 0.0);
            vec![zero; jobs.len()]
        })
    }

    fn failure(&self) -> Option<String> {
        self.failure.lock().ok().and_then(|f| f.clone())
    }
}

/// The job id of a result whose other parts may not decode.
#[derive(serde::Deserialize)]
struct Named {
    id: crate::wire::JobId,
}
