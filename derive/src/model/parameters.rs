//! The parameters of Table 1: one table that drives the symbols of the
//! derivation, the Rust struct, the C struct and the LaTeX notation table.

/// Unit of a parameter, rendered for doc comments and for LaTeX.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    Metre,
    Radian,
    Kilogram,
    KilogramMetreSquared,
    NewtonPerKilogram,
}

impl Unit {
    /// Plain-text form, used in doc comments of the generated Rust and C.
    pub fn text(self) -> &'static str {
        match self {
            Unit::Metre => "m",
            Unit::Radian => "rad",
            Unit::Kilogram => "kg",
            Unit::KilogramMetreSquared => "kg m^2",
            Unit::NewtonPerKilogram => "N/kg",
        }
    }

    /// LaTeX form, used in the notation table of the appendix.
    pub fn latex(self) -> &'static str {
        match self {
            Unit::Metre => r"\mathrm{m}",
            Unit::Radian => r"\mathrm{rad}",
            Unit::Kilogram => r"\mathrm{kg}",
            Unit::KilogramMetreSquared => r"\mathrm{kg\,m^2}",
            Unit::NewtonPerKilogram => r"\mathrm{N/kg}",
        }
    }
}

/// An exact benchmark value from Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Value {
    /// A decimal number, written exactly as in the paper.
    Decimal(&'static str),
    /// π divided by an integer (the steer axis tilt λ = π/10).
    PiOver(u32),
}

/// One parameter of the benchmark bicycle.
#[derive(Debug, Clone, Copy)]
pub struct Parameter {
    /// Field name in the generated Rust and C structs (`i_bxx`).
    pub field: &'static str,
    /// The name BicycleParameters gives it in its parameter files (`IBxx`).
    pub bicycle_parameters: &'static str,
    /// Symbol name in the derivation (`I_Bxx`).
    pub symbol: &'static str,
    /// The paper's notation in LaTeX (`I_{Bxx}`).
    pub latex: &'static str,
    /// The paper's notation in Unicode, for doc comments (`I_Bxx`).
    pub unicode: &'static str,
    pub unit: Unit,
    pub description: &'static str,
    /// Table 1's benchmark value.
    pub benchmark: Value,
}

#[allow(clippy::too_many_arguments)]
const fn p(
    field: &'static str,
    bicycle_parameters: &'static str,
    symbol: &'static str,
    latex: &'static str,
    unicode: &'static str,
    unit: Unit,
    description: &'static str,
    benchmark: Value,
) -> Parameter {
    Parameter {
        field,
        bicycle_parameters,
        symbol,
        latex,
        unicode,
        unit,
        description,
        benchmark,
    }
}

use Unit::{Kilogram as KG, KilogramMetreSquared as KGM2, Metre as M};
use Value::Decimal as D;

