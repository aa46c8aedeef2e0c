//! Figure 3 of Meijaard et al. (2007) for one bicycle or several: the
//! eigenvalues against forward speed, real parts solid and imaginary
//! parts dashed. One bicycle is coloured by mode, with its self-stable
//! range shaded; several are coloured by bicycle, each one's self-stable
//! range a bar of its colour along the bottom. The weave, capsize and
//! double-root speeds are marked, their labels stacked in rows above the
//! plot where they would overprint. A model of more degrees of freedom
//! (the leaning rider, [`Locus::of_model`]) has its root branches
//! coloured one colour each (its modes are not named) and the ends of its
//! stable ranges marked.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::Linear;
use super::{
    Area, CURVE_COLOURS, Drawing, Key, Legend, PX, PlotError, SIZE, clip, error, figure, marker,
    mesh, text,
};
use crate::{
    Bicycle, DoubleRoot, DoubleRootKind, LinearModel, Mode, SingularMass, SpeedRange, SweepPoint,
};

/// Points per curve: the sweep each locus is drawn from.
const SAMPLES: usize = 801;
/// The height of a row of speed labels, points.
const LABEL_ROW: u32 = 17;
/// The most rows of speed labels; beyond, labels start again at the first.
const MAX_LABEL_ROWS: u32 = 6;
/// Room for the chart's own margin, points.
const MARGIN: u32 = 12;
/// Width of the y label area, points.
const Y_LABELS: u32 = 56;

/// What colours a curve of one bicycle's Figure 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colouring {
    /// The Whipple bicycle's mode.
    Mode(Mode),
    /// A root branch of a model whose modes are not named.
    Branch(usize),
}

/// One polyline of the figure: a root branch's real or imaginary part
/// over a stretch of speeds with one colouring.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    pub colouring: Colouring,
    pub imaginary: bool,
    /// (speed, value), in order of speed.
    pub points: Vec<(f64, f64)>,
}

/// What Figure 3 shows of one bicycle.
#[derive(Debug, Clone, PartialEq)]
pub struct Locus {
    /// The bicycle's name, for the title and legend.
    pub name: String,
    /// The Whipple bicycle's eigenvalues, finely sampled, with their modes
    /// and branches (empty for a model of more degrees of freedom).
    pub sweep: Vec<SweepPoint>,
    /// The curves drawn.
    pub curves: Vec<Curve>,
    /// The speeds sampled.
    pub speeds: (f64, f64),
    /// Whether the ends of the stable ranges are marked (a model without
    /// named weave and capsize speeds).
    pub mark_range_ends: bool,
    pub weave_speed: Option<f64>,
    pub capsize_speed: Option<f64>,
    /// Where the number of real eigenvalues changes.
    pub double_roots: Vec<DoubleRoot>,
    /// Self-stable speed ranges within the plotted range.
    pub stable_speeds: Vec<SpeedRange>,
}

impl Locus {
    /// Samples `bicycle` on `v_min..=v_max` (`v_max > v_min ≥ 0`).
    pub fn new(bicycle: &Bicycle, v_min: f64, v_max: f64) -> Locus {
        let step = (v_max - v_min) / (SAMPLES - 1) as f64;
        let speeds: Vec<f64> = (0..SAMPLES).map(|i| v_min + i as f64 * step).collect();
        let sweep = bicycle.sweep(&speeds);
        Locus {
            name: bicycle.name.clone().unwrap_or_else(|| "bicycle".into()),
            curves: runs(&sweep),
            sweep,
            speeds: (v_min, v_max),
            mark_range_ends: false,
            weave_speed: bicycle.weave_speed(),
            capsize_speed: bicycle.capsize_speed(),
            double_roots: bicycle.double_roots(),
            stable_speeds: bicycle
                .stable_speeds(v_max)
                .into_iter()
                .filter(|r| r.high > v_min)
                .map(|r| SpeedRange {
                    low: r.low.max(v_min),
                    ..r
                })
                .collect(),
        }
    }
}

