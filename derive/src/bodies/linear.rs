//! The linear route for any model of [`crate::models`]: the four bodies
//! every bicycle has placed by [`super::geometry`], each body beyond them
//! on its revolute joint of the rear or the front frame, Kane's method on
//! them all ([`super::kane`]), and the linear equations in the coordinates
//! q = (φ, δ, then each joint's angle):
//!
//! M q̈ + (v C1 + C0) q̇ + (g K0 + v² K2 + Ks) q = (T_φ, T_δ, each joint's torque),
//!
//! C0 and Ks holding the joints' dampers and springs.
//!
//! A model's own symbols (those not in Table 1) are created when its
//! derivation first runs, in the order of its description: each joint's
//! angle, rate, acceleration and torque, its body's mass, centre and
//! inertia, the joint's point, spring and damper.

use symbolica::atom::{Atom, AtomCore, Symbol};

use super::geometry::{self, Bicycle, Body};
use super::kane::{self, Jointed, System};
use super::{in_paper_terms, series_with};
use crate::model::symbols::{self as table, named};
use crate::models::{Axis, Chassis, Extra, Model, Quantity, quantity};
use crate::tools::vector::{self as vec, Matrix, Vector};

/// The names of [`LinearEquations::matrices`], in order.
pub const MATRICES: [&str; 6] = ["M", "C1", "C0", "K0", "K2", "Ks"];

/// A model's linear equations.
#[derive(Debug, Clone)]
pub struct LinearEquations {
    pub model: &'static Model,
    /// (q, q̇, q̈) of each coordinate: φ, δ, then the joints'.
    pub coordinates: Vec<[Symbol; 3]>,
    /// The generalized force of each equation: T_φ, T_δ, the joints'
    /// torques (none for a joint without one).
    pub forces: Vec<Option<Symbol>>,
    /// [M, C1, C0, K0, K2, Ks], each n × n row-major, rows the equations,
    /// columns the coordinates; in the parameters of Table 1 and the
    /// model's own, sin λ and cos λ as functions.
    pub matrices: [Vec<Atom>; 6],
    /// The model's own parameters (beyond Table 1's), in the order of its
    /// description, each with its field name in the generated code.
    pub parameters: Vec<(Symbol, String)>,
    /// Their descriptions, in the same order.
    pub quantities: Vec<&'static Quantity>,
}

impl LinearEquations {
    /// The number of coordinates.
    pub fn order(&self) -> usize {
        self.coordinates.len()
    }

    /// The code's name of a parameter of the model: a field of Table 1's,
    /// or the model's own.
    pub fn field_name(&self, s: Symbol) -> Option<String> {
        table::parameter_field(s).or_else(|| {
            self.parameters
                .iter()
                .find(|(p, _)| *p == s)
                .map(|(_, f)| f.clone())
        })
    }

    /// The entries of [`LinearEquations::matrices`] as one straight-line
    /// program, its symbols in `namespace`.
    pub fn program(&self, namespace: &str) -> Result<crate::program::Program, String> {
        let outputs: Vec<Atom> = self.matrices.iter().flatten().cloned().collect();
        crate::program::Program::lower_in(namespace, &[], &outputs, &|s| self.field_name(s))
    }
}

/// The symbols of one joint beyond the four bodies: its angle's triple and
/// its torque (0 when it has none), its spring and damper (0 when absent).
struct JointSymbols {
    coordinate: [Symbol; 3],
    torque: Option<Symbol>,
    stiffness: Atom,
    damping: Atom,
}

/// Creates the symbols of `extra`'s joint and body in the order of the
/// module's documentation, returning the joint's and the own parameters
/// met on the way.
fn joint_symbols(extra: &Extra, own: &mut Vec<(Symbol, String)>) -> Result<JointSymbols, String> {
    let j = extra.joint;
    let c = j.coordinate;
    let coordinate = [
        named(c),
        named(&format!("{c}_d")),
        named(&format!("{c}_dd")),
    ];
    let torque = j.torque.map(named);
    let optional = |name: Option<&str>| name.map_or(Ok(Atom::num(0)), quantity);
    let mut names: Vec<&str> = extra.body.parameters();
    names.extend(j.through);
    names.extend(j.stiffness.iter().chain(&j.damping));
    for name in names {
        let atom = quantity(name)?;
        for s in atom.get_all_symbols(false) {
            let known = table::symbols().is_declared(s) || own.iter().any(|(o, _)| *o == s);
            if !known {
                own.push((s, s.get_stripped_name().to_lowercase()));
            }
        }
    }
    Ok(JointSymbols {
        coordinate,
        torque,
        stiffness: optional(j.stiffness)?,
        damping: optional(j.damping)?,
    })
}

