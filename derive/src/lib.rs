//! whipple's build-time tool: derives the linearized equations of motion of
//! the Whipple bicycle (Meijaard et al. 2007, Appendix B) symbolically and
//! emits their closed forms as Rust, C and LaTeX.
//!
//! The modules follow the derivation: [`params`] and [`model`] (Table 1 and
//! Appendix A's intermediate quantities), [`balances`] (B.1)–(B.3),
//! [`constraints`] (B.4)–(B.7), [`elimination`] (to the canonical form
//! (5.3)), [`simplify`], then [`emit`] for the three target languages and
//! [`output`] for writing or checking the files.
//!
//! [`bodies`] is the second, independent derivation, from the four rigid
//! bodies by Kane's method; [`verify`] proves both equal to each other and
//! to Appendix A ([`appendix_a`]).
//!
//! All symbolica work must run on one thread: call [`sym`].

pub mod algebra;
pub mod appendix_a;
pub mod balances;
pub mod bodies;
pub mod characteristic;
pub mod constraints;
pub mod elimination;
pub mod emit;
pub mod model;
pub mod output;
pub mod params;
pub mod simplify;
pub mod verify;
mod worker;

pub use symbolica;
pub use worker::sym;

use symbolica::atom::{Atom, Symbol};

/// Everything the derivation produces, ready for the emitters.
#[derive(Debug, Clone)]
pub struct Derivation {
    /// Appendix A's intermediate quantities, (A.1)–(A.19).
    pub definitions: Vec<(Symbol, Atom)>,
    /// The entries of M, C1, K0, K2 as they come out of the elimination.
    pub raw: elimination::Canonical,
    /// The same entries simplified to compact closed forms.
    pub simplified: elimination::Canonical,
    /// The characteristic polynomial (6.5) and the capsize speed.
    pub characteristic: characteristic::Characteristic,
    /// The rear-frame pitch θ_B to second order in φ and δ, from the
    /// four-body geometry of [`bodies`], simplified like the entries.
    pub pitch: Atom,
}

/// Runs the whole derivation. Call on the symbolica worker ([`sym`]).
pub fn derive() -> Result<Derivation, String> {
    let definitions = model::definitions()?;
    let kinematics = constraints::derive()?;
    let equations = elimination::eliminate(&kinematics)?;
    let raw = elimination::collect(&equations)?;
    let rewrites = simplify::rewrites(&definitions);
    let simplified = elimination::Canonical {
        entries: raw
            .entries
            .clone()
            .map(|row| row.map(|e| simplify::simplify(&e, &rewrites))),
        forward_inertia: simplify::simplify(&raw.forward_inertia, &rewrites),
    };
    let characteristic = characteristic::derive(&simplified)?;
    let pitch = simplify::simplify(&bodies::pitch()?, &rewrites);
    Ok(Derivation {
        definitions,
        raw,
        simplified,
        characteristic,
        pitch,
    })
}

/// Derives and renders every generated file. Safe to call from any thread.
pub fn generate() -> Result<Vec<emit::File>, String> {
    sym(|| emit::render(&derive()?))
}
