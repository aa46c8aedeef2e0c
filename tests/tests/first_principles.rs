//! The first-principles derivation (the four rigid bodies, Kane's method)
//! and the exact comparisons of `derive verify`: they agree, and they fail,
//! naming the entry, when either route is wrong.

use derive::bodies::{self, geometry::Bicycle};
use derive::closed_forms::programs::Programs;
use derive::model::definitions;
use derive::model::symbols;
use derive::sym;
use derive::symbolica::atom::{Atom, AtomCore};
use derive::verify::{self, Report};

fn failing(report: &Report) -> Vec<String> {
    report.failures().iter().map(|c| c.name.clone()).collect()
}

/// The derivations the tamper tests start from: both routes and the
/// programs, made once per test binary.
struct Derived {
    first: bodies::FirstPrinciples,
    paper: derive::Derivation,
    programs: Programs,
}

thread_local! {
    // Every `sym` job runs on the one symbolica worker thread, so this is
    // made once and shared by every test of the binary.
    static DERIVED: std::cell::OnceCell<Derived> = const { std::cell::OnceCell::new() };
}

/// `f` on the shared derivations. Call on the symbolica worker.
fn derived<R>(f: impl FnOnce(&Derived) -> R) -> R {
    DERIVED.with(|d| {
        f(d.get_or_init(|| {
            let paper = derive::derive().expect("Appendix B");
            Derived {
                first: bodies::derive().expect("first principles"),
                programs: Programs::of(&paper).expect("programs"),
                paper,
            }
        }))
    })
}

#[test]
fn both_derivations_and_appendix_a_agree_exactly() {
    let report = sym(|| verify::run().expect("verify"));
    print!("{}", report.render());
    assert_eq!(
        report.entries.len(),
        37,
        "16 entries, S_A, v_c², 8 a_kj, (5.2), numerators, resultant, the skate wheels, the two \
         programs of the code and their gradients, and 3 groups of LaTeX forms"
    );
    assert_eq!(report.kinematics.len(), 7);
    assert_eq!(
        report.nonlinear.len(),
        18,
        "upright straight running, the 16 entries and (5.2) from the nonlinear equations"
    );
    assert_eq!(
        report.principal.len(),
        3,
        "the principal conversion, its Jacobian, and the inertias' physics"
    );
    assert!(failing(&report).is_empty(), "{:?}", failing(&report));
}

/// The third route fails, naming the entries, when the emitted nonlinear
/// program is wrong: I_Hxz with the wrong sign in the state program, and
/// a front contact that is off the ground.
#[test]
fn a_wrong_nonlinear_program_is_caught_and_named() {
    let (entries, upright) = sym(|| {
        let paper = derived(|d| d.paper.clone());
        let mut nl = derive::nonlinear::derive().expect("nonlinear");
        let xz = symbols::expr("I_Hxz").expect("I_Hxz");
        for s in &mut nl.state.statements {
            s.value = s.value.replace(xz.clone()).with(-&xz);
        }
        let lin = derive::nonlinear::linearize::linearize(&nl).expect("linearize");
        let entries: Vec<String> = verify::nonlinear_checks(&lin, &paper)
            .expect("checks")
            .into_iter()
            .filter(|c| !c.agrees())
            .map(|c| c.name)
            .collect();
        let mut nl = derive::nonlinear::derive().expect("nonlinear");
        nl.contact.outputs[0] =
            &nl.contact.outputs[0] + symbols::expr("r_F").expect("r_F") / Atom::num(100);
        let lin = derive::nonlinear::linearize::linearize(&nl).expect("linearize");
        let upright: Vec<String> = verify::nonlinear_checks(&lin, &paper)
            .expect("checks")
            .into_iter()
            .filter(|c| !c.agrees())
            .map(|c| c.name)
            .collect();
        (entries, upright)
    });
    assert_eq!(
        entries,
        [
            "M_φδ (nonlinear)",
            "M_δφ (nonlinear)",
            "M_δδ (nonlinear)",
            "C1_φδ (nonlinear)",
            "C1_δδ (nonlinear)"
        ]
    );
    assert_eq!(upright, ["upright straight running"]);
}

