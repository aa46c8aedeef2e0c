//! The intermediate quantities of Appendix A, (A.1)–(A.19), as expressions
//! of the parameters.

use symbolica::atom::{Atom, AtomCore, Symbol};

use crate::tools::symbols::{expr, symbols};

/// One intermediate quantity of Appendix A.
#[derive(Debug, Clone, Copy)]
pub struct Intermediate {
    /// Symbol name in the derivation (`I_Alx`).
    pub symbol: &'static str,
    /// Field name in the generated Rust and C (`i_a_lambda_x`).
    pub field: &'static str,
    /// The paper's notation in LaTeX.
    pub latex: &'static str,
    /// The paper's notation in Unicode, for doc comments.
    pub unicode: &'static str,
    /// Equation number in Appendix A.
    pub equation: &'static str,
    pub description: &'static str,
    /// Definition in terms of parameters and earlier intermediates.
    pub definition: &'static str,
}

const fn q(
    symbol: &'static str,
    field: &'static str,
    latex: &'static str,
    unicode: &'static str,
    equation: &'static str,
    description: &'static str,
    definition: &'static str,
) -> Intermediate {
    Intermediate {
        symbol,
        field,
        latex,
        unicode,
        equation,
        description,
        definition,
    }
}

/// Appendix A, (A.1)–(A.19), in the paper's order (each depends only on
/// parameters and on quantities above it).
pub const INTERMEDIATES: [Intermediate; 23] = [
    q(
        "m_T",
        "m_t",
        "m_T",
        "m_T",
        "A.1",
        "total mass",
        "m_R + m_B + m_H + m_F",
    ),
    q(
        "x_T",
        "x_t",
        "x_T",
        "x_T",
        "A.2",
        "total centre of mass, x",
        "(x_B*m_B + x_H*m_H + w*m_F)/m_T",
    ),
    q(
        "z_T",
        "z_t",
        "z_T",
        "z_T",
        "A.3",
        "total centre of mass, z",
        "(-r_R*m_R + z_B*m_B + z_H*m_H - r_F*m_F)/m_T",
    ),
    q(
        "I_Txx",
        "i_txx",
        "I_{Txx}",
        "I_Txx",
        "A.4",
        "total inertia about P, xx",
        "I_Rxx + I_Bxx + I_Hxx + I_Fxx + m_R*r_R^2 + m_B*z_B^2 + m_H*z_H^2 + m_F*r_F^2",
    ),
    q(
        "I_Txz",
        "i_txz",
        "I_{Txz}",
        "I_Txz",
        "A.5",
        "total inertia about P, xz",
        "I_Bxz + I_Hxz - m_B*x_B*z_B - m_H*x_H*z_H + m_F*w*r_F",
    ),
    q(
        "I_Rzz",
        "i_rzz",
        "I_{Rzz}",
        "I_Rzz",
        "A.6",
        "rear wheel inertia, zz (axisymmetric)",
        "I_Rxx",
    ),
    q(
        "I_Fzz",
        "i_fzz",
        "I_{Fzz}",
        "I_Fzz",
        "A.6",
        "front wheel inertia, zz (axisymmetric)",
        "I_Fxx",
    ),
    q(
        "I_Tzz",
        "i_tzz",
        "I_{Tzz}",
        "I_Tzz",
        "A.7",
        "total inertia about P, zz",
        "I_Rzz + I_Bzz + I_Hzz + I_Fzz + m_B*x_B^2 + m_H*x_H^2 + m_F*w^2",
    ),
    q(
        "m_A",
        "m_a",
        "m_A",
        "m_A",
        "A.8",
        "front assembly mass",
        "m_H + m_F",
    ),
    q(
        "x_A",
        "x_a",
        "x_A",
        "x_A",
        "A.9",
        "front assembly centre of mass, x",
        "(x_H*m_H + w*m_F)/m_A",
    ),
    q(
        "z_A",
        "z_a",
        "z_A",
        "z_A",
        "A.9",
        "front assembly centre of mass, z",
        "(z_H*m_H - r_F*m_F)/m_A",
    ),
    q(
        "I_Axx",
        "i_axx",
        "I_{Axx}",
        "I_Axx",
        "A.10",
        "front assembly inertia about its centre of mass, xx",
        "I_Hxx + I_Fxx + m_H*(z_H - z_A)^2 + m_F*(r_F + z_A)^2",
    ),
    q(
        "I_Axz",
        "i_axz",
        "I_{Axz}",
        "I_Axz",
        "A.11",
        "front assembly inertia about its centre of mass, xz",
        "I_Hxz - m_H*(x_H - x_A)*(z_H - z_A) + m_F*(w - x_A)*(r_F + z_A)",
    ),
    q(
        "I_Azz",
        "i_azz",
        "I_{Azz}",
        "I_Azz",
        "A.12",
        "front assembly inertia about its centre of mass, zz",
        "I_Hzz + I_Fzz + m_H*(x_H - x_A)^2 + m_F*(w - x_A)^2",
    ),
    q(
        "u_A",
        "u_a",
        "u_A",
        "u_A",
        "A.13",
        "perpendicular distance of the front assembly centre of mass from the steer axis",
        "(x_A - w - c)*cos(lambda) - z_A*sin(lambda)",
    ),
    q(
        "I_All",
        "i_a_lambda_lambda",
        r"I_{A\lambda\lambda}",
        "I_Aλλ",
        "A.14",
        "front assembly inertia about the steer axis",
        "m_A*u_A^2 + I_Axx*sin(lambda)^2 + 2*I_Axz*sin(lambda)*cos(lambda) + I_Azz*cos(lambda)^2",
    ),
    q(
        "I_Alx",
        "i_a_lambda_x",
        r"I_{A\lambda x}",
        "I_Aλx",
        "A.15",
        "front assembly product of inertia, steer axis and x",
        "-m_A*u_A*z_A + I_Axx*sin(lambda) + I_Axz*cos(lambda)",
    ),
    q(
        "I_Alz",
        "i_a_lambda_z",
        r"I_{A\lambda z}",
        "I_Aλz",
        "A.16",
        "front assembly product of inertia, steer axis and z",
        "m_A*u_A*x_A + I_Axz*sin(lambda) + I_Azz*cos(lambda)",
    ),
    q(
        "mu",
        "mu",
        r"\mu",
        "μ",
        "A.17",
        "ratio of mechanical trail to wheelbase",
        "c/w*cos(lambda)",
    ),
    q(
        "S_R",
        "s_r",
        "S_R",
        "S_R",
        "A.18",
        "rear wheel gyrostatic coefficient",
        "I_Ryy/r_R",
    ),
    q(
        "S_F",
        "s_f",
        "S_F",
        "S_F",
        "A.18",
        "front wheel gyrostatic coefficient",
        "I_Fyy/r_F",
    ),
    q(
        "S_T",
        "s_t",
        "S_T",
        "S_T",
        "A.18",
        "total gyrostatic coefficient",
        "S_R + S_F",
    ),
    q(
        "S_A",
        "s_a",
        "S_A",
        "S_A",
        "A.19",
        "frequently appearing static moment term",
        "m_A*u_A + mu*m_T*x_T",
    ),
];

