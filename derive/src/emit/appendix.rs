//! The LaTeX appendix of a model with bodies beyond the four (the leaning
//! rider): what it displays, each form computed from the derivation by the
//! presentation rules of [`super::presentation`] and proven equal to it by
//! `derive verify`.
//!
//! With the joints locked, the model is the Whipple bicycle of the lumped
//! frames (each parent and its jointed bodies combined), so the lean and
//! steer block of M, C1, K0, K2 is Appendix A's with the lumped frame's
//! parameters (the definitions below); the entries of the joints' rows and
//! columns are displayed in the jointed bodies' mass centres relative to
//! their hinges (z_GJ = z_G − z_J), where they are short.

use serde::Serialize;
use symbolica::atom::{Atom, AtomCore, Symbol};
use symbolica::id::Replacement;

use super::dialects::LatexLocal;
use super::presentation::{self, Signed};
use crate::bodies::linear::{LinearEquations, MATRICES};
use crate::model::symbols::named;
use crate::models::{coordinate_latex, quantity};

/// A quantity the appendix defines: its symbol, LaTeX name and value
/// (over the parameters and earlier definitions).
#[derive(Debug, Clone)]
pub struct Definition {
    pub symbol: Symbol,
    pub latex: String,
    pub value: Atom,
    pub shown: Signed,
}

/// Entries of one matrix that are equal, displayed once.
#[derive(Debug, Clone)]
pub struct EntryForm {
    pub matrix: usize,
    /// (row, column) of each.
    pub cells: Vec<(usize, usize)>,
    /// Over the parameters and the relative positions.
    pub shown: Signed,
}

/// Everything the appendix displays beyond Table 1's notation.
#[derive(Debug, Clone)]
pub struct Forms {
    /// Each lumped frame's mass, mass centre and inertia (in the order
    /// mass, x, z, xx, yy, zz, xz), frame by frame.
    pub lumped: Vec<Definition>,
    /// The jointed bodies' mass centres relative to their hinges.
    pub relative: Vec<Definition>,
    /// The entries outside the lean and steer block that are not 0.
    pub entries: Vec<EntryForm>,
}

impl Forms {
    /// `e` with the relative positions put back (z_GJ → z_G − z_J).
    pub fn absolute(&self, e: &Atom) -> Atom {
        let back: Vec<Replacement> = self
            .relative
            .iter()
            .map(|d| Replacement::new(Atom::var(d.symbol).to_pattern(), d.value.to_pattern()))
            .collect();
        e.replace_multiple(&back).expand()
    }

    /// `e` with every lumped definition put back, last first.
    pub fn unlumped(&self, e: &Atom) -> Atom {
        let mut out = e.clone();
        for d in self.lumped.iter().rev() {
            out = out
                .replace(Atom::var(d.symbol).to_pattern())
                .with(d.value.to_pattern());
        }
        out
    }
}

