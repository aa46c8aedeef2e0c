//! The presentation form of an expression, for the LaTeX appendix: the
//! paper's grouping and order rather than the cheapest evaluation.
//!
//! The code printers evaluate the forms [`crate::closed_forms::simplify`]
//! chooses by operation count (Horner-like nestings such as
//! `I_Aλλ + μ(μ I_Tzz + 2 I_Aλz)`). A reader wants Appendix A's shape. The
//! presentation form is computed from the same derived expression by rules,
//! and [`Presented::to_atom`] turns it back into an expression that the
//! verification proves equal to the derived one:
//!
//! * **Entries and coefficients** ([`expanded`]) are expanded into
//!   monomials; a factor common to every monomial (cos λ / w, g, a sign) is
//!   taken out; the rest is grouped by powers of μ, lowest first, a group of
//!   several terms in parentheses (`I_Aλλ + 2 μ I_Aλz + μ² I_Tzz`,
//!   `(I_Aλz / w) cos λ + μ(S_A + (I_Tzz / w) cos λ)`).
//! * **Definitions** ([`structural`]) keep the structure they were written
//!   in (`m_H (z_H − z_A)²` stays squared); only the order changes.
//! * **Order**, everywhere: positive terms first; then terms with fewer
//!   factors (sin λ and cos λ not counted); then by the factors' order.
//!   Within a product: the number, then μ, then masses, then the other
//!   quantities in the order of Table 1 (each wheel's I_zz beside its other
//!   inertias) and then of Appendix A, then parenthesized sums, then sin λ
//!   and cos λ; a denominator makes a fraction of the factors before the
//!   trigonometric ones.

use std::cmp::Ordering;

use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};
use symbolica::domains::integer::Integer;
use symbolica::domains::rational::Rational;

use super::expr::Dialect;
use crate::model::intermediates::INTERMEDIATES;
use crate::model::parameters::PARAMETERS;
use crate::model::symbols::symbols;

/// A presented expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Presented {
    /// Terms with their signs (true: subtracted), in order.
    Sum(Vec<(bool, Presented)>),
    /// A positive rational coefficient times factors over factors.
    Product {
        coefficient: Rational,
        up: Vec<Presented>,
        down: Vec<Presented>,
    },
    /// A parameter, an intermediate quantity or an entry.
    Symbol(Symbol),
    /// sin λ or cos λ.
    Trig(&'static str),
    /// base^n, n ≥ 2.
    Power(Box<Presented>, u32),
}

/// A presented expression with its overall sign.
pub type Signed = (bool, Presented);

/// The definition `e` as written, reordered (see the module).
pub fn structural(e: &Atom) -> Result<Signed, String> {
    let (negative, p) = convert(e.as_view())?;
    Ok((negative, order(p)))
}

