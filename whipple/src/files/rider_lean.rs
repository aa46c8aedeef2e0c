//! BicycleParameters' leaning-rider parameter sets (`MooreRiderLean2012`,
//! Moore's 2012 parameterization of the bicycle, a rigid lower body in the
//! rear frame C, and the upper body G on a lean hinge): read, checked, and
//! put in the terms of the derived closed forms ([`RiderLean`]).
//!
//! Moore's definitions (dissertation, "Equations of motion" and "Leaning
//! rider extension"): the rear frame's axes c are the benchmark's turned
//! by the steer axis tilt λ about y, ĉ1 = (cos λ, 0, −sin λ), ĉ3 = (sin λ,
//! 0, cos λ), with λ solving (d1 + d3) sin λ − d2 cos λ = rF − rR (both
//! wheels on the ground); the front wheel's centre is d1 ĉ1 + d2 ĉ3 + d3 ĉ1
//! from the rear wheel's; the frames' mass centres l1 ĉ1 + l2 ĉ3 from the
//! rear wheel's and l3 ĉ1 + l4 ĉ3 from the front wheel's; their inertias
//! are given in c axes; the hinge is d4 below the rear wheel's centre,
//! parallel to x, and G's mass centre l5 forward and l6 down from it, its
//! inertia in the reference axes.

use std::path::Path;

use super::{Entry, ErrorKind, Errors, ParameterError, Validation, entries_of};
use crate::{Parameters, RiderLean};

/// BicycleParameters' names of the leaning-rider parameters, in the order
/// of its `MooreRiderLean2012ParameterSet` (and `v`, optional).
pub const NAMES: [&str; 36] = [
    "c9", "d1", "d2", "d3", "d4", "g", "ic11", "ic22", "ic31", "ic33", "id11", "id22", "ie11",
    "ie22", "ie31", "ie33", "if11", "if22", "ig11", "ig22", "ig31", "ig33", "k9", "l1", "l2", "l3",
    "l4", "l5", "l6", "mc", "md", "me", "mf", "mg", "rf", "rr",
];

/// A leaning-rider bicycle read from a file: the model, the values as the
/// file gave them (in the order of [`NAMES`]), its speed, name and source.
#[derive(Debug, Clone, PartialEq)]
pub struct RiderLeanFile {
    pub model: RiderLean,
    pub values: [f64; 36],
    pub speed: Option<f64>,
    pub name: Option<String>,
    pub source: Option<std::path::PathBuf>,
    /// Rules broken within measurement noise, or every one under
    /// [`Validation::WarnOnly`].
    pub warnings: Vec<super::ParameterWarning>,
}

/// Whether `entries` are a leaning-rider set: a name only it has.
pub(super) fn is_rider_lean(entries: &[Entry]) -> bool {
    entries.iter().any(|e| {
        NAMES.contains(&e.name.as_str())
            && !Parameters::BICYCLE_PARAMETERS_NAMES.contains(&e.name.as_str())
    })
}

/// Whether the file at `path` holds a leaning-rider set (it reads it; an
/// unreadable file is not one).
pub fn is_rider_lean_file(path: &Path) -> bool {
    entries_of(path, &Errors::strict(Some(path))).is_ok_and(|e| is_rider_lean(&e))
}

/// A leaning-rider set given as (name, value, uncertainty) in
/// BicycleParameters' names (`c9`, `d1`, …, `rr`, optionally `v`; a
/// `MooreRiderLean2012ParameterSet`'s `parameters`), read and checked as a
/// file's lines would be. Errors name the parameter, not a line.
pub fn rider_lean_from_values(
    values: &[(&str, f64, Option<f64>)],
    validation: Validation,
) -> Result<RiderLeanFile, ParameterError> {
    let err = Errors {
        file: None,
        validation,
    };
    assemble(super::entries_of_values(values)?, &err)
}

/// Reads a leaning-rider parameter file (text or YAML, flat or nested
/// under `values:` with `parameterization: MooreRiderLean2012`).
pub fn read_rider_lean(
    path: &Path,
    validation: Validation,
) -> Result<RiderLeanFile, ParameterError> {
    let err = Errors {
        file: Some(path),
        validation,
    };
    let mut file = assemble(entries_of(path, &err)?, &err)?;
    file.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    file.source = Some(path.to_path_buf());
    Ok(file)
}

