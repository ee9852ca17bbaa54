//! Where the GPU tube pass writes: the vertex, index and indirect buffers a 3D renderer draws,
//! with fixed capacities, and the status after a record.

use crate::error::Result;
use crate::gpu::device::mesh_buffers::{MeshBuffers, mesh_output_methods};
use crate::gpu::device::status::Status;
use crate::tube::TubeMesh;

/// One vertex of the GPU tube mesh: what [`TubeMesh`]'s parallel arrays hold, interleaved.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct TubeVertex {
    /// The position.
    pub position: [f32; 3],
    /// The unit normal, pointing out of the tube.
    pub normal: [f32; 3],
    /// Around the ring in [0, 1], then along the curve (see [`crate::tube::Along`]).
    pub texcoord: [f32; 2],
}

/// The tube mesh's buffers on the GPU: [`TubeVertex`]es (draw them with
/// [`vertex_layout::tube`](crate::gpu::vertex_layout::tube)), `u32` triangle-list indices and the
/// `DrawIndexedIndirectArgs` at offset 0 of [`GpuTubeMesh::indirect_buffer`]. Nothing is
/// written past the capacities; the draw covers the whole curves that fit.
#[derive(Debug)]
pub struct GpuTubeMesh {
    pub(crate) buffers: MeshBuffers,
}

impl GpuTubeMesh {
    mesh_output_methods!(
        vertex: TubeVertex,
        what: "tube",
        too_large: GpuTubeTooLarge,
        indices: "a triangle list, front faces counter-clockwise seen from outside"
    );

    /// Reads the drawn mesh and the status back (blocking: for tests and tools, not frames).
    pub fn read(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<(TubeMesh, Status)> {
        let status = self.buffers.read_status(device, queue)?;
        let (vertices, indices) =
            self.buffers.read::<TubeVertex>(device, queue, status.vertices_drawn, status.indices_drawn)?;
        let mesh = TubeMesh {
            positions: vertices.iter().map(|v| v.position).collect(),
            normals: vertices.iter().map(|v| v.normal).collect(),
            texcoords: vertices.iter().map(|v| v.texcoord).collect(),
            indices,
        };
        Ok((mesh, status))
    }
}
