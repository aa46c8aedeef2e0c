//! Exact sensitivities of the critical speeds and the eigenvalues to every
//! parameter, and the uncertainty they carry from measured parameters.
//!
//! The derivatives of the characteristic coefficients a_kj with respect
//! to each parameter are derived symbolically and emitted
//! (`closed_forms::characteristic_gradient`). The speeds are roots of
//! polynomials in v built from the a_kj, so the implicit-function theorem
//! gives their derivatives exactly:
//!
//! - capsize, v_c² = −a00 / a02: ∂v_c/∂p = −(∂a00 + v_c² ∂a02) / (2 v_c a02);
//! - weave, a root of the Hurwitz determinant
//!   H(v) = a3 a2 a1 − a4 a1² − a3² a0: ∂v_w/∂p = −(∂H/∂p) / (∂H/∂v);
//! - an eigenvalue s at speed v, a root of P(s) = Σ a_k(v) sᵏ:
//!   ∂s/∂p = −(∂P/∂p) / (∂P/∂s).
//!
//! Each is refused (an [`Undifferentiable`]) where the root is multiple:
//! there the derivative is infinite, and a number would be noise.

use std::fmt;

use crate::stability::Complex64;
use crate::tolerances::SENSITIVITY_CONDITION_LIMIT;
use crate::{Bicycle, ByParameter, Parameters, Progress, closed_forms};

/// The number of parameters, Table 1.
pub const PARAMETERS: usize = 26;

/// Why a derivative is not given.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Undifferentiable {
    /// The bicycle has no such speed.
    NoSuchSpeed,
    /// The speed is a multiple root (two crossings meet): the derivative
    /// is unbounded. `condition` is the ratio of the size of the terms of
    /// the defining polynomial to its slope there.
    MultipleRoot { condition: f64 },
    /// An eigenvalue is (nearly) a multiple root of the characteristic
    /// polynomial at this speed.
    MultipleEigenvalue { condition: f64 },
    /// A wheel is a skate's (radius 0, no mass, I_yy = 0): the equations
    /// are the limit r → 0, in which ∂S/∂I_yy = 1/r is unbounded.
    SkateWheel,
}

impl fmt::Display for Undifferentiable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Undifferentiable::NoSuchSpeed => write!(f, "the bicycle has no such speed"),
            Undifferentiable::MultipleRoot { condition } => write!(
                f,
                "the speed is a multiple root (condition {condition:.1e}): its derivative is unbounded"
            ),
            Undifferentiable::MultipleEigenvalue { condition } => write!(
                f,
                "an eigenvalue is a multiple root here (condition {condition:.1e}): its derivative is unbounded"
            ),
            Undifferentiable::SkateWheel => write!(
                f,
                "a wheel has radius 0 (a skate): the derivative in its I_yy, through S = I_yy / r, is unbounded"
            ),
        }
    }
}

impl std::error::Error for Undifferentiable {}

/// ∂v_w/∂p and ∂v_c/∂p for every parameter, in (m/s) per unit of the
/// parameter: `weave[Parameter::C]` is ∂v_w/∂c.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedGradients {
    pub weave: ByParameter<f64>,
    pub capsize: ByParameter<f64>,
}

/// The characteristic coefficients a_kj of a bicycle and their gradients
/// ∂a_kj/∂p, computed once for all the derivatives asked of them.
pub(crate) struct Coefficients {
    pub(crate) a: [[f64; 5]; 5],
    /// `da[j]` is ∂a/∂p_j.
    da: [[[f64; 5]; 5]; PARAMETERS],
}

/// Σ_j a[k][j] vʲ for each k, and its derivative in v.
fn at_speed(a: &[[f64; 5]; 5], v: f64) -> ([f64; 5], [f64; 5]) {
    let mut value = [0.0; 5];
    let mut slope = [0.0; 5];
    for k in 0..5 {
        for j in (0..5).rev() {
            slope[k] = slope[k] * v + value[k];
            value[k] = value[k] * v + a[k][j];
        }
    }
    (value, slope)
}

