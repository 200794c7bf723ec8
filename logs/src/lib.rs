//! Episode recordings: every closed-loop episode can be written to one MCAP file (the robot's
//! URDF frames and joints, the scene, every field's activation, the stimuli, the decisions and
//! the events, with the genome, scenario and settings attached) to open in Foxglove, and read
//! back to print, check (re-run and compare) or plot (the plot is drawn by the figures crate).
//!
//! - [`recorder`]: the [`Recorder`] that records an episode while it runs, and its [`writer`]
//!   thread that encodes and writes the file;
//! - [`episode`]: episodes run with a recording ([`record_scenario`]);
//! - [`reader`]: a recording read back ([`Recording::open`]), a file cut by a crash up to its
//!   last complete message ([`salvage`], which also rebuilds it as a finished file; [`repair`]
//!   writes it so);
//! - [`check`]: a recording's episode run again and compared; [`timeline`]: its decisions;
//! - [`report`]: what `neatfield replay` prints of a recording (JSON and text);
//! - [`live`]: the same topics served to a Foxglove viewer while the episode runs;
//! - [`champions`]: a run's new champions recorded or streamed after each generation;
//! - [`output`]: output files checked before the work starts (exists, no folder);
//! - [`messages`], [`topics`]: the file format; [`kinematics`], [`scene_view`], [`describe`]:
//!   what goes into it.

#![warn(missing_docs)]

pub mod champions;
pub mod check;
pub mod describe;
pub mod episode;
pub mod error;
pub mod inputs;
pub mod kinematics;
pub mod live;
pub mod messages;
pub mod output;
pub mod reader;
pub mod recorder;
pub mod repair;
pub mod report;
pub mod salvage;
pub mod scene_view;
pub mod sink;
pub mod time;
pub mod timeline;
pub mod topics;
pub mod writer;

pub use check::{check_recording, CheckReport};
pub use episode::{record_scenario, RecordedEpisode};
pub use error::{ReadError, RecordError};
pub use inputs::EpisodeInputs;
pub use live::{LiveAddress, LiveServer};
pub use reader::{Completeness, Recording};
pub use recorder::{Live, Recorder, RecordingStats};
pub use salvage::Recovery;
