//! What can go wrong talking to the cluster.

use thiserror::Error;

/// An error of the coordinator or a worker. Messages never hold credentials: URLs are shown
/// with their user part replaced.
#[derive(Debug, Error)]
pub enum ClusterError {
    /// The server could not be reached or refused us.
    #[error("cannot connect to NATS at {url}: {message}")]
    Connect {
        /// The server, credentials removed.
        url: String,
        /// What the client said.
        message: String,
    },
    /// A JetStream request failed (is the server started with `-js`?).
    #[error("NATS JetStream: {0}")]
    JetStream(String),
    /// Options that cannot work.
    #[error("{0}")]
    Options(String),
    /// No result came for too long.
    #[error("no result from any worker for {seconds} s ({waiting} jobs still queued, {workers} workers connected): --nats-timeout ran out")]
    Timeout {
        /// The timeout.
        seconds: f64,
        /// Jobs without a result.
        waiting: usize,
        /// Workers heard from recently.
        workers: usize,
    },
    /// A job could not be encoded.
    #[error("cannot encode a job: {0}")]
    Encode(#[source] crate::wire::WireError),
    /// The tokio runtime could not start.
    #[error("cannot start the NATS client's runtime: {0}")]
    Runtime(String),
}

impl ClusterError {
    /// A JetStream error from anything displayable.
    pub(crate) fn js(e: impl std::fmt::Display) -> Self {
        ClusterError::JetStream(e.to_string())
    }
}
