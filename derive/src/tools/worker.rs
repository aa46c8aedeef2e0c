//! The one thread that ever touches symbolica.
//!
//! Without a licence key symbolica allows one thread per user and aborts
//! the process when a second one uses it. Every symbolica job of this crate
//! (and of its tests) runs on this long-lived worker, so callers on any
//! thread, such as a parallel test harness, stay safe.

use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::{LazyLock, Mutex, mpsc};

type Job = Box<dyn FnOnce() + Send>;

/// The worker's stack.
const WORKER_STACK_BYTES: usize = 256 << 20;

static WORKER: LazyLock<Mutex<mpsc::Sender<Job>>> = LazyLock::new(|| {
    let (tx, rx) = mpsc::channel::<Job>();
    std::thread::Builder::new()
        .name("symbolica".into())
        // symbolica recurses over expression trees; unoptimized (the dev
        // profile), bringing the characteristic coefficients over a common
        // denominator needs more than the default 2 MiB.
        .stack_size(WORKER_STACK_BYTES)
        .spawn(move || {
            // Create every symbol in a fixed order before any job runs.
            crate::model::symbols::symbols();
            for job in rx {
                job();
            }
        })
        .expect("cannot spawn the symbolica worker thread");
    Mutex::new(tx)
});

/// Runs `f` on the symbolica worker and returns its result. A panic inside
/// `f` is propagated to the caller; the worker survives it.
pub fn sym<R: Send + 'static>(f: impl FnOnce() -> R + Send + 'static) -> R {
    let (tx, rx) = mpsc::channel();
    let job: Job = Box::new(move || {
        let _ = tx.send(catch_unwind(AssertUnwindSafe(f)));
    });
    WORKER
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .send(job)
        .expect("the symbolica worker has stopped");
    match rx.recv().expect("the symbolica worker dropped a job") {
        Ok(r) => r,
        Err(panic) => resume_unwind(panic),
    }
}
