//! Rendering the derivation as Rust, C and LaTeX through the tera
//! templates in `templates/`.

pub mod appendix;
mod dialects;
pub mod expr;
mod format;
mod layout;
mod nonlinear;
pub mod presentation;
mod principal;
mod rider;

use std::sync::Arc;
use std::thread::JoinHandle;

use serde::Serialize;
use symbolica::atom::{Atom, AtomCore};
use tera::{Context, Tera};

use crate::canonical::MATRICES;
use crate::closed_forms::Derivation;
use crate::closed_forms::programs::Programs;
use crate::model::intermediates::INTERMEDIATES;
use crate::model::parameters::{PARAMETERS, Value};
use crate::program::Program;
use crate::tools::output::File;
use dialects::{Code, Latex, Local};
use expr::print;

/// The command that regenerates every file, named in each header.
pub const COMMAND: &str = "cargo run -p derive";

/// When a template can be rendered, in the order of the derivations
/// ([`crate::derive_all`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    /// After the Whipple's linear closed forms, their programs and the
    /// principal parameterization.
    Linear,
    /// After the Whipple's Jacobian and equilibrium programs: its
    /// nonlinear files.
    Nonlinear,
    /// After the leaning rider's linear and nonlinear equations: its
    /// files, its appendix (whose printing creates symbols) and the C
    /// (which holds every model).
    Last,
}

impl Stage {
    /// The `--timings` line of its rendering, which runs beside the
    /// derivation for all but the last.
    fn phase(self) -> &'static str {
        match self {
            Stage::Linear => "rendering and formatting the linear files (beside)",
            Stage::Nonlinear => "rendering and formatting the nonlinear files (beside)",
            Stage::Last => "rendering and formatting the last files",
        }
    }
}

/// Each template, the file it renders and when it can be rendered.
const TEMPLATES: [(&str, &str, &str, Stage); 12] = [
    (
        "parameters.rs.tera",
        include_str!("../../../templates/parameters.rs.tera"),
        "generated/src/parameters.rs",
        Stage::Linear,
    ),
    (
        "closed_forms.rs.tera",
        include_str!("../../../templates/closed_forms.rs.tera"),
        "generated/src/closed_forms.rs",
        Stage::Linear,
    ),
    (
        "principal.rs.tera",
        include_str!("../../../templates/principal.rs.tera"),
        "generated/src/principal.rs",
        Stage::Linear,
    ),
    (
        "rider_lean.rs.tera",
        include_str!("../../../templates/rider_lean.rs.tera"),
        "generated/src/rider_lean.rs",
        Stage::Last,
    ),
    (
        "rider_lean_nonlinear.rs.tera",
        include_str!("../../../templates/rider_lean_nonlinear.rs.tera"),
        "generated/src/rider_lean_nonlinear.rs",
        Stage::Last,
    ),
    (
        "nonlinear.rs.tera",
        include_str!("../../../templates/nonlinear.rs.tera"),
        "generated/src/nonlinear.rs",
        Stage::Nonlinear,
    ),
    (
        "whipple-nonlinear.tex.tera",
        include_str!("../../../templates/whipple-nonlinear.tex.tera"),
        "generated/tex/whipple-nonlinear.tex",
        Stage::Nonlinear,
    ),
    (
        "whipple.h.tera",
        include_str!("../../../templates/whipple.h.tera"),
        "generated/c/whipple.h",
        Stage::Last,
    ),
    (
        "whipple.c.tera",
        include_str!("../../../templates/whipple.c.tera"),
        "generated/c/whipple.c",
        Stage::Last,
    ),
    (
        "whipple.tex.tera",
        include_str!("../../../templates/whipple.tex.tera"),
        "generated/tex/whipple.tex",
        Stage::Linear,
    ),
    (
        "whipple-rider-lean.tex.tera",
        include_str!("../../../templates/whipple-rider-lean.tex.tera"),
        "generated/tex/whipple-rider-lean.tex",
        Stage::Last,
    ),
    (
        "whipple.bib.tera",
        include_str!("../../../templates/whipple.bib.tera"),
        "generated/tex/whipple.bib",
        Stage::Linear,
    ),
];

