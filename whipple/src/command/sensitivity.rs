//! `whipple sensitivity`: the weave and capsize speeds, their exact
//! gradients (sorted by the effect of a 1 % change of each parameter), and
//! their uncertainties from the file's; a tornado chart.

use std::io::Write;
use std::path::PathBuf;

use crate::plot::Tornado;
use crate::report::{SampledSpeed, Sensitivity};

use super::Failure;
use super::args::{FILE_HELP, Plot, Shared};
use super::progress::Bar;

/// The most Monte Carlo samples: about ten seconds on two cores.
const MAX_SAMPLES: u64 = 10_000_000;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// A parameter file (see `whipple analyze --help`); its uncertainties
    /// (`IBxx = 9.2+/-0.1`) give σ(v_w) and σ(v_c).
    #[arg(help = FILE_HELP, value_name = "FILE")]
    file: PathBuf,
    /// Check the first-order σ against N bicycles drawn at random with the
    /// file's uncertainties (normal, independent), at most 10000000.
    #[arg(long, value_name = "N", value_parser = parse_samples)]
    monte_carlo: Option<u64>,
    /// The seed of the Monte Carlo draws.
    #[arg(long, value_name = "S", default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    plot: Plot,
    #[command(flatten)]
    shared: Shared,
}

fn parse_samples(text: &str) -> Result<u64, String> {
    let n: u64 = text
        .trim()
        .parse()
        .map_err(|_| format!("expected a whole number of samples, not `{text}`"))?;
    match n {
        0 | 1 => Err(format!(
            "{n} samples give no standard deviation: at least 2"
        )),
        n if n > MAX_SAMPLES => Err(format!(
            "at most {MAX_SAMPLES} samples (about ten seconds on two cores), not {n}"
        )),
        n => Ok(n),
    }
}

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    let bicycle = super::load(&args.file, &args.shared)?;
    let monte_carlo = match args.monte_carlo {
        None => None,
        Some(n) => {
            let bar = Bar::new("Monte Carlo samples");
            let mc = bicycle
                .monte_carlo_with(n as usize, args.seed, &bar)
                .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?;
            Some(mc)
        }
    };
    let report = Sensitivity::new(&bicycle, monte_carlo);
    if let Some(path) = &args.plot.plot {
        let tornado = Tornado {
            title: format!(
                "{}: change of v_w and v_c for a +1 % change of each parameter",
                report.subject.bicycle
            ),
            rows: report
                .effects
                .iter()
                .filter(|e| e.largest() > 0.0)
                .map(|e| {
                    let name = e.parameter.to_string();
                    (name, e.weave_speed_change, e.capsize_speed_change)
                })
                .collect(),
        };
        super::draw(&tornado, path)?;
    }
    if args.shared.json {
        return super::print_json(out, &report);
    }
    write_report(&report, out)?;
    if let Some(path) = &args.plot.plot {
        writeln!(out, "\nplot written to {}", path.display())?;
    }
    Ok(())
}

fn write_report(r: &Sensitivity, out: &mut impl Write) -> std::io::Result<()> {
    let speed = |v: Option<f64>| v.map_or("none".into(), |v| format!("{v:.9} m/s"));
    let sigma = |s: Option<f64>, why: &Option<String>| match (s, why) {
        (Some(s), _) => format!("σ = {s:.6} m/s (first order)"),
        (None, Some(_)) => "σ absent (no gradient)".into(),
        (None, None) => "σ absent (the file gives no uncertainties)".into(),
    };
    let source = r.subject.file.as_deref().unwrap_or("built in");
    writeln!(out, "bicycle        {} ({source})", r.subject.bicycle)?;
    let rows = [
        (
            "weave speed    v_w",
            r.weave_speed,
            r.uncertainty.weave_speed,
            &r.no_gradient.weave_speed,
        ),
        (
            "capsize speed  v_c",
            r.capsize_speed,
            r.uncertainty.capsize_speed,
            &r.no_gradient.capsize_speed,
        ),
    ];
    for (what, v, s, why) in rows {
        writeln!(out, "{what} = {}   {}", speed(v), sigma(s, why))?;
    }
    for (what, why) in [
        ("v_w", &r.no_gradient.weave_speed),
        ("v_c", &r.no_gradient.capsize_speed),
    ] {
        if let Some(why) = why {
            writeln!(out, "no gradient of {what}: {why}")?;
        }
    }
    if let Some(mc) = &r.monte_carlo {
        writeln!(
            out,
            "\nMonte Carlo, {} samples with the file's uncertainties:",
            mc.samples
        )?;
        for (what, s) in [("v_w", &mc.weave_speed), ("v_c", &mc.capsize_speed)] {
            writeln!(out, "  {what}: {}", sampled(s))?;
        }
    }
    // −0 prints as 0.
    let cell =
        |x: Option<f64>| x.map_or(format!("{:>13}", "—"), |x| format!("{:>13.5e}", x + 0.0));
    writeln!(
        out,
        "\n  parameter          value      ∂v_w/∂p   Δv_w at +1 %      ∂v_c/∂p   Δv_c at +1 %"
    )?;
    for e in &r.effects {
        writeln!(
            out,
            "  {:9} {:>13.6e} {} {} {} {}",
            e.parameter.to_string(),
            e.value,
            cell(e.weave_speed_gradient),
            cell(e.weave_speed_change),
            cell(e.capsize_speed_gradient),
            cell(e.capsize_speed_change),
        )?;
    }
    Ok(())
}

/// One speed's Monte Carlo line.
fn sampled(s: &SampledSpeed) -> String {
    let verdict = match s.linear_holds {
        Some(true) => "the first-order σ holds (within 5 %)".to_string(),
        Some(false) if s.missing > 0 => {
            "the first-order σ does NOT hold: some samples have no such speed".to_string()
        }
        Some(false) => format!(
            "the first-order σ = {:.6} m/s does NOT hold (off by {:.1} %)",
            s.first_order.unwrap_or(f64::NAN),
            100.0 * (s.first_order.unwrap_or(f64::NAN) / s.sigma - 1.0).abs()
        ),
        None => "no first-order σ to compare".to_string(),
    };
    format!(
        "σ = {:.6} m/s, mean {:.6} m/s, {} samples without it; {verdict}",
        s.sigma, s.mean, s.missing
    )
}
