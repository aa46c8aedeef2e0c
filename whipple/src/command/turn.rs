//! `whipple turn`: steady turns of the nonlinear bicycle — the steer torque
//! that holds a lean at a speed, the hands-free turns at a lean or a
//! speed, their stability — as a report, JSON, a handling diagram or the
//! hands-free turns over speed.

use std::io::Write;
use std::path::PathBuf;

use crate::proof::HandsFreeProof;
use crate::turn::{HANDS_FREE_LEANS, HandsFreeAt, SteadyTurn};
use crate::{Bicycle, plot};

use super::Failure;
use super::args::{FILE_HELP, Plot, Shared, number};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[arg(help = FILE_HELP, value_name = "FILE")]
    file: PathBuf,
    /// The forward speed, m/s (> 0); repeat for several (each a curve of
    /// the handling diagram).
    #[arg(long = "speed", value_name = "V", value_parser = parse_speed)]
    speeds: Vec<f64>,
    /// The lean, rad, or degrees with a `deg` suffix (`20deg`); |lean| <
    /// π/2. With --speed: the turn there (and the handling diagram's
    /// sweep from 0 to it).
    #[arg(long, value_name = "PHI", value_parser = parse_lean, allow_hyphen_values = true)]
    lean: Option<f64>,
    /// The hands-free turns (no steer torque): at the lean of --lean (over
    /// speeds 0.5–15 m/s) or at the speed of --speed (over leans; each has
    /// a mirror image at the opposite lean and steer).
    #[arg(long)]
    hands_free: bool,
    /// With --hands-free: prove, by interval arithmetic on the derived
    /// equations, that the turns listed are all those with |pitch| ≤ 0.5
    /// rad (seconds); exit 1 when the proof is incomplete or disagrees.
    #[arg(long)]
    prove: bool,
    /// The handling diagram's leans per speed.
    #[arg(long, value_name = "N", default_value_t = 40, value_parser = parse_points)]
    points: usize,
    #[command(flatten)]
    plot: Plot,
    #[command(flatten)]
    shared: Shared,
}

fn parse_speed(text: &str) -> Result<f64, String> {
    number(text, |v| v > 0.0, "expected a speed > 0 in m/s")
}

fn parse_points(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=10_000).contains(&n) => Ok(n),
        _ => Err("expected a whole number of leans from 1 to 10000".into()),
    }
}

/// A lean in rad, or in degrees with a `deg` or `°` suffix.
fn parse_lean(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let (t, scale) = match t.strip_suffix("deg").or_else(|| t.strip_suffix('°')) {
        Some(t) => (t, std::f64::consts::PI / 180.0),
        None => (t, 1.0),
    };
    let lean = number(
        t,
        |_| true,
        "expected a lean in rad, or in degrees as `20deg`",
    )? * scale;
    if lean.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(format!(
            "the lean must be within (−π/2, π/2) rad (±90°), not {text}"
        ));
    }
    Ok(lean)
}

impl Args {
    /// The options that are wrong only together.
    pub fn check(&self) -> Result<(), String> {
        if self.prove && !self.hands_free {
            return Err("--prove proves the hands-free turns: it needs --hands-free".into());
        }
        match (self.hands_free, self.speeds.len(), self.lean) {
            (true, 0, Some(0.0)) => Err("a hands-free turn leans: --lean must not be 0".into()),
            (true, 0, Some(_)) | (true, 1, None) => Ok(()),
            (true, _, _) => Err(
                "--hands-free takes either --lean PHI (the turns at that lean) or one --speed V (the turns at that speed)"
                    .into(),
            ),
            (false, n, Some(_)) if n >= 1 => Ok(()),
            (false, _, _) => Err("a steady turn needs --speed V and --lean PHI".into()),
        }
    }
}

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    let bicycle = super::load(&args.file, &args.shared)?;
    let name = bicycle
        .name
        .clone()
        .unwrap_or_else(|| args.file.display().to_string());
    if args.hands_free {
        return hands_free(args, &bicycle, &name, out);
    }
    let lean = args.lean.expect("checked");
    let turns: Vec<SteadyTurn> = args
        .speeds
        .iter()
        .map(|&v| bicycle.steady_turn(v, lean))
        .collect::<Result<_, _>>()
        .map_err(|e| Failure::Input(e.to_string()))?;
    if let Some(path) = &args.plot.plot {
        let curves = bicycle
            .handling(&args.speeds, lean, args.points)
            .map_err(|e| Failure::Input(e.to_string()))?;
        let figure = plot::Handling {
            title: format!("{name}: steady turns, leans 0 to {:.1}°", lean.to_degrees()),
            curves: curves.into_iter().map(|c| (c.speed, c.turns)).collect(),
        };
        super::draw(&figure, path)?;
    }
    if args.shared.json {
        return if turns.len() == 1 {
            super::print_json(out, &turns[0])
        } else {
            super::print_json(out, &turns)
        };
    }
    writeln!(out, "bicycle        {name}")?;
    for turn in &turns {
        writeln!(out)?;
        write_turn(out, turn)?;
    }
    if let Some(path) = &args.plot.plot {
        writeln!(out, "\nplot written to {}", path.display())?;
    }
    Ok(())
}

