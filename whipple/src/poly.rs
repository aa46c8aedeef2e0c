//! Real polynomials: the little arithmetic and root finding the stability
//! analysis needs (coefficients in ascending powers).

use crate::tolerances::POLY_ROOT_MAX_ITERATIONS;

/// Σ cᵢ xⁱ by Horner's rule, for coefficients in ascending powers.
pub(crate) fn horner(c: &[f64], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &c| acc * x + c)
}

/// A real polynomial Σ cᵢ xⁱ.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Poly(pub(crate) Vec<f64>);

impl Poly {
    /// Horner evaluation.
    pub(crate) fn eval(&self, x: f64) -> f64 {
        horner(&self.0, x)
    }

    pub(crate) fn derivative(&self) -> Poly {
        Poly(
            self.0
                .iter()
                .enumerate()
                .skip(1)
                .map(|(i, &c)| i as f64 * c)
                .collect(),
        )
    }

    pub(crate) fn mul(&self, other: &Poly) -> Poly {
        if self.0.is_empty() || other.0.is_empty() {
            return Poly(Vec::new());
        }
        let mut out = vec![0.0; self.0.len() + other.0.len() - 1];
        for (i, &a) in self.0.iter().enumerate() {
            for (j, &b) in other.0.iter().enumerate() {
                out[i + j] += a * b;
            }
        }
        Poly(out)
    }

    pub(crate) fn add(&self, other: &Poly) -> Poly {
        let n = self.0.len().max(other.0.len());
        Poly(
            (0..n)
                .map(|i| self.0.get(i).unwrap_or(&0.0) + other.0.get(i).unwrap_or(&0.0))
                .collect(),
        )
    }

    /// The product of all `factors` times `k`.
    pub(crate) fn product(k: f64, factors: &[&Poly]) -> Poly {
        factors.iter().fold(Poly(vec![k]), |acc, f| acc.mul(f))
    }

    /// Without trailing zero coefficients.
    fn trimmed(&self) -> Poly {
        let mut c = self.0.clone();
        while c.last() == Some(&0.0) {
            c.pop();
        }
        Poly(c)
    }

    /// q(x) with q(x²) = self(x), for an even polynomial (odd coefficients
    /// exactly zero, as products of odd and even polynomials are).
    pub(crate) fn even_part_in_square(&self) -> Poly {
        Poly(self.0.iter().step_by(2).copied().collect())
    }

    /// An upper bound on the magnitude of every root (Cauchy).
    pub(crate) fn root_bound(&self) -> f64 {
        let p = self.trimmed();
        match p.0.split_last() {
            None | Some((_, [])) => 0.0,
            Some((lead, rest)) => 1.0 + rest.iter().fold(0.0f64, |m, c| m.max((c / lead).abs())),
        }
    }

    /// p(x) / max(1, |x|)ⁿ for degree n: the sign of p(x), and a value that
    /// stays finite however large x is (Horner's rule in 1/x beyond 1).
    fn eval_scaled(&self, x: f64) -> f64 {
        if x.abs() <= 1.0 {
            return self.eval(x);
        }
        let u = 1.0 / x;
        let n = self.0.len().saturating_sub(1) as i32;
        let scaled = self.0.iter().fold(0.0, |acc, &c| acc * u + c);
        // Σ cᵢ x^(i−n) = p(x)/xⁿ; p(x)/|x|ⁿ has the sign of p(x).
        if x < 0.0 && n % 2 == 1 {
            -scaled
        } else {
            scaled
        }
    }

    /// The real roots in [lo, hi], ascending, each to full precision: the
    /// roots of the derivative split the interval into monotonic pieces,
    /// and each piece with a sign change holds exactly one root, bracketed
    /// to adjacent floats (see [`refine`]). Signs are taken from
    /// [`Poly::eval_scaled`], so a root bound like 1e50 (a tiny leading
    /// coefficient) neither overflows nor hides a root.
    pub(crate) fn real_roots_in(&self, lo: f64, hi: f64) -> Vec<f64> {
        let p = self.trimmed();
        if p.0.len() <= 1 || lo > hi {
            return Vec::new();
        }
        let d = p.derivative();
        let mut cuts = vec![lo];
        cuts.extend(d.real_roots_in(lo, hi));
        cuts.push(hi);
        let mut roots: Vec<f64> = Vec::new();
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let (fa, fb) = (p.eval_scaled(a), p.eval_scaled(b));
            let root = if fa == 0.0 {
                Some(a)
            } else if fb == 0.0 {
                Some(b)
            } else if (fa < 0.0) != (fb < 0.0) {
                Some(refine(&p, &d, a, b, fa))
            } else {
                None
            };
            if let Some(r) = root
                && roots.last().is_none_or(|&last| r > last)
            {
                roots.push(r);
            }
        }
        roots
    }
}

