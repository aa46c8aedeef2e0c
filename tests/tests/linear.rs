//! Linear models of any order ([`whipple::LinearModel`]): the Whipple
//! bicycle and its closed loop as the case n = 2 against the dedicated
//! paths, and random models of three degrees of freedom against
//! determinants and eigenvalues computed by nalgebra directly.

use nalgebra::{Complex, DMatrix};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use whipple::{Bicycle, Gains, LinearModel};
use whipple_tests::{RandomBicycles, Space};

#[test]
fn the_whipple_bicycle_is_the_case_n_2() {
    let mut rng = SmallRng::seed_from_u64(21);
    for (n, p) in RandomBicycles::new(Space::Typical, 22)
        .take(100)
        .chain(RandomBicycles::new(Space::Extreme, 23).take(100))
        .enumerate()
    {
        let bicycle = Bicycle::from(p);
        let model = bicycle.linear_model();
        let a = model.characteristic();
        assert_eq!(a.len(), 5);
        let want = whipple::closed_forms::characteristic(&p);
        for k in 0..5 {
            let scale = want[k].iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for j in 0..5 {
                assert!(
                    (a[k][j] - want[k][j]).abs() <= 1e-12 * scale,
                    "bicycle {n}: a[{k}][{j}]"
                );
            }
            assert_eq!(a[k].len(), 5);
        }
        for v in [0.0, 1.5, 4.0, 9.0] {
            let (got, want) = (model.eigenvalues(v).unwrap(), bicycle.eigenvalues(v));
            let size = want.iter().fold(1.0f64, |m, z| m.max(z.norm()));
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g - w).norm() <= 1e-9 * size,
                    "bicycle {n} at {v}: {got:?} vs {want:?}"
                );
            }
        }
        let (got, want) = (
            model.stable_speeds(15.0).unwrap(),
            bicycle.stable_speeds(15.0),
        );
        assert_eq!(got.len(), want.len(), "bicycle {n}: {got:?} vs {want:?}");
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g.low - w.low).abs() <= 1e-9 * w.low.max(1.0),
                "{got:?} vs {want:?}"
            );
            assert!(
                (g.high - w.high).abs() <= 1e-9 * w.high.max(1.0),
                "{got:?} vs {want:?}"
            );
        }
        // The closed loop, the same way.
        let gains = Gains::new(std::array::from_fn(|_| rng.random_range(-30.0..30.0)));
        let closed = bicycle.closed_loop(gains);
        let (got, want) = (
            closed.linear_model().stable_speeds(15.0).unwrap(),
            closed.stable_speeds(15.0),
        );
        assert_eq!(
            got.len(),
            want.len(),
            "bicycle {n}, closed: {got:?} vs {want:?}"
        );
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g.low - w.low).abs() <= 1e-9 * w.low.max(1.0),
                "{got:?} vs {want:?}"
            );
        }
    }
}

fn random_matrix(rng: &mut SmallRng, n: usize, scale: f64) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |_, _| scale * rng.random_range(-1.0..1.0))
}

/// A random symmetric positive definite matrix.
fn positive(rng: &mut SmallRng, n: usize, scale: f64) -> DMatrix<f64> {
    let l = random_matrix(rng, n, 1.0);
    (&l * l.transpose() + DMatrix::identity(n, n) * 0.2) * scale
}

/// A random model of `n` degrees of freedom: M, C0 and Ks symmetric
/// positive definite (stable at rest, most of the time), the
/// speed-dependent terms anything, so that stability comes and goes.
fn random_model(rng: &mut SmallRng, n: usize) -> LinearModel {
    LinearModel {
        m: positive(rng, n, 1.0),
        c1: random_matrix(rng, n, 2.0),
        c0: positive(rng, n, 0.5),
        k0: random_matrix(rng, n, 0.3),
        k2: random_matrix(rng, n, 0.3),
        ks: positive(rng, n, 5.0),
        g: 9.81,
    }
}