#[derive(Serialize)]
struct ParameterContext {
    field: &'static str,
    bicycle_parameters: &'static str,
    /// The `Parameter` variant: BicycleParameters' name, first letter
    /// upper case (`IBxx`, `Lam`, `RR`).
    variant: String,
    unicode: &'static str,
    latex: &'static str,
    unit: &'static str,
    unit_latex: &'static str,
    description: &'static str,
    rust_value: String,
    c_value: String,
    latex_value: String,
}

#[derive(Serialize)]
struct IntermediateContext {
    field: &'static str,
    unicode: &'static str,
    latex: &'static str,
    equation: &'static str,
    /// The equation tag in the LaTeX appendix (A.6a where A.6 has two).
    tag: String,
    /// Which display of the appendix shows it: 0 the whole bicycle
    /// (A.1)–(A.7), 1 the front assembly (A.8)–(A.16), 2 the rest.
    block: usize,
    description: &'static str,
    /// Expression with parameters as `p.x` and earlier quantities as locals.
    rust: String,
    /// Expression with parameters as `p->x` and earlier quantities as `q->x`.
    c: String,
    /// The definition in LaTeX, broken into lines.
    definition: Vec<String>,
}

#[derive(Serialize)]
struct EntryContext {
    /// `m_phi_delta`
    function: String,
    /// `M_φδ`
    unicode: String,
    /// `M_{\phi\delta}`
    latex_name: String,
    equation: &'static str,
    /// Expression over `q.x` (intermediates) and `p.x` (parameters).
    rust: String,
    /// Expression over `q.x` and `p->x`.
    c: String,
    latex: Vec<String>,
    /// The entry is identically zero.
    zero: bool,
}

#[derive(Serialize)]
struct MatrixContext {
    /// The align rows of the whole matrix: equal entries share a row
    /// (`M_φδ = M_δφ &= …`, `K_2φφ = K_2δφ &= 0`).
    rows: Vec<String>,
    name: &'static str,
    text: &'static str,
    latex: &'static str,
    equation: &'static str,
    entries: Vec<EntryContext>,
}

/// Every template, parsed. Needs no symbolica, so it can run on any
/// thread (regeneration parses them while the derivation runs).
pub fn templates() -> Result<Tera, String> {
    let mut tera = Tera::default();
    for (name, text, _, _) in TEMPLATES {
        tera.add_raw_template(name, text)
            .map_err(|e| format!("templates/{name}: {}", describe(&e)))?;
    }
    Ok(tera)
}

/// The generated files being rendered and formatted, each stage on a
/// thread of its own as soon as its derivations are done, while the
/// worker derives the next: [`Rendering::linear`], [`Rendering::nonlinear`],
/// then [`Rendering::finish`], which renders the last files and returns
/// every file.
pub struct Rendering {
    tera: Arc<Tera>,
    /// Each stage begun: its context and its files, once done.
    begun: Vec<JoinHandle<Result<Rendered, String>>>,
}

/// A stage's context, given back for the last stage, and its files.
type Rendered = (Context, Vec<File>);

impl Rendering {
    /// Nothing begun yet, with the templates parsed ([`templates`]).
    pub fn new(tera: Tera) -> Rendering {
        Rendering {
            tera: Arc::new(tera),
            begun: Vec::new(),
        }
    }

    /// Renders and formats `stage`'s templates with `context` on another
    /// thread.
    fn begin(&mut self, stage: Stage, context: Context) {
        let tera = Arc::clone(&self.tera);
        self.begun.push(std::thread::spawn(move || {
            let start = std::time::Instant::now();
            let files = render_stage(&tera, &context, stage)?;
            crate::tools::timing::since(stage.phase(), start);
            Ok((context, files))
        }));
    }

