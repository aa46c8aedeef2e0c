//! Stability analysis against Table 2 of the paper: eigenvalues, critical
//! speeds and mode labels, on the derived closed forms.

use whipple::{Bicycle, Complex64, Mode};
use whipple_tests::{RandomBicycles, Space, data};

const TABLE: f64 = 1e-13;
const SPEED: f64 = 1e-12;

/// Table 2 (b): weave pair Re ± i Im at v = 1..10 (v = 2 corrected).
const WEAVE: [(f64, f64); 10] = [
    (3.52696170990070, 0.80774027519930),
    (2.68234517512745, 1.68066296590675),
    (1.70675605663975, 2.31582447384325),
    (0.41325331521125, 3.07910818603206),
    (-0.77534188219585, 4.46486771378823),
    (-1.52644486584142, 5.87673060598709),
    (-2.13875644258362, 7.19525913329805),
    (-2.69348683581097, 8.46037971396931),
    (-3.21675402252485, 9.69377351531791),
    (-3.72016840437287, 10.90681139476287),
];

/// Table 2 (c): capsize and castering roots at v = 0..10 (v = 7 corrected).
const REAL: [(f64, f64); 11] = [
    (-3.13164324790656, -5.53094371765393),
    (-3.13423125066578, -7.11008014637442),
    (-3.07158645641514, -8.67387984831735),
    (-2.63366137253667, -10.351_014_672_459_2),
    (-1.42944427361326, -12.15861426576447),
    (-0.32286642900409, -14.07838969279822),
    (-0.00406690076970, -16.08537123098026),
    (0.10268170574766, -18.15788466125202),
    (0.14327879765713, -20.27940894394569),
    (0.15790184030917, -22.43788559040858),
    (0.16105338653172, -24.62459635017404),
];

fn close(got: f64, want: f64, tol: f64, what: &str) {
    let d = (got - want).abs();
    assert!(
        d <= tol,
        "{what}: {got:.15} vs {want:.15} (|diff| {d:.1e} > {tol:.0e})"
    );
}

fn find(modes: &[(Complex64, Mode); 4], mode: Mode) -> Vec<Complex64> {
    modes
        .iter()
        .filter(|(_, m)| *m == mode)
        .map(|(z, _)| *z)
        .collect()
}

#[test]
fn table_2a_critical_speeds() {
    let p = Bicycle::benchmark();
    let v_w = p.weave_speed().expect("weave speed");
    let v_c = p.capsize_speed().expect("capsize speed");
    let v_d = p.double_roots();
    println!("v_w = {v_w:.15}, v_c = {v_c:.15}, v_d = {v_d:?}");
    close(v_w, 4.29238253634111, SPEED, "v_w");
    close(v_c, 6.02426201538837, SPEED, "v_c");
    assert_eq!(v_d.len(), 1, "{v_d:?}");
    close(v_d[0].speed, 0.68428307889246, SPEED, "v_d");
    close(v_d[0].root, 3.78290405129320, TABLE, "double root at v_d");
    assert_eq!(v_d[0].kind, whipple::DoubleRootKind::Merge);
    // At v_w the weave pair is ±3.43503384866144 i; at v_c a root is 0.
    let weave = find(&p.modes(v_w), Mode::Weave);
    assert_eq!(weave.len(), 2);
    close(weave[0].re, 0.0, TABLE, "Re weave at v_w");
    close(weave[1].im, 3.43503384866144, TABLE, "Im weave at v_w");
    close(
        find(&p.modes(v_c), Mode::Capsize)[0].re,
        0.0,
        TABLE,
        "capsize root at v_c",
    );
}

#[test]
fn table_2_at_rest() {
    let z = Bicycle::benchmark().eigenvalues(0.0);
    let want = [
        -5.53094371765393,
        -3.13164324790656,
        3.13164324790656,
        5.53094371765393,
    ];
    for (got, want) in z.iter().zip(want) {
        close(got.re, want, TABLE, "root at v = 0");
        assert_eq!(got.im, 0.0);
    }
}

