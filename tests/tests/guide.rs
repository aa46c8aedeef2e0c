//! The Rust examples of the README and of the guide (`docs/*.md`),
//! compiled and run as written (the build script turns each into a test):
//! from the repository's root, where they name files as
//! `whipple/tests/data/…`.

/// Runs from the repository's root (every test sets the same directory).
fn from_the_root() {
    std::env::set_current_dir(whipple_tests::workspace_root()).expect("the repository");
}

include!(concat!(env!("OUT_DIR"), "/guide.rs"));