    /// Prints what the Whipple's linear files need (its closed forms,
    /// their programs, the principal parameterization) and begins
    /// rendering them. Call on the symbolica worker.
    pub fn linear(&mut self, first: &crate::First) -> Result<(), String> {
        let d = &first.linear;
        let start = std::time::Instant::now();
        let mut context = Context::new();
        context.insert("command", COMMAND);
        context.insert("version", &version()?);
        context.insert("parameters", &parameters());
        context.insert("intermediates", &intermediates(d)?);
        context.insert("matrices", &matrices(d)?);
        context.insert("characteristic", &characteristic(d)?);
        context.insert("control", &control(d)?);
        context.insert("programs", &programs(&first.programs)?);
        context.insert("principal", &principal::context(&first.principal)?);
        context.insert(
            "forward",
            &entry(
                "forward_inertia",
                "m_θR".into(),
                r"m_{\theta_R}".into(),
                "5.2",
                &d.simplified.forward_inertia,
            )?,
        );
        context.insert(
            "pitch",
            &latex_lines(r"\theta_B", &presentation::expanded(&d.pitch)?)
                .map_err(|e| format!("the pitch θ_B: {e}"))?,
        );
        crate::tools::timing::since("printing the linear files' expressions", start);
        self.begin(Stage::Linear, context);
        Ok(())
    }

    /// Prints what the Whipple's nonlinear files need (its nonlinear
    /// equations and their programs) and begins rendering them. Call on
    /// the symbolica worker.
    pub fn nonlinear(
        &mut self,
        nl: &crate::nonlinear::Nonlinear,
        turns: &crate::Turns,
    ) -> Result<(), String> {
        let start = std::time::Instant::now();
        let mut context = Context::new();
        context.insert("command", COMMAND);
        context.insert(
            "nonlinear",
            &nonlinear::context(nl, &turns.jacobian, &turns.equilibrium)?,
        );
        context.insert("max_lets", &nonlinear::MAX_LETS);
        crate::tools::timing::since("printing the nonlinear files' expressions", start);
        self.begin(Stage::Nonlinear, context);
        Ok(())
    }

    /// Prints what the last files need (the leaning rider's linear and
    /// nonlinear equations, its appendix; the C and its header hold every
    /// model), renders and formats them, and returns every file, in the
    /// order of the templates. Call on the symbolica worker.
    pub fn finish(self, all: &crate::Derived) -> Result<Vec<File>, String> {
        let start = std::time::Instant::now();
        let mut last = Context::new();
        let (model, program) = &all.rider_lean;
        last.insert("rider", &rider::context(model, program)?);
        last.insert(
            "rider_nonlinear",
            &nonlinear::rider_context(&all.rider_nonlinear, model)?,
        );
        // The rider's LaTeX appendix creates symbols as it prints: after
        // every derivation, whose order they would change.
        last.insert("appendix", &appendix::context(model)?);
        crate::tools::timing::since("printing the last files' expressions", start);
        let start = std::time::Instant::now();
        let mut context = Context::new();
        let mut files = Vec::with_capacity(TEMPLATES.len());
        for stage in self.begun {
            let (c, f) = stage
                .join()
                .map_err(|_| "a thread rendering generated files panicked".to_string())??;
            context.extend(c);
            files.extend(f);
        }
        crate::tools::timing::since("waiting for the files rendered beside", start);
        let start = std::time::Instant::now();
        context.extend(last);
        files.extend(render_stage(&self.tera, &context, Stage::Last)?);
        crate::tools::timing::since(Stage::Last.phase(), start);
        // The files in the order of their templates.
        let order = |f: &File| TEMPLATES.iter().position(|(_, _, path, _)| *path == f.path);
        files.sort_by_key(order);
        // Dropping the context (every expression, printed) takes a few
        // milliseconds: not on the way out.
        std::thread::spawn(move || drop(context));
        Ok(files)
    }
}

