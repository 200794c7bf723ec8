//! A recording cut by a crash, read up to its last complete message and rebuilt as a valid MCAP
//! file (with its summary and index).
//!
//! A process killed while recording leaves the MCAP file without its data end, summary and
//! footer, and usually with its last chunk half written: the chunk's header still holds the
//! writer's placeholders (lengths of all ones), since the header is filled in when the chunk is
//! closed. What is before it is whole: the header, the attachments (the episode's inputs, written
//! first), the `episode_start` metadata and every closed chunk with its CRC. The salvage reads
//! the records in file order and:
//!
//! - keeps every complete chunk whose CRC matches (a complete chunk that does not match is
//!   damage, not a cut, and is an error: nothing is guessed);
//! - from the chunk being written, keeps the messages its compressed stream already holds whole
//!   (zstd writes a block at a time, so this is all but the last fraction of a second);
//! - stops there, and writes everything kept into a new file through the `mcap` writer, which
//!   adds the summary, the statistics and the message and chunk indexes, plus a `recovery`
//!   metadata record saying what was recovered.
//!
//! Every length read from the file is checked against the bytes there are (and decompressed
//! sizes against [`record_limit`]) before anything is allocated, so damaged input is an error,
//! never a panic or an unbounded allocation.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::Cursor;

use mcap::read::ChannelAccumulator;
use mcap::records::{self, op, Record};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use mcap::{Attachment, Compression, McapError, Message, WriteOptions, Writer, MAGIC};

use crate::time::seconds;
use crate::topics;

/// An opcode and a record length.
const OPCODE_LEN: usize = 1 + 8;
/// The fixed part of a chunk header: start and end times, uncompressed size and CRC, the
/// compression string's length; then the string and the compressed size (8).
const CHUNK_HEADER_FIXED: usize = 8 + 8 + 8 + 4 + 4;
/// The footer record and the closing magic: the shortest tail of a finished file.
const FOOTER_TAIL: usize = OPCODE_LEN + 8 + 8 + 4 + 8;
/// Decompressed sizes allowed per byte of file (zstd of our messages stays far below).
const MAX_COMPRESSION_RATIO: usize = 64;
/// Bounds of [`record_limit`], bytes.
const MIN_RECORD_LIMIT: usize = 16 << 20;
const MAX_RECORD_LIMIT: usize = 1 << 30;
/// zstd level of a rebuilt file: the recorder's.
const ZSTD_LEVEL: u32 = 1;

/// What went wrong recovering a cut file.
#[derive(Debug, thiserror::Error)]
pub enum SalvageError {
    /// The file does not start as an MCAP file does.
    #[error("it does not start with the MCAP magic bytes: not an MCAP file")]
    NotMcap,
    /// Not even the header record is whole.
    #[error("it ends before its header record is complete ({bytes} bytes): nothing to recover")]
    NoHeader {
        /// The file's size.
        bytes: usize,
    },
    /// A record before the cut does not read: the file is damaged, not just cut.
    #[error("the record at byte {offset} is damaged: {source}")]
    Damaged {
        /// Where the record starts.
        offset: usize,
        /// What the MCAP reader found.
        #[source]
        source: McapError,
    },
    /// A record before the cut is inconsistent: the file is damaged, not just cut.
    #[error("the record at byte {offset} is damaged: {what}")]
    Inconsistent {
        /// Where the record starts.
        offset: usize,
        /// What is wrong.
        what: &'static str,
    },
    /// The recovered records could not be written again.
    #[error("the recovered records cannot be written again: {0}")]
    Rewrite(#[source] McapError),
}

/// What a cut file gave.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Recovery {
    /// Messages recovered.
    pub messages: u64,
    /// Of which from the chunk that was being written when the file was cut.
    pub from_open_chunk: u64,
    /// The log time of the last message recovered, ns.
    pub end_ns: u64,
    /// The cut file's size, bytes.
    pub file_bytes: u64,
    /// Bytes of it up to the end of the last record read whole.
    pub whole_bytes: u64,
}

impl Recovery {
    /// The metadata record a rebuilt file carries.
    fn metadata(&self) -> BTreeMap<String, String> {
        let mut m = BTreeMap::new();
        m.insert("messages".to_string(), self.messages.to_string());
        m.insert(
            "from_open_chunk".to_string(),
            self.from_open_chunk.to_string(),
        );
        m.insert("end_ns".to_string(), self.end_ns.to_string());
        m.insert("file_bytes".to_string(), self.file_bytes.to_string());
        m.insert("whole_bytes".to_string(), self.whole_bytes.to_string());
        m
    }

