//! The linear equations in the paper's canonical form (5.3),
//! M q̈ + v C1 q̇ + (g K0 + v² K2) q = f with q = (φ, δ): the form every
//! route arrives at and every emitter and proof reads, shared by all of
//! them and owned by none.

use symbolica::atom::{Atom, AtomCore, Symbol};

use crate::model::symbols::symbols;
use crate::tools::algebra::coefficient;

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

/// The 16 entries of M, C1, K0, K2, indexed `[matrix][2 * row + col]`
/// in the order of [`MATRICES`], and the inertia of the forward-speed
/// equation (5.2).
#[derive(Debug, Clone)]
pub struct Canonical {
    pub entries: [[Atom; 4]; 4],
    pub forward_inertia: Atom,
}

/// The 16 entries of the lean and steer equations, read off by
/// coefficient extraction and checked to leave nothing over: no F_Fy, ψ
/// or y_P, no term outside (5.3), and entries that hold parameters and
/// intermediate quantities only.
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
