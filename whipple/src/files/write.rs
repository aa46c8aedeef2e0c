//! Writing parameter files: whole bicycles, edits that keep a file's
//! layout, and writes that leave nothing half-written.

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

use super::yaml::yaml_entries;
use super::{Errors, FileFormat, Validation, assemble, text_entries};
use crate::{Bicycle, Parameter, Parameters};

/// A parameter file of `bicycle` in `format`, as BicycleParameters
/// writes them: text, one `name = value+/-uncertainty` per line in the
/// order of Table 1 (with `v` last where the bicycle has a speed), or YAML
/// nested under `values:` with `parameterization: benchmark` (YAML
/// values are plain numbers, as BicycleParameters writes them: the
/// uncertainties are left out). Values print exactly (they read back as
/// the same floats). A bicycle converted from principal parameters is
/// written without uncertainties: its benchmark ones are correlated, and a
/// file holds independent ones.
pub fn to_string(bicycle: &Bicycle, format: FileFormat) -> String {
    let independent = bicycle.principal.is_none();
    let mut entries: Vec<(&str, f64, Option<f64>)> = Parameter::ALL
        .iter()
        .map(|&p| {
            (
                p.file_name(),
                bicycle.parameters[p],
                bicycle.uncertainties[p].filter(|_| independent),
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

/// A file that could not be written: the path, and the operating
/// system's error as the [`source`](std::error::Error::source). Nothing
/// half-written is left behind.
#[non_exhaustive]
#[derive(Debug)]
pub struct WriteError {
    pub path: PathBuf,
    cause: io::Error,
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: cannot write: {}", self.path.display(), self.cause)
    }
}

impl std::error::Error for WriteError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.cause)
    }
}

/// Why [`save`] wrote nothing.
#[non_exhaustive]
#[derive(Debug)]
pub enum SaveError {
    /// The text would not read back as the parameters it should hold:
    /// why, or `None` when it reads back as other values.
    ReadBack {
        path: PathBuf,
        error: Option<Box<super::ParameterError>>,
    },
    /// The file could not be written.
    Write(WriteError),
}

impl fmt::Display for SaveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SaveError::ReadBack { path, error: None } => write!(
                f,
                "{}: the file would not read back as these parameters; nothing written",
                path.display()
            ),
            SaveError::ReadBack {
                path,
                error: Some(e),
            } => write!(
                f,
                "{}: the file would not read back ({e}); nothing written",
                path.display()
            ),
            SaveError::Write(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for SaveError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SaveError::ReadBack { error, .. } => error
                .as_deref()
                .map(|e| e as &(dyn std::error::Error + 'static)),
            SaveError::Write(e) => Some(e),
        }
    }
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
) -> Result<(), SaveError> {
    let err = Errors {
        file: Some(path),
        validation: Validation::WarnOnly,
    };
    let back = match format {
        FileFormat::Text => text_entries(text, &err),
        FileFormat::Yaml => yaml_entries(text, &err),
    }
    .and_then(|entries| assemble(entries, &err));
    let path = path.to_path_buf();
    match back {
        Ok(b) if b.parameters == *expected => {
            write_atomically(&path, text.as_bytes()).map_err(SaveError::Write)
        }
        Ok(_) => Err(SaveError::ReadBack { path, error: None }),
        Err(e) => Err(SaveError::ReadBack {
            path,
            error: Some(Box::new(e)),
        }),
    }
}

/// `text`, a parameter file as BicycleParameters writes it (text or YAML,
/// flat or nested), with the values of `changes` put in place of the old:
/// every other character is kept, uncertainties and comments included,
/// and keys that mirror a changed one (IRzz = IRxx, IFzz = IFxx) change
/// with it. Fails, naming the key, when a changed key is not in the text
/// exactly once.
#[cfg(feature = "cli")]
pub(crate) fn rewrite(text: &str, changes: &[(Parameter, f64)]) -> Result<String, String> {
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
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let cannot = |cause| WriteError {
        path: path.to_path_buf(),
        cause,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().ok_or_else(|| {
        cannot(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a file name",
        ))
    })?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, bytes)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            cannot(e)
        })
}
