//! `neatfield simulate`: an architecture from rest under fixed stimuli.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use anyhow::{bail, Context, Result};
use controller::{Architecture, Stimulus};
use serde_json::json;

use super::options::SimulationOptions;
use crate::genome_source::load_genome;

/// A stimulus given on the command line as FIELD:POS[:AMP[:SIGMA]].
#[derive(Debug, Clone, Copy)]
pub struct StimulusArg {
    field: u32,
    stimulus: Stimulus,
}

impl FromStr for StimulusArg {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let parts: Vec<&str> = s.split(':').collect();
        if !(2..=4).contains(&parts.len()) {
            return Err(format!(
                "`{s}` is not FIELD:POS[:AMP[:SIGMA]] (for example 1:10 or 3:30:6:3)"
            ));
        }
        let field = parts[0]
            .parse::<u32>()
            .map_err(|_| format!("field id `{}` in `{s}` is not a whole number", parts[0]))?;
        let number = |i: usize, what: &str, default: f64| -> Result<f64, String> {
            match parts.get(i) {
                None => Ok(default),
                Some(text) => match text.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    _ => Err(format!("{what} `{text}` in `{s}` is not a finite number")),
                },
            }
        };
        let stimulus = Stimulus {
            position: number(1, "position", 0.0)?,
            amplitude: number(
                2,
                "amplitude",
                controller::stimulus::DEFAULT_STIMULUS_AMPLITUDE,
            )?,
            sigma: number(3, "sigma", controller::stimulus::DEFAULT_STIMULUS_SIGMA)?,
        };
        if stimulus.sigma <= 0.0 {
            return Err(format!("sigma in `{s}` must be positive"));
        }
        Ok(StimulusArg { field, stimulus })
    }
}

/// Options of `neatfield simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Genome file in the neatfield format, or a built-in genome name.
    #[arg(long, value_name = "FILE|NAME")]
    pub genome: String,
    /// A stimulus FIELD:POS[:AMP[:SIGMA]] (defaults: amplitude 6, sigma 3); repeat for more.
    #[arg(long = "stimulus", value_name = "FIELD:POS[:AMP[:SIGMA]]")]
    pub stimuli: Vec<StimulusArg>,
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
    let mut per_field: BTreeMap<usize, Vec<Stimulus>> = BTreeMap::new();
    let extent = settings.period();
    for s in &args.stimuli {
        let position = s.stimulus.position;
        // The field is periodic: a position past its end would silently land elsewhere.
        if !(0.0..=extent).contains(&position) {
            bail!(
                "--stimulus {}:{position}: the position is outside the field (0 to {extent}); the field is periodic, so it would act at {}",
                s.field,
                position.rem_euclid(extent)
            );
        }
        let index = arch.field_index(s.field).with_context(|| {
            format!(
                "--stimulus {}:{}: the genome has fields {:?}",
                s.field,
                s.stimulus.position,
                arch.field_ids()
            )
        })?;
        per_field.entry(index).or_default().push(s.stimulus);
    }
    for (index, stimuli) in &per_field {
        arch.set_stimuli(*index, stimuli)?;
    }
    if args.steps > 100_000_000 {
        bail!("--steps {} is more than 100000000", args.steps);
    }
    arch.run(args.steps);
    if let Some(path) = &args.plot {
        // A genome file is named by its file name: a long path would crowd the title.
        let genome_name = Path::new(&args.genome)
            .file_name()
            .map_or_else(|| args.genome.clone(), |n| n.to_string_lossy().into_owned());
        let title = format!(
            "Fields of {genome_name} after {} steps from rest (seed {}{})",
            args.steps,
            args.seed,
            if settings.noise { "" } else { ", no noise" }
        );
        figures::fields::draw(&arch, &genome.interface, &title, path)
            .with_context(|| format!("cannot draw {}", path.display()))?;
    }
    if args.json {
        let fields: Vec<_> = (0..arch.field_count())
            .map(|i| {
                json!({
                    "id": arch.field_ids()[i],
                    "u": arch.activation(i).iter().map(|&v| v as f64).collect::<Vec<f64>>(),
                    "bumps": arch.bumps(i),
                })
            })
            .collect();
        println!(
            "{}",
            serde_json::to_string(&json!({"steps": args.steps, "fields": fields}))?
        );
        return Ok(());
    }
    println!(
        "{} steps from rest, seed {}{}",
        args.steps,
        args.seed,
        if settings.noise { "" } else { ", no noise" }
    );
    for i in 0..arch.field_count() {
        let id = arch.field_ids()[i];
        let role = genome.interface.describe(id);
        let bumps = arch.bumps(i);
        let summary = if bumps.is_empty() {
            format!("no bump (max u {:.3})", arch.max_activation(i))
        } else {
            bumps
                .iter()
                .map(|b| {
                    format!(
                        "bump at {:.1} (amplitude {:.3}, width {:.0})",
                        b.centroid, b.amplitude, b.width
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        };
        println!("  nf{id} {role:<16} {summary}");
    }
    Ok(())
}
