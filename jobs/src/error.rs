//! What can go wrong starting, continuing or planning runs. A variant that wraps another error
//! returns it as its source; the command line joins the two.

use std::path::PathBuf;

use thiserror::Error;

/// Why a run or an experiment could not start, go on or be summed up.
#[derive(Debug, Error)]
pub enum JobsError {
    /// A run, experiment or file names a task no registry entry has.
    #[error(transparent)]
    UnknownTask(#[from] tasks::UnknownTask),
    /// A task's ports are no genome interface.
    #[error(transparent)]
    BadInterface(#[from] tasks::BadInterface),
    /// The evolution configuration cannot be read.
    #[error(transparent)]
    Config(#[from] evolution::ConfigError),
    /// The configuration breaks its rules.
    #[error("invalid configuration:\n  - {}", .0.join("\n  - "))]
    InvalidConfig(Vec<String>),
    /// The run folder cannot be read or written.
    #[error(transparent)]
    Folder(#[from] evolution::run::folder::RunError),
    /// A run folder cannot be continued.
    #[error("cannot resume {}", dir.display())]
    Resume {
        /// The run folder.
        dir: PathBuf,
        /// Why.
        #[source]
        source: evolution::run::folder::RunError,
    },
    /// A run asked to go on has nothing left to do.
    #[error("{}: the run succeeded after {generations} generations; there is nothing to extend", dir.display())]
    Succeeded {
        /// The run folder.
        dir: PathBuf,
        /// Generations it ran.
        generations: usize,
    },
    /// A generation limit below what the run already ran.
    #[error("{}: the run has already run {done} generations; --generations {limit} cannot shorten it", dir.display())]
    Shorten {
        /// The run folder.
        dir: PathBuf,
        /// Generations it ran.
        done: usize,
        /// The limit asked for.
        limit: usize,
    },
    /// The protocol cannot be read.
    #[error(transparent)]
    Protocol(#[from] scenarios::ScenarioError),
    /// Embodied settings or the evaluator built on them are invalid.
    #[error(transparent)]
    Scene(#[from] sim::SceneError),
    /// The share of genomes that run episodes is out of range.
    #[error("--embodied-share")]
    Share(#[source] sim::SceneError),
    /// A run ended without a champion.
    #[error("the run produced no champion")]
    NoChampion,
    /// The pre-filter score is out of range.
    #[error("--prefilter must be in [0, 1], not {0}")]
    Prefilter(f64),
    /// A file of the run cannot be read.
    #[error("cannot read {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// A file of the run cannot be written.
    #[error("cannot write {}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// A folder cannot be made.
    #[error("cannot create {}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// Something cannot be put in TOML.
    #[error("cannot write {what}")]
    TomlWrite {
        /// What.
        what: &'static str,
        /// Why.
        #[source]
        source: toml::ser::Error,
    },
    /// Something cannot be put in JSON.
    #[error("cannot write {what}")]
    JsonWrite {
        /// What.
        what: &'static str,
        /// Why.
        #[source]
        source: serde_json::Error,
    },
    /// A run folder's embodied.toml is not embodied settings.
    #[error("{}: not valid embodied settings", path.display())]
    EmbodiedSettings {
        /// The file.
        path: PathBuf,
        /// What the TOML reader said.
        #[source]
        source: toml::de::Error,
    },
    /// An embodied.toml given for a new run still sets the confirmations, which the
    /// evolution configuration sets now.
    #[error("{}: episodes.confirmations is no longer an episode setting: the evolution configuration's stop.confirmation_evaluations (--config, or --confirm N) sets it", .0.display())]
    Confirmations(PathBuf),
    /// A run folder scored by the embodied fitness of an earlier version.
    #[error("{} was made by an earlier neatfield whose embodied fitness differs (no {key} in {file}: {why}): resume it with that version, or start a new run", folder.display())]
    Earlier {
        /// The run folder.
        folder: PathBuf,
        /// The settings file.
        file: &'static str,
        /// The key it lacks.
        key: &'static str,
        /// What that meant.
        why: &'static str,
    },
    /// A random layout cannot be drawn.
    #[error(transparent)]
    Layout(#[from] scenarios::LayoutError),
    /// The episodes could not be run at all (a cluster lost, a timeout).
    #[error("{0}")]
    Episodes(sim::runner::RunnerError),
    /// The worker threads cannot start.
    #[error("cannot start worker threads")]
    Threads(#[source] rayon::ThreadPoolBuildError),
    /// The cluster failed.
    #[error(transparent)]
    Cluster(#[from] cluster::ClusterError),
    /// The scenario a run's champions are shown in cannot be read.
    #[error("--record-scenario {name}")]
    ShownScenario {
        /// The name or file given.
        name: String,
        /// Why.
        #[source]
        source: scenarios::ScenarioFileError,
    },
    /// The folder of a run's champion recordings cannot be made.
    #[error(transparent)]
    ChampionsDir(#[from] logs::champions::ChampionsDirError),
    /// The run folders of a study cannot be read.
    #[error(transparent)]
    Study(#[from] evolution::study::StudyError),
    /// A finished run cannot be kept compact.
    #[error("cannot compact {}", dir.display())]
    Compact {
        /// The run folder.
        dir: PathBuf,
        /// Why.
        #[source]
        source: evolution::study::StudyError,
    },
    /// An experiment folder cannot be summed up.
    #[error("cannot summarize {}", dir.display())]
    Summarize {
        /// The experiment folder.
        dir: PathBuf,
        /// Why.
        #[source]
        source: evolution::study::StudyError,
    },
    /// A study's run folders cannot be read.
    #[error("cannot read {}", dir.display())]
    ReadStudy {
        /// The study folder.
        dir: PathBuf,
        /// Why.
        #[source]
        source: evolution::study::StudyError,
    },
    /// experiment.json holds something other than an experiment.
    #[error("{} is not a valid experiment description", path.display())]
    Experiment {
        /// The file.
        path: PathBuf,
        /// What the JSON reader said.
        #[source]
        source: serde_json::Error,
    },
    /// An experiment of no runs.
    #[error("--runs must be at least 1")]
    NoRuns,
    /// A later invocation changes what an experiment's runs share.
    #[error("{}: the experiment was started with {what} {was}, not {now}; its runs cannot change it (choose another --out)", file.display())]
    Changed {
        /// experiment.json.
        file: PathBuf,
        /// The option.
        what: &'static str,
        /// Its value in the folder.
        was: String,
        /// Its value now.
        now: String,
    },
    /// A later invocation changes an experiment's configuration beyond its generation limit.
    #[error("{}: the experiment's configuration may change only in population.generations; this one changes {change}", file.display())]
    ConfigChanged {
        /// config.toml.
        file: PathBuf,
        /// The settings that would change.
        change: String,
    },
    /// The run folders of an experiment do not fit it.
    #[error("{}:\n  - {}", dir.display(), problems.join("\n  - "))]
    Plan {
        /// The experiment folder.
        dir: PathBuf,
        /// Every problem found.
        problems: Vec<String>,
    },
    /// Runs of an experiment ended in errors.
    #[error("{}", .0.join("\n"))]
    Runs(Vec<String>),
    /// A study comparison was asked for with fewer than two studies.
    #[error("--compare needs at least two study folders")]
    TooFewStudies,
    /// Two studies of a comparison share a name.
    #[error("two studies are named {0}: give folders with different names")]
    SameName(String),
    /// A folder given as a study holds no study.
    #[error("{} is not a study: it holds neither run folders nor a {file}", dir.display())]
    NotAStudy {
        /// The folder.
        dir: PathBuf,
        /// The summary file it lacks.
        file: &'static str,
    },
    /// A summary.json that is not a study summary.
    #[error("{} is not a study summary", path.display())]
    NotASummary {
        /// The file.
        path: PathBuf,
        /// What the JSON reader said.
        #[source]
        source: serde_json::Error,
    },
}

/// The error and its causes joined by ": ", each said once (as the command line prints them):
/// errors that spell out their cause in their own message are not followed by it again.
pub fn said_once(error: &dyn std::error::Error) -> String {
    let mut text = error.to_string();
    let mut cause = error.source();
    while let Some(c) = cause {
        let said = c.to_string();
        if !text.contains(&said) {
            text.push_str(": ");
            text.push_str(&said);
        }
        cause = c.source();
    }
    text
}