/// `e` expanded, a common factor taken out and grouped by powers of μ (see
/// the module).
pub fn expanded(e: &Atom) -> Result<Signed, String> {
    let s = symbols();
    let mu = s.intermediates[INTERMEDIATES
        .iter()
        .position(|q| q.symbol == "mu")
        .expect("μ is an intermediate")];
    let e = e.expand();
    let (negative, p) = convert(e.as_view())?;
    let mut monomials: Vec<(bool, Monomial)> = match p {
        Presented::Sum(terms) => terms
            .into_iter()
            .map(|(n, t)| Ok((n ^ negative, Monomial::of(t)?)))
            .collect::<Result<_, String>>()?,
        other => vec![(negative, Monomial::of(other)?)],
    };
    if monomials.len() == 1 {
        let (negative, m) = monomials.pop().expect("one monomial");
        return Ok((negative, order(m.into_presented())));
    }
    // A sign and factors common to every monomial.
    let all_negative = monomials.iter().all(|(n, _)| *n);
    if all_negative {
        for (n, _) in &mut monomials {
            *n = false;
        }
    }
    let common = Monomial::common(monomials.iter().map(|(_, m)| m));
    for (_, m) in &mut monomials {
        m.divide(&common);
    }
    // Grouped by the power of μ, lowest first.
    let mut powers: Vec<u32> = monomials.iter().map(|(_, m)| m.power_of(mu)).collect();
    powers.sort_unstable();
    powers.dedup();
    let mut terms: Vec<(bool, Presented)> = Vec::new();
    for k in powers {
        let mut group: Vec<(bool, Presented)> = monomials
            .iter()
            .filter(|(_, m)| m.power_of(mu) == k)
            .map(|(n, m)| {
                let mut m = m.clone();
                m.remove(mu);
                (*n, order(m.into_presented()))
            })
            .collect();
        sort_terms(&mut group);
        let mu_k = match k {
            0 => None,
            1 => Some(Presented::Symbol(mu)),
            _ => Some(Presented::Power(Box::new(Presented::Symbol(mu)), k)),
        };
        match (mu_k, group.len()) {
            (None, _) => terms.extend(group),
            (Some(mu_k), 1) => {
                let (n, t) = group.pop().expect("one term");
                terms.push((n, order(multiply(mu_k, t))));
            }
            (Some(mu_k), _) => {
                // μᵏ(…), its sign outside when every term inside is negative.
                let inner_negative = group.iter().all(|(n, _)| *n);
                if inner_negative {
                    for (n, _) in &mut group {
                        *n = false;
                    }
                }
                let product = Presented::Product {
                    coefficient: Rational::one(),
                    up: vec![mu_k, Presented::Sum(group)],
                    down: vec![],
                };
                terms.push((inner_negative, product));
            }
        }
    }
    let sum = Presented::Sum(terms);
    let body = if common.is_one() {
        sum
    } else {
        order(multiply(common.into_presented(), sum))
    };
    Ok((all_negative, body))
}

/// `e` as a polynomial in `x`, highest power first, each coefficient
/// presented by [`expanded`] and its terms written out
/// (`M_δδ s² + v C1_δδ s + g K0_δδ + v² K2_δδ`), so a long one breaks
/// between any two terms.
pub fn polynomial_in(e: &Atom, x: Symbol, degree: usize) -> Result<Signed, String> {
    let e = e.expand();
    let xa = Atom::var(x);
    let mut terms: Vec<(bool, Presented)> = Vec::new();
    for k in (0..=degree).rev() {
        let c = crate::closed_forms::characteristic::power_coefficient(&e, &xa, k);
        if c.is_zero() {
            continue;
        }
        let (negative, shown) = convert(c.expand().as_view())?;
        let shown = order(shown);
        let parts: Vec<(bool, Presented)> = match shown {
            Presented::Sum(inner) => inner.into_iter().map(|(n, t)| (n ^ negative, t)).collect(),
            other => vec![(negative, other)],
        };
        for (n, t) in parts {
            let term = match k {
                0 => t,
                _ => {
                    let power = if k == 1 {
                        Presented::Symbol(x)
                    } else {
                        Presented::Power(Box::new(Presented::Symbol(x)), k as u32)
                    };
                    match t {
                        Presented::Product {
                            coefficient,
                            mut up,
                            down,
                        } => {
                            up.push(power);
                            Presented::Product {
                                coefficient,
                                up,
                                down,
                            }
                        }
                        leaf => Presented::Product {
                            coefficient: Rational::one(),
                            up: vec![leaf, power],
                            down: vec![],
                        },
                    }
                }
            };
            terms.push((n, term));
        }
    }
    Ok(match terms.len() {
        0 => (
            false,
            Presented::Product {
                coefficient: Rational::zero(),
                up: vec![],
                down: vec![],
            },
        ),
        1 => terms.pop().expect("one term"),
        _ => (false, Presented::Sum(terms)),
    })
}

/// `a · b` as one product.
fn multiply(a: Presented, b: Presented) -> Presented {
    product([a, b])
}

/// The product of `factors`, nested products flattened into one.
fn product(factors: impl IntoIterator<Item = Presented>) -> Presented {
    let (mut coefficient, mut up, mut down) = (Rational::one(), Vec::new(), Vec::new());
    for p in factors {
        match p {
            Presented::Product {
                coefficient: c,
                up: u,
                down: d,
            } => {
                coefficient = &coefficient * &c;
                up.extend(u);
                down.extend(d);
            }
            other => up.push(other),
        }
    }
    Presented::Product {
        coefficient,
        up,
        down,
    }
}

