//! `whipple simulate`: the full nonlinear equations of motion integrated
//! from a starting state, as a table, JSON, or the paper's Figure 4.

use std::io::Write;
use std::path::PathBuf;

use serde_json::json;
use whipple::Parameters;
use whipple::nonlinear::{Ending, FIELDS, Options, State};
use whipple::plot::{self, Simulation};

use crate::Failure;

/// Figure 4's speed, where the file names none.
const DEFAULT_SPEED: f64 = 4.6;

#[derive(clap::Args)]
pub struct Args {
    /// A parameter file (see `whipple analyze --help`).
    file: PathBuf,
    /// The forward speed at the start, m/s [default: the file's v, else 4.6].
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
    /// A constant steer torque T_δ between rear and front frame, N m.
    #[arg(long, value_name = "T", default_value = "0", value_parser = parse_finite, allow_hyphen_values = true)]
    steer_torque: f64,
    /// A constant rear hub torque T_θR, N m (negative drives forward).
    #[arg(long, value_name = "T", default_value = "0", value_parser = parse_finite, allow_hyphen_values = true)]
    hub_torque: f64,
    /// How long to simulate, s.
    #[arg(long, value_name = "T", default_value = "5", value_parser = parse_duration, allow_hyphen_values = true)]
    duration: f64,
    /// The output step, s.
    #[arg(long, value_name = "DT", default_value = "0.01", value_parser = parse_step, allow_hyphen_values = true)]
    step: f64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
    /// Draw Figure 4 (φ̇, δ̇ and v against t), SVG or PNG by the file
    /// name's extension.
    #[arg(long, value_name = "OUT.svg|OUT.png", value_parser = crate::parse_plot)]
    plot: Option<PathBuf>,
    /// Read the file without the physical rules (see `whipple analyze`).
    #[arg(long)]
    no_validate: bool,
}

/// At most this many output samples.
const MAX_SAMPLES: f64 = 10_000_000.0;

fn parse_finite(text: &str) -> Result<f64, String> {
    crate::number(text, |_| true, "expected a finite number")
}

fn parse_duration(text: &str) -> Result<f64, String> {
    crate::number(
        text,
        |x| x >= 0.0,
        "expected a finite duration ≥ 0 in seconds",
    )
}

fn parse_step(text: &str) -> Result<f64, String> {
    crate::number(text, |x| x > 0.0, "expected a finite step > 0 in seconds")
}

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    let bicycle = crate::load(&args.file, args.no_validate)?;
    if args.duration / args.step > MAX_SAMPLES {
        return Err(Failure::Input(format!(
            "--duration / --step asks for more than {MAX_SAMPLES} samples"
        )));
    }
    let speed = args.speed.or(bicycle.speed).unwrap_or(DEFAULT_SPEED);
    let theta_b = bicycle.pitch(args.lean, args.steer).ok_or_else(|| {
        Failure::Input(format!(
            "{}: no rear-frame pitch puts the front wheel on the ground at lean {} rad and steer {} rad: no bicycle can take this state",
            args.file.display(),
            args.lean,
            args.steer
        ))
    })?;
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
    let run = bicycle
        .simulate(
            start,
            [args.lean_torque, args.steer_torque, args.hub_torque],
            args.duration,
            &options,
        )
        .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?;
    if let Some(path) = &args.plot {
        let title = format!(
            "{}: v(0) = {speed} m/s, φ̇(0) = {} rad/s, δ̇(0) = {} rad/s",
            bicycle.name.as_deref().unwrap_or("bicycle"),
            args.lean_rate,
            args.steer_rate
        );
        plot::write(&Simulation::of(title, &run), path)
            .map_err(|e| Failure::Input(e.to_string()))?;
    }
    if args.json {
        let parameters: serde_json::Map<String, serde_json::Value> = Parameters::FIELDS
            .iter()
            .zip(bicycle.parameters.to_array())
            .map(|(k, v)| (k.to_string(), json!(v)))
            .collect();
        let samples: Vec<serde_json::Value> = run
            .samples
            .iter()
            .map(|s| {
                let mut o = serde_json::Map::new();
                o.insert("t".into(), json!(s.t));
                for (name, x) in FIELDS.iter().zip(s.state.to_array()) {
                    o.insert(name.to_string(), json!(x));
                }
                o.insert("v".into(), json!(s.v));
                o.insert("energy".into(), json!(s.energy));
                serde_json::Value::Object(o)
            })
            .collect();
        let (fell, singular) = match run.ending {
            Ending::Fell { t } => (Some(t), None),
            Ending::Singular { t } => (None, Some(t)),
            Ending::Completed => (None, None),
        };
        let value = json!({
            "parameters": parameters,
            "samples": samples,
            "fell_at": fell,
            "singular_at": singular,
            "energy_drift": run.energy_drift,
            "max_residual": run.max_residual,
        });
        writeln!(out, "{value}")?;
        return Ok(());
    }
    writeln!(out, "bicycle        {}", args.file.display())?;
    writeln!(
        out,
        "start          v = {speed} m/s, φ = {} rad, δ = {} rad, θ_B = {theta_b:.6e} rad, φ̇ = {} rad/s, δ̇ = {} rad/s",
        args.lean, args.steer, args.lean_rate, args.steer_rate
    )?;
    writeln!(
        out,
        "integrator     Dormand–Prince 8(5,3), {} steps, {} evaluations",
        run.steps, run.evaluations
    )?;
    writeln!(
        out,
        "energy drift   {:.2e} (relative), front contact residual ≤ {:.2e} m",
        run.energy_drift, run.max_residual
    )?;
    match run.ending {
        Ending::Fell { t } => writeln!(
            out,
            "fell over      at t = {t:.3} s (|φ| reached π/2 − 0.05)"
        )?,
        Ending::Singular { t } => writeln!(
            out,
            "stopped        at t = {t:.3} s: the front wheel turned across the line of the contacts, where the equations are singular"
        )?,
        Ending::Completed => {}
    }
    writeln!(
        out,
        "\n   t [s]       φ [rad]       δ [rad]    φ̇ [rad/s]    δ̇ [rad/s]       ψ [rad]      v [m/s]"
    )?;
    for s in &run.samples {
        let x = &s.state;
        writeln!(
            out,
            "{:8.3} {:13.6e} {:13.6e} {:13.6e} {:13.6e} {:13.6e} {:12.9}",
            s.t, x.phi, x.delta, x.phi_dot, x.delta_dot, x.psi, s.v
        )?;
    }
    if let Some(path) = &args.plot {
        writeln!(out, "\nplot written to {}", path.display())?;
    }
    Ok(())
}
