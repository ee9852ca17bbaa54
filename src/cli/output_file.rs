//! Output that is complete or absent: a temporary file beside the target, renamed on success.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Files to remove if the process is interrupted: temporary outputs and scratch files.
static UNFINISHED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn unfinished() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    UNFINISHED.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Remembers `path` as unfinished until [`finished`] is called for it.
fn unfinished_push(path: &Path) {
    unfinished().push(path.to_path_buf());
}

fn finished(path: &Path) {
    unfinished().retain(|p| p != path);
}

/// On Ctrl-C or SIGTERM, removes every unfinished file and exits with status 130, so that an
/// interrupted run leaves nothing half-written behind either.
pub fn remove_unfinished_files_on_interrupt() {
    let _ = ctrlc::set_handler(|| {
        for path in unfinished().iter() {
            let _ = std::fs::remove_file(path);
        }
        eprintln!("cardinal-tess: interrupted; unfinished files removed");
        // SAFETY: _exit ends the process at once. Skipping exit-time cleanup is the point: a GPU
        // driver may be working on another thread, and its static destructors would race it.
        unsafe { libc::_exit(130) };
    });
}

/// Why writing an output failed: the writing itself, or the work that produced it (bad input,
/// the GPU), already one sentence.
pub enum Failed {
    Write(std::io::Error),
    Other(String),
}

impl From<std::io::Error> for Failed {
    /// A writer's complaint about the data (see [`bad_data`]) is not a write failure: it is
    /// reported as it is, without "cannot write".
    fn from(e: std::io::Error) -> Self {
        match e.get_ref().and_then(|inner| inner.downcast_ref::<BadData>()) {
            Some(BadData(message)) => Failed::Other(message.clone()),
            None => Failed::Write(e),
        }
    }
}

/// Data a writer cannot hold (a non-finite value for SVG or JSON, 3D points for SVG).
#[derive(Debug)]
struct BadData(String);

impl std::fmt::Display for BadData {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadData {}

/// An I/O error that stands for bad data, reported as `message` alone (writers return
/// `io::Result`, but this is not a failure to write).
pub fn bad_data(message: impl Into<String>) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidData, BadData(message.into()))
}

/// Writes `path` through `fill`: into a temporary file in the same folder, renamed over `path`
/// only when everything was written, so a failure leaves no partial file and clobbers nothing.
pub fn write_atomically(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), String> {
    stream_to(Some(path), |w, _| fill(w).map_err(Failed::from))
}

/// Writes `path` atomically, or stdout for `None` or `-`, through `fill`.
pub fn write_to(path: Option<&Path>, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), String> {
    stream_to(path, |w, _| fill(w).map_err(Failed::from))
}

/// Writes `path` atomically, or stdout for `None` or `-`, through `fill`, which also gets a
/// folder for scratch files (beside the output, or the system's temporary folder for stdout).
pub fn stream_to(
    path: Option<&Path>,
    fill: impl FnOnce(&mut dyn Write, &Path) -> Result<(), Failed>,
) -> Result<(), String> {
    let Some(path) = path.filter(|p| p.as_os_str() != "-") else {
        return write_stdout(fill);
    };
    // A device or pipe (/dev/null, /dev/stdout, a FIFO) is written in place: renaming a file
    // over it would replace the device itself.
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        return write_special(path, fill);
    }
    let name = path.file_name().ok_or_else(|| format!("{}: not a file path", path.display()))?;
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let result = (|| {
        let (temp, file) = TempFile::create_beside(path, &name.to_string_lossy())?;
        let mut writer = BufWriter::with_capacity(1 << 16, file);
        fill(&mut writer, &folder)?;
        let file = writer.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&temp.path, path)?;
        temp.keep();
        Ok(())
    })();
    result.map_err(|e| match e {
        Failed::Write(e) => format!("cannot write {}: {e}", path.display()),
        Failed::Other(message) => message,
    })
}

