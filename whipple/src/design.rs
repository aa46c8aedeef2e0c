//! Design for self-stability: the parameters, within bounds, that make the
//! self-stable speed range widest (or the weave speed lowest, or the range
//! centred on a target speed), by projected gradient ascent on the exact
//! gradients of [`crate::sensitivity`].
//!
//! Where a design is self-stable nowhere, the range has no width to
//! improve; the ascent then raises the stability margin instead, −α, α the
//! largest real part of the eigenvalues at the speed where it is smallest
//! (a first phase that ends where a stable range appears, continuously:
//! α = 0 at a stability boundary, where the width starts from 0).

use std::fmt;

use crate::sensitivity::{Coefficients, PARAMETERS};
use crate::stability::{Complex64, eigenvalues_of};
use crate::tolerances::{DESIGN_MAX_ITERATIONS, DESIGN_SPEEDS, DESIGN_STEP_RELATIVE};
use crate::{Bicycle, Parameters};

/// What the design maximizes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Objective {
    /// The total width of the self-stable speed ranges in [0, `v_max`].
    Width { v_max: f64 },
    /// Minus the weave speed: the lowest v_w.
    Weave,
    /// The distance from `target` to the nearer end of the self-stable
    /// range that holds it.
    Target(f64),
}

/// A parameter the design may change, by its index in
/// [`Parameters::FIELDS`], and its bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub index: usize,
    pub lo: f64,
    pub hi: f64,
}

/// Which bound a variable ended on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    Lower,
    Upper,
}

/// The result of [`optimize`].
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    pub optimum: Parameters,
    /// The objective before and after (m/s; while nowhere self-stable, the
    /// margin −α in 1/s, negative).
    pub before: f64,
    pub after: f64,
    /// The variables that ended on a bound.
    pub active: Vec<(usize, Bound)>,
    pub iterations: usize,
    /// Whether the ascent stopped because no step improved the objective
    /// (a local optimum), rather than at the iteration limit.
    pub converged: bool,
}