/// H = a3 a2 a1 − a4 a1² − a3² a0 and its directional derivative for
/// coefficient changes `d`, with the sum of the magnitudes of its terms.
fn hurwitz(a: &[f64; 5], d: &[f64; 5]) -> (f64, f64, f64) {
    let [a0, a1, a2, a3, a4] = *a;
    let [d0, d1, d2, d3, d4] = *d;
    let h = a3 * a2 * a1 - a4 * a1 * a1 - a3 * a3 * a0;
    let dh = d3 * a2 * a1 + a3 * d2 * a1 + a3 * a2 * d1
        - d4 * a1 * a1
        - 2.0 * a4 * a1 * d1
        - 2.0 * a3 * d3 * a0
        - a3 * a3 * d0;
    let size = (a3 * a2 * a1).abs() + (a4 * a1 * a1).abs() + (a3 * a3 * a0).abs();
    (h, dh, size)
}

impl Coefficients {
    pub(crate) fn of(p: &Parameters) -> Self {
        Coefficients {
            a: closed_forms::characteristic(p),
            da: closed_forms::characteristic_gradient(p).0,
        }
    }

    /// ∂v_c/∂p at the capsize speed `v_c`.
    pub(crate) fn capsize_gradient(&self, v_c: f64) -> Result<[f64; PARAMETERS], Undifferentiable> {
        let (a, da) = (&self.a, &self.da);
        let v2 = v_c * v_c;
        // a0(v) = a00 + a02 v² (+ a04 v⁴ ≡ 0): its slope in v² must not vanish.
        let slope = a[0][2];
        let condition = (a[0][0].abs() + (a[0][2] * v2).abs()) / (slope * v2).abs();
        if !condition.is_finite() || condition > SENSITIVITY_CONDITION_LIMIT {
            return Err(Undifferentiable::MultipleRoot { condition });
        }
        Ok(std::array::from_fn(|j| {
            -(da[j][0][0] + v2 * da[j][0][2]) / (2.0 * v_c * slope)
        }))
    }

    /// ∂v/∂p for a root v of the Hurwitz determinant.
    pub(crate) fn hurwitz_root_gradient(
        &self,
        v: f64,
    ) -> Result<[f64; PARAMETERS], Undifferentiable> {
        let (value, slope) = at_speed(&self.a, v);
        let (_, dh_dv, size) = hurwitz(&value, &slope);
        let condition = size / (dh_dv * v.max(1.0)).abs();
        if !condition.is_finite() || condition > SENSITIVITY_CONDITION_LIMIT {
            return Err(Undifferentiable::MultipleRoot { condition });
        }
        Ok(std::array::from_fn(|j| {
            let (d, _) = at_speed(&self.da[j], v);
            let (_, dh_dp, _) = hurwitz(&value, &d);
            -dh_dp / dh_dv
        }))
    }

    /// The eigenvalues at `v` (as [`Bicycle::eigenvalues`]) and their
    /// gradients.
    pub(crate) fn eigenvalue_gradients(
        &self,
        v: f64,
    ) -> Result<([Complex64; 4], [[Complex64; PARAMETERS]; 4]), Undifferentiable> {
        let (value, _) = at_speed(&self.a, v);
        let d: Vec<[f64; 5]> = self.da.iter().map(|g| at_speed(g, v).0).collect();
        let roots = crate::stability::eigenvalues_of(&self.a, v);
        let scale = roots.iter().fold(f64::MIN_POSITIVE, |m, z| m.max(z.norm()));
        let mut out = [[Complex64::new(0.0, 0.0); PARAMETERS]; 4];
        for (i, &s) in roots.iter().enumerate() {
            // P(s) and ∂P/∂s by Horner's rule, with the size of P's terms.
            let (mut p, mut dp, mut size) =
                (Complex64::new(0.0, 0.0), Complex64::new(0.0, 0.0), 0.0);
            for k in (0..5).rev() {
                dp = dp * s + p;
                p = p * s + value[k];
                size += (value[k] * s.norm().powi(k as i32)).abs();
            }
            let condition = size / (dp.norm() * s.norm().max(scale));
            if !condition.is_finite() || condition > SENSITIVITY_CONDITION_LIMIT {
                return Err(Undifferentiable::MultipleEigenvalue { condition });
            }
            for (j, dj) in d.iter().enumerate() {
                let mut dp_dp = Complex64::new(0.0, 0.0);
                for k in (0..5).rev() {
                    dp_dp = dp_dp * s + dj[k];
                }
                out[i][j] = -dp_dp / dp;
            }
        }
        Ok((roots, out))
    }
}