/// The templates of `stage` rendered and, the Rust ones, formatted as
/// rustfmt formats them (none does symbolica work). The last stage's each
/// on a thread of its own, the worker being done; a stage beside the
/// worker's derivations one after another, on one thread, so that the
/// worker keeps a core to itself.
fn render_stage(tera: &Tera, context: &Context, stage: Stage) -> Result<Vec<File>, String> {
    let render = |name: &str, path: &'static str| -> Result<File, String> {
        let contents = tera
            .render(name, context)
            .map_err(|e| format!("templates/{name}: {}", describe(&e)))?;
        Ok(File { path, contents })
    };
    let templates = TEMPLATES.iter().filter(|(_, _, _, s)| *s == stage);
    if stage != Stage::Last {
        // Rendered one after another, the Rust files formatted by one
        // rustfmt process.
        let rendered = templates
            .map(|&(name, _, path, _)| render(name, path))
            .collect::<Result<Vec<File>, String>>()?;
        let (rust, other): (Vec<File>, Vec<File>) =
            rendered.into_iter().partition(|f| f.path.ends_with(".rs"));
        let sources: Vec<&str> = rust.iter().map(|f| f.contents.as_str()).collect();
        let names: Vec<&str> = rust.iter().map(|f| f.path).collect();
        let formatted = format::rust_many(&sources)
            .map_err(|e| format!("{} (rendered from templates/): {e}", names.join(", ")))?;
        let rust = rust.iter().zip(formatted).map(|(f, contents)| File {
            path: f.path,
            contents,
        });
        return Ok(rust.chain(other).collect());
    }
    // At the end a core is free for the layout beside rustfmt.
    let render_last = |name: &str, path: &'static str| -> Result<File, String> {
        let mut file = render(name, path)?;
        if path.ends_with(".rs") {
            file.contents = format::rust_overlapped(&file.contents)
                .map_err(|e| format!("templates/{name}: {e}"))?;
        }
        Ok(file)
    };
    std::thread::scope(|scope| {
        let jobs: Vec<_> = templates
            .map(|&(name, _, path, _)| (name, scope.spawn(move || render_last(name, path))))
            .collect();
        jobs.into_iter()
            .map(|(name, job)| {
                job.join()
                    .map_err(|_| format!("templates/{name}: the rendering thread panicked"))?
            })
            .collect()
    })
}

#[derive(Serialize)]
struct Version {
    major: u64,
    minor: u64,
    patch: u64,
    text: String,
}

/// whipple-generated's version, from its Cargo.toml, for the C header.
fn version() -> Result<Version, String> {
    let manifest = include_str!("../../../generated/Cargo.toml");
    let text = manifest
        .lines()
        .find_map(|l| l.strip_prefix("version = \""))
        .and_then(|l| l.strip_suffix('"'))
        .ok_or("generated/Cargo.toml: no `version = \"...\"` line")?;
    let parts: Vec<u64> = text
        .split('.')
        .map(str::parse)
        .collect::<Result<_, _>>()
        .map_err(|e| format!("generated/Cargo.toml: version {text}: {e}"))?;
    let [major, minor, patch] = parts[..] else {
        return Err(format!(
            "generated/Cargo.toml: version {text} is not MAJOR.MINOR.PATCH"
        ));
    };
    Ok(Version {
        major,
        minor,
        patch,
        text: text.to_string(),
    })
}

/// A tera error with its causes.
fn describe(e: &tera::Error) -> String {
    let mut text = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        text += &format!(": {s}");
        source = s.source();
    }
    text
}

fn parameters() -> Vec<ParameterContext> {
    PARAMETERS
        .iter()
        .map(|p| {
            let (rust_value, c_value, latex_value) = match p.benchmark {
                Value::Decimal(d) if d.contains('.') => (d.into(), d.into(), d.into()),
                Value::Decimal(d) => (format!("{d}.0"), format!("{d}.0"), d.into()),
                Value::PiOver(n) => (
                    format!("std::f64::consts::PI / {n}.0"),
                    format!("WHIPPLE_PI / {n}.0"),
                    format!(r"\pi/{n}"),
                ),
            };
            let mut name = p.bicycle_parameters.chars();
            let variant = name
                .next()
                .map(|first| first.to_ascii_uppercase().to_string() + name.as_str())
                .unwrap_or_default();
            ParameterContext {
                field: p.field,
                bicycle_parameters: p.bicycle_parameters,
                variant,
                unicode: p.unicode,
                latex: p.latex,
                unit: p.unit.text(),
                unit_latex: p.unit.latex(),
                description: p.description,
                rust_value,
                c_value,
                latex_value,
            }
        })
        .collect()
}

