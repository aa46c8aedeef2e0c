//! The leaning rider's proofs: the emitted program is the derivation, and
//! with the rider's lean locked the model is the Whipple bicycle of the
//! lumped rear frame (B and the upper body G combined), entry by entry; the
//! joint's spring and damper are its only speed-independent terms.

use symbolica::atom::{Atom, AtomCore};
use symbolica::id::Replacement;

use super::{Check, Identity};
use crate::bodies::FirstPrinciples;
use crate::bodies::geometry::Bicycle;
use crate::bodies::rider::{self, RiderModel};
use crate::model::symbols::expr;
use crate::program::Program;

/// The checks, on the first-principles Whipple `first`.
pub fn checks(
    first: &FirstPrinciples,
    model: &RiderModel,
    program: &Program,
) -> Result<Vec<Check>, String> {
    let identity = Identity::new(&[])?;
    let same = |a: &Atom, b: &Atom| identity.holds(a, b);
    let code = program.inlined();
    let derived: Vec<&Atom> = model.matrices.iter().flatten().collect();
    let mut emitted = true;
    for (a, b) in code.iter().zip(&derived) {
        emitted &= same(a, b)?;
    }
    // The Whipple's entries with B replaced by B and G combined.
    let b = rider::locked(&Bicycle::from_parameters()?).rear_frame;
    let lumped = [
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
        Ok(Replacement::new(
            expr(name)?.to_pattern(),
            value.to_pattern(),
        ))
    })
    .collect::<Result<Vec<_>, String>>()?;
    let mut locked = true;
    // [M, C1, K0, K2] of the Whipple against the same of the lean and
    // steer block.
    for (w, k) in [(0, 0), (1, 1), (2, 3), (3, 4)] {
        for i in 0..2 {
            for j in 0..2 {
                let whipple = first.canonical.entries[w][2 * i + j].replace_multiple(&lumped);
                locked &= same(&model.matrices[k][3 * i + j], &whipple)?;
            }
        }
    }
    let r = rider::rider_symbols();
    let (c0, ks) = (&model.matrices[2], &model.matrices[5]);
    let only_the_joint = c0.iter().take(8).all(|x| x.is_zero())
        && ks.iter().take(8).all(|x| x.is_zero())
        && c0[8] == Atom::var(r.damping)
        && ks[8] == Atom::var(r.stiffness);
    Ok(vec![
        Check {
            name: "leaning rider: code".into(),
            pairs: vec![(
                "the program, inlined = the 54 derived entries".into(),
                emitted,
            )],
        },
        Check {
            name: "leaning rider: locked".into(),
            pairs: vec![
                (
                    "lean and steer rows = the Whipple of B and G combined".into(),
                    locked,
                ),
                (
                    "C0 = diag(0, 0, c_r), Ks = diag(0, 0, k_r)".into(),
                    only_the_joint,
                ),
            ],
        },
    ])
}
