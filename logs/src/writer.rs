//! The writing side of a recorder, on its own thread: it owns the foxglove context, the
//! channels and the MCAP file, and encodes, compresses and writes the messages the episode's
//! thread sends it, in the order sent (so the file is the same whatever the timing). The
//! episode only pays for building the messages.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::Arc;
use std::thread::JoinHandle;

use foxglove::messages::{FrameTransforms, JointStates, Log, SceneUpdate};
use foxglove::{
    Channel, Context, Encode, McapAttachment, McapCompression, McapWriteOptions, McapWriterHandle,
};

use crate::live::LiveServer;
use crate::messages::{Decision, FieldState, PerceptionState, RobotDescription};
use crate::sink::{FileState, WatchedFile};
use crate::topics;

/// Batches waiting for the writer at most; the episode waits when the writer falls behind.
const QUEUE: usize = 256;
/// Messages sent together (one hand-over per batch, not per message).
const BATCH: usize = 64;
/// A chunk is closed (and the file flushed to the operating system) once it has held this
/// much simulated time, ns (1 s): a process killed while recording loses at most the chunk
/// being written (and `neatfield replay` recovers most of that one too).
pub const CHUNK_NS: u64 = 1_000_000_000;

/// What the episode's thread sends the writer: a message with its log time (ns), or a record.
#[derive(Debug)]
pub enum Outgoing {
    /// A `/tf` message.
    Tf(u64, FrameTransforms),
    /// A `/joint_states` message.
    Joints(u64, JointStates),
    /// A `/scene/objects` message.
    Objects(u64, SceneUpdate),
    /// A `/scene/table` message.
    Table(u64, SceneUpdate),
    /// A `/scene/hand` message.
    Hand(u64, SceneUpdate),
    /// A `/scene/fields` message.
    FieldView(u64, SceneUpdate),
    /// Opens the topics `/fields/nf<id>` of these field ids, in architecture order.
    OpenFields(Vec<u32>),
    /// A message of the field at this position in the architecture.
    Field(usize, u64, FieldState),
    /// A `/perception` message.
    Perception(u64, PerceptionState),
    /// A `/decision` message.
    Decision(u64, Decision),
    /// An `/events` message.
    Event(u64, Log),
    /// The `/robot_description` message.
    Description(u64, RobotDescription),
    /// An attachment: name, media type, bytes, log time.
    Attach(String, String, Vec<u8>, u64),
    /// A metadata record: name and entries.
    Metadata(String, BTreeMap<String, String>),
}

impl Outgoing {
    /// The log time of a message (none for the records that are not messages).
    fn log_time(&self) -> Option<u64> {
        match self {
            Outgoing::Tf(t, _)
            | Outgoing::Joints(t, _)
            | Outgoing::Objects(t, _)
            | Outgoing::Table(t, _)
            | Outgoing::Hand(t, _)
            | Outgoing::FieldView(t, _)
            | Outgoing::Field(_, t, _)
            | Outgoing::Perception(t, _)
            | Outgoing::Decision(t, _)
            | Outgoing::Event(t, _)
            | Outgoing::Description(t, _) => Some(*t),
            Outgoing::OpenFields(_) | Outgoing::Attach(..) | Outgoing::Metadata(..) => None,
        }
    }
}

struct Channels {
    tf: Channel<FrameTransforms>,
    joints: Channel<JointStates>,
    objects: Channel<SceneUpdate>,
    table: Channel<SceneUpdate>,
    hand: Channel<SceneUpdate>,
    field_view: Channel<SceneUpdate>,
    perception: Channel<PerceptionState>,
    decision: Channel<Decision>,
    events: Channel<Log>,
    description: Channel<RobotDescription>,
    fields: Vec<Channel<FieldState>>,
}

impl Channels {
    fn new(ctx: &Arc<Context>) -> Self {
        Self {
            tf: ctx.channel_builder(topics::TF).build(),
            joints: ctx.channel_builder(topics::JOINT_STATES).build(),
            objects: ctx.channel_builder(topics::OBJECTS).build(),
            table: ctx.channel_builder(topics::TABLE).build(),
            hand: ctx.channel_builder(topics::HAND).build(),
            field_view: ctx.channel_builder(topics::FIELD_VIEW).build(),
            perception: ctx.channel_builder(topics::PERCEPTION).build(),
            decision: ctx.channel_builder(topics::DECISION).build(),
            events: ctx.channel_builder(topics::EVENTS).build(),
            description: ctx.channel_builder(topics::ROBOT_DESCRIPTION).build(),
            fields: Vec::new(),
        }
    }
}

/// The MCAP file being written.
struct FileSink {
    ctx: Arc<Context>,
    handle: McapWriterHandle<BufWriter<WatchedFile>>,
    ch: Channels,
    state: Arc<FileState>,
    /// The log time of the first message of the chunk being written (none: no chunk open).
    chunk_since: Option<u64>,
    /// The file's rewinds when `chunk_since` was set: one more means the MCAP writer closed
    /// that chunk itself (at its size limit).
    rewinds: u64,
}

