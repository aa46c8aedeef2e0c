//! Interval arithmetic for the hands-free proof ([`crate::proof`]): an
//! [`Interval`] holds every real number a computation may have meant, and a
//! [`Dual`] carries, beside an interval value, intervals of its partial
//! derivatives in three unknowns. Both are [`Real`], so the derived
//! programs ([`whipple_generated::nonlinear::equilibrium_in`],
//! [`whipple_generated::nonlinear::contact_height_in`]) run on them.
//!
//! Each operation rounds to nearest and then widens its result by one unit
//! in the last place each way (`next_down`, `next_up`), which encloses
//! the exact result of an IEEE operation that is correctly rounded
//! (addition, subtraction, multiplication, division, square root). The
//! sine and cosine come from the platform's `sin` and `cos` (glibc's err
//! by less than an ulp) and are widened by [`TRIG_SLACK`]. Whatever cannot
//! be enclosed (a division by an interval holding zero, a product of zero
//! and infinity) becomes the whole line, which never excludes anything.
//!
//! A hand-written type, not a crate: `inari`, the maintained interval
//! library, needs GMP and MPFR for the sine and a Haswell target CPU set
//! for the whole build, which the workspace cannot impose on its users.

use std::ops::{Add, Div, Mul, Neg, Sub};

use whipple_generated::Real;

/// What the sine and cosine of an interval's ends are widened by: four
/// units in the last place of 1, twice glibc's stated error bound.
pub const TRIG_SLACK: f64 = 4.0 * f64::EPSILON;

