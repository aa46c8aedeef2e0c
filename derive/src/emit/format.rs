//! Formatting of the generated Rust with rustfmt, as rust-analyzer's
//! codegen does: the committed files read like written code, and
//! `cargo fmt --check` (which formats them too) agrees with `derive`
//! by construction, because both run the same rustfmt with the same
//! edition and the workspace's (default) configuration.
//!
//! rustfmt's output is fixed by its style edition, so regeneration is
//! byte-identical wherever the toolchain's rustfmt is of the same style
//! edition; the freshness test and CI check that it is.

use std::ffi::OsString;
use std::io::Write;
use std::process::{Command, Stdio};
use std::sync::OnceLock;

/// The edition of the crate the Rust is generated into (`whipple-generated`).
const EDITION: &str = "2024";

/// The size of the pieces a large file is formatted in, in bytes.
const PIECE: usize = 160_000;

/// `source` formatted by rustfmt (the one named by `$RUSTFMT`, else the
/// toolchain's). An error names what went wrong: rustfmt missing, or the
/// rendered Rust not parsing (with rustfmt's message).
///
/// A large file is cut at top-level items into pieces of about [`PIECE`]
/// bytes, each formatted by a process of its own at the same time: rustfmt
/// lays out each item on its own, so the pieces joined by the blank line
/// they were cut at are the file formatted whole (the freshness test and
/// `cargo fmt --check` both hold the committed files to that).
pub fn rust(source: &str) -> Result<String, String> {
    rust_in_pieces(source, PIECE)
}

/// [`rust`] with pieces of about `size` bytes.
fn rust_in_pieces(source: &str, size: usize) -> Result<String, String> {
    let pieces = pieces(source, size);
    if let [whole] = pieces.as_slice() {
        return rust_whole(whole);
    }
    let formatted: Vec<String> = std::thread::scope(|scope| {
        let jobs: Vec<_> = pieces
            .iter()
            .map(|piece| scope.spawn(move || rust_whole(piece)))
            .collect();
        jobs.into_iter()
            .map(|job| {
                job.join()
                    .map_err(|_| "a rustfmt thread panicked".to_string())?
            })
            .collect::<Result<_, String>>()
    })?;
    Ok(formatted.join("\n"))
}

/// `source` cut into pieces of about `size` bytes, each a run of whole
/// top-level items: cut only before a line at the start of a function (or
/// the comments and attributes above it) that follows a blank line, where
/// every brace opened before is closed.
fn pieces(source: &str, size: usize) -> Vec<&str> {
    let mut pieces = Vec::new();
    let mut start = 0;
    let mut depth = 0i64;
    let mut blank_before = false;
    // The start of the comments and attributes above the current line.
    let mut item_start: Option<usize> = None;
    let mut offset = 0;
    for line in source.split_inclusive('\n') {
        let text = line.trim_end();
        let preamble = text.starts_with("///") || text.starts_with("#[");
        if depth == 0 && item_start.is_none() && blank_before && preamble {
            item_start = Some(offset);
        }
        let function = text.starts_with("fn ") || text.starts_with("pub fn ");
        if depth == 0 && function {
            let at = item_start.unwrap_or(offset);
            if (item_start.is_some() || blank_before) && at - start >= size {
                pieces.push(&source[start..at]);
                start = at;
            }
        }
        if !preamble {
            item_start = None;
        }
        depth += braces(text);
        blank_before = text.is_empty();
        offset += line.len();
    }
    pieces.push(&source[start..]);
    pieces
}

/// The braces a line opens less those it closes, outside strings and
/// `//` comments.
fn braces(line: &str) -> i64 {
    let mut depth = 0;
    let mut in_string = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if in_string => {
                chars.next();
            }
            '"' => in_string = !in_string,
            '/' if !in_string && chars.peek() == Some(&'/') => break,
            '{' if !in_string => depth += 1,
            '}' if !in_string => depth -= 1,
            _ => {}
        }
    }
    depth
}

