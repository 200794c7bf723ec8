//! Mutation of a genome: the five genome-level mutations as independent trials, and the
//! structural operators. Every operator keeps a valid genome valid; one that cannot apply (no
//! enabled coupling to split, no free pair to connect) leaves the genome unchanged.

use std::collections::BTreeSet;

use rand::Rng;

use crate::config::EvolutionConfig;
use crate::genome::{CouplingGene, FieldGene, Genome, Role};
use crate::neat::draw::{self, chance, pick};
use crate::neat::innovation::InnovationTracker;

pub use crate::neat::perturb::{flip_sign, mutate_coupling_gene, mutate_field_gene, step_kernel};

/// What one call of [`mutate`] did, for statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MutationSummary {
    /// A coupling was toggled.
    pub toggled: bool,
    /// A coupling was split by a new hidden field.
    pub added_field: bool,
    /// Number of field genes mutated.
    pub fields_mutated: usize,
    /// A coupling was added.
    pub added_coupling: bool,
    /// Number of coupling genes mutated.
    pub couplings_mutated: usize,
}

/// Applies the genome-level mutations as independent trials, in the paper's order: toggle a
/// coupling, add a field, mutate field genes (each with `per_field_gene`), add a coupling,
/// mutate coupling genes (each with `per_coupling_gene`).
pub fn mutate(
    genome: &mut Genome,
    config: &EvolutionConfig,
    innovations: &mut InnovationTracker,
    rng: &mut impl Rng,
) -> MutationSummary {
    let m = &config.mutation;
    let mut done = MutationSummary::default();
    if chance(rng, m.toggle) {
        done.toggled = toggle_coupling(genome, rng);
    }
    if chance(rng, m.add_field) {
        done.added_field = add_field(genome, config, innovations, rng);
    }
    if chance(rng, m.mutate_fields) {
        for field in &mut genome.fields {
            if chance(rng, m.per_field_gene) {
                mutate_field_gene(field, config, rng);
                done.fields_mutated += 1;
            }
        }
    }
    if chance(rng, m.add_coupling) {
        done.added_coupling = add_coupling(genome, config, innovations, rng);
    }
    if chance(rng, m.mutate_couplings) {
        for coupling in &mut genome.couplings {
            if chance(rng, m.per_coupling_gene) {
                mutate_coupling_gene(coupling, config, rng);
                done.couplings_mutated += 1;
            }
        }
    }
    done
}

/// Flips the enabled flag of one random coupling (enabled or not); false when there is none.
///
/// Re-enabling can never break validity: every rule a genome obeys holds for disabled couplings
/// too (their endpoints exist, their pair is unique).
pub fn toggle_coupling(genome: &mut Genome, rng: &mut impl Rng) -> bool {
    let Some(i) = pick(rng, genome.couplings.len()) else {
        return false;
    };
    let c = &mut genome.couplings[i];
    c.enabled = !c.enabled;
    true
}

/// Splits one random enabled coupling i -> j: disables it, adds a hidden field, i -> new with
/// the configured input kernel and new -> j with the disabled coupling's kernel; false when no
/// coupling is enabled.
///
/// The new field takes the id the tracker gives this split in this generation (so the same
/// split in two genomes makes the same field), and the standard parameters of `add_field`
/// (quirk `add_field_copies_source`: field i's parameters).
pub fn add_field(
    genome: &mut Genome,
    config: &EvolutionConfig,
    innovations: &mut InnovationTracker,
    rng: &mut impl Rng,
) -> bool {
    let enabled: Vec<usize> = (0..genome.couplings.len())
        .filter(|&i| genome.couplings[i].enabled)
        .collect();
    let Some(k) = pick(rng, enabled.len()) else {
        return false;
    };
    let index = enabled[k];
    let split = genome.couplings[index].clone();
    let Some(id) = new_hidden_id(genome, innovations, split.innovation) else {
        return false;
    };
    let field = new_field(genome, config, id, split.source);
    genome.couplings[index].enabled = false;
    genome.fields.push(field);
    push_coupling(
        genome,
        innovations,
        split.source,
        id,
        config.add_field.input_kernel,
    );
    push_coupling(genome, innovations, id, split.target, split.kernel);
    true
}