#[test]
fn a_wrong_body_is_caught_and_named() {
    // The front frame's product of inertia with the wrong sign: every entry
    // that holds I_Hxz (through I_Txz, I_Axz) must differ, and only those.
    let failures = sym(|| {
        let mut bicycle = Bicycle::from_parameters().expect("bicycle");
        let xz = -&bicycle.front_frame.inertia[0][2];
        bicycle.front_frame.inertia[0][2] = xz.clone();
        bicycle.front_frame.inertia[2][0] = xz;
        let first = bodies::derive_for(&bicycle).expect("first principles");
        derived(|d| failing(&verify::compare(&first, &d.paper, &d.programs).expect("compare")))
    });
    assert_eq!(
        failures,
        [
            "(B.1) lean balance",
            "(B.2) yaw balance",
            "(B.3) steer balance",
            "M_φδ",
            "M_δφ",
            "M_δδ",
            "C1_φδ",
            "C1_δδ"
        ]
    );
}

#[test]
fn a_wrong_appendix_b_entry_is_caught_and_named() {
    let report = sym(|| {
        derived(|d| {
            let mut paper = d.paper.clone();
            paper.simplified.entries[1][2] = -&paper.simplified.entries[1][2];
            // The programs are lowered from the wrong entry too.
            let programs = Programs::of(&paper).expect("programs");
            verify::compare(&d.first, &paper, &programs).expect("compare")
        })
    });
    // The code built from the wrong entry is caught too: its canonical()
    // no longer equals Appendix A (the characteristic() program computes
    // the a_kj that involve C1 from the intermediates, not the entries).
    assert_eq!(failing(&report), ["C1_δφ", "canonical() code"]);
    let check = report.failures()[0];
    let verdicts: Vec<(&str, bool)> = check
        .pairs
        .iter()
        .map(|(p, ok)| (p.as_str(), *ok))
        .collect();
    assert_eq!(
        verdicts,
        [
            ("first principles = Appendix A", true),
            ("Appendix B = Appendix A", false),
            ("first principles = Appendix B", false)
        ]
    );
    let text = report.render();
    assert!(text.contains("DIFFER  C1_δφ"), "{text}");
    assert!(
        text.contains("2 of 42 checks DIFFER: C1_δφ, canonical() code"),
        "{text}"
    );
}

/// The gradient proof fails, naming the program, when an emitted
/// derivative is wrong: one output of `canonical_gradient()` negated, one
/// statement of `characteristic_gradient()` off by r_F.
#[test]
fn a_wrong_gradient_program_is_caught_and_named() {
    let failures = sym(|| {
        derived(|d| {
            let mut programs = d.programs.clone();
            let outputs = &mut programs.canonical_gradient.outputs;
            let k = outputs
                .iter()
                .position(|o| !o.is_zero())
                .expect("a derivative that is not 0");
            outputs[k] = -&outputs[k];
            let statement = programs
                .characteristic_gradient
                .statements
                .last_mut()
                .expect("a statement");
            statement.value = &statement.value + symbols::expr("r_F").unwrap();
            verify::gradients(&d.paper, &programs)
                .expect("the gradient proofs")
                .into_iter()
                .filter(|c| !c.agrees())
                .map(|c| c.name)
                .collect::<Vec<_>>()
        })
    });
    assert_eq!(
        failures,
        [
            "canonical_gradient() code",
            "characteristic_gradient() code"
        ]
    );
}

#[test]
fn a_wrong_capsize_speed_is_caught() {
    // The cancellation-free v_c² with the m_T z_T S_A terms put back in
    // only one place (as a slip in the algebra would): caught.
    let failures = sym(|| {
        derived(|d| {
            let mut paper = d.paper.clone();
            let extra = symbols::expr("m_T*z_T*S_A*cos(lambda)/w").unwrap();
            paper.characteristic.capsize_denominator =
                &paper.characteristic.capsize_denominator + extra;
            // The programs do not use v_c²: the shared ones are this
            // derivation's.
            failing(&verify::compare(&d.first, &paper, &d.programs).expect("compare"))
        })
    });
    assert_eq!(failures, ["capsize v_c²"]);
}

