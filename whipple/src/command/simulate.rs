//! `whipple simulate`: the full nonlinear equations of motion integrated
//! from a starting state, as a table, JSON, or the paper's Figure 4.

use std::io::Write;
use std::path::PathBuf;

use crate::nonlinear::{Ending, Options, State};
use crate::plot::Simulation;
use crate::report::{SimulationReport, Torques};

use super::Failure;
use super::args::{FILE_HELP, Plot, Shared, number};
use super::progress::Bar;

/// Figure 4's speed, where neither the command nor the file names one.
pub const DEFAULT_SPEED: f64 = 4.6;

/// The most output samples a run may ask for (--duration / --step).
const MAX_SAMPLES: f64 = 1_000_000.0;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[arg(help = FILE_HELP, value_name = "FILE")]
    file: PathBuf,
    /// The forward speed at the start, m/s. By default the file's speed
    /// v, or else 4.6 m/s (the paper's Figure 4).
    #[arg(long, value_name = "V", value_parser = parse_finite, allow_hyphen_values = true)]
    speed: Option<f64>,
    /// The lean rate φ̇ at the start, rad/s.
    #[arg(long, value_name = "R", default_value = "0", value_parser = parse_finite, allow_hyphen_values = true)]
    lean_rate: f64,
    /// The steer rate δ̇ at the start, rad/s.
    #[arg(long, value_name = "R", default_value = "0", value_parser = parse_finite, allow_hyphen_values = true)]
    steer_rate: f64,
    /// The lean φ at the start, rad (the pitch follows from the front
    /// wheel touching the ground).
    #[arg(long, value_name = "A", default_value = "0", value_parser = parse_finite, allow_hyphen_values = true)]
    lean: f64,
    /// The steer δ at the start, rad.
    #[arg(long, value_name = "A", default_value = "0", value_parser = parse_finite, allow_hyphen_values = true)]
    steer: f64,
    /// A constant lean torque T_φ on the rear frame, N m.
    #[arg(long, value_name = "T", default_value = "0", value_parser = parse_finite, allow_hyphen_values = true)]
    lean_torque: f64,
    /// A constant steer torque T_δ between the rear and the front frame, N m.
    #[arg(long, value_name = "T", default_value = "0", value_parser = parse_finite, allow_hyphen_values = true)]
    steer_torque: f64,
    /// A constant rear hub torque T_θR, N m (negative drives forward).
    #[arg(long, value_name = "T", default_value = "0", value_parser = parse_finite, allow_hyphen_values = true)]
    hub_torque: f64,
    /// A leaning-rider set only: the rider's lean φ_r relative to the rear
    /// frame at the start, rad.
    #[arg(long, value_name = "A", value_parser = parse_finite, allow_hyphen_values = true)]
    rider_lean: Option<f64>,
    /// A leaning-rider set only: the rider's lean rate φ̇_r at the start,
    /// rad/s.
    #[arg(long, value_name = "R", value_parser = parse_finite, allow_hyphen_values = true)]
    rider_lean_rate: Option<f64>,
    /// A leaning-rider set only: a constant lean torque T_r between the
    /// rear frame and the rider's upper body, N m.
    #[arg(long, value_name = "T", value_parser = parse_finite, allow_hyphen_values = true)]
    rider_torque: Option<f64>,
    /// How long to simulate, s.
    #[arg(long, value_name = "T", default_value = "5", value_parser = parse_duration, allow_hyphen_values = true)]
    duration: f64,
    /// The output step, s; at most 1000000 samples in a run.
    #[arg(long, value_name = "DT", default_value = "0.01", value_parser = parse_step, allow_hyphen_values = true)]
    step: f64,
    #[command(flatten)]
    plot: Plot,
    #[command(flatten)]
    shared: Shared,
}

fn parse_finite(text: &str) -> Result<f64, String> {
    number(text, |_| true, "expected a finite number")
}

fn parse_duration(text: &str) -> Result<f64, String> {
    number(text, |x| x >= 0.0, "expected a duration ≥ 0 in seconds")
}

fn parse_step(text: &str) -> Result<f64, String> {
    number(text, |x| x > 0.0, "expected a step > 0 in seconds")
}