fn intermediates(d: &Derivation) -> Result<Vec<IntermediateContext>, String> {
    INTERMEDIATES
        .iter()
        .zip(d.definitions.iter().zip(&d.evaluated))
        .map(|(q, ((_, def), (_, code)))| {
            let shared = INTERMEDIATES
                .iter()
                .filter(|o| o.equation == q.equation)
                .position(|o| o.symbol == q.symbol)
                .filter(|_| {
                    INTERMEDIATES
                        .iter()
                        .filter(|o| o.equation == q.equation)
                        .count()
                        > 1
                });
            let tag = match shared {
                Some(i) => format!("{}{}", q.equation, (b'a' + i as u8) as char),
                None => q.equation.to_string(),
            };
            let wrap = |e: String| format!("({}) {}: {e}", q.equation, q.symbol);
            let number: usize = q
                .equation
                .trim_start_matches("A.")
                .parse()
                .map_err(|_| format!("{}: equation {} is not A.n", q.symbol, q.equation))?;
            Ok(IntermediateContext {
                block: match number {
                    ..=7 => 0,
                    8..=16 => 1,
                    _ => 2,
                },
                field: q.field,
                unicode: q.unicode,
                latex: q.latex,
                equation: q.equation,
                tag,
                description: q.description,
                rust: print(code, &Code::rust("")).map_err(wrap)?,
                c: print(code, &Code::c("q->")).map_err(wrap)?,
                definition: presentation::structural(def)
                    .and_then(|p| latex_lines(q.latex, &p))
                    .map_err(wrap)?,
            })
        })
        .collect()
}

fn matrices(d: &Derivation) -> Result<Vec<MatrixContext>, String> {
    MATRICES
        .iter()
        .zip(&d.simplified.entries)
        .map(|(&m, row)| {
            let entries: Vec<EntryContext> = (0..4)
                .map(|k| {
                    entry(
                        &m.entry_name(k),
                        m.entry_unicode(k),
                        m.entry_latex(k),
                        m.equation(),
                        &row[k],
                    )
                })
                .collect::<Result<_, _>>()?;
            // Entries equal to an earlier one join its row.
            let mut groups: Vec<(Vec<usize>, &Atom)> = Vec::new();
            for (k, e) in row.iter().enumerate() {
                match groups.iter_mut().find(|(_, first)| *first == e) {
                    Some((members, _)) => members.push(k),
                    None => groups.push((vec![k], e)),
                }
            }
            let mut rows = Vec::new();
            for (members, e) in groups {
                let names: Vec<String> = members.iter().map(|&k| m.entry_latex(k)).collect();
                let presented = presentation::expanded(e)?;
                rows.extend(latex_lines(&names.join(" = "), &presented)?);
            }
            Ok(MatrixContext {
                rows,
                name: m.name(),
                text: m.text(),
                latex: m.latex(),
                equation: m.equation(),
                entries,
            })
        })
        .collect()
}

/// The pairs of [`ControlContext`], output then input, as the LaTeX names them.
const PAIRS: [(&str, &str, &str); 4] = [
    (r"\phi", r"T_\phi", "lean from lean torque"),
    (r"\phi", r"T_\delta", "lean from steer torque"),
    (r"\delta", r"T_\phi", "steer from lean torque"),
    (r"\delta", r"T_\delta", "steer from steer torque"),
];

#[derive(Serialize)]
struct ControlTerm {
    /// Index of the pair, 2 × output + input.
    pair: usize,
    /// Power of s (0 for the controllability resultant).
    k: usize,
    /// Power of v.
    j: usize,
    rust: String,
    c: String,
}

#[derive(Serialize)]
struct ControlDisplay {
    description: &'static str,
    label: String,
    rows: Vec<String>,
}

#[derive(Serialize)]
struct ControlContext {
    /// Rust pattern that binds the entries the numerators use.
    numerator_bindings: String,
    numerators: Vec<ControlTerm>,
    /// The same for the controllability resultant.
    controllability_bindings: String,
    controllability: Vec<ControlTerm>,
    numerator_latex: Vec<ControlDisplay>,
    controllability_latex: Vec<String>,
}

