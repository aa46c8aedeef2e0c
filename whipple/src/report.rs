//! What the `whipple` command reports, as library types: build one from a
//! bicycle, read its fields, or write it as JSON with serde
//! (`serde_json::to_string(&report)`), exactly as `whipple … --json`
//! prints it. Parameters are named as BicycleParameters' files name them
//! (`IBxx`, `lam`), speeds are `speed` (m/s), complex numbers `[re, im]`,
//! and a speed range that never ends has `"high": null`.
//!
//! ```
//! use whipple::Bicycle;
//! use whipple::report::Analysis;
//! let report = Analysis::new(&Bicycle::benchmark(), &[0.0, 5.0], false);
//! let json = serde_json::to_value(&report).unwrap();
//! assert_eq!(json["parameters"]["IBxx"], 9.2);
//! assert_eq!(json["stable_speeds"][0]["high"], 6.024262015388358);
//! assert_eq!(json["sweep"][1]["modes"][1], "weave");
//! ```

use serde::Serialize;

use crate::design::{Bound, Design, Objective, Score};
use crate::nonlinear::{Ending, Sample, State, Trajectory};
use crate::sensitivity::{LINEAR_UNCERTAINTY_RELATIVE, MonteCarlo, Spread, Undifferentiable};
use crate::{
    Bicycle, ByParameter, Complex64, DoubleRoot, FrequencyResponse, Gains, Input, Output,
    Parameter, Parameters, SpeedRange, SteerControllability, SweepPoint,
};

/// Which bicycle a report is about: its name and the file it came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Subject {
    /// The bicycle's name (the file's stem, or `benchmark`).
    pub bicycle: String,
    /// The file, as given, if it came from one.
    pub file: Option<String>,
    /// Its parameters.
    #[serde(serialize_with = "crate::json::parameters")]
    pub parameters: Parameters,
    /// The principal parameters (Moore 2019) the source gave, by
    /// BicycleParameters' names, where it gave them: `parameters` are
    /// their conversion.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub principal: Option<std::collections::BTreeMap<&'static str, f64>>,
}

impl Subject {
    pub fn of(bicycle: &Bicycle) -> Subject {
        Subject {
            bicycle: bicycle.name.clone().unwrap_or_else(|| "bicycle".into()),
            file: bicycle.source.as_ref().map(|p| p.display().to_string()),
            parameters: bicycle.parameters,
            principal: bicycle.principal.as_ref().map(|source| {
                crate::Principal::BICYCLE_PARAMETERS_NAMES
                    .into_iter()
                    .zip(source.parameters.to_array())
                    .collect()
            }),
        }
    }
}

/// Complex numbers as `[re, im]` pairs.
fn pairs(z: &[Complex64]) -> Vec<[f64; 2]> {
    z.iter().map(|z| [z.re, z.im]).collect()
}

/// The zeros of each torque-to-angle transfer function at one speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferZeros {
    pub speed: f64,
    pub lean_to_lean: Vec<[f64; 2]>,
    pub lean_to_steer: Vec<[f64; 2]>,
    pub steer_to_lean: Vec<[f64; 2]>,
    pub steer_to_steer: Vec<[f64; 2]>,
}

impl TransferZeros {
    pub fn of(bicycle: &Bicycle, speed: f64) -> TransferZeros {
        let z = |i, o| pairs(&bicycle.zeros(i, o, speed));
        TransferZeros {
            speed,
            lean_to_lean: z(Input::Lean, Output::Lean),
            lean_to_steer: z(Input::Lean, Output::Steer),
            steer_to_lean: z(Input::Steer, Output::Lean),
            steer_to_steer: z(Input::Steer, Output::Steer),
        }
    }
}