impl Args {
    /// The options that are wrong only together: too many samples.
    pub(super) fn check(&self) -> Result<(), String> {
        let samples = (self.duration / self.step).floor() + 1.0;
        if samples > MAX_SAMPLES {
            return Err(format!(
                "--duration {} with --step {} asks for {samples:.0} samples; at most {MAX_SAMPLES}",
                self.duration, self.step
            ));
        }
        Ok(())
    }
}

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    if crate::files::is_rider_lean_file(&args.file) {
        return rider_lean(args, out);
    }
    if args.rider_lean.is_some() || args.rider_lean_rate.is_some() || args.rider_torque.is_some() {
        return Err(Failure::Input(format!(
            "{}: --rider-lean, --rider-lean-rate and --rider-torque are for leaning-rider sets (MooreRiderLean2012); this is a Whipple bicycle",
            args.file.display()
        )));
    }
    let bicycle = super::load(&args.file, &args.shared)?;
    let speed = args.speed.or(bicycle.speed).unwrap_or(DEFAULT_SPEED);
    let theta_b = bicycle
        .pitch(args.lean, args.steer)
        .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?;
    let start = State {
        phi: args.lean,
        delta: args.steer,
        theta_b,
        phi_dot: args.lean_rate,
        delta_dot: args.steer_rate,
        ..bicycle.upright(speed)
    };
    let options = Options {
        step: args.step,
        ..Options::default()
    };
    let torques = Torques {
        lean: args.lean_torque,
        steer: args.steer_torque,
        hub: args.hub_torque,
    };
    let bar = Bar::new("simulated time");
    let run = bicycle
        .simulate_with(
            start,
            [torques.lean, torques.steer, torques.hub],
            args.duration,
            &options,
            &bar,
        )
        .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?;
    drop(bar);
    let report = SimulationReport::new(&bicycle, start, torques, &run);
    if let Some(path) = &args.plot.plot {
        let title = format!(
            "{}: v(0) = {speed} m/s, φ(0) = {} rad, φ̇(0) = {} rad/s, δ̇(0) = {} rad/s",
            report.subject.bicycle, args.lean, args.lean_rate, args.steer_rate
        );
        super::draw(&Simulation::of(title, &run), path)?;
    }
    if args.shared.json {
        return super::print_json(out, &report);
    }
    write_report(&report, &run, speed, out)?;
    if let Some(path) = &args.plot.plot {
        writeln!(out, "\nplot written to {}", path.display())?;
    }
    Ok(())
}

fn write_report(
    r: &SimulationReport,
    run: &crate::nonlinear::Trajectory,
    speed: f64,
    out: &mut impl Write,
) -> std::io::Result<()> {
    let s = &r.start;
    let source = r.subject.file.as_deref().unwrap_or("built in");
    writeln!(out, "bicycle        {} ({source})", r.subject.bicycle)?;
    writeln!(
        out,
        "start          v = {speed} m/s, φ = {} rad, δ = {} rad, θ_B = {:.6e} rad, φ̇ = {} rad/s, δ̇ = {} rad/s",
        s.phi, s.delta, s.theta_b, s.phi_dot, s.delta_dot
    )?;
    writeln!(
        out,
        "integrator     Dormand–Prince 8(5,3), {} steps, {} evaluations",
        run.steps, run.evaluations
    )?;
    writeln!(
        out,
        "energy drift   {:.2e} (relative), front contact residual ≤ {:.2e} m",
        r.energy_drift, r.max_residual
    )?;
    write_ending(r.ending, out)?;
    writeln!(
        out,
        "\n   t [s]       φ [rad]       δ [rad]    φ̇ [rad/s]    δ̇ [rad/s]       ψ [rad]      v [m/s]"
    )?;
    for sample in &r.samples {
        let x = &sample.state;
        writeln!(
            out,
            "{:8.3} {:13.6e} {:13.6e} {:13.6e} {:13.6e} {:13.6e} {:12.9}",
            sample.t, x.phi, x.delta, x.phi_dot, x.delta_dot, x.psi, sample.speed
        )?;
    }
    Ok(())
}

