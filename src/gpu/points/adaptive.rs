//! Tolerance mode with the counts made on the GPU: the embedding engine's adaptive batches.
//!
//! A record runs, all in one compute pass with nothing read back:
//! 1. `clear_status`, then `count_samples` per chunk: each segment's n_i (mirroring
//!    `tolerance_samples`), written as its point count into a batch-wide table;
//! 2. the scan (shaders/shared/scan.wgsl): reduce-then-scan of that table in place into exclusive
//!    offsets, the total after them;
//! 3. `evaluate` per chunk, a segment per invocation (again into the tangents for batches with
//!    tangents), then `write_indices` per chunk: the points and line strips below the capacity;
//! 4. `finish`: the status (points needed, points and curves drawn, segments clamped) and the
//!    indirect draw arguments, which cover the whole curves that fit.
//!
//! Spacing mode replaces step 1 by its arc-length and per-curve passes (`gpu::points::spacing`).
//!
//! Limits: the offsets (one u32 per segment, plus one) and the curve table (two per curve) are
//! bound whole, so each must fit one storage binding (128 MiB at wgpu's default limits: 33
//! million segments); window points and records are chunked like uniform mode's. The output's
//! points, tangents and line-strip indices are written window by window, each window one
//! binding (every evaluate and index dispatch runs once per window, skipping what lies outside
//! it), so an output is bounded by the device's `max_buffer_size` only. Counts add up in u32, saturating: a total past
//! u32::MAX reads as u32::MAX.

use std::ops::Range;

use crate::error::{Error, Result};
use crate::gpu::device::chunks::dispatch_size;
use crate::gpu::device::grow_buffer::GrowBuffer;
use crate::gpu::points::adaptive_pipelines::AdaptivePipelines;
use crate::gpu::points::pipeline::bind_group;
use crate::gpu::points::prepared::BatchBuffers;
use crate::gpu::points::spacing::{self as spacing, SpacingBatch, SpacingOutput, SpacingParams, SpacingPipelines};
use crate::gpu_types::{
    AdaptiveDrawParams, AdaptiveParams, AdaptiveRecord, AdaptiveTarget, DRAW_ARGS_BUFFER_SIZE, IndexTarget,
    MAX_SCAN_TILES, RECORD_CLOSED, RECORD_CURVE_LAST, RECORD_END_POINT, SCAN_TILE, STATUS_BUFFER_SIZE, ScanParams,
    WORKGROUP_SIZE,
};
use crate::layout::window_len;
use crate::spline::{CurveBatch, Dims, Ends, TessellateOptions};

/// The GPU side of an adaptive batch, made when its topology is uploaded.
#[derive(Debug)]
pub(crate) struct AdaptiveBatch {
    pub chunks: Vec<AdaptiveChunk>,
    pub segments: u32,
    pub curves: u32,
    /// Each segment's [`RECORD_END_POINT`] flag (to turn read-back point counts into n_i).
    pub end_points: Vec<bool>,
    /// The scan's dispatches: their bind group (params slot) and tiles.
    pub scans: Vec<(wgpu::BindGroup, u32)>,
    /// Where the curve table (two u32 per curve) is in the tables buffer.
    pub curve_table: Range<u64>,
    /// Where the chunks' per-record workgroups (x and z, two u32 per chunk) are in it.
    pub chunk_groups: Range<u64>,
    /// Spacing mode's side (its counts come from arc lengths).
    pub spacing: Option<SpacingBatch>,
}

/// A run of whole segments whose window points and records each fit one binding.
#[derive(Debug)]
pub(crate) struct AdaptiveChunk {
    pub segments: Range<usize>,
    /// Window points it reads, and where they are in the points buffer.
    pub points: Range<usize>,
    pub point_bytes: Range<u64>,
    /// Its per-record dispatches (count, evaluate and indices).
    pub groups: [u32; 3],
    /// Its parameters' place in the params buffer.
    pub params_offset: u64,
    pub inputs: wgpu::BindGroup,
    /// Spacing mode: where its `SpacingParams` are in the params buffer, and its inputs with them.
    pub spacing_inputs: Option<(u64, wgpu::BindGroup)>,
}

impl AdaptiveChunk {
    /// The chunk's parameters under `options` (a tolerance is set).
    pub fn params(&self, options: &TessellateOptions) -> AdaptiveParams {
        let t = options.tolerance.unwrap_or(1.0);
        AdaptiveParams {
            tension: options.tension,
            alpha: options.alpha,
            scale: crate::cpu::tolerance::tolerance_scale(t),
            _pad: 0,
            point_base: self.points.start as u32,
            segment_base: self.segments.start as u32,
            records: self.segments.len() as u32,
            groups_x: self.groups[0],
        }
    }
}

