//! A field's activation over time as a heat map (time across, position up) with its colour
//! scale, the target the read-out gave at every cycle and the moments the robot acted, each
//! line labelled with the action. PNG or SVG, by the file's extension.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use logs::error::ReadError;
use logs::reader::Recording;
use logs::time::seconds;

use crate::error::{fail, DrawError};

/// The figure's size, pixels.
const SIZE: (u32, u32) = (1280, 600);
/// Width of the colour scale at the right, pixels.
const SCALE_WIDTH: u32 = 150;
/// Steps drawn in the colour scale.
const SCALE_STEPS: usize = 120;
/// Rows the action labels are spread over, so that close actions do not overlap.
const LABEL_ROWS: usize = 3;
/// Size of an action label's box, pixels: per character, padding, half its height.
const LABEL_CHAR_PX: i32 = 7;
const LABEL_PAD_PX: i32 = 3;
const LABEL_HALF_HEIGHT_PX: i32 = 9;
/// Colour of the robot's actions.
const ACTION: RGBColor = RGBColor(0, 140, 60);
/// Font of the caption and of the labels.
const FONT: &str = "sans-serif";

/// A plot that could not be made.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The recording has nothing to plot, or cannot be read.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// The output's extension is neither `.png` nor `.svg`.
    #[error("cannot write the plot {}: give a file ending in .png or .svg", path.display())]
    Format {
        /// The output file.
        path: PathBuf,
    },
    /// The recording has no messages of the field.
    #[error("cannot plot {}: the recording {} has no /fields/{field} messages", path.display(), recording.display())]
    NoField {
        /// The output file.
        path: PathBuf,
        /// The recording.
        recording: PathBuf,
        /// The field.
        field: String,
    },
    /// Drawing or writing the image failed.
    #[error("cannot write the plot {}: {source}", path.display())]
    Draw {
        /// The output file.
        path: PathBuf,
        /// What the drawing backend said.
        #[source]
        source: DrawError,
    },
}

/// The image formats a plot can be written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// A PNG bitmap.
    Png,
    /// An SVG drawing.
    Svg,
}

impl Format {
    /// The format of `path`, by its extension.
    pub fn of(path: &Path) -> Result<Self, PlotError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(Self::Png),
            Some("svg") => Ok(Self::Svg),
            _ => Err(PlotError::Format {
                path: path.to_path_buf(),
            }),
        }
    }
}

/// Colour of activation `u` on a scale from `lo` to `hi` (blue below 0, white at 0, red above).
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

/// Draws the heat map of the task's first output field into `path` (PNG or SVG by its
/// extension).
pub fn heat_map(recording: &Recording, path: &Path) -> Result<(), PlotError> {
    let output = recording
        .inputs()
        .ok()
        .and_then(|i| {
            let ports = i.task.port_fields(&i.settings.control);
            ports.get(i.task.inputs().len()).copied()
        })
        .unwrap_or(sim::closed_loop::FieldRoles::default().output);
    heat_map_of(recording, &logs::topics::field_name(output), path)
}

/// Draws the heat map of field `field` (`nf4`) into `path` (PNG or SVG by its extension).
pub fn heat_map_of(recording: &Recording, field: &str, path: &Path) -> Result<(), PlotError> {
    let format = Format::of(path)?;
    let states = recording.field_states(field)?;
    if states.is_empty() {
        return Err(PlotError::NoField {
            path: path.to_path_buf(),
            recording: recording.path.clone(),
            field: field.to_string(),
        });
    }
    let role = field_role(recording, field);
    let figure = Figure {
        recording,
        field,
        role,
        states: &states,
    };
    let draw = |source: DrawError| PlotError::Draw {
        path: path.to_path_buf(),
        source,
    };
    match format {
        Format::Png => {
            let root = BitMapBackend::new(path, SIZE).into_drawing_area();
            figure.draw(&root).map_err(draw)?;
            root.present().map_err(|e| draw(fail(e)))
        }
        Format::Svg => {
            let root = SVGBackend::new(path, SIZE).into_drawing_area();
            figure.draw(&root).map_err(draw)?;
            root.present().map_err(|e| draw(fail(e)))
        }
    }
}

/// What field `field` is in the recorded episode ("output field", ...), if known.
fn field_role(recording: &Recording, field: &str) -> Option<String> {
    let inputs = recording.inputs().ok()?;
    let id: u32 = field.strip_prefix("nf")?.parse().ok()?;
    let ports = inputs.task.port_fields(&inputs.settings.control);
    let port = ports.iter().position(|&p| p == id)?;
    Some(inputs.task.port_role(port))
}