/// Adds a coupling between a random free pair (source input or hidden, target hidden or output,
/// no coupling between them yet, enabled or not) with a newly drawn kernel; false when every
/// pair is taken.
///
/// Every free pair is equally likely (the authors' code drew one source and one target and gave
/// up when that pair was taken, which makes the mutation rarer in dense genomes).
pub fn add_coupling(
    genome: &mut Genome,
    config: &EvolutionConfig,
    innovations: &mut InnovationTracker,
    rng: &mut impl Rng,
) -> bool {
    let free = free_pairs(genome);
    let Some(k) = pick(rng, free.len()) else {
        return false;
    };
    let (source, target) = free[k];
    let kernel = draw::coupling_kernel(config, rng);
    push_coupling(genome, innovations, source, target, kernel);
    true
}

/// Every (source, target) pair a new coupling may join, in genome order.
pub fn free_pairs(genome: &Genome) -> Vec<(u32, u32)> {
    let taken: BTreeSet<(u32, u32)> = genome
        .couplings
        .iter()
        .map(|c| (c.source, c.target))
        .collect();
    let sources = genome
        .fields
        .iter()
        .filter(|f| matches!(f.role, Role::Input | Role::Hidden));
    let mut free = Vec::new();
    for s in sources {
        for t in genome
            .fields
            .iter()
            .filter(|f| matches!(f.role, Role::Hidden | Role::Output))
        {
            if s.id != t.id && !taken.contains(&(s.id, t.id)) {
                free.push((s.id, t.id));
            }
        }
    }
    free
}

/// The id for the field of `split`: the tracker's, or a fresh one if this genome already uses it
/// (it can only when a genome is mutated twice in a generation or came from elsewhere).
fn new_hidden_id(genome: &Genome, innovations: &mut InnovationTracker, split: u64) -> Option<u32> {
    let mut id = innovations.hidden_field(split);
    // A tracker read from a damaged checkpoint could hand out a port's id or 0.
    if id < genome.interface.first_hidden() {
        innovations.observe(genome);
        id = innovations.fresh_hidden_field();
    }
    // Fresh ids only grow, so at most one per field in the genome can clash.
    for _ in 0..=genome.fields.len() {
        if genome.field(id).is_none() {
            return Some(id);
        }
        id = innovations.fresh_hidden_field();
    }
    None
}

/// The new hidden field: standard parameters, or (quirk) a copy of `source`'s.
fn new_field(genome: &Genome, config: &EvolutionConfig, id: u32, source: u32) -> FieldGene {
    let copied = config
        .quirks
        .add_field_copies_source
        .then(|| genome.field(source))
        .flatten();
    match copied {
        Some(f) => FieldGene {
            id,
            role: Role::Hidden,
            ..f.clone()
        },
        None => {
            let a = &config.add_field;
            FieldGene {
                id,
                role: Role::Hidden,
                tau: a.tau,
                h: a.h,
                beta: config.new_genome.beta,
                kernel: a.self_kernel,
            }
        }
    }
}

/// Appends an enabled coupling `source -> target` numbered by the tracker (a fresh number if
/// this genome already holds the tracker's, which only a foreign genome can).
fn push_coupling(
    genome: &mut Genome,
    innovations: &mut InnovationTracker,
    source: u32,
    target: u32,
    kernel: controller::KernelSpec,
) {
    let mut innovation = innovations.number(source, target);
    for _ in 0..=genome.couplings.len() {
        if genome.coupling(innovation).is_none() {
            break;
        }
        innovation = innovations.fresh_number();
    }
    genome.couplings.push(CouplingGene {
        innovation,
        source,
        target,
        enabled: true,
        kernel,
    });
}
