//! The second, independent derivation: from the four rigid bodies
//! themselves to M, C1, K0, K2, without Appendix B.
//!
//! [`geometry`] places the bodies R, B, H, F in 3-D (yaw ψ, lean φ, pitch
//! θ_B, steer δ about the tilted axis, wheel spin) and solves the
//! holonomic front-contact condition for θ_B; [`kane`] writes the
//! velocities, solves the four no-slip constraints of the knife-edge
//! wheels for the dependent speeds and forms Kane's equations with the
//! contact forces as applied forces. Everything is a power series in the
//! lateral motion ([`mod@series`]), truncated at first order in the equations
//! (second order in the configuration, where gravity needs it), with
//! θ̇_R = −v / r_R for upright straight running.
//!
//! Two systems come out: the constrained one gives the equations of motion
//! directly; the relaxed one, where the wheels may slip sideways, gives the
//! balances (B.1)–(B.3) with the lateral contact force F_Fy, as the paper
//! states them.

pub mod geometry;
pub mod kane;
pub mod linear;
pub mod series;

use symbolica::atom::{Atom, AtomCore, Symbol};
use symbolica::id::Replacement;

use crate::canonical::{Canonical, Equations, collect_entries};
use crate::model::symbols::{self, BodySymbols, expr};
use geometry::{Bicycle, Configuration};
use kane::System;
use series::Series;

/// This derivation's symbols, from the one symbol table.
pub(crate) fn symbols() -> &'static BodySymbols {
    &crate::model::symbols::symbols().bodies
}

/// The grading of [`mod@series`]: every small quantity with its degree.
pub fn series() -> Series {
    series_with(&[])
}

/// [`series()`] with more small quantities of degree 1 (a rider's lean, its
/// rates and torque).
pub fn series_with(extra: &[Symbol]) -> Series {
    let m = symbols::symbols();
    let s = symbols();
    let mut weights: Vec<(Symbol, u32)> = [m.phi, m.delta, m.psi]
        .into_iter()
        .flatten()
        .chain([m.y_p[1], m.y_p[2], m.theta_r[1]])
        .chain([s.f_r[0], s.f_r[1], s.f_f[0], s.f_f[1]])
        .chain([m.t_phi, m.t_delta, m.t_bphi, m.t_hdelta, s.t_theta_r])
        .map(|x| (x, 1))
        .collect();
    weights.extend(extra.iter().map(|&x| (x, 1)));
    weights.push((s.theta_b, 2));
    Series::new(weights, s.sin_lambda, s.cos_lambda)
}

/// What the first-principles derivation gives, in the parameters of
/// Table 1 (sin λ and cos λ as functions again, forward speed v).
#[derive(Debug, Clone)]
pub struct FirstPrinciples {
    /// θ_B from the front-contact condition, second order in φ and δ.
    pub pitch: Atom,
    /// Lateral position of Q relative to P, first order: (B.5)'s
    /// y_Q − y_P.
    pub front_contact_lateral: Atom,
    /// ẏ_P and ψ̇ from the four no-slip constraints, first order: (B.4)
    /// and (B.6).
    pub rear_lateral_speed: Atom,
    pub yaw_rate: Atom,
    /// The relaxed system's lean, yaw and steer equations as residuals
    /// `lhs − rhs` (the inertia side first), to compare with (B.1)–(B.3).
    pub balances: [Atom; 3],
    /// The constrained equations of motion, residuals in (5.3)'s form.
    pub equations: Equations,
    /// The contact-force symbols left in the constrained equations (none
    /// when the contact forces do no work, as they must not).
    pub working_contact_forces: Vec<String>,
    /// M, C1, K0, K2 and the forward-speed inertia (5.2), all from Kane's
    /// equations.
    pub canonical: Canonical,
}

/// Back to the paper's variables: θ̇_R = −v / r_R, sin λ and cos λ as
/// functions.
pub(crate) fn in_paper_terms(e: &Atom) -> Result<Atom, String> {
    let m = symbols::symbols();
    let s = symbols();
    let back = [
        (Atom::var(m.theta_r[0]), expr("-v/r_R")?),
        (Atom::var(s.sin_lambda), expr("sin(lambda)")?),
        (Atom::var(s.cos_lambda), expr("cos(lambda)")?),
    ];
    let replacements: Vec<Replacement> = back
        .iter()
        .map(|(from, to)| Replacement::new(from.to_pattern(), to.to_pattern()))
        .collect();
    Ok(e.replace_multiple(&replacements).expand())
}

