//! The buffers of a GPU-made indexed mesh (vertex, index, indirect draw with a status after the
//! arguments) with fixed capacities, and drawing and reading them: what the GPU mesh outputs
//! share.

use crate::error::{Error, Result};
use crate::gpu::device::draw::DrawParts;
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::device::readback::read_prefix;
use crate::gpu::device::status::Status;

/// Bytes of the draw buffer: `DrawIndexedIndirectArgs` at 0, the status at [`STATUS_OFFSET`].
pub const DRAW_BYTES: u64 = 64;
/// Where the status (eight u32) is in the draw buffer: `STATUS_*` in shaders/shared/mesh_draw.wgsl,
/// in the order `read_status` reads them.
pub const STATUS_OFFSET: u64 = 32;

/// Vertex, index and draw buffers; nothing is written past the capacities. Clones share the
/// buffers (a prepared product keeps one of its output's).
#[derive(Clone, Debug)]
pub(crate) struct MeshBuffers {
    pub(crate) vertices: wgpu::Buffer,
    pub(crate) indices: wgpu::Buffer,
    pub(crate) draw: wgpu::Buffer,
    pub(crate) vertex_capacity: u32,
    pub(crate) index_capacity: u32,
}

impl MeshBuffers {
    /// Buffers named `what` for up to `vertex_capacity` vertices of `vertex_bytes` and
    /// `index_capacity` indices (each at least 1); `too_large(part, bytes, max)` is the error
    /// for a part past one storage binding.
    pub(crate) fn new(
        device: &wgpu::Device,
        what: &str,
        vertex_bytes: u64,
        (vertex_capacity, index_capacity): (u32, u32),
        too_large: fn(&'static str, u64, u64) -> Error,
    ) -> Result<Self> {
        use wgpu::BufferUsages as U;
        let (vertex_capacity, index_capacity) = (vertex_capacity.max(1), index_capacity.max(1));
        let max = device.limits().max_storage_buffer_binding_size;
        let vertex_size = u64::from(vertex_capacity) * vertex_bytes;
        let index_size = u64::from(index_capacity) * 4;
        for (part, bytes) in [("vertices", vertex_size), ("indices", index_size)] {
            if bytes > max {
                return Err(too_large(part, bytes, max));
            }
        }
        scoped(device, Probe::Always, || {
            let buffer = |part: &str, size, usage| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(&format!("cardinal-tess {what} {part}")),
                    size,
                    usage,
                    mapped_at_creation: false,
                })
            };
            Ok(MeshBuffers {
                vertices: buffer("vertices", vertex_size, U::STORAGE | U::VERTEX | U::COPY_SRC),
                indices: buffer("indices", index_size, U::STORAGE | U::INDEX | U::COPY_SRC),
                draw: buffer("draw", DRAW_BYTES, U::STORAGE | U::INDIRECT | U::COPY_SRC),
                vertex_capacity,
                index_capacity,
            })
        })
    }

    /// What a draw of the mesh binds and draws.
    pub(crate) fn draw_parts(&self) -> DrawParts<'_> {
        DrawParts {
            vertices: self.vertices.slice(..),
            indices: self.indices.slice(..),
            index_format: wgpu::IndexFormat::Uint32,
            indirect: &self.draw,
            indirect_offset: 0,
        }
    }

    /// The status (blocking).
    pub(crate) fn read_status(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<Status> {
        let words: Vec<u32> = read_prefix(device, queue, &self.draw, DRAW_BYTES)?;
        let status = &words[(STATUS_OFFSET / 4) as usize..];
        Ok(Status::from_mesh_words(std::array::from_fn(|i| status[i])))
    }

    /// The first `vertices` vertices (of `T`) and `indices` indices (blocking).
    pub(crate) fn read<T: bytemuck::Pod>(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        vertices: u32,
        indices: u32,
    ) -> Result<(Vec<T>, Vec<u32>)> {
        let vertex_bytes = u64::from(vertices) * size_of::<T>() as u64;
        let vertices = read_prefix(device, queue, &self.vertices, vertex_bytes)?;
        Ok((vertices, read_prefix(device, queue, &self.indices, u64::from(indices) * 4)?))
    }
}

/// The public accessors of a mesh output that keeps its [`MeshBuffers`] in `buffers`
/// (`GpuStrokeMesh`, `GpuTubeMesh`): `vertex` names its vertex type, `indices` says what its index buffer holds (all for the docs).
macro_rules! mesh_output_methods {
    (vertex: $vertex:literal, indices: $indices:literal) => {
        /// The vertices it holds at most.
        pub fn vertex_capacity(&self) -> u32 {
            self.buffers.vertex_capacity
        }
        /// The indices it holds at most.
        pub fn index_capacity(&self) -> u32 {
            self.buffers.index_capacity
        }
        #[doc = concat!("The [`", $vertex, "`] buffer.")]
        pub fn vertex_buffer(&self) -> &wgpu::Buffer {
            &self.buffers.vertices
        }
        #[doc = concat!("The `u32` index buffer (", $indices, ").")]
        pub fn index_buffer(&self) -> &wgpu::Buffer {
            &self.buffers.indices
        }
        /// `DrawIndexedIndirectArgs` at offset 0 (the rest of the buffer is the status).
        pub fn indirect_buffer(&self) -> &wgpu::Buffer {
            &self.buffers.draw
        }
    };
}
pub(crate) use mesh_output_methods;
