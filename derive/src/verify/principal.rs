//! The principal parameterization's proofs: the emitted conversion and its
//! Jacobian against the derivation, and the physics they must keep — each
//! turned inertia has the principal moments it was given, and the rear
//! frame's combined inertia moved to the rear contact is the bicycle
//! frame's and the rider's moved there.
//!
//! An expression is zero when its numerator over a common denominator,
//! reduced modulo sin² α + cos² α = 1 for each of the three angles, is the
//! zero polynomial (the test of [`super::Identity`], with three circles).

use symbolica::atom::{Atom, AtomCore};

use super::{Check, numerator};
use crate::bodies::series::reduce_unit_circle;
use crate::model::definitions::InParameters;
use crate::model::parameters::PARAMETERS;
use crate::principal::{ANGLES, Conversion, PRINCIPAL, p, principal_symbols};

/// Whether `e` is identically zero.
fn vanishes(e: &Atom) -> bool {
    if e.is_zero() {
        return true;
    }
    let t = e.together();
    if t.is_zero() {
        return true;
    }
    let mut n = numerator(&t).expand();
    for (s, c) in principal_symbols().trig {
        n = reduce_unit_circle(&n, s, c);
    }
    n.is_zero()
}

/// The benchmark parameter `field`, over the principal parameters alone.
fn benchmark_of(inlined: &[Atom], field: &str) -> Result<Atom, String> {
    PARAMETERS
        .iter()
        .position(|b| b.field == field)
        .map(|i| inlined[i].clone())
        .ok_or_else(|| format!("no benchmark parameter `{field}`"))
}

/// ∂e/∂p_j, p_j of [`PRINCIPAL`]; an angle through its sine and cosine.
fn derivative(e: &Atom, j: usize) -> Atom {
    let syms = principal_symbols();
    let mut d = e.derivative(syms.parameters[j]);
    if let Some(k) = ANGLES.iter().position(|a| *a == PRINCIPAL[j].field) {
        let (s, c) = syms.trig[k];
        d = d + Atom::var(c) * e.derivative(s) - Atom::var(s) * e.derivative(c);
    }
    d
}

/// The checks of the principal parameterization.
pub fn checks(conversion: &Conversion) -> Result<Vec<Check>, String> {
    let derived = InParameters::new(conversion.statements.iter().map(|(s, _, v)| (*s, v)));
    let derived: Vec<Atom> = conversion.benchmark.iter().map(|b| derived.of(b)).collect();
    let code = conversion.program.inlined();
    let program = code.iter().zip(&derived).all(|(a, b)| vanishes(&(a - b)));
    let jacobian_code = conversion.jacobian.inlined();
    let n = PRINCIPAL.len();
    let jacobian = derived
        .iter()
        .enumerate()
        .all(|(i, b)| (0..n).all(|j| vanishes(&(&jacobian_code[i * n + j] - derivative(b, j)))));
    let nonzero = jacobian_code.iter().filter(|d| !d.is_zero()).count();

    // The emitted code keeps the physics. Each turned body: I_xx + I_zz = m (k_aa² + k_bb²), I_xx I_zz − I_xz² =
    // m² k_aa² k_bb², I_yy = m k_yy². H is a benchmark body itself; D and P
    // are checked on the conversion's own rotation through B (below).
    let moments =
        |body: &str, xx: &Atom, yy: &Atom, zz: &Atom, xz: &Atom| -> Result<bool, String> {
            let m = p(&format!("m_{body}"))?;
            let [aa, y, bb] = ["aa", "yy", "bb"].map(|a| p(&format!("k_{body}{a}")));
            let two = Atom::num(2);
            let (aa2, y2, bb2) = (aa?.pow(&two), y?.pow(&two), bb?.pow(&two));
            Ok(vanishes(&(xx + zz - &m * (&aa2 + &bb2)))
                && vanishes(&(xx * zz - xz * xz - &m * &m * &aa2 * &bb2))
                && vanishes(&(yy - &m * &y2)))
        };
    let h = |a: &str| benchmark_of(&code, &format!("i_h{a}"));
    let front = moments("h", &h("xx")?, &h("yy")?, &h("zz")?, &h("xz")?)?;
    // B about the rear contact (the origin): its central inertia plus
    // m_B (|r_B|² 1 − r_B r_Bᵀ) is D's and P's, each turned and moved the
    // same way; D and P alone (m_P = 0, then m_D = 0) have their moments.
    let b = |a: &str| benchmark_of(&code, &format!("i_b{a}"));
    let (m_b, x_b, z_b) = (
        benchmark_of(&code, "m_b")?,
        benchmark_of(&code, "x_b")?,
        benchmark_of(&code, "z_b")?,
    );
    let about_origin = |xx: Atom, yy: Atom, zz: Atom, xz: Atom, m: &Atom, x: &Atom, z: &Atom| {
        [
            xx + m * z * z,
            yy + m * (x * x + z * z),
            zz + m * x * x,
            xz - m * x * z,
        ]
    };
    let combined = about_origin(b("xx")?, b("yy")?, b("zz")?, b("xz")?, &m_b, &x_b, &z_b);
    let mut rear = true;
    let mut parts = Vec::new();
    for (body, other) in [("d", "p"), ("p", "d")] {
        // The body alone: the other's mass 0.
        let alone = |e: &Atom| -> Result<Atom, String> {
            Ok(e.replace(p(&format!("m_{other}"))?).with(Atom::num(0)))
        };
        let [xx, yy, zz, xz] = ["xx", "yy", "zz", "xz"].map(|a| b(a).and_then(|e| alone(&e)));
        rear &= moments(body, &xx?, &yy?, &zz?, &xz?)?;
        let (m, x, z) = (
            p(&format!("m_{body}"))?,
            p(&format!("x_{body}"))?,
            p(&format!("z_{body}"))?,
        );
        let [xx, yy, zz, xz] = ["xx", "yy", "zz", "xz"].map(|a| b(a).and_then(|e| alone(&e)));
        parts.push(about_origin(xx?, yy?, zz?, xz?, &m, &x, &z));
    }
    let moved = combined
        .iter()
        .enumerate()
        .all(|(k, c)| vanishes(&(c - &parts[0][k] - &parts[1][k])));
    Ok(vec![
        Check {
            name: "principal: to_benchmark()".into(),
            pairs: vec![(
                "the program, inlined = the derived conversion".into(),
                program,
            )],
        },
        Check {
            name: "principal: Jacobian".into(),
            pairs: vec![(
                format!(
                    "the program = ∂/∂p of the conversion ({nonzero} of {} not 0)",
                    jacobian_code.len()
                ),
                jacobian,
            )],
        },
        Check {
            name: "principal: inertias".into(),
            pairs: vec![
                (
                    "I_H's principal moments = m_H k_Haa², m_H k_Hyy², m_H k_Hbb²".into(),
                    front,
                ),
                ("D's and P's alone = their principal moments".into(), rear),
                (
                    "I_B moved to the rear contact = I_D and I_P moved there".into(),
                    moved,
                ),
            ],
        },
    ])
}
