//! NEAT for DNF architectures. For now: the genome, its file format (with full validation that
//! reports every problem at once), its decoding into a controller architecture, and the import
//! of the authors' dnf-composer files.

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

pub use composer::{import_composer, import_composer_file};
pub use error::{ComposerError, GenomeError};
pub use format::TEXT_ORIGIN;
pub use genome::{CouplingGene, FieldGene, Genome, Role};
