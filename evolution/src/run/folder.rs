//! The run folder: effective configuration, per-generation records, the champion, and the
//! checkpoint a run resumes from.

use std::fs::{self, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::atomic;
use crate::config::{EvolutionConfig, SelectionMode};
use crate::neat::population::{Champion, Population};
use crate::neat::seeds::{self, Purpose};
use crate::run::fitness_kind::FitnessKind;
use crate::run::front::FRONT_FILE;
use crate::run::records::{GenerationRecord, SpeciesRecord};

/// File names inside a run folder.
pub const CONFIG_FILE: &str = "config.toml";
/// What the run is (seed, fitness, protocol).
pub const RUN_FILE: &str = "run.json";
/// Per-generation records.
pub const GENERATIONS_FILE: &str = "generations.jsonl";
/// Per-generation, per-species records.
pub const SPECIES_FILE: &str = "species.jsonl";
/// The best genome, in the genome format with its objectives.
pub const CHAMPION_FILE: &str = "champion.json";
/// The key of champion.json that says what scored it (protocol, settings, noise seed).
pub const SCORED_BY_KEY: &str = "scored_by";
/// The state after the last completed generation.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";
/// Per-generation counts of an embodied run: genomes, those that ran episodes, episodes.
pub const EMBODIED_FILE: &str = "embodied.jsonl";

/// What went wrong with a run folder.
#[derive(Debug, Error)]
pub enum RunError {
    /// A file could not be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        error: std::io::Error,
    },
    /// A file holds something other than what neatfield wrote.
    #[error("{path} is not a valid {what}: {message}")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What it should hold.
        what: &'static str,
        /// Why it does not.
        message: String,
    },
    /// A new run was asked for in a folder that already holds one.
    #[error("{0} already holds a run (it has a checkpoint); resume it with --resume, or choose another --out")]
    Exists(PathBuf),
    /// The evaluator could not evaluate a generation (its workers lost); nothing of the
    /// generation was written.
    #[error("evaluation failed: {0}")]
    Evaluation(String),
}

/// What scored a champion, as champion.json keeps it under [`SCORED_BY_KEY`]: the run's
/// fitness, protocol and field settings and the noise seed of the evaluation its fitness is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScoredBy {
    /// How the run scored its genomes.
    pub fitness: FitnessKind,
    /// Protocol name or file.
    pub protocol: String,
    /// The noise seed of the champion's evaluation.
    pub noise_seed: u64,
    /// Whether the protocol's settles could stop early.
    pub settle_early: bool,
    /// Numerical settings of the field simulation.
    pub settings: controller::DnfSettings,
}

impl ScoredBy {
    /// The `scored_by` of a genome file's extra keys, if it has one; an error says why it
    /// does not say what scored the genome.
    pub fn of(genome: &crate::Genome) -> Option<Result<ScoredBy, serde_json::Error>> {
        genome
            .extra
            .get(SCORED_BY_KEY)
            .map(|v| serde_json::from_value(v.clone()))
    }
}

/// What a run is, beyond its configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    /// Seed of the run.
    pub seed: u64,
    /// How genomes are scored.
    pub fitness: FitnessKind,
    /// Protocol name or file.
    pub protocol: String,
    /// Whether the protocol's settles may stop early.
    #[serde(default)]
    pub settle_early: bool,
    /// Numerical settings of the field simulation.
    #[serde(default)]
    pub settings: controller::DnfSettings,
    /// neatfield version that started the run.
    pub version: String,
    /// Embodied runs: the abstract score every objective must reach before a genome runs
    /// episodes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prefilter: Option<f64>,
    /// Embodied runs: the largest share of a generation's genomes that runs episodes (absent:
    /// every genome that passes the pre-filter, as runs made before the share existed).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub embodied_share: Option<f64>,
    /// The task, when it is not the default (packing): evolution keeps the name and never
    /// reads it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub task: Option<String>,
}

/// A run folder on disk.
#[derive(Debug, Clone)]
pub struct RunFolder {
    dir: PathBuf,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> RunError + '_ {
    move |error| RunError::Io {
        path: path.to_path_buf(),
        error,
    }
}