impl Bicycle {
    /// The coefficients and their gradients; none for a skate wheel.
    fn coefficients(&self) -> Result<Coefficients, Undifferentiable> {
        if crate::bicycle::has_skate_wheel(&self.parameters) {
            return Err(Undifferentiable::SkateWheel);
        }
        Ok(Coefficients::of(&self.parameters))
    }

    /// ∂v_c/∂p for every parameter (see the module documentation).
    pub fn capsize_speed_gradient(&self) -> Result<ByParameter<f64>, Undifferentiable> {
        let v_c = self.capsize_speed().ok_or(Undifferentiable::NoSuchSpeed)?;
        self.coefficients()?.capsize_gradient(v_c).map(ByParameter)
    }

    /// ∂v_w/∂p for every parameter, v_w the lowest weave speed.
    pub fn weave_speed_gradient(&self) -> Result<ByParameter<f64>, Undifferentiable> {
        let v_w = self.weave_speed().ok_or(Undifferentiable::NoSuchSpeed)?;
        self.coefficients()?
            .hurwitz_root_gradient(v_w)
            .map(ByParameter)
    }

    /// Both speed gradients, when the bicycle has both speeds and each is
    /// a simple root; else why the first has none.
    pub fn speed_gradients(&self) -> Result<SpeedGradients, Undifferentiable> {
        let v_w = self.weave_speed().ok_or(Undifferentiable::NoSuchSpeed)?;
        let v_c = self.capsize_speed().ok_or(Undifferentiable::NoSuchSpeed)?;
        let c = self.coefficients()?;
        Ok(SpeedGradients {
            weave: ByParameter(c.hurwitz_root_gradient(v_w)?),
            capsize: ByParameter(c.capsize_gradient(v_c)?),
        })
    }

    /// ∂s/∂p of the four eigenvalues at speed `v`, in the order of
    /// [`Bicycle::eigenvalues`]: `g[i][p]` for eigenvalue i and parameter p.
    pub fn eigenvalue_gradients(
        &self,
        v: f64,
    ) -> Result<[ByParameter<Complex64>; 4], Undifferentiable> {
        self.coefficients()?
            .eigenvalue_gradients(v)
            .map(|(_, g)| g.map(ByParameter))
    }

    /// σ(v_w) to first order, from the parameters' standard uncertainties
    /// (independent): √Σ (∂v_w/∂p σ_p)².
    pub fn weave_speed_uncertainty(&self) -> Result<f64, UncertaintyError> {
        self.propagate(&self.weave_speed_gradient()?)
    }

    /// σ(v_c) to first order, like [`Bicycle::weave_speed_uncertainty`].
    pub fn capsize_speed_uncertainty(&self) -> Result<f64, UncertaintyError> {
        self.propagate(&self.capsize_speed_gradient()?)
    }

    /// σ of the real and imaginary parts of each eigenvalue at `v`, to
    /// first order, in the order of [`Bicycle::eigenvalues`].
    pub fn eigenvalue_uncertainties(&self, v: f64) -> Result<[(f64, f64); 4], UncertaintyError> {
        let g = self.eigenvalue_gradients(v)?;
        let mut out = [(0.0, 0.0); 4];
        for (o, g) in out.iter_mut().zip(&g) {
            *o = (
                self.propagate(&g.map(|z| z.re))?,
                self.propagate(&g.map(|z| z.im))?,
            );
        }
        Ok(out)
    }

