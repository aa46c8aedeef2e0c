//! Linear models of any number of degrees of freedom, in the canonical
//! form of the benchmark extended by speed-independent damping and
//! stiffness:
//!
//! M q̈ + (v C1 + C0) q̇ + (g K0 + v² K2 + Ks) q = f.
//!
//! The Whipple bicycle is the case n = 2, C0 = Ks = 0; state feedback on
//! it adds the rate gains to C0 and the angle gains to Ks
//! ([`crate::feedback`]); a rider's lean joint adds its damper and spring.
//! The characteristic polynomial det(M s² + (v C1 + C0) s + g K0 + v² K2 +
//! Ks) is formed exactly as a polynomial in s and v (Leibniz's formula on
//! the polynomial entries); the eigenvalues at a speed are the roots of the
//! characteristic polynomial at that speed ([`crate::roots`]: its balanced
//! companion matrix by the double-shift QR iteration, for n ≤ 4), or those
//! of the state matrix by nalgebra's Schur decomposition (for larger n, or
//! should the iteration not converge); a stable speed range
//! ends where a real root crosses zero (a root of a_0(v)) or a complex
//! pair crosses the imaginary axis (a root of the Hurwitz determinant
//! Δ_{2n−1}(v)), and the roots of every Hurwitz minor and coefficient are
//! candidate ends, each interval decided by the eigenvalues inside it.

use nalgebra::DMatrix;

use crate::control::SingularMass;
use crate::poly::Poly;
use crate::stability::{Complex64, SpeedRange, stable_intervals};

/// A linear model: the matrices of the canonical form, each n × n, rows the
/// equations and columns the coordinates, and gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearModel {
    pub m: DMatrix<f64>,
    /// Multiplied by v.
    pub c1: DMatrix<f64>,
    /// Damping independent of speed (joint dampers, rate gains).
    pub c0: DMatrix<f64>,
    /// Multiplied by g.
    pub k0: DMatrix<f64>,
    /// Multiplied by v².
    pub k2: DMatrix<f64>,
    /// Stiffness independent of speed and gravity (joint springs, angle
    /// gains).
    pub ks: DMatrix<f64>,
    pub g: f64,
}

/// A polynomial in s and v: `c[k][j]` multiplies s^k v^j.
type Poly2 = Vec<Vec<f64>>;

fn poly2_mul(a: &Poly2, b: &Poly2) -> Poly2 {
    if a.is_empty() || b.is_empty() {
        return Vec::new();
    }
    let width = |p: &Poly2| p.iter().map(Vec::len).max().unwrap_or(0);
    let (wa, wb) = (width(a), width(b));
    let mut out = vec![vec![0.0; (wa + wb).saturating_sub(1).max(1)]; a.len() + b.len() - 1];
    for (ka, ra) in a.iter().enumerate() {
        for (ja, &x) in ra.iter().enumerate() {
            if x == 0.0 {
                continue;
            }
            for (kb, rb) in b.iter().enumerate() {
                for (jb, &y) in rb.iter().enumerate() {
                    out[ka + kb][ja + jb] += x * y;
                }
            }
        }
    }
    out
}

fn poly2_add(a: &mut Poly2, b: &Poly2, sign: f64) {
    if a.len() < b.len() {
        a.resize(b.len(), Vec::new());
    }
    for (ra, rb) in a.iter_mut().zip(b) {
        if ra.len() < rb.len() {
            ra.resize(rb.len(), 0.0);
        }
        for (x, y) in ra.iter_mut().zip(rb) {
            *x += sign * y;
        }
    }
}

/// The determinant of a square matrix of polynomials, by expansion along
/// the first row (zeros skipped): for the n ≤ 4 of bicycle models.
fn determinant<P: Clone>(
    m: &[Vec<P>],
    mul: &impl Fn(&P, &P) -> P,
    add: &impl Fn(&mut P, &P, f64),
    is_zero: &impl Fn(&P) -> bool,
    one: &P,
) -> P {
    if m.is_empty() {
        return one.clone();
    }
    let mut total = one.clone();
    add(&mut total, one, -1.0);
    for (j, entry) in m[0].iter().enumerate() {
        if is_zero(entry) {
            continue;
        }
        let minor: Vec<Vec<P>> = m[1..]
            .iter()
            .map(|row| {
                row.iter()
                    .enumerate()
                    .filter(|(c, _)| *c != j)
                    .map(|(_, x)| x.clone())
                    .collect()
            })
            .collect();
        let term = mul(entry, &determinant(&minor, mul, add, is_zero, one));
        add(&mut total, &term, if j % 2 == 0 { 1.0 } else { -1.0 });
    }
    total
}

