//! Benchmarks live in `benches/`; see BENCHMARKS.md. This library holds
//! what they share: the timing helpers ([`timing`]) and the anchors of the
//! run-time rows ([`anchors`]).

pub mod anchors;
pub mod timing;
