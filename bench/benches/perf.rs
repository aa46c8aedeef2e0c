//! Speed of the generated code, each figure beside its anchor measured in
//! the same run (this machine is shared: absolute times drift, ratios
//! hold). Run: `cargo bench -p whipple-bench --bench perf`, or name the
//! sections to run: `cargo bench -p whipple-bench --bench perf -- canonical
//! nonlinear` (the sections: canonical, c, analysis, sensitivity, control,
//! nonlinear, turns, capi, study, atlas).

use std::hint::black_box;
use std::time::Instant;

use rayon::prelude::*;
use whipple::generated::ParameterLanes;
use whipple::generated::lanes::LANES;
use whipple::{Bicycle, Input, Output, Parameters, closed_forms};
use whipple_bench::anchors::{
    bisection_speeds, direct_response, dopri5_figure_4, faddeev_leverrier, nalgebra_eigenvalues,
    state_matrix,
};
use whipple_bench::timing::{human, interleaved, per_call, ratio_row, row};
use whipple_tests::{RandomBicycles, Space, appendix_a, careful};

/// A section of the benchmark, run on the pool of typical bicycles.
type Section = fn(&[Parameters]);

/// The sections, in the order they run, by name.
const SECTIONS: [(&str, Section); 10] = [
    ("canonical", canonical),
    ("c", c),
    ("analysis", analysis),
    ("sensitivity", sensitivity),
    ("control", control),
    ("nonlinear", nonlinear),
    ("turns", turns),
    ("capi", capi),
    ("study", study),
    ("atlas", atlas_rows),
];

fn main() {
    // cargo passes `--bench`; every other argument names a section.
    let chosen: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    if let Some(unknown) = chosen
        .iter()
        .find(|a| !SECTIONS.iter().any(|(name, _)| name == a))
    {
        let names: Vec<&str> = SECTIONS.iter().map(|(name, _)| *name).collect();
        eprintln!(
            "unknown section `{unknown}`; the sections are {}",
            names.join(", ")
        );
        std::process::exit(2);
    }
    let pool: Vec<Parameters> = RandomBicycles::new(Space::Typical, 1).take(1024).collect();
    println!(
        "whipple benchmarks: {} cores, pool of {} typical bicycles\n",
        rayon::current_num_threads(),
        pool.len()
    );
    for (name, section) in SECTIONS {
        if chosen.is_empty() || chosen.iter().any(|c| c == name) {
            section(&pool);
        }
    }
}

