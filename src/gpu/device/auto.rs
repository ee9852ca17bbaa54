//! Where a headless job asked to run "auto" runs: on a hardware GPU when there is one and the
//! job is big enough to pay for starting it, else on the CPU (the CLI's `--backend auto`,
//! Python's `backend="auto"`). Both paths write the same bytes; only the time differs.
//!
//! Software adapters (Mesa's lavapipe and llvmpipe, device type `Cpu`) run the shaders on the
//! same cores as the CPU path, with a device to start first (about 0.65 s here for the CLI) and
//! every buffer copied: on this project's 2-core machine a 1 M-point job took 0.82-0.97 s on
//! lavapipe against 0.17-0.19 s on the CPU path. A hardware GPU pays off only past its start-up,
//! so jobs below [`AUTO_MIN_CONTROL_POINTS`] (or [`AUTO_MIN_INPUT_BYTES`] of input file) run on
//! the CPU. `--backend gpu` / `backend="gpu"` still force the adapter.

use crate::gpu::device::context::{adapter_candidates, create_instance, no_adapter_reason};

/// Jobs with fewer control points than this run on the CPU under "auto" (50 000 points are
/// about 800 000 output points at 16 samples a segment: some 0.15 s on two cores, the order of
/// a device's start-up).
pub const AUTO_MIN_CONTROL_POINTS: u64 = 50_000;

/// The same threshold for an input file whose points are not counted yet: its size in bytes
/// (50 000 control points of CSV are about a megabyte).
pub const AUTO_MIN_INPUT_BYTES: u64 = 1 << 20;

/// How big a job is, as far as its caller knows before running it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JobSize {
    /// Control points in the batch.
    ControlPoints(u64),
    /// Bytes of the input file.
    InputBytes(u64),
    /// Not known before it is read (a stream): counted as big.
    Unknown,
}

impl JobSize {
    /// Whether the job is too small to pay for a device's start-up (true below the thresholds).
    pub fn is_small(self) -> bool {
        self.too_small().is_some()
    }

    /// Why the job is too small for a GPU, if it is.
    fn too_small(self) -> Option<String> {
        match self {
            JobSize::ControlPoints(n) if n < AUTO_MIN_CONTROL_POINTS => Some(format!(
                "{n} control points are too few to pay for a GPU's start-up (from {AUTO_MIN_CONTROL_POINTS})"
            )),
            JobSize::InputBytes(n) if n < AUTO_MIN_INPUT_BYTES => Some(format!(
                "an input this small is done before a GPU starts (from {} KiB)",
                AUTO_MIN_INPUT_BYTES >> 10
            )),
            _ => None,
        }
    }
}

/// What "auto" chose, and why (for the summary line and `info`).
#[derive(Debug)]
pub enum AutoChoice {
    /// This hardware adapter (the best one: Vulkan first, discrete before integrated).
    Gpu(Box<wgpu::Adapter>),
    /// The CPU path, for the reason given (a phrase: "the only adapters are software").
    Cpu(String),
}

impl AutoChoice {
    /// Chooses for a job of `size`: a small job runs on the CPU at once (nothing enumerated,
    /// which costs a Vulkan instance: some 50 ms and 50 MB here); else the best hardware
    /// adapter of [`adapter_candidates`] (enumerated, no device made), if there is one.
    pub fn for_job(size: JobSize) -> AutoChoice {
        if let Some(why) = size.too_small() {
            return AutoChoice::Cpu(why);
        }
        let candidates = adapter_candidates(&create_instance());
        // lavapipe and llvmpipe share a name: each once.
        let mut names: Vec<String> = Vec::new();
        for name in candidates.iter().map(|a| a.get_info().name) {
            if !names.contains(&name) {
                names.push(name);
            }
        }
        match candidates.into_iter().find(|a| is_hardware(a.get_info().device_type)) {
            Some(adapter) => AutoChoice::Gpu(Box::new(adapter)),
            None => AutoChoice::Cpu(no_hardware(&names)),
        }
    }
}

/// Real GPUs, and virtual ones (a VM's GPU is usually a real one passed through); not `Cpu`
/// (software rasterizers) nor `Other`.
fn is_hardware(device_type: wgpu::DeviceType) -> bool {
    matches!(
        device_type,
        wgpu::DeviceType::DiscreteGpu | wgpu::DeviceType::IntegratedGpu | wgpu::DeviceType::VirtualGpu
    )
}

/// Why the CPU runs a job when no adapter named `names` is hardware.
fn no_hardware(names: &[String]) -> String {
    match names {
        [] => no_adapter_reason().to_string(),
        _ => format!("the only adapters are software: {}", names.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn software_adapters_only_or_none_say_why_the_cpu_runs() {
        let names = ["llvmpipe (LLVM 19.1.7, 256 bits)".to_string()];
        assert_eq!(no_hardware(&names), "the only adapters are software: llvmpipe (LLVM 19.1.7, 256 bits)");
        assert!(no_hardware(&[]).starts_with("no GPU adapter"), "{}", no_hardware(&[]));
    }

    #[test]
    fn a_small_job_runs_on_the_cpu_without_looking_at_adapters() {
        for size in [JobSize::ControlPoints(10), JobSize::InputBytes(100)] {
            match AutoChoice::for_job(size) {
                AutoChoice::Cpu(why) => {
                    assert!(why.contains("too few") || why.contains("too small") || why.contains("small"), "{why}")
                }
                AutoChoice::Gpu(_) => panic!("a GPU for {size:?}"),
            }
        }
    }

    #[test]
    fn small_jobs_are_small_below_the_thresholds_and_streams_are_big() {
        assert!(JobSize::ControlPoints(AUTO_MIN_CONTROL_POINTS - 1).is_small());
        assert!(!JobSize::ControlPoints(AUTO_MIN_CONTROL_POINTS).is_small());
        assert!(JobSize::InputBytes(AUTO_MIN_INPUT_BYTES - 1).is_small());
        assert!(!JobSize::InputBytes(AUTO_MIN_INPUT_BYTES).is_small());
        assert!(!JobSize::Unknown.is_small());
        assert!(matches!(
            [DeviceType::DiscreteGpu, DeviceType::IntegratedGpu, DeviceType::VirtualGpu].map(is_hardware),
            [true, true, true]
        ));
        assert!(!is_hardware(DeviceType::Cpu) && !is_hardware(DeviceType::Other));
    }

    use wgpu::DeviceType;
}
