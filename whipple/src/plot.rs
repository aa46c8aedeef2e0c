//! Figure 3 of Meijaard et al. (2007) for any bicycle: the eigenvalues
//! against forward speed, real parts solid and imaginary parts dashed,
//! coloured by mode, with the self-stable range shaded and the weave,
//! capsize and double-root speeds marked (labels that would overprint are
//! stacked in rows above the plot).
//!
//! Drawn with plotters' SVG backend; [`png`] rasterizes the SVG with resvg.
//! The axes fit the data of the bicycle (every real part and every
//! positive imaginary part of the sweep), and the legend stands beside the
//! plot, never over a branch.

use std::fmt;
use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::{Bicycle, Mode, SweepPoint};

/// Pixels per point: plotters places every vertex on a whole pixel, so the
/// figure is drawn at twice its nominal size to keep curves smooth.
const PX: u32 = 2;
/// Width and height of the figure in SVG user units (pixels).
const SIZE: (u32, u32) = (860 * PX, 500 * PX);
/// Width of the legend column on the right.
const LEGEND_WIDTH: u32 = 150 * PX;
/// Room above the plot for the speed labels: [`LABEL_ROWS`] rows.
const TOP_MARGIN: u32 = 8 + LABEL_ROWS * LABEL_ROW;
/// Rows of speed labels, and the height of each.
const LABEL_ROWS: u32 = 3;
const LABEL_ROW: u32 = 17;
/// Points per curve: the sweep the figure is drawn from.
const SAMPLES: usize = 801;
/// The typeface, as a CSS font list: what viewers and resvg pick from.
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

/// Why a plot could not be made or written.
#[derive(Debug)]
pub struct PlotError(String);

impl fmt::Display for PlotError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for PlotError {}

fn error(e: impl fmt::Display) -> PlotError {
    PlotError(format!("plot: {e}"))
}

/// What Figure 3 shows of one bicycle over a range of speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The eigenvalues, finely sampled, with their modes and branches.
    pub sweep: Vec<SweepPoint>,
    pub weave_speed: Option<f64>,
    pub capsize_speed: Option<f64>,
    /// The double roots (v_d, s) where two real roots become the weave.
    pub double_roots: Vec<(f64, f64)>,
    /// Self-stable speed ranges within the plotted range.
    pub stable_speeds: Vec<(f64, f64)>,
}

impl Figure {
    /// Samples `bicycle` on [`v_min`, `v_max`] (`v_max > v_min ≥ 0`).
    pub fn new(bicycle: &Bicycle, v_min: f64, v_max: f64) -> Figure {
        let step = (v_max - v_min) / (SAMPLES - 1) as f64;
        let speeds: Vec<f64> = (0..SAMPLES).map(|i| v_min + i as f64 * step).collect();
        Figure {
            sweep: bicycle.sweep(&speeds),
            weave_speed: bicycle.weave_speed(),
            capsize_speed: bicycle.capsize_speed(),
            double_roots: bicycle.double_root_speeds(),
            stable_speeds: bicycle
                .stable_speeds(v_max)
                .into_iter()
                .filter_map(|(a, b)| (b > v_min).then_some((a.max(v_min), b)))
                .collect(),
        }
    }