/// The product of two quadratics.
fn mul2(a: &[f64; 3], b: &[f64; 3]) -> [f64; 5] {
    [
        a[0] * b[0],
        a[0] * b[1] + a[1] * b[0],
        a[0] * b[2] + a[1] * b[1] + a[2] * b[0],
        a[1] * b[2] + a[2] * b[1],
        a[2] * b[2],
    ]
}

fn sub(a: [f64; 5], b: [f64; 5]) -> [f64; 5] {
    std::array::from_fn(|k| a[k] - b[k])
}

/// A quadratic times a quartic.
fn mul4(a: &[f64; 3], b: &[f64; 5]) -> [f64; 7] {
    let mut out = [0.0; 7];
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// The determinant of the rows `row..n` and the columns in `columns` (a bit
/// mask) of `p`, whose entries are quadratics (ascending), as a polynomial
/// of degree ≤ 8, by expansion along the first row.
fn laplace(p: &[[[f64; 3]; 4]; 4], n: usize, row: usize, columns: u32) -> [f64; 9] {
    let mut out = [0.0; 9];
    if row == n {
        out[0] = 1.0;
        return out;
    }
    let mut sign = 1.0;
    for j in 0..n {
        if columns & (1 << j) == 0 {
            continue;
        }
        let e = &p[row][j];
        if e.iter().any(|&x| x != 0.0) {
            let minor = laplace(p, n, row + 1, columns & !(1 << j));
            let degree = 2 * (n - row - 1);
            for (a, &x) in e.iter().enumerate() {
                if x != 0.0 {
                    for (b, &y) in minor.iter().enumerate().take(degree + 1) {
                        out[a + b] += sign * x * y;
                    }
                }
            }
        }
        sign = -sign;
    }
    out
}

impl LinearModel {
    /// The number of coordinates n.
    pub fn order(&self) -> usize {
        self.m.nrows()
    }

    /// `a[k][j]`, the coefficient of s^k v^j of the characteristic
    /// polynomial, k = 0..=2n, j = 0..=2n.
    pub fn characteristic(&self) -> Vec<Vec<f64>> {
        let n = self.order();
        let entry = |i: usize, j: usize| -> Poly2 {
            vec![
                vec![
                    self.g * self.k0[(i, j)] + self.ks[(i, j)],
                    0.0,
                    self.k2[(i, j)],
                ],
                vec![self.c0[(i, j)], self.c1[(i, j)]],
                vec![self.m[(i, j)]],
            ]
        };
        let p: Vec<Vec<Poly2>> = (0..n)
            .map(|i| (0..n).map(|j| entry(i, j)).collect())
            .collect();
        let is_zero = |p: &Poly2| p.iter().flatten().all(|&x| x == 0.0);
        let det = determinant(&p, &poly2_mul, &poly2_add, &is_zero, &vec![vec![1.0]]);
        let size = 2 * n + 1;
        let mut out = vec![vec![0.0; size]; size];
        for (k, row) in det.iter().enumerate().take(size) {
            for (j, &x) in row.iter().enumerate().take(size) {
                out[k][j] = x;
            }
        }
        out
    }

    /// The state space ẋ = A x + B f with x = (q, q̇): A = [0 I; −M⁻¹K
    /// −M⁻¹C], B = [0; M⁻¹]. None where M is singular.
    pub fn state_space(&self, v: f64) -> Result<(DMatrix<f64>, DMatrix<f64>), SingularMass> {
        let n = self.order();
        let m_inv = self.m.clone().try_inverse().ok_or(SingularMass)?;
        let k = &self.k0 * self.g + &self.k2 * (v * v) + &self.ks;
        let c = &self.c1 * v + &self.c0;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((0, n), (n, n)).fill_with_identity();
        a.view_mut((n, 0), (n, n)).copy_from(&(-&m_inv * k));
        a.view_mut((n, n), (n, n)).copy_from(&(-&m_inv * c));
        let mut b = DMatrix::zeros(2 * n, n);
        b.view_mut((n, 0), (n, n)).copy_from(&m_inv);
        Ok((a, b))
    }

    /// The characteristic polynomial at speed `v`, ascending in s: its
    /// 2n + 1 coefficients into `out`, for n ≤ 4 (Laplace's expansion on the
    /// quadratic entries, on the stack); None for a larger n.
    pub fn characteristic_at(&self, v: f64, out: &mut [f64; 9]) -> Option<usize> {
        let n = self.order();
        if n > 4 {
            return None;
        }
        let mut p = [[[0.0; 3]; 4]; 4];
        for (i, row) in p.iter_mut().enumerate().take(n) {
            for (j, e) in row.iter_mut().enumerate().take(n) {
                *e = [
                    self.g * self.k0[(i, j)] + v * v * self.k2[(i, j)] + self.ks[(i, j)],
                    v * self.c1[(i, j)] + self.c0[(i, j)],
                    self.m[(i, j)],
                ];
            }
        }
        *out = match n {
            2 => {
                let d = sub(mul2(&p[0][0], &p[1][1]), mul2(&p[0][1], &p[1][0]));
                let mut o = [0.0; 9];
                o[..5].copy_from_slice(&d);
                o
            }
            3 => {
                // Along the first row, the 2 × 2 minors of the last two rows.
                let minor =
                    |a: usize, b: usize| sub(mul2(&p[1][a], &p[2][b]), mul2(&p[1][b], &p[2][a]));
                let terms = [
                    mul4(&p[0][0], &minor(1, 2)),
                    mul4(&p[0][1], &minor(0, 2)),
                    mul4(&p[0][2], &minor(0, 1)),
                ];
                let mut o = [0.0; 9];
                for k in 0..7 {
                    o[k] = terms[0][k] - terms[1][k] + terms[2][k];
                }
                o
            }
            _ => laplace(&p, n, 0, (1 << n) - 1),
        };
        Some(2 * n + 1)
    }

    /// The 2n eigenvalues at speed `v`, sorted by real part, then
    /// imaginary part: the roots of the characteristic polynomial at `v`
    /// (for n ≤ 4), else those of the state matrix. An error where M is
    /// singular.
    pub fn eigenvalues(&self, v: f64) -> Result<Vec<Complex64>, SingularMass> {
        let mut a = [0.0; 9];
        let mut z = match self.characteristic_at(v, &mut a) {
            Some(len) => {
                let lead = a[len - 1];
                if lead == 0.0 || !lead.is_finite() {
                    return Err(SingularMass);
                }
                let mut roots = [Complex64::new(0.0, 0.0); crate::roots::MAX_DEGREE];
                match crate::roots::roots(&a[..len], &mut roots) {
                    Ok(d) => roots[..d].to_vec(),
                    // The QR iteration did not converge: the general
                    // eigen-solver answers instead.
                    Err(_) => self.state_eigenvalues(v)?,
                }
            }
            None => self.state_eigenvalues(v)?,
        };
        z.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        Ok(z)
    }

    /// Each eigenvalue at `v` (in the order of [`LinearModel::eigenvalues`])
    /// with its mode shape: the null vector q of P(s), which is
    /// M s² + (v C1 + C0) s + g K0 + v² K2 + Ks (its right singular vector
    /// of the smallest singular value), scaled so that its largest
    /// component is 1.
    pub fn mode_shapes(&self, v: f64) -> Result<Vec<(Complex64, Vec<Complex64>)>, SingularMass> {
        let n = self.order();
        let c = &self.c1 * v + &self.c0;
        let k = &self.k0 * self.g + &self.k2 * (v * v) + &self.ks;
        self.eigenvalues(v)?
            .into_iter()
            .map(|s| {
                let p = DMatrix::from_fn(n, n, |i, j| {
                    s * s * self.m[(i, j)] + s * c[(i, j)] + Complex64::new(k[(i, j)], 0.0)
                });
                let svd = p.svd(false, true);
                let v_t = svd.v_t.ok_or(SingularMass)?;
                let smallest = (0..svd.singular_values.len())
                    .min_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]))
                    .ok_or(SingularMass)?;
                let mut q: Vec<Complex64> = (0..n).map(|j| v_t[(smallest, j)].conj()).collect();
                let largest = q
                    .iter()
                    .copied()
                    .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                    .filter(|z| z.norm() > 0.0)
                    .ok_or(SingularMass)?;
                for z in &mut q {
                    *z /= largest;
                }
                Ok((s, q))
            })
            .collect()
    }

    /// The eigenvalues of the state matrix at `v` (nalgebra's Schur
    /// decomposition), unsorted. An error also where M⁻¹ overflows (a state
    /// matrix entry that is not finite) or the iteration does not converge
    /// in [`crate::tolerances::SCHUR_MAX_ITERATIONS`].
    pub fn state_eigenvalues(&self, v: f64) -> Result<Vec<Complex64>, SingularMass> {
        let (a, _) = self.state_space(v)?;
        if !a.iter().all(|x| x.is_finite()) {
            return Err(SingularMass);
        }
        let schur =
            nalgebra::Schur::try_new(a, f64::EPSILON, crate::tolerances::SCHUR_MAX_ITERATIONS)
                .ok_or(SingularMass)?;
        Ok(schur.complex_eigenvalues().iter().copied().collect())
    }

    /// The speed ranges in [0, `v_max`] where every eigenvalue has a
    /// negative real part.
    pub fn stable_speeds(&self, v_max: f64) -> Result<Vec<SpeedRange>, SingularMass> {
        self.state_space(0.0)?;
        let a: Vec<Poly> = self.characteristic().into_iter().map(Poly).collect();
        Ok(stable_ranges(&a, v_max, |v| {
            self.eigenvalues(v)
                .is_ok_and(|z| z.iter().all(|z| z.re < 0.0))
        }))
    }
}

