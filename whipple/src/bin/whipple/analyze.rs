//! `whipple analyze`: critical speeds, stable ranges and an eigenvalue
//! table (or one JSON object) for a parameter file, and Figure 3.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::json;
use whipple::plot::{self, Figure};
use whipple::{Bicycle, Input, Output, Parameters, SweepPoint};

use crate::Failure;

#[derive(clap::Args)]
pub struct Args {
    /// A parameter file: BicycleParameters' text format (`IBxx = 9.2+/-0.1`)
    /// or YAML, flat or nested under `values:`.
    file: PathBuf,
    /// The speeds of the eigenvalue table, in m/s.
    #[arg(long, value_name = "START:STOP:STEP", default_value = "0:10:0.5", value_parser = parse_speeds)]
    speeds: Speeds,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    json: bool,
    /// Read the file without the physical rules (a negative mass, a broken
    /// triangle inequality...): every broken rule is printed as a warning.
    #[arg(long)]
    no_validate: bool,
    /// Draw Figure 3 (eigenvalues against speed) over the speed range, as
    /// SVG or PNG by the file name's extension.
    #[arg(long, value_name = "OUT.svg|OUT.png", value_parser = crate::parse_plot)]
    plot: Option<PathBuf>,
}

/// A speed grid START:STOP:STEP with 0 ≤ START ≤ STOP and STEP > 0.
#[derive(Debug, Clone, Copy)]
struct Speeds {
    start: f64,
    stop: f64,
    step: f64,
}

/// At most this many speeds in a grid.
const MAX_SPEEDS: f64 = 1e6;

fn parse_speeds(text: &str) -> Result<Speeds, String> {
    let bad = || "expected START:STOP:STEP with 0 ≤ START ≤ STOP and STEP > 0".to_string();
    let parts: Vec<f64> = text
        .split(':')
        .map(|t| t.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    let [start, stop, step] = parts[..] else {
        return Err(bad());
    };
    let finite = [start, stop, step].iter().all(|x| x.is_finite());
    if !(finite && start >= 0.0 && stop >= start && step > 0.0)
        || (stop - start) / step > MAX_SPEEDS
    {
        return Err(bad());
    }
    Ok(Speeds { start, stop, step })
}

impl Speeds {
    fn grid(self) -> Vec<f64> {
        let n = ((self.stop - self.start) / self.step + 1e-9).floor() as usize;
        (0..=n).map(|i| self.start + i as f64 * self.step).collect()
    }
}

/// What the report and the JSON both show.
struct Analysis {
    bicycle: Bicycle,
    /// Every speed where a complex pair crosses the imaginary axis; the
    /// first is v_w.
    weave_speeds: Vec<f64>,
    capsize_speed: Option<f64>,
    double_roots: Vec<(f64, f64)>,
    stable: Vec<(f64, f64)>,
    sweep: Vec<SweepPoint>,
    /// Where the steer torque alone loses control (`None`: everywhere).
    uncontrollable: Option<Vec<f64>>,
}

/// The four input–output pairs, as JSON names them.
const PAIRS: [(Input, Output, &str); 4] = [
    (Input::Lean, Output::Lean, "lean->lean"),
    (Input::Lean, Output::Steer, "lean->steer"),
    (Input::Steer, Output::Lean, "steer->lean"),
    (Input::Steer, Output::Steer, "steer->steer"),
];

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    let bicycle = crate::load(&args.file, args.no_validate)?;
    let analysis = Analysis {
        weave_speeds: bicycle.weave_speeds(),
        capsize_speed: bicycle.capsize_speed(),
        double_roots: bicycle.double_root_speeds(),
        // Over all speeds, so that a range's ends are stability boundaries
        // and never the end of the examined grid.
        stable: bicycle.stable_speeds(f64::INFINITY),
        sweep: bicycle.sweep(&args.speeds.grid()),
        uncontrollable: bicycle.uncontrollable_speeds(),
        bicycle,
    };
    // The plot first: a reader that stops reading the report early (`| head`)
    // must not cost the user the plot.
    if let Some(path) = &args.plot {
        let (v_min, v_max) = (args.speeds.start, args.speeds.stop);
        let figure = Figure::new(&analysis.bicycle, v_min, v_max.max(v_min + 1e-6));
        plot::write(&figure, path).map_err(|e| Failure::Input(e.to_string()))?;
    }
    if args.json {
        writeln!(out, "{}", to_json(&analysis))?;
    } else {
        report(&args.file, &analysis, out)?;
        if let Some(path) = &args.plot {
            writeln!(out, "\nplot written to {}", path.display())?;
        }
    }
    Ok(())
}

