//! The shared tools of both derivations: the one symbol table
//! ([`symbols`]), algebra helpers over symbolica ([`algebra`]), the one
//! thread symbolica runs on ([`worker`]), and the atomic writing and
//! freshness check of the generated files ([`output`]).

pub mod algebra;
pub mod output;
pub mod symbols;
pub mod worker;
