//! Parameter files in the formats BicycleParameters uses, and the physical
//! validity rules every parameter set must obey.
//!
//! * Text: one `Name = value` or `Name = value+/-uncertainty` per line
//!   (`IBxx = 9.2+/-0.1`); `#` starts a comment.
//! * YAML, flat (`IBxx: 9.2`), or nested with the values under `values:`
//!   next to `parameterization: benchmark`.
//!
//! Names are BicycleParameters' (`w c lam g rR mR IRxx IRyy xB zB mB IBxx
//! IByy IBzz IBxz xH zH mH IHxx IHyy IHzz IHxz rF mF IFxx IFyy`, and an
//! optional speed `v`). YAML is read with saphyr, a YAML 1.2 parser that
//! keeps where each node was, so errors can name the line.
//!
//! BicycleParameters' files also carry keys the 26 parameters imply:
//! `IRzz` and `IFzz` (a wheel is symmetric about its axle, so they equal
//! `IRxx` and `IFxx`) and `yB`, `yH` (the frames are symmetric about the
//! x–z plane, so they are 0). They are read and checked against what they
//! must be. Files with more rigid bodies than the four of the Whipple
//! model (`IGxx`, `mS`, ...) are refused, saying so. A UTF-8 byte order
//! mark is skipped and `±` is read like `+/-`.

use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

use saphyr::{LoadableYamlNode, MarkedYaml, Scalar, YamlData};
use saphyr_parser::{Event, Parser};

use crate::tolerances::{MEASUREMENT_NOISE_RELATIVE, VALIDATION_RELATIVE};
use crate::{Bicycle, ByParameter, Parameter, Parameters};

/// What rule a parameter set broke.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The file cannot be read or is not in a known format.
    Io,
    /// A line that is neither `name = value` nor `name: value`.
    Syntax,
    /// A name that is not a parameter.
    Unknown,
    /// A parameter given twice.
    Duplicate,
    /// A parameter that is not given.
    Missing,
    /// A value that is not a number.
    Value,
    /// NaN or infinity.
    NotFinite,
    /// A physical rule (mass, radius, angle, inertia, ...).
    Physical,
    /// Something the benchmark parameterization cannot represent (more
    /// rigid bodies, another parameterization).
    Unsupported,
}

/// A bad parameter set: the file (and line, where there is one), the
/// parameter and the rule it broke.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError {
    pub kind: ErrorKind,
    pub file: Option<PathBuf>,
    pub line: Option<usize>,
    /// The parameter as the file spells it (or the field name).
    pub parameter: Option<String>,
    pub rule: String,
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        locate(
            f,
            self.file.as_deref(),
            self.line,
            self.parameter.as_deref(),
        )?;
        write!(f, "{}", self.rule)
    }
}

impl std::error::Error for ParameterError {}

/// A rule a parameter set breaks by no more than measurement noise (see
/// [`crate::tolerances::MEASUREMENT_NOISE_RELATIVE`]), or any rule it
/// breaks when read with [`Validation::WarnOnly`]. Displayed like
/// [`ParameterError`]: `file:line: parameter: message`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterWarning {
    pub file: Option<PathBuf>,
    pub line: Option<usize>,
    pub parameter: Option<String>,
    pub message: String,
}

impl fmt::Display for ParameterWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        locate(
            f,
            self.file.as_deref(),
            self.line,
            self.parameter.as_deref(),
        )?;
        write!(f, "{}", self.message)
    }
}

impl From<ParameterError> for ParameterWarning {
    fn from(e: ParameterError) -> Self {
        ParameterWarning {
            file: e.file,
            line: e.line,
            parameter: e.parameter,
            message: e.rule,
        }
    }
}

/// `file:line: parameter: `, as much of it as is known.
fn locate(
    f: &mut fmt::Formatter<'_>,
    file: Option<&Path>,
    line: Option<usize>,
    parameter: Option<&str>,
) -> fmt::Result {
    if let Some(file) = file {
        write!(f, "{}", file.display())?;
        if let Some(line) = line {
            write!(f, ":{line}")?;
        }
        write!(f, ": ")?;
    }
    if let Some(p) = parameter {
        write!(f, "{p}: ")?;
    }
    Ok(())
}

/// How the physical rules are applied to a parameter set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Validation {
    /// A broken rule is an error, except a triangle inequality or
    /// consistency rule broken by no more than measurement noise, which is
    /// a warning.
    #[default]
    Strict,
    /// Every broken physical rule is a warning (`--no-validate`), for
    /// users who know better. Values that are not finite numbers, and
    /// what the model cannot represent, are still errors.
    WarnOnly,
}

/// One value read from a file, with where it was.
#[derive(Clone)]
struct Entry {
    name: String,
    value: f64,
    uncertainty: Option<f64>,
    line: usize,
}

/// The two formats of BicycleParameters' parameter files.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// `IBxx = 9.2+/-0.1`, one per line.
    Text,
    /// YAML, flat or nested under `values:`.
    Yaml,
}

impl FileFormat {
    /// The format a file name asks for by its extension: `.txt` text,
    /// `.yml` or `.yaml` YAML (any case); `None` for any other.
    pub fn of(path: &Path) -> Option<FileFormat> {
        let extension = path.extension()?.to_str()?.to_ascii_lowercase();
        match extension.as_str() {
            "txt" => Some(FileFormat::Text),
            "yml" | "yaml" => Some(FileFormat::Yaml),
            _ => None,
        }
    }
}

/// The format of the file `path` whose text is `text`: by its extension,
/// else by its first line (`=` text, `:` YAML).
pub fn format_of(path: &Path, text: &str) -> FileFormat {
    FileFormat::of(path).unwrap_or_else(|| {
        if first_content_line(text).is_some_and(|l| !l.contains('=') && l.contains(':')) {
            FileFormat::Yaml
        } else {
            FileFormat::Text
        }
    })
}

/// The largest parameter file read. BicycleParameters' files are a few
/// kilobytes; anything this size is not one, and is refused before it is
/// parsed.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// The deepest nesting of YAML mappings and sequences a parameter file may
/// have (the nested format needs two).
pub const MAX_YAML_DEPTH: usize = 8;

