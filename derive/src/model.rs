//! The model: the symbols of the derivation and the intermediate quantities
//! of Appendix A, (A.1)–(A.19), as expressions of the parameters.
//!
//! Every symbol is created here, in one fixed order, when the symbolica
//! worker starts (see [`crate::worker`]). Symbolica orders terms by symbol
//! creation order, so this makes the generated output reproducible.

use std::sync::OnceLock;

use symbolica::atom::{Atom, AtomCore, Symbol};
use symbolica::{symbol, try_parse};

use crate::params::PARAMETERS;

/// The namespace of every symbol of the derivation.
pub const NAMESPACE: &str = "derive";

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

/// The kinematic and force symbols of Appendix B, in creation order.
/// Suffix `_d` is a time derivative, `_dd` a second one.
pub const KINEMATICS: [&str; 21] = [
    "v",
    "phi",
    "phi_d",
    "phi_dd",
    "delta",
    "delta_d",
    "delta_dd",
    "psi",
    "psi_d",
    "psi_dd",
    "y_P",
    "y_P_d",
    "y_P_dd",
    "F_Fy",
    "T_Bphi",
    "T_Hdelta",
    "T_phi",
    "T_delta",
    "theta_R_d",
    "theta_R_dd",
    "s",
];

/// Symbols standing for the 16 matrix entries in the characteristic
/// polynomial, `[M, C1, K0, K2]`, each row-major (p = φ, d = δ).
pub const ENTRIES: [[&str; 4]; 4] = [
    ["M_pp", "M_pd", "M_dp", "M_dd"],
    ["C1_pp", "C1_pd", "C1_dp", "C1_dd"],
    ["K0_pp", "K0_pd", "K0_dp", "K0_dd"],
    ["K2_pp", "K2_pd", "K2_dp", "K2_dd"],
];

/// All symbols of the derivation, created once on the symbolica worker.
#[derive(Debug)]
pub struct Symbols {
    /// One per entry of [`PARAMETERS`], same order.
    pub parameters: Vec<Symbol>,
    /// One per entry of [`INTERMEDIATES`], same order.
    pub intermediates: Vec<Symbol>,
    pub lambda: Symbol,
    pub g: Symbol,
    pub c: Symbol,
    pub v: Symbol,
    pub phi: [Symbol; 3],
    pub delta: [Symbol; 3],
    pub psi: [Symbol; 3],
    pub y_p: [Symbol; 3],
    pub f_fy: Symbol,
    pub t_bphi: Symbol,
    pub t_hdelta: Symbol,
    pub t_phi: Symbol,
    pub t_delta: Symbol,
    pub theta_r: [Symbol; 2],
    /// The Laplace variable of the characteristic polynomial.
    pub s: Symbol,
    /// The matrix entries as symbols, laid out as [`ENTRIES`].
    pub entries: [[Symbol; 4]; 4],
    /// One per entry of [`KINEMATICS`], same order.
    pub kinematics: Vec<Symbol>,
}

pub(crate) fn named(name: &str) -> Symbol {
    symbol!(&format!("{NAMESPACE}::{name}"))
}

static SYMBOLS: OnceLock<Symbols> = OnceLock::new();

/// The symbols of the derivation. Only call this on the symbolica worker.
pub fn symbols() -> &'static Symbols {
    SYMBOLS.get_or_init(|| {
        let parameters: Vec<Symbol> = PARAMETERS.iter().map(|p| named(p.symbol)).collect();
        let intermediates = INTERMEDIATES.iter().map(|q| named(q.symbol)).collect();
        let k: Vec<Symbol> = KINEMATICS.iter().map(|n| named(n)).collect();
        Symbols {
            lambda: named("lambda"),
            g: named("g"),
            c: named("c"),
            parameters,
            intermediates,
            v: k[0],
            phi: [k[1], k[2], k[3]],
            delta: [k[4], k[5], k[6]],
            psi: [k[7], k[8], k[9]],
            y_p: [k[10], k[11], k[12]],
            f_fy: k[13],
            t_bphi: k[14],
            t_hdelta: k[15],
            t_phi: k[16],
            t_delta: k[17],
            theta_r: [k[18], k[19]],
            s: k[20],
            entries: ENTRIES.map(|row| row.map(named)),
            kinematics: k,
        }
    })
}

/// Parses an expression in the derivation's namespace and checks that it
/// uses declared symbols only.
pub fn expr(text: &str) -> Result<Atom, String> {
    let s = symbols();
    let atom = try_parse!(text, default_namespace = NAMESPACE)
        .map_err(|e| format!("cannot parse `{text}`: {e}"))?;
    for sym in atom.get_all_symbols(false) {
        if !s.is_declared(sym) {
            return Err(format!(
                "`{text}` uses the undeclared symbol `{}`",
                sym.get_stripped_name()
            ));
        }
    }
    Ok(atom)
}

impl Symbols {
    /// Whether `sym` is one of the symbols created here.
    pub fn is_declared(&self, sym: Symbol) -> bool {
        self.is_parameter(sym)
            || self.is_intermediate(sym)
            || self.entries.iter().flatten().any(|&e| e == sym)
            || self.kinematics.contains(&sym)
    }

    pub fn is_parameter(&self, sym: Symbol) -> bool {
        self.parameters.contains(&sym)
    }

    pub fn is_intermediate(&self, sym: Symbol) -> bool {
        self.intermediates.contains(&sym)
    }

    /// The intermediate quantity of `sym`, if it is one.
    pub fn intermediate(&self, sym: Symbol) -> Option<&'static Intermediate> {
        self.intermediates
            .iter()
            .position(|&s| s == sym)
            .map(|i| &INTERMEDIATES[i])
    }
}

/// The intermediate quantities with their definitions parsed, in order.
pub fn definitions() -> Result<Vec<(Symbol, Atom)>, String> {
    let s = symbols();
    INTERMEDIATES
        .iter()
        .zip(&s.intermediates)
        .map(|(q, &sym)| {
            expr(q.definition)
                .map(|d| (sym, d))
                .map_err(|e| format!("(${}) {}: {e}", q.equation, q.symbol))
        })
        .collect()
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
