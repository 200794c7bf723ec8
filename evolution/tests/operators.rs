//! Properties of the NEAT operators, from minimal genomes through seeded random sequences of
//! mutations and crossovers: every genome stays valid, decodes and builds a controller; every
//! parameter stays within bounds; markings are consistent; crossover and distance behave.

use std::collections::BTreeMap;

use controller::{Architecture, KernelSpec};
use evolution::config::{DisabledGenes, EvolutionConfig, Range};
use evolution::neat::crossover::{crossover, crossover_with};
use evolution::neat::distance::{compare_genes, compatibility};
use evolution::neat::init::minimal_genome;
use evolution::neat::innovation::InnovationTracker;
use evolution::neat::mutation::{
    add_coupling, add_field, free_pairs, mutate, mutate_coupling_gene, mutate_field_gene,
    toggle_coupling,
};
use evolution::Genome;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Configuration variants the properties must hold under: the paper's rates, structural
/// mutations made frequent, and every quirk on.
fn config(variant: u8) -> EvolutionConfig {
    let mut c = EvolutionConfig::default();
    if variant >= 1 {
        let m = &mut c.mutation;
        m.toggle = 0.2;
        m.add_field = 0.25;
        m.add_coupling = 0.6;
        m.mutate_fields = 0.9;
        m.mutate_couplings = 0.9;
        m.per_field_gene = 0.6;
        m.per_coupling_gene = 0.6;
    }
    if variant >= 2 {
        let q = &mut c.quirks;
        q.signed_amplitude_clamp = true;
        q.add_field_copies_source = true;
        q.distance_counts_couplings_only = true;
        c.crossover.disabled_genes = DisabledGenes::NeatRule;
        c.crossover.equal_fitness_non_matching = 0.5;
        c.new_genome.beta = 5.0;
    }
    c
}

/// Valid, decodable, and accepted by the controller.
fn assert_usable(g: &Genome) {
    if let Err(problems) = g.validate() {
        panic!("invalid genome: {problems:?}\n{g:#?}");
    }
    let spec = g.architecture();
    assert_eq!(spec.fields.len(), g.fields.len());
    assert_eq!(spec.couplings.len(), g.enabled_count());
    Architecture::new(&spec, Default::default(), 0).expect("the controller accepts the genome");
}

fn within(name: &str, r: Range, v: f64) {
    assert!(r.contains(v), "{name} = {v} outside [{}, {}]", r.min, r.max);
}

/// Every parameter within its bounds (amplitudes in magnitude).
fn assert_within_bounds(g: &Genome, c: &EvolutionConfig) {
    let b = &c.bounds;
    let kernel = |k: &KernelSpec| match *k {
        KernelSpec::Gaussian { a, sigma, a_glob } => {
            within("a", b.gaussian.amplitude, a.abs());
            within("sigma", b.gaussian.sigma, sigma);
            within("a_glob", b.gaussian.a_glob, a_glob);
        }
        KernelSpec::MexicanHat {
            a_exc,
            sigma_exc,
            a_inh,
            sigma_inh,
            a_glob,
        } => {
            within("a_exc", b.mexican_hat.a_exc, a_exc.abs());
            within("sigma_exc", b.mexican_hat.sigma_exc, sigma_exc);
            within("a_inh", b.mexican_hat.a_inh, a_inh);
            within("sigma_inh", b.mexican_hat.sigma_inh, sigma_inh);
            within("a_glob", b.mexican_hat.a_glob, a_glob);
        }
    };
    for f in &g.fields {
        within("tau", b.tau, f.tau);
        within("h", b.h, f.h);
        assert_eq!(f.beta, c.new_genome.beta);
        assert!(f.kernel.amplitude() > 0.0, "self-kernels stay excitatory");
        kernel(&f.kernel);
    }
    for k in &g.couplings {
        kernel(&k.kernel);
    }
}

/// Records every marking seen: an innovation number always means one pair, run-wide.
#[derive(Default)]
struct Markings {
    pair_of: BTreeMap<u64, (u32, u32)>,
}