/// Reads a parameter file and applies the physical rules as `validation`
/// says: `.yml`/`.yaml` as YAML, `.txt` as text, anything else by its
/// content (`=` text, `:` YAML). Only regular files of at most
/// [`MAX_FILE_BYTES`] are read, so a FIFO, a device or a huge file is an
/// error, not a hang.
pub(crate) fn read(path: &Path, validation: Validation) -> Result<Bicycle, ParameterError> {
    let text = read_text(path).map_err(|rule| ParameterError {
        kind: ErrorKind::Io,
        file: Some(path.to_path_buf()),
        line: None,
        parameter: None,
        rule,
    })?;
    let yaml = format_of(path, &text) == FileFormat::Yaml;
    let err = Errors {
        file: Some(path),
        validation,
    };
    let mut bicycle = if yaml {
        yaml_entries(without_bom(&text), &err)
    } else {
        text_entries(without_bom(&text), &err)
    }
    .and_then(|entries| assemble(entries, &err))?;
    bicycle.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    bicycle.source = Some(path.to_path_buf());
    Ok(bicycle)
}

/// `text` without a leading UTF-8 byte order mark, which some editors on
/// Windows write.
fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// The file's text, or why it cannot be a parameter file.
fn read_text(path: &Path) -> Result<String, String> {
    let cannot = |e: std::io::Error| format!("cannot read the file: {e}");
    let metadata = std::fs::metadata(path).map_err(cannot)?;
    if !metadata.is_file() {
        return Err("cannot read the file: not a regular file".into());
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(cannot)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(format!(
            "larger than {} KiB: not a parameter file",
            MAX_FILE_BYTES / 1024
        ));
    }
    String::from_utf8(bytes).map_err(|e| format!("not UTF-8 text: {e}"))
}

/// Parses BicycleParameters' text format, one `name = value` or
/// `name = value+/-uncertainty` per line, and validates it strictly;
/// `file` only names the source in errors.
pub fn parse_text(text: &str, file: Option<&Path>) -> Result<Bicycle, ParameterError> {
    let err = Errors::strict(file);
    text_entries(without_bom(text), &err).and_then(|entries| assemble(entries, &err))
}

/// A parameter set given as (name, value, standard uncertainty) in
/// BicycleParameters' names (`w`, `lam`, `IRxx`, …, and optionally `v`),
/// read and checked as a text file's lines would be (unknown, missing and
/// repeated names, non-finite values, and the physical rules as
/// `validation` says). Errors name the parameter, not a line.
pub fn from_values(
    values: &[(&str, f64, Option<f64>)],
    validation: Validation,
) -> Result<Bicycle, ParameterError> {
    let err = Errors {
        file: None,
        validation,
    };
    let mut entries = Vec::with_capacity(values.len());
    for &(name, value, uncertainty) in values {
        if !value.is_finite() {
            return Err(ParameterError {
                kind: ErrorKind::NotFinite,
                file: None,
                line: None,
                parameter: Some(name.to_string()),
                rule: format!("{value} is not a finite number"),
            });
        }
        if let Some(u) = uncertainty.filter(|u| !(u.is_finite() && *u >= 0.0)) {
            return Err(ParameterError {
                kind: ErrorKind::Value,
                file: None,
                line: None,
                parameter: Some(name.to_string()),
                rule: format!("the uncertainty {u} is not a finite number ≥ 0"),
            });
        }
        entries.push(Entry {
            name: name.to_string(),
            value,
            uncertainty,
            line: 0,
        });
    }
    assemble(entries, &err)
}

/// Parses a BicycleParameters YAML parameter set, flat (`IBxx: 9.2`) or
/// nested (`values:` beside `parameterization: benchmark` and the
/// metadata keys `parameters`, `rider`, `description`), and validates it
/// strictly. A value may be a number or a string `"9.2+/-0.1"`; `file`
/// only names the source in errors.
pub fn parse_yaml(text: &str, file: Option<&Path>) -> Result<Bicycle, ParameterError> {
    let err = Errors::strict(file);
    yaml_entries(without_bom(text), &err).and_then(|entries| assemble(entries, &err))
}

fn text_entries(text: &str, err: &Errors) -> Result<Vec<Entry>, ParameterError> {
    let mut entries = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = strip_comment(raw).trim();
        if line.is_empty() {
            continue;
        }
        let Some((name, value)) = line.split_once('=') else {
            return Err(err.at(ErrorKind::Syntax, i + 1, None, "expected `name = value`"));
        };
        entries.push(err.entry(name.trim(), value.trim(), i + 1)?);
    }
    Ok(entries)
}

/// The top-level keys of BicycleParameters' nested YAML besides `values`.
const METADATA_KEYS: [&str; 4] = ["parameterization", "parameters", "rider", "description"];

fn yaml_entries(text: &str, err: &Errors) -> Result<Vec<Entry>, ParameterError> {
    check_shape(text, err)?;
    let documents = MarkedYaml::load_from_str(text).map_err(|e| err.scan(text, &e))?;
    let root = match documents.as_slice() {
        [root] => root,
        [] => return Err(err.whole(ErrorKind::Syntax, "the file holds no YAML document")),
        [_, second, ..] => {
            return Err(err.at(
                ErrorKind::Syntax,
                second.span.start.line(),
                None,
                "expected one YAML document, found several",
            ));
        }
    };
    let top = err.mapping(root)?;
    let values = top.iter().find(|(key, _)| key_text(key) == Some("values"));
    let pairs = match values {
        Some((_, values)) => {
            if let Some((key, kind)) = top
                .iter()
                .find(|(key, _)| key_text(key) == Some("parameterization"))
                && scalar_text(kind).as_deref() != Some("benchmark")
            {
                let kind = scalar_text(kind).unwrap_or_default();
                return Err(err.at(
                    ErrorKind::Unsupported,
                    key.span.start.line(),
                    Some("parameterization"),
                    &format!("`{kind}` is not supported: only the benchmark parameterization is"),
                ));
            }
            if let Some((key, _)) = top.iter().find(|(key, _)| {
                key_text(key).is_none_or(|k| k != "values" && !METADATA_KEYS.contains(&k))
            }) {
                let rule = format!(
                    "a key outside `values:`; a nested parameter file has only `values` and {}",
                    METADATA_KEYS.map(|k| format!("`{k}`")).join(", ")
                );
                let name = key_text(key).unwrap_or("?");
                return Err(err.at(ErrorKind::Unknown, key.span.start.line(), Some(name), &rule));
            }
            err.mapping(values)?
        }
        None => top,
    };
    pairs
        .iter()
        .map(|(key, value)| {
            let line = key.span.start.line();
            let Some(name) = key_text(key) else {
                return Err(err.at(ErrorKind::Syntax, line, None, "a key that is not a name"));
            };
            let Some(value) = scalar_text(value) else {
                let rule = "the value is not a number";
                return Err(err.at(ErrorKind::Value, line, Some(name), rule));
            };
            err.entry(name, &value, line)
        })
        .collect()
}

