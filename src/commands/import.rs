//! `neatfield import`: the authors' dnf-composer JSON into the neatfield genome format.

use std::path::PathBuf;

use anyhow::{Context, Result};

/// Options of `neatfield import`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A dnf-composer architecture file (a JSON array of elements).
    pub file: PathBuf,
    /// Where to write the genome (default: print it); an existing file is refused.
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// With -o: replace the file if it exists.
    #[arg(long, requires = "output")]
    pub force: bool,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    if let Some(path) = &args.output {
        logs::output::check(path, logs::output::Overwrite::from_force(args.force))?;
    }
    let text = std::fs::read_to_string(&args.file)
        .with_context(|| format!("cannot read {}", args.file.display()))?;
    let genome = evolution::import_composer(&text, &args.file.display().to_string())?;
    match &args.output {
        None => println!("{}", genome.to_json_pretty()),
        Some(path) => {
            genome.save(path)?;
            eprintln!(
                "wrote {} ({} fields, {} enabled couplings)",
                path.display(),
                genome.fields.len(),
                genome.enabled_count()
            );
        }
    }
    Ok(())
}
