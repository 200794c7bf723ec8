//! `neatfield plot`: the figures of a run folder or an experiment folder, drawn from the folders
//! alone, each as PNG and SVG.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use evolution::study::{is_run_folder, load_experiment, RunOutcome};

/// Options of `neatfield plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A run folder (draws species.png/svg 900x500 and fitness.png/svg 1100x500, 1300 wide and
    /// a row taller each for more than seven objectives, into it) or an experiment folder (draws topology.png/svg 800x600, generations.png/svg 800x500, the
    /// species and fitness figures of one run, and fields.png/svg: that run's champion.json
    /// simulated through the four situations of the paper's protocol (cooperative,
    /// complementary twice, inhibition), every field at the end of each, a column of 440 per
    /// situation and a row of 190 per field; noise seed: the one champion.json was scored
    /// with, else 0, into it).
    pub dir: PathBuf,
    /// Experiment folder: the run whose species, fitness and champion's fields are drawn
    /// (default: the successful run nearest the median generations, else the first).
    #[arg(long, value_name = "NAME")]
    pub run: Option<String>,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let dir = &args.dir;
    if !dir.is_dir() {
        bail!("{} is not a folder", dir.display());
    }
    let files = if is_run_folder(dir) {
        if args.run.is_some() {
            bail!(
                "--run is for experiment folders; {} is a run folder",
                dir.display()
            );
        }
        let run =
            RunOutcome::load(dir).with_context(|| format!("cannot plot {}", dir.display()))?;
        figures::draw_run(&run, dir)?
    } else {
        let runs =
            load_experiment(dir).with_context(|| format!("cannot plot {}", dir.display()))?;
        figures::draw_experiment(dir, &runs, args.run.as_deref())?
    };
    for f in files {
        println!("{}", f.display());
    }
    Ok(())
}
