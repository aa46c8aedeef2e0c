//! The roots of a real polynomial of degree ≤ 8, for the characteristic
//! polynomials of the linear models (degree 2n, n ≤ 4), without allocation:
//!
//! * degree 4: the quartic's closed form (the crate's `quartic`);
//! * degree 6: a real quadratic factor by Bairstow's method (Newton's on
//!   the remainder of the division by x² + u x + v, from u = v = 0 on the
//!   polynomial scaled to roots of size 1), its two roots and the quartic
//!   quotient's four in closed form;
//! * otherwise, and whenever Bairstow's iteration does not converge: the
//!   eigenvalues of the balanced companion matrix by the Francis
//!   double-shift QR iteration, eigenvalues only (EISPACK's `balanc` and
//!   `hqr`, as in Numerical Recipes §11.5–11.6).
//!
//! Each root is then refined by a Newton step on the polynomial itself when
//! that lowers |p| (so the deflated roots carry no error of the division).

use crate::stability::Complex64;

/// The largest backward error (|p(z)| over Σ|a_k||z|^k) a root of the
/// closed-form paths may have; beyond it the QR iteration is used.
const FAST_PATH_BACKWARD_ERROR: f64 = 1e-13;

/// The largest degree [`roots`] takes.
pub const MAX_DEGREE: usize = 8;

/// Why [`roots`] gave no answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RootsError {
    /// The degree is 0 or above [`MAX_DEGREE`], or the leading
    /// coefficient is 0 or not finite.
    Degree,
    /// The QR iteration did not converge in 30 sweeps for one root.
    NoConvergence,
}

/// A square matrix of up to 15 × 15, 1-based (row and column 0 unused) as
/// the algorithms are written, stored flat: `(i, j)` at `16 i + j`, the
/// index masked so that it never needs a bounds check.
#[derive(Clone, Copy)]
struct Square([f64; 256]);

impl std::ops::Index<(usize, usize)> for Square {
    type Output = f64;
    #[inline(always)]
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        &self.0[(i * 16 + j) & 255]
    }
}

impl std::ops::IndexMut<(usize, usize)> for Square {
    #[inline(always)]
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        &mut self.0[(i * 16 + j) & 255]
    }
}

/// The roots of a₀ + a₁ x + … + a_d x^d (`a` ascending, a_d ≠ 0), in the
/// order the iteration finds them.
pub fn roots(a: &[f64], out: &mut [Complex64]) -> Result<usize, RootsError> {
    let d = a.len().saturating_sub(1);
    let lead = *a.last().ok_or(RootsError::Degree)?;
    if d == 0 || d > MAX_DEGREE || lead == 0.0 || !lead.is_finite() || out.len() < d {
        return Err(RootsError::Degree);
    }
    // The closed forms, kept when every root they give is a root of `a`
    // to a backward error of FAST_PATH_BACKWARD_ERROR (a badly scaled
    // polynomial can defeat them; the QR iteration then answers).
    let fast: Option<[Complex64; 6]> = match d {
        4 => {
            let q = crate::quartic::roots([a[0], a[1], a[2], a[3], a[4]]);
            let zero = Complex64::new(0.0, 0.0);
            Some([q[0], q[1], q[2], q[3], zero, zero])
        }
        6 => bairstow_sextic(a),
        _ => None,
    };
    if let Some(z) = fast {
        let mut worst = 0.0f64;
        for (o, z) in out.iter_mut().zip(&z[..d]) {
            let (root, residual) = polish(a, *z);
            *o = root;
            worst = worst.max(relative(residual, a, root));
        }
        if worst <= FAST_PATH_BACKWARD_ERROR {
            return Ok(d);
        }
    }
    // The companion matrix: first row −a_{d−k}/a_d, ones below the
    // diagonal.
    let mut h = Square([0.0; 256]);
    for j in 1..=d {
        h[(1, j)] = -a[d - j] / lead;
    }
    for j in 2..=d {
        h[(j, j - 1)] = 1.0;
    }
    balance(&mut h, d);
    let mut wr = [0.0; MAX_DEGREE + 1];
    let mut wi = [0.0; MAX_DEGREE + 1];
    hqr(&mut h, d, &mut wr, &mut wi)?;
    for k in 0..d {
        let z = Complex64::new(wr[k + 1], wi[k + 1]);
        out[k] = polish(a, z).0;
    }
    Ok(d)
}

