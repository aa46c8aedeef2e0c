//! The exact speed and eigenvalue gradients (issue #12) against central
//! finite differences, Richardson-extrapolated, with a step chosen per
//! parameter; on the benchmark, random bicycles and BicycleParameters'
//! measured ones.

use whipple::sensitivity::{MonteCarloError, UncertaintyError};
use whipple::{Bicycle, ByParameter, Parameter, Parameters, Undifferentiable, Validation};
use whipple_tests::{RandomBicycles, Space, data};

/// The size of parameter j of `p`, or of its kind (lengths, masses,
/// inertias) when it is near zero; steps are fractions of it.
fn size(p: &Parameters, j: usize) -> f64 {
    let x = p.to_array()[j];
    let field = Parameters::FIELDS[j];
    let floor = match field {
        "lambda" => 0.01,
        "g" => 1.0,
        f if f.starts_with("m_") => 0.1,
        f if f.starts_with("i_") => 1e-3,
        _ => 0.01,
    };
    x.abs().max(floor)
}

/// Relative steps tried for each parameter: the truncation error of
/// differences falls with the step and their rounding error grows, and
/// where the balance lies depends on the bicycle, so each parameter takes
/// the step at which the differences agree best with the derivative.
const STEPS: [f64; 3] = [1e-3, 1e-4, 1e-5];

/// ∂f/∂p_j by central differences at steps h and h/2, h = `relative` ×
/// [`size`], extrapolated: error O(h⁴). `None` when f is undefined at a
/// perturbed point.
fn central(
    p: &Parameters,
    j: usize,
    relative: f64,
    f: &dyn Fn(&Parameters) -> Option<f64>,
) -> Option<f64> {
    let at = |d: f64| {
        let mut q = p.to_array();
        q[j] += d;
        f(&Parameters::from_array(q))
    };
    let h = relative * size(p, j);
    let d = |h: f64| Some((at(h)? - at(-h)?) / (2.0 * h));
    let (d1, d2) = (d(h)?, d(h / 2.0)?);
    Some((4.0 * d2 - d1) / 3.0)
}

/// The largest difference between the exact gradient and finite
/// differences, relative to the largest 1 %-effect |∂v/∂p · p| / 100 (so
/// that a parameter that hardly matters is not judged on noise). `None`
/// when a step makes the speed vanish (a speed about to disappear is not
/// well conditioned).
fn worst(
    p: &Parameters,
    exact: &ByParameter<f64>,
    f: &dyn Fn(&Parameters) -> Option<f64>,
) -> Option<f64> {
    let g = exact.0;
    let scale = (0..26)
        .map(|j| (g[j] * size(p, j)).abs())
        .fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for (j, g) in g.iter().enumerate() {
        let mut best = f64::INFINITY;
        for relative in STEPS {
            let fd = central(p, j, relative, f)?;
            best = best.min((fd - g).abs() * size(p, j) / scale);
        }
        worst = worst.max(best);
    }
    Some(worst)
}

fn weave(p: &Parameters) -> Option<f64> {
    Bicycle::from(*p).weave_speed()
}

fn capsize(p: &Parameters) -> Option<f64> {
    Bicycle::from(*p).capsize_speed()
}

/// Checks both speed gradients of `p` where they exist; returns how many.
fn check(p: &Parameters, what: &str) -> usize {
    let b = Bicycle::from(*p);
    let mut n = 0;
    if let Some(e) = b
        .weave_speed_gradient()
        .ok()
        .and_then(|g| worst(p, &g, &weave))
    {
        assert!(e <= 1e-7, "{what}: ∂v_w/∂p off by {e:e}");
        n += 1;
    }
    if let Some(e) = b
        .capsize_speed_gradient()
        .ok()
        .and_then(|g| worst(p, &g, &capsize))
    {
        assert!(e <= 1e-7, "{what}: ∂v_c/∂p off by {e:e}");
        n += 1;
    }
    n
}

#[test]
fn speed_gradients_match_finite_differences_on_the_benchmark() {
    let p = Parameters::benchmark();
    assert_eq!(check(&p, "benchmark"), 2);
    let g = Bicycle::benchmark().speed_gradients().expect("both speeds");
    // Parameters the linear equations do not contain have no effect.
    assert_eq!(
        (g.weave[Parameter::IByy], g.weave[Parameter::IHyy]),
        (0.0, 0.0)
    );
}

#[test]
fn speed_gradients_match_finite_differences_on_random_bicycles() {
    let mut n = 0;
    for (k, p) in RandomBicycles::new(Space::Typical, 31)
        .take(150)
        .enumerate()
    {
        n += check(&p, &format!("typical bicycle {k}"));
    }
    for (k, p) in RandomBicycles::new(Space::Extreme, 32)
        .take(150)
        .enumerate()
    {
        n += check(&p, &format!("extreme bicycle {k}"));
    }
    assert!(n > 300, "only {n} speeds checked");
}

#[test]
fn speed_gradients_match_finite_differences_on_measured_bicycles() {
    let mut n = 0;
    for name in MEASURED {
        let b = measured(name);
        n += check(&b.parameters, name);
    }
    assert!(n >= 10, "{n}");
}

