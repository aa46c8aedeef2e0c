//! whipple's build-time tool: derives the linearized equations of motion of
//! the Whipple bicycle (Meijaard et al. 2007) symbolically and emits their
//! closed forms as Rust, C and LaTeX.
//!
//! The folders tell the story:
//!
//! * [`model`]: Table 1's parameters, Appendix A's intermediate
//!   quantities (A.1)–(A.19), and the one symbol table;
//! * [`models`]: each model as data, its bodies, joints and wheels (the
//!   Whipple bicycle, the leaning rider);
//! * [`appendix_b`]: the paper's route, the balances (B.1)–(B.3) and
//!   constraints (B.4)–(B.7) eliminated down to the canonical form (5.3);
//! * [`closed_forms`]: what is emitted, the entries simplified and the
//!   characteristic polynomial ([`derive()`] runs it all);
//! * [`bodies`]: the second, independent route, from the four rigid bodies
//!   by Kane's method;
//! * [`verify`]: the proofs, both routes and the Appendix A transcription
//!   equal entry by entry;
//! * [`emit`]: one expression printer in three dialects, through the tera
//!   templates;
//! * [`tools`]: the one symbol table, algebra helpers, the symbolica worker
//!   thread and the writing of files.
//!
//! All symbolica work must run on one thread: call [`sym`].

pub mod appendix_b;
pub mod bodies;
pub mod canonical;
pub mod closed_forms;
pub mod emit;
pub mod model;
pub mod models;
pub mod nonlinear;
pub mod principal;
pub mod program;
pub mod tools;
pub mod verify;

pub use closed_forms::{Derivation, derive};
pub use symbolica;
pub use tools::worker::sym;

use closed_forms::programs::Programs;
use nonlinear::Nonlinear;
use tools::output::File;

/// Everything the generated files print: the linear closed forms, their
/// straight-line programs, and the nonlinear equations.
#[derive(Debug)]
pub struct Derived {
    pub linear: Derivation,
    pub programs: Programs,
    pub nonlinear: Nonlinear,
    /// Moore's principal parameterization, converted to the benchmark one.
    pub principal: principal::Conversion,
    /// The leaning rider ([`models::rider_lean`]): its matrices from the
    /// five bodies, and their program.
    pub rider_lean: (bodies::linear::LinearEquations, program::Program),
    /// The leaning rider's nonlinear equations.
    pub rider_nonlinear: Nonlinear,
    /// The Whipple state rate's partial derivatives
    /// ([`nonlinear::jacobian`]).
    pub jacobian: program::Program,
    /// The equilibrium equations ([`nonlinear::equilibrium`]).
    pub equilibrium: program::Program,
}

/// The Whipple's linear derivations, which the first generated files
/// print (the linear closed forms, their programs, the principal
/// parameterization), with its nonlinear equations, which are derived
/// between them ([`derive_all`]).
#[derive(Debug)]
pub struct First {
    pub linear: Derivation,
    pub programs: Programs,
    pub nonlinear: Nonlinear,
    pub principal: principal::Conversion,
}

/// The leaning rider's derivations ([`models::rider_lean`]).
#[derive(Debug)]
pub struct Rider {
    /// Its matrices from the five bodies, and their program.
    pub linear: (bodies::linear::LinearEquations, program::Program),
    pub nonlinear: Nonlinear,
}

/// Runs every derivation, in the one order that keeps the generated files
/// reproducible: lowering a program creates symbols, and symbolica orders
/// the terms of an expression by the creation of their symbols, so the
/// linear programs are lowered before the nonlinear derivation creates
/// its own (the linear files then do not depend on it). The order is
/// [`derive_first`], [`derive_turns`], [`derive_rider`]. Call on the
/// symbolica worker.
pub fn derive_all() -> Result<Derived, String> {
    let first = derive_first()?;
    let turns = derive_turns(&first.nonlinear)?;
    let rider = derive_rider()?;
    Ok(assemble(first, turns, rider))
}

/// The first part of [`derive_all`].
pub fn derive_first() -> Result<First, String> {
    use tools::timing::phase;
    let linear = phase("the linear closed forms (Appendix B)", derive)?;
    let programs = Programs::of(&linear)?;
    let nonlinear = nonlinear::derive()?;
    // Last: the principal symbols are created here.
    let principal = phase("the principal parameterization", principal::derive)?;
    Ok(First {
        linear,
        programs,
        nonlinear,
        principal,
    })
}

/// The Whipple's Jacobian and equilibrium programs
/// ([`nonlinear::jacobian`], [`nonlinear::equilibrium`]), after
/// [`derive_first`].
#[derive(Debug)]
pub struct Turns {
    pub jacobian: program::Program,
    pub equilibrium: program::Program,
}

/// The second part of [`derive_all`], from the Whipple's nonlinear
/// equations.
pub fn derive_turns(nonlinear: &Nonlinear) -> Result<Turns, String> {
    Ok(Turns {
        jacobian: nonlinear::jacobian(nonlinear)?,
        equilibrium: nonlinear::equilibrium(nonlinear)?,
    })
}

/// The leaning rider, last.
pub fn derive_rider() -> Result<Rider, String> {
    let linear = tools::timing::phase("the leaning rider, derived and lowered", || {
        let model = bodies::linear::derive(&models::rider_lean::MODEL)?;
        let program = model.program("rider")?;
        Ok::<_, String>((model, program))
    })?;
    // Last: its nonlinear equations create their own symbols.
    let nonlinear = nonlinear::derive_rider()?;
    Ok(Rider { linear, nonlinear })
}

/// Every derivation together.
pub fn assemble(first: First, turns: Turns, rider: Rider) -> Derived {
    let First {
        linear,
        programs,
        nonlinear,
        principal,
    } = first;
    Derived {
        jacobian: turns.jacobian,
        equilibrium: turns.equilibrium,
        linear,
        programs,
        nonlinear,
        principal,
        rider_lean: rider.linear,
        rider_nonlinear: rider.nonlinear,
    }
}

/// Derives and renders every generated file. Safe to call from any thread.
///
/// The symbolica work stays on its one worker; the rest overlaps it, on
/// two cores. The templates are parsed while the first derivations run,
/// and each stage of files is rendered and formatted (rustfmt) while the
/// next is derived.
pub fn generate() -> Result<Vec<File>, String> {
    sym(|| {
        let templates = std::thread::spawn(emit::templates);
        let first = derive_first()?;
        let tera = templates
            .join()
            .map_err(|_| "the thread parsing the templates panicked".to_string())??;
        let mut rendering = emit::Rendering::new(tera);
        rendering.linear(&first)?;
        let turns = derive_turns(&first.nonlinear)?;
        rendering.nonlinear(&first.nonlinear, &turns)?;
        let rider = derive_rider()?;
        rendering.finish(&assemble(first, turns, rider))
    })
}
