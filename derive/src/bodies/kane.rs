//! Kane's method on the four bodies, linearized: velocities from the
//! configuration, the no-slip constraints of the knife-edge wheels solved
//! for the dependent speeds, partial velocities, and the generalized
//! active and inertia forces, F_r + F_r* = 0.
//!
//! The contact forces act at the wheels' material contact points. Where a
//! no-slip constraint holds, that point's partial velocities vanish and the
//! force drops out of the equations by itself; the derivation keeps the
//! forces as symbols to show it.

use symbolica::atom::{Atom, AtomCore, Symbol};
use symbolica::id::Replacement;

use super::geometry::{Bicycle, Configuration, heading};
use super::series::Series;
use super::symbols;
use crate::tools::algebra::chain_rule;
use crate::tools::vector::{self as vec, Matrix, Vector};

/// Which no-slip constraints hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum System {
    /// All four: independent speeds φ̇, δ̇, θ̇_R; ẋ_P, ẏ_P, ψ̇, θ̇_F follow.
    Constrained,
    /// Appendix B's system: the wheels may slip sideways, the lateral
    /// contact forces are unknowns. Independent speeds φ̇, δ̇, ψ̇, ẏ_P, θ̇_R;
    /// only ẋ_P and θ̇_F follow (no longitudinal slip).
    Relaxed,
}

/// The generalized speeds of a system: each independent speed with its
/// rate, and the dependent speeds.
struct Speeds {
    independent: Vec<(Symbol, Symbol)>,
    dependent: Vec<Symbol>,
}

impl System {
    fn speeds(self) -> Speeds {
        let m = crate::model::symbols::symbols();
        let s = symbols();
        match self {
            System::Constrained => Speeds {
                independent: vec![
                    (m.phi[1], m.phi[2]),
                    (m.delta[1], m.delta[2]),
                    (m.theta_r[0], m.theta_r[1]),
                ],
                dependent: vec![s.x_p_d, m.y_p[1], m.psi[1], s.theta_f_d],
            },
            System::Relaxed => Speeds {
                independent: vec![
                    (m.phi[1], m.phi[2]),
                    (m.delta[1], m.delta[2]),
                    (m.psi[1], m.psi[2]),
                    (m.y_p[1], m.y_p[2]),
                    (m.theta_r[0], m.theta_r[1]),
                ],
                dependent: vec![s.x_p_d, s.theta_f_d],
            },
        }
    }

    /// The applied lean and steer torques: T_φ, T_δ on the constrained
    /// system; the paper's T_Bφ, T_Hδ on the relaxed one.
    fn torques(self) -> (Symbol, Symbol) {
        let m = crate::model::symbols::symbols();
        match self {
            System::Constrained => (m.t_phi, m.t_delta),
            System::Relaxed => (m.t_bphi, m.t_hdelta),
        }
    }
}

/// A body on a revolute joint of the rear frame B or the front frame H (a
/// rider's upper body): its mass and inertia (in its own axes), its
/// orientation and mass centre in the configuration, to second order, the
/// joint's axis (fixed in the parent, in inertial axes), its coordinate
/// with rate and acceleration, and the torque the parent applies to it
/// about the axis (its reaction acts on the parent).
#[derive(Debug, Clone)]
pub struct Jointed {
    pub mass: Atom,
    pub inertia: vec::Matrix,
    pub frame: vec::Matrix,
    pub centre: Vector,
    pub axis: Vector,
    /// (q, q̇, q̈).
    pub coordinate: [Symbol; 3],
    pub torque: Atom,
    /// The parent's index in R, B, H, F: 1 or 2.
    pub parent: usize,
}

/// What Kane's method gives for one system.
#[derive(Debug, Clone)]
pub struct Kane {
    /// The dependent speeds solved from the constraints, to second order.
    pub dependent: Vec<(Symbol, Atom)>,
    /// F_r + F_r* to first order, one per independent speed, in the order
    /// of [`System`]'s speeds.
    pub equations: Vec<Atom>,
    /// The velocities of the wheels' material contact points (rear, front)
    /// once the constraints hold, to second order.
    pub contact_velocities: [Vector; 2],
}

