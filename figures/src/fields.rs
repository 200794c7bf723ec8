//! Final activations of every field, thresholds and bumps marked (like the paper's Figure 7).

use std::path::Path;

use crate::error::Result;
use controller::{Architecture, Bump};
use evolution::genome::Interface;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::figure::{
    self, draw_legend, fail, split_legend, whole_ticks, Entry, Figure, Mark, Ticked, AXIS_NAME_PX,
    CAPTION_PX, DASH_PX, FONT, GRID, TICK_PX, TITLE_PX,
};

/// Width of the figure, px.
const WIDTH: u32 = 900;
/// Height of one field's panel, px.
const PANEL_PX: u32 = 220;
/// Height of the title and the legend above the panels, px.
const HEADER_PX: u32 = 80;
/// Margin of each panel, px (wide enough for a tick label centred on the axis' end).
const MARGIN_PX: u32 = 16;
/// Most position ticks.
const MOST_TICKS: usize = 8;
/// Share of the activation range added above and below it.
const PAD_SHARE: f64 = 0.1;
/// Least padding above and below the activation range.
const MIN_PAD: f64 = 0.5;
/// The activation u(x).
const ACTIVATION: RGBColor = RGBColor(30, 80, 200);
/// The bump threshold u = 0.
const THRESHOLD: RGBColor = RGBColor(210, 50, 50);
/// The resting level h.
const RESTING: RGBColor = RGBColor(110, 110, 110);
/// Bumps: their width bar and peak marker.
const BUMP: RGBColor = RGBColor(0, 160, 70);
/// Width of a bump's bar, px.
const BUMP_BAR_PX: u32 = 5;
/// Size of a bump's peak marker, px.
const PEAK_PX: u32 = 7;
/// Stimuli: a vertical line at each one's position.
const STIMULUS: RGBColor = RGBColor(230, 130, 0);

/// One field, as drawn.
pub(crate) struct Panel {
    caption: String,
    /// (position, u) of every sample.
    u: Vec<(f64, f64)>,
    resting: f64,
    bumps: Vec<Bump>,
    /// Positions of the stimuli to mark (none: unmarked).
    pub(crate) stimuli: Vec<f64>,
}

/// Field `index` of `arch` as drawn, named by `interface`, its stimuli unmarked.
pub(crate) fn panel(arch: &Architecture, interface: &Interface, index: usize) -> Panel {
    let settings = arch.settings();
    let id = arch.field_ids()[index];
    Panel {
        caption: format!("nf{id}: {}", interface.describe(id)),
        u: arch
            .activation(index)
            .iter()
            .enumerate()
            .map(|(j, &v)| (settings.coordinate(j), v as f64))
            .collect(),
        resting: arch.resting_level(index),
        bumps: arch.bumps(index),
        stimuli: Vec::new(),
    }
}

/// The legend of every panel's marks, with the stimuli's when `stimuli`.
pub(crate) fn legend(stimuli: bool) -> Vec<Entry> {
    let mut entries: Vec<Entry> = vec![
        (Mark::Line(ACTIVATION, 2), "activation u(x)".into()),
        (Mark::Line(THRESHOLD, 1), "u = 0: bump threshold".into()),
        (Mark::Dashed(RESTING, 1), "resting level h".into()),
        (
            Mark::Line(BUMP, BUMP_BAR_PX),
            "bump width (where u is above 0)".into(),
        ),
        (Mark::Triangle(BUMP), "bump peak (at its centre)".into()),
    ];
    if stimuli {
        entries.push((Mark::Dashed(STIMULUS, 2), "stimulus position".into()));
    }
    entries
}

/// Every field of an architecture after a simulation.
struct FieldFigure {
    title: String,
    panels: Vec<Panel>,
}

/// The figure's title: the genome (a file by its file name, since a long path would crowd the
/// title), the steps from rest, the seed and whether there was noise.
pub fn title(genome: &str, steps: usize, seed: u64, noise: bool) -> String {
    let name = Path::new(genome)
        .file_name()
        .map_or_else(|| genome.to_string(), |n| n.to_string_lossy().into_owned());
    format!(
        "Fields of {name} after {steps} steps from rest (seed {seed}{})",
        if noise { "" } else { ", no noise" }
    )
}

/// Draws one panel per field of `arch`, named by `interface`, into `path`: SVG if it ends in
/// `.svg`, else PNG.
pub fn draw(arch: &Architecture, interface: &Interface, title: &str, path: &Path) -> Result<()> {
    let panels = (0..arch.field_count())
        .map(|i| panel(arch, interface, i))
        .collect();
    figure::save_as(
        &FieldFigure {
            title: title.to_string(),
            panels,
        },
        path,
    )
}

