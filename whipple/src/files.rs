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

use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

use saphyr::{LoadableYamlNode, MarkedYaml, Scalar, YamlData};
use saphyr_parser::{Event, Parser};

use crate::tolerances::VALIDATION_RELATIVE;
use crate::{Bicycle, Parameters};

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
    /// A physical rule of spec §2 (mass, radius, angle, inertia, ...).
    Physical,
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
        if let Some(file) = &self.file {
            write!(f, "{}", file.display())?;
            if let Some(line) = self.line {
                write!(f, ":{line}")?;
            }
            write!(f, ": ")?;
        }
        if let Some(p) = &self.parameter {
            write!(f, "{p}: ")?;
        }
        write!(f, "{}", self.rule)
    }
}

impl std::error::Error for ParameterError {}

/// One value read from a file, with where it was.
#[derive(Clone)]
struct Entry {
    name: String,
    value: f64,
    uncertainty: Option<f64>,
    line: usize,
}

/// The largest parameter file read. BicycleParameters' files are a few
/// kilobytes; anything this size is not one, and is refused before it is
/// parsed.
pub const MAX_FILE_BYTES: u64 = 1 << 20;

/// The deepest nesting of YAML mappings and sequences a parameter file may
/// have (the nested format needs two).
pub const MAX_YAML_DEPTH: usize = 8;

/// Reads and validates a parameter file: `.yml`/`.yaml` as YAML, `.txt` as
/// text, anything else by its content (`=` text, `:` YAML). Only regular
/// files of at most [`MAX_FILE_BYTES`] are read, so a FIFO, a device or a
/// huge file is an error, not a hang.
pub(crate) fn read(path: &Path) -> Result<Bicycle, ParameterError> {
    let text = read_text(path).map_err(|rule| ParameterError {
        kind: ErrorKind::Io,
        file: Some(path.to_path_buf()),
        line: None,
        parameter: None,
        rule,
    })?;
    let yaml = match path.extension().and_then(|e| e.to_str()) {
        Some("yml" | "yaml") => true,
        Some("txt") => false,
        _ => first_content_line(&text).is_some_and(|l| !l.contains('=') && l.contains(':')),
    };
    let mut bicycle = if yaml {
        parse_yaml(&text, Some(path))
    } else {
        parse_text(&text, Some(path))
    }?;
    bicycle.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    bicycle.source = Some(path.to_path_buf());
    Ok(bicycle)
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
/// `name = value+/-uncertainty` per line; `file` only names the source in
/// errors.
pub fn parse_text(text: &str, file: Option<&Path>) -> Result<Bicycle, ParameterError> {
    let err = Errors { file };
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
    assemble(entries, &err)
}

/// Parses a BicycleParameters YAML parameter set, flat (`IBxx: 9.2`) or
/// nested (`values:` beside `parameterization: benchmark`; other keys are
/// metadata and ignored). A value may be a number or a string
/// `"9.2+/-0.1"`; `file` only names the source in errors.
pub fn parse_yaml(text: &str, file: Option<&Path>) -> Result<Bicycle, ParameterError> {
    let err = Errors { file };
    check_shape(text, &err)?;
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
                    ErrorKind::Value,
                    key.span.start.line(),
                    Some("parameterization"),
                    &format!("`{kind}` is not supported: only the benchmark parameterization is"),
                ));
            }
            err.mapping(values)?
        }
        None => top,
    };
    let entries = pairs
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
        .collect::<Result<Vec<_>, _>>()?;
    assemble(entries, &err)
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

fn assemble(entries: Vec<Entry>, err: &Errors) -> Result<Bicycle, ParameterError> {
    let names = Parameters::BICYCLE_PARAMETERS_NAMES;
    let mut found: [Option<Entry>; 26] = Default::default();
    let mut speed: Option<Entry> = None;
    for e in entries {
        let slot = if e.name == "v" {
            &mut speed
        } else {
            let Some(i) = names.iter().position(|&n| n == e.name) else {
                let rule = format!(
                    "unknown parameter; expected one of {} (or v)",
                    names.join(" ")
                );
                return Err(err.at(ErrorKind::Unknown, e.line, Some(&e.name), &rule));
            };
            &mut found[i]
        };
        if let Some(first) = slot {
            let rule = format!("given twice (first on line {})", first.line);
            return Err(err.at(ErrorKind::Duplicate, e.line, Some(&e.name), &rule));
        }
        *slot = Some(e);
    }
    let mut values = [0.0; 26];
    let mut uncertainties = [None; 26];
    let mut lines = [0usize; 26];
    for (i, slot) in found.iter().enumerate() {
        let Some(e) = slot else {
            return Err(ParameterError {
                kind: ErrorKind::Missing,
                file: err.file.map(Path::to_path_buf),
                line: None,
                parameter: Some(names[i].to_string()),
                rule: "missing".into(),
            });
        };
        (values[i], uncertainties[i], lines[i]) = (e.value, e.uncertainty, e.line);
    }
    let parameters = Parameters::from_array(values);
    check(&parameters, |i| (names[i], Some(lines[i]))).map_err(|mut e| {
        e.file = err.file.map(Path::to_path_buf);
        e
    })?;
    Ok(Bicycle {
        uncertainties,
        speed: speed.as_ref().map(|e| e.value),
        speed_uncertainty: speed.and_then(|e| e.uncertainty),
        ..Bicycle::from(parameters)
    })
}

