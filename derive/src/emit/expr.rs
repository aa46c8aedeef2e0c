//! The one expression printer behind all three languages.
//!
//! It walks symbolica's tree (sums, products, integer powers, sin λ and
//! cos λ, rational numbers) and leaves the spelling to a [`Dialect`]. Any
//! other node (a float, a fractional power, an unknown function) is an
//! error, never something plausible.

use symbolica::atom::{AddView, Atom, AtomView, MulView, Symbol};
use symbolica::domains::integer::Integer;
use symbolica::domains::rational::Rational;

use crate::model::symbols::symbols;

/// Binding strength of a printed expression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Prec {
    Sum,
    Product,
    Atom,
}

/// How one language spells the pieces of an expression.
pub trait Dialect {
    /// A parameter or intermediate quantity.
    fn name(&self, s: Symbol) -> Result<String, String>;
    /// `sin λ` or `cos λ` (`f` is "sin" or "cos").
    fn trig_of_lambda(&self, f: &str) -> String;
    /// A positive integer.
    fn integer(&self, n: &Integer) -> String;
    /// A product of already printed factors (at least one).
    fn product(&self, factors: &[String]) -> String;
    /// `num / den`, each given with its precedence.
    fn quotient(&self, num: &str, num_prec: Prec, den: &str, den_prec: Prec) -> String;
    /// `base^n`, n ≥ 2.
    fn power(&self, base: &str, base_prec: Prec, n: u64) -> String;
    /// Parentheses.
    fn group(&self, s: &str) -> String;
    /// `√x`, the radicand printed at precedence `prec`.
    fn root(&self, radicand: &str, prec: Prec) -> String;
}

/// A printed expression with its sign pulled out.
struct Printed {
    negative: bool,
    text: String,
    prec: Prec,
}

/// Prints `e` in `dialect`.
pub fn print(e: &Atom, dialect: &dyn Dialect) -> Result<String, String> {
    let p = signed(e.as_view(), dialect)?;
    Ok(if p.negative {
        format!("-{}", wrap(p.text, p.prec, Prec::Product, dialect))
    } else {
        p.text
    })
}

/// The top-level terms of `e`, each as (negative, text without sign), for
/// emitters that break long sums over lines.
pub fn terms(e: &Atom, dialect: &dyn Dialect) -> Result<Vec<(bool, String)>, String> {
    let view = e.as_view();
    let parts: Vec<AtomView> = match view {
        AtomView::Add(a) => a.iter().collect(),
        _ => vec![view],
    };
    parts
        .into_iter()
        .map(|t| {
            let p = signed(t, dialect)?;
            let text = if p.prec == Prec::Sum {
                dialect.group(&p.text)
            } else {
                p.text
            };
            Ok((p.negative, text))
        })
        .collect()
}

fn wrap(text: String, prec: Prec, at_least: Prec, dialect: &dyn Dialect) -> String {
    if prec < at_least {
        dialect.group(&text)
    } else {
        text
    }
}

/// The product of `factors` (1 when there are none), with its precedence;
/// a lone factor keeps its own.
fn joined(mut factors: Vec<(String, Prec)>, dialect: &dyn Dialect) -> (String, Prec) {
    match factors.len() {
        0 => (dialect.integer(&Integer::from(1)), Prec::Atom),
        1 => factors.pop().expect("one factor"),
        _ => {
            let wrapped: Vec<String> = factors
                .into_iter()
                .map(|(t, p)| wrap(t, p, Prec::Product, dialect))
                .collect();
            (dialect.product(&wrapped), Prec::Product)
        }
    }
}

/// Prints `a` as a factor that binds at least as tightly as `at_least`.
fn operand(a: AtomView, at_least: Prec, dialect: &dyn Dialect) -> Result<(String, Prec), String> {
    let p = signed(a, dialect)?;
    if p.negative {
        let inner = wrap(p.text, p.prec, Prec::Product, dialect);
        return Ok((dialect.group(&format!("-{inner}")), Prec::Atom));
    }
    if p.prec < at_least {
        Ok((dialect.group(&p.text), Prec::Atom))
    } else {
        Ok((p.text, p.prec))
    }
}

/// A real rational number as (negative, |numerator|, denominator).
fn rational(a: AtomView) -> Result<(bool, Integer, Integer), String> {
    let r = Rational::try_from(a)
        .map_err(|_| format!("cannot print the number `{a}`: only real rationals are supported"))?;
    Ok((r.is_negative(), r.numerator().abs(), r.denominator()))
}

fn signed(a: AtomView, dialect: &dyn Dialect) -> Result<Printed, String> {
    match a {
        AtomView::Num(_) => number(a, dialect),
        AtomView::Var(v) => Ok(positive(dialect.name(v.get_symbol())?, Prec::Atom)),
        AtomView::Fun(_) => function(a, dialect),
        AtomView::Pow(_) if crate::program::root_of(a).is_some() => {
            let base = crate::program::root_of(a).unwrap_or(a);
            let p = signed(base, dialect)?;
            let text = if p.negative {
                format!("-{}", wrap(p.text, p.prec, Prec::Product, dialect))
            } else {
                p.text
            };
            let prec = if p.negative { Prec::Sum } else { p.prec };
            Ok(positive(dialect.root(&text, prec), Prec::Atom))
        }
        AtomView::Pow(_) => power(a, dialect),
        AtomView::Mul(m) => product(m, dialect),
        AtomView::Add(sum) => sum_of(sum, dialect),
    }
}

