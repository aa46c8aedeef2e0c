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
//! optional speed `v`).

use std::fmt;
use std::path::{Path, PathBuf};

use crate::Parameters;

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

/// A parameter set as a file gives it: the values, the uncertainties where
/// the file has them (kept for propagation), and the speed if it names one.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterSet {
    pub parameters: Parameters,
    /// Standard uncertainty per parameter, in the order of
    /// [`Parameters::FIELDS`]; `None` where the file gives none.
    pub uncertainties: [Option<f64>; 26],
    /// The forward speed `v`, if the file gives one.
    pub speed: Option<f64>,
    pub speed_uncertainty: Option<f64>,
}

/// One value read from a file, with where it was.
#[derive(Clone)]
struct Entry {
    name: String,
    value: f64,
    uncertainty: Option<f64>,
    line: usize,
}

impl ParameterSet {
    /// Reads and validates a parameter file: `.yml`/`.yaml` as YAML,
    /// anything else by its content (`=` text, `:` YAML).
    pub fn from_path(path: impl AsRef<Path>) -> Result<Self, ParameterError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ParameterError {
            kind: ErrorKind::Io,
            file: Some(path.to_path_buf()),
            line: None,
            parameter: None,
            rule: format!("cannot read the file: {e}"),
        })?;
        let yaml = match path.extension().and_then(|e| e.to_str()) {
            Some("yml" | "yaml") => true,
            Some("txt") => false,
            _ => first_content_line(&text).is_some_and(|l| !l.contains('=') && l.contains(':')),
        };
        let file = Some(path);
        if yaml {
            Self::parse_yaml(&text, file)
        } else {
            Self::parse_text(&text, file)
        }
    }

    /// Parses BicycleParameters' text format; `file` only names the source
    /// in errors.
    pub fn parse_text(text: &str, file: Option<&Path>) -> Result<Self, ParameterError> {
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
        Self::assemble(entries, &err)
    }

    /// Parses a BicycleParameters YAML parameter set, flat or nested
    /// (`values:` with `parameterization: benchmark`).
    pub fn parse_yaml(text: &str, file: Option<&Path>) -> Result<Self, ParameterError> {
        let err = Errors { file };
        let mut top: Vec<(String, String, usize)> = Vec::new();
        let mut values: Option<Vec<(String, String, usize)>> = None;
        let mut in_values = false;
        for (i, raw) in text.lines().enumerate() {
            let content = strip_comment(raw);
            if content.trim().is_empty() || content.trim() == "---" {
                continue;
            }
            let indented = content.starts_with([' ', '\t']);
            let Some((key, value)) = content.trim().split_once(':') else {
                return Err(err.at(ErrorKind::Syntax, i + 1, None, "expected `name: value`"));
            };
            let (key, value) = (unquote(key.trim()), unquote(value.trim()));
            if indented {
                if !in_values {
                    // Nested metadata we do not use.
                    continue;
                }
                values
                    .get_or_insert_with(Vec::new)
                    .push((key, value, i + 1));
            } else {
                in_values = key == "values" && value.is_empty();
                if in_values {
                    values.get_or_insert_with(Vec::new);
                } else {
                    top.push((key, value, i + 1));
                }
            }
        }
        let pairs = match values {
            Some(values) => {
                if let Some((_, kind, line)) = top.iter().find(|(k, _, _)| k == "parameterization")
                    && kind != "benchmark"
                {
                    return Err(err.at(
                        ErrorKind::Value,
                        *line,
                        Some("parameterization"),
                        &format!(
                            "`{kind}` is not supported: only the benchmark parameterization is"
                        ),
                    ));
                }
                values
            }
            None => top,
        };
        let entries = pairs
            .iter()
            .map(|(k, v, line)| err.entry(k, v, *line))
            .collect::<Result<Vec<_>, _>>()?;
        Self::assemble(entries, &err)
    }

    fn assemble(entries: Vec<Entry>, err: &Errors) -> Result<Self, ParameterError> {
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
        parameters
            .check(|i| (names[i], Some(lines[i])))
            .map_err(|mut e| {
                e.file = err.file.map(Path::to_path_buf);
                e
            })?;
        Ok(ParameterSet {
            parameters,
            uncertainties,
            speed: speed.as_ref().map(|e| e.value),
            speed_uncertainty: speed.and_then(|e| e.uncertainty),
        })
    }
}

/// Builds errors that name the file.
struct Errors<'a> {
    file: Option<&'a Path>,
}

impl Errors<'_> {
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

impl Parameters {
    /// Reads and validates a parameter file (see [`ParameterSet::from_path`]).
    pub fn from_path(path: impl AsRef<Path>) -> Result<Parameters, ParameterError> {
        ParameterSet::from_path(path).map(|s| s.parameters)
    }