/// The intermediate quantities with their definitions parsed, in order.
pub fn definitions() -> Result<Vec<(Symbol, Atom)>, String> {
    let s = symbols();
    INTERMEDIATES
        .iter()
        .zip(&s.intermediates)
        .map(|(q, &sym)| {
            expr(q.definition)
                .map(|d| (sym, d))
                .map_err(|e| named(q, e))
        })
        .collect()
}

/// An error about quantity `q`, named by its equation and symbol.
fn named(q: &Intermediate, e: impl std::fmt::Display) -> String {
    format!("({}) {}: {e}", q.equation, q.symbol)
}

/// Replaces every intermediate quantity in `e` by its definition,
/// recursively, leaving an expression of the parameters only.
pub fn in_parameters(e: &Atom, defs: &[(Symbol, Atom)]) -> Atom {
    let mut out = e.clone();
    // Later quantities depend on earlier ones only: substitute from the last.
    for (sym, def) in defs.iter().rev() {
        if out.contains_symbol(*sym) {
            out = out.replace(Atom::var(*sym)).with(def.clone());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::{INTERMEDIATES, named};

    #[test]
    fn errors_name_the_equation_and_the_quantity() {
        let q = &INTERMEDIATES[0];
        assert_eq!(
            named(q, "not an expression"),
            format!("({}) {}: not an expression", q.equation, q.symbol)
        );
        assert!(!named(q, "x").contains('$'));
    }
}
