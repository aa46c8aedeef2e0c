//! What users depend on carries no symbolica and no tera.

use std::process::Command;

#[test]
fn whipple_generated_has_no_build_time_dependencies() {
    let out = Command::new(env!("CARGO"))
        .args([
            "tree",
            "-p",
            "whipple-generated",
            "--edges",
            "normal,build",
            "--prefix",
            "none",
        ])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run cargo tree");
    let tree = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "cargo tree failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(tree.contains("nalgebra"), "{tree}");
    for banned in ["symbolica", "numerica", "tera", "derive"] {
        let found = tree.lines().any(|l| l.starts_with(&format!("{banned} v")));
        assert!(!found, "whipple-generated depends on {banned}:\n{tree}");
    }
}