/// The records of `batch`'s segments and its curve table (per curve: its end segment and the
/// index base of the curve after it).
pub(crate) fn adaptive_records(batch: &CurveBatch) -> Result<(Vec<AdaptiveRecord>, Vec<u32>)> {
    let (mut records, mut table) = (Vec::new(), Vec::with_capacity(2 * batch.len()));
    let (mut window_start, mut closed_before) = (0u64, 0u64);
    let too_large = |points: u64| Error::BatchTooLarge { points, max: u64::from(u32::MAX) };
    for (c, &ends) in batch.ends().iter().enumerate() {
        let points = batch.offsets()[c + 1] - batch.offsets()[c];
        let k = ends.segments(points);
        let first_segment = records.len() as u32;
        let closed = ends == Ends::Closed;
        let index_base = c as u64 + closed_before;
        for i in 0..k {
            let last = i + 1 == k;
            let flags = (u32::from(last && ends.is_open()) * RECORD_END_POINT)
                | (u32::from(last) * RECORD_CURVE_LAST)
                | (u32::from(closed) * RECORD_CLOSED);
            let first_point = window_start + i as u64;
            records.push(AdaptiveRecord {
                first_point: u32::try_from(first_point).map_err(|_| too_large(first_point))?,
                index_base: u32::try_from(index_base).map_err(|_| too_large(index_base))?,
                flags,
                curve_first_segment: first_segment,
            });
        }
        closed_before += u64::from(closed);
        table.push(u32::try_from(records.len()).map_err(|_| too_large(records.len() as u64))?);
        table.push(u32::try_from(c as u64 + 1 + closed_before).map_err(|_| too_large(c as u64))?);
        window_start += window_len(ends, points) as u64;
    }
    if window_start > u64::from(u32::MAX) {
        return Err(too_large(window_start));
    }
    Ok((records, table))
}

/// Greedy runs of segments whose window points and records each take at most `cap` bytes (at
/// least one segment each), and at most one dispatch of records.
fn plan(records: &[AdaptiveRecord], dims: usize, cap: u64) -> Vec<(Range<usize>, Range<usize>)> {
    let point_bytes = (dims * 4) as u64;
    let max_segments = 65535u64 * 65535 * u64::from(WORKGROUP_SIZE);
    let fits = |start: &AdaptiveRecord, end: &AdaptiveRecord, segments: u64| {
        u64::from(end.first_point + 4 - start.first_point) * point_bytes <= cap
            && segments * size_of::<AdaptiveRecord>() as u64 <= cap
            && segments <= max_segments
    };
    let window = |s: Range<usize>| {
        let points = records[s.start].first_point as usize..records[s.end - 1].first_point as usize + 4;
        (s, points)
    };
    let (mut runs, mut start) = (Vec::new(), 0);
    for (i, record) in records.iter().enumerate() {
        if i > start && !fits(&records[start], record, (i - start + 1) as u64) {
            runs.push(window(start..i));
            start = i;
        }
    }
    if start < records.len() {
        runs.push(window(start..records.len()));
    }
    runs
}

/// What building an adaptive batch needs from the engine.
pub(crate) struct Build<'a> {
    pub device: &'a wgpu::Device,
    pub queue: &'a wgpu::Queue,
    pub inputs_layout: &'a wgpu::BindGroupLayout,
    pub pipelines: &'a AdaptivePipelines,
    /// Each chunk's bindings at most this many bytes.
    pub cap: u64,
    /// Spacing mode (else tolerance mode).
    pub spacing: bool,
}