#[test]
fn three_degrees_of_freedom_against_nalgebra() {
    let mut rng = SmallRng::seed_from_u64(24);
    let mut stable_somewhere = 0;
    let mut worst = 0.0f64;
    for n in 0..300 {
        let model = random_model(&mut rng, 3);
        let a = model.characteristic();
        assert_eq!(a.len(), 7);
        // The polynomial is det P(s, v) at any s and v.
        for _ in 0..4 {
            let (s, v) = (
                Complex::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0)),
                rng.random_range(0.0..10.0),
            );
            let p = DMatrix::from_fn(3, 3, |i, j| {
                Complex::from(model.m[(i, j)]) * s * s
                    + Complex::from(model.c1[(i, j)] * v + model.c0[(i, j)]) * s
                    + Complex::from(
                        model.g * model.k0[(i, j)] + v * v * model.k2[(i, j)] + model.ks[(i, j)],
                    )
            });
            let want = p.determinant();
            let got = a
                .iter()
                .enumerate()
                .fold(Complex::new(0.0, 0.0), |acc, (k, row)| {
                    let ak = row.iter().rev().fold(0.0, |x, &c| x * v + c);
                    acc + Complex::from(ak) * s.powu(k as u32)
                });
            let size = p.iter().map(|z| z.norm()).sum::<f64>().powi(3);
            assert!(
                (got - want).norm() <= 1e-11 * size,
                "model {n}: {got} vs {want}"
            );
        }
        // The roots of the characteristic polynomial are the state
        // matrix's eigenvalues (nalgebra's Schur decomposition), each
        // matched to the nearest.
        for v in [0.0, 2.0, 7.0] {
            let z = model.eigenvalues(v).unwrap();
            assert_eq!(z.len(), 6);
            let want = model.state_eigenvalues(v).unwrap();
            let size = want.iter().fold(1.0f64, |m, z| m.max(z.norm()));
            let mut unused = want.clone();
            for got in &z {
                let (k, d) = unused
                    .iter()
                    .enumerate()
                    .map(|(k, w)| (k, (got - w).norm()))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .unwrap();
                worst = worst.max(d / size);
                assert!(d <= 1e-9 * size, "model {n} at {v}: {z:?} vs {want:?}");
                unused.remove(k);
            }
        }
        // Stable ranges: stable inside, unstable just outside.
        let ranges = model.stable_speeds(20.0).unwrap();
        let stable = |v: f64| model.eigenvalues(v).unwrap().iter().all(|z| z.re < 0.0);
        for r in &ranges {
            stable_somewhere += 1;
            assert!(stable(0.5 * (r.low + r.high)), "model {n}: {ranges:?}");
            let eps = 1e-6 * r.high.max(1.0);
            if r.low > 0.0 {
                assert!(!stable(r.low - eps), "model {n}: stable below {}", r.low);
            }
            if r.high < 20.0 {
                assert!(!stable(r.high + eps), "model {n}: stable above {}", r.high);
            }
        }
        if ranges.is_empty() {
            for v in [0.0, 0.5, 3.0, 8.0, 15.0] {
                assert!(!stable(v), "model {n} stable at {v} but no range");
            }
        }
    }
    println!(
        "random three-degree-of-freedom models: {stable_somewhere} stable ranges; roots vs the state matrix's eigenvalues: worst {worst:.1e} of the largest"
    );
    assert!(stable_somewhere > 10, "{stable_somewhere}");
}

/// The number of eigenvalues with a positive real part changes at each
/// crossing as the crossing says: by 2 for a pair, 1 for a real root, down
/// where it is stabilizing.
fn check_counts(model: &LinearModel, crossings: &[whipple::Crossing], what: &str) {
    let unstable = |v: f64| {
        model
            .eigenvalues(v)
            .unwrap()
            .iter()
            .filter(|z| z.re > 0.0)
            .count()
    };
    for c in crossings {
        let h = 1e-5 * c.speed.max(1.0);
        let (before, after) = (unstable(c.speed - h), unstable(c.speed + h));
        let step = if c.frequency > 0.0 { 2 } else { 1 };
        let expected = if c.stabilizing {
            before.checked_sub(step)
        } else {
            Some(before + step)
        };
        assert_eq!(Some(after), expected, "{what}: {c}");
    }
}

