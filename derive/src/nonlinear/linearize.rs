//! The third route to M, C1, K0, K2: the nonlinear program, linearized
//! exactly about upright straight running.
//!
//! Every quantity of the program is evaluated as a power series to first
//! order in the lateral motion (φ, δ, θ_B, their rates, the accelerations
//! and the torques; the parameters and θ̇_R exact), quantity by quantity in
//! the order they are computed: sin φ is φ and cos φ is 1 to that order, a
//! quotient by a quantity y = y₀ + y₁ is multiplied by 1/y₀ − y₁/y₀², a
//! square root of 1 + x₁ is 1 + x₁/2 (the only radicand, |â × ẑ|², is 1 at
//! upright). The pitch θ_B then follows from the holonomic constraint to
//! first order, and M u̇ − F is read off in (5.3)'s form.

use std::collections::HashMap;

use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};
use symbolica::id::Replacement;

use super::Nonlinear;
use super::model::Inputs;
use crate::bodies::in_paper_terms;
use crate::bodies::series::Series;
use crate::canonical::{Canonical, Equations, collect_entries};
use crate::model::symbols;
use crate::program::{Program, root_of};

/// What linearizing the nonlinear equations gives.
#[derive(Debug, Clone)]
pub struct Linearized {
    pub canonical: Canonical,
    /// z_Q to zeroth order (0: the reference configuration touches the
    /// ground) and θ_B to first order (0: the pitch is of second order).
    pub residual: Atom,
    pub pitch: Atom,
    /// Terms of M u̇ − F outside the lean and steer equations' form: the
    /// forward equation's rest beyond m_θR θ̈_R − T_θR, which must be 0.
    pub forward_rest: Atom,
}

/// The series grading: every small quantity of degree 1 (and a rider's
/// lean, its rates and torque).
fn series(inputs: &Inputs) -> Series {
    let m = symbols::symbols();
    let b = &m.bodies;
    let mut weights: Vec<(Symbol, u32)> = [
        m.phi[0],
        m.phi[1],
        m.phi[2],
        m.delta[0],
        m.delta[1],
        m.delta[2],
        b.theta_b,
        m.theta_r[1],
        m.t_phi,
        m.t_delta,
        b.t_theta_r,
    ]
    .into_iter()
    .map(|x| (x, 1))
    .collect();
    let named = crate::model::symbols::named;
    for j in &inputs.jointed {
        let c = j.joint.coordinate;
        for x in [j.angle, j.speed, named(&format!("{c}_dd"))]
            .into_iter()
            .chain(j.torque)
        {
            weights.push((x, 1));
        }
    }
    Series::new(weights, b.sin_lambda, b.cos_lambda)
}

/// Evaluates the program's quantities as first-order series.
struct Evaluation {
    series: Series,
    values: HashMap<Symbol, Atom>,
    inverses: HashMap<Symbol, Atom>,
}

impl Evaluation {
    fn inverse(&mut self, y: Symbol) -> Result<Atom, String> {
        if let Some(i) = self.inverses.get(&y) {
            return Ok(i.clone());
        }
        let value = self.values.get(&y).cloned().unwrap_or_else(|| Atom::var(y));
        let y0 = self.series.part(&value, 0)?;
        let y1 = self.series.part(&value, 1)?;
        if y0.is_zero() {
            return Err(format!(
                "the nonlinear equations divide by `{}`, which is 0 at upright",
                y.get_stripped_name()
            ));
        }
        let i0 = y0.pow(Atom::num(-1));
        let inverse = (&i0 - i0.pow(Atom::num(2)) * y1).expand();
        self.inverses.insert(y, inverse.clone());
        Ok(inverse)
    }