    /// The figure as an SVG document.
    pub fn svg(&self) -> Result<String, PlotError> {
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
            root.fill(&WHITE).map_err(error)?;
            let (chart_area, legend_area) = root.split_horizontally(SIZE.0 - LEGEND_WIDTH);
            self.draw_chart(&chart_area)?;
            self.draw_legend(&legend_area)?;
            root.present().map_err(error)?;
        }
        Ok(out)
    }

    /// The ranges of the two axes, speed and eigenvalue.
    pub fn axes(&self) -> ((f64, f64), (f64, f64)) {
        (self.speed_range(), self.eigenvalue_range())
    }

    /// The speed axis: the sampled range.
    fn speed_range(&self) -> (f64, f64) {
        let first = self.sweep.first().map_or(0.0, |p| p.speed);
        let last = self.sweep.last().map_or(1.0, |p| p.speed);
        (first, last.max(first + 1e-9))
    }

    /// The eigenvalue axis: every real part and positive imaginary part,
    /// with zero, padded by 5 % and rounded out to the tick step.
    fn eigenvalue_range(&self) -> (f64, f64) {
        let values = self.sweep.iter().flat_map(|p| {
            p.eigenvalues
                .iter()
                .flat_map(|z| [z.re, z.im.max(0.0)])
                .filter(|x| x.is_finite())
        });
        let (lo, hi) = values.fold((0.0f64, 0.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
        let pad = 0.05 * (hi - lo).max(1.0);
        let step = nice_step(hi - lo + 2.0 * pad);
        (
            ((lo - pad) / step).floor() * step,
            ((hi + pad) / step).ceil() * step,
        )
    }

    fn draw_chart(&self, area: &DrawingArea<SVGBackend, Shift>) -> Result<(), PlotError> {
        let (v0, v1) = self.speed_range();
        let (y0, y1) = self.eigenvalue_range();
        let mut chart = ChartBuilder::on(area)
            .margin(12 * PX)
            .margin_top(TOP_MARGIN * PX)
            .x_label_area_size(44 * PX)
            .y_label_area_size(56 * PX)
            .build_cartesian_2d(v0..v1, y0..y1)
            .map_err(error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("forward speed v [m/s]")
            .y_desc("eigenvalue λ [1/s]: Re λ solid, Im λ dashed")
            .label_style((FONT, 13 * PX))
            .axis_desc_style((FONT, 14 * PX))
            .draw()
            .map_err(error)?;
        let shade = RGBColor(0xe3, 0xef, 0xe3).filled();
        for &(a, b) in &self.stable_speeds {
            chart
                .draw_series([Rectangle::new([(a, y0), (b.min(v1), y1)], shade)])
                .map_err(error)?;
        }
        chart
            .draw_series([PathElement::new(
                [(v0, 0.0), (v1, 0.0)],
                RGBColor(0x88, 0x88, 0x88).stroke_width(PX),
            )])
            .map_err(error)?;
        for run in self.runs() {
            let style = colour(run.mode).stroke_width(2 * PX);
            if run.imaginary {
                chart
                    .draw_series(DashedLineSeries::new(run.points, 6 * PX, 4 * PX, style))
                    .map_err(error)?;
            } else {
                chart
                    .draw_series(LineSeries::new(run.points, style))
                    .map_err(error)?;
            }
        }
        let grey = RGBColor(0x44, 0x44, 0x44);
        let mut marks: Vec<(f64, String)> = Vec::new();
        for (v, name) in [(self.weave_speed, "v_w"), (self.capsize_speed, "v_c")] {
            let Some(v) = v.filter(|v| (v0..=v1).contains(v)) else {
                continue;
            };
            chart
                .draw_series(DashedLineSeries::new(
                    [(v, y0), (v, y1)],
                    2 * PX,
                    3 * PX,
                    grey.stroke_width(PX),
                ))
                .map_err(error)?;
            marks.push((v, format!("{name} = {v:.3}")));
        }
        for &(v, s) in self
            .double_roots
            .iter()
            .filter(|(v, _)| (v0..=v1).contains(v))
        {
            chart
                .draw_series(DashedLineSeries::new(
                    [(v, y0), (v, y1)],
                    PX,
                    5 * PX,
                    RGBColor(0x99, 0x99, 0x99).stroke_width(PX),
                ))
                .map_err(error)?;
            if (y0..=y1).contains(&s) {
                chart
                    .draw_series([Circle::new((v, s), 4 * PX, grey.stroke_width(PX))])
                    .map_err(error)?;
            }
            marks.push((v, format!("v_d = {v:.3}")));
        }
        self.draw_labels(&chart, area, marks)
    }

    /// The speed labels above the plot, each centred on its speed; one
    /// that would overprint the label before it in a row goes to the next
    /// row (after [`LABEL_ROWS`], labels start again at the first).
    fn draw_labels(
        &self,
        chart: &ChartContext<SVGBackend, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
        area: &DrawingArea<SVGBackend, Shift>,
        mut marks: Vec<(f64, String)>,
    ) -> Result<(), PlotError> {
        marks.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (_, y1) = self.eigenvalue_range();
        let style = (FONT, 13 * PX).into_font().into_text_style(area);
        let mut row_ends = [i32::MIN; LABEL_ROWS as usize];
        for (k, (v, text)) in marks.into_iter().enumerate() {
            let (x, top) = chart.backend_coord(&(v, y1));
            let (width, _) = area.estimate_text_size(&text, &style).map_err(error)?;
            let half = width as i32 / 2 + 4 * PX as i32;
            let row = (0..LABEL_ROWS as usize)
                .find(|&r| row_ends[r] <= x - half)
                .unwrap_or(k % LABEL_ROWS as usize);
            row_ends[row] = x + half;
            let y = top - 4 * PX as i32 - (row as u32 * LABEL_ROW * PX) as i32;
            let label = Text::new(
                text,
                (x, y),
                style.pos(Pos::new(HPos::Center, VPos::Bottom)),
            );
            area.draw(&label).map_err(error)?;
        }
        Ok(())
    }

    /// One legend entry per mode that appears, then the shading.
    fn draw_legend(&self, area: &DrawingArea<SVGBackend, Shift>) -> Result<(), PlotError> {
        let modes = [
            Mode::Weave,
            Mode::Capsize,
            Mode::Castering,
            Mode::Oscillatory,
        ]
        .into_iter()
        .filter(|m| self.sweep.iter().any(|p| p.modes.contains(m)));
        let font = (FONT, 13 * PX).into_font();
        let px = PX as i32;
        let mut y = 48 * px;
        for m in modes {
            area.draw(&PathElement::new(
                [(8 * px, y), (36 * px, y)],
                colour(m).stroke_width(2 * PX),
            ))
            .map_err(error)?;
            area.draw(&Text::new(m.name(), (44 * px, y - 7 * px), font.clone()))
                .map_err(error)?;
            y += 22 * px;
        }
        if !self.stable_speeds.is_empty() {
            let shade = RGBColor(0xe3, 0xef, 0xe3).filled();
            area.draw(&Rectangle::new(
                [(8 * px, y - 5 * px), (36 * px, y + 5 * px)],
                shade,
            ))
            .map_err(error)?;
            area.draw(&Text::new("self-stable", (44 * px, y - 7 * px), font))
                .map_err(error)?;
        }
        Ok(())
    }

    /// The curves: for each root branch, its real part and (where
    /// positive) its imaginary part, cut where the branch's mode changes.
    /// Where two roots merge, a new run starts where the old one ended.
    fn runs(&self) -> Vec<Run> {
        let mut out = Vec::new();
        for branch in 0..4 {
            for imaginary in [false, true] {
                let mut run: Option<Run> = None;
                for point in &self.sweep {
                    let Some(i) = point.branches.iter().position(|&b| b == branch) else {
                        continue;
                    };
                    let (z, mode) = (point.eigenvalues[i], point.modes[i]);
                    let y = if imaginary { z.im } else { z.re };
                    // Never a non-finite coordinate in the SVG.
                    if (imaginary && z.im <= 0.0) || !(y.is_finite() && point.speed.is_finite()) {
                        out.extend(run.take());
                        continue;
                    }
                    let xy = (point.speed, y);
                    match &mut run {
                        Some(r) if r.mode == mode => r.points.push(xy),
                        _ => {
                            let joint = run.take().map(|r| {
                                let last = r.points.last().copied();
                                out.push(r);
                                last
                            });
                            let mut points: Vec<(f64, f64)> = joint.flatten().into_iter().collect();
                            points.push(xy);
                            run = Some(Run {
                                mode,
                                imaginary,
                                points,
                            });
                        }
                    }
                }
                out.extend(run);
            }
        }
        out.retain(|r| r.points.len() > 1);
        out
    }
}

/// One polyline of the figure.
struct Run {
    mode: Mode,
    imaginary: bool,
    points: Vec<(f64, f64)>,
}

fn colour(m: Mode) -> RGBColor {
    match m {
        Mode::Weave => RGBColor(0x1f, 0x5f, 0xbf),
        Mode::Capsize => RGBColor(0xc0, 0x39, 0x2b),
        Mode::Castering => RGBColor(0x2e, 0x8b, 0x3e),
        Mode::Oscillatory => RGBColor(0x8e, 0x44, 0xad),
    }
}

/// A 1, 2 or 5 times a power of ten that cuts `span` into about ten.
fn nice_step(span: f64) -> f64 {
    let raw = span / 10.0;
    let base = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|k| k * base)
        .find(|&s| s >= raw)
        .unwrap_or(base * 10.0)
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
        .ok_or_else(|| PlotError("plot: empty image".into()))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::identity(),
        &mut pixmap.as_mut(),
    );
    pixmap.encode_png().map_err(error)
}

