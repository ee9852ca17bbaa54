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
