//! One line of an embodied run's `embodied.jsonl`: what a generation's embodied evaluation cost
//! (genomes, episodes, seconds) and how far its champion's record is from the stop rule.

use std::path::Path;

use evolution::neat::population::Population;
use serde::{Deserialize, Serialize};

use crate::evaluator::EmbodiedCounts;

/// A generation's line of `embodied.jsonl`. Read leniently: a key an older run did not write
/// reads as 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct EmbodiedRecord {
    /// The generation.
    pub generation: usize,
    /// Genomes evaluated.
    pub genomes: usize,
    /// Genomes that ran episodes.
    pub embodied: usize,
    /// Genomes that ran none.
    pub saved: usize,
    /// Genomes that passed the pre-filter but were beyond the generation's share.
    pub beyond_share: usize,
    /// Episodes run (those of confirmations included).
    pub episodes: usize,
    /// Of them, the episodes of stop candidates' confirmations.
    pub confirmation_episodes: usize,
    /// Batches of episodes handed to the runner in selection (its stages).
    pub episode_batches: usize,
    /// ... in confirmations.
    pub confirmation_batches: usize,
    /// Episodes run ahead of their stage that no record read (only on a runner wider than
    /// the stages; 0 is not written).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub episodes_ahead_unused: usize,
    /// Wall time in the abstract stage of selection, s.
    pub abstract_s: f64,
    /// Wall time in the episodes of selection, s.
    pub episodes_s: f64,
    /// Wall time in confirmations, s.
    pub confirmations_s: f64,
    /// Episodes in the champion's pooled record, when it has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub champion_episodes: Option<u64>,
    /// Of them, the right ones.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub champion_right: Option<u64>,
    /// Whether the champion passed its confirmations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub champion_confirmed: Option<bool>,
}

impl EmbodiedRecord {
    /// The record of `generation` from the evaluator's counts and the population after it. The
    /// champion's pooled record shows how far the run is from its stop rule, which asks for a
    /// credible record, not one lucky evaluation.
    pub fn of(generation: usize, counts: &EmbodiedCounts, population: &Population) -> Self {
        let champion = population
            .champion
            .as_ref()
            .and_then(|c| c.fitness.evidence.map(|e| (e, c.confirmed)));
        EmbodiedRecord {
            generation,
            genomes: counts.genomes,
            embodied: counts.embodied,
            saved: counts.saved,
            beyond_share: counts.beyond_share,
            episodes: counts.episodes,
            confirmation_episodes: counts.confirmation_episodes,
            episode_batches: counts.episode_batches,
            confirmation_batches: counts.confirmation_batches,
            episodes_ahead_unused: counts.episodes_ahead_unused,
            abstract_s: counts.abstract_s,
            episodes_s: counts.episodes_s,
            confirmations_s: counts.confirmations_s,
            champion_episodes: champion.map(|(e, _)| e.trials),
            champion_right: champion.map(|(e, _)| e.successes),
            champion_confirmed: champion.map(|(_, confirmed)| confirmed),
        }
    }
}

/// The counts of every generation in an embodied run's `embodied.jsonl`, summed (seconds aside);
/// a missing file or a line that is not a record counts nothing.
pub fn embodied_totals(path: &Path) -> EmbodiedCounts {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    text.lines()
        .filter_map(|l| serde_json::from_str::<EmbodiedRecord>(l).ok())
        .fold(EmbodiedCounts::default(), |mut totals, r| {
            totals.genomes += r.genomes;
            totals.embodied += r.embodied;
            totals.saved += r.saved;
            totals.beyond_share += r.beyond_share;
            totals.episodes += r.episodes;
            totals.confirmation_episodes += r.confirmation_episodes;
            totals.episode_batches += r.episode_batches;
            totals.confirmation_batches += r.confirmation_batches;
            totals.episodes_ahead_unused += r.episodes_ahead_unused;
            totals
        })
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}