impl Figure for FieldFigure {
    fn size(&self) -> (u32, u32) {
        (
            WIDTH,
            HEADER_PX + PANEL_PX * self.panels.len().max(1) as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let entries = legend(false);
        let area = area.titled(&self.title, (FONT, TITLE_PX)).map_err(fail)?;
        // The legend goes above the panels, so it is read before them.
        let (_, strip) = split_legend(&area, &entries)?;
        let (strip, area) = area.split_vertically(strip.dim_in_pixel().1);
        draw_legend(&strip, &entries)?;
        if self.panels.is_empty() {
            return figure::note(&area, "no fields");
        }
        for (panel, region) in self
            .panels
            .iter()
            .zip(area.split_evenly((self.panels.len(), 1)))
        {
            draw_panel(panel, &region)?;
        }
        Ok(())
    }
}

/// Draws one field's panel into `area`.
pub(crate) fn draw_panel<DB: DrawingBackend>(
    panel: &Panel,
    area: &DrawingArea<DB, Shift>,
) -> Result<()> {
    let (lo, hi) = panel
        .u
        .iter()
        .fold((0.0f64, 0.0f64), |(lo, hi), &(_, v)| (lo.min(v), hi.max(v)));
    let (lo, hi) = (lo.min(panel.resting), hi.max(panel.resting));
    let pad = ((hi - lo) * PAD_SHARE).max(MIN_PAD);
    let x0 = panel.u.first().map_or(0.0, |p| p.0);
    let x1 = panel.u.last().map_or(1.0, |p| p.0).max(x0 + 1.0);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.caption, (FONT, CAPTION_PX))
        .margin(MARGIN_PX)
        .margin_top(MARGIN_PX / 2)
        .x_label_area_size(40)
        .y_label_area_size(56)
        .build_cartesian_2d(
            Ticked::new(
                x0..x1,
                std::iter::once(x0)
                    .chain(
                        whole_ticks(x0, x1, MOST_TICKS)
                            .into_iter()
                            .filter(|&t| t > x0),
                    )
                    .collect(),
            ),
            (lo - pad)..(hi + pad),
        )
        .map_err(fail)?;
    chart
        .configure_mesh()
        .bold_line_style(GRID)
        .light_line_style(WHITE)
        .label_style((FONT, TICK_PX))
        .axis_desc_style((FONT, AXIS_NAME_PX))
        .x_desc("position along the task section (cm)")
        .y_desc("activation u")
        .x_label_formatter(&|v| format!("{v:.0}"))
        .y_labels(6)
        .y_label_formatter(&|v| format!("{v:.1}"))
        .draw()
        .map_err(fail)?;
    chart
        .draw_series(LineSeries::new(
            [(x0, 0.0), (x1, 0.0)],
            THRESHOLD.stroke_width(1),
        ))
        .map_err(fail)?;
    // Under the activation, so that a bump on its stimulus stays in view.
    for &at in &panel.stimuli {
        chart
            .draw_series(DashedLineSeries::new(
                [(at, lo - pad), (at, hi + pad)],
                DASH_PX,
                DASH_PX / 2,
                STIMULUS.stroke_width(2),
            ))
            .map_err(fail)?;
    }
    chart
        .draw_series(LineSeries::new(
            panel.u.iter().copied(),
            ACTIVATION.stroke_width(2),
        ))
        .map_err(fail)?;
    // Dashed and after the activation, so that it shows where u sits at rest on top of it.
    chart
        .draw_series(DashedLineSeries::new(
            [(x0, panel.resting), (x1, panel.resting)],
            DASH_PX,
            DASH_PX / 2,
            RESTING.stroke_width(1),
        ))
        .map_err(fail)?;
    for bump in &panel.bumps {
        let half = bump.width / 2.0;
        chart
            .draw_series(LineSeries::new(
                [(bump.centroid - half, 0.0), (bump.centroid + half, 0.0)],
                BUMP.stroke_width(BUMP_BAR_PX),
            ))
            .map_err(fail)?;
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                (bump.centroid, bump.amplitude),
                PEAK_PX,
                BUMP.filled(),
            )))
            .map_err(fail)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::title;

    #[test]
    fn a_genome_file_is_named_by_its_file_name() {
        assert_eq!(
            title("runs/a/champion.json", 500, 3, false),
            "Fields of champion.json after 500 steps from rest (seed 3, no noise)"
        );
        assert_eq!(
            title("paper-fig5", 10, 0, true),
            "Fields of paper-fig5 after 10 steps from rest (seed 0)"
        );
    }
}