/// A robot action's short label: "approach frame 1", "grasp frame 2", "withdrawal from frame 0".
fn action_label(text: &str) -> String {
    let what = text.split("controller: ").nth(1).unwrap_or(text);
    // "approach frame 1 (l:30)": the frame's type and position are on the y axis already.
    what.split(" (").next().unwrap_or(what).to_string()
}

struct Figure<'a> {
    recording: &'a Recording,
    field: &'a str,
    role: Option<String>,
    states: &'a [(u64, logs::messages::FieldState)],
}

impl Figure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| fail(e);
        root.fill(&WHITE).map_err(e)?;
        let (main, scale) = root.split_horizontally(SIZE.0 - SCALE_WIDTH);
        let states = self.states;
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
        let title = match &self.role {
            Some(role) => format!("{}, {role}: activation u over time", self.field),
            None => format!("{}: activation u over time", self.field),
        };
        let top = n as f64 + 0.5;
        let mut chart = ChartBuilder::on(&main)
            .caption(title, (FONT, 22))
            .margin(12)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_end, 0.5..top)
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("simulated time (s)")
            .y_desc("field position x (cm)")
            .x_label_formatter(&|t| format!("{t:.0}"))
            .y_label_formatter(&|x| format!("{x:.0}"))
            .axis_desc_style((FONT, 16))
            .draw()
            .map_err(e)?;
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
        chart.draw_series(cells).map_err(e)?;
        let targets = self.recording.decisions.iter().filter_map(|(t, d)| {
            d.target_cm
                .map(|p| Circle::new((seconds(*t), p), 1, BLACK.filled()))
        });
        chart
            .draw_series(targets)
            .map_err(e)?
            .label("read-out target (cm)")
            .legend(|(x, y)| Circle::new((x + 10, y), 3, BLACK.filled()));
        let actions: Vec<(f64, String)> = self
            .recording
            .events
            .iter()
            .filter(|ev| ev.source == "controller")
            .map(|ev| (ev.at, action_label(&ev.text)))
            .collect();
        chart
            .draw_series(
                actions
                    .iter()
                    .map(|(t, _)| PathElement::new([(*t, 0.5), (*t, top)], ACTION.stroke_width(2))),
            )
            .map_err(e)?
            .label("robot action (labelled)")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], ACTION.stroke_width(2)));
        let label_style = TextStyle::from((FONT, 14).into_font()).color(&ACTION);
        let labels = actions.iter().enumerate().map(|(i, (t, text))| {
            // Spread over a few rows under the top edge, so close actions stay legible; on a
            // light box, so they read over any colour of the map.
            let row = (i % LABEL_ROWS) as f64;
            let y = top - 1.5 - 2.5 * row;
            let width = LABEL_CHAR_PX * text.chars().count() as i32 + 2 * LABEL_PAD_PX;
            EmptyElement::at((*t, y))
                + Rectangle::new(
                    [
                        (2, -LABEL_HALF_HEIGHT_PX),
                        (2 + width, LABEL_HALF_HEIGHT_PX),
                    ],
                    WHITE.mix(0.85).filled(),
                )
                + Text::new(
                    text.clone(),
                    (2 + LABEL_PAD_PX, -LABEL_HALF_HEIGHT_PX + 2),
                    label_style.clone(),
                )
        });
        chart.draw_series(labels).map_err(e)?;
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 14))
            .draw()
            .map_err(e)?;
        draw_scale(&scale, lo, hi).map_err(e)
    }
}

/// The colour scale: activation from `lo` (bottom) to `hi` (top).
fn draw_scale<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lo: f64,
    hi: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        (lo - 1.0, hi + 1.0)
    };
    let mut chart = ChartBuilder::on(area)
        .caption("u (activation)", (FONT, 15))
        .margin_top(46)
        .margin_bottom(56)
        .margin_right(8)
        .y_label_area_size(52)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_labels(8)
        .draw()?;
    let step = (hi - lo) / SCALE_STEPS as f64;
    chart.draw_series((0..SCALE_STEPS).map(|i| {
        let v0 = lo + step * i as f64;
        Rectangle::new(
            [(0.0, v0), (1.0, v0 + step)],
            colour(v0 + step / 2.0, lo, hi).filled(),
        )
    }))?;
    Ok(())
}
