//! Parameter files in the formats BicycleParameters uses, and the physical
//! validity rules every parameter set must obey.
//!
//! * Text: one `Name = value` or `Name = value+/-uncertainty` per line
//!   (`IBxx = 9.2+/-0.1`); `#` starts a comment.
//! * YAML, flat (`IBxx: 9.2`), or nested with the values under `values:`
//!   next to `parameterization: benchmark`.
//!
//! A file in Moore's principal parameterization (`kDaa`, `alphaD`, `mP`,
//! …; `parameterization: principal`) is converted to the benchmark one by
//! the derived closed form ([`crate::Principal::to_benchmark`]), its
//! uncertainties carried through the Jacobian ([`PrincipalSource`]).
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
use std::io::{self, Read};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::tolerances::{MEASUREMENT_NOISE_RELATIVE, VALIDATION_RELATIVE};
use crate::{Bicycle, ByParameter, Gains, Parameters};

mod parts;
mod principal;
mod rider_lean;
mod rules;
mod write;
mod yaml;

use parts::{FRONT_PARTS, PART_QUANTITIES, compare_front, extra_body, front_parts};
pub use principal::PrincipalSource;
pub use rider_lean::{
    NAMES as RIDER_LEAN_NAMES, RiderLeanFile, is_rider_lean_file, read_rider_lean,
    rider_lean_from_values, to_model as rider_lean_from_moore2012,
};
pub(crate) use rules::{check, is_skate};
#[cfg(feature = "cli")]
pub(crate) use write::rewrite;
#[cfg(feature = "plot")]
pub(crate) use write::write_atomically;
pub use write::{SaveError, WriteError, save, to_string};
use yaml::yaml_entries;

/// What rule a parameter set broke.
#[non_exhaustive]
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
/// parameter and the rule it broke. An error reading the file keeps the
/// operating system's error as its [`source`](std::error::Error::source).
#[non_exhaustive]
#[derive(Debug, Clone)]
pub struct ParameterError {
    pub kind: ErrorKind,
    pub file: Option<PathBuf>,
    pub line: Option<usize>,
    /// The parameter as the file spells it (or the field name).
    pub parameter: Option<String>,
    pub rule: String,
    cause: Option<Arc<io::Error>>,
}

/// Errors are equal when they say the same thing; the operating system's
/// error behind an [`ErrorKind::Io`] is not compared.
impl PartialEq for ParameterError {
    fn eq(&self, other: &Self) -> bool {
        (
            self.kind,
            &self.file,
            self.line,
            &self.parameter,
            &self.rule,
        ) == (
            other.kind,
            &other.file,
            other.line,
            &other.parameter,
            &other.rule,
        )
    }
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        located(
            f,
            self.file.as_deref(),
            self.line,
            self.parameter.as_deref(),
            &self.rule,
        )
    }
}

impl std::error::Error for ParameterError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.cause
            .as_deref()
            .map(|e| e as &(dyn std::error::Error + 'static))
    }
}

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
        located(
            f,
            self.file.as_deref(),
            self.line,
            self.parameter.as_deref(),
            &self.message,
        )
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

/// `file:line: parameter: message`, with as much of the place as is known.
fn located(
    f: &mut fmt::Formatter<'_>,
    file: Option<&Path>,
    line: Option<usize>,
    parameter: Option<&str>,
    message: &str,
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
    f.write_str(message)
}

/// How the physical rules are applied to a parameter set.
#[non_exhaustive]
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
    let err = Errors {
        file: Some(path),
        validation,
    };
    let mut bicycle = entries_of(path, &err).and_then(|entries| assemble(entries, &err))?;
    bicycle.name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    bicycle.source = Some(path.to_path_buf());
    Ok(bicycle)
}

/// The `name = value` entries of a file, in either format.
fn entries_of(path: &Path, err: &Errors) -> Result<Vec<Entry>, ParameterError> {
    let text = read_text(path).map_err(|(rule, cause)| ParameterError {
        kind: ErrorKind::Io,
        file: Some(path.to_path_buf()),
        line: None,
        parameter: None,
        rule,
        cause: cause.map(Arc::new),
    })?;
    if format_of(path, &text) == FileFormat::Yaml {
        yaml_entries(without_bom(&text), err)
    } else {
        text_entries(without_bom(&text), err)
    }
}

