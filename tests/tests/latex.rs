//! The generated LaTeX appendix: on its own, and pasted into papers of the
//! classes people submit to (article in one and two columns, IEEEtran,
//! revtex4-2, elsarticle), with and without hyperref — every time without
//! a single warning, overfull or underfull box; and in the paper's form.

use std::path::{Path, PathBuf};
use std::process::Command;

use whipple_tests::{have, workspace_root};

fn tex_dir() -> PathBuf {
    workspace_root().join("generated/tex")
}

/// Whether TeX is there (and, with `class`, that class); CI fails without.
fn tex_available(class: Option<&str>) -> bool {
    let mut ok = have("pdflatex") && have("bibtex");
    if let Some(class) = class {
        ok &= Command::new("kpsewhich")
            .arg(format!("{class}.cls"))
            .output()
            .is_ok_and(|o| o.status.success());
    }
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "pdflatex, bibtex or {class:?} is missing, and CI is set: install \
             texlive-latex-base and texlive-publishers"
        );
        println!("SKIPPED: no pdflatex/bibtex/{class:?} (apt-get install texlive-publishers)");
    }
    ok
}

/// What lies between the BEGIN and END APPENDIX markers of whipple.tex.
fn block() -> String {
    block_of("whipple.tex")
}

/// What lies between the BEGIN and END APPENDIX markers of `file`.
fn block_of(file: &str) -> String {
    let text = std::fs::read_to_string(tex_dir().join(file)).unwrap();
    let start = text.find("% BEGIN APPENDIX\n").expect("a BEGIN marker");
    let end = text.find("% END APPENDIX\n").expect("an END marker");
    text[start..end + "% END APPENDIX\n".len()].to_string()
}

/// Compiles `main.tex` in `dir` as an author would (pdflatex, bibtex,
/// pdflatex twice) and returns the last log.
fn compile(dir: &Path) -> String {
    std::fs::copy(tex_dir().join("whipple.bib"), dir.join("whipple.bib")).unwrap();
    for program in ["pdflatex", "bibtex", "pdflatex", "pdflatex"] {
        let mut command = Command::new(program);
        if program == "pdflatex" {
            command.args(["-halt-on-error", "-interaction=nonstopmode"]);
        }
        let out = command.arg("main").current_dir(dir).output().unwrap();
        assert!(
            out.status.success(),
            "{program} failed in {}:\n{}",
            dir.display(),
            String::from_utf8_lossy(&out.stdout)
        );
        if program == "bibtex" {
            // revtex4-2's own style always reports how it was configured
            // ("Warning--jnrlst (dependency: not reversed)"): not about us.
            let blg = std::fs::read_to_string(dir.join("main.blg")).unwrap_or_default();
            let warnings: Vec<&str> = blg
                .lines()
                .filter(|l| l.starts_with("Warning--") && !l.contains("jnrlst"))
                .collect();
            assert!(
                warnings.is_empty(),
                "bibtex warns:\n{}",
                warnings.join("\n")
            );
        }
    }
    std::fs::read_to_string(dir.join("main.log")).unwrap()
}

/// Every warning, overfull and underfull box a log reports.
fn problems(log: &str) -> Vec<String> {
    let lines: Vec<&str> = log.lines().collect();
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let bad = [
            "Warning",
            "Overfull",
            "Underfull",
            "Missing character",
            "undefined",
        ]
        .iter()
        .any(|w| line.contains(w));
        if bad {
            let context = lines[i..(i + 3).min(lines.len())].join(" | ");
            out.push(context);
        }
    }
    out
}

/// `file` compiled on its own: its log's problems and its page count.
fn standalone(file: &str) -> (Vec<String>, u32) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(tex_dir().join(file), dir.path().join("main.tex")).unwrap();
    let log = compile(dir.path());
    let pages = log
        .lines()
        .find_map(|l| l.strip_prefix("Output written on main.pdf ("))
        .and_then(|l| l.split(' ').next())
        .and_then(|n| n.parse::<u32>().ok())
        .expect("the page count");
    (problems(&log), pages)
}

#[test]
fn the_standalone_appendix_compiles_without_a_warning() {
    if !tex_available(None) {
        return;
    }
    let (problems, pages) = standalone("whipple.tex");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    println!("standalone: {pages} pages, no warnings");
    assert!(pages <= 4, "{pages} pages");
}

/// The leaning rider's appendix on its own: no warning, and the entries
/// it shows in the paper's notation.
#[test]
fn the_leaning_riders_appendix_compiles_without_a_warning() {
    if !tex_available(None) {
        return;
    }
    let (problems, pages) = standalone("whipple-rider-lean.tex");
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    println!("the leaning rider's appendix: {pages} pages, no warnings");
    assert!(pages <= 3, "{pages} pages");
    let text = std::fs::read_to_string(tex_dir().join("whipple-rider-lean.tex")).unwrap();
    for form in [
        r"m_{B'} &= m_B + {m_G}",
        r"z_{GJ} &= {z_G} - {z_J}",
        r"M_{\phi_{r}\phi_{r}} &= {I_{Gxx}} + {m_G} {z_{GJ}}^{2}",
        r"C_{0\phi_{r}\phi_{r}} &= {c_r}",
        r"K_{s\phi_{r}\phi_{r}} &= {k_r}",
    ] {
        assert!(text.contains(form), "{form}");
    }
    for label in text.split(r"\label{").skip(1) {
        assert!(label.starts_with("whipple:rider-"), "{label}");
    }
}

