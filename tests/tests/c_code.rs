//! The generated C compiles cleanly and agrees with the Rust closed forms.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use tempfile::TempDir;

use whipple_generated::{Parameters, closed_forms};
use whipple_tests::{
    RandomBicycles, STRICT_C, Space, batch_bicycles, generated_c_object, relative_difference,
    workspace_root,
};

const TOLERANCE: f64 = 1e-14;

const BICYCLES: usize = 10_000;

/// A fresh scratch directory, removed when it is dropped.
fn scratch() -> TempDir {
    tempfile::tempdir().expect("a temporary directory")
}

/// Runs a compiler and fails with its full output if it does not succeed.
fn compile(program: &str, args: &[&str]) {
    let out = Command::new(program)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
    let talk = format!(
        "{program} {}\n{}{}",
        args.join(" "),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    println!("{talk}");
    assert!(out.status.success(), "compilation failed:\n{talk}");
}

/// `cc` with the strict flags in front of `args`.
fn cc(args: &[&str]) {
    let all: Vec<&str> = STRICT_C.iter().chain(args).copied().collect();
    compile("cc", &all);
}

/// The C driver, built once for every test of this binary, linked with
/// the shared object of the generated C.
fn driver() -> &'static Path {
    static DRIVER: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    DRIVER.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("c_code");
        std::fs::create_dir_all(&dir).expect("a directory for the driver");
        let exe = dir.join("driver");
        let root = workspace_root();
        cc(&[
            "-O2",
            "-I",
            root.join("generated/c").to_str().unwrap(),
            root.join("tests/c/driver.c").to_str().unwrap(),
            object().to_str().unwrap(),
            "-lm",
            "-o",
            exe.to_str().unwrap(),
        ]);
        exe
    })
}

/// The generated C compiled with the strict flags at -O2, shared with the
/// workspace's other C tests.
fn object() -> PathBuf {
    generated_c_object(Path::new(env!("CARGO_TARGET_TMPDIR")))
}

fn numbers(text: &str) -> Vec<f64> {
    text.split_whitespace()
        .map(|t| t.parse().expect("a number"))
        .collect()
}

#[test]
fn c_matches_rust_on_random_bicycles() {
    let exe = driver();
    let bicycles: Vec<Parameters> = RandomBicycles::new(Space::Typical, 1)
        .take(BICYCLES / 2)
        .chain(RandomBicycles::new(Space::Extreme, 2).take(BICYCLES / 2))
        .chain([Parameters::benchmark()])
        .collect();
    let lines = run_driver(exe, &[], &bicycles);
    assert_eq!(lines.len(), bicycles.len());
    let mut worst = 0.0f64;
    for (p, line) in bicycles.iter().zip(lines) {
        let c = numbers(&line);
        let rust: Vec<f64> = closed_forms::canonical(p).into_iter().flatten().collect();
        for (k, &r) in rust.iter().enumerate() {
            worst = worst.max(relative_difference(c[k], r));
            // The per-entry functions compute exactly what whipple_canonical does.
            assert_eq!(c[16 + k].to_bits(), c[k].to_bits(), "entry {k}");
        }
        worst = worst.max(relative_difference(c[32], p.forward_inertia()));
        let a: Vec<f64> = closed_forms::characteristic(p)
            .into_iter()
            .flatten()
            .collect();
        for (k, &r) in a.iter().enumerate() {
            worst = worst.max(relative_difference(c[33 + k], r));
        }
        worst = worst.max(relative_difference(
            c[58],
            closed_forms::capsize_speed_squared(p),
        ));
        match closed_forms::capsize_speed(p) {
            Some(v) => {
                assert_eq!(c[59], 1.0, "C finds no capsize speed, Rust {v}");
                worst = worst.max(relative_difference(c[60], v));
            }
            None => assert_eq!((c[59], c[60]), (0.0, -1.0), "C finds a capsize speed"),
        }
    }
    println!(
        "C vs Rust on {} bicycles: max relative difference {worst:.3e}",
        bicycles.len()
    );
    assert!(worst <= TOLERANCE, "C and Rust differ by {worst:e}");
}