fn control(d: &Derivation) -> Result<ControlContext, String> {
    let ch = &d.characteristic;
    let syms = crate::model::symbols::symbols();
    let wrap = |what: String| move |e: String| format!("{what}: {e}");
    let mut numerators = Vec::new();
    for (pair, n) in ch.numerators.iter().enumerate() {
        for (k, row) in n.iter().enumerate() {
            for (j, a) in row.iter().enumerate() {
                if a.is_zero() {
                    continue;
                }
                let what = format!("numerator {pair}, s^{k} v^{j}");
                numerators.push(ControlTerm {
                    pair,
                    k,
                    j,
                    rust: print(a, &Code::rust("")).map_err(wrap(what.clone()))?,
                    c: print(a, &Code::c("")).map_err(wrap(what))?,
                });
            }
        }
    }
    let mut controllability = Vec::new();
    for (j, a) in ch.steer_controllability.iter().enumerate() {
        if a.is_zero() {
            continue;
        }
        let what = format!("steer controllability, v^{j}");
        controllability.push(ControlTerm {
            pair: 0,
            k: 0,
            j,
            rust: print(a, &Code::rust("")).map_err(wrap(what.clone()))?,
            c: print(a, &Code::c("")).map_err(wrap(what))?,
        });
    }
    let numerator_latex = PAIRS
        .iter()
        .enumerate()
        .map(|(pair, (output, input, description))| {
            let e = crate::closed_forms::characteristic::numerator_polynomial(&ch.numerators[pair]);
            let shown = presentation::polynomial_in(&e, syms.s, 2)?;
            Ok(ControlDisplay {
                description,
                label: format!("whipple:numerator-{}", pair),
                rows: latex_lines(&format!(r"N_{{{output} {input}}}"), &shown)?,
            })
        })
        .collect::<Result<_, String>>()?;
    let resultant =
        crate::closed_forms::characteristic::controllability_polynomial(&ch.steer_controllability);
    let controllability_latex = latex_lines(
        r"R_\delta",
        &presentation::polynomial_in(&resultant, syms.v, 4)?,
    )?;
    let numerator_uses: Vec<&Atom> = ch.numerators.iter().flatten().flatten().collect();
    let controllability_uses: Vec<&Atom> = ch.steer_controllability.iter().collect();
    Ok(ControlContext {
        numerator_bindings: bindings(&numerator_uses),
        numerators,
        controllability_bindings: bindings(&controllability_uses),
        controllability,
        numerator_latex,
        controllability_latex,
    })
}

