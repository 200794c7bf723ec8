//! Reading the JSON-lines records of a run folder, with the file and line of any bad record.

use std::path::Path;

use serde::de::DeserializeOwned;

use super::compact::read_records_text;
use super::error::StudyError;
use crate::run::folder::{GENERATIONS_FILE, SPECIES_FILE};
use crate::run::records::{GenerationRecord, SpeciesRecord};

/// Every record of a JSON-lines file (or of its compressed `.zst` form when only that is there, as
/// in a compacted run). An unterminated last line is skipped: it is a write a kill
/// interrupted, which a resume cuts away too.
pub fn read_lines<T: DeserializeOwned>(
    path: &Path,
    what: &'static str,
) -> Result<Vec<T>, StudyError> {
    let text = read_records_text(path)?;
    let unterminated = !text.is_empty() && !text.ends_with('\n');
    let lines: Vec<&str> = text.lines().collect();
    let mut records = Vec::with_capacity(lines.len());
    for (i, line) in lines.iter().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        match serde_json::from_str(line) {
            Ok(record) => records.push(record),
            Err(_) if unterminated && i + 1 == lines.len() => {}
            Err(e) => {
                return Err(StudyError::BadLine {
                    path: path.to_path_buf(),
                    line: i + 1,
                    what,
                    message: e.to_string(),
                })
            }
        }
    }
    Ok(records)
}

/// The generation records of the run folder `dir`.
pub fn read_generations(dir: &Path) -> Result<Vec<GenerationRecord>, StudyError> {
    read_lines(&dir.join(GENERATIONS_FILE), "generation record")
}

/// The species records of the run folder `dir`.
pub fn read_species(dir: &Path) -> Result<Vec<SpeciesRecord>, StudyError> {
    read_lines(&dir.join(SPECIES_FILE), "species record")
}
