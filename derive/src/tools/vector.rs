//! Three-vectors and 3 × 3 matrices of expressions, in the inertial frame
//! (x forward, y right, z down) unless a name says otherwise.

use symbolica::atom::Atom;

pub type Vector = [Atom; 3];
pub type Matrix = [[Atom; 3]; 3];

pub fn zero() -> Vector {
    [Atom::num(0), Atom::num(0), Atom::num(0)]
}

/// The unit vector along axis `i` (0 = x, 1 = y, 2 = z).
pub fn unit(i: usize) -> Vector {
    let mut e = zero();
    e[i] = Atom::num(1);
    e
}

pub fn identity() -> Matrix {
    [unit(0), unit(1), unit(2)]
}

pub fn add(a: &Vector, b: &Vector) -> Vector {
    [&a[0] + &b[0], &a[1] + &b[1], &a[2] + &b[2]]
}

pub fn sub(a: &Vector, b: &Vector) -> Vector {
    [&a[0] - &b[0], &a[1] - &b[1], &a[2] - &b[2]]
}

pub fn scale(k: &Atom, a: &Vector) -> Vector {
    [k * &a[0], k * &a[1], k * &a[2]]
}

pub fn dot(a: &Vector, b: &Vector) -> Atom {
    &a[0] * &b[0] + &a[1] * &b[1] + &a[2] * &b[2]
}

pub fn cross(a: &Vector, b: &Vector) -> Vector {
    [
        &a[1] * &b[2] - &a[2] * &b[1],
        &a[2] * &b[0] - &a[0] * &b[2],
        &a[0] * &b[1] - &a[1] * &b[0],
    ]
}

/// The cross-product matrix K of `k`: K x = k × x.
pub fn skew(k: &Vector) -> Matrix {
    let z = || Atom::num(0);
    [
        [z(), -&k[2], k[1].clone()],
        [k[2].clone(), z(), -&k[0]],
        [-&k[1], k[0].clone(), z()],
    ]
}

pub fn apply(m: &Matrix, a: &Vector) -> Vector {
    [dot(&m[0], a), dot(&m[1], a), dot(&m[2], a)]
}

/// Column `j` of `m`: the image of axis `j` under a rotation.
pub fn column(m: &Matrix, j: usize) -> Vector {
    [m[0][j].clone(), m[1][j].clone(), m[2][j].clone()]
}

pub fn transpose(m: &Matrix) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i].clone()))
}

pub fn mul(a: &Matrix, b: &Matrix) -> Matrix {
    let bt = transpose(b);
    std::array::from_fn(|i| std::array::from_fn(|j| dot(&a[i], &bt[j])))
}

pub fn mat_add(a: &Matrix, b: &Matrix) -> Matrix {
    std::array::from_fn(|i| add(&a[i], &b[i]))
}

pub fn mat_scale(k: &Atom, m: &Matrix) -> Matrix {
    std::array::from_fn(|i| scale(k, &m[i]))
}

/// Each component truncated at degree `order`.
/// `f` of each component.
pub fn try_map(a: &Vector, f: impl Fn(&Atom) -> Result<Atom, String>) -> Result<Vector, String> {
    Ok([f(&a[0])?, f(&a[1])?, f(&a[2])?])
}

/// `f` of each entry.
pub fn try_map_matrix(
    m: &Matrix,
    f: impl Fn(&Atom) -> Result<Atom, String>,
) -> Result<Matrix, String> {
    Ok([
        try_map(&m[0], &f)?,
        try_map(&m[1], &f)?,
        try_map(&m[2], &f)?,
    ])
}

/// Applies `f` to every component.
pub fn map(a: &Vector, f: impl Fn(&Atom) -> Result<Atom, String>) -> Result<Vector, String> {
    Ok([f(&a[0])?, f(&a[1])?, f(&a[2])?])
}
