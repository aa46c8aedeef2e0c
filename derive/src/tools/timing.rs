//! Where regeneration spends its time: `cargo run -p derive -- --timings`
//! prints each phase's wall time to stderr.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

static ENABLED: AtomicBool = AtomicBool::new(false);
static PHASES: Mutex<Vec<(&'static str, Duration)>> = Mutex::new(Vec::new());

/// Records the phases from now on.
pub fn enable() {
    ENABLED.store(true, Ordering::Relaxed);
}

/// Runs `f`, recording its wall time under `name` when timings are on.
pub fn phase<R>(name: &'static str, f: impl FnOnce() -> R) -> R {
    let start = Instant::now();
    let r = f();
    since(name, start);
    r
}

/// Records the wall time since `start` under `name` when timings are on
/// (for a phase that is not one closure).
pub fn since(name: &'static str, start: Instant) {
    if ENABLED.load(Ordering::Relaxed) {
        PHASES
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push((name, start.elapsed()));
    }
}

/// The phases recorded, one line each in the order they first ended, a
/// phase that ran several times summed (with the count).
pub fn report() -> String {
    let phases = PHASES.lock().unwrap_or_else(|e| e.into_inner());
    let mut total: Vec<(&'static str, Duration, usize)> = Vec::new();
    for &(name, d) in phases.iter() {
        match total.iter_mut().find(|(n, _, _)| *n == name) {
            Some((_, sum, count)) => {
                *sum += d;
                *count += 1;
            }
            None => total.push((name, d, 1)),
        }
    }
    total
        .iter()
        .map(|(name, d, count)| {
            let times = if *count > 1 {
                format!(" ({count} times)")
            } else {
                String::new()
            };
            format!("{:>9.1} ms  {name}{times}\n", d.as_secs_f64() * 1e3)
        })
        .collect()
}
