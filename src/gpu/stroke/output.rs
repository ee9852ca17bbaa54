//! Where the GPU stroke pass writes: the vertex, index and indirect buffers a renderer draws, with
//! fixed capacities, and the status after a record.

use crate::error::{Error, Result};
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
    /// Buffers for up to `vertex_capacity` vertices and `index_capacity` indices (each at least 1).
    pub fn new(device: &wgpu::Device, vertex_capacity: u32, index_capacity: u32) -> Result<Self> {
        let too_large = |what, bytes, max| Error::StrokeTooLarge { what, bytes, max };
        let size = size_of::<StrokeVertex>() as u64;
        Ok(GpuStrokeMesh {
            buffers: MeshBuffers::new(device, "stroke", size, (vertex_capacity, index_capacity), too_large)?,
        })
    }

    /// The caller's buffers: vertices in `vertices` from byte `vertex_offset`, indices in
    /// `indices` from `index_offset`, each to its buffer's end (its capacity: the whole
    /// [`StrokeVertex`]s or `u32`s there). Both need STORAGE usage and offsets that are multiples of
    /// the device's `min_storage_buffer_offset_alignment`; VERTEX and INDEX usage to draw them,
    /// COPY_SRC to read them back. The indirect arguments and status stay in a buffer of the
    /// crate's.
    pub fn in_buffers(
        device: &wgpu::Device,
        (vertices, vertex_offset): (&wgpu::Buffer, u64),
        (indices, index_offset): (&wgpu::Buffer, u64),
    ) -> Result<Self> {
        let too_large = |what, bytes, max| Error::StrokeTooLarge { what, bytes, max };
        let size = size_of::<StrokeVertex>() as u64;
        let (v, i) = ((vertices, vertex_offset), (indices, index_offset));
        Ok(Self { buffers: MeshBuffers::in_buffers(device, "stroke", size, v, i, too_large)? })
    }

    mesh_output_methods!(
        vertex: "StrokeVertex",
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