/// The forms of `model`'s appendix. Call on the symbolica worker.
pub fn forms(model: &LinearEquations) -> Result<Forms, String> {
    let chassis = model.model.chassis()?;
    let n = model.order();
    // The lumped frames.
    let mut lumped = Vec::new();
    for parent in chassis.parents() {
        let frame = chassis.bodies[parent];
        let letter = frame.letter;
        let members: Vec<_> = chassis.extra().filter(|e| e.parent == parent).collect();
        let define = |name: &str, latex: String, value: Atom| -> Result<Definition, String> {
            Ok(Definition {
                symbol: named(&format!("{name}_{letter}lumped")),
                latex,
                shown: presentation::structural(&value)?,
                value,
            })
        };
        let mass_of = |b: &crate::models::Body| b.mass();
        let mut bodies = vec![frame];
        bodies.extend(members.iter().map(|e| e.body));
        let mut mass = Atom::num(0);
        for b in &bodies {
            mass += mass_of(b)?;
        }
        let m = define("m", format!("m_{{{letter}'}}"), mass)?;
        let centre = |k: usize| -> Result<Atom, String> {
            let mut sum = Atom::num(0);
            for b in &bodies {
                sum += mass_of(b)? * &b.centre()?[k];
            }
            Ok(sum / Atom::var(m.symbol))
        };
        let x = define("x", format!("x_{{{letter}'}}"), centre(0)?)?;
        let z = define("z", format!("z_{{{letter}'}}"), centre(2)?)?;
        let (xc, zc) = (Atom::var(x.symbol), Atom::var(z.symbol));
        let inertia = |name: &str,
                       latex: &str,
                       term: &dyn Fn(&Atom, &Atom, &Atom) -> Atom,
                       (i, j): (usize, usize)|
         -> Result<Definition, String> {
            let mut sum = Atom::num(0);
            for b in &bodies {
                sum += &b.inertia()?[i][j];
            }
            for b in &bodies {
                let c = b.centre()?;
                sum += term(&mass_of(b)?, &(&c[0] - &xc), &(&c[2] - &zc));
            }
            define(name, format!("I_{{{letter}'{latex}}}"), sum)
        };
        let two = Atom::num(2);
        let square = |a: &Atom| a.pow(two.clone());
        let xx = inertia("Ixx", "xx", &|m, _, dz| m * square(dz), (0, 0))?;
        let yy = inertia(
            "Iyy",
            "yy",
            &|m, dx, dz| m * (square(dx) + square(dz)),
            (1, 1),
        )?;
        let zz = inertia("Izz", "zz", &|m, dx, _| m * square(dx), (2, 2))?;
        let xz = inertia("Ixz", "xz", &|m, dx, dz| -(m * dx * dz), (0, 2))?;
        lumped.extend([m, x, z, xx, yy, zz, xz]);
    }
    // The relative positions, where the body's and the hinge's coordinates
    // are plain symbols and the hinge's enters; it is then replaced:
    // z_J → z_G − z_GJ.
    let mut relative = Vec::new();
    let mut hinge_away = Vec::new();
    for e in chassis.extra() {
        for (k, axis) in ["x", "z"].into_iter().enumerate() {
            let (body, hinge) = (e.body.centre[k], e.joint.through[k]);
            let plain = |s: &str| quantity(s).is_ok_and(|a| a == Atom::var(named(s)));
            let enters = |s: &str| {
                let s = named(s);
                model
                    .matrices
                    .iter()
                    .flatten()
                    .any(|e| e.contains_symbol(s))
            };
            if !plain(body) || !plain(hinge) || !enters(hinge) {
                continue;
            }
            let (body, hinge_atom) = (quantity(body)?, quantity(hinge)?);
            let hinge_letter = hinge.split_once('_').map_or("", |(_, r)| r);
            let letters = format!("{}{hinge_letter}", e.body.letter);
            let symbol = named(&format!("{axis}_{letters}"));
            let value = &body - &hinge_atom;
            hinge_away.push(Replacement::new(
                hinge_atom.to_pattern(),
                (&body - Atom::var(symbol)).to_pattern(),
            ));
            relative.push(Definition {
                symbol,
                latex: format!("{axis}_{{{letters}}}"),
                shown: presentation::structural(&value)?,
                value,
            });
        }
    }
    let mut entries: Vec<EntryForm> = Vec::new();
    for (k, matrix) in model.matrices.iter().enumerate() {
        let mut groups: Vec<(Atom, Vec<(usize, usize)>)> = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let e = &matrix[n * i + j];
                if (i < 2 && j < 2) || e.is_zero() {
                    continue;
                }
                let relative_form = e.replace_multiple(&hinge_away).expand();
                match groups.iter_mut().find(|(g, _)| *g == relative_form) {
                    Some((_, cells)) => cells.push((i, j)),
                    None => groups.push((relative_form, vec![(i, j)])),
                }
            }
        }
        for (e, cells) in groups {
            entries.push(EntryForm {
                matrix: k,
                cells,
                shown: presentation::expanded(&e)?,
            });
        }
    }
    Ok(Forms {
        lumped,
        relative,
        entries,
    })
}

/// The names the appendix's LaTeX gives the model's own symbols.
pub fn latex_names(model: &LinearEquations, forms: &Forms) -> crate::program::Names {
    let mut names: crate::program::Names = model
        .parameters
        .iter()
        .zip(&model.quantities)
        .map(|((s, _), q)| (*s, q.latex.to_string()))
        .collect();
    for d in forms.lumped.iter().chain(&forms.relative) {
        names.insert(d.symbol, d.latex.clone());
    }
    names
}

/// A row of the parameter table.
#[derive(Serialize)]
struct Row {
    latex: &'static str,
    meaning: &'static str,
    unit: String,
}

