//! One module per subcommand.

pub mod bench;
pub mod episode;
pub mod evaluate;
pub mod evolve;
pub mod experiment;
pub mod import;
pub mod inspect;
pub mod legend;
pub mod options;
pub mod plot;
pub mod regress;
pub mod repair;
pub mod replay;
pub mod scene;
pub mod simulate;
pub mod worker;
