//! `whipple design`: the parameters, within bounds, that make the
//! self-stable range widest (or the weave speed lowest, or the range
//! centred on a target speed); prints the optimum and writes the parameter
//! file in the input's format.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::json;
use whipple::design::{Bound, Objective, Variable, optimize};
use whipple::{Bicycle, Parameters, Validation};

use crate::Failure;

#[derive(clap::Args)]
pub struct Args {
    /// A parameter file (see `whipple analyze --help`).
    file: PathBuf,
    /// A parameter to vary and its bounds, by its Rust name (`c`, `lambda`,
    /// `x_h`) or BicycleParameters' (`c`, `lam`, `xH`); repeat for more.
    #[arg(long = "vary", value_name = "NAME=LO:HI", required = true, value_parser = parse_vary)]
    vary: Vec<Variable>,
    /// What to maximize: `width` (of the self-stable speed range up to
    /// --max-speed), `weave` (the lowest weave speed) or `target=V` (the
    /// distance from V m/s to the nearer end of its stable range).
    #[arg(long, default_value = "width", value_parser = parse_objective)]
    objective: Choice,
    /// The highest speed of interest for `width`, m/s.
    #[arg(long, value_name = "V", default_value_t = 10.0, value_parser = parse_speed)]
    max_speed: f64,
    /// Where to write the optimized file (default: beside the input,
    /// `NAME-optimized.EXT`).
    #[arg(long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    json: bool,
    /// Read the file without the physical rules (see `whipple analyze`);
    /// every design considered must still obey them.
    #[arg(long)]
    no_validate: bool,
}

#[derive(Debug, Clone, Copy)]
enum Choice {
    Width,
    Weave,
    Target(f64),
}

fn parse_speed(text: &str) -> Result<f64, String> {
    crate::number(text, |v| v > 0.0, "expected a positive speed in m/s")
}

fn parse_objective(text: &str) -> Result<Choice, String> {
    match text.trim() {
        "width" => Ok(Choice::Width),
        "weave" => Ok(Choice::Weave),
        t => match t.strip_prefix("target=") {
            Some(v) => parse_speed(v).map(Choice::Target),
            None => Err("expected `width`, `weave` or `target=V` (V in m/s)".into()),
        },
    }
}

/// The index of a parameter by its Rust or BicycleParameters name.
fn field(name: &str) -> Result<usize, String> {
    Parameters::FIELDS
        .iter()
        .position(|f| *f == name)
        .or_else(|| {
            Parameters::BICYCLE_PARAMETERS_NAMES
                .iter()
                .position(|f| *f == name)
        })
        .ok_or_else(|| {
            format!(
                "`{name}` is not a parameter; the parameters are {}",
                Parameters::FIELDS.join(", ")
            )
        })
}

fn parse_vary(text: &str) -> Result<Variable, String> {
    let bad = || format!("expected NAME=LO:HI, not `{text}`");
    let (name, bounds) = text.split_once('=').ok_or_else(bad)?;
    let index = field(name.trim())?;
    let (lo, hi) = bounds.split_once(':').ok_or_else(bad)?;
    let number = |t: &str| t.trim().parse::<f64>().ok().filter(|x| x.is_finite());
    let (lo, hi) = (number(lo).ok_or_else(bad)?, number(hi).ok_or_else(bad)?);
    if lo >= hi {
        return Err(format!("{name}: LO must be below HI, not {lo}:{hi}"));
    }
    Ok(Variable { index, lo, hi })
}

/// Beside `file`: `NAME-optimized.EXT`.
fn default_output(file: &Path) -> PathBuf {
    let stem = file
        .file_stem()
        .map_or("bicycle".into(), |s| s.to_string_lossy());
    let name = match file.extension() {
        Some(e) => format!("{stem}-optimized.{}", e.to_string_lossy()),
        None => format!("{stem}-optimized"),
    };
    file.with_file_name(name)
}

fn ranges(b: &Bicycle) -> Vec<(f64, f64)> {
    b.stable_speeds(f64::INFINITY)
}

