//! Formatting of the generated Rust as rustfmt formats it, as
//! rust-analyzer's codegen does: the committed files read like written
//! code, and `cargo fmt --check` (which formats them too) agrees with
//! `derive`, because the layout is rustfmt's, with the same edition and the
//! workspace's (default) configuration.
//!
//! The straight-line statements (`let name = expr;`, most of each file)
//! are laid out by [`super::layout`], rustfmt's own rules for them
//! written out. rustfmt formats the rest, each run of such statements
//! replaced by one placeholder statement, and the runs are put back in its
//! output at the placeholders' indents. The few statements that
//! [`super::layout`] finds it cannot lay out as rustfmt would are
//! formatted by rustfmt, all of them in one more process.
//!
//! rustfmt's output is fixed by its style edition, so regeneration is
//! byte-identical wherever the toolchain's rustfmt is of the same style
//! edition; the freshness test and CI check that it is.

use std::ffi::OsString;
use std::io::Write;
use std::process::{Command, Stdio};
use std::sync::OnceLock;

use super::layout;

/// The edition of the crate the Rust is generated into (`whipple-generated`).
const EDITION: &str = "2024";

/// What a run of statements laid out here leaves in the file rustfmt
/// formats: a statement (a path expression) that rustfmt keeps as it is.
const HOLE: &str = "__laid_out_by_derive__;";

/// `source` formatted as rustfmt (the one named by `$RUSTFMT`, else the
/// toolchain's) formats it. An error names what went wrong: rustfmt
/// missing, or the rendered Rust not parsing (with rustfmt's message).
pub fn rust(source: &str) -> Result<String, String> {
    let (hollow, runs, _) = hollow(source);
    let formatted = rust_whole(&hollow)?;
    fill(&formatted, &runs, &[])
}

/// [`rust`] for several sources with one rustfmt process (its start-up,
/// about 12 ms, once): each formatted as [`rust`] formats it.
pub fn rust_many(sources: &[&str]) -> Result<Vec<String>, String> {
    if sources.len() < 2 {
        return sources.iter().map(|s| rust(s)).collect();
    }
    let hollowed: Vec<_> = sources.iter().map(|s| hollow(s)).collect();
    let wholes: Vec<&str> = hollowed.iter().map(|(h, _, _)| h.as_str()).collect();
    let formatted = rust_files(&wholes)?;
    formatted
        .iter()
        .zip(&hollowed)
        .map(|(f, (_, runs, _))| fill(f, runs, &[]))
        .collect()
}

/// Each source formatted by rustfmt, all in one process: written to files
/// of a directory of their own (removed after), which rustfmt formats in
/// place, as it formats the same text read from its input.
fn rust_files(sources: &[&str]) -> Result<Vec<String>, String> {
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("whipple-derive-{}-{n}", std::process::id()));
    let in_dir = || -> Result<Vec<String>, String> {
        std::fs::create_dir_all(&dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let paths: Vec<std::path::PathBuf> = (0..sources.len())
            .map(|i| dir.join(format!("f{i}.rs")))
            .collect();
        for (path, source) in paths.iter().zip(sources) {
            std::fs::write(path, source)
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        }
        let rustfmt = rustfmt();
        let out = Command::new(rustfmt)
            .args(["--edition", EDITION, "--quiet"])
            .args(&paths)
            .current_dir(crate::tools::output::workspace_root())
            .stdin(Stdio::null())
            .output()
            .map_err(|e| cannot_run(rustfmt, &e))?;
        if !out.status.success() {
            return Err(refused(&out));
        }
        paths
            .iter()
            .map(|path| {
                std::fs::read_to_string(path)
                    .map_err(|e| format!("cannot read {}: {e}", path.display()))
            })
            .collect()
    };
    let result = in_dir();
    let _ = std::fs::remove_dir_all(&dir);
    result
}

