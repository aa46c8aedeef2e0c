//! The linear model as control engineers use it: the state space, transfer
//! functions in closed form, frequency responses, and where the rider's
//! steer torque alone loses control.
//!
//! With P(s, v) = M s² + v C1 s + g K0 + v² K2, the response of output
//! o to input torque i is `adj(P)[o][i] / det P`: the numerators are
//! [`closed_forms::transfer_numerators`], the denominator the characteristic
//! polynomial (6.5), both polynomials in s with coefficients polynomial in
//! v, derived and emitted by `derive`.

use std::fmt;
use std::str::FromStr;

use nalgebra::{Matrix2, Matrix4, Matrix4x2, SMatrix};
use serde::Serialize;

use crate::poly::{Poly, horner};
use crate::stability::Complex64;
use crate::{Bicycle, closed_forms};

/// An input torque. `Display` and `FromStr`: `lean`, `steer`.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Input {
    /// T_φ, the lean torque (on the rear frame).
    Lean,
    /// T_δ, the steer torque (the rider's, between the frames).
    Steer,
}

/// An output angle. `Display` and `FromStr`: `lean`, `steer`.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Output {
    /// φ, the lean angle.
    Lean,
    /// δ, the steer angle.
    Steer,
}

/// A name that is neither `lean` nor `steer`.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownChannel(pub String);