pub(crate) fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), RunError> {
    atomic::write(path, contents).map_err(|(path, error)| RunError::Io { path, error })
}

impl RunFolder {
    /// Creates (or reuses an empty) folder for a new run and writes its configuration.
    pub fn create(
        dir: &Path,
        config: &EvolutionConfig,
        info: &RunInfo,
    ) -> Result<RunFolder, RunError> {
        if dir.join(CHECKPOINT_FILE).exists() {
            return Err(RunError::Exists(dir.to_path_buf()));
        }
        fs::create_dir_all(dir).map_err(io(dir))?;
        let folder = RunFolder {
            dir: dir.to_path_buf(),
        };
        write_atomic(&folder.path(CONFIG_FILE), config.to_toml().as_bytes())?;
        let run = serde_json::to_string_pretty(info).unwrap_or_default();
        write_atomic(&folder.path(RUN_FILE), run.as_bytes())?;
        for file in [GENERATIONS_FILE, SPECIES_FILE] {
            write_atomic(&folder.path(file), b"")?;
        }
        // Only runs scored by episodes keep their episode counts.
        if info.fitness.is_embodied() {
            write_atomic(&folder.path(EMBODIED_FILE), b"")?;
        }
        if config.selection.mode == SelectionMode::Pareto {
            write_atomic(&folder.path(FRONT_FILE), b"")?;
        }
        Ok(folder)
    }

