//! Stability analysis of one bicycle from a parameter file.
//!
//! ```text
//! cargo run --release -p whipple-generated --example analyze -- FILE \
//!     [--speeds START:STOP:STEP] [--json] [--plot OUT.svg|OUT.png]
//! ```
//!
//! Prints the critical speeds and a table of eigenvalues with their modes
//! (or one JSON object with `--json`); `--plot` draws the eigenvalues
//! against speed like Figure 3 of Meijaard et al. (2007).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use serde_json::json;
use whipple_generated::{Mode, Parameters, SweepPoint};

const USAGE: &str =
    "usage: analyze FILE [--speeds START:STOP:STEP] [--json] [--plot OUT.svg|OUT.png]";

struct Options {
    file: PathBuf,
    speeds: (f64, f64, f64),
    json: bool,
    plot: Option<PathBuf>,
}

fn parse_args() -> Result<Options, String> {
    let mut args = std::env::args().skip(1);
    let (mut file, mut speeds, mut json, mut plot) = (None, (0.0, 10.0, 0.5), false, None);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--json" => json = true,
            "--plot" => {
                plot = Some(PathBuf::from(
                    args.next().ok_or("--plot needs a file name")?,
                ))
            }
            "--speeds" => {
                let text = args.next().ok_or("--speeds needs START:STOP:STEP")?;
                speeds = parse_speeds(&text)?;
            }
            "-h" | "--help" => return Err(USAGE.into()),
            flag if flag.starts_with("--") => return Err(format!("unknown option {flag}")),
            _ if file.is_some() => return Err(format!("unexpected argument {arg}")),
            _ => file = Some(PathBuf::from(arg)),
        }
    }
    Ok(Options {
        file: file.ok_or("no parameter file given")?,
        speeds,
        json,
        plot,
    })
}

fn parse_speeds(text: &str) -> Result<(f64, f64, f64), String> {
    let bad =
        || format!("--speeds {text}: expected START:STOP:STEP with 0 ≤ START ≤ STOP and STEP > 0");
    let parts: Vec<f64> = text
        .split(':')
        .map(|t| t.trim().parse::<f64>().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    let [start, stop, step] = parts[..] else {
        return Err(bad());
    };
    if !(start >= 0.0 && stop >= start && step > 0.0 && stop.is_finite())
        || (stop - start) / step > 1e6
    {
        return Err(bad());
    }
    Ok((start, stop, step))
}

fn grid((start, stop, step): (f64, f64, f64)) -> Vec<f64> {
    let n = ((stop - start) / step + 1e-9).floor() as usize;
    (0..=n).map(|i| start + i as f64 * step).collect()
}

fn main() -> ExitCode {
    let options = match parse_args() {
        Ok(o) => o,
        Err(e) => {
            eprintln!("analyze: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&options) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("analyze: {e}");
            ExitCode::from(1)
        }
    }
}

fn run(o: &Options) -> Result<(), String> {
    let p = Parameters::from_path(&o.file).map_err(|e| e.to_string())?;
    let v_max = o.speeds.1;
    let sweep = p.sweep(&grid(o.speeds));
    let (v_w, v_c) = (p.weave_speed(), p.capsize_speed());
    let stable = p.stable_speeds(v_max);
    let doubles = p.double_root_speeds();
    if o.json {
        let parameters: serde_json::Map<String, serde_json::Value> = Parameters::FIELDS
            .iter()
            .zip(p.to_array())
            .map(|(k, v)| (k.to_string(), json!(v)))
            .collect();
        let points: Vec<_> = sweep
            .iter()
            .map(|s| {
                json!({
                    "v": s.speed,
                    "eigenvalues": s.eigenvalues.iter().map(|z| [z.re, z.im]).collect::<Vec<_>>(),
                    "modes": s.modes.iter().map(|m| m.name()).collect::<Vec<_>>(),
                })
            })
            .collect();
        let out = json!({
            "parameters": parameters,
            "weave_speed": v_w,
            "capsize_speed": v_c,
            "double_root_speeds": doubles.iter().map(|d| d.0).collect::<Vec<_>>(),
            "stable_speeds": stable.iter().map(|&(a, b)| [a, b]).collect::<Vec<_>>(),
            "sweep": points,
        });
        println!("{out}");
    } else {
        print!(
            "{}",
            report(&o.file, v_w, v_c, &doubles, &stable, v_max, &sweep)
        );
    }
    if let Some(path) = &o.plot {
        let fine = p.sweep(&grid((
            o.speeds.0,
            v_max,
            ((v_max - o.speeds.0) / 800.0).max(1e-6),
        )));
        let svg = plot(&fine, v_w, v_c, &stable);
        write_plot(path, &svg)?;
        if !o.json {
            println!("\nplot written to {}", path.display());
        }
    }
    Ok(())
}

fn speed(v: Option<f64>) -> String {
    v.map_or("none".into(), |v| format!("{v:.12} m/s"))
}

fn report(
    file: &Path,
    v_w: Option<f64>,
    v_c: Option<f64>,
    doubles: &[(f64, f64)],
    stable: &[(f64, f64)],
    v_max: f64,
    sweep: &[SweepPoint],
) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "bicycle        {}", file.display());
    let _ = writeln!(out, "weave speed    v_w = {}", speed(v_w));
    let _ = writeln!(out, "capsize speed  v_c = {}", speed(v_c));
    for (v, s) in doubles {
        let _ = writeln!(out, "double root    v_d = {v:.12} m/s (s = {s:.12} 1/s)");
    }
    if stable.is_empty() {
        let _ = writeln!(out, "self-stable    nowhere in [0, {v_max}] m/s");
    }
    for (a, b) in stable {
        let _ = writeln!(out, "self-stable    {a:.12} < v < {b:.12} m/s");
    }
    let _ = writeln!(out, "\n  v [m/s]  eigenvalues [1/s] (mode)");
    for s in sweep {
        let _ = write!(out, "{:9.3}", s.speed);
        for (z, m) in s.eigenvalues.iter().zip(s.modes) {
            let _ = write!(
                out,
                "  {:>22} {:<9}",
                format!("{:.6}{:+.6}i", z.re, z.im),
                m.name()
            );
        }
        out.push('\n');
    }
    out
}

