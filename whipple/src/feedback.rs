//! Full state feedback, as BicycleParameters' `Meijaard2007WithFeedbackModel`
//! has it: u = −K x on x = (φ, δ, φ̇, δ̇), u = (T_φ, T_δ), so that the
//! closed loop is ẋ = (A − B K) x + B u.
//!
//! In the second-order form the gains add to the bicycle's own matrices:
//! with K = [K_p K_d] (angles, rates), M q̈ + (v C1 + K_d) q̇ +
//! (g K0 + v² K2 + K_p) q = u, and the characteristic polynomial is
//! det(M s² + (v C1 + K_d) s + g K0 + v² K2 + K_p), a quartic in s whose
//! coefficients are polynomials in v, from the derived closed forms of
//! M, C1, K0 and K2. Its eigenvalues and stable speed ranges are found as
//! the open loop's are ([`crate::stability`]), except that the gains break
//! the parity in v of the Hurwitz determinant: every root of it, of its
//! minors and of each coefficient is a candidate boundary
//! ([`crate::linear`]).

use std::fmt;

use nalgebra::{Matrix2x4, Matrix4, Matrix4x2};
use serde::Serialize;

use crate::Bicycle;
use crate::control::SingularMass;
use crate::poly::{Poly, horner};
use crate::stability::{Complex64, SpeedRange, eigenvalues_of};

/// The eight gains of K, named as BicycleParameters names them:
/// `kTphi_phi` is the lean torque's gain on the lean angle, `kTdel_deld`
/// the steer torque's gain on the steer rate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(into = "GainsByName")]
pub struct Gains {
    /// Row 0: T_φ's gains on (φ, δ, φ̇, δ̇); row 1: T_δ's.
    pub k: Matrix2x4<f64>,
}

impl Gains {
    /// The gains' names in BicycleParameters, row by row.
    pub const NAMES: [&'static str; 8] = [
        "kTphi_phi",
        "kTphi_del",
        "kTphi_phid",
        "kTphi_deld",
        "kTdel_phi",
        "kTdel_del",
        "kTdel_phid",
        "kTdel_deld",
    ];

    /// The gains in the order of [`Gains::NAMES`].
    pub fn new(values: [f64; 8]) -> Gains {
        Gains {
            k: Matrix2x4::from_row_slice(&values),
        }
    }

    /// The gains in the order of [`Gains::NAMES`].
    pub fn to_array(&self) -> [f64; 8] {
        std::array::from_fn(|i| self.k[(i / 4, i % 4)])
    }

    /// The gain named `name` (one of [`Gains::NAMES`]).
    pub fn get(&self, name: &str) -> Option<f64> {
        let i = Self::NAMES.iter().position(|&n| n == name)?;
        Some(self.to_array()[i])
    }
}

/// [`Gains`] as JSON: each gain by its name.
#[derive(Serialize)]
struct GainsByName(std::collections::BTreeMap<&'static str, f64>);

impl From<Gains> for GainsByName {
    fn from(g: Gains) -> Self {
        GainsByName(Gains::NAMES.into_iter().zip(g.to_array()).collect())
    }
}

impl fmt::Display for Gains {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let all: Vec<String> = Gains::NAMES
            .iter()
            .zip(self.to_array())
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        f.write_str(&all.join(", "))
    }
}

/// A bicycle under the state feedback u = −K x: see the module
/// documentation.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoop {
    pub bicycle: Bicycle,
    pub gains: Gains,
    /// `a[k][j]`: the coefficient of s^k v^j of the characteristic polynomial.
    a: [[f64; 5]; 5],
}

impl Bicycle {
    /// This bicycle under the state feedback u = −K x.
    pub fn closed_loop(&self, gains: Gains) -> ClosedLoop {
        let mut closed = ClosedLoop {
            bicycle: self.clone(),
            gains,
            a: [[0.0; 5]; 5],
        };
        // det(M s² + (v C1 + K_d) s + g K0 + v² K2 + K_p), as any linear
        // model's.
        let a = closed.linear_model().characteristic();
        closed.a = std::array::from_fn(|k| std::array::from_fn(|j| a[k][j]));
        closed
    }
}

impl ClosedLoop {
    /// `a[k][j]`, the coefficient of s^k v^j of the closed loop's
    /// characteristic polynomial.
    pub fn characteristic(&self) -> [[f64; 5]; 5] {
        self.a
    }

    /// The coefficients [a0, …, a4] of the characteristic polynomial at
    /// speed `v`.
    pub fn characteristic_at(&self, v: f64) -> [f64; 5] {
        self.a.map(|a| horner(&a, v))
    }

    /// The four eigenvalues at speed `v`, sorted and conjugated as
    /// [`Bicycle::eigenvalues`] sorts them (the same quartic solver).
    pub fn eigenvalues(&self, v: f64) -> [Complex64; 4] {
        eigenvalues_of(&self.a, v)
    }

    /// The speed ranges in [0, `v_max`] where every eigenvalue has a
    /// negative real part, as [`Bicycle::stable_speeds`] gives them.
    pub fn stable_speeds(&self, v_max: f64) -> Vec<SpeedRange> {
        let a: Vec<Poly> = self.a.iter().map(|row| Poly(row.to_vec())).collect();
        crate::linear::stable_ranges(&a, v_max, |v| {
            self.eigenvalues(v).iter().all(|z| z.re < 0.0)
        })
    }

    /// The closed loop's state space at speed `v`: (A − B K, B), with A
    /// and B of [`Bicycle::state_space`].
    pub fn state_space(&self, v: f64) -> Result<(Matrix4<f64>, Matrix4x2<f64>), SingularMass> {
        let (a, b) = self.bicycle.state_space(v)?;
        Ok((a - b * self.gains.k, b))
    }
}