/// `whipple analyze`: the critical speeds, self-stable ranges, where the
/// steer torque alone loses control, and the eigenvalues with their modes
/// at each speed asked for.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analysis {
    #[serde(flatten)]
    pub subject: Subject,
    /// The lowest weave speed v_w.
    pub weave_speed: Option<f64>,
    /// Every speed where a complex pair crosses the imaginary axis.
    pub weave_speeds: Vec<f64>,
    pub capsize_speed: Option<f64>,
    /// Every speed where the number of real eigenvalues changes.
    pub double_roots: Vec<DoubleRoot>,
    /// Over all speeds.
    pub stable_speeds: Vec<SpeedRange>,
    pub steer_controllability: SteerControllability,
    pub sweep: Vec<SweepPoint>,
    /// At each speed of the sweep, when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transfer_zeros: Option<Vec<TransferZeros>>,
    /// Under the bicycle's state feedback gains, when it has them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub closed_loop: Option<ClosedLoopAnalysis>,
}

/// `whipple analyze` of a leaning-rider set (BicycleParameters'
/// `MooreRiderLean2012`): its stable speed ranges and its six eigenvalues
/// at each speed asked for, from the derived closed forms
/// ([`crate::RiderLean`]) through [`crate::LinearModel`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RiderLeanAnalysis {
    /// `MooreRiderLean2012`.
    pub model: &'static str,
    pub bicycle: String,
    pub file: Option<String>,
    /// The parameters as the file gave them, by BicycleParameters' names.
    pub parameters: std::collections::BTreeMap<&'static str, f64>,
    /// Over all speeds.
    pub stable_speeds: Vec<SpeedRange>,
    /// Where eigenvalues cross the imaginary axis, over all speeds.
    pub crossings: Vec<crate::Crossing>,
    pub sweep: Vec<ClosedLoopPoint>,
}

impl RiderLeanAnalysis {
    pub fn new(
        file: &crate::files::RiderLeanFile,
        speeds: &[f64],
    ) -> Result<RiderLeanAnalysis, crate::SingularMass> {
        let model = crate::LinearModel::from(&file.model);
        let sweep = speeds
            .iter()
            .map(|&v| {
                let shapes = model.mode_shapes(v)?;
                let amplitudes: Vec<Vec<f64>> = shapes
                    .iter()
                    .map(|(_, q)| q.iter().map(|z| z.norm()).collect())
                    .collect();
                let dominant = amplitudes
                    .iter()
                    .map(|a| {
                        let k = (0..a.len())
                            .max_by(|&i, &j| a[i].total_cmp(&a[j]))
                            .unwrap_or(0);
                        RIDER_LEAN_COORDINATES[k]
                    })
                    .collect();
                let z: Vec<Complex64> = shapes.iter().map(|(s, _)| *s).collect();
                Ok(ClosedLoopPoint {
                    speed: v,
                    eigenvalues: pairs(&z),
                    amplitudes: Some(amplitudes),
                    dominant: Some(dominant),
                })
            })
            .collect::<Result<Vec<_>, crate::SingularMass>>()?;
        Ok(RiderLeanAnalysis {
            model: "MooreRiderLean2012",
            bicycle: file.name.clone().unwrap_or_else(|| "bicycle".into()),
            file: file.source.as_ref().map(|p| p.display().to_string()),
            parameters: crate::files::RIDER_LEAN_NAMES
                .into_iter()
                .zip(file.values)
                .collect(),
            stable_speeds: model.stable_speeds(f64::INFINITY)?,
            crossings: model.crossings(f64::INFINITY)?,
            sweep,
        })
    }
}

/// The bicycle under state feedback u = −K x ([`crate::feedback`]): its
/// stable speed ranges and its eigenvalues at each speed of the sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosedLoopAnalysis {
    /// Each gain by BicycleParameters' name (`kTphi_phi`, …).
    pub gains: Gains,
    /// Over all speeds.
    pub stable_speeds: Vec<SpeedRange>,
    pub sweep: Vec<ClosedLoopPoint>,
}

/// The closed loop's eigenvalues at one speed, sorted as the open loop's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClosedLoopPoint {
    pub speed: f64,
    pub eigenvalues: Vec<[f64; 2]>,
    /// For a model of more than two coordinates: each eigenvalue's mode
    /// shape as the amplitudes |q_i| of its coordinates (the largest 1),
    /// and the coordinate it moves most.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub amplitudes: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dominant: Option<Vec<&'static str>>,
}