pub(super) fn assemble(entries: Vec<Entry>, err: &Errors) -> Result<RiderLeanFile, ParameterError> {
    let mut found: [Option<Entry>; 36] = std::array::from_fn(|_| None);
    let mut speed: Option<Entry> = None;
    for e in entries {
        let slot = if e.name == "v" {
            &mut speed
        } else if let Some(i) = NAMES.iter().position(|&n| n == e.name) {
            &mut found[i]
        } else {
            let rule = format!(
                "not a parameter of BicycleParameters' leaning-rider set (MooreRiderLean2012); \
                 expected one of {} (or v)",
                NAMES.join(" ")
            );
            return Err(err.at(ErrorKind::Unknown, e.line, Some(&e.name), &rule));
        };
        if let Some(first) = slot {
            let rule = format!("given twice (first on line {})", first.line);
            return Err(err.at(ErrorKind::Duplicate, e.line, Some(&e.name), &rule));
        }
        *slot = Some(e);
    }
    let given = found.iter().flatten().count();
    let mut values = [0.0; 36];
    let mut lines = [0usize; 36];
    for (i, slot) in found.iter().enumerate() {
        let Some(e) = slot else {
            return Err(ParameterError {
                kind: ErrorKind::Missing,
                file: err.file.map(Path::to_path_buf),
                line: None,
                parameter: Some(NAMES[i].to_string()),
                rule: format!(
                    "missing (the file gives {given} of the 36 leaning-rider parameters)"
                ),
                cause: None,
            });
        };
        if e.uncertainty.is_some() {
            let rule = "uncertainties are not propagated for the leaning-rider model yet: give the value alone";
            return Err(err.at(ErrorKind::Unsupported, e.line, Some(&e.name), rule));
        }
        if !e.value.is_finite() {
            let rule = format!("{} is not a finite number", e.value);
            return Err(err.at(ErrorKind::NotFinite, e.line, Some(&e.name), &rule));
        }
        (values[i], lines[i]) = (e.value, e.line);
    }
    let value = |name: &str| values[NAMES.iter().position(|&n| n == name).expect("a name")];
    let line = |name: &str| lines[NAMES.iter().position(|&n| n == name).expect("a name")];
    let physical =
        |name: &str, rule: String| err.at(ErrorKind::Physical, line(name), Some(name), &rule);
    for name in ["rr", "rf", "g"] {
        if value(name) <= 0.0 {
            return Err(physical(
                name,
                format!("must be positive, not {}", value(name)),
            ));
        }
    }
    for name in ["mc", "md", "me", "mf", "mg"] {
        if value(name) < 0.0 {
            return Err(physical(
                name,
                format!("a mass must not be negative, not {}", value(name)),
            ));
        }
    }
    for name in ["k9", "c9"] {
        if value(name) < 0.0 {
            let rule = format!(
                "a passive joint's stiffness or damping must not be negative, not {}",
                value(name)
            );
            return Err(physical(name, rule));
        }
    }
    let model = to_model(&values).map_err(|rule| physical("d2", rule))?;
    let mut warnings = Vec::new();
    for (what, body) in [("the upper body G", upper_body_rule(&model))] {
        if let Some(rule) = body {
            let e = physical("ig22", format!("{what}: {rule}"));
            if err.validation == Validation::WarnOnly {
                warnings.push(e.into());
            } else {
                return Err(e);
            }
        }
    }
    // The bicycle without the upper body obeys the benchmark's rules.
    warnings.extend(err.converted(
        &model.bicycle,
        " (in the benchmark parameters of the bicycle without the rider's upper body, from the leaning-rider set)",
        " (in the benchmark parameters of the bicycle without the rider's upper body)",
    )?);
    Ok(RiderLeanFile {
        model,
        values,
        speed: speed.map(|e| e.value),
        name: None,
        source: None,
        warnings,
    })
}

