//! A run on disk: the generation loop that checkpoints into its folder, the folder itself, the
//! records written for every generation (with a Pareto run's first fronts), and what the run
//! scores its genomes by.

pub mod evolve;
pub mod fitness_kind;
pub mod folder;
pub mod front;
pub mod records;

pub use fitness_kind::FitnessKind;