#[test]
fn table_2b_and_2c_every_entry() {
    let p = Bicycle::benchmark();
    let mut worst = 0.0f64;
    for (v, &(capsize, castering)) in REAL.iter().enumerate() {
        let modes = p.modes(v as f64);
        let c = find(&modes, Mode::Capsize);
        let k = find(&modes, Mode::Castering);
        // At rest the stable member of each ± pair comes first.
        let (c, k) = (c[0], k[0]);
        close(c.re, capsize, TABLE, &format!("capsize at v = {v}"));
        close(k.re, castering, TABLE, &format!("castering at v = {v}"));
        worst = worst
            .max((c.re - capsize).abs())
            .max((k.re - castering).abs());
        if v > 0 {
            let (re, im) = WEAVE[v - 1];
            let w = find(&modes, Mode::Weave);
            assert_eq!(w.len(), 2, "weave pair at v = {v}");
            close(w[1].re, re, TABLE, &format!("Re weave at v = {v}"));
            close(w[1].im, im, TABLE, &format!("Im weave at v = {v}"));
            close(w[0].im, -im, TABLE, &format!("conjugate at v = {v}"));
            worst = worst.max((w[1].re - re).abs()).max((w[1].im - im).abs());
        }
    }
    println!("Table 2 (b), (c): max |difference| {worst:.2e}");
}

#[test]
fn eigenvalues_are_sorted_and_satisfy_the_characteristic_equation() {
    for p in RandomBicycles::new(Space::Typical, 3)
        .take(300)
        .map(Bicycle::from)
    {
        for v in [0.0, 0.7, 3.0, 8.0] {
            let z = p.eigenvalues(v);
            for w in z.windows(2) {
                assert!(w[0].re < w[1].re || (w[0].re == w[1].re && w[0].im <= w[1].im));
            }
            let a = p.characteristic_at(v);
            for s in z {
                let value = a
                    .iter()
                    .rev()
                    .fold(Complex64::new(0.0, 0.0), |acc, &c| acc * s + c);
                let scale: f64 = a
                    .iter()
                    .enumerate()
                    .map(|(k, c)| (c * s.norm().powi(k as i32)).abs())
                    .sum();
                assert!(value.norm() <= 1e-12 * scale, "residual {value} at v = {v}");
            }
        }
    }
}

#[test]
fn stable_speeds_of_the_benchmark() {
    let p = Bicycle::benchmark();
    let ranges = p.stable_speeds(10.0);
    assert_eq!(ranges.len(), 1, "{ranges:?}");
    close(ranges[0].low, 4.29238253634111, SPEED, "stable from");
    close(ranges[0].high, 6.02426201538837, SPEED, "stable to");
    // Entirely below or above: none; and the upper bound clips.
    assert!(p.stable_speeds(4.0).is_empty());
    let clipped = p.stable_speeds(5.0);
    assert_eq!(clipped.len(), 1);
    assert_eq!(clipped[0].high, 5.0);
}

/// Each stable range really is stable inside and unstable just outside.
#[test]
fn stable_speeds_are_exact_on_random_bicycles() {
    let mut seen = [0usize; 4];
    for p in RandomBicycles::new(Space::Typical, 11)
        .take(200)
        .chain(RandomBicycles::new(Space::Extreme, 12).take(200))
        .map(Bicycle::from)
    {
        let ranges = p.stable_speeds(15.0);
        seen[ranges.len().min(3)] += 1;
        for &whipple::SpeedRange { low: lo, high: hi } in &ranges {
            let stable = |v: f64| p.eigenvalues(v).iter().all(|z| z.re < 0.0);
            assert!(stable(0.5 * (lo + hi)), "{ranges:?}");
            let eps = 1e-6 * hi.max(1.0);
            if lo > 0.0 {
                assert!(!stable(lo - eps), "not unstable below {lo}: {ranges:?}");
            }
            if hi < 15.0 {
                assert!(!stable(hi + eps), "not unstable above {hi}: {ranges:?}");
            }
        }
    }
    println!("bicycles with 0, 1, 2, 3+ stable ranges: {seen:?}");
    assert!(seen[0] > 0 && seen[1] > 0, "{seen:?}");
}

