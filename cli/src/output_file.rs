//! Output that is complete or absent: a temporary file beside the target, renamed on success;
//! scratch files without names; the temporaries of killed runs removed by the next.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Files to remove if the process is interrupted: temporary outputs (scratch files have no name).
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

/// Writes `path` atomically, or stdout for `None` or `-`, through `fill`, which also gets a
/// folder for scratch files (beside the output, or the system's temporary folder for stdout).
///
/// An existing output keeps what makes it that file: a symlink is written through (the new
/// file is renamed over its target), the permission bits and, where allowed, the owner carry
/// over, and a file with other hard links is rewritten in place once the whole output exists.
/// A file the user may not write, or with no write permission bit at all (which root could
/// otherwise write), is refused rather than replaced.
pub fn stream_to(
    path: Option<&Path>,
    fill: impl FnOnce(&mut dyn Write, &Path) -> Result<(), Failed>,
) -> Result<(), String> {
    let Some(path) = path.filter(|p| p.as_os_str() != "-") else {
        return write_stdout(fill);
    };
    // /dev/stdout and its kin name a descriptor this process already has, whatever it is (a
    // pipe, a terminal, a file the shell opened to append): written as `-` writes stdout.
    match inherited_descriptor(path) {
        Some(1) => return write_stdout(fill),
        Some(fd) => return write_in_place(path, duplicate(fd), fill),
        None => {}
    }
    if path.file_name().is_none() {
        return Err(format!("{}: not a file path", path.display()));
    }
    // A device, pipe or socket (/dev/null, a FIFO, /proc/PID/fd/N of a pipe) is written in
    // place: renaming a file over it would replace the device itself. The kernel's own lookup
    // tells, as it follows /proc's links to pipes, which name no file to replace.
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        return write_in_place(path, std::fs::OpenOptions::new().write(true).open(path), fill);
    }
    let target = through_links(path);
    let existing = std::fs::metadata(&target).ok();
    if let Some(meta) = &existing {
        refuse_read_only(path, &target, meta)?;
    }
    let folder = folder_of(&target);
    remove_stale_temporaries(&folder);
    let result = (|| {
        let (temp, file) = TempPath::create_in(&folder)?;
        let mut writer = BufWriter::with_capacity(1 << 16, file);
        fill(&mut writer, &folder)?;
        let file = writer.into_inner().map_err(|e| e.into_error())?;
        Ok(put_in_place(temp, file, &target, existing.as_ref())?)
    })();
    result.map_err(|e| match e {
        Failed::Write(e) => format!("cannot write {}: {e}", path.display()),
        Failed::Other(message) => message,
    })
}

/// Puts the finished temporary file in place of `target`: renamed over it, with the replaced
/// file's owner and mode; or, for a file with other hard links, copied into it.
fn put_in_place(
    temp: TempPath,
    file: File,
    target: &Path,
    existing: Option<&std::fs::Metadata>,
) -> std::io::Result<()> {
    match existing {
        Some(meta) if meta.nlink() > 1 => return copy_into(file, target),
        Some(meta) => take_owner_and_mode(&file, meta)?,
        None => {}
    }
    file.sync_all()?;
    std::fs::rename(&temp.path, target)?;
    temp.keep();
    Ok(())
}

/// The file `path` names after following symlinks (up to 40, as the kernel does), so that
/// the link stays a link; a dangling link names the file it would create.
fn through_links(path: &Path) -> PathBuf {
    let mut path = path.to_path_buf();
    for _ in 0..40 {
        let Ok(link) = std::fs::read_link(&path) else { break };
        path = folder_of(&path).join(link);
    }
    path
}

/// The folder `path` is in (`.` for a bare name).
fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Refuses to replace a file the user may not write: renaming over it needs only the folder's
/// permission, which would silently defeat a read-only file. No write bit at all counts as
/// read-only for root too (access() says root may write anything).
fn refuse_read_only(path: &Path, target: &Path, meta: &std::fs::Metadata) -> Result<(), String> {
    use std::os::unix::ffi::OsStrExt;
    let writable = std::ffi::CString::new(target.as_os_str().as_bytes())
        // SAFETY: access reads a NUL-terminated path that lives through the call.
        .is_ok_and(|c| unsafe { libc::access(c.as_ptr(), libc::W_OK) } == 0);
    if writable && meta.mode() & 0o222 != 0 {
        return Ok(());
    }
    Err(format!("{} is read-only: refusing to replace it (make it writable or remove it first)", path.display()))
}

