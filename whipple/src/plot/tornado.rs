//! Tornado charts: the change of the weave and capsize speeds that a
//! +1 % change of each parameter makes, one row per parameter, the
//! largest effect at the top.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::Linear;
use super::{Drawing, Key, Legend, PX, PlotError, SIZE, error, figure, text};

/// The colours of the weave and capsize bars.
const COLOURS: [RGBColor; 2] = [RGBColor(0x1f, 0x5f, 0xbf), RGBColor(0xc0, 0x39, 0x2b)];

/// A tornado chart of the +1 % effects.
#[derive(Debug, Clone, PartialEq)]
pub struct Tornado {
    /// What is plotted, for the title (the bicycle's name first).
    pub title: String,
    /// (parameter, Δv_w, Δv_c) in m/s, `None` where the speed has no
    /// derivative; in the order drawn, top first.
    pub rows: Vec<(String, Option<f64>, Option<f64>)>,
}

impl Tornado {
    /// The effect axis: symmetric about 0, round ends.
    fn axis(&self) -> Linear {
        let largest = self
            .rows
            .iter()
            .flat_map(|(_, w, c)| [w, c])
            .flatten()
            .fold(0.0f64, |m, x| m.max(x.abs()));
        let half = if largest > 0.0 && largest.is_finite() {
            1.05 * largest
        } else {
            1.0
        };
        Linear::rounded_out(-half, half, 8)
    }
}

impl Drawing for Tornado {
    fn svg(&self) -> Result<String, PlotError> {
        let n = self.rows.len();
        if n == 0 {
            return Err(PlotError::new("plot: no parameters to draw".into()));
        }
        let axis = self.axis();
        let size = (SIZE.0, (120 + 26 * n as u32) * PX);
        figure(size, &self.title, |area, legend| {
            let mut chart = ChartBuilder::on(area)
                .margin(12 * PX)
                .x_label_area_size(40 * PX)
                .y_label_area_size(70 * PX)
                .build_cartesian_2d(axis, Linear::new(0.0, n as f64, 1))
                .map_err(error)?;
            chart
                .configure_mesh()
                .disable_y_mesh()
                .y_labels(0)
                .bold_line_style(super::GRID.stroke_width(PX))
                .light_line_style(super::GRID_LIGHT.stroke_width(PX / 2))
                .x_desc("change of the speed for a +1 % change of the parameter [m/s]")
                .label_style(text(13))
                .axis_desc_style(text(14))
                .draw()
                .map_err(error)?;
            for (i, (name, w, c)) in self.rows.iter().enumerate() {
                let y = (n - i) as f64;
                let bars = [(w, (y - 0.12, y - 0.48)), (c, (y - 0.52, y - 0.88))];
                for (k, (effect, (top, bottom))) in bars.into_iter().enumerate() {
                    if let Some(e) = effect.filter(|e| e.is_finite()) {
                        let bar = Rectangle::new([(0.0, top), (e, bottom)], COLOURS[k].filled());
                        chart.draw_series([bar]).map_err(error)?;
                    }
                }
                let (lo, _) = axis.range();
                let (x, y) = chart.backend_coord(&(lo, y - 0.5));
                let (dx, dy) = area.get_base_pixel();
                let (x, y) = (x - dx, y - dy);
                let style = text(13).pos(Pos::new(HPos::Right, VPos::Center));
                area.draw(&Text::new(name.clone(), (x - 8 * PX as i32, y), style))
                    .map_err(error)?;
            }
            let spine = [(0.0, 0.0), (0.0, n as f64)];
            chart
                .draw_series([PathElement::new(spine, BLACK.stroke_width(PX))])
                .map_err(error)?;
            let mut legend = Legend::new(legend);
            legend.row(Key::Swatch(COLOURS[0]), "weave speed v_w")?;
            legend.row(Key::Swatch(COLOURS[1]), "capsize speed v_c")
        })
    }
}
