//! The emitted leaning-rider closed forms (`whipple_generated::RiderLean`)
//! against BicycleParameters' MooreRiderLean2012Model, the linear
//! equations extracted from the code of Moore's 2012 dissertation (numbers
//! only), on its one published set, Jason on the Browser: its state matrix
//! reduced to roll, steer and rider lean at seven speeds, without and with
//! passive lean stiffness and damping (`tests/reference/mooreriderlean2012.py`
//! wrote the file), Moore's parameters put in the model's terms by the
//! library's conversion (`whipple::files::rider_lean_from_moore2012`).

use whipple_generated::{Parameters, RiderLean};
use whipple_tests::workspace_root;

/// The model of one of the file's parameter sets, by the library's
/// conversion of Moore's parameters.
fn from_moore(p: &serde_json::Value) -> RiderLean {
    let values =
        whipple::files::RIDER_LEAN_NAMES.map(|k| p[k].as_f64().unwrap_or_else(|| panic!("no {k}")));
    whipple::files::rider_lean_from_moore2012(&values).expect("a leaning-rider bicycle")
}

#[test]
fn the_leaning_rider_matches_bicycleparameters() {
    let path = workspace_root().join("tests/reference/mooreriderlean2012-browserjason.json");
    let text = std::fs::read_to_string(&path).expect("the reference file");
    let reference: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let mut worst = 0.0f64;
    for case in reference["cases"].as_array().expect("cases") {
        let model = from_moore(&case["parameters"]);
        let k = model.canonical();
        let g = model.bicycle.g;
        let inverse = k.m.try_inverse().expect("M is regular");
        for (i, v) in case["speeds"].as_array().unwrap().iter().enumerate() {
            let v = v.as_f64().unwrap();
            let stiffness = -inverse * (k.k0 * g + k.k2 * (v * v) + k.ks);
            let damping = -inverse * (k.c1 * v + k.c0);
            let theirs = &case["reduced_state_matrices"][i];
            for row in 0..3 {
                for col in 0..3 {
                    let pairs = [
                        (stiffness[(row, col)], &theirs[3 + row][col]),
                        (damping[(row, col)], &theirs[3 + row][3 + col]),
                    ];
                    for (ours, want) in pairs {
                        let want = want.as_f64().unwrap();
                        let d = (ours - want).abs() / want.abs().max(1.0);
                        worst = worst.max(d);
                        assert!(
                            d < 1e-9,
                            "v = {v}, row {row}, column {col}: {ours} vs {want}"
                        );
                    }
                }
            }
        }
    }
    println!("the leaning rider against BicycleParameters: worst {worst:.1e}");
}

#[test]
fn locked_the_leaning_rider_is_the_whipple_of_the_lumped_frames() {
    // Numerically, on the same bicycle: B and G combined into one rear
    // frame, the Whipple's closed forms give the lean–steer block.
    let path = workspace_root().join("tests/reference/mooreriderlean2012-browserjason.json");
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let model = from_moore(&reference["cases"][1]["parameters"]);
    let (b, m) = (model.bicycle, model.m_g + model.bicycle.m_b);
    let (x, z) = (
        (b.m_b * b.x_b + model.m_g * model.x_g) / m,
        (b.m_b * b.z_b + model.m_g * model.z_g) / m,
    );
    let moved = |mass: f64, dx: f64, dz: f64| {
        (
            mass * dz * dz,
            mass * (dx * dx + dz * dz),
            mass * dx * dx,
            -mass * dx * dz,
        )
    };
    let (bx, by, bz, bxz) = moved(b.m_b, b.x_b - x, b.z_b - z);
    let (gx, gy, gz, gxz) = moved(model.m_g, model.x_g - x, model.z_g - z);
    let lumped = Parameters {
        m_b: m,
        x_b: x,
        z_b: z,
        i_bxx: b.i_bxx + model.i_gxx + bx + gx,
        i_byy: b.i_byy + model.i_gyy + by + gy,
        i_bzz: b.i_bzz + model.i_gzz + bz + gz,
        i_bxz: b.i_bxz + model.i_gxz + bxz + gxz,
        ..b
    };
    let (k, w) = (model.canonical(), lumped.canonical());
    for (ours, whipple) in [(k.m, w.m), (k.c1, w.c1), (k.k0, w.k0), (k.k2, w.k2)] {
        for i in 0..2 {
            for j in 0..2 {
                let d = (ours[(i, j)] - whipple[(i, j)]).abs() / whipple[(i, j)].abs().max(1.0);
                assert!(
                    d < 1e-12,
                    "({i}, {j}): {} vs {}",
                    ours[(i, j)],
                    whipple[(i, j)]
                );
            }
        }
    }
}

