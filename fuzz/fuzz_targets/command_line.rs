//! The command's argument handling on arbitrary command lines (arguments
//! separated by NUL bytes): parsing and the checks of options that are
//! wrong together must never panic, and a refusal is a usage error (exit
//! code 2) with a message, or help and version (exit code 0).

#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let args = std::iter::once("whipple").chain(text.split('\0'));
    match whipple::command::parse(args) {
        Ok(cli) => {
            let _ = format!("{cli:?}");
        }
        Err(e) => {
            let message = e.render().to_string();
            assert!(!message.trim().is_empty());
            assert!(matches!(e.exit_code(), 0 | 2), "{message}");
        }
    }
});
