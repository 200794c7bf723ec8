//! An experiment summed up from its run folders: summary.json and summary.md.

use std::path::Path;

use evolution::study::{load_experiment, RunOutcome, Summary, SUMMARY_JSON, SUMMARY_MD};

use super::setup::write;
use crate::error::JobsError;

/// Reads every run folder of the experiment in `dir` and writes its summary.json and
/// summary.md; returns the runs and their summary.
pub fn summarize(dir: &Path) -> Result<(Vec<RunOutcome>, Summary), JobsError> {
    let runs = load_experiment(dir).map_err(|source| JobsError::Summarize {
        dir: dir.to_path_buf(),
        source,
    })?;
    let summary = Summary::of(&runs);
    let json = serde_json::to_string_pretty(&summary).map_err(|source| JobsError::JsonWrite {
        what: "the summary",
        source,
    })?;
    write(&dir.join(SUMMARY_JSON), &format!("{json}\n"))?;
    write(&dir.join(SUMMARY_MD), &summary.to_markdown())?;
    Ok((runs, summary))
}
