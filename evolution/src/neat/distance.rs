//! The compatibility distance of the paper (eq. 5 and 6):
//! delta = c_e E / N + c_d D / N + c_k K, K = c_a sum |dA| + c_w sum |dsigma|.
//!
//! What is counted (our reading of the paper, which says "genes"):
//! - E (excess) and D (disjoint) count coupling genes by innovation number, enabled or not, as
//!   in NEAT: excess genes lie beyond the other genome's largest innovation number. Field genes
//!   are not counted in E or D: a hidden field only one genome has always brings couplings only
//!   that genome has, which are counted already.
//! - K sums over matching genes of both kinds: coupling genes with the same innovation number,
//!   and field genes with the same id (their self-kernels). A is `KernelSpec::amplitude` (A, or
//!   A_exc; signed for couplings) and sigma `KernelSpec::width` (sigma, or sigma_exc).
//! - N is the number of genes (fields plus couplings) of the larger genome, 1 when that is below
//!   `small_genome_genes`.
//!
//! Quirk `distance_counts_couplings_only` (the authors' code): N counts coupling genes only and
//! is 1 below 20, K sums over couplings only, and the whole sum (K included) is divided by N.

use std::collections::BTreeMap;

use controller::KernelSpec;

use crate::config::{EvolutionConfig, CODE_SMALL_GENOME_COUPLINGS};
use crate::genome::Genome;

/// How the genes of two genomes line up.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GeneComparison {
    /// Coupling genes present in one genome only, beyond the other's largest innovation number.
    pub excess: usize,
    /// Coupling genes present in one genome only, within the other's innovation range.
    pub disjoint: usize,
    /// Coupling genes with the same innovation number in both.
    pub matching_couplings: usize,
    /// Sum of |dA| over matching coupling genes.
    pub coupling_amplitude: f64,
    /// Sum of |dsigma| over matching coupling genes.
    pub coupling_width: f64,
    /// Field genes with the same id in both.
    pub matching_fields: usize,
    /// Sum of |dA| over the self-kernels of matching field genes.
    pub field_amplitude: f64,
    /// Sum of |dsigma| over the self-kernels of matching field genes.
    pub field_width: f64,
}

/// The compatibility distance between `a` and `b`: symmetric, zero for equal genomes.
pub fn compatibility(a: &Genome, b: &Genome, config: &EvolutionConfig) -> f64 {
    let s = &config.speciation;
    let g = compare_genes(a, b);
    let (e, d) = (g.excess as f64, g.disjoint as f64);
    if config.quirks.distance_counts_couplings_only {
        let n = a.couplings.len().max(b.couplings.len());
        let n = if n < CODE_SMALL_GENOME_COUPLINGS {
            1
        } else {
            n
        } as f64;
        let k = s.c_amplitude * g.coupling_amplitude + s.c_width * g.coupling_width;
        (s.c_excess * e + s.c_disjoint * d + s.c_kernel * k) / n
    } else {
        let size = |x: &Genome| x.fields.len() + x.couplings.len();
        let n = size(a).max(size(b));
        let n = if n < s.small_genome_genes { 1 } else { n } as f64;
        let k = s.c_amplitude * (g.coupling_amplitude + g.field_amplitude)
            + s.c_width * (g.coupling_width + g.field_width);
        s.c_excess * e / n + s.c_disjoint * d / n + s.c_kernel * k
    }
}

/// Lines up the genes of `a` and `b`; every sum runs in innovation or id order, so swapping
/// the genomes gives exactly the same numbers.
pub fn compare_genes(a: &Genome, b: &Genome) -> GeneComparison {
    let mut g = GeneComparison::default();
    let ca: BTreeMap<u64, &KernelSpec> = a
        .couplings
        .iter()
        .map(|c| (c.innovation, &c.kernel))
        .collect();
    let cb: BTreeMap<u64, &KernelSpec> = b
        .couplings
        .iter()
        .map(|c| (c.innovation, &c.kernel))
        .collect();
    let (max_a, max_b) = (ca.keys().next_back(), cb.keys().next_back());
    let mut innovations: Vec<u64> = ca.keys().chain(cb.keys()).copied().collect();
    innovations.sort_unstable();
    innovations.dedup();
    for n in innovations {
        match (ca.get(&n), cb.get(&n)) {
            (Some(x), Some(y)) => {
                g.matching_couplings += 1;
                g.coupling_amplitude += (x.amplitude() - y.amplitude()).abs();
                g.coupling_width += (x.width() - y.width()).abs();
            }
            (Some(_), None) => count_unmatched(&mut g, n, max_b),
            (None, Some(_)) => count_unmatched(&mut g, n, max_a),
            (None, None) => {}
        }
    }
    let fa: BTreeMap<u32, &KernelSpec> = a.fields.iter().map(|f| (f.id, &f.kernel)).collect();
    let fb: BTreeMap<u32, &KernelSpec> = b.fields.iter().map(|f| (f.id, &f.kernel)).collect();
    for (id, x) in &fa {
        if let Some(y) = fb.get(id) {
            g.matching_fields += 1;
            g.field_amplitude += (x.amplitude() - y.amplitude()).abs();
            g.field_width += (x.width() - y.width()).abs();
        }
    }
    g
}

/// Counts a gene only one genome has: excess beyond the other's largest innovation number
/// (every gene is excess against a genome without couplings), disjoint otherwise.
fn count_unmatched(g: &mut GeneComparison, innovation: u64, other_max: Option<&u64>) {
    match other_max {
        Some(&max) if innovation < max => g.disjoint += 1,
        _ => g.excess += 1,
    }
}