/// Reads a file that holds the eight state feedback gains alone
/// (`kTphi_phi = 0.5`, one per line, or the same as YAML), as the
/// command's `--gains FILE` does.
pub fn read_gains(path: &Path) -> Result<Gains, ParameterError> {
    let err = Errors::strict(Some(path));
    let mut found: [Option<Entry>; 8] = Default::default();
    for e in entries_of(path, &err)? {
        let Some(i) = Gains::NAMES.iter().position(|&n| n == e.name) else {
            let rule = format!(
                "not a feedback gain; a gains file holds the eight gains {} alone",
                Gains::NAMES.join(" ")
            );
            return Err(err.at(ErrorKind::Unknown, e.line, Some(&e.name), &rule));
        };
        if let Some(first) = &found[i] {
            let rule = format!("given twice (first on line {})", first.line);
            return Err(err.at(ErrorKind::Duplicate, e.line, Some(&e.name), &rule));
        }
        found[i] = Some(e);
    }
    gains(&found, &err)?
        .ok_or_else(|| err.whole(ErrorKind::Missing, "the file holds no feedback gains"))
}

/// `text` without a leading UTF-8 byte order mark, which some editors on
/// Windows write.
fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// The file's text, or why it cannot be a parameter file (with the
/// operating system's error where there is one).
fn read_text(path: &Path) -> Result<String, (String, Option<io::Error>)> {
    let cannot = |e: io::Error| (format!("cannot read the file: {e}"), Some(e));
    let metadata = std::fs::metadata(path).map_err(cannot)?;
    if !metadata.is_file() {
        return Err(("cannot read the file: not a regular file".into(), None));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes))
        .map_err(cannot)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err((
            format!(
                "larger than {} KiB: not a parameter file",
                MAX_FILE_BYTES / 1024
            ),
            None,
        ));
    }
    String::from_utf8(bytes).map_err(|e| (format!("not UTF-8 text: {e}"), None))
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
    assemble(entries_of_values(values)?, &err)
}

/// (name, value, uncertainty) as the entries of a file without lines:
/// every value finite, every uncertainty finite and ≥ 0.
fn entries_of_values(values: &[(&str, f64, Option<f64>)]) -> Result<Vec<Entry>, ParameterError> {
    let mut entries = Vec::with_capacity(values.len());
    for &(name, value, uncertainty) in values {
        if !value.is_finite() {
            return Err(ParameterError {
                kind: ErrorKind::NotFinite,
                file: None,
                line: None,
                parameter: Some(name.to_string()),
                rule: format!("{value} is not a finite number"),
                cause: None,
            });
        }
        if let Some(u) = uncertainty.filter(|u| !(u.is_finite() && *u >= 0.0)) {
            return Err(ParameterError {
                kind: ErrorKind::Value,
                file: None,
                line: None,
                parameter: Some(name.to_string()),
                rule: format!("the uncertainty {u} is not a finite number ≥ 0"),
                cause: None,
            });
        }
        entries.push(Entry {
            name: name.to_string(),
            value,
            uncertainty,
            line: 0,
        });
    }
    Ok(entries)
}

/// A parameter set of either model the reader knows: a Whipple bicycle
/// (benchmark or principal parameterization) or a leaning-rider set
/// (MooreRiderLean2012), told apart by its names.
#[derive(Debug, Clone, PartialEq)]
pub enum ParameterSet {
    Whipple(Box<Bicycle>),
    RiderLean(Box<RiderLeanFile>),
}