/// `text`, not negated, of precedence `prec`.
fn positive(text: String, prec: Prec) -> Printed {
    Printed {
        negative: false,
        text,
        prec,
    }
}

/// A rational number: an integer, or a quotient of two.
fn number(a: AtomView, dialect: &dyn Dialect) -> Result<Printed, String> {
    let (negative, num, den) = rational(a)?;
    let (text, prec) = if den.is_one() {
        (dialect.integer(&num), Prec::Atom)
    } else {
        let (n, d) = (dialect.integer(&num), dialect.integer(&den));
        (
            dialect.quotient(&n, Prec::Atom, &d, Prec::Atom),
            Prec::Product,
        )
    };
    Ok(Printed {
        negative,
        text,
        prec,
    })
}

/// sin λ or cos λ, the only functions the expressions hold.
fn function(a: AtomView, dialect: &dyn Dialect) -> Result<Printed, String> {
    let AtomView::Fun(f) = a else {
        return Err(format!("`{a}` is not a function"));
    };
    let lambda = Atom::var(symbols().lambda);
    let name = if f.get_symbol() == Symbol::SIN {
        "sin"
    } else if f.get_symbol() == Symbol::COS {
        "cos"
    } else {
        ""
    };
    if name.is_empty() || f.get_nargs() != 1 || f.iter().next() != Some(lambda.as_view()) {
        return Err(format!(
            "cannot print `{a}`: the only functions supported are sin λ and cos λ"
        ));
    }
    Ok(positive(dialect.trig_of_lambda(name), Prec::Atom))
}

/// An integer power, a negative one as a quotient.
fn power(a: AtomView, dialect: &dyn Dialect) -> Result<Printed, String> {
    let AtomView::Pow(p) = a else {
        return Err(format!("`{a}` is not a power"));
    };
    let (base, exp) = p.get_base_exp();
    let n = i64::try_from(exp)
        .map_err(|_| format!("cannot print `{a}`: only integer powers are supported"))?;
    let (b, bp) = operand(base, Prec::Atom, dialect)?;
    let up = if n.unsigned_abs() == 1 {
        b
    } else {
        dialect.power(&b, bp, n.unsigned_abs())
    };
    if n > 0 {
        Ok(positive(up, Prec::Atom))
    } else {
        let one = dialect.integer(&Integer::from(1));
        Ok(positive(
            dialect.quotient(&one, Prec::Atom, &up, Prec::Atom),
            Prec::Product,
        ))
    }
}

/// A product: factors above and below the fraction bar, each unwrapped
/// with its precedence, so that a lone sum over a bar needs no
/// parentheses where the dialect draws the bar (LaTeX).
fn product(m: MulView, dialect: &dyn Dialect) -> Result<Printed, String> {
    let (mut negative, mut up, mut down) = (false, Vec::new(), Vec::new());
    for f in m.iter() {
        match f {
            AtomView::Num(_) => {
                let (neg, num, den) = rational(f)?;
                negative ^= neg;
                if !num.is_one() {
                    up.insert(0, (dialect.integer(&num), Prec::Atom));
                }
                if !den.is_one() {
                    down.insert(0, (dialect.integer(&den), Prec::Atom));
                }
            }
            AtomView::Pow(p) if i64::try_from(p.get_base_exp().1).is_ok_and(|n| n < 0) => {
                let (base, exp) = p.get_base_exp();
                let n = i64::try_from(exp).unwrap_or_default().unsigned_abs();
                if n == 1 {
                    down.push(operand(base, Prec::Sum, dialect)?);
                } else {
                    let (b, bp) = operand(base, Prec::Atom, dialect)?;
                    down.push((dialect.power(&b, bp, n), Prec::Atom));
                }
            }
            _ => {
                // A factor's sign joins the product's: −a·(−b − c) is a·(b + c).
                let p = signed(f, dialect)?;
                negative ^= p.negative;
                up.push((p.text, p.prec));
            }
        }
    }
    let text = if down.is_empty() {
        joined(up, dialect).0
    } else {
        let (num, num_prec) = joined(up, dialect);
        let (den, den_prec) = joined(down, dialect);
        dialect.quotient(&num, num_prec, &den, den_prec)
    };
    Ok(Printed {
        negative,
        text,
        prec: Prec::Product,
    })
}

/// A sum, positive terms first (`S_T - m_T z_T` rather than
/// `-m_T z_T + S_T`), and −a − b as −(a + b).
fn sum_of(sum: AddView, dialect: &dyn Dialect) -> Result<Printed, String> {
    let mut printed = sum
        .iter()
        .map(|t| signed(t, dialect))
        .collect::<Result<Vec<_>, _>>()?;
    printed.sort_by_key(|p| p.negative);
    let negative = printed.iter().all(|p| p.negative);
    if negative {
        for p in &mut printed {
            p.negative = false;
        }
    }
    let mut text = String::with_capacity(printed.iter().map(|p| p.text.len() + 3).sum());
    for (i, p) in printed.into_iter().enumerate() {
        let (s, p) = (p.negative, wrap(p.text, p.prec, Prec::Product, dialect));
        text += match (i, s) {
            (0, false) => "",
            (0, true) => "-",
            (_, false) => " + ",
            (_, true) => " - ",
        };
        text += &p;
    }
    Ok(Printed {
        negative,
        text,
        prec: Prec::Sum,
    })
}
