//! The full nonlinear Whipple bicycle: its state, the derived equations of
//! motion ([`whipple_generated::nonlinear`]), and simulation.
//!
//! The state is the paper's (spec §1): the rear contact point (x_P, y_P),
//! yaw ψ, lean φ, rear-frame pitch θ_B, steer δ, the wheel rotations θ_R,
//! θ_F relative to their frames, and the independent speeds φ̇, δ̇, θ̇_R.
//! The pitch is not free: the front wheel must touch the ground
//! ([`Bicycle::pitch`]); the other rates follow from the no-slip
//! constraints. Forward rolling has θ̇_R < 0, the forward speed is
//! v = −θ̇_R r_R.
//!
//! ```
//! use whipple::Bicycle;
//! use whipple::nonlinear::Options;
//! let bike = Bicycle::benchmark();
//! let mut start = bike.upright(4.6);
//! start.phi_dot = 0.5;
//! let run = bike.simulate(start, [0.0; 3], 5.0, &Options::default()).unwrap();
//! let last = run.samples.last().unwrap();
//! assert!(last.state.phi_dot.abs() < 0.1); // the weave has died out
//! ```

use ode_solvers::{Dop853, SVector, System};
use whipple_generated::Parameters;
use whipple_generated::nonlinear as eom;

use crate::{Bicycle, tolerances};

/// The state of the nonlinear bicycle; see the [module](self) for the
/// variables. Angles in radians, positions in metres, rates per second.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    pub x_p: f64,
    pub y_p: f64,
    pub psi: f64,
    pub phi: f64,
    pub theta_b: f64,
    pub delta: f64,
    pub theta_r: f64,
    pub theta_f: f64,
    pub phi_dot: f64,
    pub delta_dot: f64,
    pub theta_r_dot: f64,
}

/// The state's field names, in the order of [`State::to_array`].
pub const FIELDS: [&str; 11] = [
    "x_p",
    "y_p",
    "psi",
    "phi",
    "theta_b",
    "delta",
    "theta_r",
    "theta_f",
    "phi_dot",
    "delta_dot",
    "theta_r_dot",
];

impl State {
    /// The fields in the generated code's order (x_P, y_P, ψ, φ, θ_B, δ,
    /// θ_R, θ_F, φ̇, δ̇, θ̇_R).
    pub fn to_array(&self) -> [f64; 11] {
        [
            self.x_p,
            self.y_p,
            self.psi,
            self.phi,
            self.theta_b,
            self.delta,
            self.theta_r,
            self.theta_f,
            self.phi_dot,
            self.delta_dot,
            self.theta_r_dot,
        ]
    }

    /// The inverse of [`State::to_array`].
    pub fn from_array(a: [f64; 11]) -> State {
        let [
            x_p,
            y_p,
            psi,
            phi,
            theta_b,
            delta,
            theta_r,
            theta_f,
            phi_dot,
            delta_dot,
            theta_r_dot,
        ] = a;
        State {
            x_p,
            y_p,
            psi,
            phi,
            theta_b,
            delta,
            theta_r,
            theta_f,
            phi_dot,
            delta_dot,
            theta_r_dot,
        }
    }

    /// The first field that is NaN or infinite, if any.
    pub fn non_finite(&self) -> Option<&'static str> {
        FIELDS
            .iter()
            .zip(self.to_array())
            .find(|(_, x)| !x.is_finite())
            .map(|(name, _)| *name)
    }
}

/// How [`Bicycle::simulate`] integrates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The output step: a sample at every multiple of `step` seconds up to
    /// the duration.
    pub step: f64,
    /// The integrator's relative and absolute error tolerances per step
    /// (Dormand–Prince 8(5,3), the `ode_solvers` crate).
    pub relative_tolerance: f64,
    pub absolute_tolerance: f64,
    /// The largest front-contact residual |z_Q| (m) the trajectory may
    /// reach before it is refused: θ_B is integrated, not projected, so its
    /// drift is measured, not hidden.
    pub residual_limit: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            step: 0.01,
            relative_tolerance: 1e-12,
            absolute_tolerance: 1e-12,
            residual_limit: 1e-9,
        }
    }
}