/// Never a weave labelled capsize (or the other way round): over the whole
/// 0–10 m/s of the benchmark, complex roots are the weave and real roots
/// are capsize or castering, and each keeps its label along its branch.
#[test]
fn labels_across_the_benchmark_sweep() {
    let p = Bicycle::benchmark();
    let speeds: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.01).collect();
    let sweep = p.sweep(&speeds);
    check_labels(&sweep);
    check_continuity(&sweep);
    for point in &sweep {
        assert_eq!(
            p.modes(point.speed).map(|(_, m)| m),
            point.modes,
            "sweep and single-speed labels differ at v = {}",
            point.speed
        );
    }
}

/// Labels come from the eigenvalues at each speed alone: the same in a
/// 21-point sweep, a 2001-point sweep of the same range and the reversed
/// sweep, and the same as `modes(v)`; at most one weave pair, and real
/// roots split evenly between castering and capsize.
#[test]
fn labels_depend_on_the_eigenvalues_alone() {
    let bicycles = RandomBicycles::new(Space::Typical, 21)
        .take(200)
        .chain(RandomBicycles::new(Space::Extreme, 22).take(217))
        .map(Bicycle::from)
        .chain([
            Bicycle::from_path(data("bicycleparameters/repository/PistaBenchmark.txt")).unwrap(),
        ]);
    for p in bicycles {
        let fine: Vec<f64> = (0..=2000).map(|i| i as f64 * 0.005).collect();
        let coarse: Vec<f64> = fine.iter().step_by(100).copied().collect();
        let fine_sweep = p.sweep(&fine);
        check_labels(&fine_sweep);
        let reversed: Vec<f64> = coarse.iter().rev().copied().collect();
        let backwards = p.sweep(&reversed);
        for (i, point) in p.sweep(&coarse).iter().enumerate() {
            assert_eq!(
                point.modes,
                fine_sweep[100 * i].modes,
                "v = {}",
                point.speed
            );
            assert_eq!(point.modes, backwards[coarse.len() - 1 - i].modes);
            assert_eq!(point.modes, p.modes(point.speed).map(|(_, m)| m));
        }
    }
}

/// The Bianchi Pista (BicycleParameters' PistaBenchmark.txt) has two
/// complex pairs between about 1.2 and 2.5 m/s; the one that crosses the
/// imaginary axis at v_w is the weave all the way through the stable range.
#[test]
fn the_pista_weave_is_the_pair_that_crosses() {
    let p = Bicycle::from_path(data("bicycleparameters/repository/PistaBenchmark.txt")).unwrap();
    let (v_w, v_c) = (p.weave_speed().unwrap(), p.capsize_speed().unwrap());
    let speeds: Vec<f64> = (0..=200).map(|i| 1.0 + i as f64 * 0.025).collect();
    let mut two_pairs = 0;
    for point in p.sweep(&speeds) {
        let pairs = point.eigenvalues.iter().filter(|z| z.im > 0.0).count();
        two_pairs += usize::from(pairs == 2);
        if pairs > 0 {
            // The weave is the least damped pair.
            let weave = (0..4)
                .filter(|&i| point.modes[i] == Mode::Weave)
                .map(|i| point.eigenvalues[i].re)
                .fold(f64::NEG_INFINITY, f64::max);
            let most = point
                .eigenvalues
                .iter()
                .filter(|z| z.im != 0.0)
                .map(|z| z.re)
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(weave, most, "v = {}", point.speed);
        }
    }
    assert!(two_pairs > 10, "{two_pairs}");
    for v in [v_w, 0.5 * (v_w + v_c), v_c] {
        let crossing = p.modes(v).into_iter().find(|(z, _)| z.im > 0.0).unwrap();
        assert_eq!(crossing.1, Mode::Weave, "v = {v}");
    }
}