/// A product of powers of symbols and of sin λ, cos λ, with a coefficient:
/// the unit of [`expanded`].
#[derive(Debug, Clone, PartialEq)]
struct Monomial {
    coefficient: Rational,
    /// (factor, power): a symbol or a trigonometric leaf; negative powers
    /// are in the denominator.
    powers: Vec<(Presented, i64)>,
}

impl Monomial {
    fn of(p: Presented) -> Result<Monomial, String> {
        let mut m = Monomial {
            coefficient: Rational::one(),
            powers: Vec::new(),
        };
        let (up, down, coefficient) = match p {
            Presented::Product {
                coefficient,
                up,
                down,
            } => (up, down, coefficient),
            other => (vec![other], vec![], Rational::one()),
        };
        m.coefficient = coefficient;
        for (factors, sign) in [(up, 1), (down, -1)] {
            for f in factors {
                let (leaf, n) = match f {
                    Presented::Power(base, n) => (*base, i64::from(n)),
                    other => (other, 1),
                };
                if !matches!(leaf, Presented::Symbol(_) | Presented::Trig(_)) {
                    return Err(format!("not a monomial after expansion: {leaf:?}"));
                }
                m.multiply(leaf, sign * n);
            }
        }
        Ok(m)
    }

    fn multiply(&mut self, leaf: Presented, n: i64) {
        match self.powers.iter_mut().find(|(l, _)| *l == leaf) {
            Some((_, k)) => *k += n,
            None => self.powers.push((leaf, n)),
        }
        self.powers.retain(|(_, k)| *k != 0);
    }

    fn power_of(&self, s: Symbol) -> u32 {
        self.powers
            .iter()
            .find(|(l, _)| *l == Presented::Symbol(s))
            .map_or(0, |(_, k)| u32::try_from(*k).unwrap_or(0))
    }

    fn remove(&mut self, s: Symbol) {
        self.powers.retain(|(l, _)| *l != Presented::Symbol(s));
    }

    /// The factors every monomial has, each to the power all share (the
    /// smallest in the numerator, or in the denominator), coefficient 1.
    fn common<'a>(mut all: impl Iterator<Item = &'a Monomial>) -> Monomial {
        let first = all.next().expect("at least one monomial").clone();
        let mut common = Monomial {
            coefficient: Rational::one(),
            powers: first.powers,
        };
        for m in all {
            common.powers = common
                .powers
                .into_iter()
                .filter_map(|(leaf, k)| {
                    let other = m.powers.iter().find(|(l, _)| *l == leaf)?.1;
                    let shared = if k > 0 && other > 0 {
                        k.min(other)
                    } else if k < 0 && other < 0 {
                        k.max(other)
                    } else {
                        return None;
                    };
                    Some((leaf, shared))
                })
                .collect();
        }
        common
    }

    fn divide(&mut self, by: &Monomial) {
        for (leaf, k) in &by.powers {
            self.multiply(leaf.clone(), -k);
        }
    }

    fn is_one(&self) -> bool {
        self.powers.is_empty() && self.coefficient.is_one()
    }

    fn into_presented(self) -> Presented {
        let power = |leaf: Presented, k: u32| {
            if k == 1 {
                leaf
            } else {
                Presented::Power(Box::new(leaf), k)
            }
        };
        let (mut up, mut down) = (Vec::new(), Vec::new());
        for (leaf, k) in self.powers {
            let n = u32::try_from(k.unsigned_abs()).expect("a small power");
            if k > 0 {
                up.push(power(leaf, n));
            } else {
                down.push(power(leaf, n));
            }
        }
        if up.len() == 1 && down.is_empty() && self.coefficient.is_one() {
            return up.pop().expect("one factor");
        }
        Presented::Product {
            coefficient: self.coefficient,
            up,
            down,
        }
    }
}

