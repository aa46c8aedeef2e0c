//! What the templates print of the nonlinear equations: the three
//! programs (front contact, state rate, energy) in Rust and C, and the
//! model's named quantities in LaTeX.

use std::collections::HashMap;

use serde::Serialize;
use symbolica::atom::{AtomCore, Symbol};

use super::dialects::{LatexLocal, Local};
use super::expr::print;
use crate::model::state::{RIDER_STATE, STATE, StateField};
use crate::nonlinear::Nonlinear;
use crate::nonlinear::model::Inputs;
use crate::program::{Operations, Program, for_each_symbol, root_of};

#[derive(Serialize, Clone)]
struct Line {
    name: String,
    rust: String,
    c: String,
}

#[derive(Serialize)]
struct NonlinearProgram {
    /// `let (sin_phi, cos_phi) = …` for the angles the program reads.
    angles: Vec<&'static str>,
    /// The state and torque arrays destructured into what the program
    /// reads (`_` for the rest).
    state_pattern: String,
    torque_pattern: String,
    /// The state's and the torques' names as the program reads them (`_`
    /// for the rest), for the C unpacking.
    state_names: Vec<String>,
    torque_names: Vec<String>,
    statements: Vec<Line>,
    outputs_rust: Vec<String>,
    outputs_c: Vec<String>,
    operations: Operations,
    count: usize,
}

/// A program in Rust generic over the number type `T`
/// (`whipple_generated::Real`; [`Local::generic`]): its angles, as
/// [`NonlinearProgram::angles`], its statements (`name = value`) and its
/// outputs. The hands-free proof evaluates the equilibrium equations and
/// the front contact's height so, in interval arithmetic.
#[derive(Serialize)]
struct GenericProgram {
    angles: Vec<&'static str>,
    statements: Vec<(String, String)>,
    outputs: Vec<String>,
}

/// What the hands-free proof reads of the generic equilibrium equations
/// beside their outputs: the determinant Δ of Cramer's rule for ψ̇ and
/// θ̇_F, and the two velocity partials whose product over Δ is the yaw
/// rate per rear wheel rate, so that the radius of the rear contact's
/// path, r_R Δ / (v^R_θR,x v^Q_θF,y), stays bounded where ψ̇ does not.
pub const EQUILIBRIUM_EXTRAS: [&str; 3] = ["det", "vr_theta_r_x", "vq_theta_f_y"];

/// [`GenericProgram`] of `p`, which reads `angles`, its outputs followed
/// by the statements named `extras`.
fn generic_program(
    p: &Program,
    inputs: &Inputs,
    angles: Vec<&'static str>,
    extras: &[&str],
) -> Result<GenericProgram, String> {
    let mut names = p.names();
    for (s, name, _) in inputs.names() {
        names.insert(s, name.to_string());
    }
    let rust = Local::generic(&names);
    Ok(GenericProgram {
        angles,
        statements: p
            .statements
            .iter()
            .map(|s| {
                let value = print(&s.value, &rust).map_err(|e| format!("{}: {e}", s.name))?;
                Ok((s.name.clone(), value))
            })
            .collect::<Result<_, String>>()?,
        outputs: p
            .outputs
            .iter()
            .map(|o| print(o, &rust))
            .chain(extras.iter().map(|&name| {
                p.statements
                    .iter()
                    .find(|s| s.name == name)
                    .map(|s| s.name.clone())
                    .ok_or_else(|| format!("the program has no statement `{name}`"))
            }))
            .collect::<Result<_, _>>()?,
    })
}

/// The pitch's program ([`Nonlinear::pitch`]): the front contact's
/// height and its slope in θ_B, its statements parted into those that do
/// not read θ_B (computed once for a pitch) and those that do (at each
/// Newton step, after one sine and cosine).
#[derive(Serialize)]
struct PitchProgram {
    /// The angles besides θ_B the program reads.
    angles: Vec<&'static str>,
    fixed: Vec<Line>,
    stepped: Vec<Line>,
    outputs_rust: Vec<String>,
    outputs_c: Vec<String>,
}

