//! Moore's principal parameterization (Moore & Hubbard 2019,
//! BicycleParameters' `Moore2019ParameterSet`) and its conversion to the
//! benchmark parameters, derived: each body's inertia is m·diag(k_aa²,
//! k_yy², k_bb²) about its principal axes, the a–b axes turned by α about
//! y from x–z; the rear frame B is the bicycle frame D and the rider P
//! combined (their mass centre, and the parallel-axis theorem about it);
//! a wheel's inertia is m k_aa² about a diameter and m k_yy² about its
//! axle. The conversion and its Jacobian are lowered to straight-line
//! programs as the linear closed forms are.
//!
//! The table [`PRINCIPAL`] drives the symbols, the generated struct and
//! the names BicycleParameters' files use; the symbols are created when
//! the conversion is derived, after every other derivation, so that the
//! other generated files do not depend on them.

use std::sync::OnceLock;

use symbolica::atom::{Atom, AtomCore, Symbol};

use crate::model::parameters::{PARAMETERS, Unit};
use crate::model::symbols::named;
use crate::program::Program;
use crate::tools::vector::{self, Matrix};

/// One principal parameter.
#[derive(Debug, Clone, Copy)]
pub struct PrincipalParameter {
    /// Field name in the generated Rust and C structs (`k_daa`).
    pub field: &'static str,
    /// BicycleParameters' name (`kDaa`).
    pub bicycle_parameters: &'static str,
    /// The notation in Unicode, for doc comments (`k_Daa`).
    pub unicode: &'static str,
    pub unit: Unit,
    pub description: &'static str,
}

const fn q(
    field: &'static str,
    bicycle_parameters: &'static str,
    unicode: &'static str,
    unit: Unit,
    description: &'static str,
) -> PrincipalParameter {
    PrincipalParameter {
        field,
        bicycle_parameters,
        unicode,
        unit,
        description,
    }
}

use Unit::{Kilogram as KG, Metre as M, NewtonPerKilogram as G, Radian as RAD};

/// The 33 principal parameters the dynamics depend on, in the order of
/// the generated struct: the geometry, then each body.
/// BicycleParameters' sets also carry the rider's drawn size (`lP`, `wP`)
/// and keys these imply; see the file reader.
pub const PRINCIPAL: [PrincipalParameter; 33] = [
    q("w", "w", "w", M, "wheelbase"),
    q("c", "c", "c", M, "trail"),
    q(
        "lambda",
        "lam",
        "λ",
        RAD,
        "steer axis tilt (from the vertical)",
    ),
    q("g", "g", "g", G, "gravity"),
    q("r_r", "rR", "r_R", M, "rear wheel radius"),
    q("m_r", "mR", "m_R", KG, "rear wheel mass"),
    q(
        "k_raa",
        "kRaa",
        "k_Raa",
        M,
        "rear wheel radius of gyration about a diameter",
    ),
    q(
        "k_ryy",
        "kRyy",
        "k_Ryy",
        M,
        "rear wheel radius of gyration about its axle",
    ),
    q("x_d", "xD", "x_D", M, "bicycle frame mass centre, x"),
    q("z_d", "zD", "z_D", M, "bicycle frame mass centre, z"),
    q("m_d", "mD", "m_D", KG, "bicycle frame mass"),
    q(
        "k_daa",
        "kDaa",
        "k_Daa",
        M,
        "bicycle frame radius of gyration about its principal axis a",
    ),
    q(
        "k_dyy",
        "kDyy",
        "k_Dyy",
        M,
        "bicycle frame radius of gyration about y",
    ),
    q(
        "k_dbb",
        "kDbb",
        "k_Dbb",
        M,
        "bicycle frame radius of gyration about its principal axis b",
    ),
    q(
        "alpha_d",
        "alphaD",
        "α_D",
        RAD,
        "bicycle frame principal axis a from x, about y",
    ),
    q("x_p", "xP", "x_P", M, "rider mass centre, x"),
    q("z_p", "zP", "z_P", M, "rider mass centre, z"),
    q("m_p", "mP", "m_P", KG, "rider mass"),
    q(
        "k_paa",
        "kPaa",
        "k_Paa",
        M,
        "rider radius of gyration about the principal axis a",
    ),
    q(
        "k_pyy",
        "kPyy",
        "k_Pyy",
        M,
        "rider radius of gyration about y",
    ),
    q(
        "k_pbb",
        "kPbb",
        "k_Pbb",
        M,
        "rider radius of gyration about the principal axis b",
    ),
    q(
        "alpha_p",
        "alphaP",
        "α_P",
        RAD,
        "rider principal axis a from x, about y",
    ),
    q("x_h", "xH", "x_H", M, "front frame mass centre, x"),
    q("z_h", "zH", "z_H", M, "front frame mass centre, z"),
    q("m_h", "mH", "m_H", KG, "front frame mass"),
    q(
        "k_haa",
        "kHaa",
        "k_Haa",
        M,
        "front frame radius of gyration about its principal axis a",
    ),
    q(
        "k_hyy",
        "kHyy",
        "k_Hyy",
        M,
        "front frame radius of gyration about y",
    ),
    q(
        "k_hbb",
        "kHbb",
        "k_Hbb",
        M,
        "front frame radius of gyration about its principal axis b",
    ),
    q(
        "alpha_h",
        "alphaH",
        "α_H",
        RAD,
        "front frame principal axis a from x, about y",
    ),
    q("r_f", "rF", "r_F", M, "front wheel radius"),
    q("m_f", "mF", "m_F", KG, "front wheel mass"),
    q(
        "k_faa",
        "kFaa",
        "k_Faa",
        M,
        "front wheel radius of gyration about a diameter",
    ),
    q(
        "k_fyy",
        "kFyy",
        "k_Fyy",
        M,
        "front wheel radius of gyration about its axle",
    ),
];