/// Table 1 of Meijaard et al. (2007), in the paper's order. The paper counts
/// 25 parameters; gravity `g` is listed with them because the equations
/// depend on it.
pub const PARAMETERS: [Parameter; 26] = [
    p("w", "w", "w", "w", "w", M, "wheelbase", D("1.02")),
    p("c", "c", "c", "c", "c", M, "trail", D("0.08")),
    p(
        "lambda",
        "lam",
        "lambda",
        r"\lambda",
        "λ",
        Unit::Radian,
        "steer axis tilt (from the vertical)",
        Value::PiOver(10),
    ),
    p(
        "g",
        "g",
        "g",
        "g",
        "g",
        Unit::NewtonPerKilogram,
        "gravity",
        D("9.81"),
    ),
    p(
        "r_r",
        "rR",
        "r_R",
        "r_R",
        "r_R",
        M,
        "rear wheel radius",
        D("0.3"),
    ),
    p(
        "m_r",
        "mR",
        "m_R",
        "m_R",
        "m_R",
        KG,
        "rear wheel mass",
        D("2"),
    ),
    p(
        "i_rxx",
        "IRxx",
        "I_Rxx",
        "I_{Rxx}",
        "I_Rxx",
        KGM2,
        "rear wheel moment of inertia about its diameter",
        D("0.0603"),
    ),
    p(
        "i_ryy",
        "IRyy",
        "I_Ryy",
        "I_{Ryy}",
        "I_Ryy",
        KGM2,
        "rear wheel moment of inertia about its axle",
        D("0.12"),
    ),
    p(
        "x_b",
        "xB",
        "x_B",
        "x_B",
        "x_B",
        M,
        "rear frame centre of mass, x",
        D("0.3"),
    ),
    p(
        "z_b",
        "zB",
        "z_B",
        "z_B",
        "z_B",
        M,
        "rear frame centre of mass, z (down)",
        D("-0.9"),
    ),
    p(
        "m_b",
        "mB",
        "m_B",
        "m_B",
        "m_B",
        KG,
        "rear frame mass (with rider)",
        D("85"),
    ),
    p(
        "i_bxx",
        "IBxx",
        "I_Bxx",
        "I_{Bxx}",
        "I_Bxx",
        KGM2,
        "rear frame inertia, xx",
        D("9.2"),
    ),
    p(
        "i_byy",
        "IByy",
        "I_Byy",
        "I_{Byy}",
        "I_Byy",
        KGM2,
        "rear frame inertia, yy",
        D("11"),
    ),
    p(
        "i_bzz",
        "IBzz",
        "I_Bzz",
        "I_{Bzz}",
        "I_Bzz",
        KGM2,
        "rear frame inertia, zz",
        D("2.8"),
    ),
    p(
        "i_bxz",
        "IBxz",
        "I_Bxz",
        "I_{Bxz}",
        "I_Bxz",
        KGM2,
        "rear frame inertia, xz",
        D("2.4"),
    ),
    p(
        "x_h",
        "xH",
        "x_H",
        "x_H",
        "x_H",
        M,
        "front frame centre of mass, x",
        D("0.9"),
    ),
    p(
        "z_h",
        "zH",
        "z_H",
        "z_H",
        "z_H",
        M,
        "front frame centre of mass, z (down)",
        D("-0.7"),
    ),
    p(
        "m_h",
        "mH",
        "m_H",
        "m_H",
        "m_H",
        KG,
        "front frame mass",
        D("4"),
    ),
    p(
        "i_hxx",
        "IHxx",
        "I_Hxx",
        "I_{Hxx}",
        "I_Hxx",
        KGM2,
        "front frame inertia, xx",
        D("0.05892"),
    ),
    p(
        "i_hyy",
        "IHyy",
        "I_Hyy",
        "I_{Hyy}",
        "I_Hyy",
        KGM2,
        "front frame inertia, yy",
        D("0.06"),
    ),
    p(
        "i_hzz",
        "IHzz",
        "I_Hzz",
        "I_{Hzz}",
        "I_Hzz",
        KGM2,
        "front frame inertia, zz",
        D("0.00708"),
    ),
    p(
        "i_hxz",
        "IHxz",
        "I_Hxz",
        "I_{Hxz}",
        "I_Hxz",
        KGM2,
        "front frame inertia, xz",
        D("-0.00756"),
    ),
    p(
        "r_f",
        "rF",
        "r_F",
        "r_F",
        "r_F",
        M,
        "front wheel radius",
        D("0.35"),
    ),
    p(
        "m_f",
        "mF",
        "m_F",
        "m_F",
        "m_F",
        KG,
        "front wheel mass",
        D("3"),
    ),
    p(
        "i_fxx",
        "IFxx",
        "I_Fxx",
        "I_{Fxx}",
        "I_Fxx",
        KGM2,
        "front wheel moment of inertia about its diameter",
        D("0.1405"),
    ),
    p(
        "i_fyy",
        "IFyy",
        "I_Fyy",
        "I_{Fyy}",
        "I_Fyy",
        KGM2,
        "front wheel moment of inertia about its axle",
        D("0.28"),
    ),
];

/// The parameter whose derivation symbol is `symbol`.
pub fn by_symbol(symbol: &str) -> Option<&'static Parameter> {
    PARAMETERS.iter().find(|p| p.symbol == symbol)
}