/// [`PitchProgram`] of `p`, whose outputs are the height and the slope.
fn pitch_program(p: &Program, inputs: &Inputs) -> Result<PitchProgram, String> {
    let printed = program(p, inputs)?;
    let mut reads_pitch: Vec<Symbol> = vec![inputs.sin_theta_b, inputs.cos_theta_b];
    let (mut fixed, mut stepped) = (Vec::new(), Vec::new());
    for (s, line) in p.statements.iter().zip(printed.statements) {
        if reads_pitch.iter().any(|&x| s.value.contains_symbol(x)) {
            reads_pitch.push(s.symbol);
            stepped.push(line);
        } else {
            fixed.push(line);
        }
    }
    Ok(PitchProgram {
        angles: printed
            .angles
            .into_iter()
            .filter(|a| *a != "theta_b")
            .collect(),
        fixed,
        stepped,
        outputs_rust: printed.outputs_rust,
        outputs_c: printed.outputs_c,
    })
}

#[derive(Serialize)]
struct LatexQuantity {
    latex: String,
    /// The definition, broken before a `+` or `−` into rows no wider than
    /// [`LATEX_LINE`].
    definition: Vec<String>,
    terms: usize,
}

/// The widest row of a definition, in [`super::width`]'s characters: what
/// fits a one-column page in the small font beside the name.
const LATEX_LINE: usize = 72;

/// `e` in `dialect` as rows broken before a `+` or `−`.
fn rows(
    e: &symbolica::atom::Atom,
    dialect: &dyn super::expr::Dialect,
) -> Result<Vec<String>, String> {
    if root_of(e.as_view()).is_some() {
        return Ok(vec![print(e, dialect)?]);
    }
    Ok(super::rows(
        String::new(),
        "",
        super::expr::terms(e, dialect)?,
        LATEX_LINE,
    ))
}

/// The most `let` statements one generated Rust function may hold: rustc
/// (1.95) overflows its stack writing the debug information of a function
/// with about 3000 nested `let` scopes (a user's dev profile compiles our
/// crate with it), so a longer program is split into functions
/// ([`SplitProgram`]).
pub const MAX_LETS: usize = 1200;

/// A program in Rust functions of at most [`MAX_LETS`] statements: the
/// statements that several groups of outputs need, in a function that
/// returns them (and the inputs the groups read) as one array; then one
/// function per group of outputs with the statements only it needs,
/// reading the shared ones from that array.
#[derive(Serialize)]
struct SplitProgram {
    angles: Vec<&'static str>,
    state_pattern: String,
    torque_pattern: String,
    /// What the shared function returns, in order.
    exported: Vec<String>,
    shared: Vec<Line>,
    groups: Vec<Group>,
}

#[derive(Serialize)]
struct Group {
    name: String,
    /// The shared array destructured into what this group reads.
    pattern: String,
    statements: Vec<Line>,
    outputs_rust: Vec<String>,
}

