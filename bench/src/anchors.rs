//! The anchors of the run-time benchmarks: what a user without the
//! closed forms would write (a general eigen-solver, bisection, finite
//! differences, ss→tf, a complex inverse per frequency, a lower-order
//! integrator), each checked against ours where the bench prints it.

use std::hint::black_box;

use nalgebra::{Matrix2, Matrix4, Matrix4x2};
use whipple::{Bicycle, Parameters};

/// The state space (A, B) of (5.3) at speed v, as the library gives it.
fn state_space(p: &Parameters, v: f64) -> (Matrix4<f64>, Matrix4x2<f64>) {
    Bicycle::from(*p)
        .state_space(v)
        .expect("M is positive definite")
}

/// The 4×4 state matrix of (5.3) at speed v.
pub fn state_matrix(p: &Parameters, v: f64) -> Matrix4<f64> {
    state_space(p, v).0
}

/// nalgebra's general eigen-solver (real Schur form) on the state matrix.
pub fn nalgebra_eigenvalues(p: &Parameters, v: f64) -> [nalgebra::Complex<f64>; 4] {
    let schur = nalgebra::linalg::Schur::try_new(state_matrix(p, v), 1e-15, 10_000)
        .expect("Schur converges");
    let z = schur.complex_eigenvalues();
    [z[0], z[1], z[2], z[3]]
}

/// What a user without closed forms would do: bisect on the eigenvalues.
pub fn bisection_speeds(p: &Parameters) -> (f64, f64) {
    let bisect = |mut lo: f64, mut hi: f64, f: &dyn Fn(f64) -> f64| {
        let below = f(lo) < 0.0;
        while hi - lo > 1e-12 {
            let mid = 0.5 * (lo + hi);
            if (f(mid) < 0.0) == below {
                lo = mid
            } else {
                hi = mid
            }
        }
        0.5 * (lo + hi)
    };
    // Weave: the real part of the complex pair; capsize: the real root nearest zero.
    let weave = |v: f64| {
        nalgebra_eigenvalues(p, v)
            .iter()
            .filter(|z| z.im.abs() > 1e-9)
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let capsize = |v: f64| {
        nalgebra_eigenvalues(p, v)
            .iter()
            .filter(|z| z.im.abs() <= 1e-9)
            .map(|z| z.re)
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(f64::NAN)
    };
    (bisect(1.0, 10.0, &weave), bisect(4.5, 10.0, &capsize))
}

/// ss→tf as a user without closed forms would: Faddeev–LeVerrier on the
/// state matrix for det(sI − A) and adj(sI − A), times B (here the steer
/// column), the lean row.
pub fn faddeev_leverrier(p: &Parameters, v: f64) -> ([f64; 5], [f64; 4]) {
    let (a, input) = state_space(p, v);
    let b = input.column(1);
    let mut c = [0.0; 5];
    c[4] = 1.0;
    let mut n = Matrix4::<f64>::identity();
    let mut numerator = [0.0; 4];
    numerator[3] = (n * b)[0];
    for k in 1..=4 {
        let an = a * n;
        let ck = -an.trace() / k as f64;
        c[4 - k] = ck;
        n = an + Matrix4::identity() * ck;
        if k < 4 {
            numerator[3 - k] = (n * b)[0];
        }
    }
    (c, numerator)
}

/// The frequency response by a complex 2 × 2 inverse of P(iω) at each ω.
pub fn direct_response(p: &Parameters, v: f64, omegas: &[f64]) -> Vec<(f64, f64)> {
    use nalgebra::Complex;
    let k = p.canonical();
    let c = |m: Matrix2<f64>, f: f64| m.map(|x| Complex::new(x * f, 0.0));
    omegas
        .iter()
        .map(|&w| {
            let s = Complex::new(0.0, w);
            let pm = c(k.m, 1.0) * (s * s) + c(k.c1, v) * s + c(k.k0, p.g) + c(k.k2, v * v);
            let g = pm.try_inverse().expect("regular")[(0, 1)];
            (20.0 * g.norm().log10(), g.arg().to_degrees())
        })
        .collect()
}

/// Figure 4's run by ode_solvers' Dopri5 at the tolerances of `options`,
/// sampled like [`whipple::Bicycle::simulate`]: the right-hand sides it needed.
pub fn dopri5_figure_4(
    p: &Parameters,
    start: &[f64; 11],
    options: &whipple::nonlinear::Options,
) -> u32 {
    use ode_solvers::{Dopri5, SVector, System};
    struct Rhs<'a>(&'a Parameters);
    impl System<f64, SVector<f64, 11>> for Rhs<'_> {
        fn system(&self, _t: f64, y: &SVector<f64, 11>, dy: &mut SVector<f64, 11>) {
            let s: [f64; 11] = (*y).into();
            dy.copy_from_slice(&whipple::generated::nonlinear::state_rate(
                self.0, &s, &[0.0; 3],
            ));
        }
    }
    let mut solver = Dopri5::new(
        Rhs(p),
        0.0,
        5.0 + options.step,
        options.step,
        SVector::from(*start),
        options.relative_tolerance,
        options.absolute_tolerance,
    );
    let stats = solver.integrate().expect("Dopri5 runs");
    black_box(solver.y_out().len());
    stats.num_eval
}
