//! A finished run kept in compact form: what a study's summary and figures read, without the
//! checkpoint (megabytes of population). A study keeps its finished runs this way in the
//! repository, so a fresh clone resumes it by running only the unfinished ones.

use std::io::Read;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::error::StudyError;
use super::outcome::RunState;
use crate::config::EvolutionConfig;
use crate::neat::population::{Champion, Population};
use crate::run::folder::{write_atomic, CHECKPOINT_FILE, GENERATIONS_FILE, SPECIES_FILE};

/// The end of a compacted run: what its checkpoint said that a study reads.
pub const FINAL_FILE: &str = "final.json";

/// Suffix of a compressed JSON-lines record file.
pub const COMPRESSED_SUFFIX: &str = ".zst";

/// zstd level of the compressed records: records are written once and read often.
const ZSTD_LEVEL: i32 = 19;

/// Largest decompressed record file read back: a run of 10^4 generations with its species
/// stays far below it, and a corrupt or hostile file cannot exhaust memory.
pub const MAX_RECORDS_BYTES: u64 = 1 << 30;

/// What a compacted run keeps of its last checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FinalState {
    /// Where it stands (succeeded or failed: only finished runs are compacted).
    pub state: RunState,
    /// Generations completed.
    pub generations: usize,
    /// The best genome of the run.
    pub champion: Option<Champion>,
    /// Members of the species of the last generation's best member.
    pub winning_species_size: Option<usize>,
}

impl FinalState {
    /// What `population` says at the end of a run configured by `config`; `None` while the run
    /// is not finished.
    pub fn of(population: &Population, config: &EvolutionConfig) -> Option<FinalState> {
        if !population.finished(config) {
            return None;
        }
        let winning_species_size = population.best_index(config).and_then(|best| {
            let id = population.members[best].species?;
            population
                .species
                .iter()
                .find(|s| s.id == id)
                .map(|s| s.members.len())
        });
        Some(FinalState {
            state: if population.succeeded(config) {
                RunState::Succeeded
            } else {
                RunState::Failed
            },
            generations: population.generation + 1,
            champion: population.champion.clone(),
            winning_species_size,
        })
    }

    /// The final state kept in the run folder `dir`, if it was compacted.
    pub fn load(dir: &Path) -> Result<Option<FinalState>, StudyError> {
        let path = dir.join(FINAL_FILE);
        if !path.exists() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&path).map_err(|error| StudyError::Io {
            path: path.clone(),
            error,
        })?;
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| StudyError::Corrupt {
                path,
                what: "final state of a compacted run",
                message: e.to_string(),
            })
    }
}

/// The path of a record file's compressed form.
pub fn compressed(path: &Path) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(COMPRESSED_SUFFIX);
    PathBuf::from(name)
}

/// The text of a JSON-lines record file: the file itself, else its compressed form.
pub fn read_records_text(path: &Path) -> Result<String, StudyError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |error| StudyError::Io { path, error }
    };
    if path.exists() || !compressed(path).exists() {
        return std::fs::read_to_string(path).map_err(io(path));
    }
    let zst = compressed(path);
    let file = std::fs::File::open(&zst).map_err(io(&zst))?;
    let decoder = zstd::stream::read::Decoder::new(file).map_err(io(&zst))?;
    let mut bytes = Vec::new();
    decoder
        .take(MAX_RECORDS_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io(&zst))?;
    if bytes.len() as u64 > MAX_RECORDS_BYTES {
        return Err(StudyError::Corrupt {
            path: zst,
            what: "compressed record file",
            message: format!("it expands beyond {MAX_RECORDS_BYTES} bytes"),
        });
    }
    String::from_utf8(bytes).map_err(|e| StudyError::Corrupt {
        path: zst,
        what: "compressed record file",
        message: e.to_string(),
    })
}

/// Compacts the finished run in `dir`: writes its final state, compresses its generation and
/// species records, then removes the checkpoint and the plain records. Returns false (and
/// changes nothing) while the run is not finished. Each file is complete before the one it
/// replaces goes, so a kill at any moment leaves a folder that reads as before or as after.
pub fn compact_run(dir: &Path, config: &EvolutionConfig) -> Result<bool, StudyError> {
    let checkpoint = dir.join(CHECKPOINT_FILE);
    let text = std::fs::read_to_string(&checkpoint).map_err(|error| StudyError::Io {
        path: checkpoint.clone(),
        error,
    })?;
    let population: Population = serde_json::from_str(&text).map_err(|e| StudyError::Corrupt {
        path: checkpoint.clone(),
        what: "checkpoint",
        message: e.to_string(),
    })?;
    let Some(end) = FinalState::of(&population, config) else {
        return Ok(false);
    };
    for name in [GENERATIONS_FILE, SPECIES_FILE] {
        let plain = dir.join(name);
        let text = std::fs::read(&plain).map_err(|error| StudyError::Io {
            path: plain.clone(),
            error,
        })?;
        let packed = zstd::bulk::compress(&text, ZSTD_LEVEL).map_err(|error| StudyError::Io {
            path: plain.clone(),
            error,
        })?;
        write_atomic(&compressed(&plain), &packed)?;
    }
    let json = serde_json::to_string_pretty(&end).map_err(|e| StudyError::Corrupt {
        path: dir.join(FINAL_FILE),
        what: "final state of a compacted run",
        message: e.to_string(),
    })?;
    write_atomic(&dir.join(FINAL_FILE), json.as_bytes())?;
    for name in [CHECKPOINT_FILE, GENERATIONS_FILE, SPECIES_FILE] {
        let path = dir.join(name);
        std::fs::remove_file(&path).map_err(|error| StudyError::Io { path, error })?;
    }
    Ok(true)
}
