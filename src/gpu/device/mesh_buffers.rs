//! The buffers of a GPU-made indexed mesh (vertex, index, indirect draw with a status after the
//! arguments) with fixed capacities, and drawing and reading them: what the GPU mesh outputs
//! share.

use crate::error::{Error, Result};
use crate::gpu::device::draw::DrawParts;
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::device::readback::{read_prefix, read_range};
use crate::gpu::device::status::Status;

/// Bytes of the draw buffer: `DrawIndexedIndirectArgs` at 0, the status at [`STATUS_OFFSET`].
pub const DRAW_BYTES: u64 = 64;
/// Where the status (eight u32) is in the draw buffer: `STATUS_*` in shaders/shared/mesh_draw.wgsl,
/// in the order `read_status` reads them.
pub const STATUS_OFFSET: u64 = 32;

/// Vertex, index and draw buffers (the vertices and indices the crate's, or ranges of the
/// caller's); nothing is written past the capacities. Clones share the buffers (a prepared
/// product keeps one of its output's).
#[derive(Clone, Debug)]
pub(crate) struct MeshBuffers {
    pub(crate) vertices: wgpu::Buffer,
    pub(crate) vertex_offset: u64,
    pub(crate) indices: wgpu::Buffer,
    pub(crate) index_offset: u64,
    /// The arguments and status: always the crate's own, so it tells outputs apart.
    pub(crate) draw: wgpu::Buffer,
    pub(crate) vertex_capacity: u32,
    pub(crate) index_capacity: u32,
    vertex_bytes: u64,
}