/// The C interface (`whipple-capi`) per call beside the Rust call it
/// wraps: the extern "C" functions called through their C ABI (not
/// inlined: they are another crate's, without LTO, as a C program links
/// them), with their checks, panic guard and thread-local message.
fn capi(pool: &[Parameters]) {
    use whipple_capi::*;
    let bicycles: Vec<Bicycle> = pool.iter().copied().map(Bicycle::from).collect();
    let bikes: Vec<*mut whipple_bike> = pool
        .iter()
        .map(|p| {
            let mut b = std::ptr::null_mut();
            let status = unsafe {
                whipple_bike_from_parameters(
                    p.to_array().as_ptr(),
                    WHIPPLE_BIKE_WARN_ONLY,
                    &mut b,
                    std::ptr::null_mut(),
                    0,
                )
            };
            assert_eq!(status, WHIPPLE_BIKE_OK);
            b
        })
        .collect();
    let speeds: Vec<f64> = (0..=10).map(f64::from).collect();
    let (mut re, mut im) = ([0.0; 44], [0.0; 44]);
    let n = pool.len();
    // Each pair in interleaved rounds: the Rust call first (the anchor),
    // then the C one, their ratio the median of same-round ratios.
    let (rust, r) = interleaved(
        n,
        &mut [
            &mut || {
                for b in &bicycles {
                    for &v in &speeds {
                        black_box(b.eigenvalues(v));
                    }
                }
            },
            &mut || {
                for &b in &bikes {
                    black_box(unsafe {
                        whipple_bike_eigenvalues(
                            b,
                            speeds.as_ptr(),
                            11,
                            re.as_mut_ptr(),
                            im.as_mut_ptr(),
                            44,
                        )
                    });
                }
            },
        ],
    );
    ratio_row(
        "C: eigenvalues at 11 speeds",
        r[1],
        "Bicycle::eigenvalues at the 11 speeds",
        rust,
        "—",
    );
    let mut v = 0.0;
    let (rust, r) = interleaved(
        n,
        &mut [
            &mut || {
                for b in &bicycles {
                    black_box(b.weave_speed());
                }
            },
            &mut || {
                for &b in &bikes {
                    black_box(unsafe { whipple_bike_weave_speed(b, &mut v) });
                }
            },
        ],
    );
    ratio_row("C: weave speed", r[1], "Bicycle::weave_speed", rust, "—");
    let mut ranges = [whipple_speed_range::default(); 8];
    let mut count = 0;
    let (rust, r) = interleaved(
        n,
        &mut [
            &mut || {
                for b in &bicycles {
                    black_box(b.stable_speeds(f64::INFINITY));
                }
            },
            &mut || {
                for &b in &bikes {
                    black_box(unsafe {
                        whipple_bike_stable_speeds(
                            b,
                            f64::INFINITY,
                            ranges.as_mut_ptr(),
                            8,
                            &mut count,
                        )
                    });
                }
            },
        ],
    );
    ratio_row(
        "C: stable speeds up to infinity",
        r[1],
        "Bicycle::stable_speeds(inf)",
        rust,
        "—",
    );
    let benchmark = Bicycle::benchmark();
    let mut bike = std::ptr::null_mut();
    assert_eq!(
        unsafe { whipple_bike_benchmark(&mut bike) },
        WHIPPLE_BIKE_OK
    );
    let mut turn = whipple_steady_turn::default();
    let (rust, r) = interleaved(
        1,
        &mut [
            &mut || {
                black_box(benchmark.steady_turn(5.0, 0.2).ok());
            },
            &mut || {
                black_box(unsafe { whipple_bike_steady_turn(bike, 5.0, 0.2, &mut turn) });
            },
        ],
    );
    ratio_row(
        "C: steady turn (benchmark, 5 m/s, 0.2)",
        r[1],
        "Bicycle::steady_turn",
        rust,
        "—",
    );
    let created = per_call(pool, |p| {
        let mut b = std::ptr::null_mut();
        unsafe {
            whipple_bike_from_parameters(
                p.to_array().as_ptr(),
                WHIPPLE_BIKE_WARN_ONLY,
                &mut b,
                std::ptr::null_mut(),
                0,
            );
            whipple_bike_free(b);
        }
    });
    let validated = per_call(&bicycles, |b| {
        black_box(b.validate().ok());
    });
    row(
        "C: from_parameters + free",
        created,
        "Bicycle::validate",
        validated,
        "—",
    );
    for b in bikes.into_iter().chain([bike]) {
        unsafe { whipple_bike_free(b) };
    }
    println!();
}

