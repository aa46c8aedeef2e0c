//! The C header where people use it: Python through ctypes and GNU Octave
//! through a MEX gateway (`examples/`), each built from the generated C and
//! checked against (6.1)–(6.4) of the paper by the example itself.

use std::path::Path;
use std::process::Command;

use whipple_tests::{have, workspace_root};

/// Whether `program` is there; when it is not, CI fails and a developer's
/// machine skips with a note.
fn available(program: &str, package: &str) -> bool {
    if have(program) {
        return true;
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "{program} is missing, and CI is set: install {package}"
    );
    println!("SKIPPED: {program} is not installed (apt-get install {package})");
    false
}

/// Runs `program` and returns its standard output, failing with all of its
/// output if it does not succeed.
fn run(program: &str, args: &[&str], dir: &Path) -> String {
    let out = Command::new(program)
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {program}: {e}"));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{program} {}\n{stdout}{}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

/// The largest difference from (6.1)–(6.4) the example printed.
fn reported_difference(out: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.starts_with("largest difference from (6.1)-(6.4):"))
        .unwrap_or_else(|| panic!("no difference reported:\n{out}"));
    line.rsplit(' ').next().unwrap().parse().unwrap()
}

#[test]
fn python_ctypes_reproduces_the_paper() {
    if !available("python3", "python3") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let root = workspace_root();
    let lib = dir.path().join("libwhipple.so");
    run(
        "cc",
        &[
            "-O2",
            "-shared",
            "-fPIC",
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-o",
            lib.to_str().unwrap(),
            root.join("generated/c/whipple.c").to_str().unwrap(),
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

#[test]
fn octave_mex_reproduces_the_paper() {
    if !available("mkoctfile", "octave liboctave-dev") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let root = workspace_root();
    let c = root.join("generated/c");
    let include = format!("-I{}", c.display());
    run(
        "mkoctfile",
        &[
            "--mex",
            &include,
            "-o",
            "whipple_mex",
            root.join("examples/octave/whipple_mex.c").to_str().unwrap(),
            c.join("whipple.c").to_str().unwrap(),
        ],
        dir.path(),
    );
    std::fs::copy(
        root.join("examples/octave/check_benchmark.m"),
        dir.path().join("check_benchmark.m"),
    )
    .unwrap();
    let out = run(
        "octave",
        &[
            "--no-gui",
            "--no-window-system",
            "--quiet",
            "--no-init-file",
            "--eval",
            "check_benchmark",
        ],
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
