//! The four rigid bodies and their configuration: orientations, centres of
//! mass and contact points, expanded to second order, with the rear-frame
//! pitch fixed by the front wheel touching the ground.
//!
//! Frames (the paper's): inertial axes x forward, y right, z down, origin at
//! the rear contact point P. The rear frame B is yawed by ψ about z, leaned
//! by φ about the new x (the line where the rear frame plane meets the
//! ground) and pitched by θ_B about the rear axle; the front frame H turns
//! by δ about the steer axis λ̂ = (sin λ, 0, cos λ) of B, which meets the
//! ground a trail c ahead of the front contact in the reference
//! configuration. The wheels spin about their axles; being axisymmetric,
//! their inertia in their carrier frame (B or H) does not depend on the
//! spin angle, so θ_R and θ_F themselves never appear, only their rates.

use symbolica::atom::{Atom, AtomCore};

use super::series::{Series, reduce_unit_circle};
use super::symbols;
use crate::model::symbols::expr;
use crate::models::{self, Model, quantity};
use crate::tools::algebra::solve_linear;
use crate::tools::vector::{self as vec, Matrix, Vector};

/// One rigid body: its mass, centre of mass in the reference configuration
/// (relative to P) and inertia tensor about the centre of mass in its own
/// frame.
#[derive(Debug, Clone)]
pub struct Body {
    pub name: &'static str,
    pub mass: Atom,
    pub centre: Vector,
    pub inertia: Matrix,
}

/// The four bodies every model has and their geometry, from a model's
/// description.
#[derive(Debug, Clone)]
pub struct Bicycle {
    pub rear_wheel: Body,
    pub rear_frame: Body,
    pub front_frame: Body,
    pub front_wheel: Body,
    /// Where the steer axis passes in the reference configuration: it
    /// meets the ground there, (w + c, 0, 0) for the benchmark's.
    pub steer_point: Vector,
    pub r_r: Atom,
    pub r_f: Atom,
    pub g: Atom,
}

impl Bicycle {
    /// The benchmark bicycle's bodies, in the symbols of Table 1
    /// ([`models::whipple`]).
    pub fn from_parameters() -> Result<Bicycle, String> {
        Bicycle::from_model(&models::whipple::MODEL)
    }

    /// The four bodies of `model` (checked by [`Model::chassis`]).
    pub fn from_model(model: &'static Model) -> Result<Bicycle, String> {
        let chassis = model.chassis()?;
        let body = |b: &models::Body| -> Result<Body, String> {
            Ok(Body {
                name: b.name,
                mass: b.mass()?,
                centre: b.centre()?,
                inertia: b.inertia()?,
            })
        };
        let [rear_wheel, rear_frame, front_frame, front_wheel] = chassis.bodies;
        let [x, z] = chassis.steer_point;
        Ok(Bicycle {
            rear_wheel: body(rear_wheel)?,
            rear_frame: body(rear_frame)?,
            front_frame: body(front_frame)?,
            front_wheel: body(front_wheel)?,
            steer_point: [quantity(x)?, Atom::num(0), quantity(z)?],
            r_r: quantity(chassis.radii[0])?,
            r_f: quantity(chassis.radii[1])?,
            g: expr("g")?,
        })
    }

    /// The bodies in the order R, B, H, F.
    pub fn bodies(&self) -> [&Body; 4] {
        [
            &self.rear_wheel,
            &self.rear_frame,
            &self.front_frame,
            &self.front_wheel,
        ]
    }
}

/// Whether `wheel`'s inertia tensor is the same after any spin θ about its
/// axle: R_y(θ) I R_y(θ)ᵀ = I, exactly, modulo sin²θ + cos²θ = 1. This is
/// why the spin angles θ_R, θ_F never enter, only their rates.
pub fn spin_invariant(wheel: &Body) -> bool {
    let s = symbols();
    let (sin, cos) = (Atom::var(s.sin_spin), Atom::var(s.cos_spin));
    let z = || Atom::num(0);
    let spin: Matrix = [
        [cos.clone(), z(), sin.clone()],
        [z(), Atom::num(1), z()],
        [-&sin, z(), cos.clone()],
    ];
    let turned = vec::mul(&vec::mul(&spin, &wheel.inertia), &vec::transpose(&spin));
    turned
        .iter()
        .flatten()
        .zip(wheel.inertia.iter().flatten())
        .all(|(a, b)| reduce_unit_circle(&(a - b).expand(), s.sin_spin, s.cos_spin).is_zero())
}

