//! BicycleParameters' YAML files, flat or nested under `values:`.

use saphyr::{LoadableYamlNode, MarkedYaml, Scalar, YamlData};
use saphyr_parser::{Event, Parser};

use super::{Entry, ErrorKind, Errors, MAX_YAML_DEPTH, ParameterError, unquote};

/// The top-level keys of BicycleParameters' nested YAML besides `values`.
/// The parameterizations read, as BicycleParameters names them: its files'
/// `benchmark` and `principal`, and its parameter sets' class names
/// (`to_yaml` writes `Meijaard2007`, `Meijaard2007WithFeedback` with the
/// gains, `Moore2019`, `MooreRiderLean2012`). Which one a file is in, its
/// keys say, and they must agree.
const BENCHMARK_NAMES: [&str; 6] = [
    "benchmark",
    "Meijaard2007",
    "Meijaard2007WithFeedback",
    "principal",
    "Moore2019",
    "MooreRiderLean2012",
];

const METADATA_KEYS: [&str; 4] = ["parameterization", "parameters", "rider", "description"];

pub(super) fn yaml_entries(text: &str, err: &Errors) -> Result<Vec<Entry>, ParameterError> {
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
    // What a nested file says it is: (line, principal or not).
    let mut declared = None;
    let pairs = match values {
        Some((_, values)) => {
            if let Some((key, kind)) = top
                .iter()
                .find(|(key, _)| key_text(key) == Some("parameterization"))
                && !scalar_text(kind).is_some_and(|k| BENCHMARK_NAMES.contains(&k.as_str()))
            {
                let kind = scalar_text(kind).unwrap_or_default();
                return Err(err.at(
                    ErrorKind::Unsupported,
                    key.span.start.line(),
                    Some("parameterization"),
                    &format!(
                        "`{kind}` is not supported: only the benchmark, principal and leaning-rider parameterizations are ({})",
                        BENCHMARK_NAMES.map(|k| format!("`{k}`")).join(", ")
                    ),
                ));
            }
            if let Some((key, kind)) = top
                .iter()
                .find(|(key, _)| key_text(key) == Some("parameterization"))
            {
                let kind = match scalar_text(kind).as_deref() {
                    Some("principal" | "Moore2019") => Declared::Principal,
                    Some("MooreRiderLean2012") => Declared::RiderLean,
                    _ => Declared::Benchmark,
                };
                declared = Some((key.span.start.line(), kind));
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
        .collect::<Result<Vec<Entry>, ParameterError>>()
        .and_then(|entries| {
            let Some((line, said)) = declared else {
                return Ok(entries);
            };
            let are = if super::principal::is_principal(&entries) {
                Declared::Principal
            } else if super::rider_lean::is_rider_lean(&entries) {
                Declared::RiderLean
            } else {
                Declared::Benchmark
            };
            if said == are {
                return Ok(entries);
            }
            let rule = format!(
                "the file says its values are in the {} parameterization, but they are {} parameters",
                said.name(),
                are.name()
            );
            Err(err.at(ErrorKind::Unsupported, line, Some("parameterization"), &rule))
        })
}

/// What a nested file's `parameterization` says it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Declared {
    Benchmark,
    Principal,
    RiderLean,
}

impl Declared {
    fn name(self) -> &'static str {
        match self {
            Declared::Benchmark => "benchmark",
            Declared::Principal => "principal",
            Declared::RiderLean => "leaning-rider (MooreRiderLean2012)",
        }
    }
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

pub(super) type Mapping<'a, 'input> = &'a saphyr::AnnotatedMapping<'input, MarkedYaml<'input>>;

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

impl Errors<'_> {
    /// A YAML syntax error, or a key given twice in one mapping (which the
    /// YAML specification makes an error of the document).
    pub(super) fn scan(&self, text: &str, e: &saphyr::ScanError) -> ParameterError {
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
    pub(super) fn mapping<'n, 'input>(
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
}
