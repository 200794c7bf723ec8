//! The output field's activation over time as a heat map (time across, position up), with the
//! target the read-out gave marked at every cycle and the moments the robot acted.

use std::path::Path;

use plotters::prelude::*;

use crate::error::ReadError;
use crate::reader::Recording;
use crate::time::seconds;

/// Colour of activation `u` on a scale from `lo` to `hi` (blue, white at 0, red).
fn colour(u: f64, lo: f64, hi: f64) -> RGBColor {
    let mix = |a: f64, b: f64, t: f64| (a + (b - a) * t.clamp(0.0, 1.0)) as u8;
    if u < 0.0 {
        let t = if lo < 0.0 { u / lo } else { 0.0 };
        RGBColor(
            mix(255.0, 40.0, t),
            mix(255.0, 70.0, t),
            mix(255.0, 160.0, t),
        )
    } else {
        let t = if hi > 0.0 { u / hi } else { 0.0 };
        RGBColor(
            mix(255.0, 200.0, t),
            mix(255.0, 30.0, t),
            mix(255.0, 30.0, t),
        )
    }
}

/// Draws the heat map of `field` (default `nf4`, the output field) into a PNG at `path`.
pub fn heat_map(recording: &Recording, path: &Path) -> Result<(), ReadError> {
    heat_map_of(recording, "nf4", path)
}

/// Draws the heat map of field `field` into a PNG at `path`.
pub fn heat_map_of(recording: &Recording, field: &str, path: &Path) -> Result<(), ReadError> {
    let fail = |e: String| ReadError::Content {
        path: path.to_path_buf(),
        message: format!("cannot draw the plot: {e}"),
    };
    let states = recording.field_states(field)?;
    if states.is_empty() {
        return Err(fail(format!("the recording has no /fields/{field}")));
    }
    let n = states
        .iter()
        .map(|(_, s)| s.u.len())
        .max()
        .unwrap_or(0)
        .max(1);
    let t_end = seconds(states.last().map_or(0, |(t, _)| *t)).max(1e-3);
    let (lo, hi) = states
        .iter()
        .flat_map(|(_, s)| s.u.iter())
        .fold((0.0f64, 0.0f64), |(lo, hi), &v| {
            (lo.min(v as f64), hi.max(v as f64))
        });
    let root = BitMapBackend::new(path, (1200, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "{field}: activation over time, read-out target (black), robot actions (green)"
            ),
            ("sans-serif", 18),
        )
        .margin(10)
        .x_label_area_size(32)
        .y_label_area_size(48)
        .build_cartesian_2d(0.0..t_end, 0.5..n as f64 + 0.5)
        .map_err(|e| fail(e.to_string()))?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("time, s")
        .y_desc("position (field coordinate, cm)")
        .draw()
        .map_err(|e| fail(e.to_string()))?;
    let mut previous = 0.0;
    let cells = states.iter().flat_map(|(t, s)| {
        let (t0, t1) = (previous, seconds(*t));
        previous = t1;
        s.u.iter().enumerate().map(move |(j, &u)| {
            // Sample j is at field coordinate j + 1 (the coordinates bumps are read in).
            let y = j as f64 + 0.5;
            Rectangle::new(
                [(t0, y), (t1.max(t0 + 1e-4), y + 1.0)],
                colour(u as f64, lo, hi).filled(),
            )
        })
    });
    chart.draw_series(cells).map_err(|e| fail(e.to_string()))?;
    let targets = recording.decisions.iter().filter_map(|(t, d)| {
        d.target_cm
            .map(|p| Circle::new((seconds(*t), p), 1, BLACK.filled()))
    });
    chart
        .draw_series(targets)
        .map_err(|e| fail(e.to_string()))?;
    let actions = recording
        .events
        .iter()
        .filter(|e| e.source == "controller")
        .map(|e| PathElement::new([(e.t, 0.5), (e.t, n as f64 + 0.5)], GREEN.stroke_width(2)));
    chart
        .draw_series(actions)
        .map_err(|e| fail(e.to_string()))?;
    root.present().map_err(|e| fail(e.to_string()))?;
    Ok(())
}