/// [`rust`], the runs laid out on this thread while rustfmt formats the
/// rest: each at the indent it has in `source`, which is the indent
/// rustfmt gives its placeholder wherever the template indents as
/// rustfmt does (a run whose placeholder rustfmt indents otherwise is
/// laid out again, so the result is [`rust`]'s either way). For when a
/// core is free, as at the end of regeneration.
pub fn rust_overlapped(source: &str) -> Result<String, String> {
    let (hollow, runs, indents) = hollow(source);
    std::thread::scope(|scope| {
        let formatted = scope.spawn(|| rust_whole(&hollow));
        let guessed: Vec<LaidRun> = runs
            .iter()
            .zip(indents)
            .map(|(run, indent)| (indent, lay_out_run(run, indent)))
            .collect();
        let formatted = formatted
            .join()
            .map_err(|_| "the thread running rustfmt panicked".to_string())??;
        fill(&formatted, &runs, &guessed)
    })
}

/// A run's statements laid out at an indent: the indent, and each
/// statement's text (or why [`layout`] cannot lay it out).
type LaidRun = (usize, Vec<Result<String, layout::Unsupported>>);

fn lay_out_run(run: &[layout::Line], indent: usize) -> Vec<Result<String, layout::Unsupported>> {
    run.iter().map(|s| s.lay_out(indent)).collect()
}

/// `source` with each run of consecutive statements that [`layout`]
/// takes replaced by one [`HOLE`] statement, the runs in order, and each
/// run's indent in `source`. (Consecutive statements are in one block, so
/// a run has one indent.)
fn hollow(source: &str) -> (String, Vec<Vec<layout::Line<'_>>>, Vec<usize>) {
    let mut out = String::with_capacity(source.len() / 4);
    let mut runs: Vec<Vec<layout::Line>> = Vec::new();
    let mut indents: Vec<usize> = Vec::new();
    let mut in_run = false;
    for line in source.split_inclusive('\n') {
        let text = line.strip_suffix('\n').unwrap_or(line);
        match layout::Line::parse(text) {
            Some(s) if in_run => runs.last_mut().expect("a run is open").push(s),
            Some(s) => {
                let indent = indent_of(text);
                out.push_str(&text[..indent]);
                out.push_str(HOLE);
                out.push('\n');
                runs.push(vec![s]);
                indents.push(indent);
                in_run = true;
            }
            None => {
                out.push_str(line);
                in_run = false;
            }
        }
    }
    (out, runs, indents)
}

/// The spaces `line` starts with.
fn indent_of(line: &str) -> usize {
    line.len() - line.trim_start().len()
}

/// rustfmt's output for the hollowed source, with each run of statements
/// put back where its placeholder is, laid out at the placeholder's
/// indent (by rustfmt, in one more process, where [`layout`] cannot).
/// `guessed` holds runs already laid out, by the run's number, each
/// used where its indent is the placeholder's.
fn fill(
    formatted: &str,
    runs: &[Vec<layout::Line>],
    guessed: &[LaidRun],
) -> Result<String, String> {
    enum Piece<'a> {
        Text(&'a str),
        Laid(String),
        Left(usize),
    }
    let mut pieces = Vec::new();
    let mut left = Vec::new();
    let mut next = runs.iter().enumerate();
    for line in formatted.split_inclusive('\n') {
        let text = line.trim_end_matches('\n');
        if text.trim_start() != HOLE {
            pieces.push(Piece::Text(line));
            continue;
        }
        let (k, run) = next.next().ok_or("rustfmt added a statement")?;
        let indent = indent_of(text);
        let fresh;
        let statements = match guessed.get(k) {
            Some((at, laid)) if *at == indent => laid,
            _ => {
                fresh = lay_out_run(run, indent);
                &fresh
            }
        };
        let mut laid = String::new();
        for (s, statement) in run.iter().zip(statements) {
            match statement {
                Ok(text) => laid += text,
                Err(layout::Unsupported) => {
                    pieces.push(Piece::Laid(std::mem::take(&mut laid)));
                    pieces.push(Piece::Left(left.len()));
                    left.push((indent, s));
                }
            }
        }
        pieces.push(Piece::Laid(laid));
    }
    if next.next().is_some() {
        return Err("rustfmt dropped a statement".to_string());
    }
    let by_rustfmt = rustfmt_statements(&left)?;
    let mut out = String::with_capacity(formatted.len() * 4);
    for piece in &pieces {
        match piece {
            Piece::Text(t) => out.push_str(t),
            Piece::Laid(t) => out.push_str(t),
            Piece::Left(i) => out.push_str(&by_rustfmt[*i]),
        }
    }
    Ok(out)
}

