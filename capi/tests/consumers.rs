//! The C interface where people use it, built as they build it: the C
//! example (C99, warnings as errors, under AddressSanitizer and
//! UndefinedBehaviorSanitizer), Python through ctypes, and GNU Octave
//! through the MEX gateway, each giving the paper's numbers for the
//! benchmark and the reader's message for a bad file.

use std::path::{Path, PathBuf};
use std::process::Command;

use whipple_tests::{
    available, data, generated_c_object, reported_difference, run_ok as run, workspace_root,
};

/// The library cargo built beside this test (`deps/`): `a` static, `so`
/// shared.
fn library(extension: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let path = exe
        .parent()
        .unwrap()
        .join(format!("libwhipple_capi.{extension}"));
    assert!(
        path.exists(),
        "{} is missing: cargo builds it with the tests of whipple-capi",
        path.display()
    );
    path
}

/// A copy of the benchmark's file with IBxx negative.
fn bad_file(dir: &Path) -> PathBuf {
    let path = dir.join("bad.txt");
    let text = std::fs::read_to_string(data("benchmark.txt"))
        .unwrap()
        .replace("IBxx = 9.2", "IBxx = -9.2");
    std::fs::write(&path, text).unwrap();
    path
}

/// What the C and Python examples print for the benchmark bicycle: the
/// paper's v_w, v_c and the eigenvalues of Table 2 at 5 m/s (to the six
/// decimals they print).
fn assert_benchmark_report(out: &str) {
    for line in [
        "weave speed    4.292382536341 m/s",
        "capsize speed  6.024262015388 m/s",
        "self-stable    4.292382536341 < v < 6.024262015388 m/s",
    ] {
        assert!(out.contains(line), "no `{line}` in\n{out}");
    }
    let at5 = out
        .lines()
        .find(|l| l.trim_start().starts_with("5.000"))
        .unwrap_or_else(|| panic!("no row at 5 m/s in\n{out}"));
    for root in ["-14.078390", "-0.775342", "4.464868", "-0.322866"] {
        assert!(at5.contains(root), "no {root} in `{at5}`");
    }
}

#[test]
fn the_c_example_runs_clean_under_the_sanitizers() {
    if !available("cc", "gcc") {
        return;
    }
    let root = workspace_root();
    let dir = tempfile::tempdir().unwrap();
    let include = format!("-I{}", root.join("capi/include").display());
    let source = root.join("examples/c/analysis.c");
    let lib = library("a");
    run(
        "cc",
        &[
            "-std=c99",
            "-pedantic",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-g",
            "-fsanitize=address,undefined",
            "-fno-sanitize-recover=all",
            "-fno-omit-frame-pointer",
            &include,
            source.to_str().unwrap(),
            lib.to_str().unwrap(),
            "-lpthread",
            "-ldl",
            "-lm",
            "-o",
            "analysis",
        ],
        dir.path(),
    );
    let rider = data("mooreriderlean2012-browserjason.yml");
    let out = run("./analysis", &[rider.to_str().unwrap()], dir.path());
    assert_benchmark_report(&out);
    // The leaning rider: six eigenvalues a speed, its own stable range.
    assert!(
        out.contains("self-stable    4.805623747676 < v < 6.893193619102 m/s"),
        "{out}"
    );
    let bad = bad_file(dir.path());
    let failed = Command::new("./analysis")
        .arg(&bad)
        .current_dir(dir.path())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert_eq!(failed.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.starts_with(&format!("{}:", bad.display())) && stderr.contains("IBxx"),
        "{stderr}"
    );
    assert!(!stderr.contains("Sanitizer"), "{stderr}");
}

