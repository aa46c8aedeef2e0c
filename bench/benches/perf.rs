//! Speed of the generated code, each figure beside its anchor measured in
//! the same run (this machine is shared: absolute times drift, ratios
//! hold). Run: `cargo bench -p whipple-bench --bench perf`.

use std::hint::black_box;
use std::time::Instant;

use nalgebra::{Matrix2, Matrix4};
use rayon::prelude::*;
use whipple::{Bicycle, Input, Output, Parameters, closed_forms};
use whipple_tests::{RandomBicycles, Space, appendix_a};

/// Median nanoseconds per call of `f` over the pool of inputs.
fn per_call<T>(inputs: &[T], mut f: impl FnMut(&T)) -> f64 {
    let mut samples = Vec::new();
    for _ in 0..3 {
        for x in inputs {
            f(black_box(x));
        }
    }
    for _ in 0..11 {
        let start = Instant::now();
        let mut n = 0usize;
        while start.elapsed().as_millis() < 40 {
            for x in inputs {
                f(black_box(x));
            }
            n += inputs.len();
        }
        samples.push(start.elapsed().as_nanos() as f64 / n as f64);
    }
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn row(what: &str, ours: f64, anchor_name: &str, anchor: f64, target: &str) {
    println!(
        "{what:34} {:>10}   {anchor_name:42} {:>10}   ratio {:6.3}x   target {target}",
        human(ours),
        human(anchor),
        ours / anchor
    );
}

fn human(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.1} ns")
    } else if ns < 1e6 {
        format!("{:.2} µs", ns / 1e3)
    } else if ns < 1e9 {
        format!("{:.2} ms", ns / 1e6)
    } else {
        format!("{:.2} s", ns / 1e9)
    }
}

/// The 4×4 state matrix of (5.3) at speed v.
fn state_matrix(p: &Parameters, v: f64) -> Matrix4<f64> {
    let k = p.canonical();
    let m_inv = k.m.try_inverse().expect("M is positive definite");
    let stiffness = -m_inv * (k.k0 * p.g + k.k2 * (v * v));
    let damping = -m_inv * (k.c1 * v);
    let mut a = Matrix4::zeros();
    a.fixed_view_mut::<2, 2>(0, 2)
        .copy_from(&Matrix2::identity());
    a.fixed_view_mut::<2, 2>(2, 0).copy_from(&stiffness);
    a.fixed_view_mut::<2, 2>(2, 2).copy_from(&damping);
    a
}

/// nalgebra's general eigen-solver (real Schur form) on the state matrix.
fn nalgebra_eigenvalues(p: &Parameters, v: f64) -> [nalgebra::Complex<f64>; 4] {
    let schur = nalgebra::linalg::Schur::try_new(state_matrix(p, v), 1e-15, 10_000)
        .expect("Schur converges");
    let z = schur.complex_eigenvalues();
    [z[0], z[1], z[2], z[3]]
}

