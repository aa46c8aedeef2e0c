//! Design for self-stability: a wider stable range for the benchmark, and
//! the myths of §8 of Meijaard et al. (2007) dispelled by a design that is
//! self-stable with no gyroscopic effect and negative trail.

use whipple::design::{Bound, DesignError, Objective, Score, Variable, evaluate, optimize};
use whipple::{Bicycle, Parameter, Parameters};

fn parameter(name: &str) -> Parameter {
    name.parse().expect(name)
}

fn vary(list: &[(&str, f64, f64)]) -> Vec<Variable> {
    list.iter()
        .map(|&(n, low, high)| Variable {
            parameter: parameter(n),
            low,
            high,
        })
        .collect()
}

fn width(p: &Parameters, v_max: f64) -> f64 {
    Bicycle::from(*p)
        .stable_speeds(v_max)
        .iter()
        .map(|r| r.width())
        .sum()
}

/// The benchmark with trail, steer axis tilt and the front frame's centre
/// of mass free within plausible bounds.
fn benchmark_problem() -> Vec<Variable> {
    vary(&[
        ("c", 0.0, 0.2),
        ("lambda", 0.1, 0.5),
        ("x_h", 0.6, 1.1),
        ("z_h", -1.0, -0.5),
    ])
}

/// A two-mass-skate-like bicycle (Kooijman et al. 2011, BicycleParameters'
/// Tms file) with wheels of 1 mm radius and no mass: no gyroscopic effect
/// at all, zero trail.
fn skate() -> Parameters {
    let mut t = Parameters::benchmark();
    (t.w, t.c, t.lambda) = (1.0, 0.0, 0.0872664626);
    (t.r_r, t.m_r, t.i_rxx, t.i_ryy) = (0.001, 0.0, 0.0, 0.0);
    (t.x_b, t.z_b, t.m_b) = (1.2, -0.4, 10.0);
    (t.i_bxx, t.i_byy, t.i_bzz, t.i_bxz) = (0.0, 0.0, 0.0, 0.0);
    (t.x_h, t.z_h, t.m_h) = (1.02, -0.2, 1.0);
    (t.i_hxx, t.i_hyy, t.i_hzz, t.i_hxz) = (0.0, 0.0, 0.0, 0.0);
    (t.r_f, t.m_f, t.i_fxx, t.i_fyy) = (0.001, 0.0, 0.0, 0.0);
    t
}

#[test]
fn the_benchmark_gets_a_wider_stable_range() {
    let start = Parameters::benchmark();
    let vars = benchmark_problem();
    let d = optimize(&start, &vars, Objective::Width { v_max: 10.0 }).expect("a design");
    let (before, after) = (width(&start, 10.0), width(&d.optimum, 10.0));
    println!(
        "{before} -> {after} m/s in {} steps, active {:?}",
        d.iterations, d.active
    );
    assert!(d.converged);
    assert_eq!(d.before, Score::Objective(before));
    assert_eq!(d.after, Score::Objective(after));
    assert!(d.clamped.is_empty() && d.narrowed.is_empty());
    assert!(after > before + 3.0, "{before} -> {after}");
    // No nearby design within the bounds is wider: a local optimum.
    for (j, v) in vars.iter().enumerate() {
        for delta in [-1e-3, 1e-3] {
            let mut near = d.optimum;
            let p = v.parameter;
            near[p] = (near[p] + delta * (v.high - v.low)).clamp(v.low, v.high);
            assert!(
                width(&near, 10.0) <= after + 1e-9,
                "variable {j}, step {delta}"
            );
        }
    }
    assert!(
        d.active
            .iter()
            .any(|&(i, b)| i == Parameter::C && b == Bound::Upper)
    );
}

#[test]
fn no_gyroscopic_effect_and_negative_trail_still_self_stable() {
    let start = skate();
    // Trail held negative: the start, clamped to c = −0.01, is nowhere
    // self-stable, and the design finds a range.
    let vars = vary(&[
        ("c", -0.1, -0.01),
        ("lambda", -0.2, 0.4),
        ("x_h", 0.8, 1.3),
        ("z_h", -0.6, -0.05),
        ("m_h", 0.2, 5.0),
    ]);
    let d = optimize(&start, &vars, Objective::Width { v_max: 10.0 }).expect("a design");
    let p = d.optimum;
    println!("{:?} -> {:?}: {p:?}", d.before, d.after);
    assert!(
        matches!(d.before, Score::Margin(m) if m < 0.0),
        "the clamped start is nowhere self-stable"
    );
    assert_eq!(d.clamped, [Parameter::C]);
    assert!(p.c < 0.0 && p.i_ryy == 0.0 && p.i_fyy == 0.0);
    let b = Bicycle::from(p);
    assert!(b.validate().is_ok());
    let ranges = b.stable_speeds(f64::INFINITY);
    assert!(!ranges.is_empty(), "{ranges:?}");
    // Self-stable at 5 m/s: every eigenvalue in the left half-plane.
    assert!(b.eigenvalues(5.0).iter().all(|z| z.re < 0.0));
}

#[test]
fn target_and_weave_objectives() {
    let start = Parameters::benchmark();
    let vars = vary(&[("c", 0.02, 0.15), ("x_h", 0.7, 1.0)]);
    let d = optimize(&start, &vars, Objective::Target(5.0)).expect("a design");
    let r = Bicycle::from(d.optimum)
        .stable_speeds(f64::INFINITY)
        .into_iter()
        .find(|r| r.contains(5.0))
        .expect("5 m/s self-stable");
    assert!((5.0 - r.low).min(r.high - 5.0) >= d.before.value(), "{r:?}");
    let d = optimize(&start, &vars, Objective::Weave).expect("a design");
    let v_w = Bicycle::from(d.optimum)
        .weave_speed()
        .expect("a weave speed");
    assert!(
        v_w < Bicycle::benchmark().weave_speed().unwrap() - 0.1,
        "{v_w}"
    );
}

