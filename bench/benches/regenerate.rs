//! Whole-program figures, each beside its anchor measured in the same run:
//! regeneration by `derive` against SymPy doing the same derivation,
//! `derive verify` (first-principles derivation and exact proof) against
//! SymPy's Kane's-method bicycle, BicycleParameters against the generated code, and a clean build of
//! `whipple-generated`. Run after building the derive binaries it times
//! (the dev one is what `cargo run -p derive` runs; the release one is the
//! fast path, with symbolica optimized):
//!
//! ```text
//! cargo build -p derive && cargo build --release -p derive
//! cargo bench -p whipple-bench --bench regenerate
//! ```

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use whipple::{Bicycle, Parameters};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root().join("target"), PathBuf::from)
}

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// Seconds per call of `f`, median of 7 batches of `n`.
fn per_call(n: usize, mut f: impl FnMut()) -> f64 {
    median(
        (0..7)
            .map(|_| {
                let start = Instant::now();
                for _ in 0..n {
                    f();
                }
                start.elapsed().as_secs_f64() / n as f64
            })
            .collect(),
    )
}

fn python(script: &str) -> Result<String, String> {
    // A fixed hash seed: with some seeds SymPy's `simplify` takes another
    // path and minutes longer (seen once, more than 15 minutes instead of
    // 30 s), so the anchor is measured on the same path every run.
    let out = Command::new("python3")
        .env("PYTHONHASHSEED", "0")
        .arg(root().join("bench/python").join(script))
        .output()
        .map_err(|e| format!("cannot run python3: {e}"))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr)
            .lines()
            .last()
            .unwrap_or("failed")
            .to_string());
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The number under `key` of the JSON object a Python anchor prints.
fn json_number(text: &str, key: &str) -> Option<f64> {
    serde_json::from_str::<serde_json::Value>(text).ok()?[key].as_f64()
}

/// The wall time a Python anchor prints on its last line.
fn python_seconds(script: &str) -> Result<f64, String> {
    let text = python(script)?;
    text.lines()
        .last()
        .and_then(|l| l.parse().ok())
        .ok_or_else(|| format!("{script} printed no time: {text}"))
}