/// Plans the chunks of `batch`, sizes and fills the buffers (records, tables), and binds its
/// inputs and scan. The window points and parameters are written after, by the engine.
pub(crate) fn build(
    b: &Build,
    buffers: &mut BatchBuffers,
    created: &mut u64,
    batch: &CurveBatch,
) -> Result<AdaptiveBatch> {
    let limits = b.device.limits();
    let storage_align = u64::from(limits.min_storage_buffer_offset_alignment);
    let uniform_align = u64::from(limits.min_uniform_buffer_offset_alignment);
    let max_binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
    let d = batch.dims().count();
    let (records, curve_table) = adaptive_records(batch)?;
    let segments = records.len() as u32;
    let offsets_bytes = (u64::from(segments) + 1) * 4;
    // Spacing mode keeps each segment's spacing data after the offsets, all bound whole.
    let (info_offset, carry_offset, data_bytes) = match b.spacing {
        true => spacing::data_layout(segments, batch.len() as u32, storage_align),
        false => (offsets_bytes, offsets_bytes, offsets_bytes),
    };
    let blocks = if b.spacing { spacing::mark_blocks(&curve_table) } else { 0 };
    check_binding("segment offsets", data_bytes, max_binding)?;
    check_binding("curve table", curve_table.len() as u64 * 4, max_binding)?;
    let cap = b.cap.min(max_binding - storage_align);
    let runs = plan(&records, d, cap);

    // Scan dispatches: at most MAX_SCAN_TILES tiles each, fewer under a small chunk cap (so tests
    // can force many), one tile at least.
    let tiles = segments.div_ceil(SCAN_TILE);
    let per_dispatch = ((cap / (u64::from(SCAN_TILE) * 4)).clamp(1, u64::from(MAX_SCAN_TILES))) as u32;
    let scan_count = tiles.div_ceil(per_dispatch) as usize;

    let (mut points_end, mut records_end) = (0u64, 0u64);
    let placed: Vec<_> = runs
        .into_iter()
        .map(|(segs, points)| {
            let point_bytes = points_end..points_end + (points.len() * d * 4) as u64;
            let record_bytes = records_end..records_end + (segs.len() * size_of::<AdaptiveRecord>()) as u64;
            points_end = point_bytes.end.next_multiple_of(storage_align);
            records_end = record_bytes.end.next_multiple_of(storage_align);
            (segs, points, point_bytes, record_bytes)
        })
        .collect();
    let curve_table_bytes = 0..(curve_table.len() as u64 * 4).max(4);
    // Per chunk its per-record workgroups in x and z, for the blocked passes' indirect dispatch.
    let chunk_groups: Vec<u32> =
        placed.iter().flat_map(|(segs, ..)| dispatch_size(segs.len() as u64, 1)).collect::<Vec<_>>();
    let chunk_groups: Vec<u32> = chunk_groups.chunks(3).flat_map(|g| [g[0], g[2]]).collect();
    let groups_start = curve_table_bytes.end.next_multiple_of(storage_align);
    let chunk_groups_bytes = groups_start..groups_start + (chunk_groups.len() as u64 * 4).max(4);

    // Slots fit the largest uniform they hold (spacing mode's).
    let slot = if b.spacing { size_of::<SpacingParams>() } else { size_of::<AdaptiveParams>() };
    let params_stride = (slot as u64).next_multiple_of(uniform_align);
    buffers.points.ensure(b.device, points_end, created)?;
    buffers.records.ensure(b.device, records_end, created)?;
    // Per chunk its slot (and in spacing mode a second), per scan dispatch one, then in spacing
    // mode one per block of spacing_marks.
    let spacing_slots = if b.spacing { placed.len() + blocks } else { 0 };
    let params_slots = placed.len() + scan_count + spacing_slots;
    buffers.params.ensure(b.device, params_slots as u64 * params_stride, created)?;
    buffers.segment_points.ensure(b.device, data_bytes, created)?;
    buffers.tile_sums.ensure(b.device, u64::from(tiles.max(1)) * 4, created)?;
    buffers.tables.ensure(b.device, chunk_groups_bytes.end, created)?;

    let q = b.queue;
    q.write_buffer(buffers.tables.get(), 0, bytemuck::cast_slice(&curve_table));
    q.write_buffer(buffers.tables.get(), groups_start, bytemuck::cast_slice(&chunk_groups));
    // The total entry of an empty batch (the scan writes it otherwise).
    q.write_buffer(buffers.segment_points.get(), u64::from(segments) * 4, &0u32.to_le_bytes());
    let placed_len = placed.len();
    let chunks = placed
        .into_iter()
        .enumerate()
        .map(|(i, (segs, points, point_bytes, record_bytes))| {
            q.write_buffer(buffers.records.get(), record_bytes.start, bytemuck::cast_slice(&records[segs.clone()]));
            let params_offset = i as u64 * params_stride;
            let entries = [
                (buffers.params.get(), params_offset, size_of::<AdaptiveParams>() as u64),
                (buffers.points.get(), point_bytes.start, point_bytes.end - point_bytes.start),
                (buffers.records.get(), record_bytes.start, record_bytes.end - record_bytes.start),
            ];
            let inputs = bind_group(b.device, "cardinal-tess adaptive inputs", b.inputs_layout, &entries);
            let spacing_inputs = b.spacing.then(|| {
                let offset = (placed_len + scan_count + i) as u64 * params_stride;
                let entries =
                    [(buffers.params.get(), offset, size_of::<SpacingParams>() as u64), entries[1], entries[2]];
                (offset, bind_group(b.device, "cardinal-tess spacing inputs", b.inputs_layout, &entries))
            });
            let groups = dispatch_size(segs.len() as u64, 1);
            AdaptiveChunk { segments: segs, points, point_bytes, groups, params_offset, inputs, spacing_inputs }
        })
        .collect::<Vec<_>>();
    let scans = (0..scan_count)
        .map(|k| {
            let tile_base = k as u32 * per_dispatch;
            let params = ScanParams { n: segments, tile_base, _pad: [0; 2] };
            let offset = (chunks.len() + k) as u64 * params_stride;
            q.write_buffer(buffers.params.get(), offset, bytemuck::bytes_of(&params));
            let entries = [
                (buffers.params.get(), offset, size_of::<ScanParams>() as u64),
                (buffers.segment_points.get(), 0, offsets_bytes),
                (buffers.tile_sums.get(), 0, u64::from(tiles.max(1)) * 4),
            ];
            let group = bind_group(b.device, "cardinal-tess scan", &b.pipelines.scan_layout, &entries);
            (group, per_dispatch.min(tiles - tile_base))
        })
        .collect();
    Ok(AdaptiveBatch {
        chunks,
        segments,
        curves: batch.len() as u32,
        end_points: records.iter().map(|r| r.flags & RECORD_END_POINT != 0).collect(),
        scans,
        curve_table: curve_table_bytes,
        chunk_groups: chunk_groups_bytes,
        spacing: b.spacing.then(|| SpacingBatch {
            info_base: (info_offset / 4) as u32,
            carry_base: (carry_offset / 4) as u32,
            data_bytes,
            block_params: (params_slots - blocks..params_slots).map(|k| k as u64 * params_stride).collect(),
            marks_groups: spacing::marks_groups(batch.len() as u32),
        }),
    })
}