/// The file formats a figure is written in.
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

/// A figure that can be drawn as SVG: [`Figure`] and [`Bode`].
pub trait Drawing {
    fn svg(&self) -> Result<String, PlotError>;
}

impl Drawing for Figure {
    fn svg(&self) -> Result<String, PlotError> {
        Figure::svg(self)
    }
}

/// Writes legend row `k`'s label in the legend column `area` and returns
/// the height at which its key is drawn (left of the label).
fn legend_label(
    area: &DrawingArea<SVGBackend, Shift>,
    k: usize,
    label: &str,
) -> Result<i32, PlotError> {
    let px = PX as i32;
    let y = (48 + 22 * k as i32) * px;
    area.draw(&Text::new(
        label.to_string(),
        (44 * px, y - 7 * px),
        (FONT, 13 * PX).into_font(),
    ))
    .map_err(error)?;
    Ok(y)
}

/// Writes `figure` to `path` as SVG or PNG, by the name's extension
/// ([`Format::of`]; any other is an error). The file is written beside
/// its destination and renamed into place, so a failure leaves no
/// half-written plot.
pub fn write(figure: &impl Drawing, path: &Path) -> Result<(), PlotError> {
    let format = Format::of(path).ok_or_else(|| {
        PlotError(format!(
            "{}: a plot is written as .svg or .png, not as this",
            path.display()
        ))
    })?;
    let svg = figure.svg()?;
    let bytes = match format {
        Format::Png => png(&svg)?,
        Format::Svg => svg.into_bytes(),
    };
    crate::files::write_atomically(path, &bytes).map_err(PlotError)
}

