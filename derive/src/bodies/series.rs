//! Truncated power series in the small quantities of the linearization.
//!
//! Linearizing about upright straight running is an expansion in the
//! lateral motion: lean φ, steer δ, yaw ψ, their rates and accelerations,
//! the lateral speed of P and the perturbing forces are small (degree 1);
//! the rear-frame pitch θ_B is of degree 2, because the front wheel only
//! leaves the ground to second order in φ and δ. Forward speed, the wheel
//! spin rates and the parameters are of degree 0. Every expression is kept
//! expanded and truncated at the degree the next step needs.
//!
//! The steer axis tilt enters through the symbols s = sin λ and c = cos λ;
//! each truncation reduces c² to 1 − s², which keeps every result in the
//! normal form modulo s² + c² = 1 (at most linear in c).

use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};

use crate::tools::vector::{self as vec, Matrix, Vector};

/// The grading of the small quantities and the trigonometric reduction.
#[derive(Debug, Clone)]
pub struct Series {
    weights: Vec<(Symbol, u32)>,
    sin: Symbol,
    cos: Symbol,
}

impl Series {
    /// `weights` gives each small symbol its degree; every other symbol has
    /// degree 0. `sin` and `cos` stand for sin λ and cos λ.
    pub fn new(weights: Vec<(Symbol, u32)>, sin: Symbol, cos: Symbol) -> Self {
        Series { weights, sin, cos }
    }

    fn weight(&self, s: Symbol) -> u32 {
        self.weights
            .iter()
            .find(|(x, _)| *x == s)
            .map_or(0, |&(_, w)| w)
    }

    /// Whether `a` holds no small symbol.
    fn is_order_one(&self, a: AtomView) -> bool {
        match a {
            AtomView::Num(_) => true,
            AtomView::Var(v) => self.weight(v.get_symbol()) == 0,
            AtomView::Fun(f) => f.iter().all(|x| self.is_order_one(x)),
            AtomView::Add(s) => s.iter().all(|x| self.is_order_one(x)),
            AtomView::Mul(m) => m.iter().all(|x| self.is_order_one(x)),
            AtomView::Pow(p) => {
                let (base, exp) = p.get_base_exp();
                self.is_order_one(base) && self.is_order_one(exp)
            }
        }
    }

    /// The degree of one term of an expanded expression.
    fn degree(&self, term: AtomView) -> Result<u32, String> {
        if self.is_order_one(term) {
            return Ok(0);
        }
        match term {
            AtomView::Var(v) => Ok(self.weight(v.get_symbol())),
            AtomView::Mul(m) => m.iter().map(|f| self.degree(f)).sum(),
            AtomView::Pow(p) => {
                let (base, exp) = p.get_base_exp();
                match (base, i64::try_from(exp)) {
                    (AtomView::Var(v), Ok(n)) if n > 0 => {
                        Ok(self.weight(v.get_symbol()) * u32::try_from(n).unwrap_or(u32::MAX))
                    }
                    _ => Err(format!(
                        "`{term}` holds a small quantity in a form that is not a monomial"
                    )),
                }
            }
            _ => Err(format!(
                "`{term}` holds a small quantity in a form that is not a monomial"
            )),
        }
    }

    /// [`Series::trunc`] of each component of a vector.
    pub fn vector(&self, a: &Vector, order: u32) -> Result<Vector, String> {
        vec::try_map(a, |x| self.trunc(x, order))
    }

    /// [`Series::trunc`] of each entry of a matrix.
    pub fn matrix(&self, m: &Matrix, order: u32) -> Result<Matrix, String> {
        vec::try_map_matrix(m, |x| self.trunc(x, order))
    }

    /// `e` expanded, reduced modulo s² + c² = 1, with every term of degree
    /// above `order` dropped.
    pub fn trunc(&self, e: &Atom, order: u32) -> Result<Atom, String> {
        self.terms_where(e, |d| d <= order)
    }

    /// The terms of `e` (expanded, reduced) of degree exactly `order`.
    pub fn part(&self, e: &Atom, order: u32) -> Result<Atom, String> {
        self.terms_where(e, |d| d == order)
    }

    fn terms_where(&self, e: &Atom, keep: impl Fn(u32) -> bool) -> Result<Atom, String> {
        let e = self.reduce_trig(&e.expand());
        let terms: Vec<AtomView> = match e.as_view() {
            AtomView::Add(sum) => sum.iter().collect(),
            view => vec![view],
        };
        let mut kept = Vec::with_capacity(terms.len());
        for t in terms {
            if keep(self.degree(t)?) {
                kept.push(t);
            }
        }
        Ok(Atom::add_many(kept))
    }

    fn reduce_trig(&self, e: &Atom) -> Atom {
        reduce_unit_circle(e, self.sin, self.cos)
    }
}

/// Reduces the expanded `e` modulo sin² + cos² = 1 for the angle whose sine
/// and cosine are the symbols `sin` and `cos`: replaces cos^k, k ≥ 2, by
/// cos^(k mod 2) (1 − sin²)^(k div 2), and expands again. The result is
/// the normal form, at most linear in `cos`.
pub fn reduce_unit_circle(e: &Atom, sin: Symbol, cos: Symbol) -> Atom {
    if !e.contains_symbol(cos) {
        return e.clone();
    }
    let mut changed = false;
    let reduced = e.replace_map(|a, _ctx, out| {
        if let AtomView::Pow(p) = a {
            let (base, exp) = p.get_base_exp();
            if let (AtomView::Var(v), Ok(n)) = (base, i64::try_from(exp))
                && v.get_symbol() == cos
                && n >= 2
            {
                let one_minus_s2 = Atom::num(1) - Atom::var(sin).pow(Atom::num(2));
                **out = Atom::var(cos).pow(Atom::num(n % 2)) * one_minus_s2.pow(Atom::num(n / 2));
                changed = true;
            }
        }
    });
    if changed { reduced.expand() } else { e.clone() }
}