    /// `e` as a first-order series, its quantities by their series.
    fn of(&mut self, e: &Atom) -> Result<Atom, String> {
        // Quotients by quantities first.
        let mut divisors = Vec::new();
        collect_divisors(e.as_view(), &mut divisors);
        let mut reps: Vec<(Atom, Atom)> = Vec::new();
        for (y, k) in divisors {
            let inv = self.inverse(y)?;
            reps.push((Atom::var(y).pow(Atom::num(-k)), inv.pow(Atom::num(k))));
        }
        let mut e = e.clone();
        if !reps.is_empty() {
            let r: Vec<Replacement> = reps
                .iter()
                .map(|(a, b)| Replacement::new(a.to_pattern(), b.to_pattern()))
                .collect();
            e = e.replace_multiple(&r);
        }
        let reps: Vec<Replacement> = e
            .get_all_symbols(false)
            .into_iter()
            .filter_map(|s| self.values.get(&s).map(|v| (s, v.clone())))
            .map(|(s, v)| Replacement::new(Atom::var(s).to_pattern(), v.to_pattern()))
            .collect();
        let e = if reps.is_empty() {
            e
        } else {
            e.replace_multiple(&reps)
        };
        self.series.trunc(&e, 1)
    }
}

fn collect_divisors(a: AtomView, out: &mut Vec<(Symbol, i64)>) {
    match a {
        AtomView::Pow(p) => {
            let (base, exp) = p.get_base_exp();
            if let (AtomView::Var(v), Ok(n)) = (base, i64::try_from(exp))
                && n < 0
            {
                if !out.contains(&(v.get_symbol(), -n)) {
                    out.push((v.get_symbol(), -n));
                }
            } else {
                collect_divisors(base, out);
            }
        }
        AtomView::Mul(m) => m.iter().for_each(|f| collect_divisors(f, out)),
        AtomView::Add(s) => s.iter().for_each(|t| collect_divisors(t, out)),
        _ => {}
    }
}

/// The outputs of `program` as first-order series about upright.
fn evaluate(program: &Program, inputs: &Inputs) -> Result<(Series, Vec<Atom>), String> {
    let m = symbols::symbols();
    let b = &m.bodies;
    let var = Atom::var;
    let mut values: HashMap<Symbol, Atom> = HashMap::new();
    for (s, v) in [
        (inputs.sin_phi, var(m.phi[0])),
        (inputs.cos_phi, Atom::num(1)),
        (inputs.sin_theta_b, var(b.theta_b)),
        (inputs.cos_theta_b, Atom::num(1)),
        (inputs.sin_delta, var(m.delta[0])),
        (inputs.cos_delta, Atom::num(1)),
        (inputs.sin_psi, Atom::num(0)),
        (inputs.cos_psi, Atom::num(1)),
    ] {
        values.insert(s, v);
    }
    for j in &inputs.jointed {
        values.insert(j.sin, var(j.angle));
        values.insert(j.cos, Atom::num(1));
    }
    let mut ev = Evaluation {
        series: series(inputs),
        values,
        inverses: HashMap::new(),
    };
    for st in &program.statements {
        let value = match root_of(st.value.as_view()) {
            Some(radicand) => {
                let r = ev.of(&radicand.to_owned())?;
                let r0 = ev.series.part(&r, 0)?;
                if r0 != Atom::num(1) {
                    return Err(format!(
                        "the radicand of `{}` is {r0} at upright, not 1",
                        st.name
                    ));
                }
                (Atom::num(1) + ev.series.part(&r, 1)? / Atom::num(2)).expand()
            }
            None => ev.of(&st.value)?,
        };
        ev.values.insert(st.symbol, value);
    }
    let outputs = program
        .outputs
        .iter()
        .map(|o| ev.of(o))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((ev.series, outputs))
}