/// The leaning rider's coordinates, as its report names them.
pub const RIDER_LEAN_COORDINATES: [&str; 3] = ["lean", "steer", "rider lean"];

impl ClosedLoopAnalysis {
    pub fn new(bicycle: &Bicycle, gains: Gains, speeds: &[f64]) -> ClosedLoopAnalysis {
        let closed = bicycle.closed_loop(gains);
        ClosedLoopAnalysis {
            gains,
            stable_speeds: closed.stable_speeds(f64::INFINITY),
            sweep: speeds
                .iter()
                .map(|&v| ClosedLoopPoint {
                    speed: v,
                    eigenvalues: pairs(&closed.eigenvalues(v)),
                    amplitudes: None,
                    dominant: None,
                })
                .collect(),
        }
    }
}

impl Analysis {
    /// The analysis of `bicycle`, its eigenvalues at `speeds`, and the
    /// transfer zeros there if `zeros`.
    pub fn new(bicycle: &Bicycle, speeds: &[f64], zeros: bool) -> Analysis {
        let weave_speeds = bicycle.weave_speeds();
        Analysis {
            subject: Subject::of(bicycle),
            weave_speed: weave_speeds.first().copied(),
            weave_speeds,
            capsize_speed: bicycle.capsize_speed(),
            double_roots: bicycle.double_roots(),
            // Over all speeds, so that a range's ends are stability
            // boundaries and never the end of the examined grid.
            stable_speeds: bicycle.stable_speeds(f64::INFINITY),
            steer_controllability: bicycle.steer_controllability(),
            sweep: bicycle.sweep(speeds),
            transfer_zeros: zeros.then(|| {
                speeds
                    .iter()
                    .map(|&v| TransferZeros::of(bicycle, v))
                    .collect()
            }),
            closed_loop: bicycle
                .gains
                .map(|g| ClosedLoopAnalysis::new(bicycle, g, speeds)),
        }
    }
}

/// One speed's curve of a Bode diagram.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodeCurve {
    pub speed: f64,
    /// The transfer function's zeros at this speed.
    pub zeros: Vec<[f64; 2]>,
    #[serde(flatten)]
    pub response: FrequencyResponse,
}

/// `whipple bode`: the frequency response of one torque-to-angle pair at
/// each speed asked for.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bode {
    #[serde(flatten)]
    pub subject: Subject,
    pub input: Input,
    pub output: Output,
    pub curves: Vec<BodeCurve>,
}

impl Bode {
    pub fn new(
        bicycle: &Bicycle,
        input: Input,
        output: Output,
        speeds: &[f64],
        omegas: &[f64],
    ) -> Bode {
        Bode {
            subject: Subject::of(bicycle),
            input,
            output,
            curves: speeds
                .iter()
                .map(|&speed| BodeCurve {
                    speed,
                    zeros: pairs(&bicycle.zeros(input, output, speed)),
                    response: bicycle.frequency_response(input, output, speed, omegas),
                })
                .collect(),
        }
    }
}

/// One parameter's row of a sensitivity report: ∂v/∂p and the change of
/// each speed for a +1 % change of the parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Effect {
    #[serde(serialize_with = "crate::json::parameter")]
    pub parameter: Parameter,
    pub value: f64,
    pub weave_speed_gradient: Option<f64>,
    pub capsize_speed_gradient: Option<f64>,
    pub weave_speed_change: Option<f64>,
    pub capsize_speed_change: Option<f64>,
}

impl Effect {
    /// The larger of the two changes, in magnitude (0 where neither).
    pub fn largest(&self) -> f64 {
        [self.weave_speed_change, self.capsize_speed_change]
            .into_iter()
            .flatten()
            .fold(0.0, |m, e| m.max(e.abs()))
    }
}