/// canonical() and the batch paths, and characteristic_chunks.
fn canonical(pool: &[Parameters]) {
    // canonical(): against the careful anchor (the target) and the naive
    // transcription; the batch paths against the scalar one.
    let n = pool.len();
    let lanes = ParameterLanes::chunks(pool);
    let mut chunk_out = Vec::new();
    closed_forms::canonical_chunks_into(&lanes, &mut chunk_out);
    let bit_for_bit = pool.iter().enumerate().all(|(b, p)| {
        let one = closed_forms::canonical(p);
        (0..16).all(|e| {
            one[e / 4][e % 4].to_bits() == chunk_out[b / LANES][e / 4][e % 4].0[b % LANES].to_bits()
        })
    });
    assert!(bit_for_bit, "canonical_chunks differs from canonical");
    let mut sink = [[[0.0f64; 4]; 4]; 1];
    let (careful_ns, r) = interleaved(
        n,
        &mut [
            &mut || {
                for p in pool {
                    black_box(careful::canonical::<f64>(black_box(p)));
                }
            },
            &mut || {
                for p in pool {
                    black_box(closed_forms::canonical(black_box(p)));
                }
            },
            &mut || {
                for p in pool {
                    black_box(appendix_a::canonical(black_box(p)));
                }
            },
            &mut || {
                closed_forms::canonical_chunks_into(black_box(&lanes), &mut chunk_out);
                black_box(&chunk_out);
            },
            &mut || {
                sink[0] = closed_forms::canonical_many(black_box(pool))[n - 1];
            },
            &mut || {
                for p in pool {
                    black_box(black_box(p).canonical());
                }
            },
            &mut || {
                for p in pool {
                    black_box(careful::canonical_with_reciprocals::<f64>(black_box(p)));
                }
            },
        ],
    );
    black_box(sink);
    ratio_row(
        "Parameters::canonical() (Canonical)",
        r[5] / r[6],
        "careful Appendix A, reciprocals once",
        r[6] * careful_ns,
        "≤ 0.9x",
    );
    ratio_row(
        "Parameters::canonical() (Canonical)",
        r[5],
        "careful hand-written Appendix A (honest)",
        careful_ns,
        "≤ 0.9x",
    );
    ratio_row(
        "closed_forms::canonical() (arrays)",
        r[1],
        "careful hand-written Appendix A (honest)",
        careful_ns,
        "≤ 0.9x",
    );
    ratio_row(
        "canonical() for one bicycle",
        r[1] / r[2],
        "naive transcription (tests crate)",
        r[2] * careful_ns,
        "—",
    );
    ratio_row(
        "canonical_chunks, per bicycle",
        r[3] / r[1],
        "canonical() one at a time",
        r[1] * careful_ns,
        "≤ 0.333x (≥ 3x)",
    );
    println!(
        "  chunks of {LANES} bicycles, structure of arrays in and out; the same bits as canonical() (checked)"
    );
    ratio_row(
        "canonical_many (slice of Parameters)",
        r[4] / r[1],
        "canonical() one at a time",
        r[1] * careful_ns,
        "—",
    );
    let (_, ops) = careful::Counted::count(|| careful::canonical::<careful::Counted>(&pool[0]));
    println!(
        "  careful anchor, counted by running it: {} adds, {} multiplies, {} divides, {} negations, {} calls (sin, cos)",
        ops.adds, ops.multiplies, ops.divides, ops.negations, ops.calls
    );
    let mut chunk_out = Vec::new();
    let (scalar_ns, r) = interleaved(
        n,
        &mut [
            &mut || {
                for p in pool {
                    black_box(closed_forms::characteristic(black_box(p)));
                }
            },
            &mut || {
                closed_forms::characteristic_chunks_into(black_box(&lanes), &mut chunk_out);
                black_box(&chunk_out);
            },
        ],
    );
    ratio_row(
        "characteristic_chunks, per bicycle",
        r[1],
        "characteristic() one at a time",
        scalar_ns,
        "≤ 0.333x (≥ 3x)",
    );
}

/// The C rows (needs a C compiler).
fn c(pool: &[Parameters]) {
    if let Err(e) = c_rows(pool) {
        println!("C rows skipped: {e}");
    }
}

