//! The messages, as JSON: a job (one unit of the evaluator seam: a batch of abstract
//! evaluations, or one closed-loop episode), its result, and a worker's heartbeat. Floats are
//! written with enough digits to read back bit for bit (serde_json's `float_roundtrip`).
//! Jobs and results travel zstd-compressed: an episode's outcome holds the oracle's record of
//! every control cycle, over a megabyte of JSON (a NATS server's default payload limit), and
//! compresses about twentyfold. Plain JSON is read too.

use std::fmt;

use controller::{ArchitectureSpec, DnfSettings};
use evolution::neat::population::Fitness;
use evolution::Genome;
use human_model::Script;
use scenarios::{Layout, Protocol, Scenario};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use sim::closed_loop::EpisodeOutcome;
use sim::fitness::EmbodiedSettings;

/// Which build made a job or a result: rapier is reproducible only for the same binary.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BuildDigest {
    /// The crate version.
    pub version: String,
    /// The git commit it was built from (`unknown` outside a checkout).
    pub commit: String,
    /// The target triple.
    pub target: String,
}

impl BuildDigest {
    /// This binary's build.
    pub fn current() -> Self {
        Self {
            version: env!("CARGO_PKG_VERSION").to_string(),
            commit: env!("NEATFIELD_GIT_COMMIT").to_string(),
            target: env!("NEATFIELD_TARGET").to_string(),
        }
    }
}

impl fmt::Display for BuildDigest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {} {}", self.version, self.commit, self.target)
    }
}

/// A job's identity: the run, the generation, the coordinator's attempt (new each time it
/// starts, so that jobs and results of a dead coordinator cannot mix into the new one's) and
/// the job's index within the attempt.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JobId {
    /// The run (a token: letters and digits).
    pub run: String,
    /// The generation (0 for commands without generations).
    pub generation: u64,
    /// The coordinator's attempt.
    pub attempt: String,
    /// The job's index within the attempt.
    pub index: u64,
}

impl fmt::Display for JobId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}.g{}.{}.j{}",
            self.run, self.generation, self.attempt, self.index
        )
    }
}

/// A scenario on the wire.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WireScenario {
    /// Its name.
    pub name: String,
    /// The frames.
    pub layout: Layout,
    /// What the human does.
    pub script: Script,
}

impl From<&Scenario> for WireScenario {
    fn from(s: &Scenario) -> Self {
        Self {
            name: s.name.clone(),
            layout: s.layout.clone(),
            script: s.script.clone(),
        }
    }
}

impl From<WireScenario> for Scenario {
    fn from(s: WireScenario) -> Self {
        Scenario {
            name: s.name,
            layout: s.layout,
            script: s.script,
        }
    }
}

/// What a job computes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Payload {
    /// Abstract evaluations of genomes (the seven-objective protocol), each with its seed.
    Abstract {
        /// The protocol.
        protocol: Protocol,
        /// The field settings.
        dnf: DnfSettings,
        /// The genomes.
        genomes: Vec<Genome>,
        /// One seed per genome.
        seeds: Vec<u64>,
        /// Where an evaluation stops (a staged pre-filter; None: evaluated whole).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        floor: Option<f64>,
    },
    /// One closed-loop episode.
    Episode {
        /// The task, unless it is the default (packing), so packing's jobs read as before.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        task: Option<String>,
        /// The controller's architecture.
        spec: ArchitectureSpec,
        /// The field settings.
        dnf: DnfSettings,
        /// The layout and the human's script.
        scenario: WireScenario,
        /// Scene, control loop, oracle and weights.
        settings: Box<EmbodiedSettings>,
        /// The episode's seed.
        seed: u64,
    },
}

impl Payload {
    /// A digest of the settings the payload is computed with, as this build writes them: a
    /// worker that reads them back differently (another version of a settings type) refuses
    /// the job.
    pub fn settings_digest(&self) -> String {
        let text = match self {
            Payload::Abstract { protocol, dnf, .. } => serde_json::to_vec(&(protocol, dnf)),
            Payload::Episode {
                dnf,
                settings,
                task: None,
                ..
            } => serde_json::to_vec(&(dnf, settings)),
            Payload::Episode {
                dnf,
                settings,
                task: Some(task),
                ..
            } => serde_json::to_vec(&(dnf, settings, task)),
        };
        // Serialising plain data does not fail; an empty digest would never match.
        digest(&text.unwrap_or_default())
    }

    /// How many evaluations or episodes the job holds.
    pub fn size(&self) -> usize {
        match self {
            Payload::Abstract { genomes, .. } => genomes.len(),
            Payload::Episode { .. } => 1,
        }
    }
}

