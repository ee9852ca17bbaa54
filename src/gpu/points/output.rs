//! Where a prepared batch's points go: the crate's buffer or a range of the caller's, bound
//! chunk by chunk for the kernel's 16-byte stores.

use std::ops::Range;

use crate::error::{Error, Result};
use crate::gpu::points::adaptive::AdaptiveOutput;
use crate::gpu::points::pipeline::Stores;
use crate::gpu::points::prepared::PreparedBatch;

/// A prepared batch bound into a buffer (the points product's, or the headless tessellator's
/// readback windows): per chunk its output binding.
#[derive(Debug)]
pub(crate) struct GpuOutput {
    pub(crate) owner: u64,
    pub(crate) prepared: u64,
    pub(crate) generation: u64,
    pub(crate) buffer: wgpu::Buffer,
    pub(crate) offset: u64,
    pub(crate) size: u64,
    /// dF/du beside the points (same layout, from offset 0), when the batch asks for tangents.
    pub(crate) tangents: Option<wgpu::Buffer>,
    /// The prepared chunks this output holds: all of them, except for the headless
    /// tessellator's one-chunk readback outputs.
    pub(crate) chunks: Range<usize>,
    /// Per chunk held: the output binding (where the chunk starts in it), how it is stored, and
    /// whether its points start where whole-vector blocks can write them.
    pub(crate) groups: Vec<(wgpu::BindGroup, Stores, bool)>,
    pub(crate) _params: wgpu::Buffer,
    /// An adaptive batch's output: its capacity, indices, arguments and status.
    pub(crate) adaptive: Option<AdaptiveOutput>,
}

impl GpuOutput {
    /// The tangents buffer (the crate's own, offset 0, `dims` f32 per point), when the batch was
    /// prepared with tangents.
    pub(crate) fn tangent_buffer(&self) -> Option<&wgpu::Buffer> {
        self.tangents.as_ref()
    }
    /// An adaptive output's status (16 bytes: `AdaptiveStatus`), written by each record: points
    /// needed, points and curves drawn, segments clamped. `None` for uniform-mode batches, whose
    /// counts are known when prepared.
    pub(crate) fn status_buffer(&self) -> Option<&wgpu::Buffer> {
        self.adaptive.as_ref().map(|a| &a.status)
    }
    /// An adaptive output's line-strip indices (written on the GPU by each record); uniform
    /// batches keep theirs in the prepared batch.
    pub(crate) fn index_buffer(&self) -> Option<&wgpu::Buffer> {
        self.adaptive.as_ref().map(|a| &a.indices)
    }
    /// An adaptive output's indirect draw arguments (laid out as the prepared batch's), covering
    /// the whole curves that fit its capacity.
    pub(crate) fn indirect_buffer(&self) -> Option<&wgpu::Buffer> {
        self.adaptive.as_ref().map(|a| &a.draw_args)
    }
    /// The points as a vertex buffer slice; needs VERTEX usage.
    pub(crate) fn vertex_slice(&self) -> Result<wgpu::BufferSlice<'_>> {
        if !self.buffer.usage().contains(wgpu::BufferUsages::VERTEX) {
            return Err(Error::OutputUsage("VERTEX"));
        }
        // Never empty: `output_in` keeps a point's room even for an empty batch.
        Ok(self.buffer.slice(self.offset..self.offset + self.size.max(4)))
    }

    /// `Ok` when this output was made for `prepared` as it is now (same batch, same topology).
    pub(crate) fn check_fits(&self, prepared: &PreparedBatch) -> Result<()> {
        if self.prepared != prepared.id {
            return Err(Error::OutputMismatch("it was made for another prepared batch"));
        }
        if self.generation != prepared.generation || prepared.ready().is_none() {
            return Err(Error::OutputMismatch("the batch's topology changed since; make the output again"));
        }
        Ok(())
    }
}

/// Where one chunk's output binding goes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ChunkBinding {
    /// The binding's start: aligned down from the chunk's first point.
    pub bind: u64,
    /// The end of the chunk's points.
    pub end: u64,
    /// f32 index of the chunk's first point in the binding.
    pub float_offset: u32,
}

impl ChunkBinding {
    /// The binding's size in whole 16-byte vectors, if a buffer of `buffer_size` bytes holds it.
    pub(crate) fn vector_size(&self, buffer_size: u64) -> Option<u64> {
        let size = (self.end - self.bind).next_multiple_of(16);
        (self.bind + size <= buffer_size).then_some(size)
    }
}

/// Where the output bindings of `chunks` go when the first of them starts at byte `offset`.
pub(crate) fn chunk_bindings(
    prepared: &PreparedBatch,
    chunks: Range<usize>,
    offset: u64,
    storage_align: u64,
) -> Vec<ChunkBinding> {
    let Some(ready) = prepared.ready() else { return Vec::new() };
    let point_bytes = (ready.topology.curves.dims.count() * 4) as u64;
    let first_out = ready.chunks.get(chunks.start).map_or(0, |c| c.chunk.out.start);
    ready.chunks[chunks]
        .iter()
        .map(|c| {
            let start = offset + (c.chunk.out.start - first_out) as u64 * point_bytes;
            let end = offset + (c.chunk.out.end - first_out) as u64 * point_bytes;
            let bind = start - start % storage_align;
            ChunkBinding { bind, end, float_offset: ((start - bind) / 4) as u32 }
        })
        .collect()
}

/// Bytes an output of `chunks` needs from `offset`: its points, at least one point's room.
pub(crate) fn bytes_needed(bindings: &[ChunkBinding], offset: u64) -> u64 {
    bindings.last().map_or(0, |b| b.end - offset).max(4)
}
