//! The proofs of a model with bodies beyond the four (the leaning rider):
//! the emitted program is the derivation, and with the joints locked the
//! model is the Whipple bicycle of the lumped frames (each parent and its
//! jointed bodies combined), entry by entry; the joints' springs and dampers
//! are its only speed-independent terms. Each check is named after the
//! model it proves.

use symbolica::atom::{Atom, AtomCore};
use symbolica::id::Replacement;

use super::{Check, Identity};
use crate::bodies::FirstPrinciples;
use crate::bodies::linear::{self, LinearEquations};
use crate::emit::appendix::Forms;
use crate::models::{CHASSIS, quantity};
use crate::program::Program;

/// The checks, on the first-principles Whipple `first`.
pub fn checks(
    first: &FirstPrinciples,
    model: &LinearEquations,
    program: &Program,
) -> Result<Vec<Check>, String> {
    checks_with(first, model, program, &crate::emit::appendix::forms(model)?)
}

/// [`checks`] of the appendix's `forms` (the tests tamper with them).
pub fn checks_with(
    first: &FirstPrinciples,
    model: &LinearEquations,
    program: &Program,
    forms: &Forms,
) -> Result<Vec<Check>, String> {
    let identity = Identity::new(&[])?;
    let same = |a: &Atom, b: &Atom| identity.holds_quickly(a, b);
    let n = model.order();
    let code = program.inlined();
    let derived: Vec<&Atom> = model.matrices.iter().flatten().collect();
    let mut emitted = code.len() == derived.len();
    for (a, b) in code.iter().zip(&derived) {
        emitted &= same(a, b)?;
    }
    // The Whipple's entries with each parent replaced by it and its
    // jointed bodies combined.
    let description = model.model;
    let chassis = description.chassis()?;
    let lumped = linear::locked(description)?;
    let mut replacements = Vec::new();
    for parent in chassis.parents() {
        let names = chassis.bodies[parent].parameters();
        let body = lumped.bodies()[parent];
        let values = [
            &body.mass,
            &body.centre[0],
            &body.centre[2],
            &body.inertia[0][0],
            &body.inertia[1][1],
            &body.inertia[2][2],
            &body.inertia[0][2],
        ];
        for (name, value) in names.iter().zip(values) {
            replacements.push(Replacement::new(
                quantity(name)?.to_pattern(),
                value.to_pattern(),
            ));
        }
    }
    let mut locked = true;
    // [M, C1, K0, K2] of the Whipple against the same of the lean and
    // steer block.
    for (w, k) in [(0, 0), (1, 1), (2, 3), (3, 4)] {
        for i in 0..2 {
            for j in 0..2 {
                let whipple = first.canonical.entries[w][2 * i + j].replace_multiple(&replacements);
                locked &= same(&model.matrices[k][n * i + j], &whipple)?;
            }
        }
    }
    // C0 and Ks: the joints' dampers and springs on the diagonal, nothing
    // else.
    let mut only_the_joints = true;
    for (k, part) in [(2, "damping"), (5, "stiffness")] {
        for i in 0..n {
            for j in 0..n {
                let joint = i.checked_sub(2).and_then(|e| chassis.extra().nth(e));
                let expected = match joint {
                    Some(e) if i == j => {
                        let name = if part == "damping" {
                            e.joint.damping
                        } else {
                            e.joint.stiffness
                        };
                        name.map_or(Ok(Atom::num(0)), quantity)?
                    }
                    _ => Atom::num(0),
                };
                only_the_joints &= model.matrices[k][n * i + j] == expected;
            }
        }
    }
    let (latex, count) = displayed(model, forms, &lumped, &same)?;
    let bodies: Vec<&str> = chassis.extra().map(|e| e.body.letter).collect();
    let name = description.name;
    Ok(vec![
        Check {
            name: format!("{name}: code"),
            pairs: vec![(
                format!(
                    "the program, inlined = the {} derived entries",
                    derived.len()
                ),
                emitted,
            )],
        },
        Check {
            name: format!("{name}: locked"),
            pairs: vec![
                (
                    format!(
                        "lean and steer rows = the Whipple bicycle's with {} lumped into {}",
                        bodies.join(", "),
                        chassis
                            .extra()
                            .map(|e| CHASSIS[e.parent])
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    locked,
                ),
                (
                    "C0, Ks = the joints' dampers, springs on the diagonal".into(),
                    only_the_joints,
                ),
            ],
        },
        Check {
            name: format!("{name}: LaTeX"),
            pairs: vec![(
                format!(
                    "displayed = derived ({count} forms: the lumped frames, the relative positions, the joints' rows and columns)"
                ),
                latex,
            )],
        },
    ])
}

/// The appendix's forms ([`crate::emit::appendix`]) against what they
/// display: each definition as shown = as defined; the lumped frames'
/// definitions, substituted, = the lumped bodies of `lumped`; each entry
/// shown, the relative positions put back, = the derived entry; and every
/// entry outside the lean and steer block that is not 0 is shown.
fn displayed(
    model: &LinearEquations,
    forms: &Forms,
    lumped: &crate::bodies::geometry::Bicycle,
    same: &dyn Fn(&Atom, &Atom) -> Result<bool, String>,
) -> Result<(bool, usize), String> {
    use crate::emit::presentation::signed_atom;
    let mut ok = true;
    let mut count = 0;
    for d in forms.lumped.iter().chain(&forms.relative) {
        ok &= same(&signed_atom(&d.shown), &d.value)?;
        count += 1;
    }
    let chassis = model.model.chassis()?;
    for (k, parent) in chassis.parents().into_iter().enumerate() {
        let body = lumped.bodies()[parent];
        let expected = [
            &body.mass,
            &body.centre[0],
            &body.centre[2],
            &body.inertia[0][0],
            &body.inertia[1][1],
            &body.inertia[2][2],
            &body.inertia[0][2],
        ];
        let defined = forms.lumped.get(7 * k..7 * k + 7).unwrap_or_default();
        ok &= defined.len() == 7;
        for (d, e) in defined.iter().zip(expected) {
            ok &= same(&forms.unlumped(&Atom::var(d.symbol)), e)?;
        }
    }
    let n = model.order();
    let mut shown = vec![vec![false; n * n]; 6];
    for e in &forms.entries {
        let value = forms.absolute(&signed_atom(&e.shown));
        for &(i, j) in &e.cells {
            ok &= same(&value, &model.matrices[e.matrix][n * i + j])?;
            shown[e.matrix][n * i + j] = true;
        }
        count += 1;
    }
    for (k, matrix) in model.matrices.iter().enumerate() {
        for i in 0..n {
            for j in 0..n {
                let outside = i >= 2 || j >= 2;
                ok &= !outside || shown[k][n * i + j] || matrix[n * i + j].is_zero();
            }
        }
    }
    Ok((ok, count))
}

/// The leaning rider's nonlinear equations (its emitted-form programs,
/// [`crate::nonlinear::derive_rider`]), linearized exactly about upright
/// straight running, against its linear closed forms: each of the lean,
/// steer and rider equations, M q̈ + (v C1 + C0) q̇ + (g K0 + v² K2 + Ks) q
/// − f, and the forward equation m_θR θ̈_R = T_θR alone.
pub fn nonlinear_check(model: &LinearEquations) -> Result<Check, String> {
    let identity = Identity::new(&[])?;
    let nonlinear = crate::nonlinear::derive_model(model.model, "check")?;
    let (rows, forward_rest) =
        crate::nonlinear::linearize::linearize_model(&nonlinear, model.model)?;
    let m = crate::model::symbols::symbols();
    let (v, g) = (Atom::var(m.v), Atom::var(m.g));
    let n = model.order();
    let mut same = rows.len() == n;
    for (i, row) in rows.iter().enumerate() {
        let mut linear = model.forces[i].map_or(Atom::num(0), |f| -Atom::var(f));
        for (j, [q, q_d, q_dd]) in model.coordinates.iter().enumerate() {
            let k = n * i + j;
            let e = |x: usize| &model.matrices[x][k];
            linear += e(0) * Atom::var(*q_dd)
                + (e(1) * &v + e(2)) * Atom::var(*q_d)
                + (e(3) * &g + e(4) * v.pow(Atom::num(2)) + e(5)) * Atom::var(*q);
        }
        same &= identity.holds_quickly(&linear, row)?;
    }
    let name = model.model.name;
    Ok(Check {
        name: format!("{name}: nonlinear"),
        pairs: vec![
            (
                "nonlinear, linearized = the linear closed forms (lean, steer and joints' rows)"
                    .into(),
                same,
            ),
            (
                format!("forward equation = m_θR θ̈_R − T_θR (rest {forward_rest})"),
                forward_rest.is_zero(),
            ),
        ],
    })
}
