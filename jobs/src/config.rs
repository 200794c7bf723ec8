//! The configuration and protocol a new run starts from.

use std::path::Path;

use evolution::config::{EvolutionConfig, Preset};
use evolution::run::FitnessKind;

use crate::error::JobsError;

/// The protocol a run of `task` uses unless it names one: the task's abstract protocol, or its
/// pre-filter for an embodied run (packing's: the paper's seven objectives on four layouts; on
/// the paper's single layout alone, genomes learn its three positions and then miss
/// complementary responses in episodes whose frames are 12 cm apart).
pub fn default_protocol(task: &dyn sim::Task, fitness: FitnessKind) -> &'static str {
    task.default_protocol(fitness.is_embodied())
}

/// The configuration a run of this fitness starts from: the paper's, or for an embodied run
/// evolution/embodied.toml (the paper's with the rules of runs scored by episodes).
pub fn preset(fitness: FitnessKind) -> Preset {
    match fitness {
        FitnessKind::Embodied => Preset::Embodied,
        FitnessKind::Abstract => Preset::Paper,
    }
}

/// Values given on the command line over a configuration.
#[derive(Debug, Clone, Copy, Default)]
pub struct Overrides {
    /// Population size.
    pub population: Option<usize>,
    /// Largest number of generations.
    pub generations: Option<usize>,
    /// Confirmation evaluations of a stop candidate.
    pub confirm: Option<usize>,
}

/// The configuration of a new run: a built-in preset named by `path`, else the file at `path`
/// read over `preset`, else `preset`; then the overrides, checked.
pub fn load_config(
    path: Option<&Path>,
    preset: Preset,
    overrides: Overrides,
) -> Result<EvolutionConfig, JobsError> {
    let named = path
        .filter(|p| !p.exists())
        .and_then(|p| p.to_str())
        .and_then(Preset::by_name);
    let mut config = match (named, path) {
        (Some(named), _) => EvolutionConfig::preset(named),
        (None, Some(path)) => EvolutionConfig::load_over(preset, path)?,
        (None, None) => EvolutionConfig::preset(preset),
    };
    if let Some(n) = overrides.population {
        config.population.size = n;
    }
    if let Some(n) = overrides.generations {
        config.population.generations = n;
    }
    if let Some(n) = overrides.confirm {
        config.stop.confirmation_evaluations = n;
    }
    config.validate().map_err(JobsError::InvalidConfig)?;
    Ok(config)
}