fn describe(r: &[(f64, f64)]) -> String {
    if r.is_empty() {
        return "nowhere".into();
    }
    r.iter()
        .map(|&(lo, hi)| {
            if hi.is_finite() {
                format!("{lo:.6} < v < {hi:.6} m/s")
            } else {
                format!("v > {lo:.6} m/s")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    let bicycle = crate::load(&args.file, args.no_validate)?;
    let objective = match args.objective {
        Choice::Width => Objective::Width {
            v_max: args.max_speed,
        },
        Choice::Weave => Objective::Weave,
        Choice::Target(v) => Objective::Target(v),
    };
    let clock = Instant::now();
    let design = optimize(&bicycle.parameters, &args.vary, objective)
        .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?;
    let seconds = clock.elapsed().as_secs_f64();
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?;
    let changes: Vec<(usize, f64)> = args
        .vary
        .iter()
        .map(|v| (v.index, design.optimum.to_array()[v.index]))
        .collect();
    let written = whipple::files::rewrite(&text, &changes)
        .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?;
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&args.file));
    whipple::files::write_atomically(&output, written.as_bytes()).map_err(Failure::Input)?;
    // What was written reads back as the optimum.
    let back = Bicycle::from_path_with(&output, Validation::WarnOnly)
        .map_err(|e| Failure::Input(e.to_string()))?;
    if back.parameters != design.optimum {
        let _ = std::fs::remove_file(&output);
        return Err(Failure::Input(format!(
            "{}: the written file does not read back as the design (not written)",
            output.display()
        )));
    }
    let after = Bicycle::from(design.optimum);
    let (before_ranges, after_ranges) = (ranges(&bicycle), ranges(&after));
    let start = bicycle.parameters.to_array();
    let optimum = design.optimum.to_array();
    let bound = |index: usize| {
        design
            .active
            .iter()
            .find(|(i, _)| *i == index)
            .map(|(_, b)| match b {
                Bound::Lower => "lower",
                Bound::Upper => "upper",
            })
    };
    let objective_name = match args.objective {
        Choice::Width => format!(
            "width of the self-stable range up to {} m/s",
            args.max_speed
        ),
        Choice::Weave => "the lowest weave speed".into(),
        Choice::Target(v) => format!("distance from {v} m/s to the nearer end of its stable range"),
    };
    if args.json {
        let range_json = |r: &[(f64, f64)]| {
            r.iter()
                .map(|&(lo, hi)| json!([lo, hi.is_finite().then_some(hi)]))
                .collect::<Vec<_>>()
        };
        let value = json!({
            "objective": objective_name,
            "before": design.before,
            "after": design.after,
            "stable_speeds_before": range_json(&before_ranges),
            "stable_speeds_after": range_json(&after_ranges),
            "variables": args.vary.iter().map(|v| json!({
                "name": Parameters::FIELDS[v.index],
                "start": start[v.index],
                "optimum": optimum[v.index],
                "lo": v.lo,
                "hi": v.hi,
                "active": bound(v.index),
            })).collect::<Vec<_>>(),
            "iterations": design.iterations,
            "converged": design.converged,
            "seconds": seconds,
            "output": output.display().to_string(),
        });
        writeln!(out, "{value}")?;
        return Ok(());
    }
    writeln!(out, "bicycle        {}", args.file.display())?;
    writeln!(out, "objective      {objective_name}")?;
    writeln!(out, "self-stable    before: {}", describe(&before_ranges))?;
    writeln!(out, "               after:  {}", describe(&after_ranges))?;
    writeln!(
        out,
        "objective      {:.9} → {:.9} (from the start clamped into the bounds){}",
        design.before,
        design.after,
        if design.before < 0.0 {
            " (below 0: the stability margin −α in 1/s where nowhere self-stable)"
        } else {
            ""
        }
    )?;
    writeln!(
        out,
        "\n  parameter          start        optimum          bounds"
    )?;
    for v in &args.vary {
        writeln!(
            out,
            "  {:9} {:>14.9} {:>14.9}   [{}, {}]{}",
            Parameters::FIELDS[v.index],
            start[v.index],
            optimum[v.index],
            v.lo,
            v.hi,
            bound(v.index).map_or(String::new(), |b| format!("   at the {b} bound"))
        )?;
    }
    writeln!(
        out,
        "\n{} in {} steps ({:.1} ms)",
        if design.converged {
            "a local optimum"
        } else {
            "stopped at the step limit"
        },
        design.iterations,
        seconds * 1e3
    )?;
    writeln!(out, "written to     {}", output.display())?;
    Ok(())
}
