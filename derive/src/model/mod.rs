//! The model: Table 1's parameters ([`parameters`]) and Appendix A's
//! intermediate quantities ([`intermediates`]), the one table of each that
//! every listing (symbols, Rust and C structs, the LaTeX notation) is
//! made from.

pub mod intermediates;
pub mod parameters;
