//! A recording read back with the `mcap` crate: its summary, every message (counted per topic,
//! checked against the summary's statistics), the decisions and events decoded, the
//! attachments and the metadata. A file cut by a crash (no summary, a half-written last chunk)
//! is read up to its last complete message ([`crate::salvage`]) and says so
//! ([`Recording::completeness`]); a damaged file is an error naming the file.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use foxglove::messages::Log;
use mcap::read::{MessageStream, Summary};
use prost::Message;
use serde_json::Value;

use crate::error::ReadError;
use crate::inputs::EpisodeInputs;
use crate::messages::{Decision, FieldState};
use crate::salvage::{self, Recovery};
use crate::topics::{self, attachments};

/// One topic of a recording.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TopicInfo {
    /// Its schema name (`foxglove.FrameTransforms`, ...).
    pub schema: String,
    /// Messages read.
    pub messages: u64,
    /// Their encoded size, bytes (before compression).
    pub bytes: u64,
}

/// One `/events` line.
#[derive(Debug, Clone, PartialEq)]
pub struct EventLine {
    /// Log time, s.
    pub t: f64,
    /// Level: debug, info, warning, error.
    pub level: String,
    /// Who said it: scene, controller, oracle, episode.
    pub source: String,
    /// What happened (with the time it happened).
    pub text: String,
    /// When it happened, s: the time the text begins with ("3.658 s: ..."), else the log
    /// time (the oracle's verdicts are logged at the end but name when the response was).
    pub at: f64,
}

/// The time a line begins with ("3.658 s: robot grasped ..."), if it begins with one.
fn leading_time(text: &str) -> Option<f64> {
    let (number, _) = text.split_once(" s: ")?;
    number.parse::<f64>().ok().filter(|t| t.is_finite())
}

/// Whether a recording is the whole episode.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Completeness {
    /// A finished file.
    Finished,
    /// A file cut by a crash, read up to its last complete message.
    Cut(Recovery),
    /// A finished file rebuilt from a cut one (`neatfield repair`): the episode up to the cut.
    Rebuilt(Recovery),
}

/// What a file's summary indexes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IndexInfo {
    /// Chunks the summary indexes.
    pub chunks: usize,
    /// Message index entries of all chunks.
    pub indexed_messages: u64,
    /// Messages the statistics count.
    pub counted_messages: u64,
    /// Attachments and metadata records indexed.
    pub attachments: usize,
    /// Metadata records indexed.
    pub metadata: usize,
    /// The longest span of log times of one chunk, ns.
    pub longest_chunk_ns: u64,
}

/// A recording as read back.
#[derive(Debug, Clone)]
pub struct Recording {
    /// The file.
    pub path: PathBuf,
    /// The writer's library string (from the header).
    pub library: String,
    /// Every topic, by name, with the messages counted in the file.
    pub topics: BTreeMap<String, TopicInfo>,
    /// The messages per topic the summary's statistics announce.
    pub summary_counts: BTreeMap<String, u64>,
    /// First and last log time, ns.
    pub log_time_range: (u64, u64),
    /// Whether every message's log time is at least the previous one's (in file order).
    pub log_times_in_order: bool,
    /// Whether every message with a `timestamp` has it equal to its log time (checked on the
    /// decoded `/decision`, `/events` and field messages).
    pub timestamps_match: bool,
    /// Attachments by name.
    pub attachments: BTreeMap<String, Vec<u8>>,
    /// Metadata records by name.
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// `/decision`, every control cycle, with its log time (ns).
    pub decisions: Vec<(u64, Decision)>,
    /// `/events`, in order.
    pub events: Vec<EventLine>,
    /// Whether it is the whole episode.
    pub completeness: Completeness,
    /// The file's size, bytes.
    file_size: u64,
    bytes: Bytes,
}

/// The file's bytes (kept to decode topics later), shown by size only.
#[derive(Clone)]
struct Bytes(Vec<u8>);

impl std::fmt::Debug for Bytes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} bytes", self.0.len())
    }
}

fn level_name(level: i32) -> &'static str {
    match level {
        1 => "debug",
        2 => "info",
        3 => "warning",
        4 => "error",
        5 => "fatal",
        _ => "unknown",
    }
}

