//! What the subcommands share: the parameter file, `--json`,
//! `--no-validate`, `--plot`, one syntax for grids of speeds and
//! frequencies (`LO:HI:N`), and the parsers of numbers and names.

use std::path::PathBuf;

use crate::Parameter;

/// The help of a parameter file argument.
pub const FILE_HELP: &str = "A parameter file: BicycleParameters' text format (`IBxx = 9.2+/-0.1`, \
     one per line) or YAML, flat (`IBxx: 9.2`) or nested under `values:` beside \
     `parameterization: benchmark`. Parameters have BicycleParameters' names (w c lam g rR mR \
     IRxx IRyy xB zB mB IBxx IByy IBzz IBxz xH zH mH IHxx IHyy IHzz IHxz rF mF IFxx IFyy, and \
     optionally the speed v).";

/// The options every subcommand takes.
#[derive(clap::Args, Debug, Clone)]
pub struct Shared {
    /// Print the report as one JSON object instead of text (for several
    /// files, an array of them). Parameters carry BicycleParameters'
    /// names, speeds are in m/s and complex numbers are [re, im] pairs.
    #[arg(long)]
    pub json: bool,
    /// Read the file without the physical rules (a negative mass, a broken
    /// triangle inequality, …): every broken rule is printed as a warning
    /// instead of refusing the file.
    #[arg(long)]
    pub no_validate: bool,
}

impl Shared {
    /// How strictly files are read: the physical rules waived under
    /// `--no-validate`.
    pub fn validation(&self) -> crate::Validation {
        if self.no_validate {
            crate::Validation::WarnOnly
        } else {
            crate::Validation::Strict
        }
    }
}

/// `--plot`, for the subcommands that draw.
#[derive(clap::Args, Debug, Clone)]
pub struct Plot {
    /// Draw the figure to this file, as SVG or PNG by the name's extension.
    #[arg(long, value_name = "OUT.svg|OUT.png", value_parser = parse_plot)]
    pub plot: Option<PathBuf>,
}

/// A plot file name ending in .svg or .png.
fn parse_plot(text: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(text);
    match crate::plot::Format::of(&path) {
        Some(_) => Ok(path),
        None => Err("expected a file name ending in .svg or .png".into()),
    }
}

/// A finite number that `accept` takes, or `message`.
pub fn number(text: &str, accept: impl Fn(f64) -> bool, message: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && accept(x) => Ok(x),
        Ok(x) if !x.is_finite() => Err(format!("{x} is not a finite number: {message}")),
        _ => Err(message.into()),
    }
}

/// The most points a grid (`LO:HI:N`) may have.
pub const MAX_POINTS: usize = 100_000;

/// `N` points from `LO` to `HI` (both included): `LO:HI:N`, or `LO:HI`
/// with the default count, or one value `V`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub lo: f64,
    pub hi: f64,
    pub n: usize,
}

