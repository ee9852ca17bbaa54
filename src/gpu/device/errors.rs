//! Turning wgpu's errors into this crate's, through error scopes instead of the panic handler.

use crate::error::{Error, WgpuError};

/// Converts a wgpu error caught by a scope or the uncaptured handler, keeping it as the source.
/// Device loss is not told from the error (wgpu reports work on a lost device as a plain
/// validation error): [`scoped`] probes the device when it catches one, and the context's
/// device-lost callback records it.
pub fn from_wgpu(error: wgpu::Error) -> Error {
    match error {
        wgpu::Error::OutOfMemory { .. } => Error::OutOfMemory(WgpuError::new(error)),
        other => Error::Gpu(WgpuError::new(other)),
    }
}

/// Runs `work` inside validation, out-of-memory and internal error scopes on this thread and
/// returns the first error that any of them, or `work` itself, reports; `DeviceLost` if the
/// device turns out to be lost (work on a lost device silently does nothing).
pub fn scoped<T>(device: &wgpu::Device, probe: Probe, work: impl FnOnce() -> Result<T, Error>) -> Result<T, Error> {
    let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let result = work();
    // Scopes pop innermost first.
    let caught = [validation.pop(), internal.pop(), oom.pop()].into_iter().find_map(pollster::block_on);
    if (probe == Probe::Always || caught.is_some()) && is_lost(device) {
        return Err(Error::DeviceLost("the device was lost (or destroyed)".into()));
    }
    match caught {
        Some(e) => Err(from_wgpu(e)),
        None => result,
    }
}

/// When `scoped` checks for a lost device (the check makes a tiny buffer).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Probe {
    /// After work that makes GPU objects (it would silently do nothing on a lost device).
    Always,
    /// Only to explain an error a scope caught: hot paths that only write existing buffers.
    OnError,
}

/// Whether `device` is lost. WebGPU reports no errors for work on a lost device, but every
/// buffer it makes is invalid: even one mapped at creation cannot be read.
pub fn is_lost(device: &wgpu::Device) -> bool {
    let probe = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("cardinal-tess device-loss probe"),
        size: wgpu::COPY_BUFFER_ALIGNMENT,
        usage: wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: true,
    });
    let lost = probe.slice(..).get_mapped_range_mut().is_err();
    if !lost {
        probe.unmap();
    }
    lost
}