    /// The physical rules of a standing bicycle (spec §2): finite values,
    /// positive wheelbase, radii and masses, |λ| < π/2, frame inertia
    /// tensors positive definite with principal moments that obey the
    /// triangle inequality, wheels with positive inertias and
    /// I_yy ≤ 2 I_xx, and both frames' centres of mass above the ground.
    pub fn validate(&self) -> Result<(), ParameterError> {
        self.check(|i| (Parameters::FIELDS[i], None))
    }

    /// [`Parameters::validate`], naming parameter `i` as `name(i)` says.
    fn check(
        &self,
        name: impl Fn(usize) -> (&'static str, Option<usize>),
    ) -> Result<(), ParameterError> {
        let values = self.to_array();
        let index = |field: &str| {
            Parameters::FIELDS
                .iter()
                .position(|&f| f == field)
                .expect("a field")
        };
        let fail = |field: &str, rule: String| {
            let (parameter, line) = name(index(field));
            Err(ParameterError {
                kind: ErrorKind::Physical,
                file: None,
                line,
                parameter: Some(parameter.to_string()),
                rule,
            })
        };
        for (i, v) in values.iter().enumerate() {
            if !v.is_finite() {
                let (parameter, line) = name(i);
                return Err(ParameterError {
                    kind: ErrorKind::NotFinite,
                    file: None,
                    line,
                    parameter: Some(parameter.to_string()),
                    rule: format!("{v} is not finite"),
                });
            }
        }
        for (field, what) in [
            ("w", "the wheelbase"),
            ("r_r", "the rear wheel radius"),
            ("r_f", "the front wheel radius"),
            ("m_r", "the rear wheel mass"),
            ("m_b", "the rear frame mass"),
            ("m_h", "the front frame mass"),
            ("m_f", "the front wheel mass"),
        ] {
            let v = values[index(field)];
            if v <= 0.0 {
                return fail(field, format!("{what} must be positive, not {v}"));
            }
        }
        let half_pi = std::f64::consts::FRAC_PI_2;
        if !(self.lambda > -half_pi && self.lambda < half_pi) {
            return fail(
                "lambda",
                format!(
                    "the steer axis tilt must lie in (−π/2, π/2), not {}",
                    self.lambda
                ),
            );
        }
        for (field, z, what) in [
            ("z_b", self.z_b, "rear frame"),
            ("z_h", self.z_h, "front frame"),
        ] {
            if z >= 0.0 {
                return fail(
                    field,
                    format!(
                        "the {what} centre of mass must be above the ground (z < 0, z down), not {z}"
                    ),
                );
            }
        }
        for (prefix, what, (xx, yy, zz, xz)) in [
            (
                "i_b",
                "rear frame",
                (self.i_bxx, self.i_byy, self.i_bzz, self.i_bxz),
            ),
            (
                "i_h",
                "front frame",
                (self.i_hxx, self.i_hyy, self.i_hzz, self.i_hxz),
            ),
        ] {
            let field = |axes: &str| format!("{prefix}{axes}");
            for (axes, v) in [("xx", xx), ("yy", yy), ("zz", zz)] {
                if v <= 0.0 {
                    return fail(
                        &field(axes),
                        format!(
                            "the {what} inertia tensor is not positive definite: I_{axes} = {v} ≤ 0"
                        ),
                    );
                }
            }
            let det = xx * zz - xz * xz;
            if det <= 0.0 {
                return fail(
                    &field("xz"),
                    format!(
                        "the {what} inertia tensor is not positive definite: I_xx I_zz − I_xz² = {det:.4e} ≤ 0"
                    ),
                );
            }
            let mean = 0.5 * (xx + zz);
            let radius = (0.25 * (xx - zz) * (xx - zz) + xz * xz).sqrt();
            let (a, b) = (mean + radius, mean - radius);
            let tol = 1e-12 * (a + b + yy);
            for (m, others, axes) in [(a, b + yy, "xz"), (b, a + yy, "xz"), (yy, a + b, "yy")] {
                if m > others + tol {
                    return fail(
                        &field(axes),
                        format!(
                            "the {what} principal moments ({a}, {yy}, {b}) break the triangle inequality: {m} > {others}"
                        ),
                    );
                }
            }
        }
        for (xx_field, yy_field, what, xx, yy) in [
            ("i_rxx", "i_ryy", "rear wheel", self.i_rxx, self.i_ryy),
            ("i_fxx", "i_fyy", "front wheel", self.i_fxx, self.i_fyy),
        ] {
            if xx <= 0.0 {
                return fail(
                    xx_field,
                    format!("the {what} inertia I_xx must be positive, not {xx}"),
                );
            }
            if yy <= 0.0 {
                return fail(
                    yy_field,
                    format!("the {what} inertia I_yy must be positive, not {yy}"),
                );
            }
            if yy > 2.0 * xx * (1.0 + 1e-12) {
                return fail(
                    yy_field,
                    format!("the {what} breaks I_yy ≤ 2 I_xx: {yy} > 2 × {xx}"),
                );
            }
        }
        Ok(())
    }
}