/// The rustfmt to run: `$RUSTFMT`, else the toolchain's own binary, as
/// `rustup which rustfmt` names it in the workspace (the one the rustup
/// proxy `rustfmt` would start, without the proxy's start-up on every
/// file), else `rustfmt` from the path.
fn rustfmt() -> &'static OsString {
    static RUSTFMT: OnceLock<OsString> = OnceLock::new();
    RUSTFMT.get_or_init(|| {
        if let Some(named) = std::env::var_os("RUSTFMT") {
            return named;
        }
        Command::new("rustup")
            .args(["which", "rustfmt"])
            .current_dir(crate::tools::output::workspace_root())
            .stderr(Stdio::null())
            .output()
            .ok()
            .filter(|out| out.status.success())
            .and_then(|out| String::from_utf8(out.stdout).ok())
            .map(|path| path.trim().to_string())
            .filter(|path| !path.is_empty() && std::path::Path::new(path).is_file())
            .map(OsString::from)
            .unwrap_or_else(|| "rustfmt".into())
    })
}

/// `source` formatted by one rustfmt process.
fn rust_whole(source: &str) -> Result<String, String> {
    let rustfmt = rustfmt();
    let mut child = Command::new(rustfmt)
        .args(["--edition", EDITION, "--emit", "stdout", "--quiet"])
        .current_dir(crate::tools::output::workspace_root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| {
            format!(
                "cannot run {}: {e} (install it with `rustup component add rustfmt`)",
                rustfmt.to_string_lossy()
            )
        })?;
    let mut stdin = child.stdin.take().expect("stdin is piped");
    let input = source.to_string();
    // Write on another thread, so a large file cannot fill both pipes.
    let writer = std::thread::spawn(move || stdin.write_all(input.as_bytes()));
    let out = child
        .wait_with_output()
        .map_err(|e| format!("rustfmt failed: {e}"))?;
    writer
        .join()
        .map_err(|_| "rustfmt's input thread panicked".to_string())?
        .map_err(|e| format!("cannot write to rustfmt: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "rustfmt refused the rendered Rust ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    String::from_utf8(out.stdout).map_err(|e| format!("rustfmt wrote invalid UTF-8: {e}"))
}

#[cfg(test)]
mod tests {
    #[test]
    fn comments_survive_and_code_is_formatted() {
        let source = "// @generated by x. Do not edit.\n\n//! Docs.\n/// f.\npub fn f(p:&P)->f64{\n    // (A.1)\n    let a=p.x*2.0;\n    a\n}\n";
        let out = super::rust(source).unwrap();
        assert_eq!(
            out,
            "// @generated by x. Do not edit.\n\n//! Docs.\n/// f.\npub fn f(p: &P) -> f64 {\n    // (A.1)\n    let a = p.x * 2.0;\n    a\n}\n"
        );
    }

    /// Functions with doc comments, attributes, a `//` comment, braces in
    /// strings and comments, a body at column 0 and blank lines between
    /// items, none between two of them.
    const ITEMS: &str = "// @generated by x. Do not edit.\n\n//! Docs.\nuse std::f64;\n\n/// f.\npub fn f(p:&P)->f64{\nlet a=p.x*2.0; // }\na\n}\n\n\n#[inline]\nfn g()->&'static str{\n    \"{ not a brace \\\" }\"\n}\n// between\nfn h() {}\n\n/// k.\n/// More.\n#[must_use]\npub fn k(x:f64)->f64{x+1.0}\n";

    #[test]
    fn cut_only_between_whole_items() {
        let pieces = super::pieces(ITEMS, 1);
        assert_eq!(pieces.len(), 4, "{pieces:?}");
        assert!(pieces[1].starts_with("/// f."), "{pieces:?}");
        assert!(pieces[2].starts_with("#[inline]\nfn g()"), "{pieces:?}");
        assert!(pieces[3].starts_with("/// k."), "{pieces:?}");
        assert_eq!(pieces.concat(), ITEMS);
        assert_eq!(super::pieces(ITEMS, usize::MAX), [ITEMS]);
    }

    #[test]
    fn formatting_in_pieces_is_formatting_whole() {
        let whole = super::rust_whole(ITEMS).unwrap();
        assert_eq!(super::rust_in_pieces(ITEMS, 1).unwrap(), whole);
        assert!(whole.contains("}\n\n#[inline]\nfn g()"), "{whole}");
    }

    #[test]
    fn rust_that_does_not_parse_is_an_error() {
        let e = super::rust("pub fn f( {").unwrap_err();
        assert!(e.contains("rustfmt refused"), "{e}");
    }
}
