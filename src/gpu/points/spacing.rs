//! Spacing mode on the GPU: an adaptive batch (see `gpu::points::adaptive`) whose counts come
//! from arc lengths, all on the GPU (embedding reads nothing back; the headless tessellator reads
//! the counts back for its layout, then reads its windows). Its record replaces tolerance mode's
//! count pass by two:
//!
//! 1. `segment_lengths` per chunk (shaders/points/spacing_lengths.wgsl): each segment's L_i and the
//!    log2 of its panels (shaders/points/spacing_arc.wgsl);
//! 2. `spacing_totals`, then `spacing_marks`, one invocation per curve (shaders/points/spacing_marks.wgsl):
//!    the curve's L_i summed in order in two-float and `first_mark` of each start, as the CPU's
//!    `prefix_marks`, so the counts are the CPU's given the same L_i (curve 0 may start further
//!    on: a piece of a longer curve, for the headless tessellator's `start_spacing_piece`).
//!    It writes each segment's point count (the scan's input) and its start_i and first mark.
//!    A curve is walked sequentially, in blocks of [`MARK_BLOCK`] segments (one dispatch each,
//!    the sums carried between them): lavapipe ends an invocation after 65535 loop iterations.
//!    So a record has twice as many of these dispatches as its longest curve has blocks, and a
//!    long curve's sums are one invocation's sequential work. A curve past
//!    [`MAX_SPACING_POINTS`](crate::cpu::MAX_SPACING_POINTS) (or whose length
//!    overflowed), which the CPU refuses with `Error::TooManySpacingPoints`, gets no points and
//!    is counted in the status's `clamped_segments`.
//!
//! then the scan, and `spacing_evaluate` per chunk (shaders/points/spacing_evaluate.wgsl: a segment per
//! invocation, its marks inverted in order), then tolerance mode's own indices and finish passes.
//!
//! The segment data (each segment's point count, then offsets after the scan, the total; from an
//! aligned word `info_base` [`SPACING_WORDS`] words per segment; then 4 words per curve carried
//! between blocks) lives in the batch's `segment_points` buffer, bound whole by these passes,
//! which keeps each within 4 storage buffers per stage (window points, records, segment data,
//! output); so it must fit one storage binding (20 bytes a segment and 16 a curve: 6.7 million
//! segments at 128 MiB).
//!
//! Also a segment's marks are one invocation's loop in `spacing_evaluate`, each mark an
//! inversion (a panel search and Newton steps): on lavapipe, whose invocations stop after 65535
//! loop iterations, a segment of very many marks may be cut short there (a spacing far below
//! the segments' lengths); on other GPUs a segment of very many marks is one slow invocation.

use bytemuck::{Pod, Zeroable};

use crate::cpu::spacing::{GAUSS_NODES, GAUSS_WEIGHTS, LongSum, MAX_PANELS, MAX_STEPS, TwoFloat, refine_tolerance};
use crate::error::Result;
use crate::gpu::device::chunks::dispatch_size;
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::points::adaptive::{AdaptiveBatch, AdaptiveChunk};
use crate::gpu::points::adaptive_pipelines::AdaptivePipelines;
use crate::gpu::points::pipeline::{READ, READ_WRITE, UNIFORM, compute_pipeline, entry, pipeline_layout, wgsl_module};
use crate::gpu::points::prepared::BatchBuffers;
pub use crate::shaders::{LENGTHS_SOURCE, MARKS_SOURCE, SPACING_EVALUATE_SOURCE};
use crate::spline::{Dims, TessellateOptions};

/// u32 words of spacing data per segment: L_i (then start_i's hi), start_i's lo, first mark,
/// log2 of its panels. Keep in sync with `SPACING_WORDS` in shaders/points/spacing_common.wgsl.
pub const SPACING_WORDS: u64 = 4;

/// Segments of a curve one `spacing_totals` or `spacing_marks` invocation walks (a block): about
/// 5 loop iterations each, well within lavapipe's 65535 per invocation.
pub const MARK_BLOCK: u32 = 4096;

