//! Turns every Rust example of the README and the guide (`docs/*.md`) into
//! a test: each ```rust block becomes the body of a function returning
//! `Result`, run from the repository's root (`tests/tests/guide.rs`
//! includes them). A block marked ```rust,no_run is compiled only,
//! ```rust,ignore not at all.

use std::fmt::Write as _;
use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files = vec![
        root.join("README.md"),
        root.join("whipple/README.md"),
        root.join("generated/README.md"),
    ];
    let mut pages: Vec<_> = std::fs::read_dir(root.join("docs"))
        .expect("the docs folder")
        .map(|e| e.expect("an entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    pages.sort();
    files.extend(pages);
    println!("cargo:rerun-if-changed={}", root.join("docs").display());
    let mut out = String::new();
    for file in &files {
        println!("cargo:rerun-if-changed={}", file.display());
        let text = std::fs::read_to_string(file).expect("a page");
        let stem = file
            .file_stem()
            .unwrap()
            .to_string_lossy()
            .replace('-', "_")
            .to_lowercase();
        let folder = file
            .parent()
            .and_then(|d| d.file_name())
            .map(|d| d.to_string_lossy());
        let page = match folder.as_deref() {
            Some(folder @ ("docs" | "whipple" | "generated")) => format!("{folder}_{stem}"),
            _ => stem,
        };
        for (k, (info, code)) in blocks(&text).into_iter().enumerate() {
            let run = match info.as_str() {
                "rust" => true,
                "rust,no_run" => false,
                _ => continue,
            };
            let name = format!("{page}_{}", k + 1);
            let call = if run {
                "run()"
            } else {
                "{ let _ = run; Ok(()) }"
            };
            writeln!(
                out,
                "/// {}, example {}.\n#[test]\nfn {name}() -> Result<(), Box<dyn std::error::Error>> {{\n    \
                 crate::from_the_root();\n    #[allow(unused_mut, unused_variables, clippy::all)]\n    \
                 fn run() -> Result<(), Box<dyn std::error::Error>> {{\n{code}\n        Ok(())\n    }}\n    \
                 {call}\n}}\n",
                file.file_name().unwrap().to_string_lossy(),
                k + 1,
            )
            .unwrap();
        }
    }
    let dest = Path::new(&std::env::var("OUT_DIR").unwrap()).join("guide.rs");
    std::fs::write(dest, out).expect("write the examples");
}

/// The fenced code blocks of a Markdown text: (info string, code).
fn blocks(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut current: Option<(String, String)> = None;
    for line in text.lines() {
        let fence = line.trim_start().starts_with("```");
        match (&mut current, fence) {
            (None, true) => {
                current = Some((
                    line.trim().trim_start_matches('`').to_string(),
                    String::new(),
                ))
            }
            (Some(_), true) => out.push(current.take().unwrap()),
            (Some((_, code)), false) => {
                code.push_str(line);
                code.push('\n');
            }
            (None, false) => {}
        }
    }
    out
}
