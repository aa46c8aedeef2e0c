//! How a long computation tells its caller how far it has come: the
//! command draws a progress bar on stderr from it; a library user may
//! ignore it (`&()`), count, or draw their own.

/// Told how far a long computation has come. It may be called from
/// several threads at once.
pub trait Progress: Sync {
    /// The work has `total` units (samples, seconds of simulated time in
    /// milliseconds, …).
    fn start(&self, total: u64);
    /// `units` more are done.
    fn advance(&self, units: u64);
}

/// No progress shown.
impl Progress for () {
    fn start(&self, _total: u64) {}
    fn advance(&self, _units: u64) {}
}
