//! `whipple bode`: the frequency response of one torque-to-angle pair at
//! one or more speeds, as a table, JSON or a Bode diagram.

use std::io::Write;
use std::path::PathBuf;

use crate::report::Bode;
use crate::{Input, Output};

use super::Failure;
use super::args::{FILE_HELP, Grid, Plot, Shared, number};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[arg(help = FILE_HELP, value_name = "FILE")]
    file: PathBuf,
    /// The input torque: `lean` (T_φ, on the rear frame) or `steer` (T_δ,
    /// between the frames).
    #[arg(long, default_value = "steer", value_parser = parse_input)]
    torque: Input,
    /// The output angle: `lean` (φ) or `steer` (δ).
    #[arg(long, default_value = "lean", value_parser = parse_output)]
    angle: Output,
    /// A forward speed, m/s; repeat for several curves. By default the
    /// file's speed v, or else 4.6 m/s.
    #[arg(long = "speed", value_name = "V", value_parser = parse_speed)]
    speeds: Vec<f64>,
    /// The frequencies, rad/s: N of them from LO to HI, spaced evenly on
    /// a logarithmic scale (LO:HI:N), or LO:HI with 200.
    #[arg(long, value_name = "LO:HI:N", default_value = "0.1:100:200", value_parser = parse_omega, allow_hyphen_values = true)]
    omega: Grid,
    #[command(flatten)]
    plot: Plot,
    #[command(flatten)]
    shared: Shared,
}

fn parse_input(text: &str) -> Result<Input, String> {
    text.parse()
        .map_err(|e| format!("{e}: the torque is `lean` (T_φ) or `steer` (T_δ)"))
}

fn parse_output(text: &str) -> Result<Output, String> {
    text.parse()
        .map_err(|e| format!("{e}: the angle is `lean` (φ) or `steer` (δ)"))
}

fn parse_speed(text: &str) -> Result<f64, String> {
    number(text, |v| v >= 0.0, "expected a speed ≥ 0 in m/s")
}

fn parse_omega(text: &str) -> Result<Grid, String> {
    Grid::parse(text, "frequencies in rad/s", 0.0, true, 200)
}

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    let bicycle = super::load(&args.file, &args.shared)?;
    let speeds = if args.speeds.is_empty() {
        vec![bicycle.speed.unwrap_or(super::simulate::DEFAULT_SPEED)]
    } else {
        args.speeds.clone()
    };
    let report = Bode::new(
        &bicycle,
        args.torque,
        args.angle,
        &speeds,
        &args.omega.logarithmic(),
    );
    let pair = format!("{} torque → {} angle", args.torque, args.angle);
    if let Some(path) = &args.plot.plot {
        let figure = crate::plot::Bode {
            title: format!("{}: {pair}", report.subject.bicycle),
            curves: report
                .curves
                .iter()
                .map(|c| (c.speed, c.response.clone()))
                .collect(),
        };
        super::draw(&figure, path)?;
    }
    if args.shared.json {
        return super::print_json(out, &report);
    }
    let source = report.subject.file.as_deref().unwrap_or("built in");
    writeln!(out, "bicycle        {} ({source})", report.subject.bicycle)?;
    writeln!(out, "response       {pair}")?;
    for curve in &report.curves {
        let zeros: Vec<String> = curve
            .zeros
            .iter()
            .map(|z| format!("{:.6}{:+.6}i", z[0], z[1]))
            .collect();
        let zeros = if zeros.is_empty() {
            "none".into()
        } else {
            zeros.join(", ")
        };
        writeln!(out, "\nv = {} m/s, zeros [1/s]: {zeros}", curve.speed)?;
        writeln!(out, "  ω [rad/s]   |G| [dB]   arg G [deg]")?;
        let r = &curve.response;
        for ((w, m), p) in r.omega.iter().zip(&r.magnitude_db).zip(&r.phase_deg) {
            writeln!(out, "{w:11.5} {m:10.4} {p:13.4}")?;
        }
    }
    if let Some(path) = &args.plot.plot {
        writeln!(out, "\nplot written to {}", path.display())?;
    }
    Ok(())
}
