//! experiment.json and config.toml of an experiment folder: what every run of it shares, and
//! how a later invocation's options are checked against them.

use std::path::{Path, PathBuf};

use controller::DnfSettings;
use evolution::config::EvolutionConfig;
use evolution::run::folder::{RunInfo, CONFIG_FILE};
use evolution::run::FitnessKind;
use serde::{Deserialize, Serialize};

use crate::config::{default_protocol, load_config, preset, Overrides};
use crate::error::JobsError;
use crate::evaluator::{check_share, DEFAULT_EMBODIED_SHARE, DEFAULT_PREFILTER};

/// What every run of an experiment shares, kept in the experiment folder.
pub const EXPERIMENT_FILE: &str = "experiment.json";

/// Runs of an experiment when neither the options nor the folder say: the paper's 100.
pub const DEFAULT_RUNS: usize = 100;

/// The seed of an experiment when neither the options nor the folder say.
pub const DEFAULT_SEED: u64 = 1;

/// The contents of experiment.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// Seed the run seeds derive from.
    pub seed: u64,
    /// Runs asked for last.
    pub runs: usize,
    /// What genomes are scored by.
    pub fitness: FitnessKind,
    /// Protocol name or file.
    pub protocol: String,
    /// Whether the protocol's settles may stop early.
    pub settle_early: bool,
    /// Embodied runs: the pre-filter score.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prefilter: Option<f64>,
    /// Embodied runs: the largest share of a generation's genomes that runs episodes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub embodied_share: Option<f64>,
    /// Numerical settings of the field simulation.
    pub settings: DnfSettings,
    /// neatfield version that started the experiment.
    pub version: String,
    /// The task, when it is not the default (packing).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub task: Option<String>,
}

impl Experiment {
    /// The run description of the run with seed `seed`.
    pub fn run_info(&self, seed: u64) -> RunInfo {
        RunInfo {
            seed,
            fitness: self.fitness,
            protocol: self.protocol.clone(),
            settle_early: self.settle_early,
            settings: self.settings,
            version: env!("CARGO_PKG_VERSION").to_string(),
            prefilter: self.prefilter,
            embodied_share: self.embodied_share,
            task: self.task.clone(),
        }
    }

    /// Writes experiment.json and config.toml into `dir`.
    pub fn save(&self, dir: &Path, config: &EvolutionConfig) -> Result<(), JobsError> {
        std::fs::create_dir_all(dir).map_err(|source| JobsError::CreateDir {
            path: dir.to_path_buf(),
            source,
        })?;
        let text = serde_json::to_string_pretty(self).map_err(|source| JobsError::JsonWrite {
            what: "experiment.json",
            source,
        })?;
        write(&dir.join(EXPERIMENT_FILE), &text)?;
        write(&dir.join(CONFIG_FILE), &config.to_toml())
    }
}