/// The crossings of the imaginary axis are the Whipple bicycle's weave
/// speed (a pair) and capsize speed (a real root) on random bicycles, and
/// the leaning rider's stable range's ends; at each the count of unstable
/// roots changes as the crossing says.
#[test]
fn crossings_are_the_weave_and_capsize_speeds() {
    let mut checked = 0;
    for (n, p) in RandomBicycles::new(Space::Typical, 31)
        .take(200)
        .enumerate()
    {
        let bicycle = Bicycle::from(p);
        let (Some(v_w), Some(v_c)) = (bicycle.weave_speed(), bicycle.capsize_speed()) else {
            continue;
        };
        if v_w >= 20.0 || v_c >= 20.0 {
            continue;
        }
        let model = bicycle.linear_model();
        let crossings = model.crossings(20.0).unwrap();
        let found = |v: f64, pair: bool| {
            crossings
                .iter()
                .any(|c| (c.frequency > 0.0) == pair && (c.speed - v).abs() <= 1e-8 * v.max(1.0))
        };
        assert!(found(v_w, true), "bicycle {n}: v_w {v_w} in {crossings:?}");
        assert!(found(v_c, false), "bicycle {n}: v_c {v_c} in {crossings:?}");
        check_counts(&model, &crossings, &format!("bicycle {n}"));
        checked += 1;
    }
    assert!(checked > 100, "{checked}");
    let path = whipple_tests::data("mooreriderlean2012-browserjason.yml");
    let file = whipple::files::read_rider_lean(&path, whipple::Validation::Strict).unwrap();
    let model = LinearModel::from(&file.model);
    let crossings = model.crossings(10.0).unwrap();
    let ranges = model.stable_speeds(10.0).unwrap();
    check_counts(&model, &crossings, "the leaning rider");
    let ends: Vec<f64> = ranges.iter().flat_map(|r| [r.low, r.high]).collect();
    for end in ends {
        assert!(
            crossings.iter().any(|c| (c.speed - end).abs() < 1e-9),
            "{end} in {crossings:?}"
        );
    }
    println!("the leaning rider's crossings:");
    for c in &crossings {
        println!("  {c:.9}");
    }
}

/// Each mode shape is a null vector of P(s) at its eigenvalue, its largest
/// component 1: on random models of three degrees of freedom and the
/// leaning rider.
#[test]
fn mode_shapes_are_null_vectors() {
    let mut rng = SmallRng::seed_from_u64(41);
    let path = whipple_tests::data("mooreriderlean2012-browserjason.yml");
    let file = whipple::files::read_rider_lean(&path, whipple::Validation::Strict).unwrap();
    let mut models: Vec<LinearModel> = (0..100).map(|_| random_model(&mut rng, 3)).collect();
    models.push(LinearModel::from(&file.model));
    let mut worst = 0.0f64;
    for (n, model) in models.iter().enumerate() {
        for v in [0.0, 3.0, 8.0] {
            let shapes = model.mode_shapes(v).unwrap();
            assert_eq!(shapes.len(), 6);
            for (s, q) in &shapes {
                let largest = q.iter().map(|z| z.norm()).fold(0.0, f64::max);
                assert!((largest - 1.0).abs() < 1e-12, "model {n}: {q:?}");
                let p = DMatrix::from_fn(3, 3, |i, j| {
                    s * s * model.m[(i, j)]
                        + s * (v * model.c1[(i, j)] + model.c0[(i, j)])
                        + Complex::from(
                            model.g * model.k0[(i, j)]
                                + v * v * model.k2[(i, j)]
                                + model.ks[(i, j)],
                        )
                });
                let residual = (&p * DMatrix::from_column_slice(3, 1, q)).norm();
                let scale = p.norm();
                worst = worst.max(residual / scale);
                assert!(residual <= 1e-9 * scale, "model {n} at {v}: {s}");
            }
        }
    }
    println!("mode shapes: worst |P(s) q| / |P(s)| {worst:.1e}");
}
