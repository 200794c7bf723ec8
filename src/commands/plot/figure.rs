//! A figure drawn once per backend: the same drawing as PNG and as SVG.

use std::fmt::Display;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context, Result};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Something drawn into a drawing area of a fixed pixel size.
pub trait Figure {
    /// Width and height in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws into `area` (already white).
    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()>;
}

/// A plotters error as an anyhow error (plotters' error types borrow their backend's).
pub fn fail<E: Display>(error: E) -> anyhow::Error {
    anyhow!("{error}")
}

/// Draws `figure` to `dir/stem.png` and `dir/stem.svg`; returns both paths.
pub fn save(figure: &impl Figure, dir: &Path, stem: &str) -> Result<Vec<PathBuf>> {
    let png = dir.join(format!("{stem}.png"));
    let svg = dir.join(format!("{stem}.svg"));
    {
        let area = BitMapBackend::new(&png, figure.size()).into_drawing_area();
        area.fill(&WHITE).map_err(fail)?;
        figure
            .draw(&area)
            .with_context(|| format!("cannot draw {}", png.display()))?;
        area.present()
            .map_err(fail)
            .with_context(|| format!("cannot write {}", png.display()))?;
    }
    {
        let area = SVGBackend::new(&svg, figure.size()).into_drawing_area();
        area.fill(&WHITE).map_err(fail)?;
        figure
            .draw(&area)
            .with_context(|| format!("cannot draw {}", svg.display()))?;
        area.present()
            .map_err(fail)
            .with_context(|| format!("cannot write {}", svg.display()))?;
    }
    Ok(vec![png, svg])
}

/// Axis labels on whole numbers only (generations and counts have no fractional ticks).
pub fn whole_number(v: &f64) -> String {
    if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        String::new()
    }
}