/// The rotation by `angle` about the unit vector `axis`, Rodrigues'
/// formula to second order: I + a K + a²/2 K².
pub(crate) fn rotation(axis: &Vector, angle: &Atom) -> Matrix {
    let k = vec::skew(axis);
    let k2 = vec::mul(&k, &k);
    vec::mat_add(
        &vec::mat_add(&vec::identity(), &vec::mat_scale(angle, &k)),
        &vec::mat_scale(&(angle.pow(Atom::num(2)) / 2), &k2),
    )
}

/// A wheel's tilt ẑ·â (of first order) and 1/√(1 − (ẑ·â)²) to second
/// order, 1 + (ẑ·â)²/2: the norm shared by the downward and the forward
/// direction in the wheel's plane.
fn tilt(axle: &Vector) -> (Atom, Atom) {
    let tilt = vec::dot(&vec::unit(2), axle);
    let inverse_norm = Atom::num(1) + tilt.pow(Atom::num(2)) / 2;
    (tilt, inverse_norm)
}

/// The lowest point of a disc of radius `r` centred at `centre` whose axle
/// is the unit vector `axle`: centre + r ĝ, with ĝ the unit vector in the
/// wheel plane closest to straight down,
/// ĝ = (ẑ − (ẑ·â) â) / √(1 − (ẑ·â)²), the root to second order (see `tilt`).
pub fn lowest_point(
    series: &Series,
    centre: &Vector,
    axle: &Vector,
    r: &Atom,
) -> Result<Vector, String> {
    let (tilt, inverse_norm) = tilt(axle);
    let in_plane = vec::sub(&vec::unit(2), &vec::scale(&tilt, axle));
    series.vector(
        &vec::add(centre, &vec::scale(&(r * inverse_norm), &in_plane)),
        2,
    )
}

/// The horizontal unit vector in a wheel's plane, pointing forward:
/// (â × ẑ) / |â × ẑ|, with |â × ẑ| = √(1 − (ẑ·â)²) (see `tilt`).
pub fn heading(series: &Series, axle: &Vector) -> Result<Vector, String> {
    let (_, inverse_norm) = tilt(axle);
    series.vector(
        &vec::scale(&inverse_norm, &vec::cross(axle, &vec::unit(2))),
        2,
    )
}

/// The configuration of the bicycle to second order in φ, δ, ψ.
#[derive(Debug, Clone)]
pub struct Configuration {
    /// Yaw then lean, R_z(ψ) R_x(φ): the orientation of the rear wheel's
    /// plane.
    pub lean_frame: Matrix,
    /// R_B = R_z(ψ) R_x(φ) R_y(θ_B).
    pub rear_frame: Matrix,
    /// R_H = R_B R_λ̂(δ).
    pub front_frame: Matrix,
    /// The steer axis in inertial axes, R_B λ̂.
    pub steer_axis: Vector,
    /// Centres of mass relative to P, in the order R, B, H, F.
    pub centres: [Vector; 4],
    /// The lowest point of the rear wheel (P itself) and of the front
    /// wheel (Q), relative to P.
    pub rear_contact: Vector,
    pub front_contact: Vector,
    /// θ_B from the front-contact condition, to second order in φ and δ.
    pub pitch: Atom,
}

impl Configuration {
    /// The lean axis R_z(ψ) x̂: where the rear frame plane meets the ground.
    pub fn lean_axis(&self) -> Vector {
        vec::column(&self.lean_frame, 0)
    }

    /// The rear axle R_B ŷ (the rear frame's y axis).
    pub fn rear_axle(&self) -> Vector {
        vec::column(&self.rear_frame, 1)
    }

    /// The front axle R_H ŷ (the front frame's y axis).
    pub fn front_axle(&self) -> Vector {
        vec::column(&self.front_frame, 1)
    }
}

