//! The nonlinear equations of motion against independent references: the
//! published large-angle benchmark of Basu-Mandal et al. (2007), the
//! paper's Figure 4, the linearized equations (by finite differences of
//! the nonlinear ones), conservation of energy, the constraints, mirror
//! symmetry, and random and measured bicycles.

use nalgebra::{DMatrix, DVector, Matrix4};
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use whipple::files::Validation;
use whipple::nonlinear::{Ending, FALLING, Options, State};
use whipple::{Bicycle, Parameters};
use whipple_generated::nonlinear as eom;
use whipple_tests::{RandomBicycles, Space, data, relative_difference};

/// Every BicycleParameters bicycle shipped in the test data (the riders'
/// files, which are not bicycles, left out).
fn measured() -> Vec<Bicycle> {
    let dir = data("bicycleparameters/repository");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .expect("the test data")
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .into_string()
                .expect("UTF-8")
        })
        .filter(|n| n.ends_with("Benchmark.txt") && !n.starts_with("Jason"))
        .collect();
    names.sort();
    assert!(names.len() >= 10, "{names:?}");
    // Files with bodies the Whipple model does not have (Rigid's rider G)
    // are refused by the reader; the rest are the bicycles.
    let bicycles: Vec<Bicycle> = names
        .iter()
        .filter_map(|n| Bicycle::from_path_with(dir.join(n), Validation::WarnOnly).ok())
        .collect();
    assert!(bicycles.len() >= 10, "{} bicycles", bicycles.len());
    // The nonlinear state needs wheels (v = −θ̇_R r_R): Tms, the two-mass
    // skate, has none.
    bicycles
        .into_iter()
        .filter(|b| b.parameters.r_r > 0.0 && b.parameters.r_f > 0.0)
        .collect()
}

fn on_ground(bike: &Bicycle, phi: f64, delta: f64, phi_dot: f64, delta_dot: f64, v: f64) -> State {
    State {
        phi,
        delta,
        theta_b: bike.pitch(phi, delta).expect("a pitch"),
        phi_dot,
        delta_dot,
        ..bike.upright(v)
    }
}

/// Basu-Mandal, Chatterjee & Papadopoulos (2007), "Hands-free circular
/// motions of a benchmark bicycle", Proc. R. Soc. A 463, Table 1: the
/// benchmark bicycle at a large-angle state (lean 35.6°), and the rates
/// and accelerations their two independent derivations agree on to 12–14
/// significant digits. Their coordinates, converted (as DynamicistToolKit
/// does): lean = π/2 − ψ, pitch = π − φ, steer = −ψ_f, yaw = −θ, wheel
/// angles −β; their z is up and their x backward.
#[test]
fn basu_mandal_large_angle_state() {
    let p = Parameters::benchmark();
    let pi = std::f64::consts::PI;
    let phi = pi / 2.0 - 0.9501292851472;
    let delta = -0.2311385135743;
    let theta_b = eom::pitch(&p, phi, delta, 0.0).expect("pitch");
    // Their pitch is given to 14 digits: φ = 3.1257073014894.
    assert!(
        (theta_b - (pi - 3.1257073014894)).abs() < 1e-13,
        "θ_B = {theta_b}"
    );
    let state = [
        0.0,
        0.0,
        0.0,
        phi,
        theta_b,
        delta,
        0.0,
        0.0,
        -0.6068425835418,
        -0.4859824687093,
        -8.9129896614890,
    ];
    let rate = eom::state_rate(&p, &state, &[0.0; 3]);
    // Their inputs are rounded to 13 digits: half a unit of the last digit
    // of the lean, steer and the three speeds moves our results by up to
    // Σ |∂result/∂input| · 5e-14 (up to 1e-12 for δ̈), by central
    // differences on the constraint.
    let inputs = [3usize, 5, 8, 9, 10];
    let at = |i: usize, e: f64| {
        let mut s = state;
        s[i] += e;
        s[4] = eom::pitch(&p, s[3], s[5], 0.0).expect("pitch");
        eom::state_rate(&p, &s, &[0.0; 3])
    };
    let h = 1e-6;
    let mut rounding = [0.0f64; 11];
    for i in inputs {
        let (plus, minus) = (at(i, h), at(i, -h));
        let half_unit = 0.5 * 10f64.powi(state[i].abs().log10().floor() as i32 - 12);
        for k in 0..11 {
            rounding[k] += ((plus[k] - minus[k]) / (2.0 * h)).abs() * half_unit;
        }
    }
    // (what, index, ours, theirs, digits they give)
    let expected = [
        // ẋ_P from their ẋ, ẏ of the wheel centre and its lean rate.
        ("ẋ_P", 0, 2.6703213326046784f64, 13),
        ("ψ̇", 2, -0.7830033527065, 13),
        ("θ̇_B", 4, 0.0119185528069, 12),
        ("θ̇_F", 7, -8.0133620584155, 14),
        ("φ̈", 8, 7.8555281128244, 14),
        ("δ̈", 9, 4.6198904039403, 14),
        ("θ̈_R", 10, -1.8472554144217, 14),
    ];
    for (what, k, theirs, digits) in expected {
        let unit = 10f64.powi(theirs.abs().log10().floor() as i32 - (digits - 1));
        let ours = rate[k];
        let allowed = unit + rounding[k];
        assert!(
            (ours - theirs).abs() <= allowed,
            "{what}: {ours} against Basu-Mandal's {theirs} ({digits} digits, allowed {allowed:e})"
        );
        println!(
            "{what}: {ours:.16} against {theirs} (off by {:.1e}, allowed {allowed:.1e})",
            (ours - theirs).abs()
        );
    }
    // No sideways slip: with ψ = 0, P moves along x.
    assert!(rate[1].abs() < 1e-15, "ẏ_P = {}", rate[1]);
}