fn check_labels(sweep: &[whipple::SweepPoint]) {
    for point in sweep {
        let count = |mode: Mode| point.modes.iter().filter(|&&m| m == mode).count();
        for (z, m) in point.eigenvalues.iter().zip(point.modes) {
            let oscillatory = matches!(m, Mode::Weave | Mode::Oscillatory);
            assert_eq!(
                z.im != 0.0,
                oscillatory,
                "{z} labelled {m:?} at v = {}",
                point.speed
            );
        }
        let real = point.eigenvalues.iter().filter(|z| z.im == 0.0).count();
        assert_eq!(
            count(Mode::Weave),
            if real == 4 { 0 } else { 2 },
            "{point:?}"
        );
        assert_eq!(
            count(Mode::Oscillatory),
            if real == 0 { 2 } else { 0 },
            "{point:?}"
        );
        assert_eq!(count(Mode::Castering), real / 2, "{point:?}");
        assert_eq!(count(Mode::Capsize), real / 2, "{point:?}");
    }
}

/// Along the benchmark's branches that stay real, the label stays (the
/// rule gives Figure 3's labels without tracking them).
fn check_continuity(sweep: &[whipple::SweepPoint]) {
    for w in sweep.windows(2) {
        for (i, z) in w[1].eigenvalues.iter().enumerate() {
            if z.im != 0.0 {
                continue;
            }
            let nearest = (0..4)
                .min_by(|&a, &b| {
                    (w[0].eigenvalues[a] - z)
                        .norm()
                        .total_cmp(&(w[0].eigenvalues[b] - z).norm())
                })
                .unwrap();
            if w[0].eigenvalues[nearest].im == 0.0 {
                let gap = (w[0].eigenvalues[nearest] - z).norm();
                let others = (0..4)
                    .filter(|&j| j != nearest)
                    .map(|j| (w[0].eigenvalues[j] - z).norm())
                    .fold(f64::INFINITY, f64::min);
                // Only where the branch is unambiguous.
                if gap * 4.0 < others {
                    assert_eq!(
                        w[0].modes[nearest], w[1].modes[i],
                        "label jumps between v = {} and {}",
                        w[0].speed, w[1].speed
                    );
                }
            }
        }
    }
}

/// The generated characteristic coefficients are det(M s² + v C1 s + g K0
/// + v² K2) of the generated matrices, at arbitrary s and v.
#[test]
fn characteristic_is_the_determinant() {
    for (n, p) in RandomBicycles::new(Space::Extreme, 31)
        .take(500)
        .map(Bicycle::from)
        .enumerate()
    {
        let k = p.canonical();
        let (s, v) = (-3.0 + 0.013 * n as f64, 0.5 + 0.021 * n as f64);
        let e = k.m * (s * s) + k.c1 * (v * s) + k.k0 * p.parameters.g + k.k2 * (v * v);
        let det = e.determinant();
        let a = p.characteristic_at(v);
        let poly = a.iter().rev().fold(0.0, |acc, &c| acc * s + c);
        let scale: f64 = a
            .iter()
            .enumerate()
            .map(|(i, c)| (c * s.powi(i as i32)).abs())
            .sum();
        assert!((det - poly).abs() <= 1e-12 * scale, "{det} vs {poly}");
    }
}

#[test]
fn capsize_closed_form_is_a_root_of_a0() {
    for p in RandomBicycles::new(Space::Typical, 41)
        .take(500)
        .map(Bicycle::from)
    {
        if let Some(v_c) = p.capsize_speed() {
            let a = p.characteristic_at(v_c);
            let a_rest = p.characteristic_at(0.0)[0].abs();
            assert!(a[0].abs() <= 1e-10 * a_rest.max(1.0), "a0(v_c) = {}", a[0]);
        }
    }
}