/// The spread of one speed in a Monte Carlo check.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SampledSpeed {
    /// The standard deviation over the samples that have the speed.
    pub sigma: f64,
    /// σ to first order, from the gradient.
    pub first_order: Option<f64>,
    pub mean: f64,
    /// How many samples have no such speed.
    pub missing: usize,
    /// Whether the first-order σ is within 5 % of `sigma` (and no sample
    /// lacks the speed); `None` without a first-order σ.
    pub linear_holds: Option<bool>,
}

impl From<Spread> for SampledSpeed {
    fn from(s: Spread) -> Self {
        SampledSpeed {
            sigma: s.sampled,
            first_order: s.linear,
            mean: s.mean,
            missing: s.missing,
            linear_holds: s.linear_holds(LINEAR_UNCERTAINTY_RELATIVE),
        }
    }
}

/// A Monte Carlo check in a sensitivity report.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Sampled {
    pub samples: usize,
    pub weave_speed: SampledSpeed,
    pub capsize_speed: SampledSpeed,
}

/// The weave and capsize speeds side by side.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Speeds<T> {
    pub weave_speed: T,
    pub capsize_speed: T,
}

/// `whipple sensitivity`: the speeds, their exact gradients, the effect
/// of a +1 % change of each parameter (largest first) and the speeds'
/// uncertainty from the parameters'.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    #[serde(flatten)]
    pub subject: Subject,
    pub weave_speed: Option<f64>,
    pub capsize_speed: Option<f64>,
    /// Why a speed has no gradient, where it has none.
    pub no_gradient: Speeds<Option<String>>,
    /// Every parameter, the largest effect first.
    pub effects: Vec<Effect>,
    /// σ to first order, from the file's uncertainties.
    pub uncertainty: Speeds<Option<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<Sampled>,
}

impl Sensitivity {
    /// The report of `bicycle`, with the Monte Carlo check's result if
    /// one was run.
    pub fn new(bicycle: &Bicycle, monte_carlo: Option<MonteCarlo>) -> Sensitivity {
        let (weave, capsize) = (
            bicycle.weave_speed_gradient(),
            bicycle.capsize_speed_gradient(),
        );
        let (gw, gc) = (weave.as_ref().ok(), capsize.as_ref().ok());
        let mut effects: Vec<Effect> = Parameter::ALL
            .into_iter()
            .map(|p| {
                let value = bicycle.parameters[p];
                let (w, c) = (gw.map(|g| g[p]), gc.map(|g| g[p]));
                Effect {
                    parameter: p,
                    value,
                    weave_speed_gradient: w,
                    capsize_speed_gradient: c,
                    weave_speed_change: w.map(|g| g * 0.01 * value),
                    capsize_speed_change: c.map(|g| g * 0.01 * value),
                }
            })
            .collect();
        effects.sort_by(|a, b| b.largest().total_cmp(&a.largest()));
        let why = |g: &Result<ByParameter<f64>, Undifferentiable>| {
            g.as_ref().err().map(|e| e.to_string())
        };
        Sensitivity {
            subject: Subject::of(bicycle),
            weave_speed: bicycle.weave_speed(),
            capsize_speed: bicycle.capsize_speed(),
            no_gradient: Speeds {
                weave_speed: why(&weave),
                capsize_speed: why(&capsize),
            },
            effects,
            uncertainty: Speeds {
                weave_speed: bicycle.weave_speed_uncertainty().ok(),
                capsize_speed: bicycle.capsize_speed_uncertainty().ok(),
            },
            monte_carlo: monte_carlo.map(|mc| Sampled {
                samples: mc.samples,
                weave_speed: mc.weave.into(),
                capsize_speed: mc.capsize.into(),
            }),
        }
    }
}

/// One variable of a design report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignVariable {
    #[serde(serialize_with = "crate::json::parameter")]
    pub parameter: Parameter,
    /// The value in the file.
    pub start: f64,
    pub optimum: f64,
    /// The bounds used (narrowed where the asked ones left the valid
    /// values).
    pub low: f64,
    pub high: f64,
    /// The bound the optimum lies on, if any.
    pub active: Option<Bound>,
    /// Whether the start lay outside the bounds and was moved onto one.
    pub clamped: bool,
}

