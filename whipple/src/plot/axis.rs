//! Axes with ticks at round numbers: a step of 1, 2 or 5 times a power of
//! ten, every label printed with as many digits as the step needs (never
//! the raw float: `0.1` and `-0.05`, not `0.1000000000000001`). A
//! logarithmic axis labels every decade.

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};

/// A step of 1, 2 or 5 times a power of ten that cuts `span` into at most
/// `target` pieces (and about that many).
pub(crate) fn nice_step(span: f64, target: usize) -> f64 {
    let span = if span.is_finite() && span > 0.0 {
        span
    } else {
        1.0
    };
    let raw = span / target.max(1) as f64;
    let base = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|k| k * base)
        .find(|&s| s >= raw * (1.0 - 1e-12))
        .unwrap_or(base * 10.0)
}

/// The digits after the decimal point that multiples of `step` need.
fn digits(step: f64) -> usize {
    let exponent = step.log10().floor();
    // 2.5 × 10^k never occurs (steps are 1, 2, 5 × 10^k), so the
    // exponent alone decides.
    if exponent >= 0.0 {
        0
    } else {
        (-exponent) as usize
    }
}

/// `x` printed with `digits` decimals; −0 prints as 0. Numbers of 10⁶ and
/// more, or below 10⁻⁴ (but not 0), in exponent form.
pub(crate) fn label(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return if digits > 4 {
            "0".into()
        } else {
            format!("{:.digits$}", 0.0)
        };
    }
    if x != 0.0 && (x.abs() >= 1e6 || digits > 4) {
        let text = format!("{x:e}");
        return shorten_exponent(&text);
    }
    format!("{x:.digits$}")
}

/// `1.5e-7` stays, `5.000000000000001e-5` becomes `5e-5`: at most four
/// significant digits in the mantissa.
fn shorten_exponent(text: &str) -> String {
    let Some((mantissa, exponent)) = text.split_once('e') else {
        return text.to_string();
    };
    let m: f64 = mantissa.parse().unwrap_or(0.0);
    let m = format!("{m:.3}");
    let m = m.trim_end_matches('0').trim_end_matches('.');
    format!("{m}e{exponent}")
}

/// A linear axis over `lo..hi` with ticks at the multiples of a nice step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear {
    lo: f64,
    hi: f64,
    step: f64,
}

impl Linear {
    /// The axis over exactly `lo..hi`, about `target` ticks.
    pub fn new(lo: f64, hi: f64, target: usize) -> Linear {
        let (lo, hi) = ordered(lo, hi);
        Linear {
            lo,
            hi,
            step: nice_step(hi - lo, target),
        }
    }

    /// The axis over `lo..hi` widened to the nearest multiples of its step.
    pub fn rounded_out(lo: f64, hi: f64, target: usize) -> Linear {
        let inner = Linear::new(lo, hi, target);
        let step = inner.step;
        Linear {
            lo: (inner.lo / step).floor() * step,
            hi: (inner.hi / step).ceil() * step,
            step,
        }
    }

    /// Both ends.
    pub fn range(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }

    /// The tick step.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// The ticks: every multiple of the step within the range.
    pub fn ticks(&self) -> Vec<f64> {
        multiples(self.lo, self.hi, self.step)
    }

    /// The label of a tick.
    pub fn label(&self, x: f64) -> String {
        label(x, digits(self.step))
    }

    /// The light grid lines between ticks: 5 per step of 1 or 5, 4 per 2.
    fn minor_ticks(&self) -> Vec<f64> {
        let mantissa = self.step / 10f64.powf(self.step.log10().floor());
        let parts = if (mantissa - 2.0).abs() < 0.5 {
            4.0
        } else {
            5.0
        };
        multiples(self.lo, self.hi, self.step / parts)
    }
}

/// `lo..hi` in order, never empty: a degenerate range is widened by one.
fn ordered(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    if hi > lo {
        (lo, hi)
    } else {
        (lo - 0.5, hi + 0.5)
    }
}

/// Every multiple of `step` in `lo..=hi` (to within rounding), each
/// computed as k × step so that none carries a sum's error.
fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if !(step > 0.0 && lo.is_finite() && hi.is_finite()) {
        return Vec::new();
    }
    let slack = 1e-9;
    let first = (lo / step - slack).ceil();
    let last = (hi / step + slack).floor();
    if last - first > 10_000.0 {
        return Vec::new();
    }
    (first as i64..=last as i64)
        .map(|k| k as f64 * step)
        .collect()
}

