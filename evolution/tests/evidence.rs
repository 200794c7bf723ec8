//! Evidence pooled across generations: a species elite carried over unchanged hands its fitness
//! to the evaluator, which pools; the champion's record follows the pooled fitness; evaluators
//! that pool nothing leave runs as they were; a resumed run still ends as the uninterrupted one.

use evolution::config::EvolutionConfig;
use evolution::neat::evidence::Evidence;
use evolution::neat::population::{Evaluator, Fitness, Population};
use evolution::run::evolve::evolve;
use evolution::Genome;

/// Rewards couplings; each evaluation is one trial that passes under seeds with a clear lowest
/// bit, and the total is the pooled Laplace estimate of passing plus the structural reward.
struct Pooling;

impl Pooling {
    fn score(genome: &Genome, seed: u64, prior: Option<&Fitness>) -> Fitness {
        let couplings = (genome.enabled_count() as f64 / 5.0).min(1.0);
        let passed = u64::from(seed & 1 == 0);
        let evidence =
            prior
                .and_then(|p| p.evidence)
                .unwrap_or_default()
                .add(1, passed, passed as f64);
        let estimate = evidence.success_estimate();
        Fitness {
            objectives: vec![couplings, estimate],
            total: 0.5 * (couplings + estimate),
            evidence: Some(evidence),
            pareto: None,
        }
    }
}

impl Evaluator for Pooling {
    fn evaluate(&self, genome: &Genome, seed: u64) -> Fitness {
        Self::score(genome, seed, None)
    }

    fn evaluate_all_with_priors(
        &self,
        jobs: &[(&Genome, u64)],
        priors: &[Option<&Fitness>],
    ) -> Vec<Fitness> {
        jobs.iter()
            .zip(priors)
            .map(|(&(genome, seed), &prior)| Self::score(genome, seed, prior))
            .collect()
    }
}

fn config() -> EvolutionConfig {
    let mut c = EvolutionConfig::default();
    c.population.size = 120;
    c.population.generations = 12;
    c.stop.objective_threshold = 2.0; // never met: the run goes the whole way
    c
}

fn evaluations(f: &Fitness) -> u32 {
    f.evidence.map_or(0, |e: Evidence| e.evaluations)
}

#[test]
fn elites_pool_their_evaluations_and_the_champion_follows() {
    let config = config();
    let mut population = Population::new(&config, 11);
    let mut longest = 0;
    evolve(&mut population, &config, &Pooling, None, |_, p| {
        for m in &p.members {
            let fitness = m.fitness.as_ref().expect("evaluated");
            match &m.prior {
                // An elite: one evaluation more than its record had.
                Some(prior) => assert_eq!(evaluations(fitness), evaluations(prior) + 1),
                None => assert_eq!(evaluations(fitness), 1),
            }
            longest = longest.max(evaluations(fitness));
        }
        let champion = p.champion.as_ref().expect("champion");
        for m in p.members.iter().filter(|m| m.genome == champion.genome) {
            let fitness = m.fitness.as_ref().expect("evaluated");
            assert!(
                evaluations(&champion.fitness) >= evaluations(fitness) || m.prior.is_none(),
                "the champion's record is older than its elite's"
            );
        }
    })
    .expect("run");
    assert!(longest >= 3, "no elite lived three generations ({longest})");
}

#[test]
fn without_evidence_no_elite_carries_a_prior() {
    let config = config();
    let toy = |genome: &Genome, seed: u64| {
        let couplings = (genome.enabled_count() as f64 / 5.0).min(1.0);
        Fitness::new(vec![couplings], couplings + (seed % 7) as f64 * 1e-3)
    };
    let mut population = Population::new(&config, 11);
    evolve(&mut population, &config, &toy, None, |_, p| {
        assert!(p.members.iter().all(|m| m.prior.is_none()));
    })
    .expect("run");
}

#[test]
fn a_resumed_pooling_run_ends_as_the_uninterrupted_one() {
    let config = config();
    let mut whole = Population::new(&config, 4);
    evolve(&mut whole, &config, &Pooling, None, |_, _| {}).expect("run");
    let mut short = config.clone();
    short.population.generations = 5;
    let mut part = Population::new(&config, 4);
    evolve(&mut part, &short, &Pooling, None, |_, _| {}).expect("first part");
    // Through the checkpoint's JSON, as a resumed run reads it.
    let text = serde_json::to_string(&part).expect("checkpoint");
    let mut resumed: Population = serde_json::from_str(&text).expect("read back");
    assert!(resumed.members.iter().any(|m| m.prior.is_some()));
    evolve(&mut resumed, &config, &Pooling, None, |_, _| {}).expect("resumed");
    assert_eq!(resumed, whole);
}

