//! `whipple lab`: the bicycle on a web page, served on this machine (see
//! [`crate::lab`]).

use std::io::Write;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::PathBuf;

use super::Failure;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Parameter files to offer beside the bundled bicycles (text or YAML,
    /// read by the same rules as every subcommand's).
    #[arg(value_name = "FILE")]
    files: Vec<PathBuf>,
    /// The port to listen on (0: any free one; the address is printed).
    #[arg(long, value_name = "P", default_value_t = 8137)]
    port: u16,
    /// The address to listen on. Anything but loopback lets other machines
    /// reach the page: a warning says so.
    #[arg(long, value_name = "HOST", default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST))]
    host: IpAddr,
    /// Open the page in the default browser.
    #[arg(long)]
    open: bool,
}

pub fn run(args: &Args, out: &mut impl Write) -> Result<(), Failure> {
    let mut offered = Vec::new();
    for f in &args.files {
        // Read now, so that a bad file is an error here, not on the page.
        crate::files::read_set(f, crate::files::Validation::Strict)
            .map_err(|e| Failure::Input(e.to_string()))?;
        let text = std::fs::read_to_string(f)
            .map_err(|e| Failure::Input(format!("{}: cannot read the file: {e}", f.display())))?;
        let name = f.file_stem().map_or_else(
            || f.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        );
        offered.push((name, f.display().to_string(), text));
    }
    if !args.host.is_loopback() {
        eprintln!(
            "whipple: warning: listening on {}: other machines can reach the page (it writes nothing, but anyone who can reach it can use it)",
            args.host
        );
    }
    let open = args.open;
    crate::lab::serve(
        SocketAddr::new(args.host, args.port),
        offered,
        move |address| {
            let url = format!("http://{address}/");
            println!("whipple lab: {url} (Ctrl-C stops it)");
            let _ = std::io::stdout().flush();
            if open {
                open_browser(&url);
            }
        },
    )
    .map_err(|e| Failure::Input(format!("cannot serve on {}:{}: {e}", args.host, args.port)))?;
    writeln!(out)?;
    Ok(())
}

/// Opens `url` with the desktop's opener; a failure only says so.
fn open_browser(url: &str) {
    let opener = if cfg!(target_os = "macos") {
        "open"
    } else if cfg!(target_os = "windows") {
        "explorer"
    } else {
        "xdg-open"
    };
    if let Err(e) = std::process::Command::new(opener).arg(url).spawn() {
        eprintln!("whipple: warning: cannot open a browser ({opener}: {e}); open {url}");
    }
}