fn to_json(a: &Analysis) -> serde_json::Value {
    let parameters: serde_json::Map<String, serde_json::Value> = Parameters::FIELDS
        .iter()
        .zip(a.bicycle.parameters.to_array())
        .map(|(k, v)| (k.to_string(), json!(v)))
        .collect();
    let points: Vec<_> = a
        .sweep
        .iter()
        .map(|s| {
            json!({
                "v": s.speed,
                "eigenvalues": s.eigenvalues.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>(),
                "modes": s.modes.iter().map(|m| m.name()).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({
        "parameters": parameters,
        "weave_speed": a.weave_speeds.first(),
        "weave_speeds": a.weave_speeds,
        "capsize_speed": a.capsize_speed,
        "double_root_speeds": a.double_roots.iter().map(|d| d.0).collect::<Vec<_>>(),
        // An unbounded range has `null` as its upper end.
        "stable_speeds": a
            .stable
            .iter()
            .map(|&(lo, hi)| json!([lo, hi.is_finite().then_some(hi)]))
            .collect::<Vec<_>>(),
        "sweep": points,
        // Per sweep speed, the zeros of each input->output transfer function.
        "transfer_zeros": a.sweep.iter().map(|s| {
            let mut zeros = serde_json::Map::new();
            zeros.insert("v".into(), json!(s.speed));
            for (input, output, name) in PAIRS {
                let z: Vec<[f64; 2]> = a.bicycle.zeros(input, output, s.speed).iter().map(|z| [z.re, z.im]).collect();
                zeros.insert(name.into(), json!(z));
            }
            serde_json::Value::Object(zeros)
        }).collect::<Vec<_>>(),
        // Where the steer torque alone loses control; null: at every speed.
        "uncontrollable_speeds": a.uncontrollable,
    })
}

fn speed(v: Option<f64>) -> String {
    v.map_or("none".into(), |v| format!("{v:.12} m/s"))
}

fn report(file: &Path, a: &Analysis, out: &mut impl Write) -> std::io::Result<()> {
    writeln!(out, "bicycle        {}", file.display())?;
    writeln!(
        out,
        "weave speed    v_w = {}",
        speed(a.weave_speeds.first().copied())
    )?;
    for v in a.weave_speeds.iter().skip(1) {
        writeln!(
            out,
            "weave crossing v   = {v:.12} m/s (a complex pair crosses again)"
        )?;
    }
    writeln!(out, "capsize speed  v_c = {}", speed(a.capsize_speed))?;
    for (v, s) in &a.double_roots {
        writeln!(out, "double root    v_d = {v:.12} m/s (s = {s:.12} 1/s)")?;
    }
    if a.stable.is_empty() {
        writeln!(out, "self-stable    at no speed")?;
    }
    for &(lo, hi) in &a.stable {
        if hi.is_finite() {
            writeln!(out, "self-stable    {lo:.12} < v < {hi:.12} m/s")?;
        } else {
            writeln!(
                out,
                "self-stable    v > {lo:.12} m/s (at every higher speed)"
            )?;
        }
    }
    match &a.uncontrollable {
        None => writeln!(
            out,
            "uncontrollable at every speed by the steer torque alone"
        )?,
        Some(speeds) if speeds.is_empty() => writeln!(
            out,
            "controllable   by the steer torque alone at every speed"
        )?,
        Some(speeds) => {
            for v in speeds {
                writeln!(
                    out,
                    "uncontrollable v = {v:.12} m/s (by the steer torque alone)"
                )?;
            }
        }
    }
    writeln!(out, "\n  v [m/s]  eigenvalues [1/s] (mode)")?;
    for s in &a.sweep {
        write!(out, "{:9.3}", s.speed)?;
        for (z, m) in s.eigenvalues.iter().zip(s.modes) {
            let z = format!("{:.6}{:+.6}i", z.re, z.im);
            write!(out, "  {z:>22} {:<9}", m.name())?;
        }
        writeln!(out)?;
    }
    writeln!(out, "\n  v [m/s]  zeros of steer torque -> lean [1/s]")?;
    for s in &a.sweep {
        let zeros = a.bicycle.zeros(Input::Steer, Output::Lean, s.speed);
        let zeros: Vec<String> = zeros
            .iter()
            .map(|z| format!("{:.6}{:+.6}i", z.re, z.im))
            .collect();
        writeln!(out, "{:9.3}  {}", s.speed, zeros.join("  "))?;
    }
    Ok(())
}
