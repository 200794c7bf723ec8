//! `neatfield repair`: a recording cut by a crash written again as a finished MCAP file (with
//! its summary, statistics and indexes), for viewers that need them. Like `mcap recover`:
//! the input is only read, the output is a new file.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use logs::output::{self, Overwrite};
use logs::{Completeness, Recording};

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
    if same_file(&args.file, &args.output) {
        bail!(
            "{} is the recording being repaired: write the repaired file elsewhere (the cut file is kept as it is)",
            args.output.display()
        );
    }
    let overwrite = Overwrite::from_force(args.force);
    output::check(&args.output, overwrite)?;
    let recording = Recording::open(&args.file)?;
    let mut file = output::create(&args.output, overwrite)?;
    let written = file
        .write_all(recording.bytes())
        .and_then(|()| file.sync_all());
    if let Err(e) = written {
        // A half-written output is worse than none.
        let _ = std::fs::remove_file(&args.output);
        return Err(e).with_context(|| format!("cannot write {}", args.output.display()));
    }
    let size = recording.bytes().len();
    match &recording.completeness {
        Completeness::Cut(rec) => eprintln!(
            "repaired {} into {} ({size} bytes): recovered {} messages of the cut file ({} decisions); it ends at t = {:.3} s",
            args.file.display(),
            args.output.display(),
            rec.messages,
            recording.decisions.len(),
            rec.end_s()
        ),
        Completeness::Rebuilt(_) | Completeness::Finished => eprintln!(
            "{} is a finished file (it has its summary and index): copied it unchanged to {}",
            args.file.display(),
            args.output.display()
        ),
    }
    Ok(())
}

/// Whether two paths name the same file (the second may not exist yet).
fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}