/// A speed where eigenvalues cross the imaginary axis: a real root through
/// zero (a root of a_0(v), as the Whipple bicycle's capsize speed) or a
/// complex pair through ±iω (a root of the Hurwitz determinant
/// Δ_{2n−1}(v), as its weave speed).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Crossing {
    /// m/s.
    pub speed: f64,
    /// ω in rad/s of the pair crossing at ±iω; 0 for a real root.
    pub frequency: f64,
    /// Whether the crossing root(s) go into the left half-plane as the
    /// speed rises.
    pub stabilizing: bool,
}

impl std::fmt::Display for Crossing {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let prec = f.precision().unwrap_or(6);
        let what = if self.frequency > 0.0 {
            format!("a pair crosses at ±{:.3}i", self.frequency)
        } else {
            "a real root crosses 0".to_string()
        };
        let way = if self.stabilizing {
            "becoming stable"
        } else {
            "becoming unstable"
        };
        write!(f, "v = {:.prec$} m/s: {what}, {way}", self.speed)
    }
}

impl LinearModel {
    /// The speeds in (0, `v_max`) where eigenvalues cross the imaginary
    /// axis, in order: the candidates (the roots of a_0(v) and of
    /// Δ_{2n−1}(v)) each confirmed by the eigenvalues just below and above
    /// it (a root of Δ_{2n−1} where no pair is on the axis, or where the
    /// crossing root turns back, is no crossing).
    pub fn crossings(&self, v_max: f64) -> Result<Vec<Crossing>, SingularMass> {
        self.state_space(0.0)?;
        let a: Vec<Poly> = self.characteristic().into_iter().map(Poly).collect();
        let minors = hurwitz_minors(&a);
        let last = minors.last().cloned().unwrap_or(Poly(Vec::new()));
        let roots_of = |p: &Poly| -> Vec<f64> {
            p.real_roots_in(0.0, p.root_bound())
                .into_iter()
                .filter(|&v| v > 0.0 && v < v_max)
                .collect()
        };
        let mut out = Vec::new();
        for (v, oscillatory) in roots_of(&a[0])
            .into_iter()
            .map(|v| (v, false))
            .chain(roots_of(&last).into_iter().map(|v| (v, true)))
        {
            let h = 1e-6 * v.max(1.0);
            // The root (or the pair's upper member) nearest the axis, below
            // and above the candidate.
            let nearest = |u: f64| -> Result<Option<Complex64>, SingularMass> {
                Ok(self
                    .eigenvalues(u)?
                    .into_iter()
                    .filter(|z| if oscillatory { z.im > 0.0 } else { z.im == 0.0 })
                    .min_by(|x, y| x.re.abs().total_cmp(&y.re.abs())))
            };
            let (Some(below), Some(above), Some(at)) =
                (nearest(v - h)?, nearest(v + h)?, nearest(v)?)
            else {
                continue;
            };
            let on_axis = at.re.abs() <= 1e-6 * at.norm().max(1.0);
            if !on_axis || (below.re < 0.0) == (above.re < 0.0) {
                continue;
            }
            out.push(Crossing {
                speed: v,
                frequency: if oscillatory { at.im } else { 0.0 },
                stabilizing: above.re < 0.0,
            });
        }
        out.sort_by(|x, y| x.speed.total_cmp(&y.speed));
        Ok(out)
    }
}