/// Each statement formatted by rustfmt at its indent (a multiple of 4),
/// all in one process: each in a function of its own, in nested blocks as
/// deep as its indent.
fn rustfmt_statements(statements: &[(usize, &layout::Line)]) -> Result<Vec<String>, String> {
    if statements.is_empty() {
        return Ok(Vec::new());
    }
    let mut source = String::new();
    for (indent, s) in statements {
        let depth = indent / 4;
        source += "fn f() {\n";
        source += &"{\n".repeat(depth.saturating_sub(1));
        source += &s.source();
        source.push('\n');
        source += &"}\n".repeat(depth.saturating_sub(1));
        source += "}\n\n";
    }
    let formatted = rust_whole(&source)?;
    let mut out = Vec::with_capacity(statements.len());
    let mut lines = formatted.lines();
    for (indent, _) in statements {
        let inner = (indent / 4).saturating_sub(1);
        let mut body: Vec<&str> = Vec::new();
        for line in lines.by_ref() {
            if line == "}" {
                break;
            }
            if !line.is_empty() {
                body.push(line);
            }
        }
        // Drop `fn f() {` and the blocks' own lines.
        let end = body.len().saturating_sub(inner);
        let statement = body
            .get(1 + inner..end)
            .ok_or("rustfmt's statements did not come back")?;
        out.push(statement.iter().map(|l| format!("{l}\n")).collect());
    }
    Ok(out)
}

