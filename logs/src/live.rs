//! The live view: the recording's topics served over the Foxglove WebSocket protocol by the
//! `foxglove` crate's server, while an episode runs (or a recording plays).
//!
//! - The server binds 127.0.0.1:8765 unless told otherwise ([`LiveAddress`]).
//! - It never slows the episode: messages go to each client through the SDK's bounded queue,
//!   which drops the oldest when a client is slow; nothing waits for a client.
//! - A client that subscribes gets the latest message of the topic at once (every topic but
//!   `/events`): since the latest message of each scene topic is the whole of its part of the
//!   scene, a viewer connecting mid-episode sees the complete scene.
//! - One server can stream several episodes in turn ([`LiveServer::new_episode`] starts a new
//!   session, so viewers drop the previous episode's state and its clock).

use std::collections::HashMap;
use std::fmt;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::str::FromStr;
use std::sync::{Arc, Mutex, MutexGuard};

use foxglove::websocket::{ChannelView, Client, ServerListener};
use foxglove::{
    ChannelId, Context, PartialMetadata, RawChannel, Schema, WebSocketServer, WebSocketServerHandle,
};

use crate::error::ReadError;
use crate::reader::Recording;
use crate::topics;

/// The default address of the live view.
pub const DEFAULT_ADDRESS: &str = "127.0.0.1:8765";

/// Messages each client may have waiting at most; beyond, the oldest are dropped.
const CLIENT_BACKLOG: usize = 1024;

/// Where the live view listens: `HOST:PORT`, or a `PORT` on 127.0.0.1 (port 0: any free port).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LiveAddress(pub SocketAddr);

impl Default for LiveAddress {
    fn default() -> Self {
        Self(SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), 8765))
    }
}

impl FromStr for LiveAddress {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        if let Ok(port) = s.parse::<u16>() {
            return Ok(Self(SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), port)));
        }
        if let Ok(addr) = s.parse::<SocketAddr>() {
            return Ok(Self(addr));
        }
        if let Some(("localhost", port)) = s.rsplit_once(':') {
            if let Ok(port) = port.parse::<u16>() {
                return Ok(Self(SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), port)));
            }
        }
        Err(format!(
            "`{s}` is not an address: give HOST:PORT with an IP address (127.0.0.1:8765) or a PORT"
        ))
    }
}

impl fmt::Display for LiveAddress {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// The slowest and fastest live replay speeds (simulated seconds per second): bounded so that
/// the pacing's delays stay within what a Duration holds.
pub const MIN_SPEED: f64 = 0.001;
/// See [`MIN_SPEED`].
pub const MAX_SPEED: f64 = 1000.0;

/// A `--speed` outside its range.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("--speed must be 0 (as fast as it runs) or between {MIN_SPEED} and {MAX_SPEED}, not {0}")]
pub struct SpeedError(pub f64);

/// The pace asked for, in simulated seconds per second: real time when not given, none (as fast
/// as it runs) for 0.
pub fn pace(speed: Option<f64>) -> Result<Option<f64>, SpeedError> {
    match speed {
        None => Ok(Some(1.0)),
        Some(0.0) => Ok(None),
        Some(s) if (MIN_SPEED..=MAX_SPEED).contains(&s) => Ok(Some(s)),
        Some(s) => Err(SpeedError(s)),
    }
}

/// What can go wrong starting the live view.
#[derive(Debug, thiserror::Error)]
#[error("cannot serve the live view on {address}: {message}")]
pub struct LiveError {
    /// The address asked for.
    pub address: LiveAddress,
    /// Why.
    pub message: String,
}

/// One topic's channel and its latest message.
struct Topic {
    channel: Arc<RawChannel>,
    /// The latest message and its log time (none for `/events`, a log rather than a state).
    latest: Option<(Vec<u8>, u64)>,
    keeps_latest: bool,
}

#[derive(Default)]
struct Topics {
    by_name: HashMap<String, Topic>,
    by_channel: HashMap<ChannelId, String>,
}

/// The topics shared between the server's listener and the publishers.
#[derive(Default)]
struct Shared {
    topics: Mutex<Topics>,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, Topics> {
        self.topics.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// Sends a new subscriber the latest message of its topic.
struct Listener(Arc<Shared>);

impl ServerListener for Listener {
    fn on_subscribe(&self, client: Client, channel: ChannelView) {
        let latest = {
            let topics = self.0.lock();
            topics
                .by_channel
                .get(&channel.id())
                .and_then(|name| topics.by_name.get(name))
                .and_then(|t| t.latest.clone().map(|l| (t.channel.clone(), l)))
        };
        if let Some((raw, (bytes, log_time))) = latest {
            raw.log_with_meta_to_sink(
                &bytes,
                PartialMetadata {
                    log_time: Some(log_time),
                },
                client.sink_id(),
            );
        }
    }
}

/// A running live view.
pub struct LiveServer {
    ctx: Arc<Context>,
    handle: Mutex<Option<WebSocketServerHandle>>,
    shared: Arc<Shared>,
    address: SocketAddr,
}

impl fmt::Debug for LiveServer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LiveServer")
            .field("address", &self.address)
            .finish_non_exhaustive()
    }
}

impl LiveServer {
    /// Starts serving on `address` (port 0: a free port, see [`LiveServer::address`]).
    pub fn start(address: LiveAddress) -> Result<Arc<Self>, LiveError> {
        let ctx = Context::new();
        let shared = Arc::new(Shared::default());
        let handle = WebSocketServer::new()
            .name("neatfield")
            .bind(address.0.ip().to_string(), address.0.port())
            .context(&ctx)
            .message_backlog_size(CLIENT_BACKLOG)
            .listener(Arc::new(Listener(shared.clone())))
            .start_blocking()
            .map_err(|e| LiveError {
                address,
                message: e.to_string(),
            })?;
        let bound = SocketAddr::new(address.0.ip(), handle.port());
        Ok(Arc::new(Self {
            ctx,
            handle: Mutex::new(Some(handle)),
            shared,
            address: bound,
        }))
    }

