//! Where the GPU stroke pass writes: the vertex, index and indirect buffers a renderer draws, with
//! fixed capacities, and the status after a record.

use crate::error::{Error, Result};
use crate::gpu::errors::{Probe, scoped};
use crate::gpu::readback::read_prefix;
use crate::stroke::{StrokeMesh, StrokeVertex};

/// Bytes of the draw buffer: `DrawIndexedIndirectArgs` at 0, the status at [`STATUS_OFFSET`].
pub(crate) const DRAW_BYTES: u64 = 64;
/// Where the status (eight u32) is in the draw buffer.
pub(crate) const STATUS_OFFSET: u64 = 32;

/// What a stroke record made, read back by [`GpuStrokeMesh::read`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StrokeStatus {
    /// Vertices the whole batch needs (u32 saturating). `u32::MAX` also says a segment's walk
    /// was cut short: lavapipe ends an invocation after 65535 loop iterations in all (a segment
    /// of some 30 000 vertices); its curve and the ones after it are then not drawn.
    pub vertices_needed: u32,
    /// Indices the whole batch needs.
    pub indices_needed: u32,
    /// Vertices of the whole curves that fit, the ones drawn.
    pub vertices_drawn: u32,
    /// Indices drawn (the indirect draw's index count).
    pub indices_drawn: u32,
    /// Curves drawn: the first this many, whole.
    pub curves_drawn: u32,
}

/// The stroke mesh's buffers on the GPU: [`StrokeVertex`]es (draw them with
/// [`crate::gpu::stroke_vertex_buffer_layout`]), `u32` triangle-list indices and the
/// `DrawIndexedIndirectArgs` at offset 0 of [`GpuStrokeMesh::indirect_buffer`]. Nothing is
/// written past the capacities; the draw covers the whole curves that fit.
#[derive(Debug)]
pub struct GpuStrokeMesh {
    pub(crate) vertices: wgpu::Buffer,
    pub(crate) indices: wgpu::Buffer,
    pub(crate) draw: wgpu::Buffer,
    vertex_capacity: u32,
    index_capacity: u32,
}

impl GpuStrokeMesh {
    /// Buffers for up to `vertex_capacity` vertices and `index_capacity` indices (each at least 1).
    pub fn new(device: &wgpu::Device, vertex_capacity: u32, index_capacity: u32) -> Result<Self> {
        use wgpu::BufferUsages as U;
        let (vertex_capacity, index_capacity) = (vertex_capacity.max(1), index_capacity.max(1));
        let max = device.limits().max_storage_buffer_binding_size;
        let vertex_bytes = u64::from(vertex_capacity) * size_of::<StrokeVertex>() as u64;
        let index_bytes = u64::from(index_capacity) * 4;
        for (what, bytes) in [("vertices", vertex_bytes), ("indices", index_bytes)] {
            if bytes > max {
                return Err(Error::StrokeTooLarge { what, bytes, max });
            }
        }
        scoped(device, Probe::Always, || {
            let buffer = |label, size, usage| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size,
                    usage,
                    mapped_at_creation: false,
                })
            };
            Ok(GpuStrokeMesh {
                vertices: buffer("cardinal-tess stroke vertices", vertex_bytes, U::STORAGE | U::VERTEX | U::COPY_SRC),
                indices: buffer("cardinal-tess stroke indices", index_bytes, U::STORAGE | U::INDEX | U::COPY_SRC),
                draw: buffer("cardinal-tess stroke draw", DRAW_BYTES, U::STORAGE | U::INDIRECT | U::COPY_SRC),
                vertex_capacity,
                index_capacity,
            })
        })
    }

    /// The vertices it holds at most.
    pub fn vertex_capacity(&self) -> u32 {
        self.vertex_capacity
    }
    /// The indices it holds at most.
    pub fn index_capacity(&self) -> u32 {
        self.index_capacity
    }
    /// The [`StrokeVertex`] buffer.
    pub fn vertex_buffer(&self) -> &wgpu::Buffer {
        &self.vertices
    }
    /// The `u32` index buffer (a triangle list).
    pub fn index_buffer(&self) -> &wgpu::Buffer {
        &self.indices
    }
    /// `DrawIndexedIndirectArgs` at offset 0 (the rest of the buffer is the status).
    pub fn indirect_buffer(&self) -> &wgpu::Buffer {
        &self.draw
    }

    /// Binds the vertex buffer at `slot` and the index buffer, then draws indexed-indirect: the
    /// caller's pipeline, with [`crate::gpu::stroke_vertex_buffer_layout`] at `slot`, is set.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, slot: u32) {
        pass.set_vertex_buffer(slot, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed_indirect(&self.draw, 0);
    }

    /// Reads the drawn mesh and the status back (blocking: for tests and tools, not frames).
    pub fn read(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<(StrokeMesh, StrokeStatus)> {
        let status = self.read_status(device, queue)?;
        let vertices: Vec<StrokeVertex> = read_prefix(
            device,
            queue,
            &self.vertices,
            u64::from(status.vertices_drawn) * size_of::<StrokeVertex>() as u64,
        )?;
        let indices: Vec<u32> = read_prefix(device, queue, &self.indices, u64::from(status.indices_drawn) * 4)?;
        Ok((StrokeMesh { vertices, indices }, status))
    }

    /// Reads the status back (blocking).
    pub fn read_status(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<StrokeStatus> {
        let words: Vec<u32> = read_prefix(device, queue, &self.draw, DRAW_BYTES)?;
        let s = &words[(STATUS_OFFSET / 4) as usize..];
        Ok(StrokeStatus {
            vertices_needed: s[0],
            indices_needed: s[1],
            vertices_drawn: s[2],
            indices_drawn: s[3],
            curves_drawn: s[4],
        })
    }
}