fn write_plot(path: &Path, svg: &str) -> Result<(), String> {
    let write = |bytes: &[u8]| {
        std::fs::write(path, bytes).map_err(|e| format!("{}: cannot write: {e}", path.display()))
    };
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"))
    {
        let mut options = resvg::usvg::Options::default();
        options.fontdb_mut().load_system_fonts();
        let tree = resvg::usvg::Tree::from_str(svg, &options).map_err(|e| format!("plot: {e}"))?;
        let size = tree.size().to_int_size();
        let scale = 2.0;
        let mut pixmap = resvg::tiny_skia::Pixmap::new(
            (size.width() as f32 * scale) as u32,
            (size.height() as f32 * scale) as u32,
        )
        .ok_or("plot: empty image")?;
        pixmap.fill(resvg::tiny_skia::Color::WHITE);
        resvg::render(
            &tree,
            resvg::tiny_skia::Transform::from_scale(scale, scale),
            &mut pixmap.as_mut(),
        );
        write(&pixmap.encode_png().map_err(|e| format!("plot: {e}"))?)
    } else {
        write(svg.as_bytes())
    }
}

fn colour(m: Mode) -> &'static str {
    match m {
        Mode::Weave => "#1f5fbf",
        Mode::Capsize => "#c0392b",
        Mode::Castering => "#2e8b3e",
        Mode::Oscillatory => "#8e44ad",
    }
}

