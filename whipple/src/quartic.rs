//! Roots of a real quartic in closed form (Ferrari, through the resolvent
//! cubic), each polished by Newton's method on the original polynomial.
//!
//! Conjugate pairs come out of real quadratic factors, so they are exact
//! conjugates and real roots have an imaginary part of exactly zero.

use nalgebra::Complex;

use crate::tolerances::{
    CUBIC_NEWTON_STEPS, DEFLATION_GAP, QUARTIC_NOISE_ULPS, QUARTIC_POLISH_STEP_SQUARED,
    QUARTIC_POLISH_STEPS,
};

type C64 = Complex<f64>;

/// The roots of a4 s⁴ + a3 s³ + a2 s² + a1 s + a0 with `a` ascending and
/// a4 ≠ 0, unsorted.
pub(crate) fn roots(a: [f64; 5]) -> [C64; 4] {
    let n = a[4];
    let (b, c, d, e) = (a[3] / n, a[2] / n, a[1] / n, a[0] / n);
    // Depressed quartic y⁴ + p y² + q y + r with s = y − b/4.
    let shift = -0.25 * b;
    let b2 = b * b;
    let p = c - 0.375 * b2;
    let q = d - 0.5 * b * c + 0.125 * b2 * b;
    let r = e - 0.25 * b * d + 0.0625 * b2 * c - 0.01171875 * b2 * b2;
    let m = if q == 0.0 {
        0.0
    } else {
        // Largest root of the resolvent m³ + p m² + (p²/4 − r) m − q²/8.
        largest_cubic_root(p, 0.25 * p * p - r, -0.125 * q * q)
    };
    let mut out = [C64::new(0.0, 0.0); 4];
    if m > 0.0 {
        // (y² + p/2 + m)² = 2m (y − q/(4m))², two real quadratic factors.
        let root = (2.0 * m).sqrt();
        let k = q / (2.0 * root);
        let [y0, y1] = quadratic(root, 0.5 * p + m - k);
        let [y2, y3] = quadratic(-root, 0.5 * p + m + k);
        out = [y0, y1, y2, y3];
    } else {
        // Biquadratic: y² = (−p ± √(p² − 4r)) / 2.
        let disc = p * p - 4.0 * r;
        let (u0, u1) = if disc >= 0.0 {
            let s = disc.sqrt();
            let big = -0.5 * (p + p.signum() * s);
            let small = if big != 0.0 { r / big } else { 0.0 };
            (C64::new(big, 0.0), C64::new(small, 0.0))
        } else {
            let s = (-disc).sqrt();
            (C64::new(-0.5 * p, 0.5 * s), C64::new(-0.5 * p, -0.5 * s))
        };
        for (i, u) in [u0, u1].into_iter().enumerate() {
            let y = if u.im == 0.0 && u.re >= 0.0 {
                C64::new(u.re.sqrt(), 0.0)
            } else if u.im == 0.0 {
                C64::new(0.0, (-u.re).sqrt())
            } else {
                u.sqrt()
            };
            out[2 * i] = y;
            out[2 * i + 1] = -y;
        }
        // ±y of a complex u are not conjugates; pair them up again.
        if u0.im != 0.0 {
            let y = out[0];
            out = [y, y.conj(), -y, -y.conj()];
        }
    }
    for y in &mut out {
        y.re += shift;
    }
    polish_all(&a, &mut out);
    deflate_small_pair(&a, &mut out);
    for z in &mut out {
        if z.im == 0.0 {
            z.im = 0.0; // never −0
        }
    }
    out
}

/// Where two roots are much smaller than the other two, Ferrari's formulas
/// (and Newton near a close pair) leave the small ones with an error of
/// order √ε times the large ones: at 1e10 m/s with wheels of I_yy = 1e-20
/// a complex pair of size 1e-7 comes out as real roots ±9. The large pair
/// is accurate to its own size; the small pair is then found from the
/// quadratic factor that remains, divided out from the low powers up
/// (a0 and a1 fix it), which is accurate to the small roots' own size.
fn deflate_small_pair(a: &[f64; 5], roots: &mut [C64; 4]) {
    // Squared magnitudes: no square roots on the common path, where the
    // roots are of comparable size and nothing is done.
    let size = roots.map(|z| z.norm_sqr());
    let (lo, hi) = size
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    let gap = lo < DEFLATION_GAP * DEFLATION_GAP * hi;
    if !gap {
        return;
    }
    let mut order = [0, 1, 2, 3];
    order.sort_by(|&i, &j| size[i].total_cmp(&size[j]));
    let [s0, s1, l0, l1] = order;
    let (large0, large1) = (roots[l0], roots[l1]);
    let real_pair = large0.im == 0.0 && large1.im == 0.0;
    let conjugates = large0.im != 0.0 && large0 == large1.conj();
    let separated = size[s1] < DEFLATION_GAP * DEFLATION_GAP * size[l0];
    if !((real_pair || conjugates) && separated) {
        return;
    }
    // P = a4 (s² − σ s + π)(s² + b s + c): the low powers give c and b.
    let sum = (large0 + large1).re;
    let product = (large0 * large1).re;
    let c = a[0] / (a[4] * product);
    let b = (a[1] / a[4] + sum * c) / product;
    let [z0, z1] = quadratic(b, c);
    if z0.is_finite() && z1.is_finite() {
        (roots[s0], roots[s1]) = (z0, z1);
    }
}

