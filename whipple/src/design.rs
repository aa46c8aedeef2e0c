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
//!
//! Bounds that reach where no bicycle is valid (a negative mass, a steer
//! axis beyond π/2) are narrowed to the valid values, with the start's
//! other parameters, and the design says so ([`Design::narrowed`]).

use std::fmt;

use serde::Serialize;

use crate::sensitivity::{Coefficients, PARAMETERS};
use crate::stability::{Complex64, eigenvalues_of};
use crate::tolerances::{
    DESIGN_BOUND_BISECTIONS, DESIGN_BOUND_SAMPLES, DESIGN_MAX_ITERATIONS, DESIGN_SPEEDS,
    DESIGN_STEP_RELATIVE,
};
use crate::{Bicycle, ByParameter, Parameter, Parameters};

/// What the design maximizes.
#[non_exhaustive]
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

impl fmt::Display for Objective {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Objective::Width { v_max } => {
                write!(f, "the width of the self-stable range up to {v_max} m/s")
            }
            Objective::Weave => write!(f, "the lowest weave speed"),
            Objective::Target(v) => write!(
                f,
                "the distance from {v} m/s to the nearer end of its self-stable range"
            ),
        }
    }
}

/// A parameter the design may change, within `low..=high`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Variable {
    #[serde(serialize_with = "crate::json::parameter")]
    pub parameter: Parameter,
    pub low: f64,
    pub high: f64,
}

/// Which bound a variable ended on.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Bound {
    Lower,
    Upper,
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Bound::Lower => "lower",
            Bound::Upper => "upper",
        })
    }
}

/// What a value of the objective measures.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "measures", content = "value", rename_all = "lowercase")]
pub enum Score {
    /// The objective itself: the width (m/s), minus the weave speed
    /// (m/s), or the distance from the target speed (m/s).
    Objective(f64),
    /// The stability margin −α (1/s, negative) of a design that is
    /// self-stable nowhere (widest range) or not at the target speed: the
    /// ascent raises it until a stable range appears.
    Margin(f64),
}

impl Score {
    /// The number the ascent maximizes: the objective, or the (negative)
    /// margin below every objective value.
    pub fn value(self) -> f64 {
        match self {
            Score::Objective(x) | Score::Margin(x) => x,
        }
    }
}

/// A bound that reached where no bicycle is valid, and the valid bounds
/// it was narrowed to (the start's other parameters held).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Narrowed {
    #[serde(serialize_with = "crate::json::parameter")]
    pub parameter: Parameter,
    /// The bounds asked for.
    pub asked: (f64, f64),
    /// The bounds used.
    pub used: (f64, f64),
    /// The rule the asked bound broke.
    pub rule: String,
}

/// The result of [`optimize`].
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// The variables as used: bounds narrowed to the valid values.
    pub variables: Vec<Variable>,
    /// The bounds that had to be narrowed, and why.
    pub narrowed: Vec<Narrowed>,
    /// The variables whose start lay outside their bounds and was moved
    /// onto the nearer one.
    pub clamped: Vec<Parameter>,
    /// The start the ascent began from (clamped into the bounds).
    pub start: Parameters,
    pub optimum: Parameters,
    /// The objective at the start and at the optimum.
    pub before: Score,
    pub after: Score,
    /// The variables that ended on a bound.
    pub active: Vec<(Parameter, Bound)>,
    pub iterations: usize,
    /// Whether the ascent stopped because no step improved the objective
    /// (a local optimum), rather than at the iteration limit.
    pub converged: bool,
}