/// `p` split by the groups of outputs `groups` (name, range of outputs).
fn split(
    p: &Program,
    printed: &NonlinearProgram,
    inputs: &Inputs,
    groups: &[(&str, std::ops::Range<usize>)],
) -> Result<SplitProgram, String> {
    let index: foldhash::HashMap<Symbol, usize> = p
        .statements
        .iter()
        .enumerate()
        .map(|(i, s)| (s.symbol, i))
        .collect();
    // Each statement's groups, as a bit mask: the groups of the outputs and
    // statements that read it.
    let mut needed = vec![0u32; p.statements.len()];
    for (g, (_, range)) in groups.iter().enumerate() {
        for o in &p.outputs[range.clone()] {
            for_each_symbol(o.as_view(), &mut |x| {
                if let Some(&i) = index.get(&x) {
                    needed[i] |= 1 << g;
                }
            });
        }
    }
    for i in (0..p.statements.len()).rev() {
        let of_i = needed[i];
        for_each_symbol(p.statements[i].value.as_view(), &mut |x| {
            if let Some(&j) = index.get(&x) {
                needed[j] |= of_i;
            }
        });
    }
    let shared: Vec<usize> = (0..p.statements.len())
        .filter(|&i| needed[i].count_ones() > 1)
        .collect();
    // The inputs any statement or output reads, by their names in code:
    // the angles' sines and cosines, the speeds and the torques.
    let mut exported: Vec<String> = Vec::new();
    for a in &printed.angles {
        exported.push(format!("sin_{a}"));
        exported.push(format!("cos_{a}"));
    }
    for n in printed.state_names.iter().chain(&printed.torque_names) {
        // An angle is read by its sine and cosine only.
        if n != "_" && !printed.angles.contains(&n.as_str()) {
            exported.push(n.clone());
        }
    }
    exported.extend(shared.iter().map(|&i| p.statements[i].name.clone()));
    if shared.len() > MAX_LETS {
        return Err(format!(
            "{} statements shared by the groups of the program: more than one Rust function may hold ({MAX_LETS})",
            shared.len()
        ));
    }
    // Statements and inputs by the names the code gives them.
    let mut names = p.names();
    for (s, n, _) in inputs.names() {
        names.insert(s, n);
    }
    let mut out_groups = Vec::new();
    for (g, (name, range)) in groups.iter().enumerate() {
        let own: Vec<usize> = (0..p.statements.len())
            .filter(|&i| needed[i] == 1 << g)
            .collect();
        if own.len() > MAX_LETS {
            return Err(format!(
                "{} statements in the group `{name}`: more than one Rust function may hold ({MAX_LETS})",
                own.len()
            ));
        }
        // What the group reads by name.
        let mut reads: foldhash::HashSet<&str> = foldhash::HashSet::default();
        let mut read = |e: &symbolica::atom::Atom| {
            for_each_symbol(e.as_view(), &mut |x| {
                if let Some(n) = names.get(&x) {
                    reads.insert(n.as_str());
                }
            });
        };
        for &i in &own {
            read(&p.statements[i].value);
        }
        for o in &p.outputs[range.clone()] {
            read(o);
        }
        let pattern: Vec<&str> = exported
            .iter()
            .map(|n| {
                if reads.contains(n.as_str()) {
                    n.as_str()
                } else {
                    "_"
                }
            })
            .collect();
        out_groups.push(Group {
            name: name.to_string(),
            pattern: format!("[{}]", pattern.join(", ")),
            statements: own.iter().map(|&i| printed.statements[i].clone()).collect(),
            outputs_rust: printed.outputs_rust[range.clone()].to_vec(),
        });
    }
    Ok(SplitProgram {
        angles: printed.angles.clone(),
        state_pattern: printed.state_pattern.clone(),
        torque_pattern: printed.torque_pattern.clone(),
        exported,
        shared: shared
            .iter()
            .map(|&i| printed.statements[i].clone())
            .collect(),
        groups: out_groups,
    })
}

#[derive(Serialize)]
pub(super) struct NonlinearContext {
    contact: NonlinearProgram,
    pitch: PitchProgram,
    state: NonlinearProgram,
    energy: NonlinearProgram,
    /// M, F and their partial derivatives (`nonlinear::jacobian`): in
    /// one C function, and split into Rust functions.
    jacobian: NonlinearProgram,
    jacobian_rust: SplitProgram,
    /// The equilibrium equations (`nonlinear::equilibrium`).
    equilibrium: NonlinearProgram,
    /// The same, generic over the number type (`equilibrium_in`).
    equilibrium_generic: GenericProgram,
    /// The front contact's height and its slope in θ_B, generic over the
    /// number type (`contact_height_in`).
    height_generic: GenericProgram,
    /// The model's quantities defined by a formula, in order.
    quantities: Vec<LatexQuantity>,
    /// Quantities defined by the chain rule (time derivatives, slopes).
    derived: usize,
    /// Terms over all displayed definitions.
    terms: usize,
    /// The state variables, in order.
    fields: Vec<StateField>,
}

