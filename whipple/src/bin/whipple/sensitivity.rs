//! `whipple sensitivity`: the weave and capsize speeds, their exact
//! gradients (sorted by the effect of a 1 % change of each parameter), and
//! their uncertainties from the file's; a tornado chart.

use std::io::Write;
use std::path::PathBuf;

use serde_json::json;
use whipple::plot::{self, Tornado};
use whipple::sensitivity::LINEAR_UNCERTAINTY_RELATIVE;
use whipple::{Bicycle, Parameters};

use crate::Failure;

#[derive(clap::Args)]
pub struct Args {
    /// A parameter file (see `whipple analyze --help`); uncertainties
    /// (`IBxx = 9.2+/-0.1`) give σ(v_w) and σ(v_c).
    file: PathBuf,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    json: bool,
    /// Draw a tornado chart of the 1 % effects, SVG or PNG by the file
    /// name's extension.
    #[arg(long, value_name = "OUT.svg|OUT.png", value_parser = crate::parse_plot)]
    plot: Option<PathBuf>,
    /// Check the first-order σ against a Monte Carlo run of N samples
    /// drawn with the file's uncertainties.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(2..=100_000_000))]
    monte_carlo: Option<u64>,
    /// Read the file without the physical rules (see `whipple analyze`).
    #[arg(long)]
    no_validate: bool,
}

/// One parameter's row: its field, ∂v_w/∂p, ∂v_c/∂p and the effects of a
/// +1 % change.
struct Row {
    field: &'static str,
    weave: Option<f64>,
    capsize: Option<f64>,
    value: f64,
}

impl Row {
    fn effect(&self, g: Option<f64>) -> Option<f64> {
        g.map(|g| g * 0.01 * self.value)
    }

    fn largest(&self) -> f64 {
        [self.effect(self.weave), self.effect(self.capsize)]
            .into_iter()
            .flatten()
            .fold(0.0, |m, e| m.max(e.abs()))
    }
}

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    let bicycle = crate::load(&args.file, args.no_validate)?;
    let weave = bicycle.weave_speed_gradient();
    let capsize = bicycle.capsize_speed_gradient();
    let values = bicycle.parameters.to_array();
    let (gw, gc) = (
        weave.as_ref().ok().map(Parameters::to_array),
        capsize.as_ref().ok().map(Parameters::to_array),
    );
    let mut rows: Vec<Row> = Parameters::FIELDS
        .iter()
        .enumerate()
        .map(|(j, &field)| Row {
            field,
            weave: gw.map(|g| g[j]),
            capsize: gc.map(|g| g[j]),
            value: values[j],
        })
        .collect();
    rows.sort_by(|a, b| b.largest().total_cmp(&a.largest()));
    if let Some(path) = &args.plot {
        let tornado = Tornado {
            title: format!(
                "{}: effect of a +1 % change of each parameter",
                args.file.display()
            ),
            rows: rows
                .iter()
                .filter(|r| r.largest() > 0.0)
                .map(|r| (r.field.to_string(), r.effect(r.weave), r.effect(r.capsize)))
                .collect(),
        };
        plot::write(&tornado, path).map_err(|e| Failure::Input(e.to_string()))?;
    }
    let monte_carlo = args
        .monte_carlo
        .and_then(|n| bicycle.monte_carlo(n as usize, 1));
    if args.json {
        writeln!(
            out,
            "{}",
            to_json(&bicycle, &rows, &weave, &capsize, &monte_carlo)
        )?;
        return Ok(());
    }
    let speed = |v: Option<f64>| v.map_or("none".into(), |v| format!("{v:.9} m/s"));
    let sigma = |s: Option<f64>, g: bool| match (s, g) {
        (Some(s), _) => format!("σ = {s:.6} m/s (first order)"),
        (None, false) => "σ absent (no gradient)".into(),
        (None, true) => "σ absent (the file gives no uncertainties)".into(),
    };
    writeln!(out, "bicycle        {}", args.file.display())?;
    writeln!(
        out,
        "weave speed    v_w = {}   {}",
        speed(bicycle.weave_speed()),
        sigma(bicycle.weave_speed_uncertainty(), weave.is_ok())
    )?;
    writeln!(
        out,
        "capsize speed  v_c = {}   {}",
        speed(bicycle.capsize_speed()),
        sigma(bicycle.capsize_speed_uncertainty(), capsize.is_ok())
    )?;
    for (what, g) in [("v_w", &weave), ("v_c", &capsize)] {
        if let Err(e) = g {
            writeln!(out, "no gradient of {what}: {e}")?;
        }
    }
    if let Some(mc) = &monte_carlo {
        writeln!(
            out,
            "\nMonte Carlo, {} samples with the file's uncertainties:",
            mc.samples
        )?;
        for (what, s) in [("v_w", mc.weave), ("v_c", mc.capsize)] {
            let verdict = match s.linear_holds(LINEAR_UNCERTAINTY_RELATIVE) {
                Some(true) => "the first-order σ holds (within 5 %)".to_string(),
                Some(false) => format!(
                    "the first-order σ does NOT hold: off by {:.1} %{}",
                    100.0 * s.linear_error().unwrap_or(f64::NAN),
                    if s.missing > 0 {
                        ", and some samples have no such speed"
                    } else {
                        ""
                    }
                ),
                None => "no first-order σ to compare".to_string(),
            };
            writeln!(
                out,
                "  {what}: σ = {:.6} m/s, mean {:.6} m/s, {} samples without it; {verdict}",
                s.sampled, s.mean, s.missing
            )?;
        }
    }
    // −0 prints as 0.
    let cell =
        |x: Option<f64>| x.map_or(format!("{:>13}", "—"), |x| format!("{:>13.5e}", x + 0.0));
    writeln!(
        out,
        "\n  parameter          value      ∂v_w/∂p   Δv_w at +1 %      ∂v_c/∂p   Δv_c at +1 %"
    )?;
    for r in &rows {
        writeln!(
            out,
            "  {:9} {:>13.6e} {} {} {} {}",
            r.field,
            r.value,
            cell(r.weave),
            cell(r.effect(r.weave)),
            cell(r.capsize),
            cell(r.effect(r.capsize)),
        )?;
    }
    if let Some(path) = &args.plot {
        writeln!(out, "\nplot written to {}", path.display())?;
    }
    Ok(())
}

