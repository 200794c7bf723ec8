//! A run ready to start or to continue in its folder.

use std::path::{Path, PathBuf};

use controller::DnfSettings;
use evolution::config::EvolutionConfig;
use evolution::neat::population::Population;
use evolution::run::folder::{RunFolder, RunInfo};
use evolution::run::FitnessKind;
use sim::fitness::EmbodiedSettings;

use crate::config::{default_protocol, load_config, preset, Overrides};
use crate::embodied_settings::write_embodied_settings;
use crate::error::JobsError;
use crate::evaluator::check_share;
use crate::names::default_run_dir;

/// A new run as `neatfield evolve` asks for it.
#[derive(Debug, Clone)]
pub struct NewRun {
    /// The task.
    pub task: &'static dyn sim::Task,
    /// Seed of the run.
    pub seed: u64,
    /// What genomes are scored by.
    pub fitness: FitnessKind,
    /// A preset name or a configuration file read over the fitness's preset.
    pub config: Option<PathBuf>,
    /// Values over the configuration.
    pub overrides: Overrides,
    /// Protocol name or file (default: the configuration's, else the fitness's).
    pub protocol: Option<String>,
    /// Whether the protocol's settles may stop early.
    pub settle_early: bool,
    /// Embodied runs: the abstract score every objective must reach before episodes.
    pub prefilter: f64,
    /// Embodied runs: the largest share of a generation's genomes that runs episodes.
    pub embodied_share: f64,
    /// Numerical settings of the field simulation.
    pub dnf: DnfSettings,
    /// Embodied runs: the episodes' settings.
    pub episodes: EmbodiedSettings,
    /// The file of `episodes`, if they were read from one.
    pub episodes_file: Option<PathBuf>,
    /// Run folder (default: runs/<timestamp>-seed<N>).
    pub out: Option<PathBuf>,
}

/// How run.json and experiment.json name a task: not at all for the default (packing), so
/// packing's folders are as they were before tasks.
pub fn task_key(task: &dyn sim::Task) -> Option<String> {
    (task.name() != sim::DEFAULT_TASK).then(|| task.name().to_string())
}

/// A run ready to start or continue in its folder.
pub struct RunSetup {
    /// The run folder.
    pub folder: RunFolder,
    /// Its configuration.
    pub config: EvolutionConfig,
    /// What it is.
    pub info: RunInfo,
    /// The population to continue from (the initial one for a new run).
    pub population: Population,
    /// Whether it continues from a checkpoint (then it scores with the protocol kept in the folder).
    pub resumed: bool,
}

impl RunSetup {
    /// A new run: its options checked, its folder made with its configuration, description
    /// and (embodied) episode settings.
    pub fn start(new: NewRun) -> Result<Self, JobsError> {
        let embodied = new.fitness.is_embodied();
        if let (Some(_), Some(file)) = (new.episodes.episodes.confirmations, &new.episodes_file) {
            return Err(JobsError::Confirmations(file.clone()));
        }
        let config = load_config(new.config.as_deref(), preset(new.fitness), new.overrides)?;
        if embodied && !(0.0..=1.0).contains(&new.prefilter) {
            return Err(JobsError::Prefilter(new.prefilter));
        }
        if embodied {
            check_share(new.embodied_share).map_err(JobsError::Share)?;
        }
        let info = RunInfo {
            seed: new.seed,
            fitness: new.fitness,
            prefilter: embodied.then_some(new.prefilter),
            embodied_share: embodied.then_some(new.embodied_share),
            protocol: new
                .protocol
                .or_else(|| config.protocol.clone())
                .unwrap_or_else(|| default_protocol(new.task, new.fitness).to_string()),
            settle_early: new.settle_early || config.settle_early,
            settings: new.dnf,
            version: env!("CARGO_PKG_VERSION").to_string(),
            task: task_key(new.task),
        };
        let dir = new.out.unwrap_or_else(|| default_run_dir(new.seed));
        Self::create(&dir, config, info, embodied.then_some(&new.episodes))
    }

    /// A new run of `config` and `info` in `dir`, with the episode settings of an embodied
    /// run kept in the folder (None: the defaults are written when it starts).
    pub fn create(
        dir: &Path,
        config: EvolutionConfig,
        info: RunInfo,
        episodes: Option<&EmbodiedSettings>,
    ) -> Result<Self, JobsError> {
        let task = tasks::named(info.task.as_deref())?;
        let interface = tasks::interface(task)?;
        let folder = RunFolder::create(dir, &config, &info)?;
        if let Some(episodes) = episodes {
            write_embodied_settings(&folder, episodes)?;
        }
        let population = Population::for_interface(&config, &interface, info.seed);
        Ok(Self {
            folder,
            config,
            info,
            population,
            resumed: false,
        })
    }

    /// The run in `dir`, to continue from its last checkpoint.
    pub fn resume(dir: &Path) -> Result<Self, JobsError> {
        let (folder, config, info, population) =
            RunFolder::open(dir).map_err(|source| JobsError::Resume {
                dir: dir.to_path_buf(),
                source,
            })?;
        Ok(Self {
            folder,
            config,
            info,
            population,
            resumed: true,
        })
    }

    /// Raises the run's generation limit to `limit` and keeps it in the folder's config.toml,
    /// so the run goes on as one started with that limit would have (the limit decides nothing
    /// else). A run that succeeded, or already ran `limit` generations, is refused.
    pub fn extend_to(&mut self, limit: usize) -> Result<(), JobsError> {
        let done = self.population.generation + 1;
        let dir = self.folder.dir().to_path_buf();
        if self.population.succeeded(&self.config) {
            return Err(JobsError::Succeeded {
                dir,
                generations: done,
            });
        }
        if limit < done {
            return Err(JobsError::Shorten { dir, done, limit });
        }
        self.config.population.generations = limit;
        self.folder.write_config(&self.config)?;
        Ok(())
    }
}