/// `too_large(part, bytes, max)`: a mesh output's error for a part past one storage binding.
pub(crate) type TooLarge = fn(&'static str, u64, u64) -> Error;

impl MeshBuffers {
    /// Buffers named `what` for up to `vertex_capacity` vertices of `vertex_bytes` and
    /// `index_capacity` indices (each at least 1).
    pub(crate) fn new(
        device: &wgpu::Device,
        what: &str,
        vertex_bytes: u64,
        (vertex_capacity, index_capacity): (u32, u32),
        too_large: TooLarge,
    ) -> Result<Self> {
        use wgpu::BufferUsages as U;
        let (vertex_capacity, index_capacity) = (vertex_capacity.max(1), index_capacity.max(1));
        let vertex_size = u64::from(vertex_capacity) * vertex_bytes;
        let index_size = u64::from(index_capacity) * 4;
        check_sizes(device, vertex_size, index_size, too_large)?;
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
                vertex_offset: 0,
                indices: buffer("indices", index_size, U::STORAGE | U::INDEX | U::COPY_SRC),
                index_offset: 0,
                draw: buffer("draw", DRAW_BYTES, U::STORAGE | U::INDIRECT | U::COPY_SRC),
                vertex_capacity,
                index_capacity,
                vertex_bytes,
            })
        })
    }

    /// The caller's `vertices` and `indices` buffers from their offsets (multiples of the
    /// device's `min_storage_buffer_offset_alignment`) to their ends, with a draw buffer of the
    /// crate's named `what`.
    pub(crate) fn in_buffers(
        device: &wgpu::Device,
        what: &str,
        vertex_bytes: u64,
        (vertices, vertex_offset): (&wgpu::Buffer, u64),
        (indices, index_offset): (&wgpu::Buffer, u64),
        too_large: TooLarge,
    ) -> Result<Self> {
        use wgpu::BufferUsages as U;
        let align = u64::from(device.limits().min_storage_buffer_offset_alignment);
        for (buffer, offset) in [(vertices, vertex_offset), (indices, index_offset)] {
            if !buffer.usage().contains(U::STORAGE) {
                return Err(Error::OutputUsage("STORAGE"));
            }
            if offset % align != 0 {
                return Err(Error::OutputMisaligned(offset));
            }
        }
        let whole = |buffer: &wgpu::Buffer, offset: u64, bytes: u64| {
            (buffer.size().saturating_sub(offset) / bytes).min(u64::from(u32::MAX)) as u32
        };
        let (vertex_capacity, index_capacity) =
            (whole(vertices, vertex_offset, vertex_bytes), whole(indices, index_offset, 4));
        for (capacity, bytes, buffer, offset) in
            [(vertex_capacity, vertex_bytes, vertices, vertex_offset), (index_capacity, 4, indices, index_offset)]
        {
            if capacity == 0 {
                let available = buffer.size().saturating_sub(offset);
                return Err(Error::OutputTooSmall { needed: bytes, available });
            }
        }
        let (vertex_size, index_size) = (u64::from(vertex_capacity) * vertex_bytes, u64::from(index_capacity) * 4);
        check_sizes(device, vertex_size, index_size, too_large)?;
        let draw = scoped(device, Probe::Always, || {
            Ok(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(&format!("cardinal-tess {what} draw")),
                size: DRAW_BYTES,
                usage: U::STORAGE | U::INDIRECT | U::COPY_SRC,
                mapped_at_creation: false,
            }))
        })?;
        Ok(MeshBuffers {
            vertices: vertices.clone(),
            vertex_offset,
            indices: indices.clone(),
            index_offset,
            draw,
            vertex_capacity,
            index_capacity,
            vertex_bytes,
        })
    }

    /// The vertex range a pass binds: buffer, offset, size.
    pub(crate) fn vertex_binding(&self) -> (&wgpu::Buffer, u64, u64) {
        (&self.vertices, self.vertex_offset, u64::from(self.vertex_capacity) * self.vertex_bytes)
    }

    /// The index range a pass binds: buffer, offset, size.
    pub(crate) fn index_binding(&self) -> (&wgpu::Buffer, u64, u64) {
        (&self.indices, self.index_offset, u64::from(self.index_capacity) * 4)
    }

    /// What a draw of the mesh binds and draws.
    pub(crate) fn draw_parts(&self) -> DrawParts<'_> {
        let (v, i) = (self.vertex_binding(), self.index_binding());
        DrawParts {
            vertices: v.0.slice(v.1..v.1 + v.2),
            indices: i.0.slice(i.1..i.1 + i.2),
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

    /// The first `vertices` vertices (of `T`) and `indices` indices (blocking; the buffers need
    /// COPY_SRC).
    pub(crate) fn read<T: bytemuck::Pod>(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        vertices: u32,
        indices: u32,
    ) -> Result<(Vec<T>, Vec<u32>)> {
        let vertex_bytes = u64::from(vertices) * size_of::<T>() as u64;
        let vertices = read_range(device, queue, &self.vertices, self.vertex_offset, vertex_bytes)?;
        Ok((vertices, read_range(device, queue, &self.indices, self.index_offset, u64::from(indices) * 4)?))
    }
}

/// Each part must fit one storage binding.
fn check_sizes(device: &wgpu::Device, vertex_size: u64, index_size: u64, too_large: TooLarge) -> Result<()> {
    let max = device.limits().max_storage_buffer_binding_size;
    for (part, bytes) in [("vertices", vertex_size), ("indices", index_size)] {
        if bytes > max {
            return Err(too_large(part, bytes, max));
        }
    }
    Ok(())
}

