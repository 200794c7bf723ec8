//! `neatfield simulate`: an architecture from rest under fixed stimuli.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use controller::{Architecture, FieldStimulus};

use super::options::SimulationOptions;
use jobs::genome_source::load_genome;

/// Options of `neatfield simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Genome file in the neatfield format, or a built-in genome name.
    #[arg(long, value_name = "FILE|NAME")]
    pub genome: String,
    /// A stimulus FIELD:POS[:AMP[:SIGMA]] (defaults: amplitude 6, sigma 3); repeat for more.
    #[arg(long = "stimulus", value_name = "FIELD:POS[:AMP[:SIGMA]]")]
    pub stimuli: Vec<FieldStimulus>,
    /// Euler steps to run from rest.
    #[arg(long, default_value_t = 500)]
    pub steps: usize,
    /// Seed of the field noise.
    #[arg(long, default_value_t = 0, allow_hyphen_values = true, value_parser = super::options::parse_seed)]
    pub seed: u64,
    /// Print JSON: {"steps", "fields": [{"id", "u", "bumps"}]}.
    #[arg(long)]
    pub json: bool,
    /// Draw every field's final activation, threshold, resting level and bumps into this file
    /// (SVG if it ends in .svg, else PNG).
    #[arg(long, value_name = "FILE.png|FILE.svg")]
    pub plot: Option<PathBuf>,
    #[command(flatten)]
    pub simulation: SimulationOptions,
}

/// Runs the command.
pub fn run(args: Args) -> Result<()> {
    let genome = load_genome(&args.genome)?;
    let settings = args.simulation.settings()?;
    let mut arch = Architecture::new(&genome.architecture(), settings, args.seed)?;
    arch.place_stimuli(&args.stimuli)?;
    if args.steps > 100_000_000 {
        bail!("--steps {} is more than 100000000", args.steps);
    }
    arch.run(args.steps);
    if let Some(path) = &args.plot {
        let title = figures::fields::title(&args.genome, args.steps, args.seed, settings.noise);
        figures::fields::draw(&arch, &genome.interface, &title, path)
            .with_context(|| format!("cannot draw {}", path.display()))?;
    }
    if args.json {
        let report = evolution::field_text::fields_json(&arch, args.steps);
        println!("{}", serde_json::to_string(&report)?);
    } else {
        print!(
            "{}",
            evolution::field_text::fields_text(&arch, &genome.interface, args.steps, args.seed)
        );
    }
    Ok(())
}