/// Eigenvalues and the critical speeds.
fn analysis(pool: &[Parameters]) {
    let bicycles: Vec<Bicycle> = pool.iter().copied().map(Bicycle::from).collect();
    let ours = per_call(&bicycles, |b| {
        black_box(b.eigenvalues(5.0));
    });
    let anchor = per_call(pool, |p| {
        black_box(nalgebra_eigenvalues(p, 5.0));
    });
    row(
        "eigenvalues at one speed",
        ours,
        "nalgebra Schur on the 4x4 state matrix",
        anchor,
        "≤ 0.3 µs",
    );

    // Models of any order: the Whipple as n = 2, and three degrees of
    // freedom (the leaning rider's size) from the same bicycles with a
    // third coordinate coupled to the first two.
    let models: Vec<whipple::LinearModel> = bicycles.iter().map(Bicycle::linear_model).collect();
    let general = per_call(&models, |m| {
        black_box(m.eigenvalues(5.0).ok());
    });
    row(
        "LinearModel::eigenvalues at one speed, n = 2",
        general,
        "Bicycle::eigenvalues (the closed-form quartic)",
        ours,
        "—",
    );
    let three: Vec<whipple::LinearModel> = models.iter().map(with_a_third_coordinate).collect();
    let ours_three = per_call(&three, |m| {
        black_box(m.eigenvalues(5.0).ok());
    });
    row(
        "LinearModel::eigenvalues at one speed, n = 3",
        ours_three,
        "the same at n = 2",
        general,
        "≤ 2 µs (the leaning rider's)",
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
}

/// `m` with a third coordinate: a body of a tenth of the lean inertia on a
/// spring and damper, coupled to lean and steer through its inertia.
fn with_a_third_coordinate(m: &whipple::LinearModel) -> whipple::LinearModel {
    let grow = |a: &nalgebra::DMatrix<f64>, corner: f64, coupling: f64| {
        let mut out = nalgebra::DMatrix::zeros(3, 3);
        out.view_mut((0, 0), (2, 2)).copy_from(a);
        out[(2, 2)] = corner;
        out[(0, 2)] = coupling;
        out[(2, 0)] = coupling;
        out
    };
    let lean = m.m[(0, 0)];
    whipple::LinearModel {
        m: grow(&m.m, 0.1 * lean, 0.05 * lean),
        c1: grow(&m.c1, 0.0, 0.0),
        c0: grow(&m.c0, 5.0, 0.0),
        k0: grow(&m.k0, -0.1 * lean, 0.0),
        k2: grow(&m.k2, 0.0, 0.0),
        ks: grow(&m.ks, 20.0 * lean, 0.0),
        g: m.g,
    }
}

/// The speed gradients and design.
fn sensitivity(_pool: &[Parameters]) {
    let benchmark = [Bicycle::benchmark()];
    // Sensitivity: both speed gradients exactly, against central finite
    // differences over the 26 parameters with the critical-speed code.
    let fd_gradients = |b: &Bicycle| {
        let x = b.parameters.to_array();
        let mut g = [[0.0; 26]; 2];
        for j in 0..26 {
            let h = 1e-6 * x[j].abs().max(1e-3);
            let at = |d: f64| {
                let mut y = x;
                y[j] += d;
                let b = Bicycle::from(Parameters::from_array(y));
                (b.weave_speed(), b.capsize_speed())
            };
            let ((w1, c1), (w0, c0)) = (at(h), at(-h));
            g[0][j] = (w1.unwrap_or(f64::NAN) - w0.unwrap_or(f64::NAN)) / (2.0 * h);
            g[1][j] = (c1.unwrap_or(f64::NAN) - c0.unwrap_or(f64::NAN)) / (2.0 * h);
        }
        g
    };
    let ours = per_call(&benchmark, |b| {
        let _ = black_box(b.speed_gradients());
    });
    let anchor = per_call(&benchmark, |b| {
        black_box(fd_gradients(b));
    });
    row(
        "∂v_w/∂p and ∂v_c/∂p (benchmark)",
        ours,
        "central differences, 26 parameters",
        anchor,
        "≤ 10 µs, ≥ 10x",
    );
    let design_vars: Vec<whipple::design::Variable> = [
        ("c", 0.0, 0.2),
        ("lambda", 0.1, 0.5),
        ("x_h", 0.6, 1.1),
        ("z_h", -1.0, -0.5),
    ]
    .iter()
    .map(|&(n, low, high)| whipple::design::Variable {
        parameter: n.parse().expect("a parameter"),
        low,
        high,
    })
    .collect();
    let objective = whipple::design::Objective::Width { v_max: 10.0 };
    let start = Parameters::benchmark();
    let mut best = 0.0;
    let ours = per_call(&[()], |_| {
        best = whipple::design::optimize(&start, &design_vars, objective)
            .expect("a design")
            .after
            .value();
    });
    // What a user without gradients might do: a grid, 8 points a variable.
    let mut grid_best = 0.0f64;
    let anchor = per_call(&[()], |_| {
        grid_best = 0.0;
        for k in 0..8usize.pow(4) {
            let mut x = start;
            for (i, v) in design_vars.iter().enumerate() {
                let step = (k / 8usize.pow(i as u32)) % 8;
                x[v.parameter] = v.low + (v.high - v.low) * step as f64 / 7.0;
            }
            let b = Bicycle::from(x);
            let w: f64 = b.stable_speeds(10.0).iter().map(|r| r.width()).sum();
            grid_best = grid_best.max(w);
        }
    });
    row(
        "design: widest range, 4 variables",
        ours,
        "grid search, 8⁴ designs",
        anchor,
        "≤ 50 ms",
    );
    println!("  stable width: ascent {best:.4} m/s, grid {grid_best:.4} m/s");
}

/// Transfer functions and the frequency response.
fn control(pool: &[Parameters]) {
    let bicycles: Vec<Bicycle> = pool.iter().copied().map(Bicycle::from).collect();
    // Control: one transfer function, and a 1000-point frequency response.
    let ours = per_call(&bicycles, |b| {
        black_box(b.transfer_function(Input::Steer, Output::Lean, 5.0));
    });
    let anchor = per_call(pool, |p| {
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
}

/// The nonlinear state rate and Figure 4's simulation.
fn nonlinear(pool: &[Parameters]) {
    // The nonlinear equations: one state rate at random large-angle states,
    // beside the linear model's rate (its state matrix from canonical()
    // times the state), and Figure 4's 5 s simulation beside the same run
    // by a lower-order integrator.
    let states: Vec<(Parameters, [f64; 11])> = pool
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            let phi = 0.6 * ((k as f64) * 0.37).sin();
            let delta = 0.4 * ((k as f64) * 0.71).cos();
            let theta_b = whipple::generated::nonlinear::pitch(p, phi, delta, 0.0)?;
            Some((
                *p,
                [
                    0.0,
                    0.0,
                    0.1,
                    phi,
                    theta_b,
                    delta,
                    0.0,
                    0.0,
                    0.3,
                    -0.2,
                    -5.0 / p.r_r,
                ],
            ))
        })
        .collect();
    let mut rate_sink = 0.0;
    let mut linear_sink = 0.0;
    let (rate, ratios) = interleaved(
        states.len(),
        &mut [
            &mut || {
                for (p, s) in &states {
                    rate_sink += whipple::generated::nonlinear::state_rate(
                        black_box(p),
                        black_box(s),
                        &[0.0; 3],
                    )[8];
                }
            },
            &mut || {
                for (p, s) in &states {
                    let a = state_matrix(black_box(p), 5.0);
                    let x = nalgebra::Vector4::new(s[3], s[5], s[8], s[9]);
                    linear_sink += (a * x)[2];
                }
            },
        ],
    );
    black_box((rate_sink, linear_sink));
    row(
        "nonlinear state_rate()",
        rate,
        "linear model's rate A(v) x, A from canonical()",
        rate * ratios[1],
        "≤ 1 µs",
    );
    let ops = whipple::generated::nonlinear::STATE_OPERATIONS;
    println!(
        "  the state program: {} additions, {} multiplications, {} divisions, {} square root, 4 sin_cos",
        ops[0], ops[1], ops[2], ops[3]
    );
    let bike = Bicycle::benchmark();
    let start = whipple::nonlinear::State {
        phi_dot: 0.5,
        ..bike.upright(4.6)
    };
    let options = whipple::nonlinear::Options::default();
    let mut evaluations = 0;
    let figure4 = per_call(&[()], |_| {
        let run = bike
            .simulate(start, [0.0; 3], 5.0, &options)
            .expect("Figure 4 runs");
        evaluations = run.evaluations;
    });
    let mut dopri5_evaluations = 0;
    let dopri5 = per_call(&[()], |_| {
        dopri5_evaluations = dopri5_figure_4(&bike.parameters, &start.to_array(), &options);
    });
    row(
        "Figure 4: 5 s simulated (DOP853)",
        figure4,
        "the same by Dormand–Prince 5(4), same tol.",
        dopri5,
        "≤ 5 ms",
    );
    println!(
        "  right-hand sides: {evaluations} (DOP853), {dopri5_evaluations} (Dopri5); tolerances {:e} relative, {:e} absolute",
        options.relative_tolerance, options.absolute_tolerance
    );
}

/// Steady turns: one turn with its eigenvalues (the benchmark bicycle at
/// leans and speeds over the self-stable range and beyond, continued from
/// straight running), the hands-free turns at one speed, and one reduced
/// Jacobian, each beside the derived state rate (one evaluation), the
/// unit their work is counted in.
fn turns(_pool: &[Parameters]) {
    use whipple::generated::nonlinear as eom;
    let bike = Bicycle::benchmark();
    let cases: Vec<(f64, f64)> = [3.0, 4.0, 5.0, 6.0, 7.0]
        .iter()
        .flat_map(|&v| [0.05, 0.2, 0.35].map(move |phi| (v, phi)))
        .collect();
    let states: Vec<[f64; 11]> = cases
        .iter()
        .map(|&(v, phi)| {
            let t = bike.steady_turn(v, phi).expect("a turn");
            let mut s = [0.0; 11];
            s[3] = t.lean;
            s[4] = t.pitch;
            s[5] = t.steer;
            s[10] = -v / bike.parameters.r_r;
            s
        })
        .collect();
    let mut sink = 0.0;
    let mut rate_sink = 0.0;
    let mut jacobian_sink = 0.0;
    let (turn, ratios) = interleaved(
        cases.len(),
        &mut [
            &mut || {
                for &(v, phi) in &cases {
                    sink += bike
                        .steady_turn(black_box(v), black_box(phi))
                        .unwrap()
                        .steer;
                }
            },
            &mut || {
                for s in &states {
                    rate_sink +=
                        eom::state_rate(black_box(&bike.parameters), black_box(s), &[0.0; 3])[8];
                }
            },
            &mut || {
                for s in &states {
                    jacobian_sink +=
                        eom::reduced_jacobian(black_box(&bike.parameters), black_box(s), &[0.0; 3])
                            [2][0];
                }
            },
        ],
    );
    black_box((sink, rate_sink, jacobian_sink));
    let rate = turn * ratios[1];
    row(
        "steady turn + eigenvalues",
        turn,
        "one state_rate() at the turns",
        rate,
        "≤ 20 µs",
    );
    row(
        "reduced_jacobian() (derived)",
        turn * ratios[2],
        "one state_rate() at the turns",
        rate,
        "—",
    );
    let free = per_call(&[5.0], |&v| {
        black_box(bike.hands_free_turns_at_speed(v).unwrap());
    });
    row(
        "hands-free turns at 5 m/s",
        free,
        "one state_rate() at the turns",
        rate,
        "≤ 1 ms",
    );
    let at = whipple::HandsFreeAt::Speed(5.0);
    let proof = per_call(&[at], |&at| {
        black_box(bike.prove_hands_free_turns(at).unwrap());
    });
    row(
        "hands-free proof at 5 m/s",
        proof,
        "the hands-free search at 5 m/s",
        free,
        "—",
    );
    let (na, nd) = whipple::turn::HANDS_FREE_GRID;
    println!(
        "  the hands-free search: a grid of {} nodes (pitch and state rate at each), Newton from every cell where F_φ and F_δ both change sign",
        (na + 1) * (nd + 1)
    );
}

/// The parameter study on every core.
fn study(_pool: &[Parameters]) {
    println!(
        "\nparameter study: stable speed ranges below 10 m/s of N random bicycles, on every core"
    );
    // Warm the thread pool up first, so that N = 1e3 does not pay for it.
    let warm: Vec<Parameters> = RandomBicycles::new(Space::Typical, 9).take(1000).collect();
    black_box(whipple::stable_speeds_many(&warm, 10.0));
    let mut per_bicycle = Vec::new();
    for n in [1_000usize, 10_000, 100_000, 1_000_000] {
        let pool: Vec<Parameters> = RandomBicycles::new(Space::Typical, n as u64)
            .take(n)
            .collect();
        let bicycles: Vec<Bicycle> = pool.iter().copied().map(Bicycle::from).collect();
        let mut stable = 0;
        let (one_at_a_time, r) = interleaved(
            n,
            &mut [
                &mut || {
                    black_box(
                        bicycles
                            .par_iter()
                            .filter(|b| !b.stable_speeds(10.0).is_empty())
                            .count(),
                    );
                },
                &mut || {
                    stable = whipple::stable_speeds_many(black_box(&pool), 10.0)
                        .iter()
                        .filter(|r| !r.is_empty())
                        .count();
                },
            ],
        );
        per_bicycle.push(r[1] * one_at_a_time);
        println!(
            "  N = {n:>9}   stable_speeds_many {:>10} per bicycle   Bicycle::stable_speeds in par_iter {:>10}   ratio {:.3}x   {:5.1}% self-stable",
            human(r[1] * one_at_a_time),
            human(one_at_a_time),
            r[1],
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

/// The design atlas, memory flat in N.
fn atlas_rows(_pool: &[Parameters]) {
    println!(
        "\ndesign atlas: N random bicycles generated and studied in chunks of {ATLAS_CHUNK} on every core (memory flat in N)"
    );
    let mut per_bicycle = Vec::new();
    for n in [100_000usize, 1_000_000, 10_000_000] {
        let start = Instant::now();
        let (stable, width) = atlas(n);
        let t = start.elapsed().as_secs_f64();
        per_bicycle.push(t / n as f64);
        println!(
            "  N = {n:>10}   {:>8.2} s   {:>10} per bicycle   {:5.1}% self-stable, mean stable width {:.3} m/s   target for 1e7: < 30 s",
            t,
            human(t * 1e9 / n as f64),
            100.0 * stable as f64 / n as f64,
            width / n as f64
        );
    }
    let (lo, hi) = per_bicycle
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    println!(
        "  time per bicycle from N = 1e5 to 1e7 varies by {:.2}x",
        hi / lo
    );
}

/// The C rows: bench/c/canonical.c, compiled with the system's C compiler
/// at -O2 beside whipple.c and the careful anchor in C, run on `pool`.
fn c_rows(pool: &[Parameters]) -> Result<(), String> {
    let root = whipple_tests::workspace_root();
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let data = dir.path().join("bicycles.bin");
    let bytes: Vec<u8> = pool
        .iter()
        .flat_map(|p| p.to_array())
        .flat_map(f64::to_ne_bytes)
        .collect();
    std::fs::write(&data, bytes).map_err(|e| e.to_string())?;
    let exe = dir.path().join("canonical");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = std::process::Command::new(&cc)
        .args(["-std=c99", "-O2", "-I"])
        .arg(root.join("generated/c"))
        .arg(root.join("bench/c/canonical.c"))
        .arg(root.join("bench/c/careful.c"))
        .arg(root.join("generated/c/whipple.c"))
        .args(["-lm", "-o"])
        .arg(&exe)
        .status()
        .map_err(|e| format!("{cc}: {e}"))?;
    if !built.success() {
        return Err(format!("{cc} failed"));
    }
    let out = std::process::Command::new(&exe)
        .arg(&data)
        .output()
        .map_err(|e| e.to_string())?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    let v: Vec<f64> = String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .map(|x| x.parse().map_err(|_| format!("bad output `{x}`")))
        .collect::<Result<_, _>>()?;
    let [
        anchor,
        scalar,
        s_lo,
        s_hi,
        many,
        m_lo,
        m_hi,
        chunks,
        c_lo,
        c_hi,
        worst,
    ] = v[..]
    else {
        return Err("bad output".into());
    };
    ratio_row(
        "C whipple_canonical (-O2)",
        scalar,
        "careful Appendix A in C (-O2)",
        anchor,
        "≤ 0.9x",
    );
    println!(
        "  quartiles of the ratio {s_lo:.3}–{s_hi:.3}; largest relative difference {worst:.1e}"
    );
    ratio_row(
        "C whipple_canonical_many / bicycle",
        many,
        "careful Appendix A in C (-O2)",
        anchor,
        "—",
    );
    println!("  quartiles {m_lo:.3}–{m_hi:.3}");
    ratio_row(
        "C whipple_canonical_chunks / bicycle",
        chunks,
        "careful Appendix A in C (-O2)",
        anchor,
        "—",
    );
    println!(
        "  quartiles {c_lo:.3}–{c_hi:.3}; both batch paths equal whipple_canonical bit for bit (checked)"
    );
    Ok(())
}

/// Bicycles per chunk of the atlas.
const ATLAS_CHUNK: usize = 4096;

/// The stable speed ranges below 10 m/s of `n` random typical bicycles,
/// each chunk generated from its own seed and studied where it is made:
/// how many are self-stable somewhere, and the sum of the widths.
fn atlas(n: usize) -> (usize, f64) {
    (0..n.div_ceil(ATLAS_CHUNK))
        .into_par_iter()
        .map(|k| {
            let m = ATLAS_CHUNK.min(n - k * ATLAS_CHUNK);
            let bicycles: Vec<Parameters> = RandomBicycles::new(Space::Typical, 1 << 40 | k as u64)
                .take(m)
                .collect();
            whipple::stable_speeds_many(&bicycles, 10.0).iter().fold(
                (0, 0.0),
                |(stable, width), r| {
                    (
                        stable + usize::from(!r.is_empty()),
                        width + r.iter().map(|r| r.width()).sum::<f64>(),
                    )
                },
            )
        })
        .reduce(|| (0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1))
}
