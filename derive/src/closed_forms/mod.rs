//! The closed forms that are emitted: the Appendix-B route run to the
//! canonical form (5.3), its entries simplified to compact closed forms
//! ([`simplify`]), and the characteristic polynomial and capsize speed
//! computed from them ([`characteristic`]).

pub mod characteristic;
pub mod simplify;

use symbolica::atom::{Atom, Symbol};

use crate::appendix_b::{constraints, elimination};
use crate::bodies;
use crate::model::intermediates;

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

/// Runs the whole derivation. Call on the symbolica worker
/// ([`crate::tools::worker::sym`]).
pub fn derive() -> Result<Derivation, String> {
    let definitions = intermediates::definitions()?;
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