#[test]
fn eigenvalue_gradients_match_finite_differences() {
    for p in [Parameters::benchmark()]
        .into_iter()
        .chain(RandomBicycles::new(Space::Typical, 33).take(40))
    {
        let b = Bicycle::from(p);
        for v in [0.5, 3.0, 7.0] {
            let Ok(g) = b.eigenvalue_gradients(v) else {
                continue;
            };
            let s = b.eigenvalues(v);
            for j in 0..26 {
                let h = 1e-5 * size(&p, j);
                let shifted = |d: f64| {
                    let mut q = p.to_array();
                    q[j] += d;
                    Bicycle::from(Parameters::from_array(q)).eigenvalues(v)
                };
                let scale = s.iter().fold(1.0f64, |m, z| m.max(z.norm()));
                for i in 0..4 {
                    // A nearly multiple eigenvalue moves like a square root:
                    // differences do not resolve its derivative.
                    let gap = (0..4)
                        .filter(|&k| k != i)
                        .map(|k| (s[k] - s[i]).norm())
                        .fold(f64::INFINITY, f64::min);
                    if gap < 0.05 * scale {
                        continue;
                    }
                    // The same eigenvalue after the step: the nearest one.
                    let near = |roots: [whipple::Complex64; 4]| {
                        roots
                            .into_iter()
                            .min_by(|a, b| (a - s[i]).norm().total_cmp(&(b - s[i]).norm()))
                            .expect("four")
                    };
                    let d = |h: f64| (near(shifted(h)) - near(shifted(-h))) / (2.0 * h);
                    let fd = (4.0 * d(h / 2.0) - d(h)) / 3.0;
                    let per = scale / size(&p, j);
                    assert!(
                        (fd - g[i].0[j]).norm() <= 1e-7 * per,
                        "v = {v}, eigenvalue {i}, {}: {} vs {}",
                        Parameters::FIELDS[j],
                        g[i].0[j],
                        fd
                    );
                }
            }
        }
    }
}

#[test]
fn a_double_root_is_refused_not_differentiated() {
    // No gyroscopic effect: a0 does not depend on v, so there is no
    // capsize speed to differentiate.
    let mut p = Parameters::benchmark();
    p.i_ryy = 0.0;
    p.i_fyy = 0.0;
    assert_eq!(
        Bicycle::from(p).capsize_speed_gradient(),
        Err(Undifferentiable::NoSuchSpeed)
    );
    assert_eq!(
        Bicycle::from(p).speed_gradients(),
        Err(Undifferentiable::NoSuchSpeed)
    );
    // At v_d two real eigenvalues merge: their derivative is unbounded.
    let b = Bicycle::benchmark();
    let v_d = b.double_roots()[0].speed;
    match b.eigenvalue_gradients(v_d) {
        Err(Undifferentiable::MultipleEigenvalue { condition }) => assert!(condition > 1e6),
        other => panic!("at v_d = {v_d}: {other:?}"),
    }
}

/// The measured bicycles of BicycleParameters that carry uncertainties.
const MEASURED: [&str; 8] = [
    "BenchmarkBenchmark.txt",
    "BrowserBenchmark.txt",
    "CrescendoBenchmark.txt",
    "FisherBenchmark.txt",
    "PistaBenchmark.txt",
    "SilverBenchmark.txt",
    "YellowBenchmark.txt",
    "YellowrevBenchmark.txt",
];

/// One of [`MEASURED`], read as `whipple analyze --no-validate` would.
fn measured(name: &str) -> Bicycle {
    Bicycle::from_path_with(
        data(&format!("bicycleparameters/repository/{name}")),
        Validation::WarnOnly,
    )
    .expect(name)
}

#[test]
fn first_order_uncertainty_against_monte_carlo() {
    use whipple::sensitivity::LINEAR_UNCERTAINTY_RELATIVE as WITHIN;
    let mut agreed = 0;
    for name in MEASURED {
        let b = measured(name);
        let mc = b
            .monte_carlo(100_000, 7)
            .expect("the file has uncertainties");
        for (what, s) in [("v_w", mc.weave), ("v_c", mc.capsize)] {
            println!(
                "{name:28} {what}: linear σ {:?}  sampled σ {:.5} (mean {:.4}, {} without)  error {:?}",
                s.linear,
                s.sampled,
                s.mean,
                s.missing,
                s.linear_error()
            );
            match s.linear_holds(WITHIN) {
                Some(true) => agreed += 1,
                // Yellowrev has no capsize speed, yet 14 % of its samples
                // do: no first-order σ, and the samples say why.
                None => assert!(name == "YellowrevBenchmark.txt" && what == "v_c" && s.missing > 0),
                Some(false) => panic!("{name} {what}: {s:?}"),
            }
        }
    }
    assert_eq!(agreed, 15);
    // Uncertainties twenty times the measured ones: the speeds respond
    // nonlinearly, and the check says so.
    let mut b = Bicycle::from_path(data("bicycleparameters/repository/FisherBenchmark.txt"))
        .expect("Fisher");
    for (_, s) in b.uncertainties.iter_mut() {
        if let Some(s) = s {
            *s *= 20.0;
        }
    }
    let mc = b.monte_carlo(100_000, 8).expect("uncertainties");
    println!("Fisher, σ × 20: {mc:?}");
    assert_eq!(mc.capsize.linear_holds(WITHIN), Some(false), "{mc:?}");
}

#[test]
fn no_uncertainties_means_no_sigma() {
    let b = Bicycle::benchmark();
    assert_eq!(
        b.weave_speed_uncertainty(),
        Err(UncertaintyError::NoUncertainties)
    );
    assert_eq!(
        b.capsize_speed_uncertainty(),
        Err(UncertaintyError::NoUncertainties)
    );
    assert_eq!(
        b.monte_carlo(10, 1).unwrap_err(),
        MonteCarloError::NoUncertainties
    );
    let measured = measured("FisherBenchmark.txt");
    assert_eq!(
        measured.monte_carlo(1, 1).unwrap_err(),
        MonteCarloError::TooFewSamples(1)
    );
}
