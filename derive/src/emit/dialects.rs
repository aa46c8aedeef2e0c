//! The three spellings of an expression: Rust, C99 and LaTeX.

use symbolica::atom::Symbol;
use symbolica::domains::integer::Integer;

use super::expr::{Dialect, Prec};
use crate::canonical::MATRICES;
use crate::model::intermediates::INTERMEDIATES;
use crate::model::parameters::PARAMETERS;
use crate::model::symbols::symbols;

/// What a symbol stands for in the generated code.
enum Named {
    Parameter(usize),
    Intermediate(usize),
    /// Entry `k` (row-major) of matrix `m` of [`MATRICES`].
    Entry(usize, usize),
    /// Lean φ or steer δ, in LaTeX: only the appendix's prose formulas
    /// (the pitch θ_B) hold them; generated code never does.
    Coordinate(&'static str),
}

fn lookup(s: Symbol) -> Result<Named, String> {
    let syms = symbols();
    if let Some(i) = syms.parameters.iter().position(|&x| x == s) {
        return Ok(Named::Parameter(i));
    }
    if let Some(i) = syms.intermediates.iter().position(|&x| x == s) {
        return Ok(Named::Intermediate(i));
    }
    if s == syms.phi[0] {
        return Ok(Named::Coordinate(r"\phi"));
    }
    if s == syms.delta[0] {
        return Ok(Named::Coordinate(r"\delta"));
    }
    if s == syms.s {
        return Ok(Named::Coordinate("s"));
    }
    if s == syms.v {
        return Ok(Named::Coordinate("v"));
    }
    for (m, row) in syms.entries.iter().enumerate() {
        if let Some(k) = row.iter().position(|&x| x == s) {
            return Ok(Named::Entry(m, k));
        }
    }
    Err(format!(
        "cannot print `{}`: it is neither a parameter nor an intermediate quantity",
        s.get_stripped_name()
    ))
}

/// Rust or C: the two differ only in a few spellings.
pub struct Code {
    /// C instead of Rust.
    pub c: bool,
    /// How parameters are reached (`p.`, `p->`).
    pub parameters: &'static str,
    /// How intermediate quantities are reached (`q.`, `q->`, or locals).
    pub intermediates: &'static str,
    /// Rust generic over the number type `T` (`whipple_generated::Real`):
    /// parameters and numbers converted, `T::from(p.c)`, `T::from(2.0)`.
    pub generic: bool,
}

impl Code {
    pub const fn rust(intermediates: &'static str) -> Self {
        Code {
            c: false,
            parameters: "p.",
            intermediates,
            generic: false,
        }
    }

    pub const fn c(intermediates: &'static str) -> Self {
        Code {
            c: true,
            parameters: "p->",
            intermediates,
            generic: false,
        }
    }
}

impl Dialect for Code {
    fn name(&self, s: Symbol) -> Result<String, String> {
        Ok(match lookup(s)? {
            Named::Parameter(i) if self.generic => format!("T::from(p.{})", PARAMETERS[i].field),
            Named::Parameter(i) => format!("{}{}", self.parameters, PARAMETERS[i].field),
            Named::Intermediate(i) => format!("{}{}", self.intermediates, INTERMEDIATES[i].field),
            // Rust binds entries to locals; C keeps them in the four arrays.
            Named::Entry(m, k) if self.c => format!("{}[{k}]", MATRICES[m].name()),
            Named::Entry(m, k) => MATRICES[m].entry_name(k),
            Named::Coordinate(_) => {
                return Err(format!(
                    "cannot print `{}` in code: generated code holds no coordinates",
                    s.get_stripped_name()
                ));
            }
        })
    }

    fn trig_of_lambda(&self, f: &str) -> String {
        format!("{}{f}_lambda", self.intermediates)
    }

    fn integer(&self, n: &Integer) -> String {
        if self.generic {
            format!("T::from({n}.0)")
        } else {
            format!("{n}.0")
        }
    }

    fn product(&self, factors: &[String]) -> String {
        factors.join(" * ")
    }

    fn quotient(&self, num: &str, num_prec: Prec, den: &str, den_prec: Prec) -> String {
        let num = if num_prec < Prec::Product {
            self.group(num)
        } else {
            num.to_string()
        };
        let den = if den_prec < Prec::Atom {
            self.group(den)
        } else {
            den.to_string()
        };
        format!("{num} / {den}")
    }

    fn power(&self, base: &str, _base_prec: Prec, n: u64) -> String {
        if self.c && n == 2 {
            // A function call brackets its argument: no second parentheses.
            format!("whipple_sq({})", ungroup(base))
        } else if self.c {
            format!("pow({base}, {n})")
        } else {
            format!("{base}.powi({n})")
        }
    }

    fn group(&self, s: &str) -> String {
        format!("({s})")
    }

    fn root(&self, radicand: &str, prec: Prec) -> String {
        if self.c {
            format!("sqrt({radicand})")
        } else if prec < Prec::Atom {
            format!("({radicand}).sqrt()")
        } else {
            format!("{radicand}.sqrt()")
        }
    }
}

/// The paper's notation in LaTeX.
pub struct Latex;

impl Dialect for Latex {
    fn name(&self, s: Symbol) -> Result<String, String> {
        Ok(match lookup(s)? {
            Named::Parameter(i) => PARAMETERS[i].latex.to_string(),
            Named::Intermediate(i) => INTERMEDIATES[i].latex.to_string(),
            Named::Entry(m, k) => MATRICES[m].entry_latex(k),
            Named::Coordinate(latex) => latex.to_string(),
        })
    }