/// One output sample of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub state: State,
    /// Forward speed v = −θ̇_R r_R.
    pub v: f64,
    pub energy: f64,
    /// The front contact point's height below the ground, z_Q (0 on the
    /// constraint).
    pub residual: f64,
}

/// How a simulation ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Ending {
    /// It ran for the whole duration.
    Completed,
    /// At `t` the lean, or the front wheel's tilt, reached π/2 − 0.05:
    /// the bicycle lies on the ground, where the model stops being a
    /// bicycle.
    Fell { t: f64 },
    /// At `t` the constraints came within [`SINGULAR`] of losing rank:
    /// the front wheel turned nearly across the line from the rear to the
    /// front contact (the no-slip constraints stop determining the yaw
    /// rate), or the front contact's height nearly stopped depending on
    /// the pitch (the holonomic constraint stops determining θ_B). The
    /// equations are singular there, the rates unbounded.
    Singular { t: f64 },
}

/// How near a singular configuration a simulation may come: the cosine
/// of the angle between the front wheel's heading and P→Q (about 87°),
/// and |∂z_Q/∂θ_B| in wheelbases (about w for an ordinary bicycle).
pub const SINGULAR: f64 = 0.05;

/// |x| ≤ limit, false for NaN.
fn within(x: f64, limit: f64) -> bool {
    x.abs() <= limit
}

/// Whether the constraints at `front` are within [`SINGULAR`] of losing
/// rank.
fn singular(p: &Parameters, front: &eom::FrontContact) -> bool {
    !(front.heading_cosine().abs() >= SINGULAR && front.slope[1].abs() >= SINGULAR * p.w)
}

/// A simulated trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub samples: Vec<Sample>,
    pub ending: Ending,
    /// The largest |z_Q| over the samples, m.
    pub max_residual: f64,
    /// The largest |E(t) − E(0)| / |E(0)| over the samples.
    pub energy_drift: f64,
    /// Right-hand-side evaluations and accepted steps.
    pub evaluations: u32,
    pub steps: u32,
}

/// Why a simulation could not start or finish.
#[derive(Debug, Clone, PartialEq)]
pub enum SimulationError {
    /// A field of the start, a torque, the duration or an option is NaN or
    /// infinite, or out of its range.
    Invalid(String),
    /// No rear-frame pitch puts the front wheel on the ground at this lean
    /// and steer.
    NoPitch { phi: f64, delta: f64 },
    /// The start's pitch leaves the front wheel off the ground (or in it)
    /// by `residual` metres.
    OffGround { residual: f64 },
    /// The integrator gave up (step size underflow, too many steps).
    Integration(String),
    /// θ_B drifted off the constraint by more than the options allow.
    Drift { t: f64, residual: f64 },
}

impl std::fmt::Display for SimulationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimulationError::Invalid(what) => write!(f, "{what}"),
            SimulationError::NoPitch { phi, delta } => write!(
                f,
                "no rear-frame pitch puts the front wheel on the ground at lean {phi} rad and steer {delta} rad: no bicycle can take this state"
            ),
            SimulationError::OffGround { residual } => write!(
                f,
                "the start leaves the front contact point {:.3e} m {} the ground (set theta_b to Bicycle::pitch(phi, delta))",
                residual.abs(),
                if *residual < 0.0 { "above" } else { "below" }
            ),
            SimulationError::Integration(e) => write!(f, "the integration failed: {e}"),
            SimulationError::Drift { t, residual } => write!(
                f,
                "the pitch drifted off the front-contact constraint by {residual:.3e} m at t = {t} s; tighten the tolerances"
            ),
        }
    }
}

impl std::error::Error for SimulationError {}

/// The right-hand side for the integrator.
struct Rhs<'a> {
    p: &'a Parameters,
    torques: [f64; 3],
    /// Why and when the integration stopped early.
    stopped: &'a std::cell::Cell<Option<Ending>>,
}

type Vector = SVector<f64, 11>;

/// The lean at which a simulation stops: the bicycle lies on the ground.
const FALLEN: f64 = std::f64::consts::FRAC_PI_2 - 0.05;

