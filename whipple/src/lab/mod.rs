//! `whipple lab`: the bicycle on a web page. A local HTTP server (axum on a
//! tokio runtime) serving one page, its script and style sheet (embedded in
//! the binary: no network, no Node.js) and a JSON API over the library, in
//! the serde forms of the command's `--json`:
//!
//! | request | body | answer |
//! |---|---|---|
//! | `GET /api/bicycles` | — | the bundled bicycles: name, model, parameters, uncertainties, units |
//! | `POST /api/parse` | `{text, name}` | a parameter file's set, or its error (file, line, parameter, rule) |
//! | `POST /api/analyze` | `{bicycle, speeds: {from, to, count}, sweep}` | `whipple analyze --json` of the set, and its geometry; with `sweep: "columns"` the sweep as columns (see [`Columns`]) |
//! | `POST /api/simulate` | `{bicycle, speed, lean, steer, lean_rate, steer_rate, duration, step}` | `whipple simulate --json` |
//! | `POST /api/handling` | `{bicycle, speeds, max_lean, points}` | the steady turns of each speed's sweep |
//! | `POST /api/sensitivity` | `{bicycle}` | `whipple sensitivity --json` |
//! | `POST /api/file` | `{bicycle, format}` | the set as a parameter file's text |
//!
//! A bicycle in a request is `{model, name, parameters, uncertainties}` in
//! the names of the files (`IBxx`, `lam`), read by the file reader's rules;
//! a refusal is a 400 whose JSON names the parameter and the rule.
//!
//! Safety: the server listens on loopback unless told otherwise (and warns
//! then); request bodies are capped at 1 MiB (the reader's own limit for a
//! file); the static paths are a fixed list of embedded assets; nothing is
//! written on the server; every request's work is bounded (speeds, the
//! simulated time and its step, the turns' points).

use std::net::SocketAddr;
use std::path::PathBuf;

use axum::Router;
use axum::extract::{DefaultBodyLimit, Json};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use crate::files::{self, FileFormat, ParameterError, ParameterSet, Validation};
use crate::nonlinear::Options;
use crate::report::{
    Analysis, ClosedLoopPoint, RiderLeanAnalysis, Sensitivity, SimulationReport, Torques,
};
use crate::{Bicycle, Mode, Parameters, SweepPoint};

mod bundled;

/// The largest request body, bytes: a parameter file's own limit.
pub const MAX_BODY: usize = files::MAX_FILE_BYTES as usize;
/// The most speeds one analysis takes.
pub const MAX_SPEEDS: usize = 5001;
/// The longest simulation one request integrates, s.
pub const MAX_DURATION: f64 = 30.0;
/// The shortest output step of a simulation, s.
pub const MIN_STEP: f64 = 0.001;
/// The most speeds and leans per speed of one handling request.
pub const MAX_HANDLING_SPEEDS: usize = 8;
pub const MAX_HANDLING_POINTS: usize = 80;

const INDEX: &str = include_str!("assets/index.html");
const SCRIPT: &str = include_str!("assets/app.js");
const STYLE: &str = include_str!("assets/style.css");

/// A parameter file the page offers: (name shown, file name, text).
pub type Offered = (String, String, String);

/// The application: every route; `extra` are the files the command was
/// given, offered after the bundled bicycles.
pub fn app(extra: Vec<Offered>) -> Router {
    let extra = std::sync::Arc::new(extra);
    Router::new()
        .route(
            "/",
            get(|| async { asset("text/html; charset=utf-8", INDEX) }),
        )
        .route(
            "/app.js",
            get(|| async { asset("text/javascript; charset=utf-8", SCRIPT) }),
        )
        .route(
            "/style.css",
            get(|| async { asset("text/css; charset=utf-8", STYLE) }),
        )
        .route(
            "/api/bicycles",
            get(move || {
                let extra = extra.clone();
                async move { bicycles(&extra) }
            }),
        )
        .route("/api/parse", post(parse))
        .route("/api/analyze", post(analyze))
        .route("/api/simulate", post(simulate))
        .route("/api/handling", post(handling))
        .route("/api/sensitivity", post(sensitivity))
        .route("/api/file", post(file))
        .fallback(|| async { error(StatusCode::NOT_FOUND, "no such page".into()) })
        .layer(DefaultBodyLimit::max(MAX_BODY))
}

fn asset(kind: &'static str, body: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, kind),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        body,
    )
        .into_response()
}

