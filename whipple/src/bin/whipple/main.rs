//! The `whipple` command: the analysis of the `whipple` crate on a
//! parameter file.
//!
//! ```text
//! whipple analyze FILE [--speeds START:STOP:STEP] [--json] [--plot OUT.svg|OUT.png]
//! whipple bode FILE --input steer --output lean --speed V [--speed …] [--omega LO:HI:N] [--json] [--plot OUT]
//! whipple sensitivity FILE [--json] [--plot OUT.svg|OUT.png] [--monte-carlo N]
//! whipple design FILE --vary NAME=LO:HI [--vary …] [--objective width|weave|target=V] [--output OUT] [--json]
//! ```
//!
//! Exit codes: 0 success (a closed output pipe counts as success), 1 a bad
//! input file or an output that cannot be written, 2 a usage error.

#![forbid(unsafe_code)]

mod analyze;
mod bode;
mod design;
mod sensitivity;
mod simulate;

use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use whipple::{Bicycle, Validation};

/// Linearized dynamics of the Whipple bicycle (Meijaard et al. 2007) from
/// derived closed forms.
#[derive(Parser)]
#[command(name = "whipple", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Stability of one bicycle: weave, capsize and double-root speeds,
    /// self-stable ranges, and eigenvalues with their modes over a speed grid.
    Analyze(analyze::Args),
    /// Frequency response (Bode diagram) of one input torque to one output
    /// angle at one or more speeds.
    Bode(bode::Args),
    /// The weave and capsize speeds' exact gradients with respect to every
    /// parameter, sorted by the effect of a 1 % change, and their
    /// uncertainties from the file's.
    Sensitivity(sensitivity::Args),
    /// The parameters, within bounds, that make the self-stable speed
    /// range widest (or the weave speed lowest, or the range centred on a
    /// target speed); writes the optimized file in the input's format.
    Design(design::Args),
    /// The full nonlinear equations of motion integrated from upright (or
    /// a given lean, steer and rates): a table, JSON, or the paper's
    /// Figure 4.
    Simulate(simulate::Args),
}

/// How a command failed.
enum Failure {
    /// Bad input or unwritable output: exit 1 with this message.
    Input(String),
    /// The reader of our output went away: not an error.
    ClosedPipe,
}

impl From<io::Error> for Failure {
    fn from(e: io::Error) -> Self {
        if e.kind() == io::ErrorKind::BrokenPipe {
            Failure::ClosedPipe
        } else {
            Failure::Input(format!("cannot write the output: {e}"))
        }
    }
}

/// A finite number that `accept` takes, or `message` (for clap value
/// parsers).
fn number(text: &str, accept: impl Fn(f64) -> bool, message: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() && accept(x) => Ok(x),
        _ => Err(message.into()),
    }
}

/// A plot file name ending in .svg or .png (clap value parser).
fn parse_plot(text: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(text);
    match whipple::plot::Format::of(&path) {
        Some(_) => Ok(path),
        None => Err("expected a file name ending in .svg or .png".into()),
    }
}

/// Reads the bicycle of `file`, with the physical rules waived when
/// `no_validate`, and prints its warnings on stderr.
fn load(file: &Path, no_validate: bool) -> Result<Bicycle, Failure> {
    let validation = if no_validate {
        Validation::WarnOnly
    } else {
        Validation::Strict
    };
    let bicycle =
        Bicycle::from_path_with(file, validation).map_err(|e| Failure::Input(e.to_string()))?;
    for warning in &bicycle.warnings {
        eprintln!("whipple: warning: {warning}");
    }
    Ok(bicycle)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut out = io::stdout().lock();
    let result = match &cli.command {
        Command::Analyze(args) => analyze::run(args, &mut out),
        Command::Bode(args) => bode::run(args, &mut out),
        Command::Sensitivity(args) => sensitivity::run(args, &mut out),
        Command::Design(args) => design::run(args, &mut out),
        Command::Simulate(args) => simulate::run(args, &mut out),
    };
    match result.and_then(|()| out.flush().map_err(Failure::from)) {
        Ok(()) | Err(Failure::ClosedPipe) => ExitCode::SUCCESS,
        Err(Failure::Input(message)) => {
            eprintln!("whipple: {message}");
            ExitCode::from(1)
        }
    }
}