/// A Bode diagram: magnitude (dB) above phase (degrees) against the
/// frequency on a logarithmic axis, one curve per speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Bode {
    /// What is plotted, for the title: "steer torque → lean".
    pub title: String,
    /// Each speed (m/s) with its response.
    pub curves: Vec<(f64, crate::FrequencyResponse)>,
}

/// Colours of successive curves.
const CURVE_COLOURS: [RGBColor; 6] = [
    RGBColor(0x1f, 0x5f, 0xbf),
    RGBColor(0xc0, 0x39, 0x2b),
    RGBColor(0x2e, 0x8b, 0x3e),
    RGBColor(0x8e, 0x44, 0xad),
    RGBColor(0xd3, 0x84, 0x00),
    RGBColor(0x33, 0x33, 0x33),
];

impl Drawing for Bode {
    fn svg(&self) -> Result<String, PlotError> {
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
            root.fill(&WHITE).map_err(error)?;
            let (plots, legend) = root.split_horizontally(SIZE.0 - LEGEND_WIDTH);
            let (top, bottom) = plots.split_vertically(SIZE.1 / 2);
            let finite = |x: &f64| x.is_finite();
            let omegas = self
                .curves
                .iter()
                .flat_map(|(_, r)| r.omega.iter().copied());
            let (w0, w1) = omegas
                .filter(|w| *w > 0.0)
                .fold((f64::INFINITY, 0.0f64), |(a, b), w| (a.min(w), b.max(w)));
            if !(w0.is_finite() && w1 > w0) {
                return Err(PlotError("plot: no frequency range to draw".into()));
            }
            let range = |values: Vec<f64>| {
                let (lo, hi) = values
                    .iter()
                    .filter(|x| finite(x))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                        (a.min(x), b.max(x))
                    });
                if lo.is_finite() && hi > lo {
                    let pad = 0.05 * (hi - lo);
                    (lo - pad, hi + pad)
                } else {
                    (lo - 1.0, lo + 1.0)
                }
            };
            let magnitude: Vec<f64> = self
                .curves
                .iter()
                .flat_map(|(_, r)| r.magnitude_db.clone())
                .collect();
            let phase: Vec<f64> = self
                .curves
                .iter()
                .flat_map(|(_, r)| r.phase_deg.clone())
                .collect();
            let panels = [
                (&top, range(magnitude), "magnitude [dB]", true),
                (&bottom, range(phase), "phase [deg]", false),
            ];
            for (area, (y0, y1), label, is_magnitude) in panels {
                let mut chart = ChartBuilder::on(area)
                    .margin(12 * PX)
                    .margin_top(if is_magnitude { 28 * PX } else { 8 * PX })
                    .x_label_area_size(40 * PX)
                    .y_label_area_size(64 * PX)
                    .build_cartesian_2d((w0..w1).log_scale(), y0..y1)
                    .map_err(error)?;
                chart
                    .configure_mesh()
                    .disable_mesh()
                    .x_desc(if is_magnitude {
                        ""
                    } else {
                        "frequency ω [rad/s]"
                    })
                    .y_desc(label)
                    .label_style((FONT, 13 * PX))
                    .axis_desc_style((FONT, 14 * PX))
                    .draw()
                    .map_err(error)?;
                for (k, (_, response)) in self.curves.iter().enumerate() {
                    let values = if is_magnitude {
                        &response.magnitude_db
                    } else {
                        &response.phase_deg
                    };
                    let points: Vec<(f64, f64)> = response
                        .omega
                        .iter()
                        .copied()
                        .zip(values.iter().copied())
                        .filter(|(w, y)| *w > 0.0 && y.is_finite())
                        .collect();
                    let style = CURVE_COLOURS[k % CURVE_COLOURS.len()].stroke_width(2 * PX);
                    chart
                        .draw_series(LineSeries::new(points, style))
                        .map_err(error)?;
                }
                if is_magnitude {
                    let title = Text::new(
                        self.title.clone(),
                        (w0, y1),
                        (FONT, 14 * PX)
                            .into_font()
                            .into_text_style(area)
                            .pos(Pos::new(HPos::Left, VPos::Bottom)),
                    );
                    chart.plotting_area().draw(&title).map_err(error)?;
                }
            }
            let px = PX as i32;
            for (k, (speed, _)) in self.curves.iter().enumerate() {
                let y = legend_label(&legend, k, &format!("v = {speed} m/s"))?;
                legend
                    .draw(&PathElement::new(
                        [(8 * px, y), (36 * px, y)],
                        CURVE_COLOURS[k % CURVE_COLOURS.len()].stroke_width(2 * PX),
                    ))
                    .map_err(error)?;
            }
            root.present().map_err(error)?;
        }
        Ok(out)
    }
}

