//! The parameter-file reader on arbitrary input: text (first byte even)
//! or YAML (odd). It must never panic, and every refusal must name the
//! file, the line where there is one, and the rule; what it accepts the
//! analysis must answer without panicking.

#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use whipple::files::{parse_text, parse_yaml};
use whipple::{ErrorKind, ParameterError};

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    let file = Path::new("fuzz.txt");
    let read = if selector % 2 == 0 {
        parse_text(&text, Some(file))
    } else {
        parse_yaml(&text, Some(file))
    };
    match read {
        Ok(bicycle) => {
            let _ = bicycle.weave_speed();
            let _ = bicycle.capsize_speed();
            let _ = bicycle.stable_speeds(f64::INFINITY);
            let _ = bicycle.eigenvalues(5.0);
        }
        Err(e) => refusal(&e, file),
    }
});

/// A refusal says where and why.
fn refusal(e: &ParameterError, file: &Path) {
    assert_eq!(e.file.as_deref(), Some(file), "{e}");
    assert!(!e.rule.trim().is_empty(), "{e:?}");
    assert!(e.to_string().starts_with("fuzz.txt"), "{e}");
    match e.kind {
        ErrorKind::Unknown | ErrorKind::Duplicate | ErrorKind::Value | ErrorKind::NotFinite => {
            assert!(e.line.is_some() && e.parameter.is_some(), "{e:?}")
        }
        ErrorKind::Syntax => {
            assert!(
                e.line.is_some() || e.rule.contains("no YAML document"),
                "{e:?}"
            )
        }
        ErrorKind::Missing | ErrorKind::Physical => assert!(e.parameter.is_some(), "{e:?}"),
        _ => {}
    }
}
