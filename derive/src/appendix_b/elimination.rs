//! From the balances to the canonical form (5.3),
//! M q̈ + v C1 q̇ + (g K0 + v² K2) q = f, with q = (φ, δ).
//!
//! (B.2) is solved for F_Fy and put into (B.3); (B.6)–(B.7) replace ψ̇, ψ̈
//! and ÿ_P; the entries are read off by coefficient extraction, and the
//! result is checked to leave nothing over.

use symbolica::atom::{Atom, AtomCore};
use symbolica::id::Replacement;

use crate::appendix_b::balances::{LEAN, STEER, YAW};
use crate::appendix_b::constraints::Kinematics;
use crate::canonical::{Canonical, Equations, collect_entries};
use crate::model::symbols::{expr, symbols};
use crate::tools::algebra::{coefficient, solve_linear};

/// Applies (B.6)–(B.7) and eliminates F_Fy.
pub fn eliminate(k: &Kinematics) -> Result<Equations, String> {
    let s = symbols();
    let constraints = [
        Replacement::new(Atom::var(s.psi[1]).to_pattern(), k.psi_d.to_pattern()),
        Replacement::new(Atom::var(s.psi[2]).to_pattern(), k.psi_dd.to_pattern()),
        Replacement::new(Atom::var(s.y_p[2]).to_pattern(), k.y_p_dd.to_pattern()),
        // The applied torques become the generalized forces T_φ and T_δ.
        Replacement::new(
            Atom::var(s.t_bphi).to_pattern(),
            Atom::var(s.t_phi).to_pattern(),
        ),
        Replacement::new(
            Atom::var(s.t_hdelta).to_pattern(),
            Atom::var(s.t_delta).to_pattern(),
        ),
    ];
    let constrain = |e: Atom| e.replace_multiple(&constraints).expand();

    let lean = constrain(LEAN.residual()?);
    let f_fy = solve_linear(&YAW.residual()?, s.f_fy)?;
    let steer = constrain(STEER.residual()?.replace(Atom::var(s.f_fy)).with(f_fy));
    Ok(Equations { lean, steer })
}

/// Reads the canonical form off the equations and checks that nothing is
/// left over: no F_Fy, ψ or y_P, no term outside (5.3), and entries that
/// hold parameters and intermediate quantities only.
pub fn collect(eqs: &Equations) -> Result<Canonical, String> {
    Ok(Canonical {
        entries: collect_entries(eqs)?,
        forward_inertia: forward_inertia()?,
    })
}

/// (5.2): the forward-speed equation's inertia, from the kinetic energy of
/// upright straight running, T = ½ m_T v² + ½ I_Ryy θ̇_R² + ½ I_Fyy θ̇_F²,
/// with v = −r_R θ̇_R and the front wheel rolling at r_F θ̇_F = r_R θ̇_R.
/// Lagrange: d/dt ∂T/∂θ̇_R = T_θR, and the coefficient of θ̈_R is the inertia.
fn forward_inertia() -> Result<Atom, String> {
    let s = symbols();
    let [rate, accel] = s.theta_r;
    let energy =
        expr("m_T*(r_R*theta_R_d)^2/2 + I_Ryy*theta_R_d^2/2 + I_Fyy*(r_R/r_F*theta_R_d)^2/2")?;
    let momentum = energy.derivative(rate);
    // d/dt of a momentum linear in θ̇_R, with θ_R itself absent.
    let rate_of_momentum = momentum.derivative(rate) * Atom::var(accel);
    let inertia = coefficient(&rate_of_momentum.expand(), &Atom::var(accel));
    if inertia.contains_symbol(rate) || inertia.contains_symbol(accel) {
        return Err(format!("(5.2) is not linear in θ̈_R: {inertia}"));
    }
    Ok(inertia)
}