fn check_binding(what: &'static str, bytes: u64, max: u64) -> Result<()> {
    if bytes > max {
        return Err(Error::AdaptiveTooLarge { what, bytes, max });
    }
    Ok(())
}

/// A buffer of the crate's must fit the device's `max_buffer_size`.
fn check_buffer(what: &'static str, bytes: u64, max: u64) -> Result<()> {
    if bytes > max {
        return Err(Error::OutputTooLarge { what, bytes, max });
    }
    Ok(())
}

/// An adaptive output's own buffers and bind groups: capacity, line-strip indices, indirect
/// draw arguments, and the status. Points, tangents and indices past one storage binding are
/// written window by window, each window its own binding and target.
#[derive(Debug)]
pub(crate) struct AdaptiveOutput {
    pub indices: wgpu::Buffer,
    pub draw_args: wgpu::Buffer,
    pub status: wgpu::Buffer,
    /// Draw params, then each point window's points and tangents targets, then each index
    /// window's target (16 bytes each, aligned apart).
    uniforms: wgpu::Buffer,
    /// clear_status and finish.
    finish_group: wgpu::BindGroup,
    /// The blocked per-segment passes' dispatches, (x, y, z) per chunk, written by
    /// write_dispatch_args from the largest segment.
    dispatch_args: wgpu::Buffer,
    dispatch_group: wgpu::BindGroup,
    count_group: wgpu::BindGroup,
    /// Per point window: points, then tangents when the batch has them.
    evaluate_groups: Vec<Vec<wgpu::BindGroup>>,
    /// Per index window.
    indices_groups: Vec<wgpu::BindGroup>,
    /// Spacing mode's passes.
    spacing: Option<SpacingOutput>,
}

/// Where an adaptive output writes: a buffer from a byte offset for `capacity` points, and
/// the tangents buffer (from 0) when the batch has tangents.
pub(crate) struct AdaptiveDestination<'a> {
    pub buffer: &'a wgpu::Buffer,
    pub offset: u64,
    pub capacity: u32,
    pub tangents: Option<&'a wgpu::Buffer>,
}