/// Why a design problem cannot be solved.
#[derive(Debug, Clone, PartialEq)]
pub enum DesignError {
    /// A bound that no valid bicycle may take, or LO ≥ HI, with why.
    Bounds(String),
    /// The objective is not defined at the start (no weave speed to lower).
    Objective(String),
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DesignError::Bounds(m) | DesignError::Objective(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for DesignError {}

/// The objective's value and gradient at `p`; `None` where it is not
/// defined or `p` is not a valid bicycle.
pub fn evaluate(p: &Parameters, objective: Objective) -> Option<(f64, [f64; PARAMETERS])> {
    let b = Bicycle::from(*p);
    b.validate().ok()?;
    // The coefficients and their gradients, once for every derivative below.
    let c = Coefficients::of(p);
    match objective {
        Objective::Weave => {
            let v_w = b.weave_speed()?;
            let g = c.hurwitz_root_gradient(v_w).ok()?;
            Some((-v_w, g.map(|x| -x)))
        }
        Objective::Width { v_max } => {
            let ranges = b.stable_speeds(v_max);
            if ranges.is_empty() {
                return margin(&c, &speed_grid(v_max));
            }
            let v_c = b.capsize_speed();
            let mut value = 0.0;
            let mut gradient = [0.0; PARAMETERS];
            for (lo, hi) in ranges {
                value += hi - lo;
                let (glo, ghi) = (
                    end_gradient(&c, v_c, lo, v_max)?,
                    end_gradient(&c, v_c, hi, v_max)?,
                );
                for j in 0..PARAMETERS {
                    gradient[j] += ghi[j] - glo[j];
                }
            }
            Some((value, gradient))
        }
        Objective::Target(v) => {
            let ranges = b.stable_speeds(f64::INFINITY);
            let v_c = b.capsize_speed();
            match ranges.iter().find(|(lo, hi)| *lo < v && v < *hi) {
                None => margin(&c, &[v]),
                Some(&(lo, hi)) => {
                    if v - lo <= hi - v {
                        let g = end_gradient(&c, v_c, lo, f64::INFINITY)?;
                        Some((v - lo, g.map(|x| -x)))
                    } else {
                        Some((hi - v, end_gradient(&c, v_c, hi, f64::INFINITY)?))
                    }
                }
            }
        }
    }
}

/// [`DESIGN_SPEEDS`] speeds spread over (0, v_max].
fn speed_grid(v_max: f64) -> Vec<f64> {
    let top = if v_max.is_finite() { v_max } else { 20.0 };
    (1..=DESIGN_SPEEDS)
        .map(|k| top * k as f64 / DESIGN_SPEEDS as f64)
        .collect()
}

/// The soft maximum of the real parts of `roots` and the weight of each
/// in it (see [`margin`]).
fn soft_maximum(roots: &[Complex64; 4]) -> (f64, [f64; 4]) {
    let size = roots.iter().fold(1.0f64, |m, z| m.max(z.norm()));
    let kappa = SOFT_MAX_SHARPNESS / size;
    let top = roots.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    let weights = roots.map(|z| (kappa * (z.re - top)).exp());
    let total: f64 = weights.iter().sum();
    (top + total.ln() / kappa, weights.map(|w| w / total))
}

/// −α and its gradient, α a smooth largest real part of the eigenvalues
/// (the soft maximum (1/κ) ln Σ exp(κ Re sᵢ), κ = [`SOFT_MAX_SHARPNESS`]
/// over the size of the eigenvalues, within ln 4 / κ of the largest: the
/// largest itself has kinks where two eigenvalues trade places, at which
/// an ascent stalls) at the speed of `speeds` where it is smallest.
fn margin(c: &Coefficients, speeds: &[f64]) -> Option<(f64, [f64; PARAMETERS])> {
    let mut order: Vec<(f64, f64)> = speeds
        .iter()
        .map(|&v| (soft_maximum(&eigenvalues_of(&c.a, v)).0, v))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    // The best speed whose eigenvalues are simple.
    for (alpha, v) in order {
        let Ok((roots, g)) = c.eigenvalue_gradients(v) else {
            continue;
        };
        let (_, w) = soft_maximum(&roots);
        let mut gradient = [0.0; PARAMETERS];
        for (gi, wi) in g.iter().zip(&w) {
            for (x, z) in gradient.iter_mut().zip(gi) {
                *x -= wi * z.re;
            }
        }
        return Some((-alpha, gradient));
    }
    None
}

/// How sharply the soft maximum of [`margin`] follows the largest real
/// part, relative to the size of the eigenvalues.
const SOFT_MAX_SHARPNESS: f64 = 20.0;

/// ∂e/∂p for an end e of a stable range: 0 for 0 and `v_max`, the
/// capsize speed's (`v_c`) or a Hurwitz root's gradient otherwise.
fn end_gradient(
    c: &Coefficients,
    v_c: Option<f64>,
    e: f64,
    v_max: f64,
) -> Option<[f64; PARAMETERS]> {
    if e == 0.0 || e == v_max || !e.is_finite() {
        return Some([0.0; PARAMETERS]);
    }
    if v_c == Some(e) {
        return c.capsize_gradient(e).ok();
    }
    c.hurwitz_root_gradient(e).ok()
}

/// Maximizes `objective` over `variables` (each within its bounds, the
/// others as in `start`), from `start` clamped into the bounds, by
/// projected gradient ascent with backtracking in coordinates scaled to
/// the bounds. Every candidate must be a valid bicycle.
pub fn optimize(
    start: &Parameters,
    variables: &[Variable],
    objective: Objective,
) -> Result<Design, DesignError> {
    check_bounds(start, variables)?;
    let to_parameters = |u: &[f64]| {
        let mut x = start.to_array();
        for (v, &u) in variables.iter().zip(u) {
            x[v.index] = v.lo + u.clamp(0.0, 1.0) * (v.hi - v.lo);
        }
        Parameters::from_array(x)
    };
    let x0 = start.to_array();
    let mut u: Vec<f64> = variables
        .iter()
        .map(|v| ((x0[v.index] - v.lo) / (v.hi - v.lo)).clamp(0.0, 1.0))
        .collect();
    let (mut f, mut g) = evaluate(&to_parameters(&u), objective).ok_or_else(|| {
        DesignError::Objective(format!(
            "the objective is not defined at the start (clamped into the bounds){}",
            match objective {
                Objective::Weave => ": it has no weave speed to lower",
                _ => ": it is not a valid bicycle",
            }
        ))
    })?;
    let before = f;
    let mut step = DESIGN_STEP_RELATIVE;
    let mut iterations = 0;
    let mut converged = false;
    while iterations < DESIGN_MAX_ITERATIONS {
        iterations += 1;
        // The gradient in the scaled coordinates, projected on the box.
        let d: Vec<f64> = variables
            .iter()
            .zip(&u)
            .map(|(v, &u)| {
                let gu = g[v.index] * (v.hi - v.lo);
                if (u <= 0.0 && gu < 0.0) || (u >= 1.0 && gu > 0.0) {
                    0.0
                } else {
                    gu
                }
            })
            .collect();
        let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm == 0.0 || !norm.is_finite() {
            converged = true;
            break;
        }
        let mut accepted = false;
        while step > 1e-12 {
            let trial: Vec<f64> = u
                .iter()
                .zip(&d)
                .map(|(u, d)| (u + step * d / norm).clamp(0.0, 1.0))
                .collect();
            let moved: f64 = trial
                .iter()
                .zip(&u)
                .zip(&d)
                .map(|((t, u), d)| (t - u) * d)
                .sum();
            if let Some((ft, gt)) = evaluate(&to_parameters(&trial), objective)
                && ft > f + 1e-4 * moved
                && ft > f
            {
                u = trial;
                f = ft;
                g = gt;
                accepted = true;
                step = (step * 2.0).min(0.5);
                break;
            }
            step /= 2.0;
        }
        if !accepted {
            converged = true;
            break;
        }
    }
    let active = variables
        .iter()
        .zip(&u)
        .filter_map(|(v, &u)| match u {
            u if u <= 0.0 => Some((v.index, Bound::Lower)),
            u if u >= 1.0 => Some((v.index, Bound::Upper)),
            _ => None,
        })
        .collect();
    Ok(Design {
        optimum: to_parameters(&u),
        before,
        after: f,
        active,
        iterations,
        converged,
    })
}

/// Each bound must be below the other, finite, and a value a valid
/// bicycle may take (with the other parameters as in `start`).
fn check_bounds(start: &Parameters, variables: &[Variable]) -> Result<(), DesignError> {
    if variables.is_empty() {
        return Err(DesignError::Bounds("no parameter to vary".into()));
    }
    for (k, v) in variables.iter().enumerate() {
        let name = Parameters::FIELDS[v.index];
        if variables[..k].iter().any(|o| o.index == v.index) {
            return Err(DesignError::Bounds(format!("{name}: varied twice")));
        }
        if !(v.lo.is_finite() && v.hi.is_finite() && v.lo < v.hi) {
            return Err(DesignError::Bounds(format!(
                "{name}: the bounds must be finite with LO < HI, not {}:{}",
                v.lo, v.hi
            )));
        }
        for bound in [v.lo, v.hi] {
            let mut x = start.to_array();
            x[v.index] = bound;
            if let Err(e) = Bicycle::from(Parameters::from_array(x)).validate() {
                return Err(DesignError::Bounds(format!(
                    "{name} = {bound} (a bound) breaks the physical rules: {e}"
                )));
            }
        }
    }
    Ok(())
}