impl Markings {
    fn record(&mut self, g: &Genome) {
        for c in &g.couplings {
            let pair = (c.source, c.target);
            let seen = *self.pair_of.entry(c.innovation).or_insert(pair);
            assert_eq!(seen, pair, "innovation {} reused", c.innovation);
        }
    }
}

/// A small run: `generations` of crossover between random members and mutation.
fn run(seed: u64, variant: u8, size: usize, generations: usize) {
    let c = config(variant);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut tracker = InnovationTracker::new(1);
    let mut population: Vec<Genome> = (0..size)
        .map(|_| minimal_genome(&c, &evolution::genome::Interface::default(), &mut rng))
        .collect();
    let mut markings = Markings::default();
    for g in &population {
        assert_usable(g);
        assert_within_bounds(g, &c);
    }
    for _ in 0..generations {
        tracker.begin_generation();
        let first_new = tracker.next();
        // Fitness in few levels, so equally fit parents happen often.
        let fitness: Vec<f64> = (0..size)
            .map(|_| rng.random_range(0..3) as f64 / 2.0)
            .collect();
        let mut next = Vec::with_capacity(size);
        for _ in 0..size {
            let (i, j) = (rng.random_range(0..size), rng.random_range(0..size));
            let mut child = crossover_with(
                &population[i],
                fitness[i],
                &population[j],
                fitness[j],
                &c.crossover,
                &mut rng,
            );
            assert_usable(&child);
            mutate(&mut child, &c, &mut tracker, &mut rng);
            assert_usable(&child);
            assert_within_bounds(&child, &c);
            next.push(child);
        }
        // Within this generation, a new pair has one number in every genome.
        let mut new_pairs: BTreeMap<(u32, u32), u64> = BTreeMap::new();
        for g in &next {
            markings.record(g);
            for k in g.couplings.iter().filter(|k| k.innovation >= first_new) {
                let n = *new_pairs
                    .entry((k.source, k.target))
                    .or_insert(k.innovation);
                assert_eq!(
                    n,
                    k.innovation,
                    "pair {:?} numbered twice",
                    (k.source, k.target)
                );
            }
        }
        population = next;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_runs_keep_every_genome_usable(seed in any::<u64>(), variant in 0u8..3) {
        run(seed, variant, 10, 12);
    }
}

/// A genome grown by `steps` forced structural and parametric mutations.
fn grown(seed: u64, steps: usize, c: &EvolutionConfig, tracker: &mut InnovationTracker) -> Genome {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut g = minimal_genome(c, &evolution::genome::Interface::default(), &mut rng);
    for _ in 0..steps {
        match rng.random_range(0..5) {
            0 => {
                toggle_coupling(&mut g, &mut rng);
            }
            1 => {
                add_field(&mut g, c, tracker, &mut rng);
            }
            2 | 3 => {
                add_coupling(&mut g, c, tracker, &mut rng);
            }
            _ => {
                for f in &mut g.fields {
                    mutate_field_gene(f, c, &mut rng);
                }
                for k in &mut g.couplings {
                    mutate_coupling_gene(k, c, &mut rng);
                }
            }
        }
    }
    g
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn forced_operators_keep_genomes_usable(seed in any::<u64>(), steps in 0usize..40, variant in 0u8..3) {
        let c = config(variant);
        let mut tracker = InnovationTracker::new(1);
        let g = grown(seed, steps, &c, &mut tracker);
        assert_usable(&g);
        assert_within_bounds(&g, &c);
    }

    #[test]
    fn add_field_replaces_one_coupling_by_two_and_a_field(seed in any::<u64>(), steps in 1usize..30) {
        let c = config(1);
        let mut tracker = InnovationTracker::new(1);
        let mut g = grown(seed, steps, &c, &mut tracker);
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
        let before = g.clone();
        let applied = add_field(&mut g, &c, &mut tracker, &mut rng);
        prop_assert_eq!(applied, before.enabled_count() > 0);
        if !applied {
            prop_assert_eq!(&g, &before);
            return Ok(());
        }
        prop_assert_eq!(g.fields.len(), before.fields.len() + 1);
        prop_assert_eq!(g.couplings.len(), before.couplings.len() + 2);
        prop_assert_eq!(g.enabled_count(), before.enabled_count() + 1);
        let newly_disabled: Vec<_> = before
            .couplings
            .iter()
            .zip(&g.couplings)
            .filter(|(old, new)| old.enabled && !new.enabled)
            .map(|(old, _)| old.clone())
            .collect();
        prop_assert_eq!(newly_disabled.len(), 1);
        let split = &newly_disabled[0];
        let field = g.fields.last().unwrap();
        prop_assert_eq!(field.role, evolution::Role::Hidden);
        prop_assert!(before.field(field.id).is_none());
        let (into, out) = (&g.couplings[g.couplings.len() - 2], &g.couplings[g.couplings.len() - 1]);
        prop_assert_eq!((into.source, into.target), (split.source, field.id));
        prop_assert_eq!((out.source, out.target), (field.id, split.target));
        prop_assert_eq!(into.kernel, c.add_field.input_kernel);
        prop_assert_eq!(out.kernel, split.kernel);
        prop_assert!(into.enabled && out.enabled);
        // Everything else is untouched.
        for (old, new) in before.couplings.iter().zip(&g.couplings) {
            if old.innovation != split.innovation {
                prop_assert_eq!(old, new);
            }
        }
        assert_usable(&g);
    }

    #[test]
    fn add_coupling_fills_free_pairs_only(seed in any::<u64>(), steps in 0usize..30) {
        let c = config(1);
        let mut tracker = InnovationTracker::new(1);
        let mut g = grown(seed, steps, &c, &mut tracker);
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xc0);
        let free = free_pairs(&g);
        let before = g.clone();
        let applied = add_coupling(&mut g, &c, &mut tracker, &mut rng);
        prop_assert_eq!(applied, !free.is_empty());
        if applied {
            let new = g.couplings.last().unwrap();
            prop_assert!(free.contains(&(new.source, new.target)));
            prop_assert!(new.enabled);
            prop_assert_eq!(new.kernel.global(), 0.0);
            prop_assert_eq!(free_pairs(&g).len(), free.len() - 1);
        } else {
            prop_assert_eq!(&g, &before);
        }
    }

    #[test]
    fn crossover_with_itself_is_the_identity(seed in any::<u64>(), steps in 0usize..40, fitness in -1.0f64..1.0) {
        let c = config(1);
        let mut tracker = InnovationTracker::new(1);
        let g = grown(seed, steps, &c, &mut tracker);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        prop_assert_eq!(&crossover(&g, fitness, &g, fitness, &mut rng), &g);
        prop_assert_eq!(&crossover(&g, fitness, &g, fitness + 1.0, &mut rng), &g);
    }

    #[test]
    fn crossover_of_relatives_is_valid_and_takes_the_fitter_structure(
        seed in any::<u64>(), steps in 0usize..30, extra in 0usize..20,
    ) {
        let c = config(1);
        let mut tracker = InnovationTracker::new(1);
        let a = grown(seed, steps, &c, &mut tracker);
        // b descends from a: the same markings, more structure and other parameters.
        let mut b = a.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xb);
        for _ in 0..extra {
            mutate(&mut b, &c, &mut tracker, &mut rng);
        }
        let child = crossover(&a, 1.0, &b, 0.0, &mut rng);
        assert_usable(&child);
        let innovations = |g: &Genome| g.couplings.iter().map(|k| k.innovation).collect::<Vec<_>>();
        prop_assert_eq!(innovations(&child), innovations(&a));
        prop_assert_eq!(&child.fields, &a.fields);
        let child = crossover(&a, 0.0, &b, 1.0, &mut rng);
        assert_usable(&child);
        prop_assert_eq!(innovations(&child), innovations(&b));
        let child = crossover(&a, 0.5, &b, 0.5, &mut rng);
        assert_usable(&child);
        for k in a.couplings.iter().chain(&b.couplings) {
            // Equal fitness: everything from both (pairs are unique within relatives).
            prop_assert!(child.coupling(k.innovation).is_some());
        }
    }

    #[test]
    fn crossover_of_strangers_is_valid(seed in any::<u64>(), steps in 0usize..40, fa in 0u8..3, fb in 0u8..3, variant in 0u8..3) {
        // Two lineages grown with one tracker, and with separate trackers (imported genomes):
        // markings may clash, the child must stay valid.
        let c = config(variant);
        let mut shared = InnovationTracker::new(1);
        let a = grown(seed, steps, &c, &mut shared);
        let b = grown(seed.wrapping_add(1), steps, &c, &mut shared);
        let d = grown(seed.wrapping_add(2), steps, &c, &mut InnovationTracker::new(1));
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for (x, y) in [(&a, &b), (&a, &d), (&d, &b)] {
            let child = crossover_with(x, fa as f64, y, fb as f64, &c.crossover, &mut rng);
            assert_usable(&child);
            assert_within_bounds(&child, &c);
        }
    }

    #[test]
    fn compatibility_is_a_symmetric_distance(seed in any::<u64>(), steps in 0usize..40, variant in 0u8..3) {
        let c = config(variant);
        let mut tracker = InnovationTracker::new(1);
        let a = grown(seed, steps, &c, &mut tracker);
        let b = grown(seed.wrapping_add(7), steps, &c, &mut tracker);
        prop_assert_eq!(compatibility(&a, &a, &c), 0.0);
        prop_assert_eq!(compatibility(&b, &b.clone(), &c), 0.0);
        let (ab, ba) = (compatibility(&a, &b, &c), compatibility(&b, &a, &c));
        prop_assert_eq!(ab, ba);
        prop_assert!(ab.is_finite() && ab >= 0.0);
        // Genomes that differ in structure or in an amplitude or width are apart.
        let g = compare_genes(&a, &b);
        let differs = g.excess + g.disjoint > 0
            || g.coupling_amplitude + g.coupling_width > 0.0
            || (!c.quirks.distance_counts_couplings_only && g.field_amplitude + g.field_width > 0.0);
        prop_assert_eq!(ab > 0.0, differs);
    }
}