/// A job as published on the jobs subject.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Job {
    /// Its identity.
    pub id: JobId,
    /// The coordinator's build.
    pub build: BuildDigest,
    /// [`Payload::settings_digest`] as the coordinator computed it.
    pub settings_digest: String,
    /// What to compute.
    pub payload: Payload,
}

/// What a worker sends back for a job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Outcome {
    /// The fitness of each genome of an abstract job, in order.
    Fitness(Vec<Fitness>),
    /// An episode's outcome (the coordinator judges it, as a local run does).
    Episode(Box<EpisodeOutcome>),
    /// The evaluation could not run (what the local run's error would say).
    Failed(String),
    /// The worker did not run the job (another build, settings it reads differently); the job
    /// goes back to the queue for another worker.
    Refused(String),
}

/// A result as published on the results subject.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JobResult {
    /// The job.
    pub id: JobId,
    /// The worker's name.
    pub worker: String,
    /// The worker's build.
    pub build: BuildDigest,
    /// The outcome.
    pub outcome: Outcome,
}

/// A worker's heartbeat, every few seconds on the heartbeat subject.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Heartbeat {
    /// The worker's name.
    pub worker: String,
    /// Its build.
    pub build: BuildDigest,
    /// Its threads.
    pub threads: usize,
    /// Jobs running now.
    pub running: usize,
    /// Jobs done since it started.
    pub done: u64,
}

