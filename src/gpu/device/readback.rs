//! Reading GPU buffers back, blocking, with failures as errors: the one place every readback
//! (headless results, statuses, meshes, images) goes through.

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

/// Maps a MAP_READ buffer, waits, and copies its bytes out.
pub fn read_mapped(device: &wgpu::Device, buffer: &wgpu::Buffer) -> Result<Vec<u8>> {
    let slice = buffer.slice(..);
    map_and_wait(device, &slice)?;
    let bytes = slice.get_mapped_range().map_err(|e| Error::Readback(e.to_string()))?.to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// The first `bytes` of `buffer` (COPY_SRC) as `T`s: copied to a staging buffer (the copy
/// rounded up to wgpu's copy alignment, within the buffer), submitted and mapped (blocking: for
/// statuses, tests and tools, not frames).
pub fn read_prefix<T: bytemuck::Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    buffer: &wgpu::Buffer,
    bytes: u64,
) -> Result<Vec<T>> {
    read_range(device, queue, buffer, 0, bytes)
}

/// As [`read_prefix`], the `bytes` from byte `offset` (a multiple of 4).
pub fn read_range<T: bytemuck::Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    buffer: &wgpu::Buffer,
    offset: u64,
    bytes: u64,
) -> Result<Vec<T>> {
    use crate::gpu::device::errors::{Probe, scoped};
    if bytes == 0 {
        return Ok(Vec::new());
    }
    let size = bytes.next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
    let staging = scoped(device, Probe::Always, || {
        let staging = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cardinal-tess readback"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_buffer_to_buffer(buffer, offset, &staging, 0, size.min(buffer.size() - offset));
        queue.submit([encoder.finish()]);
        Ok(staging)
    })?;
    let slice = staging.slice(..);
    map_and_wait(device, &slice)?;
    let data = slice.get_mapped_range().map_err(|e| Error::Readback(e.to_string()))?;
    let values = bytemuck::cast_slice(&data[..bytes as usize]).to_vec();
    drop(data);
    staging.unmap();
    Ok(values)
}