/// Why a design problem cannot be solved.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum DesignError {
    /// No variables, a variable given twice, bounds that are not finite
    /// with LO < HI, or bounds holding no valid bicycle at all, with why.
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
pub fn evaluate(p: &Parameters, objective: Objective) -> Option<(Score, ByParameter<f64>)> {
    let b = Bicycle::from(*p);
    b.validate().ok()?;
    // The coefficients and their gradients, once for every derivative below.
    let c = Coefficients::of(p);
    let (score, gradient) = match objective {
        Objective::Weave => {
            let v_w = b.weave_speed()?;
            let g = c.hurwitz_root_gradient(v_w).ok()?;
            (Score::Objective(-v_w), g.map(|x| -x))
        }
        Objective::Width { v_max } => {
            let ranges = b.stable_speeds(v_max);
            if ranges.is_empty() {
                margin(&c, &speed_grid(v_max))?
            } else {
                let v_c = b.capsize_speed();
                let mut value = 0.0;
                let mut gradient = [0.0; PARAMETERS];
                for r in ranges {
                    value += r.width();
                    let (glo, ghi) = (
                        end_gradient(&c, v_c, r.low, v_max)?,
                        end_gradient(&c, v_c, r.high, v_max)?,
                    );
                    for j in 0..PARAMETERS {
                        gradient[j] += ghi[j] - glo[j];
                    }
                }
                (Score::Objective(value), gradient)
            }
        }
        Objective::Target(v) => {
            let ranges = b.stable_speeds(f64::INFINITY);
            let v_c = b.capsize_speed();
            match ranges.iter().find(|r| r.contains(v)) {
                None => margin(&c, &[v])?,
                Some(r) if v - r.low <= r.high - v => {
                    let g = end_gradient(&c, v_c, r.low, f64::INFINITY)?;
                    (Score::Objective(v - r.low), g.map(|x| -x))
                }
                Some(r) => (
                    Score::Objective(r.high - v),
                    end_gradient(&c, v_c, r.high, f64::INFINITY)?,
                ),
            }
        }
    };
    Some((score, ByParameter(gradient)))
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
fn margin(c: &Coefficients, speeds: &[f64]) -> Option<(Score, [f64; PARAMETERS])> {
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
        return Some((Score::Margin(-alpha), gradient));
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
/// the bounds. Bounds that reach where no bicycle is valid are narrowed
/// to the valid values first ([`Design::narrowed`]); every candidate must
/// be a valid bicycle.
pub fn optimize(
    start: &Parameters,
    variables: &[Variable],
    objective: Objective,
) -> Result<Design, DesignError> {
    check_variables(variables)?;
    if crate::bicycle::has_skate_wheel(start) {
        return Err(DesignError::Objective(
            "a wheel has radius 0 (a skate): the gradient in its I_yy, through S = I_yy / r, \
             is unbounded; give it a small radius (1 mm) to design from"
                .into(),
        ));
    }
    let mut narrowed = Vec::new();
    let mut used = Vec::with_capacity(variables.len());
    for v in variables {
        let (v, n) = narrow(start, v)?;
        used.push(v);
        narrowed.extend(n);
    }
    let variables = used;
    let to_parameters = |u: &[f64]| {
        let mut x = *start;
        for (v, &u) in variables.iter().zip(u) {
            x[v.parameter] = v.low + u.clamp(0.0, 1.0) * (v.high - v.low);
        }
        x
    };
    let clamped: Vec<Parameter> = variables
        .iter()
        .filter(|v| !(v.low..=v.high).contains(&start[v.parameter]))
        .map(|v| v.parameter)
        .collect();
    let u: Vec<f64> = variables
        .iter()
        .map(|v| ((start[v.parameter] - v.low) / (v.high - v.low)).clamp(0.0, 1.0))
        .collect();
    let first = to_parameters(&u);
    let (before, g) = evaluate(&first, objective).ok_or_else(|| {
        let clamp = if clamped.is_empty() {
            ""
        } else {
            " (clamped into the bounds)"
        };
        DesignError::Objective(format!(
            "the objective is not defined at the start{clamp}: {}",
            match objective {
                Objective::Weave => "it has no weave speed to lower",
                _ => "it is not a valid bicycle",
            }
        ))
    })?;
    let ascent = ascend(&variables, objective, u, before, g, &to_parameters);
    let active = variables
        .iter()
        .zip(&ascent.u)
        .filter_map(|(v, &u)| match u {
            u if u <= 0.0 => Some((v.parameter, Bound::Lower)),
            u if u >= 1.0 => Some((v.parameter, Bound::Upper)),
            _ => None,
        })
        .collect();
    Ok(Design {
        optimum: to_parameters(&ascent.u),
        variables,
        narrowed,
        clamped,
        start: first,
        before,
        after: ascent.score,
        active,
        iterations: ascent.iterations,
        converged: ascent.converged,
    })
}

/// Where an ascent ended, in the scaled coordinates.
struct Ascent {
    u: Vec<f64>,
    score: Score,
    iterations: usize,
    converged: bool,
}

/// Projected gradient ascent from `u` (scaled coordinates, each in 0..=1)
/// with backtracking.
fn ascend(
    variables: &[Variable],
    objective: Objective,
    mut u: Vec<f64>,
    mut f: Score,
    mut g: ByParameter<f64>,
    to_parameters: &impl Fn(&[f64]) -> Parameters,
) -> Ascent {
    let mut step = DESIGN_STEP_RELATIVE;
    let mut iterations = 0;
    while iterations < DESIGN_MAX_ITERATIONS {
        iterations += 1;
        // The gradient in the scaled coordinates, projected on the box.
        let d: Vec<f64> = variables
            .iter()
            .zip(&u)
            .map(|(v, &u)| {
                let gu = g[v.parameter] * (v.high - v.low);
                if (u <= 0.0 && gu < 0.0) || (u >= 1.0 && gu > 0.0) {
                    0.0
                } else {
                    gu
                }
            })
            .collect();
        let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm == 0.0 || !norm.is_finite() {
            return Ascent {
                u,
                score: f,
                iterations,
                converged: true,
            };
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
                && ft.value() > f.value() + 1e-4 * moved
                && ft.value() > f.value()
            {
                (u, f, g) = (trial, ft, gt);
                accepted = true;
                step = (step * 2.0).min(0.5);
                break;
            }
            step /= 2.0;
        }
        if !accepted {
            return Ascent {
                u,
                score: f,
                iterations,
                converged: true,
            };
        }
    }
    Ascent {
        u,
        score: f,
        iterations,
        converged: false,
    }
}

/// Some variables, none twice, each with finite bounds LO < HI.
fn check_variables(variables: &[Variable]) -> Result<(), DesignError> {
    if variables.is_empty() {
        return Err(DesignError::Bounds("no parameter to vary".into()));
    }
    for (k, v) in variables.iter().enumerate() {
        let name = v.parameter;
        if variables[..k].iter().any(|o| o.parameter == v.parameter) {
            return Err(DesignError::Bounds(format!("{name}: varied twice")));
        }
        if !(v.low.is_finite() && v.high.is_finite() && v.low < v.high) {
            return Err(DesignError::Bounds(format!(
                "{name}: the bounds must be finite with LO < HI, not {}:{}",
                v.low, v.high
            )));
        }
    }
    Ok(())
}

/// Why `start` with `parameter` set to `x` is no valid bicycle, if it is
/// not.
fn broken(start: &Parameters, parameter: Parameter, x: f64) -> Option<String> {
    let mut p = *start;
    p[parameter] = x;
    Bicycle::from(p).validate().err().map(|e| e.to_string())
}

/// `v` with its bounds narrowed to the values at which `start`, with this
/// parameter changed alone, is a valid bicycle: the valid stretch of
/// [`DESIGN_BOUND_SAMPLES`] values across the bounds that holds the start
/// (clamped; else the widest), its ends found by bisection on the rules.
fn narrow(start: &Parameters, v: &Variable) -> Result<(Variable, Option<Narrowed>), DesignError> {
    let at = |k: usize| v.low + (v.high - v.low) * k as f64 / DESIGN_BOUND_SAMPLES as f64;
    let valid: Vec<bool> = (0..=DESIGN_BOUND_SAMPLES)
        .map(|k| broken(start, v.parameter, at(k)).is_none())
        .collect();
    if valid.iter().all(|&ok| ok) {
        return Ok((*v, None));
    }
    // Stretches of valid samples: (first, last) indices.
    let mut stretches: Vec<(usize, usize)> = Vec::new();
    for (k, &ok) in valid.iter().enumerate() {
        match stretches.last_mut() {
            Some(s) if ok && s.1 + 1 == k => s.1 = k,
            _ if ok => stretches.push((k, k)),
            _ => {}
        }
    }
    let own = ((start[v.parameter] - v.low) / (v.high - v.low) * DESIGN_BOUND_SAMPLES as f64)
        .round()
        .clamp(0.0, DESIGN_BOUND_SAMPLES as f64) as usize;
    let Some(&(first, last)) = stretches
        .iter()
        .find(|s| (s.0..=s.1).contains(&own))
        .or_else(|| stretches.iter().max_by_key(|s| s.1 - s.0))
    else {
        let rule = broken(start, v.parameter, v.low).unwrap_or_default();
        return Err(DesignError::Bounds(format!(
            "{}: no value in [{}, {}] makes a valid bicycle with the other parameters as they are: {rule}",
            v.parameter, v.low, v.high
        )));
    };
    let edge = |inside: f64, outside: f64| {
        let (mut good, mut bad) = (inside, outside);
        for _ in 0..DESIGN_BOUND_BISECTIONS {
            let mid = 0.5 * (good + bad);
            if broken(start, v.parameter, mid).is_none() {
                good = mid;
            } else {
                bad = mid;
            }
        }
        good
    };
    let low = if first == 0 {
        v.low
    } else {
        edge(at(first), at(first - 1))
    };
    let high = if last == DESIGN_BOUND_SAMPLES {
        v.high
    } else {
        edge(at(last), at(last + 1))
    };
    let outside = if first > 0 { v.low } else { v.high };
    let narrowed = Narrowed {
        parameter: v.parameter,
        asked: (v.low, v.high),
        used: (low, high),
        rule: broken(start, v.parameter, outside).unwrap_or_default(),
    };
    let used = Variable { low, high, ..*v };
    if low >= high {
        return Err(DesignError::Bounds(format!(
            "{}: only {low} in [{}, {}] makes a valid bicycle: {}",
            v.parameter, v.low, v.high, narrowed.rule
        )));
    }
    Ok((used, Some(narrowed)))
}