impl System<f64, Vector> for Rhs<'_> {
    /// The state rate; where the state evaluated lies down or is nearly
    /// singular the step it belongs to is the last ([`Rhs::solout`]).
    fn system(&self, t: f64, y: &Vector, dy: &mut Vector) {
        let s: [f64; 11] = (*y).into();
        let d = eom::dynamics(self.p, &s, &self.torques);
        dy.copy_from_slice(&eom::rate_of(&s, &d));
        if self.stopped.get().is_none() {
            if s[3].abs() >= FALLEN || d.front.upright <= FALLEN.cos() {
                self.stopped.set(Some(Ending::Fell { t }));
            } else if singular(self.p, &d.front) {
                self.stopped.set(Some(Ending::Singular { t }));
            }
        }
    }

    fn solout(&mut self, _t: f64, _y: &Vector, _dy: &Vector) -> bool {
        self.stopped.get().is_some()
    }
}

impl Bicycle {
    /// The rear-frame pitch θ_B that puts the front wheel on the ground at
    /// lean `phi` and steer `delta`, the solution nearest 0: Newton's
    /// method from 0, and where it stepped past a nearer root (a sign
    /// change of z_Q between 0 and its answer, looked for on
    /// [`tolerances::PITCH_SCAN_STEPS`] points), that one. `None` where
    /// there is none, or the lean lays the rear wheel down (|φ| ≥ π/2).
    pub fn pitch(&self, phi: f64, delta: f64) -> Option<f64> {
        if !(phi.abs() < std::f64::consts::FRAC_PI_2 && delta.is_finite()) {
            return None;
        }
        let p = &self.parameters;
        let theta = eom::pitch(p, phi, delta, 0.0)?;
        // Newton from 0 can step past a root nearer 0: the first sign change
        // of z_Q on the way from 0 to θ brackets the nearest.
        let z = |t: f64| eom::front_contact(p, phi, t, delta).height;
        let steps = tolerances::PITCH_SCAN_STEPS;
        let (mut a, mut za) = (0.0, z(0.0));
        for k in 1..=steps {
            let b = theta * k as f64 / steps as f64;
            let zb = if k == steps { 0.0 } else { z(b) };
            if za == 0.0 {
                return Some(a);
            }
            if za.signum() != zb.signum() {
                if k == steps {
                    return Some(theta);
                }
                // Bisect the bracket, then polish by Newton inside it.
                let (mut lo, mut hi, mut zlo) = (a, b, za);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    let zm = z(mid);
                    if zm.signum() == zlo.signum() {
                        (lo, zlo) = (mid, zm);
                    } else {
                        hi = mid;
                    }
                }
                return eom::pitch(p, phi, delta, 0.5 * (lo + hi))
                    .filter(|t| (t - 0.5 * (lo + hi)).abs() <= (hi - lo).abs() + 1e-15)
                    .or(Some(0.5 * (lo + hi)));
            }
            (a, za) = (b, zb);
        }
        Some(theta)
    }

    /// The time derivative of every field of `s` (`rate.phi` = φ̇, …,
    /// `rate.phi_dot` = φ̈) under the torques (T_φ, T_δ, T_θR). `s.theta_b`
    /// must satisfy the front-contact constraint.
    pub fn state_rate(&self, s: &State, torques: [f64; 3]) -> State {
        State::from_array(eom::state_rate(&self.parameters, &s.to_array(), &torques))
    }

    /// Kinetic plus gravitational potential energy, heights measured from
    /// the ground.
    pub fn energy(&self, s: &State) -> f64 {
        eom::energy(&self.parameters, &s.to_array())
    }

    /// Upright straight running at forward speed `v`: everything zero but
    /// θ̇_R = −v / r_R (infinite for a bicycle without a rear wheel,
    /// r_R = 0, which [`Bicycle::simulate`] refuses).
    pub fn upright(&self, v: f64) -> State {
        State {
            theta_r_dot: -v / self.parameters.r_r,
            ..State::default()
        }
    }

    /// The front contact point's height below the ground at `s`, z_Q.
    pub fn front_contact_residual(&self, s: &State) -> f64 {
        eom::front_contact(&self.parameters, s.phi, s.theta_b, s.delta).height
    }

    /// Integrates the nonlinear equations from `start` for `duration`
    /// seconds under constant torques, with output every `options.step`.
    /// The start's pitch must put the front wheel on the ground (to
    /// 1e-9 m); a start with a non-finite field is refused.
    pub fn simulate(
        &self,
        start: State,
        torques: [f64; 3],
        duration: f64,
        options: &Options,
    ) -> Result<Trajectory, SimulationError> {
        let p = &self.parameters;
        if !(p.r_r > 0.0 && p.r_f > 0.0) {
            return Err(SimulationError::Invalid(format!(
                "the nonlinear equations need wheels: r_R = {} m and r_F = {} m must be positive (the forward speed is −θ̇_R r_R)",
                p.r_r, p.r_f
            )));
        }
        if let Some(field) = start.non_finite() {
            return Err(SimulationError::Invalid(format!(
                "the start's {field} is not a finite number"
            )));
        }
        if let Some(i) = torques.iter().position(|t| !t.is_finite()) {
            let name = ["T_phi", "T_delta", "T_thetaR"][i];
            return Err(SimulationError::Invalid(format!(
                "the torque {name} is not a finite number"
            )));
        }
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(SimulationError::Invalid(format!(
                "the duration must be a finite number of seconds, at least 0 (got {duration})"
            )));
        }
        if !(options.step.is_finite() && options.step > 0.0) {
            return Err(SimulationError::Invalid(format!(
                "the output step must be a positive number of seconds (got {})",
                options.step
            )));
        }
        if start.phi.abs() >= FALLEN {
            return Err(SimulationError::Invalid(format!(
                "the start's lean {} rad lays the bicycle on the ground",
                start.phi
            )));
        }
        let contact = eom::front_contact(&self.parameters, start.phi, start.theta_b, start.delta);
        if !within(contact.height, 1e-9) {
            return Err(SimulationError::OffGround {
                residual: contact.height,
            });
        }
        if singular(p, &contact) {
            return Err(SimulationError::Invalid(format!(
                "the start (lean {} rad, steer {} rad) is where the constraints are singular: the front wheel turned across the line of the contacts, or the pitch not fixing the front contact's height",
                start.phi, start.delta
            )));
        }
        let stopped = std::cell::Cell::new(None);
        let rhs = Rhs {
            p: &self.parameters,
            torques,
            stopped: &stopped,
        };
        // Integrated one output step beyond the end: ode_solvers 0.6
        // interpolates its final point from stale coefficients (4e-7 off
        // on y'' = −2500 y over 3 s, where the grid points before it are
        // within 4e-12), so the samples kept are grid points from the
        // interpolation inside a step only.
        let last = (duration / options.step + 1e-9).floor();
        let mut solver = Dop853::new(
            rhs,
            0.0,
            (last + 1.0) * options.step,
            options.step,
            Vector::from(start.to_array()),
            options.relative_tolerance,
            options.absolute_tolerance,
        );
        let stats = solver
            .integrate()
            .map_err(|e| SimulationError::Integration(e.to_string()))?;
        let e0 = self.energy(&start);
        let mut samples = Vec::with_capacity(solver.x_out().len());
        let (mut max_residual, mut energy_drift) = (0.0f64, 0.0f64);
        for (k, y) in solver.y_out().iter().enumerate().take(last as usize + 1) {
            let t = k as f64 * options.step;
            let state = State::from_array((*y).into());
            let residual = self.front_contact_residual(&state);
            let energy = self.energy(&state);
            if !within(residual, options.residual_limit) {
                return Err(SimulationError::Drift { t, residual });
            }
            max_residual = max_residual.max(residual.abs());
            energy_drift = energy_drift.max(((energy - e0) / e0).abs());
            samples.push(Sample {
                t,
                v: -state.theta_r_dot * self.parameters.r_r,
                state,
                energy,
                residual,
            });
        }
        let ending = stopped.get().unwrap_or(Ending::Completed);
        Ok(Trajectory {
            samples,
            ending,
            max_residual,
            energy_drift,
            evaluations: stats.num_eval,
            steps: stats.accepted_steps,
        })
    }
}
