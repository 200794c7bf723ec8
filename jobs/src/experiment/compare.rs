//! Several studies side by side with the paper's numbers: comparison.md and comparison.json.

use std::path::{Path, PathBuf};

use evolution::study::{load_experiment, run_dirs, Comparison, Summary, SUMMARY_JSON};

use super::setup::write;
use crate::error::JobsError;

/// The comparison as Markdown, inside the output folder.
pub const COMPARISON_MD: &str = "comparison.md";
/// The comparison as JSON.
pub const COMPARISON_JSON: &str = "comparison.json";

/// A study and its summary.
pub type Study = (String, Summary);

/// The summary of one study folder: from its run folders, or from its summary.json when the run
/// folders are not kept (a study summarised elsewhere).
fn study_summary(dir: &Path) -> Result<Summary, JobsError> {
    let has_runs = dir.is_dir() && !run_dirs(dir)?.is_empty();
    if has_runs {
        let runs = load_experiment(dir).map_err(|source| JobsError::ReadStudy {
            dir: dir.to_path_buf(),
            source,
        })?;
        return Ok(Summary::of(&runs));
    }
    let file = dir.join(SUMMARY_JSON);
    if !file.is_file() {
        return Err(JobsError::NotAStudy {
            dir: dir.to_path_buf(),
            file: SUMMARY_JSON,
        });
    }
    let text = std::fs::read_to_string(&file).map_err(|source| JobsError::Read {
        path: file.clone(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|source| JobsError::NotASummary { path: file, source })
}

/// A study's name: its folder's last component.
fn study_name(dir: &Path) -> String {
    dir.file_name().map_or_else(
        || dir.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Compares the studies in `dirs` and writes comparison.md and comparison.json into `out`;
/// returns the studies, the comparison and its Markdown.
pub fn compare(
    dirs: &[PathBuf],
    out: &Path,
) -> Result<(Vec<Study>, Comparison, String), JobsError> {
    if dirs.len() < 2 {
        return Err(JobsError::TooFewStudies);
    }
    let mut studies = Vec::new();
    for dir in dirs {
        let name = study_name(dir);
        if studies.iter().any(|(n, _)| *n == name) {
            return Err(JobsError::SameName(name));
        }
        studies.push((name, study_summary(dir)?));
    }
    let comparison = Comparison::of(&studies);
    std::fs::create_dir_all(out).map_err(|source| JobsError::CreateDir {
        path: out.to_path_buf(),
        source,
    })?;
    let markdown = comparison.to_markdown();
    write(&out.join(COMPARISON_MD), &markdown)?;
    let json =
        serde_json::to_string_pretty(&comparison).map_err(|source| JobsError::JsonWrite {
            what: "the comparison",
            source,
        })?;
    write(&out.join(COMPARISON_JSON), &format!("{json}\n"))?;
    Ok((studies, comparison, markdown))
}