/// Zero crossings of φ̇ from positive to negative, linearly interpolated.
fn downward_crossings(run: &whipple::nonlinear::Trajectory) -> Vec<f64> {
    run.samples
        .windows(2)
        .filter_map(|w| {
            let (a, b) = (w[0].state.phi_dot, w[1].state.phi_dot);
            (a > 0.0 && b <= 0.0).then(|| w[0].t + (w[1].t - w[0].t) * a / (a - b))
        })
        .collect()
}

/// The angular frequencies (1/s, real and imaginary parts) of the four
/// modes that best explain uniformly sampled `x` (Prony's method: the
/// order-4 linear prediction x[n] = Σ c_k x[n−k] fitted by least squares,
/// the roots of its characteristic polynomial z_k = exp(s_k dt)).
fn prony(x: &[f64], dt: f64) -> Vec<(f64, f64)> {
    let n = x.len() - 4;
    let a = DMatrix::from_fn(n, 4, |i, j| x[i + 3 - j]);
    let b = DVector::from_fn(n, |i, _| x[i + 4]);
    let c = a.svd(true, true).solve(&b, 1e-14).expect("least squares");
    let companion = Matrix4::new(
        c[0], c[1], c[2], c[3], 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0,
    );
    companion
        .complex_eigenvalues()
        .iter()
        .map(|z| {
            let s = z.ln() / dt;
            (s.re, s.im)
        })
        .collect()
}

