//! The Appendix-B route: the angular-momentum balances (B.1)–(B.3) as the
//! paper states them ([`balances`]), the no-slip constraints (B.4)–(B.5)
//! and the (B.6)–(B.7) derived from them ([`constraints`]), and the
//! elimination of F_Fy, ψ and y_P down to the canonical form (5.3)
//! ([`elimination`]).

pub mod balances;
pub mod constraints;
pub mod elimination;
