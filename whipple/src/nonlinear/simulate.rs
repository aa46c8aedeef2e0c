//! Integration of the nonlinear equations (the `simulate` feature):
//! DOP853 from `ode_solvers`, stopped where the bicycle falls or the
//! equations turn singular.

use ode_solvers::{Dop853, SVector, System};
use whipple_generated::Parameters;
use whipple_generated::nonlinear as eom;

use super::{Ending, FALLING, Options, SINGULAR, Sample, SimulationError, State, Trajectory};
use crate::{Bicycle, Progress};

/// |x| ≤ limit, false for NaN.
fn within(x: f64, limit: f64) -> bool {
    x.abs() <= limit
}

/// Whether the constraints at `front` are within [`SINGULAR`] of losing
/// rank.
fn singular(p: &Parameters, front: &eom::FrontContact) -> bool {
    !(front.heading_cosine().abs() >= SINGULAR && front.slope[1].abs() >= SINGULAR * p.w)
}

/// The right-hand side for the integrator.
struct Rhs<'a> {
    p: &'a Parameters,
    torques: [f64; 3],
    /// Why and when the integration stopped early.
    stopped: &'a std::cell::Cell<Option<Ending>>,
    /// Told of the simulated time, in milliseconds.
    progress: &'a dyn Progress,
    /// The milliseconds told so far.
    told: u64,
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
            let (lean, lean_rate) = (s[3], s[8]);
            let falling = lean.abs() >= FALLING && lean * lean_rate > 0.0;
            if lean.abs() >= FALLEN || d.front.upright <= FALLEN.cos() {
                self.stopped.set(Some(Ending::Fell { t, lean }));
            } else if singular(self.p, &d.front) {
                self.stopped.set(Some(if falling {
                    Ending::Fell { t, lean }
                } else {
                    Ending::Singular { t }
                }));
            }
        }
    }

    fn solout(&mut self, t: f64, _y: &Vector, _dy: &Vector) -> bool {
        let ms = (t * 1e3).max(0.0) as u64;
        if ms > self.told {
            self.progress.advance(ms - self.told);
            self.told = ms;
        }
        self.stopped.get().is_some()
    }
}

impl Bicycle {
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
        self.simulate_with(start, torques, duration, options, &())
    }

    /// [`Bicycle::simulate`], telling `progress` of the simulated time in
    /// milliseconds.
    pub fn simulate_with(
        &self,
        start: State,
        torques: [f64; 3],
        duration: f64,
        options: &Options,
        progress: &dyn Progress,
    ) -> Result<Trajectory, SimulationError> {
        self.check_start(&start, &torques, duration, options)?;
        let stopped = std::cell::Cell::new(None);
        progress.start((duration * 1e3) as u64);
        let rhs = Rhs {
            p: &self.parameters,
            torques,
            stopped: &stopped,
            progress,
            told: 0,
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
        let samples = self.samples(solver.y_out(), last as usize + 1, options)?;
        let ending = stopped.get().unwrap_or(Ending::Completed);
        let max_residual = samples.iter().fold(0.0f64, |m, s| m.max(s.residual.abs()));
        let e0 = self.energy(&start);
        let energy_drift = samples
            .iter()
            .fold(0.0f64, |m, s| m.max(((s.energy - e0) / e0).abs()));
        Ok(Trajectory {
            samples,
            ending,
            max_residual,
            energy_drift,
            evaluations: stats.num_eval,
            steps: stats.accepted_steps,
        })
    }

    /// Refuses a simulation that cannot start: wheels without radius, a
    /// non-finite field, torque, duration or step, a lean that lays the
    /// bicycle down, a pitch off the ground, a start where the
    /// constraints are singular.
    fn check_start(
        &self,
        start: &State,
        torques: &[f64; 3],
        duration: f64,
        options: &Options,
    ) -> Result<(), SimulationError> {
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
        Ok(())
    }

    /// The first `n` output points `ys` of the integration as samples,
    /// each checked against the pitch constraint.
    fn samples(
        &self,
        ys: &[Vector],
        n: usize,
        options: &Options,
    ) -> Result<Vec<Sample>, SimulationError> {
        let mut samples = Vec::with_capacity(n);
        for (k, y) in ys.iter().enumerate().take(n) {
            let t = k as f64 * options.step;
            let state = State::from_array((*y).into());
            let residual = self.front_contact_residual(&state);
            if !within(residual, options.residual_limit) {
                return Err(SimulationError::Drift { t, residual });
            }
            samples.push(Sample {
                t,
                speed: -state.theta_r_dot * self.parameters.r_r,
                energy: self.energy(&state),
                state,
                residual,
            });
        }
        Ok(samples)
    }
}