/// The upper body's inertia must be a rigid body's: its principal moments
/// not negative and within the triangle inequality.
fn upper_body_rule(m: &RiderLean) -> Option<String> {
    let (xx, yy, zz, xz) = (m.i_gxx, m.i_gyy, m.i_gzz, m.i_gxz);
    let mean = 0.5 * (xx + zz);
    let radius = (0.25 * (xx - zz) * (xx - zz) + xz * xz).sqrt();
    let (a, b) = (mean + radius, mean - radius);
    let tolerance = 1e-12 * (a.abs() + yy.abs());
    if b < -tolerance || yy < -tolerance {
        return Some(format!(
            "its principal moments ({a}, {yy}, {b}) must not be negative"
        ));
    }
    for (x, rest) in [(a, yy + b), (yy, a + b), (b, a + yy)] {
        if x > rest + tolerance {
            return Some(format!(
                "its principal moments ({a}, {yy}, {b}) break the triangle inequality: {x} > {rest}"
            ));
        }
    }
    None
}

/// The leaning-rider model of Moore's parameters (in the order of
/// [`NAMES`]), or why there is none (the wheels cannot both touch the
/// ground).
pub fn to_model(values: &[f64; 36]) -> Result<RiderLean, String> {
    let p = |name: &str| values[NAMES.iter().position(|&n| n == name).expect("a name")];
    let (d1, d2, d3, rr, rf) = (p("d1"), p("d2"), p("d3"), p("rr"), p("rf"));
    let (a, b, k) = (d1 + d3, d2, rf - rr);
    let reach = a.hypot(b);
    if !values.iter().all(|x| x.is_finite()) {
        return Err("every parameter must be a finite number".into());
    }
    if k.abs() >= reach {
        return Err(format!(
            "no steer axis tilt puts both wheels on the ground: |rF − rR| = {} is not below \
             √((d1 + d3)² + d2²) = {reach}",
            k.abs()
        ));
    }
    let lambda = b.atan2(a) + (k / reach).asin();
    if lambda.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(format!(
            "the steer axis tilt λ = {lambda} is not in (−π/2, π/2)"
        ));
    }
    let (s, c) = lambda.sin_cos();
    let w = a * c + b * s;
    // A tensor in c axes, in the benchmark's: R I Rᵀ, R's columns ĉ1, ĉ2, ĉ3.
    let turned = |xx: f64, yy: f64, zz: f64, xz: f64| {
        let r = nalgebra::Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c);
        r * nalgebra::Matrix3::new(xx, 0.0, xz, 0.0, yy, 0.0, xz, 0.0, zz) * r.transpose()
    };
    let ib = turned(p("ic11"), p("ic22"), p("ic33"), p("ic31"));
    let ih = turned(p("ie11"), p("ie22"), p("ie33"), p("ie31"));
    let (l1, l2, l3, l4) = (p("l1"), p("l2"), p("l3"), p("l4"));
    let z_j = -rr + p("d4");
    Ok(RiderLean {
        bicycle: Parameters {
            w,
            c: d1 * c + s * (rr + d1 * s) / c - w,
            lambda,
            g: p("g"),
            r_r: rr,
            m_r: p("md"),
            i_rxx: p("id11"),
            i_ryy: p("id22"),
            x_b: l1 * c + l2 * s,
            z_b: -rr - l1 * s + l2 * c,
            m_b: p("mc"),
            i_bxx: ib[(0, 0)],
            i_byy: ib[(1, 1)],
            i_bzz: ib[(2, 2)],
            i_bxz: ib[(0, 2)],
            x_h: w + l3 * c + l4 * s,
            z_h: -rf - l3 * s + l4 * c,
            m_h: p("me"),
            i_hxx: ih[(0, 0)],
            i_hyy: ih[(1, 1)],
            i_hzz: ih[(2, 2)],
            i_hxz: ih[(0, 2)],
            r_f: rf,
            m_f: p("mf"),
            i_fxx: p("if11"),
            i_fyy: p("if22"),
        },
        m_g: p("mg"),
        x_g: p("l5"),
        z_g: z_j + p("l6"),
        i_gxx: p("ig11"),
        i_gyy: p("ig22"),
        i_gzz: p("ig33"),
        i_gxz: p("ig31"),
        x_j: 0.0,
        z_j,
        k_r: p("k9"),
        c_r: p("c9"),
    })
}
