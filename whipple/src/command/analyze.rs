//! `whipple analyze`: critical speeds, self-stable ranges and an eigenvalue
//! table (or JSON) for one or more parameter files, and Figure 3 of all of
//! them.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::plot::Eigenvalues;
use crate::report::{Analysis, ClosedLoopAnalysis, TransferZeros};
use crate::{Bicycle, SteerControllability};

use super::Failure;
use super::args::{FILE_HELP, Grid, Plot, Shared, parse_limits};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[arg(help = FILE_HELP, value_name = "FILE", required = true)]
    files: Vec<PathBuf>,
    /// The speeds of the eigenvalue table and of Figure 3, m/s: N speeds
    /// from LO to HI (LO:HI:N), LO:HI with 21, or one speed.
    #[arg(long, value_name = "LO:HI:N", default_value = "0:10:21", value_parser = parse_speeds, allow_hyphen_values = true)]
    speeds: Grid,
    /// Also report the zeros of each torque-to-angle transfer function at
    /// every speed of the table.
    #[arg(long)]
    zeros: bool,
    /// The eigenvalue axis of Figure 3, 1/s (the paper's is -10:10);
    /// by default it fits the eigenvalues.
    #[arg(long, value_name = "LO:HI", value_parser = parse_limits, allow_hyphen_values = true)]
    ylim: Option<(f64, f64)>,
    /// State feedback u = -K x on (phi, delta, phidot, deltadot): a file of
    /// the eight gains in BicycleParameters' names (kTphi_phi = 0.5, ...,
    /// kTdel_deld), text or YAML. The report adds the closed loop's stable
    /// speeds and eigenvalues. A parameter file may carry the gains itself.
    #[arg(long, value_name = "FILE")]
    gains: Option<PathBuf>,
    #[command(flatten)]
    plot: Plot,
    #[command(flatten)]
    shared: Shared,
}

fn parse_speeds(text: &str) -> Result<Grid, String> {
    Grid::parse(text, "speeds in m/s", 0.0, false, 21)
}

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    if args
        .files
        .iter()
        .any(|f| crate::files::is_rider_lean_file(f))
    {
        return rider_lean(args, out);
    }
    let mut bicycles: Vec<Bicycle> = args
        .files
        .iter()
        .map(|f| super::load(f, &args.shared))
        .collect::<Result<_, _>>()?;
    if let Some(path) = &args.gains {
        let gains = crate::files::read_gains(path).map_err(|e| Failure::Input(e.to_string()))?;
        for b in &mut bicycles {
            if b.gains.is_some() {
                return Err(Failure::Input(format!(
                    "{}: the file gives feedback gains of its own, and --gains {} gives others: \
                     give them once",
                    b.source.as_deref().unwrap_or(Path::new("?")).display(),
                    path.display()
                )));
            }
            b.gains = Some(gains);
        }
    }
    let speeds = args.speeds.linear();
    let reports: Vec<Analysis> = bicycles
        .iter()
        .map(|b| Analysis::new(b, &speeds, args.zeros))
        .collect();
    // The plot first: a reader that stops reading the report early (`| head`)
    // must not cost the user the plot.
    if let Some(path) = &args.plot.plot {
        let (lo, hi) = (args.speeds.lo, args.speeds.hi.max(args.speeds.lo + 1e-6));
        let all: Vec<&Bicycle> = bicycles.iter().collect();
        let mut figure = Eigenvalues::new(&all, lo, hi);
        if let Some((y0, y1)) = args.ylim {
            figure = figure.with_ylim(y0, y1);
        }
        super::draw(&figure, path)?;
    }
    if args.shared.json {
        return match &reports[..] {
            [one] => super::print_json(out, one),
            many => super::print_json(out, &many),
        };
    }
    for (k, report) in reports.iter().enumerate() {
        if k > 0 {
            writeln!(out)?;
        }
        write_report(report, out)?;
    }
    if let Some(path) = &args.plot.plot {
        writeln!(out, "\nplot written to {}", path.display())?;
    }
    Ok(())
}

/// `z` as `re±imi`, 6 decimals.
fn complex(z: [f64; 2]) -> String {
    format!("{:.6}{:+.6}i", z[0], z[1])
}

