//! The generation loop: evaluate, speciate, record, checkpoint, reproduce, until the stop rule.

use std::time::Instant;

use crate::config::{EvolutionConfig, SelectionMode};
use crate::neat::population::{Evaluator, Population};
use crate::run::folder::{RunError, RunFolder};
use crate::run::front::{self, FRONT_FILE};
use crate::run::records::{self, GenerationRecord};

/// Runs `population` to the end, writing every generation to `folder` if given and reporting it
/// to `on_generation`. Resumes cleanly from a checkpointed (already speciated) population.
pub fn evolve(
    population: &mut Population,
    config: &EvolutionConfig,
    evaluator: &dyn Evaluator,
    folder: Option<&RunFolder>,
    mut on_generation: impl FnMut(&GenerationRecord, &Population),
) -> Result<(), RunError> {
    loop {
        let speciated = !population.members.is_empty()
            && population.members.iter().all(|m| m.species.is_some());
        if !speciated {
            let start = Instant::now();
            population.evaluate(evaluator);
            population.speciate(config);
            population.confirm_champion(evaluator, config);
            if let Some(message) = evaluator.failure() {
                return Err(RunError::Evaluation(message));
            }
            let (record, species) =
                records::record(population, config, start.elapsed().as_secs_f64());
            if let Some(folder) = folder {
                // Records first, checkpoint last: a kill in between replays this generation.
                folder.record(&record, &species)?;
                if config.selection.mode == SelectionMode::Pareto {
                    folder.append_line(FRONT_FILE, &front::record(population))?;
                }
                if let Some(champion) = &population.champion {
                    folder.write_champion(champion, population)?;
                }
                folder.checkpoint(population)?;
            }
            on_generation(&record, population);
        }
        if population.finished(config) {
            return Ok(());
        }
        population.reproduce(config);
    }
}