#[test]
fn a_new_coupling_makes_genomes_apart() {
    let c = EvolutionConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut tracker = InnovationTracker::new(1);
    let a = minimal_genome(&c, &evolution::genome::Interface::default(), &mut rng);
    let mut b = a.clone();
    assert!(add_coupling(&mut b, &c, &mut tracker, &mut rng));
    // One excess gene; N = 5 genes in the larger genome.
    assert_eq!(compatibility(&a, &b, &c), 1.0 / 5.0);
    let mut code = c.clone();
    code.quirks.distance_counts_couplings_only = true;
    // The code: N = 1 below 20 couplings.
    assert_eq!(compatibility(&a, &b, &code), 1.0);
}

#[test]
fn self_kernel_differences_count_in_k() {
    let c = EvolutionConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let a = minimal_genome(&c, &evolution::genome::Interface::default(), &mut rng);
    let mut b = a.clone();
    b.fields[0].kernel = match b.fields[0].kernel {
        KernelSpec::Gaussian { a, sigma, a_glob } => KernelSpec::Gaussian {
            a: a + 2.0,
            sigma: sigma + 1.0,
            a_glob,
        },
        KernelSpec::MexicanHat {
            a_exc,
            sigma_exc,
            a_inh,
            sigma_inh,
            a_glob,
        } => KernelSpec::MexicanHat {
            a_exc: a_exc + 2.0,
            sigma_exc: sigma_exc + 1.0,
            a_inh,
            sigma_inh,
            a_glob,
        },
    };
    // N = 1 (4 genes); K = 0.05 * 2 + 0.05 * 1; c_k = 0.5.
    let d = compatibility(&a, &b, &c);
    assert!((d - 0.5 * (0.05 * 2.0 + 0.05 * 1.0)).abs() < 1e-9, "{d}");
    let mut code = c.clone();
    code.quirks.distance_counts_couplings_only = true;
    assert_eq!(compatibility(&a, &b, &code), 0.0);
}

