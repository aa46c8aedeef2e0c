//! The C header where people use it: Python through ctypes
//! (`examples/python/whipple_ctypes.py`) and the guide's C program, each
//! built from the generated C and checked against (6.1)–(6.4) of the paper.
//! The Octave MEX gateway, which links the analysis too, is tested with the
//! C interface (`capi/tests/consumers.rs`).

use std::path::Path;

use whipple_tests::{
    available, generated_c_object, reported_difference, run_ok as run, workspace_root,
};

#[test]
fn python_ctypes_reproduces_the_paper() {
    if !available("python3", "python3") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let root = workspace_root();
    let lib = dir.path().join("libwhipple.so");
    // The shared object of the generated C (-O2, position-independent,
    // the strict flags), linked as a shared library.
    let object = generated_c_object(Path::new(env!("CARGO_TARGET_TMPDIR")));
    run(
        "cc",
        &[
            "-shared",
            "-o",
            lib.to_str().unwrap(),
            object.to_str().unwrap(),
            "-lm",
        ],
        dir.path(),
    );
    let script = root.join("examples/python/whipple_ctypes.py");
    let out = run(
        "python3",
        &[script.to_str().unwrap(), lib.to_str().unwrap()],
        dir.path(),
    );
    println!("{out}");
    assert!(reported_difference(&out) <= 1e-13, "{out}");
    assert!(
        out.contains("w = 0: 2 w: the wheelbase must be positive, not 0"),
        "{out}"
    );
}

/// The C program of the guide's C page, compiled as a user would (C99,
/// warnings as errors) and run: it prints the paper's numbers.
#[test]
fn the_guides_c_example_compiles_and_runs() {
    let root = workspace_root();
    let page = std::fs::read_to_string(root.join("docs/c.md")).unwrap();
    let program = page
        .split("```c\n")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("a C example");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("example.c"), program).unwrap();
    let include = format!("-I{}", root.join("generated/c").display());
    let source = root.join("generated/c/whipple.c");
    run(
        "cc",
        &[
            "-std=c99",
            "-pedantic",
            "-Wall",
            "-Wextra",
            "-Werror",
            &include,
            "example.c",
            source.to_str().unwrap(),
            "-lm",
            "-o",
            "example",
        ],
        dir.path(),
    );
    let out = run("./example", &[], dir.path());
    assert!(
        out.starts_with("M_φφ = 80.81722, M_δδ = 0.29784, v_c² = 36.291733"),
        "{out}"
    );
}