/// A host paper of `class` with its own equations, its own appendix and
/// its own bibliography style, with `block` pasted after its appendix.
fn host(class: &str, options: &str, hyperref: bool, block: &str) -> String {
    let front = match class {
        "revtex4-2" => {
            "\\title{A host paper}\n\\author{A. Author}\n\\affiliation{A University}\n\
             \\begin{abstract}An abstract.\\end{abstract}\n\\maketitle\n"
        }
        "elsarticle" => {
            "\\begin{frontmatter}\n\\title{A host paper}\n\\author{A. Author}\n\
             \\affiliation{organization={A University}, country={Nowhere}}\n\
             \\begin{abstract}An abstract.\\end{abstract}\n\\end{frontmatter}\n"
        }
        _ => "\\title{A host paper}\n\\author{A. Author}\n\\maketitle\n",
    };
    let style = match class {
        "IEEEtran" => "\\bibliographystyle{IEEEtran}\n",
        "elsarticle" => "\\bibliographystyle{elsarticle-num}\n",
        "revtex4-2" => "",
        _ => "\\bibliographystyle{plain}\n",
    };
    let hyperref = if hyperref {
        "\\usepackage{hyperref}\n"
    } else {
        ""
    };
    // The host cites the paper itself, so that its bibliography is not
    // empty without the block either.
    format!(
        "\\documentclass[{options}]{{{class}}}\n\\usepackage{{amsmath}}\n{hyperref}\
         \\begin{{document}}\n{front}\
         \\section{{Introduction}}\nThe host's own equation \\cite{{whipple:meijaard2007}},\n\
         \\begin{{equation}}\n  a = b, \\label{{eq:own}}\n\\end{{equation}}\n\
         and more text.\n\
         \\appendix\n\\section{{The host's own appendix}}\n\
         \\begin{{equation}}\n  c = d \\label{{eq:own-appendix}}\n\\end{{equation}}\n\
         {block}\
         {style}\\bibliography{{whipple}}\n\\end{{document}}\n"
    )
}

/// A problem without its line numbers, to compare host logs.
fn unplaced(problem: &str) -> String {
    problem
        .split(" | ")
        .next()
        .unwrap_or_default()
        .split(" at line")
        .next()
        .unwrap_or_default()
        .split(" in paragraph")
        .next()
        .unwrap_or_default()
        .to_string()
}

/// A document class and its options.
type Class<'a> = (&'a str, &'a str);

/// `block` pasted into `class` (with and without hyperref), each host
/// compiled bare and with the block: the problems the block causes beyond
/// the class's own.
fn problems_in_class(class: &str, options: &str, block: &str) -> Vec<String> {
    let mut failures = Vec::new();
    for hyperref in [false, true] {
        // What the class says of the host alone (elsarticle's footline is
        // 2.6 pt too wide whatever the paper) is not the block's doing.
        let bare = tempfile::tempdir().unwrap();
        std::fs::write(
            bare.path().join("main.tex"),
            host(class, options, hyperref, ""),
        )
        .unwrap();
        let baseline: Vec<String> = problems(&compile(bare.path()))
            .iter()
            .map(|p| unplaced(p))
            .collect();
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(
            dir.path().join("main.tex"),
            host(class, options, hyperref, block),
        )
        .unwrap();
        let log = compile(dir.path());
        let found: Vec<String> = problems(&log)
            .into_iter()
            .filter(|p| !baseline.contains(&unplaced(p)))
            .collect();
        println!(
            "{class}[{options}] {}: {} problems of its own, {} of the block",
            if hyperref {
                "with hyperref"
            } else {
                "without hyperref"
            },
            baseline.len(),
            found.len()
        );
        for p in found {
            failures.push(format!("{class}[{options}] hyperref={hyperref}: {p}"));
        }
    }
    failures
}

/// Compiles `block` pasted into each class (with and without hyperref)
/// and returns the problems it causes beyond the class's own, and the
/// classes skipped because `available` says they are missing (the rest
/// are compiled still). The classes are compiled side by side, one
/// thread each (pdflatex runs are independent); their problems are
/// reported in the order of `classes`.
fn problems_in_classes(
    classes: &[(&str, &str)],
    block: &str,
    available: impl Fn(&str) -> bool,
) -> (Vec<String>, Vec<String>) {
    let (present, missing): (Vec<Class>, Vec<Class>) =
        classes.iter().partition(|(class, _)| available(class));
    let skipped = missing.iter().map(|(class, _)| class.to_string()).collect();
    let failures = std::thread::scope(|scope| {
        let runs: Vec<_> = present
            .iter()
            .map(|&(class, options)| scope.spawn(move || problems_in_class(class, options, block)))
            .collect();
        runs.into_iter()
            .flat_map(|run| run.join().expect("a class's compilation panicked"))
            .collect()
    });
    (failures, skipped)
}

