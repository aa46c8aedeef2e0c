//! [`Real`]: the numbers the generic programs
//! ([`crate::nonlinear::equilibrium_in`],
//! [`crate::nonlinear::contact_height_in`]) compute with. `f64` is one;
//! the `whipple` crate's intervals, which prove the hands-free turns
//! complete, are another.
//!
//! Written by hand (it is not derived).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// A number type the generic programs can run on: arithmetic, numbers
/// and parameters converted from `f64`, and the three functions the
/// programs call.
pub trait Real:
    Copy
    + From<f64>
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    /// The sine and the cosine.
    fn sin_cos(self) -> (Self, Self);
    /// The square root.
    fn sqrt(self) -> Self;
    /// The `n`-th power (the programs take squares and cubes).
    fn powi(self, n: i32) -> Self;
}

impl Real for f64 {
    #[inline]
    fn sin_cos(self) -> (f64, f64) {
        f64::sin_cos(self)
    }

    #[inline]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }

    #[inline]
    fn powi(self, n: i32) -> f64 {
        f64::powi(self, n)
    }
}
