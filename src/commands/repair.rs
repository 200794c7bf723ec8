//! `neatfield repair`: a recording cut by a crash written again as a finished MCAP file (with
//! its summary, statistics and indexes), for viewers that need them. Like `mcap recover`:
//! the input is only read, the output is a new file.

use std::path::PathBuf;

use anyhow::Result;
use logs::output::Overwrite;

/// Options of `neatfield repair`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The recording cut by a crash (it is only read).
    #[arg(value_name = "CUT.mcap")]
    pub file: PathBuf,
    /// Where to write the finished file (a new file).
    #[arg(short, long, value_name = "FIXED.mcap")]
    pub output: PathBuf,
    /// Replace the output file if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let overwrite = Overwrite::from_force(args.force);
    let done = logs::repair::repair(&args.file, &args.output, overwrite)?;
    eprintln!("{done}");
    Ok(())
}