/// The uniform of every spacing pass. Keep in sync with `SpacingParams` in
/// shaders/points/spacing_common.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct SpacingParams {
    /// The Gauss-Legendre nodes and weights, rounded to f32 here (as the CPU's `from_f64`), so
    /// no shader compiler rounds a literal its own way.
    pub nodes: [f32; 4],
    pub weights: [f32; 4],
    pub tension: f32,
    pub alpha: f32,
    pub spacing: f32,
    pub refine: f32,
    /// Invocations that run: a chunk's segments, or the curves.
    pub count: u32,
    pub groups_x: u32,
    /// The chunk's first window point (the marks passes: the word of curve 0's carry).
    pub point_base: u32,
    /// The chunk's first segment (the marks passes: the block's first segment of each curve).
    pub out_base: u32,
    pub record_count: u32,
    pub flags: u32,
    /// 0: the shader's barrier against reassociating the two-float sums.
    pub zero: u32,
    pub max_panels: u32,
    pub max_steps: u32,
    /// The u32 word of segment 0's spacing data in the segment-data binding.
    pub info_base: u32,
    /// The arc length curve 0 starts at (hi, lo): 0, or where the piece before ended when the
    /// headless tessellator is given a long curve in pieces.
    pub start: [f32; 2],
}

/// The parameters every spacing pass shares under `options`, for `count` invocations.
pub(crate) fn base_params(options: &TessellateOptions, count: u32) -> SpacingParams {
    SpacingParams {
        nodes: GAUSS_NODES.map(|x| x as f32),
        weights: GAUSS_WEIGHTS.map(|w| w as f32),
        tension: options.tension,
        alpha: options.alpha,
        spacing: options.spacing.expect("spacing mode"),
        refine: refine_tolerance::<f32>(),
        count,
        max_panels: MAX_PANELS as u32,
        max_steps: MAX_STEPS,
        ..SpacingParams::default()
    }
}

/// The pipelines of spacing batches, compiled with the first one a tessellator prepares. The
/// chunk passes' group 0 is the engine's inputs layout (with a [`SpacingParams`] uniform);
/// `segment_lengths` takes the count layout as group 1, `spacing_evaluate` the target layout.
#[derive(Debug)]
pub struct SpacingPipelines {
    /// Group 0 of `spacing_totals` and `spacing_marks`: params, curve table, segment data, status.
    pub marks_layout: wgpu::BindGroupLayout,
    lengths: [wgpu::ComputePipeline; 3],
    pub totals: wgpu::ComputePipeline,
    pub marks: wgpu::ComputePipeline,
    /// Per output (points, tangents), per dimension.
    evaluate: [[wgpu::ComputePipeline; 3]; 2],
    /// Each point's u, per dimension (the headless tessellator reports them).
    evaluate_u: [wgpu::ComputePipeline; 3],
}