/// A closed interval [lo, hi] of reals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    /// The whole line.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };

    /// [lo, hi]; `lo ≤ hi` is the caller's to keep.
    pub const fn new(lo: f64, hi: f64) -> Self {
        Interval { lo, hi }
    }

    /// The one number `x`.
    pub const fn point(x: f64) -> Self {
        Interval { lo: x, hi: x }
    }

    /// The midpoint (a number within the interval, for bounded ones).
    pub fn mid(self) -> f64 {
        0.5 * self.lo + 0.5 * self.hi
    }

    pub fn width(self) -> f64 {
        self.hi - self.lo
    }

    /// Whether zero may be in it (also when it is not a number).
    pub fn may_hold_zero(self) -> bool {
        !(self.lo > 0.0 || self.hi < 0.0)
    }

    /// The largest absolute value in it.
    pub fn magnitude(self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// Whether it lies within the interior of `outer`.
    pub fn inside(self, outer: Interval) -> bool {
        self.lo > outer.lo && self.hi < outer.hi
    }

    /// The intersection, `None` when empty.
    pub fn meet(self, other: Interval) -> Option<Interval> {
        let (lo, hi) = (self.lo.max(other.lo), self.hi.min(other.hi));
        (lo <= hi).then_some(Interval { lo, hi })
    }

    /// Whether `x` lies in it.
    pub fn holds(self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// The halves below and above the midpoint.
    pub fn halves(self) -> (Interval, Interval) {
        let m = self.mid();
        (Interval::new(self.lo, m), Interval::new(m, self.hi))
    }

    /// Rounded to nearest [lo, hi], then widened by an ulp each way.
    fn widened(lo: f64, hi: f64) -> Self {
        if lo.is_nan() || hi.is_nan() {
            return Interval::ENTIRE;
        }
        Interval::new(lo.next_down(), hi.next_up())
    }

    fn square(self) -> Self {
        let (a, b) = (self.lo * self.lo, self.hi * self.hi);
        if self.lo >= 0.0 {
            Interval::widened(a, b)
        } else if self.hi <= 0.0 {
            Interval::widened(b, a)
        } else {
            Interval::new(0.0, a.max(b).next_up())
        }
    }
}

impl From<f64> for Interval {
    fn from(x: f64) -> Self {
        Interval::point(x)
    }
}

impl Add for Interval {
    type Output = Interval;
    fn add(self, o: Interval) -> Interval {
        Interval::widened(self.lo + o.lo, self.hi + o.hi)
    }
}

impl Sub for Interval {
    type Output = Interval;
    fn sub(self, o: Interval) -> Interval {
        Interval::widened(self.lo - o.hi, self.hi - o.lo)
    }
}

impl Neg for Interval {
    type Output = Interval;
    fn neg(self) -> Interval {
        Interval::new(-self.hi, -self.lo)
    }
}

impl Mul for Interval {
    type Output = Interval;
    fn mul(self, o: Interval) -> Interval {
        let p = [
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ];
        if p.iter().any(|x| x.is_nan()) {
            return Interval::ENTIRE;
        }
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Interval::widened(lo, hi)
    }
}

impl Div for Interval {
    type Output = Interval;
    fn div(self, o: Interval) -> Interval {
        if o.may_hold_zero() {
            return Interval::ENTIRE;
        }
        self * Interval::widened(1.0 / o.hi, 1.0 / o.lo)
    }
}

/// Whether `a + 2kπ` may lie in [lo, hi] for some integer k (generously:
/// within 1e-9, which only widens what it decides).
fn reaches(lo: f64, hi: f64, a: f64) -> bool {
    use std::f64::consts::TAU;
    let k = ((lo - a) / TAU).floor();
    (0..3).any(|j| {
        let x = a + (k + j as f64) * TAU;
        x >= lo - 1e-9 && x <= hi + 1e-9
    })
}

impl Real for Interval {
    fn sin_cos(self) -> (Interval, Interval) {
        use std::f64::consts::{FRAC_PI_2, PI};
        let unit = Interval::new(-1.0, 1.0);
        // Wider than 6 (or not finite): both functions may take any value.
        if self.width().is_nan() || self.width() >= 6.0 {
            return (unit, unit);
        }
        let (sin_lo, cos_lo) = self.lo.sin_cos();
        let (sin_hi, cos_hi) = self.hi.sin_cos();
        let mut sin = Interval::new(
            sin_lo.min(sin_hi) - TRIG_SLACK,
            sin_lo.max(sin_hi) + TRIG_SLACK,
        );
        let mut cos = Interval::new(
            cos_lo.min(cos_hi) - TRIG_SLACK,
            cos_lo.max(cos_hi) + TRIG_SLACK,
        );
        if reaches(self.lo, self.hi, FRAC_PI_2) {
            sin.hi = 1.0;
        }
        if reaches(self.lo, self.hi, -FRAC_PI_2) {
            sin.lo = -1.0;
        }
        if reaches(self.lo, self.hi, 0.0) {
            cos.hi = 1.0;
        }
        if reaches(self.lo, self.hi, PI) {
            cos.lo = -1.0;
        }
        (
            sin.meet(unit).unwrap_or(unit),
            cos.meet(unit).unwrap_or(unit),
        )
    }

    fn sqrt(self) -> Interval {
        if self.hi.is_nan() || self.hi < 0.0 {
            return Interval::ENTIRE;
        }
        Interval::new(
            self.lo.max(0.0).sqrt().next_down().max(0.0),
            self.hi.sqrt().next_up(),
        )
    }

    fn powi(self, n: i32) -> Interval {
        match n {
            2 => self.square(),
            _ => (1..n).fold(self, |r, _| r * self),
        }
    }
}

/// How many unknowns a [`Dual`] differentiates in.
pub const UNKNOWNS: usize = 3;

/// An interval value and intervals of its partial derivatives in
/// [`UNKNOWNS`] unknowns (forward-mode differentiation): over a box, the
/// value's range and the Jacobian's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual {
    pub value: Interval,
    pub slope: [Interval; UNKNOWNS],
}

impl Dual {
    /// Unknown `i` over `range`.
    pub fn unknown(i: usize, range: Interval) -> Self {
        let mut slope = [Interval::point(0.0); UNKNOWNS];
        slope[i] = Interval::point(1.0);
        Dual {
            value: range,
            slope,
        }
    }

    /// A quantity that does not vary.
    pub fn constant(value: Interval) -> Self {
        Dual {
            value,
            slope: [Interval::point(0.0); UNKNOWNS],
        }
    }

    fn map_slope(self, value: Interval, f: impl Fn(Interval) -> Interval) -> Self {
        Dual {
            value,
            slope: self.slope.map(f),
        }
    }
}

impl From<f64> for Dual {
    fn from(x: f64) -> Self {
        Dual::constant(Interval::point(x))
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual {
            value: self.value + o.value,
            slope: std::array::from_fn(|i| self.slope[i] + o.slope[i]),
        }
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual {
            value: self.value - o.value,
            slope: std::array::from_fn(|i| self.slope[i] - o.slope[i]),
        }
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        self.map_slope(-self.value, |s| -s)
    }
}

// The product and quotient rules: the slopes' sums and products are the
// rules', not slips.
#[allow(clippy::suspicious_arithmetic_impl)]
impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual {
            value: self.value * o.value,
            slope: std::array::from_fn(|i| self.slope[i] * o.value + self.value * o.slope[i]),
        }
    }
}