/// The three bodies whose principal axes are turned: D, P, H (fields of
/// their angles).
pub const ANGLES: [&str; 3] = ["alpha_d", "alpha_p", "alpha_h"];

/// The symbols of the principal parameterization.
#[derive(Debug)]
pub struct PrincipalSymbols {
    /// One per entry of [`PRINCIPAL`].
    pub parameters: Vec<Symbol>,
    /// sin α and cos α of each of [`ANGLES`], as plain symbols: the
    /// generated code computes them once.
    pub trig: [(Symbol, Symbol); 3],
    /// m_B = m_D + m_P, x_B, z_B: the combined rear frame's mass and mass
    /// centre, statements of the program.
    pub m_b: Symbol,
    pub x_b: Symbol,
    pub z_b: Symbol,
}

static SYMBOLS: OnceLock<PrincipalSymbols> = OnceLock::new();

/// The principal symbols, created on first use (after the other
/// derivations). Only call this on the symbolica worker.
pub fn principal_symbols() -> &'static PrincipalSymbols {
    SYMBOLS.get_or_init(|| {
        let parameters = PRINCIPAL
            .iter()
            .map(|p| named(&format!("principal_{}", p.field)))
            .collect();
        let trig = ANGLES.map(|a| {
            (
                named(&format!("principal_sin_{a}")),
                named(&format!("principal_cos_{a}")),
            )
        });
        PrincipalSymbols {
            parameters,
            trig,
            m_b: named("principal_m_b"),
            x_b: named("principal_x_b"),
            z_b: named("principal_z_b"),
        }
    })
}

/// The symbol of the principal parameter `field`.
pub fn p(field: &str) -> Result<Atom, String> {
    PRINCIPAL
        .iter()
        .position(|q| q.field == field)
        .map(|i| Atom::var(principal_symbols().parameters[i]))
        .ok_or_else(|| format!("no principal parameter `{field}`"))
}

/// The conversion, derived and lowered.
#[derive(Debug, Clone)]
pub struct Conversion {
    /// The 26 benchmark parameters in the order of Table 1, over the
    /// principal parameters, sin α, cos α and the statements m_B, x_B, z_B.
    pub benchmark: Vec<Atom>,
    /// m_B, x_B, z_B over the principal parameters.
    pub statements: Vec<(Symbol, String, Atom)>,
    /// The program of `to_benchmark()`: its outputs the 26 parameters.
    pub program: Program,
    /// The program of the Jacobian: its outputs ∂b_i/∂p_j, i over the
    /// benchmark parameters, j over [`PRINCIPAL`], row-major.
    pub jacobian: Program,
}

