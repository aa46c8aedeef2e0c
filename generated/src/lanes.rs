//! What the generated closed forms compute with besides arithmetic: the
//! sine and cosine of the steer axis tilt, and [`Lanes`], one number for
//! each of [`LANES`] bicycles, the layout of the vectorized functions
//! (`closed_forms::canonical_chunks`).
//!
//! Written by hand (it is not derived).

/// How many bicycles one [`Lanes`] holds: 8, one AVX-512 register or two
/// AVX2 registers of `f64`.
pub const LANES: usize = 8;

/// One `f64` per bicycle of a chunk of [`LANES`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes(pub [f64; LANES]);

impl Lanes {
    /// Every lane `x`.
    pub fn splat(x: f64) -> Self {
        Lanes([x; LANES])
    }
}

/// |x| up to which [`sin_cos`] uses its own kernel: 3π/4 covers every
/// valid steer axis tilt (|λ| < π/2) with room to spare.
pub const KERNEL_RANGE: f64 = 2.356194490192345;

/// (sin x, cos x), within an ulp or so of the correctly rounded values.
///
/// For |x| ≤ [`KERNEL_RANGE`] (every valid λ) this is fdlibm's polynomial
/// kernels on [−π/4, π/4], inlined and without branches, so that the
/// compiler can vectorize it across bicycles; above π/4 they are taken at
/// π/2 − |x|, computed with π/2 in two parts (exact to about 1e-33), which
/// keeps cos x's relative accuracy as x → π/2. Elsewhere, and for NaN and
/// infinities, it is the standard library's.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if in_kernel(x) {
        kernel(x)
    } else {
        std_sin_cos(x)
    }
}

/// The standard library's, out of line: inlined, the compiler may compute
/// it on every call (it has no side effects) and then choose.
#[cold]
#[inline(never)]
fn std_sin_cos(x: f64) -> (f64, f64) {
    x.sin_cos()
}

/// Whether [`sin_cos`] computes `x` by its own kernel (false for NaN).
#[inline(always)]
pub(crate) fn in_kernel(x: f64) -> bool {
    x.abs() <= KERNEL_RANGE
}

/// π/2 as the nearest double, and the rest of it.
const PIO2_HI: f64 = std::f64::consts::FRAC_PI_2;
const PIO2_LO: f64 = 6.123233995736766e-17;

/// The kernel of [`sin_cos`], for |x| ≤ [`KERNEL_RANGE`] (wrong beyond
/// it): no branch, so that a loop over bicycles that calls it vectorizes.
#[inline(always)]
pub(crate) fn kernel(x: f64) -> (f64, f64) {
    let a = x.abs();
    let folded = a > std::f64::consts::FRAC_PI_4;
    // PIO2_HI − a is exact (Sterbenz) for a in [π/4, 3π/4].
    let r = if folded { (PIO2_HI - a) + PIO2_LO } else { a };
    let (s, c) = (kernel_sin(r), kernel_cos(r));
    let (s, c) = if folded { (c, s) } else { (s, c) };
    (s.copysign(x), c)
}

/// fdlibm's __kernel_sin on [−π/4, π/4] (error below 1 ulp), its
/// coefficients as fdlibm prints them.
#[inline(always)]
#[allow(clippy::excessive_precision)]
fn kernel_sin(x: f64) -> f64 {
    const S1: f64 = -1.66666666666666324348e-01;
    const S2: f64 = 8.33333333332248946124e-03;
    const S3: f64 = -1.98412698298579493134e-04;
    const S4: f64 = 2.75573137070700676789e-06;
    const S5: f64 = -2.50507602534068634195e-08;
    const S6: f64 = 1.58969099521155010221e-10;
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x + v * (S1 + z * r)
}

/// fdlibm's __kernel_cos on [−π/4, π/4] (error below 1 ulp), its
/// coefficients as fdlibm prints them.
#[inline(always)]
#[allow(clippy::excessive_precision)]
fn kernel_cos(x: f64) -> f64 {
    const C1: f64 = 4.16666666666666019037e-02;
    const C2: f64 = -1.38888888888741095749e-03;
    const C3: f64 = 2.48015872894767294178e-05;
    const C4: f64 = -2.75573143513906633035e-07;
    const C5: f64 = 2.08757232129817482790e-09;
    const C6: f64 = -1.13596475577881948265e-11;
    let z = x * x;
    let r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + z * r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units in the last place.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    #[test]
    fn agrees_with_the_standard_library_to_two_ulps() {
        let mut worst: f64 = 0.0;
        let n = 200_000;
        for k in 0..=n {
            let x = KERNEL_RANGE * (2.0 * k as f64 / n as f64 - 1.0);
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst = worst.max(ulps(s, s0)).max(ulps(c, c0));
        }
        // Near the fold at π/4, near π/2 (cos λ small) and near zero.
        for centre in [std::f64::consts::FRAC_PI_4, PIO2_HI, 0.0] {
            let mut x = centre;
            for _ in 0..2000 {
                for y in [x, -x] {
                    let (s, c) = sin_cos(y);
                    let (s0, c0) = y.sin_cos();
                    worst = worst.max(ulps(s, s0)).max(ulps(c, c0));
                }
                x = x.next_up();
            }
        }
        assert!(worst <= 2.0, "{worst} ulps");
    }

    #[test]
    fn cos_keeps_its_relative_accuracy_at_a_right_angle() {
        // cos(PIO2_HI) = π/2 − PIO2_HI to about 1e-33.
        let (s, c) = sin_cos(PIO2_HI);
        assert_eq!(s, 1.0);
        assert!(ulps(c, 6.123233995736766e-17) <= 1.0, "{c}");
    }

    #[test]
    fn outside_the_kernel_is_the_standard_library() {
        for x in [3.0, -10.0, 1e10, f64::INFINITY, f64::NAN] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(s.to_bits() == s0.to_bits() && c.to_bits() == c0.to_bits());
            assert!(!in_kernel(x));
        }
    }
}