impl Grid {
    /// Parses a grid whose values must be ≥ `min` (or > `min` when
    /// `strict`), `default_n` points where N is not given; `what` names
    /// the values in errors ("speeds in m/s").
    pub fn parse(
        text: &str,
        what: &str,
        min: f64,
        strict: bool,
        default_n: usize,
    ) -> Result<Grid, String> {
        let syntax = || format!("expected LO:HI:N (N {what} from LO to HI), LO:HI or one value");
        let parts: Vec<&str> = text.split(':').map(str::trim).collect();
        let value = |t: &str| -> Result<f64, String> {
            let x: f64 = t
                .parse()
                .map_err(|_| format!("`{t}` is not a number: {}", syntax()))?;
            let ok = if strict { x > min } else { x >= min };
            if !x.is_finite() {
                return Err(format!("{x} is not a finite number"));
            }
            if !ok {
                let bound = if strict { ">" } else { "≥" };
                return Err(format!("{what} must be {bound} {min}, not {x}"));
            }
            Ok(x)
        };
        let count = |t: &str| -> Result<usize, String> {
            let n: f64 = t
                .parse()
                .map_err(|_| format!("N = `{t}` is not a number"))?;
            if !(n.fract() == 0.0 && n >= 2.0) {
                return Err(format!(
                    "N is the number of points, a whole number ≥ 2, not {t}"
                ));
            }
            if n > MAX_POINTS as f64 {
                return Err(format!(
                    "at most {MAX_POINTS} points, not {t}: use a coarser grid"
                ));
            }
            Ok(n as usize)
        };
        let grid = match parts[..] {
            [v] => {
                let v = value(v)?;
                return Ok(Grid { lo: v, hi: v, n: 1 });
            }
            [lo, hi] => Grid {
                lo: value(lo)?,
                hi: value(hi)?,
                n: default_n,
            },
            [lo, hi, n] => Grid {
                lo: value(lo)?,
                hi: value(hi)?,
                n: count(n)?,
            },
            _ => return Err(syntax()),
        };
        if grid.lo >= grid.hi {
            return Err(format!(
                "LO must be below HI, not {}:{}",
                parts[0], parts[1]
            ));
        }
        Ok(grid)
    }

    /// The points, evenly spaced.
    pub fn linear(&self) -> Vec<f64> {
        self.points(|t| self.lo + t * (self.hi - self.lo))
    }

    /// The points, evenly spaced on a logarithmic scale (`LO > 0`).
    pub fn logarithmic(&self) -> Vec<f64> {
        let ratio = (self.hi / self.lo).ln();
        self.points(|t| self.lo * (ratio * t).exp())
    }

    /// `at(k / (n − 1))` for each point, the ends exact.
    fn points(&self, at: impl Fn(f64) -> f64) -> Vec<f64> {
        (0..self.n)
            .map(|k| match k {
                0 => self.lo,
                k if k + 1 == self.n => self.hi,
                k => at(k as f64 / (self.n - 1) as f64),
            })
            .collect()
    }
}

/// A range `LO:HI` with LO < HI, both finite.
pub fn parse_limits(text: &str) -> Result<(f64, f64), String> {
    let bad = || format!("expected LO:HI with LO < HI, not `{text}`");
    let (lo, hi) = text.split_once(':').ok_or_else(bad)?;
    let lo: f64 = lo.trim().parse().map_err(|_| bad())?;
    let hi: f64 = hi.trim().parse().map_err(|_| bad())?;
    if lo.is_finite() && hi.is_finite() && lo < hi {
        Ok((lo, hi))
    } else {
        Err(bad())
    }
}

/// A parameter by BicycleParameters' name (`lam`, `xH`) or the Rust
/// field's (`lambda`, `x_h`).
pub fn parse_parameter(text: &str) -> Result<Parameter, String> {
    text.trim().parse::<Parameter>().map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grids() {
        let g = Grid::parse("0:10:11", "speeds", 0.0, false, 21).unwrap();
        assert_eq!(g.linear()[3], 3.0);
        assert_eq!(
            Grid::parse("5", "speeds", 0.0, false, 21).unwrap().linear(),
            [5.0]
        );
        let e = Grid::parse("0:1e6:0.1", "speeds", 0.0, false, 21).unwrap_err();
        assert!(e.contains("whole number ≥ 2, not 0.1"), "{e}");
        let e = Grid::parse("0:1e6:1e7", "speeds", 0.0, false, 21).unwrap_err();
        assert!(e.contains("at most 100000 points"), "{e}");
        let e = Grid::parse("0:-1:5", "speeds", 0.0, false, 21).unwrap_err();
        assert!(e.contains("≥ 0, not -1"), "{e}");
        let g = Grid::parse("0.1:100:4", "frequencies", 0.0, true, 200).unwrap();
        let w = g.logarithmic();
        assert!((w[1] - 1.0).abs() < 1e-12 && w[3] == 100.0, "{w:?}");
    }
}
