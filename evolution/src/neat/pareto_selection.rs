//! Pareto selection inside NEAT's species (docs/pareto.md). The whole generation is sorted
//! into non-dominated fronts over `Fitness::objectives` (or the evaluator's [`ParetoPoint`](crate::neat::population::ParetoPoint)s,
//! tier by tier), with crowding distances within each front ([`ParetoRanking`]); then, species
//! by species:
//!
//! - members rank by (front, crowding distance, index), NSGA-II's crowded comparison;
//! - a species' share of offspring is its members' mean front score (1 on the first front,
//!   falling linearly to 1 / fronts on the last): NEAT's fitness sharing with the front score
//!   in place of the total, so every eligible species keeps a positive share;
//! - its parents are its best `survival_fraction` by that rank (narrowed by `parent_floor` to
//!   those scoring above it by total, as in scalar runs);
//! - its elites are first-front members only, within the counts of scalar runs (the champion
//!   slot, then flawless members);
//! - crossover counts two parents on the same front equally fit;
//! - a species holding a first-front member is never dropped for stagnation, and on a plateau
//!   the species of highest share reproduce.
//!
//! Stagnation, plateau, champion and stop rule stay measured by the total, as in scalar runs.

use crate::config::EvolutionConfig;
use crate::neat::pareto::ParetoRanking;
use crate::neat::population::{Fitness, Population};
use crate::neat::reproduction::{allocate_offspring, survivors};
use crate::neat::selection::{elites, total, Selection, SpeciesPlan};

/// `parent_floor` narrows the parents only when at least this many score above it (as in
/// scalar runs: crossover needs two).
const PARENTS_ABOVE_FLOOR: usize = 2;

/// The objective vectors Pareto selection ranks, in member order: a member's
/// [`ParetoPoint`](crate::neat::population::ParetoPoint)'s objectives when its evaluator gave one, else its `objectives` (empty
/// when not evaluated).
pub fn objectives(population: &Population) -> Vec<Vec<f64>> {
    population
        .members
        .iter()
        .map(|m| match &m.fitness {
            Some(Fitness {
                pareto: Some(point),
                ..
            }) => point.objectives.clone(),
            Some(f) => f.objectives.clone(),
            None => Vec::new(),
        })
        .collect()
}

/// Each member's Pareto tier (0 without a [`ParetoPoint`](crate::neat::population::ParetoPoint)).
pub fn tiers(population: &Population) -> Vec<u32> {
    population
        .members
        .iter()
        .map(|m| {
            m.fitness
                .as_ref()
                .and_then(|f| f.pareto.as_ref())
                .map_or(0, |p| p.tier)
        })
        .collect()
}

/// The Pareto ranking of `population`'s members.
pub fn ranking(population: &Population) -> ParetoRanking {
    ParetoRanking::tiered(&objectives(population), &tiers(population))
}

/// The plan of `population`'s reproduction under Pareto selection.
pub fn select(population: &Population, config: &EvolutionConfig) -> Selection {
    let ranking = ranking(population);
    let mut ranked: Vec<Vec<usize>> = population
        .species
        .iter()
        .map(|s| s.members.clone())
        .collect();
    for members in &mut ranked {
        members.sort_by(|&a, &b| ranking.order(a, b));
    }
    let shares: Vec<f64> = ranked
        .iter()
        .map(|m| m.iter().map(|&i| ranking.score(i)).sum::<f64>() / m.len().max(1) as f64)
        .collect();
    let eligible = eligible(population, &ranked, &shares, &ranking, config);
    let counts = allocate_offspring(&shares, &eligible, config.population.size);
    let species = ranked
        .iter()
        .zip(&counts)
        .map(|(members, &count)| {
            let elites = elites(population, members, count, config, |i| {
                ranking.first_front(i)
            });
            SpeciesPlan {
                offspring: count - elites.len(),
                elites,
                parents: parents(population, members, config),
            }
        })
        .collect();
    Selection {
        species,
        fitness: (0..population.members.len())
            .map(|i| ranking.score(i))
            .collect(),
    }
}

/// Which species may reproduce: those not stagnant (by total, as in scalar runs) and those
/// holding a first-front member; on a plateau of the population's best total, only the
/// `plateau_species` of highest share (ties: the first). At least one species reproduces.
fn eligible(
    population: &Population,
    ranked: &[Vec<usize>],
    shares: &[f64],
    ranking: &ParetoRanking,
    config: &EvolutionConfig,
) -> Vec<bool> {
    let r = &config.reproduction;
    let generation = population.generation;
    let mut order: Vec<usize> = (0..ranked.len()).collect();
    order.sort_by(|&a, &b| shares[b].total_cmp(&shares[a]).then(a.cmp(&b)));
    let mut eligible = vec![false; ranked.len()];
    if generation - population.last_improved >= r.plateau_generations {
        for &i in order.iter().take(r.plateau_species.max(1)) {
            eligible[i] = true;
        }
    } else {
        for (i, (s, members)) in population.species.iter().zip(ranked).enumerate() {
            eligible[i] = s.stagnation(generation) < r.stagnation_generations
                || members.iter().any(|&m| ranking.first_front(m));
        }
        if let Some(&best) = order.first() {
            eligible[best] = true;
        }
    }
    eligible
}

/// The parents of a species whose members are ranked best first: the best `survival_fraction`
/// of them, narrowed (in rank order) to those scoring above `parent_floor` by total when at
/// least two do.
fn parents(population: &Population, members: &[usize], config: &EvolutionConfig) -> Vec<usize> {
    let keep = survivors(members.len(), config);
    if let Some(floor) = config.reproduction.parent_floor {
        let above: Vec<usize> = members
            .iter()
            .copied()
            .filter(|&i| total(population, i) > floor)
            .collect();
        if above.len() >= PARENTS_ABOVE_FLOOR {
            return above[..keep.min(above.len())].to_vec();
        }
    }
    members[..keep.min(members.len())].to_vec()
}
