//! The emitted Jacobian program ([`crate::nonlinear::jacobian`]) at
//! upright straight running, exactly, against Appendix A: there the
//! reduced Jacobian is the linear state matrix A(v) = [0 I; −M⁻¹(g K0 +
//! v² K2) −M⁻¹ v C1] beside a zero row and column for θ̇_R. Its outputs at
//! upright give M, F = 0, the contact's slope, and the partials of F:
//! ∂F/∂(φ, δ) = −(g K0 + v² K2), ∂F/∂(φ̇, δ̇) = −v C1, ∂F/∂θ̇_R = 0, the
//! forward equation's partials 0 and ∂z_Q/∂φ = ∂z_Q/∂δ = 0 (θ_B does not
//! follow lean or steer to first order, so the pitch's partials drop
//! out). The generated code solves M for the accelerations' partials as
//! the state rate solves it for the accelerations.

use std::collections::HashMap;

use symbolica::atom::{Atom, Symbol};

use super::{Check, Identity, appendix_a};
use crate::closed_forms::Derivation;
use crate::model::symbols::{self, expr};
use crate::nonlinear::model::Inputs;
use crate::program::Program;

/// The program's outputs at upright straight running at speed v: φ = δ =
/// θ_B = 0, φ̇ = δ̇ = 0, θ̇_R = −v / r_R, no torques.
fn at_upright(program: &Program) -> Result<Vec<Atom>, String> {
    let inputs = Inputs::new();
    let mut values: HashMap<Symbol, Atom> = HashMap::new();
    for (sin, cos) in [
        (inputs.sin_phi, inputs.cos_phi),
        (inputs.sin_theta_b, inputs.cos_theta_b),
        (inputs.sin_delta, inputs.cos_delta),
    ] {
        values.insert(sin, Atom::num(0));
        values.insert(cos, Atom::num(1));
    }
    values.insert(inputs.speeds[0], Atom::num(0));
    values.insert(inputs.speeds[1], Atom::num(0));
    values.insert(inputs.speeds[2], -expr("v")? / expr("r_R")?);
    for t in &inputs.torques {
        values.insert(*t, Atom::num(0));
    }
    Ok(program.evaluated(&values))
}

/// The checks, one per entry of A(v) and one for what must vanish.
pub fn checks(program: &Program, paper: &Derivation) -> Result<Vec<Check>, String> {
    let o = at_upright(program)?;
    let identity = Identity::new(&paper.definitions)?;
    let same = |a: &Atom, b: &Atom| identity.holds_quickly(a, b);
    let entry = |m: usize, k: usize| expr(appendix_a::ENTRIES[m][k]);
    let (g, v) = (Atom::var(symbols::symbols().g), expr("v")?);
    const J: &str = "Jacobian at upright";
    let mut checks = Vec::new();
    let coordinates = ["φ", "δ"];
    // M's lateral block and the forward inertia.
    for (i, row) in coordinates.iter().enumerate() {
        for (k, col) in coordinates.iter().enumerate() {
            checks.push(Check {
                name: format!("M_{row}{col} (Jacobian)"),
                pairs: vec![(
                    format!("{J} = A"),
                    same(&o[3 * i + k], &entry(0, 2 * i + k)?)?,
                )],
            });
        }
    }
    checks.push(Check {
        name: "(5.2) (Jacobian)".into(),
        pairs: vec![(
            format!("{J} = A"),
            same(&o[8], &expr(appendix_a::FORWARD_INERTIA)?)?,
        )],
    });
    // ∂F_i/∂q_k = −(g K0 + v² K2)_ik, ∂F_i/∂q̇_k = −v C1_ik; F's partials
    // along φ at 24.., along δ at 48.., along φ̇, δ̇ at 51.., 54...
    for (i, row) in coordinates.iter().enumerate() {
        for (k, col) in coordinates.iter().enumerate() {
            let stiffness = -(&g * entry(2, 2 * i + k)? + &v * &v * entry(3, 2 * i + k)?);
            let along = [24, 48][k];
            checks.push(Check {
                name: format!("∂F_{row}/∂{col} (Jacobian)"),
                pairs: vec![(
                    format!("{J} = −(g K0 + v² K2)"),
                    same(&o[along + i], &stiffness)?,
                )],
            });
            let damping = -(&v * entry(1, 2 * i + k)?);
            let along = [51, 54][k];
            checks.push(Check {
                name: format!("∂F_{row}/∂{col}̇ (Jacobian)"),
                pairs: vec![(format!("{J} = −v C1"), same(&o[along + i], &damping)?)],
            });
        }
    }
    // What vanishes: the lateral-forward coupling of M, F itself, the
    // forward equation's partials, the partials along θ̇_R and the
    // contact's slope along lean and steer.
    let zero = |what: &str, indices: &[usize]| Check {
        name: what.to_string(),
        pairs: indices
            .iter()
            .map(|&i| (format!("output {i} = {} (0)", o[i]), o[i].is_zero()))
            .collect(),
    };
    checks.push(zero("M_φθR, M_δθR (Jacobian)", &[2, 5, 6, 7]));
    checks.push(zero("F at upright (Jacobian)", &[9, 10, 11]));
    checks.push(zero("∂z_Q/∂φ, ∂z_Q/∂δ (Jacobian)", &[12, 14]));
    checks.push(zero(
        "∂F_θR/∂(φ, δ, φ̇, δ̇, θ̇_R) (Jacobian)",
        &[26, 50, 53, 56, 59],
    ));
    checks.push(zero("∂F/∂θ̇_R (Jacobian)", &[57, 58]));
    Ok(checks)
}