/// A body of the description in the route's terms.
fn body(b: &crate::models::Body) -> Result<Body, String> {
    Ok(Body {
        name: b.name,
        mass: b.mass()?,
        centre: b.centre()?,
        inertia: b.inertia()?,
    })
}

/// The axis of `axis` in the parent's axes.
fn local_axis(axis: Axis) -> Vector {
    match axis {
        Axis::X => vec::unit(0),
        Axis::Y => vec::unit(1),
        Axis::Z => vec::unit(2),
        Axis::Steer => {
            let s = super::symbols();
            [
                Atom::var(s.sin_lambda),
                Atom::num(0),
                Atom::var(s.cos_lambda),
            ]
        }
    }
}

/// `extra`'s body on its joint in the configuration, to second order.
fn jointed(
    extra: &Extra,
    symbols: &JointSymbols,
    bicycle: &Bicycle,
    config: &geometry::Configuration,
    series: &super::series::Series,
) -> Result<Jointed, String> {
    let j = extra.joint;
    let child = body(extra.body)?;
    // A point of the parent moves with it: B with the rear wheel's centre,
    // H with the front wheel's.
    let (parent_frame, origin, origin_ref) = match extra.parent {
        1 => (
            &config.rear_frame,
            &config.centres[0],
            &bicycle.rear_wheel.centre,
        ),
        _ => (
            &config.front_frame,
            &config.centres[3],
            &bicycle.front_wheel.centre,
        ),
    };
    let in_parent = |p: &Vector| -> Result<Vector, String> {
        series.vector(
            &vec::add(origin, &vec::apply(parent_frame, &vec::sub(p, origin_ref))),
            2,
        )
    };
    let through_ref = [
        quantity(j.through[0])?,
        Atom::num(0),
        quantity(j.through[1])?,
    ];
    let through = in_parent(&through_ref)?;
    let local = local_axis(j.axis);
    let axis = match j.axis {
        Axis::X => vec::column(parent_frame, 0),
        Axis::Y => vec::column(parent_frame, 1),
        Axis::Z => vec::column(parent_frame, 2),
        Axis::Steer => vec::apply(parent_frame, &local),
    };
    let axis = series.vector(&axis, 2)?;
    let q = Atom::var(symbols.coordinate[0]);
    let frame = series.matrix(&vec::mul(parent_frame, &geometry::rotation(&local, &q)), 2)?;
    let centre = series.vector(
        &vec::add(
            &through,
            &vec::apply(&frame, &vec::sub(&child.centre, &through_ref)),
        ),
        2,
    )?;
    let applied = symbols.torque.map_or(Atom::num(0), Atom::var);
    let torque =
        applied - &symbols.stiffness * &q - &symbols.damping * Atom::var(symbols.coordinate[1]);
    Ok(Jointed {
        mass: child.mass,
        inertia: child.inertia,
        frame,
        centre,
        axis,
        coordinate: symbols.coordinate,
        torque,
        parent: extra.parent,
    })
}

/// Derives `model`'s linear equations. Call on the symbolica worker.
pub fn derive(model: &'static Model) -> Result<LinearEquations, String> {
    let chassis: Chassis = model.chassis()?;
    let m = table::symbols();
    let mut parameters = Vec::new();
    let symbols: Vec<JointSymbols> = chassis
        .extra()
        .map(|e| joint_symbols(e, &mut parameters))
        .collect::<Result<_, _>>()?;
    let bicycle = Bicycle::from_model(model)?;
    let small: Vec<Symbol> = symbols
        .iter()
        .flat_map(|s| s.coordinate.into_iter().chain(s.torque))
        .collect();
    let series = series_with(&small);
    let config = geometry::configuration(&bicycle, &series)?;
    let bodies: Vec<Jointed> = chassis
        .extra()
        .zip(&symbols)
        .map(|(e, s)| jointed(e, s, &bicycle, &config, &series))
        .collect::<Result<_, _>>()?;
    let kane = kane::equations_with(&bicycle, &config, &series, System::Constrained, &bodies)?;
    for e in &kane.equations {
        let nominal = series.part(e, 0)?;
        if !nominal.is_zero() {
            return Err(format!(
                "upright straight running does not solve the {}'s equations: {nominal}",
                model.name
            ));
        }
    }
    // Lean φ̇, steer δ̇, forward θ̇_R, then the joints' rates; the residuals
    // −(F_r + F_r*), the forward equation left out.
    let mut coordinates = vec![m.phi, m.delta];
    let mut forces = vec![Some(m.t_phi), Some(m.t_delta)];
    let mut rows = Vec::with_capacity(kane.equations.len() - 1);
    for (k, e) in kane.equations.iter().enumerate() {
        if k != 2 {
            rows.push(in_paper_terms(&-e)?);
        }
    }
    for s in &symbols {
        coordinates.push(s.coordinate);
        forces.push(s.torque);
    }
    let matrices = collect(model, &rows, &coordinates, &forces)?;
    let quantities = parameters
        .iter()
        .map(|(s, _)| {
            let name = s.get_stripped_name();
            model
                .quantities
                .iter()
                .find(|q| q.symbol == name)
                .ok_or_else(|| {
                    format!(
                        "the {}: the parameter `{name}` is not described",
                        model.name
                    )
                })
        })
        .collect::<Result<_, _>>()?;
    Ok(LinearEquations {
        model,
        coordinates,
        forces,
        matrices,
        parameters,
        quantities,
    })
}