/// Reads a parameter file of either model ([`ParameterSet`]): a
/// leaning-rider set when a name only that set has is in it, otherwise a
/// Whipple bicycle, as [`Bicycle::from_path_with`] and
/// [`read_rider_lean`] read them.
pub fn read_set(path: &Path, validation: Validation) -> Result<ParameterSet, ParameterError> {
    let err = Errors {
        file: Some(path),
        validation,
    };
    let set = set_of(entries_of(path, &err)?, &err)?;
    let name = path.file_stem().map(|s| s.to_string_lossy().into_owned());
    Ok(match set {
        ParameterSet::Whipple(mut b) => {
            b.name = name;
            b.source = Some(path.to_path_buf());
            ParameterSet::Whipple(b)
        }
        ParameterSet::RiderLean(mut r) => {
            r.name = name;
            r.source = Some(path.to_path_buf());
            ParameterSet::RiderLean(r)
        }
    })
}

/// A parameter file's text in `format`, of either model, read as
/// [`read_set`] reads a file (at most [`MAX_FILE_BYTES`]); `file` only
/// names the source in errors.
pub fn parse_set(
    text: &str,
    format: FileFormat,
    file: Option<&Path>,
    validation: Validation,
) -> Result<ParameterSet, ParameterError> {
    let err = Errors { file, validation };
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(err.whole(
            ErrorKind::Io,
            &format!(
                "larger than {} KiB: not a parameter file",
                MAX_FILE_BYTES / 1024
            ),
        ));
    }
    let text = without_bom(text);
    let entries = match format {
        FileFormat::Yaml => yaml_entries(text, &err)?,
        FileFormat::Text => text_entries(text, &err)?,
    };
    set_of(entries, &err)
}

/// A parameter set of either model given as (name, value, uncertainty),
/// told apart by its names as [`read_set`] tells a file's: a leaning-rider
/// set ([`rider_lean_from_values`]) or a Whipple bicycle ([`from_values`]).
pub fn set_from_values(
    values: &[(&str, f64, Option<f64>)],
    validation: Validation,
) -> Result<ParameterSet, ParameterError> {
    let err = Errors {
        file: None,
        validation,
    };
    set_of(entries_of_values(values)?, &err)
}