fn write_report(a: &Analysis, out: &mut impl Write) -> std::io::Result<()> {
    let speed = |v: Option<f64>| v.map_or("none".into(), |v| format!("{v:.12} m/s"));
    let source = a.subject.file.as_deref().unwrap_or("built in");
    writeln!(out, "bicycle        {} ({source})", a.subject.bicycle)?;
    if a.subject.principal.is_some() {
        writeln!(
            out,
            "parameters     Moore's principal ones (Moore 2019), converted to the benchmark's"
        )?;
    }
    writeln!(out, "weave speed    v_w = {}", speed(a.weave_speed))?;
    for v in a.weave_speeds.iter().skip(1) {
        writeln!(
            out,
            "weave crossing v   = {v:.12} m/s (a complex pair crosses again)"
        )?;
    }
    writeln!(out, "capsize speed  v_c = {}", speed(a.capsize_speed))?;
    for d in &a.double_roots {
        writeln!(
            out,
            "double root    v_d = {:.12} m/s (s = {:.12} 1/s): {}",
            d.speed, d.root, d.kind
        )?;
    }
    write_ranges("self-stable    ", &a.stable_speeds, out)?;
    match &a.steer_controllability {
        SteerControllability::LostAt(speeds) if speeds.is_empty() => {
            writeln!(out, "steer torque   controls lean and steer at every speed")?
        }
        SteerControllability::LostAt(speeds) => {
            for v in speeds {
                writeln!(out, "steer torque   loses control at v = {v:.12} m/s")?;
            }
        }
        SteerControllability::Nowhere => {
            writeln!(out, "steer torque   controls lean and steer at no speed")?
        }
    }
    writeln!(out, "\n  v [m/s]  eigenvalues [1/s] (mode)")?;
    for s in &a.sweep {
        let mut line = format!("{:9.3}", s.speed);
        for (z, m) in s.eigenvalues.iter().zip(s.modes) {
            line += &format!("  {:>20} {:<11}", complex([z.re, z.im]), m.to_string());
        }
        writeln!(out, "{}", line.trim_end())?;
    }
    if let Some(zeros) = &a.transfer_zeros {
        write_zeros(zeros, out)?;
    }
    if let Some(closed) = &a.closed_loop {
        write_closed_loop(closed, out)?;
    }
    Ok(())
}

fn write_closed_loop(c: &ClosedLoopAnalysis, out: &mut impl Write) -> std::io::Result<()> {
    writeln!(
        out,
        "\nclosed loop    u = -K x, x = (phi, delta, phidot, deltadot)"
    )?;
    let k = c.gains.to_array();
    for (row, torque) in ["Tphi", "Tdel"].iter().enumerate() {
        let names = &crate::Gains::NAMES[4 * row..4 * row + 4];
        let line: Vec<String> = names
            .iter()
            .zip(&k[4 * row..4 * row + 4])
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        writeln!(out, "gains {torque}     {}", line.join(", "))?;
    }
    write_ranges("stable         ", &c.stable_speeds, out)?;
    writeln!(out, "\n  v [m/s]  closed-loop eigenvalues [1/s]")?;
    write_eigenvalue_rows(&c.sweep, out)?;
    Ok(())
}

/// Which zeros of a [`TransferZeros`] a table shows.
type Pick = fn(&TransferZeros) -> &Vec<[f64; 2]>;

fn write_zeros(zeros: &[TransferZeros], out: &mut impl Write) -> std::io::Result<()> {
    let pairs: [(&str, Pick); 4] = [
        ("lean torque -> lean", |z| &z.lean_to_lean),
        ("lean torque -> steer", |z| &z.lean_to_steer),
        ("steer torque -> lean", |z| &z.steer_to_lean),
        ("steer torque -> steer", |z| &z.steer_to_steer),
    ];
    for (name, pick) in pairs {
        writeln!(out, "\n  v [m/s]  zeros of {name} [1/s]")?;
        for z in zeros {
            let list: Vec<String> = pick(z).iter().map(|&z| complex(z)).collect();
            let list = if list.is_empty() {
                "none".into()
            } else {
                list.join("  ")
            };
            writeln!(out, "{:9.3}  {list}", z.speed)?;
        }
    }
    Ok(())
}