/// The roots of y² + b y + c, stably.
fn quadratic(b: f64, c: f64) -> [C64; 2] {
    let disc = b * b - 4.0 * c;
    if disc >= 0.0 {
        let big = -0.5 * (b + b.signum() * disc.sqrt());
        if big == 0.0 {
            return [C64::new(0.0, 0.0); 2];
        }
        [C64::new(big, 0.0), C64::new(c / big, 0.0)]
    } else {
        let im = 0.5 * (-disc).sqrt();
        [C64::new(-0.5 * b, im), C64::new(-0.5 * b, -im)]
    }
}

/// The largest real root of m³ + a m² + b m + c (c < 0, so it is positive).
fn largest_cubic_root(a: f64, b: f64, c: f64) -> f64 {
    let third = a / 3.0;
    let p = b - a * third;
    let q = 2.0 * third * third * third - third * b + c;
    let disc = 0.25 * q * q + p * p * p / 27.0;
    let t = if disc > 0.0 {
        let u = (-0.5 * q - q.signum() * disc.sqrt()).cbrt();
        if u == 0.0 { 0.0 } else { u - p / (3.0 * u) }
    } else if p < 0.0 {
        let rho = (-p / 3.0).sqrt();
        let cos = (-0.5 * q / (rho * rho * rho)).clamp(-1.0, 1.0);
        2.0 * rho * (cos.acos() / 3.0).cos()
    } else {
        0.0
    };
    let mut m = t - third;
    for _ in 0..CUBIC_NEWTON_STEPS {
        let f = ((m + a) * m + b) * m + c;
        let df = (3.0 * m + 2.0 * a) * m + b;
        if df == 0.0 {
            break;
        }
        let next = m - f / df;
        if !next.is_finite() || (((next + a) * next + b) * next + c).abs() >= f.abs() {
            break;
        }
        m = next;
    }
    m
}

/// P(s) and P'(s).
fn horner(a: &[f64; 5], s: C64) -> (C64, C64) {
    let mut p = C64::new(a[4], 0.0);
    let mut d = C64::new(0.0, 0.0);
    for &c in a[..4].iter().rev() {
        d = d * s + p;
        p = p * s + c;
    }
    (p, d)
}

/// Newton steps on the quartic while they reduce |P(s)|; real roots stay
/// real and conjugate pairs stay conjugate.
fn polish_all(a: &[f64; 5], roots: &mut [C64; 4]) {
    for i in 0..4 {
        let z = roots[i];
        if z.im < 0.0 && roots.iter().any(|w| *w == z.conj()) {
            continue; // polished with its partner
        }
        let polished = polish(a, z);
        roots[i] = polished;
        if z.im > 0.0
            && let Some(j) = (0..4).find(|&j| roots[j] == z.conj())
        {
            roots[j] = polished.conj();
        }
    }
}

fn polish(a: &[f64; 5], mut s: C64) -> C64 {
    let real = s.im == 0.0;
    let (mut value, mut slope) = horner(a, s);
    // Rounding alone makes |P(s)| about ε Σ|a_k||s|^k: below a few times
    // that, Newton cannot improve the root.
    let r = s.norm();
    let noise =
        QUARTIC_NOISE_ULPS * f64::EPSILON * a.iter().rev().fold(0.0, |acc, c| acc * r + c.abs());
    if value.norm_sqr() <= noise * noise {
        return s;
    }
    for _ in 0..QUARTIC_POLISH_STEPS {
        if slope.norm_sqr() == 0.0 {
            break;
        }
        let step = value / slope;
        let mut next = s - step;
        if real {
            next.im = 0.0;
        }
        let (nv, ns) = horner(a, next);
        if nv.norm_sqr().partial_cmp(&value.norm_sqr()) != Some(std::cmp::Ordering::Less) {
            break;
        }
        (s, value, slope) = (next, nv, ns);
        // Converged: the correction no longer moves the root.
        if step.norm_sqr() <= QUARTIC_POLISH_STEP_SQUARED * s.norm_sqr() {
            break;
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(a: [f64; 5], want: &[C64]) {
        let mut got = roots(a).to_vec();
        got.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).norm() < 1e-12, "{got:?} vs {want:?}");
        }
    }

    #[test]
    fn biquadratic_real() {
        // (s² − 1)(s² − 4)
        check(
            [4.0, 0.0, -5.0, 0.0, 1.0],
            &[(-2.0).into(), (-1.0).into(), 1.0.into(), 2.0.into()],
        );
    }

    #[test]
    fn general() {
        // (s − 1)(s + 2)(s² + 2s + 5): roots 1, −2, −1 ± 2i
        let a = [-10.0, 1.0, 5.0, 3.0, 1.0];
        check(
            a,
            &[
                C64::new(-2.0, 0.0),
                C64::new(-1.0, -2.0),
                C64::new(-1.0, 2.0),
                C64::new(1.0, 0.0),
            ],
        );
        let r = roots(a);
        assert_eq!(r.iter().filter(|z| z.im == 0.0).count(), 2);
    }

    #[test]
    fn two_complex_pairs() {
        // (s² + 1)(s² + 2s + 2): ±i, −1 ± i
        let a = [2.0, 2.0, 3.0, 2.0, 1.0];
        check(
            a,
            &[
                C64::new(-1.0, -1.0),
                C64::new(-1.0, 1.0),
                C64::new(0.0, -1.0),
                C64::new(0.0, 1.0),
            ],
        );
    }
}
