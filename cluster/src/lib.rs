//! Evaluation across machines through NATS JetStream: the wire format of jobs and results, the
//! build digest every job carries, the worker that pulls jobs from a work-queue stream and
//! evaluates them with the code a local run uses, and the coordinator that publishes a
//! generation's jobs and collects their results (behind the engine's `Evaluator` seam and
//! sim's `EpisodeRunner` seam).
//!
//! - [`wire`]: jobs, results, heartbeats (JSON) and the build digest;
//! - [`work`]: what a job computes;
//! - [`names`]: streams, subjects and consumers derived from a prefix;
//! - [`connect`]: connection options (URL, credentials file), never printed;
//! - [`worker`], [`coordinator`]: the two sides;
//! - [`testing`]: a throwaway server for tests.

#![warn(missing_docs)]

pub mod connect;
pub mod coordinator;
pub mod error;
pub mod names;
pub mod testing;
pub mod wire;
pub mod work;
pub mod worker;

pub use connect::NatsOptions;
pub use coordinator::{Accounting, ClusterEvaluator, Coordinator, CoordinatorOptions};
pub use error::ClusterError;
pub use wire::BuildDigest;
pub use worker::{WorkerOptions, WorkerStats};
