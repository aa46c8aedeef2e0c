//! The `whipple` command: see [`whipple::command`], or `whipple --help`.

#![forbid(unsafe_code)]

fn main() -> std::process::ExitCode {
    whipple::command::main()
}
