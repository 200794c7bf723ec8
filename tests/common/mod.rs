//! Helpers shared by the command-line tests.

use std::process::{Command, Output};

/// Runs the `neatfield` binary from the repository root.
pub fn neatfield(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_neatfield"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run neatfield")
}

/// Unpacks the shipped embodied run of record (`docs/embodied-run/embodied-seed-1.tar.gz`) into
/// `dir` and gives its folder. Not every test binary that shares this module uses it.
#[allow(dead_code)]
pub fn shipped_embodied_run(dir: &std::path::Path) -> std::path::PathBuf {
    let tarball = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/docs/embodied-run/embodied-seed-1.tar.gz"
    );
    let untar = Command::new("tar")
        .arg("xzf")
        .arg(tarball)
        .arg("-C")
        .arg(dir)
        .output()
        .expect("run tar");
    assert!(
        untar.status.success(),
        "{}",
        String::from_utf8_lossy(&untar.stderr)
    );
    dir.join("X")
}
