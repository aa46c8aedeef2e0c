//! Stability analysis over the derived closed forms: eigenvalues, the
//! critical speeds of Table 2 (a), self-stable speed ranges and mode labels.
//!
//! Everything starts from the characteristic polynomial (6.5), whose
//! coefficients `closed_forms::characteristic` gives as polynomials in v.
//! Critical speeds are roots of polynomials in v built from them:
//! a0(v) (capsize, in closed form), the Hurwitz determinant
//! a3·a2·a1 − a4·a1² − a3²·a0 (weave) and the discriminant in s (double
//! roots). By Orlando's formula the Hurwitz determinant is a4² ∏(sᵢ + sⱼ)
//! over pairs, so with a4 = det M > 0 the real part of a root can change
//! sign only where a0 or that determinant vanishes: those speeds bound
//! the stable ranges exactly.

use serde::Serialize;

use crate::poly::{Poly, horner};
use crate::tolerances::{
    DOUBLE_ROOT_FLOOR_RELATIVE, DOUBLE_ROOT_MAX_ITERATIONS, DOUBLE_ROOT_RELATIVE,
    DOUBLE_ROOT_SCAN_FROM, DOUBLE_ROOT_SCAN_POINTS, DOUBLE_ROOT_SIDE_STEP, WEAVE_AXIS_RELATIVE,
};
use crate::{Bicycle, Parameters, closed_forms};

pub use num_complex::Complex64;

/// The name of an eigenmode, the way Meijaard et al. (2007) name them.
/// `Display` prints it in lower case (`weave`).
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// The oscillatory pair (lean and steer out of phase).
    Weave,
    /// The lean-dominated real root, slowly unstable above the capsize speed.
    Capsize,
    /// The large negative real root, steer-dominated.
    Castering,
    /// A second oscillatory pair, which some unusual bicycles have.
    Oscillatory,
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Mode::Weave => "weave",
            Mode::Capsize => "capsize",
            Mode::Castering => "castering",
            Mode::Oscillatory => "oscillatory",
        })
    }
}

/// A range of forward speed on which something holds, `low < v < high`;
/// `high` is `f64::INFINITY` for a range that never ends (in JSON,
/// `null`). `Display` prints `4.29 < v < 6.02 m/s` or `v > 2.75 m/s`, to
/// the precision asked (`{:.6}`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedRange {
    /// The lower end, m/s.
    pub low: f64,
    /// The upper end, m/s, or `f64::INFINITY`.
    #[serde(serialize_with = "crate::json::finite_or_null")]
    pub high: f64,
}

impl SpeedRange {
    /// Whether `low < v < high`.
    pub fn contains(&self, v: f64) -> bool {
        self.low < v && v < self.high
    }

    /// Whether the range ends at a finite speed.
    pub fn is_bounded(&self) -> bool {
        self.high.is_finite()
    }

    /// `high − low` (infinite for a range that never ends).
    pub fn width(&self) -> f64 {
        self.high - self.low
    }
}

impl std::fmt::Display for SpeedRange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let p = f.precision().unwrap_or(6);
        if self.is_bounded() {
            write!(f, "{:.p$} < v < {:.p$} m/s", self.low, self.high)
        } else {
            write!(f, "v > {:.p$} m/s", self.low)
        }
    }
}

/// Which way the number of real eigenvalues changes at a double root, as
/// the speed increases.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DoubleRootKind {
    /// Two real roots merge into a complex pair (two real roots fewer):
    /// the paper's v_d, where the weave appears.
    Merge,
    /// A complex pair splits into two real roots (two real roots more).
    Split,
}

impl std::fmt::Display for DoubleRootKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            DoubleRootKind::Merge => "two real roots merge into a complex pair",
            DoubleRootKind::Split => "a complex pair splits into two real roots",
        })
    }
}

/// A speed where two eigenvalues coincide on the real axis and the number
/// of real eigenvalues changes by two.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DoubleRoot {
    /// The forward speed, m/s.
    pub speed: f64,
    /// The double eigenvalue there, 1/s (real).
    pub root: f64,
    /// Which way the count of real eigenvalues changes.
    pub kind: DoubleRootKind,
}