/// Window lengths (in items of `item_bytes`) for `total` items bound from windows that start
/// `align` bytes apart and fit `max_binding`: `(start, len)` per window, at least one.
fn windows(total: u32, item_bytes: u64, align: u64, max_binding: u64) -> Vec<(u32, u32)> {
    // Whole items a window holds, its bytes a multiple of the alignment (so every window's
    // binding starts the same way past an aligned offset), with room to align down.
    let unit = align / gcd(item_bytes, align);
    let fit = (max_binding.saturating_sub(2 * align) / item_bytes / unit * unit).max(unit);
    let per = fit.min(u64::from(u32::MAX)) as u32;
    let count = total.div_ceil(per).max(1);
    (0..count).map(|w| (w * per, per.min(total - w * per))).collect()
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// Makes the buffers and bind groups of an output of `adaptive` into `dest` (`spacing_pipelines`
/// when the batch is a spacing one).
#[allow(clippy::too_many_arguments)]
pub(crate) fn output(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    pipelines: &AdaptivePipelines,
    spacing_pipelines: Option<&SpacingPipelines>,
    buffers: &BatchBuffers,
    adaptive: &AdaptiveBatch,
    dims: Dims,
    dest: &AdaptiveDestination,
) -> Result<AdaptiveOutput> {
    use wgpu::BufferUsages as U;
    let limits = device.limits();
    let storage_align = u64::from(limits.min_storage_buffer_offset_alignment);
    let uniform_align = u64::from(limits.min_uniform_buffer_offset_alignment);
    let max_binding = limits.max_storage_buffer_binding_size;
    let point_bytes = (dims.count() * 4) as u64;
    let index_count = u64::from(dest.capacity) + 2 * u64::from(adaptive.curves);
    let index_bytes = index_count * 4;
    check_buffer("line-strip indices", index_bytes, limits.max_buffer_size)?;
    let point_windows = windows(dest.capacity, point_bytes, storage_align, max_binding);
    let index_windows = windows(index_count.min(u64::from(u32::MAX)) as u32, 4, storage_align, max_binding);
    let buffer = |label, size: u64, usage| {
        device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: size.max(16).next_multiple_of(4),
            usage,
            mapped_at_creation: false,
        })
    };
    let indices = buffer("cardinal-tess adaptive indices", index_bytes, U::STORAGE | U::INDEX | U::COPY_SRC);
    let draw_args =
        buffer("cardinal-tess adaptive draw args", DRAW_ARGS_BUFFER_SIZE, U::STORAGE | U::INDIRECT | U::COPY_SRC);
    let status = buffer("cardinal-tess adaptive status", STATUS_BUFFER_SIZE, U::STORAGE | U::COPY_SRC);
    let dispatch_bytes = (adaptive.chunks.len() as u64 * 12).max(16);
    let dispatch_args = buffer("cardinal-tess adaptive dispatch args", dispatch_bytes, U::STORAGE | U::INDIRECT);
    let stride = 16u64.next_multiple_of(uniform_align);
    let slots = 1 + 2 * point_windows.len() + index_windows.len();
    let uniforms = buffer("cardinal-tess adaptive output params", slots as u64 * stride, U::UNIFORM | U::COPY_DST);
    let draw = AdaptiveDrawParams {
        segments: adaptive.segments,
        curves: adaptive.curves,
        capacity: dest.capacity,
        chunks: adaptive.chunks.len() as u32,
    };
    queue.write_buffer(&uniforms, 0, bytemuck::bytes_of(&draw));

    let offsets = (buffers.segment_points.get(), 0, (u64::from(adaptive.segments) + 1) * 4);
    let tables = buffers.tables.get();
    let range = |r: &Range<u64>| (tables, r.start, r.end - r.start);
    let status_entry = (&status, 0, STATUS_BUFFER_SIZE);
    let draw_entry = (&uniforms, 0, 16);
    let finish_group = bind_group(
        device,
        "cardinal-tess adaptive finish",
        &pipelines.draw_layout,
        &[draw_entry, offsets, range(&adaptive.curve_table), status_entry, (&draw_args, 0, DRAW_ARGS_BUFFER_SIZE)],
    );
    let dispatch_group = bind_group(
        device,
        "cardinal-tess adaptive dispatch args",
        &pipelines.draw_layout,
        &[draw_entry, offsets, range(&adaptive.chunk_groups), status_entry, (&dispatch_args, 0, dispatch_bytes)],
    );
    let count_group = bind_group(device, "cardinal-tess count", &pipelines.count_layout, &[offsets, status_entry]);

    // Each point window: its points binding (aligned down from its first point, up to its last
    // or the buffer's end) and its tangents binding (from 0), with their targets.
    let data = adaptive.spacing.as_ref().map(|s| (buffers.segment_points.get(), 0, s.data_bytes));
    let (mut evaluate_groups, mut spacing_groups) = (Vec::new(), Vec::new());
    for (w, &(first, len)) in point_windows.iter().enumerate() {
        let start = dest.offset + u64::from(first) * point_bytes;
        let bind = start - start % storage_align;
        let out_size = (start + u64::from(len) * point_bytes - bind).max(4).min(dest.buffer.size() - bind);
        let tangent_start = u64::from(first) * point_bytes;
        let float_offset = ((start - bind) / 4) as u32;
        let points_target = AdaptiveTarget { float_offset, capacity: len, first_point: first, _pad: 0 };
        let (points_slot, tangents_slot) = ((1 + 2 * w) as u64 * stride, (2 + 2 * w) as u64 * stride);
        queue.write_buffer(&uniforms, points_slot, bytemuck::bytes_of(&points_target));
        let tangents_target = AdaptiveTarget { float_offset: 0, ..points_target };
        queue.write_buffer(&uniforms, tangents_slot, bytemuck::bytes_of(&tangents_target));
        let targets = [
            Some((dest.buffer, bind, out_size, points_slot)),
            dest.tangents.map(|t| {
                let size = (u64::from(len) * point_bytes).max(4).min(t.size() - tangent_start.min(t.size()));
                (t, tangent_start, size, tangents_slot)
            }),
        ];
        let group = |table: (&wgpu::Buffer, u64, u64), label| {
            let targets = targets.iter().flatten();
            targets
                .map(|&(buffer, at, size, slot)| {
                    let entries = [table, (buffer, at, size), (&uniforms, slot, 16)];
                    bind_group(device, label, &pipelines.target_layout, &entries)
                })
                .collect::<Vec<_>>()
        };
        evaluate_groups.push(group(offsets, "cardinal-tess evaluate"));
        if let Some(data) = data {
            spacing_groups.push(group(data, "cardinal-tess spacing evaluate"));
        }
    }
    let index_slot_base = 1 + 2 * point_windows.len();
    let indices_groups = index_windows
        .iter()
        .enumerate()
        .map(|(j, &(first, len))| {
            let slot = (index_slot_base + j) as u64 * stride;
            let target = IndexTarget { capacity: dest.capacity, first_index: first, count: len, _pad: 0 };
            queue.write_buffer(&uniforms, slot, bytemuck::bytes_of(&target));
            let at = u64::from(first) * 4;
            let size = (u64::from(len) * 4).max(16).next_multiple_of(4).min(indices.size() - at);
            let entries = [offsets, (&indices, at, size), (&uniforms, slot, 16)];
            bind_group(device, "cardinal-tess adaptive indices", &pipelines.target_layout, &entries)
        })
        .collect();
    let spacing = match (&adaptive.spacing, spacing_pipelines) {
        (Some(s), Some(sp)) => {
            let data = (buffers.segment_points.get(), 0, s.data_bytes);
            let lengths_group =
                bind_group(device, "cardinal-tess spacing lengths", &pipelines.count_layout, &[data, status_entry]);
            let marks_groups = s
                .block_params
                .iter()
                .map(|&offset| {
                    let params = (buffers.params.get(), offset, size_of::<SpacingParams>() as u64);
                    let entries = [params, range(&adaptive.curve_table), data, status_entry];
                    bind_group(device, "cardinal-tess spacing marks", &sp.marks_layout, &entries)
                })
                .collect();
            Some(SpacingOutput { lengths_group, marks_groups, evaluate_groups: spacing_groups })
        }
        (None, _) => None,
        (Some(_), None) => return Err(Error::OutputMismatch("spacing pipelines missing")),
    };
    Ok(AdaptiveOutput {
        indices,
        draw_args,
        status,
        uniforms,
        finish_group,
        dispatch_args,
        dispatch_group,
        count_group,
        evaluate_groups,
        indices_groups,
        spacing,
    })
}

