//! The generated LaTeX appendix compiles on its own, with nothing running
//! off the page.

use std::path::Path;
use std::process::Command;

fn have_pdflatex() -> bool {
    Command::new("pdflatex")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn appendix_compiles_with_pdflatex() {
    if !have_pdflatex() {
        assert!(
            std::env::var_os("CI").is_none(),
            "pdflatex is missing, and CI is set: install texlive-latex-base"
        );
        println!("SKIPPED: pdflatex is not installed (apt-get install texlive-latex-base)");
        return;
    }
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("../generated/tex/whipple.tex");
    let scratch = tempfile::tempdir().expect("a temporary directory");
    let dir = scratch.path();
    std::fs::copy(&source, dir.join("whipple.tex")).unwrap();
    // Twice, so that cross-references settle.
    for _ in 0..2 {
        let out = Command::new("pdflatex")
            .args(["-halt-on-error", "-interaction=nonstopmode", "whipple.tex"])
            .current_dir(dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "pdflatex failed:\n{}",
            String::from_utf8_lossy(&out.stdout)
        );
    }
    let log = std::fs::read_to_string(dir.join("whipple.log")).unwrap();
    let overfull: Vec<&str> = log.lines().filter(|l| l.starts_with("Overfull")).collect();
    assert!(
        overfull.is_empty(),
        "overfull boxes:\n{}",
        overfull.join("\n")
    );
    for warning in ["Undefined", "undefined references", "Missing character"] {
        assert!(!log.contains(warning), "pdflatex warns: {warning}\n{log}");
    }
    assert!(dir.join("whipple.pdf").exists());
    println!("pdflatex: the appendix compiled, no overfull boxes");
}