/// Serves [`app`] on `address` until the process ends, telling `ready`
/// the address it listens on (the port chosen when 0 was asked).
pub fn serve(
    address: SocketAddr,
    extra: Vec<Offered>,
    ready: impl FnOnce(SocketAddr) + Send + 'static,
) -> std::io::Result<()> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind(address).await?;
        ready(listener.local_addr()?);
        axum::serve(listener, app(extra)).await
    })
}

/// A 4xx answer: `{"error": message}`.
fn error(status: StatusCode, message: String) -> Response {
    (status, Json(json!({ "error": message }))).into_response()
}

/// A refusal of a parameter set: the message, and the parameter, line and
/// rule it names.
fn refusal(e: &ParameterError) -> Response {
    (
        StatusCode::BAD_REQUEST,
        Json(json!({
            "error": e.to_string(),
            "parameter": e.parameter,
            "line": e.line,
            "rule": e.rule,
        })),
    )
        .into_response()
}

fn bad(message: impl Into<String>) -> Response {
    error(StatusCode::BAD_REQUEST, message.into())
}

/// Runs `work` on the blocking pool (the analysis is CPU work) and answers
/// with its JSON, serialized there too, or its refusal. A
/// `Server-Timing` header says how long the work and its JSON took.
async fn blocking<T: Serialize + Send + 'static>(
    work: impl FnOnce() -> Result<T, Response> + Send + 'static,
) -> Response {
    let done = tokio::task::spawn_blocking(move || {
        let started = std::time::Instant::now();
        let value = work()?;
        let body = serde_json::to_vec(&value).map_err(|e| {
            error(
                StatusCode::INTERNAL_SERVER_ERROR,
                format!("internal error (please report it): {e}"),
            )
        })?;
        Ok::<_, Response>((body, started.elapsed()))
    })
    .await;
    match done {
        Ok(Ok((body, took))) => (
            [
                (header::CONTENT_TYPE, "application/json".to_string()),
                (
                    header::HeaderName::from_static("server-timing"),
                    format!("work;dur={:.3}", took.as_secs_f64() * 1e3),
                ),
            ],
            body,
        )
            .into_response(),
        Ok(Err(response)) => response,
        Err(e) => error(
            StatusCode::INTERNAL_SERVER_ERROR,
            format!("internal error (please report it): {e}"),
        ),
    }
}

/// A bicycle as requests carry it.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct Set {
    /// `whipple` (the benchmark's 26 parameters) or `rider-lean`
    /// (MooreRiderLean2012's 36).
    #[serde(default = "whipple_model")]
    pub model: String,
    #[serde(default)]
    pub name: Option<String>,
    pub parameters: serde_json::Map<String, Value>,
    #[serde(default)]
    pub uncertainties: serde_json::Map<String, Value>,
}

fn whipple_model() -> String {
    "whipple".into()
}

/// The set read by the file reader's rules (strict).
fn read(set: &Set) -> Result<ParameterSet, Response> {
    let mut values = Vec::with_capacity(set.parameters.len());
    for (name, value) in &set.parameters {
        let Some(v) = value.as_f64() else {
            return Err(bad(format!("{name}: expected a number, not {value}")));
        };
        let u = match set.uncertainties.get(name) {
            None | Some(Value::Null) => None,
            Some(u) => Some(
                u.as_f64()
                    .ok_or_else(|| bad(format!("{name}: the uncertainty {u} is not a number")))?,
            ),
        };
        values.push((name.as_str(), v, u));
    }
    let read = match set.model.as_str() {
        "whipple" => files::from_values(&values, Validation::Strict)
            .map(|b| ParameterSet::Whipple(Box::new(b))),
        "rider-lean" => files::rider_lean_from_values(&values, Validation::Strict)
            .map(|r| ParameterSet::RiderLean(Box::new(r))),
        other => {
            return Err(bad(format!(
                "model {other:?}: expected \"whipple\" or \"rider-lean\""
            )));
        }
    };
    let mut read = read.map_err(|e| refusal(&e))?;
    match &mut read {
        ParameterSet::Whipple(b) => b.name.clone_from(&set.name),
        ParameterSet::RiderLean(r) => r.name.clone_from(&set.name),
        #[allow(unreachable_patterns)]
        _ => {}
    }
    Ok(read)
}

fn whipple(set: &Set, what: &str) -> Result<Bicycle, Response> {
    match read(set)? {
        ParameterSet::Whipple(b) => Ok(*b),
        _ => Err(bad(format!(
            "{what} is an analysis of the Whipple bicycle; this is a leaning-rider set"
        ))),
    }
}