    /// √Σ (g_p σ_p)² over the parameters with an uncertainty.
    fn propagate(&self, gradient: &ByParameter<f64>) -> Result<f64, UncertaintyError> {
        if self.uncertainties.0.iter().all(Option::is_none) {
            return Err(UncertaintyError::NoUncertainties);
        }
        if let Some(source) = &self.principal {
            // Correlated through the conversion: from the principal ones.
            return Ok(source.propagate(&gradient.0));
        }
        Ok(self
            .uncertainties
            .iter()
            .filter_map(|(p, s)| s.map(|s| (s * gradient[p]).powi(2)))
            .sum::<f64>()
            .sqrt())
    }
}

/// Why an uncertainty cannot be given.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum UncertaintyError {
    /// No parameter has a standard uncertainty.
    NoUncertainties,
    /// The quantity has no derivative to propagate them through.
    NoGradient(Undifferentiable),
}

impl From<Undifferentiable> for UncertaintyError {
    fn from(e: Undifferentiable) -> Self {
        UncertaintyError::NoGradient(e)
    }
}

impl fmt::Display for UncertaintyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UncertaintyError::NoUncertainties => {
                write!(f, "the parameters have no uncertainties")
            }
            UncertaintyError::NoGradient(e) => write!(f, "no gradient: {e}"),
        }
    }
}

impl std::error::Error for UncertaintyError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            UncertaintyError::NoGradient(e) => Some(e),
            UncertaintyError::NoUncertainties => None,
        }
    }
}

/// The spread of a critical speed over parameters drawn at random with
/// the file's uncertainties, beside its first-order estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// σ to first order ([`Bicycle::weave_speed_uncertainty`] or
    /// [`Bicycle::capsize_speed_uncertainty`]).
    pub linear: Option<f64>,
    /// The standard deviation over the samples that have the speed.
    pub sampled: f64,
    /// Their mean.
    pub mean: f64,
    /// How many samples had no such speed (or it was not finite).
    pub missing: usize,
}

impl Spread {
    /// |linear / sampled − 1|, the first-order estimate's relative error.
    pub fn linear_error(&self) -> Option<f64> {
        self.linear.map(|l| {
            if l == self.sampled {
                0.0 // both 0 where every σ is 0
            } else {
                (l / self.sampled - 1.0).abs()
            }
        })
    }

    /// Whether the first-order σ is within `relative` of the sampled one,
    /// and every sample had the speed; `None` without a first-order σ.
    pub fn linear_holds(&self, relative: f64) -> Option<bool> {
        self.linear_error()
            .map(|e| e <= relative && self.missing == 0)
    }
}

/// A Monte Carlo check of the first-order uncertainties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonteCarlo {
    pub samples: usize,
    pub weave: Spread,
    pub capsize: Spread,
}

/// Why a Monte Carlo check cannot be run.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MonteCarloError {
    /// No parameter has a standard uncertainty to draw from.
    NoUncertainties,
    /// Fewer than two samples give no standard deviation.
    TooFewSamples(usize),
}

impl fmt::Display for MonteCarloError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MonteCarloError::NoUncertainties => write!(
                f,
                "no parameter has an uncertainty to sample (a file gives them as `IBxx = 9.2+/-0.1`)"
            ),
            MonteCarloError::TooFewSamples(n) => write!(
                f,
                "{n} samples give no standard deviation: at least 2 are needed"
            ),
        }
    }
}

impl std::error::Error for MonteCarloError {}

/// How closely the first-order σ must match the sampled one to be called
/// good (5 %).
pub const LINEAR_UNCERTAINTY_RELATIVE: f64 = 0.05;

impl Bicycle {
    /// Draws `samples` bicycles with every parameter normal about its value
    /// with its standard uncertainty (independent; parameters without one
    /// stay fixed) and gives the spread of v_w and v_c, beside the
    /// first-order σ. Refused without uncertainties or with fewer than two
    /// samples. Deterministic for a given `seed`; runs on every core.
    pub fn monte_carlo(&self, samples: usize, seed: u64) -> Result<MonteCarlo, MonteCarloError> {
        self.monte_carlo_with(samples, seed, &())
    }

