//! The linear closed forms as the straight-line programs the generated
//! code runs: `canonical()` and `characteristic()` lowered from the
//! derivation ([`lowered`]), and their gradients with respect to every
//! parameter ([`gradients`]); [`Programs`] holds all four for the
//! emitters and the proofs.

use symbolica::atom::Atom;

use super::Derivation;
use crate::canonical::MATRICES;
use crate::model::intermediates::INTERMEDIATES;
use crate::model::parameters::PARAMETERS;
use crate::model::symbols::parameter_field;
use crate::program::Program;

/// The four programs of the linear closed forms.
#[derive(Debug, Clone)]
pub struct Programs {
    /// The 16 entries of M, C1, K0, K2, row-major in the order of
    /// [`MATRICES`].
    pub canonical: Program,
    /// The 25 a_kj, row-major.
    pub characteristic: Program,
    /// ∂/∂p of each, p in the order of Table 1.
    pub canonical_gradient: Program,
    pub characteristic_gradient: Program,
}

impl Programs {
    /// Lowers the derivation's closed forms and their gradients.
    pub fn of(d: &Derivation) -> Result<Programs, String> {
        use crate::tools::timing::phase;
        let (canonical, characteristic) =
            phase("lowering canonical(), characteristic()", || lowered(d))?;
        let (canonical_gradient, characteristic_gradient) =
            phase("the gradients, derived and lowered", || {
                gradients(&canonical, &characteristic)
            })?;
        Ok(Programs {
            canonical,
            characteristic,
            canonical_gradient,
            characteristic_gradient,
        })
    }
}

/// The straight-line programs of `canonical()` (its outputs the 16
/// entries, row-major) and `characteristic()` (the 25 a_kj, row-major).
pub fn lowered(d: &Derivation) -> Result<(Program, Program), String> {
    let syms = crate::model::symbols::symbols();
    let mut definitions: Vec<(symbolica::atom::Symbol, String, Atom)> = INTERMEDIATES
        .iter()
        .zip(&d.evaluated)
        .map(|(q, (sym, code))| (*sym, q.field.to_string(), code.clone()))
        .collect();
    let mut entries = Vec::new();
    for (m, matrix) in MATRICES.iter().enumerate() {
        for k in 0..4 {
            let e = &d.simplified.entries[m][k];
            let sym = syms.entries[m][k];
            // An entry equal to an earlier one is that one.
            let earlier = entries
                .iter()
                .position(|(_, v): &(Atom, Atom)| v == e)
                .map(|i| entries[i].0.clone());
            entries.push((
                if e.is_zero() {
                    Atom::num(0)
                } else {
                    earlier.unwrap_or_else(|| Atom::var(sym))
                },
                e.clone(),
            ));
            definitions.push((sym, matrix.entry_name(k), e.clone()));
        }
    }
    let canonical: Vec<Atom> = entries.into_iter().map(|(out, _)| out).collect();
    let characteristic: Vec<Atom> = d
        .characteristic
        .evaluated
        .iter()
        .flatten()
        .cloned()
        .collect();
    Ok((
        Program::lower(&definitions, &canonical, &parameter_field)
            .map_err(|e| format!("canonical(): {e}"))?,
        Program::lower(&definitions, &characteristic, &parameter_field)
            .map_err(|e| format!("characteristic(): {e}"))?,
    ))
}

/// The gradients of [`lowered`]'s programs with respect to every
/// parameter: outputs ∂/∂p of each output, p in the order of Table 1.
pub fn gradients(
    canonical: &Program,
    characteristic: &Program,
) -> Result<(Program, Program), String> {
    let syms = crate::model::symbols::symbols();
    let wrt: Vec<(symbolica::atom::Symbol, String)> = syms
        .parameters
        .iter()
        .zip(PARAMETERS.iter())
        .map(|(s, q)| (*s, q.field.to_string()))
        .collect();
    Ok((
        canonical
            .gradient(&wrt, &parameter_field)
            .map_err(|e| format!("canonical_gradient(): {e}"))?,
        characteristic
            .gradient(&wrt, &parameter_field)
            .map_err(|e| format!("characteristic_gradient(): {e}"))?,
    ))
}
