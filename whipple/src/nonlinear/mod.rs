//! The full nonlinear Whipple bicycle: its state, the derived equations of
//! motion ([`whipple_generated::nonlinear`]), and simulation.
//!
//! The state, in the paper's variables: the rear contact point (x_P, y_P),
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

use serde::Serialize;
use whipple_generated::nonlinear as eom;

use crate::{Bicycle, tolerances};

#[cfg(feature = "simulate")]
mod simulate;
#[cfg(feature = "simulate")]
pub use simulate::simulate_rider_lean;

/// The leaning rider's nonlinear state (generated with its equations):
/// the Whipple bicycle's configuration, the rider's lean φ_r, then φ̇, δ̇,
/// θ̇_R, φ̇_r.
pub use whipple_generated::RiderLeanState;

/// The state of the nonlinear bicycle (generated in its one order with
/// the equations): see the [module](self) for the variables.
pub use whipple_generated::nonlinear::State;

/// The state's field names, in the order of [`State::to_array`].
pub const FIELDS: [&str; 11] = State::FIELDS;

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
    /// The longest internal step, s (infinite: as long as the error
    /// tolerances allow). An explicit integrator on a smooth solution
    /// lengthens its steps until a fast decaying mode (the benchmark's
    /// castering mode, −14 s⁻¹) meets its stability limit, where the
    /// solution jitters at about the tolerance over the step: a run that
    /// must hold an equilibrium (a steady turn) to 1e-8 caps the step.
    pub max_step: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            step: 0.01,
            relative_tolerance: 1e-12,
            absolute_tolerance: 1e-12,
            residual_limit: 1e-9,
            max_step: f64::INFINITY,
        }
    }
}

/// One output sample of a simulation. In JSON the state's fields stand
/// beside `t`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sample {
    pub t: f64,
    #[serde(flatten, with = "crate::json::state")]
    pub state: State,
    /// Forward speed v = −θ̇_R r_R.
    pub speed: f64,
    pub energy: f64,
    /// The front contact point's height below the ground, z_Q (0 on the
    /// constraint).
    pub residual: f64,
}

/// One output sample of a leaning rider's simulation
/// ([`simulate_rider_lean`]). In JSON the state's fields stand beside `t`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RiderSample {
    pub t: f64,
    #[serde(flatten, with = "crate::json::rider_state")]
    pub state: RiderLeanState,
    /// Forward speed v = −θ̇_R r_R.
    pub speed: f64,
    /// Kinetic, gravitational and the joint spring's energy.
    pub energy: f64,
    /// The front contact point's height below the ground, z_Q.
    pub residual: f64,
}

/// A leaning rider's simulated trajectory, as [`Trajectory`].
#[derive(Debug, Clone, PartialEq)]
pub struct RiderTrajectory {
    pub samples: Vec<RiderSample>,
    pub ending: Ending,
    pub max_residual: f64,
    /// The largest |E(t) − E(0)| / |E(0)|: 0 only without the joint's
    /// damper and the torques' work.
    pub energy_drift: f64,
    pub evaluations: u32,
    pub steps: u32,
}

/// How a simulation ended.
/// In JSON: `"completed"`, `{"fell": {"t": …, "lean": …}}` or
/// `{"singular": {"t": …}}`.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Ending {
    /// It ran for the whole duration.
    Completed,
    /// It fell over and stopped at `t` with lean `lean`: either the lean,
    /// or the front wheel's tilt, reached π/2 − 0.05 (the bicycle lies on
    /// the ground, where the model stops being a bicycle), or the
    /// equations became singular (see [`Ending::Singular`]) while the
    /// bicycle leaned beyond [`FALLING`] (30°) and further still.
    Fell { t: f64, lean: f64 },
    /// At `t` the constraints came within [`SINGULAR`] of losing rank
    /// while the bicycle was not falling: the front wheel turned nearly
    /// across the line from the rear to the front contact (the no-slip
    /// constraints stop determining the yaw rate), or the front contact's
    /// height nearly stopped depending on the pitch (the holonomic
    /// constraint stops determining θ_B). The equations are singular
    /// there, the rates unbounded.
    Singular { t: f64 },
}

/// The lean (rad) beyond which a run that a singularity stops, with the
/// lean still growing, has fallen: the singularity is the front wheel
/// turned across the bicycle's path (or the pitch no longer fixing the
/// front's height), and a bicycle leaning past 30° and further with its
/// front wheel across its path does not recover.
pub const FALLING: f64 = std::f64::consts::FRAC_PI_6;

/// How near a singular configuration a simulation may come: the cosine
/// of the angle between the front wheel's heading and P→Q (about 87°),
/// and |∂z_Q/∂θ_B| in wheelbases (about w for an ordinary bicycle).
pub const SINGULAR: f64 = 0.05;

/// No rear-frame pitch puts the front wheel on the ground at this lean and
/// steer (or the lean lays the bicycle down): no bicycle can take the
/// state.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoPitch {
    pub phi: f64,
    pub delta: f64,
}

impl std::fmt::Display for NoPitch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "no rear-frame pitch puts the front wheel on the ground at lean {} rad and steer {} rad: no bicycle can take this state",
            self.phi, self.delta
        )
    }
}

impl std::error::Error for NoPitch {}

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
#[non_exhaustive]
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

impl Bicycle {
    /// The rear-frame pitch θ_B that puts the front wheel on the ground at
    /// lean `phi` and steer `delta`, the solution nearest 0: Newton's
    /// method from 0, and where it stepped past a nearer root (a sign
    /// change of z_Q between 0 and its answer, looked for on
    /// ⌈|θ_B| / [`tolerances::PITCH_SCAN_SPACING`]⌉ points, at most
    /// [`tolerances::PITCH_SCAN_STEPS`]), that one. There is none
    /// where the lean lays the rear wheel down (|φ| ≥ π/2) or no pitch
    /// reaches the ground.
    pub fn pitch(&self, phi: f64, delta: f64) -> Result<f64, NoPitch> {
        self.nearest_pitch(phi, delta).ok_or(NoPitch { phi, delta })
    }

    /// [`Bicycle::pitch`], `None` where there is none.
    fn nearest_pitch(&self, phi: f64, delta: f64) -> Option<f64> {
        if !(phi.abs() < std::f64::consts::FRAC_PI_2 && delta.is_finite()) {
            return None;
        }
        let p = &self.parameters;
        let theta = eom::pitch(p, phi, delta, 0.0)?;
        // Newton from 0 can step past a root nearer 0: the first sign change
        // of z_Q on the way from 0 to θ brackets the nearest.
        let z = |t: f64| eom::front_contact(p, phi, t, delta).height;
        let steps = ((theta.abs() / tolerances::PITCH_SCAN_SPACING).ceil() as usize)
            .clamp(1, tolerances::PITCH_SCAN_STEPS);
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
}
