//! What is asked of a controller: evaluation protocols as data, their scoring functions, the
//! seven-objective evaluation, and the genomes shipped with neatfield.

pub mod error;
pub mod evaluation;
pub mod evaluation_text;
pub mod fluency;
pub mod genomes;
pub mod layout;
pub mod oracle;
pub mod protocol;
pub mod scenario;
pub mod scoring;
pub mod text_table;

pub use error::ScenarioError;
pub use evaluation::{evaluate, evaluate_phases, evaluate_until, Evaluation, Objective, PhaseEnd};
pub use fluency::Fluency;
pub use layout::{FrameKind, Layout, LayoutError, LayoutObject, LayoutRules, MAX_LAYOUT_FRAMES};
pub use oracle::{
    expected, judge, render_summary, summary, EpisodeRecord, Expectation, Expected, FrameCounts,
    Judgement, Label, OracleSettings, Packer, Packing, Response, RobotEvent, RobotEventKind,
    RobotResponse, Sample, SummaryRow, Tally,
};
pub use protocol::{Check, CheckKind, Phase, Protocol, MAX_PROTOCOL_STEPS};
pub use scenario::{Scenario, ScenarioFileError, ScenarioFormat};
pub use scoring::Scoring;