/// The rustfmt to run: `$RUSTFMT`, else the toolchain's own binary (the
/// one the rustup proxy `rustfmt` would start, without the proxy's
/// start-up on every file): beside `$CARGO`, the toolchain's cargo, which
/// cargo names for the programs it runs (`cargo run -p derive`), else as
/// `rustup which rustfmt` names it in the workspace (a process of its
/// own, about 15 ms), else `rustfmt` from the path.
fn rustfmt() -> &'static OsString {
    static RUSTFMT: OnceLock<OsString> = OnceLock::new();
    RUSTFMT.get_or_init(|| {
        if let Some(named) = std::env::var_os("RUSTFMT") {
            return named;
        }
        let beside_cargo = std::env::var_os("CARGO")
            .map(std::path::PathBuf::from)
            .and_then(|cargo| Some(cargo.parent()?.join("rustfmt")))
            .filter(|path| path.is_file());
        if let Some(path) = beside_cargo {
            return path.into_os_string();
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
        .map_err(|e| cannot_run(rustfmt, &e))?;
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
        return Err(refused(&out));
    }
    String::from_utf8(out.stdout).map_err(|e| format!("rustfmt wrote invalid UTF-8: {e}"))
}

/// Why rustfmt could not be started.
fn cannot_run(rustfmt: &OsString, e: &std::io::Error) -> String {
    format!(
        "cannot run {}: {e} (install it with `rustup component add rustfmt`)",
        rustfmt.to_string_lossy()
    )
}

/// What rustfmt said when it would not format the rendered Rust.
fn refused(out: &std::process::Output) -> String {
    format!(
        "rustfmt refused the rendered Rust ({}): {}",
        out.status,
        String::from_utf8_lossy(&out.stderr).trim()
    )
}

#[cfg(test)]
mod tests {
    use rand::rngs::SmallRng;
    use rand::{Rng as _, SeedableRng};

    use super::layout::Line;

    #[test]
    fn comments_survive_and_code_is_formatted() {
        let source = "// @generated by x. Do not edit.\n\n//! Docs.\n/// f.\npub fn f(p:&P)->f64{\n    // (A.1)\n    let a=p.x*2.0;\n    a\n}\n";
        let out = super::rust(source).unwrap();
        assert_eq!(
            out,
            "// @generated by x. Do not edit.\n\n//! Docs.\n/// f.\npub fn f(p: &P) -> f64 {\n    // (A.1)\n    let a = p.x * 2.0;\n    a\n}\n"
        );
    }

    /// Statements laid out by `layout`, left to rustfmt before (`as`, a
    /// long method chain, spacing rustfmt changes) and after (a method
    /// call too wide for what is left of its line, 18 blocks deep), beside
    /// other code: the file as rustfmt formats it whole.
    #[test]
    fn statements_laid_out_and_left_are_rustfmts() {
        let terms = |op: &str| {
            (0..8)
                .map(|i| format!("term_number_{i} * factor_{i}"))
                .collect::<Vec<_>>()
                .join(op)
        };
        let items: Vec<String> = (0..14).map(|i| format!("long_item_{i}")).collect();
        let deep = 18;
        let source = format!(
            "fn f(p: &P) -> f64 {{\n    let a = {};\n    let b = a.first(1.0).second(2.0).third(3.0).fourth(4.0).fifth(5.0).sixth(6.0);\n    let c = a+b;\n    let d = b as f64 * a;\n    if a > b {{\n        let e = {};\n        let [{}] = *state;\n        return e;\n    }}\n    let [x, y] = p.pair;\n    {}let h = long_name.powi(2) * other_name.powi(3) + a;\n{}    let g = c - d;\n    g\n}}\n",
            terms(" + "),
            terms(" - "),
            items.join(", "),
            "{\n".repeat(deep),
            "}\n".repeat(deep),
        );
        let (hollow, runs, _) = super::hollow(&source);
        assert_eq!(runs.iter().map(Vec::len).collect::<Vec<_>>(), [1, 2, 1, 1]);
        assert!(super::rust_whole(&hollow).unwrap().contains(super::HOLE));
        let whole = super::rust_whole(&source).unwrap();
        assert_eq!(super::rust(&source).unwrap(), whole);
        // The deep statement is rustfmt's own (laid out here it cannot be).
        let h = "let h = long_name.powi(2) * other_name.powi(3) + a;";
        let h = Line::parse(h).unwrap();
        assert!(h.lay_out(4 * (deep + 1)).is_err());
    }

    /// One rustfmt process for several sources, and the layout beside
    /// rustfmt (a run indented as rustfmt indents it, and one not), give
    /// what formatting each alone gives.
    #[test]
    fn many_and_overlapped_are_rust() {
        let a =
            "//! A.\npub fn f(p:&P)->f64{\n    let a=p.x*2.0;\n    let b = a + p.y;\n    b\n}\n";
        let b = "//! B.\npub fn g(p:&P)->f64{\n  let c = p.x - p.y;\n        let d = c * c;\n    if c > 0.0 {\n    let e = d + 1.0;\n    return e;\n    }\n    d\n}\n";
        let each: Vec<String> = [a, b].iter().map(|s| super::rust(s).unwrap()).collect();
        assert_eq!(super::rust_many(&[a, b]).unwrap(), each);
        assert_eq!(super::rust_overlapped(a).unwrap(), each[0]);
        assert_eq!(super::rust_overlapped(b).unwrap(), each[1]);
        let e = super::rust_many(&[a, "pub fn f( {"]).unwrap_err();
        assert!(e.contains("rustfmt refused"), "{e}");
    }

    #[test]
    fn rust_that_does_not_parse_is_an_error() {
        let e = super::rust("pub fn f( {").unwrap_err();
        assert!(e.contains("rustfmt refused"), "{e}");
    }

    /// Random statements from a fixed seed, the same on every run.
    struct Rng(SmallRng);

    impl Rng {
        fn below(&mut self, n: usize) -> usize {
            self.0.random_range(0..n)
        }

        fn name(&mut self) -> String {
            let len = 1 + self.below(28);
            let letters = b"abcdefghijklmnopqrstuvwxyz_0123456789";
            let mut name = String::from("v");
            for _ in 1..len {
                name.push(letters[self.below(letters.len())] as char);
            }
            name
        }

        fn atom(&mut self) -> String {
            let name = self.name();
            match self.below(9) {
                0 => format!("p.{name}"),
                1 => format!("{name}.powi(2)"),
                2 => "2.0".to_string(),
                3 => format!("T::from(p.{})", &name[..name.len().min(12)]),
                4 => format!("shared[{}]", self.below(2000)),
                5 => format!("{name}.sqrt()"),
                _ => name,
            }
        }

        /// An expression of binding strength at least `at_least` (0: a
        /// sum, 1: a product, 2: an operand of unary minus).
        fn expr(&mut self, depth: usize, at_least: u8) -> String {
            if depth == 0 {
                return self.atom();
            }
            let (text, strength) = match self.below(8) {
                0..=2 => {
                    let mut s = self.expr(depth - 1, 1);
                    for _ in 0..1 + self.below(9) {
                        let op = if self.below(2) == 0 { "+" } else { "-" };
                        s = format!("{s} {op} {}", self.expr(depth - 1, 1));
                    }
                    (s, 0)
                }
                3 | 4 => {
                    let mut s = self.expr(depth - 1, 2);
                    for _ in 0..1 + self.below(4) {
                        let op = if self.below(3) == 0 { "/" } else { "*" };
                        s = format!("{s} {op} {}", self.expr(depth - 1, 2));
                    }
                    (s, 1)
                }
                5 => (format!("-{}", self.expr(depth - 1, 2)), 2),
                6 => (format!("({})", self.expr(depth - 1, 0)), 2),
                _ => (self.atom(), 2),
            };
            if strength < at_least {
                format!("({text})")
            } else {
                text
            }
        }
    }

    /// Random statements, short and long, shallow and deeply nested, at
    /// four indents, laid out here and by rustfmt: the same, and most of
    /// them laid out here.
    #[test]
    fn random_statements_are_laid_out_as_rustfmt_lays_them_out() {
        let mut rng = Rng(SmallRng::seed_from_u64(0x9e37_79b9_7f4a_7c15));
        let mut lines = Vec::new();
        for i in 0..700 {
            let indent = 4 * (1 + rng.below(4));
            let line = if i % 50 == 49 {
                let items: Vec<String> = (0..8 + rng.below(40)).map(|_| rng.name()).collect();
                format!(
                    "let [{}] = *{};",
                    items.join(", "),
                    rng.name().chars().take(12).collect::<String>()
                )
            } else {
                let (name, depth) = (rng.name(), 1 + rng.below(4));
                format!("let {name} = {};", rng.expr(depth, 0))
            };
            lines.push((indent, line));
        }
        let parsed: Vec<(usize, Line)> = lines
            .iter()
            .filter_map(|(indent, line)| Some((*indent, Line::parse(line)?)))
            .collect();
        let taken: Vec<(usize, &Line)> = parsed.iter().map(|(i, l)| (*i, l)).collect();
        let by_rustfmt = super::rustfmt_statements(&taken).unwrap();
        let (mut laid, mut multiline) = (0, 0);
        for ((indent, line), expected) in taken.iter().zip(&by_rustfmt) {
            if let Ok(ours) = line.lay_out(*indent) {
                assert_eq!(&ours, expected, "{}", line.source());
                laid += 1;
                multiline += usize::from(ours.trim_end().contains('\n'));
            }
        }
        assert!(parsed.len() > 600, "{} of 700 parsed", parsed.len());
        assert!(
            laid * 10 >= parsed.len() * 9,
            "{laid} of {} laid out",
            parsed.len()
        );
        assert!(multiline > 200, "only {multiline} over several lines");
    }
}
