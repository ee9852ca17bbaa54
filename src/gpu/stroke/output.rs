//! Where the GPU stroke pass writes: the vertex, index and indirect buffers a renderer draws, with
//! fixed capacities, and the status after a record.

use crate::error::Result;
use crate::gpu::device::mesh_buffers::{MeshBuffers, mesh_output_methods};
use crate::gpu::device::status::Status;
use crate::stroke::{StrokeMesh, StrokeVertex};

/// The stroke mesh's buffers on the GPU: [`StrokeVertex`]es (draw them with
/// [`crate::gpu::vertex_layout::stroke`]), `u32` triangle-list indices and the
/// `DrawIndexedIndirectArgs` at offset 0 of [`GpuStrokeMesh::indirect_buffer`]. Nothing is
/// written past the capacities; the draw covers the whole curves that fit.
#[derive(Debug)]
pub struct GpuStrokeMesh {
    pub(crate) buffers: MeshBuffers,
}

impl GpuStrokeMesh {
    mesh_output_methods!(
        vertex: StrokeVertex,
        what: "stroke",
        too_large: StrokeTooLarge,
        indices: "a triangle list"
    );

    /// Reads the drawn mesh and the status back (blocking: for tests and tools, not frames).
    pub fn read(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<(StrokeMesh, Status)> {
        let status = self.buffers.read_status(device, queue)?;
        let (vertices, indices) =
            self.buffers.read::<StrokeVertex>(device, queue, status.vertices_drawn, status.indices_drawn)?;
        Ok((StrokeMesh { vertices, indices }, status))
    }
}
