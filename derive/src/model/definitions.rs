//! Appendix A's intermediate quantities as expressions: each definition
//! parsed ([`definitions`]), and any expression written out in the
//! parameters alone ([`in_parameters`]).

use std::collections::HashMap;

use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};

use crate::model::intermediates::{INTERMEDIATES, Intermediate};
use crate::model::symbols::{expr, symbols};

/// The intermediate quantities with their definitions parsed, in order.
pub fn definitions() -> Result<Vec<(Symbol, Atom)>, String> {
    let s = symbols();
    INTERMEDIATES
        .iter()
        .zip(&s.intermediates)
        .map(|(q, &sym)| {
            expr(q.definition)
                .map(|d| (sym, d))
                .map_err(|e| named(q, e))
        })
        .collect()
}

/// An error about quantity `q`, named by its equation and symbol.
fn named(q: &Intermediate, e: impl std::fmt::Display) -> String {
    format!("({}) {}: {e}", q.equation, q.symbol)
}

/// Replaces every intermediate quantity in `e` by its definition,
/// recursively, leaving an expression of the parameters only.
pub fn in_parameters(e: &Atom, defs: &[(Symbol, Atom)]) -> Atom {
    InParameters::new(defs.iter().map(|(s, d)| (*s, d))).of(e)
}

/// The definitions (of Appendix A's quantities, or a program's
/// statements), each written in the parameters once, in order (later
/// quantities depend on earlier ones only): rewrites any number of
/// expressions in one pass each.
#[derive(Debug, Clone)]
pub struct InParameters(HashMap<Symbol, Atom>);

impl InParameters {
    pub fn new<'a>(defs: impl IntoIterator<Item = (Symbol, &'a Atom)>) -> InParameters {
        let mut values = InParameters(HashMap::new());
        for (sym, def) in defs {
            let value = values.of(def);
            values.0.insert(sym, value);
        }
        values
    }

    /// `e` with every quantity replaced by its definition in the
    /// parameters.
    pub fn of(&self, e: &Atom) -> Atom {
        e.replace_map(|a, _, out| {
            if let AtomView::Var(v) = a
                && let Some(value) = self.0.get(&v.get_symbol())
            {
                **out = value.clone();
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::named;
    use crate::model::intermediates::INTERMEDIATES;

    #[test]
    fn errors_name_the_equation_and_the_quantity() {
        let q = &INTERMEDIATES[0];
        assert_eq!(
            named(q, "not an expression"),
            format!("({}) {}: not an expression", q.equation, q.symbol)
        );
        assert!(!named(q, "x").contains('$'));
    }
}
