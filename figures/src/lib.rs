//! Every figure neatfield draws, with plotters, each as PNG and SVG unless a file is named:
//!
//! - [`run`], [`experiment`]: the figures of a run folder (species, fitness) and of an
//!   experiment folder (topologies, generations to success, and one run's);
//! - [`fitness`], [`species`], [`topology`], [`generations`]: those figures one by one;
//! - [`comparison`]: several studies side by side with the paper;
//! - [`fields`]: every field's final activation after a simulation;
//! - [`situations`]: a run's champion at the end of each of the paper's four situations
//!   (the paper's Figure 7);
//! - [`replay`]: a recorded episode's field over time;
//! - [`figure`]: what every figure shares (sizes of type, ticks, legends, saving).

#![warn(missing_docs)]

pub mod comparison;
pub mod error;
pub mod experiment;
pub mod fields;
pub mod figure;
pub mod fitness;
pub mod front;
pub mod generations;
pub mod replay;
pub mod run;
pub mod situations;
pub mod species;
pub mod topology;

pub use error::{DrawError, FigureError};
pub use experiment::draw_experiment;
pub use run::draw_run;
pub use situations::draw_situations;
