//! The species stack plot of one run: species sizes over generations, one band per species
//! (the paper's Figure 6), the larger bands named.

use std::collections::BTreeMap;

use crate::error::Result;
use evolution::run::records::SpeciesRecord;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::figure::{
    self, draw_legend, fail, split_legend, Entry, Figure, Mark, Ticked, AXIS_NAME_PX, FONT, GRID,
    TICK_PX, TITLE_PX,
};

/// Size of the figure, px.
const SIZE: (u32, u32) = (900, 500);
/// Margin around the chart, px (wide enough for a tick label centred on the axis' end).
const MARGIN_PX: u32 = 16;
/// Most ticks on either axis.
const MOST_TICKS: usize = 12;
/// Opacity of a band among many (the colours stay apart yet the grid shows through a little).
const BAND_OPACITY: f64 = 0.85;
/// Opacity of the one band of a run that never speciated: light, so that the band reads as
/// a population and its label stays legible, not as a solid block.
const SOLE_BAND_OPACITY: f64 = 0.3;
/// A band gets its name written in it where it is at least this tall, px.
const BAND_LABEL_MIN_PX: i32 = 18;
/// A band is nearly its tallest at this share of its greatest height.
const NEARLY_TALLEST: f64 = 0.9;
/// Opacity of the white box behind a band's name (legible on dark bands too).
const NAME_BOX_OPACITY: f64 = 0.75;
/// Space around a band's name inside its box, px.
const NAME_BOX_PAD_PX: i32 = 3;
/// Most bands named (the largest ones).
const MOST_BAND_LABELS: usize = 8;

/// Species sizes of one run.
pub struct SpeciesFigure {
    /// Caption.
    pub title: String,
    /// species.jsonl of the run.
    pub records: Vec<SpeciesRecord>,
}

/// A pixel box, (left, top, right, bottom).
type PixelBox = (i32, i32, i32, i32);

fn overlaps(a: PixelBox, b: PixelBox) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