/// Upright straight running solves the equations of `kane`, and neither
/// wheel's contact point moves vertically.
fn check_straight_running(name: &str, kane: &kane::Kane, series: &Series) -> Result<(), String> {
    for e in &kane.equations {
        let nominal = series.part(e, 0)?;
        if !nominal.is_zero() {
            return Err(format!(
                "upright straight running does not solve the {name} equations: {nominal}"
            ));
        }
    }
    for (wheel, v) in ["rear", "front"].iter().zip(&kane.contact_velocities) {
        if !v[2].is_zero() {
            return Err(format!(
                "the {wheel} wheel's contact point moves vertically ({name} system): {}",
                v[2]
            ));
        }
    }
    Ok(())
}

/// Runs the derivation for `bicycle`. Call on the symbolica worker.
pub fn derive_for(bicycle: &Bicycle) -> Result<FirstPrinciples, String> {
    let m = symbols::symbols();
    let s = symbols();
    let series = series();
    for wheel in [&bicycle.rear_wheel, &bicycle.front_wheel] {
        if !geometry::spin_invariant(wheel) {
            return Err(format!(
                "the {}'s inertia depends on its spin angle: it is not axisymmetric",
                wheel.name
            ));
        }
    }
    let config: Configuration = geometry::configuration(bicycle, &series)?;
    if !config.rear_contact.iter().all(|x| x.is_zero()) {
        return Err(format!(
            "the rear wheel's lowest point is not P: {:?}",
            config
                .rear_contact
                .iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
        ));
    }
    let constrained = kane::equations(bicycle, &config, &series, System::Constrained)?;
    let relaxed = kane::equations(bicycle, &config, &series, System::Relaxed)?;
    for (name, kane) in [("constrained", &constrained), ("relaxed", &relaxed)] {
        check_straight_running(name, kane, &series)?;
    }
    let dependent = |x: Symbol| -> Result<Atom, String> {
        let (_, e) = constrained
            .dependent
            .iter()
            .find(|(y, _)| *y == x)
            .ok_or_else(|| format!("`{}` is not a dependent speed", x.get_stripped_name()))?;
        in_paper_terms(&series.part(e, 1)?)
    };

    // Constrained: lean φ̇, steer δ̇, forward θ̇_R; (5.3) puts the inertia
    // side first, so the residual is −(F_r + F_r*).
    let [lean, steer, forward] = &constrained.equations[..] else {
        return Err("the constrained system has three generalized speeds".into());
    };
    let working_contact_forces = s
        .f_r
        .iter()
        .chain(&s.f_f)
        .filter(|&&f| constrained.equations.iter().any(|e| e.contains_symbol(f)))
        .map(|f| f.get_stripped_name().to_string())
        .collect();
    let equations = Equations {
        lean: in_paper_terms(&-lean)?,
        steer: in_paper_terms(&-steer)?,
    };
    let entries = collect_entries(&equations)?;
    let forward = in_paper_terms(&-forward)?;
    let accel = Atom::var(m.theta_r[1]);
    let forward_inertia = forward.coefficient(accel.as_view()).expand();
    let rest = (&forward - &forward_inertia * &accel + Atom::var(s.t_theta_r)).expand();
    if !rest.is_zero() {
        return Err(format!(
            "the forward equation is not m θ̈_R = T_θR to first order: rest {rest}"
        ));
    }

    // Relaxed: lean φ̇, steer δ̇, yaw ψ̇ (then ẏ_P and θ̇_R).
    let r = &relaxed.equations;
    let balances = [
        in_paper_terms(&-&r[0])?,
        in_paper_terms(&-&r[2])?,
        in_paper_terms(&-&r[1])?,
    ];

    Ok(FirstPrinciples {
        pitch: in_paper_terms(&config.pitch)?,
        front_contact_lateral: in_paper_terms(&series.part(&config.front_contact[1], 1)?)?,
        rear_lateral_speed: dependent(m.y_p[1])?,
        yaw_rate: dependent(m.psi[1])?,
        balances,
        equations,
        working_contact_forces,
        canonical: Canonical {
            entries,
            forward_inertia,
        },
    })
}

/// θ_B to second order from the front-contact condition alone (the
/// geometry, without Kane's equations), in the paper's terms.
pub fn pitch() -> Result<Atom, String> {
    let config = geometry::configuration(&Bicycle::from_parameters()?, &series())?;
    in_paper_terms(&config.pitch)
}

/// Runs the derivation for the bicycle of Table 1's symbols.
pub fn derive() -> Result<FirstPrinciples, String> {
    derive_for(&Bicycle::from_parameters()?)
}