/// The paper's Figure 4: from upright at 4.6 m/s with φ̇ = 0.5 rad/s the
/// weave dies out, the forward speed rises by about 0.022 m/s, and the lean
/// oscillates with a period of about 1.60 s; with φ̇ = 0.05 rad/s the
/// period is the linear weave's at 4.6 m/s to four digits.
#[test]
fn figure_4() {
    let bike = Bicycle::benchmark();
    let v0 = 4.6;
    let start = State {
        phi_dot: 0.5,
        ..bike.upright(v0)
    };
    let run = bike
        .simulate(start, [0.0; 3], 5.0, &Options::default())
        .expect("a run");
    assert_eq!(run.ending, Ending::Completed);
    assert_eq!(run.samples.len(), 501);
    let last = run.samples.last().expect("samples");
    assert!((last.t - 5.0).abs() < 1e-9);
    let dv = last.speed - v0;
    assert!((dv - 0.022).abs() <= 0.002, "v rose by {dv} m/s");
    assert!(last.state.phi_dot.abs() < 0.07, "{:?}", last.state);
    let crossings = downward_crossings(&run);
    assert!(crossings.len() >= 3, "{crossings:?}");
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    assert!((period - 1.60).abs() <= 0.02, "period {period} s");
    assert!(
        run.energy_drift <= 1e-9,
        "energy drift {:e}",
        run.energy_drift
    );
    assert!(run.max_residual <= 1e-10, "residual {:e}", run.max_residual);

    // Small amplitude: the linear weave period, to four digits.
    let weave = bike
        .eigenvalues(v0)
        .iter()
        .map(|e| e.im.abs())
        .fold(0.0, f64::max);
    let linear = 2.0 * std::f64::consts::PI / weave;
    let small = bike
        .simulate(
            State {
                phi_dot: 0.05,
                ..bike.upright(v0)
            },
            [0.0; 3],
            5.0,
            &Options::default(),
        )
        .expect("a run");
    let rates: Vec<f64> = small.samples.iter().map(|s| s.state.phi_dot).collect();
    let omega = prony(&rates, 0.01)
        .iter()
        .map(|m| m.1.abs())
        .fold(0.0, f64::max);
    let nonlinear = 2.0 * std::f64::consts::PI / omega;
    // Within 0.05 % of the linear period (1.62198 against 1.62237 s).
    assert!(
        (nonlinear - linear).abs() <= 5e-4 * linear,
        "period {nonlinear} s against the linear {linear} s"
    );
    assert!(
        (linear - 1.622).abs() < 5e-4,
        "linear weave period {linear}"
    );
    assert!(small.energy_drift <= 1e-9 && small.max_residual <= 1e-10);
}

/// Upright straight running at any speed is an equilibrium: no lean,
/// steer or forward acceleration, no yaw, P moving straight ahead at v,
/// the front wheel rolling at −v / r_F.
#[test]
fn straight_running_is_an_equilibrium() {
    let bicycles: Vec<Bicycle> = RandomBicycles::new(Space::Extreme, 5)
        .take(200)
        .map(Bicycle::from)
        .chain(measured())
        .chain([Bicycle::benchmark()])
        .collect();
    for bike in &bicycles {
        for v in [0.0, 0.5, 4.6, 20.0] {
            let r = bike.state_rate(&bike.upright(v), [0.0; 3]);
            let p = &bike.parameters;
            let scale = 1.0 + v * v;
            for (what, x) in [
                ("φ̈", r.phi_dot),
                ("δ̈", r.delta_dot),
                ("θ̈_R", r.theta_r_dot),
                ("ψ̇", r.psi),
                ("ẏ_P", r.y_p),
                ("θ̇_B", r.theta_b),
            ] {
                assert!(x.abs() <= 1e-12 * scale, "{what} = {x} at v = {v}: {p:?}");
            }
            assert!(relative_difference(r.x_p, v) <= 1e-14, "ẋ_P = {}", r.x_p);
            assert!(relative_difference(r.theta_f, -v / p.r_f) <= 1e-13);
            assert!(relative_difference(r.theta_r, -v / p.r_r) <= 1e-15);
        }
    }
}