impl Figure for SpeciesFigure {
    fn size(&self) -> (u32, u32) {
        SIZE
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        // Generation -> species id -> size; species in the order they first appear.
        let mut sizes: BTreeMap<usize, BTreeMap<u32, usize>> = BTreeMap::new();
        let mut order: Vec<u32> = Vec::new();
        for r in &self.records {
            *sizes
                .entry(r.generation)
                .or_default()
                .entry(r.id)
                .or_default() += r.size;
            if !order.contains(&r.id) {
                order.push(r.id);
            }
        }
        let generations: Vec<usize> = sizes.keys().copied().collect();
        let (g0, g1) = (
            generations.first().copied().unwrap_or(0),
            generations.last().copied().unwrap_or(0),
        );
        let at_once = sizes.values().map(BTreeMap::len).max().unwrap_or(0);
        let sole = order.len() == 1;
        let entries: Vec<Entry> = match order.as_slice() {
            [] => vec![],
            [id] => vec![
                (
                    Mark::Swatch(figure::faded(&Palette99::pick(0), SOLE_BAND_OPACITY)),
                    format!("species {id}: every genome"),
                ),
                (
                    Mark::Text,
                    format!(
                        "1 species throughout (generations {g0} to {g1}): no genome differed enough to found another"
                    ),
                ),
            ],
            _ => vec![(
                Mark::Text,
                format!(
                    "each colour one species, stacked by first appearance (oldest at the bottom); {} species in all, at most {at_once} at once",
                    order.len()
                ),
            )],
        };
        let area = area.titled(&self.title, (FONT, TITLE_PX)).map_err(fail)?;
        let (area, legend) = split_legend(&area, &entries)?;
        // A single generation is drawn one generation wide.
        let xs: Vec<(f64, usize)> = match generations.as_slice() {
            [] => vec![],
            [g] => vec![(*g as f64 - 0.5, *g), (*g as f64 + 0.5, *g)],
            many => many.iter().map(|&g| (g as f64, g)).collect(),
        };
        let top = sizes
            .values()
            .map(|s| s.values().sum::<usize>())
            .max()
            .unwrap_or(1)
            .max(1) as f64;
        let (x0, x1) = match (xs.first(), xs.last()) {
            (Some(a), Some(b)) => (a.0, b.0),
            _ => (0.0, 1.0),
        };
        let mut chart = ChartBuilder::on(&area)
            .margin(MARGIN_PX)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(
                Ticked::whole(x0..x1, MOST_TICKS),
                Ticked::whole(0.0..top, MOST_TICKS),
            )
            .map_err(fail)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .bold_line_style(GRID)
            .light_line_style(WHITE)
            .label_style((FONT, TICK_PX))
            .axis_desc_style((FONT, AXIS_NAME_PX))
            .x_desc("generation")
            .y_desc("genomes per species (stacked)")
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .draw()
            .map_err(fail)?;
        if order.is_empty() {
            figure::note(chart.plotting_area(), "no species recorded")?;
            return draw_legend(&legend, &entries);
        }
        let opacity = if sole {
            SOLE_BAND_OPACITY
        } else {
            BAND_OPACITY
        };
        // Where each band is tallest: (pixel height, id, x, middle y) for its name.
        let mut peaks: Vec<(i32, u32, f64, f64)> = Vec::new();
        let mut below = vec![0.0; xs.len()];
        for (k, id) in order.iter().enumerate() {
            let above: Vec<f64> = xs
                .iter()
                .zip(&below)
                .map(|((_, g), b)| b + sizes[g].get(id).copied().unwrap_or(0) as f64)
                .collect();
            let mut points: Vec<(f64, f64)> =
                xs.iter().zip(&above).map(|((x, _), &y)| (*x, y)).collect();
            points.extend(xs.iter().zip(&below).rev().map(|((x, _), &y)| (*x, y)));
            let colour = Palette99::pick(k);
            chart
                .draw_series(std::iter::once(Polygon::new(
                    points.clone(),
                    colour.mix(opacity).filled(),
                )))
                .map_err(fail)?;
            if sole {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        points,
                        colour.stroke_width(2),
                    )))
                    .map_err(fail)?;
            }
            let heights: Vec<(i32, f64, f64)> = xs
                .iter()
                .zip(above.iter().zip(&below))
                .map(|((x, _), (&a, &b))| {
                    let px = chart.backend_coord(&(*x, b)).1 - chart.backend_coord(&(*x, a)).1;
                    (px, *x, (a + b) / 2.0)
                })
                .collect();
            // The middle of where the band is nearly its tallest: on a plateau (one species
            // for many generations) the name sits in the plateau, not at its end.
            let most = heights.iter().map(|h| h.0).max().unwrap_or(0);
            let tall: Vec<&(i32, f64, f64)> = heights
                .iter()
                .filter(|h| h.0 as f64 >= most as f64 * NEARLY_TALLEST)
                .collect();
            if let Some(&&(px, x, y)) = tall.get(tall.len() / 2) {
                peaks.push((px, *id, x, y));
            }
            below = above;
        }
        // The largest bands named, each where it is tallest, never over another name.
        peaks.sort_by_key(|p| std::cmp::Reverse(p.0));
        let style =
            TextStyle::from((FONT, TICK_PX).into_font()).pos(Pos::new(HPos::Center, VPos::Center));
        let mut placed: Vec<PixelBox> = Vec::new();
        // A name's box, padded, in backend pixels, centred on (x, y).
        let text_box = |text: &str, x: f64, y: f64| -> Result<PixelBox> {
            let (w, h) = area.estimate_text_size(text, &style).map_err(fail)?;
            let (cx, cy) = chart.backend_coord(&(x, y));
            let (w, h) = (
                w as i32 / 2 + NAME_BOX_PAD_PX,
                h as i32 / 2 + NAME_BOX_PAD_PX,
            );
            Ok((cx - w, cy - h, cx + w, cy + h))
        };
        let (left, right) = (
            chart.backend_coord(&(x0, 0.0)).0,
            chart.backend_coord(&(x1, 0.0)).0,
        );
        let base = area.get_base_pixel();
        for &(px, id, x, y) in peaks.iter().take(MOST_BAND_LABELS) {
            if px < BAND_LABEL_MIN_PX {
                break;
            }
            let text = if sole {
                format!("species {id}: every genome")
            } else {
                format!("species {id}")
            };
            // A name is centred on its band; at either end of the chart it would be cut off,
            // so it moves in as far as it sticks out.
            let (l, t, r, b) = text_box(&text, x, y)?;
            let shift = (left - l).max(0) - (r - right).max(0);
            let named = (
                l + shift - base.0,
                t - base.1,
                r + shift - base.0,
                b - base.1,
            );
            if placed.iter().any(|&p| overlaps(p, named)) {
                continue;
            }
            placed.push(named);
            area.draw(&Rectangle::new(
                [(named.0, named.1), (named.2, named.3)],
                WHITE.mix(NAME_BOX_OPACITY).filled(),
            ))
            .map_err(fail)?;
            area.draw_text(
                &text,
                &style,
                ((named.0 + named.2) / 2, (named.1 + named.3) / 2),
            )
            .map_err(fail)?;
        }
        draw_legend(&legend, &entries)
    }
}
