//! Writing a file so that readers see either the old content or the new, never half of it.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Distinguishes temporary files of concurrent writers within one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `contents` to a temporary file next to `path`, flushes it to disk, then renames it
/// over `path`. On failure returns the path that failed and the error; the temporary is removed.
pub(crate) fn write(path: &Path, contents: &[u8]) -> Result<(), (PathBuf, std::io::Error)> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    if name.is_empty() {
        return Err((
            path.to_path_buf(),
            std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"),
        ));
    }
    // Same folder as the target: a rename across file systems would not be atomic.
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let unique = COUNTER.fetch_add(1, Ordering::Relaxed);
    let temp = dir.join(format!(".{name}.{}-{unique}.tmp", std::process::id()));
    let result = write_and_sync(&temp, contents)
        .and_then(|()| fs::rename(&temp, path).map_err(|e| (path.to_path_buf(), e)));
    if result.is_err() {
        let _ = fs::remove_file(&temp);
    } else {
        sync_dir(&dir);
    }
    result
}

fn write_and_sync(temp: &Path, contents: &[u8]) -> Result<(), (PathBuf, std::io::Error)> {
    let fail = |e| (temp.to_path_buf(), e);
    let mut file = fs::File::create(temp).map_err(fail)?;
    file.write_all(contents).map_err(fail)?;
    file.sync_all().map_err(fail)
}

/// Makes the rename itself durable where the platform allows; failure only weakens durability.
fn sync_dir(dir: &Path) {
    #[cfg(unix)]
    if let Ok(d) = fs::File::open(dir) {
        let _ = d.sync_all();
    }
    #[cfg(not(unix))]
    let _ = dir;
}