    /// Read back from a rebuilt file's `recovery` metadata (none if a key is missing).
    pub fn from_metadata(m: &BTreeMap<String, String>) -> Option<Self> {
        let get = |k: &str| m.get(k).and_then(|v| v.parse::<u64>().ok());
        Some(Self {
            messages: get("messages")?,
            from_open_chunk: get("from_open_chunk")?,
            end_ns: get("end_ns")?,
            file_bytes: get("file_bytes")?,
            whole_bytes: get("whole_bytes")?,
        })
    }

    /// The log time of the last message recovered, s.
    pub fn end_s(&self) -> f64 {
        seconds(self.end_ns)
    }
}

/// A cut file's records, rebuilt as a finished MCAP file.
#[derive(Debug)]
pub struct Salvaged {
    /// The rebuilt file.
    pub bytes: Vec<u8>,
    /// What was recovered.
    pub recovery: Recovery,
}

/// Whether `bytes` ends as a finished MCAP file does (a footer and the closing magic).
pub fn is_finished(bytes: &[u8]) -> bool {
    bytes.len() >= MAGIC.len() + FOOTER_TAIL && bytes.starts_with(MAGIC) && bytes.ends_with(MAGIC)
}

/// The largest record or decompressed chunk read from a file of `len` bytes.
pub fn record_limit(len: usize) -> usize {
    len.saturating_mul(MAX_COMPRESSION_RATIO)
        .clamp(MIN_RECORD_LIMIT, MAX_RECORD_LIMIT)
}