/// One speed of a sweep: eigenvalues sorted as by
/// [`Bicycle::eigenvalues`] and each one's mode.
/// In JSON: `speed`, `eigenvalues` as `[re, im]` pairs and `modes`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SweepPoint {
    pub speed: f64,
    #[serde(serialize_with = "crate::json::complex_pairs")]
    pub eigenvalues: [Complex64; 4],
    pub modes: [Mode; 4],
    /// Which continuous root branch (0–3, the same across the sweep) each
    /// eigenvalue lies on, for drawing root loci.
    #[serde(skip)]
    pub branches: [usize; 4],
}

/// The coefficients a0..a4 of (6.5), each a polynomial in v.
fn in_speed(p: &Parameters) -> [Poly; 5] {
    polynomials(&closed_forms::characteristic(p))
}

/// The coefficients a0..a4 of (6.5) from `a[k][j]`, each a polynomial in v.
fn polynomials(a: &[[f64; 5]; 5]) -> [Poly; 5] {
    [0, 1, 2, 3, 4].map(|k| Poly(a[k].to_vec()))
}

/// The four eigenvalues at `v` of the bicycle whose characteristic
/// coefficients are `a`: see [`Bicycle::eigenvalues`].
pub(crate) fn eigenvalues_of(a: &[[f64; 5]; 5], v: f64) -> [Complex64; 4] {
    if v.abs() <= 1.0 {
        return quartic_roots(a.map(|a| horner(&a, v)));
    }
    let u = 1.0 / v;
    // a_k(v) / v^(4−k) = Σ_j a_kj u^(4−k−j), by Horner's rule in u.
    let scaled: [f64; 5] =
        std::array::from_fn(|k| a[k][..=4 - k].iter().fold(0.0, |acc, &c| acc * u + c));
    let mut roots = crate::quartic::roots(scaled).map(|t| t * v);
    sort(&mut roots);
    roots
}

/// [`Bicycle::stable_speeds`] of `p`, whose characteristic coefficients
/// are `a`.
fn stable_speeds_of(p: &Parameters, a: &[[f64; 5]; 5], v_max: f64) -> Vec<SpeedRange> {
    let mut cuts = vec![0.0];
    cuts.extend(closed_forms::capsize_speed(p).filter(|&v| v < v_max));
    cuts.extend(hurwitz_roots_of(a).into_iter().filter(|&v| v < v_max));
    cuts.push(v_max);
    stable_intervals(cuts, |v| eigenvalues_of(a, v).iter().all(|z| z.re < 0.0))
}

/// [`Bicycle::stable_speeds`] of many bicycles, in parallel over the
/// processor's cores, the characteristic coefficients of each chunk of
/// bicycles computed together by
/// [`closed_forms::characteristic_many`] (vectorized across bicycles).
/// The same ranges as one bicycle at a time, exactly.
pub fn stable_speeds_many(bicycles: &[Parameters], v_max: f64) -> Vec<Vec<SpeedRange>> {
    use rayon::prelude::*;
    /// Bicycles per task: enough to amortize the scheduling, few enough
    /// that both cores stay busy on small studies.
    const CHUNK: usize = 256;
    bicycles
        .par_chunks(CHUNK)
        .flat_map_iter(|chunk| {
            // Skate wheels evaluated at radius 1, as Bicycle::evaluated.
            let chunk: std::borrow::Cow<[Parameters]> =
                if chunk.iter().any(crate::bicycle::has_skate_wheel) {
                    chunk.iter().map(crate::bicycle::evaluated).collect()
                } else {
                    chunk.into()
                };
            let a = closed_forms::characteristic_many(&chunk);
            chunk
                .iter()
                .zip(a)
                .map(|(p, a)| stable_speeds_of(p, &a, v_max))
                .collect::<Vec<_>>()
        })
        .collect()
}

/// Roots of a4 s⁴ + a3 s³ + a2 s² + a1 s + a0 (`a` ascending), conjugate
/// pairs exact, sorted by real part and then imaginary part.
pub(crate) fn quartic_roots(a: [f64; 5]) -> [Complex64; 4] {
    let mut roots = crate::quartic::roots(a);
    sort(&mut roots);
    roots
}

