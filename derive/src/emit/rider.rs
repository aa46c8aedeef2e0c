//! The leaning-rider model's struct and closed forms, for the templates.

use serde::Serialize;

use super::dialects::Local;
use super::expr::print;
use crate::bodies::linear::{LinearEquations, MATRICES};
use crate::model::parameters::PARAMETERS;
use crate::model::symbols::symbols;
use crate::program::Program;

#[derive(Serialize)]
struct Statement {
    name: String,
    rust: String,
    c: String,
}

#[derive(Serialize)]
struct MatrixCode {
    name: &'static str,
    field: String,
    /// Row-major, n × n entries.
    rust: Vec<String>,
    c: Vec<String>,
}

/// A parameter of the model beyond Table 1's.
#[derive(Serialize)]
struct Field {
    /// In the code (`m_g`).
    name: String,
    /// In the description (`m_G`).
    symbol: &'static str,
    meaning: &'static str,
    unit: &'static str,
}

#[derive(Serialize)]
pub struct Context {
    rider_fields: Vec<Field>,
    statements: Vec<Statement>,
    matrices: Vec<MatrixCode>,
    operations: crate::program::Operations,
}

/// How the code names every symbol: a statement by its name, Table 1's
/// parameters as `b.w`, the rider's as `p.m_g`.
fn names(
    model: &LinearEquations,
    p: &Program,
    bicycle: &str,
    rider: &str,
) -> crate::program::Names {
    let mut names = p.names();
    for (s, q) in symbols().parameters.iter().zip(&PARAMETERS) {
        names.insert(*s, format!("{bicycle}{}", q.field));
    }
    for (s, f) in &model.parameters {
        names.insert(*s, format!("{rider}{f}"));
    }
    names
}

pub fn context(model: &LinearEquations, program: &Program) -> Result<Context, String> {
    let n = model.order();
    let (rust_names, c_names) = (
        names(model, program, "b.", "p."),
        names(model, program, "b->", "p->"),
    );
    let (rust, c) = (Local::rust(&rust_names), Local::c(&c_names, false));
    let statements = program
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
    let matrices = MATRICES
        .iter()
        .zip(program.outputs.chunks(n * n))
        .map(|(name, entries)| {
            Ok(MatrixCode {
                name,
                field: name.to_lowercase(),
                rust: entries
                    .iter()
                    .map(|e| print(e, &rust))
                    .collect::<Result<_, String>>()?,
                c: entries
                    .iter()
                    .map(|e| print(e, &c))
                    .collect::<Result<_, String>>()?,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(Context {
        rider_fields: model
            .parameters
            .iter()
            .zip(&model.quantities)
            .map(|((_, name), q)| Field {
                name: name.clone(),
                symbol: q.symbol,
                meaning: q.meaning,
                unit: q.unit,
            })
            .collect(),
        statements,
        matrices,
        operations: program.operations(),
    })
}