/// The division of `a` (degree n ≥ 2, ascending) by x² + u x + v: the
/// quotient (degree n − 2) into `q` and the remainder R₁ x + R₀.
fn divide(a: &[f64], u: f64, v: f64, q: &mut [f64]) -> (f64, f64) {
    let n = a.len() - 1;
    let (mut q1, mut q2) = (0.0, 0.0); // q_{j−1}, q_j
    for j in (2..=n).rev() {
        let qj = a[j] - u * q1 - v * q2;
        q[j - 2] = qj;
        q2 = q1;
        q1 = qj;
    }
    // Now q1 = q_0, q2 = q_1.
    (a[1] - u * q1 - v * q2, a[0] - v * q1)
}

/// The six roots of the sextic `a` through a real quadratic factor found by
/// Bairstow's iteration, or None when it does not converge in 40 steps.
fn bairstow_sextic(a: &[f64]) -> Option<[Complex64; 6]> {
    // Scale x = σ y so that the scaled coefficients b_k = a_k σ^k have
    // b_0 and b_6 of one size (roots near the unit circle on average).
    let (a0, a6) = (a[0].abs(), a[6].abs());
    let sigma = if a0 > 0.0 {
        (a0 / a6).powf(1.0 / 6.0)
    } else {
        1.0
    };
    if !sigma.is_finite() || sigma == 0.0 {
        return None;
    }
    let mut b = [0.0; 7];
    let mut power = 1.0;
    for (bk, ak) in b.iter_mut().zip(a) {
        *bk = ak * power;
        power *= sigma;
    }
    let (mut u, mut v) = (0.0, 0.0);
    let mut q = [0.0; 5];
    let mut q2 = [0.0; 3];
    let mut converged = false;
    for _ in 0..40 {
        let (r1, r0) = divide(&b, u, v, &mut q);
        // ∂/∂v of the remainder is −(the remainder of Q), ∂/∂u is
        // −(x × that, reduced).
        let (s1, s0) = divide(&q, u, v, &mut q2);
        let (ju1, ju0) = (-(s0 - u * s1), v * s1);
        let (jv1, jv0) = (-s1, -s0);
        let det = ju1 * jv0 - jv1 * ju0;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let du = (-r1 * jv0 + jv1 * r0) / det;
        let dv = (-ju1 * r0 + ju0 * r1) / det;
        u += du;
        v += dv;
        if du.abs() <= 1e-15 * (1.0 + u.abs()) && dv.abs() <= 1e-15 * (1.0 + v.abs()) {
            converged = true;
            break;
        }
    }
    if !converged || !u.is_finite() || !v.is_finite() {
        return None;
    }
    divide(&b, u, v, &mut q);
    let quotient = crate::quartic::roots(q);
    let pair = quadratic_roots(u, v);
    let mut out = [Complex64::new(0.0, 0.0); 6];
    for (o, y) in out.iter_mut().zip(pair.iter().chain(&quotient)) {
        *o = y * sigma;
    }
    Some(out)
}

/// The roots of x² + u x + v, the larger by the formula and the smaller
/// from their product (no cancellation).
fn quadratic_roots(u: f64, v: f64) -> [Complex64; 2] {
    let disc = u * u - 4.0 * v;
    if disc >= 0.0 {
        let big = -0.5 * (u + disc.sqrt().copysign(u));
        let small = if big != 0.0 { v / big } else { 0.0 };
        [Complex64::new(big, 0.0), Complex64::new(small, 0.0)]
    } else {
        let im = 0.5 * (-disc).sqrt();
        [Complex64::new(-0.5 * u, im), Complex64::new(-0.5 * u, -im)]
    }
}

