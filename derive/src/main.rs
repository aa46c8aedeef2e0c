//! `cargo run -p derive`: regenerates the closed forms in Rust, C and LaTeX.
//! `cargo run -p derive -- verify`: proves them equal to a first-principles
//! derivation and to Appendix A.

/// mimalloc rather than the system's allocator: symbolica allocates and
/// frees an atom for nearly every step, and regeneration takes about a
/// tenth less time (BENCHMARKS.md, "Regeneration").
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Derive the Whipple bicycle's linearized equations of motion from
/// Appendix B of Meijaard et al. (2007) and write their closed forms as
/// Rust, C and LaTeX.
#[derive(Parser)]
#[command(version, about, args_conflicts_with_subcommands = true)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Write nothing; list the generated files that are stale and exit 1
    /// if there are any.
    #[arg(long)]
    check: bool,
    /// Print the wall time of each phase of the regeneration to stderr.
    #[arg(long)]
    timings: bool,
    /// Write (or check) the generated tree under DIR instead of the
    /// workspace.
    #[arg(long, value_name = "DIR")]
    out_dir: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Derive M, C1, K0, K2 a second time from the four rigid bodies
    /// (Kane's method, no-slip constraints, contact forces eliminated) and
    /// prove exactly that both derivations and Appendix A agree, one line
    /// per entry. Exits 1 if any check differs, 2 if a derivation fails.
    Verify {
        /// Print the wall time of each phase to stderr.
        #[arg(long)]
        timings: bool,
    },
}

fn main() -> ExitCode {
    if std::env::var_os("SYMBOLICA_HIDE_BANNER").is_none() {
        // SAFETY: nothing else runs yet; the variable keeps symbolica's
        // licence banner off stdout when the binary is run directly.
        unsafe { std::env::set_var("SYMBOLICA_HIDE_BANNER", "1") };
    }
    let cli = Cli::parse();
    if let Some(Command::Verify { timings }) = cli.command {
        if timings {
            derive::tools::timing::enable();
        }
        let code = verify();
        if timings {
            eprint!("{}", derive::tools::timing::report());
        }
        return code;
    }
    let root = cli
        .out_dir
        .unwrap_or_else(derive::tools::output::workspace_root);
    if cli.timings {
        derive::tools::timing::enable();
    }
    let start = std::time::Instant::now();
    let files = match derive::generate() {
        Ok(files) => files,
        Err(e) => {
            eprintln!("error: derivation failed: {e}");
            return ExitCode::from(2);
        }
    };
    if cli.timings {
        eprintln!(
            "{}{:>9.1} ms  in all, derived and rendered",
            derive::tools::timing::report(),
            start.elapsed().as_secs_f64() * 1e3
        );
    }
    if cli.check {
        let stale = derive::tools::output::stale(&root, &files);
        if stale.is_empty() {
            println!("all {} generated files are up to date", files.len());
            return ExitCode::SUCCESS;
        }
        for path in &stale {
            println!("stale: {path}");
        }
        eprintln!("run `cargo run -p derive` and commit the result");
        return ExitCode::from(1);
    }
    match derive::tools::output::write(&root, &files) {
        Ok(changed) => {
            for path in &changed {
                println!("wrote {}", root.join(path).display());
            }
            println!(
                "{} of {} generated files changed",
                changed.len(),
                files.len()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn verify() -> ExitCode {
    match derive::sym(|| derive::verify::run().map(|r| (r.render(), r.failures().is_empty()))) {
        Ok((text, agree)) => {
            print!("{text}");
            if agree {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }
        Err(e) => {
            eprintln!("error: derivation failed: {e}");
            ExitCode::from(2)
        }
    }
}
