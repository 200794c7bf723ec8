//! What one run folder says about its run: state, generations, champion and topology.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::compact::FinalState;
use super::error::StudyError;
use super::records::read_generations;
use crate::config::EvolutionConfig;
use crate::genome::Genome;
use crate::neat::population::{Champion, Population};
use crate::run::folder::{RunInfo, CHECKPOINT_FILE, CONFIG_FILE, RUN_FILE};
use crate::run::records::GenerationRecord;

/// The copy of the evaluation protocol `neatfield evolve` keeps in a run folder.
pub const PROTOCOL_FILE: &str = "protocol.toml";

/// Where a run stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunState {
    /// Its checkpoint is not at the end yet (or there is none).
    Unfinished,
    /// Its champion meets the stop rule.
    Succeeded,
    /// It reached the generation limit without success.
    Failed,
}

/// Size of an architecture, as the paper counts it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Topology {
    /// Hidden fields.
    pub hidden_fields: usize,
    /// Enabled couplings.
    pub enabled_couplings: usize,
    /// Field genes of every role (inputs and outputs included).
    pub field_genes: usize,
}

impl Topology {
    /// The topology of `genome`.
    pub fn of(genome: &Genome) -> Topology {
        Topology {
            hidden_fields: genome.hidden_count(),
            enabled_couplings: genome.enabled_count(),
            field_genes: genome.fields.len(),
        }
    }

    /// Topology size for the rank correlation: field genes plus enabled couplings.
    pub fn size(&self) -> usize {
        self.field_genes + self.enabled_couplings
    }

    /// Whether this is the paper's minimal architecture: 1 hidden field, 5 enabled couplings.
    pub fn is_minimal(&self) -> bool {
        self.hidden_fields == 1 && self.enabled_couplings == 5
    }

    /// Whether it is smaller than the minimal architecture in hidden fields or couplings.
    pub fn is_below_minimal(&self) -> bool {
        self.hidden_fields < 1 || self.enabled_couplings < 5
    }
}

/// One run folder, read.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// Folder name (its last path component).
    pub name: String,
    /// The folder.
    pub dir: PathBuf,
    /// What the run is.
    pub info: RunInfo,
    /// Its configuration.
    pub config: EvolutionConfig,
    /// Its generation records.
    pub records: Vec<GenerationRecord>,
    /// Where it stands.
    pub state: RunState,
    /// Generations completed (the checkpoint's generation + 1; 0 without a checkpoint).
    pub generations: usize,
    /// The best genome of the run so far.
    pub champion: Option<Champion>,
    /// Names of the objectives, in the order of the fitness vectors.
    pub objective_names: Vec<String>,
    /// Members of the species of the last generation's best member.
    pub winning_species_size: Option<usize>,
}

impl RunOutcome {
    /// Reads the run folder `dir`.
    pub fn load(dir: &Path) -> Result<RunOutcome, StudyError> {
        let config_path = dir.join(CONFIG_FILE);
        let text = read(&config_path)?;
        let config = EvolutionConfig::from_toml(&text, &config_path.display().to_string())
            .map_err(|e| StudyError::Corrupt {
                path: config_path.clone(),
                what: "configuration",
                message: e.to_string(),
            })?;
        let info: RunInfo = read_json(&dir.join(RUN_FILE), "run description")?;
        let records = read_generations(dir)?;
        let checkpoint = dir.join(CHECKPOINT_FILE);
        let population: Option<Population> = if checkpoint.exists() {
            Some(read_json(&checkpoint, "checkpoint")?)
        } else {
            None
        };
        // A compacted run keeps its end in final.json instead of a checkpoint.
        let end = match &population {
            Some(p) => FinalState::of(p, &config),
            None => FinalState::load(dir)?,
        };
        let state = end.as_ref().map_or(RunState::Unfinished, |e| e.state);
        let winning_species_size = end.as_ref().and_then(|e| e.winning_species_size);
        let champion = match (&end, &population) {
            (Some(e), _) => e.champion.clone(),
            (None, Some(p)) => p.champion.clone(),
            (None, None) => None,
        };
        let generations = match (&end, &population) {
            (Some(e), _) => e.generations,
            (None, Some(p)) => p.generation + 1,
            (None, None) => 0,
        };
        let count = champion
            .as_ref()
            .map(|c| c.fitness.objectives.len())
            .or_else(|| records.last().map(|r| r.best_objectives.len()))
            .unwrap_or(0);
        Ok(RunOutcome {
            name: dir.file_name().map_or_else(
                || dir.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            ),
            dir: dir.to_path_buf(),
            objective_names: objective_names(dir, &info, count),
            generations,
            info,
            config,
            records,
            state,
            champion,
            winning_species_size,
        })
    }