/// The root of `p` in [a, b], where p changes sign (`fa` is the sign at
/// a). Newton steps are taken while they stay inside the shrinking
/// bracket and are at most half the step before (the safeguard of
/// Numerical Recipes' `rtsafe`), for at most [`POLY_ROOT_MAX_ITERATIONS`]
/// steps; otherwise the bracket is bisected in the middle of its
/// floating-point numbers ([`split`]), which closes any bracket, even one
/// spanning many orders of magnitude, to adjacent floats within 64 more
/// steps. So the answer is always a root bracketed to one ulp (or an exact
/// zero): refinement cannot end on an unconverged iterate.
fn refine(p: &Poly, d: &Poly, mut a: f64, mut b: f64, fa: f64) -> f64 {
    let negative_at_a = fa < 0.0;
    let mut x = 0.5 * (a + b);
    let mut previous_step = b - a;
    for iteration in 0.. {
        let fx = p.eval_scaled(x);
        if fx == 0.0 {
            return x;
        }
        if (fx < 0.0) == negative_at_a {
            a = x;
        } else {
            b = x;
        }
        let middle = split(a, b);
        if middle == a || middle == b {
            return x; // a and b are adjacent floats
        }
        // p/p′ from the scaled values: p(x)/xⁿ over p′(x)/xⁿ⁻¹, times x.
        let step = if x.abs() <= 1.0 {
            p.eval(x) / d.eval(x)
        } else {
            x.abs() * fx / d.eval_scaled(x)
        };
        let newton = x - step;
        let next = if iteration < POLY_ROOT_MAX_ITERATIONS
            && step.is_finite()
            && newton > a
            && newton < b
            && step.abs() <= 0.5 * previous_step
        {
            newton
        } else {
            middle
        };
        previous_step = (next - x).abs();
        if next == x {
            return x;
        }
        x = next;
    }
    unreachable!("the loop returns once the bracket is one ulp wide")
}

/// The float halfway between `a` < `b` in their ordering as floats: for
/// non-negative numbers the bit patterns are in the same order as the
/// values, so the mean of the patterns halves the count of floats between.
fn split(a: f64, b: f64) -> f64 {
    if a >= 0.0 {
        // `+ 0.0` turns −0.0 into 0.0, whose pattern is the smallest.
        let (lo, hi) = ((a + 0.0).to_bits(), b.to_bits());
        f64::from_bits(lo + (hi - lo) / 2)
    } else if b <= 0.0 {
        -split(-b, -a)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::Poly;

    #[test]
    fn roots_of_a_cubic() {
        // (x − 1)(x − 2)(x + 3) = x³ − 7x + 6
        let p = Poly(vec![6.0, -7.0, 0.0, 1.0]);
        let r = p.real_roots_in(-10.0, 10.0);
        assert_eq!(r.len(), 3);
        for (got, want) in r.iter().zip([-3.0, 1.0, 2.0]) {
            assert!((got - want).abs() < 1e-14, "{got} vs {want}");
        }
        assert_eq!(p.real_roots_in(1.5, 10.0).len(), 1);
        assert!(
            Poly(vec![1.0, 0.0, 1.0])
                .real_roots_in(-5.0, 5.0)
                .is_empty()
        );
    }

    #[test]
    fn a_tiny_leading_coefficient_neither_hides_roots_nor_invents_them() {
        // (x − 0.5)(x − 2)(x − 3)(1 + 1e-40 x): three roots near the origin
        // and one at −1e40, so the root bound is about 1e40.
        let p = Poly(vec![-3.0, 8.5, -5.5, 1.0]).mul(&Poly(vec![1.0, 1e-40]));
        let bound = p.root_bound();
        assert!(bound > 1e39, "{bound}");
        let r = p.real_roots_in(0.0, bound);
        assert_eq!(r.len(), 3, "{r:?}");
        for (got, want) in r.iter().zip([0.5, 2.0, 3.0]) {
            assert!((got - want).abs() < 1e-14, "{got} vs {want}");
        }
        let r = p.real_roots_in(-bound, 0.0);
        assert_eq!(r.len(), 1, "{r:?}");
        assert!((r[0] + 1e40).abs() < 1e26, "{}", r[0]);
    }

    #[test]
    fn a_root_bound_beyond_overflow_still_brackets_every_root() {
        // (x − 1)(x − 2)(x − 3)(x − 4)(x − 5)(1 + 1e-70 x): p(bound) would be
        // 1e350, past f64; the scaled evaluation keeps the signs.
        let mut p = Poly(vec![1.0]);
        for r in 1..=5 {
            p = p.mul(&Poly(vec![-(r as f64), 1.0]));
        }
        let p = p.mul(&Poly(vec![1.0, 1e-70]));
        let bound = p.root_bound();
        assert!(bound > 1e69 && p.eval(bound).is_infinite(), "{bound}");
        let r = p.real_roots_in(0.0, bound);
        assert_eq!(r.len(), 5, "{r:?}");
        for (got, want) in r.iter().zip(1..=5) {
            assert!((got - want as f64).abs() < 1e-12, "{got} vs {want}");
        }
        let r = p.real_roots_in(-bound, 0.0);
        assert_eq!(r.len(), 1, "{r:?}");
        assert!((r[0] / -1e70 - 1.0).abs() < 1e-12, "{}", r[0]);
    }

    #[test]
    fn split_halves_the_floats_between() {
        use super::split;
        assert_eq!(split(1.0, 2.0), 1.5);
        assert_eq!(split(-2.0, -1.0), -1.5);
        assert_eq!(split(-1.0, 1.0), 0.0);
        let m = split(0.0, 1e300);
        assert_eq!(m.to_bits(), 1e300f64.to_bits() / 2);
        assert_eq!(split(1.0, f64::from_bits(1f64.to_bits() + 1)), 1.0);
    }

    #[test]
    fn arithmetic() {
        let p = Poly(vec![1.0, 1.0]);
        assert_eq!(p.mul(&p).0, vec![1.0, 2.0, 1.0]);
        assert_eq!(p.add(&Poly(vec![0.0, 0.0, 3.0])).0, vec![1.0, 1.0, 3.0]);
        assert_eq!(
            Poly(vec![1.0, 0.0, 2.0, 0.0, 3.0]).even_part_in_square().0,
            vec![1.0, 2.0, 3.0]
        );
        assert!(Poly(vec![2.0, 0.0, -1.0]).root_bound() >= 2f64.sqrt());
    }
}