    /// Opens a run folder to resume it: its configuration, what it is, and the population of its
    /// last checkpoint. Record lines written after that checkpoint are dropped, so the resumed run
    /// writes them again exactly as the uninterrupted run would have.
    pub fn open(dir: &Path) -> Result<(RunFolder, EvolutionConfig, RunInfo, Population), RunError> {
        let folder = RunFolder {
            dir: dir.to_path_buf(),
        };
        let config_path = folder.path(CONFIG_FILE);
        let text = fs::read_to_string(&config_path).map_err(io(&config_path))?;
        let config = EvolutionConfig::from_toml(&text, &config_path.display().to_string())
            .map_err(|e| RunError::Corrupt {
                path: config_path.clone(),
                what: "configuration",
                message: e.to_string(),
            })?;
        let info: RunInfo = folder.read_json(RUN_FILE, "run description")?;
        let population: Population = folder.read_json(CHECKPOINT_FILE, "checkpoint")?;
        for file in [GENERATIONS_FILE, SPECIES_FILE, EMBODIED_FILE, FRONT_FILE] {
            // Only runs of some kinds keep the last two.
            let optional = file == EMBODIED_FILE || file == FRONT_FILE;
            if !optional || folder.path(file).exists() {
                folder.truncate_after(file, population.generation)?;
            }
        }
        Ok((folder, config, info, population))
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Path of a file in the folder.
    pub fn path(&self, file: &str) -> PathBuf {
        self.dir.join(file)
    }

    fn read_json<T: for<'de> Deserialize<'de>>(
        &self,
        file: &str,
        what: &'static str,
    ) -> Result<T, RunError> {
        let path = self.path(file);
        let text = fs::read_to_string(&path).map_err(io(&path))?;
        serde_json::from_str(&text).map_err(|e| RunError::Corrupt {
            path,
            what,
            message: e.to_string(),
        })
    }

    /// Keeps only whole lines of generations up to `generation`.
    fn truncate_after(&self, file: &str, generation: usize) -> Result<(), RunError> {
        let path = self.path(file);
        let text = fs::read_to_string(&path).unwrap_or_default();
        let mut kept = String::new();
        for line in text.lines() {
            let value: Option<serde_json::Value> = serde_json::from_str(line).ok();
            let g = value
                .as_ref()
                .and_then(|v| v.get("generation"))
                .and_then(|g| g.as_u64());
            if g.is_some_and(|g| g as usize <= generation) {
                kept.push_str(line);
                kept.push('\n');
            }
        }
        write_atomic(&path, kept.as_bytes())
    }

    /// Appends the records of one generation.
    pub fn record(
        &self,
        generation: &GenerationRecord,
        species: &[SpeciesRecord],
    ) -> Result<(), RunError> {
        self.append(GENERATIONS_FILE, std::slice::from_ref(generation))?;
        self.append(SPECIES_FILE, species)
    }

    /// Appends one line (with a "generation" key, so a resume can cut it back) to `file`.
    pub fn append_line<T: Serialize>(&self, file: &str, record: &T) -> Result<(), RunError> {
        self.append(file, std::slice::from_ref(record))
    }

    fn append<T: Serialize>(&self, file: &str, records: &[T]) -> Result<(), RunError> {
        let path = self.path(file);
        let mut text = String::new();
        for r in records {
            text.push_str(&serde_json::to_string(r).unwrap_or_default());
            text.push('\n');
        }
        let mut f = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(io(&path))?;
        f.write_all(text.as_bytes()).map_err(io(&path))
    }

    /// Writes the champion in the genome format, with its objectives under "fitness".
    pub fn write_champion(
        &self,
        champion: &Champion,
        population: &Population,
    ) -> Result<(), RunError> {
        let mut genome = champion.genome.clone();
        genome.extra.insert(
            "fitness".to_string(),
            serde_json::json!({"objectives": champion.fitness.objectives, "total": champion.fitness.total, "generation": champion.generation}),
        );
        if let Some(scored_by) = self.scored_by(champion, population) {
            genome.extra.insert(SCORED_BY_KEY.to_string(), scored_by);
        }
        let path = self.path(CHAMPION_FILE);
        write_atomic(&path, format!("{}\n", genome.to_json_pretty()).as_bytes())
    }

    /// What scored `champion`: the run's protocol and simulation settings and the noise seed of
    /// the evaluation its fitness is, so `neatfield evaluate --genome champion.json` gives its
    /// objectives again. Found when the champion is new (the member of this generation with
    /// its genome and fitness), else carried from the champion file already written; none for
    /// a confirmed champion, whose fitness is the worst of several evaluations.
    fn scored_by(&self, champion: &Champion, population: &Population) -> Option<serde_json::Value> {
        if champion.confirmed {
            return None;
        }
        let info: RunInfo =
            serde_json::from_str(&fs::read_to_string(self.path(RUN_FILE)).ok()?).ok()?;
        let index = (champion.generation == population.generation)
            .then(|| {
                population.members.iter().position(|m| {
                    m.genome == champion.genome && m.fitness.as_ref() == Some(&champion.fitness)
                })
            })
            .flatten();
        let noise_seed = match index {
            Some(i) => seeds::derive(population.seed, champion.generation, i, Purpose::Evaluation),
            None => {
                // The champion of an earlier generation: its file already says.
                let text = fs::read_to_string(self.path(CHAMPION_FILE)).ok()?;
                let earlier: serde_json::Value = serde_json::from_str(&text).ok()?;
                let by = earlier.get(SCORED_BY_KEY)?;
                let same = earlier
                    .pointer("/fitness/generation")
                    .and_then(serde_json::Value::as_u64)
                    == Some(champion.generation as u64);
                return same.then(|| by.clone());
            }
        };
        serde_json::to_value(ScoredBy {
            fitness: info.fitness,
            protocol: info.protocol,
            noise_seed,
            settle_early: info.settle_early,
            settings: info.settings,
        })
        .ok()
    }

    /// Rewrites config.toml (a run's generation limit raised on resume).
    pub fn write_config(&self, config: &EvolutionConfig) -> Result<(), RunError> {
        write_atomic(&self.path(CONFIG_FILE), config.to_toml().as_bytes())
    }

    /// Writes the checkpoint atomically: a kill at any moment leaves the previous one intact.
    pub fn checkpoint(&self, population: &Population) -> Result<(), RunError> {
        let text = serde_json::to_vec(population).map_err(|e| RunError::Corrupt {
            path: self.path(CHECKPOINT_FILE),
            what: "checkpoint",
            message: e.to_string(),
        })?;
        write_atomic(&self.path(CHECKPOINT_FILE), &text)
    }
}
