//! A batch uploaded for recording: window points, segment records and parameters in buffers it
//! keeps, plus (for drawing) the line-strip index buffer and the indirect draw arguments.

use std::ops::Range;

use crate::gpu::device::chunks::Chunk;
use crate::gpu::device::curves::Curves;
use crate::gpu::device::grow_buffer::GrowBuffer;
use crate::gpu_types::DRAW_ARGS_BUFFER_SIZE;
use crate::layout::Layout;
use crate::spline::{CurveBatch, Dims, Ends, TessellateOptions};

/// The index that restarts a line strip (with `wgpu::IndexFormat::Uint32`).
pub const PRIMITIVE_RESTART: u32 = u32::MAX;

/// What decides segment records, chunks and indices; positions and tension do not.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Topology {
    pub curves: Curves,
    pub samples: u32,
    /// Outputs hold a tangents buffer or not.
    pub tangents: bool,
    /// Tolerance mode with the counts made on the GPU at each record (an adaptive batch): the
    /// topology is the curves' alone, as in uniform mode.
    pub adaptive: bool,
    /// An adaptive batch in spacing mode (its counts from arc lengths): it matches spacing
    /// options only, as a tolerance-mode one matches tolerance options only.
    pub spacing: bool,
}

impl Topology {
    /// Whether `batch` with `options` has this topology (compared in place, no allocation). An
    /// adaptive batch matches any tolerance (or, prepared in spacing mode, any spacing), tension
    /// and alpha: its counts are made when recorded.
    pub fn matches(&self, batch: &CurveBatch, options: &TessellateOptions) -> bool {
        if self.adaptive {
            let same_mode = match self.spacing {
                true => options.spacing.is_some(),
                false => options.tolerance.is_some(),
            };
            return same_mode && self.same_shape(batch, &TessellateOptions { samples: self.samples, ..*options });
        }
        options.tolerance.is_none() && options.spacing.is_none() && self.same_shape(batch, options)
    }

    /// Whether a uniform-mode upload of `batch` with `options` (the headless tessellator's, with
    /// its own layout) has this topology.
    pub fn matches_upload(&self, batch: &CurveBatch, options: &TessellateOptions) -> bool {
        !self.adaptive && self.same_shape(batch, options)
    }

    /// The same curves, S and tangents.
    fn same_shape(&self, batch: &CurveBatch, options: &TessellateOptions) -> bool {
        self.samples == options.samples && self.tangents == options.tangents && self.curves.matches(batch)
    }

    pub fn of(batch: &CurveBatch, options: &TessellateOptions, layout: Option<&Layout>) -> Self {
        Topology {
            curves: Curves::of(batch),
            samples: options.samples,
            tangents: options.tangents,
            adaptive: layout.is_none(),
            spacing: layout.is_none() && options.spacing.is_some(),
        }
    }
}

/// One chunk's dispatch and where its inputs sit in the prepared buffers.
#[derive(Debug)]
pub(crate) struct PreparedChunk {
    pub chunk: Chunk,
    /// Its parameter slots, one per kind of dispatch (`chunks::Slot`), `params_stride` apart.
    pub params_offset: u64,
    pub params_stride: u64,
    pub points: Range<u64>,
    /// Its inputs with each parameter slot.
    pub inputs: [wgpu::BindGroup; crate::gpu::device::chunks::SLOTS],
}

/// What a batch can be recorded with once its rebuild completed.
#[derive(Debug)]
pub(crate) struct Ready {
    pub topology: Topology,
    pub point_count: usize,
    pub chunks: Vec<PreparedChunk>,
    /// The line strips and indirect arguments; `None` for batches prepared only to be read back
    /// and for adaptive ones (whose outputs hold their own).
    pub draw: Option<DrawState>,
    /// An adaptive batch's GPU side (its `chunks` are then empty).
    pub adaptive: Option<Box<crate::gpu::points::adaptive::AdaptiveBatch>>,
}

/// The index count and the bind group that writes the indirect draw arguments.
#[derive(Debug)]
pub(crate) struct DrawState {
    pub index_count: u32,
    pub args_group: wgpu::BindGroup,
}

/// Whether a batch can be recorded: a topology change or a failed rebuild leaves it `Unprepared`
/// (records refuse it, outputs made before no longer fit it) until an update succeeds.
#[derive(Debug)]
pub(crate) enum State {
    Unprepared,
    Ready(Ready),
}

/// The buffers a prepared batch keeps between updates (they grow and never shrink).
#[derive(Debug)]
pub(crate) struct BatchBuffers {
    pub points: GrowBuffer,
    /// Per chunk: its segment records.
    pub records: GrowBuffer,
    pub params: GrowBuffer,
    pub indices: GrowBuffer,
    pub counts: GrowBuffer,
    pub draw_args: GrowBuffer,
    /// Adaptive batches: each segment's point count, scanned in place into offsets (one more
    /// entry: the total).
    pub segment_points: GrowBuffer,
    /// Adaptive batches: the scan's tile sums.
    pub tile_sums: GrowBuffer,
    /// Adaptive batches: the chunk and curve tables.
    pub tables: GrowBuffer,
}