/// The nonlinear equations, linearized numerically about upright straight
/// running (central differences in φ, δ, φ̇, δ̇, θ_B kept on the
/// constraint), give the state matrix of the linear equations from the
/// closed forms, on random, extreme and measured bicycles.
#[test]
fn finite_difference_linearization_is_the_linear_model() {
    let bicycles: Vec<Bicycle> = RandomBicycles::new(Space::Typical, 21)
        .take(60)
        .chain(RandomBicycles::new(Space::Extreme, 22).take(60))
        .map(Bicycle::from)
        .chain(measured())
        .chain([Bicycle::benchmark()])
        .collect();
    let mut worst = 0.0f64;
    for bike in &bicycles {
        for v in [1.0, 5.0] {
            let k = bike.canonical();
            let m_inv = k.m.try_inverse().expect("M invertible");
            let g = bike.parameters.g;
            let stiffness = -m_inv * (k.k0 * g + k.k2 * v * v);
            let damping = -m_inv * (k.c1 * v);
            // Columns φ, δ, φ̇, δ̇ of (φ̈, δ̈).
            let scale = bike.parameters.w;
            let h = 1e-5;
            for j in 0..4 {
                let at = |e: f64| {
                    let mut x = [0.0; 4];
                    x[j] = e;
                    let s = on_ground(bike, x[0], x[1], x[2], x[3], v);
                    let r = bike.state_rate(&s, [0.0; 3]);
                    [r.phi_dot, r.delta_dot]
                };
                let (plus, minus) = (at(h), at(-h));
                for i in 0..2 {
                    let numeric = (plus[i] - minus[i]) / (2.0 * h);
                    let exact = if j < 2 {
                        stiffness[(i, j)]
                    } else {
                        damping[(i, j - 2)]
                    };
                    let size = stiffness.abs().max() + damping.abs().max() + 1.0 / scale;
                    worst = worst.max((numeric - exact).abs() / size);
                }
            }
        }
    }
    assert!(worst <= 1e-7, "worst relative difference {worst:e}");
}

/// A random large-angle start: lean up to 45°, steer up to 30°, rates up to
/// 1 rad/s, speed 1–8 m/s (scaled to the bicycle's size).
fn random_start(bike: &Bicycle, rng: &mut SmallRng) -> Option<State> {
    let phi = rng.random_range(-std::f64::consts::FRAC_PI_4..std::f64::consts::FRAC_PI_4);
    let delta = rng.random_range(-std::f64::consts::FRAC_PI_6..std::f64::consts::FRAC_PI_6);
    let size = (bike.parameters.w / 1.02).sqrt();
    let theta_b = bike.pitch(phi, delta).ok()?;
    Some(State {
        phi,
        delta,
        theta_b,
        phi_dot: rng.random_range(-1.0..1.0) / size,
        delta_dot: rng.random_range(-1.0..1.0) / size,
        ..bike.upright(rng.random_range(1.0..8.0) * size)
    })
}

/// Energy is conserved (no torques, no slip) from large-angle starts on
/// random bicycles, the front wheel stays on the ground, and the front
/// contact's height does not change at the state's rates.
#[test]
fn energy_is_conserved_from_large_angles() {
    let mut rng = SmallRng::seed_from_u64(31);
    let bicycles: Vec<Bicycle> = RandomBicycles::new(Space::Typical, 32)
        .take(40)
        .chain(RandomBicycles::new(Space::Extreme, 33).take(40))
        .map(Bicycle::from)
        .chain(measured())
        .collect();
    let (mut runs, mut no_pitch) = (0, 0);
    for bike in &bicycles {
        let Some(start) = random_start(bike, &mut rng) else {
            no_pitch += 1;
            continue;
        };
        // The constraint's derivative vanishes at the state's rates.
        let r = bike.state_rate(&start, [0.0; 3]);
        let c = eom::front_contact(&bike.parameters, start.phi, start.theta_b, start.delta);
        let dz = c.slope[0] * r.phi + c.slope[1] * r.theta_b + c.slope[2] * r.delta;
        let rates = r.phi.abs() + r.delta.abs() + r.theta_b.abs();
        assert!(dz.abs() <= 1e-12 * rates * bike.parameters.w, "ż_Q = {dz}");
        let duration = 2.0 * (bike.parameters.w / 1.02).sqrt();
        let run = match bike.simulate(start, [0.0; 3], duration, &Options::default()) {
            Ok(run) => run,
            Err(e) => panic!("{e}: {start:?} on {:?}", bike.parameters),
        };
        assert!(
            run.energy_drift <= 1e-9,
            "energy drift {:e} ({:?}) from {start:?} on {:?}",
            run.energy_drift,
            run.ending,
            bike.parameters
        );
        assert!(run.max_residual <= 1e-10, "residual {:e}", run.max_residual);
        runs += 1;
    }
    assert!(
        no_pitch <= bicycles.len() / 10,
        "{no_pitch} starts had no pitch"
    );
    assert!(runs >= 80, "{runs} runs");
}

