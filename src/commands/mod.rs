//! One module per subcommand.

pub mod bench;
pub mod episode;
pub mod evaluate;
pub mod evolve;
pub mod field_plot;
pub mod import;
pub mod inspect;
pub mod options;
pub mod regress;
pub mod scene;
pub mod simulate;