impl Locus {
    /// Samples the linear model `model` (of any order) on
    /// `v_min..=v_max`: its eigenvalues, followed along continuous branches
    /// (each speed's matched to the nearest of the speed before), and its
    /// stable ranges.
    pub fn of_model(
        name: &str,
        model: &LinearModel,
        v_min: f64,
        v_max: f64,
    ) -> Result<Locus, SingularMass> {
        let step = (v_max - v_min) / (SAMPLES - 1) as f64;
        let mut branches: Vec<Vec<(f64, crate::Complex64)>> = Vec::new();
        for i in 0..SAMPLES {
            let v = v_min + i as f64 * step;
            let mut z = model.eigenvalues(v)?;
            if branches.is_empty() {
                branches = z.iter().map(|&z| vec![(v, z)]).collect();
                continue;
            }
            // Each branch takes the nearest eigenvalue still free.
            for branch in &mut branches {
                let last = branch.last().expect("a point").1;
                let (k, _) = z
                    .iter()
                    .enumerate()
                    .map(|(k, w)| (k, (w - last).norm()))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .expect("as many eigenvalues as branches");
                branch.push((v, z.swap_remove(k)));
            }
        }
        let mut curves = Vec::new();
        for (b, branch) in branches.iter().enumerate() {
            for imaginary in [false, true] {
                let mut points = Vec::new();
                for &(v, z) in branch {
                    let y = if imaginary { z.im } else { z.re };
                    if (imaginary && z.im <= 0.0) || !y.is_finite() {
                        if points.len() > 1 {
                            curves.push(Curve {
                                colouring: Colouring::Branch(b),
                                imaginary,
                                points: std::mem::take(&mut points),
                            });
                        }
                        points.clear();
                        continue;
                    }
                    points.push((v, y));
                }
                if points.len() > 1 {
                    curves.push(Curve {
                        colouring: Colouring::Branch(b),
                        imaginary,
                        points,
                    });
                }
            }
        }
        Ok(Locus {
            name: name.to_string(),
            sweep: Vec::new(),
            curves,
            speeds: (v_min, v_max),
            mark_range_ends: true,
            weave_speed: None,
            capsize_speed: None,
            double_roots: Vec::new(),
            stable_speeds: model
                .stable_speeds(v_max)?
                .into_iter()
                .filter(|r| r.high > v_min)
                .map(|r| SpeedRange {
                    low: r.low.max(v_min),
                    ..r
                })
                .collect(),
        })
    }
}

/// Figure 3: the eigenvalues of one or more bicycles against speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigenvalues {
    pub loci: Vec<Locus>,
    /// The eigenvalue axis, if fixed (the paper's is −10..10 1/s); by
    /// default it fits every real part and positive imaginary part.
    pub ylim: Option<(f64, f64)>,
}

impl Eigenvalues {
    /// Figure 3 of the loci given.
    pub fn of(loci: Vec<Locus>) -> Eigenvalues {
        Eigenvalues { loci, ylim: None }
    }

    /// Figure 3 of each of `bicycles` over `v_min..=v_max`.
    pub fn new(bicycles: &[&Bicycle], v_min: f64, v_max: f64) -> Eigenvalues {
        Eigenvalues {
            loci: bicycles
                .iter()
                .map(|b| Locus::new(b, v_min, v_max))
                .collect(),
            ylim: None,
        }
    }

    /// The same figure with the eigenvalue axis over `lo..hi`.
    pub fn with_ylim(self, lo: f64, hi: f64) -> Eigenvalues {
        Eigenvalues {
            ylim: Some((lo, hi)),
            ..self
        }
    }

    /// The title: the bicycles' names.
    pub fn title(&self) -> String {
        let names: Vec<&str> = self.loci.iter().map(|l| l.name.as_str()).collect();
        format!("Eigenvalues against forward speed: {}", names.join(", "))
    }

    /// The ranges of the two axes, speed and eigenvalue.
    pub fn axes(&self) -> ((f64, f64), (f64, f64)) {
        (self.speed_axis().range(), self.eigenvalue_axis().range())
    }

