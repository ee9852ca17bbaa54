//! Turning wgpu's errors into this crate's, through error scopes instead of the panic handler.

use crate::error::Error;

/// Converts a wgpu error caught by a scope or the uncaptured handler.
pub fn from_wgpu(error: wgpu::Error) -> Error {
    match error {
        wgpu::Error::OutOfMemory { .. } => Error::OutOfMemory(error.to_string()),
        other => Error::Gpu(other.to_string()),
    }
}

/// Runs `work` inside validation, out-of-memory and internal error scopes on this thread and
/// returns the first error that any of them, or `work` itself, reports.
pub fn scoped<T>(device: &wgpu::Device, work: impl FnOnce() -> Result<T, Error>) -> Result<T, Error> {
    let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let result = work();
    // Scopes pop innermost first.
    let caught = [validation.pop(), internal.pop(), oom.pop()].into_iter().find_map(pollster::block_on);
    match caught {
        Some(e) => Err(from_wgpu(e)),
        None => result,
    }
}
