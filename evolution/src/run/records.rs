//! What is recorded of every generation: generations.jsonl and species.jsonl lines.

use serde::{Deserialize, Serialize};

use crate::config::EvolutionConfig;
use crate::neat::population::Population;

/// One line of generations.jsonl.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerationRecord {
    /// Generation number (0 = initial population).
    pub generation: usize,
    /// Best total fitness of the generation.
    pub best_fitness: f64,
    /// Mean total fitness of the generation.
    pub mean_fitness: f64,
    /// Objectives of the generation's best member.
    pub best_objectives: Vec<f64>,
    /// Whether the run's stop rule holds after this generation: its champion meets it and passed
    /// any confirmation evaluations (so it is true only on the last generation of a successful
    /// run; a candidate that fails its confirmations does not count).
    pub success: bool,
    /// Number of species.
    pub species: usize,
    /// Size of each species, in species order.
    pub species_sizes: Vec<usize>,
    /// Age in generations of each species, in species order.
    pub species_ages: Vec<usize>,
    /// Hidden fields of the generation's best member.
    pub champion_hidden_fields: usize,
    /// Enabled couplings of the generation's best member.
    pub champion_enabled_couplings: usize,
    /// Evaluations run so far in the run.
    pub evaluations: u64,
    /// Seconds of wall time this generation took (the only field that differs between identical runs).
    pub wall_time_s: f64,
}

/// One line of species.jsonl.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeciesRecord {
    /// Generation number.
    pub generation: usize,
    /// Species id.
    pub id: u32,
    /// Members this generation.
    pub size: usize,
    /// Best total fitness of its members this generation.
    pub best_fitness: f64,
    /// Species its founder descends from, where known.
    pub parent: Option<u32>,
}

/// Records of a speciated generation.
pub fn record(
    population: &Population,
    config: &EvolutionConfig,
    wall_time_s: f64,
) -> (GenerationRecord, Vec<SpeciesRecord>) {
    let totals: Vec<f64> = population
        .members
        .iter()
        .map(|m| m.fitness.as_ref().map_or(0.0, |f| f.total))
        .collect();
    let best = population.best_index(config);
    let best_member = best.map(|i| &population.members[i]);
    let best_fitness = best_member.and_then(|m| m.fitness.as_ref());
    let generation = population.generation;
    let species: Vec<SpeciesRecord> = population
        .species
        .iter()
        .map(|s| SpeciesRecord {
            generation,
            id: s.id,
            size: s.members.len(),
            best_fitness: s.members.iter().map(|&i| totals[i]).fold(0.0, f64::max),
            parent: s.parent,
        })
        .collect();
    let record = GenerationRecord {
        generation,
        best_fitness: best_fitness.map_or(0.0, |f| f.total),
        mean_fitness: totals.iter().sum::<f64>() / totals.len().max(1) as f64,
        best_objectives: best_fitness
            .map(|f| f.objectives.clone())
            .unwrap_or_default(),
        success: population.succeeded(config),
        species: population.species.len(),
        species_sizes: population.species.iter().map(|s| s.members.len()).collect(),
        species_ages: population
            .species
            .iter()
            .map(|s| s.age(generation))
            .collect(),
        champion_hidden_fields: best_member.map_or(0, |m| m.genome.hidden_count()),
        champion_enabled_couplings: best_member.map_or(0, |m| m.genome.enabled_count()),
        evaluations: population.evaluations,
        wall_time_s,
    };
    (record, species)
}
