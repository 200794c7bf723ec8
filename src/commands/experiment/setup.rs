//! experiment.json and config.toml of an experiment folder: what every run of it shares, and
//! how a later invocation's options are checked against them.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use controller::DnfSettings;
use evolution::config::EvolutionConfig;
use evolution::run::folder::{RunInfo, CONFIG_FILE};
use serde::{Deserialize, Serialize};
use sim::evolution_fitness::{check_share, DEFAULT_EMBODIED_SHARE};

use super::super::evolve::{default_protocol, load_config, preset, FitnessKind};
use super::Args;

/// What every run of an experiment shares, kept in the experiment folder.
pub const EXPERIMENT_FILE: &str = "experiment.json";

/// The contents of experiment.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// Seed the run seeds derive from.
    pub seed: u64,
    /// Runs asked for last.
    pub runs: usize,
    /// "abstract" or "embodied".
    pub fitness: String,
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
}

impl Experiment {
    /// The run description of run `index` (seed `seed`).
    pub fn run_info(&self, seed: u64) -> RunInfo {
        RunInfo {
            seed,
            fitness: self.fitness.clone(),
            protocol: self.protocol.clone(),
            settle_early: self.settle_early,
            settings: self.settings,
            version: env!("CARGO_PKG_VERSION").to_string(),
            prefilter: self.prefilter,
            embodied_share: self.embodied_share,
        }
    }

    /// Writes experiment.json and config.toml into `dir`.
    pub fn save(&self, dir: &Path, config: &EvolutionConfig) -> Result<()> {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let text = serde_json::to_string_pretty(self).context("cannot write experiment.json")?;
        write(&dir.join(EXPERIMENT_FILE), &text)?;
        write(&dir.join(CONFIG_FILE), &config.to_toml())
    }
}

/// Writes a file through a temporary one, so a kill never leaves half of it.
pub fn write(path: &Path, text: &str) -> Result<()> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))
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

/// The experiment of `dir` as the options and what the folder already holds make it, and its
/// configuration. A folder started earlier keeps its seed, fitness, protocol, settings and
/// configuration (only the generation limit and the number of runs may change); options left
/// out take the folder's values.
pub fn resolve(args: &Args, dir: &Path) -> Result<(Experiment, EvolutionConfig)> {
    let file = dir.join(EXPERIMENT_FILE);
    let stored: Option<Experiment> =
        if file.exists() {
            let text = std::fs::read_to_string(&file)
                .with_context(|| format!("cannot read {}", file.display()))?;
            Some(serde_json::from_str(&text).with_context(|| {
                format!("{} is not a valid experiment description", file.display())
            })?)
        } else {
            None
        };
    let stored_config_path: Option<PathBuf> = stored.as_ref().map(|_| dir.join(CONFIG_FILE));
    let base = args.config.as_deref().or(stored_config_path.as_deref());
    let fitness = args.fitness.map(|f| match f {
        FitnessKind::Abstract => "abstract".to_string(),
        FitnessKind::Embodied => "embodied".to_string(),
    });
    let embodied = fitness
        .as_deref()
        .or(stored.as_ref().map(|s| s.fitness.as_str()))
        == Some("embodied");
    // A stored experiment's configuration holds every key, so it is read over the paper's (an
    // unset key such as parent_floor stays unset); a user's file over its fitness's preset.
    let config = load_config(
        base,
        preset(embodied && (args.config.is_some() || stored.is_none())),
        args.population,
        args.generations,
        args.confirm,
    )?;
    let simulation_given = args.simulation.settings.is_some()
        || args.simulation.no_noise
        || args.simulation.convolution.is_some();
    let fitness = fitness
        .or_else(|| stored.as_ref().map(|s| s.fitness.clone()))
        .unwrap_or_else(|| "abstract".to_string());
    let prefilter = embodied.then(|| {
        args.prefilter
            .or_else(|| stored.as_ref().and_then(|s| s.prefilter))
            .unwrap_or(0.75)
    });
    if let Some(p) = prefilter {
        if !(0.0..=1.0).contains(&p) {
            bail!("--prefilter must be in [0, 1], not {p}");
        }
    }
    let embodied_share = (fitness == "embodied").then(|| {
        args.embodied_share
            .or_else(|| stored.as_ref().and_then(|s| s.embodied_share))
            .unwrap_or(DEFAULT_EMBODIED_SHARE)
    });
    if let Some(share) = embodied_share {
        check_share(share).context("--embodied-share")?;
    }
    let settings = match (&stored, simulation_given) {
        (Some(s), false) => s.settings,
        _ => args.simulation.settings()?,
    };
    let experiment = Experiment {
        seed: args.seed.or(stored.as_ref().map(|s| s.seed)).unwrap_or(1),
        runs: args
            .runs
            .or(stored.as_ref().map(|s| s.runs))
            .unwrap_or(DEFAULT_RUNS),
        fitness,
        protocol: args
            .protocol
            .clone()
            .or_else(|| stored.as_ref().map(|s| s.protocol.clone()))
            .or_else(|| config.protocol.clone())
            .unwrap_or_else(|| default_protocol(embodied).to_string()),
        settle_early: args.settle_early || stored.as_ref().is_some_and(|s| s.settle_early),
        prefilter,
        embodied_share,
        settings,
        version: stored.as_ref().map_or_else(
            || env!("CARGO_PKG_VERSION").to_string(),
            |s| s.version.clone(),
        ),
    };
    if experiment.runs == 0 {
        bail!("--runs must be at least 1");
    }
    if let Some(s) = &stored {
        let differ = |what: &str, was: String, now: String| -> Result<()> {
            if was != now {
                bail!(
                    "{}: the experiment was started with {what} {was}, not {now}; its runs cannot change it (choose another --out)",
                    file.display()
                );
            }
            Ok(())
        };
        differ("--seed", s.seed.to_string(), experiment.seed.to_string())?;
        differ("--fitness", s.fitness.clone(), experiment.fitness.clone())?;
        differ(
            "--protocol",
            s.protocol.clone(),
            experiment.protocol.clone(),
        )?;
        differ(
            "--settle-early",
            s.settle_early.to_string(),
            experiment.settle_early.to_string(),
        )?;
        differ(
            "--prefilter",
            format!("{:?}", s.prefilter),
            format!("{:?}", experiment.prefilter),
        )?;
        differ(
            "--embodied-share",
            format!("{:?}", s.embodied_share),
            format!("{:?}", experiment.embodied_share),
        )?;
        differ(
            "the simulation settings",
            format!("{:?}", s.settings),
            format!("{:?}", experiment.settings),
        )?;
        let stored_config = EvolutionConfig::load(dir.join(CONFIG_FILE))?;
        if !same_but_generations(&stored_config, &config) {
            bail!(
                "{}: the experiment's configuration may change only in population.generations; this one changes {}",
                dir.join(CONFIG_FILE).display(),
                config_difference(&stored_config, &config)
            );
        }
    }
    Ok((experiment, config))
}

/// Runs of an experiment when neither --runs nor the folder says: the paper's 100.
pub const DEFAULT_RUNS: usize = 100;