    /// [`Bicycle::monte_carlo`], telling `progress` of every sample drawn.
    pub fn monte_carlo_with(
        &self,
        samples: usize,
        seed: u64,
        progress: &dyn Progress,
    ) -> Result<MonteCarlo, MonteCarloError> {
        use rand::SeedableRng;
        use rand_distr::{Distribution, StandardNormal};
        use rayon::prelude::*;
        if self.uncertainties.0.iter().all(Option::is_none) {
            return Err(MonteCarloError::NoUncertainties);
        }
        if samples < 2 {
            return Err(MonteCarloError::TooFewSamples(samples));
        }
        const CHUNK: usize = 1024;
        progress.start(samples as u64);
        let base = self.parameters.to_array();
        let sums = (0..samples.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let mut rng = rand::rngs::SmallRng::seed_from_u64(
                    seed ^ (c as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15),
                );
                let mut acc = [Moments::default(); 2];
                let n = CHUNK.min(samples - c * CHUNK);
                for _ in 0..n {
                    let mut draw = |values: &mut [f64], sigmas: &[Option<f64>]| {
                        for (x, s) in values.iter_mut().zip(sigmas) {
                            if let Some(s) = s {
                                let z: f64 = StandardNormal.sample(&mut rng);
                                *x += s * z;
                            }
                        }
                    };
                    // A principal source is sampled as given, then converted.
                    let parameters = match &self.principal {
                        Some(source) => {
                            let mut x = source.parameters.to_array();
                            draw(&mut x, &source.uncertainties);
                            crate::Principal::from_array(x).to_benchmark()
                        }
                        None => {
                            let mut x = base;
                            draw(&mut x, &self.uncertainties.0);
                            Parameters::from_array(x)
                        }
                    };
                    let b = Bicycle::from(parameters);
                    acc[0].add(b.weave_speed());
                    acc[1].add(b.capsize_speed());
                }
                progress.advance(n as u64);
                acc
            })
            .reduce(
                || [Moments::default(); 2],
                |a, b| [a[0].merge(b[0]), a[1].merge(b[1])],
            );
        let spread = |m: Moments, linear: Option<f64>| Spread {
            linear,
            sampled: m.std(),
            mean: m.mean,
            missing: m.missing,
        };
        Ok(MonteCarlo {
            samples,
            weave: spread(sums[0], self.weave_speed_uncertainty().ok()),
            capsize: spread(sums[1], self.capsize_speed_uncertainty().ok()),
        })
    }
}

/// Running mean and variance (Welford), mergeable across threads (Chan).
#[derive(Debug, Clone, Copy, Default)]
struct Moments {
    n: usize,
    mean: f64,
    m2: f64,
    missing: usize,
}

impl Moments {
    fn add(&mut self, x: Option<f64>) {
        match x.filter(|x| x.is_finite()) {
            None => self.missing += 1,
            Some(x) => {
                self.n += 1;
                let d = x - self.mean;
                self.mean += d / self.n as f64;
                self.m2 += d * (x - self.mean);
            }
        }
    }

    fn merge(self, o: Moments) -> Moments {
        if self.n == 0 {
            return Moments {
                missing: self.missing + o.missing,
                ..o
            };
        }
        if o.n == 0 {
            return Moments {
                missing: self.missing + o.missing,
                ..self
            };
        }
        let n = self.n + o.n;
        let d = o.mean - self.mean;
        Moments {
            n,
            mean: self.mean + d * o.n as f64 / n as f64,
            m2: self.m2 + o.m2 + d * d * (self.n * o.n) as f64 / n as f64,
            missing: self.missing + o.missing,
        }
    }

    fn std(&self) -> f64 {
        if self.n < 2 {
            f64::NAN
        } else {
            (self.m2 / (self.n - 1) as f64).sqrt()
        }
    }
}
