//! State feedback u = −K x (BicycleParameters' `Meijaard2007WithFeedbackModel`):
//! the closed loop's eigenvalues against an independent state matrix
//! A − B K built from the careful Appendix A transcription and solved by
//! nalgebra's eigen-solver, its stable ranges at their ends, and the gains
//! as files carry them.

use nalgebra::{Matrix2, Matrix2x4, Matrix4};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use whipple::{Bicycle, Complex64, ErrorKind, Gains, Parameters};
use whipple_tests::{RandomBicycles, Space, careful, data};

/// The closed loop's eigenvalues at `v`, sorted by real part then
/// imaginary part: A − B K from the careful transcription, nalgebra's
/// Schur decomposition.
fn reference(p: &Parameters, k: &Matrix2x4<f64>, v: f64) -> Vec<Complex64> {
    let [m, c1, k0, k2] =
        careful::canonical::<f64>(p).map(|e| Matrix2::new(e[0], e[1], e[2], e[3]));
    let m_inv = m.try_inverse().expect("M is regular");
    let mut a = Matrix4::zeros();
    a.fixed_view_mut::<2, 2>(0, 2)
        .copy_from(&Matrix2::identity());
    let kp = k.fixed_view::<2, 2>(0, 0).into_owned();
    let kd = k.fixed_view::<2, 2>(0, 2).into_owned();
    a.fixed_view_mut::<2, 2>(2, 0)
        .copy_from(&(-m_inv * (k0 * p.g + k2 * (v * v) + kp)));
    a.fixed_view_mut::<2, 2>(2, 2)
        .copy_from(&(-m_inv * (c1 * v + kd)));
    let mut z: Vec<Complex64> = a.complex_eigenvalues().iter().copied().collect();
    z.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    z
}

fn random_gains(rng: &mut SmallRng, scale: f64) -> Gains {
    Gains::new(std::array::from_fn(|_| scale * rng.random_range(-1.0..1.0)))
}

#[test]
fn closed_loop_eigenvalues_match_an_independent_state_matrix() {
    let mut rng = SmallRng::seed_from_u64(7);
    let mut worst = 0.0f64;
    for (n, p) in RandomBicycles::new(Space::Typical, 31)
        .take(150)
        .chain(RandomBicycles::new(Space::Extreme, 32).take(150))
        .enumerate()
    {
        let bicycle = Bicycle::from(p);
        // Gains of the size of the bicycle's own stiffness, and none.
        let scale = p.m_b.max(1e-3) * p.g * p.w;
        let gains = if n % 10 == 0 {
            Gains::new([0.0; 8])
        } else {
            random_gains(&mut rng, scale)
        };
        let closed = bicycle.closed_loop(gains);
        for v in [0.0, 0.3, 2.0, 5.5, 12.0, 40.0] {
            let got = closed.eigenvalues(v);
            let want = reference(&p, &gains.k, v);
            let size = want.iter().fold(1.0f64, |m, z| m.max(z.norm()));
            for (g, w) in got.iter().zip(&want) {
                let d = (g - w).norm() / size;
                worst = worst.max(d);
                assert!(d < 1e-9, "bicycle {n} at v = {v}: {got:?} vs {want:?}");
            }
            if n % 10 == 0 {
                // No gains: the open loop (its characteristic polynomial
                // from the derived closed form, not from the matrices).
                let open = bicycle.eigenvalues(v);
                for (g, o) in got.iter().zip(&open) {
                    assert!(
                        (g - o).norm() <= 1e-11 * size,
                        "bicycle {n} at v = {v}: {got:?} vs {open:?}"
                    );
                }
            }
        }
    }
    println!("closed loop against A − B K: worst relative difference {worst:.1e}");
}

#[test]
fn closed_loop_stable_ranges_end_where_an_eigenvalue_crosses() {
    let mut rng = SmallRng::seed_from_u64(8);
    let mut seen = [0usize; 3];
    for p in RandomBicycles::new(Space::Typical, 41).take(200) {
        let bicycle = Bicycle::from(p);
        let scale = 0.2 * p.m_b * p.g * p.w;
        let gains = random_gains(&mut rng, scale);
        let closed = bicycle.closed_loop(gains);
        let ranges = closed.stable_speeds(30.0);
        seen[ranges.len().min(2)] += 1;
        let stable = |v: f64| reference(&p, &gains.k, v).iter().all(|z| z.re < 0.0);
        for r in &ranges {
            assert!(stable(0.5 * (r.low + r.high)), "{ranges:?}");
            let eps = 1e-6 * r.high.max(1.0);
            if r.low > 0.0 {
                assert!(!stable(r.low - eps), "stable below {}: {ranges:?}", r.low);
            }
            if r.high < 30.0 {
                assert!(!stable(r.high + eps), "stable above {}: {ranges:?}", r.high);
            }
        }
        // Between the ranges, unstable.
        for w in ranges.windows(2) {
            assert!(!stable(0.5 * (w[0].high + w[1].low)), "{ranges:?}");
        }
        if ranges.is_empty() {
            for v in [0.0, 1.0, 4.0, 9.0, 25.0] {
                assert!(!stable(v), "stable at {v} but no range: {gains}");
            }
        }
    }
    println!("closed loops with 0, 1, 2+ stable ranges: {seen:?}");
    assert!(seen[0] > 0 && seen[1] > 0, "{seen:?}");
}