/// Median wall time of 5 runs of the derive binary with `args`.
fn time_derive(derive: &Path, args: &[&std::ffi::OsStr]) -> f64 {
    median(
        (0..5)
            .map(|_| {
                let start = Instant::now();
                let out = Command::new(derive)
                    .args(args)
                    .env("SYMBOLICA_HIDE_BANNER", "1")
                    .output()
                    .expect("run derive");
                assert!(out.status.success(), "derive {args:?} failed");
                start.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

fn main() {
    println!("whipple whole-program benchmarks\n");
    let binaries = derive_binaries();
    let regenerate = regeneration(&binaries);
    verification(&binaries, &regenerate);
    bicycleparameters();
    clean_build();
}

/// The derive binaries built: the one `cargo run -p derive` runs (dev
/// profile, symbolica unoptimized for a quick first build) and the fast
/// path `cargo run --release -p derive`.
fn derive_binaries() -> Vec<(&'static str, PathBuf)> {
    [
        ("dev profile, `cargo run -p derive`", "debug"),
        (
            "release profile, `cargo run --release -p derive`",
            "release",
        ),
    ]
    .into_iter()
    .map(|(what, dir)| {
        let exe = format!("derive{}", std::env::consts::EXE_SUFFIX);
        (what, target_dir().join(dir).join(exe))
    })
    .filter(|(what, path)| {
        let built = path.exists();
        if !built {
            println!(
                "derive ({what}): {} missing; build it first",
                path.display()
            );
        }
        built
    })
    .collect()
}

/// Section 1: full regeneration, build excluded, against SymPy's same derivation.
fn regeneration(binaries: &[(&'static str, PathBuf)]) -> Vec<(&'static str, f64)> {
    let regenerate: Vec<(&'static str, f64)> = binaries
        .iter()
        .map(|(what, derive)| {
            let out = tempfile::tempdir().expect("a temporary directory");
            let s = time_derive(derive, &["--out-dir".as_ref(), out.path().as_os_str()]);
            println!("derive ({what}): full regeneration in {s:.3} s (median of 5; target ≤ 0.1 s in release)");
            (*what, s)
        })
        .collect();
    match python_seconds("sympy_appendix_b.py") {
        Ok(sympy) => {
            println!(
                "SymPy, same Appendix-B derivation, simplification, C and LaTeX printing: {sympy:.2} s"
            );
            for (what, d) in &regenerate {
                println!(
                    "  derive ({what}) is {:.0}x faster than SymPy (target ≥ 200x)",
                    sympy / d
                );
            }
        }
        Err(e) => println!("SymPy not run ({e}); `pip install sympy` to measure the anchor"),
    }
    regenerate
}

/// Section 2: the first-principles derivation and proof, against SymPy's
/// own Kane's-method bicycle.
fn verification(binaries: &[(&'static str, PathBuf)], regenerate: &[(&'static str, f64)]) {
    let verify: Vec<(&str, f64)> = binaries
        .iter()
        .map(|(what, derive)| {
            let s = time_derive(derive, &["verify".as_ref()]);
            println!(
                "\nderive verify ({what}; three derivations and every exact check): {s:.3} s (median of 5; target ≤ 1 s in release, ≤ 5 s in the dev profile)"
            );
            (*what, s)
        })
        .collect();
    // The nonlinear equations alone: derived from the four bodies and
    // lowered to programs, as `derive verify` times it; emitted with every
    // other file in the full regeneration above.
    let nonlinear: Vec<(&str, f64)> = binaries
        .iter()
        .filter_map(|(what, derive)| {
            let out = Command::new(derive)
                .arg("verify")
                .env("SYMBOLICA_HIDE_BANNER", "1")
                .output()
                .expect("run derive verify");
            let text = String::from_utf8_lossy(&out.stdout);
            let s: f64 = text
                .split("nonlinear ")
                .last()?
                .split(' ')
                .next()?
                .parse()
                .ok()?;
            let full = regenerate.iter().find(|(w, _)| w == what).map(|r| r.1)?;
            println!(
                "nonlinear equations ({what}): derived and lowered in {s:.3} s; with every file emitted (full regeneration) {full:.3} s (target ≤ 2 s in release)"
            );
            Some((*what, full))
        })
        .collect();
    match python_seconds("sympy_kane3.py") {
        Ok(sympy) => {
            println!("SymPy test_kane3.test_bicycle (Kane's method, linearized): {sympy:.1} s");
            for (what, v) in &verify {
                println!("  derive verify ({what}) is {:.0}x faster", sympy / v);
            }
            for (what, v) in &nonlinear {
                println!(
                    "  the nonlinear equations, closed forms emitted ({what}), are {:.0}x faster than SymPy's Kane's method (numbers only)",
                    sympy / v
                );
            }
        }
        Err(e) => println!("SymPy test_kane3 not run ({e}); `pip install sympy` to measure it"),
    }
}

/// Section 3: BicycleParameters on the same work.
fn bicycleparameters() {
    let p = Parameters::benchmark();
    let canonical = per_call(200_000, || {
        black_box(black_box(&p).canonical());
    });
    let speeds: Vec<f64> = (0..=100).map(|i| i as f64 * 0.1).collect();
    let bicycle = Bicycle::from(p);
    let eig = per_call(2_000, || {
        for &v in &speeds {
            black_box(black_box(&bicycle).eigenvalues(v));
        }
    }) / speeds.len() as f64;
    match python("bicycleparameters_bench.py") {
        Ok(text) => {
            let bp_canonical = json_number(&text, "canonical_s").expect("canonical_s");
            let bp_eig =
                json_number(&text, "eigenvalues_per_speed_s").expect("eigenvalues_per_speed_s");
            println!(
                "\nBicycleParameters benchmark_par_to_canonical: {:.2} µs; whipple canonical(): {:.1} ns ({:.0}x faster)",
                bp_canonical * 1e6,
                canonical * 1e9,
                bp_canonical / canonical
            );
            println!(
                "BicycleParameters eigenvalue sweep, per speed: {:.2} µs; whipple eigenvalues(): {:.1} ns ({:.0}x faster)",
                bp_eig * 1e6,
                eig * 1e9,
                bp_eig / eig
            );
        }
        Err(e) => println!(
            "\nBicycleParameters not run ({e}); `pip install bicycleparameters` to compare"
        ),
    }
}

/// Section 4: a clean build of the crate users depend on, in a fresh
/// target dir.
fn clean_build() {
    let fresh = tempfile::tempdir().expect("a temporary directory");
    let start = Instant::now();
    let status = Command::new(env!("CARGO"))
        .args([
            "build",
            "--offline",
            "-p",
            "whipple-generated",
            "--target-dir",
        ])
        .arg(fresh.path())
        .current_dir(root())
        .status()
        .expect("run cargo");
    let build = start.elapsed().as_secs_f64();
    if status.success() {
        println!(
            "\nclean build of whipple-generated (dev profile, fresh target dir): {build:.1} s (target ≤ 30 s)"
        );
    } else {
        println!("\nclean build of whipple-generated failed");
    }
}
