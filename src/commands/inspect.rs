//! `neatfield inspect`: a genome's topology and parameters, or Graphviz DOT of its architecture.

use anyhow::Result;
use evolution::genome_text::{dot, table};

use jobs::genome_source::load_genome;

/// Options of `neatfield inspect`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Genome file, or a built-in genome name.
    pub genome: String,
    /// Print Graphviz DOT instead (fields as nodes, couplings as edges; disabled couplings dashed).
    #[arg(long)]
    pub dot: bool,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let genome = load_genome(&args.genome)?;
    if args.dot {
        print!("{}", dot(&genome));
    } else {
        print!("{}", table(&genome));
    }
    Ok(())
}