fn hands_free(
    args: &Args,
    bicycle: &Bicycle,
    name: &str,
    out: &mut impl Write,
) -> Result<(), Failure> {
    let (turns, at, search) = match (args.lean, args.speeds.first()) {
        (Some(lean), _) => (
            bicycle.hands_free_turns_at_lean(lean),
            HandsFreeAt::Lean(lean),
            format!(
                "lean {lean} rad ({:.3}°), speeds 0.5–15 m/s",
                lean.to_degrees()
            ),
        ),
        (None, Some(&v)) => (
            bicycle.hands_free_turns_at_speed(v),
            HandsFreeAt::Speed(v),
            format!(
                "speed {v} m/s, leans {}–{} rad",
                HANDS_FREE_LEANS.0, HANDS_FREE_LEANS.1
            ),
        ),
        (None, None) => unreachable!("checked"),
    };
    let turns = turns.map_err(|e| Failure::Input(e.to_string()))?;
    let proof = if args.prove {
        let proof = bicycle
            .prove_hands_free_turns(at)
            .map_err(|e| Failure::Input(e.to_string()))?;
        let agrees = proof.accounts_for(&turns, at);
        Some((proof, agrees))
    } else {
        None
    };
    if let Some(path) = &args.plot.plot {
        // Over speed: the hands-free turns at leans from 1° to 85°.
        let mut all = Vec::new();
        for k in 1..=85 {
            let lean = (k as f64).to_radians();
            all.extend(
                bicycle
                    .hands_free_turns_at_lean(lean)
                    .map_err(|e| Failure::Input(e.to_string()))?,
            );
        }
        let capsize = bicycle.capsize_speed();
        let figure = plot::HandsFree {
            title: format!("{name}: hands-free steady turns, leans 1° to 85°, steer within ±1 rad"),
            turns: all,
            capsize,
        };
        super::draw(&figure, path)?;
    }
    if args.shared.json {
        match &proof {
            None => super::print_json(out, &turns)?,
            Some((proof, agrees)) => super::print_json(
                out,
                &ProvenTurns {
                    turns: &turns,
                    proof: ProofReport::of(proof, agrees),
                },
            )?,
        }
    } else {
        writeln!(out, "bicycle        {name}")?;
        writeln!(out, "hands-free     {search}: {} turn(s)", turns.len())?;
        for turn in &turns {
            writeln!(out)?;
            write_turn(out, turn)?;
        }
        if let Some((proof, agrees)) = &proof {
            writeln!(out)?;
            write_proof(out, at, &turns, proof, agrees)?;
        }
        if let Some(path) = &args.plot.plot {
            writeln!(out, "\nplot written to {}", path.display())?;
        }
    }
    if let Some((proof, agrees)) = &proof {
        if !proof.complete() {
            return Err(Failure::Input(format!(
                "the proof is incomplete: {} box(es) unresolved, {} at a singularity",
                proof.unresolved.len(),
                proof.singular.len()
            )));
        }
        if let Err(e) = agrees {
            return Err(Failure::Input(format!(
                "the proof and the search disagree: {e}"
            )));
        }
    }
    if turns.is_empty() {
        return Err(Failure::Input(format!(
            "no hands-free steady turn at {search} with |steer| ≤ 1 rad"
        )));
    }
    Ok(())
}

/// `--hands-free --prove --json`: the turns and what the proof found.
#[derive(serde::Serialize)]
struct ProvenTurns<'a> {
    turns: &'a [SteadyTurn],
    proof: ProofReport<'a>,
}

