//! Options shared by the commands that simulate fields.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use controller::{ConvolutionMethod, DnfSettings};

/// How convolutions are computed (see the README's Performance section).
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Convolution {
    /// Direct periodic convolution over the truncated kernel support.
    Direct,
    /// Spectral convolution with rustfft.
    Fft,
}

/// Numerical settings of the field simulation.
#[derive(Debug, Args)]
pub struct SimulationOptions {
    /// TOML file with DNF settings (size, dx, dt, noise_strength, noise, bump_threshold,
    /// sigmoid_shift, support_sigmas, convolution); missing keys keep the reference defaults.
    #[arg(long, value_name = "FILE")]
    pub settings: Option<PathBuf>,
    /// Simulate without noise (deterministic whatever the seed).
    #[arg(long)]
    pub no_noise: bool,
    /// Override the convolution method.
    #[arg(long, value_enum)]
    pub convolution: Option<Convolution>,
}

impl SimulationOptions {
    /// The effective settings.
    pub fn settings(&self) -> Result<DnfSettings> {
        let mut settings = match &self.settings {
            None => DnfSettings::default(),
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .with_context(|| format!("cannot read settings file {}", path.display()))?;
                toml::from_str(&text)
                    .with_context(|| format!("settings file {}", path.display()))?
            }
        };
        if self.no_noise {
            settings.noise = false;
        }
        if let Some(c) = self.convolution {
            settings.convolution = match c {
                Convolution::Direct => ConvolutionMethod::Direct,
                Convolution::Fft => ConvolutionMethod::Fft,
            };
        }
        settings.validate().context("DNF settings")?;
        Ok(settings)
    }
}

/// The settings of closed-loop episodes (scene, control loop, oracle, fitness weights, episode set).
#[derive(Debug, Args)]
pub struct EpisodeOptions {
    /// TOML file with embodied settings ([scene], [control], [oracle], [weights], [episodes]),
    /// for example a run folder's embodied.toml; missing keys keep the defaults.
    #[arg(long = "embodied", value_name = "FILE")]
    pub embodied: Option<PathBuf>,
}

impl EpisodeOptions {
    /// The effective settings.
    pub fn settings(&self) -> Result<sim::fitness::EmbodiedSettings> {
        match &self.embodied {
            None => Ok(sim::fitness::EmbodiedSettings::default()),
            Some(path) => {
                let text = std::fs::read_to_string(path)
                    .with_context(|| format!("cannot read embodied settings {}", path.display()))?;
                toml::from_str(&text)
                    .with_context(|| format!("embodied settings {}", path.display()))
            }
        }
    }
}
