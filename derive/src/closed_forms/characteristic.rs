//! The characteristic polynomial (6.5), det(M s² + v C1 s + g K0 + v² K2),
//! in terms of the matrix entries, and the capsize speed from a0(v) = 0.
//!
//! The capsize speed is not left in terms of the entries: its denominator
//! K0_φφ K2_δδ − K0_φδ K2_φδ holds m_T z_T S_A twice with opposite signs,
//! which cancel in the algebra but not in floating point, so with little
//! gyroscopic effect (S_T → 0) the entry form loses every digit and with
//! none returns rounding noise instead of "no capsize speed". Written in
//! the intermediates and expanded, the cancellation happens symbolically.
//!
//! Entries that the derivation found identically zero enter as 0, and the
//! second of an identical symmetric pair enters as the first, so the
//! coefficients come out as short as the structure allows.

use symbolica::atom::{Atom, AtomCore};

use crate::canonical::Canonical;
use crate::closed_forms::simplify::{cost, simplify};
use crate::model::symbols::symbols;
use crate::tools::algebra::coefficient;

/// The characteristic polynomial as a4 s⁴ + a3 s³ + a2 s² + a1 s + a0 with
/// each a_k = Σ_j a_kj v^j.
#[derive(Debug, Clone)]
pub struct Characteristic {
    /// `coefficients[k][j]` is a_kj, in terms of the entry symbols of
    /// [`crate::model::symbols::ENTRIES`] (and g): the form the LaTeX shows.
    pub coefficients: [[Atom; 5]; 5],
    /// The same a_kj in the intermediates and parameters, expanded so that
    /// terms which cancel between products of entries (as m_T z_T S_A does
    /// in a02) cancel exactly, then simplified: the form the code evaluates.
    pub evaluated: [[Atom; 5]; 5],
    /// The capsize speed squared is v_c² = −a00 / a02 (a0(v) is quadratic
    /// in v² in general, but its v⁴ coefficient det K2 vanishes identically
    /// because K2_φφ = K2_δφ = 0): this is −a00 / g in the intermediates,
    /// with the common terms of the entries cancelled.
    pub capsize_numerator: Atom,
    /// a02 / g in the intermediates, cancelled like the numerator: zero
    /// exactly when a0 does not depend on v (no gyroscopic effect), where
    /// there is no capsize speed.
    pub capsize_denominator: Atom,
    /// The transfer-function numerators: with P(s, v) = M s² + v C1 s +
    /// g K0 + v² K2, the response of output o (φ, δ) to input i (T_φ, T_δ)
    /// is `adj(P)[o][i] / det P`. `numerators[2 o + i][k][j]` is the
    /// coefficient of sᵏ vʲ of `adj(P)[o][i]`, over the entry symbols.
    pub numerators: [[[Atom; 3]; 3]; 4],
    /// The steer torque T_δ alone cannot control the bicycle exactly where
    /// the lean row of P, P_φφ(s) and P_φδ(s), has a common root s (the
    /// Popov–Belevitch–Hautus test on the second-order form): where their
    /// resultant in s vanishes. `steer_controllability[j]` is its
    /// coefficient of vʲ, over the entry symbols.
    pub steer_controllability: [Atom; 5],
}

/// `e` with every entry symbol replaced by the entry itself.
pub fn substitute_entries(e: &Atom, entries: &[[Atom; 4]; 4]) -> Atom {
    let s = symbols();
    let mut out = e.clone();
    for (m, row) in entries.iter().enumerate() {
        for (k, entry) in row.iter().enumerate() {
            out = out.replace(Atom::var(s.entries[m][k])).with(entry.clone());
        }
    }
    out
}

pub fn derive(canonical: &Canonical) -> Result<Characteristic, String> {
    let s = symbols();
    let entry = |m: usize, k: usize| -> Atom {
        let e = &canonical.entries[m][k];
        if e.is_zero() {
            return Atom::num(0);
        }
        let twin = (0..k).find(|&j| canonical.entries[m][j] == *e);
        Atom::var(s.entries[m][twin.unwrap_or(k)])
    };
    let p = pencil(entry);
    let numerators = numerators(&p)?;
    let steer_controllability = steer_controllability(&p)?;
    let mut coefficients = coefficients(&p)?;
    let (capsize_numerator, capsize_denominator) = capsize(canonical, &coefficients)?;
    for a in coefficients.iter_mut().flatten() {
        *a = simplify(a, &[]);
    }
    let evaluated = evaluated(canonical, &coefficients);
    Ok(Characteristic {
        coefficients,
        evaluated,
        capsize_numerator,
        capsize_denominator,
        numerators,
        steer_controllability,
    })
}