#[test]
fn a_wrong_balance_is_caught() {
    let failures = sym(|| {
        derived(|d| {
            let mut first = d.first.clone();
            first.balances[2] = &first.balances[2] + symbols::expr("c*F_Fy*cos(lambda)").unwrap();
            failing(&verify::compare(&first, &d.paper, &d.programs).expect("compare"))
        })
    });
    assert_eq!(failures, ["(B.3) steer balance"]);
}

#[test]
fn the_identity_test_knows_trigonometry_and_nothing_more() {
    let verdicts = sym(|| {
        let defs = definitions::definitions().unwrap();
        let same = |a: &str, b: &str| {
            verify::identical(
                &symbols::expr(a).unwrap(),
                &symbols::expr(b).unwrap(),
                &defs,
            )
            .unwrap()
        };
        [
            same("sin(lambda)^2 + cos(lambda)^2", "1"),
            same("cos(lambda)^3", "cos(lambda) - cos(lambda)*sin(lambda)^2"),
            same("S_A", "m_A*u_A + c/w*cos(lambda)*m_T*x_T"),
            same("sin(lambda)", "cos(lambda)"),
            same("sin(lambda)^2", "1 + cos(lambda)^2"),
            same("m_T", "m_R + m_B + m_H"),
            // The unit circle over a denominator, in higher powers, and a
            // near miss.
            same("sin(lambda)^2*m_R/w", "m_R/w - cos(lambda)^2*m_R/w"),
            same("cos(lambda)^4", "1 - 2*sin(lambda)^2 + sin(lambda)^4"),
            same(
                "sin(lambda)^3/(r_R + r_F)",
                "sin(lambda)*(1 - cos(lambda)^2)/(r_F + r_R)",
            ),
            same("cos(lambda)^4", "1 - sin(lambda)^2"),
        ]
    });
    assert_eq!(
        verdicts,
        [
            true, true, true, false, false, false, true, true, true, false
        ]
    );
}

#[test]
fn lateral_contact_forces_work_only_where_the_wheels_may_slip() {
    let (constrained, yaw, steer, lean) = sym(|| {
        derived(|d| {
            let f_fy = symbols::symbols().f_fy;
            (
                d.first.working_contact_forces.clone(),
                d.first.balances[1].contains_symbol(f_fy),
                d.first.balances[2].contains_symbol(f_fy),
                d.first.balances[0].contains_symbol(f_fy),
            )
        })
    });
    assert!(constrained.is_empty(), "{constrained:?}");
    assert!(yaw && steer, "F_Fy must enter (B.2) and (B.3)");
    assert!(
        !lean,
        "F_Fy acts on the lean axis to first order: it must not"
    );
}

#[test]
fn the_pitch_is_second_order_and_needs_trail() {
    // Leaning alone does not pitch the rear frame, and without trail the
    // front wheel's lowest point stays on the ground as it steers.
    let (phi_squared, zero_trail) = sym(|| {
        let pitch = derived(|d| d.first.pitch.expand());
        let phi2 = pitch.coefficient(symbols::expr("phi^2").unwrap().as_view());
        let no_trail = pitch
            .replace(symbols::expr("c").unwrap())
            .with(Atom::num(0));
        (phi2.is_zero(), no_trail.expand().is_zero())
    });
    assert!(phi_squared && zero_trail);
}

#[test]
fn a_wheel_that_is_not_axisymmetric_is_refused() {
    let error = sym(|| {
        let mut bicycle = Bicycle::from_parameters().expect("bicycle");
        bicycle.front_wheel.inertia[2][2] = symbols::expr("I_Fyy").unwrap();
        bodies::derive_for(&bicycle).unwrap_err()
    });
    assert!(
        error.contains("front wheel F's inertia depends on its spin angle"),
        "{error}"
    );
}

