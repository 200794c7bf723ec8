//! NEAT for DNF architectures: the genome, its file format (with full validation that reports
//! every problem at once), its decoding into a controller architecture and the import of the
//! authors' dnf-composer files; the configuration with the paper's values; the genetic operators;
//! speciation, reproduction and the generation loop with its run folder and checkpoints; a
//! genome as a table or Graphviz DOT (`genome_text`), and its fields after a simulation
//! (`field_text`).

#![warn(missing_docs)]

mod atomic;
mod composer;
pub mod config;
pub mod field_text;
pub mod genome;
pub mod genome_text;
pub mod neat;
pub mod run;
pub mod study;

pub use composer::{import_composer, import_composer_file, MAX_ELEMENTS as MAX_COMPOSER_ELEMENTS};
pub use config::{ConfigError, EvolutionConfig};
pub use genome::error::{ComposerError, GenomeError};
pub use genome::file::TEXT_ORIGIN;
pub use genome::{CouplingGene, FieldGene, Genome, Role};
pub use neat::innovation::InnovationTracker;
