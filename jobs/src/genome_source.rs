//! Where a genome a command names comes from: a file, or one of the genomes shipped with
//! neatfield (every task's, `tasks::genome`), so every command reads `--genome` alike.

use std::path::Path;

use evolution::{Genome, GenomeError};

/// Why a named genome could not be had.
#[derive(Debug, thiserror::Error)]
pub enum GenomeSourceError {
    /// The file exists but is not a valid genome.
    #[error(transparent)]
    File(GenomeError),
    /// A shipped genome does not read (a build error, not the user's).
    #[error("built-in genome `{name}` is broken")]
    Broken {
        /// Its name.
        name: String,
        /// Why.
        source: GenomeError,
    },
    /// Neither a file nor a shipped genome.
    #[error("no genome file `{name}` (and no built-in genome of that name; built-in: {})", tasks::genome_names().join(", "))]
    Unknown {
        /// What was asked for.
        name: String,
    },
}

/// Loads `name_or_path`: a genome file if one exists there, else a built-in genome by name.
pub fn load_genome(name_or_path: &str) -> Result<Genome, GenomeSourceError> {
    let path = Path::new(name_or_path);
    if path.exists() {
        return Genome::load(path).map_err(GenomeSourceError::File);
    }
    match tasks::genome(name_or_path) {
        Some((_, text)) => {
            Genome::from_json_str(text, &format!("built-in genome `{name_or_path}`")).map_err(
                |source| GenomeSourceError::Broken {
                    name: name_or_path.to_string(),
                    source,
                },
            )
        }
        None => Err(GenomeSourceError::Unknown {
            name: name_or_path.to_string(),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_is_a_file_or_a_built_in_genome() {
        for name in scenarios::genomes::builtin_names() {
            assert!(load_genome(name).is_ok(), "{name}");
        }
        let unknown = load_genome("/no/such/genome.json").unwrap_err();
        assert!(matches!(unknown, GenomeSourceError::Unknown { .. }));
        assert!(unknown.to_string().contains("built-in: "), "{unknown}");
    }
}