/// The six matrices from the equations `rows` (each with its generalized
/// force): q̈ gives M; q̇ gives v C1 + C0; q gives g K0 + v² K2 + Ks. Fails
/// when anything is left over.
fn collect(
    model: &Model,
    rows: &[Atom],
    coordinates: &[[Symbol; 3]],
    forces: &[Option<Symbol>],
) -> Result<[Vec<Atom>; 6], String> {
    let m = table::symbols();
    let n = coordinates.len();
    let (v, g) = (Atom::var(m.v), Atom::var(m.g));
    let mut matrices: [Vec<Atom>; 6] = std::array::from_fn(|_| vec![Atom::num(0); n * n]);
    for (i, eq) in rows.iter().enumerate() {
        let mut rebuilt = forces[i].map_or(Atom::num(0), |f| -Atom::var(f));
        for (j, [q, q_d, q_dd]) in coordinates.iter().enumerate() {
            let k = n * i + j;
            let (q, q_d, q_dd) = (Atom::var(*q), Atom::var(*q_d), Atom::var(*q_dd));
            let mass = eq.coefficient(q_dd.as_view()).expand();
            let rate = eq.coefficient(q_d.as_view()).expand();
            let angle = eq.coefficient(q.as_view()).expand();
            let c1 = rate.coefficient(v.as_view()).expand();
            let c0 = (&rate - &c1 * &v).expand();
            let k0 = angle.coefficient(g.as_view()).expand();
            let k2 = angle.coefficient(v.pow(Atom::num(2)).as_view()).expand();
            let ks = (&angle - &k0 * &g - &k2 * v.pow(Atom::num(2))).expand();
            for (name, x) in [("C0", &c0), ("Ks", &ks)] {
                if x.contains_symbol(m.v) || (name == "Ks" && x.contains_symbol(m.g)) {
                    return Err(format!(
                        "the {}'s {name}[{i}][{j}] depends on the speed or gravity: {x}",
                        model.name
                    ));
                }
            }
            rebuilt += &mass * &q_dd
                + (&c1 * &v + &c0) * &q_d
                + (&k0 * &g + &k2 * v.pow(Atom::num(2)) + &ks) * &q;
            for (slot, x) in matrices.iter_mut().zip([mass, c1, c0, k0, k2, ks]) {
                slot[k] = x;
            }
        }
        let rest = (eq - &rebuilt).expand();
        if !rest.is_zero() {
            return Err(format!(
                "the {}'s equation {i} has terms outside the canonical form: {rest}",
                model.name
            ));
        }
    }
    Ok(matrices)
}

/// The bicycle of `model` with every body beyond the four rigidly part of
/// its parent: each parent and its bodies combined (their mass centre, and
/// the parallel-axis theorem about it).
pub fn locked(model: &'static Model) -> Result<Bicycle, String> {
    let chassis = model.chassis()?;
    let mut bicycle = Bicycle::from_model(model)?;
    for extra in chassis.extra() {
        let child = body(extra.body)?;
        let parent = match extra.parent {
            1 => &mut bicycle.rear_frame,
            _ => &mut bicycle.front_frame,
        };
        *parent = lump(parent, &child);
    }
    Ok(bicycle)
}

/// `a` and `b` as one rigid body.
fn lump(a: &Body, b: &Body) -> Body {
    let mass = &a.mass + &b.mass;
    let centre = vec::scale(
        &mass.pow(Atom::num(-1)),
        &vec::add(
            &vec::scale(&a.mass, &a.centre),
            &vec::scale(&b.mass, &b.centre),
        ),
    );
    let moved = |body: &Body| -> Matrix {
        let d = vec::sub(&body.centre, &centre);
        let d2 = vec::dot(&d, &d);
        let mut out = body.inertia.clone();
        for (i, row) in out.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                let delta = if i == j { d2.clone() } else { Atom::num(0) };
                *x = &*x + &body.mass * (delta - &d[i] * &d[j]);
            }
        }
        out
    };
    let inertia = vec::mat_add(&moved(a), &moved(b));
    Body {
        name: a.name,
        mass,
        centre,
        inertia,
    }
}
