//! Dynamic Neural Fields: Amari fields with Gaussian or Mexican-hat kernels and global inhibition,
//! coupled by convolution kernels, simulated exactly as the reference implementation defines them
//! (explicit synchronous Euler, periodic convolution, normalised truncated kernels).

pub mod architecture;
pub mod bump;
pub mod convolution;
pub mod error;
pub mod fastmath;
pub mod kernel;
pub mod noise;
pub mod real;
pub mod settings;
pub mod settings_file;
pub mod sigmoid;
pub mod stimulus;
pub mod stimulus_text;

pub use architecture::{Architecture, ArchitectureSpec, CouplingSpec, FieldSpec};
pub use bump::Bump;
pub use error::ControllerError;
pub use kernel::{Kernel, KernelSpec};
pub use real::Real;
pub use settings::{ConvolutionMethod, DnfSettings};
pub use settings_file::SettingsFileError;
pub use stimulus::Stimulus;
pub use stimulus_text::FieldStimulus;