#[test]
fn the_objective_gradient_is_the_objective_slope() {
    let p = Parameters::benchmark();
    let (f, g) = evaluate(&p, Objective::Width { v_max: 10.0 }).expect("defined");
    for name in ["c", "lambda", "x_h", "m_h"] {
        let j = parameter(name);
        let h = 1e-6;
        let mut x = p;
        x[j] += h;
        let (f1, _) = evaluate(&x, Objective::Width { v_max: 10.0 }).unwrap();
        x[j] -= 2.0 * h;
        let (f0, _) = evaluate(&x, Objective::Width { v_max: 10.0 }).unwrap();
        assert!(
            ((f1.value() - f0.value()) / (2.0 * h) - g[j]).abs() <= 1e-5 * g[j].abs().max(1.0),
            "{name}"
        );
    }
    assert_eq!(f, Score::Objective(width(&p, 10.0)));
}

#[test]
fn bad_bounds_are_refused_with_a_reason() {
    let p = Parameters::benchmark();
    let refuse = |vars: Vec<Variable>| match optimize(&p, &vars, Objective::Width { v_max: 10.0 }) {
        Err(DesignError::Bounds(m)) => m,
        other => panic!("{other:?}"),
    };
    assert!(refuse(vary(&[("c", 0.2, 0.1)])).contains("LO < HI"));
    assert!(refuse(vec![]).contains("no parameter"));
    assert!(refuse(vary(&[("c", 0.0, 0.1), ("c", 0.0, 0.2)])).contains("varied twice"));
    // A negative front frame mass above −1 kg... no bound of m_H at all
    // holds a valid bicycle when every value is negative.
    assert!(refuse(vary(&[("mH", -5.0, -1.0)])).contains("no value in [-5, -1]"));
}

/// Bounds that reach where no bicycle is valid are narrowed to the valid
/// values, saying which rule the asked bound broke, and the run goes on.
#[test]
fn bounds_beyond_the_rules_are_narrowed() {
    let p = Parameters::benchmark();
    let vars = vary(&[("m_h", -5.0, 10.0), ("lam", 0.0, 2.0)]);
    let d = optimize(&p, &vars, Objective::Width { v_max: 10.0 }).expect("a design");
    let narrowed: Vec<Parameter> = d.narrowed.iter().map(|n| n.parameter).collect();
    assert_eq!(narrowed, [Parameter::MH, Parameter::Lam]);
    let m_h = &d.narrowed[0];
    assert_eq!(m_h.asked, (-5.0, 10.0));
    assert!(
        m_h.used.0 >= 0.0 && m_h.used.0 < 1e-9 && m_h.used.1 == 10.0,
        "{m_h:?}"
    );
    assert!(m_h.rule.contains("must not be negative"), "{}", m_h.rule);
    let lam = &d.narrowed[1];
    let half_pi = std::f64::consts::FRAC_PI_2;
    assert!(lam.used.0 == 0.0 && lam.used.1 < half_pi && lam.used.1 > half_pi - 1e-9);
    assert!(lam.rule.contains("steer axis tilt"), "{}", lam.rule);
    assert!(Bicycle::from(d.optimum).validate().is_ok());
    assert!(d.after.value() >= d.before.value());
}

#[test]
fn the_ascent_does_as_well_as_cobyla() {
    // COBYLA (Powell's derivative-free method, the cobyla crate) on the
    // same problem from the same start: the ascent's optimum is no worse.
    let start = Parameters::benchmark();
    let vars = benchmark_problem();
    let ours = optimize(&start, &vars, Objective::Width { v_max: 10.0 }).expect("a design");
    let negative_width = |u: &[f64], _: &mut ()| {
        let mut x = start;
        for (v, u) in vars.iter().zip(u) {
            x[v.parameter] = *u;
        }
        -width(&x, 10.0)
    };
    let x0: Vec<f64> = vars.iter().map(|v| start[v.parameter]).collect();
    let bounds: Vec<(f64, f64)> = vars.iter().map(|v| (v.low, v.high)).collect();
    let cons: Vec<&dyn cobyla::Func<()>> = vec![];
    // It ends on "roundoff limited" when its trust region reaches rounding:
    // the point is its answer either way.
    let (x, y) = match cobyla::minimize(
        negative_width,
        &x0,
        &bounds,
        &cons,
        (),
        4000,
        cobyla::RhoBeg::All(0.05),
        None,
    ) {
        Ok((_, x, y)) => (x, y),
        Err((cobyla::FailStatus::RoundoffLimited, x, y)) => (x, y),
        Err((e, _, _)) => panic!("cobyla: {e:?}"),
    };
    let ours_width = ours.after.value();
    println!("ascent {ours_width} vs cobyla {} at {x:?}", -y);
    assert!(
        ours_width >= -y - 1e-6,
        "ascent {ours_width} < cobyla {}",
        -y
    );
    assert!(-y > 3.0, "cobyla found a wider range too");
    // Here both find the same design.
    for (v, x) in vars.iter().zip(&x) {
        assert!((ours.optimum[v.parameter] - x).abs() <= 1e-6 * (v.high - v.low));
    }
}
