//! State space, transfer functions, frequency responses and steer
//! controllability against independent computations: the matrices
//! themselves, C (sI − A)⁻¹ B at complex s, an ss→tf conversion
//! (Faddeev–LeVerrier), P(iω)⁻¹ evaluated directly, and a dense scan of the
//! controllability matrix's smallest singular value.

use nalgebra::{Complex, Matrix2, Matrix4, Matrix4x2, SMatrix};
use whipple::{Bicycle, Input, Output, Parameters, SteerControllability};
use whipple_tests::{RandomBicycles, Space};

type C64 = Complex<f64>;

const INPUTS: [Input; 2] = [Input::Lean, Input::Steer];
const OUTPUTS: [Output; 2] = [Output::Lean, Output::Steer];

fn bicycles(n: usize) -> Vec<Bicycle> {
    std::iter::once(Parameters::benchmark())
        .chain(RandomBicycles::new(Space::Typical, 41).take(n / 2))
        .chain(RandomBicycles::new(Space::Extreme, 42).take(n / 2))
        .map(Bicycle::from)
        .collect()
}

#[test]
fn state_space_is_the_matrices() {
    for b in bicycles(200) {
        let k = b.canonical();
        for v in [0.0, 1.3, 5.0, 12.0] {
            let (a, bm) = b.state_space(v).unwrap();
            let top_left = a.fixed_view::<2, 2>(0, 0).into_owned();
            let top_right = a.fixed_view::<2, 2>(0, 2).into_owned();
            assert_eq!(top_left, Matrix2::zeros());
            assert_eq!(top_right, Matrix2::identity());
            // M · (lower blocks) gives back −(g K0 + v² K2), −v C1 and I.
            let stiffness = k.m * a.fixed_view::<2, 2>(2, 0);
            let damping = k.m * a.fixed_view::<2, 2>(2, 2);
            let input = k.m * bm.fixed_view::<2, 2>(2, 0);
            let scale = k.m.norm() * (1.0 + a.norm());
            let close = |x: Matrix2<f64>, y: Matrix2<f64>| (x - y).norm() <= 1e-12 * scale;
            assert!(close(stiffness, -(k.k0 * b.parameters.g + k.k2 * (v * v))));
            assert!(close(damping, -(k.c1 * v)));
            assert!(close(input, Matrix2::identity()));
            assert_eq!(bm.fixed_view::<2, 2>(0, 0).into_owned(), Matrix2::zeros());
        }
    }
}

/// C (sI − A)⁻¹ B at a complex s: the position rows.
fn state_space_response(a: &Matrix4<f64>, b: &Matrix4x2<f64>, s: C64) -> SMatrix<C64, 2, 2> {
    let a = a.map(|x| C64::new(x, 0.0));
    let b = b.map(|x| C64::new(x, 0.0));
    let resolvent = (Matrix4::<C64>::identity() * s - a).try_inverse().unwrap();
    (resolvent * b).fixed_view::<2, 2>(0, 0).into_owned()
}

#[test]
fn transfer_functions_match_the_state_space_at_complex_s() {
    let mut worst = 0.0f64;
    for b in bicycles(400) {
        for v in [0.5, 3.0, 7.0] {
            let (a, bm) = b.state_space(v).unwrap();
            for s in [
                C64::new(0.3, 2.0),
                C64::new(-1.0, 0.5),
                C64::new(0.0, 7.0),
                C64::new(4.0, -3.0),
            ] {
                let g = state_space_response(&a, &bm, s);
                for (i, &input) in INPUTS.iter().enumerate() {
                    for (o, &output) in OUTPUTS.iter().enumerate() {
                        let ours = b.transfer_function(input, output, v).eval(s);
                        let e = (ours - g[(o, i)]).norm() / g[(o, i)].norm();
                        worst = worst.max(e);
                        assert!(
                            e < 1e-10,
                            "{input:?}->{output:?} at v = {v}, s = {s}: {ours} vs {}",
                            g[(o, i)]
                        );
                    }
                }
            }
        }
    }
    println!("transfer functions vs C (sI − A)⁻¹ B: worst relative {worst:.2e}");
}

/// ss→tf by Faddeev–LeVerrier: det(sI − A) = Σ cₖ sᵏ and
/// adj(sI − A) = Σ Nₖ s^(3−k), so numerators of C adj(sI − A) B.
fn faddeev_leverrier(a: &Matrix4<f64>, b: &Matrix4x2<f64>) -> ([f64; 5], [[Vec<f64>; 2]; 2]) {
    let mut c = [0.0; 5];
    c[4] = 1.0;
    let mut n = Matrix4::<f64>::identity();
    let mut ns = vec![n];
    for k in 1..=4 {
        let an = a * n;
        let ck = -an.trace() / k as f64;
        c[4 - k] = ck;
        n = an + Matrix4::identity() * ck;
        if k < 4 {
            ns.push(n);
        }
    }
    // Numerator of output o for input i, ascending in s: Σₖ (Nₖ B)[o][i] s^(3−k).
    let numerator = |o: usize, i: usize| -> Vec<f64> {
        (0..4).map(|power| (ns[3 - power] * b)[(o, i)]).collect()
    };
    (
        c,
        [
            [numerator(0, 0), numerator(0, 1)],
            [numerator(1, 0), numerator(1, 1)],
        ],
    )
}