/// The LaTeX forms are proven against what they display: a display with
/// one sign wrong is caught.
#[test]
fn a_wrong_display_is_caught() {
    use derive::emit::presentation::{Presented, expanded, signed_atom};
    let caught = sym(|| {
        let paper = derived(|d| d.paper.clone());
        let m_dd = &paper.simplified.entries[0][3];
        let (negative, shown) = expanded(m_dd).expect("a presentation");
        let same = verify::identical(
            &signed_atom(&(negative, shown.clone())),
            m_dd,
            &paper.definitions,
        )
        .expect("a comparison");
        let Presented::Sum(mut terms) = shown else {
            panic!("M_δδ is a sum")
        };
        terms[1].0 = !terms[1].0;
        let wrong = signed_atom(&(negative, Presented::Sum(terms)));
        let caught = !verify::identical(&wrong, m_dd, &paper.definitions).expect("a comparison");
        same && caught
    });
    assert!(caught);
}

#[test]
fn a_radius_left_beside_a_skate_wheel_is_caught() {
    // The skate proof holds on the derived program, and fails once one
    // entry gains an r_F that neither m_F nor I_Fyy multiplies.
    let (derived, tampered) = sym(|| {
        derived(|d| {
            let mut entries = d.programs.canonical.inlined();
            let proved = verify::skate_wheels(&entries).expect("the proof");
            entries[5] = &entries[5] + symbols::expr("r_F*m_B").unwrap();
            let tampered = verify::skate_wheels(&entries).expect("the proof");
            (proved, tampered)
        })
    });
    assert!(derived.agrees(), "{derived:?}");
    let outcomes: Vec<bool> = tampered.pairs.iter().map(|(_, ok)| *ok).collect();
    assert_eq!(outcomes, [true, false], "{tampered:?}");
}

#[test]
fn a_wrong_principal_conversion_is_caught_and_named() {
    // One Jacobian entry off, and a rotated product of inertia with the
    // wrong sign in the emitted conversion: each check names its program.
    let failures = sym(|| {
        let mut conversion = derive::principal::derive().expect("the conversion");
        let k = conversion
            .jacobian
            .outputs
            .iter()
            .position(|o| !o.is_zero())
            .expect("a derivative that is not 0");
        conversion.jacobian.outputs[k] = &conversion.jacobian.outputs[k] * Atom::num(2);
        let i_hxx = derive::model::parameters::PARAMETERS
            .iter()
            .position(|b| b.field == "i_hxx")
            .expect("I_Hxx");
        conversion.program.outputs[i_hxx] =
            &conversion.program.outputs[i_hxx] + &conversion.program.outputs[i_hxx + 3];
        verify::principal::checks(&conversion)
            .expect("the checks")
            .into_iter()
            .filter(|c| !c.agrees())
            .map(|c| c.name)
            .collect::<Vec<_>>()
    });
    assert_eq!(
        failures,
        [
            "principal: to_benchmark()",
            "principal: Jacobian",
            "principal: inertias"
        ]
    );
}

