//! The figures: the paper's Figure 3 for one bicycle or several
//! ([`Eigenvalues`]), Bode diagrams ([`Bode`]), tornado charts of the
//! sensitivities ([`Tornado`]) and the paper's Figure 4 for a simulation
//! ([`Simulation`]).
//!
//! Drawn with plotters' SVG backend; [`png`] rasterizes the SVG with
//! resvg. Every figure has a title that names the bicycle, a grid, axes
//! with ticks at round numbers labelled with as many digits as the step
//! needs (every decade on a logarithmic axis), and its legend beside the
//! plot, never over the data. [`write()`] writes SVG or PNG by the file
//! name's extension, through a temporary file renamed into place.

mod axis;
mod bode;
mod eigenvalues;
mod simulation;
mod tornado;
mod turns;

use std::fmt;
use std::path::Path;
use std::sync::Arc;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

pub use axis::{Linear, Logarithmic};
pub use bode::Bode;
pub use eigenvalues::{Colouring, Curve, Eigenvalues, Locus};
pub use simulation::Simulation;
pub use tornado::Tornado;
pub use turns::{Handling, HandsFree};

/// Pixels per point: plotters places every vertex on a whole pixel, so a
/// figure is drawn at twice its nominal size to keep curves smooth.
const PX: u32 = 2;
/// Width and height of a figure in SVG user units (pixels).
const SIZE: (u32, u32) = (860 * PX, 500 * PX);
/// Width of the legend column on the right.
const LEGEND_WIDTH: u32 = 170 * PX;
/// Height of the title row, points.
const TITLE_HEIGHT: u32 = 26;
/// The typeface, as a CSS font list: what viewers and resvg pick from.
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";
/// Grid lines at the labelled ticks and between them.
const GRID: RGBColor = RGBColor(0xd8, 0xd8, 0xd8);
const GRID_LIGHT: RGBColor = RGBColor(0xf0, 0xf0, 0xf0);
/// Colours of successive curves (bicycles, speeds).
const CURVE_COLOURS: [RGBColor; 6] = [
    RGBColor(0x1f, 0x5f, 0xbf),
    RGBColor(0xc0, 0x39, 0x2b),
    RGBColor(0x2e, 0x8b, 0x3e),
    RGBColor(0x8e, 0x44, 0xad),
    RGBColor(0xd3, 0x84, 0x00),
    RGBColor(0x33, 0x33, 0x33),
];

/// Why a plot could not be made or written: what went wrong, and the
/// drawing library's, the rasterizer's or the operating system's error as
/// the [`source`](std::error::Error::source) where one is behind it.
#[non_exhaustive]
#[derive(Debug, Clone)]
pub struct PlotError {
    message: String,
    cause: Option<Arc<dyn std::error::Error + Send + Sync>>,
}

impl PlotError {
    /// An error of our own, with no error behind it.
    fn new(message: String) -> Self {
        PlotError {
            message,
            cause: None,
        }
    }
}

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for PlotError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.cause
            .as_deref()
            .map(|e| e as &(dyn std::error::Error + 'static))
    }
}

/// A failure of the drawing library or the rasterizer, kept as the source.
fn error(e: impl std::error::Error + Send + Sync + 'static) -> PlotError {
    PlotError {
        message: format!("plot: {e}"),
        cause: Some(Arc::new(e)),
    }
}

/// The file formats a figure is written in.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Svg,
    Png,
}

impl Format {
    /// The format a file name asks for by its extension (any case), if it
    /// is one of ours.
    pub fn of(path: &Path) -> Option<Format> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "svg" => Some(Format::Svg),
            "png" => Some(Format::Png),
            _ => None,
        }
    }
}

/// A figure that can be drawn as SVG.
pub trait Drawing {
    fn svg(&self) -> Result<String, PlotError>;
}

/// Writes `figure` to `path` as SVG or PNG, by the name's extension
/// ([`Format::of`]; any other is an error). The file is written beside
/// its destination and renamed into place, so a failure leaves no
/// half-written plot.
pub fn write(figure: &impl Drawing, path: &Path) -> Result<(), PlotError> {
    let format = Format::of(path).ok_or_else(|| {
        PlotError::new(format!(
            "{}: a plot is written as .svg or .png, not as this",
            path.display()
        ))
    })?;
    let svg = figure.svg()?;
    let bytes = match format {
        Format::Png => png(&svg)?,
        Format::Svg => svg.into_bytes(),
    };
    crate::files::write_atomically(path, &bytes).map_err(|e| PlotError {
        message: e.to_string(),
        cause: Some(Arc::new(e)),
    })
}

/// Rasterizes an SVG figure to PNG at its size, with the system's fonts
/// (the figure asks for DejaVu Sans or another sans-serif face).
pub fn png(svg: &str) -> Result<Vec<u8>, PlotError> {
    use resvg::{tiny_skia, usvg};
    let mut options = usvg::Options::default();
    options.fontdb_mut().load_system_fonts();
    let tree = usvg::Tree::from_str(svg, &options).map_err(error)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| PlotError::new("plot: empty image".into()))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(error)
}

/// A drawing area of an SVG figure.
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// A text style of `points` size.
fn text(points: u32) -> TextStyle<'static> {
    (FONT, points * PX).into_font().into()
}

