//! NEAT for DNF architectures: random draws, the initial genomes, innovation numbers, the
//! mutation and crossover operators, the compatibility distance and speciation, reproduction
//! under scalar or Pareto selection, and the population that runs one generation; evidence
//! pooled over evaluations; the seeds of every draw.

pub mod crossover;
pub mod distance;
pub mod draw;
pub mod evidence;
pub mod init;
pub mod innovation;
pub mod mutation;
pub mod pareto;
pub mod pareto_selection;
mod perturb;
pub mod population;
pub mod reproduction;
pub mod seeds;
pub mod selection;
pub mod species;