/// A Rust pattern over `canonical(p)` that binds the entries `uses` holds,
/// so the generated code has no unused variables.
fn bindings(uses: &[&Atom]) -> String {
    let syms = crate::model::symbols::symbols();
    let rows: Vec<String> = MATRICES
        .iter()
        .enumerate()
        .map(|(m, matrix)| {
            let names: Vec<String> = (0..4)
                .map(|k| {
                    let used = uses.iter().any(|a| a.contains_symbol(syms.entries[m][k]));
                    if used {
                        matrix.entry_name(k)
                    } else {
                        "_".into()
                    }
                })
                .collect();
            format!("[{}]", names.join(", "))
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

#[derive(Serialize)]
struct CoefficientContext {
    /// Power of s.
    k: usize,
    /// Power of v.
    j: usize,
    rust: String,
    c: String,
    latex: Vec<String>,
}

#[derive(Serialize)]
struct EntryLocal {
    /// The local's name, `m_phi_delta`.
    name: String,
    /// Its value over `q.x` and `p.x`.
    rust: String,
}

#[derive(Serialize)]
struct CharacteristicContext {
    /// The non-zero a_kj.
    coefficients: Vec<CoefficientContext>,
    /// The entries the coefficients' code uses, computed from `q`.
    entries: Vec<EntryLocal>,
    /// The capsize speed squared as numerator / denominator, over the
    /// intermediates like the entries.
    capsize_numerator: EntryContext,
    capsize_denominator: EntryContext,
    capsize_latex: Vec<String>,
}

fn characteristic(d: &Derivation) -> Result<CharacteristicContext, String> {
    let ch = &d.characteristic;
    let wrap = |k: usize, j: usize| move |e: String| format!("a_{k}{j} of (6.5): {e}");
    let mut coefficients = Vec::new();
    for (k, (row, evaluated)) in ch.coefficients.iter().zip(&ch.evaluated).enumerate().rev() {
        for (j, (a, e)) in row.iter().zip(evaluated).enumerate() {
            if a.is_zero() {
                continue;
            }
            coefficients.push(CoefficientContext {
                k,
                j,
                rust: print(e, &Code::rust("q.")).map_err(wrap(k, j))?,
                c: print(e, &Code::c("q.")).map_err(wrap(k, j))?,
                latex: presentation::expanded(a)
                    .and_then(|p| latex_lines(&format!("a_{{{k}{j}}}"), &p))
                    .map_err(wrap(k, j))?,
            });
        }
    }
    let capsize = |e: String| format!("capsize speed: {e}");
    let part = |name: &str, a: &Atom| entry(name, String::new(), String::new(), "", a);
    let syms = crate::model::symbols::symbols();
    let mut entries = Vec::new();
    for (m, matrix) in MATRICES.iter().enumerate() {
        for k in 0..4 {
            let used = ch
                .evaluated
                .iter()
                .flatten()
                .any(|a| a.contains_symbol(syms.entries[m][k]));
            if used {
                entries.push(EntryLocal {
                    name: matrix.entry_name(k),
                    rust: print(&d.simplified.entries[m][k], &Code::rust("q."))
                        .map_err(|e| format!("{}: {e}", matrix.entry_unicode(k)))?,
                });
            }
        }
    }
    Ok(CharacteristicContext {
        coefficients,
        entries,
        capsize_numerator: part("capsize_numerator", &ch.capsize_numerator)?,
        capsize_denominator: part("capsize_denominator", &ch.capsize_denominator)?,
        capsize_latex: presentation::structural(&(&ch.capsize_numerator / &ch.capsize_denominator))
            .and_then(|p| latex_lines("v_c^2", &p))
            .map_err(capsize)?,
    })
}

fn entry(
    function: &str,
    unicode: String,
    latex_name: String,
    equation: &'static str,
    e: &Atom,
) -> Result<EntryContext, String> {
    let wrap = |err: String| format!("{unicode}: {err}");
    Ok(EntryContext {
        function: function.to_string(),
        rust: print(e, &Code::rust("q.")).map_err(wrap)?,
        c: print(e, &Code::c("q.")).map_err(wrap)?,
        latex: presentation::expanded(e)
            .and_then(|p| latex_lines(&latex_name, &p))
            .map_err(wrap)?,
        unicode,
        latex_name,
        equation,
        zero: e.is_zero(),
    })
}

/// Visible width of LaTeX math, roughly in characters.
fn width(latex: &str) -> usize {
    let mut n = 0;
    let mut chars = latex.chars().peekable();
    while let Some(ch) = chars.next() {
        match ch {
            '\\' => {
                let mut word = String::new();
                while let Some(&c) = chars.peek().filter(|c| c.is_ascii_alphabetic()) {
                    word.push(c);
                    chars.next();
                }
                n += usize::from(!matches!(word.as_str(), "left" | "right" | "frac" | ""));
            }
            '{' | '}' | '^' | '_' => {}
            ' ' => {}
            _ => n += 1,
        }
    }
    n
}

/// The longest line of a display, in [`width`]'s characters: what fits a
/// two-column page (about 240 pt) beside an equation number.
pub(crate) const LINE: usize = 28;

/// `lhs = e` in LaTeX from its presentation form, as rows of an amsmath
/// `align`: `lhs &= …` and then `&\quad {}+ …`, broken before a `+` or
/// `−` so that no row is longer than [`LINE`].
fn latex_lines(lhs: &str, e: &presentation::Signed) -> Result<Vec<String>, String> {
    let (negative, p) = e;
    Ok(rows(
        format!("{lhs} &= "),
        r"&\quad ",
        p.pieces(*negative, &Latex)?,
        LINE,
    ))
}

/// The signed terms `pieces` as rows broken before a `+` or `−`, each no
/// wider than `limit` ([`width`]) unless one term is: the first row starts
/// with `first` (counted in its width), every further one with `next` and
/// `{}` (so that its sign is binary).
pub(crate) fn rows(
    first: String,
    next: &str,
    pieces: Vec<(bool, String)>,
    limit: usize,
) -> Vec<String> {
    let mut lines = vec![first];
    for (i, (negative, term)) in pieces.into_iter().enumerate() {
        let sign = match (i, negative) {
            (0, false) => "",
            (0, true) => "-",
            (_, false) => "+ ",
            (_, true) => "- ",
        };
        let piece = format!("{sign}{term}");
        let last = lines.last_mut().expect("at least one line");
        if i > 0 && width(last) + width(&piece) > limit {
            lines.push(format!("{next}{{}}{piece}"));
        } else {
            if i > 0 {
                last.push(' ');
            }
            last.push_str(&piece);
        }
    }
    lines
}

#[derive(Serialize)]
struct StatementContext {
    name: String,
    /// The Appendix A equation the statement computes, if it is one.
    equation: Option<&'static str>,
    rust: String,
    c: String,
    /// The C statement over arrays of a chunk of bicycles, indexed by `i`.
    c_lanes: String,
}

#[derive(Serialize)]
struct ProgramContext {
    statements: Vec<StatementContext>,
    /// The outputs, row by row (the first group's: a gradient's outputs
    /// come in one group per parameter, in [`groups_rust`]).
    rust: Vec<Vec<String>>,
    c: Vec<Vec<String>>,
    c_lanes: Vec<Vec<String>>,
    /// Every group of outputs, row by row.
    groups_rust: Vec<Vec<Vec<String>>>,
    groups_c: Vec<Vec<Vec<String>>>,
    operations: crate::program::Operations,
    /// The fields of the parameters it reads, in the order of Table 1.
    parameters: Vec<&'static str>,
}

#[derive(Serialize)]
struct ProgramsContext {
    canonical: ProgramContext,
    characteristic: ProgramContext,
    /// ∂/∂p of canonical() and characteristic(), one group per parameter
    /// in the order of Table 1.
    canonical_gradient: ProgramContext,
    characteristic_gradient: ProgramContext,
}

fn programs(p: &Programs) -> Result<ProgramsContext, String> {
    Ok(ProgramsContext {
        canonical: program_context(&p.canonical, 4, true)?,
        characteristic: program_context(&p.characteristic, 5, true)?,
        canonical_gradient: program_context(&p.canonical_gradient, 4, false)?,
        characteristic_gradient: program_context(&p.characteristic_gradient, 5, false)?,
    })
}

/// What the templates print of `p`, its outputs `width` × `width` per
/// group; the C lane form only where `lanes` (the batch functions).
fn program_context(p: &Program, width: usize, lanes: bool) -> Result<ProgramContext, String> {
    let names = p.names();
    let (rust, c, c_lanes) = (
        Local::rust(&names),
        Local::c(&names, false),
        Local::c(&names, true),
    );
    let syms = crate::model::symbols::symbols();
    let statements = p
        .statements
        .iter()
        .map(|s| {
            let wrap = |e: String| format!("{}: {e}", s.name);
            Ok(StatementContext {
                name: s.name.clone(),
                equation: syms.intermediate(s.symbol).map(|q| q.equation),
                rust: print(&s.value, &rust).map_err(wrap)?,
                c: print(&s.value, &c).map_err(wrap)?,
                c_lanes: if lanes {
                    print(&s.value, &c_lanes).map_err(wrap)?
                } else {
                    String::new()
                },
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let groups = |dialect: &Local| -> Result<Vec<Vec<Vec<String>>>, String> {
        p.outputs
            .chunks(width * width)
            .map(|group| {
                group
                    .chunks(width)
                    .map(|row| row.iter().map(|o| print(o, dialect)).collect())
                    .collect()
            })
            .collect()
    };
    let (groups_rust, groups_c) = (groups(&rust)?, groups(&c)?);
    let first = |g: &[Vec<Vec<String>>]| g.first().cloned().unwrap_or_default();
    Ok(ProgramContext {
        statements,
        rust: first(&groups_rust),
        c: first(&groups_c),
        c_lanes: if lanes {
            first(&groups(&c_lanes)?)
        } else {
            Vec::new()
        },
        groups_rust,
        groups_c,
        operations: p.operations(),
        parameters: {
            let reads = p.reads();
            PARAMETERS
                .iter()
                .zip(&syms.parameters)
                .filter(|(_, sym)| reads.contains(*sym))
                .map(|(q, _)| q.field)
                .collect()
        },
    })
}

#[cfg(test)]
mod tests {
    /// Each generated file's header names the template it came from.
    #[test]
    fn each_template_names_itself_in_its_header() {
        for (name, text, _, _) in super::TEMPLATES {
            let header = text.lines().next().unwrap_or_default();
            assert!(
                header.contains(&format!("from templates/{name}.")),
                "templates/{name}: {header}"
            );
        }
    }
}