/// One Newton step z − p(z)/p'(z), kept only when it lowers |p|: the root
/// kept and |p| there (for [`relative`], without evaluating p again).
fn polish(a: &[f64], z: Complex64) -> (Complex64, f64) {
    let (p, dp) = horner(a, z);
    if dp.norm_sqr() == 0.0 || !p.is_finite() {
        return (z, p.norm());
    }
    let next = z - p / dp;
    if !next.is_finite() {
        return (z, p.norm());
    }
    let (q, _) = horner(a, next);
    if q.norm_sqr() < p.norm_sqr() {
        (next, q.norm())
    } else {
        (z, p.norm())
    }
}

/// |p(z)| over Σ|a_k||z|^k: how far `a` must move for `z` to be its root,
/// relatively.
pub fn backward_error(a: &[f64], z: Complex64) -> f64 {
    relative(horner(a, z).0.norm(), a, z)
}

/// [`backward_error`] of `z` from the |p(z)| `residual` already known.
fn relative(residual: f64, a: &[f64], z: Complex64) -> f64 {
    let r = z.norm();
    let mut scale = 0.0;
    let mut power = 1.0;
    for c in a {
        scale += c.abs() * power;
        power *= r;
    }
    if scale == 0.0 { 0.0 } else { residual / scale }
}

/// p(z) and p'(z).
fn horner(a: &[f64], z: Complex64) -> (Complex64, Complex64) {
    let mut p = Complex64::new(0.0, 0.0);
    let mut dp = Complex64::new(0.0, 0.0);
    for &c in a.iter().rev() {
        dp = dp * z + p;
        p = p * z + c;
    }
    (p, dp)
}

