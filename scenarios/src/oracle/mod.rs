//! The task-logic oracle. What every task shares: the episode record, its timeline with the
//! window queries, the claims behind promptness, labels, tallies and the per-configuration
//! summary. The packing task's rules (`expectation`, `judge`, `missing`, `words`): what the
//! robot should do in each situation of the packaging task (docs/method.md, Task 4: paper
//! sections 3.1 and 4.5), and a judge that scores a recorded episode against it.
//!
//! Record rules, so that no input can make the judge panic or guess:
//! - a sample holds from its time until the next sample's (the last one to the end of the record);
//!   samples and events are read in time order whatever order the record lists them in;
//! - a response's `human_target` and `expected` come from the last sample before it (a sample at
//!   the grasp itself may already show the grasped frame gone), or the first sample if none is;
//! - samples, robot events and packings whose time is not finite are ignored;
//! - robot events and packings that name an object outside `kinds` are ignored (they describe no
//!   frame of the layout), and a human target outside `kinds` counts as no target;
//! - an `available` list shorter than `kinds` reads as "not available" past its end, and extra
//!   entries are ignored; a missing position is named `#k (no position recorded)` in messages.
//!
//! [`EpisodeRecord::problems`] lists every such inconsistency, for a scene that wants to be strict.

mod expectation;
mod judge;
mod label;
mod missing;
mod record;
mod settings;
mod table;
mod tally;
mod timeline;
mod words;

pub use expectation::{expected, Expectation, Expected};
pub use judge::{
    judge, packing_complete, Judgement, Response, RobotResponse, HUMAN_SMALL, PACKING_COUNTS,
    ROBOT_COMPLEMENTARY, ROBOT_COOPERATIVE, ROBOT_INHIBITORY,
};
pub use label::{Label, INHIBITION, NO_RESPONSE, WITHDRAWAL};
pub use missing::{claims, Claim};
pub use record::{EpisodeRecord, Packer, Packing, RobotEvent, RobotEventKind, Sample};
pub use settings::OracleSettings;
pub(crate) use table::row_order;
pub use table::{render_summary, summary, FrameCounts, SummaryColumn, SummaryRow, PACKING_COLUMNS};
pub use tally::Tally;
pub use timeline::Timeline;
pub use words::{response_kinds, robot_did, shared_did};