/// The mirror image of a state moves as the mirror image: lean, steer,
/// yaw and lateral position change sign, the rest does not.
#[test]
fn mirror_symmetry() {
    let mut rng = SmallRng::seed_from_u64(41);
    for p in RandomBicycles::new(Space::Extreme, 42).take(100) {
        let bike = Bicycle::from(p);
        let Some(s) = random_start(&bike, &mut rng) else {
            continue;
        };
        let s = State { psi: 0.3, ..s };
        let mirror = State {
            y_p: -s.y_p,
            psi: -s.psi,
            phi: -s.phi,
            delta: -s.delta,
            phi_dot: -s.phi_dot,
            delta_dot: -s.delta_dot,
            ..s
        };
        assert!((bike.pitch(-s.phi, -s.delta).expect("pitch") - s.theta_b).abs() < 1e-14);
        let torques = [0.2, -0.1, 0.3];
        let a = bike.state_rate(&s, torques);
        let b = bike.state_rate(&mirror, [-torques[0], -torques[1], torques[2]]);
        let flip = [1.0, -1.0, -1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0, -1.0, 1.0];
        for ((x, y), f) in a.to_array().iter().zip(b.to_array()).zip(flip) {
            assert!(
                (x - f * y).abs() <= 1e-12 * (1.0 + x.abs()),
                "{a:?} against {b:?}"
            );
        }
        assert!(relative_difference(bike.energy(&s), bike.energy(&mirror)) < 1e-14);
    }
}

/// The torques do work at the rates of their coordinates: with constant
/// torques, E(t) − E(0) = ∫ T_φ φ̇ + T_δ δ̇ + T_θR θ̇_R dt (checked by the
/// trapezoidal rule on a fine output grid).
#[test]
fn torques_do_work() {
    let bike = Bicycle::benchmark();
    let start = State {
        phi_dot: 0.3,
        ..bike.upright(5.0)
    };
    let torques = [0.4, -0.2, -1.5];
    let options = Options {
        step: 1e-4,
        ..Options::default()
    };
    let run = bike.simulate(start, torques, 1.0, &options).expect("a run");
    let power =
        |s: &State| torques[0] * s.phi_dot + torques[1] * s.delta_dot + torques[2] * s.theta_r_dot;
    let work: f64 = run
        .samples
        .windows(2)
        .map(|w| 0.5 * (w[1].t - w[0].t) * (power(&w[0].state) + power(&w[1].state)))
        .sum();
    let last = run.samples.last().expect("samples");
    let gained = last.energy - run.samples[0].energy;
    assert!(
        (gained - work).abs() <= 1e-6 * work.abs(),
        "energy gained {gained} against work {work}"
    );
}

/// What no bicycle can do is refused with a reason, never integrated.
#[test]
fn bad_starts_are_refused() {
    let bike = Bicycle::benchmark();
    let o = Options::default();
    let upright = bike.upright(5.0);
    for (start, torques, duration, needle) in [
        (
            State {
                phi: f64::NAN,
                ..upright
            },
            [0.0; 3],
            1.0,
            "phi is not a finite",
        ),
        (
            upright,
            [0.0, f64::INFINITY, 0.0],
            1.0,
            "T_delta is not a finite",
        ),
        (upright, [0.0; 3], f64::NAN, "duration"),
        // θ_B > 0 raises the front.
        (
            State {
                theta_b: 0.01,
                ..upright
            },
            [0.0; 3],
            1.0,
            "above the ground",
        ),
        (
            State {
                theta_b: -0.01,
                ..upright
            },
            [0.0; 3],
            1.0,
            "below the ground",
        ),
        (
            State {
                phi: 1.6,
                ..upright
            },
            [0.0; 3],
            1.0,
            "on the ground",
        ),
    ] {
        let e = bike.simulate(start, torques, duration, &o).unwrap_err();
        assert!(e.to_string().contains(needle), "{e}");
    }
    assert!(bike.pitch(f64::NAN, 0.0).is_err());
}