#[test]
fn the_same_split_in_one_generation_makes_the_same_field() {
    let c = EvolutionConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut tracker = InnovationTracker::new(1);
    let mut a = minimal_genome(&c, &evolution::genome::Interface::default(), &mut rng);
    while a.couplings.is_empty() {
        add_coupling(&mut a, &c, &mut tracker, &mut rng);
    }
    tracker.begin_generation();
    let mut b = a.clone();
    b.fields[2].tau = 7.0;
    assert!(add_field(&mut a, &c, &mut tracker, &mut rng));
    assert!(add_field(&mut b, &c, &mut tracker, &mut rng));
    let last = |g: &Genome| {
        let n = g.couplings.len();
        (
            g.fields.last().unwrap().id,
            g.couplings[n - 2].innovation,
            g.couplings[n - 1].innovation,
        )
    };
    assert_eq!(last(&a), last(&b));
    // The children of a and b line the new field and couplings up as one.
    let child = crossover(&a, 1.0, &b, 1.0, &mut rng);
    assert_eq!(child.fields.len(), a.fields.len());
    assert_eq!(child.couplings.len(), a.couplings.len());
    // In a later generation the same split is a new innovation.
    tracker.begin_generation();
    let mut c2 = b.clone();
    c2.couplings.truncate(1);
    c2.couplings[0].enabled = true;
    c2.fields.truncate(4);
    assert!(add_field(&mut c2, &c, &mut tracker, &mut rng));
    assert!(last(&c2).0 > last(&a).0);
    assert!(last(&c2).1 > last(&a).2);
}

