//! `neatfield experiment --compare DIR DIR ...`: several studies side by side with the paper's
//! numbers, as comparison.md, comparison.json and one figure.

use std::path::{Path, PathBuf};

use anyhow::Result;
use jobs::experiment::compare::{COMPARISON_JSON, COMPARISON_MD};

/// Compares the studies in `dirs` and writes the comparison into `out`; prints the table.
pub fn compare(dirs: &[PathBuf], out: &Path) -> Result<()> {
    let (studies, _, markdown) = jobs::experiment::compare::compare(dirs, out)?;
    let files = figures::comparison::draw_comparison(&studies, out)?;
    print!("{markdown}");
    println!(
        "\ncomparison: {}, {}; figures: {}",
        out.join(COMPARISON_MD).display(),
        out.join(COMPARISON_JSON).display(),
        files
            .iter()
            .map(|f| f.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}
