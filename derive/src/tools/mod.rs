//! The shared tools of every route: algebra helpers over symbolica
//! ([`algebra`]), 3-vectors and matrices of expressions ([`vector`]), the
//! one thread symbolica runs on ([`worker`]), and the atomic writing and
//! freshness check of the generated files ([`output`]).

pub mod algebra;
pub mod output;
pub mod timing;
pub mod vector;
pub mod worker;