/// What a user without closed forms would do: bisect on the eigenvalues.
fn bisection_speeds(p: &Parameters) -> (f64, f64) {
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
fn faddeev_leverrier(p: &Parameters, v: f64) -> ([f64; 5], [f64; 4]) {
    let a = state_matrix(p, v);
    let m_inv = p
        .canonical()
        .m
        .try_inverse()
        .expect("M is positive definite");
    let mut b = nalgebra::Vector4::zeros();
    b[2] = m_inv[(0, 1)];
    b[3] = m_inv[(1, 1)];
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
fn direct_response(p: &Parameters, v: f64, omegas: &[f64]) -> Vec<(f64, f64)> {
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

fn main() {
    let pool: Vec<Parameters> = RandomBicycles::new(Space::Typical, 1).take(1024).collect();
    println!(
        "whipple benchmarks: {} cores, pool of {} typical bicycles\n",
        rayon::current_num_threads(),
        pool.len()
    );

    let ours = per_call(&pool, |p| {
        black_box(closed_forms::canonical(p));
    });
    let anchor = per_call(&pool, |p| {
        black_box(appendix_a::canonical(p));
    });
    row(
        "canonical() for one bicycle",
        ours,
        "hand-written Appendix A (tests crate)",
        anchor,
        "≤ 1.0x",
    );

    let bicycles: Vec<Bicycle> = pool.iter().copied().map(Bicycle::from).collect();
    let ours = per_call(&bicycles, |b| {
        black_box(b.eigenvalues(5.0));
    });
    let anchor = per_call(&pool, |p| {
        black_box(nalgebra_eigenvalues(p, 5.0));
    });
    row(
        "eigenvalues at one speed",
        ours,
        "nalgebra Schur on the 4x4 state matrix",
        anchor,
        "≤ 0.3 µs",
    );

    let benchmark = [Bicycle::benchmark()];
    let ours = per_call(&benchmark, |b| {
        black_box((b.weave_speed(), b.capsize_speed()));
    });
    let anchor = per_call(&benchmark, |b| {
        black_box(bisection_speeds(&b.parameters));
    });
    row(
        "weave + capsize speeds (benchmark)",
        ours,
        "bisection on nalgebra eigenvalues, 1e-12",
        anchor,
        "≤ 20 µs",
    );
    let (v_w, v_c) = bisection_speeds(&benchmark[0].parameters);
    let b = &benchmark[0];
    println!(
        "  agreement: v_w {:.1e}, v_c {:.1e} m/s",
        (v_w - b.weave_speed().unwrap()).abs(),
        (v_c - b.capsize_speed().unwrap()).abs()
    );

    // Control: one transfer function, and a 1000-point frequency response.
    let ours = per_call(&bicycles, |b| {
        black_box(b.transfer_function(Input::Steer, Output::Lean, 5.0));
    });
    let anchor = per_call(&pool, |p| {
        black_box(faddeev_leverrier(p, 5.0));
    });
    row(
        "transfer function T_δ→φ (closed form)",
        ours,
        "ss→tf: Faddeev–LeVerrier on A(v), B",
        anchor,
        "≤ 1 µs",
    );
    let omegas: Vec<f64> = (0..1000)
        .map(|k| 0.1 * 1000f64.powf(k as f64 / 999.0))
        .collect();
    let few = &bicycles[..64];
    let ours = per_call(few, |b| {
        black_box(b.frequency_response(Input::Steer, Output::Lean, 5.0, &omegas));
    });
    let anchor = per_call(&pool[..64], |p| {
        black_box(direct_response(p, 5.0, &omegas));
    });
    row(
        "frequency response, 1000 ω",
        ours,
        "P(iω)⁻¹ by nalgebra at each ω",
        anchor,
        "≤ 50 µs",
    );

    println!("\nparameter study: stable speed range of N random bicycles, rayon across cores");
    // Warm the thread pool up first, so that N = 1e3 does not pay for it.
    let warm: Vec<Bicycle> = RandomBicycles::new(Space::Typical, 9)
        .take(1000)
        .map(Bicycle::from)
        .collect();
    black_box(
        warm.par_iter()
            .map(|p| p.stable_speeds(10.0).len())
            .sum::<usize>(),
    );
    let mut per_bicycle = Vec::new();
    for n in [1_000usize, 10_000, 100_000, 1_000_000] {
        let bicycles: Vec<Bicycle> = RandomBicycles::new(Space::Typical, n as u64)
            .take(n)
            .map(Bicycle::from)
            .collect();
        // Small studies run repeatedly (the median run counts), so every N
        // does about a million bicycles of work.
        let runs = (2_000_000 / n).clamp(3, 1001);
        let mut samples = Vec::with_capacity(runs);
        let mut stable = 0;
        for _ in 0..runs {
            let start = Instant::now();
            stable = bicycles
                .par_iter()
                .filter(|p| !p.stable_speeds(10.0).is_empty())
                .count();
            samples.push(start.elapsed().as_nanos() as f64);
        }
        samples.sort_by(f64::total_cmp);
        let ns = samples[runs / 2];
        per_bicycle.push(ns / n as f64);
        println!(
            "  N = {n:>9}   {:>10} per study (median of {runs:>4})   {:>10} per bicycle   {:5.1}% self-stable below 10 m/s",
            human(ns),
            human(ns / n as f64),
            100.0 * stable as f64 / n as f64
        );
    }
    let (lo, hi) = per_bicycle
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    println!(
        "  time per bicycle from N = 1e3 to 1e6 varies by {:.2}x",
        hi / lo
    );
}
