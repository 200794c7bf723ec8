//! The initial genome of a run: the interface's inputs and outputs, no couplings.

use rand::Rng;
use serde_json::Map;

use crate::config::EvolutionConfig;
use crate::genome::{Genome, Interface};
use crate::neat::draw;

/// A minimal genome: the fields of `interface`'s ports, no couplings, no hidden fields; every
/// parameter uniform within its bounds, self-kernels Gaussian or Mexican hat by the configured
/// probability, beta from `config.new_genome.beta`.
pub fn minimal_genome(
    config: &EvolutionConfig,
    interface: &Interface,
    rng: &mut impl Rng,
) -> Genome {
    let fields = interface
        .ports()
        .iter()
        .map(|port| draw::field(port.id, port.role, config, rng))
        .collect();
    Genome {
        fields,
        couplings: Vec::new(),
        interface: interface.clone(),
        extra: Map::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::genome::Role;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn minimal_genomes_are_valid_and_within_bounds() {
        let config = EvolutionConfig::default();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut mexican_hats = 0;
        for _ in 0..200 {
            let g = minimal_genome(&config, &Interface::default(), &mut rng);
            g.validate().unwrap();
            assert!(g.couplings.is_empty());
            let roles: Vec<Role> = g.fields.iter().map(|f| f.role).collect();
            assert_eq!(roles, [Role::Input, Role::Input, Role::Input, Role::Output]);
            for f in &g.fields {
                assert!(config.bounds.tau.contains(f.tau));
                assert!(config.bounds.h.contains(f.h));
                assert_eq!(f.beta, 10.0);
                assert!(f.kernel.global() <= 0.0);
                assert!(f.kernel.amplitude() > 0.0);
                if f.kernel.kind() == "mexican_hat" {
                    mexican_hats += 1;
                }
            }
        }
        // 800 self-kernels at p = 0.2: about 160.
        assert!((100..230).contains(&mexican_hats), "{mexican_hats}");
    }
}
