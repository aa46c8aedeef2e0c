//! The stability analysis against a high-precision reference on 2000
//! random bicycles of wide range (tests/reference/reference.py: its own
//! random bicycles and a third transcription of Appendix A, evaluated in
//! 50-digit arithmetic with mpmath): every capsize, weave and double-root
//! speed and every stable range is found, none is spurious, and each
//! agrees to the stated relative accuracy; labels do not depend on the
//! speeds a sweep samples or their order.

use serde_json::Value;
use whipple::{Bicycle, Complex64, DoubleRootKind, Parameters, SpeedRange};

/// Relative accuracy of v_c and v_w (roots of polynomials whose
/// coefficients are accurate to a few ulps), and of the stable ranges'
/// ends (which are those speeds).
const SPEED: f64 = 1e-10;
/// Relative accuracy of v_d: a double root is a square-root singularity of
/// the eigenvalues, but v_d itself is a simple root of the discriminant.
const DOUBLE_ROOT_SPEED: f64 = 1e-7;
/// The double root s itself, relative to max(1, |s|): √ε-conditioned.
const DOUBLE_ROOT: f64 = 1e-5;
/// Eigenvalues, relative to the largest at that speed (at least 1).
const EIGENVALUE: f64 = 1e-9;

fn reference() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/reference/random-bicycles.json"
    );
    let text = std::fs::read_to_string(path).expect("the reference file");
    serde_json::from_str(&text).expect("reference JSON")
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// The parameters, from the decimal strings the reference writes (Rust's
/// `str::parse` rounds correctly, so they are the reference's doubles).
fn parameters(v: &Value) -> Parameters {
    let values = Parameters::BICYCLE_PARAMETERS_NAMES.map(|name| {
        let text = v[name]
            .as_str()
            .unwrap_or_else(|| panic!("{name}: {}", v[name]));
        text.parse::<f64>()
            .unwrap_or_else(|e| panic!("{name} = {text}: {e}"))
    });
    Parameters::from_array(values)
}

/// `e ≤ tolerance`, and false for NaN.
fn within(e: f64, tolerance: f64) -> bool {
    e <= tolerance
}

fn relative(got: f64, want: f64) -> f64 {
    if got == want {
        0.0
    } else {
        (got - want).abs() / want.abs()
    }
}

/// The worst error seen for one quantity, and where.
#[derive(Default)]
struct Worst {
    error: f64,
    at: usize,
}

impl Worst {
    fn see(&mut self, error: f64, at: usize) {
        if error > self.error || error.is_nan() {
            *self = Worst { error, at };
        }
    }
}

/// `got` and `want` as the same set of speeds: same count, each within
/// `tolerance`. Returns the worst relative error, or what differs.
fn same_speeds(got: &[f64], want: &[f64], tolerance: f64, what: &str) -> Result<f64, String> {
    if got.len() != want.len() {
        return Err(format!("{what} {got:?}, reference {want:?}"));
    }
    let mut worst = 0.0f64;
    for (g, w) in got.iter().zip(want) {
        let e = relative(*g, *w);
        if !within(e, tolerance) {
            return Err(format!("{what} {g} vs {w} ({e:.1e})"));
        }
        worst = worst.max(e);
    }
    Ok(worst)
}