/// The leaning rider (a fifth body on a hinge of the rear frame) from
/// first principles: with the rider's lean locked, its lean and steer
/// equations are the Whipple bicycle's of the lumped bicycle (B and G
/// combined), exactly; the joint's spring and damper are the only
/// speed-independent terms, on the rider's own equation.
#[test]
fn the_leaning_rider_locked_is_the_whipple_bicycle_of_the_lumped_frames() {
    let outcome = sym(|| {
        let bicycle = Bicycle::from_parameters().expect("the bodies");
        let model = bodies::rider::derive_for(&bicycle).expect("the leaning rider");
        // The Whipple's entries with B replaced by B and G combined.
        let b = bodies::rider::locked(&bicycle).rear_frame;
        let replacements: Vec<derive::symbolica::id::Replacement> = [
            ("m_B", b.mass.clone()),
            ("x_B", b.centre[0].clone()),
            ("z_B", b.centre[2].clone()),
            ("I_Bxx", b.inertia[0][0].clone()),
            ("I_Byy", b.inertia[1][1].clone()),
            ("I_Bzz", b.inertia[2][2].clone()),
            ("I_Bxz", b.inertia[0][2].clone()),
        ]
        .into_iter()
        .map(|(name, value)| {
            let from = symbols::expr(name).unwrap();
            derive::symbolica::id::Replacement::new(from.to_pattern(), value.to_pattern())
        })
        .collect();
        let whipple = derived(|d| d.first.canonical.entries.clone())
            .map(|m| m.map(|e| e.replace_multiple(&replacements)));
        let r = bodies::rider::rider_symbols();
        let same = |a: &Atom, b: &Atom| verify::identical(a, b, &[]).expect("the identity test");
        let mut differ = Vec::new();
        // [M, C1, K0, K2] of the Whipple against the same of the rider
        // model's lean and steer block.
        for (w, k) in [(0, 0), (1, 1), (2, 3), (3, 4)] {
            for i in 0..2 {
                for j in 0..2 {
                    let ours = &model.matrices[k][3 * i + j];
                    let theirs = &whipple[w][2 * i + j];
                    if !same(ours, theirs) {
                        differ.push(format!("{}[{i}][{j}]", bodies::rider::MATRICES[k]));
                    }
                }
            }
        }
        let (c0, ks) = (&model.matrices[2], &model.matrices[5]);
        let zero_but_last = |m: &[Atom; 9]| m.iter().take(8).all(|x| x.is_zero());
        let joint = c0[8] == Atom::var(r.damping) && ks[8] == Atom::var(r.stiffness);
        let rider_mass = model.matrices[0][8].clone();
        (
            differ,
            zero_but_last(c0) && zero_but_last(ks) && joint,
            rider_mass.to_string(),
        )
    });
    let (differ, joint, rider_mass) = outcome;
    assert!(
        differ.is_empty(),
        "the locked leaning rider differs from the lumped Whipple at {differ:?}"
    );
    assert!(
        joint,
        "C0 and Ks are not the joint's damper and spring alone"
    );
    println!("M_rr = {rider_mass}");
}