/// Checks the data section's CRC (kept in the data end record before the summary): damage
/// anywhere among the records, message indexes included, is found.
fn check_data_crc(bytes: &[u8]) -> Result<(), String> {
    const DATA_END_OP: u8 = 0x0f;
    const DATA_END_LEN: usize = 1 + 8 + 4;
    let footer = mcap::read::footer(bytes).map_err(|e| e.to_string())?;
    let end = usize::try_from(footer.summary_start).map_err(|e| e.to_string())?;
    if end == 0 {
        return Ok(()); // no summary: the records end at the footer; nothing to check here
    }
    let start = end
        .checked_sub(DATA_END_LEN)
        .ok_or("the summary starts before the data ends")?;
    let record = bytes
        .get(start..end)
        .ok_or("the summary start is past the end of the file")?;
    if record[0] != DATA_END_OP {
        return Err("no data end record before the summary".to_string());
    }
    let saved = u32::from_le_bytes([record[9], record[10], record[11], record[12]]);
    let computed = crc32fast::hash(&bytes[..start]);
    if saved != 0 && saved != computed {
        return Err(format!(
            "data section CRC mismatch (saved {saved:08x}, computed {computed:08x})"
        ));
    }
    Ok(())
}

/// Checks the summary section's CRC (kept in the footer): damage to the schemas, channels,
/// statistics or indexes of the summary is found before any of it is used. `corrupt` makes
/// the error naming the file.
fn check_summary_crc(bytes: &[u8], corrupt: impl Fn(String) -> ReadError) -> Result<(), ReadError> {
    /// The footer's CRC field and the closing magic.
    const CRC_AND_MAGIC: usize = 4 + 8;
    let footer = mcap::read::footer(bytes).map_err(|e| corrupt(e.to_string()))?;
    if footer.summary_crc == 0 {
        return Ok(()); // the writer did not compute one
    }
    let covered = usize::try_from(footer.summary_start)
        .ok()
        .zip(bytes.len().checked_sub(CRC_AND_MAGIC))
        .and_then(|(start, end)| bytes.get(start..end))
        .ok_or_else(|| corrupt("the summary start is past the end of the file".to_string()))?;
    let computed = crc32fast::hash(covered);
    if computed != footer.summary_crc {
        return Err(corrupt(format!(
            "summary section CRC mismatch (saved {:08x}, computed {computed:08x})",
            footer.summary_crc
        )));
    }
    Ok(())
}

/// Every message in file order, chunk CRCs checked (a damaged chunk is an error).
fn checked_stream(bytes: &[u8]) -> mcap::McapResult<MessageStream<'_>> {
    MessageStream::new_with_options(bytes, mcap::read::Options::ValidateChunkCrcs.into())
}

fn stamp_ns(t: &Option<foxglove::messages::Timestamp>) -> Option<u64> {
    t.map(|t| t.total_nanos())
}

impl Recording {
    /// Reads and checks the whole file.
    pub fn open(path: &Path) -> Result<Self, ReadError> {
        let bytes = std::fs::read(path).map_err(|reason| ReadError::Open {
            path: path.to_path_buf(),
            reason,
        })?;
        Self::from_bytes(bytes, path)
    }

    /// Reads and checks a recording held in memory; `path` names it in errors. A file cut by a
    /// crash is read up to its last complete message (rebuilt in memory as a finished file).
    pub fn from_bytes(bytes: Vec<u8>, path: &Path) -> Result<Self, ReadError> {
        if bytes.starts_with(mcap::MAGIC) && !salvage::is_finished(&bytes) {
            let file_size = bytes.len() as u64;
            let salvaged = salvage::salvage(&bytes).map_err(|source| ReadError::Cut {
                path: path.to_path_buf(),
                source,
            })?;
            let mut recording = Self::finished(salvaged.bytes, path)?;
            recording.completeness = Completeness::Cut(salvaged.recovery);
            recording.file_size = file_size;
            return Ok(recording);
        }
        Self::finished(bytes, path)
    }

