//! `neatfield plot`: the figures of a run folder or an experiment folder, drawn from the folders
//! alone, each as PNG and SVG.

pub(crate) mod figure;
mod fitness;
mod generations;
mod species;
mod topology;

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use evolution::study::{
    is_run_folder, load_experiment, median, read_species, RunOutcome, RunState,
};

use fitness::FitnessFigure;
use generations::GenerationsFigure;
use species::SpeciesFigure;
use topology::TopologyFigure;

/// Options of `neatfield plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A run folder (draws species.png/svg 900x500 and fitness.png/svg 1100x500 into it) or an
    /// experiment folder (draws topology.png/svg 800x600, generations.png/svg 800x500, and the
    /// species and fitness figures of one run, into it).
    pub dir: PathBuf,
    /// Experiment folder: the run whose species and fitness are drawn (default: the successful
    /// run nearest the median generations, else the first).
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
        draw_run(&run, dir)?
    } else {
        let runs =
            load_experiment(dir).with_context(|| format!("cannot plot {}", dir.display()))?;
        draw_experiment(dir, &runs, args.run.as_deref())?
    };
    for f in files {
        println!("{}", f.display());
    }
    Ok(())
}

/// Draws the species stack plot and the fitness figure of `run` into `out`.
pub fn draw_run(run: &RunOutcome, out: &Path) -> Result<Vec<PathBuf>> {
    let species = read_species(&run.dir)?;
    let objectives: Vec<f64> = match &run.champion {
        Some(c) => c.fitness.objectives.clone(),
        None => run
            .records
            .last()
            .map(|r| r.best_objectives.clone())
            .unwrap_or_default(),
    };
    let names = run
        .objective_names
        .iter()
        .cloned()
        .chain((objectives.len()..).map(|i| format!("f{}", i + 1)));
    let state = match run.state {
        RunState::Succeeded => "success",
        RunState::Failed => "no success",
        RunState::Unfinished => "unfinished",
    };
    let heading = format!(
        "{} (seed {}, {state} after {} generations)",
        run.name, run.info.seed, run.generations
    );
    let mut files = figure::save(
        &SpeciesFigure {
            title: format!("Species sizes, {heading}"),
            records: species,
        },
        out,
        "species",
    )?;
    files.extend(figure::save(
        &FitnessFigure {
            title: format!("Fitness, {heading}"),
            records: run.records.clone(),
            objectives: names.zip(objectives).collect(),
            threshold: run.config.stop.objective_threshold,
        },
        out,
        "fitness",
    )?);
    Ok(files)
}

/// The run whose species and fitness an experiment shows: `name`, else the successful run
/// nearest the median generations to success, else the first.
fn traced<'a>(runs: &'a [RunOutcome], name: Option<&str>) -> Result<&'a RunOutcome> {
    if let Some(name) = name {
        return runs.iter().find(|r| r.name == name).with_context(|| {
            let names: Vec<&str> = runs.iter().map(|r| r.name.as_str()).collect();
            format!(
                "no run `{name}` in the experiment (runs: {})",
                names.join(", ")
            )
        });
    }
    let successful: Vec<&RunOutcome> = runs
        .iter()
        .filter(|r| r.state == RunState::Succeeded)
        .collect();
    let generations: Vec<f64> = successful.iter().map(|r| r.generations as f64).collect();
    let chosen = median(&generations).and_then(|m| {
        successful.iter().copied().min_by(|a, b| {
            (a.generations as f64 - m)
                .abs()
                .total_cmp(&(b.generations as f64 - m).abs())
        })
    });
    chosen
        .or(runs.first())
        .context("the experiment has no runs")
}

/// Draws the topology heat map, the distribution of generations to success and the figures of
/// one run (`run`, or the one [`traced`] picks) into the experiment folder `dir`.
pub fn draw_experiment(dir: &Path, runs: &[RunOutcome], run: Option<&str>) -> Result<Vec<PathBuf>> {
    let successful: Vec<&RunOutcome> = runs
        .iter()
        .filter(|r| r.state == RunState::Succeeded)
        .collect();
    let topologies: Vec<(usize, usize)> = successful
        .iter()
        .filter_map(|r| r.topology())
        .map(|t| (t.hidden_fields, t.enabled_couplings))
        .collect();
    let failed = runs.iter().filter(|r| r.state == RunState::Failed).count();
    let unfinished = runs
        .iter()
        .filter(|r| r.state == RunState::Unfinished)
        .count();
    let mut files = figure::save(
        &TopologyFigure {
            title: format!(
                "Topologies of {} successful champions (red: 1 hidden, 5 couplings)",
                topologies.len()
            ),
            topologies,
        },
        dir,
        "topology",
    )?;
    let mut title = format!(
        "Generations to success: {} of {} runs",
        successful.len(),
        runs.len()
    );
    if failed > 0 {
        title.push_str(&format!(", {failed} failed"));
    }
    if unfinished > 0 {
        title.push_str(&format!(", {unfinished} unfinished"));
    }
    files.extend(figure::save(
        &GenerationsFigure {
            title,
            generations: successful.iter().map(|r| r.generations).collect(),
            limit: runs
                .iter()
                .map(|r| r.config.population.generations)
                .max()
                .unwrap_or(1),
        },
        dir,
        "generations",
    )?);
    files.extend(draw_run(traced(runs, run)?, dir)?);
    Ok(files)
}