/// Draws a figure of `size` into an SVG string: `draw` gets the plot area
/// (below the title) and the legend column.
fn figure(
    size: (u32, u32),
    title: &str,
    draw: impl FnOnce(&Area, &Area) -> Result<(), PlotError>,
) -> Result<String, PlotError> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE).map_err(error)?;
        let (head, body) = root.split_vertically(TITLE_HEIGHT * PX);
        head.draw(&Text::new(
            title.to_string(),
            (12 * PX as i32, (TITLE_HEIGHT * PX / 2) as i32),
            text(15).pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(error)?;
        let (plot, legend) = body.split_horizontally(size.0 - LEGEND_WIDTH);
        draw(&plot, &legend)?;
        root.present().map_err(error)?;
    }
    Ok(out)
}

/// The grid, ticks, tick labels and axis descriptions of a chart.
fn mesh<X, Y>(
    chart: &mut ChartContext<'_, SVGBackend<'_>, Cartesian2d<X, Y>>,
    x_desc: &str,
    y_desc: &str,
) -> Result<(), PlotError>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .bold_line_style(GRID.stroke_width(PX))
        .light_line_style(GRID_LIGHT.stroke_width(PX / 2))
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style(text(13))
        .axis_desc_style(text(14))
        .draw()
        .map_err(error)
}

/// The legend column: one row per entry, a key on the left and its label.
struct Legend<'a, 'b> {
    area: &'a Area<'b>,
    rows: i32,
}

/// What a legend row's key shows.
enum Key {
    Line(RGBColor),
    Dashed(RGBColor),
    Swatch(RGBColor),
    Marker { filled: bool },
}

impl<'a, 'b> Legend<'a, 'b> {
    fn new(area: &'a Area<'b>) -> Self {
        Legend { area, rows: 0 }
    }

    /// Adds a row.
    fn row(&mut self, key: Key, label: &str) -> Result<(), PlotError> {
        let px = PX as i32;
        let y = (36 + 22 * self.rows) * px;
        self.rows += 1;
        self.area
            .draw(&Text::new(
                truncate(label, 22),
                (44 * px, y),
                text(13).pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(error)?;
        let line = |from: i32, to: i32, colour: RGBColor| {
            PathElement::new([(from * px, y), (to * px, y)], colour.stroke_width(2 * PX))
        };
        match key {
            Key::Line(c) => self.area.draw(&line(8, 36, c)),
            Key::Dashed(c) => self
                .area
                .draw(&line(8, 18, c))
                .and_then(|()| self.area.draw(&line(26, 36, c))),
            Key::Swatch(c) => self.area.draw(&Rectangle::new(
                [(8 * px, y - 6 * px), (36 * px, y + 6 * px)],
                c.filled(),
            )),
            Key::Marker { filled } => self.area.draw(&marker((22 * px, y), filled)),
        }
        .map_err(error)
    }
}

/// The marker of a double root: filled where two real roots merge, open
/// where a pair splits.
fn marker<C>(at: C, filled: bool) -> Circle<C, u32> {
    let grey = RGBColor(0x44, 0x44, 0x44);
    let style = if filled {
        grey.filled()
    } else {
        grey.stroke_width(PX)
    };
    Circle::new(at, 4 * PX, style)
}

/// `label` cut to `n` characters, with an ellipsis.
fn truncate(label: &str, n: usize) -> String {
    if label.chars().count() <= n {
        label.to_string()
    } else {
        label.chars().take(n - 1).chain(['…']).collect()
    }
}

/// The polylines of `points` within `lo..=hi` in y: cut where they leave
/// the range, each piece ending on its edge.
fn clip(points: &[(f64, f64)], lo: f64, hi: f64) -> Vec<Vec<(f64, f64)>> {
    let inside = |y: f64| (lo..=hi).contains(&y);
    let edge = |a: (f64, f64), b: (f64, f64)| {
        let y = if a.1 > hi || b.1 > hi { hi } else { lo };
        let t = (y - a.1) / (b.1 - a.1);
        (a.0 + t * (b.0 - a.0), y)
    };
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut run: Vec<(f64, f64)> = Vec::new();
    for (k, &p) in points.iter().enumerate() {
        let previous = k.checked_sub(1).map(|j| points[j]);
        match (inside(p.1), previous) {
            (true, Some(q)) if !inside(q.1) => {
                run.push(edge(q, p));
                run.push(p);
            }
            (true, _) => run.push(p),
            (false, Some(q)) if inside(q.1) => {
                run.push(edge(q, p));
                out.push(std::mem::take(&mut run));
            }
            (false, _) => {}
        }
    }
    out.push(run);
    out.retain(|r| r.len() > 1);
    out
}

/// The range of `values` (finite ones) padded by 5 %, or ±`least`/2 about
/// their middle where they span less than `least`.
fn padded_range(values: impl Iterator<Item = f64>, least: f64) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return None;
    }
    let (lo, hi) = if hi - lo < least {
        let mid = 0.5 * (lo + hi);
        (mid - 0.5 * least, mid + 0.5 * least)
    } else {
        (lo, hi)
    };
    let pad = 0.05 * (hi - lo);
    Some((lo - pad, hi + pad))
}

#[cfg(test)]
mod tests {
    use super::clip;

    #[test]
    fn clipping_cuts_at_the_edges() {
        let points = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, -4.0), (4.0, 0.0)];
        let runs = clip(&points, -1.0, 1.0);
        assert_eq!(
            runs,
            vec![
                vec![(0.0, 0.0), (0.5, 1.0)],
                vec![(1.5, 1.0), (2.0, 0.0), (2.25, -1.0)],
                vec![(3.75, -1.0), (4.0, 0.0)],
            ]
        );
    }
}