fn sort(roots: &mut [Complex64; 4]) {
    roots.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
}

/// How many of `roots` are real.
fn real_count(roots: &[Complex64; 4]) -> usize {
    roots.iter().filter(|z| z.im == 0.0).count()
}

impl Bicycle {
    /// The coefficients [a0, a1, a2, a3, a4] of the characteristic
    /// polynomial (6.5) at forward speed `v`.
    pub fn characteristic_at(&self, v: f64) -> [f64; 5] {
        closed_forms::characteristic(&self.evaluated()).map(|a| horner(&a, v))
    }

    /// The four eigenvalues at forward speed `v`, sorted by real part, then
    /// imaginary part; conjugate pairs are exact conjugates.
    ///
    /// Above 1 m/s they are found as s = v t from the quartic in t whose
    /// coefficients are a_k(v) / v^(4−k) (each a_k has degree at most
    /// 4 − k in v), which stay of order one however large v is: the
    /// coefficients of (6.5) themselves overflow near 1e77 m/s.
    pub fn eigenvalues(&self, v: f64) -> [Complex64; 4] {
        eigenvalues_of(&closed_forms::characteristic(&self.evaluated()), v)
    }

    /// The capsize speed: where a real root crosses zero, the positive
    /// root of a0(v) = 0, from its closed form.
    pub fn capsize_speed(&self) -> Option<f64> {
        closed_forms::capsize_speed(&self.evaluated())
    }

    /// Every positive speed where a complex pair crosses the imaginary
    /// axis: the roots of the Hurwitz determinant at which the roots
    /// nearest the axis really are a complex pair (it also vanishes where
    /// two real roots are opposite, ±σ).
    pub fn weave_speeds(&self) -> Vec<f64> {
        hurwitz_roots(&self.evaluated())
            .into_iter()
            .filter(|&v| {
                let roots = self.eigenvalues(v);
                let nearest = roots
                    .iter()
                    .min_by(|x, y| x.re.abs().total_cmp(&y.re.abs()))
                    .expect("four roots");
                let scale = roots.iter().fold(1.0f64, |m, z| m.max(z.norm()));
                nearest.im != 0.0 && nearest.re.abs() <= WEAVE_AXIS_RELATIVE * scale
            })
            .collect()
    }

    /// The weave speed v_w: the lowest speed where the weave pair crosses
    /// the imaginary axis.
    pub fn weave_speed(&self) -> Option<f64> {
        self.weave_speeds().first().copied()
    }

    /// Every speed where two eigenvalues coincide and the number of real
    /// eigenvalues changes: where two real roots merge into a complex pair
    /// as the speed increases (the paper's v_d, [`DoubleRootKind::Merge`])
    /// and where a complex pair splits into two real roots
    /// ([`DoubleRootKind::Split`]), in increasing speed.
    ///
    /// The roots of the discriminant of (6.5) in s say where to look, but
    /// its coefficients can lose every digit to cancellation (a bicycle
    /// whose four eigenvalues nearly coincide), so the count of real
    /// eigenvalues is what decides: it is taken just below and above each
    /// root of the discriminant and on a logarithmic scan of
    /// [`DOUBLE_ROOT_SCAN_POINTS`] speeds up to well beyond every critical
    /// speed, and each change of two is located by bisection on the count
    /// and then refined by Newton's method on P = ∂P/∂s = 0.
    pub fn double_roots(&self) -> Vec<DoubleRoot> {
        let a = in_speed(&self.evaluated());
        let points = self.double_root_scan(&a);
        let count = |v: f64| real_count(&self.eigenvalues(v));
        let counts: Vec<usize> = points.iter().map(|&v| count(v)).collect();
        let mut out = Vec::new();
        for k in 1..points.len() {
            let (mut lo, hi) = (points[k - 1], points[k]);
            let mut n = counts[k - 1];
            // Each change of two inside (lo, hi] is one double root.
            while n != counts[k] {
                let v = change_from(&count, lo, hi, n);
                let after = count(v);
                let kind = if after < n {
                    DoubleRootKind::Merge
                } else {
                    DoubleRootKind::Split
                };
                let (v_refined, s) = double_root(&a, v, self.eigenvalues(v));
                let speed = if (v_refined - v).abs() <= DOUBLE_ROOT_SIDE_STEP * v {
                    v_refined
                } else {
                    v
                };
                out.push(DoubleRoot {
                    speed,
                    root: s,
                    kind,
                });
                lo = v;
                n = after;
            }
        }
        out
    }

