//! The Whipple bicycle with a leaning rider (Moore 2012, "Leaning rider
//! extension"), from first principles: a fifth rigid body G, the rider's
//! upper body, on a hinge fixed in the rear frame B that is horizontal in
//! the reference configuration (along B's x axis, through (x_J, 0, z_J)),
//! with a spring k_r and a damper c_r in the joint and the rider's lean
//! torque T_r. Kane's method on the five bodies ([`super::kane`]) gives the
//! linear equations in three coordinates q = (φ, δ, φ_r):
//!
//! M q̈ + (v C1 + C0) q̇ + (g K0 + v² K2 + Ks) q = (T_φ, T_δ, T_r),
//!
//! C0 and Ks holding the joint's damper and spring.
//!
//! The rider's symbols are created when this derivation first runs, after
//! every other one (the generated files do not depend on them).

use std::sync::OnceLock;

use symbolica::atom::{Atom, AtomCore, Symbol};
use symbolica::id::Replacement;

use super::geometry::{self, Bicycle, Body};
use super::kane::{self, Jointed, System};
use super::{in_paper_terms, series_with};
use crate::model::symbols::{self as table, named};
use crate::tools::vector::{self as vec, Matrix, Vector};

/// The rider's symbols.
#[derive(Debug)]
pub struct RiderSymbols {
    /// φ_r, φ̇_r, φ̈_r: the upper body's lean relative to B.
    pub lean: [Symbol; 3],
    /// T_r: the rider's lean torque, between B and G.
    pub torque: Symbol,
    pub mass: Symbol,
    /// G's mass centre (x_G, z_G) in the reference configuration.
    pub centre: [Symbol; 2],
    /// I_Gxx, I_Gyy, I_Gzz, I_Gxz about G's mass centre, in the reference
    /// axes.
    pub inertia: [Symbol; 4],
    /// The hinge's point (x_J, z_J) in the reference configuration.
    pub hinge: [Symbol; 2],
    /// The joint's spring and damper.
    pub stiffness: Symbol,
    pub damping: Symbol,
}

static SYMBOLS: OnceLock<RiderSymbols> = OnceLock::new();

/// The rider's symbols. Only call this on the symbolica worker.
pub fn rider_symbols() -> &'static RiderSymbols {
    SYMBOLS.get_or_init(|| RiderSymbols {
        lean: [named("phi_r"), named("phi_r_d"), named("phi_r_dd")],
        torque: named("T_r"),
        mass: named("m_G"),
        centre: [named("x_G"), named("z_G")],
        inertia: [
            named("I_Gxx"),
            named("I_Gyy"),
            named("I_Gzz"),
            named("I_Gxz"),
        ],
        hinge: [named("x_J"), named("z_J")],
        stiffness: named("k_r"),
        damping: named("c_r"),
    })
}

/// The leaning-rider model's linear equations.
#[derive(Debug, Clone)]
pub struct RiderModel {
    /// [M, C1, C0, K0, K2, Ks], each 3 × 3 row-major, rows the lean, steer
    /// and rider equations, columns (φ, δ, φ_r); in the parameters of
    /// Table 1 for R, B, H, F and the rider's symbols, sin λ and cos λ as
    /// functions.
    pub matrices: [[Atom; 9]; 6],
}

/// The names of [`RiderModel::matrices`], in order.
pub const MATRICES: [&str; 6] = ["M", "C1", "C0", "K0", "K2", "Ks"];

/// The rider's upper body as a body of the reference configuration.
fn upper_body() -> (Body, Vector) {
    let r = rider_symbols();
    let v = Atom::var;
    let [xx, yy, zz, xz] = r.inertia.map(v);
    let zero = || Atom::num(0);
    let body = Body {
        name: "rider's upper body G",
        mass: v(r.mass),
        centre: [v(r.centre[0]), zero(), v(r.centre[1])],
        inertia: [
            [xx, zero(), xz.clone()],
            [zero(), yy, zero()],
            [xz, zero(), zz],
        ],
    };
    (body, [v(r.hinge[0]), zero(), v(r.hinge[1])])
}

