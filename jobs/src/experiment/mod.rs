//! Many independent runs of one configuration, each a full run folder inside the experiment
//! folder, resumable: what they share (`setup`), which are still to do (`plan`), running them
//! several at once (`runner`), summing them up (`summary`, `compare`), and the lines the command
//! prints of them (`lines`).

pub mod compare;
pub mod lines;
pub mod plan;
pub mod runner;
pub mod setup;
pub mod summary;

pub use plan::{plan, Planned, Step};
pub use runner::{compact_finished, run_all, thread_shares, Pool, Progress};
pub use setup::{resolve, Experiment, ExperimentOptions, EXPERIMENT_FILE};