#[allow(clippy::suspicious_arithmetic_impl)]
impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        let q = self.value / o.value;
        Dual {
            value: q,
            slope: std::array::from_fn(|i| (self.slope[i] - q * o.slope[i]) / o.value),
        }
    }
}

impl Real for Dual {
    fn sin_cos(self) -> (Dual, Dual) {
        let (s, c) = self.value.sin_cos();
        (
            self.map_slope(s, |d| c * d),
            self.map_slope(c, |d| -(s * d)),
        )
    }

    fn sqrt(self) -> Dual {
        let r = self.value.sqrt();
        let twice = r + r;
        self.map_slope(r, |d| d / twice)
    }

    fn powi(self, n: i32) -> Dual {
        match n {
            2 => {
                let twice = self.value + self.value;
                self.map_slope(self.value.powi(2), |d| d * twice)
            }
            _ => (1..n).fold(self, |r, _| r * self),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small generator of numbers (xorshift), for sampling.
    fn numbers(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Points drawn in two intervals, the operations' results on them
    /// (in f64) inside the operations' intervals.
    #[test]
    fn operations_enclose_their_results_on_sampled_points() {
        let mut u = numbers(7);
        for _ in 0..2000 {
            let a0 = 20.0 * u() - 10.0;
            let b0 = 20.0 * u() - 10.0;
            let a = Interval::new(a0, a0 + 3.0 * u());
            let b = Interval::new(b0, b0 + 3.0 * u());
            let (x, y) = (a.lo + u() * a.width(), b.lo + u() * b.width());
            assert!((a + b).holds(x + y));
            assert!((a - b).holds(x - y));
            assert!((a * b).holds(x * y));
            assert!((a / b).holds(x / y), "{a:?} / {b:?}");
            let (s, c) = a.sin_cos();
            assert!(s.holds(x.sin()) && c.holds(x.cos()), "{a:?}: {s:?} {c:?}");
            assert!(a.powi(2).holds(x * x) && a.powi(3).holds(x * x * x));
            let r = Interval::new(a.lo.abs(), a.lo.abs() + 1.0);
            assert!(r.sqrt().holds((r.lo + 0.5).sqrt()));
        }
    }

    /// The sine and cosine of an interval holding an extremum reach it.
    #[test]
    fn sine_and_cosine_reach_their_extrema() {
        use std::f64::consts::{FRAC_PI_2, PI};
        let (s, c) = Interval::new(FRAC_PI_2 - 0.1, FRAC_PI_2 + 0.1).sin_cos();
        assert_eq!(s.hi, 1.0);
        assert!(c.lo < -0.09 && c.hi > 0.09);
        let (s, c) = Interval::new(PI - 0.1, PI + 0.2).sin_cos();
        assert_eq!(c.lo, -1.0);
        assert!(s.lo < -0.19 && s.hi > 0.09);
        let (s, c) = Interval::new(-7.0, 0.0).sin_cos();
        assert_eq!((s.lo, s.hi, c.lo, c.hi), (-1.0, 1.0, -1.0, 1.0));
    }

    /// A dual's slopes hold the derivative, by differences at sampled
    /// points of f(x, y) = sin(x)·y² / √(1 + x²).
    #[test]
    fn dual_slopes_hold_the_derivatives() {
        let f = |x: Dual, y: Dual| -> Dual {
            let (s, _) = x.sin_cos();
            s * y.powi(2) / (Dual::from(1.0) + x.powi(2)).sqrt()
        };
        let g = |x: f64, y: f64| x.sin() * y * y / (1.0 + x * x).sqrt();
        let (xs, ys) = (Interval::new(0.3, 0.5), Interval::new(-1.0, -0.8));
        let d = f(Dual::unknown(0, xs), Dual::unknown(1, ys));
        let h = 1e-6;
        for (x, y) in [(0.35, -0.9), (0.45, -0.85), (0.31, -0.99)] {
            assert!(d.value.holds(g(x, y)));
            let dx = (g(x + h, y) - g(x - h, y)) / (2.0 * h);
            let dy = (g(x, y + h) - g(x, y - h)) / (2.0 * h);
            assert!(d.slope[0].holds(dx) && d.slope[1].holds(dy), "{d:?}");
        }
    }

    /// What cannot be enclosed is the whole line.
    #[test]
    fn division_by_an_interval_holding_zero_is_the_whole_line() {
        let q = Interval::new(1.0, 2.0) / Interval::new(-1.0, 1.0);
        assert_eq!(q, Interval::ENTIRE);
        assert_eq!(Interval::ENTIRE * Interval::point(0.0), Interval::ENTIRE);
    }
}
