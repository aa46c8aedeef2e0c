//! A straight-line program built up quantity by quantity: what the
//! nonlinear equations are written in.
//!
//! Every quantity is a named symbol with a value over the inputs (the
//! parameters, the sines and cosines of the configuration angles, the
//! speeds, the torques) and earlier quantities: a polynomial in them,
//! possibly divided by earlier quantities, or the square root of one such
//! expression. [`Builder::derivative`] differentiates the program by the
//! chain rule through its quantities (forward mode, symbolically), which
//! is how the accelerations and the constraint's slopes are formed without
//! ever writing out an expression in the inputs alone.

use std::collections::HashMap;

use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};

use crate::model::symbols::temporary;
use crate::program::root_of;
use crate::tools::vector::{Matrix, Vector};

/// One named quantity.
#[derive(Debug, Clone)]
pub struct Quantity {
    pub symbol: Symbol,
    /// Its name in the generated code.
    pub name: String,
    /// Its name in the LaTeX document.
    pub latex: String,
    pub value: Atom,
    /// Defined by the chain rule (a time derivative or a slope), not by a
    /// formula of the model: the LaTeX document states the rule instead.
    pub derived: bool,
}

/// The quantities in the order they are computed.
#[derive(Debug, Default)]
pub struct Builder {
    pub quantities: Vec<Quantity>,
    /// Where each quantity's symbol is in [`Builder::quantities`].
    index: HashMap<Symbol, usize>,
}

/// Whether `a` is cheap enough to be used where it stands: a number, a
/// symbol, or a number times a symbol.
fn trivial(a: AtomView) -> bool {
    match a {
        AtomView::Num(_) | AtomView::Var(_) => true,
        AtomView::Mul(m) => {
            m.get_nargs() == 2
                && m.iter().any(|f| matches!(f, AtomView::Num(_)))
                && m.iter().any(|f| matches!(f, AtomView::Var(_)))
        }
        _ => false,
    }
}

impl Builder {
    /// A quantity `name` = `value` (expanded), or `value` itself where it
    /// is trivial (a number, a symbol or a multiple of one).
    pub fn named(&mut self, name: &str, latex: &str, value: Atom) -> Atom {
        self.push(name, latex, value, false)
    }

    fn push(&mut self, name: &str, latex: &str, value: Atom, derived: bool) -> Atom {
        let value = if root_of(value.as_view()).is_some() {
            value
        } else {
            value.expand()
        };
        if trivial(value.as_view()) {
            return value;
        }
        // Code names are snake case: `vR_psi_x` is `vr_psi_x`.
        let name = name.to_lowercase();
        let symbol = temporary(&format!("nl_{name}"));
        self.index.insert(symbol, self.quantities.len());
        self.quantities.push(Quantity {
            symbol,
            name,
            latex: latex.to_string(),
            value,
            derived,
        });
        Atom::var(symbol)
    }

    /// The square root of `radicand` as a quantity.
    pub fn root(&mut self, name: &str, latex: &str, radicand: Atom) -> Atom {
        let radicand = radicand.expand();
        self.push(name, latex, radicand.pow(Atom::num((1, 2))), false)
    }

    /// A vector of three quantities `name_x`, `name_y`, `name_z`; in
    /// LaTeX `latex` with `#` replaced by the component, or subscripted
    /// with it where it has no `#`.
    pub fn vector(&mut self, name: &str, latex: &str, v: Vector) -> Vector {
        let component = |c: &str| {
            if latex.contains('#') {
                latex.replace('#', c)
            } else {
                format!("{latex}_{{{c}}}")
            }
        };
        let [x, y, z] = v;
        [
            self.named(&format!("{name}_x"), &component("x"), x),
            self.named(&format!("{name}_y"), &component("y"), y),
            self.named(&format!("{name}_z"), &component("z"), z),
        ]
    }

    /// A matrix of nine quantities `name_ij`.
    pub fn matrix(&mut self, name: &str, latex: &str, m: Matrix) -> Matrix {
        let mut out: Matrix = Default::default();
        for (i, row) in m.into_iter().enumerate() {
            for (j, e) in row.into_iter().enumerate() {
                out[i][j] = self.named(
                    &format!("{name}_{}{}", i + 1, j + 1),
                    &format!("{latex}_{{{}{}}}", i + 1, j + 1),
                    e,
                );
            }
        }
        out
    }

    /// The quantity of `symbol`, if it is one.
    pub fn quantity(&self, symbol: Symbol) -> Option<&Quantity> {
        self.index.get(&symbol).map(|&i| &self.quantities[i])
    }

    /// The derivatives of `of` along a direction given by `seeds` (each
    /// input symbol that varies, with its rate), by the chain rule through
    /// every quantity they depend on. Each nonzero derivative of a
    /// quantity becomes a quantity `{tag}_{name}` (LaTeX `{latex_tag}` of
    /// its name), created once per `tag`.
    pub fn derivative(
        &mut self,
        tag: &str,
        latex_tag: &str,
        seeds: &[(Symbol, Atom)],
        of: &[Atom],
    ) -> Vec<Atom> {
        let mut rates: HashMap<Symbol, Atom> = seeds.iter().cloned().collect();
        // Only the quantities `of` depends on, in order.
        let mut needed = vec![false; self.quantities.len()];
        let mut stack: Vec<Symbol> = of.iter().flat_map(|e| e.get_all_symbols(false)).collect();
        while let Some(s) = stack.pop() {
            if let Some(&i) = self.index.get(&s)
                && !needed[i]
            {
                needed[i] = true;
                stack.extend(self.quantities[i].value.get_all_symbols(false));
            }
        }
        for (i, _) in needed.iter().enumerate().filter(|(_, n)| **n) {
            let q = self.quantities[i].clone();
            let rate = match root_of(q.value.as_view()) {
                // d√x = dx / (2 √x)
                Some(radicand) => {
                    chain(&radicand.to_owned(), &rates) * Atom::var(q.symbol).pow(Atom::num(-1))
                        / Atom::num(2)
                }
                None => chain(&q.value, &rates),
            };
            let rate = rate.expand();
            if rate.is_zero() {
                continue;
            }
            let name = format!("{tag}_{}", q.name);
            let latex = format!("{latex_tag}{{{}}}", q.latex);
            let d = self.push(&name, &latex, rate, true);
            rates.insert(q.symbol, d);
        }
        of.iter().map(|e| chain(e, &rates).expand()).collect()
    }

    /// Every quantity as (symbol, code name, value), for
    /// [`crate::program::Program::lower`].
    pub fn definitions(&self) -> Vec<(Symbol, String, Atom)> {
        self.quantities
            .iter()
            .map(|q| (q.symbol, q.name.clone(), q.value.clone()))
            .collect()
    }
}

/// The derivative of `e` along `rates`: Σ ∂e/∂x · ẋ over the symbols x of
/// `e` that have a rate.
fn chain(e: &Atom, rates: &HashMap<Symbol, Atom>) -> Atom {
    let mut out = Atom::num(0);
    for x in e.get_all_symbols(false) {
        if let Some(r) = rates.get(&x) {
            out += e.derivative(x) * r;
        }
    }
    out
}