/// Double roots that Newton's method cannot refine to one ulp (its
/// iterates cycle at the rounding floor) or that sit among roots of a
/// discriminant with a tiny leading coefficient are still found. The true
/// speeds are from a 50-digit evaluation .
#[test]
fn double_roots_at_the_rounding_floor_are_kept() {
    let mut zero_trail = whipple::Parameters::benchmark();
    zero_trail.c = 0.0;
    let mut no_gyro = whipple::Parameters::benchmark();
    no_gyro.i_ryy = 1e-15;
    no_gyro.i_fyy = 1e-15;
    let browser =
        Bicycle::from_path(data("bicycleparameters/repository/BrowserBenchmark.txt")).unwrap();
    for (p, v_d, digits) in [
        (zero_trail, 0.0333785, 1e-6),
        (no_gyro, 0.85874, 1e-5),
        (browser.parameters, 0.516531, 1e-6),
    ] {
        let found = Bicycle::from(p).double_roots();
        println!("{found:?}");
        let lowest = found
            .first()
            .unwrap_or_else(|| panic!("v_d ≈ {v_d} m/s lost"));
        assert!(
            (lowest.speed - v_d).abs() <= digits * v_d,
            "v_d = {} m/s, want {v_d}",
            lowest.speed
        );
    }
}

/// The capsize speed at every gyroscopic scale: a02 (the denominator of
/// v_c²) is linear in the wheels' I_yy, so scaling both by k scales v_c²
/// by 1/k exactly. The entry form K0_φφ K2_δδ − K0_φδ K2_φδ cancelled
/// m_T z_T S_A in floating point: 1e-9 off at k = 1e-6, 2e-5 at 1e-10,
/// and ±2e16 instead of "none" at k = 0.
#[test]
fn capsize_speed_at_every_gyroscopic_scale() {
    use whipple::Parameters;
    use whipple::closed_forms::capsize_speed_squared;
    for p in std::iter::once(Parameters::benchmark())
        .chain(RandomBicycles::new(Space::Extreme, 31).take(200))
    {
        let v2 = capsize_speed_squared(&p);
        // The denominator's two terms, m_T z_T S_F sin λ and S_T S_A, may
        // cancel for a particular bicycle; that genuine loss scales the
        // tolerance (it is 1 where they do not).
        let q = whipple::Intermediates::new(&p);
        let (t1, t2) = (q.m_t * q.z_t * q.s_f * q.sin_lambda, q.s_t * q.s_a);
        let condition = (t1.abs() + t2.abs()) / (t1 + t2).abs();
        for k in [1e-3, 1e-6, 1e-10, 1e-20, 1e-100, 1e-300] {
            let mut q = p;
            (q.i_ryy, q.i_fyy) = (p.i_ryy * k, p.i_fyy * k);
            let scaled = capsize_speed_squared(&q) * k;
            assert!(
                (scaled - v2).abs() <= 1e-13 * condition * v2.abs(),
                "k = {k}: {scaled} vs {v2} (condition {condition:.1})"
            );
        }
        let mut q = p;
        (q.i_ryy, q.i_fyy) = (0.0, 0.0);
        assert!(capsize_speed_squared(&q).is_nan());
        assert_eq!(Bicycle::from(q).capsize_speed(), None);
    }
}

/// Beyond everyday speeds: a range stable at every higher speed is
/// (v, ∞); eigenvalues stay finite at any speed; the weave crossing of a
/// bicycle with wheels of I_yy = 1e-20 at 1.4e10 m/s is found (there the
/// small pair is 1e-7 against roots of 1e10).
#[test]
fn unbounded_ranges_and_huge_speeds() {
    let above = Bicycle::from_path(data("stable-above.yml")).unwrap();
    let ranges = above.stable_speeds(f64::INFINITY);
    assert_eq!(ranges.len(), 1, "{ranges:?}");
    assert!((ranges[0].low - 2.7463550092652036).abs() < 1e-12 && !ranges[0].is_bounded());
    assert_eq!(
        above.stable_speeds(5.0),
        vec![whipple::SpeedRange {
            low: ranges[0].low,
            high: 5.0
        }]
    );
    let benchmark = Bicycle::benchmark();
    assert_eq!(
        benchmark.stable_speeds(f64::INFINITY),
        benchmark.stable_speeds(1e300)
    );
    for v in [1e100, 1e153, 1e200, 1e300] {
        for (z, _) in benchmark.modes(v) {
            assert!(z.re.is_finite() && z.im.is_finite(), "v = {v}: {z}");
        }
    }
    let mut p = whipple::Parameters::benchmark();
    (p.i_ryy, p.i_fyy) = (1e-20, 1e-20);
    let tiny = Bicycle::from(p);
    let v_w = tiny.weave_speed().expect("a weave speed");
    assert!((1.4e10..1.5e10).contains(&v_w), "{v_w}");
    assert_eq!(
        tiny.stable_speeds(f64::INFINITY).first().map(|r| r.low),
        Some(v_w)
    );
}

