//! The figures of an experiment folder: the topologies of its successful champions, its
//! generations to success, and the figures of one of its runs with its champion's fields.

use std::path::{Path, PathBuf};

use evolution::study::{median, RunOutcome, RunState};

use crate::error::FigureError;
use crate::figure;
use crate::generations::GenerationsFigure;
use crate::run::draw_run;
use crate::situations::draw_situations;
use crate::topology::TopologyFigure;

/// The run whose species, fitness and champion's fields an experiment shows: `name`, else the successful run
/// nearest the median generations to success, else the first.
fn traced<'a>(runs: &'a [RunOutcome], name: Option<&str>) -> Result<&'a RunOutcome, FigureError> {
    if let Some(name) = name {
        return runs
            .iter()
            .find(|r| r.name == name)
            .ok_or_else(|| FigureError::NoRun {
                name: name.to_string(),
                runs: runs.iter().map(|r| r.name.clone()).collect(),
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
    chosen.or(runs.first()).ok_or(FigureError::NoRuns)
}

/// Draws the topology heat map, the distribution of generations to success, and the figures of
/// one run (`run`, or the one [`traced`] picks) with its champion's fields in the paper's
/// situations, into the experiment folder `dir`.
pub fn draw_experiment(
    dir: &Path,
    runs: &[RunOutcome],
    run: Option<&str>,
) -> Result<Vec<PathBuf>, FigureError> {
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
    let traced = traced(runs, run)?;
    files.extend(draw_run(traced, dir)?);
    files.extend(draw_situations(traced, dir)?);
    Ok(files)
}
