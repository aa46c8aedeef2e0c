//! The one symbol table of the derivation.
//!
//! Every symbol is created here, in one fixed order, when the symbolica
//! worker starts (see [`crate::tools::worker`]). Symbolica orders terms by
//! symbol creation order, so this makes the generated output reproducible.
//! Symbols are namespaced by the crate that creates them; creating them
//! all here keeps them in one namespace.

use std::sync::OnceLock;

use symbolica::atom::{Atom, AtomCore, Symbol};
use symbolica::{symbol, try_parse};

use crate::model::intermediates::{INTERMEDIATES, Intermediate};
use crate::model::parameters::PARAMETERS;

/// The namespace of every symbol of the derivation.
pub const NAMESPACE: &str = "derive";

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
    /// The first-principles derivation's own symbols.
    pub bodies: BodySymbols,
    /// The nonlinear equations' own symbols.
    pub nonlinear: NonlinearSymbols,
}

pub(crate) fn named(name: &str) -> Symbol {
    symbol!(&format!("{NAMESPACE}::{name}"))
}

/// A quantity the generated code computes on the way (`inv_w`), named
/// apart from the derivation's own symbols.
pub fn temporary(name: &str) -> Symbol {
    named(&format!("code_{name}"))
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
            bodies: BodySymbols {
                sin_lambda: named("sin_lambda"),
                cos_lambda: named("cos_lambda"),
                theta_b: named("theta_B"),
                x_p_d: named("x_P_d"),
                theta_f_d: named("theta_F_d"),
                f_r: [named("F_Rx"), named("F_Ry"), named("F_Rz")],
                f_f: [named("F_Fx"), k[13], named("F_Fz")],
                t_theta_r: named("T_thetaR"),
                sin_spin: named("sin_theta"),
                cos_spin: named("cos_theta"),
            },
            nonlinear: NonlinearSymbols {
                sin_phi: named("sin_phi"),
                cos_phi: named("cos_phi"),
                sin_theta_b: named("sin_theta_B"),
                cos_theta_b: named("cos_theta_B"),
                sin_delta: named("sin_delta"),
                cos_delta: named("cos_delta"),
                sin_psi: named("sin_psi"),
                cos_psi: named("cos_psi"),
            },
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

/// The symbols only the first-principles derivation ([`crate::bodies`])
/// uses, created after the others.
#[derive(Debug)]
pub struct BodySymbols {
    /// sin λ and cos λ as plain symbols, reduced modulo sin² + cos² = 1.
    pub sin_lambda: Symbol,
    pub cos_lambda: Symbol,
    /// Rear-frame pitch θ_B.
    pub theta_b: Symbol,
    /// Forward speed of P, ẋ_P, and the front wheel's spin rate θ̇_F.
    pub x_p_d: Symbol,
    pub theta_f_d: Symbol,
    /// Ground forces on the rear and front wheel, (x, y, z); `f_f[1]` is
    /// Appendix B's F_Fy.
    pub f_r: [Symbol; 3],
    pub f_f: [Symbol; 3],
    /// Torque of the rear frame on the rear wheel about the axle.
    pub t_theta_r: Symbol,
    /// sin and cos of a wheel's spin angle, to show that it drops out.
    pub sin_spin: Symbol,
    pub cos_spin: Symbol,
}

/// The symbols only the nonlinear equations ([`crate::nonlinear`]) use:
/// the sines and cosines of the configuration angles, which the generated
/// code computes once from the state.
#[derive(Debug)]
pub struct NonlinearSymbols {
    pub sin_phi: Symbol,
    pub cos_phi: Symbol,
    pub sin_theta_b: Symbol,
    pub cos_theta_b: Symbol,
    pub sin_delta: Symbol,
    pub cos_delta: Symbol,
    pub sin_psi: Symbol,
    pub cos_psi: Symbol,
}

/// The field of the parameter `s` (`m_r`), if it is one.
pub fn parameter_field(s: symbolica::atom::Symbol) -> Option<String> {
    symbols()
        .parameters
        .iter()
        .position(|&p| p == s)
        .map(|i| crate::model::parameters::PARAMETERS[i].field.to_string())
}
