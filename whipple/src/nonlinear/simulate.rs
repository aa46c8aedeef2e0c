//! Integration of the nonlinear equations (the `simulate` feature):
//! DOP853 from `ode_solvers`, stopped where the bicycle falls or the
//! equations turn singular.

use ode_solvers::{Dop853, SVector, System};
use whipple_generated::nonlinear as eom;
use whipple_generated::{Parameters, RIDER_LEAN_STATE_LEN, RiderLean, RiderLeanState};

use super::{
    Ending, FALLING, Options, RiderSample, RiderTrajectory, SINGULAR, Sample, SimulationError,
    State, Trajectory,
};
use crate::{Bicycle, Progress};

/// A nonlinear model the integrator runs, its state an array of `N`
/// whose first eight are the Whipple bicycle's configuration (x_P, y_P,
/// ψ, φ, θ_B, δ, θ_R, θ_F).
trait Model<const N: usize> {
    /// The bicycle whose front contact and pitch the model has.
    fn bicycle(&self) -> &Parameters;
    /// The state rate and the front contact at `s`.
    fn rate(&self, s: &[f64; N], torques: &[f64]) -> ([f64; N], eom::FrontContact);
    /// Where the lean rate φ̇ is in the state.
    const LEAN_RATE: usize;
    /// The torques' names, for messages.
    const TORQUES: &'static [&'static str];
    /// The state's field names, in its order.
    const FIELDS: [&'static str; N];
}

/// The Whipple bicycle.
struct Whipple<'a>(&'a Parameters);

impl Model<11> for Whipple<'_> {
    fn bicycle(&self) -> &Parameters {
        self.0
    }
    fn rate(&self, s: &[f64; 11], torques: &[f64]) -> ([f64; 11], eom::FrontContact) {
        let d = eom::dynamics(self.0, s, &[torques[0], torques[1], torques[2]]);
        (eom::rate_of(s, &d), d.front)
    }
    const LEAN_RATE: usize = 8;
    const TORQUES: &'static [&'static str] = &["T_phi", "T_delta", "T_thetaR"];
    const FIELDS: [&'static str; 11] = State::FIELDS;
}

impl Model<RIDER_LEAN_STATE_LEN> for RiderLean {
    fn bicycle(&self) -> &Parameters {
        &self.bicycle
    }
    fn rate(
        &self,
        s: &[f64; RIDER_LEAN_STATE_LEN],
        torques: &[f64],
    ) -> ([f64; RIDER_LEAN_STATE_LEN], eom::FrontContact) {
        let d = self.dynamics(s, &[torques[0], torques[1], torques[2], torques[3]]);
        (d.state_rate(s), d.front)
    }
    const LEAN_RATE: usize = 9;
    const TORQUES: &'static [&'static str] = &["T_phi", "T_delta", "T_thetaR", "T_r"];
    const FIELDS: [&'static str; RIDER_LEAN_STATE_LEN] = RiderLeanState::FIELDS;
}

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
struct Rhs<'a, M> {
    model: &'a M,
    torques: &'a [f64],
    /// Why and when the integration stopped early.
    stopped: &'a std::cell::Cell<Option<Ending>>,
    /// Told of the simulated time, in milliseconds.
    progress: &'a dyn Progress,
    /// The milliseconds told so far.
    told: u64,
}

/// The lean at which a simulation stops: the bicycle lies on the ground.
const FALLEN: f64 = std::f64::consts::FRAC_PI_2 - 0.05;