/// Right in every generation's evaluation and wrong in every confirmation (in these runs the
/// only evaluations of one genome alone): a champion that cannot be confirmed.
struct Unconfirmable;

impl Unconfirmable {
    /// The record of `prior` with one more evaluation of four trials, `passed` of them right.
    fn four_more(prior: Option<&Fitness>, passed: u64) -> Fitness {
        let known = prior.and_then(|p| p.evidence).unwrap_or_default();
        Self::fitness(known.add(4, passed, passed as f64))
    }

    fn fitness(evidence: Evidence) -> Fitness {
        let flawless = f64::from(u8::from(evidence.flawless()));
        Fitness {
            objectives: vec![flawless],
            total: evidence.success_estimate(),
            evidence: Some(evidence),
            pareto: None,
        }
    }
}

impl Evaluator for Unconfirmable {
    fn evaluate(&self, _genome: &Genome, _seed: u64) -> Fitness {
        Self::fitness(Evidence::default().add(4, 0, 0.0))
    }

    fn evaluate_all_with_priors(
        &self,
        jobs: &[(&Genome, u64)],
        priors: &[Option<&Fitness>],
    ) -> Vec<Fitness> {
        let passed = if jobs.len() == 1 { 0 } else { 4 };
        priors
            .iter()
            .take(jobs.len())
            .map(|&p| Self::four_more(p, passed))
            .collect()
    }
}

#[test]
fn a_failed_confirmation_stays_in_the_record() {
    let mut config = config();
    config.stop.objective_threshold = 0.9;
    config.stop.confirmation_evaluations = 2;
    let mut population = Population::new(&config, 5);
    let mut failed: Vec<Genome> = Vec::new();
    let mut copies = 0;
    evolve(&mut population, &config, &Unconfirmable, None, |_, p| {
        for m in p.members.iter().filter(|m| m.prior.is_some()) {
            if failed.contains(&m.genome) {
                let fitness = m.fitness.as_ref().expect("evaluated");
                let e = fitness.evidence.expect("evidence");
                assert!(
                    e.successes < e.trials,
                    "a failed confirmation was forgotten"
                );
                assert!(!fitness.meets(&config));
            }
        }
        let champion = p.champion.as_ref().expect("champion");
        assert!(!champion.confirmed);
        let e = champion.fitness.evidence.expect("evidence");
        if e.successes < e.trials && !failed.contains(&champion.genome) {
            failed.push(champion.genome.clone());
            // Its copy in the generation holds the same record, for an elite to carry on.
            assert!(p
                .members
                .iter()
                .any(|m| m.fitness.as_ref() == Some(&champion.fitness)));
            copies += 1;
        }
    })
    .expect("run");
    assert!(!population.succeeded(&config));
    assert!(!failed.is_empty(), "no confirmation failed");
    assert!(copies > 0);
}

/// Right in every evaluation, but never evidence enough.
struct NeverSettled;

impl Evaluator for NeverSettled {
    fn evaluate(&self, genome: &Genome, seed: u64) -> Fitness {
        self.evaluate_all_with_priors(&[(genome, seed)], &[None])
            .remove(0)
    }

    fn evaluate_all_with_priors(
        &self,
        jobs: &[(&Genome, u64)],
        priors: &[Option<&Fitness>],
    ) -> Vec<Fitness> {
        priors
            .iter()
            .take(jobs.len())
            .map(|&p| Unconfirmable::four_more(p, 4))
            .collect()
    }

    fn settles(&self, fitness: &Fitness) -> bool {
        let _ = fitness;
        false
    }
}

#[test]
fn pooled_confirmations_run_in_turn_and_the_evaluator_decides_when_they_suffice() {
    let mut config = config();
    config.population.generations = 3;
    config.stop.objective_threshold = 0.9;
    config.stop.confirmation_evaluations = 3;
    let mut population = Population::new(&config, 5);
    let mut records = Vec::new();
    evolve(&mut population, &config, &NeverSettled, None, |_, p| {
        let champion = p.champion.as_ref().expect("champion");
        assert!(!champion.confirmed, "the evaluator never settles");
        records.push(evaluations(&champion.fitness));
    })
    .expect("run");
    assert!(!population.succeeded(&config));
    // Each generation's champion met the stop rule and ran all three confirmations, each
    // adding an evaluation to its record.
    assert!(records.iter().all(|&e| e >= 4), "{records:?}");
}