/// Gives the new file the replaced one's owner (where allowed: root, or a group the user is
/// in) and mode; set-id bits only if the owner carried over.
fn take_owner_and_mode(file: &File, meta: &std::fs::Metadata) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    let same_owner = std::os::unix::fs::fchown(file, Some(meta.uid()), Some(meta.gid())).is_ok();
    let mode = meta.mode() & if same_owner { 0o7777 } else { 0o777 };
    file.set_permissions(std::fs::Permissions::from_mode(mode))
}

/// Copies the finished output over a hard-linked file's contents: a rename would leave its
/// other names on the old contents. Not atomic: only a failure while copying can leave it
/// partly written (the output was complete before the copy began).
fn copy_into(mut temp: File, target: &Path) -> std::io::Result<()> {
    use std::io::{Seek, SeekFrom};
    temp.seek(SeekFrom::Start(0))?;
    let mut out = std::fs::OpenOptions::new().write(true).truncate(true).open(target)?;
    std::io::copy(&mut std::io::BufReader::with_capacity(1 << 16, temp), &mut out)?;
    out.sync_all()
}

/// Writes an open device, pipe or descriptor through `fill`, with scratch files in the
/// temporary folder. A reader that stops early (`| head`) is not an error, as for stdout.
fn write_in_place(
    path: &Path,
    file: std::io::Result<File>,
    fill: impl FnOnce(&mut dyn Write, &Path) -> Result<(), Failed>,
) -> Result<(), String> {
    let result = (|| {
        let mut writer = BufWriter::with_capacity(1 << 16, file?);
        fill(&mut writer, &std::env::temp_dir())?;
        writer.flush()?;
        Ok(())
    })();
    match result {
        Err(Failed::Write(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(Failed::Write(e)) => Err(format!("cannot write {}: {e}", path.display())),
        Err(Failed::Other(message)) => Err(message),
        Ok(()) => Ok(()),
    }
}

/// The descriptor `path` names when it is one of this process's own: /dev/stdout (1),
/// /dev/stderr (2), /dev/fd/N or /proc/self/fd/N.
fn inherited_descriptor(path: &Path) -> Option<i32> {
    let text = path.to_str()?;
    match text {
        "/dev/stdout" => return Some(1),
        "/dev/stderr" => return Some(2),
        _ => {}
    }
    let n = text.strip_prefix("/dev/fd/").or_else(|| text.strip_prefix("/proc/self/fd/"))?;
    n.bytes().all(|b| b.is_ascii_digit()).then(|| n.parse().ok()).flatten()
}

/// A new handle on descriptor `fd` (closing it leaves `fd` open).
fn duplicate(fd: i32) -> std::io::Result<File> {
    use std::os::fd::FromRawFd;
    // SAFETY: dup makes a new descriptor, which the File then owns alone.
    match unsafe { libc::dup(fd) } {
        -1 => Err(std::io::Error::last_os_error()),
        new => Ok(unsafe { File::from_raw_fd(new) }),
    }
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

/// Temporary files are `.cardinal-tess-PID-N.tmp`: short whatever the output's name (which
/// may take all 255 bytes a name may have), and recognisable by a later run as a dead
/// process's, to remove.
const TEMP_PREFIX: &str = ".cardinal-tess-";
const TEMP_SUFFIX: &str = ".tmp";

/// A file in `folder` that never has a name (Linux's O_TMPFILE): nothing to remove, whenever
/// the process ends.
fn nameless(folder: &Path) -> std::io::Result<File> {
    use std::os::unix::fs::OpenOptionsExt;
    std::fs::OpenOptions::new().read(true).write(true).mode(0o600).custom_flags(libc::O_TMPFILE).open(folder)
}

/// Creates a new temporary file in `folder`, open to read and write, never following or
/// reusing an existing file (a link planted there is not written through). It is locked while
/// open, so that no other run removes it as stale (see [`remove_stale_temporaries`]).
fn create_temp(folder: &Path) -> std::io::Result<(PathBuf, File)> {
    use std::os::fd::AsRawFd;
    use std::sync::atomic::{AtomicU32, Ordering};
    static NEXT: AtomicU32 = AtomicU32::new(0);
    let pid = std::process::id();
    for _ in 0..100 {
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let path = folder.join(format!("{TEMP_PREFIX}{pid}-{n}{TEMP_SUFFIX}"));
        match std::fs::OpenOptions::new().read(true).write(true).create_new(true).open(&path) {
            Ok(file) => {
                // Best effort: a file system without locks still has the pid check.
                // SAFETY: flock on a descriptor this function owns.
                unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
                return Ok((path, file));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(std::io::Error::new(std::io::ErrorKind::AlreadyExists, "no free temporary file name beside it"))
}

/// The pid in a temporary file's name, if `name` is exactly one of ours.
fn temp_owner(name: &str) -> Option<i32> {
    let middle = name.strip_prefix(TEMP_PREFIX)?.strip_suffix(TEMP_SUFFIX)?;
    let (pid, n) = middle.split_once('-')?;
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    if !digits(pid) || !digits(n) {
        return None;
    }
    pid.parse().ok().filter(|&pid| pid > 0)
}

/// Whether no process `pid` exists (a process of another user still exists: EPERM).
fn is_dead(pid: i32) -> bool {
    // SAFETY: signal 0 sends nothing; it only asks whether the process exists.
    let failed = unsafe { libc::kill(pid, 0) } == -1;
    failed && std::io::Error::last_os_error().raw_os_error() == Some(libc::ESRCH)
}

/// Removes the temporary files a killed run (SIGKILL, a crash, a power cut) left in `folder`:
/// ours by name, of a process that no longer exists, and not locked by a live one (a pid in
/// another pid namespace may look dead here). Anything else is left alone; failures are ignored.
fn remove_stale_temporaries(folder: &Path) {
    let Ok(entries) = std::fs::read_dir(folder) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name();
        if name.to_str().and_then(temp_owner).is_some_and(is_dead) {
            remove_if_unlocked(&entry.path());
        }
    }
}

/// Removes `path` if it is a regular file that no process holds locked.
fn remove_if_unlocked(path: &Path) {
    use std::os::fd::AsRawFd;
    use std::os::unix::fs::OpenOptionsExt;
    let open = std::fs::OpenOptions::new().read(true).custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK).open(path);
    let Ok(file) = open else { return };
    // SAFETY: flock on a descriptor this function owns.
    if file.metadata().is_ok_and(|m| m.is_file())
        && unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) } == 0
    {
        let _ = std::fs::remove_file(path);
    }
}

/// The temporary file an output is written to: removed when dropped (an error, a panic),
/// unless kept once renamed into place.
struct TempPath {
    path: PathBuf,
    kept: bool,
}

impl TempPath {
    /// Creates a temporary file in `folder`, removed on Ctrl-C or SIGTERM until finished.
    fn create_in(folder: &Path) -> std::io::Result<(TempPath, File)> {
        let (path, file) = create_temp(folder)?;
        unfinished_push(&path);
        Ok((TempPath { path, kept: false }, file))
    }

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

/// A scratch file: the parts of an output assembled at the end, or a copy of an input that
/// must be read out of order. It has no name: it is removed as soon as it is made, so the
/// system reclaims it however the process ends (even SIGKILL); it is read back through its
/// open handle.
pub struct TempFile {
    file: BufWriter<File>,
}

impl TempFile {
    /// Creates an empty, already removed, scratch file in `folder` (so on its file system).
    pub fn new(folder: &Path) -> std::io::Result<TempFile> {
        let file = match nameless(folder) {
            Ok(file) => file,
            // A file system without O_TMPFILE: a named file, removed at once (a SIGKILL in
            // between, a window of microseconds, would leave it).
            Err(_) => {
                let (path, file) = create_temp(folder)?;
                std::fs::remove_file(&path)?;
                file
            }
        };
        Ok(TempFile { file: BufWriter::with_capacity(1 << 16, file) })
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

    /// The file with everything written, to read by position.
    pub fn into_file(self) -> std::io::Result<File> {
        self.file.into_inner().map_err(|e| e.into_error())
    }
}