#[test]
fn two_thousand_random_bicycles_against_fifty_digits() {
    let reference = reference();
    let bicycles = reference["bicycles"].as_array().expect("bicycles");
    assert!(bicycles.len() >= 2000, "{}", bicycles.len());
    let mut worst: [Worst; 5] = Default::default();
    let mut counts = [0usize; 4];
    let mut failures: Vec<String> = Vec::new();
    for (i, r) in bicycles.iter().enumerate() {
        let category = r["category"].as_str().unwrap();
        let mut fail = |what: String| failures.push(format!("bicycle {i} ({category}): {what}"));
        let p = parameters(&r["parameters"]);
        let bicycle = Bicycle::from(p);
        match bicycle.validate() {
            Ok(warnings) if warnings.is_empty() => {}
            Ok(warnings) => fail(format!("warned: {warnings:?}")),
            Err(e) => fail(format!("refused: {e}")),
        }

        let capsize = r["capsize_speed"].as_f64();
        match (bicycle.capsize_speed(), capsize) {
            (Some(got), Some(want)) => {
                let e = relative(got, want);
                if !within(e, SPEED) {
                    fail(format!("v_c {got} vs {want}"));
                }
                worst[0].see(e, i);
                counts[0] += 1;
            }
            (None, None) => {}
            (got, want) => fail(format!("v_c {got:?}, reference {want:?}")),
        }

        let want: Vec<f64> = r["weave_speeds"]
            .as_array()
            .unwrap()
            .iter()
            .map(number)
            .collect();
        match same_speeds(&bicycle.weave_speeds(), &want, SPEED, "weave speeds") {
            Ok(e) => worst[1].see(e, i),
            Err(e) => fail(e),
        }
        counts[1] += want.len();

        let want = r["double_roots"].as_array().unwrap();
        let got = bicycle.double_roots();
        let want_v: Vec<f64> = want.iter().map(|d| number(&d[0])).collect();
        let got_v: Vec<f64> = got.iter().map(|d| d.speed).collect();
        match same_speeds(&got_v, &want_v, DOUBLE_ROOT_SPEED, "double roots") {
            Ok(e) => worst[2].see(e, i),
            Err(e) => fail(e),
        }
        counts[2] += want.len();
        for (got, d) in got.iter().zip(want) {
            let (s, s_want) = (got.root, number(&d[1]));
            let e = (s - s_want).abs() / s_want.abs().max(1.0);
            if !within(e, DOUBLE_ROOT) {
                fail(format!("s = {s} vs {s_want}"));
            }
            let kind = match got.kind {
                DoubleRootKind::Merge => "merge",
                _ => "split",
            };
            if d[2].as_str() != Some(kind) {
                fail(format!(
                    "v_d = {}: {kind}, the reference {}",
                    got.speed, d[2]
                ));
            }
            worst[3].see(e, i);
        }

        let want = r["stable_speeds"].as_array().unwrap();
        let got = bicycle.stable_speeds(f64::INFINITY);
        let flat = |ranges: Vec<SpeedRange>| -> Vec<f64> {
            ranges.into_iter().flat_map(|r| [r.low, r.high]).collect()
        };
        let want: Vec<SpeedRange> = want
            .iter()
            .map(|w| SpeedRange {
                low: number(&w[0]),
                high: w[1].as_f64().unwrap_or(f64::INFINITY),
            })
            .collect();
        counts[3] += want.len();
        if let Err(e) = same_speeds(&flat(got), &flat(want), SPEED, "stable ranges") {
            fail(e);
        }

        for spectrum in r["eigenvalues"].as_array().unwrap() {
            let v = number(&spectrum["v"]);
            let want: Vec<Complex64> = spectrum["roots"]
                .as_array()
                .unwrap()
                .iter()
                .map(|z| Complex64::new(number(&z[0]), number(&z[1])))
                .collect();
            let scale = want.iter().fold(1.0f64, |m, z| m.max(z.norm()));
            let mut left = bicycle.eigenvalues(v).to_vec();
            for w in &want {
                let (k, d) = left
                    .iter()
                    .enumerate()
                    .map(|(k, z)| (k, (z - w).norm()))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .unwrap();
                let e = d / scale;
                if !within(e, EIGENVALUE) {
                    fail(format!("at v = {v}: {w} vs {} ({e:.1e})", left[k]));
                }
                worst[4].see(e, i);
                left.remove(k);
            }
        }

        // Labels from the eigenvalues alone: resampled and reversed sweeps agree.
        let top = 2.0
            * want_v
                .iter()
                .chain(&capsize)
                .fold(10.0f64, |m, &v| m.max(v));
        let fine: Vec<f64> = (0..=200).map(|k| top * k as f64 / 200.0).collect();
        let coarse: Vec<f64> = fine.iter().step_by(10).rev().copied().collect();
        let fine_sweep = bicycle.sweep(&fine);
        for (k, point) in bicycle.sweep(&coarse).iter().enumerate() {
            if point.modes != fine_sweep[200 - 10 * k].modes {
                fail(format!("labels at v = {} depend on the sweep", point.speed));
            }
        }
    }
    let names = ["v_c", "v_w", "v_d", "s at v_d", "eigenvalues"];
    for (name, w) in names.iter().zip(&worst) {
        println!("worst {name:12} {:.2e} (bicycle {})", w.error, w.at);
    }
    println!(
        "{} capsize speeds, {} weave speeds, {} double roots, {} stable ranges",
        counts[0], counts[1], counts[2], counts[3]
    );
    for f in failures.iter().take(400) {
        println!("{f}");
    }
    assert!(failures.is_empty(), "{} disagreements", failures.len());
    assert!(counts.iter().all(|&n| n > 100), "{counts:?}");
}