/// Balances the upper Hessenberg `a` (n × n) by a diagonal similarity of
/// powers of 2, so that rows and columns have comparable norms. At most
/// [`crate::tolerances::BALANCE_MAX_SWEEPS`] sweeps: balancing only helps
/// the accuracy (any diagonal similarity keeps the eigenvalues), and on a
/// matrix whose norms overflow or underflow the sweeps need not settle.
fn balance(a: &mut Square, n: usize) {
    const RADIX: f64 = 2.0;
    let sqrdx = RADIX * RADIX;
    let mut done = false;
    let mut sweeps = 0;
    while !done && sweeps < crate::tolerances::BALANCE_MAX_SWEEPS {
        sweeps += 1;
        done = true;
        for i in 1..=n {
            let (mut r, mut c) = (0.0, 0.0);
            for j in 1..=n {
                if j != i {
                    c += a[(j, i)].abs();
                    r += a[(i, j)].abs();
                }
            }
            // Norms that are 0, or that overflowed: nothing to balance.
            if c == 0.0 || r == 0.0 || !(c.is_finite() && r.is_finite()) {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut g = r / RADIX;
            while c < g {
                f *= RADIX;
                c *= sqrdx;
            }
            g = r * RADIX;
            while c > g {
                f /= RADIX;
                c /= sqrdx;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                let g = 1.0 / f;
                for j in 1..=n {
                    a[(i, j)] *= g;
                }
                for j in 1..=n {
                    a[(j, i)] *= f;
                }
            }
        }
    }
}

/// The eigenvalues of the upper Hessenberg `a` (n × n, destroyed) into
/// `wr`, `wi` (1-based): the Francis double-shift QR iteration with
/// deflation, exceptional shifts after 10 and 20 sweeps.
#[allow(clippy::many_single_char_names)]
fn hqr(a: &mut Square, n: usize, wr: &mut [f64], wi: &mut [f64]) -> Result<(), RootsError> {
    let mut anorm = 0.0;
    for i in 1..=n {
        for j in i.saturating_sub(1).max(1)..=n {
            anorm += a[(i, j)].abs();
        }
    }
    let mut nn = n;
    let mut t = 0.0;
    let (mut p, mut q, mut r, mut s, mut w, mut x, mut y, mut z);
    while nn >= 1 {
        let mut its = 0;
        loop {
            // The smallest l with a negligible subdiagonal a[(l, l−1)].
            let mut l = nn;
            while l >= 2 {
                s = a[(l - 1, l - 1)].abs() + a[(l, l)].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a[(l, l - 1)].abs() + s == s {
                    a[(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            x = a[(nn, nn)];
            if l == nn {
                // One root.
                wr[nn] = x + t;
                wi[nn] = 0.0;
                nn -= 1;
                break;
            }
            y = a[(nn - 1, nn - 1)];
            w = a[(nn, nn - 1)] * a[(nn - 1, nn)];
            if l == nn - 1 {
                // Two roots.
                p = 0.5 * (y - x);
                q = p * p + w;
                z = q.abs().sqrt();
                x += t;
                if q >= 0.0 {
                    z = p + z.copysign(p);
                    wr[nn - 1] = x + z;
                    wr[nn] = if z != 0.0 { x - w / z } else { x + z };
                    wi[nn - 1] = 0.0;
                    wi[nn] = 0.0;
                } else {
                    wr[nn - 1] = x + p;
                    wr[nn] = x + p;
                    wi[nn - 1] = -z;
                    wi[nn] = z;
                }
                nn = nn.saturating_sub(2);
                break;
            }
            if its == 30 {
                return Err(RootsError::NoConvergence);
            }
            if its == 10 || its == 20 {
                // An exceptional shift.
                t += x;
                for i in 1..=nn {
                    a[(i, i)] -= x;
                }
                s = a[(nn, nn - 1)].abs() + a[(nn - 1, nn - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            its += 1;
            // Two consecutive small subdiagonal elements.
            let mut m = nn - 2;
            loop {
                z = a[(m, m)];
                r = x - z;
                s = y - z;
                p = (r * s - w) / a[(m + 1, m)] + a[(m, m + 1)];
                q = a[(m + 1, m + 1)] - z - r - s;
                r = a[(m + 2, m + 1)];
                s = p.abs() + q.abs() + r.abs();
                let inv = 1.0 / s;
                p *= inv;
                q *= inv;
                r *= inv;
                if m == l {
                    break;
                }
                let u = a[(m, m - 1)].abs() * (q.abs() + r.abs());
                let v = p.abs() * (a[(m - 1, m - 1)].abs() + z.abs() + a[(m + 1, m + 1)].abs());
                if u + v == v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=nn {
                a[(i, i - 2)] = 0.0;
                if i != m + 2 {
                    a[(i, i - 3)] = 0.0;
                }
            }
            // The double QR step on rows l..nn, columns m..nn.
            for k in m..nn {
                if k != m {
                    p = a[(k, k - 1)];
                    q = a[(k + 1, k - 1)];
                    r = if k != nn - 1 { a[(k + 2, k - 1)] } else { 0.0 };
                    x = p.abs() + q.abs() + r.abs();
                    if x != 0.0 {
                        let inv = 1.0 / x;
                        p *= inv;
                        q *= inv;
                        r *= inv;
                    }
                }
                s = (p * p + q * q + r * r).sqrt().copysign(p);
                if s == 0.0 {
                    continue;
                }
                if k == m {
                    if l != m {
                        a[(k, k - 1)] = -a[(k, k - 1)];
                    }
                } else {
                    a[(k, k - 1)] = -s * x;
                }
                p += s;
                let (inv_s, inv_p) = (1.0 / s, 1.0 / p);
                x = p * inv_s;
                y = q * inv_s;
                z = r * inv_s;
                q *= inv_p;
                r *= inv_p;
                for j in k..=nn {
                    p = a[(k, j)] + q * a[(k + 1, j)];
                    if k != nn - 1 {
                        p += r * a[(k + 2, j)];
                        a[(k + 2, j)] -= p * z;
                    }
                    a[(k + 1, j)] -= p * y;
                    a[(k, j)] -= p * x;
                }
                let mmin = nn.min(k + 3);
                for i in l..=mmin {
                    p = x * a[(i, k)] + y * a[(i, k + 1)];
                    if k != nn - 1 {
                        p += z * a[(i, k + 2)];
                        a[(i, k + 2)] -= p * r;
                    }
                    a[(i, k + 1)] -= p * q;
                    a[(i, k)] -= p;
                }
            }
            if l >= nn - 1 {
                break;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The coefficients (ascending) of the monic polynomial with `roots`.
    fn from_roots(roots: &[Complex64]) -> Vec<f64> {
        let mut c = vec![Complex64::new(1.0, 0.0)];
        for &r in roots {
            let mut next = vec![Complex64::new(0.0, 0.0); c.len() + 1];
            for (k, &x) in c.iter().enumerate() {
                next[k + 1] += x;
                next[k] -= x * r;
            }
            c = next;
        }
        c.iter().map(|z| z.re).collect()
    }

    #[test]
    fn known_roots_are_found() {
        let c = |re, im| Complex64::new(re, im);
        let cases: Vec<Vec<Complex64>> = vec![
            vec![c(2.0, 0.0)],
            vec![c(-1.0, 3.0), c(-1.0, -3.0)],
            vec![
                c(1.0, 0.0),
                c(2.0, 0.0),
                c(3.0, 0.0),
                c(0.0, 1.0),
                c(0.0, -1.0),
                c(-1e-3, 0.0),
            ],
            // A root at 0, and a weave-like pair beside capsize and castor
            // roots of the leaning rider's kind.
            vec![
                c(0.0, 0.0),
                c(0.4, 5.0),
                c(0.4, -5.0),
                c(-14.0, 0.0),
                c(-0.3, 0.0),
                c(-60.0, 0.0),
            ],
            vec![c(-1.0, 0.0); 2],
        ];
        for want in cases {
            let a = from_roots(&want);
            let mut got = [Complex64::new(0.0, 0.0); MAX_DEGREE];
            let d = roots(&a, &mut got).expect("roots");
            assert_eq!(d, want.len());
            let mut unused = want.clone();
            for z in &got[..d] {
                let (k, dist) = unused
                    .iter()
                    .enumerate()
                    .map(|(k, w)| (k, (z - w).norm()))
                    .min_by(|x, y| x.1.total_cmp(&y.1))
                    .expect("a root left");
                // A double root is found to about the square root of the
                // precision.
                let tolerance = if want.len() == 2 && want[0] == want[1] {
                    1e-7
                } else {
                    1e-10
                };
                assert!(
                    dist <= tolerance * (1.0 + unused[k].norm()),
                    "{got:?} vs {want:?}"
                );
                unused.remove(k);
            }
        }
    }

    #[test]
    fn random_polynomials_have_small_backward_errors() {
        // A deterministic generator: no dependency for the unit test.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst = 0.0f64;
        for degree in 1..=MAX_DEGREE {
            for _ in 0..200 {
                let a: Vec<f64> = (0..=degree)
                    .map(|_| (2.0 * uniform() - 1.0) * 10f64.powf(6.0 * uniform() - 3.0))
                    .collect();
                let mut z = [Complex64::new(0.0, 0.0); MAX_DEGREE];
                let d = roots(&a, &mut z).expect("roots");
                assert_eq!(d, degree);
                for root in &z[..d] {
                    worst = worst.max(backward_error(&a, *root));
                }
                // Complex roots come in conjugate pairs.
                for root in &z[..d] {
                    if root.im != 0.0 {
                        assert!(
                            z[..d]
                                .iter()
                                .any(|w| (w - root.conj()).norm() <= 1e-8 * (1.0 + root.norm()))
                        );
                    }
                }
            }
        }
        println!("random polynomials of degree 1–8: worst backward error {worst:.1e}");
        assert!(worst < 1e-12, "worst backward error {worst:e}");
    }

    #[test]
    fn what_cannot_be_solved_is_an_error() {
        let mut z = [Complex64::new(0.0, 0.0); MAX_DEGREE];
        assert_eq!(roots(&[1.0], &mut z), Err(RootsError::Degree));
        assert_eq!(roots(&[1.0, 0.0], &mut z), Err(RootsError::Degree));
        assert_eq!(roots(&[1.0, f64::NAN], &mut z), Err(RootsError::Degree));
        assert_eq!(roots(&[1.0; 10], &mut z), Err(RootsError::Degree));
        assert_eq!(roots(&[], &mut z), Err(RootsError::Degree));
    }
}
