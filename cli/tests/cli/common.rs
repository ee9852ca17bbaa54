//! Shared by the binary's tests: running it, scratch folders, and the GPU they may need.
#![allow(dead_code)]

use std::sync::{Mutex, MutexGuard, OnceLock};

use cardinal_tess::gpu::GpuContext;

/// The fix for a GPU test that finds no adapter.
pub const NO_ADAPTER_FIX: &str = "with no GPU, install lavapipe (`apt-get install mesa-vulkan-drivers`) \
    or set CARDINAL_TESS_SKIP_GPU=1 to skip the GPU tests (they then show as ignored)";

/// Holds the GPU for one test (the binary's GPU runs take turns) after checking once that an
/// adapter exists: without one it panics naming the fix.
///
/// Every GPU test is marked `#[cfg_attr(skip_gpu, ignore = "CARDINAL_TESS_SKIP_GPU=1")]` (build.rs
/// sets `skip_gpu`) and calls this first.
pub fn gpu() -> MutexGuard<'static, ()> {
    static SHARED: OnceLock<Mutex<()>> = OnceLock::new();
    let shared = SHARED.get_or_init(|| {
        let context =
            GpuContext::new().unwrap_or_else(|e| panic!("this GPU test needs a GPU adapter: {e}; {NO_ADAPTER_FIX}"));
        eprintln!("GPU tests run on: {} ({:?})", context.adapter_info().name, context.adapter_info().backend);
        Mutex::new(())
    });
    // A failed test must not poison the lock for the others.
    shared.lock().unwrap_or_else(|e| e.into_inner())
}

/// A fresh empty folder for one test (named after it; the process id keeps test binaries apart).
pub fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("cardinal-tess-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The names in `dir`, sorted.
pub fn files_in(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

/// Runs the `cardinal-tess` binary with `args`, feeding `stdin` from a thread (a large output
/// must not block on a full stdin pipe; a process that exits early makes the write fail, fine).
pub fn run_binary(args: &[&str], stdin: &[u8]) -> std::process::Output {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_cardinal-tess"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary starts");
    let mut pipe = child.stdin.take().unwrap();
    let input = stdin.to_vec();
    let writer = std::thread::spawn(move || {
        let _ = pipe.write_all(&input);
    });
    let output = child.wait_with_output().unwrap();
    writer.join().unwrap();
    output
}