/// Σ_kj `c[k][j]` sᵏ vʲ.
fn in_s_and_v<const K: usize, const J: usize>(c: &[[Atom; J]; K]) -> Atom {
    let s = symbols();
    let (sv, v) = (Atom::var(s.s), Atom::var(s.v));
    let mut out = Atom::num(0);
    for (k, row) in c.iter().enumerate() {
        for (j, a) in row.iter().enumerate() {
            out += a * sv.pow(k as i64) * v.pow(j as i64);
        }
    }
    out
}

/// The transfer numerators adj(P)[o][i] as coefficients of sᵏ vʲ.
fn numerators(p: &[Atom; 4]) -> Result<[[[Atom; 3]; 3]; 4], String> {
    let s = symbols();
    let (sv, v) = (Atom::var(s.s), Atom::var(s.v));
    let adjugate = [p[3].clone(), -&p[1], -&p[2], p[0].clone()];
    let mut numerators: [[[Atom; 3]; 3]; 4] = Default::default();
    for (pair, n) in numerators.iter_mut().enumerate() {
        let e = adjugate[pair].expand();
        for (k, row) in n.iter_mut().enumerate() {
            let in_s = power_coefficient(&e, &sv, k);
            for (j, c) in row.iter_mut().enumerate() {
                *c = simplify(&power_coefficient(&in_s, &v, j), &[]);
            }
        }
        if !(&e - in_s_and_v(n)).expand().is_zero() {
            return Err(format!(
                "adj(P)[{}][{}] has terms beyond s² or v²",
                pair / 2,
                pair % 2
            ));
        }
    }
    Ok(numerators)
}

/// Res_s(a1 s² + b1 s + c1, a2 s² + b2 s + c2) of the lean row
/// (P_φφ, P_φδ), as coefficients of vʲ.
fn steer_controllability(p: &[Atom; 4]) -> Result<[Atom; 5], String> {
    let s = symbols();
    let (sv, v) = (Atom::var(s.s), Atom::var(s.v));
    let part = |e: &Atom| [2, 1, 0].map(|k| power_coefficient(&e.expand(), &sv, k));
    let ([a1, b1, c1], [a2, b2, c2]) = (part(&p[0]), part(&p[1]));
    let resultant = ((&a1 * &c2 - &a2 * &c1).pow(2)
        - (&a1 * &b2 - &a2 * &b1) * (&b1 * &c2 - &b2 * &c1))
        .expand();
    let mut out: [Atom; 5] = Default::default();
    let mut rebuilt = Atom::num(0);
    for (j, c) in out.iter_mut().enumerate() {
        *c = simplify(&power_coefficient(&resultant, &v, j), &[]);
        rebuilt += &*c * v.pow(j as i64);
    }
    if !(&resultant - rebuilt).expand().is_zero() {
        return Err("the steer controllability resultant has terms beyond v⁴".into());
    }
    Ok(out)
}

/// The a_kj of det P = Σ a_kj sᵏ vʲ, checked to leave nothing over.
fn coefficients(p: &[Atom; 4]) -> Result<[[Atom; 5]; 5], String> {
    let s = symbols();
    let (sv, v) = (Atom::var(s.s), Atom::var(s.v));
    let det = (&p[0] * &p[3] - &p[1] * &p[2]).expand();
    let mut coefficients: [[Atom; 5]; 5] = Default::default();
    for (k, row) in coefficients.iter_mut().enumerate() {
        let in_s = power_coefficient(&det, &sv, k);
        for (j, c) in row.iter_mut().enumerate() {
            *c = power_coefficient(&in_s, &v, j);
            if c.contains_symbol(s.s) || c.contains_symbol(s.v) {
                return Err(format!("a_{k}{j} of (6.5) still holds s or v: {c}"));
            }
        }
    }
    let rest = (&det - in_s_and_v(&coefficients)).expand();
    if !rest.is_zero() {
        return Err(format!("(6.5) has terms beyond s⁴ or v⁴: {rest}"));
    }
    Ok(coefficients)
}

/// v_c² = −a00 / a02 as numerator and denominator over g, in the
/// intermediates: a0(v) must be even and linear in v² (det K2 ≡ 0).
fn capsize(canonical: &Canonical, coefficients: &[[Atom; 5]; 5]) -> Result<(Atom, Atom), String> {
    let s = symbols();
    let g = Atom::var(s.g);
    let a0 = &coefficients[0];
    if !a0[1].is_zero() || !a0[3].is_zero() {
        return Err("a0(v) is not even in v".into());
    }
    if !a0[4].is_zero() {
        return Err(format!(
            "a0(v) is quadratic in v² (det K2 = {} ≠ 0): the capsize closed form here assumes it is linear",
            a0[4]
        ));
    }
    let in_intermediates = |a: &Atom| {
        let e = (substitute_entries(a, &canonical.entries) / &g).expand();
        simplify(&e, &[])
    };
    let numerator = in_intermediates(&-(&a0[0]));
    let denominator = in_intermediates(&a0[2]);
    if denominator.contains_symbol(s.g) {
        return Err(format!("a02 / g of (6.5) still holds g: {denominator}"));
    }
    Ok((numerator, denominator))
}

