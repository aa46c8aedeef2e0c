//! `whipple lab`'s server over real HTTP on loopback: the page and its
//! assets, the API's answers against the library's, and what it refuses
//! (bad sets with the parameter and the rule, oversized bodies, paths
//! outside the assets, unbounded work).
#![cfg(feature = "cli")]

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::sync::OnceLock;

use serde_json::{Value, json};
use whipple::Bicycle;

/// One server for the whole test binary, on a free port.
fn server() -> SocketAddr {
    static ADDRESS: OnceLock<SocketAddr> = OnceLock::new();
    *ADDRESS.get_or_init(|| {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            whipple::lab::serve("127.0.0.1:0".parse().unwrap(), Vec::new(), move |a| {
                tx.send(a).unwrap();
            })
            .unwrap();
        });
        rx.recv().unwrap()
    })
}

/// (status, headers, body) of one HTTP/1.1 request.
fn request(method: &str, path: &str, body: &[u8]) -> (u16, String, Vec<u8>) {
    let mut stream = TcpStream::connect(server()).unwrap();
    let head = format!(
        "{method} {path} HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes()).unwrap();
    // A body the server refuses may be cut off: what it answers counts.
    let _ = stream.write_all(body);
    let mut answer = Vec::new();
    let _ = stream.read_to_end(&mut answer);
    let split = answer
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("an HTTP answer");
    let head = String::from_utf8_lossy(&answer[..split]).into_owned();
    let status = head[9..12].parse().unwrap();
    let mut body = answer[split + 4..].to_vec();
    if head
        .to_ascii_lowercase()
        .contains("transfer-encoding: chunked")
    {
        body = unchunk(&body);
    }
    (status, head, body)
}

fn unchunk(mut data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let line = data.windows(2).position(|w| w == b"\r\n").unwrap();
        let size =
            usize::from_str_radix(std::str::from_utf8(&data[..line]).unwrap().trim(), 16).unwrap();
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&data[line + 2..line + 2 + size]);
        data = &data[line + 2 + size + 2..];
    }
}

fn post(path: &str, value: &Value) -> (u16, Value) {
    let (status, _, body) = request("POST", path, value.to_string().as_bytes());
    (status, serde_json::from_slice(&body).unwrap_or(Value::Null))
}

fn benchmark_set() -> Value {
    let p = whipple::Parameters::benchmark().to_array();
    let parameters: serde_json::Map<String, Value> = whipple::Parameters::BICYCLE_PARAMETERS_NAMES
        .iter()
        .zip(p)
        .map(|(n, v)| (n.to_string(), json!(v)))
        .collect();
    json!({ "model": "whipple", "name": "benchmark", "parameters": parameters })
}

#[test]
fn the_page_and_its_assets_come_from_the_binary() {
    for (path, kind) in [
        ("/", "text/html"),
        ("/app.js", "text/javascript"),
        ("/style.css", "text/css"),
    ] {
        let (status, head, body) = request("GET", path, b"");
        assert_eq!(status, 200, "{path}");
        assert!(head.to_ascii_lowercase().contains(kind), "{path}: {head}");
        assert!(body.len() > 500, "{path}");
    }
    for path in [
        "/../Cargo.toml",
        "/%2e%2e/Cargo.toml",
        "/assets/app.js",
        "/etc/passwd",
        "/api",
    ] {
        assert_eq!(request("GET", path, b"").0, 404, "{path}");
    }
}

#[test]
fn every_bundled_bicycle_reads_and_analyses() {
    let (status, _, body) = request("GET", "/api/bicycles", b"");
    assert_eq!(status, 200);
    let sets: Vec<Value> = serde_json::from_slice(&body).unwrap();
    let names: Vec<&str> = sets.iter().map(|s| s["name"].as_str().unwrap()).collect();
    for want in [
        "Benchmark",
        "Browser",
        "Two-mass skate",
        "Leaning rider (Browser and Jason)",
    ] {
        assert!(names.contains(&want), "{names:?}");
    }
    for set in &sets {
        assert!(set.get("error").is_none(), "{set}");
        let (status, answer) = post(
            "/api/analyze",
            &json!({ "bicycle": set, "speeds": { "from": 0.0, "to": 10.0, "count": 101 } }),
        );
        assert_eq!(status, 200, "{}: {answer}", set["name"]);
        assert_eq!(answer["report"]["sweep"].as_array().unwrap().len(), 101);
    }
}