/// Every closed form whipple-generated emits, evaluated in f64, against
/// the same quantity in 50-digit arithmetic on the 2000 bicycles (no gyro,
/// zero and negative trail, λ near 0 and ±π/2, massless forks, toy and
/// giant scales). The yardstick is the quantity's sensitivity to its
/// parameters, Σᵢ |pᵢ ∂f/∂pᵢ| (at least |f|): the change that rounding the
/// parameters alone can make. Each formula's error is at most 1e-13 of
/// that, and exactly 0 where the quantity is identically 0 — so a formula
/// that cancels where the quantity does not (v_c² written over the
/// entries, with little gyroscopic effect) fails, while a quantity that is
/// small only because this bicycle's terms nearly cancel does not.
#[test]
fn every_emitted_closed_form_is_as_accurate_as_its_parameters_allow() {
    use whipple::closed_forms;
    const CLOSED_FORM: f64 = 1e-13;
    let reference = reference();
    let mut worst: std::collections::BTreeMap<String, (Worst, Worst)> = Default::default();
    let mut failures = Vec::new();
    for (i, r) in reference["bicycles"].as_array().unwrap().iter().enumerate() {
        let p = parameters(&r["parameters"]);
        let f = &r["closed_forms"];
        // (value, sensitivity) of the reference against the f64 value.
        let mut compare = |name: String, got: f64, want: &Value| {
            let (value, sensitivity) = (number(&want[0]), number(&want[1]));
            let yardstick = value.abs().max(sensitivity);
            let error = (got - value).abs();
            let e = if yardstick == 0.0 {
                if got == 0.0 { 0.0 } else { f64::INFINITY }
            } else {
                error / yardstick
            };
            if !within(e, CLOSED_FORM) {
                failures.push(format!(
                    "bicycle {i}: {name} = {got:e}, reference {value:e} ± {sensitivity:.1e} ({e:.1e})"
                ));
            }
            let w = worst.entry(name).or_default();
            w.0.see(e, i);
            w.1.see(if value == 0.0 { e } else { error / value.abs() }, i);
        };
        let entries = closed_forms::canonical(&p);
        for (k, want) in f["entries"].as_array().unwrap().iter().enumerate() {
            let name = whipple_tests::ENTRY_NAMES[k / 4][k % 4].to_string();
            compare(name, entries[k / 4][k % 4], want);
        }
        let a = closed_forms::characteristic(&p);
        let mut listed = [[false; 5]; 5];
        for c in f["characteristic"].as_array().unwrap() {
            let (k, j) = (
                c[0].as_u64().unwrap() as usize,
                c[1].as_u64().unwrap() as usize,
            );
            listed[k][j] = true;
            compare(
                format!("a_{k}{j}"),
                a[k][j],
                &serde_json::json!([c[2], c[3]]),
            );
        }
        for (k, row) in listed.iter().enumerate() {
            for (j, &seen) in row.iter().enumerate() {
                if !seen {
                    // Identically 0: must be exactly 0.
                    compare(format!("a_{k}{j}"), a[k][j], &serde_json::json!([0.0, 0.0]));
                }
            }
        }
        compare(
            "(5.2) forward inertia".into(),
            closed_forms::forward_inertia(&p),
            &f["forward_inertia"],
        );
        let v2 = closed_forms::capsize_speed_squared(&p);
        let want = &f["capsize_speed_squared"];
        if want[0].is_null() {
            if !v2.is_nan() {
                failures.push(format!(
                    "bicycle {i}: v_c² = {v2}, reference: none (a02 = 0)"
                ));
            }
        } else {
            compare("v_c²".into(), v2, want);
        }
    }
    println!(
        "{:24} {:>22} {:>22}",
        "", "error / sensitivity", "error / value"
    );
    for (name, (w, plain)) in &worst {
        println!(
            "{name:24} {:>12.2e} (#{:4}) {:>12.2e} (#{:4})",
            w.error, w.at, plain.error, plain.at
        );
    }
    for f in failures.iter().take(60) {
        println!("{f}");
    }
    assert!(failures.is_empty(), "{} closed forms off", failures.len());
}