fn map_linear(v: f64, lo: f64, hi: f64, pixels: (i32, i32)) -> i32 {
    let t = (v - lo) / (hi - lo);
    let size = f64::from(pixels.1 - pixels.0);
    (f64::from(pixels.0) + t * size).round() as i32
}

impl Ranged for Linear {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, pixels: (i32, i32)) -> i32 {
        map_linear(*v, self.lo, self.hi, pixels)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.max_num_points() == 0 {
            Vec::new()
        } else if hint.weight().allow_light_points() {
            self.minor_ticks()
        } else {
            self.ticks()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Linear {
    fn format_ext(&self, value: &f64) -> String {
        self.label(*value)
    }
}

/// A logarithmic axis over `lo..hi` (both positive): a labelled tick at
/// every decade, light lines at 2–9 times each.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Logarithmic {
    lo: f64,
    hi: f64,
}

impl Logarithmic {
    pub fn new(lo: f64, hi: f64) -> Logarithmic {
        let (lo, hi) = ordered(lo, hi);
        Logarithmic { lo, hi }
    }

    /// Every power of ten within the range; where there are fewer than
    /// two, the 2 and 5 multiples too.
    pub fn ticks(&self) -> Vec<f64> {
        let decades = self.multiples(&[1.0]);
        if decades.len() >= 2 {
            decades
        } else {
            self.multiples(&[1.0, 2.0, 5.0])
        }
    }

    /// The label of a tick: `0.01`, `1`, `100`, or `1e-5` far from 1.
    pub fn label(&self, x: f64) -> String {
        let exponent = x.log10().floor();
        label(
            x,
            if exponent < 0.0 {
                (-exponent) as usize
            } else {
                0
            },
        )
    }

    fn multiples(&self, mantissas: &[f64]) -> Vec<f64> {
        if !(self.lo > 0.0 && self.hi.is_finite()) {
            return Vec::new();
        }
        let (first, last) = (
            self.lo.log10().floor() as i32,
            self.hi.log10().ceil() as i32,
        );
        let mut out = Vec::new();
        for e in first..=last.min(first + 400) {
            for m in mantissas {
                let x = m * 10f64.powi(e);
                if x >= self.lo * (1.0 - 1e-9) && x <= self.hi * (1.0 + 1e-9) {
                    out.push(x);
                }
            }
        }
        out
    }
}

impl Ranged for Logarithmic {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, pixels: (i32, i32)) -> i32 {
        map_linear(v.log10(), self.lo.log10(), self.hi.log10(), pixels)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.max_num_points() == 0 {
            Vec::new()
        } else if hint.weight().allow_light_points() {
            self.multiples(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
        } else {
            self.ticks()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Logarithmic {
    fn format_ext(&self, value: &f64) -> String {
        self.label(*value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_have_the_digits_of_the_step() {
        let axis = Linear::new(-0.16, 0.16, 8);
        assert_eq!(axis.step(), 0.05);
        let labels: Vec<String> = axis.ticks().iter().map(|&x| axis.label(x)).collect();
        assert_eq!(
            labels,
            ["-0.15", "-0.10", "-0.05", "0.00", "0.05", "0.10", "0.15"]
        );
        let axis = Linear::rounded_out(-7.3, 12.1, 10);
        assert_eq!(axis.range(), (-8.0, 14.0));
        let labels: Vec<String> = axis.ticks().iter().map(|&x| axis.label(x)).collect();
        assert_eq!(labels[..3], ["-8", "-6", "-4"]);
        assert_eq!(Linear::new(0.0, 3e-6, 3).label(2e-6), "2e-6");
        assert_eq!(Linear::new(0.0, 3e7, 3).label(2e7), "2e7");
    }

    #[test]
    fn every_decade_is_labelled() {
        let axis = Logarithmic::new(0.1, 100.0);
        let labels: Vec<String> = axis.ticks().iter().map(|&x| axis.label(x)).collect();
        assert_eq!(labels, ["0.1", "1", "10", "100"]);
        let narrow = Logarithmic::new(1.5, 8.0);
        assert_eq!(narrow.ticks(), [2.0, 5.0]);
    }
}
