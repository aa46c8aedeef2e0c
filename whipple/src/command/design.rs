//! `whipple design`: the parameters, within bounds, that make the
//! self-stable range widest (or the weave speed lowest, or the range
//! centred on a target speed); prints the optimum and writes it as a
//! parameter file.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::design::{Objective, Score, Variable, optimize};
use crate::files::{self, FileFormat};
use crate::plot::Eigenvalues;
use crate::report::DesignReport;
use crate::{Bicycle, Parameter, SpeedRange};

use super::Failure;
use super::args::{FILE_HELP, Plot, Shared, number, parse_parameter};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[arg(help = FILE_HELP, value_name = "FILE")]
    file: PathBuf,
    /// A parameter to vary and its bounds, by BicycleParameters' name
    /// (`c`, `lam`, `xH`) or the Rust field's (`lambda`, `x_h`); repeat
    /// for more. Bounds that reach where no bicycle is valid are narrowed
    /// to the valid values, and the report says so.
    #[arg(long = "vary", value_name = "NAME=LO:HI", required = true, value_parser = parse_vary, allow_hyphen_values = true)]
    vary: Vec<Variable>,
    /// What to maximize: `width` (of the self-stable speed range up to
    /// --max-speed), `weave` (the lowest weave speed) or `target=V` (the
    /// distance from V m/s to the nearer end of its stable range).
    #[arg(long, default_value = "width", value_parser = parse_objective)]
    objective: Choice,
    /// The highest speed of interest for `width`, m/s.
    #[arg(long, value_name = "V", default_value_t = 10.0, value_parser = parse_speed)]
    max_speed: f64,
    /// The parameter file to write, in the format of its extension (.txt
    /// text, .yml or .yaml YAML; another, the input's). By default
    /// NAME-optimized.EXT beside the input.
    #[arg(long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Allow --output to name the input file and overwrite it.
    #[arg(long)]
    force: bool,
    #[command(flatten)]
    plot: Plot,
    #[command(flatten)]
    shared: Shared,
}

#[derive(Debug, Clone, Copy)]
enum Choice {
    Width,
    Weave,
    Target(f64),
}

fn parse_speed(text: &str) -> Result<f64, String> {
    number(text, |v| v > 0.0, "expected a positive speed in m/s")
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

fn parse_vary(text: &str) -> Result<Variable, String> {
    let bad = || format!("expected NAME=LO:HI, not `{text}`");
    let (name, bounds) = text.split_once('=').ok_or_else(bad)?;
    let parameter = parse_parameter(name)?;
    let (low, high) = bounds.split_once(':').ok_or_else(bad)?;
    let number = |t: &str| t.trim().parse::<f64>().ok().filter(|x| x.is_finite());
    let (low, high) = (number(low).ok_or_else(bad)?, number(high).ok_or_else(bad)?);
    if low >= high {
        return Err(format!(
            "{parameter}: LO must be below HI, not {low}:{high}"
        ));
    }
    Ok(Variable {
        parameter,
        low,
        high,
    })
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

/// Whether `a` and `b` name the same existing file.
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| default_output(&args.file));
    if same_file(&output, &args.file) && !args.force {
        return Err(Failure::Usage(format!(
            "--output {} is the input file: pass --force to overwrite it",
            output.display()
        )));
    }
    let bicycle = super::load(&args.file, &args.shared)?;
    let objective = match args.objective {
        Choice::Width => Objective::Width {
            v_max: args.max_speed,
        },
        Choice::Weave => Objective::Weave,
        Choice::Target(v) => Objective::Target(v),
    };
    let design = optimize(&bicycle.parameters, &args.vary, objective)
        .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?;
    let optimum = Bicycle {
        parameters: design.optimum,
        ..bicycle.clone()
    };
    write_file(args, &bicycle, &optimum, &output)?;
    if let Some(path) = &args.plot.plot {
        let named = Bicycle {
            name: Some(format!(
                "{} (optimized)",
                bicycle.name.as_deref().unwrap_or("bicycle")
            )),
            ..optimum.clone()
        };
        let figure = Eigenvalues::new(&[&bicycle, &named], 0.0, args.max_speed);
        super::draw(&figure, path)?;
    }
    let written = Some(output.display().to_string());
    let report = DesignReport::new(&bicycle, objective, &design, written);
    if args.shared.json {
        return super::print_json(out, &report);
    }
    write_report(&report, out)?;
    if let Some(path) = &args.plot.plot {
        writeln!(out, "plot written to {}", path.display())?;
    }
    Ok(())
}

