//! Crossover of two genomes, genes aligned by their historical markings: couplings by
//! innovation number, fields by id (hidden ids are per split, see `innovation`).
//!
//! Matching couplings come from either parent at random; disjoint and excess couplings from the
//! fitter parent (equally fit: from both); field genes from the fitter parent (equally fit: the
//! union, matching ids from either at random), plus any field an inherited coupling needs, from
//! the parent that has it. The child never holds a duplicate pair or id (the later gene is
//! skipped), nor a coupling to a missing field, so valid parents give a valid child.

use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet};

use rand::Rng;
use serde_json::Map;

use crate::config::{CrossoverConfig, DisabledGenes};
use crate::genome::{CouplingGene, FieldGene, Genome, Role};
use crate::neat::draw::chance;

/// The child of `a` and `b` with the paper's inheritance rules ([`CrossoverConfig::default`]).
///
/// `crossover(g, f, g, f, rng)` is `g` (fields and couplings; the child's `extra` is empty, as a
/// parent's `fitness` or `meta` do not describe the child).
pub fn crossover(
    a: &Genome,
    fitness_a: f64,
    b: &Genome,
    fitness_b: f64,
    rng: &mut impl Rng,
) -> Genome {
    crossover_with(a, fitness_a, b, fitness_b, &CrossoverConfig::default(), rng)
}

/// The child of `a` and `b` under `config` (disabled-gene policy, equal-fitness rules).
pub fn crossover_with(
    a: &Genome,
    fitness_a: f64,
    b: &Genome,
    fitness_b: f64,
    config: &CrossoverConfig,
    rng: &mut impl Rng,
) -> Genome {
    let order = compare(fitness_a, fitness_b, config.equal_fitness_tolerance);
    let equal = order == Ordering::Equal;
    let (fit, other) = if order == Ordering::Less {
        (b, a)
    } else {
        (a, b)
    };
    let mut child = Child::new(fit, other);

    for f in &fit.fields {
        let gene = match other.field(f.id) {
            Some(g) if equal && rng.random::<bool>() => g,
            _ => f,
        };
        child.add_field(gene.clone());
    }

    let other_by_innovation: BTreeMap<u64, &CouplingGene> =
        other.couplings.iter().map(|c| (c.innovation, c)).collect();
    for c in &fit.couplings {
        match other_by_innovation.get(&c.innovation) {
            Some(&o) => {
                let (chosen, from) = if rng.random::<bool>() {
                    (c, fit)
                } else {
                    (o, other)
                };
                let disabled = !c.enabled || !o.enabled;
                let gene = with_flag(chosen, disabled, config, rng);
                child.add_coupling(gene, from);
            }
            None => {
                if !equal || chance(rng, config.equal_fitness_non_matching) {
                    let gene = with_flag(c, !c.enabled, config, rng);
                    child.add_coupling(gene, fit);
                }
            }
        }
    }

    if equal {
        for c in &other.couplings {
            if fit.coupling(c.innovation).is_none()
                && chance(rng, config.equal_fitness_non_matching)
            {
                let gene = with_flag(c, !c.enabled, config, rng);
                child.add_coupling(gene, other);
            }
        }
        for f in &other.fields {
            child.add_field(f.clone());
        }
    }
    child.genome
}

/// How `a` compares to `b` as fitness: equal within `tolerance`; NaN ranks below everything.
fn compare(a: f64, b: f64, tolerance: f64) -> Ordering {
    let key = |f: f64| if f.is_nan() { f64::NEG_INFINITY } else { f };
    let (a, b) = (key(a), key(b));
    if a == b || (a - b).abs() <= tolerance {
        Ordering::Equal
    } else if a > b {
        Ordering::Greater
    } else {
        Ordering::Less
    }
}

/// A copy of `gene` with the enabled flag the policy gives it; `disabled`: the gene is disabled
/// in a parent that has it.
fn with_flag(
    gene: &CouplingGene,
    disabled: bool,
    config: &CrossoverConfig,
    rng: &mut impl Rng,
) -> CouplingGene {
    let mut gene = gene.clone();
    if config.disabled_genes == DisabledGenes::NeatRule && disabled {
        gene.enabled = !chance(rng, config.disable_if_either_disabled);
    }
    gene
}

/// The child under construction, with what it holds already.
struct Child<'a> {
    genome: Genome,
    parents: [&'a Genome; 2],
    field_ids: BTreeSet<u32>,
    pairs: BTreeSet<(u32, u32)>,
    innovations: BTreeSet<u64>,
}

impl<'a> Child<'a> {
    fn new(fit: &'a Genome, other: &'a Genome) -> Self {
        Self {
            genome: Genome {
                fields: Vec::new(),
                couplings: Vec::new(),
                interface: fit.interface.clone(),
                extra: Map::new(),
            },
            parents: [fit, other],
            field_ids: BTreeSet::new(),
            pairs: BTreeSet::new(),
            innovations: BTreeSet::new(),
        }
    }

    /// Adds `field` unless a field with its id is there already.
    fn add_field(&mut self, field: FieldGene) {
        if self.field_ids.insert(field.id) {
            self.genome.fields.push(field);
        }
    }

    /// Adds `gene` (inherited from `from`) with any endpoint field it lacks, unless its pair or
    /// innovation is taken, or an endpoint is in neither parent, or it breaks the role rules.
    fn add_coupling(&mut self, gene: CouplingGene, from: &Genome) {
        let interface = &self.genome.interface;
        let roles_ok = gene.source != gene.target
            && interface
                .role_for_id(gene.source)
                .is_some_and(|r| r != Role::Output)
            && interface
                .role_for_id(gene.target)
                .is_some_and(|r| r != Role::Input);
        if !roles_ok
            || self.pairs.contains(&(gene.source, gene.target))
            || self.innovations.contains(&gene.innovation)
        {
            return;
        }
        let mut needed = Vec::new();
        for id in [gene.source, gene.target] {
            if self.field_ids.contains(&id) {
                continue;
            }
            // The parent the gene came from first: its field is the one the gene was made for.
            let found = std::iter::once(from)
                .chain(self.parents)
                .find_map(|p| p.field(id));
            match found {
                Some(f) => needed.push(f.clone()),
                None => return,
            }
        }
        for f in needed {
            self.add_field(f);
        }
        self.pairs.insert((gene.source, gene.target));
        self.innovations.insert(gene.innovation);
        self.genome.couplings.push(gene);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitness_comparison() {
        assert_eq!(compare(1.0, 1.0 + 1e-9, 1e-6), Ordering::Equal);
        assert_eq!(compare(0.5, 0.4, 1e-6), Ordering::Greater);
        assert_eq!(compare(f64::NAN, 0.0, 1e-6), Ordering::Less);
        assert_eq!(compare(f64::NAN, f64::NAN, 1e-6), Ordering::Equal);
        assert_eq!(compare(f64::INFINITY, f64::INFINITY, 0.0), Ordering::Equal);
    }
}
