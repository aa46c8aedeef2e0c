//! The figures of steady turns: the handling diagram (steer torque against
//! lateral acceleration, one curve per speed, stable parts solid and
//! unstable dashed) and the hands-free turns over speed in the manner of
//! Basu-Mandal, Chatterjee and Papadopoulos (2007): lean and steer against
//! speed, stable turns filled, unstable open.

use plotters::prelude::*;

use super::axis::Linear;
use super::{
    Area, CURVE_COLOURS, Drawing, Key, Legend, PX, PlotError, SIZE, error, figure, marker, mesh,
    padded_range,
};
use crate::turn::SteadyTurn;

/// A handling diagram: the turns of each speed's sweep in lean.
#[derive(Debug, Clone, PartialEq)]
pub struct Handling {
    /// The bicycle, for the title.
    pub title: String,
    /// Each speed (m/s) with its turns by increasing |lean|.
    pub curves: Vec<(f64, Vec<SteadyTurn>)>,
}

/// The pieces of a curve where `stable` is the same, each piece sharing
/// its end point with the next so that the curve stays unbroken.
fn pieces(points: &[(f64, f64, bool)]) -> Vec<(bool, Vec<(f64, f64)>)> {
    let mut out: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
    for &(x, y, stable) in points {
        match out.last_mut() {
            Some((s, piece)) if *s == stable => piece.push((x, y)),
            Some((_, piece)) => {
                let joint = *piece.last().expect("a piece has a point");
                out.push((stable, vec![joint, (x, y)]));
            }
            None => out.push((stable, vec![(x, y)])),
        }
    }
    out
}

impl Drawing for Handling {
    fn svg(&self) -> Result<String, PlotError> {
        let all = || self.curves.iter().flat_map(|(_, turns)| turns.iter());
        let (x0, x1) = padded_range(all().map(|t| t.lateral_acceleration), 1.0)
            .ok_or_else(|| PlotError::new("plot: no steady turn to draw".into()))?;
        let (y0, y1) = padded_range(all().map(|t| t.steer_torque), 0.1).unwrap_or((-1.0, 1.0));
        figure(SIZE, &self.title, |area: &Area, legend: &Area| {
            let mut chart = ChartBuilder::on(area)
                .margin(12 * PX)
                .x_label_area_size(40 * PX)
                .y_label_area_size(64 * PX)
                .build_cartesian_2d(
                    Linear::rounded_out(x0, x1, 8),
                    Linear::rounded_out(y0, y1, 6),
                )
                .map_err(error)?;
            mesh(
                &mut chart,
                "lateral acceleration [m/s²]",
                "steer torque T_δ [N m]",
            )?;
            let mut legend = Legend::new(legend);
            for (k, (speed, turns)) in self.curves.iter().enumerate() {
                let colour = CURVE_COLOURS[k % CURVE_COLOURS.len()];
                let style = colour.stroke_width(2 * PX);
                let points: Vec<(f64, f64, bool)> = turns
                    .iter()
                    .map(|t| (t.lateral_acceleration, t.steer_torque, t.stable))
                    .collect();
                for (stable, piece) in pieces(&points) {
                    if stable {
                        chart
                            .draw_series(LineSeries::new(piece, style))
                            .map_err(error)?;
                    } else {
                        chart
                            .draw_series(DashedLineSeries::new(piece, 6 * PX, 4 * PX, style))
                            .map_err(error)?;
                    }
                }
                legend.row(Key::Line(colour), &format!("v = {speed} m/s"))?;
            }
            let grey = RGBColor(0x55, 0x55, 0x55);
            legend.row(Key::Line(grey), "stable")?;
            legend.row(Key::Dashed(grey), "unstable")?;
            Ok(())
        })
    }
}

/// The hands-free turns found at a set of leans, over speed.
#[derive(Debug, Clone, PartialEq)]
pub struct HandsFree {
    pub title: String,
    /// Every hands-free turn found.
    pub turns: Vec<SteadyTurn>,
    /// The capsize speed, marked where there is one, m/s.
    pub capsize: Option<f64>,
}

impl HandsFree {
    fn panel(&self, area: &Area, lean: bool) -> Result<(), PlotError> {
        let value = |t: &SteadyTurn| {
            if lean {
                t.lean.to_degrees()
            } else {
                t.steer.to_degrees()
            }
        };
        let (x0, x1) = padded_range(self.turns.iter().map(|t| t.speed).chain(self.capsize), 1.0)
            .unwrap_or((0.0, 10.0));
        let (y0, y1) = padded_range(self.turns.iter().map(value), 1.0).unwrap_or((-1.0, 1.0));
        let mut chart = ChartBuilder::on(area)
            .margin(12 * PX)
            .margin_top(8 * PX)
            .x_label_area_size(40 * PX)
            .y_label_area_size(64 * PX)
            .build_cartesian_2d(
                Linear::rounded_out(x0, x1, 8),
                Linear::rounded_out(y0, y1, 5),
            )
            .map_err(error)?;
        let (x_desc, y_desc) = if lean {
            ("", "lean φ [deg]")
        } else {
            ("speed v [m/s]", "steer δ [deg]")
        };
        mesh(&mut chart, x_desc, y_desc)?;
        if let Some(vc) = self.capsize {
            let grey = RGBColor(0x88, 0x88, 0x88);
            chart
                .draw_series(DashedLineSeries::new(
                    [(vc, y0), (vc, y1)],
                    4 * PX,
                    4 * PX,
                    grey.stroke_width(PX),
                ))
                .map_err(error)?;
        }
        chart
            .draw_series(
                self.turns
                    .iter()
                    .map(|t| marker((t.speed, value(t)), t.stable)),
            )
            .map_err(error)?;
        Ok(())
    }
}

impl Drawing for HandsFree {
    fn svg(&self) -> Result<String, PlotError> {
        if self.turns.is_empty() {
            return Err(PlotError::new(
                "plot: no hands-free turn to draw".to_string(),
            ));
        }
        figure(SIZE, &self.title, |area, legend| {
            let (top, bottom) = area.split_vertically(area.dim_in_pixel().1 / 2);
            self.panel(&top, true)?;
            self.panel(&bottom, false)?;
            let mut legend = Legend::new(legend);
            legend.row(Key::Marker { filled: true }, "stable")?;
            legend.row(Key::Marker { filled: false }, "unstable")?;
            if self.capsize.is_some() {
                legend.row(Key::Dashed(RGBColor(0x88, 0x88, 0x88)), "capsize speed")?;
            }
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::pieces;

    #[test]
    fn pieces_share_their_ends() {
        let p = pieces(&[(0.0, 0.0, true), (1.0, 1.0, true), (2.0, 0.0, false)]);
        assert_eq!(
            p,
            vec![
                (true, vec![(0.0, 0.0), (1.0, 1.0)]),
                (false, vec![(1.0, 1.0), (2.0, 0.0)]),
            ]
        );
    }
}