fn set_of(entries: Vec<Entry>, err: &Errors) -> Result<ParameterSet, ParameterError> {
    if rider_lean::is_rider_lean(&entries) {
        rider_lean::assemble(entries, err).map(|r| ParameterSet::RiderLean(Box::new(r)))
    } else {
        assemble(entries, err).map(|b| ParameterSet::Whipple(Box::new(b)))
    }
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

/// A file's entries, each where it belongs.
struct Sorted {
    /// The 26 parameters, in the order of Table 1.
    found: [Option<Entry>; 26],
    /// The keys the parameters imply ([`IMPLIED`]).
    implied: [Option<Entry>; IMPLIED.len()],
    speed: Option<Entry>,
    /// The front frame's parts G and S.
    parts: Vec<Entry>,
    /// State feedback gains, in the order of [`Gains::NAMES`].
    gains: [Option<Entry>; 8],
}

fn assemble(entries: Vec<Entry>, err: &Errors) -> Result<Bicycle, ParameterError> {
    if principal::is_principal(&entries) {
        return principal::assemble(entries, err);
    }
    if let Some(e) = entries
        .iter()
        .find(|e| rider_lean::is_rider_lean(std::slice::from_ref(e)))
    {
        let rule = "a parameter of BicycleParameters' leaning-rider set (MooreRiderLean2012): \
                    that is a model of three degrees of freedom, not a Whipple bicycle; \
                    `whipple analyze` reads it, and in Rust `files::read_rider_lean`";
        return Err(err.at(ErrorKind::Unsupported, e.line, Some(&e.name), rule));
    }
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
    let gains = gains(&sorted.gains, err)?;
    let speed = sorted.speed;
    Ok(Bicycle {
        uncertainties,
        gains,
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
        gains: Default::default(),
    };
    for e in entries {
        let slot = if e.name == "v" {
            &mut sorted.speed
        } else if let Some(i) = Gains::NAMES.iter().position(|&n| n == e.name) {
            &mut sorted.gains[i]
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

/// The state feedback gains, all eight or none; a gain is a controller's
/// setting, not a measurement, and takes no uncertainty.
fn gains(found: &[Option<Entry>; 8], err: &Errors) -> Result<Option<Gains>, ParameterError> {
    let given: Vec<&Entry> = found.iter().flatten().collect();
    if given.is_empty() {
        return Ok(None);
    }
    if let Some(e) = given.iter().find(|e| e.uncertainty.is_some()) {
        let rule = "a feedback gain is a controller's setting and takes no uncertainty";
        return Err(err.at(ErrorKind::Physical, e.line, Some(&e.name), rule));
    }
    if let Some(i) = found.iter().position(Option::is_none) {
        let rule = format!(
            "missing: state feedback takes all eight gains ({}), and {} is given",
            Gains::NAMES.join(" "),
            given[0].name
        );
        return Err(ParameterError {
            kind: ErrorKind::Missing,
            file: err.file.map(Path::to_path_buf),
            line: None,
            parameter: Some(Gains::NAMES[i].to_string()),
            rule,
            cause: None,
        });
    }
    Ok(Some(Gains::new(std::array::from_fn(|i| {
        found[i].as_ref().map_or(0.0, |e| e.value)
    }))))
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
        let rule = "a key of BicycleParameters' principal parameterization in a file of \
                    benchmark parameters: give one parameterization or the other";
        err.at(ErrorKind::Unsupported, e.line, Some(&e.name), rule)
    } else {
        let rule = format!(
            "unknown parameter; expected one of {} (or v, or {}, or the feedback gains {})",
            Parameters::BICYCLE_PARAMETERS_NAMES.join(" "),
            IMPLIED.map(|(n, ..)| n).join(" "),
            Gains::NAMES.join(" ")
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
                cause: None,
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
        warnings.extend(implied_key(e, name, expected, &what, why, err)?);
    }
    Ok(warnings)
}

/// One implied key `e` (named `name`) against the value `expected` it must
/// have (`what` says it, `why` says why): nothing where it has it, a
/// warning within measurement noise (or under [`Validation::WarnOnly`]),
/// an error beyond it.
fn implied_key(
    e: &Entry,
    name: &str,
    expected: f64,
    what: &str,
    why: &str,
    err: &Errors,
) -> Result<Option<ParameterWarning>, ParameterError> {
    if (e.value - expected).abs() <= VALIDATION_RELATIVE * expected.abs() {
        return Ok(None);
    }
    let rule = format!("{why}, so {name} must be {what}, not {}", e.value);
    let finding = err.at(ErrorKind::Physical, e.line, Some(name), &rule);
    let allowed = MEASUREMENT_NOISE_RELATIVE * expected.abs();
    if err.validation == Validation::WarnOnly || (e.value - expected).abs() <= allowed {
        let mut w = ParameterWarning::from(finding);
        if err.validation == Validation::Strict {
            w.message += &format!(
                "; accepted as measurement noise (at most {} %), {name} is not used",
                MEASUREMENT_NOISE_RELATIVE * 100.0
            );
        }
        Ok(Some(w))
    } else {
        Err(finding)
    }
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

    /// The benchmark rules on `parameters` converted from another
    /// parameterization: an error or warning names the benchmark
    /// parameter and the file, and says where the parameters came from
    /// (`rule_origin` after an error's rule, `warning_origin` after a
    /// warning's message).
    fn converted(
        &self,
        parameters: &Parameters,
        rule_origin: &str,
        warning_origin: &str,
    ) -> Result<Vec<ParameterWarning>, ParameterError> {
        let warnings = check(
            parameters,
            |i| (Parameters::BICYCLE_PARAMETERS_NAMES[i], None),
            self.validation,
        )
        .map_err(|mut e| {
            e.rule += rule_origin;
            self.placed(e)
        })?;
        Ok(warnings
            .into_iter()
            .map(|mut w| {
                w.file = self.file.map(Path::to_path_buf);
                w.message += warning_origin;
                w
            })
            .collect())
    }

    /// An error about the whole file.
    fn whole(&self, kind: ErrorKind, rule: &str) -> ParameterError {
        ParameterError {
            kind,
            file: self.file.map(Path::to_path_buf),
            line: None,
            parameter: None,
            rule: rule.to_string(),
            cause: None,
        }
    }

    pub(super) fn at(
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
            cause: None,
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
