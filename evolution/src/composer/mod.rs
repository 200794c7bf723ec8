//! Import of dnf-composer files, the JSON the authors' tools wrote for an architecture: an array
//! of elements (neural fields, their kernels and noise) linked by their `inputs`.
//!
//! The import checks that names, `inputs` and the field listing each kernel all tell the same
//! story, and that the file assumes what neatfield simulates (circular normalised kernels,
//! sigmoid outputs without shift, 60 samples of width 1); anything else is rejected, since an
//! approximate import would silently be another network. Noise strength is a setting of the
//! experiment, not of a genome: it is recorded in `meta`. Warnings (ignored stimuli, unknown
//! keys, uneven noise) are recorded in `meta.import_warnings`.

mod assemble;
mod elements;
mod links;
mod names;

use std::collections::{HashMap, HashSet};
use std::path::Path;

use serde_json::Value;

use crate::genome::error::ComposerError;
use crate::genome::text;
use crate::genome::values::{describe, Problems};
use crate::genome::{Genome, MAX_COUPLINGS, MAX_FIELDS};
use elements::Element;

/// The most elements a file may have: per field the field, its self-kernel, its noise and a
/// stimulus, and a kernel per coupling, at the genome's own limits.
pub const MAX_ELEMENTS: usize = 4 * MAX_FIELDS + MAX_COUPLINGS;

/// Imports the dnf-composer text `text`; `origin` names it in errors and in `meta.imported_from`.
///
/// Fields come out sorted by id, couplings sorted by innovation, all couplings enabled.
pub fn import_composer(text: &str, origin: &str) -> Result<Genome, ComposerError> {
    let invalid = |problems| ComposerError::Invalid {
        origin: origin.to_string(),
        problems,
    };
    let value = text::parse(text).map_err(|p| invalid(vec![p]))?;
    import(&value, origin).map_err(invalid)
}

/// Reads and imports the dnf-composer file at `path`.
pub fn import_composer_file(path: impl AsRef<Path>) -> Result<Genome, ComposerError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|error| ComposerError::Io {
        path: path.to_path_buf(),
        error,
    })?;
    let origin = path.display().to_string();
    match String::from_utf8(bytes) {
        Ok(text) => import_composer(&text, &origin),
        Err(e) => Err(ComposerError::Invalid {
            origin,
            problems: vec![format!(
                "not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            )],
        }),
    }
}

fn import(value: &Value, origin: &str) -> Result<Genome, Vec<String>> {
    let mut problems = Problems::default();
    let Some(items) = value.as_array() else {
        problems.add(
            "",
            format!(
                "the top level must be an array of elements, got {}",
                describe(value)
            ),
        );
        return Err(problems.into_vec());
    };
    if items.len() > MAX_ELEMENTS {
        problems.add(
            "",
            format!(
                "the file has {} elements, more than the limit of {MAX_ELEMENTS} (a genome has at most {MAX_FIELDS} fields and {MAX_COUPLINGS} couplings)",
                items.len()
            ),
        );
        return Err(problems.into_vec());
    }
    let mut warnings = Vec::new();
    let all_names = unique_names(items, &mut problems);
    let elements: Vec<Element> = items
        .iter()
        .enumerate()
        .filter_map(|(i, v)| elements::read(i, v, &mut problems, &mut warnings))
        .collect();
    let links = links::link(&elements, &all_names, &mut problems);
    if !problems.is_empty() {
        return Err(problems.into_vec());
    }
    let genome = assemble::genome(&elements, &links, origin, warnings, &mut problems);
    if !problems.is_empty() {
        return Err(problems.into_vec());
    }
    genome.validate().map_err(|found| {
        found
            .into_iter()
            .map(|p| format!("imported genome: {p}"))
            .collect::<Vec<_>>()
    })?;
    Ok(genome)
}

/// Every `uniqueName` in the file (readable element or not), reporting duplicates.
fn unique_names<'a>(items: &'a [Value], problems: &mut Problems) -> HashSet<&'a str> {
    let mut first: HashMap<&str, usize> = HashMap::new();
    for (i, item) in items.iter().enumerate() {
        if let Some(name) = item.get("uniqueName").and_then(Value::as_str) {
            if let Some(&f) = first.get(name) {
                problems.add(
                    &format!("elements[{i}] (`{name}`)"),
                    format!("duplicate uniqueName (elements[{f}] has it too)"),
                );
            } else {
                first.insert(name, i);
            }
        }
    }
    first.into_keys().collect()
}