impl SpacingPipelines {
    /// Compiles them on `device`; `inputs_layout` is the engine's group 0 layout.
    pub fn new(
        device: &wgpu::Device,
        inputs_layout: &wgpu::BindGroupLayout,
        adaptive: &AdaptivePipelines,
    ) -> Result<Self> {
        scoped(device, Probe::Always, || {
            let marks_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("cardinal-tess spacing marks layout"),
                entries: &[entry(0, UNIFORM), entry(1, READ), entry(2, READ_WRITE), entry(3, READ_WRITE)],
            });
            let module = |label, source| wgsl_module(device, label, source);
            let layout = |groups: &[_]| pipeline_layout(device, "cardinal-tess spacing layout", groups);
            let pipeline = |layout, module, entry_point, constants: &[_]| {
                compute_pipeline(device, layout, module, entry_point, constants)
            };
            let all_dims = [Dims::D2, Dims::D3, Dims::D4];
            let dims = |d: Dims| d.count() as f64;
            let lengths_module = module("cardinal-tess spacing lengths shader", LENGTHS_SOURCE);
            let lengths_layout = layout(&[Some(inputs_layout), Some(&adaptive.count_layout)]);
            let lengths =
                all_dims.map(|d| pipeline(&lengths_layout, &lengths_module, "segment_lengths", &[("DIMS", dims(d))]));
            let marks_module = module("cardinal-tess spacing marks shader", MARKS_SOURCE);
            let marks_pipeline_layout = layout(&[Some(&marks_layout)]);
            let totals = pipeline(&marks_pipeline_layout, &marks_module, "spacing_totals", &[]);
            let marks = pipeline(&marks_pipeline_layout, &marks_module, "spacing_marks", &[]);
            let evaluate_module = module("cardinal-tess spacing evaluate shader", SPACING_EVALUATE_SOURCE);
            let evaluate_layout = layout(&[Some(inputs_layout), Some(&adaptive.target_layout)]);
            let evaluate = [false, true].map(|tangents| {
                all_dims.map(|d| {
                    let constants = [("DIMS", dims(d)), ("WRITE_TANGENTS", f64::from(u8::from(tangents)))];
                    pipeline(&evaluate_layout, &evaluate_module, "spacing_evaluate", &constants)
                })
            });
            let evaluate_u = all_dims.map(|d| {
                let constants = [("DIMS", dims(d)), ("WRITE_U", 1.0)];
                pipeline(&evaluate_layout, &evaluate_module, "spacing_evaluate", &constants)
            });
            Ok(SpacingPipelines { marks_layout, lengths, totals, marks, evaluate, evaluate_u })
        })
    }

    /// The arc-length pass for `dims`-component points.
    pub fn lengths(&self, dims: Dims) -> &wgpu::ComputePipeline {
        &self.lengths[dims.count() - 2]
    }

    /// The evaluate pass writing points, or with `tangents` dF/du.
    pub fn evaluate(&self, dims: Dims, tangents: bool) -> &wgpu::ComputePipeline {
        &self.evaluate[usize::from(tangents)][dims.count() - 2]
    }

    /// The evaluate pass writing each point's u.
    pub fn evaluate_u(&self, dims: Dims) -> &wgpu::ComputePipeline {
        &self.evaluate_u[dims.count() - 2]
    }
}

/// The batch-wide side of a spacing batch.
#[derive(Debug)]
pub(crate) struct SpacingBatch {
    /// The word of segment 0's spacing data in the segment data.
    pub info_base: u32,
    /// The word of curve 0's carry in the segment data.
    pub carry_base: u32,
    /// Bytes of the segment data (bound whole).
    pub data_bytes: u64,
    /// Where each block's parameters (of `spacing_totals` and `spacing_marks`) are in the params
    /// buffer: as many as the longest curve has blocks of [`MARK_BLOCK`] segments.
    pub block_params: Vec<u64>,
    /// Their workgroups (over the curves).
    pub marks_groups: [u32; 3],
}

/// Where the spacing data of `segments` segments and the carry of `curves` curves start (bytes),
/// and the segment data's whole size.
pub(crate) fn data_layout(segments: u32, curves: u32, storage_align: u64) -> (u64, u64, u64) {
    let info = ((u64::from(segments) + 1) * 4).next_multiple_of(storage_align.max(16));
    let carry = info + u64::from(segments) * SPACING_WORDS * 4;
    (info, carry, carry + u64::from(curves) * 16)
}

/// Blocks of [`MARK_BLOCK`] segments of the longest curve in a curve table (per curve its end
/// segment, then an index base), at least one.
pub(crate) fn mark_blocks(curve_table: &[u32]) -> usize {
    let (mut longest, mut first) = (0, 0);
    for pair in curve_table.chunks_exact(2) {
        longest = longest.max(pair[0] - first);
        first = pair[0];
    }
    longest.div_ceil(MARK_BLOCK).max(1) as usize
}

