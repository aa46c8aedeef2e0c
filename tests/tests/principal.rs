//! Moore's principal parameterization: the derived conversion against an
//! independent one (nalgebra's rotations, the parallel-axis theorem), its
//! Jacobian against finite differences, BicycleParameters' published
//! principal files read and analysed, and uncertainties carried through
//! the conversion.

use whipple::{Bicycle, ErrorKind, Parameters, Principal, Validation};
use whipple_tests::principal::{RandomPrincipal, to_benchmark};
use whipple_tests::{data, relative_difference};

/// Each benchmark parameter of `a` against `b`, relative to the size of
/// the quantity (a product of inertia against the moments beside it).
fn close(a: &Parameters, b: &Parameters, tol: f64, what: &str) {
    let (x, y) = (a.to_array(), b.to_array());
    let scale = |i: usize| match Parameters::FIELDS[i] {
        "i_bxz" => x[11].abs().max(x[13].abs()),
        "i_hxz" => x[18].abs().max(x[20].abs()),
        "x_b" | "z_b" => x[8].abs().max(x[9].abs()),
        _ => x[i].abs(),
    };
    for i in 0..26 {
        let d = (x[i] - y[i]).abs() / scale(i).max(f64::MIN_POSITIVE);
        assert!(
            d <= tol || x[i] == y[i],
            "{what}: {} {} vs {} ({d:.1e})",
            Parameters::FIELDS[i],
            x[i],
            y[i]
        );
    }
}

#[test]
fn the_conversion_matches_an_independent_one() {
    for (n, p) in RandomPrincipal::new(5).take(2000).enumerate() {
        close(
            &p.to_benchmark(),
            &to_benchmark(&p),
            1e-13,
            &format!("set {n}"),
        );
    }
}

#[test]
fn the_jacobian_matches_central_differences() {
    let mut worst = 0.0f64;
    for (n, p) in RandomPrincipal::new(6).take(200).enumerate() {
        let j = p.to_benchmark_jacobian();
        let x = p.to_array();
        for k in 0..33 {
            let h = 1e-5 * x[k].abs().max(1e-3);
            let at = |t: f64| {
                let mut y = x;
                y[k] += t;
                Principal::from_array(y).to_benchmark().to_array()
            };
            let (up, down) = (at(h), at(-h));
            for i in 0..26 {
                let fd = (up[i] - down[i]) / (2.0 * h);
                // Relative to the size of b_i's change over the step.
                let size = (up[i].abs() + down[i].abs()) / (2.0 * h) * 1e-9 + fd.abs();
                let d = (j[i][k] - fd).abs() / size.max(1e-300);
                worst = worst.max(d.min(1.0));
                assert!(
                    d < 1e-5 || (j[i][k] - fd).abs() < 1e-9,
                    "set {n}: ∂{}/∂{} = {} vs {fd}",
                    Parameters::FIELDS[i],
                    Principal::FIELDS[k],
                    j[i][k]
                );
            }
        }
    }
    println!("Jacobian against central differences: worst relative {worst:.1e}");
}

fn principal_file(name: &str) -> std::path::PathBuf {
    data(&format!("bicycleparameters/parameter-sets/{name}"))
}

#[test]
fn the_published_principal_files_are_read() {
    let b = Bicycle::from_path(principal_file("principal-browserjason.yml")).expect("browserjason");
    let source = b.principal.as_ref().expect("a principal source");
    assert_eq!(source.parameters.k_daa, 0.28587);
    assert_eq!(b.speed, Some(3.0));
    close(
        &b.parameters,
        &to_benchmark(&source.parameters),
        1e-13,
        "browserjason",
    );
    // The rider and the bicycle frame make the rear frame.
    assert!((b.parameters.m_b - (9.86 + 83.5)).abs() < 1e-12);
    assert!(b.weave_speed().is_some() && !b.stable_speeds(10.0).is_empty());
    // The optimizer's bicycle is no rigid body: its front frame's moments
    // break the triangle inequality, and its wheels have I_yy = 4 I_xx.
    let opt = principal_file("principal-extendedoptf.yml");
    let e = Bicycle::from_path(&opt).unwrap_err();
    assert_eq!(
        (e.kind, e.parameter.as_deref()),
        (ErrorKind::Physical, Some("kHaa")),
        "{e}"
    );
    assert!(e.to_string().contains("triangle inequality"), "{e}");
    let read = Bicycle::from_path_with(&opt, Validation::WarnOnly).expect("read anyway");
    assert!(read.warnings.len() >= 3, "{:?}", read.warnings);
    close(
        &read.parameters,
        &to_benchmark(&read.principal.unwrap().parameters),
        1e-13,
        "extendedoptf",
    );
}

