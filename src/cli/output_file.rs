//! Output that is complete or absent: a temporary file beside the target, renamed on success.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes `path` through `fill`: into a temporary file in the same folder, renamed over `path`
/// only when everything was written, so a failure leaves no partial file and clobbers nothing.
pub fn write_atomically(
    path: &Path,
    fill: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), String> {
    let name = path.file_name().ok_or_else(|| format!("{}: not a file path", path.display()))?;
    let temp: PathBuf =
        path.with_file_name(format!(".{}.cardinal-tess-{}.tmp", name.to_string_lossy(), std::process::id()));
    let result = (|| {
        let mut writer = BufWriter::new(File::create(&temp)?);
        fill(&mut writer)?;
        let file = writer.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&temp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&temp);
        format!("cannot write {}: {e}", path.display())
    })
}

/// Writes `path` atomically, or stdout for `None` or `-`, through `fill`.
pub fn write_to(path: Option<&Path>, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), String> {
    match path.filter(|p| p.as_os_str() != "-") {
        Some(path) => write_atomically(path, |w| fill(w)),
        None => write_stdout(|w| fill(w)),
    }
}

/// Writes to stdout through `fill`. A reader that stops early (`| head`) is not an error.
pub fn write_stdout(
    fill: impl FnOnce(&mut BufWriter<std::io::StdoutLock>) -> std::io::Result<()>,
) -> Result<(), String> {
    let mut writer = BufWriter::new(std::io::stdout().lock());
    match fill(&mut writer).and_then(|_| writer.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(format!("cannot write to stdout: {e}")),
        _ => Ok(()),
    }
}

/// Parses an output path flag: not empty and not a folder (bad usage, exit 2).
pub fn parse_output_path(text: &str) -> Result<PathBuf, String> {
    let path = PathBuf::from(text);
    if text.is_empty() || text.ends_with('/') || (text != "-" && path.is_dir()) {
        return Err(format!("`{text}` is not a file path"));
    }
    Ok(path)
}