/// Refuses, before anything is built, what no parameter file needs and a
/// hostile one would use: aliases (an alias bomb expands a few lines into
/// billions of nodes) and nesting deeper than [`MAX_YAML_DEPTH`].
fn check_shape(text: &str, err: &Errors) -> Result<(), ParameterError> {
    let mut depth = 0usize;
    for event in Parser::new_from_str(text) {
        let (event, span) = event.map_err(|e| err.scan(text, &e))?;
        let line = span.start.line();
        match event {
            Event::Alias(_) => {
                let rule = "YAML aliases (`*name`) are not allowed in a parameter file";
                return Err(err.at(ErrorKind::Syntax, line, None, rule));
            }
            Event::MappingStart(..) | Event::SequenceStart(..) => {
                depth += 1;
                if depth > MAX_YAML_DEPTH {
                    let rule =
                        format!("nested deeper than {MAX_YAML_DEPTH} levels: not a parameter file");
                    return Err(err.at(ErrorKind::Syntax, line, None, &rule));
                }
            }
            Event::MappingEnd | Event::SequenceEnd => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    Ok(())
}

type Mapping<'a, 'input> = &'a saphyr::AnnotatedMapping<'input, MarkedYaml<'input>>;

/// A mapping key as a name, if it is a plain scalar.
fn key_text<'a>(key: &'a MarkedYaml<'_>) -> Option<&'a str> {
    match &key.data {
        YamlData::Value(Scalar::String(s)) | YamlData::Representation(s, ..) => Some(s),
        _ => None,
    }
}

/// A scalar as the text a number is read from: YAML numbers as Rust prints
/// them (exactly, so nothing is lost), strings as written; `None` for
/// anything else.
fn scalar_text(node: &MarkedYaml<'_>) -> Option<String> {
    match &node.data {
        YamlData::Value(Scalar::Integer(i)) => Some(i.to_string()),
        YamlData::Value(Scalar::FloatingPoint(x)) => Some(x.into_inner().to_string()),
        YamlData::Value(Scalar::String(s)) | YamlData::Representation(s, ..) => Some(s.to_string()),
        _ => None,
    }
}

/// Keys BicycleParameters' benchmark files carry that the 26 parameters
/// imply: each with the parameter it must equal (`None`: it must be 0) and
/// why.
const IMPLIED: [(&str, Option<&str>, &str); 4] = [
    (
        "IRzz",
        Some("IRxx"),
        "the rear wheel is symmetric about its axle",
    ),
    (
        "IFzz",
        Some("IFxx"),
        "the front wheel is symmetric about its axle",
    ),
    (
        "yB",
        None,
        "the rear frame is symmetric about the x–z plane",
    ),
    (
        "yH",
        None,
        "the front frame is symmetric about the x–z plane",
    ),
];

/// Names only BicycleParameters' principal parameterization uses (the
/// ones it shares with the benchmark, like `c` and `w`, are left out).
const PRINCIPAL_ONLY: [&str; 16] = [
    "alphaD", "alphaH", "alphaP", "kDaa", "kDbb", "kDyy", "kFaa", "kFbb", "kFyy", "kHaa", "kHbb",
    "kHyy", "kPaa", "kPbb", "kPyy", "lP",
];

/// The body a name like `IGxx`, `mS` or `zG` belongs to, if it names one
/// the Whipple model does not have (its bodies are R, B, H and F), and
/// which of the body's quantities it is (`xx`, `m`, `z`).
fn extra_body(name: &str) -> Option<(char, &str)> {
    let mut chars = name.chars();
    let (body, quantity) = match chars.next()? {
        'I' => {
            let body = chars.next()?;
            let axes = chars.as_str();
            ["xx", "yy", "zz", "xy", "xz", "yz"]
                .contains(&axes)
                .then_some((body, axes))?
        }
        'm' | 'x' | 'y' | 'z' => {
            let body = chars.next()?;
            chars.next().is_none().then_some((body, &name[..1]))?
        }
        _ => return None,
    };
    (body.is_ascii_uppercase() && !"RBHF".contains(body)).then_some((body, quantity))
}

/// The bodies a front frame H may be measured as apart: BicycleParameters
/// measures the handlebar G and the fork S separately when the fork is
/// split, and its benchmark parameters give H as their combination.
const FRONT_PARTS: [char; 2] = ['G', 'S'];

/// The quantities of each of [`FRONT_PARTS`], as the benchmark files give
/// them, and the front frame's parameter each is compared with.
const PART_QUANTITIES: [(&str, &str); 7] = [
    ("m", "mH"),
    ("x", "xH"),
    ("z", "zH"),
    ("xx", "IHxx"),
    ("yy", "IHyy"),
    ("zz", "IHzz"),
    ("xz", "IHxz"),
];

/// How far the combination of G and S may differ from H (relative to the
/// size of the quantity) before it is a warning: the files print 12
/// digits.
const PARTS_AGREE_RELATIVE: f64 = 1e-9;

/// `x` with at most 7 significant digits, trailing zeros dropped.
fn significant(x: f64) -> String {
    let text = format!("{:.6e}", x);
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let value: f64 = format!("{mantissa}e{exponent}").parse().unwrap_or(x);
    format!("{value}")
}

/// One rigid body in the x–z plane: mass, mass centre and inertia tensor
/// (I_xx, I_yy, I_zz, I_xz) about it.
#[derive(Clone, Copy)]
struct Body {
    m: f64,
    x: f64,
    z: f64,
    inertia: [f64; 4],
}

impl Body {
    /// The two bodies as one: the mass centre of both, and each inertia
    /// moved to it by the parallel-axis theorem,
    /// I_ij += m (|d|² δ_ij − d_i d_j).
    fn combined(a: Body, b: Body) -> Body {
        let m = a.m + b.m;
        let (x, z) = if m > 0.0 {
            ((a.m * a.x + b.m * b.x) / m, (a.m * a.z + b.m * b.z) / m)
        } else {
            (0.5 * (a.x + b.x), 0.5 * (a.z + b.z))
        };
        let mut inertia = [0.0; 4];
        for body in [a, b] {
            let (dx, dz) = (body.x - x, body.z - z);
            let moved = [
                body.inertia[0] + body.m * dz * dz,
                body.inertia[1] + body.m * (dx * dx + dz * dz),
                body.inertia[2] + body.m * dx * dx,
                body.inertia[3] - body.m * dx * dz,
            ];
            for (total, part) in inertia.iter_mut().zip(moved) {
                *total += part;
            }
        }
        Body { m, x, z, inertia }
    }

    fn values(&self) -> [f64; 7] {
        let [xx, yy, zz, xz] = self.inertia;
        [self.m, self.x, self.z, xx, yy, zz, xz]
    }
}

/// The front frame's parts G and S, read from the entries of `parts`, as
/// one body: an error names the first quantity missing.
fn front_parts(parts: &[Entry], err: &Errors) -> Result<Option<Body>, ParameterError> {
    if parts.is_empty() {
        return Ok(None);
    }
    let mut bodies = Vec::new();
    for body in FRONT_PARTS {
        let mut values = [0.0; 7];
        for (k, (quantity, _)) in PART_QUANTITIES.iter().enumerate() {
            let name = match quantity.len() {
                1 => format!("{quantity}{body}"),
                _ => format!("I{body}{quantity}"),
            };
            let Some(e) = parts.iter().find(|e| e.name == name) else {
                let rule = format!(
                    "missing: the file measures the front frame as the handlebar G and the \
                     fork S apart, and gives {} but not {name}",
                    parts[0].name
                );
                return Err(ParameterError {
                    kind: ErrorKind::Missing,
                    file: err.file.map(Path::to_path_buf),
                    line: None,
                    parameter: Some(name),
                    rule,
                });
            };
            values[k] = e.value;
        }
        let [m, x, z, xx, yy, zz, xz] = values;
        bodies.push(Body {
            m,
            x,
            z,
            inertia: [xx, yy, zz, xz],
        });
    }
    Ok(Some(Body::combined(bodies[0], bodies[1])))
}

/// Where the front frame H differs from its parts G and S combined: one
/// warning per quantity, with the margin; H is what the model uses.
fn compare_front(
    combined: &Body,
    values: &[f64; 26],
    lines: &[usize; 26],
    err: &Errors,
) -> Vec<ParameterWarning> {
    let names = Parameters::BICYCLE_PARAMETERS_NAMES;
    let given: [f64; 7] = PART_QUANTITIES
        .map(|(_, h)| values[names.iter().position(|n| *n == h).expect("a parameter")]);
    let scale = |k: usize| match k {
        0 => combined.m.abs(),
        1 | 2 => combined.x.abs().max(combined.z.abs()),
        _ => combined.inertia.iter().fold(0.0f64, |m, i| m.max(i.abs())),
    };
    let mut out = Vec::new();
    for (k, (quantity, h)) in PART_QUANTITIES.iter().enumerate() {
        let (want, got) = (combined.values()[k], given[k]);
        if (want - got).abs() <= PARTS_AGREE_RELATIVE * scale(k).max(f64::MIN_POSITIVE) {
            continue;
        }
        let what = match *quantity {
            "m" => "m_G + m_S".to_string(),
            "x" | "z" => format!("their mass centre's {quantity}"),
            axes => format!("their I_{axes} about H's mass centre (parallel axes)"),
        };
        let i = names.iter().position(|n| n == h).expect("a parameter");
        let margin = 100.0 * (got - want).abs() / got.abs().max(f64::MIN_POSITIVE);
        out.push(ParameterWarning {
            file: err.file.map(Path::to_path_buf),
            line: Some(lines[i]).filter(|&l| l > 0),
            parameter: Some(h.to_string()),
            message: format!(
                "H should be the handlebar G and the fork S combined, but {what} is {}, \
                 not {h} = {got} ({margin:.2} % apart); {h} is used",
                significant(want)
            ),
        });
    }
    out
}

/// A file's entries, each where it belongs.
struct Sorted {
    /// The 26 parameters, in the order of Table 1.
    found: [Option<Entry>; 26],
    /// The keys the parameters imply ([`IMPLIED`]).
    implied: [Option<Entry>; IMPLIED.len()],
    speed: Option<Entry>,
    /// The front frame's parts G and S.
    parts: Vec<Entry>,
}

fn assemble(entries: Vec<Entry>, err: &Errors) -> Result<Bicycle, ParameterError> {
    let names = Parameters::BICYCLE_PARAMETERS_NAMES;
    let sorted = sort(entries, err)?;
    let (values, uncertainties, lines) = given(&sorted.found, err)?;
    let combined = front_parts(&sorted.parts, err)?;
    let parameters = Parameters::from_array(values);
    let mut warnings = check(&parameters, |i| (names[i], Some(lines[i])), err.validation)
        .map_err(|e| err.placed(e))?;
    for w in &mut warnings {
        w.file = err.file.map(Path::to_path_buf);
    }
    if let Some(combined) = &combined {
        warnings.extend(compare_front(combined, &values, &lines, err));
    }
    warnings.extend(implied(&sorted.implied, &values, err)?);
    let speed = sorted.speed;
    Ok(Bicycle {
        uncertainties,
        speed: speed.as_ref().map(|e| e.value),
        speed_uncertainty: speed.and_then(|e| e.uncertainty),
        warnings,
        ..Bicycle::from(parameters)
    })
}

/// Puts each entry where it belongs, refusing names given twice, bodies
/// the model does not have, another parameterization, and unknown names.
fn sort(entries: Vec<Entry>, err: &Errors) -> Result<Sorted, ParameterError> {
    let names = Parameters::BICYCLE_PARAMETERS_NAMES;
    let mut sorted = Sorted {
        found: Default::default(),
        implied: Default::default(),
        speed: None,
        parts: Vec::new(),
    };
    for e in entries {
        let slot = if e.name == "v" {
            &mut sorted.speed
        } else if let Some(i) = names.iter().position(|&n| n == e.name) {
            &mut sorted.found[i]
        } else if let Some(i) = IMPLIED.iter().position(|(n, ..)| *n == e.name) {
            &mut sorted.implied[i]
        } else if extra_body(&e.name).is_some_and(|(b, q)| {
            FRONT_PARTS.contains(&b) && PART_QUANTITIES.iter().any(|(p, _)| *p == q)
        }) {
            if let Some(first) = sorted.parts.iter().find(|p| p.name == e.name) {
                let rule = format!("given twice (first on line {})", first.line);
                return Err(err.at(ErrorKind::Duplicate, e.line, Some(&e.name), &rule));
            }
            sorted.parts.push(e);
            continue;
        } else {
            return Err(refused(&e, err));
        };
        if let Some(first) = slot {
            let rule = format!("given twice (first on line {})", first.line);
            return Err(err.at(ErrorKind::Duplicate, e.line, Some(&e.name), &rule));
        }
        *slot = Some(e);
    }
    Ok(sorted)
}

/// Why a name that is no parameter's is refused: a body the model does
/// not have, the principal parameterization, or an unknown name.
fn refused(e: &Entry, err: &Errors) -> ParameterError {
    if let Some((body, _)) = extra_body(&e.name) {
        let rule = format!(
            "a parameter of a rigid body `{body}`, which the Whipple model does not have: \
             its four bodies are the rear wheel R, rear frame B, front frame H (or its \
             parts, the handlebar G and the fork S) and front wheel F; combine the extra \
             bodies into B and H first (BicycleParameters' `Bicycle` does this) and write \
             the benchmark parameters"
        );
        err.at(ErrorKind::Unsupported, e.line, Some(&e.name), &rule)
    } else if PRINCIPAL_ONLY.contains(&e.name.as_str()) {
        let rule = "a parameter of BicycleParameters' principal parameterization, \
                    which is not supported: only the benchmark parameterization is";
        err.at(ErrorKind::Unsupported, e.line, Some(&e.name), rule)
    } else {
        let rule = format!(
            "unknown parameter; expected one of {} (or v, or {})",
            Parameters::BICYCLE_PARAMETERS_NAMES.join(" "),
            IMPLIED.map(|(n, ..)| n).join(" ")
        );
        err.at(ErrorKind::Unknown, e.line, Some(&e.name), &rule)
    }
}

/// The values, uncertainties and lines of the 26 parameters, or the first
/// one missing (a rider's file, which has only the rear frame's, says so).
#[allow(clippy::type_complexity)]
fn given(
    found: &[Option<Entry>; 26],
    err: &Errors,
) -> Result<([f64; 26], ByParameter<Option<f64>>, [usize; 26]), ParameterError> {
    let names = Parameters::BICYCLE_PARAMETERS_NAMES;
    let mut values = [0.0; 26];
    let mut uncertainties = ByParameter([None; 26]);
    let mut lines = [0usize; 26];
    let given = found.iter().flatten().count();
    for (i, slot) in found.iter().enumerate() {
        let Some(e) = slot else {
            let rider = given > 0
                && found.iter().zip(names).all(|(f, n)| {
                    f.is_none()
                        || matches!(n, "xB" | "zB" | "mB" | "IBxx" | "IByy" | "IBzz" | "IBxz")
                });
            let rule = if rider {
                "missing: the file gives only rear-frame parameters, as a rider's file \
                 (BicycleParameters' riders/ folder) does; a rider is not a bicycle: \
                 combine it with one in BicycleParameters first"
                    .to_string()
            } else {
                format!("missing (the file gives {given} of the 26 benchmark parameters)")
            };
            return Err(ParameterError {
                kind: ErrorKind::Missing,
                file: err.file.map(Path::to_path_buf),
                line: None,
                parameter: Some(names[i].to_string()),
                rule,
            });
        };
        (values[i], uncertainties.0[i], lines[i]) = (e.value, e.uncertainty, e.line);
    }
    Ok((values, uncertainties, lines))
}

/// The keys the parameters imply, checked against what they must be: a
/// warning within measurement noise (or under [`Validation::WarnOnly`]),
/// an error beyond it.
fn implied(
    implied: &[Option<Entry>; IMPLIED.len()],
    values: &[f64; 26],
    err: &Errors,
) -> Result<Vec<ParameterWarning>, ParameterError> {
    let names = Parameters::BICYCLE_PARAMETERS_NAMES;
    let mut warnings = Vec::new();
    for ((name, equal_to, why), e) in IMPLIED.iter().zip(implied) {
        let Some(e) = e else { continue };
        let (expected, what) = match equal_to {
            Some(other) => {
                let i = names.iter().position(|n| n == other).expect("a parameter");
                (values[i], format!("equal to {other} ({})", values[i]))
            }
            None => (0.0, "0".to_string()),
        };
        let allowed = MEASUREMENT_NOISE_RELATIVE * expected.abs();
        if (e.value - expected).abs() <= VALIDATION_RELATIVE * expected.abs() {
            continue;
        }
        let rule = format!("{why}, so {name} must be {what}, not {}", e.value);
        let finding = err.at(ErrorKind::Physical, e.line, Some(name), &rule);
        if err.validation == Validation::WarnOnly || (e.value - expected).abs() <= allowed {
            let mut w = ParameterWarning::from(finding);
            if err.validation == Validation::Strict {
                w.message += &format!(
                    "; accepted as measurement noise (at most {} %), {name} is not used",
                    MEASUREMENT_NOISE_RELATIVE * 100.0
                );
            }
            warnings.push(w);
        } else {
            return Err(finding);
        }
    }
    Ok(warnings)
}

/// Builds errors that name the file, and says how strictly to validate.
struct Errors<'a> {
    file: Option<&'a Path>,
    validation: Validation,
}

impl<'a> Errors<'a> {
    fn strict(file: Option<&'a Path>) -> Self {
        Errors {
            file,
            validation: Validation::Strict,
        }
    }

    /// `e` with the file named.
    fn placed(&self, mut e: ParameterError) -> ParameterError {
        e.file = self.file.map(Path::to_path_buf);
        e
    }

    /// An error about the whole file.
    fn whole(&self, kind: ErrorKind, rule: &str) -> ParameterError {
        ParameterError {
            kind,
            file: self.file.map(Path::to_path_buf),
            line: None,
            parameter: None,
            rule: rule.to_string(),
        }
    }

    /// A YAML syntax error, or a key given twice in one mapping (which the
    /// YAML specification makes an error of the document).
    fn scan(&self, text: &str, e: &saphyr::ScanError) -> ParameterError {
        let line = e.marker().line();
        if e.info().contains("duplicated key") {
            let key_at = |l: &str| l.split_once(':').map(|(k, _)| k.to_string());
            let lines: Vec<&str> = text.lines().collect();
            if let Some(key) = lines.get(line.wrapping_sub(1)).and_then(|l| key_at(l)) {
                let first = lines[..line - 1]
                    .iter()
                    .position(|l| key_at(l).as_deref() == Some(key.as_str()));
                let rule = match first {
                    Some(i) => format!("given twice (first on line {})", i + 1),
                    None => "given twice".to_string(),
                };
                return self.at(
                    ErrorKind::Duplicate,
                    line,
                    Some(unquote(&key).as_str()),
                    &rule,
                );
            }
        }
        self.at(
            ErrorKind::Syntax,
            line,
            None,
            &format!("not valid YAML: {}", e.info()),
        )
    }

    /// `node` as a mapping of names to values.
    fn mapping<'n, 'input>(
        &self,
        node: &'n MarkedYaml<'input>,
    ) -> Result<Mapping<'n, 'input>, ParameterError> {
        match &node.data {
            YamlData::Mapping(m) => Ok(m),
            _ => Err(self.at(
                ErrorKind::Syntax,
                node.span.start.line(),
                None,
                "expected `name: value` pairs",
            )),
        }
    }

    fn at(
        &self,
        kind: ErrorKind,
        line: usize,
        parameter: Option<&str>,
        rule: &str,
    ) -> ParameterError {
        ParameterError {
            kind,
            file: self.file.map(Path::to_path_buf),
            line: Some(line),
            parameter: parameter.map(str::to_string),
            rule: rule.to_string(),
        }
    }

    /// `value` or `value+/-uncertainty`.
    fn entry(&self, name: &str, text: &str, line: usize) -> Result<Entry, ParameterError> {
        if name.is_empty() {
            return Err(self.at(ErrorKind::Syntax, line, None, "a value without a name"));
        }
        let (value, uncertainty) = match text.split_once("+/-").or(text.split_once('±')) {
            Some((v, u)) => (v.trim(), Some(u.trim())),
            None => (text.trim(), None),
        };
        let number = |t: &str, what: &str| -> Result<f64, ParameterError> {
            let x: f64 = t.parse().map_err(|_| {
                self.at(
                    ErrorKind::Value,
                    line,
                    Some(name),
                    &format!("{what} `{t}` is not a number"),
                )
            })?;
            if !x.is_finite() {
                return Err(self.at(
                    ErrorKind::NotFinite,
                    line,
                    Some(name),
                    &format!("{what} `{t}` is not finite"),
                ));
            }
            Ok(x)
        };
        let value = number(value, "the value")?;
        let uncertainty = uncertainty
            .map(|u| number(u, "the uncertainty"))
            .transpose()?;
        if uncertainty.is_some_and(|u| u < 0.0) {
            return Err(self.at(
                ErrorKind::Value,
                line,
                Some(name),
                "the uncertainty is negative",
            ));
        }
        Ok(Entry {
            name: name.to_string(),
            value,
            uncertainty,
            line,
        })
    }
}

fn strip_comment(line: &str) -> &str {
    match line.find('#') {
        Some(i) => &line[..i],
        None => line,
    }
}

fn unquote(s: &str) -> String {
    let t = s.trim();
    for q in ['"', '\''] {
        if t.len() >= 2 && t.starts_with(q) && t.ends_with(q) {
            return t[1..t.len() - 1].to_string();
        }
    }
    t.to_string()
}

fn first_content_line(text: &str) -> Option<&str> {
    text.lines()
        .map(|l| strip_comment(l).trim())
        .find(|l| !l.is_empty())
}

/// The physical rules of [`Bicycle::validate`], naming parameter `i` as
/// `name(i)` says (a field name, or a file's spelling and line). Values
/// that are not finite are an error whatever `validation` says; of the
/// other rules, the first broken one is the error under
/// [`Validation::Strict`] (rules broken within measurement noise are
/// warnings), and every broken one a warning under
/// [`Validation::WarnOnly`].
pub(crate) fn check(
    p: &Parameters,
    name: impl Fn(usize) -> (&'static str, Option<usize>),
    validation: Validation,
) -> Result<Vec<ParameterWarning>, ParameterError> {
    let fail = |field: &str, kind: ErrorKind, rule: String| {
        let index = Parameters::FIELDS.iter().position(|&f| f == field);
        let (parameter, line) = name(index.expect("a field of Parameters"));
        ParameterError {
            kind,
            file: None,
            line,
            parameter: Some(parameter.to_string()),
            rule,
        }
    };
    finite(p).map_err(|(field, rule)| fail(field, ErrorKind::NotFinite, rule))?;
    let mut findings = Vec::new();
    for rule in [
        positive,
        steer_axis,
        above_ground,
        frame_inertias,
        wheel_inertias,
        mass_matrix,
    ] {
        rule(p, &mut findings);
    }
    let mut warnings = Vec::new();
    for f in findings {
        let e = fail(f.field, ErrorKind::Physical, f.rule);
        if f.within_noise || validation == Validation::WarnOnly {
            warnings.push(e.into());
        } else {
            return Err(e);
        }
    }
    Ok(warnings)
}

/// A broken rule: the field it names, what is wrong, and whether it is
/// broken by no more than measurement noise (a warning, not an error).
struct Finding {
    field: &'static str,
    rule: String,
    within_noise: bool,
}

impl Finding {
    fn broken(field: &'static str, rule: String) -> Self {
        Finding {
            field,
            rule,
            within_noise: false,
        }
    }
}

/// Checks `value ≤ limit` (both non-negative sums of measured moments):
/// within rounding it holds, within [`MEASUREMENT_NOISE_RELATIVE`] of
/// `limit` it is a warning that states the margin, beyond that an error.
/// `what` says which inequality, as `value > limit` would read.
fn at_most(value: f64, limit: f64, field: &'static str, what: &str) -> Option<Finding> {
    if value <= limit + VALIDATION_RELATIVE * (value.abs() + limit.abs()) {
        return None;
    }
    let excess = (value - limit) / limit.abs();
    let within_noise = excess <= MEASUREMENT_NOISE_RELATIVE;
    let verdict = if within_noise {
        format!(
            "; accepted as measurement noise (at most {} %)",
            MEASUREMENT_NOISE_RELATIVE * 100.0
        )
    } else {
        String::new()
    };
    Some(Finding {
        field,
        rule: format!(
            "{what} by {:.2} %: {value} > {limit}{verdict}",
            100.0 * excess
        ),
        within_noise,
    })
}

fn finite(p: &Parameters) -> Result<(), (&'static str, String)> {
    match Parameters::FIELDS
        .iter()
        .zip(p.to_array())
        .find(|(_, v)| !v.is_finite())
    {
        Some((field, v)) => Err((field, format!("{v} is not finite"))),
        None => Ok(()),
    }
}

/// Wheelbase, gravity and wheel radii positive; masses not negative (a
/// massless fork has mass 0), with some mass in all.
fn positive(p: &Parameters, out: &mut Vec<Finding>) {
    for (field, what, v) in [
        ("w", "the wheelbase", p.w),
        ("g", "gravity (g > 0 points down, along z)", p.g),
    ] {
        if v <= 0.0 {
            out.push(Finding::broken(
                field,
                format!("{what} must be positive, not {v}"),
            ));
        }
    }
    for (field, what, v) in [
        ("r_r", "the rear wheel radius", p.r_r),
        ("r_f", "the front wheel radius", p.r_f),
    ] {
        if v <= 0.0 {
            out.push(Finding::broken(
                field,
                format!(
                    "{what} must be positive, not {v}: the equations divide by it \
                     (S = I_yy / r, the wheel's gyrostatic coefficient); a skate (as in \
                     the two-mass-skate bicycle) is the limit of a small radius with I_yy = 0"
                ),
            ));
        }
    }
    for (field, what, v) in [
        ("m_r", "the rear wheel mass", p.m_r),
        ("m_b", "the rear frame mass", p.m_b),
        ("m_h", "the front frame mass", p.m_h),
        ("m_f", "the front wheel mass", p.m_f),
    ] {
        if v < 0.0 {
            out.push(Finding::broken(
                field,
                format!("{what} must not be negative, not {v}"),
            ));
        }
    }
    if p.m_r + p.m_b + p.m_h + p.m_f <= 0.0 {
        out.push(Finding::broken(
            "m_b",
            "the bicycle has no mass: m_R + m_B + m_H + m_F must be positive".into(),
        ));
    }
}

fn steer_axis(p: &Parameters, out: &mut Vec<Finding>) {
    let half_pi = std::f64::consts::FRAC_PI_2;
    if !(p.lambda > -half_pi && p.lambda < half_pi) {
        let rule = format!(
            "the steer axis tilt must lie in (−π/2, π/2), not {}",
            p.lambda
        );
        out.push(Finding::broken("lambda", rule));
    }
}

fn above_ground(p: &Parameters, out: &mut Vec<Finding>) {
    for (field, z, what) in [("z_b", p.z_b, "rear frame"), ("z_h", p.z_h, "front frame")] {
        if z >= 0.0 {
            let rule = format!(
                "the {what} centre of mass must be above the ground (z < 0, z down), not {z}"
            );
            out.push(Finding::broken(field, rule));
        }
    }
}

/// The frames' inertia tensors (in the x–z plane of symmetry): positive
/// semidefinite (a point mass has none), and principal moments that obey
/// the triangle inequality, within measurement noise.
fn frame_inertias(p: &Parameters, out: &mut Vec<Finding>) {
    let frames = [
        (
            ["i_bxx", "i_byy", "i_bzz", "i_bxz"],
            "rear frame",
            [p.i_bxx, p.i_byy, p.i_bzz, p.i_bxz],
        ),
        (
            ["i_hxx", "i_hyy", "i_hzz", "i_hxz"],
            "front frame",
            [p.i_hxx, p.i_hyy, p.i_hzz, p.i_hxz],
        ),
    ];
    for ([fxx, fyy, fzz, fxz], what, [xx, yy, zz, xz]) in frames {
        let negative = [(fxx, "xx", xx), (fyy, "yy", yy), (fzz, "zz", zz)]
            .into_iter()
            .find(|&(_, _, v)| v < 0.0);
        if let Some((field, axes, v)) = negative {
            let rule = format!(
                "the {what} inertia tensor is not positive semidefinite: I_{axes} = {v} < 0"
            );
            out.push(Finding::broken(field, rule));
            continue;
        }
        let det = xx * zz - xz * xz;
        if det < -VALIDATION_RELATIVE * (xx * zz + xz * xz) {
            let rule = format!(
                "the {what} inertia tensor is not positive semidefinite: I_xx I_zz − I_xz² = {det:.4e} < 0"
            );
            out.push(Finding::broken(fxz, rule));
            continue;
        }
        let mean = 0.5 * (xx + zz);
        let radius = (0.25 * (xx - zz) * (xx - zz) + xz * xz).sqrt();
        let (a, b) = (mean + radius, mean - radius);
        let broken =
            format!("the {what} principal moments ({a}, {yy}, {b}) break the triangle inequality");
        for (m, others, field) in [(a, b + yy, fxz), (b, a + yy, fxz), (yy, a + b, fyy)] {
            out.extend(at_most(m, others, field, &broken));
        }
    }
}

/// The wheels: inertias not negative and I_yy ≤ 2 I_xx (a wheel symmetric
/// about its axle has I_zz = I_xx, and a flat disc equality), within
/// measurement noise.
fn wheel_inertias(p: &Parameters, out: &mut Vec<Finding>) {
    for (xx_field, yy_field, what, xx, yy) in [
        ("i_rxx", "i_ryy", "rear wheel", p.i_rxx, p.i_ryy),
        ("i_fxx", "i_fyy", "front wheel", p.i_fxx, p.i_fyy),
    ] {
        for (field, axes, v) in [(xx_field, "xx", xx), (yy_field, "yy", yy)] {
            if v < 0.0 {
                let rule = format!("the {what} inertia I_{axes} must not be negative, not {v}");
                out.push(Finding::broken(field, rule));
            }
        }
        let broken = format!("the {what} breaks I_yy ≤ 2 I_xx (2 × {xx})");
        out.extend(at_most(yy, 2.0 * xx, yy_field, &broken));
    }
}

/// The mass matrix M must be positive definite, or the equations of
/// motion have no solution for the accelerations (a bicycle with no mass
/// or inertia that resists lean or steer).
fn mass_matrix(p: &Parameters, out: &mut Vec<Finding>) {
    let m = p.canonical().m;
    let (lean, det) = (m[(0, 0)], m.determinant());
    let scale = m[(0, 0)].abs() * m[(1, 1)].abs();
    if !(lean > 0.0 && det > VALIDATION_RELATIVE * scale) {
        let rule = format!(
            "the mass matrix M is not positive definite (M_φφ = {lean:.4e}, det M = {det:.4e}): \
             nothing resists lean or steer"
        );
        out.push(Finding::broken("m_h", rule));
    }
}

/// A parameter file of `bicycle` in `format`, as BicycleParameters
/// writes them: text, one `name = value+/-uncertainty` per line in the
/// order of Table 1 (with `v` last where the bicycle has a speed), or YAML
/// nested under `values:` with `parameterization: benchmark` (YAML
/// values are plain numbers, as BicycleParameters writes them: the
/// uncertainties are left out). Values print exactly (they read back as
/// the same floats).
pub fn to_string(bicycle: &Bicycle, format: FileFormat) -> String {
    let mut entries: Vec<(&str, f64, Option<f64>)> = Parameter::ALL
        .iter()
        .map(|&p| {
            (
                p.file_name(),
                bicycle.parameters[p],
                bicycle.uncertainties[p],
            )
        })
        .collect();
    if let Some(v) = bicycle.speed {
        entries.push(("v", v, bicycle.speed_uncertainty));
    }
    let mut out = String::new();
    match format {
        FileFormat::Text => {
            for (name, value, sigma) in entries {
                out += &match sigma {
                    Some(s) => format!("{name} = {value:?}+/-{s:?}\n"),
                    None => format!("{name} = {value:?}\n"),
                };
            }
        }
        FileFormat::Yaml => {
            out += "parameterization: benchmark\nvalues:\n";
            for (name, value, _) in entries {
                out += &format!("  {name}: {value:?}\n");
            }
        }
    }
    out
}

/// Writes the parameter file `text` of `format` to `path`, after checking
/// that it reads back as `expected` (nothing is written when it does not):
/// through a temporary file beside `path`, renamed into place, so that a
/// failure leaves neither a half-written file nor the temporary one.
pub fn save(
    path: &Path,
    text: &str,
    format: FileFormat,
    expected: &Parameters,
) -> Result<(), String> {
    let err = Errors {
        file: Some(path),
        validation: Validation::WarnOnly,
    };
    let back = match format {
        FileFormat::Text => text_entries(text, &err),
        FileFormat::Yaml => yaml_entries(text, &err),
    }
    .and_then(|entries| assemble(entries, &err));
    match back {
        Ok(b) if b.parameters == *expected => write_atomically(path, text.as_bytes()),
        Ok(_) => Err(format!(
            "{}: the file would not read back as these parameters; nothing written",
            path.display()
        )),
        Err(e) => Err(format!(
            "{}: the file would not read back ({e}); nothing written",
            path.display()
        )),
    }
}

/// `text`, a parameter file as BicycleParameters writes it (text or YAML,
/// flat or nested), with the values of `changes` put in place of the old:
/// every other character is kept, uncertainties and comments included,
/// and keys that mirror a changed one (IRzz = IRxx, IFzz = IFxx) change
/// with it. Fails, naming the key, when a changed key is not in the text
/// exactly once.
pub fn rewrite(text: &str, changes: &[(Parameter, f64)]) -> Result<String, String> {
    let mut keys: Vec<(&str, f64)> = Vec::new();
    for &(parameter, value) in changes {
        let key = parameter.file_name();
        keys.push((key, value));
        for (mirror, of) in [("IRzz", "IRxx"), ("IFzz", "IFxx")] {
            if key == of {
                keys.push((mirror, value));
            }
        }
    }
    let mut found = vec![0usize; keys.len()];
    let mut out = String::with_capacity(text.len() + 64);
    for line in text.split_inclusive('\n') {
        let indent = line.len() - line.trim_start().len();
        let rest = &line[indent..];
        let hit = keys.iter().enumerate().find_map(|(k, &(key, value))| {
            let after = rest.strip_prefix(key)?;
            let gap = after.len() - after.trim_start_matches([' ', '\t']).len();
            let sep = after[gap..]
                .chars()
                .next()
                .filter(|c| *c == '=' || *c == ':')?;
            let value_at = indent + key.len() + gap + sep.len_utf8();
            Some((k, value_at, value))
        });
        let Some((k, value_at, value)) = hit else {
            out.push_str(line);
            continue;
        };
        found[k] += 1;
        // The number: after spaces and an optional quote, digits, a point,
        // an exponent, and a sign only first or after the exponent.
        let tail = &line[value_at..];
        let lead = tail.len() - tail.trim_start_matches([' ', '\t', '"', '\'']).len();
        let number = &tail[lead..];
        let mut end = 0;
        for (i, c) in number.char_indices() {
            let sign_ok = i == 0 || matches!(number[..i].chars().last(), Some('e' | 'E'));
            if c.is_ascii_digit()
                || c == '.'
                || c == 'e'
                || c == 'E'
                || (sign_ok && (c == '+' || c == '-'))
            {
                end = i + c.len_utf8();
            } else {
                break;
            }
        }
        if number[..end].parse::<f64>().is_err() {
            return Err(format!("{}: no number to replace", keys[k].0));
        }
        out.push_str(&line[..value_at + lead]);
        out.push_str(&format!("{value:?}"));
        out.push_str(&number[end..]);
    }
    for (k, n) in found.iter().enumerate() {
        let (key, _) = keys[k];
        let mirror = key == "IRzz" || key == "IFzz";
        match n {
            1 => {}
            0 if mirror => {}
            0 => {
                return Err(format!(
                    "{key}: not in the file, so its new value cannot be written"
                ));
            }
            _ => return Err(format!("{key}: in the file {n} times")),
        }
    }
    Ok(out)
}

/// Writes `bytes` to `path` through a file beside it, renamed into place,
/// so that a failure leaves neither a half-written file nor the temporary
/// one. The error names the path.
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let cannot = |e: &dyn fmt::Display| format!("{}: cannot write: {e}", path.display());
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().ok_or_else(|| cannot(&"not a file name"))?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            cannot(&e)
        })
}