/// Writes an existing device or pipe through `fill`, with scratch files in the temporary folder.
fn write_special(path: &Path, fill: impl FnOnce(&mut dyn Write, &Path) -> Result<(), Failed>) -> Result<(), String> {
    let result = (|| {
        let mut writer = BufWriter::with_capacity(1 << 16, std::fs::OpenOptions::new().write(true).open(path)?);
        fill(&mut writer, &std::env::temp_dir())?;
        writer.flush()?;
        Ok(())
    })();
    result.map_err(|e| match e {
        Failed::Write(e) => format!("cannot write {}: {e}", path.display()),
        Failed::Other(message) => message,
    })
}

/// Writes to stdout through `fill`. A reader that stops early (`| head`) is not an error.
fn write_stdout(fill: impl FnOnce(&mut dyn Write, &Path) -> Result<(), Failed>) -> Result<(), String> {
    let mut writer = BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
    match fill(&mut writer, &std::env::temp_dir()).and_then(|()| writer.flush().map_err(Failed::Write)) {
        Err(Failed::Write(e)) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(format!("cannot write to stdout: {e}"))
        }
        Err(Failed::Other(message)) => Err(message),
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

/// The temporary file an output is written to: removed when dropped (an error, a panic),
/// unless kept once renamed into place.
struct TempPath {
    path: PathBuf,
    kept: bool,
}

impl TempFile {
    /// Creates `.NAME.cardinal-tess-PID[-N].tmp` beside `path`, never following or reusing an
    /// existing file (a link planted there is not written through).
    fn create_beside(path: &Path, name: &str) -> std::io::Result<(TempPath, File)> {
        let pid = std::process::id();
        for n in 0..100 {
            let suffix = if n == 0 { String::new() } else { format!("-{n}") };
            let temp = path.with_file_name(format!(".{name}.cardinal-tess-{pid}{suffix}.tmp"));
            match std::fs::OpenOptions::new().write(true).create_new(true).open(&temp) {
                Ok(file) => {
                    unfinished_push(&temp);
                    return Ok((TempPath { path: temp, kept: false }, file));
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            }
        }
        Err(std::io::Error::new(std::io::ErrorKind::AlreadyExists, "no free temporary file name beside it"))
    }
}

impl TempPath {
    /// The file is in place: nothing to remove.
    fn keep(mut self) {
        self.kept = true;
    }
}

impl Drop for TempPath {
    fn drop(&mut self) {
        if !self.kept {
            let _ = std::fs::remove_file(&self.path);
        }
        finished(&self.path);
    }
}

/// A scratch file that is removed when dropped: the parts of an output assembled at the end.
pub struct TempFile {
    path: PathBuf,
    file: BufWriter<File>,
}

impl TempFile {
    /// Creates an empty scratch file in `folder`; `label` goes into its name.
    pub fn new(folder: &Path, label: &str) -> std::io::Result<TempFile> {
        use std::sync::atomic::{AtomicU32, Ordering};
        static NEXT: AtomicU32 = AtomicU32::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let path = folder.join(format!(".cardinal-tess-{}-{n}-{label}.tmp", std::process::id()));
        let file = std::fs::OpenOptions::new().read(true).write(true).create_new(true).open(&path)?;
        unfinished_push(&path);
        Ok(TempFile { path, file: BufWriter::with_capacity(1 << 16, file) })
    }

    /// Where new bytes go.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.file
    }

    /// Bytes written so far.
    pub fn len(&mut self) -> std::io::Result<u64> {
        use std::io::Seek;
        self.file.stream_position()
    }

    /// Copies everything written into `out`.
    pub fn copy_to(&mut self, out: &mut dyn Write) -> std::io::Result<u64> {
        use std::io::{Seek, SeekFrom};
        self.file.flush()?;
        let file = self.file.get_mut();
        file.seek(SeekFrom::Start(0))?;
        std::io::copy(&mut std::io::BufReader::with_capacity(1 << 16, &*file), out)
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
        finished(&self.path);
    }
}