    /// Reads and checks a finished file.
    fn finished(bytes: Vec<u8>, path: &Path) -> Result<Self, ReadError> {
        let corrupt = |message: String| ReadError::Corrupt {
            path: path.to_path_buf(),
            message,
        };
        let content = |message: String| ReadError::Content {
            path: path.to_path_buf(),
            message,
        };
        // Both CRCs first: nothing damaged is parsed.
        check_summary_crc(&bytes, corrupt)?;
        let summary = Summary::read(&bytes)
            .map_err(|e| corrupt(e.to_string()))?
            .ok_or_else(|| {
                corrupt("no summary section: the recording was not finished".to_string())
            })?;
        check_data_crc(&bytes).map_err(corrupt)?;
        let library = match mcap::read::LinearReader::new(&bytes)
            .map_err(|e| corrupt(e.to_string()))?
            .next()
        {
            Some(Ok(mcap::records::Record::Header(h))) => h.library,
            _ => return Err(corrupt("no header record".to_string())),
        };
        let mut topics: BTreeMap<String, TopicInfo> = BTreeMap::new();
        let mut decisions = Vec::new();
        let mut events = Vec::new();
        let (mut first, mut last, mut in_order, mut stamps_ok) = (None, 0u64, true, true);
        let stream = checked_stream(&bytes).map_err(|e| corrupt(e.to_string()))?;
        for message in stream {
            let message = message.map_err(|e| corrupt(e.to_string()))?;
            let topic = &message.channel.topic;
            let schema = message
                .channel
                .schema
                .as_ref()
                .map(|s| s.name.clone())
                .unwrap_or_default();
            let entry = topics.entry(topic.clone()).or_insert(TopicInfo {
                schema,
                messages: 0,
                bytes: 0,
            });
            entry.messages += 1;
            entry.bytes += message.data.len() as u64;
            let t = message.log_time;
            in_order &= t >= last;
            last = last.max(t);
            first.get_or_insert(t);
            let decode_error =
                |e: prost::DecodeError| content(format!("a {topic} message does not decode: {e}"));
            match topic.as_str() {
                topics::DECISION => {
                    let d = Decision::decode(&message.data[..]).map_err(decode_error)?;
                    stamps_ok &= stamp_ns(&d.timestamp) == Some(t);
                    decisions.push((t, d));
                }
                topics::EVENTS => {
                    let log = Log::decode(&message.data[..]).map_err(decode_error)?;
                    stamps_ok &= stamp_ns(&log.timestamp) == Some(t);
                    let logged = crate::time::seconds(t);
                    events.push(EventLine {
                        t: logged,
                        level: level_name(log.level).to_string(),
                        source: log.name,
                        at: leading_time(&log.message).unwrap_or(logged),
                        text: log.message,
                    });
                }
                _ => {}
            }
        }
        let mut summary_counts = BTreeMap::new();
        if let Some(stats) = &summary.stats {
            for (id, count) in &stats.channel_message_counts {
                if let Some(channel) = summary.channels.get(id) {
                    *summary_counts.entry(channel.topic.clone()).or_insert(0) += *count;
                }
            }
        }
        let counted: BTreeMap<String, u64> = topics
            .iter()
            .map(|(k, v)| (k.clone(), v.messages))
            .collect();
        if counted != summary_counts {
            return Err(corrupt(
                "the messages in the file do not match the summary's statistics".to_string(),
            ));
        }
        let mut files = BTreeMap::new();
        for index in &summary.attachment_indexes {
            let a = mcap::read::attachment(&bytes, index)
                .map_err(|e| corrupt(format!("attachment {}: {e}", index.name)))?;
            files.insert(a.name.clone(), a.data.into_owned());
        }
        let mut metadata = BTreeMap::new();
        for index in &summary.metadata_indexes {
            let m = mcap::read::metadata(&bytes, index)
                .map_err(|e| corrupt(format!("metadata {}: {e}", index.name)))?;
            metadata.insert(m.name, m.metadata);
        }
        let completeness = metadata
            .get(topics::METADATA_RECOVERY)
            .and_then(Recovery::from_metadata)
            .map_or(Completeness::Finished, Completeness::Rebuilt);
        Ok(Self {
            path: path.to_path_buf(),
            library,
            topics,
            summary_counts,
            log_time_range: (first.unwrap_or(0), last),
            log_times_in_order: in_order,
            timestamps_match: stamps_ok,
            attachments: files,
            metadata,
            decisions,
            events,
            completeness,
            file_size: bytes.len() as u64,
            bytes: Bytes(bytes),
        })
    }

    fn content(&self, message: String) -> ReadError {
        ReadError::Content {
            path: self.path.clone(),
            message,
        }
    }

    /// An attachment as text.
    pub fn attachment_text(&self, name: &str) -> Result<&str, ReadError> {
        let data = self
            .attachments
            .get(name)
            .ok_or_else(|| self.content(format!("no attachment {name}")))?;
        std::str::from_utf8(data)
            .map_err(|_| self.content(format!("attachment {name} is not UTF-8 text")))
    }

