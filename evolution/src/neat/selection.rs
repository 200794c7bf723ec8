//! What reproduction does with each species: how many offspring it gets, which members are
//! copied unchanged and which parent the offspring, and the fitness crossover compares parents
//! by. Scalar selection ranks members by their total fitness (the paper); Pareto selection
//! (`pareto_selection`) by their non-dominated front and crowding distance.

use crate::config::{EvolutionConfig, SelectionMode};
use crate::neat::pareto_selection;
use crate::neat::population::Population;
use crate::neat::reproduction::{
    allocate_offspring, eligible_species, keeps_champion, parent_count,
};

/// What one species gives the next generation.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeciesPlan {
    /// Members copied unchanged, in order.
    pub elites: Vec<usize>,
    /// The members its offspring are bred from (at least one).
    pub parents: Vec<usize>,
    /// Offspring bred, besides the elites.
    pub offspring: usize,
}

/// The plan of a whole generation's reproduction.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    /// One plan per species, in species order.
    pub species: Vec<SpeciesPlan>,
    /// What crossover compares two parents by, per member (higher is fitter).
    pub fitness: Vec<f64>,
}

/// The plan of `population`'s reproduction under the configured selection mode.
pub fn select(population: &Population, config: &EvolutionConfig) -> Selection {
    match config.selection.mode {
        SelectionMode::Scalar => scalar(population, config),
        SelectionMode::Pareto => pareto_selection::select(population, config),
    }
}

/// A member's total fitness (0 when not evaluated).
pub(crate) fn total(population: &Population, i: usize) -> f64 {
    population.members[i]
        .fitness
        .as_ref()
        .map_or(0.0, |f| f.total)
}

/// The paper's selection: members ranked by total fitness, offspring by fitness sharing, the
/// species champion and flawless members kept.
fn scalar(population: &Population, config: &EvolutionConfig) -> Selection {
    let generation = population.generation;
    let total = |i: usize| total(population, i);
    let mut ranked: Vec<Vec<usize>> = population
        .species
        .iter()
        .map(|s| s.members.clone())
        .collect();
    for members in &mut ranked {
        members.sort_by(|&a, &b| total(b).total_cmp(&total(a)).then(a.cmp(&b)));
    }
    // Fitness sharing: a species' share is the sum of its members' fitness divided by its size.
    let shares: Vec<f64> = ranked
        .iter()
        .map(|m| m.iter().map(|&i| total(i)).sum::<f64>() / m.len().max(1) as f64)
        .collect();
    let current_best: Vec<f64> = ranked
        .iter()
        .map(|m| m.first().map_or(0.0, |&i| total(i)))
        .collect();
    let eligible = eligible_species(
        &population.species,
        &current_best,
        generation,
        generation - population.last_improved,
        config,
    );
    let counts = allocate_offspring(&shares, &eligible, config.population.size);
    let species = ranked
        .iter()
        .zip(&counts)
        .map(|(members, &count)| {
            let elites = elites(population, members, count, config, |_| true);
            let totals: Vec<f64> = members.iter().map(|&i| total(i)).collect();
            SpeciesPlan {
                offspring: count - elites.len(),
                elites,
                parents: members[..parent_count(&totals, config)].to_vec(),
            }
        })
        .collect();
    Selection {
        species,
        fitness: (0..population.members.len()).map(total).collect(),
    }
}

/// The members of a species (`members`, best first) copied unchanged, at most `count`: its
/// best when the species keeps its champion, then up to `reproduction.clean_elites` further
/// members whose record of evidence is flawless (no genome twice); `admit` says who may be
/// an elite at all.
pub(crate) fn elites(
    population: &Population,
    members: &[usize],
    count: usize,
    config: &EvolutionConfig,
    admit: impl Fn(usize) -> bool,
) -> Vec<usize> {
    let member = |i: usize| &population.members[i];
    let mut elites: Vec<usize> = Vec::new();
    let Some((&best, rest)) = members.split_first() else {
        return elites;
    };
    let has_record = member(best)
        .fitness
        .as_ref()
        .is_some_and(|f| f.evidence.is_some());
    if count > 0 && admit(best) && keeps_champion(members.len(), has_record, config) {
        elites.push(best);
    }
    // Members right in every trial so far keep gathering evidence too: with the species
    // champion alone, flawless genomes behind it are lost before their records can grow
    // (docs/embodied-evolution.md, clean elites).
    let clean = rest.iter().copied().filter(|&i| {
        admit(i)
            && member(i)
                .fitness
                .as_ref()
                .and_then(|f| f.evidence)
                .is_some_and(|e| e.flawless())
    });
    let mut clean_kept = 0;
    for i in clean {
        if elites.len() == count || clean_kept == config.reproduction.clean_elites {
            break;
        }
        if elites.iter().any(|&e| member(e).genome == member(i).genome) {
            continue;
        }
        elites.push(i);
        clean_kept += 1;
    }
    elites
}
