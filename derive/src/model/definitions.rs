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
/// recursively, leaving an expression of the parameters only. Each
/// definition is written in the parameters once, in order (later
/// quantities depend on earlier ones only), and `e` is then rewritten in
/// one pass.
pub fn in_parameters(e: &Atom, defs: &[(Symbol, Atom)]) -> Atom {
    let mut values: HashMap<Symbol, Atom> = HashMap::with_capacity(defs.len());
    let substitute = |e: &Atom, values: &HashMap<Symbol, Atom>| {
        e.replace_map(|a, _, out| {
            if let AtomView::Var(v) = a
                && let Some(value) = values.get(&v.get_symbol())
            {
                **out = value.clone();
            }
        })
    };
    for (sym, def) in defs {
        let value = substitute(def, &values);
        values.insert(*sym, value);
    }
    substitute(e, &values)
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