#[test]
fn principal_errors_name_the_file_the_key_and_the_rule() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(principal_file("principal-browserjason.yml")).unwrap();
    let cases = [
        (
            "  kDaa: 0.28587\n",
            "",
            ErrorKind::Missing,
            "kDaa",
            "missing",
        ),
        (
            "  zF: -0.34353\n",
            "  zF: -0.5\n",
            ErrorKind::Physical,
            "zF",
            "must be −rF",
        ),
        (
            "  kFbb: 0.20917\n",
            "  kFbb: 0.3\n",
            ErrorKind::Physical,
            "kFbb",
            "must be kFaa",
        ),
        (
            "  mP: 83.500\n",
            "  mP: -83.5\n",
            ErrorKind::Physical,
            "mP",
            "must not be negative",
        ),
        (
            "  mP: 83.500\n",
            "  mP: 83.5\n  IBxx: 9.2\n",
            ErrorKind::Unknown,
            "IBxx",
            "not a parameter of the principal",
        ),
        (
            "  mP: 83.500\n",
            "  mP: 83.5\n  mP: 80\n",
            ErrorKind::Duplicate,
            "mP",
            "given twice",
        ),
    ];
    for (from, to, kind, key, rule) in cases {
        assert!(text.contains(from), "{from}");
        let path = dir.path().join(format!("bad-{key}.yml"));
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
        let e = Bicycle::from_path(&path).unwrap_err();
        assert_eq!((e.kind, e.parameter.as_deref()), (kind, Some(key)), "{e}");
        let message = e.to_string();
        assert!(
            message.contains(rule) && message.contains(&format!("bad-{key}.yml")),
            "{message}"
        );
    }
}

#[test]
fn uncertainties_propagate_through_the_conversion() {
    // browserjason with a standard uncertainty on six principal parameters.
    let text = std::fs::read_to_string(principal_file("principal-browserjason.yml")).unwrap();
    let sigmas = [
        ("kDaa", 0.01),
        ("alphaD", 0.02),
        ("mP", 0.5),
        ("xP", 0.01),
        ("alphaH", 0.01),
        ("kHbb", 0.005),
    ];
    let mut uncertain = text.clone();
    for (key, s) in sigmas {
        let line = uncertain
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{key}:")))
            .unwrap()
            .to_string();
        let value = line.split(':').nth(1).unwrap().trim();
        uncertain = uncertain.replace(&line, &format!("  {key}: \"{value}+/-{s}\""));
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("uncertain.yml");
    std::fs::write(&path, uncertain).unwrap();
    let b = Bicycle::from_path(&path).unwrap();
    let source = b.principal.clone().unwrap();
    // σ(v_w) to first order, independently: central differences of the
    // weave speed in each principal parameter, through the independent
    // conversion.
    let weave = |x: [f64; 33]| {
        Bicycle::from(to_benchmark(&Principal::from_array(x)))
            .weave_speed()
            .unwrap()
    };
    let x = source.parameters.to_array();
    let mut variance = 0.0;
    for (key, s) in sigmas {
        let k = Principal::BICYCLE_PARAMETERS_NAMES
            .iter()
            .position(|n| *n == key)
            .unwrap();
        let h = 1e-6 * x[k].abs().max(1e-3);
        let (mut up, mut down) = (x, x);
        up[k] += h;
        down[k] -= h;
        variance += ((weave(up) - weave(down)) / (2.0 * h) * s).powi(2);
    }
    let sigma = b.weave_speed_uncertainty().unwrap();
    assert!(
        relative_difference(sigma, variance.sqrt()) < 1e-5,
        "{sigma} vs {}",
        variance.sqrt()
    );
    // The benchmark uncertainties shown are each alone: I_Bxz moves with
    // k_Daa and α_D; w has none.
    let u = b.uncertainties;
    assert!(u.0[14].unwrap() > 0.0 && u.0[0] == Some(0.0), "{u:?}");
    // The Monte Carlo samples the principal parameters and converts each.
    let mc = b.monte_carlo(20_000, 1).unwrap();
    assert!(
        relative_difference(mc.weave.sampled, sigma) < 0.05,
        "{mc:?} vs {sigma}"
    );
}