/// `whipple analyze` of leaning-rider sets: every file must be one.
fn rider_lean(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    use crate::report::RiderLeanAnalysis;
    if args.gains.is_some() || args.zeros {
        return Err(Failure::Input(
            "a leaning-rider set (MooreRiderLean2012) is analysed for its stable speeds, \
             eigenvalues and Figure 3: --gains and --zeros are for Whipple bicycles"
                .into(),
        ));
    }
    let speeds = args.speeds.linear();
    let mut reports = Vec::new();
    let mut loci = Vec::new();
    for f in &args.files {
        if !crate::files::is_rider_lean_file(f) {
            return Err(Failure::Input(format!(
                "{}: not a leaning-rider set, and the others are: analyse the two kinds apart",
                f.display()
            )));
        }
        let file = super::load_rider_lean(f, &args.shared)?;
        let report = RiderLeanAnalysis::new(&file, &speeds)
            .map_err(|e| Failure::Input(format!("{}: {e}", f.display())))?;
        if args.plot.plot.is_some() {
            let (lo, hi) = (args.speeds.lo, args.speeds.hi.max(args.speeds.lo + 1e-6));
            let model = crate::LinearModel::from(&file.model);
            loci.push(
                crate::plot::Locus::of_model(&report.bicycle, &model, lo, hi)
                    .map_err(|e| Failure::Input(format!("{}: {e}", f.display())))?,
            );
        }
        reports.push(report);
    }
    if let Some(path) = &args.plot.plot {
        let mut figure = Eigenvalues::of(loci);
        if let Some((y0, y1)) = args.ylim {
            figure = figure.with_ylim(y0, y1);
        }
        super::draw(&figure, path)?;
    }
    if args.shared.json {
        return match &reports[..] {
            [one] => super::print_json(out, one),
            many => super::print_json(out, &many),
        };
    }
    for (k, r) in reports.iter().enumerate() {
        if k > 0 {
            writeln!(out)?;
        }
        let source = r.file.as_deref().unwrap_or("built in");
        writeln!(out, "bicycle        {} ({source})", r.bicycle)?;
        writeln!(
            out,
            "model          leaning rider (MooreRiderLean2012): q = (lean, steer, rider lean)"
        )?;
        write_ranges("stable         ", &r.stable_speeds, out)?;
        for (k, c) in r.crossings.iter().enumerate() {
            let label = if k == 0 { "crossings" } else { "" };
            writeln!(out, "{label:<15}{c:.12}")?;
        }
        writeln!(out, "\n  v [m/s]  eigenvalues [1/s]")?;
        write_eigenvalue_rows(&r.sweep, out)?;
        writeln!(
            out,
            "\n  v [m/s]  the coordinate each eigenvalue's mode moves most (its mode shape's largest amplitude)"
        )?;
        for p in &r.sweep {
            let mut line = format!("{:9.3}", p.speed);
            for d in p.dominant.iter().flatten() {
                line += &format!("  {d:>20}");
            }
            writeln!(out, "{line}")?;
        }
    }
    if let Some(path) = &args.plot.plot {
        writeln!(out, "\nplot written to {}", path.display())?;
    }
    Ok(())
}

/// Stable speed ranges, one line each under `label`, or "at no speed".
fn write_ranges(
    label: &str,
    ranges: &[crate::SpeedRange],
    out: &mut impl Write,
) -> std::io::Result<()> {
    if ranges.is_empty() {
        writeln!(out, "{label}at no speed")?;
    }
    for r in ranges {
        let ever = if r.is_bounded() {
            ""
        } else {
            " (at every higher speed)"
        };
        writeln!(out, "{label}{r:.12}{ever}")?;
    }
    Ok(())
}

/// A table row of eigenvalues per speed.
fn write_eigenvalue_rows(
    points: &[crate::report::ClosedLoopPoint],
    out: &mut impl Write,
) -> std::io::Result<()> {
    for p in points {
        let mut line = format!("{:9.3}", p.speed);
        for &z in &p.eigenvalues {
            line += &format!("  {:>20}", complex(z));
        }
        writeln!(out, "{}", line.trim_end())?;
    }
    Ok(())
}
