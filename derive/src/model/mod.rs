//! The model: Table 1's parameters ([`parameters`]), Appendix A's
//! intermediate quantities ([`intermediates`]), the nonlinear state
//! ([`state`]) — the one table of each that every listing (symbols, Rust
//! and C structs, the LaTeX notation) and every route is made from — and
//! the one symbol table over them ([`symbols`]).

pub mod definitions;
pub mod intermediates;
pub mod parameters;
pub mod state;
pub mod symbols;