fn terms(e: &symbolica::atom::Atom) -> usize {
    let e = root_of(e.as_view()).map_or_else(|| e.clone(), |r| r.to_owned());
    match e.as_view() {
        symbolica::atom::AtomView::Add(a) => a.get_nargs(),
        _ => 1,
    }
}

fn program(p: &Program, inputs: &Inputs) -> Result<NonlinearProgram, String> {
    program_in(p, inputs, &STATE[..8], &HashMap::new(), &HashMap::new())
}

/// [`program`] of a model whose configuration is `configuration` (its
/// angles read by name), some symbols named apart in Rust and C (the
/// leaning rider's parameters, `b.w` and `p.m_g`).
fn program_in(
    p: &Program,
    inputs: &Inputs,
    configuration: &[StateField],
    rust_names: &HashMap<Symbol, String>,
    c_names: &HashMap<Symbol, String>,
) -> Result<NonlinearProgram, String> {
    let mut names = p.names();
    for (s, name, _) in inputs.names() {
        names.insert(s, name.to_string());
    }
    let (mut names_rust, mut names_c) = (names.clone(), names);
    names_rust.extend(rust_names.iter().map(|(s, n)| (*s, n.clone())));
    names_c.extend(c_names.iter().map(|(s, n)| (*s, n.clone())));
    let (rust, c) = (Local::rust(&names_rust), Local::c(&names_c, false));
    let read = p.reads();
    let reads = |s: Symbol| read.contains(&s);
    let mut angles = vec![
        ("phi", inputs.sin_phi, inputs.cos_phi),
        ("theta_b", inputs.sin_theta_b, inputs.cos_theta_b),
        ("delta", inputs.sin_delta, inputs.cos_delta),
        ("psi", inputs.sin_psi, inputs.cos_psi),
    ];
    for j in &inputs.jointed {
        angles.push((j.joint.coordinate, j.sin, j.cos));
    }
    angles.push(("lambda", inputs.sin_lambda, inputs.cos_lambda));
    let angles = angles
        .into_iter()
        .filter(|(_, s, c)| reads(*s) || reads(*c))
        .map(|(name, _, _)| name)
        .collect::<Vec<_>>();
    // The configuration's names, as the programs read its angles (and a
    // joint's angle itself, which its spring reads).
    let joint_angle_read = |field: &str| {
        inputs
            .jointed
            .iter()
            .any(|j| j.joint.coordinate == field && reads(j.angle))
    };
    let mut state: Vec<String> = configuration
        .iter()
        .map(|f| {
            let read = angles.contains(&f.field) || joint_angle_read(f.field);
            if read {
                f.field.to_string()
            } else {
                "_".into()
            }
        })
        .collect();
    let names_of = |s: Symbol| -> String {
        inputs
            .names()
            .into_iter()
            .find(|(x, _, _)| *x == s)
            .map_or("_".to_string(), |(_, n, _)| n)
    };
    for s in &inputs.speeds {
        state.push(if reads(*s) { names_of(*s) } else { "_".into() });
    }
    let torques: Vec<String> = inputs
        .torques
        .iter()
        .map(|&s| if reads(s) { names_of(s) } else { "_".into() })
        .collect();
    let statements = p
        .statements
        .iter()
        .map(|s| {
            let wrap = |e: String| format!("{}: {e}", s.name);
            Ok(Line {
                name: s.name.clone(),
                rust: print(&s.value, &rust).map_err(wrap)?,
                c: print(&s.value, &c).map_err(wrap)?,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(NonlinearProgram {
        state_pattern: format!("[{}]", state.join(", ")),
        torque_pattern: format!("[{}]", torques.join(", ")),
        state_names: state,
        torque_names: torques,
        angles,
        count: statements.len(),
        statements,
        outputs_rust: p
            .outputs
            .iter()
            .map(|o| print(o, &rust))
            .collect::<Result<_, _>>()?,
        outputs_c: p
            .outputs
            .iter()
            .map(|o| print(o, &c))
            .collect::<Result<_, _>>()?,
        operations: p.operations(),
    })
}

/// The leaning rider's programs for the templates: its state rate and
/// energy, its parameters named `b.w` (the bicycle's) and `p.m_g` (the
/// rider's) in Rust, `b->w` and `p->m_g` in C.
#[derive(Serialize)]
pub(super) struct RiderNonlinearContext {
    state: NonlinearProgram,
    energy: NonlinearProgram,
    fields: Vec<StateField>,
}

pub(super) fn rider_context(
    nl: &Nonlinear,
    model: &crate::bodies::linear::LinearEquations,
) -> Result<RiderNonlinearContext, String> {
    let inputs = Inputs::with_rider()?;
    let names = |bicycle: &str, rider: &str| {
        let mut out: HashMap<Symbol, String> = HashMap::new();
        let table = crate::model::symbols::symbols();
        for (s, q) in table
            .parameters
            .iter()
            .zip(&crate::model::parameters::PARAMETERS)
        {
            out.insert(*s, format!("{bicycle}{}", q.field));
        }
        for (s, f) in &model.parameters {
            out.insert(*s, format!("{rider}{f}"));
        }
        out
    };
    let (rust, c) = (names("b.", "p."), names("b->", "p->"));
    let configuration = &RIDER_STATE[..9];
    Ok(RiderNonlinearContext {
        state: program_in(&nl.state, &inputs, configuration, &rust, &c)?,
        energy: program_in(&nl.energy, &inputs, configuration, &rust, &c)?,
        fields: RIDER_STATE.to_vec(),
    })
}

pub(super) fn context(
    nl: &Nonlinear,
    jacobian: &Program,
    equilibrium: &Program,
) -> Result<NonlinearContext, String> {
    let inputs = Inputs::new();
    let mut names: crate::program::Names = nl
        .builder
        .quantities
        .iter()
        .map(|q| (q.symbol, q.latex.clone()))
        .collect();
    for (s, _, latex) in inputs.names() {
        names.insert(s, latex.to_string());
    }
    let latex = LatexLocal { names: &names };
    let mut quantities = Vec::new();
    let mut derived = 0;
    for q in &nl.builder.quantities {
        if q.derived {
            derived += 1;
            continue;
        }
        quantities.push(LatexQuantity {
            latex: q.latex.clone(),
            definition: rows(&q.value, &latex).map_err(|e| format!("{}: {e}", q.name))?,
            terms: terms(&q.value),
        });
    }
    let equilibrium_printed = program(equilibrium, &inputs)?;
    let jacobian_printed = program(jacobian, &inputs)?;
    let pitch = pitch_program(&nl.pitch, &inputs)?;
    let mut height_angles = pitch.angles.clone();
    height_angles.insert(1, "theta_b");
    Ok(NonlinearContext {
        terms: quantities.iter().map(|q| q.terms).sum(),
        contact: program(&nl.contact, &inputs)?,
        height_generic: generic_program(&nl.pitch, &inputs, height_angles, &[])?,
        pitch,
        state: program(&nl.state, &inputs)?,
        energy: program(&nl.energy, &inputs)?,
        jacobian_rust: split(
            jacobian,
            &jacobian_printed,
            &inputs,
            &crate::nonlinear::JACOBIAN_GROUPS,
        )?,
        jacobian: jacobian_printed,
        equilibrium_generic: generic_program(
            equilibrium,
            &inputs,
            equilibrium_printed.angles.clone(),
            &EQUILIBRIUM_EXTRAS,
        )
        .map_err(|e| format!("the generic equilibrium equations: {e}"))?,
        equilibrium: equilibrium_printed,
        quantities,
        derived,
        fields: STATE.to_vec(),
    })
}
