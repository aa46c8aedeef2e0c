//! The `whipple` command, run as users run it.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use tempfile::TempDir;

fn whipple(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_whipple"))
        .args(args)
        .output()
        .expect("run whipple")
}

/// `whipple analyze ARGS`.
fn analyze(args: &[&str]) -> Output {
    let mut all = vec!["analyze"];
    all.extend_from_slice(args);
    whipple(&all)
}

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

/// A scratch directory, removed when the test ends.
fn scratch() -> TempDir {
    tempfile::tempdir().expect("a temporary directory")
}

fn path(dir: &TempDir, name: &str) -> PathBuf {
    dir.path().join(name)
}

#[test]
fn plain_output_has_critical_speeds_and_modes() {
    let o = analyze(&[&data("benchmark.txt"), "--speeds", "0:10:1"]);
    assert!(o.status.success());
    let out = String::from_utf8(o.stdout).unwrap();
    println!("{out}");
    assert!(out.contains("v_w = 4.292382536341 m/s"), "{out}");
    assert!(out.contains("v_c = 6.024262015388 m/s"), "{out}");
    assert!(out.contains("v_d = 0.684283078892 m/s"), "{out}");
    assert!(
        out.contains("4.292382536341 < v < 6.024262015388 m/s"),
        "{out}"
    );
    assert_eq!(out.lines().filter(|l| l.contains("castering")).count(), 11);
}

