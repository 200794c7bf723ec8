//! A Pareto run's first fronts over the generations: the objectives of every non-dominated
//! member, pair of objectives by pair, one colour per generation shown (drawn only for a run
//! folder with front.jsonl, which Pareto runs write).

use std::path::{Path, PathBuf};

use evolution::run::front::{self, FrontRecord};
use evolution::study::RunOutcome;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{fail, FigureError, Result};
use crate::figure::{
    self, draw_legend, split_legend, Entry, Figure, Mark, Ticked, AXIS_NAME_PX, FONT, GRID,
    TICK_PX, TITLE_PX,
};

/// Size of one panel (one pair of objectives), px.
const PANEL: (u32, u32) = (440, 380);
/// Panels per row at most.
const COLUMNS: usize = 3;
/// Room below the panels for the legend strip and above them for the title, px.
const LEGEND_AND_TITLE_PX: u32 = 110;
/// Up to this many objectives every pair gets a panel; beyond, consecutive pairs only (each
/// objective still drawn, without the square growth of all pairs).
const ALL_PAIRS_UP_TO: usize = 4;
/// Most generations drawn: the first, the last and evenly spaced ones between.
const MOST_GENERATIONS: usize = 6;
/// Margin around each chart, px.
const MARGIN_PX: u32 = 12;
/// Room for the x axis' tick labels and name, px.
const X_LABELS_PX: u32 = 44;
/// Room for the y axis' tick labels and name, px.
const Y_LABELS_PX: u32 = 52;
/// Radius of a point of the first generation shown, px: earlier generations are drawn larger
/// and beneath, so that where a later front sits on an earlier one a ring of it still shows.
const FIRST_POINT_PX: f64 = 9.0;
/// Radius of a point of the last generation shown, px.
const LAST_POINT_PX: f64 = 3.0;
/// Opacity of a point: coinciding members darken where they pile up.
const POINT_OPACITY: f64 = 0.75;
/// Scores lie in [0, 1]; the axes reach a little beyond so that points on the ends show whole.
const PAD: f64 = 0.04;
/// Ticks of a score axis.
const TICKS: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];
/// Colours from the first generation shown to the last: blue, through purple, to red.
const EARLY: (f64, f64, f64) = (50.0, 110.0, 220.0);
const MIDDLE: (f64, f64, f64) = (140.0, 50.0, 170.0);
const LATE: (f64, f64, f64) = (210.0, 40.0, 30.0);

/// Draws front.png/svg of `run` into `out`, if the run recorded fronts.
pub fn draw(run: &RunOutcome, out: &Path) -> Result<Vec<PathBuf>, FigureError> {
    let fronts = front::read(&run.dir)?;
    // An embodied run's fronts move from the abstract objectives (tier 0) to the episode
    // score's parts (tier 1) once a genome runs episodes: only the highest tier reached is
    // drawn, as its objectives differ from the others'.
    let Some(tier) = fronts.iter().map(|f| f.tier).max() else {
        return Ok(Vec::new());
    };
    let fronts: Vec<FrontRecord> = fronts.into_iter().filter(|f| f.tier == tier).collect();
    let meanings = crate::run::objective_meanings(run);
    let count = fronts
        .iter()
        .flat_map(|f| &f.objectives)
        .map(Vec::len)
        .max()
        .unwrap_or(0);
    let names: Vec<String> = if tier == 0 {
        run.objective_names.clone()
    } else {
        sim::fitness::PART_NAMES
            .iter()
            .map(|n| format!("episode {n}"))
            .collect()
    };
    let axes = (0..count)
        .map(|i| {
            let name = names
                .get(i)
                .cloned()
                .unwrap_or_else(|| format!("f{}", i + 1));
            match meanings.get(&name) {
                Some(meaning) => format!("{name}: {meaning}"),
                None => name,
            }
        })
        .collect();
    let figure = FrontFigure {
        title: format!(
            "First fronts over generations, {} (seed {})",
            run.name, run.info.seed
        ),
        axes,
        fronts: shown(fronts),
    };
    figure::save(&figure, out, "front")
}

/// The generations drawn: the first, the last and evenly spaced ones between.
fn shown(fronts: Vec<FrontRecord>) -> Vec<FrontRecord> {
    let n = fronts.len();
    if n <= MOST_GENERATIONS {
        return fronts;
    }
    let mut picks: Vec<usize> = (0..MOST_GENERATIONS)
        .map(|k| (k * (n - 1) + (MOST_GENERATIONS - 1) / 2) / (MOST_GENERATIONS - 1))
        .collect();
    picks.dedup();
    picks.into_iter().map(|i| fronts[i].clone()).collect()
}

/// The pairs of objectives drawn, (x, y).
fn pairs(count: usize) -> Vec<(usize, usize)> {
    if count <= ALL_PAIRS_UP_TO {
        (0..count)
            .flat_map(|i| (i + 1..count).map(move |j| (i, j)))
            .collect()
    } else {
        (0..count - 1).map(|i| (i, i + 1)).collect()
    }
}

/// Where the `k`th of `n` generations shown lies from the first (0) to the last (1).
fn lateness(k: usize, n: usize) -> f64 {
    if n > 1 {
        k as f64 / (n - 1) as f64
    } else {
        1.0
    }
}