/// FNV-1a, 64 bits, as 16 hex digits: a digest to tell settings or runs apart (not a
/// security measure).
pub fn digest(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The first bytes of a zstd frame.
const ZSTD_MAGIC: [u8; 4] = [0x28, 0xb5, 0x2f, 0xfd];

/// zstd's level for messages: fast, and most of the gain.
const ZSTD_LEVEL: i32 = 3;

/// The most a message may weigh as received, before it is decompressed: compressed, the
/// largest real result (an episode that runs to its 60 s limit, about 1.2 MB of JSON) is some
/// 64 kB, so this only turns away junk. It is also the streams' `max_message_size`, so the server refuses to
/// store anything larger, and the size nats-server warns about as a `max_payload`.
pub const MAX_MESSAGE_BYTES: usize = 8 << 20;

/// The most a message may expand to: about fifty times the largest real job or result (an
/// episode that runs to its 60 s limit, about 1.2 MB of JSON), it keeps a zstd bomb from
/// exhausting memory.
/// A sender refuses to send more.
pub const MAX_DECODED_BYTES: usize = 64 << 20;

/// The largest zstd window (as a power of two) read from a frame that does not declare its
/// size: the window is allocated up front, and a hostile frame may ask for 2 GiB. This
/// build's frames declare their size and never come this way.
const WINDOW_LOG_MAX: u32 = 23;

/// The first piece of output a streamed frame gets.
const READ_CHUNK: usize = 64 << 10;

/// Why a message could not be written or read. Every variant names what was wrong, for the
/// line a receiver prints before it drops the message.
#[derive(Debug, thiserror::Error)]
pub enum WireError {
    /// The message is larger than any real one could be.
    #[error("{bytes} bytes, over the {limit}-byte limit of a message")]
    TooLarge {
        /// Its size.
        bytes: usize,
        /// [`MAX_MESSAGE_BYTES`].
        limit: usize,
    },
    /// A value to send whose JSON is more than a receiver would read.
    #[error("{bytes} bytes of JSON, over the {limit}-byte limit of a decoded message")]
    JsonTooLarge {
        /// Its JSON's size.
        bytes: usize,
        /// [`MAX_DECODED_BYTES`].
        limit: usize,
    },
    /// Its zstd frames declare more than a message may expand to (refused unread).
    #[error(
        "a zstd frame declaring {declared} bytes, over the {limit}-byte limit of a decoded message"
    )]
    DeclaresTooMuch {
        /// What the frames declare.
        declared: u64,
        /// [`MAX_DECODED_BYTES`].
        limit: usize,
    },
    /// Its zstd frames expand past what a message may expand to (decompression stopped there).
    #[error("a zstd frame expanding past the {limit}-byte limit of a decoded message")]
    ExpandsTooMuch {
        /// [`MAX_DECODED_BYTES`].
        limit: usize,
    },
    /// It starts as zstd but does not decompress.
    #[error("not a readable zstd frame: {0}")]
    Zstd(#[source] std::io::Error),
    /// It is not the JSON of what was expected.
    #[error("not the expected JSON: {0}")]
    Json(#[source] serde_json::Error),
    /// A value to send could not be written as JSON or compressed.
    #[error("cannot encode: {0}")]
    Encode(#[source] std::io::Error),
}

/// A message as sent: the value's JSON, zstd-compressed. A value whose message a receiver would
/// refuse (over [`MAX_DECODED_BYTES`] of JSON or [`MAX_MESSAGE_BYTES`] compressed) is an error
/// here, so that the sender can say so instead of sending it.
pub fn encode<T: Serialize>(value: &T) -> Result<Vec<u8>, WireError> {
    let json = serde_json::to_vec(value).map_err(|e| WireError::Encode(e.into()))?;
    if json.len() > MAX_DECODED_BYTES {
        return Err(WireError::JsonTooLarge {
            bytes: json.len(),
            limit: MAX_DECODED_BYTES,
        });
    }
    let bytes = zstd::bulk::compress(&json, ZSTD_LEVEL).map_err(WireError::Encode)?;
    check_size(&bytes)?;
    Ok(bytes)
}

/// A message read back: zstd-compressed JSON, or plain JSON. Its size is checked before
/// anything else, and zstd's output is bounded by [`MAX_DECODED_BYTES`].
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, WireError> {
    check_size(bytes)?;
    if bytes.starts_with(&ZSTD_MAGIC) {
        let json = decompress(bytes, MAX_DECODED_BYTES)?;
        serde_json::from_slice(&json).map_err(WireError::Json)
    } else {
        serde_json::from_slice(bytes).map_err(WireError::Json)
    }
}

fn check_size(bytes: &[u8]) -> Result<(), WireError> {
    if bytes.len() > MAX_MESSAGE_BYTES {
        return Err(WireError::TooLarge {
            bytes: bytes.len(),
            limit: MAX_MESSAGE_BYTES,
        });
    }
    Ok(())
}

/// zstd frames decompressed to at most `limit` bytes. Frames that declare their sizes (this
/// build's do) are refused unread when they declare too much, and otherwise decompressed into
/// a buffer of the declared size; a frame that declares nothing is streamed, its output
/// growing only as it comes, and stopped past `limit`.
fn decompress(bytes: &[u8], limit: usize) -> Result<Vec<u8>, WireError> {
    use std::io::Read;
    match declared_size(bytes)? {
        Some(declared) if declared > limit as u64 => {
            Err(WireError::DeclaresTooMuch { declared, limit })
        }
        Some(declared) => {
            // The declared size is at most `limit`, so it fits a usize.
            let capacity = usize::try_from(declared).unwrap_or(limit);
            zstd::bulk::decompress(bytes, capacity).map_err(WireError::Zstd)
        }
        None => {
            let mut decoder =
                zstd::stream::read::Decoder::with_buffer(bytes).map_err(WireError::Zstd)?;
            decoder
                .window_log_max(WINDOW_LOG_MAX)
                .map_err(WireError::Zstd)?;
            // Grown by doubling but never past one byte more than allowed, which tells a frame
            // that reaches the limit from one that goes past it.
            let most = limit + 1;
            let mut out: Vec<u8> = Vec::new();
            loop {
                if out.len() == out.capacity() {
                    let room = most - out.len();
                    if room == 0 {
                        return Err(WireError::ExpandsTooMuch { limit });
                    }
                    out.reserve_exact(out.len().max(READ_CHUNK).min(room));
                }
                let start = out.len();
                out.resize(out.capacity().min(most), 0);
                let read = decoder.read(&mut out[start..]).map_err(WireError::Zstd)?;
                out.truncate(start + read);
                if read == 0 {
                    return Ok(out);
                }
            }
        }
    }
}

/// The total size the frames of `bytes` declare, None if any frame declares none.
fn declared_size(mut bytes: &[u8]) -> Result<Option<u64>, WireError> {
    use zstd::zstd_safe;
    let mut total: u64 = 0;
    let mut all_declared = true;
    while !bytes.is_empty() {
        let frame = zstd_safe::find_frame_compressed_size(bytes).map_err(|code| {
            WireError::Zstd(std::io::Error::other(zstd_safe::get_error_name(code)))
        })?;
        match zstd_safe::get_frame_content_size(bytes) {
            Ok(Some(size)) => total = total.saturating_add(size),
            Ok(None) => all_declared = false,
            Err(_) => {
                return Err(WireError::Zstd(std::io::Error::other(
                    "a frame whose content size cannot be read",
                )))
            }
        }
        bytes = bytes.get(frame..).unwrap_or_default();
    }
    // A frame that declares more than the limit is refused even beside one that declares nothing.
    Ok(if all_declared || total > MAX_DECODED_BYTES as u64 {
        Some(total)
    } else {
        None
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::zstd_bomb;

    /// Any JSON value: the bounds come before the shape.
    type Any = serde_json::Value;

    /// The bombs' block size.
    const RLE_BLOCK_FOR_TESTS: u64 = 128 << 10;

    #[test]
    fn a_message_round_trips_compressed_and_plain_json_is_read_too() {
        let value = serde_json::json!({"a": [1.5, 2.0], "b": "x"});
        let bytes = encode(&value).expect("encode");
        assert!(bytes.starts_with(&ZSTD_MAGIC));
        assert_eq!(decode::<Any>(&bytes).expect("decode"), value);
        assert_eq!(
            decode::<Any>(br#"{"a": 1}"#).expect("plain"),
            serde_json::json!({"a": 1})
        );
    }

    #[test]
    fn the_hand_made_bombs_are_real_zstd() {
        let size = 3 * RLE_BLOCK_FOR_TESTS + 5;
        for declared in [true, false] {
            let bomb = zstd_bomb(size, declared);
            let mut out = Vec::new();
            zstd::stream::copy_decode(&bomb[..], &mut out).expect("zstd reads it");
            assert_eq!(out.len() as u64, size);
            assert!(out.iter().all(|&b| b == 0));
        }
        // Within the bound, both decode (as bytes of JSON they are not).
        assert!(matches!(
            decode::<Any>(&zstd_bomb(size, true)),
            Err(WireError::Json(_))
        ));
        assert!(matches!(
            decode::<Any>(&zstd_bomb(size, false)),
            Err(WireError::Json(_))
        ));
    }

    #[test]
    fn a_message_over_the_size_limit_is_refused_before_it_is_read() {
        let mut big = encode(&serde_json::json!({"a": 1})).expect("encode");
        big.resize(MAX_MESSAGE_BYTES + 1, 0);
        let e = decode::<Any>(&big).expect_err("too large");
        assert!(matches!(e, WireError::TooLarge { bytes, .. } if bytes == MAX_MESSAGE_BYTES + 1));
        assert!(
            e.to_string()
                .contains("over the 8388608-byte limit of a message"),
            "{e}"
        );
        // Plain JSON too.
        let mut plain = b"[".to_vec();
        plain.resize(MAX_MESSAGE_BYTES + 1, b' ');
        assert!(matches!(
            decode::<Any>(&plain),
            Err(WireError::TooLarge { .. })
        ));
    }

    #[test]
    fn a_zstd_bomb_is_refused_at_the_decoded_bound() {
        let huge = 4u64 << 30;
        let declared = decode::<Any>(&zstd_bomb(huge, true)).expect_err("declared bomb");
        assert!(
            matches!(declared, WireError::DeclaresTooMuch { declared, .. } if declared == huge),
            "{declared}"
        );
        let streamed = decode::<Any>(&zstd_bomb(1 << 30, false)).expect_err("streamed bomb");
        assert!(
            matches!(streamed, WireError::ExpandsTooMuch { .. }),
            "{streamed}"
        );
        assert!(
            streamed.to_string().contains("67108864-byte limit"),
            "{streamed}"
        );
        // Exactly at the bound is allowed, one byte past it is not.
        let at = MAX_DECODED_BYTES as u64;
        assert!(matches!(
            decode::<Any>(&zstd_bomb(at, false)),
            Err(WireError::Json(_))
        ));
        assert!(matches!(
            decode::<Any>(&zstd_bomb(at + 1, false)),
            Err(WireError::ExpandsTooMuch { .. })
        ));
        assert!(matches!(
            decode::<Any>(&zstd_bomb(at, true)),
            Err(WireError::Json(_))
        ));
        assert!(matches!(
            decode::<Any>(&zstd_bomb(at + 1, true)),
            Err(WireError::DeclaresTooMuch { .. })
        ));
    }

    #[test]
    fn a_frame_asking_for_a_huge_window_is_refused() {
        // The bomb's header with a window of 2^31 bytes (exponent 21) and no declared size.
        let mut frame = zstd_bomb(1 << 20, false);
        frame[5] = 21 << 3;
        let e = decode::<Any>(&frame).expect_err("huge window");
        assert!(matches!(e, WireError::Zstd(_)), "{e}");
    }

    #[test]
    fn truncated_and_lying_frames_are_unreadable_not_panics() {
        let bytes = encode(&serde_json::json!({"a": "b".repeat(1000)})).expect("encode");
        for cut in [4, 5, bytes.len() / 2, bytes.len() - 1] {
            let e = decode::<Any>(&bytes[..cut]).expect_err("truncated");
            assert!(matches!(e, WireError::Zstd(_)), "cut at {cut}: {e}");
        }
        // A frame that declares less than it holds.
        let mut lying = zstd_bomb(1 << 20, true);
        lying[6..14].copy_from_slice(&1000u64.to_le_bytes());
        assert!(matches!(decode::<Any>(&lying), Err(WireError::Zstd(_))));
    }

    #[test]
    fn a_value_too_large_to_be_read_is_not_encoded() {
        let e = encode(&"x".repeat(MAX_DECODED_BYTES)).expect_err("too large");
        assert!(matches!(e, WireError::JsonTooLarge { .. }), "{e}");
    }
}