/// Linearizes the emitted programs of `nonlinear` (what the generated code
/// computes) about upright straight running at speed v.
pub fn linearize(nonlinear: &Nonlinear) -> Result<Linearized, String> {
    let m = symbols::symbols();
    let b = &m.bodies;
    let var = Atom::var;
    let inputs = Inputs::new();
    let (pitch, residual0) = first_order_pitch(nonlinear, &inputs)?;

    // M u̇ − F, θ_B eliminated; the state program's outputs are the five
    // dependent rates, M row-major, then F.
    let (series, state) = evaluate(&nonlinear.state, &inputs)?;
    let accelerations = [m.phi[2], m.delta[2], m.theta_r[1]];
    let mut equations = Vec::new();
    for r in 0..3 {
        let mut e = -&state[14 + r];
        for (s, a) in accelerations.iter().enumerate() {
            e += series.part(&state[5 + 3 * r + s], 0)? * var(*a);
        }
        let e = e.replace(var(b.theta_b)).with(pitch.clone());
        equations.push(in_paper_terms(&series.trunc(&e, 1)?)?);
    }
    let entries = collect_entries(&Equations {
        lean: equations[0].clone(),
        steer: equations[1].clone(),
    })?;
    let forward = &equations[2];
    let accel = var(m.theta_r[1]);
    let forward_inertia = forward.coefficient(accel.as_view()).expand();
    let forward_rest = (forward - &forward_inertia * &accel + var(b.t_theta_r)).expand();
    Ok(Linearized {
        canonical: Canonical {
            entries,
            forward_inertia,
        },
        residual: residual0,
        pitch,
        forward_rest,
    })
}

/// A model's nonlinear programs ([`super::derive_model`]) linearized the
/// same way: its lean, steer and joints' equations M u̇ − F (in the paper's
/// terms, θ_B eliminated), and the forward equation's rest beyond
/// m_θR θ̈_R − T_θR.
pub fn linearize_model(
    nonlinear: &Nonlinear,
    model: &'static crate::models::Model,
) -> Result<(Vec<Atom>, Atom), String> {
    let m = symbols::symbols();
    let b = &m.bodies;
    let var = Atom::var;
    let inputs = Inputs::with_model(model)?;
    let (pitch, _) = first_order_pitch(nonlinear, &inputs)?;
    let (series, state) = evaluate(&nonlinear.state, &inputs)?;
    let n = inputs.speeds.len();
    let named = crate::model::symbols::named;
    let mut accelerations = vec![m.phi[2], m.delta[2], m.theta_r[1]];
    accelerations.extend(
        inputs
            .jointed
            .iter()
            .map(|j| named(&format!("{}_dd", j.joint.coordinate))),
    );
    let mut equations = Vec::new();
    for r in 0..n {
        let mut e = -&state[5 + n * n + r];
        for (s, a) in accelerations.iter().enumerate() {
            e += series.part(&state[5 + n * r + s], 0)? * var(*a);
        }
        let e = e.replace(var(b.theta_b)).with(pitch.clone());
        equations.push(in_paper_terms(&series.trunc(&e, 1)?)?);
    }
    let forward = equations.remove(2);
    let accel = var(m.theta_r[1]);
    let forward_inertia = forward.coefficient(accel.as_view()).expand();
    let forward_rest = (&forward - &forward_inertia * &accel + var(b.t_theta_r)).expand();
    Ok((equations, forward_rest))
}

/// θ_B to first order from z_Q = 0 (of the contact program), and z_Q to
/// zeroth order.
fn first_order_pitch(nonlinear: &Nonlinear, inputs: &Inputs) -> Result<(Atom, Atom), String> {
    let b = &symbols::symbols().bodies;
    let var = Atom::var;
    // θ_B to first order from z_Q = 0.
    let (series, contact) = evaluate(&nonlinear.contact, inputs)?;
    let residual = &contact[0];
    let slope = residual.coefficient(var(b.theta_b).as_view()).expand();
    if slope.is_zero() {
        return Err("the front contact height does not depend on the pitch at upright".into());
    }
    let pitch = (-(residual - &slope * var(b.theta_b)) / &slope)
        .together()
        .expand();
    Ok((series.part(&pitch, 1)?, series.part(residual, 0)?))
}
