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
            Payload::Episode { dnf, settings, .. } => serde_json::to_vec(&(dnf, settings)),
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

/// The most a message may expand to: far above any real job or result, it keeps a malformed
/// or hostile message from exhausting memory.
pub const MAX_DECODED_BYTES: usize = 256 << 20;

/// A message as sent: the value's JSON, zstd-compressed.
pub fn encode<T: Serialize>(value: &T) -> Result<Vec<u8>, String> {
    let json = serde_json::to_vec(value).map_err(|e| e.to_string())?;
    zstd::bulk::compress(&json, ZSTD_LEVEL).map_err(|e| e.to_string())
}

/// A message read back: zstd-compressed JSON, or plain JSON.
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, String> {
    if bytes.starts_with(&ZSTD_MAGIC) {
        let json = zstd::bulk::decompress(bytes, MAX_DECODED_BYTES)
            .map_err(|e| format!("not a readable zstd frame: {e}"))?;
        serde_json::from_slice(&json).map_err(|e| e.to_string())
    } else {
        serde_json::from_slice(bytes).map_err(|e| e.to_string())
    }
}