    /// The speeds at which [`Bicycle::double_roots`] counts the real
    /// eigenvalues: 0, both sides of each positive root of the
    /// discriminant, a logarithmic scan, and a top beyond every critical
    /// speed, in increasing order.
    fn double_root_scan(&self, a: &[Poly; 5]) -> Vec<f64> {
        let disc = discriminant(a).even_part_in_square();
        let candidates: Vec<f64> = disc
            .real_roots_in(0.0, disc.root_bound())
            .into_iter()
            .map(f64::sqrt)
            .filter(|&v| v > 0.0 && v.is_finite())
            .collect();
        let mut top = candidates
            .iter()
            .copied()
            .fold(DOUBLE_ROOT_SCAN_FROM * 1e5, f64::max);
        top = top.max(self.capsize_speed().unwrap_or(0.0));
        // Every root of the Hurwitz determinant, weave or not: a bound, so
        // no need to classify them as weave_speeds does.
        top = hurwitz_roots(&self.evaluated())
            .into_iter()
            .fold(top, f64::max);
        let top = 4.0 * top;
        let mut points = vec![0.0, top];
        for &v in &candidates {
            let side = DOUBLE_ROOT_SIDE_STEP * v.max(1.0);
            points.extend([v - side, v + side].into_iter().filter(|&u| u > 0.0));
        }
        let ratio = (top / DOUBLE_ROOT_SCAN_FROM).powf(1.0 / DOUBLE_ROOT_SCAN_POINTS as f64);
        points.extend(
            (0..DOUBLE_ROOT_SCAN_POINTS).map(|k| DOUBLE_ROOT_SCAN_FROM * ratio.powi(k as i32)),
        );
        points.retain(|&v| v <= top);
        points.sort_by(f64::total_cmp);
        points.dedup();
        points
    }

    /// Every interval of forward speed in [0, v_max] on which all
    /// eigenvalues have negative real parts (self-stable), in order.
    /// `v_max` may be `f64::INFINITY`: a bicycle stable for all speeds
    /// above some v then has the range (v, ∞). An interval that ends at a
    /// finite `v_max` ends there because the examined speeds do, not at a
    /// stability boundary; ask with `f64::INFINITY` to know where it ends.
    pub fn stable_speeds(&self, v_max: f64) -> Vec<SpeedRange> {
        let p = self.evaluated();
        stable_speeds_of(&p, &closed_forms::characteristic(&p), v_max)
    }

    /// The eigenvalues at `v` with their modes, by a rule that looks at
    /// these four eigenvalues alone (stated at [`Bicycle::sweep`]), so a
    /// label is the same whatever other speeds are asked for.
    pub fn modes(&self, v: f64) -> [(Complex64, Mode); 4] {
        let roots = self.eigenvalues(v);
        let modes = label(&roots);
        [0, 1, 2, 3].map(|i| (roots[i], modes[i]))
    }

    /// Eigenvalues and modes across `speeds` (in the order given). Each
    /// speed's modes are those of [`Bicycle::modes`], from its eigenvalues
    /// alone:
    ///
    /// * a complex pair is the weave; where there are two, the weave is the
    ///   pair with the larger real part (the one whose crossing of the
    ///   imaginary axis makes the weave speed) and the other is
    ///   [`Mode::Oscillatory`];
    /// * of two real roots beside a pair, the one larger in magnitude is
    ///   castering and the other capsize (the castering root is the fast
    ///   one: large and negative at speed, and below v_d the larger of
    ///   the unstable pair, as in Figure 3);
    /// * of four real roots, two are castering and two capsize: where two
    ///   are negative and two positive (below v_d), the larger in magnitude
    ///   of each sign casters; otherwise the two largest in magnitude do.
    ///
    /// The branches (which continuous root locus each eigenvalue lies on,
    /// by least total distance from the speed before) are for drawing
    /// only, and do depend on the speeds given.
    pub fn sweep(&self, speeds: &[f64]) -> Vec<SweepPoint> {
        let mut out: Vec<SweepPoint> = Vec::with_capacity(speeds.len());
        // The characteristic coefficients once, for every speed.
        let a = closed_forms::characteristic(&self.evaluated());
        for &speed in speeds {
            let eigenvalues = eigenvalues_of(&a, speed);
            let mut branches = [0, 1, 2, 3];
            if let Some(prev) = out.last() {
                let matched = match_roots(&prev.eigenvalues, &eigenvalues);
                for (new, &old) in matched.iter().enumerate() {
                    branches[new] = prev.branches[old];
                }
            }
            out.push(SweepPoint {
                speed,
                eigenvalues,
                modes: label(&eigenvalues),
                branches,
            });
        }
        out
    }
}