/// The two-mass skate of Kooijman et al. (Science 2011), BicycleParameters'
/// `TmsBenchmark.txt`: point masses, wheels of radius 0 with no mass and
/// I_yy = 0. It is read as it is, its matrices are the limit r → 0 (the
/// careful transcription of Appendix A at a radius so small that only
/// S = I_yy / r = 0 is left of it), and its self-stable range is where the
/// eigenvalues of that independent state matrix, from nalgebra's
/// eigen-solver, all have negative real parts.
#[test]
fn the_two_mass_skate_is_read_and_its_self_stable_range_found() {
    use nalgebra::{Matrix2, Matrix4};
    let skate = Bicycle::from_path(data("bicycleparameters/repository/TmsBenchmark.txt"))
        .expect("the skate reads");
    let p = skate.parameters;
    assert_eq!((p.r_r, p.r_f, p.i_ryy, p.i_fyy), (0.0, 0.0, 0.0, 0.0));
    // Nothing moves with the radius the closed forms are evaluated at.
    for r in [1e-3, 0.35, 7.0] {
        let mut q = p;
        (q.r_r, q.r_f) = (r, r);
        assert_eq!(q.canonical(), skate.canonical(), "r = {r}");
    }
    let mut tiny = p;
    (tiny.r_r, tiny.r_f) = (1e-200, 1e-200);
    let k = whipple_tests::careful::canonical::<f64>(&tiny);
    let [m, c1, k0, k2] = k.map(|e| Matrix2::new(e[0], e[1], e[2], e[3]));
    let m_inv = m.try_inverse().expect("M is regular");
    let worst = |v: f64| {
        let mut a = Matrix4::zeros();
        a.fixed_view_mut::<2, 2>(0, 2)
            .copy_from(&Matrix2::identity());
        a.fixed_view_mut::<2, 2>(2, 0)
            .copy_from(&(-m_inv * (k0 * p.g + k2 * (v * v))));
        a.fixed_view_mut::<2, 2>(2, 2).copy_from(&(-m_inv * c1 * v));
        a.complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    // Bisect each change of stability on a fine scan of 0–20 m/s.
    let mut edges = Vec::new();
    let speeds: Vec<f64> = (0..=2000).map(|i| i as f64 * 0.01).collect();
    for w in speeds.windows(2) {
        let (mut lo, mut hi) = (w[0], w[1]);
        if (worst(lo) < 0.0) != (worst(hi) < 0.0) {
            let below = worst(lo) < 0.0;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if (worst(mid) < 0.0) == below {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            edges.push(0.5 * (lo + hi));
        }
    }
    let ranges = skate.stable_speeds(20.0);
    println!("the two-mass skate: stable {ranges:?}, reference edges {edges:?}");
    assert_eq!(ranges.len(), 1, "{ranges:?}");
    assert_eq!(edges.len(), 1, "the reference's edges {edges:?}");
    close(
        ranges[0].low,
        edges[0],
        1e-9,
        "the skate's lowest stable speed",
    );
    assert_eq!(ranges[0].high, 20.0);
    assert!(worst(ranges[0].low + 0.5) < 0.0 && worst(19.99) < 0.0);
    // No gyroscopic coefficient, and no derivative through S = I_yy / r.
    assert!(matches!(
        skate.weave_speed_gradient(),
        Err(whipple::Undifferentiable::SkateWheel)
    ));
}
