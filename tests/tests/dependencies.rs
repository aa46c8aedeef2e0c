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

/// The library without its default features leaves out the command and
/// its dependencies: the Python extension and library users need none of
/// clap, plotters, resvg, the ODE solver, the progress bars or the lab's
/// web server.
#[test]
fn the_library_leaves_out_the_command() {
    let lean = tree("whipple", &["--no-default-features"]);
    for banned in [
        "clap",
        "plotters",
        "resvg",
        "ode_solvers",
        "indicatif",
        "axum",
        "tokio",
    ] {
        assert!(
            !depends_on(&lean, banned),
            "whipple without default features depends on {banned}:\n{lean}"
        );
    }
    let full = tree("whipple", &[]);
    for wanted in ["clap", "plotters", "resvg", "ode_solvers", "axum", "tokio"] {
        assert!(depends_on(&full, wanted), "the command needs {wanted}");
    }
}

/// The C interface builds on the analysis and the simulation alone: a C
/// program linking it carries no command, plots or web server.
#[test]
fn the_c_interface_leaves_out_the_command() {
    let capi = tree("whipple-capi", &[]);
    assert!(depends_on(&capi, "ode_solvers"), "{capi}");
    for banned in ["clap", "plotters", "resvg", "indicatif", "axum", "tokio"] {
        assert!(
            !depends_on(&capi, banned),
            "whipple-capi depends on {banned}:\n{capi}"
        );
    }
}

/// The modules of `derive` (module path → the source with comments
/// removed).
fn derive_modules() -> std::collections::BTreeMap<String, String> {
    let root = whipple_tests::workspace_root().join("derive/src");
    let mut out = std::collections::BTreeMap::new();
    let mut stack = vec![root.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            let relative = path.strip_prefix(&root).unwrap().with_extension("");
            let mut parts: Vec<String> = relative
                .iter()
                .map(|p| p.to_string_lossy().into_owned())
                .collect();
            if matches!(
                parts.last().map(String::as_str),
                Some("mod" | "lib" | "main")
            ) {
                parts.pop();
            }
            let text: String = std::fs::read_to_string(&path)
                .unwrap()
                .lines()
                .map(|l| l.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            out.insert(parts.join("::"), text);
        }
    }
    out
}

/// Which modules each module of `derive` uses, by its `crate::…` and
/// `super::…` paths.
fn derive_imports() -> std::collections::BTreeMap<String, std::collections::BTreeSet<String>> {
    let modules = derive_modules();
    let mut graph = std::collections::BTreeMap::new();
    for (name, text) in &modules {
        let mut uses = std::collections::BTreeSet::new();
        for (prefix, base) in [("crate::", String::new()), ("super::", parent(name))] {
            for (i, _) in text.match_indices(prefix) {
                let path: String = text[i + prefix.len()..]
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                    .collect();
                let segments: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
                // The longest prefix of the path that is a module.
                let target = (1..=segments.len().min(2)).rev().find_map(|n| {
                    let m = [base.as_str()]
                        .into_iter()
                        .filter(|b| !b.is_empty())
                        .chain(segments[..n].iter().copied())
                        .collect::<Vec<_>>()
                        .join("::");
                    modules.contains_key(&m).then_some(m)
                });
                if let Some(target) = target.filter(|t| t != name) {
                    uses.insert(target);
                }
            }
        }
        graph.insert(name.clone(), uses);
    }
    graph
}

fn parent(module: &str) -> String {
    module
        .rsplit_once("::")
        .map_or(String::new(), |(p, _)| p.to_string())
}

/// A cycle in `graph`, if there is one.
fn cycle(
    graph: &std::collections::BTreeMap<String, std::collections::BTreeSet<String>>,
) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        graph: &std::collections::BTreeMap<String, std::collections::BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut std::collections::BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|p| p == node) {
            return Some(path[i..].to_vec());
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.to_string());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(c) = visit(next, graph, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(node.to_string());
        None
    }
    let mut done = std::collections::BTreeSet::new();
    graph
        .keys()
        .find_map(|n| visit(n, graph, &mut Vec::new(), &mut done))
}

/// `derive` reads one way: no module imports one that imports it back,
/// whether among its top-level modules (model ← tools ← the routes ←
/// closed forms ← emit, verify) or among the files of one of them.
#[test]
fn derive_has_no_import_cycle() {
    let graph = derive_imports();
    assert!(graph.len() > 30 && graph.values().any(|u| u.contains("model::symbols")));
    if let Some(c) = cycle(&graph) {
        panic!("an import cycle in derive: {}", c.join(" → "));
    }
    let mut top: std::collections::BTreeMap<String, std::collections::BTreeSet<String>> =
        Default::default();
    for (module, uses) in &graph {
        let head = |m: &str| m.split("::").next().unwrap_or("").to_string();
        let entry = top.entry(head(module)).or_default();
        entry.extend(uses.iter().map(|u| head(u)).filter(|u| *u != head(module)));
    }
    if let Some(c) = cycle(&top) {
        panic!(
            "an import cycle among derive's top-level modules: {}",
            c.join(" → ")
        );
    }
}
