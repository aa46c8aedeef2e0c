//! The no-slip constraints of the knife-edge wheels, small angles.
//!
//! (B.4) and (B.5) are stated; (B.6) and (B.7) are obtained from them here
//! by differentiation, subtraction and solving, as Appendix B describes.

use symbolica::atom::{Atom, AtomCore};

use crate::model::symbols::{expr, symbols};
use crate::tools::algebra::{d_dt, solve_linear};

/// (B.4) the rear contact P moves along the rear wheel's heading ψ.
pub const REAR_CONTACT: &str = "y_P_d - v*psi";
/// (B.5) lateral position of the front contact Q ...
pub const FRONT_CONTACT_POSITION: &str = "y_P + w*psi - c*delta*cos(lambda)";
/// ... and the heading of the front wheel, ψ + δ cos λ.
pub const FRONT_WHEEL_HEADING: &str = "psi + delta*cos(lambda)";

/// What the constraints give for the variables the balances hold.
#[derive(Debug, Clone)]
pub struct Kinematics {
    /// (B.6) ψ̇ = (v δ + c δ̇) cos λ / w
    pub psi_d: Atom,
    /// (B.6) ψ̈, its time derivative
    pub psi_dd: Atom,
    /// (B.7) ÿ_P = (v² δ + v c δ̇) cos λ / w
    pub y_p_dd: Atom,
}

pub fn derive() -> Result<Kinematics, String> {
    let s = symbols();
    let v = Atom::var(s.v);
    let rear = expr(REAR_CONTACT)?;
    // (B.5) Q moves along the front wheel's heading: d/dt y_Q = v (ψ + δ cos λ).
    let front = d_dt(&expr(FRONT_CONTACT_POSITION)?)? - &v * expr(FRONT_WHEEL_HEADING)?;
    // (B.6) subtracting (B.4) from (B.5) leaves an equation in ψ̇ alone.
    let difference = (front - &rear).expand();
    if difference.contains_symbol(s.y_p[1]) {
        return Err(format!("(B.5) − (B.4) still holds ẏ_P: {difference}"));
    }
    let psi_d = solve_linear(&difference, s.psi[1])?;
    let psi_dd = d_dt(&psi_d)?;
    // (B.7) differentiate (B.4) and use (B.6).
    let rear_d = d_dt(&rear)?
        .replace(Atom::var(s.psi[1]))
        .with(psi_d.clone());
    let y_p_dd = solve_linear(&rear_d, s.y_p[2])?;
    Ok(Kinematics {
        psi_d,
        psi_dd,
        y_p_dd,
    })
}
