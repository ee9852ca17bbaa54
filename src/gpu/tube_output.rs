//! Where the GPU tube pass writes: the vertex, index and indirect buffers a 3D renderer draws,
//! with fixed capacities, and the status after a record.

use crate::error::{Error, Result};
use crate::gpu::errors::{Probe, scoped};
use crate::gpu::readback::read_prefix;
use crate::tube::TubeMesh;

/// Bytes of the draw buffer: `DrawIndexedIndirectArgs` at 0, the status at [`STATUS_OFFSET`].
pub(crate) const DRAW_BYTES: u64 = 64;
/// Where the status (eight u32) is in the draw buffer.
pub(crate) const STATUS_OFFSET: u64 = 32;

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

const TUBE_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];

/// The layout of [`GpuTubeMesh::vertex_buffer`] for the caller's pipeline: position at shader
/// location 0, normal at 1, texture coordinate at 2 (32 bytes a vertex).
pub fn tube_vertex_buffer_layout() -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<TubeVertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &TUBE_ATTRIBUTES,
    }
}

/// What a tube record made, read back by [`GpuTubeMesh::read`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TubeStatus {
    /// Vertices the whole batch needs (degenerate curves included).
    pub vertices_needed: u32,
    /// Indices the whole batch needs.
    pub indices_needed: u32,
    /// Vertices of the whole curves drawn.
    pub vertices_drawn: u32,
    /// Indices drawn (the indirect draw's index count).
    pub indices_drawn: u32,
    /// Curves drawn: the first this many, whole. They stop at the capacities and before the
    /// first degenerate curve.
    pub curves_drawn: u32,
    /// The first curve with no direction (all its points equal), which the CPU refuses with
    /// [`Error::DegenerateTubeCurve`]; it and the curves after it are not drawn.
    pub first_degenerate: Option<u32>,
    /// How many curves are degenerate.
    pub degenerate_curves: u32,
}

impl TubeStatus {
    /// [`Error::DegenerateTubeCurve`] for the first degenerate curve, as the CPU reports it.
    pub fn check(&self) -> Result<()> {
        match self.first_degenerate {
            Some(curve) => Err(Error::DegenerateTubeCurve { curve: curve as usize }),
            None => Ok(()),
        }
    }
}

/// The tube mesh's buffers on the GPU: [`TubeVertex`]es (draw them with
/// [`tube_vertex_buffer_layout`]), `u32` triangle-list indices and the
/// `DrawIndexedIndirectArgs` at offset 0 of [`GpuTubeMesh::indirect_buffer`]. Nothing is
/// written past the capacities; the draw covers the whole curves that fit.
#[derive(Debug)]
pub struct GpuTubeMesh {
    pub(crate) vertices: wgpu::Buffer,
    pub(crate) indices: wgpu::Buffer,
    pub(crate) draw: wgpu::Buffer,
    vertex_capacity: u32,
    index_capacity: u32,
}

impl GpuTubeMesh {
    /// Buffers for up to `vertex_capacity` vertices and `index_capacity` indices (each at least 1).
    pub fn new(device: &wgpu::Device, vertex_capacity: u32, index_capacity: u32) -> Result<Self> {
        use wgpu::BufferUsages as U;
        let (vertex_capacity, index_capacity) = (vertex_capacity.max(1), index_capacity.max(1));
        let max = device.limits().max_storage_buffer_binding_size;
        let vertex_bytes = u64::from(vertex_capacity) * size_of::<TubeVertex>() as u64;
        let index_bytes = u64::from(index_capacity) * 4;
        for (what, bytes) in [("vertices", vertex_bytes), ("indices", index_bytes)] {
            if bytes > max {
                return Err(Error::GpuTubeTooLarge { what, bytes, max });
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
            Ok(GpuTubeMesh {
                vertices: buffer("cardinal-tess tube vertices", vertex_bytes, U::STORAGE | U::VERTEX | U::COPY_SRC),
                indices: buffer("cardinal-tess tube indices", index_bytes, U::STORAGE | U::INDEX | U::COPY_SRC),
                draw: buffer("cardinal-tess tube draw", DRAW_BYTES, U::STORAGE | U::INDIRECT | U::COPY_SRC),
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
    /// The [`TubeVertex`] buffer.
    pub fn vertex_buffer(&self) -> &wgpu::Buffer {
        &self.vertices
    }
    /// The `u32` index buffer (a triangle list, front faces counter-clockwise seen from outside).
    pub fn index_buffer(&self) -> &wgpu::Buffer {
        &self.indices
    }
    /// `DrawIndexedIndirectArgs` at offset 0 (the rest of the buffer is the status).
    pub fn indirect_buffer(&self) -> &wgpu::Buffer {
        &self.draw
    }

    /// Binds the vertex buffer at `slot` and the index buffer, then draws indexed-indirect: the
    /// caller's pipeline, with [`tube_vertex_buffer_layout`] at `slot`, is set.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, slot: u32) {
        pass.set_vertex_buffer(slot, self.vertices.slice(..));
        pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
        pass.draw_indexed_indirect(&self.draw, 0);
    }

    /// Reads the drawn mesh and the status back (blocking: for tests and tools, not frames).
    pub fn read(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<(TubeMesh, TubeStatus)> {
        let status = self.read_status(device, queue)?;
        let vertices: Vec<TubeVertex> = read_prefix(
            device,
            queue,
            &self.vertices,
            u64::from(status.vertices_drawn) * size_of::<TubeVertex>() as u64,
        )?;
        let indices: Vec<u32> = read_prefix(device, queue, &self.indices, u64::from(status.indices_drawn) * 4)?;
        let mesh = TubeMesh {
            positions: vertices.iter().map(|v| v.position).collect(),
            normals: vertices.iter().map(|v| v.normal).collect(),
            texcoords: vertices.iter().map(|v| v.texcoord).collect(),
            indices,
        };
        Ok((mesh, status))
    }

    /// Reads the status back (blocking).
    pub fn read_status(&self, device: &wgpu::Device, queue: &wgpu::Queue) -> Result<TubeStatus> {
        let words: Vec<u32> = read_prefix(device, queue, &self.draw, DRAW_BYTES)?;
        let s = &words[(STATUS_OFFSET / 4) as usize..];
        Ok(TubeStatus {
            vertices_needed: s[0],
            indices_needed: s[1],
            vertices_drawn: s[2],
            indices_drawn: s[3],
            curves_drawn: s[4],
            first_degenerate: (s[5] != u32::MAX).then_some(s[5]),
            degenerate_curves: s[6],
        })
    }
}
