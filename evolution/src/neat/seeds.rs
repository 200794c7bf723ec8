//! Every random draw of a run comes from a generator seeded from (run seed, generation, index,
//! purpose), so a run is the same on any number of threads and after any resume.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// What a derived generator is used for: keeps the streams of one (generation, index) apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// Drawing the initial genomes.
    Initial = 1,
    /// The noise seed of an evaluation.
    Evaluation = 2,
    /// Making one offspring (parents, crossover, mutation).
    Offspring = 3,
    /// Choosing species representatives.
    Speciation = 4,
    /// The extra evaluations that confirm a champion.
    Confirmation = 5,
    /// The seed stream of a stop candidate other than the champion, from which its
    /// confirmations' seeds derive as the champion's do from the run's seed.
    Candidate = 6,
}

/// SplitMix64's finaliser: a bijective mix, so distinct inputs give distinct, well-spread outputs.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A 64-bit seed for (run seed, generation, index, purpose).
pub fn derive(run_seed: u64, generation: usize, index: usize, purpose: Purpose) -> u64 {
    let mut h = mix(run_seed ^ 0x6e65_6174_6669_656c);
    for part in [generation as u64, index as u64, purpose as u64] {
        h = mix(h.wrapping_add(0x9e37_79b9_7f4a_7c15).wrapping_add(part));
    }
    h
}

/// The generator for (run seed, generation, index, purpose).
pub fn rng(run_seed: u64, generation: usize, index: usize, purpose: Purpose) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(derive(run_seed, generation, index, purpose))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_distinct_and_repeatable() {
        let a = derive(1, 2, 3, Purpose::Offspring);
        assert_eq!(a, derive(1, 2, 3, Purpose::Offspring));
        for other in [
            derive(2, 2, 3, Purpose::Offspring),
            derive(1, 3, 3, Purpose::Offspring),
            derive(1, 2, 4, Purpose::Offspring),
            derive(1, 2, 3, Purpose::Evaluation),
            derive(1, 3, 2, Purpose::Offspring),
        ] {
            assert_ne!(a, other);
        }
    }
}