/// Records an adaptive batch's passes into `pass`: everything, or with `counts_only` the
/// status clear and the count pass (for the headless tessellator, which reads the counts back).
pub(crate) fn record(
    pass: &mut wgpu::ComputePass<'_>,
    pipelines: &AdaptivePipelines,
    spacing_pipelines: Option<&SpacingPipelines>,
    adaptive: &AdaptiveBatch,
    out: &AdaptiveOutput,
    dims: Dims,
    counts_only: bool,
) {
    record_counts(pass, pipelines, spacing_pipelines, adaptive, out, dims);
    if counts_only {
        return;
    }
    if adaptive.segments > 0 {
        record_scan(pass, pipelines, adaptive, out);
        for (w, points) in out.evaluate_groups.iter().enumerate() {
            let spacing_groups = out.spacing.as_ref().map(|s| s.evaluate_groups[w].as_slice());
            let groups = Groups { points, spacing: spacing_groups, u: None };
            let chunks = 0..adaptive.chunks.len();
            record_evaluate(pass, pipelines, spacing_pipelines, adaptive, out, groups, dims, chunks);
        }
        pass.set_pipeline(&pipelines.indices);
        for group in &out.indices_groups {
            pass.set_bind_group(1, group, &[]);
            blocked(pass, adaptive, out);
        }
    }
    pass.set_pipeline(&pipelines.finish);
    pass.set_bind_group(0, &out.finish_group, &[]);
    pass.dispatch_workgroups(1, 1, 1);
}

