//! Closed-form linearized equations of motion of the Whipple bicycle.
//!
//! The benchmark of Meijaard, Papadopoulos, Ruina & Schwab (2007),
//! *Linearized dynamics equations for the balance and steer of a bicycle:
//! a benchmark and review*, Proc. R. Soc. A 463, 1955–1982:
//!
//! M q̈ + v C1 q̇ + (g K0 + v² K2) q = f, with q = (φ, δ) and f = (T_φ, T_δ).
//!
//! Every entry was derived symbolically from the paper's Appendix B by
//! whipple's `derive` tool and is proven equal to its Appendix A. The
//! modules [`closed_forms`] and the [`Parameters`] struct are generated
//! (`cargo run -p derive`); this file only gives them types: [`Canonical`]
//! and two methods on [`Parameters`]. The same closed forms are in C
//! (`c/whipple.h`, `c/whipple.c`) and LaTeX (`tex/whipple.tex`) beside this
//! crate's sources.
//!
//! [`nonlinear`] has the full nonlinear equations of motion (no
//! small-angle truncation), derived from the four rigid bodies and proven,
//! linearized, equal to the same Appendix A: the front contact, the pitch,
//! the state rate and the energy.
//!
//! The analysis on top of them (eigenvalues, weave and capsize speeds,
//! self-stable ranges, parameter files, plots) is the `whipple` crate.
//!
//! ```
//! use whipple_generated::{Canonical, Parameters};
//! let p = Parameters::benchmark();
//! let k: Canonical = p.canonical();
//! assert!((k.m[(0, 0)] - 80.81722).abs() < 1e-12);
//! ```

// The only unsafe code calls the vectorized closed forms compiled for
// AVX2 or AVX-512 once the processor is known to have them.
#![deny(unsafe_code)]

pub mod closed_forms;
pub mod lanes;
pub mod nonlinear;
mod parameters;
mod principal;
mod real;
mod rider_lean;
mod rider_lean_nonlinear;

pub use closed_forms::Intermediates;
pub use nalgebra;
pub use parameters::{ByParameter, Parameter, ParameterLanes, Parameters, UnknownParameter};
pub use principal::Principal;
pub use real::Real;
pub use rider_lean::{RiderLean, RiderLeanCanonical};
pub use rider_lean_nonlinear::{
    RIDER_LEAN_STATE_LEN, RIDER_LEAN_STATE_OPERATIONS, RiderLeanDynamics, RiderLeanState,
};

use nalgebra::Matrix2;

/// The four matrices of the linearized equations of motion (5.3), rows
/// (lean, steer) and columns (φ, δ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Canonical {
    /// Mass matrix M, (A.20).
    pub m: Matrix2<f64>,
    /// Velocity-dependent damping-like matrix C1, (A.26); multiplied by v.
    pub c1: Matrix2<f64>,
    /// Gravity-dependent stiffness matrix K0, (A.22); multiplied by g.
    pub k0: Matrix2<f64>,
    /// Velocity-dependent stiffness matrix K2, (A.24); multiplied by v².
    pub k2: Matrix2<f64>,
}

impl Parameters {
    /// M, C1, K0 and K2 of this bicycle. Inlined into the caller's crate,
    /// like the program it runs.
    #[inline]
    pub fn canonical(&self) -> Canonical {
        let [m, c1, k0, k2] =
            closed_forms::canonical(self).map(|[a, b, c, d]| Matrix2::new(a, b, c, d));
        Canonical { m, c1, k0, k2 }
    }

    /// The inertia of the forward-speed equation (5.2),
    /// [r_R² m_T + I_Ryy + (r_R/r_F)² I_Fyy] θ̈_R = T_θR.
    #[inline]
    pub fn forward_inertia(&self) -> f64 {
        closed_forms::forward_inertia(self)
    }
}