#[test]
fn c_batch_is_one_at_a_time_bit_for_bit() {
    let exe = driver();
    let bicycles = batch_bicycles();
    let one = run_driver(exe, &[], &bicycles);
    let batch = run_driver(exe, &["batch"], &bicycles);
    assert_eq!(batch.len(), bicycles.len());
    for (k, (one, batch)) in one.iter().zip(&batch).enumerate() {
        let (one, batch) = (numbers(one), numbers(batch));
        let one: Vec<f64> = one[..16].iter().chain(&one[33..58]).copied().collect();
        for (i, (a, b)) in one.iter().zip(&batch).enumerate() {
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                "bicycle {k}, number {i}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn c_gradients_match_rust() {
    let exe = driver();
    let bicycles: Vec<Parameters> = RandomBicycles::new(Space::Typical, 13)
        .take(200)
        .chain(RandomBicycles::new(Space::Extreme, 14).take(200))
        .chain([Parameters::benchmark()])
        .collect();
    let lines = run_driver(exe, &["gradient"], &bicycles);
    assert_eq!(lines.len(), bicycles.len());
    let mut worst = 0.0f64;
    for (p, line) in bicycles.iter().zip(lines) {
        let c = numbers(&line);
        let rust: Vec<f64> = closed_forms::canonical_gradient(p)
            .0
            .iter()
            .flatten()
            .flatten()
            .chain(
                closed_forms::characteristic_gradient(p)
                    .0
                    .iter()
                    .flatten()
                    .flatten(),
            )
            .copied()
            .collect();
        assert_eq!(c.len(), rust.len());
        for (a, b) in c.iter().zip(&rust) {
            worst = worst.max(relative_difference(*a, *b));
        }
    }
    assert!(
        worst <= TOLERANCE,
        "C and Rust gradients differ by {worst:e}"
    );
}

#[test]
fn c_benchmark_is_table_1() {
    let exe = driver();
    let out = Command::new(exe).arg("benchmark").output().unwrap();
    assert!(out.status.success());
    let lines: Vec<Vec<f64>> = std::str::from_utf8(&out.stdout)
        .unwrap()
        .lines()
        .map(numbers)
        .collect();
    assert_eq!(lines.len(), 2, "by value and through a pointer");
    for c in lines {
        assert_eq!(c, Parameters::benchmark().to_array());
    }
}

/// Runs the driver with `args`, one bicycle per input line (the fields in
/// struct order, which is FIELDS order), and returns its output lines.
fn run_driver(exe: &Path, args: &[&str], bicycles: &[Parameters]) -> Vec<String> {
    let mut input = String::new();
    for p in bicycles {
        for v in p.to_array() {
            input += &format!("{v:e} ");
        }
        input += "\n";
    }
    run_driver_on(exe, args, input)
}

/// Runs the driver with `args` on `input` and returns its output lines.
fn run_driver_on(exe: &Path, args: &[&str], input: String) -> Vec<String> {
    let mut child = Command::new(exe)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    // Feed stdin from another thread while stdout is drained here.
    let mut stdin = child.stdin.take().unwrap();
    let feeder = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let out = child.wait_with_output().unwrap();
    feeder.join().unwrap().unwrap();
    assert!(out.status.success(), "driver {args:?} failed");
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(String::from)
        .collect()
}

/// whipple_validate says what Bicycle::validate says, word for word and
/// number for number: every rule broken (one at a time, and within and
/// beyond measurement noise), valid random bicycles, and the edges.
#[test]
fn c_validation_matches_rust() {
    use whipple::Bicycle;
    let exe = driver();
    let b = Parameters::benchmark();
    let mut cases: Vec<Parameters> = vec![b];
    let mut edit = |f: &dyn Fn(&mut Parameters)| {
        let mut p = b;
        f(&mut p);
        cases.push(p);
    };
    edit(&|p| p.w = 0.0);
    edit(&|p| p.g = -9.81);
    edit(&|p| p.r_r = 0.0);
    edit(&|p| p.r_f = -0.35);
    edit(&|p| p.m_b = -85.0);
    edit(&|p| p.m_h = -1e-300);
    edit(&|p| (p.m_r, p.m_b, p.m_h, p.m_f) = (0.0, 0.0, 0.0, 0.0));
    edit(&|p| p.lambda = 1.6);
    edit(&|p| p.lambda = -std::f64::consts::FRAC_PI_2);
    edit(&|p| p.z_b = 0.9);
    edit(&|p| p.z_h = 0.0);
    edit(&|p| p.i_bxz = 6.0);
    edit(&|p| p.i_hzz = -0.00708);
    edit(&|p| p.i_byy = 30.0);
    edit(&|p| p.i_byy = 12.3); // 2.5 % over I_1 + I_3 = 12: a warning
    edit(&|p| p.i_byy = 12.9); // 7.5 % over: an error
    edit(&|p| p.i_hyy = 0.0675); // the front frame, 2.3 % over: a warning
    edit(&|p| p.i_ryy = 0.122); // 1.2 % over 2 I_xx: a warning
    edit(&|p| p.i_fyy = 0.3);
    edit(&|p| p.i_rxx = -0.0603);
    edit(&|p| p.c = f64::NAN);
    edit(&|p| p.i_bxx = f64::INFINITY);
    edit(&|p| p.x_h = 1e-15);
    edit(&|p| p.m_h = 1e300);
    edit(&|p| {
        (p.m_h, p.m_f, p.i_fxx, p.i_fyy) = (0.0, 0.0, 0.0, 0.0);
        (p.i_hxx, p.i_hyy, p.i_hzz, p.i_hxz) = (0.0, 0.0, 0.0, 0.0);
    });
    cases.extend(RandomBicycles::new(Space::Extreme, 5).take(500));
    let lines = run_driver(exe, &["validate"], &cases);
    assert_eq!(lines.len(), cases.len());
    let mut seen = [0usize; 3];
    for (p, line) in cases.iter().zip(&lines) {
        let (status, message) = line.split_once('\t').unwrap();
        let want = match Bicycle::from(*p).validate() {
            Err(e) => ("2".to_string(), e.to_string()),
            Ok(w) if !w.is_empty() => ("1".to_string(), w[0].to_string()),
            Ok(_) => ("0".to_string(), String::new()),
        };
        assert_eq!(
            (status, message),
            (want.0.as_str(), want.1.as_str()),
            "{p:?}"
        );
        seen[status.parse::<usize>().unwrap()] += 1;
    }
    println!("valid, warned, invalid: {seen:?}");
    assert!(seen.iter().all(|&n| n >= 3), "{seen:?}");
}

#[test]
fn header_works_from_cplusplus() {
    let dir = scratch();
    let dir = dir.path();
    let root = workspace_root();
    let c = root.join("generated/c");
    let obj = object();
    let exe = dir.join("cxx");
    compile(
        "c++",
        &[
            "-std=c++11",
            "-pedantic",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-I",
            c.to_str().unwrap(),
            root.join("tests/c/cplusplus.cpp").to_str().unwrap(),
            obj.to_str().unwrap(),
            "-lm",
            "-o",
            exe.to_str().unwrap(),
        ],
    );
    assert!(Command::new(&exe).status().unwrap().success());
}

#[test]
fn every_exported_symbol_is_prefixed() {
    let obj = object();
    let out = Command::new("nm")
        .args(["-g", "--defined-only"])
        .arg(obj)
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let names: Vec<&str> = text
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2))
        .collect();
    assert!(names.len() >= 20, "{names:?}");
    for name in names {
        assert!(
            name.starts_with("whipple_"),
            "exported C symbol without prefix: {name}"
        );
    }
}