#[test]
fn transfer_functions_match_an_ss_to_tf_conversion() {
    let mut worst = 0.0f64;
    for b in bicycles(400) {
        let det_m = b.canonical().m.determinant();
        for v in [0.5, 3.0, 7.0] {
            let (a, bm) = b.state_space(v).unwrap();
            let (den, nums) = faddeev_leverrier(&a, &bm);
            let ours_den = b.characteristic_at(v);
            let scale = den.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for k in 0..5 {
                let e = (ours_den[k] / det_m - den[k]).abs() / scale;
                worst = worst.max(e);
                assert!(e < 1e-10, "a_{k}: {} vs {}", ours_den[k] / det_m, den[k]);
            }
            for (i, &input) in INPUTS.iter().enumerate() {
                for (o, &output) in OUTPUTS.iter().enumerate() {
                    let ours = b.transfer_function(input, output, v).numerator;
                    let theirs = &nums[o][i];
                    let scale = theirs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    for (k, &their) in theirs.iter().enumerate() {
                        let mine = ours.get(k).copied().unwrap_or(0.0) / det_m;
                        let e = (mine - their).abs() / scale;
                        worst = worst.max(e);
                        assert!(e < 1e-10, "{input:?}->{output:?} s^{k}: {mine} vs {their}");
                    }
                }
            }
        }
    }
    println!("transfer functions vs Faddeev–LeVerrier: worst {worst:.2e}");
}

#[test]
fn bode_matches_direct_complex_evaluation() {
    let omegas: Vec<f64> = (0..300)
        .map(|k| 0.01 * 10f64.powf(k as f64 / 60.0))
        .collect();
    for b in bicycles(100) {
        let k = b.canonical();
        for v in [1.0, 4.6, 9.0] {
            for (i, &input) in INPUTS.iter().enumerate() {
                for (o, &output) in OUTPUTS.iter().enumerate() {
                    let r = b.frequency_response(input, output, v, &omegas);
                    let mut unwrapped: Option<f64> = None;
                    for (n, &w) in omegas.iter().enumerate() {
                        let s = C64::new(0.0, w);
                        let p = k.m.map(|x| C64::new(x, 0.0)) * (s * s)
                            + k.c1.map(|x| C64::new(x * v, 0.0)) * s
                            + k.k0.map(|x| C64::new(x * b.parameters.g, 0.0))
                            + k.k2.map(|x| C64::new(x * v * v, 0.0));
                        let g = p.try_inverse().unwrap()[(o, i)];
                        let db = 20.0 * g.norm().log10();
                        let mut phase = g.arg().to_degrees();
                        if let Some(last) = unwrapped {
                            phase += 360.0 * ((last - phase) / 360.0).round();
                        }
                        unwrapped = Some(phase);
                        assert!(
                            (r.magnitude_db[n] - db).abs() <= 1e-10 * db.abs().max(1.0),
                            "{} vs {db}",
                            r.magnitude_db[n]
                        );
                        assert!(
                            (r.phase_deg[n] - phase).abs() <= 1e-8,
                            "{} vs {phase}",
                            r.phase_deg[n]
                        );
                        if n > 0 {
                            assert!((r.phase_deg[n] - r.phase_deg[n - 1]).abs() < 180.0);
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn zeros_are_roots_of_the_numerators() {
    for b in bicycles(200) {
        for v in [0.2, 3.0, 8.0] {
            for input in INPUTS {
                for output in OUTPUTS {
                    let tf = b.transfer_function(input, output, v);
                    let scale: f64 = tf.numerator.iter().map(|c| c.abs()).sum();
                    for z in b.zeros(input, output, v) {
                        let value = tf
                            .numerator
                            .iter()
                            .rev()
                            .fold(C64::new(0.0, 0.0), |acc, &c| acc * z + c);
                        let size = scale * z.norm().max(1.0).powi(2);
                        assert!(
                            value.norm() <= 1e-12 * size,
                            "{input:?}->{output:?}: N({z}) = {value}"
                        );
                    }
                }
            }
        }
    }
}

/// The uncontrollable speeds against a dense scan of the conditioning of
/// the controllability matrix from T_δ: each speed found makes it lose
/// rank, and every dip of the scan towards zero is a speed found.
#[test]
fn uncontrollable_speeds_against_a_dense_scan() {
    let mut found = 0;
    for b in bicycles(1000) {
        let SteerControllability::LostAt(speeds) = b.steer_controllability() else {
            panic!("controllable somewhere")
        };
        let conditioning = |v: f64| b.steer_controllability_conditioning(v).unwrap();
        let top = 12.0;
        for &v in speeds.iter().filter(|&&v| v <= top) {
            let c = conditioning(v);
            assert!(c < 1e-7, "at v = {v} the conditioning is {c}");
            found += 1;
        }
        let grid: Vec<f64> = (1..=600).map(|k| top * k as f64 / 600.0).collect();
        let values: Vec<f64> = grid.iter().map(|&v| conditioning(v)).collect();
        for k in 1..grid.len() - 1 {
            if !(values[k] <= values[k - 1] && values[k] <= values[k + 1]) {
                continue;
            }
            // Refine the local minimum by golden-section search.
            let (mut lo, mut hi) = (grid[k - 1], grid[k + 1]);
            for _ in 0..60 {
                let a = hi - 0.618 * (hi - lo);
                let c = lo + 0.618 * (hi - lo);
                if conditioning(a) < conditioning(c) {
                    hi = c;
                } else {
                    lo = a;
                }
            }
            let v = 0.5 * (lo + hi);
            if conditioning(v) < 1e-7 {
                assert!(
                    speeds.iter().any(|&s| (s - v).abs() <= 1e-6 * v.max(1.0)),
                    "a loss of controllability at v = {v} is missing from {speeds:?}"
                );
            }
        }
    }
    println!("uncontrollable speeds confirmed: {found}");
    assert!(found > 100, "{found}");
}
