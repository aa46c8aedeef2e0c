//! Simplification of each entry to a compact closed form.
//!
//! The entries come out of the elimination fully expanded in the
//! parameters and the intermediate quantities. Two moves make them compact:
//!
//! 1. Recognising intermediate quantities: each definition of Appendix A
//!    that is linear in one of its symbols gives a rewrite (μ = c cos λ / w
//!    gives c → μ w / cos λ; S_A = m_A u_A + μ m_T x_T gives
//!    u_A → (S_A − μ m_T x_T) / m_A). A rewrite is kept when it makes the
//!    entry cheaper; this repeats until none does.
//! 2. Choosing between the expanded sum and the factored form, whichever
//!    costs fewer floating-point operations.
//!
//! Every move is an identity, so the result is exactly equal to the input;
//! the tests prove it against Appendix A.

use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};

use crate::model::symbols::symbols;

/// The longest right-hand side a rewrite may have, in operations.
const MAX_REWRITE_COST: usize = 6;

/// A rewrite `from → to` that follows from one definition.
#[derive(Debug, Clone)]
pub struct Rewrite {
    pub from: Symbol,
    pub to: Atom,
}

/// All rewrites the definitions give: for a definition I = D and a symbol
/// s in which D is linear, s → (I − D|ₛ₌₀) / (∂D/∂s).
pub fn rewrites(defs: &[(Symbol, Atom)]) -> Vec<Rewrite> {
    let s = symbols();
    let mut out = Vec::new();
    for (quantity, def) in defs {
        let def = def.expand();
        let mut inside: Vec<Symbol> = def
            .get_all_symbols(false)
            .into_iter()
            .filter(|&x| s.is_parameter(x) || s.is_intermediate(x))
            .collect();
        // HashSet order is not stable: sort by creation order.
        inside.sort_by_key(|x| x.get_id());
        for x in inside {
            let slope = def.derivative(x).expand();
            if slope.is_zero() || slope.contains_symbol(x) {
                continue;
            }
            let rest = def.replace(Atom::var(x)).with(Atom::num(0));
            let to = ((Atom::var(*quantity) - rest) / slope).expand();
            // A rewrite into a long expression never shortens an entry;
            // leaving those out keeps the search small.
            if cost(&to) <= MAX_REWRITE_COST {
                out.push(Rewrite { from: x, to });
            }
        }
    }
    out
}

/// The compact closed form of one entry.
pub fn simplify(entry: &Atom, rewrites: &[Rewrite]) -> Atom {
    let mut best = compact(&entry.expand());
    loop {
        let improved = rewrites
            .iter()
            .filter(|r| best.contains_symbol(r.from))
            .map(|r| compact(&best.replace(Atom::var(r.from)).with(r.to.clone()).expand()))
            .filter(|candidate| cost(candidate) < cost(&best))
            .min_by_key(cost);
        match improved {
            Some(better) => best = better,
            None => return absorb_sign(best),
        }
    }
}

/// −(a − b)·x reads better as (b − a)·x: a product with the factor −1 and
/// exactly one sum takes the sign into the sum. The cost is the same.
fn absorb_sign(e: Atom) -> Atom {
    let AtomView::Mul(m) = e.as_view() else {
        return e;
    };
    let minus_one = Atom::num(-1);
    let factors: Vec<AtomView> = m.iter().collect();
    let sums: Vec<usize> = (0..factors.len())
        .filter(|&i| matches!(factors[i], AtomView::Add(_)))
        .collect();
    if !factors.contains(&minus_one.as_view()) || sums.len() != 1 {
        return e;
    }
    factors
        .iter()
        .enumerate()
        .filter(|(_, f)| **f != minus_one.as_view())
        .fold(Atom::num(1), |acc, (i, f)| {
            if i == sums[0] {
                acc * (-f.to_owned()).expand()
            } else {
                acc * f.to_owned()
            }
        })
}

/// The cheapest of the expanded, the factored and the Horner form of `e`
/// (ties go to the earlier form).
fn compact(e: &Atom) -> Atom {
    let expanded = e.expand();
    if expanded.is_zero() {
        return expanded;
    }
    let factored = expanded.factor();
    let horner = expanded.collect_horner::<Symbol>(None);
    [expanded, factored, horner]
        .into_iter()
        .min_by_key(cost)
        .expect("three candidates")
}

/// Floating-point operations to evaluate `e` the way the emitters print
/// it: sin λ and cos λ are computed once beforehand, a sign is folded into
/// a subtraction, and the negative powers of a product form one division.
pub fn cost(e: &Atom) -> usize {
    fn is_trig_of_lambda(a: AtomView) -> bool {
        let AtomView::Fun(f) = a else { return false };
        (f.get_symbol() == Symbol::SIN || f.get_symbol() == Symbol::COS)
            && f.get_nargs() == 1
            && f.iter().next() == Some(Atom::var(symbols().lambda).as_view())
    }
    fn integer_exponent(a: AtomView) -> Option<(AtomView, i64)> {
        let AtomView::Pow(p) = a else { return None };
        let (base, exp) = p.get_base_exp();
        i64::try_from(exp).ok().map(|n| (base, n))
    }
    fn walk(a: AtomView) -> usize {
        match a {
            AtomView::Num(_) | AtomView::Var(_) => 0,
            _ if is_trig_of_lambda(a) => 0,
            AtomView::Fun(f) => 1 + f.iter().map(walk).sum::<usize>(),
            AtomView::Pow(_) => match integer_exponent(a) {
                Some((base, n)) => {
                    walk(base) + (n.unsigned_abs() as usize).saturating_sub(1) + usize::from(n < 0)
                }
                None => {
                    let AtomView::Pow(p) = a else { unreachable!() };
                    let (base, exp) = p.get_base_exp();
                    1 + walk(base) + walk(exp)
                }
            },
            AtomView::Mul(m) => {
                let (mut up, mut down, mut inner) = (0usize, 0usize, 0usize);
                for f in m.iter() {
                    match (f, integer_exponent(f)) {
                        (AtomView::Num(_), _) => {
                            let unit = f == Atom::num(1).as_view() || f == Atom::num(-1).as_view();
                            up += usize::from(!unit);
                        }
                        (_, Some((base, n))) if n < 0 => {
                            down += 1;
                            inner += walk(base) + (n.unsigned_abs() as usize) - 1;
                        }
                        _ => {
                            up += 1;
                            inner += walk(f);
                        }
                    }
                }
                inner + up.saturating_sub(1) + down
            }
            AtomView::Add(s) => s.iter().map(walk).sum::<usize>() + s.get_nargs() - 1,
        }
    }
    walk(e.as_view())
}
