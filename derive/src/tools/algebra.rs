//! Small symbolic tools the derivation is built from: the total time
//! derivative, solving a linear equation, and reading off a coefficient.

use symbolica::atom::{Atom, AtomCore, Symbol};

use crate::model::symbols::symbols;

/// The chains (q, q̇, q̈) of the generalized coordinates that vary in time.
/// Forward speed v and all parameters are constant.
fn chains() -> [[Symbol; 3]; 4] {
    let s = symbols();
    [s.phi, s.delta, s.psi, s.y_p]
}

/// Total time derivative of `e`, by the chain rule over the time derivatives of the kinematic symbols.
/// Fails when `e` already holds a second derivative (it would need a third).
pub fn d_dt(e: &Atom) -> Result<Atom, String> {
    for [_, _, q_dd] in chains() {
        if e.contains_symbol(q_dd) {
            return Err(format!(
                "cannot differentiate `{e}` in time: it holds the second derivative `{}`",
                q_dd.get_stripped_name()
            ));
        }
    }
    let rates: Vec<(Symbol, Atom)> = chains()
        .into_iter()
        .flat_map(|[q, q_d, q_dd]| [(q, Atom::var(q_d)), (q_d, Atom::var(q_dd))])
        .collect();
    Ok(chain_rule(e, &rates).expand())
}

/// Total time derivative of `e` by the chain rule over `rates`, each a
/// time-varying symbol with its rate; every other symbol is constant.
pub fn chain_rule(e: &Atom, rates: &[(Symbol, Atom)]) -> Atom {
    let mut out = Atom::num(0);
    for (x, rate) in rates {
        if e.contains_symbol(*x) {
            out += e.derivative(*x) * rate;
        }
    }
    out
}

/// Solves `e = 0` for `x`, which must appear linearly in `e`.
pub fn solve_linear(e: &Atom, x: Symbol) -> Result<Atom, String> {
    let e = e.expand();
    let a = e.derivative(x).expand();
    if a.is_zero() || a.contains_symbol(x) {
        return Err(format!(
            "`{}` does not appear linearly in `{e}`",
            x.get_stripped_name()
        ));
    }
    let b = e.replace(Atom::var(x)).with(Atom::num(0));
    Ok((-b / a).together().expand())
}

/// The coefficient of the monomial `key` (a product of symbols) in the
/// expanded `e`. `e` must already be expanded.
pub fn coefficient(e: &Atom, key: &Atom) -> Atom {
    e.coefficient(key.as_view()).expand()
}
