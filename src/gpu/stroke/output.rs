//! Where the GPU stroke pass writes: the vertex, index and indirect buffers a renderer draws, with
//! fixed capacities, and the status after a record.

use crate::error::{Error, Result};
use crate::gpu::device::mesh_buffers::{MeshBuffers, mesh_output_methods};
use crate::stroke::{StrokeMesh, StrokeVertex};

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
    pub(crate) buffers: MeshBuffers,
}

impl GpuStrokeMesh {
    /// Buffers for up to `vertex_capacity` vertices and `index_capacity` indices (each at least 1).
    pub fn new(device: &wgpu::Device, vertex_capacity: u32, index_capacity: u32) -> Result<Self> {
        let too_large = |what, bytes, max| Error::StrokeTooLarge { what, bytes, max };
        let size = size_of::<StrokeVertex>() as u64;
        Ok(GpuStrokeMesh {
            buffers: MeshBuffers::new(device, "stroke", size, (vertex_capacity, index_capacity), too_large)?,
        })
    }

    mesh_output_methods!(
        vertex: "StrokeVertex",
        layout: "crate::gpu::stroke_vertex_buffer_layout",
        indices: "a triangle list"
    );

    /// Reads the drawn mesh and the status back (blocking: for tests and tools, not frames).
    pub fn read(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<(StrokeMesh, StrokeStatus)> {
        let status = self.read_status(device, queue)?;
        let (vertices, indices) =
            self.buffers.read::<StrokeVertex>(device, queue, status.vertices_drawn, status.indices_drawn)?;
        Ok((StrokeMesh { vertices, indices }, status))
    }

    /// Reads the status back (blocking).
    pub fn read_status(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<StrokeStatus> {
        let s = self.buffers.read_status_words(device, queue)?;
        Ok(StrokeStatus {
            vertices_needed: s[0],
            indices_needed: s[1],
            vertices_drawn: s[2],
            indices_drawn: s[3],
            curves_drawn: s[4],
        })
    }
}
