//! The figures of one run folder: its species stack plot and its fitness figure, the
//! objectives named by what the run's protocol asks for.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use evolution::genome::Interface;
use evolution::study::{read_species, RunOutcome, RunState, PROTOCOL_FILE};
use scenarios::protocol::{Check, CheckKind, Protocol};

use crate::error::FigureError;
use crate::figure;
use crate::fitness::{FitnessFigure, Objective};
use crate::species::SpeciesFigure;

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

/// Draws the species stack plot and the fitness figure of `run` into `out`.
pub fn draw_run(run: &RunOutcome, out: &Path) -> Result<Vec<PathBuf>, FigureError> {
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
            embodied: run.info.fitness.is_embodied(),
        },
        out,
        "fitness",
    )?);
    files.extend(crate::front::draw(run, out)?);
    Ok(files)
}

/// What each objective of `run` asks for, by objective name: from the checks of the protocol
/// the run kept (else the built-in protocol it names), and the two objectives of an embodied
/// run. Names the folder does not explain are left bare.
pub(crate) fn objective_meanings(run: &RunOutcome) -> HashMap<String, String> {
    let kept = run.dir.join(PROTOCOL_FILE);
    let protocol = if kept.is_file() {
        Protocol::load(&kept).ok()
    } else {
        Protocol::builtin(&run.info.protocol).ok()
    };
    // The run's fields are named by its champion's interface (the default before a champion).
    let interface = run
        .champion
        .as_ref()
        .map(|c| c.genome.interface.clone())
        .unwrap_or_default();
    let mut meanings: HashMap<String, String> = protocol
        .iter()
        .flat_map(|p| &p.phases)
        .flat_map(|phase| {
            phase
                .checks
                .iter()
                .filter(|c| is_terse(&c.name))
                .map(|c| (c.name.clone(), check_meaning(&interface, &phase.name, c)))
        })
        .collect();
    if run.info.fitness.is_embodied() {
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
fn check_meaning(interface: &Interface, phase: &str, check: &Check) -> String {
    let role = interface.describe(check.field);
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