/// The C transfer numerators, controllability resultant and state space
/// agree with the Rust ones.
#[test]
fn c_control_matches_rust() {
    use whipple::Bicycle;
    let exe = driver();
    let bicycles: Vec<Parameters> = RandomBicycles::new(Space::Extreme, 9)
        .take(300)
        .chain([Parameters::benchmark()])
        .collect();
    let lines = run_driver(exe, &["control"], &bicycles);
    assert_eq!(lines.len(), bicycles.len());
    let mut worst = 0.0f64;
    for (p, line) in bicycles.iter().zip(&lines) {
        let c = numbers(line);
        let n: Vec<f64> = closed_forms::transfer_numerators(p)
            .into_iter()
            .flatten()
            .flatten()
            .collect();
        let r = closed_forms::steer_controllability(p);
        let (a, b) = Bicycle::from(*p).state_space(3.0).unwrap();
        let a: Vec<f64> = (0..4)
            .flat_map(|i| (0..4).map(move |j| (i, j)))
            .map(|(i, j)| a[(i, j)])
            .collect();
        let b: Vec<f64> = (0..4)
            .flat_map(|i| (0..2).map(move |j| (i, j)))
            .map(|(i, j)| b[(i, j)])
            .collect();
        let rust: Vec<f64> = n.into_iter().chain(r).chain(a).chain(b).collect();
        assert_eq!(c.len(), rust.len());
        for (x, y) in c.iter().zip(&rust) {
            worst = worst.max(relative_difference(*x, *y));
        }
    }
    println!("C vs Rust control forms: {worst:.2e}");
    assert!(worst <= 1e-12, "{worst:e}");
}

