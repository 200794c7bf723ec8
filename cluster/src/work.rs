//! What a job computes: the same functions a local run calls.

use controller::DnfSettings;
use evolution::neat::population::Fitness;
use evolution::Genome;
use scenarios::{Protocol, Scenario};
use sim::fitness::run_scenario;

use crate::wire::{Outcome, Payload};

/// The abstract fitness of a genome: the protocol's objectives and their total, the evaluation
/// stopped at `floor` as [`scenarios::evaluate_until`] does. Genomes of a
/// run are valid by construction; one whose evaluation cannot run scores nothing rather than
/// stopping the run. A local abstract run scores with this function too.
pub fn abstract_fitness(
    genome: &Genome,
    protocol: &Protocol,
    dnf: &DnfSettings,
    seed: u64,
    floor: Option<f64>,
) -> Fitness {
    match scenarios::evaluate_until(&genome.architecture(), protocol, dnf, seed, floor) {
        Ok(e) => Fitness::new(e.scores(), e.total),
        Err(_) => Fitness::new(vec![0.0; protocol.objective_names().len()], 0.0),
    }
}

/// Computes a job's payload.
pub fn execute(payload: &Payload) -> Outcome {
    match payload {
        Payload::Abstract {
            protocol,
            dnf,
            genomes,
            seeds,
            floor,
        } => {
            if genomes.len() != seeds.len() {
                return Outcome::Failed(format!(
                    "{} genomes but {} seeds",
                    genomes.len(),
                    seeds.len()
                ));
            }
            Outcome::Fitness(
                genomes
                    .iter()
                    .zip(seeds)
                    .map(|(g, &s)| abstract_fitness(g, protocol, dnf, s, *floor))
                    .collect(),
            )
        }
        Payload::Episode {
            task,
            spec,
            dnf,
            scenario,
            settings,
            seed,
        } => {
            let task = match tasks::named(task.as_deref()) {
                Ok(task) => task,
                Err(e) => return Outcome::Failed(e.to_string()),
            };
            let scenario: Scenario = scenario.clone().into();
            match run_scenario(task, spec, dnf, &scenario, settings, *seed) {
                Ok(result) => Outcome::Episode(Box::new(result.outcome)),
                Err(e) => Outcome::Failed(e.to_string()),
            }
        }
    }
}