#[test]
fn the_pasted_appendix_compiles_without_a_warning_in_every_class() {
    let classes = [
        ("article", "10pt"),
        ("article", "10pt,twocolumn"),
        ("IEEEtran", "journal"),
        ("revtex4-2", "aps,prl,twocolumn,10pt"),
        ("elsarticle", "preprint,12pt"),
        ("elsarticle", "final,5p,twocolumn"),
    ];
    // Both appendices pasted one after the other, as a paper on the
    // leaning rider would: their labels, tables and equations side by side.
    let both = block() + &block_of("whipple-rider-lean.tex");
    let (failures, skipped) =
        problems_in_classes(&classes, &both, |class| tex_available(Some(class)));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    println!("skipped (not installed): {skipped:?}");
}

/// A class that is missing skips itself only: the classes after it are
/// still compiled and their problems still reported (the loop once
/// returned at the first missing class, dropping what it had found).
#[test]
fn a_missing_class_skips_only_itself() {
    if !tex_available(Some("article")) {
        return;
    }
    let overfull = "\\noindent\\hbox to 2\\textwidth{x\\hfil}\n";
    let classes = [("nosuchclass", ""), ("article", "10pt")];
    let (failures, skipped) =
        problems_in_classes(&classes, overfull, |class| class != "nosuchclass");
    assert_eq!(skipped, ["nosuchclass"]);
    assert!(
        failures
            .iter()
            .any(|f| f.contains("article") && f.contains("Overfull")),
        "{failures:?}"
    );
}

/// The LaTeX shows the paper's forms (from the presentation rules), not
/// the evaluation forms of the code.
#[test]
fn entries_print_in_the_papers_form() {
    let text = block();
    for display in [
        r"M_{\delta\delta} &= I_{A\lambda\lambda} + 2 \mu I_{A\lambda z} + \mu^{2} I_{Tzz}",
        r"I_{Txz} &= I_{Bxz} + I_{Hxz} + m_F w r_F - m_B x_B z_B \nonumber\\
  &\quad {}- m_H x_H z_H",
        r"u_A &= \left(x_A - w - c\right) \cos\lambda - z_A \sin\lambda",
        r"\frac{I_{A\lambda z}}{w} \cos\lambda + \mu \left(S_A + \frac{I_{Tzz}}{w} \cos\lambda\right)",
        r"M_{\phi\delta} = M_{\delta\phi} &= I_{A\lambda x} + \mu I_{Txz}",
        r"K_{2\phi\phi} = K_{2\delta\phi} &= 0",
        r"K_{2\delta\delta} &= \frac{S_A + S_F \sin\lambda}{w} \cos\lambda",
        r"I_{Txx} &= I_{Rxx} + I_{Bxx} + I_{Hxx} + I_{Fxx} \nonumber\\
  &\quad {}+ m_R r_R^{2} + m_B z_B^{2} + m_H z_H^{2} + m_F r_F^{2}",
        r"S_A &= m_A u_A + \mu m_T x_T",
    ] {
        assert!(text.contains(display), "not in the appendix: {display}");
    }
    // Host-safe: no \tag, every label namespaced, a \cite, no shell command.
    assert!(!text.contains(r"\tag"));
    for label in text.split(r"\label{").skip(1) {
        assert!(label.starts_with("whipple:"), "{label}");
    }
    assert!(text.contains(r"\cite{whipple:meijaard2007}"));
    assert!(!text.contains("cargo") && !text.contains(r"\texttt"));
    // The matrices in the paper's order: M, K0, K2, C1.
    let at = |label: &str| text.find(&format!(r"\label{{whipple:{label}}}")).unwrap();
    assert!(at("m") < at("k0") && at("k0") < at("k2") && at("k2") < at("c1"));
}

/// The nonlinear equations' document compiles on its own without a
/// warning or an overfull line, and says how many quantities and terms it
/// prints (the counts it states are the document's own).
#[test]
fn the_nonlinear_document_compiles_without_a_warning() {
    if !tex_available(None) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(tex_dir().join("whipple-nonlinear.tex")).unwrap();
    std::fs::write(dir.path().join("main.tex"), &text).unwrap();
    let out = Command::new("pdflatex")
        .args(["-halt-on-error", "-interaction=nonstopmode", "main"])
        .current_dir(dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    let log = std::fs::read_to_string(dir.path().join("main.log")).unwrap();
    let problems = problems(&log);
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    // "Below are the N quantities defined by a formula, T terms in all":
    // N rows start with a name, and the terms are there.
    let rows = text.lines().filter(|l| l.contains(" &= ")).count();
    let stated = text
        .split("Below are the ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse::<usize>().ok())
        .expect("the count of quantities");
    assert_eq!(rows, stated);
    assert!(text.contains("terms in all"));
}