/// Writes `optimum` to `output` in the format its extension asks for: the
/// input's text with the new values in place where the formats agree, a
/// new file otherwise; checked to read back before it replaces anything.
fn write_file(
    args: &Args,
    bicycle: &Bicycle,
    optimum: &Bicycle,
    output: &Path,
) -> Result<(), Failure> {
    let input = std::fs::read_to_string(&args.file)
        .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?;
    let format = files::format_of(&args.file, &input);
    let target = FileFormat::of(output).unwrap_or(format);
    let text = if target == format {
        let changes: Vec<(Parameter, f64)> = args
            .vary
            .iter()
            .map(|v| (v.parameter, optimum.parameters[v.parameter]))
            .filter(|&(p, x)| x != bicycle.parameters[p])
            .collect();
        files::rewrite(&input, &changes)
            .map_err(|e| Failure::Input(format!("{}: {e}", args.file.display())))?
    } else {
        files::to_string(optimum, target)
    };
    files::save(output, &text, target, &optimum.parameters)
        .map_err(|e| Failure::Input(e.to_string()))
}

fn describe(ranges: &[SpeedRange]) -> String {
    if ranges.is_empty() {
        return "nowhere".into();
    }
    let ranges: Vec<String> = ranges.iter().map(|r| format!("{r:.6}")).collect();
    ranges.join(", ")
}

fn score(s: Score) -> String {
    match s {
        Score::Margin(m) => format!("{m:.9} (the stability margin −α, 1/s: self-stable nowhere)"),
        other => format!("{:.9}", other.value()),
    }
}

fn write_report(r: &DesignReport, out: &mut impl Write) -> std::io::Result<()> {
    let source = r.subject.file.as_deref().unwrap_or("built in");
    writeln!(out, "bicycle        {} ({source})", r.subject.bicycle)?;
    writeln!(out, "objective      {}", r.objective)?;
    for n in &r.narrowed {
        writeln!(
            out,
            "bounds         {} narrowed from [{}, {}] to [{:.9}, {:.9}]: beyond, {}",
            n.parameter, n.asked.0, n.asked.1, n.used.0, n.used.1, n.rule
        )?;
    }
    writeln!(
        out,
        "self-stable    before: {}",
        describe(&r.stable_speeds_before)
    )?;
    writeln!(
        out,
        "               after:  {}",
        describe(&r.stable_speeds_after)
    )?;
    let clamped = if r.variables.iter().any(|v| v.clamped) {
        " (the start clamped into the bounds)"
    } else {
        ""
    };
    writeln!(out, "before         {}{clamped}", score(r.before))?;
    writeln!(out, "after          {}", score(r.after))?;
    writeln!(
        out,
        "\n  parameter          start        optimum          bounds"
    )?;
    for v in &r.variables {
        let at = v
            .active
            .map_or(String::new(), |b| format!("   at the {b} bound"));
        writeln!(
            out,
            "  {:9} {:>14.9} {:>14.9}   [{}, {}]{at}",
            v.parameter.to_string(),
            v.start,
            v.optimum,
            v.low,
            v.high
        )?;
    }
    let how = if r.converged {
        "a local optimum"
    } else {
        "stopped at the step limit"
    };
    writeln!(out, "\n{how} in {} steps", r.iterations)?;
    if let Some(w) = &r.written {
        writeln!(out, "written to     {w}")?;
    }
    Ok(())
}