/// whipple_state_rate, whipple_energy, whipple_front_contact,
/// whipple_pitch, whipple_reduced_jacobian and whipple_equilibrium agree with the Rust closed
/// forms to 1e-13 relative (the Jacobian's entries relative to their
/// row's largest) on random bicycles at random large-angle states with
/// torques.
#[test]
fn c_nonlinear_matches_rust() {
    use rand::{Rng, SeedableRng};
    use whipple_generated::nonlinear as eom;
    let exe = driver();
    let mut rng = rand::rngs::SmallRng::seed_from_u64(51);
    let mut cases = Vec::new();
    for p in RandomBicycles::new(Space::Typical, 52)
        .take(150)
        .chain(RandomBicycles::new(Space::Extreme, 53).take(150))
        .chain([Parameters::benchmark()])
    {
        let phi = rng.random_range(-0.8..0.8);
        let delta = rng.random_range(-0.5..0.5);
        let Some(theta_b) = eom::pitch(&p, phi, delta, 0.0) else {
            continue;
        };
        let state = [
            rng.random_range(-5.0..5.0),
            rng.random_range(-5.0..5.0),
            rng.random_range(-3.0..3.0),
            phi,
            theta_b,
            delta,
            rng.random_range(-10.0..10.0),
            rng.random_range(-10.0..10.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(-30.0..0.0),
        ];
        let torques = [
            rng.random_range(-5.0..5.0),
            rng.random_range(-5.0..5.0),
            rng.random_range(-5.0..5.0),
        ];
        cases.push((p, state, torques));
    }
    assert!(cases.len() >= 280, "{} cases", cases.len());
    let mut input = String::new();
    for (p, state, torques) in &cases {
        for v in p.to_array().iter().chain(state).chain(torques) {
            input += &format!("{v:.17e} ");
        }
        input += "\n";
    }
    let lines: Vec<Vec<f64>> = run_driver_on(exe, &["nonlinear"], input)
        .iter()
        .map(|l| numbers(l))
        .collect();
    assert_eq!(lines.len(), cases.len());
    let mut worst = 0.0f64;
    for ((p, state, torques), c) in cases.iter().zip(&lines) {
        let rate = eom::state_rate(p, state, torques);
        let front = eom::front_contact(p, state[3], state[4], state[5]);
        let theta_b = eom::pitch(p, state[3], state[5], 0.0).expect("pitch");
        let jacobian = eom::reduced_jacobian(p, state, torques);
        let rust: Vec<f64> = rate
            .iter()
            .copied()
            .chain([eom::energy(p, state), front.height])
            .chain(front.slope)
            .chain([theta_b])
            .chain(jacobian.iter().flatten().copied())
            .chain(eom::equilibrium(p, state))
            .collect();
        assert_eq!(c.len(), rust.len());
        for (k, (a, b)) in c.iter().zip(&rust).enumerate() {
            let d = match k {
                // The height is 0 to rounding: compare it absolutely.
                12 => (a - b).abs() / p.w,
                k if k >= 42 => relative_difference(*a, *b),
                k if k >= 17 => {
                    let row = &jacobian[(k - 17) / 5];
                    let scale = row.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    (a - b).abs() / scale.max(f64::MIN_POSITIVE)
                }
                _ => relative_difference(*a, *b),
            };
            worst = worst.max(d);
        }
    }
    assert!(worst <= 1e-13, "C and Rust nonlinear differ by {worst:e}");
}

/// whipple_principal_to_benchmark and whipple_principal_jacobian compute
/// what the Rust crate's Principal::to_benchmark and
/// to_benchmark_jacobian do.
#[test]
fn c_principal_matches_rust() {
    use whipple_generated::Principal;
    let exe = driver();
    let sets: Vec<Principal> = whipple_tests::principal::RandomPrincipal::new(9)
        .take(500)
        .collect();
    let mut input = String::new();
    for p in &sets {
        for v in p.to_array() {
            input += &format!("{v:e} ");
        }
        input += "\n";
    }
    let lines = run_driver_on(exe, &["principal"], input);
    assert_eq!(lines.len(), sets.len());
    let mut worst = 0.0f64;
    for (p, line) in sets.iter().zip(lines) {
        let c = numbers(&line);
        let b = p.to_benchmark().to_array();
        let j = p.to_benchmark_jacobian();
        let rust = b.iter().chain(j.iter().flatten());
        for (k, (x, y)) in c.iter().zip(rust).enumerate() {
            let d = relative_difference(*x, *y);
            worst = worst.max(d);
            assert!(d <= TOLERANCE, "output {k}: C {x} vs Rust {y}");
        }
    }
    println!("C vs Rust, principal conversion: max relative difference {worst:.3e}");
}

/// whipple_rider_lean_canonical computes what the Rust crate's
/// RiderLean::canonical does, on random bicycles with random upper bodies.
#[test]
fn c_rider_lean_matches_rust() {
    use rand::{Rng, SeedableRng};
    use whipple_generated::RiderLean;
    let exe = driver();
    let mut rng = rand::rngs::SmallRng::seed_from_u64(31);
    let models: Vec<RiderLean> = RandomBicycles::new(Space::Extreme, 32)
        .take(500)
        .map(|bicycle| {
            let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
            RiderLean {
                bicycle,
                m_g: r(0.0, 100.0),
                x_g: r(-0.5, 1.0),
                z_g: r(-2.0, -0.5),
                i_gxx: r(0.1, 5.0),
                i_gyy: r(0.1, 5.0),
                i_gzz: r(0.1, 5.0),
                i_gxz: r(-0.5, 0.5),
                x_j: r(-0.3, 0.3),
                z_j: r(-1.2, -0.3),
                k_r: r(0.0, 500.0),
                c_r: r(0.0, 100.0),
            }
        })
        .collect();
    let mut input = String::new();
    for m in &models {
        let rider = [
            m.m_g, m.x_g, m.z_g, m.i_gxx, m.i_gyy, m.i_gzz, m.i_gxz, m.x_j, m.z_j, m.k_r, m.c_r,
        ];
        for v in m.bicycle.to_array().iter().chain(&rider) {
            input += &format!("{v:e} ");
        }
        input += "\n";
    }
    let lines = run_driver_on(exe, &["rider_lean"], input);
    assert_eq!(lines.len(), models.len());
    let mut worst = 0.0f64;
    for (m, line) in models.iter().zip(lines) {
        let c = numbers(&line);
        let k = m.canonical();
        let rust = [k.m, k.c1, k.c0, k.k0, k.k2, k.ks];
        for (i, matrix) in rust.iter().enumerate() {
            // Row-major, against each matrix's largest entry (cancellation
            // makes the small ones differ in their last digits).
            let scale = matrix.iter().fold(1e-300f64, |s, x| s.max(x.abs()));
            for r in 0..3 {
                for col in 0..3 {
                    let d = (c[9 * i + 3 * r + col] - matrix[(r, col)]).abs() / scale;
                    worst = worst.max(d);
                    assert!(
                        d <= 1e-13,
                        "matrix {i} ({r}, {col}): C {} vs Rust {}",
                        c[9 * i + 3 * r + col],
                        matrix[(r, col)]
                    );
                }
            }
        }
    }
    println!(
        "C vs Rust, the leaning rider: max difference {worst:.3e} of each matrix's largest entry"
    );
}

/// whipple_rider_lean_state_rate and whipple_rider_lean_energy compute what
/// the Rust crate's RiderLean::state_rate and energy do, at random
/// large-angle states (the pitch on the constraint) of random leaning
/// riders.
#[test]
fn c_rider_lean_nonlinear_matches_rust() {
    use rand::{Rng, SeedableRng};
    use whipple_generated::{RIDER_LEAN_STATE_LEN, RiderLean};
    let exe = driver();
    let mut rng = rand::rngs::SmallRng::seed_from_u64(33);
    let mut cases = Vec::new();
    for bicycle in RandomBicycles::new(Space::Typical, 34).take(300) {
        let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
        let model = RiderLean {
            bicycle,
            m_g: r(10.0, 60.0),
            x_g: r(-0.2, 0.6),
            z_g: r(-1.6, -0.9),
            i_gxx: r(0.5, 3.0),
            i_gyy: r(0.5, 3.0),
            i_gzz: r(0.2, 1.5),
            i_gxz: r(-0.3, 0.3),
            x_j: r(-0.2, 0.3),
            z_j: r(-1.0, -0.5),
            k_r: r(0.0, 300.0),
            c_r: r(0.0, 60.0),
        };
        let (phi, delta) = (r(-0.6, 0.6), r(-0.6, 0.6));
        let Some(theta_b) = whipple_generated::nonlinear::pitch(&bicycle, phi, delta, 0.0) else {
            continue;
        };
        let mut state = [0.0; RIDER_LEAN_STATE_LEN];
        for (k, x) in state.iter_mut().enumerate() {
            *x = r(-1.0, 1.0) * if k < 3 { 5.0 } else { 1.0 };
        }
        state[3] = phi;
        state[4] = theta_b;
        state[5] = delta;
        state[11] = -r(1.0, 8.0) / bicycle.r_r;
        let torques = [r(-5.0, 5.0), r(-5.0, 5.0), r(-5.0, 5.0), r(-5.0, 5.0)];
        cases.push((model, state, torques));
    }
    let mut input = String::new();
    for (m, state, torques) in &cases {
        let rider = [
            m.m_g, m.x_g, m.z_g, m.i_gxx, m.i_gyy, m.i_gzz, m.i_gxz, m.x_j, m.z_j, m.k_r, m.c_r,
        ];
        for v in m
            .bicycle
            .to_array()
            .iter()
            .chain(&rider)
            .chain(state)
            .chain(torques)
        {
            input += &format!("{v:e} ");
        }
        input += "\n";
    }
    let lines = run_driver_on(exe, &["rider_nonlinear"], input);
    assert_eq!(lines.len(), cases.len());
    assert!(cases.len() > 200, "{}", cases.len());
    let mut worst = 0.0f64;
    for ((m, state, torques), line) in cases.iter().zip(lines) {
        let c = numbers(&line);
        let rust = m.state_rate(state, torques);
        let scale = rust.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        for (k, (x, y)) in c.iter().zip(&rust).enumerate() {
            let d = (x - y).abs() / scale;
            worst = worst.max(d);
            assert!(d <= 1e-11, "rate {k}: C {x} vs Rust {y}");
        }
        let e = m.energy(state);
        let d = (c[13] - e).abs() / e.abs().max(1.0);
        worst = worst.max(d);
        assert!(d <= 1e-11, "energy: C {} vs Rust {e}", c[13]);
    }
    println!("C vs Rust, the leaning rider's nonlinear equations: max difference {worst:.3e}");
}