/// The leaning rider derived from first principles against
/// BicycleParameters' MooreRiderLean2012Model (the linear equations of
/// Moore's dissertation code, numbers only) on Jason and the Browser: its
/// state matrix reduced to roll, steer and rider lean, at seven speeds,
/// without and with passive lean stiffness and damping
/// (`tests/reference/mooreriderlean2012.py` wrote the file). Moore's
/// parameters are put in the bodies' terms here from his definitions
/// (dissertation, "Equations of motion" and "Leaning rider extension"):
/// the rear frame's axes c are B's turned by the steer axis tilt λ about
/// y, which solves (d1 + d3) sin λ − d2 cos λ = rF − rR.
#[test]
fn the_leaning_rider_matches_bicycleparameters() {
    let path = whipple_tests::workspace_root()
        .join("tests/reference/mooreriderlean2012-browserjason.json");
    let text = std::fs::read_to_string(&path).expect("the reference file");
    let reference: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let cases = reference["cases"].as_array().expect("cases").clone();
    let worst = sym(move || {
        let bicycle = Bicycle::from_parameters().expect("the bodies");
        let model = bodies::rider::derive_for(&bicycle).expect("the leaning rider");
        let mut worst = 0.0f64;
        for case in &cases {
            let p = |k: &str| {
                case["parameters"][k]
                    .as_f64()
                    .unwrap_or_else(|| panic!("{k}"))
            };
            let (d1, d2, d3, rr, rf) = (p("d1"), p("d2"), p("d3"), p("rr"), p("rf"));
            let (a, b, k) = (d1 + d3, d2, rf - rr);
            let lam = b.atan2(a) + (k / a.hypot(b)).asin();
            let (s, c) = lam.sin_cos();
            let w = a * c + b * s;
            let trail = d1 * c + s * (rr + d1 * s) / c - w;
            // A tensor in C (or E) axes, in B's: R I Rᵀ, R's columns ĉ1, ĉ2, ĉ3.
            let turned = |xx: f64, yy: f64, zz: f64, xz: f64| {
                let r = nalgebra::Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c);
                let i = nalgebra::Matrix3::new(xx, 0.0, xz, 0.0, yy, 0.0, xz, 0.0, zz);
                r * i * r.transpose()
            };
            let ib = turned(p("ic11"), p("ic22"), p("ic33"), p("ic31"));
            let ih = turned(p("ie11"), p("ie22"), p("ie33"), p("ie31"));
            let (l1, l2, l3, l4) = (p("l1"), p("l2"), p("l3"), p("l4"));
            let z_hinge = -rr + p("d4");
            let values: Vec<(&str, f64)> = vec![
                ("w", w),
                ("c", trail),
                ("lambda", lam),
                ("g", p("g")),
                ("r_R", rr),
                ("m_R", p("md")),
                ("I_Rxx", p("id11")),
                ("I_Ryy", p("id22")),
                ("x_B", l1 * c + l2 * s),
                ("z_B", -rr - l1 * s + l2 * c),
                ("m_B", p("mc")),
                ("I_Bxx", ib[(0, 0)]),
                ("I_Byy", ib[(1, 1)]),
                ("I_Bzz", ib[(2, 2)]),
                ("I_Bxz", ib[(0, 2)]),
                ("x_H", w + l3 * c + l4 * s),
                ("z_H", -rf - l3 * s + l4 * c),
                ("m_H", p("me")),
                ("I_Hxx", ih[(0, 0)]),
                ("I_Hyy", ih[(1, 1)]),
                ("I_Hzz", ih[(2, 2)]),
                ("I_Hxz", ih[(0, 2)]),
                ("r_F", rf),
                ("m_F", p("mf")),
                ("I_Fxx", p("if11")),
                ("I_Fyy", p("if22")),
            ];
            let r = bodies::rider::rider_symbols();
            let mut map = std::collections::HashMap::new();
            for (name, x) in values {
                map.insert(symbols::expr(name).unwrap(), x);
            }
            for (sym, x) in [
                (r.mass, p("mg")),
                (r.centre[0], p("l5")),
                (r.centre[1], z_hinge + p("l6")),
                (r.inertia[0], p("ig11")),
                (r.inertia[1], p("ig22")),
                (r.inertia[2], p("ig33")),
                (r.inertia[3], p("ig31")),
                (r.hinge[0], 0.0),
                (r.hinge[1], z_hinge),
                (r.stiffness, p("k9")),
                (r.damping, p("c9")),
            ] {
                map.insert(Atom::var(sym), x);
            }
            let numbers: Vec<nalgebra::Matrix3<f64>> = model
                .matrices
                .iter()
                .map(|m| {
                    nalgebra::Matrix3::from_row_iterator(
                        m.iter()
                            .map(|e| e.evaluate(&map).unwrap_or_else(|e2| panic!("{e}: {e2}"))),
                    )
                })
                .collect();
            let [mass, c1, c0, k0, k2, ks] = [0, 1, 2, 3, 4, 5].map(|i| numbers[i]);
            let inverse = mass.try_inverse().expect("M is regular");
            for (i, v) in case["speeds"].as_array().unwrap().iter().enumerate() {
                let v = v.as_f64().unwrap();
                let stiffness = -inverse * (k0 * p("g") + k2 * (v * v) + ks);
                let damping = -inverse * (c1 * v + c0);
                let theirs = &case["reduced_state_matrices"][i];
                for row in 0..3 {
                    for col in 0..3 {
                        let want = [
                            theirs[3 + row][col].as_f64().unwrap(),
                            theirs[3 + row][3 + col].as_f64().unwrap(),
                        ];
                        let got = [stiffness[(row, col)], damping[(row, col)]];
                        for (g, t) in got.iter().zip(want) {
                            let d = (g - t).abs() / t.abs().max(1.0);
                            worst = worst.max(d);
                            assert!(d < 1e-9, "v = {v}, A[{}][{}]: {g} vs {t}", 3 + row, col);
                        }
                    }
                }
            }
        }
        worst
    });
    println!("the leaning rider against BicycleParameters: worst {worst:.1e}");
}
