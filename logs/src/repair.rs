//! A recording cut by a crash written again as a finished MCAP file (`neatfield repair`), for
//! viewers that need its summary and index. Like `mcap recover`, the input is only read and the
//! output is a new file.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::ReadError;
use crate::output::{self, OutputError, Overwrite};
use crate::reader::{Completeness, Recording};

/// Why a recording could not be repaired.
#[derive(Debug, thiserror::Error)]
pub enum RepairError {
    /// The output is the input.
    #[error("{} is the recording being repaired: write the repaired file elsewhere (the cut file is kept as it is)", .0.display())]
    SameFile(PathBuf),
    /// The output cannot be written there.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The input cannot be read, or holds nothing recoverable.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// Writing the output failed (it is removed).
    #[error("cannot write {}", path.display())]
    Write {
        /// The output.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
}

/// Whether two paths name the same file (the second may not exist yet).
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Writes `input` as a finished file to `output`; returns what was done, in one line.
pub fn repair(input: &Path, output: &Path, overwrite: Overwrite) -> Result<String, RepairError> {
    if same_file(input, output) {
        return Err(RepairError::SameFile(output.to_path_buf()));
    }
    output::check(output, overwrite)?;
    let recording = Recording::open(input)?;
    let mut file = output::create(output, overwrite)?;
    let written = file
        .write_all(recording.bytes())
        .and_then(|()| file.sync_all());
    if let Err(source) = written {
        // A half-written output is worse than none.
        let _ = std::fs::remove_file(output);
        return Err(RepairError::Write {
            path: output.to_path_buf(),
            source,
        });
    }
    let size = recording.bytes().len();
    Ok(match &recording.completeness {
        Completeness::Cut(rec) => format!(
            "repaired {} into {} ({size} bytes): recovered {} messages of the cut file ({} decisions); it ends at t = {:.3} s",
            input.display(),
            output.display(),
            rec.messages,
            recording.decisions.len(),
            rec.end_s()
        ),
        Completeness::Rebuilt(_) | Completeness::Finished => format!(
            "{} is a finished file (it has its summary and index): copied it unchanged to {}",
            input.display(),
            output.display()
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_not_repaired_onto_itself() {
        let dir = std::env::temp_dir().join(format!("logs-repair-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let file = dir.join("cut.mcap");
        std::fs::write(&file, b"not a recording").expect("write");
        let same = repair(&file, &dir.join(".").join("cut.mcap"), Overwrite::Allowed);
        assert!(matches!(same, Err(RepairError::SameFile(_))), "{same:?}");
        let output = dir.join("fixed.mcap");
        let unreadable = repair(&file, &output, Overwrite::Allowed);
        assert!(
            matches!(unreadable, Err(RepairError::Read(_))),
            "{unreadable:?}"
        );
        assert!(
            !output.exists(),
            "nothing is written for an unreadable input"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