fn to_json(
    bicycle: &Bicycle,
    rows: &[Row],
    weave: &Result<Parameters, whipple::Undifferentiable>,
    capsize: &Result<Parameters, whipple::Undifferentiable>,
    monte_carlo: &Option<whipple::sensitivity::MonteCarlo>,
) -> serde_json::Value {
    let fields = |g: &Result<Parameters, whipple::Undifferentiable>| match g {
        Ok(g) => serde_json::Value::Object(
            Parameters::FIELDS
                .iter()
                .zip(g.to_array())
                .map(|(k, v)| (k.to_string(), json!(v)))
                .collect(),
        ),
        Err(_) => serde_json::Value::Null,
    };
    let parameters: serde_json::Map<String, serde_json::Value> = Parameters::FIELDS
        .iter()
        .zip(bicycle.parameters.to_array())
        .map(|(k, v)| (k.to_string(), json!(v)))
        .collect();
    let why =
        |g: &Result<Parameters, whipple::Undifferentiable>| g.as_ref().err().map(|e| e.to_string());
    let spread = |s: whipple::sensitivity::Spread| {
        json!({
            "sigma": s.sampled,
            "mean": s.mean,
            "missing": s.missing,
            "linear_holds": s.linear_holds(LINEAR_UNCERTAINTY_RELATIVE),
        })
    };
    json!({
        "parameters": parameters,
        "weave_speed": bicycle.weave_speed(),
        "capsize_speed": bicycle.capsize_speed(),
        "gradients": {
            "weave_speed": fields(weave),
            "capsize_speed": fields(capsize),
        },
        "no_gradient": {"weave_speed": why(weave), "capsize_speed": why(capsize)},
        // Parameters by the largest effect of a +1 % change, first the largest.
        "ranking": rows.iter().map(|r| r.field).collect::<Vec<_>>(),
        "uncertainty": {
            "weave_speed": bicycle.weave_speed_uncertainty(),
            "capsize_speed": bicycle.capsize_speed_uncertainty(),
        },
        "monte_carlo": monte_carlo.map(|mc| json!({
            "samples": mc.samples,
            "weave_speed": spread(mc.weave),
            "capsize_speed": spread(mc.capsize),
        })),
    })
}
