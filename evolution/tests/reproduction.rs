//! Offspring allocation, stagnation, the plateau rule, survivors and elitism, speciation.

use evolution::config::EvolutionConfig;
use evolution::neat::init::minimal_genome;
use evolution::neat::reproduction::{
    allocate_offspring, eligible_species, keeps_champion, parent_count, survivors,
};
use evolution::neat::seeds::{rng, Purpose};
use evolution::neat::species::{speciate, Species};
use evolution::Genome;
use proptest::prelude::*;

fn species(id: u32, created: usize, last_improved: usize) -> Species {
    let config = EvolutionConfig::default();
    Species {
        id,
        representative: minimal_genome(
            &config,
            &evolution::genome::Interface::default(),
            &mut rng(0, 0, id as usize, Purpose::Initial),
        ),
        members: vec![0],
        created,
        parent: None,
        best_fitness: 0.5,
        last_improved,
    }
}

proptest! {
    #[test]
    fn offspring_counts_sum_to_the_population(
        shares in proptest::collection::vec(0.0f64..1.0, 1..30),
        mask in proptest::collection::vec(any::<bool>(), 30),
        total in 1usize..2000,
    ) {
        let mut eligible: Vec<bool> = mask[..shares.len()].to_vec();
        eligible[0] = true;
        let counts = allocate_offspring(&shares, &eligible, total);
        prop_assert_eq!(counts.iter().sum::<usize>(), total);
        for (i, &c) in counts.iter().enumerate() {
            if !eligible[i] {
                prop_assert_eq!(c, 0);
            }
        }
    }
}

#[test]
fn offspring_follow_the_shares() {
    assert_eq!(
        allocate_offspring(&[0.3, 0.1], &[true, true], 100),
        vec![75, 25]
    );
    assert_eq!(
        allocate_offspring(&[0.3, 0.1, 0.9], &[true, true, false], 100),
        vec![75, 25, 0]
    );
    // Nothing has any fitness: an even split among the eligible.
    assert_eq!(
        allocate_offspring(&[0.0, 0.0, 0.0], &[true, true, true], 10),
        vec![4, 3, 3]
    );
    // Remainders go to the largest fractional parts.
    assert_eq!(
        allocate_offspring(&[1.0, 1.0, 1.0], &[true, true, true], 100)
            .iter()
            .sum::<usize>(),
        100
    );
}

#[test]
fn stagnant_species_get_no_offspring_but_the_best_is_kept() {
    let config = EvolutionConfig::default();
    let s = vec![species(1, 0, 0), species(2, 0, 8), species(3, 0, 2)];
    // Generation 10: species 1 and 3 have not improved for 10 and 8 >= 5 generations.
    let eligible = eligible_species(&s, &[0.9, 0.5, 0.4], 10, 0, &config);
    assert_eq!(
        eligible,
        vec![true, true, false],
        "species 1 holds the best genome and is kept"
    );
    let eligible = eligible_species(&s, &[0.3, 0.5, 0.4], 10, 0, &config);
    assert_eq!(eligible, vec![false, true, false]);
}

#[test]
fn plateau_lets_only_the_two_best_species_reproduce() {
    let config = EvolutionConfig::default();
    let s = vec![
        species(1, 0, 20),
        species(2, 0, 20),
        species(3, 0, 20),
        species(4, 0, 20),
    ];
    let eligible = eligible_species(&s, &[0.2, 0.8, 0.5, 0.7], 20, 15, &config);
    assert_eq!(eligible, vec![false, true, false, true]);
    let eligible = eligible_species(&s, &[0.2, 0.8, 0.5, 0.7], 20, 14, &config);
    assert_eq!(eligible, vec![true, true, true, true]);
}

#[test]
fn survivors_are_the_best_fifth_and_at_least_one() {
    let config = EvolutionConfig::default();
    assert_eq!(survivors(100, &config), 20);
    assert_eq!(survivors(7, &config), 2);
    assert_eq!(survivors(1, &config), 1);
    assert!(!keeps_champion(5, false, &config));
    assert!(keeps_champion(6, false, &config));
    // A record keeps a small species' champion only where the configuration asks for it.
    assert!(!keeps_champion(1, true, &config));
    let mut keep = config.clone();
    keep.reproduction.elite_with_record = true;
    assert!(keeps_champion(1, true, &keep));
    assert!(!keeps_champion(1, false, &keep));
}

#[test]
fn a_parent_floor_narrows_the_parents_to_the_members_above_it_when_two_are() {
    let mut config = EvolutionConfig::default();
    // Ten members, best first: three ran episodes (above 1), seven did not.
    let totals = [1.9, 1.8, 1.7, 0.95, 0.9, 0.9, 0.8, 0.7, 0.6, 0.5];
    assert_eq!(
        parent_count(&totals, &config),
        2,
        "the paper: the best fifth"
    );
    config.reproduction.parent_floor = Some(1.0);
    assert_eq!(
        parent_count(&totals, &config),
        2,
        "the fifth is above the floor"
    );
    config.reproduction.survival_fraction = 0.5;
    assert_eq!(
        parent_count(&totals, &config),
        3,
        "only the three above the floor"
    );
    // One member above the floor is no lineage: the species breeds as without a floor.
    let one = [1.9, 0.95, 0.9, 0.9, 0.8, 0.7];
    assert_eq!(parent_count(&one, &config), 3);
    // Nobody above it (an abstract run, totals at most 1): the floor changes nothing.
    let none = [1.0, 0.9, 0.8, 0.7];
    assert_eq!(parent_count(&none, &config), 2);
    assert_eq!(parent_count(&[1.5], &config), 1);
}

#[test]
fn identical_genomes_share_a_species_and_distant_ones_do_not() {
    let config = EvolutionConfig::default();
    let a = minimal_genome(
        &config,
        &evolution::genome::Interface::default(),
        &mut rng(1, 0, 0, Purpose::Initial),
    );
    let mut far: Genome = a.clone();
    for f in &mut far.fields {
        f.kernel = controller::KernelSpec::Gaussian {
            a: 30.0,
            sigma: 5.0,
            a_glob: -1.0,
        };
    }
    let genomes = vec![&a, &a, &far];
    let mut list = Vec::new();
    let mut next = 1;
    let joined = speciate(
        &genomes,
        &[None, None, None],
        &mut list,
        &mut next,
        0,
        config.speciation.threshold,
        &config,
        &mut rng(1, 0, 0, Purpose::Speciation),
    );
    assert_eq!(joined[0], joined[1]);
    let d = evolution::neat::distance::compatibility(&a, &far, &config);
    if d >= config.speciation.threshold {
        assert_ne!(joined[0], joined[2]);
        assert_eq!(list.len(), 2);
    }
    assert_eq!(list.iter().map(|s| s.members.len()).sum::<usize>(), 3);
}
