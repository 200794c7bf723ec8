//! Final activations of every field, thresholds and bumps marked (like the paper's Figure 7).

use std::path::Path;

use anyhow::{anyhow, Result};
use controller::Architecture;
use plotters::prelude::*;

/// Draws one panel per field into a PNG at `path`.
pub fn draw(arch: &Architecture, path: &Path) -> Result<()> {
    let count = arch.field_count();
    let height = 220 * count as u32;
    let root = BitMapBackend::new(path, (900, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
    let panels = root.split_evenly((count, 1));
    let settings = arch.settings();
    let size = settings.size;
    for (i, panel) in panels.iter().enumerate() {
        let id = arch.field_ids()[i];
        let u: Vec<f64> = arch.activation(i).iter().map(|&v| v as f64).collect();
        let (lo, hi) = u
            .iter()
            .fold((0.0f64, 0.0f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
        let pad = ((hi - lo) * 0.1).max(0.5);
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!("nf{id}: {}", evolution::genome::ids::describe(id)),
                ("sans-serif", 18),
            )
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(44)
            .build_cartesian_2d(
                settings.coordinate(0)..settings.coordinate(size - 1),
                (lo - pad)..(hi + pad),
            )
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .x_desc("position")
            .y_desc("u")
            .draw()
            .map_err(|e| anyhow!("{e}"))?;
        let x0 = settings.coordinate(0);
        let x1 = settings.coordinate(size - 1);
        chart
            .draw_series(LineSeries::new([(x0, 0.0), (x1, 0.0)], RED.mix(0.6)))
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .draw_series(LineSeries::new(
                [(x0, arch.resting_level(i)), (x1, arch.resting_level(i))],
                BLACK.mix(0.25),
            ))
            .map_err(|e| anyhow!("{e}"))?;
        chart
            .draw_series(LineSeries::new(
                u.iter()
                    .enumerate()
                    .map(|(j, &v)| (settings.coordinate(j), v)),
                BLUE.stroke_width(2),
            ))
            .map_err(|e| anyhow!("{e}"))?;
        for bump in arch.bumps(i) {
            chart
                .draw_series(std::iter::once(TriangleMarker::new(
                    (bump.centroid, bump.amplitude),
                    7,
                    GREEN.filled(),
                )))
                .map_err(|e| anyhow!("{e}"))?;
            let half = bump.width / 2.0;
            chart
                .draw_series(LineSeries::new(
                    [(bump.centroid - half, 0.0), (bump.centroid + half, 0.0)],
                    GREEN.stroke_width(4),
                ))
                .map_err(|e| anyhow!("{e}"))?;
        }
    }
    root.present().map_err(|e| anyhow!("{e}"))?;
    Ok(())
}