    fn speed_axis(&self) -> Linear {
        let (lo, hi) = self
            .loci
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), l| {
                (a.min(l.speeds.0), b.max(l.speeds.1))
            });
        if lo.is_finite() {
            Linear::new(lo, hi.max(lo + 1e-9), 10)
        } else {
            Linear::new(0.0, 1.0, 10)
        }
    }

    /// Every real part and positive imaginary part, with zero, padded by
    /// 5 % and rounded out to the tick step; or the fixed range.
    fn eigenvalue_axis(&self) -> Linear {
        if let Some((lo, hi)) = self.ylim {
            return Linear::new(lo, hi, 10);
        }
        let values = self
            .loci
            .iter()
            .flat_map(|l| &l.curves)
            .flat_map(|c| c.points.iter().map(|&(_, y)| y))
            .filter(|x| x.is_finite());
        let (lo, hi) = values.fold((0.0f64, 0.0f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
        let pad = 0.05 * (hi - lo).max(1.0);
        Linear::rounded_out(lo - pad, hi + pad, 10)
    }

    /// The speed marks, each with its label and colour.
    fn marks(&self) -> Vec<Mark> {
        let (v0, v1) = self.speed_axis().range();
        let several = self.loci.len() > 1;
        let mut marks = Vec::new();
        for (k, locus) in self.loci.iter().enumerate() {
            let colour = if several {
                CURVE_COLOURS[k % CURVE_COLOURS.len()]
            } else {
                RGBColor(0x44, 0x44, 0x44)
            };
            let speeds = [("v_w", locus.weave_speed), ("v_c", locus.capsize_speed)];
            for (name, v) in speeds {
                if let Some(v) = v.filter(|v| (v0..=v1).contains(v)) {
                    marks.push(Mark::speed(v, name, colour, None));
                }
            }
            if locus.mark_range_ends {
                for r in &locus.stable_speeds {
                    for end in [r.low, r.high] {
                        if end > v0 && end < v1 {
                            marks.push(Mark::speed(end, "v", colour, None));
                        }
                    }
                }
            }
            for d in locus
                .double_roots
                .iter()
                .filter(|d| (v0..=v1).contains(&d.speed))
            {
                marks.push(Mark::speed(d.speed, "v_d", colour, Some(*d)));
            }
        }
        marks.sort_by(|a, b| a.speed.total_cmp(&b.speed));
        marks
    }
}

/// A speed marked on the plot.
struct Mark {
    speed: f64,
    label: String,
    colour: RGBColor,
    double_root: Option<DoubleRoot>,
}

impl Mark {
    fn speed(speed: f64, name: &str, colour: RGBColor, double_root: Option<DoubleRoot>) -> Mark {
        Mark {
            speed,
            label: format!("{name} = {speed:.3}"),
            colour,
            double_root,
        }
    }
}

/// The row of each label (0 nearest the plot), placed left to right: a
/// label that would overprint the one before it in a row goes to the
/// next; `x` maps a speed to its pixel column.
fn label_rows(marks: &[Mark], x: impl Fn(f64) -> i32) -> Vec<u32> {
    let mut ends: Vec<i32> = Vec::new();
    marks
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let at = x(m.speed);
            // 13 pt: about 0.62 of the size per character, and a gap.
            let half =
                (m.label.chars().count() as f64 * 0.31 * 13.0 * PX as f64) as i32 + 4 * PX as i32;
            let row = match ends.iter().position(|&end| end <= at - half) {
                Some(r) => r,
                None if (ends.len() as u32) < MAX_LABEL_ROWS => {
                    ends.push(i32::MIN);
                    ends.len() - 1
                }
                None => k % MAX_LABEL_ROWS as usize,
            };
            ends[row] = at + half;
            row as u32
        })
        .collect()
}

/// The mode colours of the paper's Figure 3.
fn mode_colour(m: Mode) -> RGBColor {
    match m {
        Mode::Weave => RGBColor(0x1f, 0x5f, 0xbf),
        Mode::Capsize => RGBColor(0xc0, 0x39, 0x2b),
        Mode::Castering => RGBColor(0x2e, 0x8b, 0x3e),
        Mode::Oscillatory => RGBColor(0x8e, 0x44, 0xad),
    }
}

