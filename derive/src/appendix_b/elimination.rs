//! From the balances to the canonical form (5.3),
//! M q̈ + v C1 q̇ + (g K0 + v² K2) q = f, with q = (φ, δ).
//!
//! (B.2) is solved for F_Fy and put into (B.3); (B.6)–(B.7) replace ψ̇, ψ̈
//! and ÿ_P; the entries are read off by coefficient extraction, and the
//! result is checked to leave nothing over.

use symbolica::atom::{Atom, AtomCore, Symbol};
use symbolica::id::Replacement;

use crate::appendix_b::balances::{LEAN, STEER, YAW};
use crate::appendix_b::constraints::Kinematics;
use crate::tools::algebra::{coefficient, solve_linear};
use crate::tools::symbols::{expr, symbols};

/// The four matrices of (5.3), in this order everywhere.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Matrix {
    M,
    C1,
    K0,
    K2,
}

pub const MATRICES: [Matrix; 4] = [Matrix::M, Matrix::C1, Matrix::K0, Matrix::K2];

/// Row/column labels, φ then δ.
pub const COORDINATES: [&str; 2] = ["phi", "delta"];

impl Matrix {
    /// Lower-case name used in generated identifiers (`m`, `c1`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Matrix::M => "m",
            Matrix::C1 => "c1",
            Matrix::K0 => "k0",
            Matrix::K2 => "k2",
        }
    }

    /// The paper's symbol in LaTeX.
    pub fn latex(self) -> &'static str {
        match self {
            Matrix::M => r"\mathbf{M}",
            Matrix::C1 => r"\mathbf{C}_1",
            Matrix::K0 => r"\mathbf{K}_0",
            Matrix::K2 => r"\mathbf{K}_2",
        }
    }

    /// The paper's symbol in plain text.
    pub fn text(self) -> &'static str {
        match self {
            Matrix::M => "M",
            Matrix::C1 => "C1",
            Matrix::K0 => "K0",
            Matrix::K2 => "K2",
        }
    }

    /// Appendix A's equation number for this matrix.
    pub fn equation(self) -> &'static str {
        match self {
            Matrix::M => "A.20",
            Matrix::C1 => "A.26",
            Matrix::K0 => "A.22",
            Matrix::K2 => "A.24",
        }
    }

    /// Identifier of entry `k` (row-major), e.g. `m_phi_delta`.
    pub fn entry_name(self, k: usize) -> String {
        format!(
            "{}_{}_{}",
            self.name(),
            COORDINATES[k / 2],
            COORDINATES[k % 2]
        )
    }

    /// Entry `k` in the paper's notation: M_φδ, C1_φδ, ...
    pub fn entry_unicode(self, k: usize) -> String {
        const GREEK: [&str; 2] = ["φ", "δ"];
        format!("{}_{}{}", self.text(), GREEK[k / 2], GREEK[k % 2])
    }

    /// Entry `k` in LaTeX as the paper writes it: M_{φδ}, C_{1φδ}, K_{0φδ}.
    pub fn entry_latex(self, k: usize) -> String {
        const GREEK: [&str; 2] = [r"\phi", r"\delta"];
        let sub = format!("{}{}", GREEK[k / 2], GREEK[k % 2]);
        let (letter, index) = self.text().split_at(1);
        format!("{letter}_{{{index}{sub}}}")
    }

    /// The monomial whose coefficient is the entry in column `col`.
    fn key(self, col: usize) -> Atom {
        let s = symbols();
        let q = [s.phi, s.delta][col];
        let (v, g) = (Atom::var(s.v), Atom::var(s.g));
        match self {
            Matrix::M => Atom::var(q[2]),
            Matrix::C1 => v * Atom::var(q[1]),
            Matrix::K0 => g * Atom::var(q[0]),
            Matrix::K2 => v.pow(2) * Atom::var(q[0]),
        }
    }
}

/// The equations of motion after elimination, each as a residual that
/// vanishes: `lean` from (B.1), `steer` from (B.2)–(B.3).
#[derive(Debug, Clone)]
pub struct Equations {
    pub lean: Atom,
    pub steer: Atom,
}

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

/// The 16 entries of M, C1, K0, K2, indexed `[matrix][2 * row + col]`
/// in the order of [`MATRICES`], and the inertia of the forward-speed
/// equation (5.2).
#[derive(Debug, Clone)]
pub struct Canonical {
    pub entries: [[Atom; 4]; 4],
    pub forward_inertia: Atom,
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

/// The 16 entries of the lean and steer equations, checked as [`collect`]
/// describes.
pub fn collect_entries(eqs: &Equations) -> Result<[[Atom; 4]; 4], String> {
    let s = symbols();
    let rows = [
        ("lean", &eqs.lean, s.t_phi),
        ("steer", &eqs.steer, s.t_delta),
    ];
    let mut entries: [[Atom; 4]; 4] = Default::default();
    for (row, (name, eq, torque)) in rows.iter().enumerate() {
        for banned in [
            s.f_fy, s.psi[0], s.psi[1], s.psi[2], s.y_p[0], s.y_p[1], s.y_p[2],
        ] {
            if eq.contains_symbol(banned) {
                return Err(format!(
                    "the {name} equation still holds `{}` after elimination",
                    banned.get_stripped_name()
                ));
            }
        }
        // The generalized force enters as `- T` on the left-hand side.
        let mut rebuilt = -Atom::var(*torque);
        for (m, matrix) in MATRICES.iter().enumerate() {
            for col in 0..2 {
                let key = matrix.key(col);
                let entry = coefficient(eq, &key);
                check_entry(&entry, *matrix, row, col)?;
                rebuilt += &entry * &key;
                entries[m][2 * row + col] = entry;
            }
        }
        let rest = (*eq - &rebuilt).expand();
        if !rest.is_zero() {
            return Err(format!(
                "the {name} equation has terms outside the canonical form (5.3): {rest}"
            ));
        }
    }
    Ok(entries)
}

fn check_entry(entry: &Atom, matrix: Matrix, row: usize, col: usize) -> Result<(), String> {
    let s = symbols();
    let stray: Vec<Symbol> = entry
        .get_all_symbols(false)
        .into_iter()
        .filter(|&x| !s.is_parameter(x) && !s.is_intermediate(x))
        .collect();
    if stray.is_empty() {
        return Ok(());
    }
    let mut names: Vec<&str> = stray.iter().map(|x| x.get_stripped_name()).collect();
    names.sort_unstable();
    Err(format!(
        "{}_{}{} holds symbols that are neither parameters nor intermediate quantities: {}",
        matrix.text(),
        COORDINATES[row],
        COORDINATES[col],
        names.join(", ")
    ))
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