/// The inertia tensor, in x–y–z, of a body with principal moments
/// m k_aa², m k_yy², m k_bb² whose a axis is turned from x by α about y
/// (a rotation of the frame by −α, as BicycleParameters turns it).
fn rotated(m: &Atom, k: [&Atom; 3], (s, c): (Symbol, Symbol)) -> Matrix {
    let (s, c) = (Atom::var(s), Atom::var(c));
    let zero = || Atom::num(0);
    let principal: Matrix = [
        [m * k[0] * k[0], zero(), zero()],
        [zero(), m * k[1] * k[1], zero()],
        [zero(), zero(), m * k[2] * k[2]],
    ];
    // The frame turned by −α about y: sin(−α) = −sin α.
    let r: Matrix = [
        [c.clone(), zero(), s.clone()],
        [zero(), Atom::num(1), zero()],
        [-&s, zero(), c.clone()],
    ];
    vector::mul(&vector::mul(&r, &principal), &vector::transpose(&r))
}

/// The central inertia of a point mass `m` at `d` from the mass centre
/// (the parallel-axis theorem): m (|d|² 1 − d dᵀ).
fn parallel_axis(m: &Atom, d: &vector::Vector) -> Matrix {
    let d2 = vector::dot(d, d);
    let mut out = vector::mat_scale(&d2, &vector::identity());
    for (i, row) in out.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = &*x - &d[i] * &d[j];
        }
    }
    vector::mat_scale(m, &out)
}

/// Derives the conversion and lowers it and its Jacobian.
pub fn derive() -> Result<Conversion, String> {
    let syms = principal_symbols();
    let zero = Atom::num(0);
    let [m_d, m_p] = [p("m_d")?, p("m_p")?];
    let (m_b, x_b, z_b) = (
        Atom::var(syms.m_b),
        Atom::var(syms.x_b),
        Atom::var(syms.z_b),
    );
    let statements = vec![
        (syms.m_b, "m_b".to_string(), &m_d + &m_p),
        (
            syms.x_b,
            "x_b".to_string(),
            (&m_d * p("x_d")? + &m_p * p("x_p")?) / &m_b,
        ),
        (
            syms.z_b,
            "z_b".to_string(),
            (&m_d * p("z_d")? + &m_p * p("z_p")?) / &m_b,
        ),
    ];
    let body = |name: &str, angle: usize| -> Result<(Atom, vector::Vector, Matrix), String> {
        let m = p(&format!("m_{name}"))?;
        let com = [
            p(&format!("x_{name}"))?,
            zero.clone(),
            p(&format!("z_{name}"))?,
        ];
        let k = [
            p(&format!("k_{name}aa"))?,
            p(&format!("k_{name}yy"))?,
            p(&format!("k_{name}bb"))?,
        ];
        let inertia = rotated(&m, [&k[0], &k[1], &k[2]], syms.trig[angle]);
        Ok((m, com, inertia))
    };
    let (_, com_d, i_d) = body("d", 0)?;
    let (_, com_p, i_p) = body("p", 1)?;
    let (_, _, i_h) = body("h", 2)?;
    let com_b = [x_b.clone(), zero.clone(), z_b.clone()];
    let i_b = vector::mat_add(
        &vector::mat_add(&i_d, &parallel_axis(&m_d, &vector::sub(&com_d, &com_b))),
        &vector::mat_add(&i_p, &parallel_axis(&m_p, &vector::sub(&com_p, &com_b))),
    );
    let wheel = |name: &str| -> Result<(Atom, Atom), String> {
        let m = p(&format!("m_{name}"))?;
        let (aa, yy) = (p(&format!("k_{name}aa"))?, p(&format!("k_{name}yy"))?);
        Ok((&m * &aa * &aa, &m * &yy * &yy))
    };
    let (i_rxx, i_ryy) = wheel("r")?;
    let (i_fxx, i_fyy) = wheel("f")?;
    let value = |field: &str| -> Result<Atom, String> {
        Ok(match field {
            "x_b" => x_b.clone(),
            "z_b" => z_b.clone(),
            "m_b" => m_b.clone(),
            "i_bxx" => i_b[0][0].clone(),
            "i_byy" => i_b[1][1].clone(),
            "i_bzz" => i_b[2][2].clone(),
            "i_bxz" => i_b[0][2].clone(),
            "i_hxx" => i_h[0][0].clone(),
            "i_hyy" => i_h[1][1].clone(),
            "i_hzz" => i_h[2][2].clone(),
            "i_hxz" => i_h[0][2].clone(),
            "i_rxx" => i_rxx.clone(),
            "i_ryy" => i_ryy.clone(),
            "i_fxx" => i_fxx.clone(),
            "i_fyy" => i_fyy.clone(),
            same => p(same)?,
        })
    };
    let benchmark = PARAMETERS
        .iter()
        .map(|b| value(b.field))
        .collect::<Result<Vec<Atom>, String>>()?;
    let names = |s: Symbol| name_of(s);
    let program = Program::lower_in("principal", &statements, &benchmark, &names)
        .map_err(|e| format!("to_benchmark(): {e}"))?;
    // ∂/∂p through the statements; for an angle, ∂/∂α = cos α ∂/∂(sin α)
    // − sin α ∂/∂(cos α).
    let mut wrt: Vec<(Symbol, String)> = syms
        .parameters
        .iter()
        .zip(&PRINCIPAL)
        .map(|(s, q)| (*s, q.field.to_string()))
        .collect();
    for (a, (s, c)) in ANGLES.iter().zip(syms.trig) {
        wrt.push((s, format!("sin_{a}")));
        wrt.push((c, format!("cos_{a}")));
    }
    let partials = program
        .gradient(&wrt, &names)
        .map_err(|e| format!("the Jacobian: {e}"))?;
    let n = PARAMETERS.len();
    let group = |k: usize| &partials.outputs[k * n..(k + 1) * n];
    let mut columns: Vec<Vec<Atom>> = (0..PRINCIPAL.len()).map(|j| group(j).to_vec()).collect();
    for (k, (a, (s, c))) in ANGLES.iter().zip(syms.trig).enumerate() {
        let j = PRINCIPAL
            .iter()
            .position(|q| q.field == *a)
            .ok_or_else(|| format!("no angle `{a}`"))?;
        let (by_sin, by_cos) = (
            group(PRINCIPAL.len() + 2 * k),
            group(PRINCIPAL.len() + 2 * k + 1),
        );
        for (i, column) in columns[j].iter_mut().enumerate() {
            *column = (&*column + Atom::var(c) * &by_sin[i] - Atom::var(s) * &by_cos[i]).expand();
        }
    }
    let outputs: Vec<Atom> = (0..n)
        .flat_map(|i| columns.iter().map(move |col| col[i].clone()))
        .collect();
    let definitions: Vec<(Symbol, String, Atom)> = partials
        .statements
        .iter()
        .map(|s| (s.symbol, s.name.clone(), s.value.clone()))
        .collect();
    let jacobian = Program::lower_in("principal_jacobian", &definitions, &outputs, &names)
        .map_err(|e| format!("the Jacobian: {e}"))?;
    Ok(Conversion {
        benchmark,
        statements,
        program,
        jacobian,
    })
}

