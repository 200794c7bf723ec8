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
