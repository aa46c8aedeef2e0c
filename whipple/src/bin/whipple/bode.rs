//! `whipple bode`: the frequency response of one input–output pair at one
//! or more speeds, as a table, JSON or a Bode plot.

use std::io::Write;
use std::path::PathBuf;

use serde_json::json;
use whipple::plot::{self, Bode};
use whipple::{Input, Output};

use crate::Failure;

#[derive(clap::Args)]
pub struct Args {
    /// A parameter file (see `whipple analyze --help`).
    file: PathBuf,
    /// The input torque: `lean` (T_φ) or `steer` (T_δ).
    #[arg(long, default_value = "steer", value_parser = parse_input)]
    input: Input,
    /// The output angle: `lean` (φ) or `steer` (δ).
    #[arg(long, default_value = "lean", value_parser = parse_output)]
    output: Output,
    /// A forward speed in m/s (repeat for several curves).
    #[arg(long = "speed", value_name = "V", required = true, value_parser = parse_speed)]
    speeds: Vec<f64>,
    /// N log-spaced frequencies in rad/s from LO to HI.
    #[arg(long, value_name = "LO:HI:N", default_value = "0.1:100:200", value_parser = parse_omega)]
    omega: Omegas,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Draw the Bode diagram, SVG or PNG by the file name's extension.
    #[arg(long, value_name = "OUT.svg|OUT.png", value_parser = crate::parse_plot)]
    plot: Option<PathBuf>,
    /// Read the file without the physical rules (see `whipple analyze`).
    #[arg(long)]
    no_validate: bool,
}

#[derive(Debug, Clone, Copy)]
struct Omegas {
    lo: f64,
    hi: f64,
    n: usize,
}

/// At most this many frequencies.
const MAX_OMEGAS: usize = 1_000_000;

fn parse_input(text: &str) -> Result<Input, String> {
    text.parse()
        .map_err(|e| format!("{e}: the input is `lean` (T_φ) or `steer` (T_δ)"))
}

fn parse_output(text: &str) -> Result<Output, String> {
    text.parse()
        .map_err(|e| format!("{e}: the output is `lean` (φ) or `steer` (δ)"))
}

fn parse_speed(text: &str) -> Result<f64, String> {
    crate::number(text, |v| v >= 0.0, "expected a finite speed ≥ 0 in m/s")
}

fn parse_omega(text: &str) -> Result<Omegas, String> {
    let bad = || "expected LO:HI:N with 0 < LO < HI (rad/s) and 2 ≤ N".to_string();
    let parts: Vec<&str> = text.split(':').collect();
    let [lo, hi, n] = parts[..] else {
        return Err(bad());
    };
    let lo: f64 = lo.trim().parse().map_err(|_| bad())?;
    let hi: f64 = hi.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && hi > lo && n >= 2) {
        return Err(bad());
    }
    if n > MAX_OMEGAS {
        return Err(format!("at most {MAX_OMEGAS} frequencies"));
    }
    Ok(Omegas { lo, hi, n })
}

impl Omegas {
    fn grid(self) -> Vec<f64> {
        let ratio = (self.hi / self.lo).ln() / (self.n - 1) as f64;
        (0..self.n)
            .map(|k| match k {
                0 => self.lo,
                k if k == self.n - 1 => self.hi,
                k => self.lo * (ratio * k as f64).exp(),
            })
            .collect()
    }
}

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    let bicycle = crate::load(&args.file, args.no_validate)?;
    let omegas = args.omega.grid();
    let curves: Vec<_> = args
        .speeds
        .iter()
        .map(|&v| {
            (
                v,
                bicycle.frequency_response(args.input, args.output, v, &omegas),
            )
        })
        .collect();
    let title = format!("{} torque → {}", args.input.name(), args.output.name());
    if let Some(path) = &args.plot {
        let bode = Bode {
            title: title.clone(),
            curves: curves.clone(),
        };
        plot::write(&bode, path).map_err(|e| Failure::Input(e.to_string()))?;
    }
    if args.json {
        let curves: Vec<_> = curves
            .iter()
            .map(|(v, r)| {
                json!({
                    "speed": v,
                    "omega": r.omega,
                    "magnitude_db": r.magnitude_db,
                    "phase_deg": r.phase_deg,
                })
            })
            .collect();
        let value = json!({
            "input": args.input.name(),
            "output": args.output.name(),
            "curves": curves,
        });
        writeln!(out, "{value}")?;
        return Ok(());
    }
    writeln!(out, "bicycle        {}", args.file.display())?;
    writeln!(out, "response       {title}")?;
    for (v, r) in &curves {
        let zeros = bicycle.zeros(args.input, args.output, *v);
        let zeros: Vec<String> = zeros
            .iter()
            .map(|z| format!("{:.6}{:+.6}i", z.re, z.im))
            .collect();
        writeln!(
            out,
            "\nv = {v} m/s, zeros [1/s]: {}",
            if zeros.is_empty() {
                "none".into()
            } else {
                zeros.join(", ")
            }
        )?;
        writeln!(out, "  ω [rad/s]   |G| [dB]   arg G [deg]")?;
        for ((w, m), p) in r.omega.iter().zip(&r.magnitude_db).zip(&r.phase_deg) {
            writeln!(out, "{w:11.5} {m:10.4} {p:13.4}")?;
        }
    }
    if let Some(path) = &args.plot {
        writeln!(out, "\nplot written to {}", path.display())?;
    }
    Ok(())
}