/// symbolica's tree as a presented one (structure kept, order not yet).
fn convert(a: AtomView) -> Result<Signed, String> {
    let s = symbols();
    match a {
        AtomView::Num(_) => {
            let r = Rational::try_from(a)
                .map_err(|_| format!("cannot present the number `{a}`: only rationals"))?;
            Ok((
                r.is_negative(),
                Presented::Product {
                    coefficient: r.abs(),
                    up: vec![],
                    down: vec![],
                },
            ))
        }
        AtomView::Var(v) => Ok((false, Presented::Symbol(v.get_symbol()))),
        AtomView::Fun(f) => {
            let name = if f.get_symbol() == Symbol::SIN {
                "sin"
            } else if f.get_symbol() == Symbol::COS {
                "cos"
            } else {
                ""
            };
            let lambda = Atom::var(s.lambda);
            if name.is_empty() || f.get_nargs() != 1 || f.iter().next() != Some(lambda.as_view()) {
                return Err(format!("cannot present `{a}`: only sin λ and cos λ"));
            }
            Ok((false, Presented::Trig(name)))
        }
        AtomView::Pow(p) => {
            let (base, exp) = p.get_base_exp();
            let n = i64::try_from(exp)
                .map_err(|_| format!("cannot present `{a}`: only integer powers"))?;
            let (negative, b) = convert(base)?;
            let k = u32::try_from(n.unsigned_abs()).map_err(|_| format!("`{a}`: a huge power"))?;
            let raised = if k == 1 {
                b
            } else {
                Presented::Power(Box::new(b), k)
            };
            let negative = negative && k % 2 == 1;
            if n > 0 {
                Ok((negative, raised))
            } else {
                Ok((
                    negative,
                    Presented::Product {
                        coefficient: Rational::one(),
                        up: vec![],
                        down: vec![raised],
                    },
                ))
            }
        }
        AtomView::Mul(m) => {
            let mut negative = false;
            let mut factors = Vec::new();
            for f in m.iter() {
                let (n, p) = convert(f)?;
                negative ^= n;
                factors.push(p);
            }
            Ok((negative, product(factors)))
        }
        AtomView::Add(sum) => {
            let terms = sum.iter().map(convert).collect::<Result<Vec<_>, _>>()?;
            Ok((false, Presented::Sum(terms)))
        }
    }
}

/// Where a symbol comes in the presentation order: Table 1 (each wheel's
/// I_zz of (A.6) right after its I_yy), then Appendix A's quantities.
fn rank(s: Symbol) -> usize {
    let syms = symbols();
    if let Some(i) = syms.parameters.iter().position(|&x| x == s) {
        return 2 * i;
    }
    if let Some(i) = syms.intermediates.iter().position(|&x| x == s) {
        let q = &INTERMEDIATES[i];
        for (wheel, beside) in [("I_Rzz", "i_ryy"), ("I_Fzz", "i_fyy")] {
            if q.symbol == wheel {
                let j = PARAMETERS
                    .iter()
                    .position(|p| p.field == beside)
                    .expect("a field");
                return 2 * j + 1;
            }
        }
        return 2 * PARAMETERS.len() + i;
    }
    // Entry symbols (the characteristic coefficients): after all of them.
    4 * PARAMETERS.len() + s.get_id() as usize
}

/// Whether `s` is a mass (m_R, m_B, m_H, m_F, m_T, m_A), which come first
/// in a product (`m_B x_B z_B`, `m_T z_T`).
fn is_mass(s: Symbol) -> bool {
    let syms = symbols();
    if let Some(i) = syms.parameters.iter().position(|&x| x == s) {
        return PARAMETERS[i].field.starts_with("m_");
    }
    if let Some(i) = syms.intermediates.iter().position(|&x| x == s) {
        return INTERMEDIATES[i].symbol.starts_with("m_");
    }
    false
}

fn is_mu(s: Symbol) -> bool {
    let syms = symbols();
    syms.intermediates
        .iter()
        .position(|&x| x == s)
        .is_some_and(|i| INTERMEDIATES[i].symbol == "mu")
}

/// The sort key of a factor in a product: (class, rank).
fn factor_key(p: &Presented) -> (u8, usize) {
    match p {
        Presented::Symbol(s) if is_mu(*s) => (0, 0),
        Presented::Symbol(s) if is_mass(*s) => (1, rank(*s)),
        Presented::Symbol(s) => (2, rank(*s)),
        Presented::Power(base, _) => factor_key(base),
        Presented::Sum(_) => (3, first_rank(p)),
        Presented::Product { .. } => (3, first_rank(p)),
        Presented::Trig(f) => (4, usize::from(*f == "cos")),
    }
}