/// A batch uploaded by the engine (for a [`PreparedPoints`](crate::gpu::PreparedPoints) or the
/// headless tessellator): updates reuse its buffers (they grow by doubling and never shrink).
#[derive(Debug)]
pub(crate) struct PreparedBatch {
    pub(crate) owner: u64,
    pub(crate) id: u64,
    /// Bumped whenever the chunk layout changes, which invalidates outputs made before.
    pub(crate) generation: u64,
    pub(crate) state: State,
    pub(crate) options: TessellateOptions,
    pub(crate) buffers: BatchBuffers,
    pub(crate) buffers_created: u64,
    /// One chunk's window points, rebuilt by each upload (kept to reuse the allocation).
    pub(crate) windows: Vec<f32>,
}

impl PreparedBatch {
    pub(crate) fn empty(owner: u64, id: u64) -> Self {
        use wgpu::BufferUsages as U;
        PreparedBatch {
            owner,
            id,
            generation: 0,
            state: State::Unprepared,
            options: TessellateOptions::DEFAULT,
            buffers: BatchBuffers {
                points: GrowBuffer::new("cardinal-tess prepared points", U::STORAGE | U::COPY_DST),
                records: GrowBuffer::new("cardinal-tess prepared records", U::STORAGE | U::COPY_DST),
                params: GrowBuffer::new("cardinal-tess prepared params", U::UNIFORM | U::COPY_DST),
                indices: GrowBuffer::new("cardinal-tess line-strip indices", U::INDEX | U::COPY_DST),
                counts: GrowBuffer::new("cardinal-tess draw counts", U::UNIFORM | U::COPY_DST),
                draw_args: GrowBuffer::new("cardinal-tess draw args", U::STORAGE | U::INDIRECT | U::COPY_SRC),
                segment_points: crate::gpu::points::adaptive::segment_points_buffer(),
                tile_sums: GrowBuffer::new("cardinal-tess scan tile sums", U::STORAGE),
                tables: GrowBuffer::new("cardinal-tess adaptive tables", U::STORAGE | U::COPY_DST),
            },
            buffers_created: 0,
            windows: Vec::new(),
        }
    }

    /// The batch as last prepared, if its last update succeeded.
    pub(crate) fn ready(&self) -> Option<&Ready> {
        match &self.state {
            State::Ready(ready) => Some(ready),
            State::Unprepared => None,
        }
    }

    /// Components per point (2 while a failed update leaves the batch unprepared).
    pub(crate) fn dims(&self) -> Dims {
        self.ready().map_or(Dims::D2, |r| r.topology.curves.dims)
    }
    /// The options it was prepared with.
    pub(crate) fn options(&self) -> TessellateOptions {
        self.options
    }
    /// Whether the batch was prepared in tolerance or spacing mode, with its counts made on the
    /// GPU by each record: its outputs have a capacity, and hold their own line-strip indices,
    /// indirect arguments and status.
    pub(crate) fn is_adaptive(&self) -> bool {
        self.ready().is_some_and(|r| r.adaptive.is_some())
    }
    /// Output points a record writes (0 while unprepared, and for an adaptive batch, whose count
    /// the GPU finds).
    pub(crate) fn point_count(&self) -> usize {
        self.ready().map_or(0, |r| r.point_count)
    }
    /// Bytes of output a record writes.
    pub(crate) fn output_bytes(&self) -> u64 {
        (self.point_count() * self.dims().count() * 4) as u64
    }
    /// Chunks a record dispatches (more than one beyond a storage binding's size).
    pub(crate) fn chunk_count(&self) -> usize {
        self.ready().map_or(0, |r| r.adaptive.as_ref().map_or(r.chunks.len(), |a| a.chunks.len()))
    }
    /// GPU buffers created for this batch so far (unchanged by updates that fit its buffers).
    pub(crate) fn buffers_created(&self) -> u64 {
        self.buffers_created
    }

    /// Line-strip indices into the output (`wgpu::IndexFormat::Uint32`, primitive restart
    /// [`PRIMITIVE_RESTART`] between curves, closed curves closed by repeating their first point).
    /// `None` while the batch is unprepared: its last update failed (a topology change that could
    /// not be uploaded), so nothing may be drawn from it until an update succeeds.
    pub(crate) fn index_buffer(&self) -> Option<&wgpu::Buffer> {
        self.drawable().and(self.buffers.indices.buffer())
    }
    /// Indices in the index buffer.
    pub(crate) fn index_count(&self) -> u32 {
        self.ready().and_then(|r| r.draw.as_ref()).map_or(0, |d| d.index_count)
    }
    /// Indirect draw arguments, written on the GPU by each record: a
    /// `wgpu::util::DrawIndexedIndirectArgs` at `DRAW_INDEXED_ARGS_OFFSET` and a
    /// `wgpu::util::DrawIndirectArgs` at `DRAW_ARGS_OFFSET`. `None` exactly when
    /// [`PreparedBatch::index_buffer`] is. They depend on the batch alone (its index and point
    /// counts), not on the output.
    pub(crate) fn indirect_buffer(&self) -> Option<&wgpu::Buffer> {
        self.drawable().and(self.buffers.draw_args.buffer())
    }

    /// Whether the batch is prepared for drawing (every batch from `prepare` is, once ready).
    fn drawable(&self) -> Option<()> {
        self.ready().and_then(|r| r.draw.as_ref()).map(|_| ())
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
