//! A batch uploaded for recording: window points, segment records and per-chunk parameters in
//! buffers it keeps, plus the line-strip index buffer and the indirect draw arguments.

use std::ops::Range;

use crate::gpu::chunks::Chunk;
use crate::gpu::grow_buffer::GrowBuffer;
use crate::gpu_types::DRAW_ARGS_BUFFER_SIZE;
use crate::layout::Layout;
use crate::spline::{CurveBatch, Dims, Ends, TessellateOptions};

/// The index that restarts a line strip (with `wgpu::IndexFormat::Uint32`).
pub const PRIMITIVE_RESTART: u32 = u32::MAX;

/// What decides segment records, chunks and indices; positions and tension do not.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Topology {
    pub dims: Option<Dims>,
    pub samples: u32,
    /// Outputs hold a tangents buffer or not.
    pub tangents: bool,
    pub offsets: Vec<usize>,
    pub ends: Vec<Ends>,
}

impl Topology {
    /// Whether `batch` with `options` has this topology (compared in place, no allocation).
    pub fn matches(&self, batch: &CurveBatch, options: &TessellateOptions) -> bool {
        self.dims == Some(batch.dims())
            && self.samples == options.samples
            && self.tangents == options.tangents
            && self.offsets == batch.offsets()
            && self.ends == batch.ends()
    }

    pub fn of(batch: &CurveBatch, options: &TessellateOptions) -> Self {
        Topology {
            dims: Some(batch.dims()),
            samples: options.samples,
            tangents: options.tangents,
            offsets: batch.offsets().to_vec(),
            ends: batch.ends().to_vec(),
        }
    }
}

/// One chunk's dispatch and where its inputs sit in the prepared buffers.
#[derive(Debug)]
pub(crate) struct PreparedChunk {
    pub chunk: Chunk,
    pub groups: [u32; 2],
    pub params_offset: u64,
    pub points: Range<u64>,
    pub segments: Range<u64>,
    pub inputs: Option<wgpu::BindGroup>,
}

/// A batch prepared by a [`Tessellator`](crate::gpu::Tessellator): record it as often as you like;
/// update it with [`Tessellator::update`](crate::gpu::Tessellator::update), which reuses its
/// buffers (they grow by doubling and never shrink).
#[derive(Debug)]
pub struct PreparedBatch {
    pub(crate) owner: u64,
    pub(crate) id: u64,
    /// Bumped whenever the chunk layout changes, which invalidates outputs made before.
    pub(crate) generation: u64,
    pub(crate) topology: Topology,
    pub(crate) dims: Dims,
    pub(crate) options: TessellateOptions,
    pub(crate) point_count: usize,
    pub(crate) index_count: u32,
    pub(crate) chunks: Vec<PreparedChunk>,
    pub(crate) points: GrowBuffer,
    pub(crate) segments: GrowBuffer,
    pub(crate) params: GrowBuffer,
    pub(crate) indices: GrowBuffer,
    pub(crate) counts: GrowBuffer,
    pub(crate) draw_args: GrowBuffer,
    pub(crate) draw_args_group: Option<wgpu::BindGroup>,
    pub(crate) buffers_created: u64,
    /// The last upload's window points, kept to reuse the allocation.
    pub(crate) windows: Vec<f32>,
}

impl PreparedBatch {
    pub(crate) fn empty(owner: u64, id: u64) -> Self {
        use wgpu::BufferUsages as U;
        PreparedBatch {
            owner,
            id,
            generation: 0,
            topology: Topology::default(),
            dims: Dims::D2,
            options: TessellateOptions::DEFAULT,
            point_count: 0,
            index_count: 0,
            chunks: Vec::new(),
            points: GrowBuffer::new("cardinal-tess prepared points", U::STORAGE | U::COPY_DST),
            segments: GrowBuffer::new("cardinal-tess prepared segments", U::STORAGE | U::COPY_DST),
            params: GrowBuffer::new("cardinal-tess prepared params", U::UNIFORM | U::COPY_DST),
            indices: GrowBuffer::new("cardinal-tess line-strip indices", U::INDEX | U::COPY_DST),
            counts: GrowBuffer::new("cardinal-tess draw counts", U::UNIFORM | U::COPY_DST),
            draw_args: GrowBuffer::new("cardinal-tess draw args", U::STORAGE | U::INDIRECT | U::COPY_SRC),
            draw_args_group: None,
            buffers_created: 0,
            windows: Vec::new(),
        }
    }

    /// Components per point.
    pub fn dims(&self) -> Dims {
        self.dims
    }
    /// The options it was prepared with.
    pub fn options(&self) -> TessellateOptions {
        self.options
    }
    /// Output points a record writes.
    pub fn point_count(&self) -> usize {
        self.point_count
    }
    /// Bytes of output a record writes.
    pub fn output_bytes(&self) -> u64 {
        (self.point_count * self.dims.count() * 4) as u64
    }
    /// Chunks a record dispatches (more than one beyond a storage binding's size).
    pub fn chunk_count(&self) -> usize {
        self.chunks.len()
    }
    /// GPU buffers created for this batch so far (unchanged by updates that fit its buffers).
    pub fn buffers_created(&self) -> u64 {
        self.buffers_created
    }

    /// Line-strip indices into the output (`wgpu::IndexFormat::Uint32`, primitive restart
    /// [`PRIMITIVE_RESTART`] between curves, closed curves closed by repeating their first point).
    pub fn index_buffer(&self) -> Option<&wgpu::Buffer> {
        self.indices.buffer()
    }
    /// Indices in the index buffer.
    pub fn index_count(&self) -> u32 {
        self.index_count
    }
    /// Indirect draw arguments, written on the GPU by each record: a
    /// `wgpu::util::DrawIndexedIndirectArgs` at [`DRAW_INDEXED_ARGS_OFFSET`](crate::gpu_types::DRAW_INDEXED_ARGS_OFFSET)
    /// and a `wgpu::util::DrawIndirectArgs` at [`DRAW_ARGS_OFFSET`](crate::gpu_types::DRAW_ARGS_OFFSET).
    pub fn indirect_buffer(&self) -> Option<&wgpu::Buffer> {
        self.draw_args.buffer()
    }
}

/// The line-strip indices of a layout: each curve's points, its first again if closed, a restart.
pub(crate) fn line_strip_indices(layout: &Layout, ends: &[Ends]) -> Vec<u32> {
    let mut indices = Vec::with_capacity(layout.point_count() + 2 * ends.len());
    for (c, &e) in ends.iter().enumerate() {
        let (start, end) = (layout.curve_out[c] as u32, layout.curve_out[c + 1] as u32);
        indices.extend(start..end);
        if e == Ends::Closed {
            indices.push(start);
        }
        indices.push(PRIMITIVE_RESTART);
    }
    indices
}

/// Size of the indirect buffer.
pub(crate) const DRAW_ARGS_SIZE: u64 = DRAW_ARGS_BUFFER_SIZE;
