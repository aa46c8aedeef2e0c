//! What users depend on carries no symbolica and no tera: the closed forms
//! need nalgebra alone, the analysis no computer algebra.

use std::process::Command;

/// The normal and build dependencies of `package`, one per line, `package`
/// first; `extra` arguments go to `cargo tree` (`--depth 1`: direct only).
fn tree(package: &str, extra: &[&str]) -> String {
    let out = Command::new(env!("CARGO"))
        .args([
            "tree",
            "-p",
            package,
            "--edges",
            "normal,build",
            "--prefix",
            "none",
        ])
        .args(extra)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run cargo tree");
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn depends_on(tree: &str, package: &str) -> bool {
    tree.lines().any(|l| l.starts_with(&format!("{package} v")))
}

#[test]
fn whipple_generated_depends_on_nalgebra_alone() {
    let direct = tree("whipple-generated", &["--depth", "1"]);
    let names: Vec<&str> = direct
        .lines()
        .skip(1)
        .filter_map(|l| l.split(' ').next())
        .collect();
    assert_eq!(names, ["nalgebra"], "{direct}");
    let tree = tree("whipple-generated", &[]);
    for banned in ["symbolica", "numerica", "tera", "derive", "whipple"] {
        assert!(
            !depends_on(&tree, banned),
            "whipple-generated depends on {banned}:\n{tree}"
        );
    }
}

#[test]
fn the_analysis_crate_carries_no_computer_algebra() {
    let tree = tree("whipple", &[]);
    assert!(depends_on(&tree, "whipple-generated"), "{tree}");
    for banned in ["symbolica", "numerica", "tera", "derive"] {
        assert!(
            !depends_on(&tree, banned),
            "whipple depends on {banned}:\n{tree}"
        );
    }
}
