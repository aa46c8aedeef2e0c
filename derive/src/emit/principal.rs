//! The principal parameterization's struct and conversion, for the
//! templates.

use serde::Serialize;

use super::dialects::Local;
use super::expr::print;
use crate::model::parameters::PARAMETERS;
use crate::principal::{ANGLES, Conversion, PRINCIPAL, code_names};
use crate::program::Program;

#[derive(Serialize)]
struct Field {
    field: &'static str,
    bicycle_parameters: &'static str,
    unicode: &'static str,
    unit: &'static str,
    description: &'static str,
}

#[derive(Serialize)]
struct Statement {
    name: String,
    rust: String,
    c: String,
}

#[derive(Serialize)]
struct Output {
    /// The benchmark field it sets.
    field: &'static str,
    rust: String,
    c: String,
}

#[derive(Serialize)]
struct Code {
    statements: Vec<Statement>,
    /// One per benchmark parameter; for the Jacobian, one row of
    /// ∂b/∂p per benchmark parameter, joined.
    outputs: Vec<Output>,
    /// The Jacobian's rows, each the printed ∂b_i/∂p_j over j.
    rows_rust: Vec<Vec<String>>,
    rows_c: Vec<Vec<String>>,
    operations: crate::program::Operations,
}

#[derive(Serialize)]
pub struct Context {
    parameters: Vec<Field>,
    angles: Vec<&'static str>,
    program: Code,
    jacobian: Code,
}

fn code(p: &Program, rows: bool) -> Result<Code, String> {
    let (rust_names, c_names) = (code_names(p, false), code_names(p, true));
    let (rust, c) = (Local::rust(&rust_names), Local::c(&c_names, false));
    let statements = p
        .statements
        .iter()
        .map(|s| {
            let wrap = |e: String| format!("{}: {e}", s.name);
            Ok(Statement {
                name: s.name.clone(),
                rust: print(&s.value, &rust).map_err(wrap)?,
                c: print(&s.value, &c).map_err(wrap)?,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let printed = |dialect: &Local| -> Result<Vec<String>, String> {
        p.outputs.iter().map(|o| print(o, dialect)).collect()
    };
    let (all_rust, all_c) = (printed(&rust)?, printed(&c)?);
    let (outputs, rows_rust, rows_c) = if rows {
        let width = PRINCIPAL.len();
        let chunk = |v: &[String]| v.chunks(width).map(<[String]>::to_vec).collect();
        (Vec::new(), chunk(&all_rust), chunk(&all_c))
    } else {
        let outputs = PARAMETERS
            .iter()
            .zip(all_rust.into_iter().zip(all_c))
            .map(|(b, (rust, c))| Output {
                field: b.field,
                rust,
                c,
            })
            .collect();
        (outputs, Vec::new(), Vec::new())
    };
    Ok(Code {
        statements,
        outputs,
        rows_rust,
        rows_c,
        operations: p.operations(),
    })
}

pub fn context(conversion: &Conversion) -> Result<Context, String> {
    Ok(Context {
        parameters: PRINCIPAL
            .iter()
            .map(|q| Field {
                field: q.field,
                bicycle_parameters: q.bicycle_parameters,
                unicode: q.unicode,
                unit: q.unit.text(),
                description: q.description,
            })
            .collect(),
        angles: ANGLES.to_vec(),
        program: code(&conversion.program, false)?,
        jacobian: code(&conversion.jacobian, true)?,
    })
}
