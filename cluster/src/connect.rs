//! How to reach the server: a URL (`nats://`, `tls://`, with a user and password or a token in
//! it if the server asks for them), a credentials file, and the prefix of every name. Neither
//! the URL's user part nor the credentials are ever printed.

use std::fmt;
use std::path::PathBuf;
use std::time::Duration;

use crate::error::ClusterError;
use crate::names::Names;

/// Where the cluster is.
#[derive(Clone)]
pub struct NatsOptions {
    /// The server's URL (may hold credentials).
    pub url: String,
    /// A NATS credentials file (JWT and seed), if the server asks for one.
    pub creds: Option<PathBuf>,
    /// The prefix of the streams, subjects and consumers.
    pub prefix: String,
    /// How long to wait with no result before giving up (None: for ever).
    pub timeout: Option<Duration>,
}

impl fmt::Debug for NatsOptions {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("NatsOptions")
            .field("url", &redact(&self.url))
            .field("creds", &self.creds.as_ref().map(|_| "<file>"))
            .field("prefix", &self.prefix)
            .field("timeout", &self.timeout)
            .finish()
    }
}

impl NatsOptions {
    /// Options for `url` with the default prefix, no credentials file and no timeout.
    pub fn new(url: &str) -> Self {
        Self {
            url: url.to_string(),
            creds: None,
            prefix: "neatfield".to_string(),
            timeout: None,
        }
    }

    /// The names under the prefix.
    pub fn names(&self) -> Result<Names, ClusterError> {
        Names::new(&self.prefix)
    }

    /// The URL as it may be shown.
    pub fn shown_url(&self) -> String {
        redact(&self.url)
    }

    /// Connects (client `name` as the server's monitoring shows it).
    pub async fn connect(&self, name: &str) -> Result<async_nats::Client, ClusterError> {
        let failed = |message: String| ClusterError::Connect {
            url: self.shown_url(),
            message,
        };
        let options = match &self.creds {
            Some(path) => async_nats::ConnectOptions::with_credentials_file(path.clone())
                .await
                // The file's content is never part of the message, only that it is unusable.
                .map_err(|e| {
                    failed(format!("credentials file {}: {}", path.display(), e.kind()))
                })?,
            None => async_nats::ConnectOptions::new(),
        };
        options
            .name(name)
            .connection_timeout(Duration::from_secs(10))
            .connect(self.url.as_str())
            .await
            .map_err(|e| failed(redact(&e.to_string())))
    }
}

/// `url` with anything between its first `://` and its last `@` (users, passwords, tokens)
/// replaced by `***`. A password may hold commas, so the servers of a list are not told apart:
/// all their credentials go, with the hosts between them.
pub fn redact(url: &str) -> String {
    let Some(at) = url.rfind('@') else {
        return url.to_string();
    };
    let first_at = url.find('@').unwrap_or(at);
    let start = match url.find("://") {
        Some(i) if i < first_at => i + 3,
        _ => 0,
    };
    format!("{}***{}", &url[..start], &url[at..])
}

/// How long a worker may hold a job without word before the server gives it to another: a
/// running job sends word (a progress ack) every quarter of it, so only a dead worker's jobs
/// wait this long.
pub const ACK_WAIT: Duration = Duration::from_secs(10);

/// The jobs stream (created if missing), the results stream (created if missing) and the
/// workers' consumer (created if missing).
pub async fn ensure_streams(
    js: &async_nats::jetstream::Context,
    names: &Names,
) -> Result<
    (
        async_nats::jetstream::stream::Stream,
        async_nats::jetstream::stream::Stream,
    ),
    ClusterError,
> {
    use async_nats::jetstream::{consumer, stream};
    let jobs = get_or_create(
        js,
        stream::Config {
            name: names.jobs_stream(),
            subjects: vec![names.all_jobs()],
            retention: stream::RetentionPolicy::WorkQueue,
            storage: stream::StorageType::File,
            ..Default::default()
        },
    )
    .await?;
    let results = get_or_create(
        js,
        stream::Config {
            name: names.results_stream(),
            subjects: vec![names.all_results()],
            retention: stream::RetentionPolicy::Limits,
            storage: stream::StorageType::File,
            max_age: Duration::from_secs(24 * 3600),
            ..Default::default()
        },
    )
    .await?;
    if jobs
        .get_consumer::<consumer::pull::Config>(crate::names::WORKERS_CONSUMER)
        .await
        .is_err()
    {
        jobs.create_consumer(consumer::pull::Config {
            durable_name: Some(crate::names::WORKERS_CONSUMER.to_string()),
            ack_policy: consumer::AckPolicy::Explicit,
            ack_wait: ACK_WAIT,
            max_deliver: -1,
            max_ack_pending: 10_000,
            ..Default::default()
        })
        .await
        .map_err(ClusterError::js)?;
    }
    Ok((jobs, results))
}

async fn get_or_create(
    js: &async_nats::jetstream::Context,
    config: async_nats::jetstream::stream::Config,
) -> Result<async_nats::jetstream::stream::Stream, ClusterError> {
    if let Ok(stream) = js.get_stream(&config.name).await {
        return Ok(stream);
    }
    match js.create_stream(config.clone()).await {
        Ok(stream) => Ok(stream),
        // Another process may have created it meanwhile.
        Err(e) => js.get_stream(&config.name).await.map_err(|_| {
            ClusterError::JetStream(format!(
                "cannot create stream {} ({e}); is the server started with -js?",
                config.name
            ))
        }),
    }
}

/// A multi-threaded runtime with `threads` threads for the client.
pub fn runtime(threads: usize) -> Result<tokio::runtime::Runtime, ClusterError> {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(threads.max(1))
        .enable_all()
        .build()
        .map_err(|e| ClusterError::Runtime(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::redact;

    #[test]
    fn credentials_never_show() {
        assert_eq!(redact("nats://127.0.0.1:4222"), "nats://127.0.0.1:4222");
        assert_eq!(redact("nats://u:secret@host:4222"), "nats://***@host:4222");
        assert_eq!(redact("tls://tok3n@host"), "tls://***@host");
        assert_eq!(redact("a:b@h1,nats://c@h2"), "***@h2");
        assert_eq!(redact("nats://u:pa,ss@host"), "nats://***@host");
        assert_eq!(
            redact("nats://u:p@h1,nats://v:q@h2"),
            "nats://***@h2",
            "every credential goes"
        );
    }
}