impl<M: Model<N>, const N: usize> System<f64, SVector<f64, N>> for Rhs<'_, M> {
    /// The state rate; where the state evaluated lies down or is nearly
    /// singular the step it belongs to is the last ([`Rhs::solout`]).
    fn system(&self, t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>) {
        let s: [f64; N] = (*y).into();
        let (rate, front) = self.model.rate(&s, self.torques);
        dy.copy_from_slice(&rate);
        if self.stopped.get().is_none() {
            let (lean, lean_rate) = (s[3], s[M::LEAN_RATE]);
            let falling = lean.abs() >= FALLING && lean * lean_rate > 0.0;
            if lean.abs() >= FALLEN || front.upright <= FALLEN.cos() {
                self.stopped.set(Some(Ending::Fell { t, lean }));
            } else if singular(self.model.bicycle(), &front) {
                self.stopped.set(Some(if falling {
                    Ending::Fell { t, lean }
                } else {
                    Ending::Singular { t }
                }));
            }
        }
    }

    fn solout(&mut self, t: f64, _y: &SVector<f64, N>, _dy: &SVector<f64, N>) -> bool {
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
        let model = Whipple(&self.parameters);
        let raw = integrate(
            &model,
            start.to_array(),
            &torques,
            duration,
            options,
            progress,
        )?;
        let samples = self.samples(&raw.states, options)?;
        let max_residual = samples.iter().fold(0.0f64, |m, s| m.max(s.residual.abs()));
        let e0 = self.energy(&start);
        let energy_drift = samples
            .iter()
            .fold(0.0f64, |m, s| m.max(((s.energy - e0) / e0).abs()));
        Ok(Trajectory {
            samples,
            ending: raw.ending,
            max_residual,
            energy_drift,
            evaluations: raw.evaluations,
            steps: raw.steps,
        })
    }

    /// The first `n` output points `ys` of the integration as samples,
    /// each checked against the pitch constraint.
    fn samples(&self, ys: &[[f64; 11]], options: &Options) -> Result<Vec<Sample>, SimulationError> {
        let mut samples = Vec::with_capacity(ys.len());
        for (k, y) in ys.iter().enumerate() {
            let t = k as f64 * options.step;
            let state = State::from_array(*y);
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

/// What an integration gave: the states at the output steps, how it ended
/// and the integrator's counts.
struct Raw<const N: usize> {
    states: Vec<[f64; N]>,
    ending: Ending,
    evaluations: u32,
    steps: u32,
}

/// Integrates `model` from `start` for `duration` under constant
/// `torques`, after the checks of [`check_start`].
fn integrate<M: Model<N>, const N: usize>(
    model: &M,
    start: [f64; N],
    torques: &[f64],
    duration: f64,
    options: &Options,
    progress: &dyn Progress,
) -> Result<Raw<N>, SimulationError> {
    check_start(model, &start, torques, duration, options)?;
    let stopped = std::cell::Cell::new(None);
    progress.start((duration * 1e3) as u64);
    let rhs = Rhs {
        model,
        torques,
        stopped: &stopped,
        progress,
        told: 0,
    };
    // Integrated one output step beyond the end: ode_solvers 0.6
    // interpolates its final point from stale coefficients (4e-7 off on
    // y'' = −2500 y over 3 s, where the grid points before it are within
    // 4e-12), so the samples kept are grid points from the interpolation
    // inside a step only.
    let last = (duration / options.step + 1e-9).floor();
    let end = (last + 1.0) * options.step;
    // Dop853::new's settings, but for the longest step.
    let mut solver = Dop853::from_param(
        rhs,
        0.0,
        end,
        options.step,
        SVector::<f64, N>::from(start),
        options.relative_tolerance,
        options.absolute_tolerance,
        0.9,
        0.0,
        0.333,
        6.0,
        options.max_step.min(end),
        0.0,
        100_000,
        1000,
        ode_solvers::dop_shared::OutputType::Dense,
    );
    let stats = solver
        .integrate()
        .map_err(|e| SimulationError::Integration(e.to_string()))?;
    let states = solver
        .y_out()
        .iter()
        .take(last as usize + 1)
        .map(|y| (*y).into())
        .collect();
    Ok(Raw {
        states,
        ending: stopped.get().unwrap_or(Ending::Completed),
        evaluations: stats.num_eval,
        steps: stats.accepted_steps,
    })
}

/// Refuses a simulation that cannot start: wheels without radius, a
/// non-finite field, torque, duration or step, a lean that lays the
/// bicycle down, a pitch off the ground, a start where the constraints are
/// singular.
fn check_start<M: Model<N>, const N: usize>(
    model: &M,
    start: &[f64; N],
    torques: &[f64],
    duration: f64,
    options: &Options,
) -> Result<(), SimulationError> {
    let p = model.bicycle();
    if !(p.r_r > 0.0 && p.r_f > 0.0) {
        return Err(SimulationError::Invalid(format!(
            "the nonlinear equations need wheels: r_R = {} m and r_F = {} m must be positive (the forward speed is −θ̇_R r_R)",
            p.r_r, p.r_f
        )));
    }
    if let Some(i) = start.iter().position(|x| !x.is_finite()) {
        return Err(SimulationError::Invalid(format!(
            "the start's {} is not a finite number",
            M::FIELDS[i]
        )));
    }
    if let Some(i) = torques.iter().position(|t| !t.is_finite()) {
        return Err(SimulationError::Invalid(format!(
            "the torque {} is not a finite number",
            M::TORQUES[i]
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
    if options.max_step.is_nan() || options.max_step <= 0.0 {
        return Err(SimulationError::Invalid(format!(
            "the longest step must be a positive number of seconds or infinite (got {})",
            options.max_step
        )));
    }
    let (phi, theta_b, delta) = (start[3], start[4], start[5]);
    if phi.abs() >= FALLEN {
        return Err(SimulationError::Invalid(format!(
            "the start's lean {phi} rad lays the bicycle on the ground"
        )));
    }
    let contact = eom::front_contact(p, phi, theta_b, delta);
    if !within(contact.height, 1e-9) {
        return Err(SimulationError::OffGround {
            residual: contact.height,
        });
    }
    if singular(p, &contact) {
        return Err(SimulationError::Invalid(format!(
            "the start (lean {phi} rad, steer {delta} rad) is where the constraints are singular: the front wheel turned across the line of the contacts, or the pitch not fixing the front contact's height"
        )));
    }
    Ok(())
}

/// Integrates the leaning rider's nonlinear equations
/// ([`RiderLean::state_rate`]) from `start` for `duration` seconds under
/// constant torques (T_φ, T_δ, T_θR, T_r), with output every
/// `options.step`, telling `progress` of the simulated time in
/// milliseconds; checked and stopped as [`Bicycle::simulate`] is. The
/// start's pitch must put the front wheel on the ground
/// ([`Bicycle::pitch`] of the rider's bicycle).
pub fn simulate_rider_lean(
    rider: &RiderLean,
    start: RiderLeanState,
    torques: [f64; 4],
    duration: f64,
    options: &Options,
    progress: &dyn Progress,
) -> Result<RiderTrajectory, SimulationError> {
    let raw = integrate(
        rider,
        start.to_array(),
        &torques,
        duration,
        options,
        progress,
    )?;
    let e0 = rider.energy(&start.to_array());
    let mut samples = Vec::with_capacity(raw.states.len());
    for (k, y) in raw.states.iter().enumerate() {
        let t = k as f64 * options.step;
        let state = RiderLeanState::from_array(*y);
        let residual =
            eom::front_contact(&rider.bicycle, state.phi, state.theta_b, state.delta).height;
        if !within(residual, options.residual_limit) {
            return Err(SimulationError::Drift { t, residual });
        }
        samples.push(RiderSample {
            t,
            speed: -state.theta_r_dot * rider.bicycle.r_r,
            energy: rider.energy(y),
            state,
            residual,
        });
    }
    let max_residual = samples.iter().fold(0.0f64, |m, s| m.max(s.residual.abs()));
    let energy_drift = samples
        .iter()
        .fold(0.0f64, |m, s| m.max(((s.energy - e0) / e0).abs()));
    Ok(RiderTrajectory {
        samples,
        ending: raw.ending,
        max_residual,
        energy_drift,
        evaluations: raw.evaluations,
        steps: raw.steps,
    })
}