#[test]
fn python_ctypes_gets_the_analysis() {
    if !available("python3", "python3") {
        return;
    }
    let root = workspace_root();
    let script = root.join("examples/python/whipple_analysis.py");
    let lib = library("so");
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        "python3",
        &[script.to_str().unwrap(), lib.to_str().unwrap()],
        dir.path(),
    );
    assert_benchmark_report(&out);
    // A missing argument is a usage line, not a traceback.
    let usage = Command::new("python3").arg(&script).output().unwrap();
    let stderr = String::from_utf8_lossy(&usage.stderr);
    assert_eq!(usage.status.code(), Some(2));
    assert!(
        stderr.starts_with("usage: ") && !stderr.contains("Traceback"),
        "{stderr}"
    );
    let bad = bad_file(dir.path());
    let failed = Command::new("python3")
        .args([script.as_os_str(), lib.as_os_str(), bad.as_os_str()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert_eq!(failed.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("IBxx") && !stderr.contains("Traceback"),
        "{stderr}"
    );
}

#[test]
fn octave_mex_gives_the_closed_forms_and_the_analysis() {
    if !available("mkoctfile", "octave liboctave-dev") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let root = workspace_root();
    let c = root.join("generated/c");
    let include = format!("-I{}", c.display());
    let analysis = format!("-I{}", root.join("capi/include").display());
    let lib = library("a");
    // The generated C as the workspace's C tests share it (-O2,
    // position-independent, the strict flags): mkoctfile links it.
    let object = generated_c_object(Path::new(env!("CARGO_TARGET_TMPDIR")));
    run(
        "mkoctfile",
        &[
            "--mex",
            &include,
            &analysis,
            "-o",
            "whipple_mex",
            root.join("examples/octave/whipple_mex.c").to_str().unwrap(),
            object.to_str().unwrap(),
            lib.to_str().unwrap(),
        ],
        dir.path(),
    );
    for script in ["check_benchmark.m", "check_analysis.m"] {
        std::fs::copy(
            root.join("examples/octave").join(script),
            dir.path().join(script),
        )
        .unwrap();
    }
    let octave = |script: &str| {
        run(
            "octave",
            &[
                "--no-gui",
                "--no-window-system",
                "--quiet",
                "--no-init-file",
                "--eval",
                script,
            ],
            dir.path(),
        )
    };
    let out = octave("check_benchmark");
    println!("{out}");
    assert!(reported_difference(&out) <= 1e-13, "{out}");
    assert!(
        out.contains("w = 0: 2 w: the wheelbase must be positive, not 0"),
        "{out}"
    );
    // The script checks its numbers itself and exits 1 when one is off.
    let out = octave("check_analysis");
    println!("{out}");
    assert!(
        out.contains("weave speed 4.292382536341 m/s, capsize speed 6.024262015388 m/s"),
        "{out}"
    );
    assert!(
        out.contains("w = 0: whipple_mex: w: the wheelbase must be positive, not 0"),
        "{out}"
    );
    // The guide's five lines, verbatim, then what they computed.
    let page = std::fs::read_to_string(root.join("docs/c-analysis.md")).unwrap();
    let guide = page
        .split("```matlab\n")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("an Octave example in docs/c-analysis.md");
    std::fs::write(
        dir.path().join("guide_example.m"),
        format!(
            "{guide}printf('%.12f %.12f %d %d %.12f %.12f\\n', v_w, v_c, rows(lambda), columns(lambda), ranges(1, 1), ranges(1, 2));\n"
        ),
    )
    .unwrap();
    let out = octave("guide_example");
    assert_eq!(
        out.trim(),
        "4.292382536341 6.024262015388 11 4 4.292382536341 6.024262015388",
        "{out}"
    );
    let bad = bad_file(dir.path());
    let read = format!(
        "try, whipple_mex('read', '{}'), catch err, disp(err.message), end",
        bad.display()
    );
    let out = octave(&read);
    assert!(
        out.contains(&format!("{}:", bad.display())) && out.contains("IBxx"),
        "{out}"
    );
}

/// The program of the guide's page on the analysis in C, compiled as its
/// build line says (C99, and here warnings as errors) and run: it prints
/// what the page says it prints.
#[test]
fn the_guides_c_program_prints_what_the_guide_says() {
    if !available("cc", "gcc") {
        return;
    }
    let root = workspace_root();
    let page = std::fs::read_to_string(root.join("docs/c-analysis.md")).unwrap();
    let program = page
        .split("```c\n")
        .nth(1)
        .and_then(|rest| rest.split("```").next())
        .expect("a C example");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("example.c"), program).unwrap();
    let include = format!("-I{}", root.join("capi/include").display());
    let lib = library("a");
    run(
        "cc",
        &[
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            &include,
            "example.c",
            lib.to_str().unwrap(),
            "-lpthread",
            "-ldl",
            "-lm",
            "-o",
            "example",
        ],
        dir.path(),
    );
    let out = run("./example", &[], dir.path());
    // The page states the output across two lines of prose.
    let stated = page
        .split("prints `")
        .nth(1)
        .and_then(|rest| rest.split('`').next())
        .expect("the page says what it prints")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert_eq!(out.trim(), stated);
}
