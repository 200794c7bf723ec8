//! Where a genome comes from: a file, or one of the genomes shipped with neatfield.

use std::path::Path;

use anyhow::{bail, Context, Result};
use evolution::Genome;

/// Loads `name_or_path`: a genome file if one exists there, else a built-in genome by name.
pub fn load_genome(name_or_path: &str) -> Result<Genome> {
    let path = Path::new(name_or_path);
    if path.exists() {
        return Genome::load(path).map_err(anyhow::Error::from);
    }
    if let Some(text) = scenarios::genomes::builtin(name_or_path) {
        return Genome::from_json_str(text, &format!("built-in genome `{name_or_path}`"))
            .with_context(|| format!("built-in genome `{name_or_path}` is broken"));
    }
    bail!(
        "no genome file `{name_or_path}` (and no built-in genome of that name; built-in: {})",
        scenarios::genomes::builtin_names().join(", ")
    )
}