/// A body's angular momentum about its centre, in inertial axes, to first
/// order: R I Rᵀ ω, its inertia `inertia` given in the frame `frame` (R).
/// Degrees add in a product and are never negative (and the reduction of
/// cos² λ touches no small quantity), so a factor's terms above first
/// order only make terms above it: the factors are cut to first order
/// before they are multiplied out, which is the same result, for far
/// fewer terms.
fn angular_momentum(
    series: &Series,
    frame: &Matrix,
    inertia: &Matrix,
    angular: &Vector,
) -> Result<Vector, String> {
    let r = series.matrix(frame, 1)?;
    let inertia = series.matrix(&vec::mul(&vec::mul(&r, inertia), &vec::transpose(&r)), 1)?;
    series.vector(&vec::apply(&inertia, &series.vector(angular, 1)?), 1)
}

fn d_dt_vector(a: &Vector, rates: &[(Symbol, Atom)]) -> Vector {
    [
        chain_rule(&a[0], rates),
        chain_rule(&a[1], rates),
        chain_rule(&a[2], rates),
    ]
}

/// Solves the equations `eqs = 0`, linear in `unknowns`, as power series to
/// degree `order`: with A₀ the degree-0 part of the coefficient matrix,
/// x ← A₀⁻¹ (−b − (A − A₀) x) until x stops changing.
fn solve_series(
    series: &Series,
    eqs: &[Atom],
    unknowns: &[Symbol],
    order: u32,
) -> Result<Vec<Atom>, String> {
    let n = unknowns.len();
    let zero: Vec<Replacement> = unknowns
        .iter()
        .map(|&x| Replacement::new(Atom::var(x).to_pattern(), Atom::num(0).to_pattern()))
        .collect();
    let mut a0 = Vec::with_capacity(n);
    let mut a_rest = Vec::with_capacity(n);
    let mut b = Vec::with_capacity(n);
    for e in eqs {
        let mut row0 = Vec::with_capacity(n);
        let mut row = Vec::with_capacity(n);
        for &x in unknowns {
            let a = series.trunc(&e.derivative(x), order)?;
            let a00 = series.part(&a, 0)?;
            row.push((&a - &a00).expand());
            row0.push(a00);
        }
        a0.push(row0);
        a_rest.push(row);
        b.push(e.replace_multiple(&zero));
    }
    let inverse = invert(&a0)?;
    let mut x = vec![Atom::num(0); n];
    for _ in 0..=order + 1 {
        let rhs: Vec<Atom> = (0..n)
            .map(|i| {
                let mut r = -&b[i];
                for j in 0..n {
                    r -= &a_rest[i][j] * &x[j];
                }
                r
            })
            .collect();
        let mut next = Vec::with_capacity(n);
        for row in &inverse {
            let mut xi = Atom::num(0);
            for (k, r) in row.iter().zip(&rhs) {
                xi += k * r;
            }
            next.push(series.trunc(&xi, order)?);
        }
        if next == x {
            return Ok(x);
        }
        x = next;
    }
    Err(format!(
        "the constraints for {} did not converge as a series",
        unknowns
            .iter()
            .map(|x| x.get_stripped_name())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

/// The inverse of a square matrix of constants (in the small quantities),
/// by Gauss–Jordan elimination.
fn invert(a: &[Vec<Atom>]) -> Result<Vec<Vec<Atom>>, String> {
    let n = a.len();
    let mut m: Vec<Vec<Atom>> = a
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let mut r = row.clone();
            r.extend((0..n).map(|j| Atom::num(i64::from(i == j))));
            r
        })
        .collect();
    for col in 0..n {
        let pivot = (col..n)
            .find(|&r| !m[r][col].together().is_zero())
            .ok_or_else(|| "the constraints do not determine the dependent speeds".to_string())?;
        m.swap(col, pivot);
        let p = m[col][col].clone();
        let pivot_row: Vec<Atom> = m[col].iter().map(|e| (e / &p).together()).collect();
        for (r, row) in m.iter_mut().enumerate() {
            if r != col && !row[col].is_zero() {
                let f = row[col].clone();
                for (e, q) in row.iter_mut().zip(&pivot_row) {
                    *e = (&*e - &f * q).together();
                }
            }
        }
        m[col] = pivot_row;
    }
    Ok(m.into_iter()
        .map(|row| row[n..].iter().map(|e| e.expand()).collect())
        .collect())
}

/// Velocities of the four bodies and of the wheels' material contact
/// points, in the order R, B, H, F.
struct Motion {
    /// Of the centres of mass.
    centres: [Vector; 4],
    angular: [Vector; 4],
    /// Of the material points of the rear and front wheel at P and Q.
    contacts: [Vector; 2],
}

impl Motion {
    /// Applies `f` to every component.
    fn map(&self, f: impl Fn(&Atom) -> Result<Atom, String>) -> Result<Motion, String> {
        Ok(Motion {
            centres: map_each(&self.centres, &f)?,
            angular: map_each(&self.angular, &f)?,
            contacts: map_each(&self.contacts, &f)?,
        })
    }
}

fn map_each<const N: usize>(
    vs: &[Vector; N],
    f: &impl Fn(&Atom) -> Result<Atom, String>,
) -> Result<[Vector; N], String> {
    let mut out: [Vector; N] = std::array::from_fn(|_| vec::zero());
    for (o, v) in out.iter_mut().zip(vs) {
        *o = vec::map(v, f)?;
    }
    Ok(out)
}

/// The velocities to second order, with the dependent speeds ẋ_P, ẏ_P,
/// ψ̇, θ̇_F still unknown symbols.
fn velocities(config: &Configuration, series: &Series) -> Result<Motion, String> {
    let m = crate::model::symbols::symbols();
    let s = symbols();
    let var = Atom::var;
    let position_rates = [
        (m.phi[0], var(m.phi[1])),
        (m.delta[0], var(m.delta[1])),
        (m.psi[0], var(m.psi[1])),
    ];
    let v_p: Vector = [var(s.x_p_d), var(m.y_p[1]), Atom::num(0)];
    let moving: [Vector; 4] =
        std::array::from_fn(|i| vec::add(&v_p, &d_dt_vector(&config.centres[i], &position_rates)));
    let centres = map_each(&moving, &|x| series.trunc(x, 2))?;
    // R_B = R_z(ψ) R_x(φ) R_y(θ_B): ω_B = ψ̇ ẑ + φ̇ R_z x̂ + θ̇_B R_L ŷ, then
    // the steer and the spins about their axes.
    let pitch_rate = chain_rule(&config.pitch, &position_rates);
    let (lean_axis, rear_axle, front_axle) =
        (config.lean_axis(), config.rear_axle(), config.front_axle());
    let omega_b = vec::add(
        &vec::add(
            &vec::scale(&var(m.psi[1]), &vec::unit(2)),
            &vec::scale(&var(m.phi[1]), &lean_axis),
        ),
        &vec::scale(&pitch_rate, &rear_axle),
    );
    let omega_h = vec::add(&omega_b, &vec::scale(&var(m.delta[1]), &config.steer_axis));
    let omega_r = vec::add(&omega_b, &vec::scale(&var(m.theta_r[0]), &rear_axle));
    let omega_f = vec::add(&omega_h, &vec::scale(&var(s.theta_f_d), &front_axle));
    let angular = map_each(&[omega_r, omega_b, omega_h, omega_f], &|x| {
        series.trunc(x, 2)
    })?;
    let material = |wheel: usize, contact: &Vector| -> Result<Vector, String> {
        let lever = vec::sub(contact, &config.centres[wheel]);
        let v = vec::add(&centres[wheel], &vec::cross(&angular[wheel], &lever));
        series.vector(&v, 2)
    };
    let contacts = [
        material(0, &config.rear_contact)?,
        material(3, &config.front_contact)?,
    ];
    Ok(Motion {
        centres,
        angular,
        contacts,
    })
}

/// No slip: the material contact points do not move along the wheel's
/// heading (both systems) nor sideways (constrained system only). Solved
/// for the dependent speeds, to second order.
fn no_slip(
    config: &Configuration,
    series: &Series,
    motion: &Motion,
    system: System,
) -> Result<Vec<(Symbol, Atom)>, String> {
    let rear = heading(series, &config.rear_axle())?;
    let front = heading(series, &config.front_axle())?;
    let sideways = |h: &Vector| vec::cross(&vec::unit(2), h);
    let [at_p, at_q] = &motion.contacts;
    let mut constraints = vec![vec::dot(&rear, at_p), vec::dot(&front, at_q)];
    if system == System::Constrained {
        constraints.push(vec::dot(&sideways(&rear), at_p));
        constraints.push(vec::dot(&sideways(&front), at_q));
    }
    let dependent = system.speeds().dependent;
    let solution = solve_series(series, &constraints, &dependent, 2)?;
    Ok(dependent.into_iter().zip(solution).collect())
}

/// The applied moments on R, B, H, F: the lean torque on B about the lean
/// axis; the steer torque between B and H; the hub torque between B and R.
fn moments(config: &Configuration, system: System) -> [Vector; 4] {
    let (lean, steer) = system.torques();
    let hub = symbols().t_theta_r;
    let steer = vec::scale(&Atom::var(steer), &config.steer_axis);
    let hub = vec::scale(&Atom::var(hub), &config.rear_axle());
    let lean = vec::scale(&Atom::var(lean), &config.lean_axis());
    [
        hub.clone(),
        vec::sub(&vec::sub(&lean, &steer), &hub),
        steer,
        vec::zero(),
    ]
}

/// Kane's equations for `system`, to first order.
pub fn equations(
    bicycle: &Bicycle,
    config: &Configuration,
    series: &Series,
    system: System,
) -> Result<Kane, String> {
    equations_with(bicycle, config, series, system, &[])
}

/// [`equations`] with more bodies on joints of the rear or front frame:
/// each joint's rate is one more independent speed, after the system's own,
/// and their equations come last, in order.
pub fn equations_with(
    bicycle: &Bicycle,
    config: &Configuration,
    series: &Series,
    system: System,
    jointed: &[Jointed],
) -> Result<Kane, String> {
    let m = crate::model::symbols::symbols();
    let s = symbols();
    let mut speeds = system.speeds();
    for j in jointed {
        speeds.independent.push((j.coordinate[1], j.coordinate[2]));
    }
    let var = Atom::var;

    let free = velocities(config, series)?;
    let dependent = no_slip(config, series, &free, system)?;
    let substitution: Vec<Replacement> = dependent
        .iter()
        .map(|(x, e)| Replacement::new(var(*x).to_pattern(), e.to_pattern()))
        .collect();
    let motion = free.map(|e| series.trunc(&e.replace_multiple(&substitution), 2))?;

    // Accelerations and rates of angular momentum (about the centres of
    // mass, in inertial axes), to first order.
    let mut rates: Vec<(Symbol, Atom)> =
        vec![(m.phi[0], var(m.phi[1])), (m.delta[0], var(m.delta[1]))];
    match dependent.iter().find(|(x, _)| *x == m.psi[1]) {
        Some((_, yaw_rate)) => rates.push((m.psi[0], yaw_rate.clone())),
        None => rates.push((m.psi[0], var(m.psi[1]))),
    }
    for j in jointed {
        rates.push((j.coordinate[0], var(j.coordinate[1])));
    }
    rates.extend(speeds.independent.iter().map(|&(u, u_d)| (u, var(u_d))));
    // The wheels' inertia is taken in their carrier frame: it does not
    // depend on the spin angle (checked by `spin_invariant`).
    let frames = [
        &config.rear_frame,
        &config.rear_frame,
        &config.front_frame,
        &config.front_frame,
    ];
    let mut accelerations = Vec::with_capacity(4);
    let mut momentum_rates = Vec::with_capacity(4);
    for (i, body) in bicycle.bodies().into_iter().enumerate() {
        let a = d_dt_vector(&motion.centres[i], &rates);
        accelerations.push(series.vector(&a, 1)?);
        let momentum = angular_momentum(series, frames[i], &body.inertia, &motion.angular[i])?;
        momentum_rates.push(series.vector(&d_dt_vector(&momentum, &rates), 1)?);
    }

    // The jointed bodies: each one's velocity from its centre (the
    // dependent speeds substituted as for the others), ω = ω_parent + q̇
    // axis; its acceleration and rate of angular momentum; the joint torque
    // on it, the reaction on the parent.
    let mut position_rates = vec![
        (m.phi[0], var(m.phi[1])),
        (m.delta[0], var(m.delta[1])),
        (m.psi[0], var(m.psi[1])),
    ];
    position_rates.extend(
        jointed
            .iter()
            .map(|j| (j.coordinate[0], var(j.coordinate[1]))),
    );
    let jointed = jointed
        .iter()
        .map(|j| {
            let v_p: Vector = [var(s.x_p_d), var(m.y_p[1]), Atom::num(0)];
            let free = vec::add(&v_p, &d_dt_vector(&j.centre, &position_rates));
            let velocity = vec::map(&free, |e| {
                series.trunc(&e.replace_multiple(&substitution), 2)
            })?;
            let angular = vec::map(
                &vec::add(
                    &motion.angular[j.parent],
                    &vec::scale(&var(j.coordinate[1]), &j.axis),
                ),
                |e| series.trunc(e, 2),
            )?;
            let acceleration = series.vector(&d_dt_vector(&velocity, &rates), 1)?;
            let momentum = angular_momentum(series, &j.frame, &j.inertia, &angular)?;
            let momentum_rate = series.vector(&d_dt_vector(&momentum, &rates), 1)?;
            let moment = vec::scale(&j.torque, &j.axis);
            Ok((j, velocity, angular, acceleration, momentum_rate, moment))
        })
        .collect::<Result<Vec<_>, String>>()?;

    // F_r + F_r*: gravity at the centres of mass, the moments, the ground
    // forces at the contact points; minus m a · v_r and Ḣ · ω_r.
    let mut moments = moments(config, system);
    for (j, _, _, _, _, moment) in &jointed {
        moments[j.parent] = vec::sub(&moments[j.parent], moment);
    }
    let forces = [s.f_r.map(var), s.f_f.map(var)];
    let partial = |v: &Vector, u: Symbol| vec::map(v, |e| Ok(e.derivative(u)));
    let mut out = Vec::with_capacity(speeds.independent.len());
    for &(u, _) in &speeds.independent {
        let mut total = Atom::num(0);
        for (i, body) in bicycle.bodies().into_iter().enumerate() {
            let v_r = partial(&motion.centres[i], u)?;
            let w_r = partial(&motion.angular[i], u)?;
            total += &body.mass * &bicycle.g * &v_r[2] + vec::dot(&moments[i], &w_r);
            total -=
                &body.mass * vec::dot(&accelerations[i], &v_r) + vec::dot(&momentum_rates[i], &w_r);
        }
        for (force, contact) in forces.iter().zip(&motion.contacts) {
            total += vec::dot(force, &partial(contact, u)?);
        }
        for (j, velocity, angular, acceleration, momentum_rate, moment) in &jointed {
            let v_r = partial(velocity, u)?;
            let w_r = partial(angular, u)?;
            total += &j.mass * &bicycle.g * &v_r[2] + vec::dot(moment, &w_r);
            total -= &j.mass * vec::dot(acceleration, &v_r) + vec::dot(momentum_rate, &w_r);
        }
        out.push(series.trunc(&total, 1)?);
    }
    Ok(Kane {
        dependent,
        equations: out,
        contact_velocities: motion.contacts,
    })
}