/// `whipple simulate` of a leaning-rider set: the rider's nonlinear
/// equations ([`crate::nonlinear::simulate_rider_lean`]) from the start the
/// options give, a table, JSON or Figure 4 (the lean and steer rates and
/// the speed).
fn rider_lean(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    use crate::nonlinear::{RiderLeanState, simulate_rider_lean};
    use crate::report::{RiderSimulationReport, RiderTorques};
    let file = super::load_rider_lean(&args.file, &args.shared)?;
    let rider = file.model;
    let in_file = |e: String| Failure::Input(format!("{}: {e}", args.file.display()));
    let speed = args.speed.or(file.speed).unwrap_or(DEFAULT_SPEED);
    let bicycle = crate::Bicycle::from(rider.bicycle);
    let theta_b = bicycle
        .pitch(args.lean, args.steer)
        .map_err(|e| in_file(e.to_string()))?;
    let start = RiderLeanState {
        phi: args.lean,
        delta: args.steer,
        theta_b,
        phi_r: args.rider_lean.unwrap_or(0.0),
        phi_dot: args.lean_rate,
        delta_dot: args.steer_rate,
        theta_r_dot: -speed / rider.bicycle.r_r,
        phi_r_dot: args.rider_lean_rate.unwrap_or(0.0),
        ..RiderLeanState::default()
    };
    let options = Options {
        step: args.step,
        ..Options::default()
    };
    let torques = RiderTorques {
        lean: args.lean_torque,
        steer: args.steer_torque,
        hub: args.hub_torque,
        rider: args.rider_torque.unwrap_or(0.0),
    };
    let bar = Bar::new("simulated time");
    let run = simulate_rider_lean(
        &rider,
        start,
        [torques.lean, torques.steer, torques.hub, torques.rider],
        args.duration,
        &options,
        &bar,
    )
    .map_err(|e| in_file(e.to_string()))?;
    drop(bar);
    let name = file.name.clone().unwrap_or_else(|| "bicycle".into());
    let report = RiderSimulationReport {
        model: "MooreRiderLean2012",
        bicycle: name.clone(),
        file: file.source.as_ref().map(|p| p.display().to_string()),
        start,
        torques,
        samples: run.samples.clone(),
        ending: run.ending,
        energy_drift: run.energy_drift,
        max_residual: run.max_residual,
    };
    if let Some(path) = &args.plot.plot {
        let figure = Simulation {
            title: format!(
                "{name}, leaning rider: v(0) = {speed} m/s, φ(0) = {} rad, φ_r(0) = {} rad, φ̇(0) = {} rad/s",
                args.lean, start.phi_r, args.lean_rate
            ),
            samples: run
                .samples
                .iter()
                .map(|s| (s.t, s.state.phi_dot, s.state.delta_dot, s.speed))
                .collect(),
        };
        super::draw(&figure, path)?;
    }
    if args.shared.json {
        return super::print_json(out, &report);
    }
    let source = report.file.as_deref().unwrap_or("built in");
    writeln!(out, "bicycle        {} ({source})", report.bicycle)?;
    writeln!(
        out,
        "model          leaning rider (MooreRiderLean2012): the full nonlinear equations"
    )?;
    writeln!(
        out,
        "start          v = {speed} m/s, φ = {} rad, δ = {} rad, θ_B = {:.6e} rad, φ_r = {} rad, φ̇ = {} rad/s, δ̇ = {} rad/s, φ̇_r = {} rad/s",
        start.phi,
        start.delta,
        start.theta_b,
        start.phi_r,
        start.phi_dot,
        start.delta_dot,
        start.phi_r_dot
    )?;
    writeln!(
        out,
        "integrator     Dormand–Prince 8(5,3), {} steps, {} evaluations",
        run.steps, run.evaluations
    )?;
    writeln!(
        out,
        "energy         change {:.2e} (relative; the joint's damper dissipates), front contact residual ≤ {:.2e} m",
        run.energy_drift, run.max_residual
    )?;
    write_ending(run.ending, out)?;
    writeln!(
        out,
        "\n   t [s]       φ [rad]       δ [rad]     φ_r [rad]    φ̇ [rad/s]    δ̇ [rad/s]   φ̇_r [rad/s]      v [m/s]"
    )?;
    for sample in &run.samples {
        let x = &sample.state;
        writeln!(
            out,
            "{:8.3} {:13.6e} {:13.6e} {:13.6e} {:13.6e} {:13.6e} {:13.6e} {:12.9}",
            sample.t, x.phi, x.delta, x.phi_r, x.phi_dot, x.delta_dot, x.phi_r_dot, sample.speed
        )?;
    }
    if let Some(path) = &args.plot.plot {
        writeln!(out, "\nplot written to {}", path.display())?;
    }
    Ok(())
}

/// The report's line for a run that stopped early (none for one that
/// completed).
fn write_ending(ending: Ending, out: &mut impl Write) -> std::io::Result<()> {
    match ending {
        Ending::Fell { t, lean } => writeln!(
            out,
            "fell over      at t = {t:.3} s, leaning {lean:.3} rad ({:.0}°); the run stops there",
            lean.to_degrees()
        ),
        Ending::Singular { t } => writeln!(
            out,
            "stopped        at t = {t:.3} s: the front wheel turned across the line of the contacts, where the equations are singular"
        ),
        _ => Ok(()),
    }
}
