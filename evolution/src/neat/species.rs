//! Species: genomes grouped by the kernel-aware compatibility distance.

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::config::EvolutionConfig;
use crate::genome::Genome;
use crate::neat::distance::compatibility;

/// A species of the population.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Species {
    /// Identifier, unique within a run.
    pub id: u32,
    /// The genome new members are compared with.
    pub representative: Genome,
    /// Indices of this generation's members in the population.
    pub members: Vec<usize>,
    /// Generation the species was founded.
    pub created: usize,
    /// Species of the founder's parents, when known.
    pub parent: Option<u32>,
    /// Best fitness any member ever had.
    pub best_fitness: f64,
    /// Generation of the last improvement of `best_fitness`.
    pub last_improved: usize,
}

impl Species {
    /// Generations since the species last improved.
    pub fn stagnation(&self, generation: usize) -> usize {
        generation.saturating_sub(self.last_improved)
    }

    /// Age in generations.
    pub fn age(&self, generation: usize) -> usize {
        generation.saturating_sub(self.created)
    }
}

/// Assigns every genome to the first species whose representative is within `threshold`, or
/// founds a new one. Species keep their representative for the generation (paper); with the
/// `redraw_representatives` quirk a species' representative is re-drawn at random among its
/// members after each assignment (the authors' code). Empty species are removed. `parents[i]` is
/// the species genome i descends from, if known. Returns the species a genome joined, per genome.
#[allow(clippy::too_many_arguments)]
pub fn speciate(
    genomes: &[&Genome],
    parents: &[Option<u32>],
    species: &mut Vec<Species>,
    next_id: &mut u32,
    generation: usize,
    threshold: f64,
    config: &EvolutionConfig,
    rng: &mut impl Rng,
) -> Vec<u32> {
    for s in species.iter_mut() {
        s.members.clear();
    }
    let mut joined = Vec::with_capacity(genomes.len());
    for (i, genome) in genomes.iter().enumerate() {
        let found = species
            .iter()
            .position(|s| compatibility(&s.representative, genome, config) < threshold);
        let index = match found {
            Some(index) => index,
            None => {
                species.push(Species {
                    id: *next_id,
                    representative: (*genome).clone(),
                    members: Vec::new(),
                    created: generation,
                    parent: parents.get(i).copied().flatten(),
                    // Below any fitness (scores lie in [0, 1]) and, unlike -inf, representable in JSON checkpoints.
                    best_fitness: -1.0,
                    last_improved: generation,
                });
                *next_id += 1;
                species.len() - 1
            }
        };
        let s = &mut species[index];
        s.members.push(i);
        if config.quirks.redraw_representatives {
            let pick = s.members[rng.random_range(0..s.members.len())];
            s.representative = genomes[pick].clone();
        }
        joined.push(s.id);
    }
    species.retain(|s| !s.members.is_empty());
    joined
}

/// Chooses each species' representative for the next generation: a random member (classic NEAT).
pub fn choose_representatives(species: &mut [Species], genomes: &[&Genome], rng: &mut impl Rng) {
    for s in species.iter_mut() {
        if let Some(&pick) = s.members.get(rng.random_range(0..s.members.len().max(1))) {
            s.representative = genomes[pick].clone();
        }
    }
}