/// A tornado chart: the change of the weave and capsize speeds that a
/// +1 % change of each parameter makes, one row per parameter, the
/// largest effect at the top.
#[derive(Debug, Clone, PartialEq)]
pub struct Tornado {
    /// What is plotted, for the title.
    pub title: String,
    /// (parameter, Δv_w, Δv_c) in m/s, `None` where the speed has no
    /// derivative; in the order drawn, top first.
    pub rows: Vec<(String, Option<f64>, Option<f64>)>,
}

/// The colours of the weave and capsize bars.
const TORNADO_COLOURS: [RGBColor; 2] = [RGBColor(0x1f, 0x5f, 0xbf), RGBColor(0xc0, 0x39, 0x2b)];

impl Drawing for Tornado {
    fn svg(&self) -> Result<String, PlotError> {
        let n = self.rows.len();
        if n == 0 {
            return Err(PlotError("plot: no parameters to draw".into()));
        }
        let largest = self
            .rows
            .iter()
            .flat_map(|(_, w, c)| [w, c])
            .flatten()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let half = if largest > 0.0 && largest.is_finite() {
            1.1 * largest
        } else {
            1.0
        };
        let size = (SIZE.0, (110 + 26 * n as u32) * PX);
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
            root.fill(&WHITE).map_err(error)?;
            let (plot, legend) = root.split_horizontally(size.0 - LEGEND_WIDTH);
            let mut chart = ChartBuilder::on(&plot)
                .margin(12 * PX)
                .margin_top(30 * PX)
                .x_label_area_size(40 * PX)
                .y_label_area_size(90 * PX)
                .build_cartesian_2d(-half..half, 0.0..n as f64)
                .map_err(error)?;
            let names: Vec<&str> = self.rows.iter().map(|(p, _, _)| p.as_str()).collect();
            chart
                .configure_mesh()
                .disable_mesh()
                .y_labels(0)
                .x_label_formatter(&|x| format!("{}", x + 0.0))
                .x_desc("change of the speed for a +1 % change of the parameter [m/s]")
                .label_style((FONT, 13 * PX))
                .axis_desc_style((FONT, 14 * PX))
                .draw()
                .map_err(error)?;
            for (i, (_, w, c)) in self.rows.iter().enumerate() {
                let y = (n - i) as f64;
                for (k, (effect, (top, bottom))) in
                    [(w, (y - 0.12, y - 0.48)), (c, (y - 0.52, y - 0.88))]
                        .into_iter()
                        .enumerate()
                {
                    if let Some(e) = effect.filter(|e| e.is_finite()) {
                        chart
                            .draw_series([Rectangle::new(
                                [(0.0, top), (e, bottom)],
                                TORNADO_COLOURS[k].filled(),
                            )])
                            .map_err(error)?;
                    }
                }
            }
            chart
                .draw_series([PathElement::new(
                    [(0.0, 0.0), (0.0, n as f64)],
                    BLACK.stroke_width(PX),
                )])
                .map_err(error)?;
            let font = (FONT, 13 * PX).into_font();
            for (i, name) in names.iter().enumerate() {
                let (x, y) = chart.backend_coord(&(-half, (n - i) as f64 - 0.5));
                root.draw(&Text::new(
                    name.to_string(),
                    (x - 8 * PX as i32, y),
                    font.clone()
                        .into_text_style(&root)
                        .pos(Pos::new(HPos::Right, VPos::Center)),
                ))
                .map_err(error)?;
            }
            let (x, y) = chart.backend_coord(&(-half, n as f64));
            root.draw(&Text::new(
                self.title.clone(),
                (x, y - 10 * PX as i32),
                (FONT, 14 * PX)
                    .into_font()
                    .into_text_style(&root)
                    .pos(Pos::new(HPos::Left, VPos::Bottom)),
            ))
            .map_err(error)?;
            let px = PX as i32;
            for (k, label) in ["weave speed v_w", "capsize speed v_c"].iter().enumerate() {
                let y = legend_label(&legend, k, label)?;
                legend
                    .draw(&Rectangle::new(
                        [(8 * px, y - 6 * px), (36 * px, y + 6 * px)],
                        TORNADO_COLOURS[k].filled(),
                    ))
                    .map_err(error)?;
            }
            root.present().map_err(error)?;
        }
        Ok(out)
    }
}