/// The template's context.
#[derive(Serialize)]
pub struct Context {
    parameters: Vec<Row>,
    /// `q`'s LaTeX, (\phi, \delta, \phi_r).
    coordinates: Vec<String>,
    /// The generalized forces' LaTeX.
    forces: Vec<String>,
    lumped: Vec<Vec<String>>,
    relative: Vec<Vec<String>>,
    /// Each matrix with its displays.
    matrices: Vec<MatrixRows>,
    /// Bodies beyond the four and the frames they are lumped into.
    bodies: Vec<String>,
    frames: Vec<String>,
    /// The hinges' coordinates no entry depends on, in LaTeX.
    absent: Vec<String>,
}

#[derive(Serialize)]
struct MatrixRows {
    name: &'static str,
    latex: String,
    rows: Vec<String>,
}

/// `kg m^2` in LaTeX text: `kg\,m$^2$`.
fn unit_latex(unit: &str) -> String {
    unit.replace(' ', r"\,").replace("^2", "$^2$")
}

/// A matrix's LaTeX name: `\mathbf{C}_{1}`.
fn matrix_latex(name: &str) -> String {
    match name.split_at(1) {
        (m, "") => format!(r"\mathbf{{{m}}}"),
        (m, sub) => format!(r"\mathbf{{{m}}}_{{{sub}}}"),
    }
}

/// An entry's LaTeX name, as Appendix A's: `M_{\phi\phi_{r}}`,
/// `C_{1\delta\phi_{r}}`.
fn entry_latex(name: &str, row: &str, column: &str) -> String {
    let (m, sub) = name.split_at(1);
    format!("{m}_{{{sub}{row}{column}}}")
}

pub fn context(model: &LinearEquations) -> Result<Context, String> {
    let forms = forms(model)?;
    let names = latex_names(model, &forms);
    let latex = LatexLocal { names: &names };
    let coordinates: Vec<String> = model
        .coordinates
        .iter()
        .map(|c| coordinate_latex(c[0].get_stripped_name()))
        .collect();
    let lines = |lhs: &str, shown: &Signed| -> Result<Vec<String>, String> {
        let (negative, p) = shown;
        Ok(super::rows(
            format!("{lhs} &= "),
            r"&\quad ",
            p.pieces(*negative, &latex)?,
            super::LINE,
        ))
    };
    let definitions = |ds: &[Definition]| -> Result<Vec<Vec<String>>, String> {
        ds.iter().map(|d| lines(&d.latex, &d.shown)).collect()
    };
    let matrices = MATRICES
        .iter()
        .enumerate()
        .map(|(k, &name)| {
            let mut rows = Vec::new();
            for e in forms.entries.iter().filter(|e| e.matrix == k) {
                let entry =
                    |&(i, j): &(usize, usize)| entry_latex(name, &coordinates[i], &coordinates[j]);
                let lhs: Vec<String> = e.cells.iter().map(entry).collect();
                rows.extend(lines(&lhs.join(" = "), &e.shown)?);
            }
            Ok(MatrixRows {
                name,
                latex: matrix_latex(name),
                rows,
            })
        })
        .collect::<Result<_, String>>()?;
    let chassis = model.model.chassis()?;
    let forces = model
        .forces
        .iter()
        .map(|f| {
            f.map_or("0".to_string(), |s| {
                let name = s.get_stripped_name();
                let (t, sub) = name.split_once('_').unwrap_or((name, ""));
                format!("{t}_{{{}}}", coordinate_latex(sub))
            })
        })
        .collect();
    Ok(Context {
        parameters: model
            .quantities
            .iter()
            .map(|q| Row {
                latex: q.latex,
                meaning: q.meaning,
                unit: unit_latex(q.unit),
            })
            .collect(),
        coordinates,
        forces,
        lumped: definitions(&forms.lumped)?,
        relative: definitions(&forms.relative)?,
        matrices,
        absent: chassis
            .extra()
            .flat_map(|e| e.joint.through)
            .filter(|t| {
                quantity(t).is_ok_and(|a| {
                    a.get_all_symbols(false).into_iter().all(|s| {
                        model
                            .matrices
                            .iter()
                            .flatten()
                            .all(|e| !e.contains_symbol(s))
                    })
                })
            })
            .map(|t| {
                let latex = names
                    .get(&named(t))
                    .cloned()
                    .unwrap_or_else(|| t.to_string());
                format!("${latex}$")
            })
            .collect(),
        bodies: chassis.extra().map(|e| e.body.name.to_string()).collect(),
        frames: chassis
            .extra()
            .map(|e| chassis.bodies[e.parent].name.to_string())
            .collect(),
    })
}