/// Builds the configuration and solves the holonomic constraint: Q on the
/// ground (z_Q = 0) fixes the pitch θ_B.
pub fn configuration(bicycle: &Bicycle, series: &Series) -> Result<Configuration, String> {
    let s = symbols();
    let m = crate::model::symbols::symbols();
    let (phi, delta, psi) = (
        Atom::var(m.phi[0]),
        Atom::var(m.delta[0]),
        Atom::var(m.psi[0]),
    );
    let theta_b = Atom::var(s.theta_b);
    let lambda_hat: Vector = [
        Atom::var(s.sin_lambda),
        Atom::num(0),
        Atom::var(s.cos_lambda),
    ];
    let trunc = |a: &Matrix| series.matrix(a, 2);

    let build = |pitch: &Atom| -> Result<Configuration, String> {
        let lean_frame = trunc(&vec::mul(
            &rotation(&vec::unit(2), &psi),
            &rotation(&vec::unit(0), &phi),
        ))?;
        let rear_frame = trunc(&vec::mul(&lean_frame, &rotation(&vec::unit(1), pitch)))?;
        let front_frame = trunc(&vec::mul(&rear_frame, &rotation(&lambda_hat, &delta)))?;
        let steer_axis = series.vector(&vec::apply(&rear_frame, &lambda_hat), 2)?;

        // The rear wheel stands on P: its centre is r_R up the wheel plane.
        let rear_centre = vec::scale(&-&bicycle.r_r, &vec::column(&lean_frame, 2));
        let rear_centre_ref = &bicycle.rear_wheel.centre;
        // Points of B turn with B about the rear axle.
        let in_rear_frame = |p: &Vector| -> Result<Vector, String> {
            series.vector(
                &vec::add(
                    &rear_centre,
                    &vec::apply(&rear_frame, &vec::sub(p, rear_centre_ref)),
                ),
                2,
            )
        };
        // The steer axis meets the ground at (w + c, 0, 0) in the reference
        // configuration; points of H turn with H about it.
        let axis_ref = &bicycle.steer_point;
        let axis_point = in_rear_frame(axis_ref)?;
        let in_front_frame = |p: &Vector| -> Result<Vector, String> {
            series.vector(
                &vec::add(
                    &axis_point,
                    &vec::apply(&front_frame, &vec::sub(p, axis_ref)),
                ),
                2,
            )
        };
        let front_centre = in_front_frame(&bicycle.front_wheel.centre)?;
        let centres = [
            series.vector(&rear_centre, 2)?,
            in_rear_frame(&bicycle.rear_frame.centre)?,
            in_front_frame(&bicycle.front_frame.centre)?,
            front_centre.clone(),
        ];
        let rear_contact = lowest_point(
            series,
            &centres[0],
            &vec::column(&rear_frame, 1),
            &bicycle.r_r,
        )?;
        let front_contact = lowest_point(
            series,
            &front_centre,
            &vec::column(&front_frame, 1),
            &bicycle.r_f,
        )?;
        Ok(Configuration {
            lean_frame,
            rear_frame,
            front_frame,
            steer_axis,
            centres,
            rear_contact,
            front_contact,
            pitch: pitch.clone(),
        })
    };

    // First with θ_B free, to read the front-contact condition.
    let free = build(&theta_b)?;
    build(&pitch_from_contact(series, &free.front_contact[2])?)
}

/// θ_B from the front contact's height with θ_B free: the height has no
/// term of degree 0 or 1, and its second-order part, linear in θ_B,
/// vanishes for the pitch of second order this returns.
fn pitch_from_contact(series: &Series, height: &Atom) -> Result<Atom, String> {
    let s = symbols();
    for order in [0, 1] {
        let part = series.part(height, order)?;
        if !part.is_zero() {
            return Err(format!(
                "the front contact height has a term of degree {order}: {part}"
            ));
        }
    }
    let second = series.part(height, 2)?;
    let pitch = solve_linear(&second, s.theta_b)?;
    if pitch.contains_symbol(s.theta_b) || !series.part(&pitch, 2)?.eq(&pitch) {
        return Err(format!("the pitch θ_B is not of second order: {pitch}"));
    }
    Ok(pitch)
}