    /// The address it listens on.
    pub fn address(&self) -> SocketAddr {
        self.address
    }

    /// The URL to give a Foxglove viewer (Open connection > Foxglove WebSocket).
    pub fn url(&self) -> String {
        format!("ws://{}", self.address)
    }

    /// Clients connected now.
    pub fn clients(&self) -> usize {
        self.handle
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .as_ref()
            .map_or(0, |h| h.client_count())
    }

    /// A new episode begins: viewers are told to drop what they hold (a new session), and the
    /// latest messages of the previous episode are forgotten.
    pub fn new_episode(&self) {
        {
            let mut topics = self.shared.lock();
            for t in topics.by_name.values_mut() {
                t.latest = None;
            }
        }
        if let Some(h) = self
            .handle
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .as_ref()
        {
            h.clear_session(None);
        }
    }

    /// Publishes one message of `topic` (its channel made on first use, with the schema and
    /// the message encoding given).
    pub fn publish(
        &self,
        topic: &str,
        schema: impl FnOnce() -> Option<Schema>,
        encoding: impl FnOnce() -> String,
        bytes: &[u8],
        log_time: u64,
    ) {
        let channel = {
            let mut topics = self.shared.lock();
            let topics = &mut *topics;
            let entry = match topics.by_name.get_mut(topic) {
                Some(t) => t,
                None => {
                    let Ok(channel) = self
                        .ctx
                        .channel_builder(topic)
                        .message_encoding(encoding())
                        .schema(schema())
                        .build_raw()
                    else {
                        return;
                    };
                    topics.by_channel.insert(channel.id(), topic.to_string());
                    topics.by_name.entry(topic.to_string()).or_insert(Topic {
                        channel,
                        latest: None,
                        keeps_latest: topic != topics::EVENTS,
                    })
                }
            };
            if entry.keeps_latest {
                entry.latest = Some((bytes.to_vec(), log_time));
            }
            entry.channel.clone()
        };
        channel.log_with_meta(
            bytes,
            PartialMetadata {
                log_time: Some(log_time),
            },
        );
    }

    /// Stops serving (clients are disconnected). Never waits for a client: one that reads
    /// nothing would hold the server's tasks, so they finish in the background.
    pub fn stop(&self) {
        if let Some(h) = self.handle.lock().unwrap_or_else(|p| p.into_inner()).take() {
            h.stop().detach_all();
        }
    }
}

impl Drop for LiveServer {
    fn drop(&mut self) {
        self.stop();
    }
}

/// Plays a recording to the live view: every message in log-time order, `speed` simulated
/// seconds per wall-clock second (none: as fast as it reads). Returns the messages sent.
pub fn play(
    recording: &Recording,
    server: &LiveServer,
    speed: Option<f64>,
) -> Result<u64, ReadError> {
    let content = |message: String| ReadError::Content {
        path: recording.path.clone(),
        message,
    };
    server.new_episode();
    let speed = speed.filter(|s| s.is_finite() && *s > 0.0);
    let stream =
        mcap::read::MessageStream::new(recording.bytes()).map_err(|e| content(e.to_string()))?;
    let start = std::time::Instant::now();
    let first = recording.log_time_range.0;
    let mut sent = 0;
    for message in stream {
        let message = message.map_err(|e| content(e.to_string()))?;
        if let Some(speed) = speed {
            let after = crate::time::seconds(message.log_time.saturating_sub(first)) / speed;
            let due = start + std::time::Duration::from_secs_f64(after);
            let now = std::time::Instant::now();
            if due > now {
                std::thread::sleep(due - now);
            }
        }
        let channel = &message.channel;
        server.publish(
            &channel.topic,
            || {
                channel.schema.as_ref().map(|s| {
                    Schema::new(
                        s.name.clone(),
                        s.encoding.clone(),
                        s.data.clone().into_owned(),
                    )
                })
            },
            || channel.message_encoding.clone(),
            &message.data,
            message.log_time,
        );
        sent += 1;
    }
    Ok(sent)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pace_is_real_time_by_default_unbounded_at_0_and_refused_out_of_range() {
        assert_eq!(pace(None), Ok(Some(1.0)));
        assert_eq!(pace(Some(0.0)), Ok(None));
        assert_eq!(pace(Some(2.5)), Ok(Some(2.5)));
        assert_eq!(pace(Some(-1.0)), Err(SpeedError(-1.0)));
        assert!(pace(Some(1e6)).is_err());
        assert_eq!(
            SpeedError(5000.0).to_string(),
            "--speed must be 0 (as fast as it runs) or between 0.001 and 1000, not 5000"
        );
    }
}