#[test]
fn the_analysis_is_the_commands() {
    let (status, answer) = post(
        "/api/analyze",
        &json!({ "bicycle": benchmark_set(), "speeds": { "from": 0.0, "to": 10.0, "count": 1001 } }),
    );
    assert_eq!(status, 200, "{answer}");
    let bike = Bicycle::benchmark();
    let report = &answer["report"];
    assert_eq!(report["weave_speed"].as_f64(), bike.weave_speed());
    assert_eq!(report["capsize_speed"].as_f64(), bike.capsize_speed());
    assert_eq!(report["sweep"].as_array().unwrap().len(), 1001);
    assert_eq!(
        answer["geometry"]["lambda"].as_f64(),
        Some(bike.parameters.lambda)
    );
    // The same serde form as `whipple analyze --json`.
    let speeds: Vec<f64> = (0..1001).map(|k| k as f64 * 0.01).collect();
    let mut want =
        serde_json::to_value(whipple::report::Analysis::new(&bike, &speeds, false)).unwrap();
    want["bicycle"] = json!("benchmark");
    assert_eq!(report["stable_speeds"], want["stable_speeds"]);
    assert_eq!(report["double_roots"], want["double_roots"]);
}

/// The columns the page asks for carry the points form's eigenvalues (to
/// single precision) and modes, for both models, in less than half the
/// bytes.
#[test]
fn the_sweep_in_columns_is_the_points_form_smaller() {
    let (_, _, body) = request("GET", "/api/bicycles", b"");
    let sets: Vec<Value> = serde_json::from_slice(&body).unwrap();
    let rider = sets
        .iter()
        .find(|s| s["model"] == "rider-lean")
        .expect("a leaning-rider set")
        .clone();
    for (set, order) in [(benchmark_set(), 4), (rider, 6)] {
        let speeds = json!({ "from": 0.0, "to": 10.0, "count": 1001 });
        let points = request(
            "POST",
            "/api/analyze",
            json!({ "bicycle": set, "speeds": speeds })
                .to_string()
                .as_bytes(),
        )
        .2;
        let compact = request(
            "POST",
            "/api/analyze",
            json!({ "bicycle": set, "speeds": speeds, "sweep": "columns" })
                .to_string()
                .as_bytes(),
        )
        .2;
        assert!(
            compact.len() * 2 < points.len(),
            "{} bytes in columns, {} as points",
            compact.len(),
            points.len()
        );
        let points: Value = serde_json::from_slice(&points).unwrap();
        let compact: Value = serde_json::from_slice(&compact).unwrap();
        assert_eq!(compact["report"]["sweep"], json!([]));
        assert_eq!(
            compact["report"]["stable_speeds"],
            points["report"]["stable_speeds"]
        );
        let c = &compact["columns"];
        assert_eq!(c["order"], order);
        let sweep = points["report"]["sweep"].as_array().unwrap();
        assert_eq!(c["speeds"].as_array().unwrap().len(), sweep.len());
        for (i, p) in sweep.iter().enumerate() {
            let close = |a: &Value, b: &Value| {
                let (a, b) = (a.as_f64().unwrap(), b.as_f64().unwrap());
                // Rounding to single precision and printing the shortest
                // decimal that reads back each move at most half an ulp.
                let ulp = f64::from(f32::EPSILON) * b.abs().max(1e-30);
                assert!((a - b).abs() <= ulp, "{a} {b}");
            };
            close(&c["speeds"][i], &p["speed"]);
            for k in 0..order {
                close(&c["re"][i * order + k], &p["eigenvalues"][k][0]);
                close(&c["im"][i * order + k], &p["eigenvalues"][k][1]);
                if order == 4 {
                    let m = c["modes"][i * order + k].as_u64().unwrap() as usize;
                    assert_eq!(c["mode_names"][m], p["modes"][k]);
                }
            }
        }
    }
}

