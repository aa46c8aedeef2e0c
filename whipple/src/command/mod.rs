//! The `whipple` command (the `cli` feature): the analysis of this crate
//! on parameter files. `whipple --help` says what it does; every
//! subcommand's `--help` its options. The binary is [`main`]; [`parse`]
//! is its argument handling alone.
//!
//! Exit codes: 0 success (a closed output pipe counts as success), 1 a bad
//! input file, an output that cannot be written or a question with no
//! answer, 2 a usage error.

mod analyze;
mod args;
mod bode;
mod design;
mod lab;
mod progress;
mod sensitivity;
mod simulate;
mod turn;

use std::io::{self, Write};
use std::path::Path;
use std::process::ExitCode;

use crate::{Bicycle, ErrorKind};
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

/// What `whipple --help` says first.
const ABOUT: &str = "The Whipple bicycle's dynamics from derived closed forms: stability, \
                     frequency responses, sensitivities, design, nonlinear simulation and \
                     steady turns.";

/// What `whipple --help` says in full.
const LONG_ABOUT: &str = "\
The Whipple bicycle's dynamics from derived closed forms: stability, frequency responses, \
sensitivities, design, nonlinear simulation and steady turns.

Every subcommand reads a bicycle from a parameter file in BicycleParameters' formats (text or \
YAML, the benchmark parameterization of Meijaard et al. 2007) and checks it against the \
physical rules; parameters keep BicycleParameters' names (IBxx, lam, xH) in everything printed. \
The linearized equations M q'' + v C1 q' + (g K0 + v^2 K2) q = f and the full nonlinear \
equations behind the answers were derived symbolically by whipple's derive tool and proven \
equal to the paper's Appendix A.

  analyze      weave, capsize and double-root speeds, self-stable ranges, eigenvalues and \
modes over speed, Figure 3 for one bicycle or several
  bode         the frequency response of a torque to an angle at one or more speeds
  sensitivity  the exact gradients of the weave and capsize speeds, their uncertainty, a \
tornado chart
  design       the parameters, within bounds, that widen the self-stable range (or lower \
the weave speed), written as a new parameter file
  simulate     the full nonlinear equations integrated from a start: a table, JSON or Figure 4
  turn         steady turns: the steer torque that holds a lean at a speed, the hands-free \
turns, their stability, a handling diagram

Every subcommand prints a report, or JSON with --json; those that draw take --plot OUT.svg or \
OUT.png. Exit codes: 0 success, 1 a bad file or an answer that does not exist, 2 a usage error.";

/// The command line, parsed.
#[derive(Parser, Debug)]
#[command(name = "whipple", version, about = ABOUT, long_about = LONG_ABOUT)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Report the stability of one or more bicycles: the weave, capsize
    /// and double-root speeds, the self-stable speed ranges, and the
    /// eigenvalues with their modes over a grid of speeds; draw Figure 3.
    Analyze(analyze::Args),
    /// Report the frequency response (magnitude and phase) of a lean or
    /// steer torque to the lean or steer angle at one or more speeds, with
    /// the transfer function's zeros; draw the Bode diagram.
    Bode(bode::Args),
    /// Report the exact gradients of the weave and capsize speeds with
    /// respect to every parameter, the effect of a 1 % change of each, and
    /// the speeds' uncertainty from the file's; draw a tornado chart.
    Sensitivity(sensitivity::Args),
    /// Find the parameters, within bounds, that make the self-stable speed
    /// range widest (or the weave speed lowest, or the range centred on a
    /// target speed), and write them as a new parameter file; draw Figure 3
    /// of the start and the optimum together.
    Design(design::Args),
    /// Integrate the full nonlinear equations of motion from upright (or a
    /// given lean, steer and rates) under constant torques, and report the
    /// motion; draw the paper's Figure 4.
    Simulate(simulate::Args),
    /// Find the steady turn at a speed and lean on the nonlinear
    /// equations (steer, pitch, the steer torque that holds it, yaw rate,
    /// radii, eigenvalues, stability), or the hands-free turns at a lean or
    /// a speed; draw a handling diagram or the hands-free turns over speed.
    Turn(turn::Args),
    /// Serve the bicycle on a local web page: pick or load a bicycle, edit
    /// its parameters with sliders, and watch Figure 3, its geometry, the
    /// nonlinear run, the handling diagram and the tornado chart follow.
    Lab(lab::Args),
}

impl Command {
    fn name(&self) -> &'static str {
        match self {
            Command::Analyze(_) => "analyze",
            Command::Bode(_) => "bode",
            Command::Sensitivity(_) => "sensitivity",
            Command::Design(_) => "design",
            Command::Simulate(_) => "simulate",
            Command::Turn(_) => "turn",
            Command::Lab(_) => "lab",
        }
    }
}