/// The rank of the first symbol a (sorted) expression shows.
fn first_rank(p: &Presented) -> usize {
    match p {
        Presented::Symbol(s) => rank(*s),
        Presented::Power(base, _) => first_rank(base),
        Presented::Sum(terms) => terms.first().map_or(usize::MAX, |(_, t)| first_rank(t)),
        Presented::Product { up, .. } => up.first().map_or(usize::MAX, first_rank),
        Presented::Trig(_) => usize::MAX - 1,
    }
}

/// How a term sorts among others: how many factors it has (sin λ and cos λ
/// not counted), then its degree (every factor with its power: S_A before
/// S_F sin λ), then its factors' order.
fn term_key(p: &Presented) -> (usize, u32, Vec<(u8, usize)>) {
    let factors: Vec<&Presented> = match p {
        Presented::Product { up, down, .. } => up.iter().chain(down).collect(),
        other => vec![other],
    };
    let keys: Vec<(u8, usize)> = factors.iter().map(|f| factor_key(f)).collect();
    let counted = keys.iter().filter(|(class, _)| *class != 4).count();
    let degree = factors
        .iter()
        .map(|f| match f {
            Presented::Power(_, n) => *n,
            _ => 1,
        })
        .sum();
    (counted, degree, keys)
}

fn sort_terms(terms: &mut [(bool, Presented)]) {
    terms.sort_by(|(na, a), (nb, b)| {
        na.cmp(nb)
            .then_with(|| term_key(a).cmp(&term_key(b)))
            .then(Ordering::Equal)
    });
}

/// Sorts every sum and product inside `p` by the rules of the module.
fn order(p: Presented) -> Presented {
    match p {
        Presented::Sum(terms) => {
            let mut terms: Vec<(bool, Presented)> =
                terms.into_iter().map(|(n, t)| (n, order(t))).collect();
            sort_terms(&mut terms);
            Presented::Sum(terms)
        }
        Presented::Product {
            coefficient,
            up,
            down,
        } => {
            let mut up: Vec<Presented> = up.into_iter().map(order).collect();
            let mut down: Vec<Presented> = down.into_iter().map(order).collect();
            up.sort_by_key(factor_key);
            down.sort_by_key(factor_key);
            if up.len() == 1 && down.is_empty() && coefficient.is_one() {
                return up.pop().expect("one factor");
            }
            Presented::Product {
                coefficient,
                up,
                down,
            }
        }
        Presented::Power(base, n) => Presented::Power(Box::new(order(*base)), n),
        leaf => leaf,
    }
}

/// The expression a signed presentation stands for.
pub fn signed_atom((negative, p): &Signed) -> Atom {
    if *negative { -p.to_atom() } else { p.to_atom() }
}

impl Presented {
    /// The expression this presents, for the proof that it equals the
    /// derived one.
    pub fn to_atom(&self) -> Atom {
        let s = symbols();
        match self {
            Presented::Sum(terms) => terms.iter().fold(Atom::num(0), |acc, (n, t)| {
                if *n {
                    acc - t.to_atom()
                } else {
                    acc + t.to_atom()
                }
            }),
            Presented::Product {
                coefficient,
                up,
                down,
            } => {
                let mut out = Atom::num(coefficient.clone());
                for f in up {
                    out *= f.to_atom();
                }
                for f in down {
                    out /= f.to_atom();
                }
                out
            }
            Presented::Symbol(sym) => Atom::var(*sym),
            Presented::Trig(f) => {
                let lambda = Atom::var(s.lambda);
                if *f == "sin" {
                    lambda.sin()
                } else {
                    lambda.cos()
                }
            }
            Presented::Power(base, n) => base.to_atom().pow(Atom::num(i64::from(*n))),
        }
    }

