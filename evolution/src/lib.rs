//! NEAT for DNF architectures: the genome, its file format (with full validation that reports
//! every problem at once), its decoding into a controller architecture and the import of the
//! authors' dnf-composer files; the configuration with the paper's values; the genetic operators;
//! speciation, reproduction and the generation loop with its run folder and checkpoints.

#![warn(missing_docs)]

mod atomic;
mod composer;
mod decode;
mod error;
mod format;
mod genome;
pub mod ids;
mod json_read;
mod json_text;
mod reader;
mod validate;

pub mod config;
mod config_check;
mod config_error;
pub mod crossover;
pub mod distance;
pub mod draw;
pub mod init;
pub mod innovation;
pub mod mutation;
mod perturb;

pub mod evidence;
pub mod evolve;
pub mod population;
pub mod reproduction;
pub mod run_folder;
pub mod seeds;
pub mod species;
pub mod stats;
pub mod study;

pub use composer::{import_composer, import_composer_file};
pub use config::EvolutionConfig;
pub use config_error::ConfigError;
pub use error::{ComposerError, GenomeError};
pub use format::TEXT_ORIGIN;
pub use genome::{CouplingGene, FieldGene, Genome, Role};
pub use innovation::InnovationTracker;