impl FileSink {
    /// Before a message logged at `t`: closes the chunk being written if it has held
    /// [`CHUNK_NS`] already, so that it reaches the file. Chunks the MCAP writer closed at its
    /// size limit are left as they are: a recording whose chunks fill within a second is the
    /// same file as without this rule.
    fn before_message(&mut self, t: u64) -> Result<(), foxglove::FoxgloveError> {
        if self.state.rewinds() != self.rewinds {
            self.chunk_since = None;
        }
        if self
            .chunk_since
            .is_some_and(|since| t >= since.saturating_add(CHUNK_NS))
        {
            self.handle.flush()?;
            self.chunk_since = None;
        }
        if self.chunk_since.is_none() {
            self.chunk_since = Some(t);
            self.rewinds = self.state.rewinds();
        }
        Ok(())
    }

    /// After an attachment or a metadata record (written outside the chunks): on to the
    /// operating system, so that a crash keeps the episode's inputs. Adds no bytes.
    fn flushed(&mut self) -> Result<(), foxglove::FoxgloveError> {
        self.chunk_since = None;
        self.handle.flush()
    }
}

/// The live view being fed: each message encoded once and published by topic.
struct LiveSink {
    server: Arc<LiveServer>,
    fields: Vec<String>,
    buf: Vec<u8>,
}

impl LiveSink {
    fn publish<T: Encode>(&mut self, topic: &str, message: &T, t: u64) {
        self.buf.clear();
        if message.encode(&mut self.buf).is_ok() {
            self.server
                .publish(topic, T::get_schema, T::get_message_encoding, &self.buf, t);
        }
    }
}

/// The episode's end of the writer: send messages, then [`Writer::close`].
#[derive(Debug)]
pub struct Writer {
    queue: Option<SyncSender<Vec<Outgoing>>>,
    batch: Vec<Outgoing>,
    thread: Option<JoinHandle<Result<(), String>>>,
    state: Arc<FileState>,
}

impl Writer {
    /// Starts writing an MCAP file into `file` (zstd chunks, one compression thread), feeding
    /// the live view too if there is one; with neither, messages are dropped.
    pub fn start(file: Option<File>, live: Option<Arc<LiveServer>>) -> Result<Self, String> {
        let (sink, state) = match file {
            Some(file) => {
                let (watched, state) = WatchedFile::new(file);
                let options = McapWriteOptions::new()
                    .compression(Some(McapCompression::Zstd))
                    .compression_level(1)
                    // zstd in the writer's own thread: the same episode gives the same bytes.
                    .compression_threads(0);
                let ctx = Context::new();
                let handle = ctx
                    .mcap_writer_with_options(options)
                    .create(BufWriter::new(watched))
                    .map_err(|e| e.to_string())?;
                // Channels are made after the writer exists: a message logged on a context
                // without a writer is dropped.
                let ch = Channels::new(&ctx);
                let sink = FileSink {
                    ctx,
                    handle,
                    ch,
                    state: state.clone(),
                    chunk_since: None,
                    rewinds: 0,
                };
                (Some(sink), state)
            }
            None => (None, Arc::new(FileState::default())),
        };
        let live = live.map(|server| LiveSink {
            server,
            fields: Vec::new(),
            buf: Vec::new(),
        });
        let (queue, inbox) = sync_channel(QUEUE);
        let thread_state = state.clone();
        let thread = std::thread::Builder::new()
            .name("mcap-writer".to_string())
            .spawn(move || write_all(sink, live, inbox, thread_state))
            .map_err(|e| format!("cannot start the writer thread: {e}"))?;
        Ok(Self {
            queue: Some(queue),
            batch: Vec::with_capacity(BATCH),
            thread: Some(thread),
            state,
        })
    }

    /// Queues a message (ignored once the writer has stopped).
    pub fn send(&mut self, message: Outgoing) {
        self.batch.push(message);
        if self.batch.len() >= BATCH {
            self.hand_over();
        }
    }

    /// Sends what is batched to the writer thread now (before the episode waits, live).
    pub fn flush(&mut self) {
        if !self.batch.is_empty() {
            self.hand_over();
        }
    }

    /// Sends the batch to the writer thread.
    fn hand_over(&mut self) {
        let batch = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH));
        if let Some(queue) = &self.queue {
            // A writer that stopped has its error in the file state.
            let _ = queue.send(batch);
        }
    }

    /// The first write error so far.
    pub fn error(&self) -> Option<String> {
        self.state.error()
    }

    /// Writes what is queued, finishes the file and returns its size, or the first error.
    pub fn close(&mut self) -> Result<u64, String> {
        self.hand_over();
        self.queue = None;
        let result = match self.thread.take() {
            Some(thread) => thread
                .join()
                .unwrap_or_else(|_| Err("the writer thread panicked".to_string())),
            None => Err("the recording was already closed".to_string()),
        };
        match (self.state.error(), result) {
            (Some(error), _) | (None, Err(error)) => Err(error),
            (None, Ok(())) => Ok(self.state.bytes()),
        }
    }
}