#[test]
fn a_lean_and_steer_controller_stabilizes_the_benchmark_at_rest() {
    // Lean torque on lean and lean rate, steer torque on steer and steer
    // rate (springs and dampers on both): stable from standstill, where
    // the open loop never is.
    let mut k = [0.0; 8];
    k[0] = 2000.0; // kTphi_phi
    k[2] = 300.0; // kTphi_phid
    k[5] = 50.0; // kTdel_del
    k[7] = 5.0; // kTdel_deld
    let closed = Bicycle::benchmark().closed_loop(Gains::new(k));
    let ranges = closed.stable_speeds(f64::INFINITY);
    assert_eq!(ranges.first().map(|r| r.low), Some(0.0), "{ranges:?}");
    assert!(closed.eigenvalues(0.0).iter().all(|z| z.re < 0.0));
    // The state space is A − B K.
    let (a, b) = Bicycle::benchmark().state_space(3.0).unwrap();
    let (ac, bc) = closed.state_space(3.0).unwrap();
    assert_eq!(bc, b);
    assert!((ac - (a - b * Gains::new(k).k)).norm() == 0.0);
}

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.path().join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const GAINS: &str = "kTphi_phi = 0\nkTphi_del = 0\nkTphi_phid = 0\nkTphi_deld = 0\n\
                     kTdel_phi = -25\nkTdel_del = 0.5\nkTdel_phid = -6\nkTdel_deld = 0.2\n";

#[test]
fn gains_are_read_from_parameter_files_and_gains_files() {
    let dir = tempfile::tempdir().unwrap();
    let benchmark = std::fs::read_to_string(data("benchmark.txt")).unwrap();
    let with = write(&dir, "with.txt", &format!("{benchmark}\n{GAINS}"));
    let b = Bicycle::from_path(&with).unwrap();
    let gains = b.gains.expect("the gains");
    assert_eq!(gains.get("kTdel_phi"), Some(-25.0));
    assert_eq!(gains.k[(1, 3)], 0.2);
    assert!(
        Bicycle::from_path(data("benchmark.txt"))
            .unwrap()
            .gains
            .is_none()
    );
    // The same as YAML, nested as BicycleParameters' to_yaml writes it.
    let yaml: String = benchmark
        .lines()
        .chain(GAINS.lines())
        .filter_map(|l| l.split_once('='))
        .map(|(k, v)| {
            format!(
                "  {}: {}\n",
                k.trim(),
                v.trim().split("+/-").next().unwrap()
            )
        })
        .collect();
    let nested = write(
        &dir,
        "with.yml",
        &format!("parameterization: Meijaard2007WithFeedback\nvalues:\n{yaml}"),
    );
    assert_eq!(Bicycle::from_path(&nested).unwrap().gains, Some(gains));
    let alone = write(&dir, "gains.txt", GAINS);
    assert_eq!(whipple::files::read_gains(&alone).unwrap(), gains);

    // Bad gains: each error names the file, the key and the rule.
    let seven: String = GAINS.lines().skip(1).map(|l| format!("{l}\n")).collect();
    let cases = [
        (
            "seven.txt",
            format!("{benchmark}\n{seven}"),
            ErrorKind::Missing,
            "kTphi_phi",
            "all eight",
        ),
        (
            "uncertain.txt",
            format!("{benchmark}\n{}", GAINS.replace("= 0.5", "= 0.5+/-0.1")),
            ErrorKind::Physical,
            "kTdel_del",
            "no uncertainty",
        ),
        (
            "twice.txt",
            format!("{benchmark}\n{GAINS}kTdel_del = 1\n"),
            ErrorKind::Duplicate,
            "kTdel_del",
            "given twice",
        ),
    ];
    for (name, text, kind, key, rule) in cases {
        let path = write(&dir, name, &text);
        let e = Bicycle::from_path(&path).unwrap_err();
        assert_eq!(
            (e.kind, e.parameter.as_deref()),
            (kind, Some(key)),
            "{name}: {e}"
        );
        assert!(
            e.to_string().contains(rule) && e.to_string().contains(name),
            "{e}"
        );
    }
    let stray = write(&dir, "stray.txt", &format!("{GAINS}w = 1.02\n"));
    let e = whipple::files::read_gains(&stray).unwrap_err();
    assert_eq!(
        (e.kind, e.parameter.as_deref()),
        (ErrorKind::Unknown, Some("w")),
        "{e}"
    );
    let empty = write(&dir, "empty.txt", "\n");
    let e = whipple::files::read_gains(&empty).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Missing, "{e}");
}