/// `whipple design`: the optimum, its objective before and after, the
/// self-stable ranges before and after, and the file written.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    #[serde(flatten)]
    pub subject: Subject,
    /// What was maximized, in words.
    pub objective: String,
    pub before: Score,
    pub after: Score,
    pub stable_speeds_before: Vec<SpeedRange>,
    pub stable_speeds_after: Vec<SpeedRange>,
    pub variables: Vec<DesignVariable>,
    /// Bounds narrowed to the valid values, and why.
    pub narrowed: Vec<crate::design::Narrowed>,
    pub iterations: usize,
    /// Whether the ascent ended at a local optimum (not the step limit).
    pub converged: bool,
    /// The optimized parameter file, when one was written.
    pub written: Option<String>,
}

impl DesignReport {
    pub fn new(
        bicycle: &Bicycle,
        objective: Objective,
        design: &Design,
        written: Option<String>,
    ) -> DesignReport {
        let after = Bicycle::from(design.optimum);
        let variables = design
            .variables
            .iter()
            .map(|v| DesignVariable {
                parameter: v.parameter,
                start: bicycle.parameters[v.parameter],
                optimum: design.optimum[v.parameter],
                low: v.low,
                high: v.high,
                active: design
                    .active
                    .iter()
                    .find(|(p, _)| *p == v.parameter)
                    .map(|(_, b)| *b),
                clamped: design.clamped.contains(&v.parameter),
            })
            .collect();
        DesignReport {
            subject: Subject::of(bicycle),
            objective: objective.to_string(),
            before: design.before,
            after: design.after,
            stable_speeds_before: bicycle.stable_speeds(f64::INFINITY),
            stable_speeds_after: after.stable_speeds(f64::INFINITY),
            variables,
            narrowed: design.narrowed.clone(),
            iterations: design.iterations,
            converged: design.converged,
            written,
        }
    }
}

/// The constant torques of a simulation, N m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Torques {
    /// T_φ on the rear frame.
    pub lean: f64,
    /// T_δ between the frames.
    pub steer: f64,
    /// T_θR at the rear hub.
    pub hub: f64,
}

/// The constant torques of a leaning rider's simulation, N m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RiderTorques {
    /// T_φ on the rear frame.
    pub lean: f64,
    /// T_δ between the frames.
    pub steer: f64,
    /// T_θR at the rear hub.
    pub hub: f64,
    /// T_r between the rear frame and the rider's upper body.
    pub rider: f64,
}

/// `whipple simulate` of a leaning-rider set: the start, the samples and
/// how the run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RiderSimulationReport {
    /// `MooreRiderLean2012`.
    pub model: &'static str,
    pub bicycle: String,
    pub file: Option<String>,
    #[serde(with = "crate::json::rider_state")]
    pub start: crate::nonlinear::RiderLeanState,
    pub torques: RiderTorques,
    pub samples: Vec<crate::nonlinear::RiderSample>,
    pub ending: Ending,
    pub energy_drift: f64,
    pub max_residual: f64,
}

/// `whipple simulate`: the start, the samples and how the run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationReport {
    #[serde(flatten)]
    pub subject: Subject,
    #[serde(with = "crate::json::state")]
    pub start: State,
    pub torques: Torques,
    pub samples: Vec<Sample>,
    pub ending: Ending,
    /// The largest |E(t) − E(0)| / |E(0)|.
    pub energy_drift: f64,
    /// The largest front-contact residual |z_Q|, m.
    pub max_residual: f64,
}

impl SimulationReport {
    pub fn new(
        bicycle: &Bicycle,
        start: State,
        torques: Torques,
        run: &Trajectory,
    ) -> SimulationReport {
        SimulationReport {
            subject: Subject::of(bicycle),
            start,
            torques,
            samples: run.samples.clone(),
            ending: run.ending,
            energy_drift: run.energy_drift,
            max_residual: run.max_residual,
        }
    }
}
