//! Runs: one run or many, abstract or embodied, local or on the cluster, with its folder, its
//! resume checks and its records.
//!
//! - [`setup`], [`run`]: a run started or resumed in its folder, then run to its end (the
//!   evaluator chosen, the generation loop of `evolution::run` driven); [`run_end`]: how it ended,
//!   in words;
//! - [`evaluator`]: the embodied evaluator (an abstract pre-filter, then closed-loop episodes);
//! - [`embodied_settings`], [`embodied_record`]: an embodied run's embodied.toml (and the checks
//!   that refuse folders of an earlier fitness) and its embodied.jsonl;
//! - [`config`]: the configuration and protocol a new run starts from;
//! - [`experiment`]: many runs of one configuration in one folder, planned, run and summed up;
//! - [`regression`]: a genome's episodes on many random layouts, judged and recorded;
//!   [`regression_report`]: what `neatfield regress` prints of them;
//! - [`report`], [`names`]: a generation in one line; default folder names and cluster ids;
//! - [`bench`]: the speed of abstract evaluations; [`genome_source`]: a genome named on the
//!   command line, from a file or built in.

#![warn(missing_docs)]

pub mod bench;
pub mod champion_show;
pub mod config;
pub mod embodied_record;
pub mod embodied_settings;
pub mod error;
pub mod evaluator;
pub mod experiment;
pub mod genome_source;
pub mod names;
pub mod regression;
pub mod regression_report;
pub mod report;
pub mod run;
pub mod run_end;
pub mod setup;

pub use error::{said_once, JobsError};
pub use evolution::run::FitnessKind;
pub use run::{run_in_folder, RunEnd};
pub use setup::{NewRun, RunSetup};
