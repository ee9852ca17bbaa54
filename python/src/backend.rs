//! The process's one GPU device, created on first use and shared by every call (behind a
//! mutex: one tessellation on it at a time), and the CPU path.

use std::sync::{Mutex, OnceLock};

use cardinal_tess::gpu::{AUTO_MIN_CONTROL_POINTS, AutoChoice, GpuContext, GpuTessellator, JobSize};
use cardinal_tess::{CurveBatch, TessellateOptions, Tessellation, cpu};

use crate::options::Backend;

/// The GPU, or why there is none (kept: a process that has no adapter keeps having none).
static GPU: OnceLock<Result<Mutex<GpuTessellator>, String>> = OnceLock::new();

/// The shared GPU tessellator, created on the first call (slow: call without the GIL).
pub fn gpu() -> Result<&'static Mutex<GpuTessellator>, &'static str> {
    let made = GPU.get_or_init(|| {
        GpuContext::new().and_then(|c| GpuTessellator::new(&c)).map(Mutex::new).map_err(|e| e.to_string())
    });
    made.as_ref().map_err(String::as_str)
}

/// Where a call ran, for `Tessellation.backend`.
#[derive(Clone, Copy)]
pub enum Ran {
    Gpu,
    Cpu,
}

/// Where "auto" runs a big job, and why: found once (the adapters do not change), without a
/// device.
pub fn auto_choice() -> &'static (Ran, String) {
    static CHOICE: OnceLock<(Ran, String)> = OnceLock::new();
    CHOICE.get_or_init(|| match AutoChoice::for_job(JobSize::Unknown) {
        AutoChoice::Gpu(adapter) => (
            Ran::Gpu,
            format!(
                "the GPU {} for jobs from {AUTO_MIN_CONTROL_POINTS} control points, the CPU below",
                adapter.get_info().name
            ),
        ),
        AutoChoice::Cpu(why) => (Ran::Cpu, format!("the CPU: {why}")),
    })
}

/// Runs `job` (of `control_points`) on the GPU that `backend` picks, or on the CPU;
/// `Err(message)` when `gpu` was asked for and there is none. "auto" runs on the CPU where
/// the library's rule says a GPU would not pay (no hardware adapter, or a small job), and a
/// job the GPU path cannot run (`NotOnGpu`; every mode runs on the GPU today) on the CPU.
pub fn run<T>(
    backend: Backend,
    control_points: usize,
    job: impl Fn(Option<&mut GpuTessellator>) -> cardinal_tess::Result<T>,
) -> Result<(cardinal_tess::Result<T>, Ran), String> {
    let gpu = match backend {
        Backend::Cpu => None,
        // Small first: it needs no look at the adapters.
        Backend::Auto if JobSize::ControlPoints(control_points as u64).is_small() => None,
        Backend::Auto if matches!(auto_choice().0, Ran::Cpu) => None,
        Backend::Auto => gpu().ok(),
        Backend::Gpu => Some(gpu().map_err(|e| format!("{e} (backend=\"gpu\"; \"auto\" or \"cpu\" run on the CPU)"))?),
    };
    Ok(match gpu {
        // A panic while holding it (none is known) poisons the lock; the tessellator checks
        // its device on each call, so go on with it.
        Some(lock) => match job(Some(&mut lock.lock().unwrap_or_else(|p| p.into_inner()))) {
            Err(cardinal_tess::Error::NotOnGpu(_)) if backend == Backend::Auto => (job(None), Ran::Cpu),
            result => (result, Ran::Gpu),
        },
        None => (job(None), Ran::Cpu),
    })
}

/// Tessellates on the given GPU, or on every CPU core.
pub fn tessellate(
    gpu: Option<&mut GpuTessellator>,
    batch: &CurveBatch,
    options: &TessellateOptions,
) -> cardinal_tess::Result<Tessellation> {
    match gpu {
        Some(gpu) => gpu.tessellate(batch, options),
        None => cpu::tessellate_parallel(batch, options),
    }
}
