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

use symbolica::atom::Atom;

use crate::model::symbols::parameter_field;
use crate::program::{Direction, Program};

/// The derived nonlinear equations and the programs that evaluate them.
#[derive(Debug)]
pub struct Nonlinear {
    pub builder: Builder,
    pub model: Model,
    /// z_Q, ∂z_Q/∂(φ, θ_B, δ), Q_x, Q_y, the front heading h_x, h_y and
    /// the cosine of the front wheel's tilt.
    pub contact: Program,
    /// The contact program pruned to z_Q and ∂z_Q/∂θ_B: what the pitch's
    /// Newton steps need.
    pub pitch: Program,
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
        pitch: contact.pruned(&[0, 2]),
        contact,
        state,
        energy,
        builder,
        model,
    })
}

/// The directions of [`jacobian`], as the generated code names them: the
/// configuration's lean, pitch and steer, then the three independent
/// speeds.
pub const JACOBIAN_DIRECTIONS: [&str; 6] =
    ["phi", "theta_b", "delta", "phi_d", "delta_d", "theta_r_d"];

/// The groups of [`jacobian`]'s outputs, by name, and where they are: M,
/// F and ∂z_Q (`values`), then the partials along each direction.
pub const JACOBIAN_GROUPS: [(&str, std::ops::Range<usize>); 7] = [
    ("values", 0..15),
    ("phi", 15..27),
    ("theta_b", 27..39),
    ("delta", 39..51),
    ("phi_d", 51..54),
    ("delta_d", 54..57),
    ("theta_r_d", 57..60),
];

/// Where the state program's outputs are: the five dependent rates, M
/// row-major, F, then the contact's (z_Q, ∂z_Q/∂(φ, θ_B, δ), …).
const MASS: std::ops::Range<usize> = 5..14;
const FORCING: std::ops::Range<usize> = 14..17;
const SLOPE: std::ops::Range<usize> = 18..21;

/// The program of the state rate's partial derivatives, for the Jacobian
/// of the reduced equations in (φ, δ, φ̇, δ̇, θ̇_R) and for steady turns:
/// the Whipple state program (`nl.state`) differentiated symbolically
/// along [`JACOBIAN_DIRECTIONS`] ([`Program::differentiate`]; φ, θ_B, δ
/// read as their sines and cosines). Its outputs: M row-major (9), F (3),
/// ∂z_Q/∂(φ, θ_B, δ) (3), then ∂M and ∂F (12) along φ, θ_B and δ, then
/// ∂F (3) along φ̇, δ̇ and θ̇_R (M does not depend on the speeds: checked).
/// Call on the symbolica worker.
pub fn jacobian(nl: &Nonlinear) -> Result<Program, String> {
    let inputs = Inputs::new();
    let angle = |sin, cos| vec![(sin, Atom::var(cos)), (cos, -Atom::var(sin))];
    let speed = |x| vec![(x, Atom::num(1))];
    let seeds = [
        angle(inputs.sin_phi, inputs.cos_phi),
        angle(inputs.sin_theta_b, inputs.cos_theta_b),
        angle(inputs.sin_delta, inputs.cos_delta),
        speed(inputs.speeds[0]),
        speed(inputs.speeds[1]),
        speed(inputs.speeds[2]),
    ];
    let directions: Vec<Direction> = JACOBIAN_DIRECTIONS
        .iter()
        .zip(seeds)
        .map(|(name, seeds)| Direction {
            name: name.to_string(),
            seeds,
        })
        .collect();
    let of: Vec<usize> = MASS.chain(FORCING).collect();
    let (definitions, derivatives) =
        crate::tools::timing::phase("the state rate's Jacobian, differentiated", || {
            nl.state.differentiate(&of, &directions, "nl_jacobian_")
        })?;
    let mut outputs: Vec<Atom> = of
        .iter()
        .copied()
        .chain(SLOPE)
        .map(|i| nl.state.outputs[i].clone())
        .collect();
    for (k, d) in derivatives.into_iter().enumerate() {
        if k < 3 {
            outputs.extend(d);
        } else {
            if let Some(i) = d[..MASS.len()].iter().position(|x| !x.is_zero()) {
                return Err(format!(
                    "the mass matrix depends on the speed {}: its entry {i} has derivative {}",
                    JACOBIAN_DIRECTIONS[k], d[i]
                ));
            }
            outputs.extend(d[MASS.len()..].iter().cloned());
        }
    }
    crate::tools::timing::phase("lowering the Jacobian", || {
        Program::lower_in("nl_jacobian_", &definitions, &outputs, &parameter_field)
            .map_err(|e| format!("the state rate's Jacobian: {e}"))
    })
}

/// The equilibrium equations: the Whipple state program at φ̇ = δ̇ = 0 and
/// no torques (a steady turn's speeds), constants propagated and lowered
/// again. Outputs: F (3), then ψ̇. A steady turn has F_φ = 0, T_δ = −F_δ,
/// and F_θR = 0. Call on the symbolica worker.
pub fn equilibrium(nl: &Nonlinear) -> Result<Program, String> {
    use symbolica::atom::AtomCore;
    use symbolica::id::Replacement;
    let inputs = Inputs::new();
    let zero: Vec<Replacement> = [inputs.speeds[0], inputs.speeds[1]]
        .iter()
        .chain(&inputs.torques)
        .map(|s| Replacement::new(Atom::var(*s).to_pattern(), Atom::num(0).to_pattern()))
        .collect();
    let definitions: Vec<(symbolica::atom::Symbol, String, Atom)> = nl
        .state
        .statements
        .iter()
        .map(|s| (s.symbol, s.name.clone(), s.value.replace_multiple(&zero)))
        .collect();
    let outputs: Vec<Atom> = FORCING
        .chain([2])
        .map(|i| nl.state.outputs[i].replace_multiple(&zero))
        .collect();
    crate::tools::timing::phase("lowering the equilibrium equations", || {
        Program::lower_in("nl_equilibrium_", &definitions, &outputs, &parameter_field)
            .map_err(|e| format!("the equilibrium equations: {e}"))
    })
}