/// Derives the leaning-rider model for `bicycle` (its rear frame without
/// the upper body). Call on the symbolica worker.
pub fn derive_for(bicycle: &Bicycle) -> Result<RiderModel, String> {
    let m = table::symbols();
    let r = rider_symbols();
    let v = Atom::var;
    let series = series_with(&[r.lean[0], r.lean[1], r.lean[2], r.torque]);
    let config = geometry::configuration(bicycle, &series)?;
    let (upper, hinge_ref) = upper_body();
    // Points of B move with B: the hinge; G turns about B's x axis by φ_r.
    let rear_frame = &config.rear_frame;
    let in_rear_frame = |p: &Vector| -> Result<Vector, String> {
        series.vector(
            &vec::add(
                &config.centres[0],
                &vec::apply(rear_frame, &vec::sub(p, &bicycle.rear_wheel.centre)),
            ),
            2,
        )
    };
    let hinge = in_rear_frame(&hinge_ref)?;
    let axis = series.vector(&vec::column(rear_frame, 0), 2)?;
    let frame = series.matrix(
        &vec::mul(
            rear_frame,
            &geometry::rotation(&vec::unit(0), &v(r.lean[0])),
        ),
        2,
    )?;
    let centre = series.vector(
        &vec::add(
            &hinge,
            &vec::apply(&frame, &vec::sub(&upper.centre, &hinge_ref)),
        ),
        2,
    )?;
    let torque = v(r.torque) - v(r.stiffness) * v(r.lean[0]) - v(r.damping) * v(r.lean[1]);
    let jointed = Jointed {
        mass: upper.mass.clone(),
        inertia: upper.inertia.clone(),
        frame,
        centre,
        axis,
        coordinate: r.lean,
        torque,
    };
    let kane = kane::equations_with(
        bicycle,
        &config,
        &series,
        System::Constrained,
        Some(&jointed),
    )?;
    for e in &kane.equations {
        let nominal = series.part(e, 0)?;
        if !nominal.is_zero() {
            return Err(format!(
                "upright straight running does not solve the leaning rider's equations: {nominal}"
            ));
        }
    }
    // Lean φ̇, steer δ̇, forward θ̇_R, rider φ̇_r; the residuals −(F_r + F_r*).
    let [lean, steer, _forward, rider] = &kane.equations[..] else {
        return Err("the leaning rider has four generalized speeds".into());
    };
    let rows = [
        (in_paper_terms(&-lean)?, m.t_phi),
        (in_paper_terms(&-steer)?, m.t_delta),
        (in_paper_terms(&-rider)?, r.torque),
    ];
    collect(&rows)
}

/// The six matrices from the three equations `rows` (each with its
/// generalized force): q̈ gives M; q̇ gives v C1 + C0; q gives g K0 + v² K2
/// + Ks. Fails when anything is left over.
fn collect(rows: &[(Atom, Symbol); 3]) -> Result<RiderModel, String> {
    let m = table::symbols();
    let r = rider_symbols();
    let coordinates = [
        [m.phi[0], m.phi[1], m.phi[2]],
        [m.delta[0], m.delta[1], m.delta[2]],
        r.lean,
    ];
    let (v, g) = (Atom::var(m.v), Atom::var(m.g));
    let mut matrices: [[Atom; 9]; 6] = Default::default();
    for (i, (eq, force)) in rows.iter().enumerate() {
        let mut rebuilt = -Atom::var(*force);
        for (j, [q, q_d, q_dd]) in coordinates.iter().enumerate() {
            let k = 3 * i + j;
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
                        "{name}[{i}][{j}] depends on the speed or gravity: {x}"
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
                "the leaning rider's equation {i} has terms outside the canonical form: {rest}"
            ));
        }
    }
    Ok(RiderModel { matrices })
}

/// The bicycle with the upper body rigidly part of its rear frame: B and G
/// combined (their mass centre, and the parallel-axis theorem about it).
pub fn locked(bicycle: &Bicycle) -> Bicycle {
    let (upper, _) = upper_body();
    let b = &bicycle.rear_frame;
    let mass = &b.mass + &upper.mass;
    let centre = vec::scale(
        &mass.pow(Atom::num(-1)),
        &vec::add(
            &vec::scale(&b.mass, &b.centre),
            &vec::scale(&upper.mass, &upper.centre),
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
    let inertia = vec::mat_add(&moved(b), &moved(&upper));
    Bicycle {
        rear_frame: Body {
            name: "rear frame B with the rider's upper body G",
            mass,
            centre,
            inertia,
        },
        ..bicycle.clone()
    }
}

/// The rider's lean and its rates set to 0 in `e`.
pub fn without_rider_lean(e: &Atom) -> Atom {
    let r = rider_symbols();
    let zero: Vec<Replacement> = r
        .lean
        .iter()
        .map(|&x| Replacement::new(Atom::var(x).to_pattern(), Atom::num(0).to_pattern()))
        .collect();
    e.replace_multiple(&zero)
}

/// The rider's fields in the generated struct, in the order of
/// [`RiderSymbols`]' quantities: mass, centre, inertia, hinge, joint.
pub const FIELDS: [&str; 11] = [
    "m_g", "x_g", "z_g", "i_gxx", "i_gyy", "i_gzz", "i_gxz", "x_j", "z_j", "k_r", "c_r",
];

/// The rider's quantities' symbols, in the order of [`FIELDS`].
pub fn quantities() -> [Symbol; 11] {
    let r = rider_symbols();
    [
        r.mass,
        r.centre[0],
        r.centre[1],
        r.inertia[0],
        r.inertia[1],
        r.inertia[2],
        r.inertia[3],
        r.hinge[0],
        r.hinge[1],
        r.stiffness,
        r.damping,
    ]
}

/// The code's name of a parameter of the model: a field of Table 1's, or
/// the rider's.
pub fn field_name(s: Symbol) -> Option<String> {
    table::parameter_field(s).or_else(|| {
        quantities()
            .iter()
            .position(|&q| q == s)
            .map(|i| FIELDS[i].to_string())
    })
}

/// The 54 entries of [`RiderModel::matrices`] as one straight-line program.
pub fn program(model: &RiderModel) -> Result<crate::program::Program, String> {
    let outputs: Vec<Atom> = model.matrices.iter().flatten().cloned().collect();
    crate::program::Program::lower_in("rider", &[], &outputs, &field_name)
}
