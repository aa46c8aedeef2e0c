//! Appendix B, (B.1)–(B.3): the linearized angular-momentum balances, with
//! the no-slip constraints replaced by the unknown lateral contact force
//! F_Fy. They are stated in the paper's own variables: ÿ_P, ψ̇, ψ̈, φ, δ and
//! their rates, and the intermediate quantities of Appendix A.

use symbolica::atom::Atom;

use crate::model::symbols::expr;

/// One balance as `lhs = rhs`.
pub struct Balance {
    pub equation: &'static str,
    pub name: &'static str,
    pub lhs: &'static str,
    pub rhs: &'static str,
}

/// (B.1) lean, about the line where the rear frame plane meets the ground.
pub const LEAN: Balance = Balance {
    equation: "B.1",
    name: "lean",
    lhs: "-m_T*y_P_dd*z_T + I_Txx*phi_dd + I_Txz*psi_dd + I_Alx*delta_dd \
          + psi_d*v*S_T + delta_d*v*S_F*cos(lambda)",
    rhs: "T_Bphi - g*m_T*z_T*phi + g*S_A*delta",
};

/// (B.2) yaw, about the vertical axis through P.
pub const YAW: Balance = Balance {
    equation: "B.2",
    name: "yaw",
    lhs: "m_T*y_P_dd*x_T + I_Txz*phi_dd + I_Tzz*psi_dd + I_Alz*delta_dd \
          - phi_d*v*S_T - delta_d*v*S_F*sin(lambda)",
    rhs: "w*F_Fy",
};

/// (B.3) steer, about the steer axis, front assembly only.
pub const STEER: Balance = Balance {
    equation: "B.3",
    name: "steer",
    lhs: "m_A*y_P_dd*u_A + I_Alx*phi_dd + I_Alz*psi_dd + I_All*delta_dd \
          + v*S_F*(-phi_d*cos(lambda) + psi_d*sin(lambda))",
    rhs: "T_Hdelta - c*F_Fy*cos(lambda) + g*(phi + delta*sin(lambda))*S_A",
};

impl Balance {
    /// The balance as one expression `lhs - rhs` that vanishes.
    pub fn residual(&self) -> Result<Atom, String> {
        let wrap = |e: String| format!("({}) {} balance: {e}", self.equation, self.name);
        Ok(expr(self.lhs).map_err(wrap)? - expr(self.rhs).map_err(wrap)?)
    }
}