/// The public accessors of a mesh output that keeps its [`MeshBuffers`] in `buffers`
/// (`GpuStrokeMesh`, `GpuTubeMesh`), its constructors too: `vertex` names its vertex type, `what`
/// its buffers' labels, `too_large` its error for a part past one binding, `indices` says what its index buffer holds (all for the docs).
macro_rules! mesh_output_methods {
    (vertex: $vertex:ident, what: $what:literal, too_large: $too_large:ident, indices: $indices:literal) => {
        /// Buffers for up to `vertex_capacity` vertices and `index_capacity` indices (each at least 1).
        pub fn new(device: &wgpu::Device, vertex_capacity: u32, index_capacity: u32) -> $crate::Result<Self> {
            let too_large = |what, bytes, max| $crate::Error::$too_large { what, bytes, max };
            let size = size_of::<$vertex>() as u64;
            let capacities = (vertex_capacity, index_capacity);
            Ok(Self {
                buffers: $crate::gpu::device::mesh_buffers::MeshBuffers::new(
                    device, $what, size, capacities, too_large,
                )?,
            })
        }

        #[doc = concat!(
                    "The caller's buffers: vertices in `vertices` from byte `vertex_offset`, indices in\n",
                    "`indices` from `index_offset`, each to its buffer's end (its capacity: the whole\n",
                    "[`", stringify!($vertex), "`]s or `u32`s there). Both need STORAGE usage and offsets that are\n",
                    "multiples of the device's `min_storage_buffer_offset_alignment`; VERTEX and INDEX usage to\n",
                    "draw them, COPY_SRC to read them back. The indirect arguments and status stay in a buffer\n",
                    "of the crate's."
                )]
        pub fn in_buffers(
            device: &wgpu::Device,
            (vertices, vertex_offset): (&wgpu::Buffer, u64),
            (indices, index_offset): (&wgpu::Buffer, u64),
        ) -> $crate::Result<Self> {
            let too_large = |what, bytes, max| $crate::Error::$too_large { what, bytes, max };
            let size = size_of::<$vertex>() as u64;
            let (v, i) = ((vertices, vertex_offset), (indices, index_offset));
            Ok(Self {
                buffers: $crate::gpu::device::mesh_buffers::MeshBuffers::in_buffers(
                    device, $what, size, v, i, too_large,
                )?,
            })
        }

        /// The vertices it holds at most.
        pub fn vertex_capacity(&self) -> u32 {
            self.buffers.vertex_capacity
        }
        /// The indices it holds at most.
        pub fn index_capacity(&self) -> u32 {
            self.buffers.index_capacity
        }
        #[doc = concat!("The [`", stringify!($vertex), "`] buffer (from [`Self::vertex_offset`]).")]
        pub fn vertex_buffer(&self) -> &wgpu::Buffer {
            &self.buffers.vertices
        }
        /// Byte offset of the first vertex in the vertex buffer.
        pub fn vertex_offset(&self) -> u64 {
            self.buffers.vertex_offset
        }
        #[doc = concat!("The `u32` index buffer (", $indices, "; from [`Self::index_offset`]).")]
        pub fn index_buffer(&self) -> &wgpu::Buffer {
            &self.buffers.indices
        }
        /// Byte offset of the first index in the index buffer.
        pub fn index_offset(&self) -> u64 {
            self.buffers.index_offset
        }
        /// `DrawIndexedIndirectArgs` at offset 0 (the rest of the buffer is the status).
        pub fn indirect_buffer(&self) -> &wgpu::Buffer {
            &self.buffers.draw
        }
    };
}
pub(crate) use mesh_output_methods;

/// The draw and status of a prepared mesh product (`PreparedStroke`, `PreparedTube`) whose
/// `fn mesh(&self) -> Result<&MeshBuffers>` gives its bound output; `layout` names its function
/// in `gpu::vertex_layout` (for the docs).
macro_rules! mesh_product_methods {
    (layout: $layout:literal) => {
        #[doc = concat!(
            "Draws the mesh in one indexed-indirect draw: binds its vertices at vertex `slot` and its\n",
            "indices; the pass's pipeline is the caller's, a triangle list with\n",
            "[`vertex_layout::", $layout, "`](crate::gpu::vertex_layout::", $layout, ") at `slot`. The arguments\n",
            "are written by the record: record before this draw runs."
        )]
        pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, slot: u32) -> $crate::Result<()> {
            self.draw_parts()?.draw(pass, slot);
            Ok(())
        }

        /// What `draw` binds and draws, to issue the draw yourself.
        pub fn draw_parts(&self) -> $crate::Result<$crate::gpu::DrawParts<'_>> {
            Ok(self.mesh()?.draw_parts())
        }

        /// What the last record made (blocking: for tests, tools and sizing, not for every frame).
        pub fn read_status(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> $crate::Result<$crate::gpu::Status> {
            self.mesh()?.read_status(device, queue)
        }
    };
}
pub(crate) use mesh_product_methods;