/// The code's name of a principal symbol: its field, or `sin_alpha_d`.
pub fn name_of(s: Symbol) -> Option<String> {
    let syms = principal_symbols();
    if let Some(i) = syms.parameters.iter().position(|&x| x == s) {
        return Some(PRINCIPAL[i].field.to_string());
    }
    for (a, (sin, cos)) in ANGLES.iter().zip(syms.trig) {
        if s == sin {
            return Some(format!("sin_{a}"));
        }
        if s == cos {
            return Some(format!("cos_{a}"));
        }
    }
    None
}

/// How the generated code spells every principal symbol: `p.k_daa` (or
/// `p->k_daa`), `sin_alpha_d`, beside a program's own statements.
pub fn code_names(program: &Program, c: bool) -> crate::program::Names {
    let syms = principal_symbols();
    let access = if c { "p->" } else { "p." };
    let mut names = program.names();
    for (s, q) in syms.parameters.iter().zip(&PRINCIPAL) {
        names.insert(*s, format!("{access}{}", q.field));
    }
    for (a, (sin, cos)) in ANGLES.iter().zip(syms.trig) {
        names.insert(sin, format!("sin_{a}"));
        names.insert(cos, format!("cos_{a}"));
    }
    names
}

/// sin² α + cos² α = 1 for each angle, as (sin, cos) symbol pairs, for the
/// proofs.
pub fn unit_circles() -> [(Symbol, Symbol); 3] {
    principal_symbols().trig
}