/// One record kept, in file order.
enum Kept {
    Message(Message<'static>),
    Attachment(Attachment<'static>),
    Metadata(records::Metadata),
}

/// The records read so far.
struct Walk {
    header: Option<records::Header>,
    kept: Vec<Kept>,
    channels: ChannelAccumulator<'static>,
    messages: u64,
    from_open_chunk: u64,
    end_ns: u64,
    limit: usize,
}

impl Walk {
    /// A record inside a chunk (or outside, for a writer without chunks).
    fn inner(&mut self, opcode: u8, body: &[u8], offset: usize) -> Result<(), SalvageError> {
        let damaged = |source| SalvageError::Damaged { offset, source };
        match opcode {
            op::SCHEMA | op::CHANNEL | op::MESSAGE => {
                match mcap::parse_record(opcode, body).map_err(damaged)? {
                    Record::Schema { header, data } => self
                        .channels
                        .add_schema(header, Cow::Owned(data.into_owned()))
                        .map_err(damaged)?,
                    Record::Channel(channel) => {
                        self.channels.add_channel(channel).map_err(damaged)?
                    }
                    Record::Message { header, data } => {
                        let channel = self.channels.get(header.channel_id).ok_or(
                            SalvageError::Inconsistent {
                                offset,
                                what: "a message on a channel not defined before it",
                            },
                        )?;
                        self.messages += 1;
                        self.end_ns = self.end_ns.max(header.log_time);
                        self.kept.push(Kept::Message(Message {
                            channel,
                            sequence: header.sequence,
                            log_time: header.log_time,
                            publish_time: header.publish_time,
                            data: Cow::Owned(data.into_owned()),
                        }));
                    }
                    _ => {}
                }
                Ok(())
            }
            // Indexes are rebuilt; anything else inside a chunk is not ours to keep.
            _ => Ok(()),
        }
    }

    /// The records of one chunk record (`record`: opcode, length and body); `whole` if the
    /// chunk was closed (its CRC is checked and any error is damage). Returns the records read.
    fn chunk(&mut self, record: &[u8], offset: usize, whole: bool) -> Result<u64, SalvageError> {
        let options = LinearReaderOptions::default()
            .with_skip_start_magic(true)
            .with_skip_end_magic(true)
            .with_emit_chunks(false)
            .with_validate_chunk_crcs(true)
            // A closed chunk is decompressed whole and checked before any of it is used.
            .with_prevalidate_chunk_crcs(whole)
            .with_record_length_limit(self.limit);
        let mut reader = LinearReader::new_with_options(options);
        let mut rest = record;
        let mut read = 0;
        while let Some(event) = reader.next_event() {
            match event {
                Ok(LinearReadEvent::ReadRequest(need)) => {
                    let n = need.min(rest.len());
                    reader.insert(n).copy_from_slice(&rest[..n]);
                    reader.notify_read(n);
                    rest = &rest[n..];
                }
                Ok(LinearReadEvent::Record { data, opcode }) => {
                    let data = data.to_vec();
                    match self.inner(opcode, &data, offset) {
                        Ok(()) => read += 1,
                        Err(e) if whole => return Err(e),
                        // The open chunk ends where its stream stops making sense.
                        Err(_) => return Ok(read),
                    }
                }
                Err(source) if whole => return Err(SalvageError::Damaged { offset, source }),
                // The open chunk's stream ends part way through a record: the cut.
                Err(_) => return Ok(read),
            }
        }
        Ok(read)
    }

    /// The chunk being written when the file was cut: `body` is what there is of it after
    /// its opcode and length. Its header still holds the writer's placeholders, so it is read
    /// as a chunk of the bytes there are, without a CRC, as far as its stream goes.
    fn open_chunk(&mut self, body: &[u8], offset: usize) {
        let Some(fixed) = body.get(..CHUNK_HEADER_FIXED) else {
            return;
        };
        let le_u64 = |b: &[u8]| b.try_into().map(u64::from_le_bytes).unwrap_or(u64::MAX);
        let Ok(name_len) = fixed[28..32].try_into().map(u32::from_le_bytes) else {
            return;
        };
        let name_end = CHUNK_HEADER_FIXED.saturating_add(name_len as usize);
        let Some(name) = body.get(CHUNK_HEADER_FIXED..name_end) else {
            return;
        };
        let Some(data) = body.get(name_end.saturating_add(8)..) else {
            return;
        };
        let start_time = le_u64(&fixed[0..8]);
        let end_time = le_u64(&fixed[8..16]);
        let header_len = CHUNK_HEADER_FIXED + name.len() + 8;
        let mut record = Vec::with_capacity(OPCODE_LEN + header_len + data.len());
        record.push(op::CHUNK);
        record.extend_from_slice(&((header_len + data.len()) as u64).to_le_bytes());
        record.extend_from_slice(&start_time.to_le_bytes());
        record.extend_from_slice(&end_time.to_le_bytes());
        // Room for whatever the stream holds; CRC 0: none to check.
        record.extend_from_slice(&(self.limit as u64).to_le_bytes());
        record.extend_from_slice(&0u32.to_le_bytes());
        record.extend_from_slice(&name_len.to_le_bytes());
        record.extend_from_slice(name);
        record.extend_from_slice(&(data.len() as u64).to_le_bytes());
        record.extend_from_slice(data);
        let before = self.messages;
        // Records are kept one by one: an error only ends the open chunk.
        let _ = self.chunk(&record, offset, false);
        self.from_open_chunk = self.messages - before;
    }
}

/// Reads little-endian fields from a record body, every length checked.
struct Fields<'a> {
    body: &'a [u8],
    at: usize,
}

impl<'a> Fields<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let end = self.at.checked_add(n)?;
        let slice = self.body.get(self.at..end)?;
        self.at = end;
        Some(slice)
    }

    fn u32(&mut self) -> Option<u32> {
        self.take(4)?.try_into().ok().map(u32::from_le_bytes)
    }

    fn u64(&mut self) -> Option<u64> {
        self.take(8)?.try_into().ok().map(u64::from_le_bytes)
    }

    fn text(&mut self) -> Option<String> {
        let n = self.u32()?;
        let bytes = self.take(usize::try_from(n).ok()?)?;
        String::from_utf8(bytes.to_vec()).ok()
    }
}

/// An attachment record's body, read with every length checked (the `mcap` crate's parser
/// slices before it checks), and its CRC verified.
fn attachment(body: &[u8], offset: usize) -> Result<Attachment<'static>, SalvageError> {
    let mut f = Fields { body, at: 0 };
    let read = (|| {
        let log_time = f.u64()?;
        let create_time = f.u64()?;
        let name = f.text()?;
        let media_type = f.text()?;
        let len = usize::try_from(f.u64()?).ok()?;
        let data = f.take(len)?.to_vec();
        let covered = f.at;
        let crc = f.u32()?;
        Some((log_time, create_time, name, media_type, data, covered, crc))
    })();
    let Some((log_time, create_time, name, media_type, data, covered, crc)) = read else {
        return Err(SalvageError::Inconsistent {
            offset,
            what: "an attachment shorter than its lengths say",
        });
    };
    let calculated = crc32fast::hash(&body[..covered]);
    if crc != 0 && calculated != crc {
        return Err(SalvageError::Damaged {
            offset,
            source: McapError::BadAttachmentCrc {
                saved: crc,
                calculated,
            },
        });
    }
    Ok(Attachment {
        log_time,
        create_time,
        name,
        media_type,
        data: Cow::Owned(data),
    })
}

