//! Appendix A written by hand the way a careful programmer would: every
//! intermediate quantity (A.1)–(A.19) computed once, sin λ and cos λ once,
//! each formula as the paper prints it. This is the honest anchor for the
//! speed of the generated `canonical()` (`appendix_a` is the naive
//! transcription, in which each function recomputes what it needs), and
//! [`canonical_with_reciprocals`] the stricter one: the same with each
//! division a multiplication by a reciprocal computed once.
//!
//! It is generic over the number type so that running it on [`Counted`]
//! counts its operations: the figures reported beside the generated code's.

use std::cell::Cell;
use std::ops::{Add, Div, Mul, Neg, Sub};

use whipple_generated::Parameters;

/// The arithmetic the anchor needs.
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    fn of(x: f64) -> Self;
    fn sin_cos(self) -> (Self, Self);
}

impl Real for f64 {
    #[inline(always)]
    fn of(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
}

/// M, C1, K0, K2, each row-major (φφ, φδ, δφ, δδ), as the generated
/// `canonical()` returns them.
#[inline]
pub fn canonical<T: Real>(p: &Parameters) -> [[T; 4]; 4] {
    transcription::<T, false>(p)
}

/// [`canonical`] as a careful programmer who also knows the cost of a
/// division would write it: 1/w, 1/r_R, 1/r_F and 1/m_A computed once and
/// multiplied by, and m_T x_T, m_T z_T (all the entries need) summed
/// without dividing by m_T. The stricter anchor.
#[inline]
pub fn canonical_with_reciprocals<T: Real>(p: &Parameters) -> [[T; 4]; 4] {
    transcription::<T, true>(p)
}

/// Appendix A, each quantity once; with `RECIPROCALS`, each division a
/// multiplication by a reciprocal computed once.
#[inline(always)]
fn transcription<T: Real, const RECIPROCALS: bool>(p: &Parameters) -> [[T; 4]; 4] {
    let v = T::of;
    let (w, c) = (v(p.w), v(p.c));
    let (r_r, m_r, i_rxx, i_ryy) = (v(p.r_r), v(p.m_r), v(p.i_rxx), v(p.i_ryy));
    let (x_b, z_b, m_b) = (v(p.x_b), v(p.z_b), v(p.m_b));
    let (i_bxx, i_bzz, i_bxz) = (v(p.i_bxx), v(p.i_bzz), v(p.i_bxz));
    let (x_h, z_h, m_h) = (v(p.x_h), v(p.z_h), v(p.m_h));
    let (i_hxx, i_hzz, i_hxz) = (v(p.i_hxx), v(p.i_hzz), v(p.i_hxz));
    let (r_f, m_f, i_fxx, i_fyy) = (v(p.r_f), v(p.m_f), v(p.i_fxx), v(p.i_fyy));
    let (s, co) = v(p.lambda).sin_cos();
    let two = v(2.0);
    let one = v(1.0);
    let (inv_w, inv_r_r, inv_r_f) = if RECIPROCALS {
        (one / w, one / r_r, one / r_f)
    } else {
        (one, one, one)
    };
    // a / b, or a times the reciprocal of b computed once.
    let over = |a: T, b: T, inv_b: T| if RECIPROCALS { a * inv_b } else { a / b };

    // (A.1)–(A.3), and m_T x_T, m_T z_T
    let m_t = m_r + m_b + m_h + m_f;
    let mx_t_sum = x_b * m_b + x_h * m_h + w * m_f;
    let mz_t_sum = -r_r * m_r + z_b * m_b + z_h * m_h - r_f * m_f;
    let (mx_t, mz_t) = if RECIPROCALS {
        (mx_t_sum, mz_t_sum)
    } else {
        let (x_t, z_t) = (mx_t_sum / m_t, mz_t_sum / m_t);
        (m_t * x_t, m_t * z_t)
    };
    // (A.4), (A.5)
    let i_txx = i_rxx
        + i_bxx
        + i_hxx
        + i_fxx
        + m_r * r_r * r_r
        + m_b * z_b * z_b
        + m_h * z_h * z_h
        + m_f * r_f * r_f;
    let i_txz = i_bxz + i_hxz - m_b * x_b * z_b - m_h * x_h * z_h + m_f * w * r_f;
    // (A.6), (A.7)
    let (i_rzz, i_fzz) = (i_rxx, i_fxx);
    let i_tzz = i_rzz + i_bzz + i_hzz + i_fzz + m_b * x_b * x_b + m_h * x_h * x_h + m_f * w * w;
    // (A.8), (A.9)
    let m_a = m_h + m_f;
    let inv_m_a = if RECIPROCALS { one / m_a } else { one };
    let x_a = over(x_h * m_h + w * m_f, m_a, inv_m_a);
    let z_a = over(z_h * m_h - r_f * m_f, m_a, inv_m_a);
    // (A.10)–(A.12)
    let (dx_h, dz_h) = (x_h - x_a, z_h - z_a);
    let (dx_f, dz_f) = (w - x_a, -r_f - z_a);
    let i_axx = i_hxx + i_fxx + m_h * dz_h * dz_h + m_f * dz_f * dz_f;
    let i_axz = i_hxz - m_h * dx_h * dz_h - m_f * dx_f * dz_f;
    let i_azz = i_hzz + i_fzz + m_h * dx_h * dx_h + m_f * dx_f * dx_f;
    // (A.13)–(A.16)
    let u_a = (x_a - w - c) * co - z_a * s;
    let i_all = m_a * u_a * u_a + i_axx * s * s + two * i_axz * s * co + i_azz * co * co;
    let i_alx = -m_a * u_a * z_a + i_axx * s + i_axz * co;
    let i_alz = m_a * u_a * x_a + i_axz * s + i_azz * co;
    // (A.17)–(A.19)
    let mu = over(c, w, inv_w) * co;
    let s_r = over(i_ryy, r_r, inv_r_r);
    let s_f = over(i_fyy, r_f, inv_r_f);
    let s_t = s_r + s_f;
    let s_a = m_a * u_a + mu * mx_t;

    // (A.20), (A.22), (A.24), (A.26)
    let zero = v(0.0);
    let m_pd = i_alx + mu * i_txz;
    let m = [
        i_txx,
        m_pd,
        m_pd,
        i_all + two * mu * i_alz + mu * mu * i_tzz,
    ];
    let k0 = [mz_t, -s_a, -s_a, -s_a * s];
    let k2 = [
        zero,
        over((s_t - mz_t) * co, w, inv_w),
        zero,
        over((s_a + s_f * s) * co, w, inv_w),
    ];
    let c1 = [
        zero,
        mu * s_t + s_f * co + over(i_txz, w, inv_w) * co - mu * mz_t,
        -(mu * s_t + s_f * co),
        over(i_alz, w, inv_w) * co + mu * (s_a + over(i_tzz, w, inv_w) * co),
    ];
    [m, c1, k0, k2]
}

/// Operation counts of straight-line code.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Operations {
    /// Additions and subtractions.
    pub adds: usize,
    pub multiplies: usize,
    pub divides: usize,
    /// Negations (a sign flip, usually folded by the compiler).
    pub negations: usize,
    /// Calls of sin and cos (sin_cos counts as two).
    pub calls: usize,
}

