//! The full nonlinear equations of motion of the Whipple bicycle, derived
//! from the four rigid bodies without small-angle truncation ([`model`]),
//! as straight-line programs for the generated code, and linearized
//! exactly about upright straight running for the third proof
//! ([`linearize`]).

pub mod builder;
pub mod linearize;
pub mod model;

use builder::Builder;
use model::{Inputs, Model};

use crate::model::symbols::parameter_field;
use crate::program::Program;

/// The derived nonlinear equations and the programs that evaluate them.
#[derive(Debug)]
pub struct Nonlinear {
    pub builder: Builder,
    pub model: Model,
    /// z_Q, ∂z_Q/∂(φ, θ_B, δ), Q_x, Q_y, the front heading h_x, h_y and
    /// the cosine of the front wheel's tilt.
    pub contact: Program,
    /// ẋ_P, ẏ_P, ψ̇, θ̇_B, θ̇_F, then M row-major (all nine), then F, then
    /// the contact program's outputs.
    pub state: Program,
    /// The total energy.
    pub energy: Program,
}

/// Derives the nonlinear equations and lowers them to programs. Call on
/// the symbolica worker.
pub fn derive() -> Result<Nonlinear, String> {
    derive_with(
        &Inputs::new(),
        "the nonlinear equations (four bodies)",
        "nl",
    )
}

/// The leaning rider's nonlinear equations ([`Inputs::with_rider`]): the
/// same programs with the upper body as a fifth body, u = (φ̇, δ̇, θ̇_R,
/// φ̇_r). Call on the symbolica worker.
pub fn derive_rider() -> Result<Nonlinear, String> {
    derive_with(
        &Inputs::with_rider()?,
        "the nonlinear equations (the leaning rider)",
        "rl",
    )
}

/// The programs of `inputs`' model, their symbols in namespaces starting
/// with `prefix`.
/// The nonlinear equations of any model of [`crate::models`] (its bodies
/// beyond the four on revolute joints of B or H), their symbols in
/// namespaces starting with `prefix`. Call on the symbolica worker.
pub fn derive_model(
    model: &'static crate::models::Model,
    prefix: &str,
) -> Result<Nonlinear, String> {
    derive_with(
        &Inputs::with_model(model)?,
        "the nonlinear equations (a model)",
        prefix,
    )
}

fn derive_with(inputs: &Inputs, phase: &'static str, prefix: &str) -> Result<Nonlinear, String> {
    let mut builder = Builder::default();
    let model = crate::tools::timing::phase(phase, || model::build(&mut builder, inputs))?;
    let definitions = builder.definitions();
    // A model's own parameters are its description's symbols, named as
    // they are (lowercase).
    let field = |s: symbolica::atom::Symbol| {
        parameter_field(s).or_else(|| {
            inputs.model.and_then(|model| {
                let name = s.get_stripped_name();
                model
                    .quantities
                    .iter()
                    .any(|q| q.symbol == name)
                    .then(|| name.to_lowercase())
            })
        })
    };
    let lower = |what: &str, namespace: &str, outputs: Vec<symbolica::atom::Atom>| {
        Program::lower_in(namespace, &definitions, &outputs, &field)
            .map_err(|e| format!("{what}: {e}"))
    };
    let mut contact = vec![model.residual.clone()];
    contact.extend(model.residual_gradient.iter().cloned());
    contact.extend(model.front_point.iter().cloned());
    contact.extend(model.front_heading.iter().cloned());
    contact.push(model.front_upright.clone());
    let mut state: Vec<_> = model.rates.to_vec();
    // The contact's outputs go last in the state program too, for the
    // simulation's checks.
    state.extend(model.mass.iter().flatten().cloned());
    state.extend(model.forcing.iter().cloned());
    state.extend(contact.iter().cloned());
    let (contact, state, energy) =
        crate::tools::timing::phase("lowering the nonlinear programs", || {
            Ok::<_, String>((
                lower("the front contact", &format!("{prefix}_contact_"), contact)?,
                lower("the state rate", &format!("{prefix}_state_"), state)?,
                lower(
                    "the energy",
                    &format!("{prefix}_energy_"),
                    vec![model.energy.clone()],
                )?,
            ))
        })?;
    Ok(Nonlinear {
        contact,
        state,
        energy,
        builder,
        model,
    })
}