/// The radius of the points of the `k`th of `n` generations shown, px.
fn radius(k: usize, n: usize) -> u32 {
    (FIRST_POINT_PX + (LAST_POINT_PX - FIRST_POINT_PX) * lateness(k, n)).round() as u32
}

/// The colour of the `k`th of `n` generations shown.
fn colour(k: usize, n: usize) -> RGBColor {
    let t = lateness(k, n);
    let (a, b, s) = if t < 0.5 {
        (EARLY, MIDDLE, t * 2.0)
    } else {
        (MIDDLE, LATE, t * 2.0 - 1.0)
    };
    let mix = |x: f64, y: f64| (x + (y - x) * s).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// The first fronts of the generations shown.
struct FrontFigure {
    title: String,
    /// Axis name of each objective.
    axes: Vec<String>,
    fronts: Vec<FrontRecord>,
}

impl FrontFigure {
    fn grid(&self) -> (usize, usize) {
        let panels = pairs(self.axes.len()).len().max(1);
        let columns = panels.min(COLUMNS);
        (panels.div_ceil(columns), columns)
    }
}

impl Figure for FrontFigure {
    fn size(&self) -> (u32, u32) {
        let (rows, columns) = self.grid();
        (
            PANEL.0 * columns as u32,
            PANEL.1 * rows as u32 + LEGEND_AND_TITLE_PX,
        )
    }

    fn draw<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<()> {
        let n = self.fronts.len();
        let mut entries: Vec<Entry> = self
            .fronts
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let size = f.members.len();
                (
                    Mark::Swatch(colour(k, n)),
                    format!("generation {}: {size} on the first front", f.generation),
                )
            })
            .collect();
        entries.push((
            Mark::Text,
            "(each point: a member no other of its generation dominates; earlier generations larger)"
                .to_string(),
        ));
        let area = area.titled(&self.title, (FONT, TITLE_PX)).map_err(fail)?;
        let (area, legend) = split_legend(&area, &entries)?;
        let pairs = pairs(self.axes.len());
        if pairs.is_empty() {
            figure::note(&area, "one objective: no pair of objectives to draw")?;
            return draw_legend(&legend, &entries);
        }
        let panels = area.split_evenly(self.grid());
        for (&(x, y), panel) in pairs.iter().zip(&panels) {
            self.draw_pair(panel, x, y, n)?;
        }
        draw_legend(&legend, &entries)
    }
}

impl FrontFigure {
    /// One panel: objective `x` against objective `y`, every generation shown.
    fn draw_pair<DB: DrawingBackend>(
        &self,
        panel: &DrawingArea<DB, Shift>,
        x: usize,
        y: usize,
        n: usize,
    ) -> Result<()> {
        let values = |i: usize| {
            self.fronts
                .iter()
                .flat_map(|f| &f.objectives)
                .filter_map(move |o| o.get(i).copied())
                .filter(|v| v.is_finite())
        };
        let range = |i: usize| {
            let lo = values(i).fold(0.0, f64::min) - PAD;
            let hi = values(i).fold(1.0, f64::max) + PAD;
            Ticked::new(lo..hi, TICKS.to_vec())
        };
        let mut chart = ChartBuilder::on(panel)
            .margin(MARGIN_PX)
            .x_label_area_size(X_LABELS_PX)
            .y_label_area_size(Y_LABELS_PX)
            .build_cartesian_2d(range(x), range(y))
            .map_err(fail)?;
        chart
            .configure_mesh()
            .bold_line_style(GRID)
            .light_line_style(WHITE)
            .label_style((FONT, TICK_PX))
            .axis_desc_style((FONT, AXIS_NAME_PX))
            .x_desc(&self.axes[x])
            .y_desc(&self.axes[y])
            .x_label_formatter(&|v| format!("{v:.2}"))
            .y_label_formatter(&|v| format!("{v:.2}"))
            .draw()
            .map_err(fail)?;
        // Later generations on top and smaller: the front's progress reads as red over blue.
        for (k, f) in self.fronts.iter().enumerate() {
            let style = colour(k, n).mix(POINT_OPACITY).filled();
            let size = radius(k, n);
            let points = f.objectives.iter().filter_map(|o| {
                let (a, b) = (*o.get(x)?, *o.get(y)?);
                (a.is_finite() && b.is_finite()).then_some((a, b))
            });
            chart
                .draw_series(points.map(|p| Circle::new(p, size, style)))
                .map_err(fail)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn few_objectives_get_every_pair_and_many_consecutive_pairs() {
        assert!(pairs(1).is_empty());
        assert_eq!(pairs(3), vec![(0, 1), (0, 2), (1, 2)]);
        assert_eq!(pairs(7).len(), 6);
        assert_eq!(pairs(7)[5], (5, 6));
    }

    #[test]
    fn the_first_and_last_generations_are_always_shown() {
        let record = |generation| FrontRecord {
            generation,
            front_sizes: vec![1],
            members: vec![0],
            objectives: vec![vec![0.5, 0.5]],
            tier: 0,
        };
        let shown: Vec<usize> = shown((0..10).map(record).collect())
            .iter()
            .map(|f| f.generation)
            .collect();
        assert_eq!(shown.len(), MOST_GENERATIONS);
        assert_eq!((shown[0], shown[MOST_GENERATIONS - 1]), (0, 9));
        assert!(shown.windows(2).all(|w| w[0] < w[1]));
    }
}