impl fmt::Display for UnknownChannel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}` is neither `lean` nor `steer`", self.0)
    }
}

impl std::error::Error for UnknownChannel {}

fn channel(text: &str) -> Result<usize, UnknownChannel> {
    match text {
        "lean" => Ok(0),
        "steer" => Ok(1),
        other => Err(UnknownChannel(other.to_string())),
    }
}

impl FromStr for Input {
    type Err = UnknownChannel;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        Ok([Input::Lean, Input::Steer][channel(text)?])
    }
}

impl FromStr for Output {
    type Err = UnknownChannel;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        Ok([Output::Lean, Output::Steer][channel(text)?])
    }
}

impl fmt::Display for Input {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Input::Lean => "lean",
            Input::Steer => "steer",
        })
    }
}

impl fmt::Display for Output {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Output::Lean => "lean",
            Output::Steer => "steer",
        })
    }
}

/// The mass matrix M is singular: the equations of motion do not give the
/// accelerations (nothing resists lean or steer), so there is no state
/// space.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SingularMass;

impl fmt::Display for SingularMass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the mass matrix M is singular: there is no state space")
    }
}

impl std::error::Error for SingularMass {}

/// Where the steer torque T_δ alone loses control of the lean and steer.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SteerControllability {
    /// T_δ controls at every positive speed but these (m/s, in increasing
    /// order; none where it controls at every speed).
    LostAt(Vec<f64>),
    /// T_δ alone controls at no speed: the lean row of P(s) and its steer
    /// column share a root at every speed.
    Nowhere,
}

/// A transfer function numerator(s) / denominator(s), coefficients in
/// ascending powers of s.
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    /// Ascending in s, without trailing zero coefficients (at most s²).
    pub numerator: Vec<f64>,
    /// det P(s): a0 … a4, ascending.
    pub denominator: [f64; 5],
}

impl TransferFunction {
    /// The value at a complex s.
    pub fn eval(&self, s: Complex64) -> Complex64 {
        let at = |c: &[f64]| {
            c.iter()
                .rev()
                .fold(Complex64::new(0.0, 0.0), |acc, &k| acc * s + k)
        };
        at(&self.numerator) / at(&self.denominator)
    }
}

/// Magnitude and phase of a transfer function at real frequencies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyResponse {
    /// rad/s, as given.
    pub omega: Vec<f64>,
    /// 20 log₁₀ |G(iω)|.
    pub magnitude_db: Vec<f64>,
    /// arg G(iω) in degrees, unwrapped: consecutive values differ by less
    /// than 180°, the first in (−180°, 180°].
    pub phase_deg: Vec<f64>,
}

impl Bicycle {
    /// The state space ẋ = A x + B u at speed `v`, with x = (φ, δ, φ̇, δ̇)
    /// and u = (T_φ, T_δ): A = [0 I; −M⁻¹(g K0 + v² K2) −v M⁻¹ C1],
    /// B = [0; M⁻¹]. There is none where M is singular.
    pub fn state_space(&self, v: f64) -> Result<(Matrix4<f64>, Matrix4x2<f64>), SingularMass> {
        let k = self.canonical();
        let m_inv = k.m.try_inverse().ok_or(SingularMass)?;
        let stiffness = -m_inv * (k.k0 * self.parameters.g + k.k2 * (v * v));
        let damping = -m_inv * (k.c1 * v);
        let mut a = Matrix4::zeros();
        a.fixed_view_mut::<2, 2>(0, 2)
            .copy_from(&Matrix2::identity());
        a.fixed_view_mut::<2, 2>(2, 0).copy_from(&stiffness);
        a.fixed_view_mut::<2, 2>(2, 2).copy_from(&damping);
        let mut b = Matrix4x2::zeros();
        b.fixed_view_mut::<2, 2>(2, 0).copy_from(&m_inv);
        Ok((a, b))
    }

    /// The transfer function from `input` to `output` at speed `v`, from
    /// the derived closed forms: numerator `adj(P)[o][i]`, denominator det P.
    pub fn transfer_function(&self, input: Input, output: Output, v: f64) -> TransferFunction {
        let pair = 2 * output as usize + input as usize;
        let n = closed_forms::transfer_numerators(&self.evaluated())[pair];
        let mut numerator: Vec<f64> = n.iter().map(|row| horner(row, v)).collect();
        while numerator.len() > 1 && numerator.last() == Some(&0.0) {
            numerator.pop();
        }
        TransferFunction {
            numerator,
            denominator: self.characteristic_at(v),
        }
    }

    /// The zeros of the transfer function from `input` to `output` at `v`
    /// (its numerator is at most quadratic in s), sorted by real part. For
    /// the benchmark bicycle the steer-torque-to-lean zeros are real; below
    /// √(−g K0_φδ / K2_φδ) ≈ 0.58 m/s one of them is positive (non-minimum
    /// phase).
    pub fn zeros(&self, input: Input, output: Output, v: f64) -> Vec<Complex64> {
        let tf = self.transfer_function(input, output, v);
        let mut zeros = match tf.numerator[..] {
            [c, b, a] => quadratic_roots(a, b, c),
            [c, b] => vec![Complex64::new(-c / b, 0.0)],
            _ => Vec::new(),
        };
        zeros.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        zeros
    }

    /// |G(iω)| in dB and arg G(iω) in degrees, unwrapped, at each ω.
    pub fn frequency_response(
        &self,
        input: Input,
        output: Output,
        v: f64,
        omegas: &[f64],
    ) -> FrequencyResponse {
        let tf = self.transfer_function(input, output, v);
        let n = |k: usize| tf.numerator.get(k).copied().unwrap_or(0.0);
        let a = tf.denominator;
        let mut magnitude_db = Vec::with_capacity(omegas.len());
        let mut phase_deg: Vec<f64> = Vec::with_capacity(omegas.len());
        for &w in omegas {
            // At s = iω even powers are real and odd ones imaginary, so
            // G = N/D needs one logarithm (of |N|²/|D|²) and one arctangent
            // (of N·D̄).
            let w2 = w * w;
            let (nr, ni) = (n(0) - n(2) * w2, n(1) * w);
            let (dr, di) = (a[0] - a[2] * w2 + a[4] * w2 * w2, (a[1] - a[3] * w2) * w);
            magnitude_db.push(10.0 * ((nr * nr + ni * ni) / (dr * dr + di * di)).log10());
            let mut phase = (ni * dr - nr * di).atan2(nr * dr + ni * di).to_degrees();
            if let Some(&last) = phase_deg.last() {
                phase += 360.0 * ((last - phase) / 360.0).round();
            }
            phase_deg.push(phase);
        }
        FrequencyResponse {
            omega: omegas.to_vec(),
            magnitude_db,
            phase_deg,
        }
    }

    /// Where the steer torque T_δ alone loses controllability of
    /// (A(v), B_δ): the positive roots of the resultant
    /// [`closed_forms::steer_controllability`] (exact; the lean row of P
    /// and its steer column have a common root there), or
    /// [`SteerControllability::Nowhere`] when the resultant vanishes
    /// identically.
    pub fn steer_controllability(&self) -> SteerControllability {
        let r = closed_forms::steer_controllability(&self.evaluated());
        if r.iter().all(|&c| c == 0.0) {
            return SteerControllability::Nowhere;
        }
        let in_square = Poly(vec![r[0], r[2], r[4]]);
        SteerControllability::LostAt(
            in_square
                .real_roots_in(0.0, in_square.root_bound())
                .into_iter()
                .filter(|&v2| v2 > 0.0)
                .map(f64::sqrt)
                .collect(),
        )
    }

    /// How well T_δ alone controls at speed `v`: the smallest singular
    /// value of the controllability matrix [B_δ, A B_δ, A² B_δ, A³ B_δ]
    /// over its largest, with time scaled by √(I_Txx / (m_T g |z_T|)) (the
    /// rear frame's pendulum time) so that the columns are comparable.
    /// 0 where controllability is lost; none where M is singular.
    pub fn steer_controllability_conditioning(&self, v: f64) -> Result<f64, SingularMass> {
        let (a, b) = self.state_space(v)?;
        let q = crate::Intermediates::new(&self.evaluated());
        let time = (q.i_txx / (q.m_t * self.parameters.g * q.z_t.abs())).sqrt();
        let a = a * time;
        let column = b.column(1) * (time * time);
        let mut c = SMatrix::<f64, 4, 4>::zeros();
        let mut x = column.clone_owned();
        for k in 0..4 {
            c.set_column(k, &x);
            x = a * x;
        }
        let s = c.singular_values();
        let (lo, hi) = (s.min(), s.max());
        Ok(if hi > 0.0 { lo / hi } else { 0.0 })
    }
}

/// The roots of a s² + b s + c (a ≠ 0), stably.
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<Complex64> {
    if a == 0.0 {
        return if b == 0.0 {
            Vec::new()
        } else {
            vec![Complex64::new(-c / b, 0.0)]
        };
    }
    let disc = b * b - 4.0 * a * c;
    if disc >= 0.0 {
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        if q == 0.0 {
            return vec![Complex64::new(0.0, 0.0); 2];
        }
        vec![Complex64::new(q / a, 0.0), Complex64::new(c / q, 0.0)]
    } else {
        let (re, im) = (-0.5 * b / a, 0.5 * (-disc).sqrt() / a.abs());
        vec![Complex64::new(re, -im), Complex64::new(re, im)]
    }
}