/// The maximal intervals between consecutive `cuts` (the first and last
/// are the ends of the range) on which `stable` holds at the midpoint;
/// neighbours that are both stable are joined.
pub(crate) fn stable_intervals(
    mut cuts: Vec<f64>,
    stable: impl Fn(f64) -> bool,
) -> Vec<SpeedRange> {
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut out: Vec<SpeedRange> = Vec::new();
    for w in cuts.windows(2) {
        // An unbounded last interval is tested beyond its lower end.
        let inside = if w[1].is_finite() {
            0.5 * (w[0] + w[1])
        } else {
            2.0 * w[0] + 1.0
        };
        if !stable(inside) {
            continue;
        }
        match out.last_mut() {
            Some(last) if last.high == w[0] => last.high = w[1],
            _ => out.push(SpeedRange {
                low: w[0],
                high: w[1],
            }),
        }
    }
    out
}

/// The modes of four eigenvalues (sorted as [`quartic_roots`] sorts
/// them), by the rule [`Bicycle::sweep`] states.
fn label(roots: &[Complex64; 4]) -> [Mode; 4] {
    let mut modes = [Mode::Capsize; 4];
    // Conjugate pairs, the one with the larger real part first.
    let mut pairs: Vec<usize> = (0..4).filter(|&i| roots[i].im > 0.0).collect();
    pairs.sort_by(|&i, &j| {
        (roots[j].re.total_cmp(&roots[i].re)).then(roots[i].im.total_cmp(&roots[j].im))
    });
    for (n, &i) in pairs.iter().enumerate() {
        let m = if n == 0 {
            Mode::Weave
        } else {
            Mode::Oscillatory
        };
        modes[i] = m;
        if let Some(j) = (0..4).find(|&j| roots[j].im < 0.0 && roots[j] == roots[i].conj()) {
            modes[j] = m;
        }
    }
    // Real roots, ascending.
    let real: Vec<usize> = (0..4).filter(|&i| roots[i].im == 0.0).collect();
    match real[..] {
        [a, b] => {
            let larger = if roots[a].re.abs() >= roots[b].re.abs() {
                a
            } else {
                b
            };
            modes[larger] = Mode::Castering;
        }
        [_, _, _, _] => {
            let negative: Vec<usize> = real
                .iter()
                .copied()
                .filter(|&i| roots[i].re < 0.0)
                .collect();
            let positive: Vec<usize> = real
                .iter()
                .copied()
                .filter(|&i| roots[i].re >= 0.0)
                .collect();
            let larger = |group: &[usize]| -> Vec<usize> {
                let mut g = group.to_vec();
                g.sort_by(|&i, &j| roots[j].re.abs().total_cmp(&roots[i].re.abs()));
                g.truncate(if group.len() == 2 { 1 } else { 2 });
                g
            };
            let castering = if negative.len() == 2 {
                [larger(&negative), larger(&positive)].concat()
            } else {
                larger(&real)
            };
            for i in castering {
                modes[i] = Mode::Castering;
            }
        }
        _ => {}
    }
    modes
}

