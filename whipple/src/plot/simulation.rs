//! Figure 4 of Meijaard et al. (2007) for a simulation: the lean rate φ̇
//! and the steer rate δ̇ (left axis, rad/s) and the forward speed v (right
//! axis, m/s) against time.

use plotters::prelude::*;

use super::axis::Linear;
use super::{
    CURVE_COLOURS, Drawing, Key, Legend, PX, PlotError, SIZE, error, figure, mesh, padded_range,
    text,
};

/// Figure 4 of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulation {
    /// What is plotted, for the title (the bicycle's name first).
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
                .map(|s| (s.t, s.state.phi_dot, s.state.delta_dot, s.speed))
                .collect(),
        }
    }

    /// One column of the samples, where finite.
    fn series(&self, pick: fn(&(f64, f64, f64, f64)) -> f64) -> Vec<(f64, f64)> {
        self.samples
            .iter()
            .map(|s| (s.0, pick(s)))
            .filter(|(t, y)| t.is_finite() && y.is_finite())
            .collect()
    }

    /// The time, rate and speed axes.
    fn axes(&self) -> Result<(Linear, Linear, Linear), PlotError> {
        let none = |what: &str| PlotError::new(format!("plot: no finite {what} to draw"));
        let (t0, t1) =
            padded_range(self.samples.iter().map(|s| s.0), 1e-6).ok_or_else(|| none("samples"))?;
        let (r0, r1) = padded_range(self.samples.iter().flat_map(|s| [s.1, s.2]), 0.1)
            .ok_or_else(|| none("rates"))?;
        let (v0, v1) =
            padded_range(self.samples.iter().map(|s| s.3), 0.01).ok_or_else(|| none("speeds"))?;
        let first = self.samples.first().map_or(0.0, |s| s.0);
        let last = self.samples.last().map_or(1.0, |s| s.0);
        let time = if last > first {
            Linear::new(first, last, 10)
        } else {
            Linear::new(t0, t1, 10)
        };
        Ok((
            time,
            Linear::rounded_out(r0, r1, 8),
            Linear::rounded_out(v0, v1, 8),
        ))
    }
}

impl Drawing for Simulation {
    fn svg(&self) -> Result<String, PlotError> {
        let (time, rates, speeds) = self.axes()?;
        let colours = [CURVE_COLOURS[0], CURVE_COLOURS[1], CURVE_COLOURS[5]];
        figure(SIZE, &self.title, |area, legend| {
            let mut chart = ChartBuilder::on(area)
                .margin(12 * PX)
                .x_label_area_size(40 * PX)
                .y_label_area_size(64 * PX)
                .right_y_label_area_size(72 * PX)
                .build_cartesian_2d(time, rates)
                .map_err(error)?
                .set_secondary_coord(time, speeds);
            mesh(&mut chart, "time t [s]", "angular rate [rad/s]")?;
            chart
                .configure_secondary_axes()
                .y_desc("forward speed v [m/s]")
                .label_style(text(13))
                .axis_desc_style(text(14))
                .draw()
                .map_err(error)?;
            let style = |k: usize| colours[k].stroke_width(2 * PX);
            chart
                .draw_series(LineSeries::new(self.series(|s| s.1), style(0)))
                .map_err(error)?;
            let dashed = DashedLineSeries::new(self.series(|s| s.2), 6 * PX, 4 * PX, style(1));
            chart.draw_series(dashed).map_err(error)?;
            chart
                .draw_secondary_series(LineSeries::new(self.series(|s| s.3), style(2)))
                .map_err(error)?;
            let mut legend = Legend::new(legend);
            legend.row(Key::Line(colours[0]), "lean rate φ̇")?;
            legend.row(Key::Dashed(colours[1]), "steer rate δ̇")?;
            legend.row(Key::Line(colours[2]), "speed v (right)")
        })
    }
}