impl Drop for Writer {
    /// A writer dropped on an error path still finishes its file.
    fn drop(&mut self) {
        if self.thread.is_some() {
            let _ = self.close();
        }
    }
}

/// Logs one message to the file's channel and to the live view.
fn emit<T: Encode>(
    file: Option<&Channel<T>>,
    live: Option<&mut LiveSink>,
    topic: &str,
    message: &T,
    t: u64,
) -> Result<(), String> {
    if let Some(channel) = file {
        channel.log_with_time(message, t);
    }
    if let Some(live) = live {
        live.publish(topic, message, t);
    }
    Ok(())
}

/// The writer thread: logs everything it is sent, then closes the file.
fn write_all(
    mut file: Option<FileSink>,
    mut live: Option<LiveSink>,
    inbox: Receiver<Vec<Outgoing>>,
    state: Arc<FileState>,
) -> Result<(), String> {
    let mut first_error: Option<String> = None;
    for message in inbox.into_iter().flatten() {
        if first_error.is_some() || state.failed() {
            // Keep draining so the episode never waits on a writer that gave up.
            continue;
        }
        if let (Some(f), Some(t)) = (file.as_mut(), message.log_time()) {
            if let Err(e) = f.before_message(t) {
                first_error = Some(e.to_string());
                continue;
            }
        }
        let ch = file.as_ref().map(|f| &f.ch);
        let live = live.as_mut();
        let result = match message {
            Outgoing::Tf(t, m) => emit(ch.map(|c| &c.tf), live, topics::TF, &m, t),
            Outgoing::Joints(t, m) => {
                emit(ch.map(|c| &c.joints), live, topics::JOINT_STATES, &m, t)
            }
            Outgoing::Objects(t, m) => emit(ch.map(|c| &c.objects), live, topics::OBJECTS, &m, t),
            Outgoing::Table(t, m) => emit(ch.map(|c| &c.table), live, topics::TABLE, &m, t),
            Outgoing::Hand(t, m) => emit(ch.map(|c| &c.hand), live, topics::HAND, &m, t),
            Outgoing::FieldView(t, m) => {
                emit(ch.map(|c| &c.field_view), live, topics::FIELD_VIEW, &m, t)
            }
            Outgoing::OpenFields(ids) => {
                if let Some(f) = file.as_mut() {
                    f.ch.fields = ids
                        .iter()
                        .map(|&id| f.ctx.channel_builder(topics::field_topic(id)).build())
                        .collect();
                }
                if let Some(live) = live {
                    live.fields = ids.iter().map(|&id| topics::field_topic(id)).collect();
                }
                Ok(())
            }
            Outgoing::Field(i, t, m) => {
                if let Some(c) = ch.and_then(|c| c.fields.get(i)) {
                    c.log_with_time(&m, t);
                }
                if let Some(live) = live {
                    if let Some(topic) = live.fields.get(i).cloned() {
                        live.publish(&topic, &m, t);
                    }
                }
                Ok(())
            }
            Outgoing::Perception(t, m) => {
                emit(ch.map(|c| &c.perception), live, topics::PERCEPTION, &m, t)
            }
            Outgoing::Decision(t, m) => {
                emit(ch.map(|c| &c.decision), live, topics::DECISION, &m, t)
            }
            Outgoing::Event(t, m) => emit(ch.map(|c| &c.events), live, topics::EVENTS, &m, t),
            Outgoing::Description(t, m) => emit(
                ch.map(|c| &c.description),
                live,
                topics::ROBOT_DESCRIPTION,
                &m,
                t,
            ),
            Outgoing::Attach(name, media_type, data, log_time) => match file.as_mut() {
                Some(f) => f
                    .handle
                    .attach(&McapAttachment {
                        log_time,
                        create_time: 0,
                        name,
                        media_type,
                        data: Cow::Owned(data),
                    })
                    .and_then(|()| f.flushed())
                    .map_err(|e| e.to_string()),
                None => Ok(()),
            },
            Outgoing::Metadata(name, entries) => match file.as_mut() {
                Some(f) => f
                    .handle
                    .write_metadata(&name, entries)
                    .and_then(|()| f.flushed())
                    .map_err(|e| e.to_string()),
                None => Ok(()),
            },
        };
        if let Err(e) = result {
            first_error = Some(e);
        }
    }
    let Some(file) = file else {
        return first_error.map_or(Ok(()), Err);
    };
    let closed = file.handle.close().map_err(|e| e.to_string());
    // No fsync: it would cost more than the recording; a flushed file is complete.
    let flushed = closed.and_then(|w| w.into_inner().map(drop).map_err(|e| e.error().to_string()));
    match first_error {
        Some(e) => Err(e),
        None => flushed,
    }
}
