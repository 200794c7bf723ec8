//! How to reach the server: a URL (`nats://`, `tls://`, with a user and password or a token in
//! it if the server asks for them), a credentials file, and the prefix of every name. Neither
//! the URL's user part nor the credentials are ever printed.

use std::fmt;
use std::path::PathBuf;
use std::time::Duration;

use crate::error::ClusterError;
use crate::names::Names;
use crate::wire::MAX_MESSAGE_BYTES;

/// Where the cluster is.
#[derive(Clone)]
pub struct NatsOptions {
    /// The server's URL (may hold credentials).
    pub url: String,
    /// A NATS credentials file (JWT and seed), if the server asks for one.
    pub creds: Option<PathBuf>,
    /// A PEM file of root certificates to trust for TLS, beside the system's (a server whose
    /// certificate a private authority signed).
    pub ca: Option<PathBuf>,
    /// The prefix of the streams, subjects and consumers.
    pub prefix: String,
    /// How long to wait with no result before giving up (None: for ever).
    pub timeout: Option<Duration>,
}

/// A `--nats-timeout` that is not a positive number of seconds.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("--nats-timeout must be a positive number of seconds, not {0}")]
pub struct TimeoutError(pub f64);

/// The wait for results as `--nats-timeout` gives it in seconds; none waits for ever.
pub fn timeout(seconds: Option<f64>) -> Result<Option<Duration>, TimeoutError> {
    match seconds {
        None => Ok(None),
        Some(s) if s > 0.0 && s.is_finite() => Ok(Some(Duration::from_secs_f64(s))),
        Some(s) => Err(TimeoutError(s)),
    }
}

impl fmt::Debug for NatsOptions {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("NatsOptions")
            .field("url", &redact(&self.url))
            .field("creds", &self.creds.as_ref().map(|_| "<file>"))
            .field("ca", &self.ca)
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
            ca: None,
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
        let (servers, login) = split_login(&self.url);
        let options = match &self.creds {
            Some(path) => async_nats::ConnectOptions::with_credentials_file(path.clone())
                .await
                // The file's content is never part of the message, only that it is unusable.
                .map_err(|e| {
                    failed(format!("credentials file {}: {}", path.display(), e.kind()))
                })?,
            None => async_nats::ConnectOptions::new(),
        };
        // The client takes no credentials from a URL: they are given to it apart.
        let options = match login {
            Some(_) if self.creds.is_some() => {
                return Err(failed(
                    "give either credentials in the URL or --nats-creds, not both".to_string(),
                ))
            }
            Some(Login::UserPassword(user, pass)) => options.user_and_password(user, pass),
            Some(Login::Token(token)) => options.token(token),
            None => options,
        };
        let options = match &self.ca {
            Some(path) => {
                if !path.is_file() {
                    return Err(failed(format!(
                        "the root certificates {} are not a readable file",
                        path.display()
                    )));
                }
                options.add_root_certificates(path.clone())
            }
            None => options,
        };
        options
            .name(name)
            .connection_timeout(Duration::from_secs(10))
            .connect(servers.as_str())
            .await
            .map_err(|e| failed(redact(&e.to_string())))
    }
}

/// Credentials given in a server URL.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Login {
    /// `user:password@`.
    UserPassword(String, String),
    /// `token@`.
    Token(String),
}

/// Splits a server list (`nats://u:p@h1:4222,nats://h2:4222`, schemes optional) into the list
/// without user info and the first URL's credentials (percent-decoded).
fn split_login(urls: &str) -> (String, Option<Login>) {
    let mut login = None;
    let servers: Vec<String> = urls
        .split(',')
        .map(|url| {
            let url = url.trim();
            let (scheme, rest) = match url.find("://") {
                Some(i) => (&url[..i + 3], &url[i + 3..]),
                None => ("", url),
            };
            let authority_end = rest.find('/').unwrap_or(rest.len());
            let Some(at) = rest[..authority_end].rfind('@') else {
                return url.to_string();
            };
            let info = &rest[..at];
            if login.is_none() {
                login = Some(match info.split_once(':') {
                    Some((user, pass)) => {
                        Login::UserPassword(percent_decode(user), percent_decode(pass))
                    }
                    None => Login::Token(percent_decode(info)),
                });
            }
            format!("{scheme}{}", &rest[at + 1..])
        })
        .collect();
    (servers.join(","), login)
}

/// `%XX` escapes of a URL's user info decoded (anything else kept as it is).
fn percent_decode(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes
            .get(i + 1..i + 3)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        match (bytes[i], hex) {
            (b'%', Some(b)) => {
                out.push(b);
                i += 3;
            }
            (b, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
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
/// workers' consumer (created if missing). Both streams refuse messages over
/// [`MAX_MESSAGE_BYTES`] (streams made by an older build are given the limit): no receiver
/// would read them, and refused by the server they cost nobody memory.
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
            max_message_size: MESSAGE_LIMIT,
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
            max_message_size: MESSAGE_LIMIT,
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

/// [`MAX_MESSAGE_BYTES`] as a stream's `max_message_size`.
const MESSAGE_LIMIT: i32 = MAX_MESSAGE_BYTES as i32;

async fn get_or_create(
    js: &async_nats::jetstream::Context,
    config: async_nats::jetstream::stream::Config,
) -> Result<async_nats::jetstream::stream::Stream, ClusterError> {
    if let Ok(stream) = js.get_stream(&config.name).await {
        let existing = &stream.cached_info().config;
        if (1..=MESSAGE_LIMIT).contains(&existing.max_message_size) {
            return Ok(stream);
        }
        let bounded = async_nats::jetstream::stream::Config {
            max_message_size: MESSAGE_LIMIT,
            ..existing.clone()
        };
        js.update_stream(&bounded).await.map_err(|e| {
            ClusterError::JetStream(format!(
                "cannot limit the messages of stream {} to {MAX_MESSAGE_BYTES} bytes: {e}",
                config.name
            ))
        })?;
        return js.get_stream(&config.name).await.map_err(ClusterError::js);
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
    use super::{redact, split_login, timeout, Login, TimeoutError};

    #[test]
    fn a_timeout_is_a_positive_finite_number_of_seconds() {
        assert_eq!(timeout(None), Ok(None));
        assert_eq!(
            timeout(Some(1.5)),
            Ok(Some(std::time::Duration::from_millis(1500)))
        );
        assert_eq!(timeout(Some(0.0)), Err(TimeoutError(0.0)));
        assert!(timeout(Some(f64::INFINITY)).is_err());
    }

    #[test]
    fn credentials_leave_the_url_for_the_client() {
        assert_eq!(
            split_login("nats://127.0.0.1:4222"),
            ("nats://127.0.0.1:4222".to_string(), None)
        );
        assert_eq!(
            split_login("nats://neat:p%40ss@h:4222"),
            (
                "nats://h:4222".to_string(),
                Some(Login::UserPassword("neat".into(), "p@ss".into()))
            )
        );
        assert_eq!(
            split_login("tls://tok3n@h1,nats://u:v@h2"),
            (
                "tls://h1,nats://h2".to_string(),
                Some(Login::Token("tok3n".into()))
            )
        );
        assert_eq!(
            split_login("u:pa:ss@h"),
            (
                "h".to_string(),
                Some(Login::UserPassword("u".into(), "pa:ss".into()))
            )
        );
    }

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
