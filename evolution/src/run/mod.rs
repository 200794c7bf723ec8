//! A run on disk: the generation loop that checkpoints into its folder, the folder itself, and the
//! records written for every generation (with a Pareto run's first fronts).

pub mod evolve;
pub mod folder;
pub mod front;
pub mod records;