    /// The `episode_start` metadata (recordings from before it have none).
    pub fn start_metadata(&self) -> Option<&BTreeMap<String, String>> {
        self.metadata.get(topics::METADATA_START)
    }

    /// The `episode` metadata.
    pub fn episode_metadata(&self) -> Result<&BTreeMap<String, String>, ReadError> {
        self.metadata
            .get(topics::METADATA_EPISODE)
            .ok_or_else(|| self.content(format!("no `{}` metadata", topics::METADATA_EPISODE)))
    }

    /// The episode's inputs, from the attachments (the scenario's name from the metadata).
    pub fn inputs(&self) -> Result<EpisodeInputs, ReadError> {
        let name = self
            .episode_metadata()
            .ok()
            .or(self.start_metadata())
            .and_then(|m| m.get("scenario").cloned())
            .unwrap_or_else(|| "recorded".to_string());
        EpisodeInputs::from_attachments(
            self.attachment_text(attachments::GENOME)?,
            self.attachment_text(attachments::SCENARIO)?,
            self.attachment_text(attachments::SETTINGS)?,
            &name,
            &self.path.display().to_string(),
        )
        .map_err(|e| self.content(e))
    }

    /// The recorded outcome (`outcome.json`), if the episode ended without an error.
    pub fn outcome(&self) -> Result<Value, ReadError> {
        let text = self.attachment_text(attachments::OUTCOME)?;
        serde_json::from_str(text).map_err(|e| self.content(format!("outcome.json: {e}")))
    }

    /// Every message of field `name` (`nf4`), with its log time (ns).
    pub fn field_states(&self, name: &str) -> Result<Vec<(u64, FieldState)>, ReadError> {
        self.decode_topic(&format!("{}{name}", topics::FIELDS_PREFIX))
    }

    /// Decodes every message of `topic` as `T`, with its log time (ns).
    pub fn decode_topic<T: Message + Default>(
        &self,
        topic: &str,
    ) -> Result<Vec<(u64, T)>, ReadError> {
        let stream = checked_stream(&self.bytes.0).map_err(|e| self.content(e.to_string()))?;
        let mut out = Vec::new();
        for message in stream {
            let message = message.map_err(|e| self.content(e.to_string()))?;
            if message.channel.topic == topic {
                let value = T::decode(&message.data[..])
                    .map_err(|e| self.content(format!("a {topic} message does not decode: {e}")))?;
                out.push((message.log_time, value));
            }
        }
        Ok(out)
    }

    /// The recording as a finished MCAP file: the file's bytes, or for a cut file the file
    /// rebuilt from what it holds (what `neatfield repair` writes).
    pub fn bytes(&self) -> &[u8] {
        &self.bytes.0
    }

    /// The size of the file, bytes.
    pub fn size(&self) -> u64 {
        self.file_size
    }

    /// What was recovered, if the file was cut (now or before it was rebuilt).
    pub fn recovery(&self) -> Option<&Recovery> {
        match &self.completeness {
            Completeness::Finished => None,
            Completeness::Cut(r) | Completeness::Rebuilt(r) => Some(r),
        }
    }

    /// What the summary of [`Recording::bytes`] indexes: its chunks and their message indexes.
    pub fn index(&self) -> Result<IndexInfo, ReadError> {
        let corrupt = |e: mcap::McapError| ReadError::Corrupt {
            path: self.path.clone(),
            message: e.to_string(),
        };
        let bytes = self.bytes();
        let summary = Summary::read(bytes)
            .map_err(corrupt)?
            .ok_or_else(|| self.content("no summary section".to_string()))?;
        let mut indexed = 0u64;
        let mut longest = 0u64;
        for chunk in &summary.chunk_indexes {
            let indexes = summary
                .read_message_indexes(bytes, chunk)
                .map_err(corrupt)?;
            indexed += indexes.values().map(|v| v.len() as u64).sum::<u64>();
            longest = longest.max(
                chunk
                    .message_end_time
                    .saturating_sub(chunk.message_start_time),
            );
        }
        Ok(IndexInfo {
            chunks: summary.chunk_indexes.len(),
            indexed_messages: indexed,
            counted_messages: summary.stats.as_ref().map_or(0, |s| s.message_count),
            attachments: summary.attachment_indexes.len(),
            metadata: summary.metadata_indexes.len(),
            longest_chunk_ns: longest,
        })
    }
}