#[test]
fn mutation_that_cannot_apply_does_nothing() {
    let c = EvolutionConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut tracker = InnovationTracker::new(1);
    let mut g = minimal_genome(&c, &evolution::genome::Interface::default(), &mut rng);
    let before = g.clone();
    assert!(!toggle_coupling(&mut g, &mut rng));
    assert!(!add_field(&mut g, &c, &mut tracker, &mut rng));
    assert_eq!(g, before);
    // Fill every pair: 3 inputs -> output only.
    while add_coupling(&mut g, &c, &mut tracker, &mut rng) {}
    assert_eq!(g.couplings.len(), 3);
    assert!(free_pairs(&g).is_empty());
    for k in &mut g.couplings {
        k.enabled = false;
    }
    let full = g.clone();
    assert!(!add_field(&mut g, &c, &mut tracker, &mut rng));
    assert!(!add_coupling(&mut g, &c, &mut tracker, &mut rng));
    assert_eq!(g, full);
}

#[test]
fn inhibitory_couplings_stay_inhibitory_unless_the_quirk() {
    let c = EvolutionConfig::default();
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let mut tracker = InnovationTracker::new(1);
    let mut g = minimal_genome(&c, &evolution::genome::Interface::default(), &mut rng);
    add_coupling(&mut g, &c, &mut tracker, &mut rng);
    let mut only_steps = c.clone();
    only_steps.coupling_mutation.kernel = 1.0;
    only_steps.coupling_mutation.flip_sign = 0.0;
    only_steps.coupling_mutation.redraw = 0.0;
    only_steps.coupling_mutation.kernel_steps.amplitude = 1.0;
    let mut k = g.couplings[0].clone();
    k.kernel = KernelSpec::Gaussian {
        a: -10.0,
        sigma: 2.0,
        a_glob: 0.0,
    };
    for _ in 0..50 {
        mutate_coupling_gene(&mut k, &only_steps, &mut rng);
        assert!(k.kernel.amplitude() <= -1.0);
    }
    only_steps.quirks.signed_amplitude_clamp = true;
    mutate_coupling_gene(&mut k, &only_steps, &mut rng);
    assert_eq!(k.kernel.amplitude(), -1.0);
}

#[test]
fn runs_are_reproducible() {
    let c = config(1);
    let go = || {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut t = InnovationTracker::new(1);
        let mut g = minimal_genome(&c, &evolution::genome::Interface::default(), &mut rng);
        for _ in 0..200 {
            mutate(&mut g, &c, &mut t, &mut rng);
        }
        (g, t)
    };
    assert_eq!(go(), go());
}
