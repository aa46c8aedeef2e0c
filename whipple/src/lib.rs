//! Stability of the Whipple bicycle from its derived closed forms.
//!
//! The linearized equations of motion of Meijaard, Papadopoulos, Ruina &
//! Schwab (2007), M q̈ + v C1 q̇ + (g K0 + v² K2) q = f, come from
//! [`whipple_generated`] (re-exported here as [`generated`]), whose closed
//! forms whipple's `derive` tool derived symbolically and proved equal to
//! the paper's Appendix A. This crate is the hand-written analysis on top:
//!
//! * [`Bicycle`]: a parameter set with its uncertainties and where it came
//!   from, read from BicycleParameters' text and YAML files ([`files`]) and
//!   checked against the physical rules;
//! * eigenvalues, the weave, capsize and double-root speeds, self-stable
//!   speed ranges and mode labels ([`stability`]);
//! * exact sensitivities, uncertainty and design ([`sensitivity`],
//!   [`design`]), state space and transfer functions ([`control`]);
//! * the full nonlinear equations and their simulation, the paper's
//!   Figure 4 ([`nonlinear`]);
//! * Figures 3 and 4 of the paper, Bode diagrams and tornado charts
//!   ([`plot`]);
//! * the tolerances all of this uses ([`tolerances`]).
//!
//! The `whipple` command (`cargo install --path whipple`) runs the same
//! analysis on a file: `whipple analyze bike.txt`.
//!
//! ```
//! use whipple::Bicycle;
//! let bike = Bicycle::benchmark();
//! let v_w = bike.weave_speed().unwrap();
//! let v_c = bike.capsize_speed().unwrap();
//! assert!((v_w - 4.29238253634110).abs() < 1e-12);
//! let ranges = bike.stable_speeds(10.0);
//! assert_eq!((ranges[0].low, ranges[0].high), (v_w, v_c));
//! ```

#![forbid(unsafe_code)]

mod bicycle;
#[cfg(feature = "cli")]
pub mod command;
pub mod control;
pub mod design;
pub mod feedback;
pub mod files;
pub mod interval;
mod json;
#[cfg(feature = "cli")]
pub mod lab;
pub mod linear;
pub mod nonlinear;
#[cfg(feature = "plot")]
pub mod plot;
mod poly;
pub mod progress;
pub mod proof;
mod quartic;
pub mod report;
pub mod roots;
pub mod sensitivity;
pub mod stability;
pub mod tolerances;
pub mod turn;

pub use bicycle::Bicycle;
pub use control::{
    FrequencyResponse, Input, Output, SingularMass, SteerControllability, TransferFunction,
};
pub use feedback::{ClosedLoop, Gains};
pub use files::{ErrorKind, ParameterError, ParameterWarning, Validation};
pub use linear::{Crossing, LinearModel};
pub use progress::Progress;
pub use sensitivity::{SpeedGradients, Undifferentiable};
pub use stability::{
    Complex64, DoubleRoot, DoubleRootKind, Mode, SpeedRange, SweepPoint, stable_speeds_many,
};
pub use turn::{HandlingCurve, HandsFreeAt, SteadyTurn, TurnError};
pub use whipple_generated as generated;
pub use whipple_generated::{
    ByParameter, Canonical, Intermediates, Parameter, Parameters, Principal, RiderLean,
    RiderLeanCanonical, UnknownParameter, closed_forms, nalgebra,
};