/// A chunk's parameters for the chunk passes under `options` (spacing mode).
pub(crate) fn chunk_params(chunk: &AdaptiveChunk, info_base: u32, options: &TessellateOptions) -> SpacingParams {
    let records = chunk.segments.len() as u32;
    SpacingParams {
        groups_x: chunk.groups[0],
        point_base: chunk.points.start as u32,
        out_base: chunk.segments.start as u32,
        info_base,
        ..base_params(options, records)
    }
}

/// Block `block`'s parameters of `spacing_totals` and `spacing_marks` under `options`, curve 0
/// starting at arc length `start`.
fn block_params(
    adaptive: &AdaptiveBatch,
    spacing: &SpacingBatch,
    block: usize,
    options: &TessellateOptions,
    start: TwoFloat,
) -> SpacingParams {
    SpacingParams {
        groups_x: spacing.marks_groups[0],
        info_base: spacing.info_base,
        point_base: spacing.carry_base,
        out_base: block as u32 * MARK_BLOCK,
        record_count: MARK_BLOCK,
        start: [start.hi, start.lo],
        ..base_params(options, adaptive.curves)
    }
}

/// Writes every spacing parameter of `adaptive` under `options` (an update: D, tension, alpha),
/// curve 0 starting at arc length 0.
pub(crate) fn write_params(
    queue: &wgpu::Queue,
    buffers: &BatchBuffers,
    adaptive: &AdaptiveBatch,
    options: &TessellateOptions,
) {
    let Some(spacing) = &adaptive.spacing else { return };
    let params = buffers.params.get();
    for c in &adaptive.chunks {
        if let Some((offset, _)) = &c.spacing_inputs {
            queue.write_buffer(params, *offset, bytemuck::bytes_of(&chunk_params(c, spacing.info_base, options)));
        }
    }
    write_block_params(queue, buffers, adaptive, options, TwoFloat::ZERO);
}

/// Writes the parameters of `spacing_totals` and `spacing_marks` (one set a block) under
/// `options`, curve 0 starting at arc length `start` (the headless tessellator's pieces).
pub(crate) fn write_block_params(
    queue: &wgpu::Queue,
    buffers: &BatchBuffers,
    adaptive: &AdaptiveBatch,
    options: &TessellateOptions,
    start: TwoFloat,
) {
    let Some(spacing) = &adaptive.spacing else { return };
    let params = buffers.params.get();
    for (block, &offset) in spacing.block_params.iter().enumerate() {
        let block = block_params(adaptive, spacing, block, options, start);
        queue.write_buffer(params, offset, bytemuck::bytes_of(&block));
    }
}

/// The workgroups of `spacing_totals` and `spacing_marks` over `curves`.
pub(crate) fn marks_groups(curves: u32) -> [u32; 3] {
    dispatch_size(u64::from(curves), 1)
}

/// A spacing output's own bind groups.
#[derive(Debug)]
pub(crate) struct SpacingOutput {
    /// Group 1 of `segment_lengths`: the segment data and the status.
    pub lengths_group: wgpu::BindGroup,
    /// Group 0 of `spacing_totals` and `spacing_marks`, per block.
    pub marks_groups: Vec<wgpu::BindGroup>,
    /// Group 1 of `spacing_evaluate`, per point window: points, then tangents when the batch
    /// has them.
    pub evaluate_groups: Vec<Vec<wgpu::BindGroup>>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_cover_the_longest_curve() {
        assert_eq!(mark_blocks(&[]), 1);
        assert_eq!(mark_blocks(&[3, 1, 3 + MARK_BLOCK, 2]), 1);
        assert_eq!(mark_blocks(&[3, 1, 4 + MARK_BLOCK, 2, 5 + MARK_BLOCK, 3]), 2);
        let (info, carry, end) = data_layout(10, 2, 256);
        assert_eq!((info, carry, end), (256, 256 + 160, 256 + 160 + 32));
    }
}
