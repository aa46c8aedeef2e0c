//! Empty: derive has a build script only so that its build-dependencies
//! (the host-side feature pins in Cargo.toml) take part in every build.

fn main() {}