#[test]
fn an_adaptive_threshold_moves_toward_the_target_species_count() {
    let mut config = config();
    config.population.generations = 15;
    let mut fixed = Population::new(&config, 3);
    evolve(&mut fixed, &config, &Pooling, None, |_, p| {
        assert!(p.threshold.is_none())
    })
    .expect("run");
    config.speciation.target_species = 4;
    config.speciation.threshold = 0.5; // far too many species at first
    config.speciation.threshold_min = 0.2;
    let mut adaptive = Population::new(&config, 3);
    let mut trace = Vec::new();
    evolve(&mut adaptive, &config, &Pooling, None, |_, p| {
        trace.push((p.species.len(), p.threshold.expect("adapted")));
    })
    .expect("run");
    for pair in trace.windows(2) {
        let ((_, before), (count, after)) = (pair[0], pair[1]);
        let step = config.speciation.threshold_step;
        let expected = match count.cmp(&4) {
            std::cmp::Ordering::Greater => before + step,
            std::cmp::Ordering::Less => (before - step).max(0.2),
            std::cmp::Ordering::Equal => before,
        };
        assert!((after - expected).abs() < 1e-12, "{trace:?}");
    }
    assert!(
        (trace[0].1 - 0.8).abs() < 1e-12,
        "too many species raise it: {trace:?}"
    );
    let last = trace.last().expect("generations").0;
    assert!((2..=8).contains(&last), "{trace:?}");
}

#[test]
fn the_failure_rate_bound_follows_the_beta_posterior() {
    let record = |trials: u64, successes: u64| Evidence {
        evaluations: 1,
        trials,
        successes,
        score_sum: 0.0,
    };
    // No failure in n trials: 1 - (1 - rate)^(n + 1).
    for n in [0, 40, 298, 360] {
        let p = record(n, n).failure_rate_below(0.01);
        assert!(
            (p - (1.0 - 0.99f64.powi(n as i32 + 1))).abs() < 1e-12,
            "{n}: {p}"
        );
    }
    assert!(record(298, 298).failure_rate_below(0.01) >= 0.95);
    assert!(record(297, 297).failure_rate_below(0.01) < 0.95);
    // One failure in n trials: 1 - (1 - rate)^(n + 1) - (n + 1) rate (1 - rate)^n.
    let one = record(473, 472).failure_rate_below(0.01);
    let exact = 1.0 - 0.99f64.powi(474) - 474.0 * 0.01 * 0.99f64.powi(473);
    assert!((one - exact).abs() < 1e-12, "{one} {exact}");
    // More failures at the same trials mean less confidence; the bounds of the rate.
    assert!(record(400, 390).failure_rate_below(0.01) < record(400, 399).failure_rate_below(0.01));
    assert_eq!(record(10, 10).failure_rate_below(0.0), 0.0);
    assert_eq!(record(10, 0).failure_rate_below(1.0), 1.0);
    assert_eq!(record(10, 10).failure_rate_below(f64::NAN), 0.0);
}

/// Right in every generation's evaluation; in confirmations (one genome alone) right only for
/// genomes whose JSON hashes to an even number. Ties at the top are broken by the hash too, so
/// which genome ranks first has nothing to do with whether it can be confirmed.
struct Split;

impl Split {
    fn hash(genome: &Genome) -> u64 {
        let text = serde_json::to_string(genome).expect("genome JSON");
        text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
        })
    }

    fn confirmable(genome: &Genome) -> bool {
        Self::hash(genome).is_multiple_of(2)
    }
}

impl Evaluator for Split {
    fn evaluate(&self, genome: &Genome, seed: u64) -> Fitness {
        self.evaluate_all_with_priors(&[(genome, seed)], &[None])
            .remove(0)
    }

    fn evaluate_all_with_priors(
        &self,
        jobs: &[(&Genome, u64)],
        priors: &[Option<&Fitness>],
    ) -> Vec<Fitness> {
        jobs.iter()
            .zip(priors)
            .map(|(&(genome, _), &prior)| {
                let passed = if jobs.len() > 1 || Self::confirmable(genome) {
                    4
                } else {
                    0
                };
                let mut f = Unconfirmable::four_more(prior, passed);
                f.total += (Self::hash(genome) % 100) as f64 * 1e-4;
                f
            })
            .collect()
    }
}