/// Figure 3: real parts solid, imaginary parts dashed, against speed.
fn plot(sweep: &[SweepPoint], v_w: Option<f64>, v_c: Option<f64>, stable: &[(f64, f64)]) -> String {
    let (width, height) = (760.0, 500.0);
    let (left, right, top, bottom) = (70.0, 20.0, 40.0, 60.0);
    let (v0, v1) = (
        sweep[0].speed,
        sweep[sweep.len() - 1].speed.max(sweep[0].speed + 1e-9),
    );
    let (y0, y1) = (-10.0, 10.0);
    let x = |v: f64| left + (v - v0) / (v1 - v0) * (width - left - right);
    let y = |s: f64| top + (y1 - s) / (y1 - y0) * (height - top - bottom);
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" font-family="DejaVu Sans, Helvetica, Arial, sans-serif" font-size="13">"#
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<defs><clipPath id="area"><rect x="{left}" y="{top}" width="{}" height="{}"/></clipPath></defs>"#,
        width - left - right,
        height - top - bottom
    );
    for &(a, b) in stable {
        let _ = writeln!(
            svg,
            r##"<rect x="{:.2}" y="{top}" width="{:.2}" height="{}" fill="#e3efe3"/>"##,
            x(a),
            x(b) - x(a),
            height - top - bottom
        );
    }
    // Axes, ticks, zero line.
    let _ = writeln!(
        svg,
        r##"<line x1="{left}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#888" stroke-width="0.8"/>"##,
        y(0.0),
        width - right,
        y(0.0)
    );
    let step = nice_step(v1 - v0);
    let mut t = (v0 / step).ceil() * step;
    while t <= v1 + 1e-9 {
        let _ = writeln!(
            svg,
            r##"<line x1="{0:.2}" y1="{1}" x2="{0:.2}" y2="{2}" stroke="#000"/><text x="{0:.2}" y="{3}" text-anchor="middle">{4}</text>"##,
            x(t),
            height - bottom,
            height - bottom + 5.0,
            height - bottom + 20.0,
            trim(t)
        );
        t += step;
    }
    for s in [-10.0, -5.0, 0.0, 5.0, 10.0] {
        let _ = writeln!(
            svg,
            r##"<line x1="{0}" y1="{1:.2}" x2="{2}" y2="{1:.2}" stroke="#000"/><text x="{3}" y="{4:.2}" text-anchor="end">{5}</text>"##,
            left - 5.0,
            y(s),
            left,
            left - 8.0,
            y(s) + 4.0,
            trim(s)
        );
    }
    let _ = writeln!(
        svg,
        r##"<rect x="{left}" y="{top}" width="{}" height="{}" fill="none" stroke="#000"/>"##,
        width - left - right,
        height - top - bottom
    );
    let _ = writeln!(
        svg,
        r#"<text x="{:.2}" y="{}" text-anchor="middle">forward speed v [m/s]</text>"#,
        left + 0.5 * (width - left - right),
        height - 18.0
    );
    let _ = writeln!(
        svg,
        r#"<text transform="translate(20 {:.2}) rotate(-90)" text-anchor="middle">eigenvalue λ [1/s]: Re λ solid, Im λ dashed</text>"#,
        top + 0.5 * (height - top - bottom)
    );
    // Root loci, one polyline per branch and mode run.
    let _ = writeln!(
        svg,
        r#"<g clip-path="url(#area)" fill="none" stroke-width="2">"#
    );
    for branch in 0..4 {
        for imaginary in [false, true] {
            let mut run: Vec<(f64, f64)> = Vec::new();
            let mut mode = None;
            let flush = |run: &mut Vec<(f64, f64)>, mode: Option<Mode>, svg: &mut String| {
                if run.len() > 1 {
                    let points: Vec<String> =
                        run.iter().map(|(a, b)| format!("{a:.2},{b:.2}")).collect();
                    let dash = if imaginary {
                        r#" stroke-dasharray="6 4""#
                    } else {
                        ""
                    };
                    let _ = writeln!(
                        svg,
                        r#"<polyline points="{}" stroke="{}"{dash}/>"#,
                        points.join(" "),
                        colour(mode.unwrap_or(Mode::Weave))
                    );
                }
                run.clear();
            };
            for point in sweep {
                let i = point
                    .branches
                    .iter()
                    .position(|&b| b == branch)
                    .expect("branch");
                let (z, m) = (point.eigenvalues[i], point.modes[i]);
                let show = if imaginary { z.im > 0.0 } else { true };
                if !show {
                    flush(&mut run, mode, &mut svg);
                } else if mode.is_some_and(|old| old != m) {
                    // Where two roots merge, the new run starts where the old one ended.
                    let joint = run.last().copied();
                    flush(&mut run, mode, &mut svg);
                    run.extend(joint);
                }
                if show {
                    run.push((x(point.speed), y(if imaginary { z.im } else { z.re })));
                    mode = Some(m);
                }
            }
            flush(&mut run, mode, &mut svg);
        }
    }
    let _ = writeln!(svg, "</g>");
    for (v, name) in [(v_w, "v_w"), (v_c, "v_c")] {
        if let Some(v) = v.filter(|v| *v >= v0 && *v <= v1) {
            let _ = writeln!(
                svg,
                r##"<line x1="{0:.2}" y1="{1}" x2="{0:.2}" y2="{2}" stroke="#444" stroke-dasharray="2 3"/><text x="{0:.2}" y="{3}" text-anchor="middle">{name} = {v:.3}</text>"##,
                x(v),
                top,
                height - bottom,
                top - 8.0
            );
        }
    }
    // Legend.
    let (lx, ly) = (left + 12.0, top + 18.0);
    let _ = writeln!(
        svg,
        r##"<rect x="{}" y="{}" width="150" height="96" fill="white" stroke="#999"/>"##,
        lx - 6.0,
        ly - 14.0
    );
    for (i, m) in [Mode::Weave, Mode::Capsize, Mode::Castering]
        .into_iter()
        .enumerate()
    {
        let yy = ly + 20.0 * i as f64;
        let _ = writeln!(
            svg,
            r#"<line x1="{lx}" y1="{0}" x2="{1}" y2="{0}" stroke="{2}" stroke-width="2"/><text x="{3}" y="{4}">{5}</text>"#,
            yy - 4.0,
            lx + 28.0,
            colour(m),
            lx + 36.0,
            yy,
            m.name()
        );
    }
    let yy = ly + 60.0;
    let _ = writeln!(
        svg,
        r##"<rect x="{lx}" y="{}" width="28" height="10" fill="#e3efe3"/><text x="{}" y="{yy}">self-stable</text>"##,
        yy - 9.0,
        lx + 36.0
    );
    svg.push_str("</svg>\n");
    svg
}

fn nice_step(span: f64) -> f64 {
    let raw = span / 10.0;
    let base = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|k| k * base)
        .find(|&s| s >= raw)
        .unwrap_or(base * 10.0)
}

fn trim(x: f64) -> String {
    let s = format!("{x:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}