/// For each new root, the index of the old root it continues: the
/// assignment with the least total distance (4! = 24 candidates).
fn match_roots(old: &[Complex64; 4], new: &[Complex64; 4]) -> [usize; 4] {
    // Each distance once (16, not 96 across the candidates), as the root
    // of the squared modulus: `norm`'s hypot guards against overflow past
    // 1e154, which no eigenvalue nears, at several times the cost (a tenth
    // of the lab's analysis was in it).
    let distance: [[f64; 4]; 4] =
        std::array::from_fn(|i| std::array::from_fn(|j| (new[i] - old[j]).norm_sqr().sqrt()));
    let mut best = ([0, 1, 2, 3], f64::INFINITY);
    for p in all_permutations() {
        let cost: f64 = (0..4).map(|i| distance[i][p[i]]).sum();
        if cost < best.1 {
            best = (*p, cost);
        }
    }
    best.0
}

/// The 24 permutations of 0..4, in the order [`permutations`] visits them
/// (the first of equal assignments wins).
fn all_permutations() -> &'static [[usize; 4]; 24] {
    static ALL: std::sync::OnceLock<[[usize; 4]; 24]> = std::sync::OnceLock::new();
    ALL.get_or_init(|| {
        let mut all = [[0; 4]; 24];
        let mut n = 0;
        permutations(&mut [0, 1, 2, 3], 0, &mut |p| {
            all[n] = *p;
            n += 1;
        });
        all
    })
}

fn permutations(p: &mut [usize; 4], k: usize, visit: &mut impl FnMut(&[usize; 4])) {
    if k == 4 {
        visit(p);
        return;
    }
    for i in k..4 {
        p.swap(k, i);
        permutations(p, k + 1, visit);
        p.swap(k, i);
    }
}

/// The positive roots of the Hurwitz determinant a3·a2·a1 − a4·a1² − a3²·a0.
fn hurwitz_roots(p: &Parameters) -> Vec<f64> {
    hurwitz_roots_of(&closed_forms::characteristic(p))
}

/// [`hurwitz_roots`] from the characteristic coefficients.
fn hurwitz_roots_of(a: &[[f64; 5]; 5]) -> Vec<f64> {
    let [a0, a1, a2, a3, a4] = polynomials(a);
    let h = Poly::product(1.0, &[&a3, &a2, &a1])
        .add(&Poly::product(-1.0, &[&a4, &a1, &a1]))
        .add(&Poly::product(-1.0, &[&a3, &a3, &a0]))
        .even_part_in_square();
    h.real_roots_in(0.0, h.root_bound())
        .into_iter()
        .filter(|&v2| v2 > 0.0)
        .map(f64::sqrt)
        .collect()
}

/// The discriminant in s of the quartic with coefficients `a` (ascending),
/// as a polynomial in v.
fn discriminant(a: &[Poly; 5]) -> Poly {
    let [e, d, c, b, a] = [&a[0], &a[1], &a[2], &a[3], &a[4]];
    let terms: [(f64, [&Poly; 6]); 16] = [
        (256.0, [a, a, a, e, e, e]),
        (-192.0, [a, a, b, d, e, e]),
        (-128.0, [a, a, c, c, e, e]),
        (144.0, [a, a, c, d, d, e]),
        (-27.0, [a, a, d, d, d, d]),
        (144.0, [a, b, b, c, e, e]),
        (-6.0, [a, b, b, d, d, e]),
        (-80.0, [a, b, c, c, d, e]),
        (18.0, [a, b, c, d, d, d]),
        (16.0, [a, c, c, c, c, e]),
        (-4.0, [a, c, c, c, d, d]),
        (-27.0, [b, b, b, b, e, e]),
        (18.0, [b, b, b, c, d, e]),
        (-4.0, [b, b, b, d, d, d]),
        (-4.0, [b, b, c, c, c, e]),
        (1.0, [b, b, c, c, d, d]),
    ];
    terms.iter().fold(Poly(vec![0.0]), |acc, (k, f)| {
        acc.add(&Poly::product(*k, f))
    })
}

/// The first speed in (lo, hi] where `count` is no longer `n` (it is `n`
/// at `lo` and not at `hi`), by bisection to adjacent floats.
fn change_from(count: &impl Fn(f64) -> usize, mut lo: f64, mut hi: f64, n: usize) -> f64 {
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return hi;
        }
        if count(mid) != n {
            hi = mid;
        } else {
            lo = mid;
        }
    }
}