    /// The champion's topology, once there is a champion.
    pub fn topology(&self) -> Option<Topology> {
        self.champion.as_ref().map(|c| Topology::of(&c.genome))
    }

    /// The first generation with more than one species.
    pub fn first_speciation(&self) -> Option<usize> {
        self.records
            .iter()
            .find(|r| r.species > 1)
            .map(|r| r.generation)
    }

    /// The champion's objectives below the success threshold, with their names.
    pub fn objectives_below_threshold(&self) -> Vec<(String, f64)> {
        let threshold = self.config.stop.objective_threshold;
        let Some(champion) = &self.champion else {
            return Vec::new();
        };
        champion
            .fitness
            .objectives
            .iter()
            .enumerate()
            .filter(|(_, &o)| o < threshold)
            .map(|(i, &o)| (self.objective_names[i].clone(), o))
            .collect()
    }
}

/// Whether `dir` is a run folder (it has a run.json).
pub fn is_run_folder(dir: &Path) -> bool {
    dir.join(RUN_FILE).is_file()
}

/// The run folders directly inside `dir`, by name.
pub fn run_dirs(dir: &Path) -> Result<Vec<PathBuf>, StudyError> {
    let entries = std::fs::read_dir(dir).map_err(|error| StudyError::Io {
        path: dir.to_path_buf(),
        error,
    })?;
    let mut dirs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir() && is_run_folder(p))
        .collect();
    dirs.sort();
    Ok(dirs)
}

/// Every run folder inside the experiment folder `dir`, read; an error if there is none.
pub fn load_experiment(dir: &Path) -> Result<Vec<RunOutcome>, StudyError> {
    let dirs = run_dirs(dir)?;
    if dirs.is_empty() {
        return Err(StudyError::NoRuns(dir.to_path_buf()));
    }
    dirs.iter().map(|d| RunOutcome::load(d)).collect()
}

fn read(path: &Path) -> Result<String, StudyError> {
    std::fs::read_to_string(path).map_err(|error| StudyError::Io {
        path: path.to_path_buf(),
        error,
    })
}

fn read_json<T: for<'de> Deserialize<'de>>(
    path: &Path,
    what: &'static str,
) -> Result<T, StudyError> {
    serde_json::from_str(&read(path)?).map_err(|e| StudyError::Corrupt {
        path: path.to_path_buf(),
        what,
        message: e.to_string(),
    })
}

/// The objective names of a run: the checks of its kept protocol, then the two embodied
/// objectives for an embodied run; "f1", "f2"... wherever the folder does not say.
fn objective_names(dir: &Path, info: &RunInfo, count: usize) -> Vec<String> {
    // Read generically: the protocol format belongs to the scenarios crate, which this one
    // does not depend on; only check names are needed.
    let mut names: Vec<String> = std::fs::read_to_string(dir.join(PROTOCOL_FILE))
        .ok()
        .and_then(|t| t.parse::<toml::Table>().ok())
        .and_then(|t| t.get("phases").and_then(|p| p.as_array()).cloned())
        .map(|phases| {
            phases
                .iter()
                .filter_map(|p| p.get("checks").and_then(|c| c.as_array()))
                .flatten()
                .filter_map(|c| c.get("name").and_then(|n| n.as_str()).map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    if info.fitness.is_embodied() && !names.is_empty() {
        names.extend(["embodied".to_string(), "episodes_right".to_string()]);
    }
    if names.len() != count {
        names = (1..=count).map(|i| format!("f{i}")).collect();
    }
    names
}