#[test]
fn json_output() {
    let o = analyze(&[
        &data("benchmark-nested.yml"),
        "--speeds",
        "0:10:0.5",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["weave_speed"].as_f64().unwrap() - 4.29238253634110).abs() < 1e-12);
    assert!((v["capsize_speed"].as_f64().unwrap() - 6.02426201538837).abs() < 1e-12);
    assert_eq!(v["stable_speeds"].as_array().unwrap().len(), 1);
    assert_eq!(v["parameters"]["w"].as_f64(), Some(1.02));
    let sweep = v["sweep"].as_array().unwrap();
    assert_eq!(sweep.len(), 21);
    assert_eq!(sweep[0]["v"].as_f64(), Some(0.0));
    let modes: Vec<&str> = sweep[0]["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_str().unwrap())
        .collect();
    assert_eq!(modes, ["castering", "capsize", "capsize", "castering"]);
    let first = &sweep[0]["eigenvalues"][0];
    assert!((first[0].as_f64().unwrap() + 5.53094371765393).abs() < 1e-12);
    assert_eq!(first[1].as_f64(), Some(0.0));
}

#[test]
fn json_nulls_where_a_speed_does_not_exist() {
    // No gyroscopic effect (wheels with no spin inertia): a0 does not
    // depend on the speed, so there is no capsize speed.
    let text = std::fs::read_to_string(data("benchmark-flat.yml"))
        .unwrap()
        .replace("IRyy: 0.12", "IRyy: 0")
        .replace("IFyy: 0.28", "IFyy: 0");
    let dir = scratch();
    let file = path(&dir, "nogyro.yml");
    std::fs::write(&file, text).unwrap();
    let o = analyze(&[file.to_str().unwrap(), "--json", "--speeds", "0:2:1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["capsize_speed"].is_null(), "{v}");
}

#[test]
fn plots_svg_and_png() {
    let dir = scratch();
    let svg = path(&dir, "fig3.svg");
    let o = analyze(&[&data("benchmark.txt"), "--plot", svg.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("forward speed v [m/s]"));
    assert!(text.contains("v_w = 4.292") && text.contains("v_c = 6.024"));
    for mode in ["weave", "capsize", "castering", "self-stable"] {
        assert!(text.contains(mode), "the legend names {mode}");
    }
    let png = path(&dir, "fig3.png");
    let o = analyze(&[
        &data("benchmark.txt"),
        "--plot",
        png.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 10_000);
}

#[test]
fn usage_errors_exit_2_and_bad_files_exit_1() {
    for (args, expected) in [
        (vec![], "FILE"),
        (vec!["x.txt", "--speeds", "10:0:1"], "START:STOP:STEP"),
        (vec!["x.txt", "--bogus"], "--bogus"),
        (vec!["x.txt", "--speeds", "0:10:inf"], "START:STOP:STEP"),
        (vec!["x.txt", "--speeds", "nan:10:1"], "START:STOP:STEP"),
        (vec!["x.txt", "--plot", "out.jpg"], ".svg or .png"),
    ] {
        let o = analyze(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}");
    }
    let o = analyze(&["/no/such/file.txt"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("/no/such/file.txt: cannot read"), "{err}");
    let dir = scratch();
    let broken = path(&dir, "broken.txt");
    std::fs::write(&broken, "w = 1.0\nmB = -3\n").unwrap();
    let o = analyze(&[broken.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        err.contains("broken.txt") && err.contains("missing"),
        "{err}"
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn a_plot_that_cannot_be_written_leaves_nothing_behind() {
    let dir = scratch();
    let target = path(&dir, "no-such-dir/fig.svg");
    let o = analyze(&[
        &data("benchmark.txt"),
        "--json",
        "--plot",
        target.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("fig.svg: cannot write"), "{err}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn help_and_version() {
    for args in [
        vec!["--help"],
        vec!["analyze", "--help"],
        vec!["help", "analyze"],
    ] {
        let o = whipple(&args);
        assert_eq!(o.status.code(), Some(0), "{args:?}");
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(out.contains("Usage: whipple"), "{args:?}: {out}");
    }
    let out = String::from_utf8(whipple(&["analyze", "--help"]).stdout).unwrap();
    for flag in ["--speeds", "--json", "--plot"] {
        assert!(out.contains(flag), "{out}");
    }
    let o = whipple(&["--version"]);
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        format!("whipple {}", env!("CARGO_PKG_VERSION"))
    );
    assert_eq!(
        whipple(&[]).status.code(),
        Some(2),
        "a subcommand is required"
    );
}

#[test]
fn a_closed_pipe_is_not_an_error() {
    // `whipple analyze FILE | head -1`: the reader leaves after one line.
    let mut child = Command::new(env!("CARGO_BIN_EXE_whipple"))
        .args(["analyze", &data("benchmark.txt"), "--speeds", "0:10:0.0001"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run whipple");
    let mut first = [0u8; 64];
    let mut stdout = child.stdout.take().unwrap();
    stdout.read_exact(&mut first).unwrap();
    drop(stdout);
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{:?}", o.status);
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn json_for_every_bicycle_file() {
    for name in [
        "benchmark.txt",
        "benchmark-flat.yml",
        "benchmark-nested.yml",
        "pista.yml",
    ] {
        let o = analyze(&[&data(name), "--json", "--speeds", "0:10:1"]);
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
        assert_eq!(
            keys,
            [
                "capsize_speed",
                "double_root_speeds",
                "parameters",
                "stable_speeds",
                "sweep",
                "transfer_zeros",
                "uncontrollable_speeds",
                "weave_speed",
                "weave_speeds"
            ],
            "{name}"
        );
        assert_eq!(v["parameters"].as_object().unwrap().len(), 26, "{name}");
    }
}

#[test]
fn warnings_go_to_stderr_and_no_validate_waives_the_rules() {
    // Measurement noise: analysed, with a warning on stderr.
    let o = analyze(&[&data("bicycleparameters/BrowserBenchmark.txt")]);
    assert!(o.status.success());
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.starts_with("whipple: warning: ") && err.contains("IByy") && err.contains("2.33 %"),
        "{err}"
    );
    // A real violation: refused, then analysed with --no-validate.
    let file = data("bicycleparameters/benchmark-realizedopttwo.yml");
    let o = analyze(&[&file]);
    assert_eq!(o.status.code(), Some(1));
    let o = analyze(&[&file, "--no-validate"]);
    assert!(o.status.success());
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("warning") && err.contains("IRyy"), "{err}");
    assert!(String::from_utf8(o.stdout).unwrap().contains("weave speed"));
}

#[test]
fn a_range_stable_at_every_higher_speed_is_reported_as_unbounded() {
    // Stable for every v above 2.7464 m/s: the end of the examined speeds
    // (5 m/s) is not a boundary, and JSON says `null`.
    let file = data("stable-above.yml");
    let o = analyze(&[&file, "--speeds", "0:5:0.5"]);
    assert!(o.status.success());
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(
        out.contains("self-stable    v > 2.746355009265 m/s (at every higher speed)"),
        "{out}"
    );
    assert!(
        out.contains("weave crossing v   = 2.746355009265 m/s"),
        "{out}"
    );
    assert!(!out.contains("< v < 5"), "{out}");
    let o = analyze(&[&file, "--speeds", "0:5:0.5", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let range = &v["stable_speeds"][0];
    assert!(
        (range[0].as_f64().unwrap() - 2.746355009265).abs() < 1e-9,
        "{v}"
    );
    assert!(range[1].is_null(), "{v}");
    assert_eq!(v["weave_speeds"].as_array().unwrap().len(), 2, "{v}");
    // The benchmark's range is bounded whatever the examined speeds.
    let o = analyze(&[&data("benchmark.txt"), "--speeds", "0:5:0.5"]);
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(
        out.contains("4.292382536341 < v < 6.024262015388 m/s"),
        "{out}"
    );
}

#[test]
fn bode_json_table_and_plot() {
    let bench = data("benchmark.txt");
    let o = whipple(&[
        "bode",
        &bench,
        "--input",
        "steer",
        "--output",
        "lean",
        "--speed",
        "5",
        "--speed",
        "6.5",
        "--omega",
        "0.1:10:50",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        (v["input"].as_str(), v["output"].as_str()),
        (Some("steer"), Some("lean"))
    );
    let curves = v["curves"].as_array().unwrap();
    assert_eq!(curves.len(), 2);
    let bike = whipple::Bicycle::benchmark();
    for (curve, speed) in curves.iter().zip([5.0, 6.5]) {
        assert_eq!(curve["speed"].as_f64(), Some(speed));
        let omega: Vec<f64> = curve["omega"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(omega.len(), 50);
        assert_eq!((omega[0], omega[49]), (0.1, 10.0));
        let want =
            bike.frequency_response(whipple::Input::Steer, whipple::Output::Lean, speed, &omega);
        // JSON numbers (ω among them) read back to within an ulp.
        for (k, m) in curve["magnitude_db"].as_array().unwrap().iter().enumerate() {
            let (got, want) = (m.as_f64().unwrap(), want.magnitude_db[k]);
            assert!(
                (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{got} vs {want}"
            );
        }
        assert_eq!(curve["phase_deg"].as_array().unwrap().len(), 50);
    }
    let dir = scratch();
    for name in ["bode.svg", "bode.png"] {
        let out = path(&dir, name);
        let o = whipple(&[
            "bode",
            &bench,
            "--speed",
            "4",
            "--plot",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let bytes = std::fs::read(&out).unwrap();
        assert!(bytes.len() > 1000, "{name}");
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("steer torque → lean") && text.contains("zeros"),
            "{text}"
        );
    }
}

#[test]
fn bode_usage_errors_exit_2_with_a_message() {
    let bench = data("benchmark.txt");
    for (args, says) in [
        (
            vec!["--speed", "5", "--input", "roll"],
            "neither `lean` nor `steer`",
        ),
        (
            vec!["--speed", "5", "--output", "yaw"],
            "neither `lean` nor `steer`",
        ),
        (vec!["--speed", "5", "--omega", "0:10:5"], "0 < LO < HI"),
        (vec!["--speed", "5", "--omega=-1:10:5"], "0 < LO < HI"),
        (vec!["--speed", "5", "--omega", "10:1:5"], "0 < LO < HI"),
        (vec!["--speed", "5", "--omega", "1:10:1"], "2 ≤ N"),
        (vec!["--speed", "5", "--omega", "1:10"], "LO:HI:N"),
        (vec!["--speed", "nan"], "finite speed"),
        (vec!["--speed=-2"], "finite speed"),
        (vec![], "--speed"),
    ] {
        let mut all = vec!["bode", bench.as_str()];
        all.extend(args.iter().copied());
        let o = whipple(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn analyze_reports_zeros_and_uncontrollable_speeds() {
    let o = analyze(&[&data("benchmark.txt"), "--speeds", "0:4:2", "--json"]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let speeds = v["uncontrollable_speeds"].as_array().unwrap();
    let bike = whipple::Bicycle::benchmark();
    let want = bike.uncontrollable_speeds().unwrap();
    assert_eq!(speeds.len(), want.len());
    assert!(!want.is_empty());
    let zeros = v["transfer_zeros"].as_array().unwrap();
    assert_eq!(zeros.len(), 3);
    let at_2 = &zeros[1];
    assert_eq!(at_2["v"].as_f64(), Some(2.0));
    let z = bike.zeros(whipple::Input::Steer, whipple::Output::Lean, 2.0);
    let got = at_2["steer->lean"][0][0].as_f64().unwrap();
    assert!(
        (got - z[0].re).abs() <= 1e-15 * z[0].re.abs(),
        "{got} vs {}",
        z[0].re
    );
    let o = analyze(&[&data("benchmark.txt"), "--speeds", "0:4:2"]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("uncontrollable v = ") && text.contains("zeros of steer torque -> lean"),
        "{text}"
    );
}

#[test]
fn sensitivity_json_report_and_tornado() {
    let file = data("bicycleparameters/BrowserBenchmark.txt");
    let o = whipple(&["sensitivity", &file, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["weave_speed"].as_f64().unwrap() - 4.1953756).abs() < 1e-6);
    for speed in ["weave_speed", "capsize_speed"] {
        let g = v["gradients"][speed].as_object().expect("a gradient");
        assert_eq!(g.len(), 26);
        for f in whipple::Parameters::FIELDS {
            assert!(g[f].is_f64(), "{speed}: {f}");
        }
        assert!(v["uncertainty"][speed].as_f64().unwrap() > 0.0);
    }
    // The benchmark file has no uncertainties: σ is absent, not zero.
    let o = whipple(&["sensitivity", &data("benchmark-nested.yml"), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["uncertainty"]["weave_speed"].is_null(), "{v}");
    let o = whipple(&["sensitivity", &data("benchmark-nested.yml")]);
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(
        out.contains("σ absent (the file gives no uncertainties)"),
        "{out}"
    );
    // Sorted by the effect of a 1 % change: w first for Browser.
    let o = whipple(&["sensitivity", &file, "--monte-carlo", "2000"]);
    let out = String::from_utf8(o.stdout).unwrap();
    let first = out
        .lines()
        .skip_while(|l| !l.contains("∂v_w/∂p"))
        .nth(1)
        .unwrap();
    assert!(first.trim_start().starts_with("w "), "{out}");
    assert!(out.contains("the first-order σ holds"), "{out}");
    let dir = scratch();
    let svg = path(&dir, "tornado.svg");
    let o = whipple(&["sensitivity", &file, "--plot", svg.to_str().unwrap()]);
    assert!(o.status.success());
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("x_h") && text.contains("capsize speed v_c"));
}

#[test]
fn design_writes_a_wider_bicycle_in_the_input_format() {
    let dir = scratch();
    let input = path(&dir, "browser.txt");
    std::fs::copy(data("bicycleparameters/BrowserBenchmark.txt"), &input).unwrap();
    let output = path(&dir, "wider.txt");
    let o = whipple(&[
        "design",
        input.to_str().unwrap(),
        "--vary",
        "c=0.0:0.15",
        "--vary",
        "lam=0.2:0.45",
        "--vary",
        "x_h=0.7:1.0",
        "--output",
        output.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        v["after"].as_f64().unwrap() > v["before"].as_f64().unwrap() + 1.0,
        "{v}"
    );
    // The written file keeps its format (uncertainties included) and reads
    // back, through `whipple analyze`, with the wider range.
    let text = std::fs::read_to_string(&output).unwrap();
    assert!(
        text.contains("IBxx = 0.52962890621+/-0.00247550148476"),
        "{text}"
    );
    let o = analyze(&[output.to_str().unwrap(), "--json", "--no-validate"]);
    assert!(o.status.success());
    let a: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let ranges = a["stable_speeds"].as_array().unwrap();
    let width: f64 = ranges
        .iter()
        .map(|r| r[1].as_f64().unwrap_or(10.0).min(10.0) - r[0].as_f64().unwrap().min(10.0))
        .sum();
    assert!((width - v["after"].as_f64().unwrap()).abs() < 1e-9, "{a}");
}

#[test]
fn design_refuses_bad_requests_with_a_message() {
    let file = data("benchmark.txt");
    let dir = scratch();
    let out = path(&dir, "out.txt");
    let run = |vary: &str| {
        whipple(&[
            "design",
            &file,
            "--vary",
            vary,
            "--output",
            out.to_str().unwrap(),
        ])
    };
    let o = run("trail=0:1");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`trail` is not a parameter"));
    let o = run("c=0.2:0.1");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("LO must be below HI"));
    let o = run("mH=-1:5");
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("m_h = -1 (a bound) breaks the physical rules"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written");
}

#[test]
fn design_finds_a_self_stable_bicycle_without_gyroscopic_effect_or_positive_trail() {
    // BicycleParameters' two-mass skate with 1 mm massless wheels: no
    // gyroscopic effect; trail held negative by the bounds.
    let dir = scratch();
    let input = path(&dir, "skate.txt");
    let text = std::fs::read_to_string(data("bicycleparameters/TmsBenchmark.txt"))
        .unwrap()
        .replace("rR = 0.0", "rR = 0.001")
        .replace("rF = 0.0", "rF = 0.001");
    std::fs::write(&input, text).unwrap();
    let output = path(&dir, "skate-negative-trail.txt");
    let o = whipple(&[
        "design",
        input.to_str().unwrap(),
        "--vary",
        "c=-0.1:-0.01",
        "--vary",
        "lam=-0.2:0.4",
        "--vary",
        "xH=0.8:1.3",
        "--vary",
        "zH=-0.6:-0.05",
        "--vary",
        "mH=0.2:5",
        "--output",
        output.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    println!("{}", String::from_utf8_lossy(&o.stdout));
    let o = analyze(&[output.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let a: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let c = a["parameters"]["c"].as_f64().unwrap();
    assert!(c < 0.0);
    assert_eq!(a["parameters"]["i_ryy"].as_f64(), Some(0.0));
    assert_eq!(a["parameters"]["i_fyy"].as_f64(), Some(0.0));
    assert!(!a["stable_speeds"].as_array().unwrap().is_empty(), "{a}");
}

#[test]
fn simulate_json_table_and_figure_4() {
    let dir = scratch();
    let png = path(&dir, "figure4.png");
    let o = whipple(&[
        "simulate",
        &data("benchmark.txt"),
        "--speed",
        "4.6",
        "--lean-rate",
        "0.5",
        "--json",
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["parameters"]["w"], 1.02);
    let samples = v["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 501);
    for key in [
        "t",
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
        "v",
        "energy",
    ] {
        assert!(samples[250][key].is_f64(), "{key}");
    }
    assert_eq!(samples[0]["phi_dot"], 0.5);
    assert_eq!(samples[0]["v"], 4.6);
    let last = &samples[500];
    assert!((last["t"].as_f64().unwrap() - 5.0).abs() < 1e-12);
    let dv = last["v"].as_f64().unwrap() - 4.6;
    assert!((dv - 0.022).abs() < 0.002, "{dv}");
    let r_r = v["parameters"]["r_r"].as_f64().unwrap();
    let v_end = -last["theta_r_dot"].as_f64().unwrap() * r_r;
    assert!((last["v"].as_f64().unwrap() - v_end).abs() < 1e-14);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");

    // The table, at a coarser step.
    let o = whipple(&[
        "simulate",
        &data("benchmark.txt"),
        "--lean-rate",
        "0.5",
        "--step",
        "0.5",
    ]);
    assert!(o.status.success());
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(
        out.contains("start          v = 5 m/s"),
        "the file's speed: {out}"
    );
    assert!(out.contains("energy drift"), "{out}");
    assert_eq!(
        out.lines().filter(|l| l.starts_with("   ")).count(),
        12,
        "{out}"
    );
}

#[test]
fn simulate_refuses_impossible_starts_and_bad_numbers() {
    // No pitch puts the front wheel on the ground: the bicycle lies down.
    let o = whipple(&["simulate", &data("benchmark.txt"), "--lean", "1.6"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.contains("benchmark.txt") && err.contains("on the ground"),
        "{err}"
    );
    for (flag, value) in [
        ("--lean-rate", "nan"),
        ("--steer-rate", "inf"),
        ("--lean", "-inf"),
        ("--speed", "NaN"),
        ("--duration", "-1"),
        ("--step", "0"),
        ("--steer-torque", "nan"),
        ("--hub-torque", "-inf"),
    ] {
        let o = whipple(&["simulate", &data("benchmark.txt"), flag, value]);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}");
        let err = String::from_utf8(o.stderr).unwrap();
        assert!(err.contains(flag) && err.contains("finite"), "{err}");
    }
    // A steer torque steers.
    let o = whipple(&[
        "simulate",
        &data("benchmark.txt"),
        "--steer-torque",
        "1",
        "--duration",
        "0.5",
        "--json",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["samples"][50]["delta"].as_f64().unwrap() > 0.0);
    // A fall is reported, not an error.
    let o = whipple(&[
        "simulate",
        &data("benchmark.txt"),
        "--speed",
        "1",
        "--lean-rate",
        "0.5",
        "--duration",
        "10",
    ]);
    assert!(o.status.success());
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(
        out.contains("stopped") || out.contains("fell over"),
        "{out}"
    );
    // The skate has no wheels to roll on.
    let o = whipple(&[
        "simulate",
        &data("bicycleparameters/TmsBenchmark.txt"),
        "--no-validate",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.contains("r_R"), "{err}");
}