/// Figure 4 of Meijaard et al. (2007) for a simulation: the lean rate φ̇
/// and the steer rate δ̇ (left axis, rad/s) and the forward speed v (right
/// axis, m/s) against time.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// What is plotted, for the title.
    pub title: String,
    /// (t, φ̇, δ̇, v) per sample; non-finite values are not drawn.
    pub samples: Vec<(f64, f64, f64, f64)>,
}

impl Simulation {
    /// The figure of a trajectory.
    pub fn of(title: String, run: &crate::nonlinear::Trajectory) -> Simulation {
        Simulation {
            title,
            samples: run
                .samples
                .iter()
                .map(|s| (s.t, s.state.phi_dot, s.state.delta_dot, s.v))
                .collect(),
        }
    }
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

impl Drawing for Simulation {
    fn svg(&self) -> Result<String, PlotError> {
        let finite = |x: &f64| x.is_finite();
        let (t0, t1) = padded_range(self.samples.iter().map(|s| s.0), 1e-6)
            .ok_or_else(|| PlotError("plot: no samples to draw".into()))?;
        let (t0, t1) = (t0.max(0.0), t1);
        let (r0, r1) = padded_range(self.samples.iter().flat_map(|s| [s.1, s.2]), 0.1)
            .ok_or_else(|| PlotError("plot: no finite rates to draw".into()))?;
        let (v0, v1) = padded_range(self.samples.iter().map(|s| s.3), 0.01)
            .ok_or_else(|| PlotError("plot: no finite speeds to draw".into()))?;
        let mut out = String::new();
        {
            let root = SVGBackend::with_string(&mut out, SIZE).into_drawing_area();
            root.fill(&WHITE).map_err(error)?;
            let (plot, legend) = root.split_horizontally(SIZE.0 - LEGEND_WIDTH);
            let mut chart = ChartBuilder::on(&plot)
                .margin(12 * PX)
                .margin_top(30 * PX)
                .x_label_area_size(40 * PX)
                .y_label_area_size(64 * PX)
                .right_y_label_area_size(72 * PX)
                .build_cartesian_2d(t0..t1, r0..r1)
                .map_err(error)?
                .set_secondary_coord(t0..t1, v0..v1);
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("time t [s]")
                .y_desc("angular rate [rad/s]")
                .label_style((FONT, 13 * PX))
                .axis_desc_style((FONT, 14 * PX))
                .draw()
                .map_err(error)?;
            chart
                .configure_secondary_axes()
                .y_desc("forward speed v [m/s]")
                .label_style((FONT, 13 * PX))
                .axis_desc_style((FONT, 14 * PX))
                .draw()
                .map_err(error)?;
            let colours = [CURVE_COLOURS[0], CURVE_COLOURS[1], CURVE_COLOURS[5]];
            let series = |pick: fn(&(f64, f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
                self.samples
                    .iter()
                    .map(|s| (s.0, pick(s)))
                    .filter(|(t, y)| finite(t) && finite(y))
                    .collect()
            };
            chart
                .draw_series(LineSeries::new(
                    series(|s| s.1),
                    colours[0].stroke_width(2 * PX),
                ))
                .map_err(error)?;
            chart
                .draw_series(DashedLineSeries::new(
                    series(|s| s.2),
                    (6 * PX) as i32,
                    (4 * PX) as i32,
                    colours[1].stroke_width(2 * PX),
                ))
                .map_err(error)?;
            chart
                .draw_secondary_series(LineSeries::new(
                    series(|s| s.3),
                    colours[2].stroke_width(2 * PX),
                ))
                .map_err(error)?;
            let title = Text::new(
                self.title.clone(),
                (t0, r1),
                (FONT, 14 * PX)
                    .into_font()
                    .into_text_style(&plot)
                    .pos(Pos::new(HPos::Left, VPos::Bottom)),
            );
            chart.plotting_area().draw(&title).map_err(error)?;
            let px = PX as i32;
            for (k, label) in ["lean rate φ̇", "steer rate δ̇", "speed v (right)"]
                .iter()
                .enumerate()
            {
                let y = legend_label(&legend, k, label)?;
                let style = colours[k].stroke_width(2 * PX);
                if k == 1 {
                    legend
                        .draw(&PathElement::new([(8 * px, y), (18 * px, y)], style))
                        .map_err(error)?;
                    legend
                        .draw(&PathElement::new([(26 * px, y), (36 * px, y)], style))
                        .map_err(error)?;
                } else {
                    legend
                        .draw(&PathElement::new([(8 * px, y), (36 * px, y)], style))
                        .map_err(error)?;
                }
            }
            root.present().map_err(error)?;
        }
        Ok(out)
    }
}