/// Reads a cut file up to its last complete message and rebuilds it as a finished MCAP file.
pub fn salvage(bytes: &[u8]) -> Result<Salvaged, SalvageError> {
    if !bytes.starts_with(MAGIC) {
        return Err(SalvageError::NotMcap);
    }
    let mut walk = Walk {
        header: None,
        kept: Vec::new(),
        channels: ChannelAccumulator::default(),
        messages: 0,
        from_open_chunk: 0,
        end_ns: 0,
        limit: record_limit(bytes.len()),
    };
    let mut at = MAGIC.len();
    // Ends where the file is cut between records, or in a record's opcode and length.
    while let Some(head) = bytes.get(at..at + OPCODE_LEN) {
        let opcode = head[0];
        let len = u64::from_le_bytes(head[1..].try_into().unwrap_or([0xff; 8]));
        let end = usize::try_from(len)
            .ok()
            .and_then(|len| (at + OPCODE_LEN).checked_add(len))
            .filter(|&end| end <= bytes.len());
        let Some(end) = end else {
            // The record goes past the end of the file: the cut.
            if opcode == op::CHUNK && walk.header.is_some() {
                walk.open_chunk(&bytes[at + OPCODE_LEN..], at);
            }
            break;
        };
        let body = &bytes[at + OPCODE_LEN..end];
        let damaged = |source| SalvageError::Damaged { offset: at, source };
        if walk.header.is_none() {
            if opcode != op::HEADER {
                return Err(SalvageError::Inconsistent {
                    offset: at,
                    what: "the first record is not the header",
                });
            }
            match mcap::parse_record(opcode, body).map_err(damaged)? {
                Record::Header(h) => walk.header = Some(h),
                _ => unreachable!("parse_record gives the record of its opcode"),
            }
            at = end;
            continue;
        }
        match opcode {
            op::HEADER => {
                return Err(SalvageError::Inconsistent {
                    offset: at,
                    what: "a second header",
                })
            }
            op::CHUNK => {
                walk.chunk(&bytes[at..end], at, true)?;
            }
            op::SCHEMA | op::CHANNEL | op::MESSAGE => walk.inner(opcode, body, at)?,
            op::ATTACHMENT => {
                let a = attachment(body, at)?;
                walk.kept.push(Kept::Attachment(a));
            }
            op::METADATA => match mcap::parse_record(opcode, body).map_err(damaged)? {
                Record::Metadata(m) => walk.kept.push(Kept::Metadata(m)),
                _ => unreachable!("parse_record gives the record of its opcode"),
            },
            // The data section is whole: the file was cut in its summary.
            op::DATA_END | op::FOOTER => {
                at = end;
                break;
            }
            // Message indexes and the summary's records are rebuilt; private records skipped.
            _ => {}
        }
        at = end;
    }
    let Some(header) = walk.header.take() else {
        return Err(SalvageError::NoHeader { bytes: bytes.len() });
    };
    let recovery = Recovery {
        messages: walk.messages,
        from_open_chunk: walk.from_open_chunk,
        end_ns: walk.end_ns,
        file_bytes: bytes.len() as u64,
        whole_bytes: at.min(bytes.len()) as u64,
    };
    let rebuilt = rewrite(&header, walk.kept, &recovery).map_err(SalvageError::Rewrite)?;
    Ok(Salvaged {
        bytes: rebuilt,
        recovery,
    })
}

/// Writes the records kept into a new file, in their order, with the `recovery` record last.
fn rewrite(
    header: &records::Header,
    kept: Vec<Kept>,
    recovery: &Recovery,
) -> Result<Vec<u8>, McapError> {
    let options = WriteOptions::new()
        .profile(header.profile.clone())
        .library(header.library.clone())
        .compression(Some(Compression::Zstd))
        .compression_level(ZSTD_LEVEL)
        // In this thread: the same cut file gives the same rebuilt bytes.
        .compression_threads(0);
    let mut writer = Writer::with_options(Cursor::new(Vec::new()), options)?;
    for record in kept {
        match record {
            Kept::Message(m) => writer.write(&m)?,
            Kept::Attachment(a) => writer.attach(&a)?,
            Kept::Metadata(m) => {
                // A cut file has no earlier `recovery` record to keep; a rebuilt one has, and
                // it is replaced by the new one.
                if m.name != topics::METADATA_RECOVERY {
                    writer.write_metadata(&m)?;
                }
            }
        }
    }
    writer.write_metadata(&records::Metadata {
        name: topics::METADATA_RECOVERY.to_string(),
        metadata: recovery.metadata(),
    })?;
    writer.finish()?;
    Ok(writer.into_inner().into_inner())
}