/// A bicycle that falls is stopped where it lies on the ground or where
/// the front wheel turns across the line of the contacts, with the
/// trajectory up to there.
#[test]
fn falls_stop_with_a_reason() {
    let bike = Bicycle::benchmark();
    let start = State {
        phi_dot: 0.5,
        ..bike.upright(1.0)
    };
    let run = bike
        .simulate(start, [0.0; 3], 10.0, &Options::default())
        .expect("a run");
    match run.ending {
        Ending::Fell { t, lean } => assert!(t > 0.3 && t < 2.0 && lean.abs() > FALLING, "{t}"),
        other => panic!("the benchmark bicycle at 1 m/s falls, not {other:?}"),
    }
    assert!(run.energy_drift <= 1e-9, "{:e}", run.energy_drift);
}

/// A run that stops where the equations turn singular while the bicycle
/// leans beyond 30° and further still has fallen: the benchmark from a
/// lean of 0.1 rad at 2 m/s lies down within 2.4 s (φ = −1.47 rad there),
/// and is reported so, not as a singularity.
#[test]
fn a_bicycle_that_falls_is_said_to_fall() {
    let bike = Bicycle::benchmark();
    let start = State {
        phi: 0.1,
        theta_b: bike.pitch(0.1, 0.0).unwrap(),
        ..bike.upright(2.0)
    };
    let options = Options {
        step: 0.1,
        ..Options::default()
    };
    let run = bike
        .simulate(start, [0.0; 3], 5.0, &options)
        .expect("a run");
    match run.ending {
        Ending::Fell { t, lean } => {
            assert!((2.0..2.6).contains(&t), "t = {t}");
            assert!(lean < -FALLING, "lean = {lean}");
        }
        other => panic!("it fell, but the run says {other:?}"),
    }
    // A steer torque that turns the front wheel across the bicycle's path
    // while it barely leans: singular, not a fall.
    let run = bike
        .simulate(bike.upright(0.5), [0.0, 5.0, 0.0], 3.0, &options)
        .expect("a run");
    match run.ending {
        Ending::Singular { t } => assert!(t < 1.0, "t = {t}"),
        other => panic!("the front wheel turned across: {other:?}"),
    }
    let last = run.samples.last().unwrap().state;
    assert!(last.phi.abs() < FALLING && last.delta > 1.0, "{last:?}");
    // An upright run that completes says so.
    let run = bike
        .simulate(bike.upright(5.0), [0.0; 3], 1.0, &Options::default())
        .unwrap();
    assert_eq!(run.ending, Ending::Completed);
}

/// The pitch is the root of the front contact's height nearest 0: no sign
/// change lies between 0 and it (scanned on 2000 points), and it puts the
/// front wheel on the ground; a lean that lays the rear wheel down has
/// none.
#[test]
fn the_pitch_is_the_root_nearest_zero() {
    let mut rng = SmallRng::seed_from_u64(61);
    let mut checked = 0;
    for p in RandomBicycles::new(Space::Extreme, 62).take(300) {
        let bike = Bicycle::from(p);
        let phi = rng.random_range(-1.4..1.4);
        let delta = rng.random_range(-1.5..1.5);
        let Ok(theta) = bike.pitch(phi, delta) else {
            continue;
        };
        let z = |t: f64| eom::front_contact(&p, phi, t, delta).height;
        assert!(z(theta).abs() <= 1e-12 * p.w, "z_Q = {}", z(theta));
        let z0 = z(0.0);
        for k in 1..2000 {
            let t = theta * k as f64 / 2000.0 * (1.0 - 1e-9);
            assert!(
                z(t).signum() == z0.signum() || z(t) == 0.0,
                "a root between 0 and θ_B = {theta} near {t} (φ = {phi}, δ = {delta})"
            );
        }
        checked += 1;
    }
    assert!(checked >= 250, "{checked}");
    let bike = Bicycle::benchmark();
    assert!(bike.pitch(1.6, 0.0).is_err());
    assert!(bike.pitch(-std::f64::consts::FRAC_PI_2, 0.0).is_err());
    assert!(bike.pitch(0.0, f64::INFINITY).is_err());
}