/// The status clear and every segment's count (tolerance mode's count pass, or spacing mode's
/// arc lengths, curve totals and marks), into `out`'s status.
fn record_counts(
    pass: &mut wgpu::ComputePass<'_>,
    pipelines: &AdaptivePipelines,
    spacing_pipelines: Option<&SpacingPipelines>,
    adaptive: &AdaptiveBatch,
    out: &AdaptiveOutput,
    dims: Dims,
) {
    pass.set_pipeline(&pipelines.clear_status);
    pass.set_bind_group(0, &out.finish_group, &[]);
    pass.dispatch_workgroups(1, 1, 1);
    if adaptive.segments == 0 {
        return;
    }
    // Spacing mode's own count passes (its output has them when its batch does).
    let spacing = out.spacing.as_ref().zip(spacing_pipelines).zip(adaptive.spacing.as_ref());
    if let Some(((so, sp), sb)) = spacing {
        pass.set_pipeline(sp.lengths(dims));
        pass.set_bind_group(1, &so.lengths_group, &[]);
        for chunk in &adaptive.chunks {
            if let Some((_, inputs)) = &chunk.spacing_inputs {
                pass.set_bind_group(0, inputs, &[]);
                pass.dispatch_workgroups(chunk.groups[0], chunk.groups[1], chunk.groups[2]);
            }
        }
        // Block after block, every curve's totals, then its marks (see gpu::points::spacing).
        let [x, y, z] = sb.marks_groups;
        for pipeline in [&sp.totals, &sp.marks] {
            pass.set_pipeline(pipeline);
            for group in &so.marks_groups {
                pass.set_bind_group(0, group, &[]);
                pass.dispatch_workgroups(x, y, z);
            }
        }
    } else {
        pass.set_pipeline(pipelines.count(dims));
        pass.set_bind_group(1, &out.count_group, &[]);
        for chunk in &adaptive.chunks {
            pass.set_bind_group(0, &chunk.inputs, &[]);
            pass.dispatch_workgroups(chunk.groups[0], chunk.groups[1], chunk.groups[2]);
        }
    }
}

/// The scan of the counts into offsets, then the blocked passes' dispatches from the largest
/// segment's points (in `out`'s status).
fn record_scan(
    pass: &mut wgpu::ComputePass<'_>,
    pipelines: &AdaptivePipelines,
    adaptive: &AdaptiveBatch,
    out: &AdaptiveOutput,
) {
    pass.set_pipeline(&pipelines.reduce_tiles);
    for (group, tiles) in &adaptive.scans {
        pass.set_bind_group(0, group, &[]);
        pass.dispatch_workgroups(*tiles, 1, 1);
    }
    pass.set_pipeline(&pipelines.scan_tile_sums);
    pass.set_bind_group(0, &adaptive.scans[0].0, &[]);
    pass.dispatch_workgroups(1, 1, 1);
    pass.set_pipeline(&pipelines.add_tile_sums);
    for (group, tiles) in &adaptive.scans {
        pass.set_bind_group(0, group, &[]);
        pass.dispatch_workgroups(*tiles, 1, 1);
    }
    pass.set_pipeline(&pipelines.dispatch_args);
    pass.set_bind_group(0, &out.dispatch_group, &[]);
    pass.dispatch_workgroups((adaptive.chunks.len() as u32).div_ceil(64), 1, 1);
}

/// Every chunk's blocked dispatch (evaluate or indices), its size from `out`'s dispatch args.
fn blocked(pass: &mut wgpu::ComputePass<'_>, adaptive: &AdaptiveBatch, out: &AdaptiveOutput) {
    blocked_chunks(pass, adaptive, out, 0..adaptive.chunks.len());
}

/// The blocked dispatch of `chunks` (their indices) only.
fn blocked_chunks(
    pass: &mut wgpu::ComputePass<'_>,
    adaptive: &AdaptiveBatch,
    out: &AdaptiveOutput,
    chunks: Range<usize>,
) {
    for k in chunks {
        pass.set_bind_group(0, &adaptive.chunks[k].inputs, &[]);
        pass.dispatch_workgroups_indirect(&out.dispatch_args, 12 * k as u64);
    }
}

/// Where the evaluate passes write: their group 1 for points, then tangents (tolerance mode's),
/// and spacing mode's when the batch is a spacing one (and its u, for the headless windows).
#[derive(Clone, Copy)]
struct Groups<'a> {
    points: &'a [wgpu::BindGroup],
    spacing: Option<&'a [wgpu::BindGroup]>,
    u: Option<&'a wgpu::BindGroup>,
}

/// The evaluate passes (points, then tangents) of `chunks` into `groups`, sized by `out`'s
/// dispatch args.
#[allow(clippy::too_many_arguments)]
fn record_evaluate(
    pass: &mut wgpu::ComputePass<'_>,
    pipelines: &AdaptivePipelines,
    spacing_pipelines: Option<&SpacingPipelines>,
    adaptive: &AdaptiveBatch,
    out: &AdaptiveOutput,
    groups: Groups<'_>,
    dims: Dims,
    chunks: Range<usize>,
) {
    match (groups.spacing, spacing_pipelines, adaptive.spacing.is_some()) {
        (Some(spacing_groups), Some(sp), true) => {
            let pipelines = (0..spacing_groups.len()).map(|tangents| sp.evaluate(dims, tangents == 1));
            let u = groups.u.map(|group| (sp.evaluate_u(dims), group));
            for (pipeline, group) in pipelines.zip(spacing_groups).chain(u) {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(1, group, &[]);
                for k in chunks.clone() {
                    if let Some((_, inputs)) = &adaptive.chunks[k].spacing_inputs {
                        pass.set_bind_group(0, inputs, &[]);
                        pass.dispatch_workgroups_indirect(&out.dispatch_args, 12 * k as u64);
                    }
                }
            }
        }
        _ => {
            for (tangents, group) in groups.points.iter().enumerate() {
                pass.set_pipeline(pipelines.evaluate(dims, tangents == 1));
                pass.set_bind_group(1, group, &[]);
                blocked_chunks(pass, adaptive, out, chunks.clone());
            }
        }
    }
}

