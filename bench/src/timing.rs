//! Timing helpers of the benchmarks: every figure is printed beside an
//! anchor measured in the same run, as a ratio (this machine is shared:
//! absolute times drift, ratios hold).

use std::hint::black_box;
use std::time::Instant;

/// Median nanoseconds per call of `f` over the pool of inputs.
pub fn per_call<T>(inputs: &[T], mut f: impl FnMut(&T)) -> f64 {
    let mut samples = Vec::new();
    for _ in 0..3 {
        for x in inputs {
            f(black_box(x));
        }
    }
    for _ in 0..11 {
        let start = Instant::now();
        let mut n = 0usize;
        while start.elapsed().as_millis() < 40 {
            for x in inputs {
                f(black_box(x));
            }
            n += inputs.len();
        }
        samples.push(start.elapsed().as_nanos() as f64 / n as f64);
    }
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// Nanoseconds per item of each case, measured in interleaved rounds (each
/// case for about 5 ms per round, 41 rounds): the median of the first
/// case's times, and for every case the median of its ratio to the first
/// in the same round, so that the machine's drift cancels.
pub fn interleaved(items: usize, cases: &mut [&mut dyn FnMut()]) -> (f64, Vec<f64>) {
    let time = |f: &mut dyn FnMut()| {
        let start = Instant::now();
        let mut n = 0usize;
        while start.elapsed().as_micros() < 5000 {
            f();
            n += items;
        }
        start.elapsed().as_nanos() as f64 / n as f64
    };
    for f in cases.iter_mut() {
        time(&mut **f);
    }
    let mut base = Vec::new();
    let mut ratios = vec![Vec::new(); cases.len()];
    for _ in 0..41 {
        let b = time(&mut *cases[0]);
        base.push(b);
        for (k, f) in cases.iter_mut().enumerate() {
            ratios[k].push(if k == 0 { 1.0 } else { time(&mut **f) / b });
        }
    }
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    (median(base), ratios.into_iter().map(median).collect())
}

/// A row whose ratio is a median of same-round ratios (see [`interleaved`]).
pub fn ratio_row(what: &str, ratio: f64, anchor_name: &str, anchor: f64, target: &str) {
    println!(
        "{what:34} {:>10}   {anchor_name:42} {:>10}   ratio {ratio:6.3}x   target {target}",
        human(ratio * anchor),
        human(anchor),
    );
}

pub fn row(what: &str, ours: f64, anchor_name: &str, anchor: f64, target: &str) {
    println!(
        "{what:34} {:>10}   {anchor_name:42} {:>10}   ratio {:6.3}x   target {target}",
        human(ours),
        human(anchor),
        ours / anchor
    );
}

pub fn human(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.1} ns")
    } else if ns < 1e6 {
        format!("{:.2} µs", ns / 1e3)
    } else if ns < 1e9 {
        format!("{:.2} ms", ns / 1e6)
    } else {
        format!("{:.2} s", ns / 1e9)
    }
}
