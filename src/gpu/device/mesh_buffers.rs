//! The buffers of a GPU-made indexed mesh (vertex, index, indirect draw with a status after the
//! arguments) with fixed capacities, and drawing and reading them: what the GPU mesh outputs
//! share.

use crate::error::{Error, Result};
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::device::readback::read_prefix;

/// Bytes of the draw buffer: `DrawIndexedIndirectArgs` at 0, the status at [`STATUS_OFFSET`].
pub const DRAW_BYTES: u64 = 64;
/// Where the status (eight u32) is in the draw buffer: `STATUS_*` in shaders/shared/mesh_draw.wgsl,
/// in the order `read_status` reads them.
pub const STATUS_OFFSET: u64 = 32;

/// What a stroke's or a tube's record made, read back by `GpuStrokeMesh::read` or
/// `GpuTubeMesh::read` (the same status for both meshes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshStatus {
    /// Vertices the whole batch needs (u32 saturating; a tube's degenerate curves included).
    /// For a stroke, `u32::MAX` also says a segment's walk was cut short: lavapipe ends an
    /// invocation after 65535 loop iterations in all (a segment of some 30 000 vertices); its
    /// curve and the ones after it are then not drawn.
    pub vertices_needed: u32,
    /// Indices the whole batch needs.
    pub indices_needed: u32,
    /// Vertices of the whole curves that fit, the ones drawn.
    pub vertices_drawn: u32,
    /// Indices drawn (the indirect draw's index count).
    pub indices_drawn: u32,
    /// Curves drawn: the first this many, whole. They stop at the capacities and (tubes) before
    /// the first degenerate curve.
    pub curves_drawn: u32,
    /// Tubes: the first curve with no direction (all its points equal), which the CPU refuses
    /// with [`Error::DegenerateTubeCurve`]; it and the curves after it are not drawn. Strokes
    /// have none (the CPU strokes such a curve as a dot or nothing, and so does the GPU).
    pub first_degenerate: Option<u32>,
    /// Tubes: how many curves are degenerate.
    pub degenerate_curves: u32,
}

impl MeshStatus {
    /// The status from the draw buffer's eight status words.
    fn from_words(s: [u32; 8]) -> Self {
        MeshStatus {
            vertices_needed: s[0],
            indices_needed: s[1],
            vertices_drawn: s[2],
            indices_drawn: s[3],
            curves_drawn: s[4],
            // A count of none: also the zeroed words of an output not yet recorded into.
            first_degenerate: (s[5] != u32::MAX && s[6] > 0).then_some(s[5]),
            degenerate_curves: s[6],
        }
    }

    /// [`Error::DegenerateTubeCurve`] for the first degenerate curve, as the CPU reports it.
    pub fn check(&self) -> Result<()> {
        match self.first_degenerate {
            Some(curve) => Err(Error::DegenerateTubeCurve { curve: curve as usize }),
            None => Ok(()),
        }
    }

    /// Whether the whole batch was drawn: no degenerate curve, and every vertex and index fit
    /// the output's capacities (else make an output of `vertices_needed` and `indices_needed`).
    pub fn is_complete(&self) -> bool {
        self.first_degenerate.is_none()
            && self.vertices_drawn == self.vertices_needed
            && self.indices_drawn == self.indices_needed
    }
}

/// Vertex, index and draw buffers; nothing is written past the capacities.
#[derive(Debug)]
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

    /// Binds the vertex buffer at `slot` and the index buffer, then draws indexed-indirect.
    pub(crate) fn draw(&self, pass: &mut wgpu::RenderPass<'_>, slot: u32) {
        pass.set_vertex_buffer(slot, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed_indirect(&self.draw, 0);
    }

    /// The status (blocking).
    pub(crate) fn read_status(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<MeshStatus> {
        let words: Vec<u32> = read_prefix(device, queue, &self.draw, DRAW_BYTES)?;
        let status = &words[(STATUS_OFFSET / 4) as usize..];
        Ok(MeshStatus::from_words(std::array::from_fn(|i| status[i])))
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

/// The public accessors and draw of a mesh output that keeps its [`MeshBuffers`] in `buffers`
/// (`GpuStrokeMesh`, `GpuTubeMesh`): `vertex` names its vertex type, `layout` the function of
/// its vertex buffer layout, `indices` says what its index buffer holds (all for the docs).
macro_rules! mesh_output_methods {
    (vertex: $vertex:literal, layout: $layout:literal, indices: $indices:literal) => {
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

        #[doc = concat!(
                    "Binds the vertex buffer at `slot` and the index buffer, then draws indexed-indirect: the\n",
                    "caller's pipeline, with [`", $layout, "`] at `slot`, is set."
                )]
        pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, slot: u32) {
            self.buffers.draw(pass, slot);
        }
    };
}
pub(crate) use mesh_output_methods;
