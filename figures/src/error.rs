//! What can go wrong drawing a figure.

use std::path::PathBuf;

use thiserror::Error;

/// What a drawing backend said: plotters' error types borrow their backend, so only the
/// message is kept.
#[derive(Debug, Error)]
#[error("{0}")]
pub struct DrawError(pub String);

/// A plotters error as a [`DrawError`].
pub fn fail<E: std::fmt::Display>(error: E) -> DrawError {
    DrawError(error.to_string())
}

/// Drawing into a backend: nothing, or what it said.
pub type Result<T, E = DrawError> = std::result::Result<T, E>;

/// Why figures could not be drawn.
#[derive(Debug, Error)]
pub enum FigureError {
    /// A figure could not be drawn.
    #[error("cannot draw {}", path.display())]
    Draw {
        /// The file.
        path: PathBuf,
        /// What the backend said.
        #[source]
        source: DrawError,
    },
    /// A figure could not be written.
    #[error("cannot write {}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What the backend said.
        #[source]
        source: DrawError,
    },
    /// The records a figure is drawn from could not be read.
    #[error(transparent)]
    Study(#[from] evolution::study::StudyError),
    /// A run folder's records (a Pareto run's front.jsonl) could not be read.
    #[error(transparent)]
    Run(#[from] evolution::run::folder::RunError),
    /// A run's champion.json could not be read.
    #[error(transparent)]
    Genome(#[from] evolution::GenomeError),
    /// A champion's `scored_by` does not say what scored it.
    #[error("{}: `scored_by` does not say what scored the champion", path.display())]
    ScoredBy {
        /// The champion's file.
        path: PathBuf,
        /// Why it does not.
        #[source]
        source: serde_json::Error,
    },
    /// A champion could not be simulated in the paper's situations.
    #[error("cannot simulate {} in the situations of the paper's protocol", path.display())]
    Situations {
        /// The champion's file.
        path: PathBuf,
        /// What the simulation said.
        #[source]
        source: scenarios::ScenarioError,
    },
    /// An experiment figure of a run the experiment does not have.
    #[error("no run `{name}` in the experiment (runs: {})", runs.join(", "))]
    NoRun {
        /// The run asked for.
        name: String,
        /// The experiment's runs.
        runs: Vec<String>,
    },
    /// An experiment with no runs.
    #[error("the experiment has no runs")]
    NoRuns,
}
