//! What is asked of a controller: evaluation protocols as data, their scoring functions, the
//! seven-objective evaluation, and the genomes shipped with neatfield.

pub mod error;
pub mod evaluation;
pub mod genomes;
pub mod layout;
pub mod protocol;
pub mod scoring;

pub use error::ScenarioError;
pub use evaluation::{evaluate, Evaluation, Objective};
pub use layout::{FrameKind, Layout, LayoutError, LayoutObject, LayoutRules};
pub use protocol::{Check, CheckKind, Phase, Protocol};
pub use scoring::Scoring;
