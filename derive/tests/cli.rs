//! The command-line interface: regenerate, --check, --out-dir, verify,
//! errors.
//!
//! Each test runs the derive binary, which uses symbolica; symbolica allows
//! one process at a time per user, so the tests take turns.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Mutex;
use tempfile::TempDir;

static TURN: Mutex<()> = Mutex::new(());

fn derive(args: &[&str]) -> Output {
    let _turn = TURN.lock().unwrap_or_else(|e| e.into_inner());
    Command::new(env!("CARGO_BIN_EXE_derive"))
        .args(args)
        .env("SYMBOLICA_HIDE_BANNER", "1")
        .output()
        .expect("run derive")
}

/// A directory `name` that does not exist yet, inside a scratch directory
/// that is removed when the returned guard is dropped.
fn scratch(name: &str) -> (TempDir, PathBuf) {
    let guard = tempfile::tempdir().expect("a temporary directory");
    let dir = guard.path().join(name);
    (guard, dir)
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

const FILES: [&str; 6] = [
    "generated/src/parameters.rs",
    "generated/src/closed_forms.rs",
    "generated/c/whipple.h",
    "generated/c/whipple.c",
    "generated/tex/whipple.tex",
    "generated/tex/whipple.bib",
];

/// One regeneration with `--timings --out-dir`, shared by the tests that
/// read the tree (and copied by the one that edits it), under cargo's
/// temporary directory for this crate's tests.
fn tree() -> &'static (PathBuf, Output) {
    static TREE: std::sync::OnceLock<(PathBuf, Output)> = std::sync::OnceLock::new();
    TREE.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("derive-cli-tree");
        if dir.exists() {
            std::fs::remove_dir_all(&dir).expect("remove the last run's tree");
        }
        let o = derive(&["--timings", "--out-dir", dir.to_str().unwrap()]);
        (dir, o)
    })
}

#[test]
fn out_dir_writes_the_tree_and_check_accepts_it() {
    let (dir, o) = tree();
    assert!(o.status.success(), "{}", text(o));
    for f in FILES {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for f in FILES {
        assert_eq!(
            std::fs::read(dir.join(f)).unwrap(),
            std::fs::read(committed.join(f)).unwrap(),
            "{f}: --out-dir output differs from the committed file"
        );
    }
    let o = derive(&["--check", "--out-dir", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    // No temporary files are left behind.
    for sub in ["generated/src", "generated/c", "generated/tex"] {
        for e in std::fs::read_dir(dir.join(sub)).unwrap() {
            let name = e.unwrap().file_name();
            assert!(
                !name.to_string_lossy().ends_with(".tmp"),
                "{name:?} left behind"
            );
        }
    }
}

/// A copy of the shared tree in `to`.
fn copy_tree(to: &Path) {
    let (from, o) = tree();
    assert!(o.status.success(), "{}", text(o));
    for sub in ["generated/src", "generated/c", "generated/tex"] {
        std::fs::create_dir_all(to.join(sub)).unwrap();
        for e in std::fs::read_dir(from.join(sub)).unwrap() {
            let e = e.unwrap();
            std::fs::copy(e.path(), to.join(sub).join(e.file_name())).unwrap();
        }
    }
}

#[test]
fn check_lists_stale_files_and_exits_1_without_writing() {
    let (_guard, dir) = scratch("stale");
    let d = dir.to_str().unwrap();
    copy_tree(&dir);
    let edited = dir.join("generated/c/whipple.h");
    std::fs::write(&edited, "/* edited by hand */\n").unwrap();
    std::fs::remove_file(dir.join("generated/tex/whipple.tex")).unwrap();
    let o = derive(&["--check", "--out-dir", d]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let out = text(&o);
    assert!(out.contains("stale: generated/c/whipple.h"), "{out}");
    assert!(out.contains("stale: generated/tex/whipple.tex"), "{out}");
    assert!(!out.contains("closed_forms.rs"), "{out}");
    // --check wrote nothing.
    assert_eq!(
        std::fs::read_to_string(&edited).unwrap(),
        "/* edited by hand */\n"
    );
    assert!(!dir.join("generated/tex/whipple.tex").exists());
    // Regenerating repairs exactly those two.
    let o = derive(&["--out-dir", d]);
    assert!(
        text(&o).contains("2 of 12 generated files changed"),
        "{}",
        text(&o)
    );
}

#[test]
fn bad_arguments_exit_2_with_a_message() {
    let o = derive(&["--no-such-flag"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("--no-such-flag"), "{}", text(&o));
}

#[test]
fn unwritable_out_dir_exits_2_and_names_the_path() {
    let (_guard, dir) = scratch("blocked");
    std::fs::create_dir_all(&dir).unwrap();
    // A file where the `generated` directory should go.
    std::fs::write(dir.join("generated"), "not a directory").unwrap();
    let o = derive(&["--out-dir", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("generated"), "{}", text(&o));
}

#[test]
fn output_is_free_of_the_banner_and_timings_go_to_stderr() {
    let (_, o) = tree();
    assert!(o.status.success(), "{}", text(o));
    assert!(!text(o).contains("Symbolica"), "{}", text(o));
    let stderr = String::from_utf8_lossy(&o.stderr);
    for phase in [
        "the linear closed forms (Appendix B)",
        "the gradients, derived and lowered",
        "lowering the nonlinear programs",
        "rendering and formatting the linear files (beside)",
        "rendering and formatting the nonlinear files (beside)",
        "rendering and formatting the last files",
        "in all, derived and rendered",
    ] {
        assert!(
            stderr
                .lines()
                .any(|l| l.contains(" ms  ") && l.contains(phase)),
            "{stderr}"
        );
    }
    assert!(!String::from_utf8_lossy(&o.stdout).contains(" ms  "));
}

#[test]
fn verify_prints_one_line_per_entry_and_exits_0() {
    let o = derive(&["verify"]);
    let out = text(&o);
    assert!(o.status.success(), "{out}");
    for matrix in ["M", "C1", "K0", "K2"] {
        for (row, col) in [("φ", "φ"), ("φ", "δ"), ("δ", "φ"), ("δ", "δ")] {
            let entry = format!("{matrix}_{row}{col} ");
            let line = out
                .lines()
                .find(|l| l.contains(&entry))
                .unwrap_or_else(|| panic!("no line for {entry}: {out}"));
            assert!(
                line.trim_start().starts_with("agree")
                    && line.contains("first principles = Appendix A")
                    && line.contains("Appendix B = Appendix A"),
                "{line}"
            );
        }
    }
    assert!(!out.contains("DIFFER"), "{out}");
    assert!(
        out.lines()
            .any(|l| l.contains("capsize v_c²") && l.trim_start().starts_with("agree")),
        "{out}"
    );
    for program in [
        "canonical() code",
        "characteristic() code",
        "canonical_gradient() code",
        "characteristic_gradient() code",
        "skate wheels",
    ] {
        assert!(
            out.lines()
                .any(|l| l.contains(program) && l.trim_start().starts_with("agree")),
            "{out}"
        );
    }
    // The third route: the nonlinear equations, linearized.
    for line in [
        "upright straight running",
        "M_φφ (nonlinear)",
        "(5.2) (nonlinear)",
        "∂F_δ/∂φ̇ (Jacobian)",
    ] {
        assert!(
            out.lines()
                .any(|l| l.contains(line) && l.trim_start().starts_with("agree")),
            "{out}"
        );
    }
    assert!(out.contains("all 87 checks agree exactly"), "{out}");
}

#[test]
fn verify_takes_no_generation_flags() {
    let o = derive(&["--check", "verify"]);
    assert!(!o.status.success());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
}
