//! Who reproduces and how much: fitness sharing, offspring allocation, stagnation, the plateau
//! rule, survivor selection and elitism.

use crate::config::EvolutionConfig;
use crate::neat::species::Species;

/// Offspring per species in proportion to `shares` (sum of adjusted fitness) among the eligible
/// species, rounded by largest remainder so the counts sum to exactly `total`. With no positive
/// share, the eligible species split `total` evenly.
pub fn allocate_offspring(shares: &[f64], eligible: &[bool], total: usize) -> Vec<usize> {
    let weights: Vec<f64> = shares
        .iter()
        .zip(eligible)
        .map(|(&s, &e)| {
            if e && s.is_finite() && s > 0.0 {
                s
            } else {
                0.0
            }
        })
        .collect();
    let sum: f64 = weights.iter().sum();
    let weights: Vec<f64> = if sum > 0.0 {
        weights
    } else {
        eligible
            .iter()
            .map(|&e| if e { 1.0 } else { 0.0 })
            .collect()
    };
    let sum: f64 = weights.iter().sum();
    if sum <= 0.0 {
        return vec![0; shares.len()];
    }
    let exact: Vec<f64> = weights.iter().map(|w| w / sum * total as f64).collect();
    let mut counts: Vec<usize> = exact.iter().map(|e| e.floor() as usize).collect();
    let mut left = total - counts.iter().sum::<usize>();
    let mut order: Vec<usize> = (0..exact.len()).filter(|&i| weights[i] > 0.0).collect();
    // Largest fractional part first; ties to the lower index, so the result is deterministic.
    order.sort_by(|&a, &b| {
        (exact[b] - exact[b].floor())
            .total_cmp(&(exact[a] - exact[a].floor()))
            .then(a.cmp(&b))
    });
    for &i in order.iter().cycle() {
        if left == 0 {
            break;
        }
        counts[i] += 1;
        left -= 1;
    }
    counts
}

/// Which species may reproduce this generation. A species that has not improved for
/// `stagnation_generations` gets no offspring; when the population's best has not improved for
/// `plateau_generations`, only the `plateau_species` best species reproduce. The species holding
/// the population's best genome is never dropped for stagnation (the paper is silent on losing its
/// best genome; classic NEAT protects it), and at least one species always reproduces.
pub fn eligible_species(
    species: &[Species],
    current_best: &[f64],
    generation: usize,
    population_stagnation: usize,
    config: &EvolutionConfig,
) -> Vec<bool> {
    let r = &config.reproduction;
    let mut ranked: Vec<usize> = (0..species.len()).collect();
    ranked.sort_by(|&a, &b| current_best[b].total_cmp(&current_best[a]).then(a.cmp(&b)));
    let mut eligible = vec![false; species.len()];
    if population_stagnation >= r.plateau_generations {
        for &i in ranked.iter().take(r.plateau_species.max(1)) {
            eligible[i] = true;
        }
    } else {
        for (i, s) in species.iter().enumerate() {
            eligible[i] = s.stagnation(generation) < r.stagnation_generations;
        }
        if let Some(&best) = ranked.first() {
            eligible[best] = true;
        }
    }
    eligible
}

/// How many of a species' `size` members (sorted best first) survive to be parents.
pub fn survivors(size: usize, config: &EvolutionConfig) -> usize {
    let keep = config.survival_fraction();
    ((size as f64 * keep).ceil() as usize).clamp(1, size.max(1))
}

/// The parents of a species' offspring: of its members ranked best first (`totals`, their
/// fitness, in the same order), the best `survival_fraction`, narrowed to those scoring above
/// `parent_floor` when at least two do. Returns how many of the ranked members breed.
pub fn parent_count(totals: &[f64], config: &EvolutionConfig) -> usize {
    let keep = survivors(totals.len(), config);
    match config.reproduction.parent_floor {
        Some(floor) => {
            let above = totals.iter().take_while(|&&t| t > floor).count();
            if above >= 2 {
                keep.min(above)
            } else {
                keep
            }
        }
        None => keep,
    }
}

/// Whether a species of `size` members has its champion (which `has_record` or not) copied
/// unchanged.
pub fn keeps_champion(size: usize, has_record: bool, config: &EvolutionConfig) -> bool {
    size > config.reproduction.elite_min_species_size
        || (has_record && config.reproduction.elite_with_record)
}