/// The maximal speed ranges in [0, `v_max`] where `stable` holds, for a
/// characteristic polynomial with coefficients `a` (ascending in s, each a
/// polynomial in v): stability can change only at a root of a
/// coefficient or of a Hurwitz minor, so those cut [0, `v_max`] and
/// `stable` decides each piece.
pub(crate) fn stable_ranges(
    a: &[Poly],
    v_max: f64,
    stable: impl Fn(f64) -> bool,
) -> Vec<SpeedRange> {
    let mut cuts = vec![0.0, v_max];
    for p in a.iter().cloned().chain(hurwitz_minors(a)) {
        cuts.extend(
            p.real_roots_in(0.0, p.root_bound())
                .into_iter()
                .filter(|&v| v > 0.0 && v < v_max),
        );
    }
    stable_intervals(cuts, stable)
}

/// The leading principal minors Δ_1 … Δ_{N−1} of the Hurwitz matrix of the
/// polynomial Σ a_k s^k of degree N (coefficients polynomials in v), each
/// a polynomial in v.
fn hurwitz_minors(a: &[Poly]) -> Vec<Poly> {
    let degree = a.len() - 1;
    // Hurwitz matrix H[i][j] = a_{N − (2j − i + 1)}, rows i, columns j
    // (0-based: H[i][j] = a_{N−1−2j+i}), zero outside 0..=N.
    let coefficient = |index: isize| -> Poly {
        if index < 0 || index as usize > degree {
            Poly(Vec::new())
        } else {
            a[index as usize].clone()
        }
    };
    let n = degree as isize;
    let is_zero = |p: &Poly| p.0.iter().all(|&x| x == 0.0);
    let mul = |x: &Poly, y: &Poly| x.mul(y);
    let add = |x: &mut Poly, y: &Poly, sign: f64| {
        *x = x.add(&Poly(y.0.iter().map(|c| sign * c).collect()));
    };
    (1..degree)
        .map(|size| {
            let h: Vec<Vec<Poly>> = (0..size as isize)
                .map(|i| {
                    (0..size as isize)
                        .map(|j| coefficient(n - 1 - 2 * j + i))
                        .collect()
                })
                .collect();
            determinant(&h, &mul, &add, &is_zero, &Poly(vec![1.0]))
        })
        .collect()
}

