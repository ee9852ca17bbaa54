//! A GPU buffer that grows by doubling and never shrinks, so per-frame updates reuse it.

use crate::error::{Error, Result};

/// One reusable buffer of fixed usage.
#[derive(Debug)]
pub struct GrowBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: Option<wgpu::Buffer>,
}

impl GrowBuffer {
    /// No buffer yet.
    pub const fn new(label: &'static str, usage: wgpu::BufferUsages) -> Self {
        GrowBuffer { label, usage, buffer: None }
    }

    /// Makes the buffer hold at least `size` bytes (at least 16): keeps it when it does,
    /// else replaces it with one of max(size, twice the old) bytes. Returns whether it was replaced.
    pub fn ensure(&mut self, device: &wgpu::Device, size: u64, created: &mut u64) -> Result<bool> {
        let size = size.max(16).next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT);
        let old = self.buffer.as_ref().map_or(0, |b| b.size());
        if old >= size {
            return Ok(false);
        }
        let max = device.limits().max_buffer_size;
        if size > max {
            return Err(Error::BufferTooLarge { needed: size, max });
        }
        let capacity = size.max(old.saturating_mul(2)).min(max);
        self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(self.label),
            size: capacity,
            usage: self.usage,
            mapped_at_creation: false,
        }));
        *created += 1;
        Ok(true)
    }

    /// The buffer; `ensure` must have run.
    pub fn get(&self) -> &wgpu::Buffer {
        self.buffer.as_ref().expect("GrowBuffer::ensure runs before use")
    }

    /// The buffer, if made.
    pub fn buffer(&self) -> Option<&wgpu::Buffer> {
        self.buffer.as_ref()
    }
}