/// How a command failed.
enum Failure {
    /// Bad input, unwritable output, or no answer: exit 1 with this message.
    Input(String),
    /// Options that are well formed one by one but not together: exit 2.
    Usage(String),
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

/// Reads the bicycle of `file`, with the physical rules waived under
/// `--no-validate`, and prints its warnings on stderr. A file refused for
/// a physical rule says that `--no-validate` would read it.
fn load(file: &Path, shared: &args::Shared) -> Result<Bicycle, Failure> {
    let bicycle = Bicycle::from_path_with(file, shared.validation()).map_err(|e| {
        let hint = if e.kind == ErrorKind::Physical {
            " (--no-validate reads it anyway, with the broken rule as a warning)"
        } else {
            ""
        };
        Failure::Input(format!("{e}{hint}"))
    })?;
    for warning in &bicycle.warnings {
        eprintln!("whipple: warning: {warning}");
    }
    Ok(bicycle)
}

/// Reads the leaning-rider set of `file`, as [`load`] a bicycle's, and
/// prints its warnings on stderr.
fn load_rider_lean(
    file: &Path,
    shared: &args::Shared,
) -> Result<crate::files::RiderLeanFile, Failure> {
    let rider = crate::files::read_rider_lean(file, shared.validation())
        .map_err(|e| Failure::Input(e.to_string()))?;
    for w in &rider.warnings {
        eprintln!("whipple: warning: {w}");
    }
    Ok(rider)
}

/// Prints `value` as one line of JSON.
fn print_json(out: &mut impl Write, value: &impl serde::Serialize) -> Result<(), Failure> {
    let text = serde_json::to_string(value)
        .map_err(|e| Failure::Input(format!("cannot write the JSON: {e}")))?;
    writeln!(out, "{text}")?;
    Ok(())
}

/// Writes a figure, or says why it could not be.
fn draw(figure: &impl crate::plot::Drawing, path: &Path) -> Result<(), Failure> {
    crate::plot::write(figure, path).map_err(|e| Failure::Input(e.to_string()))
}

/// `text` ending in a full stop.
fn sentence(text: &clap::builder::StyledStr) -> String {
    let text = text.to_string();
    let trimmed = text.trim_end();
    if trimmed.ends_with(['.', ':', '!', '?']) {
        text
    } else {
        format!("{trimmed}.")
    }
}

/// The command, its help in whole sentences: clap's derive drops the full
/// stop of a one-paragraph doc comment, and its own `--help` and
/// `--version` say "Print help" and "Print version".
fn command() -> clap::Command {
    fn finish(mut command: clap::Command) -> clap::Command {
        if let Some(about) = command.get_about().map(sentence) {
            command = command.about(about);
        }
        command = command.mut_args(|arg| match arg.get_help().map(sentence) {
            Some(help) => arg.help(help),
            None => arg,
        });
        command.mut_subcommands(finish)
    }
    let mut command = Cli::command();
    command.build();
    finish(command)
}

/// Parses the command line `args` (the program's name first) and checks
/// the options that are only wrong together, reading no file: a usage
/// error is `Err` with clap's message (exit code 2), `--help` and
/// `--version` are `Err` too (exit code 0).
pub fn parse<I, T>(args: I) -> Result<Cli, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let matches = command().try_get_matches_from(args)?;
    let cli = Cli::from_arg_matches(&matches)?;
    if let Err(message) = cli.command.check() {
        return Err(usage_error(&cli, message));
    }
    Ok(cli)
}

/// A usage error of `cli`'s subcommand, with its usage line.
fn usage_error(cli: &Cli, message: String) -> clap::Error {
    let mut command = command();
    let sub = command
        .find_subcommand_mut(cli.command.name())
        .expect("a subcommand");
    sub.error(clap::error::ErrorKind::ValueValidation, message)
}

impl Command {
    /// The options that are wrong only together.
    fn check(&self) -> Result<(), String> {
        match self {
            Command::Simulate(args) => args.check(),
            Command::Turn(args) => args.check(),
            _ => Ok(()),
        }
    }
}

/// The `whipple` command: parses the process's arguments, runs the
/// subcommand with stdout, and returns the exit code.
pub fn main() -> ExitCode {
    let cli = match parse(std::env::args_os()) {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    let mut out = io::stdout().lock();
    let result = match &cli.command {
        Command::Analyze(args) => analyze::run(args, &mut out),
        Command::Bode(args) => bode::run(args, &mut out),
        Command::Sensitivity(args) => sensitivity::run(args, &mut out),
        Command::Design(args) => design::run(args, &mut out),
        Command::Simulate(args) => simulate::run(args, &mut out),
        Command::Turn(args) => turn::run(args, &mut out),
        Command::Lab(args) => lab::run(args, &mut out),
    };
    match result.and_then(|()| out.flush().map_err(Failure::from)) {
        Ok(()) | Err(Failure::ClosedPipe) => ExitCode::SUCCESS,
        Err(Failure::Input(message)) => {
            eprintln!("whipple: {message}");
            ExitCode::from(1)
        }
        Err(Failure::Usage(message)) => {
            let _ = usage_error(&cli, message).print();
            ExitCode::from(2)
        }
    }
}
