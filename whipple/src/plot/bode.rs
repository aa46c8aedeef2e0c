//! Bode diagrams: magnitude (dB) above phase (degrees) against the
//! frequency on a logarithmic axis with every decade labelled, one curve
//! per speed.

use plotters::prelude::*;

use super::axis::{Linear, Logarithmic};
use super::{
    Area, CURVE_COLOURS, Drawing, Key, Legend, PX, PlotError, SIZE, error, figure, mesh,
    padded_range,
};
use crate::FrequencyResponse;

/// A Bode diagram of one input–output pair at one or more speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct Bode {
    /// What is plotted, for the title: the bicycle and "steer torque → lean".
    pub title: String,
    /// Each speed (m/s) with its response.
    pub curves: Vec<(f64, FrequencyResponse)>,
}

impl Bode {
    /// The frequency axis: every ω of the curves.
    fn frequencies(&self) -> Result<Logarithmic, PlotError> {
        let omegas = self
            .curves
            .iter()
            .flat_map(|(_, r)| r.omega.iter().copied());
        let (w0, w1) = omegas
            .filter(|w| *w > 0.0 && w.is_finite())
            .fold((f64::INFINITY, 0.0f64), |(a, b), w| (a.min(w), b.max(w)));
        if !(w0.is_finite() && w1 > w0) {
            return Err(PlotError::new("plot: no frequency range to draw".into()));
        }
        Ok(Logarithmic::new(w0, w1))
    }

    /// The axis of the magnitudes (`magnitude`) or the phases.
    fn values(&self, magnitude: bool) -> Linear {
        let pick = |r: &FrequencyResponse| {
            if magnitude {
                r.magnitude_db.clone()
            } else {
                r.phase_deg.clone()
            }
        };
        let values = self.curves.iter().flat_map(|(_, r)| pick(r));
        let (lo, hi) = padded_range(values, 1.0).unwrap_or((-1.0, 1.0));
        Linear::rounded_out(lo, hi, 6)
    }

    fn panel(&self, area: &Area, omega: Logarithmic, magnitude: bool) -> Result<(), PlotError> {
        let mut chart = ChartBuilder::on(area)
            .margin(12 * PX)
            .margin_top(8 * PX)
            .x_label_area_size(40 * PX)
            .y_label_area_size(64 * PX)
            .build_cartesian_2d(omega, self.values(magnitude))
            .map_err(error)?;
        let (x_desc, y_desc) = if magnitude {
            ("", "magnitude [dB]")
        } else {
            ("frequency ω [rad/s]", "phase [deg]")
        };
        mesh(&mut chart, x_desc, y_desc)?;
        for (k, (_, response)) in self.curves.iter().enumerate() {
            let values = if magnitude {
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
        Ok(())
    }
}

impl Drawing for Bode {
    fn svg(&self) -> Result<String, PlotError> {
        let omega = self.frequencies()?;
        figure(SIZE, &self.title, |area, legend| {
            let (top, bottom) = area.split_vertically(area.dim_in_pixel().1 / 2);
            self.panel(&top, omega, true)?;
            self.panel(&bottom, omega, false)?;
            let mut legend = Legend::new(legend);
            for (k, (speed, _)) in self.curves.iter().enumerate() {
                let colour = CURVE_COLOURS[k % CURVE_COLOURS.len()];
                legend.row(Key::Line(colour), &format!("v = {speed} m/s"))?;
            }
            Ok(())
        })
    }
}