/// Writes a file through a temporary one, so a kill never leaves half of it.
pub fn write(path: &Path, text: &str) -> Result<(), JobsError> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).map_err(|source| JobsError::Write {
        path: tmp.clone(),
        source,
    })?;
    std::fs::rename(&tmp, path).map_err(|source| JobsError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Each non-empty key line of a TOML text, prefixed by its table header.
fn keyed_lines(toml: &str) -> Vec<String> {
    let mut section = "";
    let mut out = Vec::new();
    for line in toml.lines() {
        if line.starts_with('[') {
            section = line;
        } else if !line.trim().is_empty() && !line.trim_start().starts_with('#') {
            out.push(format!("{section} {line}"));
        }
    }
    out
}

/// The settings of `b` that `a` does not have: what a configuration change amounts to.
pub fn config_difference(a: &EvolutionConfig, b: &EvolutionConfig) -> String {
    let old = keyed_lines(&a.to_toml());
    let new: Vec<String> = keyed_lines(&b.to_toml())
        .into_iter()
        .filter(|l| !old.contains(l))
        .collect();
    new.join("; ")
}

/// Whether two configurations differ only in the generation limit.
pub fn same_but_generations(a: &EvolutionConfig, b: &EvolutionConfig) -> bool {
    let mut b = b.clone();
    b.population.generations = a.population.generations;
    *a == b
}

/// An experiment as an invocation asks for it; what it leaves out the folder's experiment.json
/// says, else the defaults.
#[derive(Debug, Clone, Default)]
pub struct ExperimentOptions {
    /// Number of runs.
    pub runs: Option<usize>,
    /// Experiment seed.
    pub seed: Option<u64>,
    /// A preset name or a configuration file.
    pub config: Option<PathBuf>,
    /// Values over the configuration.
    pub overrides: Overrides,
    /// Protocol name or file.
    pub protocol: Option<String>,
    /// Whether the protocol's settles may stop early.
    pub settle_early: bool,
    /// What genomes are scored by.
    pub fitness: Option<FitnessKind>,
    /// Embodied runs: the pre-filter score.
    pub prefilter: Option<f64>,
    /// Embodied runs: the largest share of a generation's genomes that runs episodes.
    pub embodied_share: Option<f64>,
    /// The field settings, when the invocation gives any.
    pub settings: Option<DnfSettings>,
    /// The task, when the invocation names one.
    pub task: Option<&'static dyn sim::Task>,
}

/// The experiment kept in `dir`, if it has one.
fn stored(file: &Path) -> Result<Option<Experiment>, JobsError> {
    if !file.exists() {
        return Ok(None);
    }
    let text = std::fs::read_to_string(file).map_err(|source| JobsError::Read {
        path: file.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|source| JobsError::Experiment {
            path: file.to_path_buf(),
            source,
        })
}

/// The experiment of `dir` as the options and what the folder already holds make it, and its
/// configuration. A folder started earlier keeps its seed, fitness, protocol, settings and
/// configuration (only the generation limit and the number of runs may change); options left
/// out take the folder's values.
pub fn resolve(
    options: &ExperimentOptions,
    dir: &Path,
) -> Result<(Experiment, EvolutionConfig), JobsError> {
    let file = dir.join(EXPERIMENT_FILE);
    let stored = stored(&file)?;
    let stored_config_path: Option<PathBuf> = stored.as_ref().map(|_| dir.join(CONFIG_FILE));
    let base = options.config.as_deref().or(stored_config_path.as_deref());
    let fitness = options
        .fitness
        .or(stored.as_ref().map(|s| s.fitness))
        .unwrap_or_default();
    let embodied = fitness.is_embodied();
    // A stored experiment's configuration holds every key, so it is read over the paper's (an
    // unset key such as parent_floor stays unset); a user's file over its fitness's preset.
    let read_over = if options.config.is_some() || stored.is_none() {
        fitness
    } else {
        FitnessKind::Abstract
    };
    let config = load_config(base, preset(read_over), options.overrides)?;
    let prefilter = embodied.then(|| {
        options
            .prefilter
            .or_else(|| stored.as_ref().and_then(|s| s.prefilter))
            .unwrap_or(DEFAULT_PREFILTER)
    });
    if let Some(p) = prefilter {
        if !(0.0..=1.0).contains(&p) {
            return Err(JobsError::Prefilter(p));
        }
    }
    let embodied_share = embodied.then(|| {
        options
            .embodied_share
            .or_else(|| stored.as_ref().and_then(|s| s.embodied_share))
            .unwrap_or(DEFAULT_EMBODIED_SHARE)
    });
    if let Some(share) = embodied_share {
        check_share(share).map_err(JobsError::Share)?;
    }
    let settings = match (&stored, options.settings) {
        (Some(s), None) => s.settings,
        (_, given) => given.unwrap_or_default(),
    };
    let task = match (options.task, &stored) {
        (Some(task), _) => task,
        (None, Some(s)) => tasks::named(s.task.as_deref())?,
        (None, None) => tasks::default_task(),
    };
    let experiment = Experiment {
        task: crate::setup::task_key(task),
        seed: options
            .seed
            .or(stored.as_ref().map(|s| s.seed))
            .unwrap_or(DEFAULT_SEED),
        runs: options
            .runs
            .or(stored.as_ref().map(|s| s.runs))
            .unwrap_or(DEFAULT_RUNS),
        fitness,
        protocol: options
            .protocol
            .clone()
            .or_else(|| stored.as_ref().map(|s| s.protocol.clone()))
            .or_else(|| config.protocol.clone())
            .unwrap_or_else(|| default_protocol(task, fitness).to_string()),
        settle_early: options.settle_early
            || config.settle_early
            || stored.as_ref().is_some_and(|s| s.settle_early),
        prefilter,
        embodied_share,
        settings,
        version: stored.as_ref().map_or_else(
            || env!("CARGO_PKG_VERSION").to_string(),
            |s| s.version.clone(),
        ),
    };
    if experiment.runs == 0 {
        return Err(JobsError::NoRuns);
    }
    if let Some(s) = &stored {
        unchanged(s, &experiment, &file)?;
        let stored_config = EvolutionConfig::load(dir.join(CONFIG_FILE))?;
        if !same_but_generations(&stored_config, &config) {
            return Err(JobsError::ConfigChanged {
                file: dir.join(CONFIG_FILE),
                change: config_difference(&stored_config, &config),
            });
        }
    }
    Ok((experiment, config))
}

/// Checks that `now` keeps what the experiment `was` started with (in `file`).
fn unchanged(was: &Experiment, now: &Experiment, file: &Path) -> Result<(), JobsError> {
    let pairs: [(&'static str, String, String); 8] = [
        (
            "--task",
            was.task
                .clone()
                .unwrap_or_else(|| sim::DEFAULT_TASK.to_string()),
            now.task
                .clone()
                .unwrap_or_else(|| sim::DEFAULT_TASK.to_string()),
        ),
        ("--seed", was.seed.to_string(), now.seed.to_string()),
        (
            "--fitness",
            was.fitness.to_string(),
            now.fitness.to_string(),
        ),
        ("--protocol", was.protocol.clone(), now.protocol.clone()),
        (
            "--settle-early",
            was.settle_early.to_string(),
            now.settle_early.to_string(),
        ),
        (
            "--prefilter",
            format!("{:?}", was.prefilter),
            format!("{:?}", now.prefilter),
        ),
        (
            "--embodied-share",
            format!("{:?}", was.embodied_share),
            format!("{:?}", now.embodied_share),
        ),
        (
            "the simulation settings",
            format!("{:?}", was.settings),
            format!("{:?}", now.settings),
        ),
    ];
    match pairs.into_iter().find(|(_, a, b)| a != b) {
        Some((what, was, now)) => Err(JobsError::Changed {
            file: file.to_path_buf(),
            what,
            was,
            now,
        }),
        None => Ok(()),
    }
}
