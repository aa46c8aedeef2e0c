//! The closed forms that are emitted: the Appendix-B route run to the
//! canonical form (5.3), its entries simplified to compact closed forms
//! ([`simplify`]), and the characteristic polynomial and capsize speed
//! computed from them ([`characteristic`]).

pub mod characteristic;
pub mod programs;
pub mod simplify;

use symbolica::atom::{Atom, AtomCore, Symbol};

use crate::appendix_b::{constraints, elimination};
use crate::bodies;
use crate::model::definitions;
use crate::model::intermediates::INTERMEDIATES;

/// Everything the derivation produces, ready for the emitters.
#[derive(Debug, Clone)]
pub struct Derivation {
    /// Appendix A's intermediate quantities, (A.1)–(A.19).
    pub definitions: Vec<(Symbol, Atom)>,
    /// The same quantities as the generated code computes them: each by
    /// its definition, except those in [`EXPANDED`], computed from their
    /// expansion in the parameters.
    pub evaluated: Vec<(Symbol, Atom)>,
    /// The entries of M, C1, K0, K2 as they come out of the elimination.
    pub raw: crate::canonical::Canonical,
    /// The same entries simplified to compact closed forms.
    pub simplified: crate::canonical::Canonical,
    /// The characteristic polynomial (6.5) and the capsize speed.
    pub characteristic: characteristic::Characteristic,
    /// The rear-frame pitch θ_B to second order in φ and δ, from the
    /// four-body geometry of [`bodies`], simplified like the entries.
    pub pitch: Atom,
}

/// Intermediates whose definition loses digits in floating point, so the
/// code computes their expansion in the parameters instead, in which the
/// terms that cancel have cancelled exactly. S_A = m_A u_A + μ m_T x_T goes
/// through u_A = (x_A − w − c) cos λ − z_A sin λ, and x_A − w cancels when
/// the front assembly's mass is mostly the front wheel's (its centre of
/// mass then lies near x = w): 6e-13 of S_A's sensitivity to the
/// parameters on random bicycles, where the expansion
/// ((x_H − w − c) m_H − c m_F) cos λ − (z_H m_H − r_F m_F) sin λ + μ(...)
/// has no such loss.
pub const EXPANDED: [&str; 1] = ["S_A"];

/// [`EXPANDED`]'s quantities in the parameters (and sin λ, cos λ), their
/// rational parts cancelled, then simplified; every other definition as it
/// is.
fn evaluated(definitions: &[(Symbol, Atom)]) -> Vec<(Symbol, Atom)> {
    let s = crate::model::symbols::symbols();
    definitions
        .iter()
        .map(|(sym, def)| {
            let name = INTERMEDIATES[s
                .intermediates
                .iter()
                .position(|x| x == sym)
                .expect("an intermediate")]
            .symbol;
            if !EXPANDED.contains(&name) {
                return (*sym, def.clone());
            }
            let expanded = definitions::in_parameters(def, definitions)
                .together()
                .expand();
            (*sym, simplify::simplify(&expanded, &[]))
        })
        .collect()
}

/// Runs the whole derivation. Call on the symbolica worker
/// ([`crate::tools::worker::sym`]).
pub fn derive() -> Result<Derivation, String> {
    let definitions = definitions::definitions()?;
    let evaluated = evaluated(&definitions);
    let kinematics = constraints::derive()?;
    let equations = elimination::eliminate(&kinematics)?;
    let raw = elimination::collect(&equations)?;
    let rewrites = simplify::rewrites(&definitions);
    let simplified = crate::canonical::Canonical {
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
        evaluated,
        raw,
        simplified,
        characteristic,
        pitch,
    })
}