#[derive(serde::Serialize)]
struct ProofReport<'a> {
    /// Every box excluded or resolved.
    complete: bool,
    /// The search's turns are the enclosures' (each alone in one); `null`
    /// when they are, else what does not match.
    disagreement: Option<&'a str>,
    #[serde(flatten)]
    proof: &'a HandsFreeProof,
}

impl<'a> ProofReport<'a> {
    fn of(proof: &'a HandsFreeProof, agrees: &'a Result<(), String>) -> Self {
        ProofReport {
            complete: proof.complete(),
            disagreement: agrees.as_ref().err().map(String::as_str),
            proof,
        }
    }
}

fn write_proof(
    out: &mut impl Write,
    at: HandsFreeAt,
    turns: &[SteadyTurn],
    proof: &HandsFreeProof,
    agrees: &Result<(), String>,
) -> Result<(), Failure> {
    let boxes = format!(
        "{} boxes, {} enclosure(s) of one turn each",
        proof.boxes,
        proof.enclosures.len()
    );
    match (proof.complete(), agrees) {
        (true, Ok(())) => writeln!(
            out,
            "proof          complete: these are all the hands-free turns with {} {:?}, steer {:?} rad, pitch {:?} rad and radius ≥ {:.4} m ({boxes})",
            match at {
                HandsFreeAt::Lean(_) => "speed (m/s)",
                HandsFreeAt::Speed(_) => "lean (rad)",
            },
            proof.domain.unknown,
            proof.domain.steer,
            proof.domain.pitch,
            proof.radius_bound
        )?,
        (true, Err(e)) => writeln!(
            out,
            "proof          complete, but the search disagrees: {e} ({boxes})"
        )?,
        (false, _) => {
            writeln!(
                out,
                "proof          INCOMPLETE: {} box(es) unresolved, {} at a singularity of the equations ({boxes}); the first:",
                proof.unresolved.len(),
                proof.singular.len()
            )?;
            for b in proof.unresolved.iter().chain(&proof.singular).take(5) {
                writeln!(
                    out,
                    "               unknown {:?}, steer {:?}, pitch {:?}",
                    b.unknown, b.steer, b.pitch
                )?;
            }
        }
    }
    let outside = turns.iter().filter(|t| !proof.covers(t, at)).count();
    if outside > 0 {
        writeln!(
            out,
            "               {outside} turn(s) listed lie outside it"
        )?;
    }
    Ok(())
}

/// `x` to `digits` decimals, without the sign of a value that rounds to 0.
fn fixed(x: f64, digits: usize) -> String {
    let text = format!("{x:.digits$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => text,
    }
}

/// One turn as the report prints it.
fn write_turn(out: &mut impl Write, t: &SteadyTurn) -> Result<(), Failure> {
    let f = fixed;
    writeln!(out, "speed          {} m/s", t.speed)?;
    writeln!(
        out,
        "lean           {} rad ({}°)",
        f(t.lean, 9),
        f(t.lean.to_degrees(), 4)
    )?;
    writeln!(
        out,
        "steer          {} rad ({}°)",
        f(t.steer, 9),
        f(t.steer.to_degrees(), 4)
    )?;
    writeln!(out, "pitch          {} rad", f(t.pitch, 9))?;
    writeln!(out, "steer torque   {} N m", f(t.steer_torque, 9))?;
    writeln!(out, "yaw rate       {} rad/s", f(t.yaw_rate, 9))?;
    writeln!(
        out,
        "radius         {} m (rear contact), {} m (front)",
        f(t.radius, 6),
        f(t.front_radius, 6)
    )?;
    writeln!(out, "lateral acc.   {} m/s²", f(t.lateral_acceleration, 6))?;
    let eigenvalues: Vec<String> = t
        .eigenvalues
        .iter()
        .map(|z| {
            let im = fixed(z.im, 6);
            let sign = if im.starts_with('-') { "" } else { "+" };
            format!("{}{sign}{im}i", fixed(z.re, 6))
        })
        .collect();
    writeln!(out, "eigenvalues    {} [1/s]", eigenvalues.join(", "))?;
    writeln!(
        out,
        "stable         {}",
        if t.stable { "yes" } else { "no" }
    )?;
    Ok(())
}