    /// The LaTeX of this expression (without its overall sign).
    pub fn latex(&self, d: &dyn Dialect) -> Result<String, String> {
        Ok(match self {
            Presented::Sum(terms) => {
                let mut out = String::new();
                for (i, (n, t)) in terms.iter().enumerate() {
                    out += match (i, n) {
                        (0, false) => "",
                        (0, true) => "-",
                        (_, false) => " + ",
                        (_, true) => " - ",
                    };
                    out += &t.latex(d)?;
                }
                out
            }
            Presented::Product {
                coefficient,
                up,
                down,
            } => {
                let group = |f: &Presented| -> Result<String, String> {
                    let text = f.latex(d)?;
                    Ok(if matches!(f, Presented::Sum(_)) {
                        format!(r"\left({text}\right)")
                    } else {
                        text
                    })
                };
                let (trig, rest): (Vec<&Presented>, Vec<&Presented>) =
                    up.iter().partition(|f| factor_key(f).0 == 4);
                let mut parts: Vec<String> = Vec::new();
                let number = latex_rational(coefficient);
                if !coefficient.is_one() || (up.is_empty() && down.is_empty()) {
                    parts.push(number);
                }
                if down.is_empty() {
                    for f in &rest {
                        parts.push(group(f)?);
                    }
                } else {
                    // The non-trigonometric factors over the denominator; a
                    // lone sum needs no parentheses above the bar.
                    let numerator = match rest.as_slice() {
                        [] => "1".to_string(),
                        [single] => single.latex(d)?,
                        many => many
                            .iter()
                            .map(|f| group(f))
                            .collect::<Result<Vec<_>, _>>()?
                            .join(" "),
                    };
                    let denominator = match down.as_slice() {
                        [single] => single.latex(d)?,
                        many => many
                            .iter()
                            .map(group)
                            .collect::<Result<Vec<_>, _>>()?
                            .join(" "),
                    };
                    parts.push(format!(r"\frac{{{numerator}}}{{{denominator}}}"));
                }
                for f in trig {
                    parts.push(f.latex(d)?);
                }
                parts.join(" ")
            }
            Presented::Symbol(s) => d.name(*s)?,
            Presented::Trig(f) => d.trig_of_lambda(f),
            Presented::Power(base, n) => match base.as_ref() {
                Presented::Trig(f) => format!(r"\{f}^{{{n}}}\lambda"),
                Presented::Sum(_) => format!(r"\left({}\right)^{{{n}}}", base.latex(d)?),
                other => format!("{}^{{{n}}}", other.latex(d)?),
            },
        })
    }

    /// The pieces a long display is broken into, each with its sign: the
    /// terms of a sum, or of the one sum in parentheses a product holds
    /// (then the parentheses are \bigl( \bigr) around the first and last).
    pub fn pieces(&self, negative: bool, d: &dyn Dialect) -> Result<Vec<(bool, String)>, String> {
        match self {
            Presented::Sum(terms) => terms
                .iter()
                .map(|(n, t)| Ok((*n ^ negative, t.latex(d)?)))
                .collect(),
            Presented::Product {
                coefficient,
                up,
                down,
            } if down.is_empty()
                && up.iter().filter(|f| matches!(f, Presented::Sum(_))).count() == 1 =>
            {
                let at = up
                    .iter()
                    .position(|f| matches!(f, Presented::Sum(_)))
                    .expect("one sum");
                let Presented::Sum(terms) = &up[at] else {
                    unreachable!("found above")
                };
                let mut before: Vec<String> = Vec::new();
                if !coefficient.is_one() {
                    before.push(latex_rational(coefficient));
                }
                for f in &up[..at] {
                    before.push(f.latex(d)?);
                }
                let after: Vec<String> = up[at + 1..]
                    .iter()
                    .map(|f| f.latex(d))
                    .collect::<Result<_, _>>()?;
                let mut out: Vec<(bool, String)> = terms
                    .iter()
                    .map(|(n, t)| Ok((*n, t.latex(d)?)))
                    .collect::<Result<_, String>>()?;
                let first = &mut out[0];
                let sign = if first.0 { "-" } else { "" };
                first.1 = format!(r"{} \bigl({sign}{}", before.join(" "), first.1)
                    .trim_start()
                    .to_string();
                first.0 = negative;
                let last = out.last_mut().expect("a term");
                last.1 = format!(r"{}\bigr) {}", last.1, after.join(" "))
                    .trim_end()
                    .to_string();
                Ok(out)
            }
            other => Ok(vec![(negative, other.latex(d)?)]),
        }
    }
}

fn latex_rational(r: &Rational) -> String {
    let (num, den): (Integer, Integer) = (r.numerator(), r.denominator());
    if den.is_one() {
        num.to_string()
    } else {
        format!(r"\frac{{{num}}}{{{den}}}")
    }
}