/// Builds errors that name the file.
struct Errors<'a> {
    file: Option<&'a Path>,
}

impl Errors<'_> {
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
    fn mapping<'a, 'input>(
        &self,
        node: &'a MarkedYaml<'input>,
    ) -> Result<Mapping<'a, 'input>, ParameterError> {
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
        let (value, uncertainty) = match text.split_once("+/-") {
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
/// `name(i)` says (a field name, or a file's spelling and line). Each rule
/// is one step; the first broken one is reported.
pub(crate) fn check(
    p: &Parameters,
    name: impl Fn(usize) -> (&'static str, Option<usize>),
) -> Result<(), ParameterError> {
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
    let physical = |(field, rule): (&str, String)| fail(field, ErrorKind::Physical, rule);
    finite(p).map_err(|(field, rule)| fail(field, ErrorKind::NotFinite, rule))?;
    positive(p).map_err(physical)?;
    steer_axis(p).map_err(physical)?;
    above_ground(p).map_err(physical)?;
    frame_inertias(p).map_err(physical)?;
    wheel_inertias(p).map_err(physical)
}

/// A broken rule: the field it names and what is wrong.
type Broken = (&'static str, String);

fn finite(p: &Parameters) -> Result<(), Broken> {
    match Parameters::FIELDS
        .iter()
        .zip(p.to_array())
        .find(|(_, v)| !v.is_finite())
    {
        Some((field, v)) => Err((field, format!("{v} is not finite"))),
        None => Ok(()),
    }
}

fn positive(p: &Parameters) -> Result<(), Broken> {
    for (field, what, v) in [
        ("w", "the wheelbase", p.w),
        ("r_r", "the rear wheel radius", p.r_r),
        ("r_f", "the front wheel radius", p.r_f),
        ("m_r", "the rear wheel mass", p.m_r),
        ("m_b", "the rear frame mass", p.m_b),
        ("m_h", "the front frame mass", p.m_h),
        ("m_f", "the front wheel mass", p.m_f),
    ] {
        if v <= 0.0 {
            return Err((field, format!("{what} must be positive, not {v}")));
        }
    }
    Ok(())
}

fn steer_axis(p: &Parameters) -> Result<(), Broken> {
    let half_pi = std::f64::consts::FRAC_PI_2;
    if p.lambda > -half_pi && p.lambda < half_pi {
        return Ok(());
    }
    let rule = format!(
        "the steer axis tilt must lie in (−π/2, π/2), not {}",
        p.lambda
    );
    Err(("lambda", rule))
}

fn above_ground(p: &Parameters) -> Result<(), Broken> {
    for (field, z, what) in [("z_b", p.z_b, "rear frame"), ("z_h", p.z_h, "front frame")] {
        if z >= 0.0 {
            let rule = format!(
                "the {what} centre of mass must be above the ground (z < 0, z down), not {z}"
            );
            return Err((field, rule));
        }
    }
    Ok(())
}

/// The frames' inertia tensors (in the x–z plane of symmetry): positive
/// definite, and principal moments that obey the triangle inequality.
fn frame_inertias(p: &Parameters) -> Result<(), Broken> {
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
        for (field, axes, v) in [(fxx, "xx", xx), (fyy, "yy", yy), (fzz, "zz", zz)] {
            if v <= 0.0 {
                let rule = format!(
                    "the {what} inertia tensor is not positive definite: I_{axes} = {v} ≤ 0"
                );
                return Err((field, rule));
            }
        }
        let det = xx * zz - xz * xz;
        if det <= 0.0 {
            let rule = format!(
                "the {what} inertia tensor is not positive definite: I_xx I_zz − I_xz² = {det:.4e} ≤ 0"
            );
            return Err((fxz, rule));
        }
        let mean = 0.5 * (xx + zz);
        let radius = (0.25 * (xx - zz) * (xx - zz) + xz * xz).sqrt();
        let (a, b) = (mean + radius, mean - radius);
        let tol = VALIDATION_RELATIVE * (a + b + yy);
        for (m, others, field) in [(a, b + yy, fxz), (b, a + yy, fxz), (yy, a + b, fyy)] {
            if m > others + tol {
                let rule = format!(
                    "the {what} principal moments ({a}, {yy}, {b}) break the triangle inequality: {m} > {others}"
                );
                return Err((field, rule));
            }
        }
    }
    Ok(())
}

/// The wheels: positive inertias and I_yy ≤ 2 I_xx (a flat disc has equality).
fn wheel_inertias(p: &Parameters) -> Result<(), Broken> {
    for (xx_field, yy_field, what, xx, yy) in [
        ("i_rxx", "i_ryy", "rear wheel", p.i_rxx, p.i_ryy),
        ("i_fxx", "i_fyy", "front wheel", p.i_fxx, p.i_fyy),
    ] {
        if xx <= 0.0 {
            return Err((
                xx_field,
                format!("the {what} inertia I_xx must be positive, not {xx}"),
            ));
        }
        if yy <= 0.0 {
            return Err((
                yy_field,
                format!("the {what} inertia I_yy must be positive, not {yy}"),
            ));
        }
        if yy > 2.0 * xx * (1.0 + VALIDATION_RELATIVE) {
            return Err((
                yy_field,
                format!("the {what} breaks I_yy ≤ 2 I_xx: {yy} > 2 × {xx}"),
            ));
        }
    }
    Ok(())
}
