//! `neatfield plot`: the figures of a run folder or an experiment folder, drawn from the folders
//! alone, each as PNG and SVG.

pub(crate) mod figure;
mod fitness;
mod front;
mod generations;
mod species;
mod topology;

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use std::collections::HashMap;

use evolution::study::{
    is_run_folder, load_experiment, median, read_species, RunOutcome, RunState, PROTOCOL_FILE,
};
use scenarios::protocol::{Check, CheckKind, Protocol};

use fitness::{FitnessFigure, Objective};
use generations::GenerationsFigure;
use species::SpeciesFigure;
use topology::TopologyFigure;

/// `RunInfo::fitness` of an embodied run.
const EMBODIED: &str = "embodied";

/// The objectives an embodied run adds after the protocol's, and what they mean.
const EMBODIED_OBJECTIVES: [(&str, &str); 2] = [
    ("embodied", "mean episode score"),
    (
        "episodes_right",
        "1 once the record of episodes is flawless or credible",
    ),
];

/// Most words in an objective name that is a code, not a description.
const TERSE_WORDS: usize = 2;

/// Fewest letters in a phase's tag ("cooperative") for it to say which response is checked
/// (a tag like "3a" is a number).
const TAG_LETTERS: usize = 3;

/// Options of `neatfield plot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A run folder (draws species.png/svg 900x500 and fitness.png/svg 1100x500, 1300 wide and
    /// a row taller each for more than seven objectives, into it) or an experiment folder (draws topology.png/svg 800x600, generations.png/svg 800x500, and the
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
    let values: Vec<f64> = match &run.champion {
        Some(c) => c.fitness.objectives.clone(),
        None => run
            .records
            .last()
            .map(|r| r.best_objectives.clone())
            .unwrap_or_default(),
    };
    let meanings = objective_meanings(run);
    let objectives = values
        .iter()
        .enumerate()
        .map(|(i, &value)| {
            let name = run
                .objective_names
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("f{}", i + 1));
            Objective {
                meaning: meanings.get(&name).cloned(),
                name,
                value,
            }
        })
        .collect();
    let state = match run.state {
        RunState::Succeeded => "success",
        RunState::Failed => "no success",
        RunState::Unfinished => "unfinished",
    };
    let heading = format!(
        "{} ({} fitness, seed {}, {state} after {} generations)",
        run.name, run.info.fitness, run.info.seed, run.generations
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
            objectives,
            champion_generation: run.champion.as_ref().map(|c| c.generation),
            threshold: run.config.stop.objective_threshold,
            rule: run.config.stop.rule,
            embodied: run.info.fitness == EMBODIED,
        },
        out,
        "fitness",
    )?);
    files.extend(front::draw(run, out)?);
    Ok(files)
}

/// What each objective of `run` asks for, by objective name: from the checks of the protocol
/// the run kept (else the built-in protocol it names), and the two objectives of an embodied
/// run. Names the folder does not explain are left bare.
fn objective_meanings(run: &RunOutcome) -> HashMap<String, String> {
    let kept = run.dir.join(PROTOCOL_FILE);
    let protocol = if kept.is_file() {
        Protocol::load(&kept).ok()
    } else {
        Protocol::builtin(&run.info.protocol).ok()
    };
    let mut meanings: HashMap<String, String> = protocol
        .iter()
        .flat_map(|p| &p.phases)
        .flat_map(|phase| {
            phase
                .checks
                .iter()
                .filter(|c| is_terse(&c.name))
                .map(move |c| (c.name.clone(), check_meaning(&phase.name, c)))
        })
        .collect();
    if run.info.fitness == EMBODIED {
        for (name, meaning) in EMBODIED_OBJECTIVES {
            meanings.insert(name.to_string(), meaning.to_string());
        }
    }
    meanings
}

/// Whether an objective's name is a code ("f1", "L2 f5") that needs its meaning beside it,
/// rather than words already ("small objects at rest").
fn is_terse(name: &str) -> bool {
    !name.contains(':') && name.split_whitespace().count() <= TERSE_WORDS
}

/// A check in words: the field, what it must show, and the response of its phase, as in
/// "robot action: bump at 30 (cooperative)".
fn check_meaning(phase: &str, check: &Check) -> String {
    let role = evolution::genome::ids::describe(check.field);
    let field = role
        .strip_prefix("input: ")
        .or_else(|| role.strip_prefix("output: "))
        .map_or_else(|| format!("nf{} {role}", check.field), str::to_string);
    let at: Vec<String> = check.at.iter().map(|a| format!("{a}")).collect();
    let listed = |joint: &str| match at.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [rest @ .., last] => format!("{} {joint} {last}", rest.join(", ")),
    };
    let what = match check.kind {
        CheckKind::Bumps if at.len() == 1 => format!("bump at {}", listed("and")),
        CheckKind::Bumps => format!("bumps at {}", listed("and")),
        CheckKind::OneOf => format!("one bump, at {}", listed("or")),
        CheckKind::NoBump => "no bump".to_string(),
        CheckKind::Trough => format!("trough at {}", listed("and")),
        CheckKind::AtRest => "at rest".to_string(),
    };
    // The response is the phase name before its colon, less the check's own prefix ("L1").
    let prefix = check.name.rsplit_once(' ').map(|(p, _)| p);
    let response = phase.split(':').next().unwrap_or(phase).trim();
    let response = prefix
        .and_then(|p| response.strip_prefix(p))
        .unwrap_or(response)
        .trim();
    if response.chars().filter(|c| c.is_alphabetic()).count() < TAG_LETTERS {
        format!("{field}: {what}")
    } else {
        format!("{field}: {what} ({response})")
    }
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
            title: format!("Topologies of {} successful champions", topologies.len()),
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
            runs: runs.len(),
        },
        dir,
        "generations",
    )?);
    files.extend(draw_run(traced(runs, run)?, dir)?);
    Ok(files)
}