    fn trig_of_lambda(&self, f: &str) -> String {
        format!(r"\{f}\lambda")
    }

    fn integer(&self, n: &Integer) -> String {
        n.to_string()
    }

    fn product(&self, factors: &[String]) -> String {
        let mut out = factors[0].clone();
        for f in &factors[1..] {
            let numeric = f.starts_with(|c: char| c.is_ascii_digit());
            out += if numeric { r" \cdot " } else { " " };
            out += f;
        }
        out
    }

    fn quotient(&self, num: &str, _num_prec: Prec, den: &str, _den_prec: Prec) -> String {
        format!(r"\frac{{{num}}}{{{den}}}")
    }

    fn power(&self, base: &str, _base_prec: Prec, n: u64) -> String {
        for f in [r"\sin", r"\cos"] {
            if let Some(arg) = base.strip_prefix(f) {
                return format!("{f}^{{{n}}}{arg}");
            }
        }
        format!("{base}^{{{n}}}")
    }

    fn group(&self, s: &str) -> String {
        format!(r"\left({s}\right)")
    }

    fn root(&self, radicand: &str, _prec: Prec) -> String {
        format!(r"\sqrt{{{radicand}}}")
    }
}

/// `s` without one pair of parentheses that encloses all of it.
fn ungroup(s: &str) -> &str {
    let Some(inner) = s.strip_prefix('(').and_then(|r| r.strip_suffix(')')) else {
        return s;
    };
    let mut depth = 0i32;
    for c in inner.chars() {
        depth += match c {
            '(' => 1,
            ')' => -1,
            _ => 0,
        };
        if depth < 0 {
            return s; // `(a) * (b)`: the outer parentheses are not one group
        }
    }
    inner
}

/// Rust or C over the locals of a straight-line program
/// ([`super::program::Program`]): its statements by their names, the rest
/// as [`Code`] spells it. In `lanes` form (C only) parameters are lane `i`
/// of a `whipple_parameter_lanes`, `p->x[i]`: the program is the body of a
/// loop over the bicycles of a chunk.
pub struct Local<'a> {
    pub code: Code,
    pub names: &'a crate::program::Names,
    pub lanes: bool,
}

impl<'a> Local<'a> {
    /// Rust over `names`.
    pub fn rust(names: &'a crate::program::Names) -> Self {
        Local {
            code: Code::rust(""),
            names,
            lanes: false,
        }
    }

    /// Rust generic over the number type `T` ([`Code::generic`]) over
    /// `names`.
    pub fn generic(names: &'a crate::program::Names) -> Self {
        Local {
            code: Code {
                generic: true,
                ..Code::rust("")
            },
            names,
            lanes: false,
        }
    }

    /// C over `names`, in lane form where `lanes`.
    pub fn c(names: &'a crate::program::Names, lanes: bool) -> Self {
        Local {
            code: Code::c(""),
            names,
            lanes,
        }
    }
}

impl Dialect for Local<'_> {
    fn name(&self, s: Symbol) -> Result<String, String> {
        if let Some(n) = self.names.get(&s) {
            return Ok(n.clone());
        }
        match lookup(s)? {
            Named::Parameter(i) if self.lanes => Ok(format!("p->{}[i]", PARAMETERS[i].field)),
            _ => self.code.name(s),
        }
    }

    fn trig_of_lambda(&self, f: &str) -> String {
        format!("{f}_lambda")
    }

    fn integer(&self, n: &Integer) -> String {
        self.code.integer(n)
    }

    fn product(&self, factors: &[String]) -> String {
        self.code.product(factors)
    }

    fn quotient(&self, num: &str, num_prec: Prec, den: &str, den_prec: Prec) -> String {
        self.code.quotient(num, num_prec, den, den_prec)
    }

    fn power(&self, base: &str, base_prec: Prec, n: u64) -> String {
        self.code.power(base, base_prec, n)
    }

    fn group(&self, s: &str) -> String {
        self.code.group(s)
    }

    fn root(&self, radicand: &str, prec: Prec) -> String {
        self.code.root(radicand, prec)
    }
}

/// LaTeX over named quantities of a program (the nonlinear equations'
/// intermediate quantities): those by their LaTeX names, the rest as
/// [`Latex`] spells it.
pub struct LatexLocal<'a> {
    pub names: &'a crate::program::Names,
}

impl Dialect for LatexLocal<'_> {
    fn name(&self, s: Symbol) -> Result<String, String> {
        match self.names.get(&s) {
            // Braced, so that a power of `R^H_{12}` is `{R^H_{12}}^{2}`.
            Some(n) if n.contains(['^', '_']) => Ok(format!("{{{n}}}")),
            Some(n) => Ok(n.clone()),
            None => Latex.name(s),
        }
    }

    fn trig_of_lambda(&self, f: &str) -> String {
        Latex.trig_of_lambda(f)
    }

    fn integer(&self, n: &Integer) -> String {
        Latex.integer(n)
    }

    fn product(&self, factors: &[String]) -> String {
        Latex.product(factors)
    }

    fn quotient(&self, num: &str, num_prec: Prec, den: &str, den_prec: Prec) -> String {
        Latex.quotient(num, num_prec, den, den_prec)
    }

    fn power(&self, base: &str, base_prec: Prec, n: u64) -> String {
        Latex.power(base, base_prec, n)
    }

    fn group(&self, s: &str) -> String {
        Latex.group(s)
    }

    fn root(&self, radicand: &str, prec: Prec) -> String {
        Latex.root(radicand, prec)
    }
}
