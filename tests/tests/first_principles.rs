//! The first-principles derivation (the four rigid bodies, Kane's method)
//! and the exact comparisons of `derive verify`: they agree, and they fail,
//! naming the entry, when either route is wrong.

use derive::bodies::{self, geometry::Bicycle};
use derive::closed_forms::programs::Programs;
use derive::model::definitions;
use derive::model::symbols;
use derive::models;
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
        36,
        "upright straight running, the 16 entries and (5.2) from the nonlinear equations; \
         M, (5.2), the 8 partials of F and 5 groups of zeros from their Jacobian"
    );
    assert_eq!(
        report.principal.len(),
        3,
        "the principal conversion, its Jacobian, and the inertias' physics"
    );
    assert_eq!(
        report.rider.len(),
        4,
        "the leaning rider's code, locked, its LaTeX forms and its nonlinear equations"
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

/// The Jacobian's proof fails, naming the entries, when the emitted
/// program of the partials is wrong: I_Hxz with the wrong sign in its
/// statements, a partial along φ̇ doubled, and the forward equation given
/// a dependence on the lean.
#[test]
fn a_wrong_jacobian_program_is_caught_and_named() {
    let (statements, outputs) = sym(|| {
        let paper = derived(|d| d.paper.clone());
        let nl = derive::nonlinear::derive().expect("nonlinear");
        let program = derive::nonlinear::jacobian(&nl).expect("the Jacobian");
        let failing = |program: &derive::program::Program| -> Vec<String> {
            verify::jacobian::checks(program, &paper)
                .expect("checks")
                .into_iter()
                .filter(|c| !c.agrees())
                .map(|c| c.name)
                .collect()
        };
        assert!(failing(&program).is_empty(), "{:?}", failing(&program));
        let xz = symbols::expr("I_Hxz").expect("I_Hxz");
        let mut tampered = program.clone();
        for s in &mut tampered.statements {
            s.value = s.value.replace(xz.clone()).with(-&xz);
        }
        let statements = failing(&tampered);
        let mut tampered = program.clone();
        // ∂F_δ/∂φ̇ (output 51 + 1) doubled; ∂F_θR/∂φ (24 + 2) given a term.
        tampered.outputs[52] = &tampered.outputs[52] * Atom::num(2);
        tampered.outputs[26] = &tampered.outputs[26] + symbols::expr("m_B").expect("m_B");
        (statements, failing(&tampered))
    });
    assert_eq!(
        statements,
        [
            "M_φδ (Jacobian)",
            "M_δφ (Jacobian)",
            "M_δδ (Jacobian)",
            "∂F_φ/∂δ̇ (Jacobian)",
            "∂F_δ/∂δ̇ (Jacobian)"
        ]
    );
    assert_eq!(
        outputs,
        ["∂F_δ/∂φ̇ (Jacobian)", "∂F_θR/∂(φ, δ, φ̇, δ̇, θ̇_R) (Jacobian)"]
    );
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

#[test]
fn a_wrong_leaning_rider_is_caught_and_named() {
    // One emitted entry off, and the rider's inertia left out of the lean
    // equation's mass: each proof names itself.
    let failures = sym(|| {
        let model = bodies::linear::derive(&models::rider_lean::MODEL).expect("the leaning rider");
        let program = model.program("rider").expect("the program");
        let (mut wrong_model, mut wrong_program) = (model.clone(), program.clone());
        wrong_program.outputs[10] = &program.outputs[10] * Atom::num(2);
        let i_gxx = models::quantity("I_Gxx").expect("I_Gxx");
        wrong_model.matrices[0][0] = &model.matrices[0][0] - &i_gxx;
        let first = derived(|d| d.first.clone());
        let mut failures: Vec<String> = verify::rider::checks(&first, &wrong_model, &wrong_program)
            .expect("the checks")
            .into_iter()
            .filter(|c| !c.agrees())
            .map(|c| c.name)
            .collect();
        // The nonlinear equations, linearized, against the wrong M_φφ.
        let nonlinear = verify::rider::nonlinear_check(&wrong_model).expect("the check");
        if !nonlinear.agrees() {
            failures.push(nonlinear.name);
        }
        // The appendix showing M_φrφr without the upper body's I_Gxx, of
        // the untampered model.
        let mut forms = derive::emit::appendix::forms(&model).expect("the forms");
        let last = forms
            .entries
            .iter_mut()
            .find(|e| e.matrix == 0 && e.cells == [(2, 2)])
            .expect("M_φrφr");
        let shown = derive::emit::presentation::signed_atom(&last.shown) - &i_gxx;
        last.shown = derive::emit::presentation::expanded(&shown).expect("a form");
        failures.extend(
            verify::rider::checks_with(&first, &model, &program, &forms)
                .expect("the checks")
                .into_iter()
                .filter(|c| !c.agrees())
                .map(|c| c.name),
        );
        failures
    });
    assert_eq!(
        failures,
        [
            "leaning-rider bicycle: code",
            "leaning-rider bicycle: locked",
            "leaning-rider bicycle: nonlinear",
            "leaning-rider bicycle: LaTeX"
        ]
    );
}

/// A third model, as data only: the leaning rider and a load K hung on a
/// hinge of the front frame (a spring, a damper, no torque of its own).
/// Its linear equations come out of the same route, of order 4, and the
/// proofs hold for it: locked, it is the Whipple bicycle with G lumped
/// into B and K into H; and its nonlinear equations, from the same
/// description, linearize to its linear ones.
const LOADED: models::Model = models::Model {
    name: "loaded leaning-rider bicycle",
    bodies: &[
        models::whipple::BODIES[0],
        models::whipple::BODIES[1],
        models::whipple::BODIES[2],
        models::whipple::BODIES[3],
        models::rider_lean::UPPER_BODY,
        models::Body {
            letter: "K",
            name: "handlebar load K",
            mass: "m_K",
            centre: ["x_K", "z_K"],
            inertia: models::Inertia::Frame {
                xx: "I_Kxx",
                yy: "I_Kyy",
                zz: "I_Kzz",
                xz: "I_Kxz",
            },
        },
    ],
    joints: &[
        models::whipple::JOINTS[0],
        models::whipple::JOINTS[1],
        models::whipple::JOINTS[2],
        models::rider_lean::LEAN_JOINT,
        models::Joint {
            parent: "H",
            child: "K",
            axis: models::Axis::X,
            through: ["x_L", "z_L"],
            coordinate: "phi_K",
            torque: None,
            stiffness: Some("k_K"),
            damping: Some("c_K"),
        },
    ],
    wheels: &models::whipple::WHEELS,
    base: "B",
    lean_torque: "T_phi",
    quantities: &LOADED_QUANTITIES,
};

const fn load(symbol: &'static str, latex: &'static str) -> models::Quantity {
    models::Quantity {
        symbol,
        latex,
        meaning: "the load's",
        unit: "SI",
    }
}

const LOADED_QUANTITIES: [models::Quantity; 22] = {
    let rider = models::rider_lean::QUANTITIES;
    [
        rider[0],
        rider[1],
        rider[2],
        rider[3],
        rider[4],
        rider[5],
        rider[6],
        rider[7],
        rider[8],
        rider[9],
        rider[10],
        load("m_K", "m_K"),
        load("x_K", "x_K"),
        load("z_K", "z_K"),
        load("I_Kxx", "I_{Kxx}"),
        load("I_Kyy", "I_{Kyy}"),
        load("I_Kzz", "I_{Kzz}"),
        load("I_Kxz", "I_{Kxz}"),
        load("x_L", "x_L"),
        load("z_L", "z_L"),
        load("k_K", "k_K"),
        load("c_K", "c_K"),
    ]
};

#[test]
fn a_third_model_is_data() {
    let (order, parameters, checks) = sym(|| {
        let model = bodies::linear::derive(&LOADED).expect("the loaded bicycle");
        let program = model.program("loaded").expect("the program");
        let first = derived(|d| d.first.clone());
        let mut checks = verify::rider::checks(&first, &model, &program).expect("the checks");
        // Its nonlinear equations too, from the same description.
        checks.push(verify::rider::nonlinear_check(&model).expect("the nonlinear check"));
        let parameters: Vec<String> = model.parameters.iter().map(|(_, f)| f.clone()).collect();
        (model.order(), parameters, checks)
    });
    assert_eq!(order, 4);
    assert_eq!(
        parameters.join(" "),
        "m_g x_g z_g i_gxx i_gyy i_gzz i_gxz x_j z_j k_r c_r \
         m_k x_k z_k i_kxx i_kyy i_kzz i_kxz x_l z_l k_k c_k"
    );
    for c in &checks {
        assert!(c.agrees(), "{} {:?}", c.name, c.pairs);
    }
    assert_eq!(checks.len(), 4);
    assert_eq!(
        checks[1].pairs[0].0,
        "lean and steer rows = the Whipple bicycle's with G, K lumped into B, H"
    );
}

#[test]
fn a_description_the_routes_cannot_take_is_refused_by_rule() {
    const ON_A_WHEEL: models::Model = models::Model {
        name: "bicycle with a body on its wheel",
        joints: &[
            models::whipple::JOINTS[0],
            models::whipple::JOINTS[1],
            models::whipple::JOINTS[2],
            models::Joint {
                parent: "R",
                ..models::rider_lean::LEAN_JOINT
            },
        ],
        ..models::rider_lean::MODEL
    };
    const NO_STEER: models::Model = models::Model {
        name: "bicycle without a steer axis",
        joints: &[
            models::whipple::JOINTS[0],
            models::Joint {
                axis: models::Axis::Z,
                ..models::whipple::JOINTS[1]
            },
            models::whipple::JOINTS[2],
        ],
        ..models::whipple::MODEL
    };
    let errors = sym(|| [&ON_A_WHEEL, &NO_STEER].map(|m| m.chassis().err().unwrap_or_default()));
    assert_eq!(
        errors,
        [
            "the bicycle with a body on its wheel: the joint of `G` must hang on the rear frame or the front frame",
            "the bicycle without a steer axis: the front frame H must turn on the steer axis of the rear frame B"
        ]
    );
}