#[test]
fn leaning_rider_files_are_read_and_analysed() {
    use whipple::Validation;
    let path = whipple_tests::data("mooreriderlean2012-browserjason.yml");
    let file = whipple::files::read_rider_lean(&path, Validation::Strict)
        .expect("BicycleParameters' to_yaml");
    assert_eq!((file.model.k_r, file.model.c_r), (128.0, 50.0));
    let model = whipple::LinearModel::from(&file.model);
    let ranges = model.stable_speeds(f64::INFINITY).unwrap();
    assert_eq!(ranges.len(), 1, "{ranges:?}");
    // A Whipple reader refuses it, naming a key only it has.
    let e = whipple::Bicycle::from_path(&path).unwrap_err();
    assert_eq!(e.kind, whipple::ErrorKind::Unsupported, "{e}");
    assert!(e.to_string().contains("leaning-rider"), "{e}");
    // Bad sets: the key and the rule.
    let text = std::fs::read_to_string(&path).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (from, to, key, rule) in [
        ("  mg: 48.816\n", "  mg: -1\n", "mg", "must not be negative"),
        ("  k9: 128.0\n", "", "k9", "missing"),
        (
            "  rr: 0.340958858855\n",
            "  rr: 0.340958858855\n  IBxx: 1\n",
            "IBxx",
            "not a parameter",
        ),
        (
            "  d2: 0.4338396131640938\n",
            "  d2: 0.0\n  d3: 0.0\n",
            "d3",
            "given twice",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        let bad = dir.path().join(format!("bad-{key}.yml"));
        std::fs::write(&bad, text.replacen(from, to, 1)).unwrap();
        let e = whipple::files::read_rider_lean(&bad, Validation::Strict).unwrap_err();
        assert_eq!(e.parameter.as_deref(), Some(key), "{e}");
        assert!(
            e.to_string().contains(rule) && e.to_string().contains("bad-"),
            "{e}"
        );
    }
}

/// Upright straight running at speed `v` in the nonlinear state.
fn upright(model: &RiderLean, v: f64) -> [f64; whipple_generated::RIDER_LEAN_STATE_LEN] {
    let mut s = [0.0; whipple_generated::RIDER_LEAN_STATE_LEN];
    s[11] = -v / model.bicycle.r_r;
    s
}

/// The state with lean `phi`, steer `delta`, rider lean `phi_r` and the
/// rates `rates` (φ̇, δ̇, φ̇_r) at speed `v`, its pitch on the constraint.
fn state_at(
    model: &RiderLean,
    v: f64,
    [phi, delta, phi_r]: [f64; 3],
    rates: [f64; 3],
) -> [f64; whipple_generated::RIDER_LEAN_STATE_LEN] {
    let mut s = upright(model, v);
    s[3] = phi;
    s[5] = delta;
    s[8] = phi_r;
    s[4] = whipple_generated::nonlinear::pitch(&model.bicycle, phi, delta, 0.0).expect("a pitch");
    s[9] = rates[0];
    s[10] = rates[1];
    s[12] = rates[2];
    s
}

/// The emitted nonlinear equations, linearized numerically about upright
/// straight running (central differences, the pitch kept on the
/// constraint), are the linear closed forms' state matrix, on Jason on the
/// Browser and perturbed bicycles; and upright straight running is an
/// equilibrium.
#[test]
fn the_nonlinear_equations_linearize_to_the_closed_forms() {
    let path = workspace_root().join("tests/reference/mooreriderlean2012-browserjason.json");
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let base = from_moore(&reference["cases"][1]["parameters"]);
    let mut models = vec![base];
    for (k, scale) in [0.7, 1.3].into_iter().enumerate() {
        let mut m = base;
        m.m_g *= scale;
        m.z_g *= 2.0 - scale;
        m.i_gxz += 0.3 * (k as f64 + 1.0);
        m.k_r *= scale;
        m.c_r *= 2.0 - scale;
        models.push(m);
    }
    let mut worst = 0.0f64;
    for model in &models {
        for v in [1.0, 4.0, 7.5] {
            let rate = model.state_rate(&upright(model, v), &[0.0; 4]);
            assert!(rate[9..].iter().all(|x| x.abs() < 1e-12), "{rate:?}");
            let linear = whipple::LinearModel::from(model);
            let (a, _) = linear.state_space(v).unwrap();
            // Columns: (φ, δ, φ_r, φ̇, δ̇, φ̇_r); rows: their rates.
            let h = 1e-6;
            for col in 0..6 {
                let mut plus = [[0.0; 3]; 2];
                plus[col / 3][col % 3] = h;
                let mut minus = plus;
                minus[col / 3][col % 3] = -h;
                let f =
                    |d: [[f64; 3]; 2]| model.state_rate(&state_at(model, v, d[0], d[1]), &[0.0; 4]);
                let (up, down) = (f(plus), f(minus));
                for (row, k) in [3, 5, 8, 9, 10, 12].into_iter().enumerate() {
                    let numeric = (up[k] - down[k]) / (2.0 * h);
                    let exact = a[(row, col)];
                    let d = (numeric - exact).abs() / exact.abs().max(1.0);
                    worst = worst.max(d);
                    assert!(
                        d < 1e-6,
                        "v = {v}, row {row}, column {col}: {numeric} vs {exact}"
                    );
                }
            }
        }
    }
    println!("the leaning rider's nonlinear equations, linearized numerically: worst {worst:.1e}");
}

/// Without damping or torques the energy (kinetic, gravitational and the
/// joint spring's) is conserved along a large-angle motion (RK4, a fine
/// step, the pitch carried by its own rate).
#[test]
fn the_nonlinear_equations_conserve_energy() {
    let path = workspace_root().join("tests/reference/mooreriderlean2012-browserjason.json");
    let reference: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let mut model = from_moore(&reference["cases"][1]["parameters"]);
    model.c_r = 0.0;
    let mut s = state_at(&model, 5.0, [0.2, 0.05, -0.3], [0.4, -0.8, 1.0]);
    let e0 = model.energy(&s);
    let dt = 5e-4;
    let add = |a: &[f64; 13], b: &[f64; 13], k: f64| -> [f64; 13] {
        std::array::from_fn(|i| a[i] + k * b[i])
    };
    let mut drift = 0.0f64;
    for _ in 0..2000 {
        let f = |x: &[f64; 13]| model.state_rate(x, &[0.0; 4]);
        let k1 = f(&s);
        let k2 = f(&add(&s, &k1, dt / 2.0));
        let k3 = f(&add(&s, &k2, dt / 2.0));
        let k4 = f(&add(&s, &k3, dt));
        s = std::array::from_fn(|i| s[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        drift = drift.max(((model.energy(&s) - e0) / e0).abs());
    }
    println!(
        "the leaning rider over 1 s: energy drift {drift:.1e}, lean {:.3} rad",
        s[3]
    );
    assert!(s.iter().all(|x| x.is_finite()));
    assert!(drift < 1e-8, "energy drift {drift:e}");
    // And with the damper the energy falls.
    model.c_r = 50.0;
    let mut s2 = state_at(&model, 5.0, [0.2, 0.05, -0.3], [0.4, -0.8, 1.0]);
    let e1 = model.energy(&s2);
    for _ in 0..200 {
        let f = |x: &[f64; 13]| model.state_rate(x, &[0.0; 4]);
        let k1 = f(&s2);
        let k2 = f(&add(&s2, &k1, dt / 2.0));
        let k3 = f(&add(&s2, &k2, dt / 2.0));
        let k4 = f(&add(&s2, &k3, dt));
        s2 =
            std::array::from_fn(|i| s2[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    assert!(model.energy(&s2) < e1, "the damper dissipates");
}

/// A small perturbation of upright straight running, simulated with the
/// nonlinear equations (`whipple::nonlinear::simulate_rider_lean`), moves
/// as the linear closed forms say (their state matrix's exponential),
/// inside the stable range and outside it.
#[test]
fn a_small_simulated_motion_follows_the_linear_closed_forms() {
    use whipple::nonlinear::{Options, RiderLeanState, simulate_rider_lean};
    let path = whipple_tests::data("mooreriderlean2012-browserjason.yml");
    let file = whipple::files::read_rider_lean(&path, whipple::Validation::Strict).unwrap();
    let rider = file.model;
    let linear = whipple::LinearModel::from(&rider);
    for v in [5.5, 3.0] {
        let eps = 1e-5;
        let start = RiderLeanState {
            phi_dot: eps,
            phi_r_dot: -0.5 * eps,
            theta_r_dot: -v / rider.bicycle.r_r,
            ..RiderLeanState::default()
        };
        let options = Options {
            step: 0.5,
            ..Options::default()
        };
        let run = simulate_rider_lean(&rider, start, [0.0; 4], 2.0, &options, &()).unwrap();
        assert_eq!(run.ending, whipple::nonlinear::Ending::Completed);
        assert!(run.max_residual < 1e-12, "{}", run.max_residual);
        let (a, _) = linear.state_space(v).unwrap();
        let x0 = nalgebra::DVector::from_vec(vec![0.0, 0.0, 0.0, eps, 0.0, -0.5 * eps]);
        for sample in &run.samples[1..] {
            let x = (&a * sample.t).exp() * &x0;
            let s = &sample.state;
            let nonlinear = [s.phi, s.delta, s.phi_r, s.phi_dot, s.delta_dot, s.phi_r_dot];
            let scale = x.amax().max(eps);
            for (k, (n, l)) in nonlinear.iter().zip(x.iter()).enumerate() {
                assert!(
                    (n - l).abs() <= 1e-3 * scale,
                    "v = {v}, t = {}, coordinate {k}: nonlinear {n} vs linear {l}",
                    sample.t
                );
            }
        }
    }
}
