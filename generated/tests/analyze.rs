//! The `analyze` example, run as users run it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn analyze(args: &[&str]) -> Output {
    // Examples land next to the test binaries' directory.
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().unwrap().parent().unwrap();
    let bin = dir
        .join("examples")
        .join(format!("analyze{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.exists(),
        "{} not built (cargo test builds examples)",
        bin.display()
    );
    Command::new(bin).args(args).output().unwrap()
}

fn data(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/data")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

fn scratch(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("whipple-analyze-{}-{name}", std::process::id()))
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
    // Gravity off: nothing falls over, so there is no capsize speed.
    let text = std::fs::read_to_string(data("benchmark-flat.yml"))
        .unwrap()
        .replace("g: 9.81", "g: 0.0");
    let file = scratch("nogravity.yml");
    std::fs::write(&file, text).unwrap();
    let o = analyze(&[file.to_str().unwrap(), "--json", "--speeds", "0:2:1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["capsize_speed"].is_null(), "{v}");
}

#[test]
fn plots_svg_and_png() {
    let svg = scratch("fig3.svg");
    let o = analyze(&[&data("benchmark.txt"), "--plot", svg.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("forward speed v [m/s]"));
    assert!(text.contains("v_w = 4.292") && text.contains("v_c = 6.024"));
    assert!(
        text.contains("stroke-dasharray=\"6 4\""),
        "imaginary parts dashed"
    );
    let png = scratch("fig3.png");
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
fn bad_input_is_refused_on_stderr() {
    for (args, expected) in [
        (vec![], "no parameter file"),
        (vec!["/no/such/file.txt"], "cannot read"),
        (vec!["x.txt", "--speeds", "10:0:1"], "--speeds 10:0:1"),
        (vec!["x.txt", "--bogus"], "unknown option --bogus"),
    ] {
        let o = analyze(&args);
        assert!(!o.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(o.stdout.is_empty(), "{args:?}");
    }
    let broken = scratch("broken.txt");
    std::fs::write(&broken, "w = 1.0\nmB = -3\n").unwrap();
    let o = analyze(&[broken.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("broken.txt") && err.contains("missing"),
        "{err}"
    );
}
