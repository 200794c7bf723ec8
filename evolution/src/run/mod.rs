//! A run on disk: the generation loop that checkpoints into its folder, the folder itself, and the
//! records written for every generation.

pub mod evolve;
pub mod folder;
pub mod records;