/// The curves of a Whipple bicycle's `sweep`: for each root branch, its
/// real part and (where positive) its imaginary part, cut where the
/// branch's mode changes. Where two roots merge, a new run starts where the
/// old one ended.
fn runs(sweep: &[SweepPoint]) -> Vec<Curve> {
    let mut out = Vec::new();
    for branch in 0..4 {
        for imaginary in [false, true] {
            let mut run: Option<Curve> = None;
            for point in sweep {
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
                let colouring = Colouring::Mode(mode);
                match &mut run {
                    Some(r) if r.colouring == colouring => r.points.push(xy),
                    _ => {
                        let joint = run.take().and_then(|r| {
                            let last = r.points.last().copied();
                            out.push(r);
                            last
                        });
                        run = Some(Curve {
                            colouring,
                            imaginary,
                            points: joint.into_iter().chain([xy]).collect(),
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

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<Linear, Linear>>;

impl Eigenvalues {
    fn draw_stable(&self, chart: &mut Chart) -> Result<(), PlotError> {
        let (y0, y1) = self.eigenvalue_axis().range();
        let (_, v1) = self.speed_axis().range();
        let several = self.loci.len() > 1;
        for (k, locus) in self.loci.iter().enumerate() {
            // One bicycle: the whole height; several: a bar each at the bottom.
            let (colour, top, bottom) = if several {
                let bar = (y1 - y0) / 60.0;
                let c = CURVE_COLOURS[k % CURVE_COLOURS.len()].mix(0.35);
                (c, y0 + bar * (k + 1) as f64, y0 + bar * k as f64)
            } else {
                (RGBColor(0xe3, 0xef, 0xe3).mix(1.0), y1, y0)
            };
            for r in &locus.stable_speeds {
                let rect =
                    Rectangle::new([(r.low, top), (r.high.min(v1), bottom)], colour.filled());
                chart.draw_series([rect]).map_err(error)?;
            }
        }
        Ok(())
    }

    fn draw_curves(&self, chart: &mut Chart) -> Result<(), PlotError> {
        let (y0, y1) = self.eigenvalue_axis().range();
        let several = self.loci.len() > 1;
        for (k, locus) in self.loci.iter().enumerate() {
            for run in &locus.curves {
                let colour = match run.colouring {
                    _ if several => CURVE_COLOURS[k % CURVE_COLOURS.len()],
                    Colouring::Mode(m) => mode_colour(m),
                    Colouring::Branch(b) => CURVE_COLOURS[b % CURVE_COLOURS.len()],
                };
                let style = colour.stroke_width(2 * PX);
                for piece in clip(&run.points, y0, y1) {
                    if run.imaginary {
                        let dashes = DashedLineSeries::new(piece, 6 * PX, 4 * PX, style);
                        chart.draw_series(dashes).map_err(error)?;
                    } else {
                        chart
                            .draw_series(LineSeries::new(piece, style))
                            .map_err(error)?;
                    }
                }
            }
        }
        Ok(())
    }

    fn draw_marks(&self, chart: &mut Chart, marks: &[Mark]) -> Result<(), PlotError> {
        let (y0, y1) = self.eigenvalue_axis().range();
        for m in marks {
            let (dash, gap) = if m.double_root.is_some() {
                (PX, 5 * PX)
            } else {
                (2 * PX, 3 * PX)
            };
            let line = [(m.speed, y0), (m.speed, y1)];
            let style = m.colour.mix(0.8).stroke_width(PX);
            chart
                .draw_series(DashedLineSeries::new(line, dash, gap, style))
                .map_err(error)?;
            if let Some(d) = m.double_root.filter(|d| (y0..=y1).contains(&d.root)) {
                let filled = d.kind == DoubleRootKind::Merge;
                chart
                    .draw_series([marker((d.speed, d.root), filled)])
                    .map_err(error)?;
            }
        }
        Ok(())
    }

    fn draw_labels(
        &self,
        chart: &Chart,
        area: &Area,
        marks: &[Mark],
        rows: &[u32],
    ) -> Result<(), PlotError> {
        let (_, y1) = self.eigenvalue_axis().range();
        // The chart's coordinates are the whole figure's; the area's start
        // below the title.
        let (dx, dy) = area.get_base_pixel();
        for (m, &row) in marks.iter().zip(rows) {
            let (x, top) = chart.backend_coord(&(m.speed, y1));
            let (x, top) = (x - dx, top - dy);
            let y = top - 4 * PX as i32 - (row * LABEL_ROW * PX) as i32;
            let style = text(13)
                .color(&m.colour)
                .pos(Pos::new(HPos::Center, VPos::Bottom));
            area.draw(&Text::new(m.label.clone(), (x, y), style))
                .map_err(error)?;
        }
        Ok(())
    }

    fn draw_legend(&self, area: &Area) -> Result<(), PlotError> {
        let mut legend = Legend::new(area);
        if self.loci.len() > 1 {
            for (k, locus) in self.loci.iter().enumerate() {
                legend.row(
                    Key::Line(CURVE_COLOURS[k % CURVE_COLOURS.len()]),
                    &locus.name,
                )?;
            }
        } else {
            let modes = [
                Mode::Weave,
                Mode::Capsize,
                Mode::Castering,
                Mode::Oscillatory,
            ];
            let shown = |c: Colouring| {
                self.loci
                    .iter()
                    .flat_map(|l| &l.curves)
                    .any(|r| r.colouring == c)
            };
            for m in modes {
                if shown(Colouring::Mode(m)) {
                    legend.row(Key::Line(mode_colour(m)), &m.to_string())?;
                }
            }
            if shown(Colouring::Branch(0)) {
                legend.row(Key::Line(CURVE_COLOURS[0]), "a colour per root")?;
            }
        }
        legend.row(Key::Line(RGBColor(0x55, 0x55, 0x55)), "Re λ")?;
        legend.row(Key::Dashed(RGBColor(0x55, 0x55, 0x55)), "Im λ")?;
        let stable = self.loci.iter().any(|l| !l.stable_speeds.is_empty());
        if stable && self.loci.len() == 1 {
            legend.row(Key::Swatch(RGBColor(0xe3, 0xef, 0xe3)), "self-stable")?;
        } else if stable {
            legend.row(
                Key::Swatch(RGBColor(0xb0, 0xb0, 0xb0)),
                "self-stable (bars)",
            )?;
        }
        let kinds = self
            .loci
            .iter()
            .flat_map(|l| &l.double_roots)
            .map(|d| d.kind);
        let kinds: Vec<DoubleRootKind> = kinds.collect();
        if kinds.contains(&DoubleRootKind::Merge) {
            legend.row(Key::Marker { filled: true }, "v_d: reals merge")?;
        }
        if kinds.contains(&DoubleRootKind::Split) {
            legend.row(Key::Marker { filled: false }, "v_d: a pair splits")?;
        }
        Ok(())
    }
}

impl Drawing for Eigenvalues {
    fn svg(&self) -> Result<String, PlotError> {
        let (speeds, eigenvalues) = (self.speed_axis(), self.eigenvalue_axis());
        let marks = self.marks();
        // The label rows, from where the chart will put each speed.
        let (left, right) = (
            ((MARGIN + Y_LABELS) * PX) as f64,
            (SIZE.0 - super::LEGEND_WIDTH - MARGIN * PX) as f64,
        );
        let (v0, v1) = speeds.range();
        let rows = label_rows(&marks, |v| {
            (left + (v - v0) / (v1 - v0) * (right - left)) as i32
        });
        let used = rows.iter().map(|r| r + 1).max().unwrap_or(0);
        figure(SIZE, &self.title(), |area, legend| {
            let mut chart = ChartBuilder::on(area)
                .margin(MARGIN * PX)
                .margin_top((8 + used * LABEL_ROW) * PX)
                .x_label_area_size(44 * PX)
                .y_label_area_size(Y_LABELS * PX)
                .build_cartesian_2d(speeds, eigenvalues)
                .map_err(error)?;
            self.draw_stable(&mut chart)?;
            mesh(&mut chart, "forward speed v [m/s]", "eigenvalue λ [1/s]")?;
            let zero = [(v0, 0.0), (v1, 0.0)];
            let axis = PathElement::new(zero, RGBColor(0x88, 0x88, 0x88).stroke_width(PX));
            chart.draw_series([axis]).map_err(error)?;
            self.draw_curves(&mut chart)?;
            self.draw_marks(&mut chart, &marks)?;
            self.draw_labels(&chart, area, &marks, &rows)?;
            self.draw_legend(legend)
        })
    }
}