#[test]
fn later_candidates_are_confirmed_when_the_champion_fails() {
    let mut config = config();
    config.population.size = 60;
    config.stop.objective_threshold = 0.9;
    config.stop.confirmation_evaluations = 2;
    // A generation whose champion cannot be confirmed and whose runner-up (the only member
    // with its total) can.
    let runner_up = |p: &Population| {
        let total = |m: &evolution::neat::population::Individual| {
            m.fitness.as_ref().map_or(0.0, |f| f.total)
        };
        let champion = p.champion.as_ref().expect("champion");
        let below: Vec<_> = p
            .members
            .iter()
            .filter(|m| total(m) < champion.fitness.total)
            .collect();
        let best = below.iter().map(|m| total(m)).fold(f64::MIN, f64::max);
        let at: Vec<_> = below.into_iter().filter(|m| total(m) == best).collect();
        (at.len() == 1).then(|| at[0].genome.clone())
    };
    let (population, second) = (0..200)
        .map(|seed| {
            let mut p = Population::new(&config, seed);
            p.evaluate(&Split);
            p.speciate(&config);
            p
        })
        .filter(|p| !Split::confirmable(&p.champion.as_ref().expect("champion").genome))
        .filter(|p| {
            p.members
                .iter()
                .filter(|m| m.genome == p.champion.as_ref().unwrap().genome)
                .count()
                == 1
        })
        .find_map(|p| runner_up(&p).filter(Split::confirmable).map(|g| (p, g)))
        .expect("a champion that fails its confirmation and a runner-up that passes");
    let failing = population.champion.clone().expect("champion").genome;

    let mut one = population.clone();
    one.confirm_champion(&Split, &config);
    assert!(!one.succeeded(&config), "one candidate: the champion alone");
    assert_eq!(one.evaluations, population.evaluations + 1);

    let mut wide = config.clone();
    wide.stop.candidates = 4;
    // Split settles on the stop rule alone, DEMANDING only on a record of 12 episodes: a
    // candidate's confirmations stop as soon as its record is evidence enough.
    for (evaluator, record, confirmations) in [
        (&Split as &dyn Evaluator, (2, 8, 8), 1),
        (&DEMANDING, (3, 12, 12), 2),
    ] {
        let mut several = population.clone();
        several.confirm_champion(evaluator, &wide);
        assert!(several.succeeded(&wide), "a later candidate is confirmed");
        let champion = several.champion.as_ref().expect("champion");
        assert!(champion.genome == second && champion.genome != failing);
        let e = champion.fitness.evidence.expect("evidence");
        assert_eq!((e.evaluations, e.trials, e.successes), record);
        // The failed champion's copy in the generation keeps its failure.
        for m in several.members.iter().filter(|m| m.genome == failing) {
            let f = m.fitness.as_ref().expect("evaluated");
            assert!(!f.meets(&wide), "a failed confirmation was forgotten");
        }
        // The champion failed its first confirmation; the runner-up passed what it needed.
        assert_eq!(
            several.evaluations - population.evaluations,
            1 + confirmations
        );
    }
    // Candidates confirmed four at a time end in the same population as one at a time.
    let mut one_by_one = population.clone();
    one_by_one.confirm_champion(&Split, &wide);
    let mut four_at_once = population.clone();
    four_at_once.confirm_champion(&WIDE, &wide);
    assert_eq!(one_by_one, four_at_once);
}

/// [`Split`], taking `width` candidates at a time and settling only on a record of at least
/// `settle_trials` episodes.
struct Variant {
    width: usize,
    settle_trials: u64,
}

/// Settles on a record of 12 episodes.
const DEMANDING: Variant = Variant {
    width: 1,
    settle_trials: 12,
};

/// Takes four candidates at a time.
const WIDE: Variant = Variant {
    width: 4,
    settle_trials: 0,
};

impl Evaluator for Variant {
    fn evaluate(&self, genome: &Genome, seed: u64) -> Fitness {
        Split.evaluate(genome, seed)
    }

    fn evaluate_all_with_priors(
        &self,
        jobs: &[(&Genome, u64)],
        priors: &[Option<&Fitness>],
    ) -> Vec<Fitness> {
        Split.evaluate_all_with_priors(jobs, priors)
    }

    fn confirmation_width(&self) -> usize {
        self.width
    }

    fn settles(&self, fitness: &Fitness) -> bool {
        fitness
            .evidence
            .is_some_and(|e| e.trials >= self.settle_trials)
    }
}

#[test]
fn species_keep_their_clean_records_besides_their_champion() {
    let mut config = config();
    config.reproduction.elite_with_record = true;
    for clean in [0, 2] {
        config.reproduction.clean_elites = clean;
        let mut population = Population::new(&config, 3);
        let mut widest = 0;
        evolve(&mut population, &config, &Pooling, None, |_, p| {
            let mut carried: std::collections::BTreeMap<u32, Vec<&Fitness>> = Default::default();
            for m in p.members.iter() {
                if let (Some(prior), Some(species)) = (&m.prior, m.parent_species) {
                    carried.entry(species).or_default().push(prior);
                }
            }
            for priors in carried.values() {
                assert!(priors.len() <= 1 + clean, "{} carried", priors.len());
                // Beyond the species champion, only flawless records.
                let flawed = priors
                    .iter()
                    .filter(|f| !f.evidence.is_some_and(|e| e.flawless()))
                    .count();
                assert!(flawed <= 1, "{flawed} flawed records carried");
                widest = widest.max(priors.len());
            }
        })
        .expect("run");
        assert_eq!(widest, 1 + clean, "clean elites {clean}");
    }
}