/// A set as the page shows it: values and uncertainties by the files'
/// names, and their units.
fn shown(set: &ParameterSet) -> Value {
    match set {
        ParameterSet::Whipple(b) => {
            let names = Parameters::BICYCLE_PARAMETERS_NAMES;
            let values = b.parameters.to_array();
            json!({
                "model": "whipple",
                "name": b.name,
                "order": names,
                "parameters": names.iter().zip(values).map(|(n, v)| (n.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
                "uncertainties": names.iter().zip(b.uncertainties.0).filter_map(|(n, u)| u.map(|u| (n.to_string(), json!(u)))).collect::<serde_json::Map<_, _>>(),
                "units": names.iter().zip(Parameters::UNITS).map(|(n, u)| (n.to_string(), json!(u))).collect::<serde_json::Map<_, _>>(),
                "warnings": b.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
            })
        }
        ParameterSet::RiderLean(r) => json!({
            "model": "rider-lean",
            "name": r.name,
            "order": files::RIDER_LEAN_NAMES.to_vec(),
            "parameters": files::RIDER_LEAN_NAMES.iter().zip(r.values).map(|(n, v)| (n.to_string(), json!(v))).collect::<serde_json::Map<_, _>>(),
            "uncertainties": {},
            "units": {},
            "warnings": r.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
        }),
        #[allow(unreachable_patterns)]
        _ => json!(null),
    }
}

fn bicycles(extra: &[Offered]) -> Response {
    let sets: Vec<Value> = bundled::BICYCLES
        .iter()
        .map(|&(name, file, text)| (name, file, text))
        .chain(
            extra
                .iter()
                .map(|(n, f, t)| (n.as_str(), f.as_str(), t.as_str())),
        )
        .map(|(name, file, text)| {
            let format = files::format_of(std::path::Path::new(file), text);
            // The tests read every bundled set; one that failed would be
            // listed with its error rather than take the page down.
            let set = match files::parse_set(
                text,
                format,
                Some(std::path::Path::new(file)),
                Validation::Strict,
            ) {
                Ok(set) => set,
                Err(e) => return json!({ "name": name, "file": file, "error": e.to_string() }),
            };
            let mut shown = shown(&set);
            shown["name"] = json!(name);
            shown["file"] = json!(file);
            shown
        })
        .collect();
    Json(sets).into_response()
}

#[derive(Deserialize)]
struct ParseRequest {
    text: String,
    #[serde(default)]
    name: Option<String>,
}

async fn parse(Json(request): Json<ParseRequest>) -> Response {
    blocking(move || {
        let name = request.name.unwrap_or_else(|| "uploaded".into());
        let path = PathBuf::from(&name);
        let format = files::format_of(&path, &request.text);
        let set = files::parse_set(&request.text, format, Some(&path), Validation::Strict)
            .map_err(|e| refusal(&e))?;
        let mut shown = shown(&set);
        shown["name"] = json!(path.file_stem().map(|s| s.to_string_lossy().into_owned()));
        Ok(shown)
    })
    .await
}

#[derive(Deserialize)]
struct Speeds {
    from: f64,
    to: f64,
    count: usize,
}

#[derive(Deserialize)]
struct AnalyzeRequest {
    bicycle: Set,
    speeds: Speeds,
    #[serde(default)]
    sweep: SweepForm,
}

/// How `/api/analyze` carries the eigenvalues against speed.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
enum SweepForm {
    /// The command's form: the report's `sweep`, an object per speed.
    #[default]
    Points,
    /// [`Columns`] beside the report, whose `sweep` is then empty.
    Columns,
}

/// A sweep in the form a plot needs, about a third of the command's in
/// size: the speeds, and at each speed (speed by speed, `order` to a speed)
/// each eigenvalue's real and imaginary parts, in single precision (seven
/// significant digits: a figure's resolution many times over; the
/// critical speeds and ranges stay in the report at full precision); for
/// the Whipple each eigenvalue's mode as an index into `mode_names`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Columns {
    pub order: usize,
    pub speeds: Vec<f32>,
    pub re: Vec<f32>,
    pub im: Vec<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes: Option<Vec<u8>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode_names: Option<Vec<String>>,
}

/// Every mode, in the order of [`Columns::mode_names`].
const MODES: [Mode; 4] = [
    Mode::Weave,
    Mode::Capsize,
    Mode::Castering,
    Mode::Oscillatory,
];

/// A mode's index in [`MODES`] (a match, so a new mode cannot be missed).
fn mode_index(mode: Mode) -> u8 {
    match mode {
        Mode::Weave => 0,
        Mode::Capsize => 1,
        Mode::Castering => 2,
        Mode::Oscillatory => 3,
    }
}

impl Columns {
    /// The columns of eigenvalues given as `(speed, [re, im] pairs)`;
    /// `order` is the number of pairs at each speed.
    fn new<E: IntoIterator<Item = [f64; 2]>>(
        order: usize,
        points: impl ExactSizeIterator<Item = (f64, E)>,
    ) -> Columns {
        let n = points.len();
        let mut columns = Columns {
            order,
            speeds: Vec::with_capacity(n),
            re: Vec::with_capacity(n * order),
            im: Vec::with_capacity(n * order),
            modes: None,
            mode_names: None,
        };
        for (speed, eigenvalues) in points {
            columns.speeds.push(speed as f32);
            for [re, im] in eigenvalues {
                columns.re.push(re as f32);
                columns.im.push(im as f32);
            }
        }
        columns
    }

    /// The Whipple's sweep, with its modes.
    fn of_sweep(sweep: &[SweepPoint]) -> Columns {
        let mut columns = Columns::new(
            4,
            sweep
                .iter()
                .map(|p| (p.speed, p.eigenvalues.map(|z| [z.re, z.im]))),
        );
        columns.modes = Some(sweep.iter().flat_map(|p| p.modes).map(mode_index).collect());
        columns.mode_names = Some(MODES.iter().map(Mode::to_string).collect());
        columns
    }

    /// The leaning rider's sweep (its eigenvalues alone).
    fn of_points(sweep: &[ClosedLoopPoint]) -> Columns {
        let order = sweep.first().map_or(0, |p| p.eigenvalues.len());
        Columns::new(
            order,
            sweep
                .iter()
                .map(|p| (p.speed, p.eigenvalues.iter().copied())),
        )
    }
}

/// The speed grid of a request: `count` evenly spaced speeds from `from`
/// to `to`.
fn grid(s: &Speeds) -> Result<Vec<f64>, Response> {
    if !(s.from.is_finite() && s.to.is_finite() && s.from >= 0.0 && s.to > s.from) {
        return Err(bad(format!(
            "speeds: expected 0 ≤ from < to, finite, not {}..{}",
            s.from, s.to
        )));
    }
    if !(2..=MAX_SPEEDS).contains(&s.count) {
        return Err(bad(format!(
            "speeds: count must be 2 to {MAX_SPEEDS}, not {}",
            s.count
        )));
    }
    let step = (s.to - s.from) / (s.count - 1) as f64;
    Ok((0..s.count).map(|k| s.from + step * k as f64).collect())
}

/// The answer of `/api/analyze`: the command's report, and the geometry
/// the page draws (serialized straight from the report, not through a
/// JSON tree: a thousand speeds' eigenvalues are most of the answer).
#[derive(Serialize)]
#[serde(tag = "model", rename_all = "kebab-case")]
enum Analyzed {
    Whipple {
        report: Box<Analysis>,
        #[serde(skip_serializing_if = "Option::is_none")]
        columns: Option<Columns>,
        geometry: Value,
    },
    RiderLean {
        report: RiderLeanAnalysis,
        #[serde(skip_serializing_if = "Option::is_none")]
        columns: Option<Columns>,
        crossings: Vec<crate::Crossing>,
        geometry: Value,
    },
}

async fn analyze(Json(request): Json<AnalyzeRequest>) -> Response {
    blocking(move || {
        let speeds = grid(&request.speeds)?;
        let columns = request.sweep == SweepForm::Columns;
        Ok(match read(&request.bicycle)? {
            ParameterSet::Whipple(b) => {
                let mut report = Box::new(Analysis::new(&b, &speeds, false));
                let columns =
                    columns.then(|| Columns::of_sweep(&std::mem::take(&mut report.sweep)));
                Analyzed::Whipple {
                    report,
                    columns,
                    geometry: geometry(&b.parameters),
                }
            }
            ParameterSet::RiderLean(r) => {
                let mut report =
                    RiderLeanAnalysis::new(&r, &speeds).map_err(|e| bad(e.to_string()))?;
                let columns =
                    columns.then(|| Columns::of_points(&std::mem::take(&mut report.sweep)));
                let crossings = crate::LinearModel::from(&r.model)
                    .crossings(request.speeds.to)
                    .map_err(|e| bad(e.to_string()))?;
                Analyzed::RiderLean {
                    report,
                    columns,
                    crossings,
                    geometry: geometry(&r.model.bicycle),
                }
            }
            #[allow(unreachable_patterns)]
            _ => return Err(bad("an unknown model")),
        })
    })
    .await
}

/// The parameters by their Rust field names (`w`, `lambda`, `x_b`), for
/// the page's side view.
fn geometry(p: &Parameters) -> Value {
    Value::Object(
        Parameters::FIELDS
            .iter()
            .zip(p.to_array())
            .map(|(n, v)| (n.to_string(), json!(v)))
            .collect(),
    )
}

#[derive(Deserialize)]
struct SimulateRequest {
    bicycle: Set,
    speed: f64,
    #[serde(default)]
    lean: f64,
    #[serde(default)]
    steer: f64,
    #[serde(default)]
    lean_rate: f64,
    #[serde(default)]
    steer_rate: f64,
    #[serde(default = "five")]
    duration: f64,
    #[serde(default = "hundredth")]
    step: f64,
}

fn five() -> f64 {
    5.0
}

fn hundredth() -> f64 {
    0.01
}

async fn simulate(Json(r): Json<SimulateRequest>) -> Response {
    blocking(move || {
        let bicycle = whipple(&r.bicycle, "the nonlinear simulation")?;
        if !(r.duration.is_finite() && r.duration > 0.0 && r.duration <= MAX_DURATION) {
            return Err(bad(format!(
                "duration: 0 < duration ≤ {MAX_DURATION} s, not {}",
                r.duration
            )));
        }
        if !(r.step.is_finite() && r.step >= MIN_STEP) {
            return Err(bad(format!("step: at least {MIN_STEP} s, not {}", r.step)));
        }
        let mut start = bicycle.upright(r.speed);
        start.phi = r.lean;
        start.delta = r.steer;
        start.phi_dot = r.lean_rate;
        start.delta_dot = r.steer_rate;
        start.theta_b = bicycle
            .pitch(r.lean, r.steer)
            .map_err(|e| bad(format!("the start: {e}")))?;
        let options = Options {
            step: r.step,
            ..Options::default()
        };
        let run = bicycle
            .simulate(start, [0.0; 3], r.duration, &options)
            .map_err(|e| bad(e.to_string()))?;
        let torques = Torques {
            lean: 0.0,
            steer: 0.0,
            hub: 0.0,
        };
        Ok(SimulationReport::new(&bicycle, start, torques, &run))
    })
    .await
}

#[derive(Deserialize)]
struct HandlingRequest {
    bicycle: Set,
    speeds: Vec<f64>,
    max_lean: f64,
    #[serde(default = "forty")]
    points: usize,
}

fn forty() -> usize {
    40
}

async fn handling(Json(r): Json<HandlingRequest>) -> Response {
    blocking(move || {
        let bicycle = whipple(&r.bicycle, "steady turns")?;
        if r.speeds.is_empty() || r.speeds.len() > MAX_HANDLING_SPEEDS {
            return Err(bad(format!(
                "speeds: 1 to {MAX_HANDLING_SPEEDS}, not {}",
                r.speeds.len()
            )));
        }
        if !(1..=MAX_HANDLING_POINTS).contains(&r.points) {
            return Err(bad(format!(
                "points: 1 to {MAX_HANDLING_POINTS}, not {}",
                r.points
            )));
        }
        bicycle
            .handling(&r.speeds, r.max_lean, r.points)
            .map_err(|e| bad(e.to_string()))
    })
    .await
}

#[derive(Deserialize)]
struct BicycleRequest {
    bicycle: Set,
    #[serde(default)]
    format: Option<String>,
}

async fn sensitivity(Json(r): Json<BicycleRequest>) -> Response {
    blocking(move || {
        let bicycle = whipple(&r.bicycle, "the sensitivity")?;
        Ok(Sensitivity::new(&bicycle, None))
    })
    .await
}

async fn file(Json(r): Json<BicycleRequest>) -> Response {
    blocking(move || {
        let format = match r.format.as_deref() {
            None | Some("text") => FileFormat::Text,
            Some("yaml") => FileFormat::Yaml,
            Some(other) => {
                return Err(bad(format!(
                    "format {other:?}: expected \"text\" or \"yaml\""
                )));
            }
        };
        Ok(match read(&r.bicycle)? {
            ParameterSet::Whipple(b) => json!({ "text": files::to_string(&b, format) }),
            ParameterSet::RiderLean(set) => {
                let text: String = files::RIDER_LEAN_NAMES
                    .iter()
                    .zip(set.values)
                    .map(|(n, v)| format!("{n} = {v:?}\n"))
                    .collect();
                json!({ "text": text })
            }
            #[allow(unreachable_patterns)]
            _ => return Err(bad("an unknown model")),
        })
    })
    .await
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_mode_indexes_its_own_name() {
        for (i, &mode) in MODES.iter().enumerate() {
            assert_eq!(usize::from(mode_index(mode)), i, "{mode}");
        }
    }
}