/// Refines a double root near speed `v` (a root of the discriminant):
/// Newton's method on P = ∂P/∂s = 0 in (s, v), from the closest pair of
/// roots at `v`. Newton converges quadratically until rounding stops it,
/// so an iterate is accepted when its step is below
/// [`DOUBLE_ROOT_RELATIVE`], or when the step has stopped shrinking (the
/// rounding floor) while below [`DOUBLE_ROOT_FLOOR_RELATIVE`]. Where
/// Newton cannot be used (a singular Jacobian, no convergence, a step to
/// v ≤ 0), the discriminant's root and the pair's mean are kept as they
/// are: a double root is never dropped for want of refinement.
fn double_root(a: &[Poly; 5], v: f64, roots: [Complex64; 4]) -> (f64, f64) {
    let mut pair = (0, 1);
    for i in 0..4 {
        for j in i + 1..4 {
            if (roots[i] - roots[j]).norm() < (roots[pair.0] - roots[pair.1]).norm() {
                pair = (i, j);
            }
        }
    }
    let start = (v, 0.5 * (roots[pair.0].re + roots[pair.1].re));
    let (mut v, mut s) = start;
    let da: Vec<Poly> = a.iter().map(Poly::derivative).collect();
    let mut last_step = f64::INFINITY;
    for _ in 0..DOUBLE_ROOT_MAX_ITERATIONS {
        let ak: Vec<f64> = a.iter().map(|p| p.eval(v)).collect();
        let dak: Vec<f64> = da.iter().map(|p| p.eval(v)).collect();
        let pw = |k: usize| s.powi(k as i32);
        let p: f64 = (0..5).map(|k| ak[k] * pw(k)).sum();
        let ps: f64 = (1..5).map(|k| k as f64 * ak[k] * pw(k - 1)).sum();
        let pss: f64 = (2..5)
            .map(|k| (k * (k - 1)) as f64 * ak[k] * pw(k - 2))
            .sum();
        let pv: f64 = (0..5).map(|k| dak[k] * pw(k)).sum();
        let psv: f64 = (1..5).map(|k| k as f64 * dak[k] * pw(k - 1)).sum();
        let det = ps * psv - pv * pss;
        let ds = (p * psv - pv * ps) / det;
        let dv = (ps * ps - p * pss) / det;
        if !(ds.is_finite() && dv.is_finite()) {
            break;
        }
        // The step relative to the size of the root, the larger of the two.
        let step = (ds.abs() / s.abs().max(1.0)).max(dv.abs() / v.abs().max(1.0));
        if step <= DOUBLE_ROOT_RELATIVE
            || (step >= 0.5 * last_step && step <= DOUBLE_ROOT_FLOOR_RELATIVE)
        {
            return if v - dv > 0.0 {
                (v - dv, s - ds)
            } else {
                start
            };
        }
        last_step = step;
        s -= ds;
        v -= dv;
    }
    start
}

#[cfg(test)]
mod tests {
    use super::{SpeedRange, stable_intervals};

    fn ranges(r: &[(f64, f64)]) -> Vec<SpeedRange> {
        r.iter()
            .map(|&(low, high)| SpeedRange { low, high })
            .collect()
    }

    #[test]
    fn several_stable_intervals() {
        // Stable on (1, 2) and (3, 5); the cut at 4 is not a crossing.
        let stable = |v: f64| (1.0..2.0).contains(&v) || (3.0..5.0).contains(&v);
        let cuts = vec![0.0, 2.0, 1.0, 3.0, 4.0, 5.0, 6.0];
        assert_eq!(
            stable_intervals(cuts, stable),
            ranges(&[(1.0, 2.0), (3.0, 5.0)])
        );
        assert!(stable_intervals(vec![0.0, 6.0], |_| false).is_empty());
        assert_eq!(
            stable_intervals(vec![0.0, 2.5, 6.0], |v| v > 2.5),
            ranges(&[(2.5, 6.0)])
        );
        assert_eq!(
            stable_intervals(vec![0.0, 2.5, f64::INFINITY], |v| v > 2.5),
            ranges(&[(2.5, f64::INFINITY)])
        );
    }
}
