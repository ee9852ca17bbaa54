//! Mapping a buffer for reading and waiting for it, with failures as errors.

use crate::error::{Error, Result};

/// Maps `slice` for reading and blocks until it is mapped (or fails).
pub fn map_and_wait(device: &wgpu::Device, slice: &wgpu::BufferSlice<'_>) -> Result<()> {
    let (sender, receiver) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = sender.send(r);
    });
    device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| Error::DeviceLost(e.to_string()))?;
    match receiver.try_recv() {
        Ok(Ok(())) => Ok(()),
        Ok(Err(e)) => Err(Error::Readback(e.to_string())),
        Err(_) => Err(Error::Readback("the mapping never completed".into())),
    }
}

/// The first `bytes` of `buffer` as `T`s: copied to a staging buffer, submitted and mapped
/// (blocking: for tests and tools, not frames).
pub fn read_prefix<T: bytemuck::Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    buffer: &wgpu::Buffer,
    bytes: u64,
) -> Result<Vec<T>> {
    use crate::gpu::device::errors::{Probe, scoped};
    if bytes == 0 {
        return Ok(Vec::new());
    }
    let staging = scoped(device, Probe::Always, || {
        let staging = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cardinal-tess mesh readback"),
            size: bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, bytes);
        queue.submit([encoder.finish()]);
        Ok(staging)
    })?;
    let slice = staging.slice(..);
    map_and_wait(device, &slice)?;
    let data = slice.get_mapped_range().map_err(|e| Error::Readback(e.to_string()))?;
    let values = bytemuck::cast_slice(&data).to_vec();
    drop(data);
    staging.unmap();
    Ok(values)
}