/// The form the code evaluates each a_kj in. A coefficient is evaluated in
/// the intermediates only where its entry form cancels: where substituting
/// the entries and expanding loses monomials that the same expansion with
/// every coefficient made positive keeps (no monomial can vanish there, so
/// each one lost cancelled exactly: m_T z_T S_A in a02), or where that
/// form costs no more operations than the entry form with its entries
/// written out. Elsewhere the entry form, cheaper from the entries
/// computed once.
fn evaluated(canonical: &Canonical, coefficients: &[[Atom; 5]; 5]) -> [[Atom; 5]; 5] {
    let positive_entries = canonical
        .entries
        .clone()
        .map(|row| row.map(|e| absolute(&e)));
    coefficients.clone().map(|row| {
        row.map(|a| {
            let substituted = substitute_entries(&a, &canonical.entries);
            let expanded = substituted.expand();
            let bound = substitute_entries(&absolute(&a), &positive_entries).expand();
            let in_intermediates = over_w(&expanded);
            // Where nothing cancels, the shorter of the two.
            let cancels = terms(&expanded) < terms(&bound);
            if cancels || cost(&in_intermediates) <= cost(&substituted) {
                in_intermediates
            } else {
                a.clone()
            }
        })
    })
}

/// The elements of P(s, v) = M s² + v C1 s + g K0 + v² K2, row-major
/// (φφ, φδ, δφ, δδ), with `entry(m, k)` entry k of matrix m of M, C1, K0,
/// K2.
pub fn pencil(entry: impl Fn(usize, usize) -> Atom) -> [Atom; 4] {
    let s = symbols();
    let (sv, v, g) = (Atom::var(s.s), Atom::var(s.v), Atom::var(s.g));
    std::array::from_fn(|k| {
        entry(0, k) * sv.pow(2) + &v * entry(1, k) * &sv + &g * entry(2, k) + v.pow(2) * entry(3, k)
    })
}

/// The coefficient of x^k in the expanded `e`.
pub fn power_coefficient(e: &Atom, x: &Atom, k: usize) -> Atom {
    match k {
        0 => e.replace(x.clone()).with(Atom::num(0)).expand(),
        _ => coefficient(e, &x.pow(k as i64)),
    }
}

/// `e` expanded with every numerical coefficient made positive.
fn absolute(e: &Atom) -> Atom {
    use symbolica::atom::AtomView;
    let e = e.expand();
    use symbolica::domains::rational::Rational;
    let is_negative = |n: AtomView| Rational::try_from(n).is_ok_and(|r| r.is_negative());
    let positive = |t: AtomView| -> Atom {
        let negative = match t {
            AtomView::Num(_) => is_negative(t),
            AtomView::Mul(m) => m
                .iter()
                .filter(|f| matches!(f, AtomView::Num(_)))
                .any(is_negative),
            _ => false,
        };
        if negative {
            -t.to_owned()
        } else {
            t.to_owned()
        }
    };
    match e.as_view() {
        AtomView::Add(sum) => sum.iter().fold(Atom::num(0), |acc, t| acc + positive(t)),
        other => positive(other),
    }
}

/// The number of terms of an expanded expression.
fn terms(e: &Atom) -> usize {
    match e.as_view() {
        symbolica::atom::AtomView::Add(sum) => sum.iter().count(),
        _ => usize::from(!e.is_zero()),
    }
}

/// The cheaper of `e` simplified and (`e w` simplified) / w: the
/// cancellation-free coefficients carry 1/w in many terms, and one
/// division beats several.
fn over_w(e: &Atom) -> Atom {
    let at = crate::model::parameters::PARAMETERS
        .iter()
        .position(|p| p.field == "w")
        .expect("w is a parameter");
    let w = Atom::var(symbols().parameters[at]);
    let plain = simplify(e, &[]);
    let times_w = simplify(&(e * &w).expand(), &[]) / &w;
    if cost(&times_w) < cost(&plain) {
        times_w
    } else {
        plain
    }
}

/// Σ_kj `n[k][j]` sᵏ vʲ.
pub fn numerator_polynomial(n: &[[Atom; 3]; 3]) -> Atom {
    in_s_and_v(n)
}

/// Σ_j `r[j]` vʲ.
pub fn controllability_polynomial(r: &[Atom; 5]) -> Atom {
    let v = Atom::var(crate::model::symbols::symbols().v);
    r.iter().enumerate().fold(Atom::num(0), |acc, (j, a)| {
        acc + a * v.pow(Atom::num(j as i64))
    })
}