/// A window of an adaptive batch's points for the headless tessellator: the evaluate passes'
/// group 1 over a buffer of its own (points `first_point..first_point + capacity` of the batch),
/// recorded after a driver output's counts, scan and dispatch args.
#[derive(Debug)]
pub(crate) struct AdaptiveWindow {
    points: Vec<wgpu::BindGroup>,
    spacing: Option<Vec<wgpu::BindGroup>>,
    /// Spacing mode: each point's u.
    u: Option<wgpu::BindGroup>,
}

/// Makes the window of `dest` (its buffer from offset 0, the tangents' too, and in spacing mode
/// `u`, a word a point), its target written into the driver's uniforms: queue writes land
/// between submits, so one driver serves every window of a batch in turn.
#[allow(clippy::too_many_arguments)]
pub(crate) fn window(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    pipelines: &AdaptivePipelines,
    buffers: &BatchBuffers,
    adaptive: &AdaptiveBatch,
    driver: &AdaptiveOutput,
    dims: Dims,
    dest: &AdaptiveDestination,
    u: Option<&wgpu::Buffer>,
    first_point: u32,
) -> Result<AdaptiveWindow> {
    let limits = device.limits();
    let stride = 16u64.next_multiple_of(u64::from(limits.min_uniform_buffer_offset_alignment));
    let bytes = (u64::from(dest.capacity) * (dims.count() * 4) as u64).max(4);
    check_binding("output", bytes, limits.max_storage_buffer_binding_size)?;
    let uniforms = &driver.uniforms;
    // Every output of the window starts at its binding's word 0.
    let target = AdaptiveTarget { float_offset: 0, capacity: dest.capacity, first_point, _pad: 0 };
    queue.write_buffer(uniforms, stride, bytemuck::bytes_of(&target));
    let group = |data: (&wgpu::Buffer, u64, u64), buffer: &wgpu::Buffer, bytes: u64, label| {
        let entries = [data, (buffer, 0, bytes.max(4).min(buffer.size())), (uniforms, stride, 16)];
        bind_group(device, label, &pipelines.target_layout, &entries)
    };
    let targets = || [Some(dest.buffer), dest.tangents].into_iter().flatten();
    let offsets = (buffers.segment_points.get(), 0, (u64::from(adaptive.segments) + 1) * 4);
    let points = targets().map(|b| group(offsets, b, bytes, "cardinal-tess evaluate window")).collect();
    let data = adaptive.spacing.as_ref().map(|s| (buffers.segment_points.get(), 0, s.data_bytes));
    let spacing =
        data.map(|data| targets().map(|b| group(data, b, bytes, "cardinal-tess spacing evaluate window")).collect());
    let u_bytes = u64::from(dest.capacity) * 4;
    let u = data.zip(u).map(|(data, b)| group(data, b, u_bytes, "cardinal-tess spacing u window"));
    Ok(AdaptiveWindow { points, spacing, u })
}

/// The headless tessellator's passes after a counts-only record with `driver`: with `scan`, the
/// scan and dispatch args first (once per batch), then the evaluate passes of `chunks` (those
/// whose points meet the window's) into `window`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn record_window(
    pass: &mut wgpu::ComputePass<'_>,
    pipelines: &AdaptivePipelines,
    spacing_pipelines: Option<&SpacingPipelines>,
    adaptive: &AdaptiveBatch,
    driver: &AdaptiveOutput,
    window: &AdaptiveWindow,
    dims: Dims,
    scan: bool,
    chunks: Range<usize>,
) {
    if adaptive.segments == 0 {
        return;
    }
    if scan {
        record_scan(pass, pipelines, adaptive, driver);
    }
    let groups = Groups { points: &window.points, spacing: window.spacing.as_deref(), u: window.u.as_ref() };
    record_evaluate(pass, pipelines, spacing_pipelines, adaptive, driver, groups, dims, chunks);
}

/// A buffer kept by adaptive batches (segment point counts, then offsets).
pub(crate) fn segment_points_buffer() -> GrowBuffer {
    use wgpu::BufferUsages as U;
    GrowBuffer::new("cardinal-tess segment points", U::STORAGE | U::COPY_SRC | U::COPY_DST)
}
