//! Names of runs: the default folders of a run and of an experiment, and a run's id on a
//! cluster.

use std::path::PathBuf;

use evolution::run::folder::RunFolder;

/// Seconds in a day.
const DAY_S: u64 = 86_400;

/// UTC date and time as YYYYmmdd-HHMMSS, for default folder names.
pub fn timestamp() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rest) = ((secs / DAY_S) as i64, secs % DAY_S);
    // Howard Hinnant's civil-from-days.
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}{month:02}{day:02}-{:02}{:02}{:02}",
        rest / 3600,
        rest % 3600 / 60,
        rest % 60
    )
}

/// The folder of a run started now with `seed` when none is named: runs/<timestamp>-seed<N>.
pub fn default_run_dir(seed: u64) -> PathBuf {
    PathBuf::from(format!("runs/{}-seed{seed}", timestamp()))
}

/// The folder of an experiment started now with `seed` when none is named:
/// experiments/<timestamp>-seed<N>.
pub fn default_experiment_dir(seed: u64) -> PathBuf {
    PathBuf::from(format!("experiments/{}-seed{seed}", timestamp()))
}

/// The id of the run in `folder` on a cluster: the same whenever the run is resumed.
pub fn cluster_run_id(folder: &RunFolder, seed: u64) -> String {
    let path = std::fs::canonicalize(folder.dir()).unwrap_or_else(|_| folder.dir().to_path_buf());
    cluster::coordinator::run_id(format!("evolve {} {seed}", path.display()).as_bytes())
}