impl crate::Bicycle {
    /// This bicycle as a [`LinearModel`]: n = 2, C0 = Ks = 0.
    pub fn linear_model(&self) -> LinearModel {
        let k = self.canonical();
        let d = |m: &nalgebra::Matrix2<f64>| DMatrix::from_fn(2, 2, |i, j| m[(i, j)]);
        LinearModel {
            m: d(&k.m),
            c1: d(&k.c1),
            c0: DMatrix::zeros(2, 2),
            k0: d(&k.k0),
            k2: d(&k.k2),
            ks: DMatrix::zeros(2, 2),
            g: self.parameters.g,
        }
    }
}

impl crate::ClosedLoop {
    /// The closed loop as a [`LinearModel`]: the rate gains K_d in C0, the
    /// angle gains K_p in Ks.
    pub fn linear_model(&self) -> LinearModel {
        let mut model = self.bicycle.linear_model();
        let k = &self.gains.k;
        model.c0 = DMatrix::from_fn(2, 2, |i, j| k[(i, 2 + j)]);
        model.ks = DMatrix::from_fn(2, 2, |i, j| k[(i, j)]);
        model
    }
}

impl From<&crate::RiderLean> for LinearModel {
    /// The leaning rider's closed forms (n = 3: lean, steer, rider lean).
    fn from(r: &crate::RiderLean) -> Self {
        let k = r.canonical();
        let d = |m: &nalgebra::Matrix3<f64>| DMatrix::from_fn(3, 3, |i, j| m[(i, j)]);
        LinearModel {
            m: d(&k.m),
            c1: d(&k.c1),
            c0: d(&k.c0),
            k0: d(&k.k0),
            k2: d(&k.k2),
            ks: d(&k.ks),
            g: r.bicycle.g,
        }
    }
}
