//! Writing the generated files, or checking that they are fresh.
//!
//! Writes are atomic: each file goes to a temporary file beside its target
//! and is renamed over it, so a failed run leaves no half-written file.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

/// One generated file: its path relative to the workspace root.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct File {
    pub path: &'static str,
    pub contents: String,
}

/// The workspace root, where the committed generated files live.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("derive lives one level below the workspace root")
        .to_path_buf()
}

/// The files under `root` that are missing or differ from `files`.
pub fn stale(root: &Path, files: &[File]) -> Vec<&'static str> {
    files
        .iter()
        .filter(|f| fs::read(root.join(f.path)).ok().as_deref() != Some(f.contents.as_bytes()))
        .map(|f| f.path)
        .collect()
}

/// Writes the stale ones of `files` under `root` and returns their paths.
pub fn write(root: &Path, files: &[File]) -> Result<Vec<&'static str>, String> {
    let changed = stale(root, files);
    for f in files.iter().filter(|f| changed.contains(&f.path)) {
        write_atomic(&root.join(f.path), f.contents.as_bytes())?;
    }
    Ok(changed)
}

fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), String> {
    let dir = path
        .parent()
        .ok_or_else(|| format!("{}: has no parent directory", path.display()))?;
    fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| format!("{}: not a file name", path.display()))?;
    let tmp = dir.join(format!(".{name}.derive-{}.tmp", std::process::id()));
    let result = fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(contents).and_then(|()| f.sync_all()))
        .and_then(|()| fs::rename(&tmp, path));
    result.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        format!("{}: cannot write: {e}", path.display())
    })
}
