//! The physical validity rules every parameter set must obey.

use super::{ErrorKind, ParameterError, ParameterWarning, Validation};
use crate::Parameters;
use crate::tolerances::{MEASUREMENT_NOISE_RELATIVE, VALIDATION_RELATIVE};

/// The physical rules of [`Bicycle::validate`], naming parameter `i` as
/// `name(i)` says (a field name, or a file's spelling and line). Values
/// that are not finite are an error whatever `validation` says; of the
/// other rules, the first broken one is the error under
/// [`Validation::Strict`] (rules broken within measurement noise are
/// warnings), and every broken one a warning under
/// [`Validation::WarnOnly`].
pub(crate) fn check(
    p: &Parameters,
    name: impl Fn(usize) -> (&'static str, Option<usize>),
    validation: Validation,
) -> Result<Vec<ParameterWarning>, ParameterError> {
    let fail = |field: &str, kind: ErrorKind, rule: String| {
        let index = Parameters::FIELDS.iter().position(|&f| f == field);
        let (parameter, line) = name(index.expect("a field of Parameters"));
        ParameterError {
            kind,
            file: None,
            line,
            parameter: Some(parameter.to_string()),
            rule,
            cause: None,
        }
    };
    finite(p).map_err(|(field, rule)| fail(field, ErrorKind::NotFinite, rule))?;
    let mut findings = Vec::new();
    for rule in [
        positive,
        steer_axis,
        above_ground,
        frame_inertias,
        wheel_inertias,
        mass_matrix,
    ] {
        rule(p, &mut findings);
    }
    let mut warnings = Vec::new();
    for f in findings {
        let e = fail(f.field, ErrorKind::Physical, f.rule);
        if f.within_noise || validation == Validation::WarnOnly {
            warnings.push(e.into());
        } else {
            return Err(e);
        }
    }
    Ok(warnings)
}

/// A broken rule: the field it names, what is wrong, and whether it is
/// broken by no more than measurement noise (a warning, not an error).
struct Finding {
    field: &'static str,
    rule: String,
    within_noise: bool,
}

impl Finding {
    fn broken(field: &'static str, rule: String) -> Self {
        Finding {
            field,
            rule,
            within_noise: false,
        }
    }
}

/// Checks `value ≤ limit` (both non-negative sums of measured moments):
/// within rounding it holds, within [`MEASUREMENT_NOISE_RELATIVE`] of
/// `limit` it is a warning that states the margin, beyond that an error.
/// `what` says which inequality, as `value > limit` would read.
fn at_most(value: f64, limit: f64, field: &'static str, what: &str) -> Option<Finding> {
    if value <= limit + VALIDATION_RELATIVE * (value.abs() + limit.abs()) {
        return None;
    }
    let excess = (value - limit) / limit.abs();
    let within_noise = excess <= MEASUREMENT_NOISE_RELATIVE;
    let verdict = if within_noise {
        format!(
            "; accepted as measurement noise (at most {} %)",
            MEASUREMENT_NOISE_RELATIVE * 100.0
        )
    } else {
        String::new()
    };
    Some(Finding {
        field,
        rule: format!(
            "{what} by {:.2} %: {value} > {limit}{verdict}",
            100.0 * excess
        ),
        within_noise,
    })
}

fn finite(p: &Parameters) -> Result<(), (&'static str, String)> {
    match Parameters::FIELDS
        .iter()
        .zip(p.to_array())
        .find(|(_, v)| !v.is_finite())
    {
        Some((field, v)) => Err((field, format!("{v} is not finite"))),
        None => Ok(()),
    }
}

/// Wheelbase, gravity and wheel radii positive (a radius may be 0 for a
/// skate: no mass, I_yy = 0); masses not negative (a
/// massless fork has mass 0), with some mass in all.
fn positive(p: &Parameters, out: &mut Vec<Finding>) {
    for (field, what, v) in [
        ("w", "the wheelbase", p.w),
        ("g", "gravity (g > 0 points down, along z)", p.g),
    ] {
        if v <= 0.0 {
            out.push(Finding::broken(
                field,
                format!("{what} must be positive, not {v}"),
            ));
        }
    }
    for (field, what, v, skate) in [
        (
            "r_r",
            "the rear wheel radius",
            p.r_r,
            is_skate(p.r_r, p.m_r, p.i_ryy),
        ),
        (
            "r_f",
            "the front wheel radius",
            p.r_f,
            is_skate(p.r_f, p.m_f, p.i_fyy),
        ),
    ] {
        if v <= 0.0 && !skate {
            out.push(Finding::broken(
                field,
                format!(
                    "{what} must be positive, not {v}: the equations divide by it \
                     (S = I_yy / r, the wheel's gyrostatic coefficient); only a skate \
                     (as in the two-mass-skate bicycle), a wheel with no mass and I_yy = 0, \
                     may have radius 0"
                ),
            ));
        }
    }
    for (field, what, v) in [
        ("m_r", "the rear wheel mass", p.m_r),
        ("m_b", "the rear frame mass", p.m_b),
        ("m_h", "the front frame mass", p.m_h),
        ("m_f", "the front wheel mass", p.m_f),
    ] {
        if v < 0.0 {
            out.push(Finding::broken(
                field,
                format!("{what} must not be negative, not {v}"),
            ));
        }
    }
    if p.m_r + p.m_b + p.m_h + p.m_f <= 0.0 {
        out.push(Finding::broken(
            "m_b",
            "the bicycle has no mass: m_R + m_B + m_H + m_F must be positive".into(),
        ));
    }
}

/// A wheel of radius 0 with no mass and no spin inertia: the two-mass
/// skate's knife edge. Its equations are the limit r → 0, which exists
/// because nothing else of the wheel depends on r (see
/// [`crate::Bicycle::evaluated`]).
pub(crate) fn is_skate(r: f64, m: f64, i_yy: f64) -> bool {
    r == 0.0 && m == 0.0 && i_yy == 0.0
}

fn steer_axis(p: &Parameters, out: &mut Vec<Finding>) {
    let half_pi = std::f64::consts::FRAC_PI_2;
    if !(p.lambda > -half_pi && p.lambda < half_pi) {
        let rule = format!(
            "the steer axis tilt must lie in (−π/2, π/2), not {}",
            p.lambda
        );
        out.push(Finding::broken("lambda", rule));
    }
}

fn above_ground(p: &Parameters, out: &mut Vec<Finding>) {
    for (field, z, what) in [("z_b", p.z_b, "rear frame"), ("z_h", p.z_h, "front frame")] {
        if z >= 0.0 {
            let rule = format!(
                "the {what} centre of mass must be above the ground (z < 0, z down), not {z}"
            );
            out.push(Finding::broken(field, rule));
        }
    }
}

/// The frames' inertia tensors (in the x–z plane of symmetry): positive
/// semidefinite (a point mass has none), and principal moments that obey
/// the triangle inequality, within measurement noise.
fn frame_inertias(p: &Parameters, out: &mut Vec<Finding>) {
    let frames = [
        (
            ["i_bxx", "i_byy", "i_bzz", "i_bxz"],
            "rear frame",
            [p.i_bxx, p.i_byy, p.i_bzz, p.i_bxz],
        ),
        (
            ["i_hxx", "i_hyy", "i_hzz", "i_hxz"],
            "front frame",
            [p.i_hxx, p.i_hyy, p.i_hzz, p.i_hxz],
        ),
    ];
    for ([fxx, fyy, fzz, fxz], what, [xx, yy, zz, xz]) in frames {
        let negative = [(fxx, "xx", xx), (fyy, "yy", yy), (fzz, "zz", zz)]
            .into_iter()
            .find(|&(_, _, v)| v < 0.0);
        if let Some((field, axes, v)) = negative {
            let rule = format!(
                "the {what} inertia tensor is not positive semidefinite: I_{axes} = {v} < 0"
            );
            out.push(Finding::broken(field, rule));
            continue;
        }
        let det = xx * zz - xz * xz;
        if det < -VALIDATION_RELATIVE * (xx * zz + xz * xz) {
            let rule = format!(
                "the {what} inertia tensor is not positive semidefinite: I_xx I_zz − I_xz² = {det:.4e} < 0"
            );
            out.push(Finding::broken(fxz, rule));
            continue;
        }
        let mean = 0.5 * (xx + zz);
        let radius = (0.25 * (xx - zz) * (xx - zz) + xz * xz).sqrt();
        let (a, b) = (mean + radius, mean - radius);
        let broken =
            format!("the {what} principal moments ({a}, {yy}, {b}) break the triangle inequality");
        for (m, others, field) in [(a, b + yy, fxz), (b, a + yy, fxz), (yy, a + b, fyy)] {
            out.extend(at_most(m, others, field, &broken));
        }
    }
}

/// The wheels: inertias not negative and I_yy ≤ 2 I_xx (a wheel symmetric
/// about its axle has I_zz = I_xx, and a flat disc equality), within
/// measurement noise.
fn wheel_inertias(p: &Parameters, out: &mut Vec<Finding>) {
    for (xx_field, yy_field, what, xx, yy) in [
        ("i_rxx", "i_ryy", "rear wheel", p.i_rxx, p.i_ryy),
        ("i_fxx", "i_fyy", "front wheel", p.i_fxx, p.i_fyy),
    ] {
        for (field, axes, v) in [(xx_field, "xx", xx), (yy_field, "yy", yy)] {
            if v < 0.0 {
                let rule = format!("the {what} inertia I_{axes} must not be negative, not {v}");
                out.push(Finding::broken(field, rule));
            }
        }
        let broken = format!("the {what} breaks I_yy ≤ 2 I_xx (2 × {xx})");
        out.extend(at_most(yy, 2.0 * xx, yy_field, &broken));
    }
}

/// The mass matrix M must be positive definite, or the equations of
/// motion have no solution for the accelerations (a bicycle with no mass
/// or inertia that resists lean or steer).
fn mass_matrix(p: &Parameters, out: &mut Vec<Finding>) {
    let m = crate::bicycle::evaluated(p).canonical().m;
    let (lean, det) = (m[(0, 0)], m.determinant());
    let scale = m[(0, 0)].abs() * m[(1, 1)].abs();
    if !(lean > 0.0 && det > VALIDATION_RELATIVE * scale) {
        let rule = format!(
            "the mass matrix M is not positive definite (M_φφ = {lean:.4e}, det M = {det:.4e}): \
             nothing resists lean or steer"
        );
        out.push(Finding::broken("m_h", rule));
    }
}