thread_local! {
    static COUNT: Cell<Operations> = const {
        Cell::new(Operations { adds: 0, multiplies: 0, divides: 0, negations: 0, calls: 0 })
    };
}

/// Counts one operation (outside the operator impls, where clippy would
/// take `+= 1` for a suspicious operator).
fn tally(f: impl FnOnce(&mut Operations)) {
    COUNT.with(|c| {
        let mut o = c.get();
        f(&mut o);
        c.set(o);
    });
}

fn bump(n: &mut usize) {
    *n += 1;
}

/// An `f64` that counts the operations done on it (per thread).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Counted(pub f64);

impl Counted {
    /// Runs `f` and returns the operations it did on `Counted` values.
    pub fn count<R>(f: impl FnOnce() -> R) -> (R, Operations) {
        COUNT.with(|c| c.set(Operations::default()));
        let r = f();
        (r, COUNT.with(|c| c.get()))
    }
}

macro_rules! counted_op {
    ($trait:ident, $method:ident, $field:ident, $op:tt) => {
        impl $trait for Counted {
            type Output = Counted;
            fn $method(self, rhs: Counted) -> Counted {
                tally(|o| bump(&mut o.$field));
                Counted(self.0 $op rhs.0)
            }
        }
    };
}
counted_op!(Add, add, adds, +);
counted_op!(Sub, sub, adds, -);
counted_op!(Mul, mul, multiplies, *);
counted_op!(Div, div, divides, /);

impl Neg for Counted {
    type Output = Counted;
    fn neg(self) -> Counted {
        tally(|o| bump(&mut o.negations));
        Counted(-self.0)
    }
}

impl Real for Counted {
    fn of(x: f64) -> Self {
        Counted(x)
    }
    fn sin_cos(self) -> (Self, Self) {
        tally(|o| {
            bump(&mut o.calls);
            bump(&mut o.calls);
        });
        let (s, c) = self.0.sin_cos();
        (Counted(s), Counted(c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{RandomBicycles, Space, relative_difference};

    #[test]
    fn agrees_with_the_naive_transcription() {
        for p in RandomBicycles::new(Space::Extreme, 3).take(2000) {
            let careful = canonical::<f64>(&p);
            let naive = crate::appendix_a::canonical(&p);
            let scale: f64 = naive.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max);
            for (a, b) in careful.iter().flatten().zip(naive.iter().flatten()) {
                assert!(
                    (a - b).abs() <= 1e-12 * scale || relative_difference(*a, *b) <= 1e-12,
                    "{a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn counting_sees_every_operation() {
        let p = Parameters::benchmark();
        let (k, ops) = Counted::count(|| canonical::<Counted>(&p));
        assert_eq!(k[0][0].0, canonical::<f64>(&p)[0][0]);
        assert_eq!(ops.calls, 2);
        assert!(ops.divides >= 10, "{ops:?}");
        assert!(ops.multiplies > ops.adds / 2, "{ops:?}");
    }
}