#[test]
fn bad_sets_name_the_parameter_and_the_rule() {
    let mut set = benchmark_set();
    set["parameters"]["w"] = json!(0.0);
    let (status, answer) = post(
        "/api/analyze",
        &json!({ "bicycle": set, "speeds": { "from": 0.0, "to": 10.0, "count": 11 } }),
    );
    assert_eq!(status, 400);
    assert_eq!(answer["parameter"], "w");
    assert_eq!(answer["rule"], "the wheelbase must be positive, not 0");
    let (status, answer) = post(
        "/api/parse",
        &json!({ "text": "w = 1.02\nc = x\n", "name": "mine.txt" }),
    );
    assert_eq!(status, 400);
    assert_eq!(answer["line"], 2);
    assert!(
        answer["error"]
            .as_str()
            .unwrap()
            .starts_with("mine.txt:2: c: "),
        "{answer}"
    );
    // Not JSON, the wrong shape, an unknown model: refusals, not crashes.
    assert_eq!(request("POST", "/api/analyze", b"{not json").0, 400);
    assert_eq!(post("/api/analyze", &json!({ "speeds": 3 })).0, 422);
    let mut set = benchmark_set();
    set["model"] = json!("tricycle");
    let (status, answer) = post("/api/file", &json!({ "bicycle": set }));
    assert_eq!(status, 400, "{answer}");
}

#[test]
fn work_and_bodies_are_bounded() {
    let big = vec![b' '; whipple::lab::MAX_BODY + 1];
    assert_eq!(request("POST", "/api/parse", &big).0, 413);
    let set = benchmark_set();
    for (path, body) in [
        (
            "/api/analyze",
            json!({ "bicycle": set, "speeds": { "from": 0.0, "to": 10.0, "count": 1_000_000 } }),
        ),
        (
            "/api/simulate",
            json!({ "bicycle": set, "speed": 5.0, "duration": 1e6 }),
        ),
        (
            "/api/simulate",
            json!({ "bicycle": set, "speed": 5.0, "step": 1e-9 }),
        ),
        (
            "/api/handling",
            json!({ "bicycle": set, "speeds": vec![1.0; 20], "max_lean": 0.5 }),
        ),
        (
            "/api/handling",
            json!({ "bicycle": set, "speeds": [5.0], "max_lean": 0.5, "points": 100000 }),
        ),
    ] {
        let (status, answer) = post(path, &body);
        assert_eq!(status, 400, "{path}: {answer}");
        assert!(!answer["error"].as_str().unwrap().is_empty());
    }
}

#[test]
fn figures_and_files_round_trip() {
    let set = benchmark_set();
    let (status, run) = post(
        "/api/simulate",
        &json!({ "bicycle": set, "speed": 4.6, "lean_rate": 0.5, "duration": 1.0 }),
    );
    assert_eq!(status, 200, "{run}");
    assert_eq!(run["samples"].as_array().unwrap().len(), 101);
    assert_eq!(run["ending"], "completed");
    let (status, curves) = post(
        "/api/handling",
        &json!({ "bicycle": set, "speeds": [5.0], "max_lean": 0.3, "points": 6 }),
    );
    assert_eq!(status, 200, "{curves}");
    let turn = Bicycle::benchmark().steady_turn(5.0, 0.3).unwrap();
    let last = curves[0]["turns"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()
        .clone();
    assert_eq!(last["steer_torque"].as_f64(), Some(turn.steer_torque));
    let (status, sensitivity) = post("/api/sensitivity", &json!({ "bicycle": set }));
    assert_eq!(status, 200);
    assert_eq!(sensitivity["effects"].as_array().unwrap().len(), 26);
    for format in ["text", "yaml"] {
        let (status, file) = post("/api/file", &json!({ "bicycle": set, "format": format }));
        assert_eq!(status, 200);
        let text = file["text"].as_str().unwrap();
        let (status, back) = post("/api/parse", &json!({ "text": text, "name": "back" }));
        assert_eq!(status, 200, "{back}");
        assert_eq!(back["parameters"], set["parameters"], "{format}");
    }
}

#[test]
fn where_an_analysis_spends_its_time() {
    // Not a timing test (the benchmark measures): this prints the split
    // between the analysis and its JSON for a reader of the output.
    let bike = Bicycle::benchmark();
    let speeds: Vec<f64> = (0..1001).map(|k| k as f64 * 0.01).collect();
    let mut text = String::new();
    for _ in 0..5 {
        let t = std::time::Instant::now();
        let report = whipple::report::Analysis::new(&bike, &speeds, false);
        let analysis = t.elapsed();
        let t = std::time::Instant::now();
        text = serde_json::to_string(&report).unwrap();
        println!(
            "analysis {analysis:?}, JSON {:?} ({} bytes)",
            t.elapsed(),
            text.len()
        );
    }
    assert!(text.contains("\"weave_speed\""));
}
