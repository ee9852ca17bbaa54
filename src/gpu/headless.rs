//! Tessellating a whole batch on the GPU and reading it back, chunk by chunk: a client of the
//! [`Tessellator`] engine (upload, record, copy out, submit) with buffers kept between calls.

use crate::cpu::SpacingCarry;
use crate::cpu::spacing::{LongSum, MAX_SPACING_POINTS, TwoFloat};
use crate::error::{Error, Result};
use crate::gpu::device::context::GpuContext;
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::device::readback::map_and_wait;
use crate::gpu::points::output::GpuOutput;
use crate::gpu::points::prepared::PreparedBatch;
use crate::gpu::tessellator::{Counted, Target, Tessellator, Upload};
use crate::layout::Layout;
use crate::output::Tessellation;
use crate::spline::{CurveBatch, Dims, TessellateOptions};

/// Runs batches on one device and returns their points in host memory.
///
/// Work larger than one storage binding or one dispatch is split into chunks (see
/// [`with_max_chunk_bytes`](Self::with_max_chunk_bytes)); each chunk is read back while the
/// next one runs. [`start`](Self::start) and [`finish`](Self::finish) split one batch's work in
/// two, so that a stream of batches keeps the GPU busy: start the next batch (its upload and
/// dispatch) before finishing the previous one (waiting for it and copying its points out).
///
/// Tolerance and spacing mode run the engine's passes as embedding does: the counts (tolerance
/// mode's count pass, or spacing mode's arc lengths and marks), read back for the layout; then
/// the scan and evaluate passes window by window, each window read back while the next runs.
///
/// GPU memory: the batch's inputs (window points and records, a fraction of its output) plus
/// readback buffers of about a chunk each (grown a quarter past the largest chunk and kept): two
/// in flight, a third while a started batch waits for `finish`, whatever the batch's size.
#[derive(Debug)]
pub struct GpuTessellator {
    context: GpuContext,
    engine: Tessellator,
    /// The engine's batch, reused by every call (its buffers grow and are kept).
    prepared: PreparedBatch,
    /// Tolerance and spacing mode run on this adaptive batch of the engine.
    adaptive: PreparedBatch,
    /// Readback buffers not in use, kept for the next chunks (at most [`POOL`]).
    pool: Vec<Readback>,
    /// The cap of [`GpuTessellator::with_max_chunk_bytes`] (`u64::MAX`: the device's limits).
    max_chunk_bytes: u64,
}

/// Readback buffer sets kept between calls: one being read back while the next is computed.
const POOL: usize = 2;

/// A batch whose last chunk is still on the GPU; [`GpuTessellator::finish`] reads it back.
#[must_use = "a started batch gives its points only through GpuTessellator::finish"]
#[derive(Debug)]
pub struct Pending {
    dims: Dims,
    layout: Layout,
    positions: Vec<f32>,
    tangents: Option<Vec<f32>>,
    /// Spacing mode: every point's u.
    point_u: Option<Vec<f32>>,
    in_flight: Option<InFlight>,
}

/// A chunk submitted to the queue: its readback buffers and where its points go.
#[derive(Debug)]
struct InFlight {
    readback: Readback,
    /// Output floats of the chunk in the batch's positions (and tangents).
    range: std::ops::Range<usize>,
    /// Its points (spacing mode's u; empty without).
    points: std::ops::Range<usize>,
}

/// What a readback set holds besides the positions.
#[derive(Clone, Copy, Debug)]
struct Outputs {
    tangents: bool,
    /// Spacing mode's u of every point.
    u: bool,
    /// Coordinates a point (the u buffer holds a word for each point's `dims`).
    dims: usize,
}

impl GpuTessellator {
    /// Compiles the pipelines on the context's device.
    pub fn new(context: &GpuContext) -> Result<Self> {
        context.check()?;
        let engine = Tessellator::new(context.device())?;
        let (prepared, adaptive) = (engine.empty_batch(), engine.empty_batch());
        Ok(GpuTessellator {
            context: context.clone(),
            engine,
            prepared,
            adaptive,
            pool: Vec::new(),
            max_chunk_bytes: u64::MAX,
        })
    }

    /// Caps each chunk's bindings (output, window points, tables) at about `bytes`, below the
    /// device's binding limit, to bound GPU memory: as [`Tessellator::with_max_chunk_bytes`].
    pub fn with_max_chunk_bytes(mut self, bytes: u64) -> Self {
        self.engine = self.engine.with_max_chunk_bytes(bytes);
        self.prepared = self.engine.empty_batch();
        self.adaptive = self.engine.empty_batch();
        self.max_chunk_bytes = bytes.max(4);
        self
    }

    /// The context this tessellator runs on.
    pub fn context(&self) -> &GpuContext {
        &self.context
    }

    /// Tessellates `batch` on the GPU; validation, out-of-memory and device loss come back as errors.
    pub fn tessellate(&mut self, batch: &CurveBatch, options: &TessellateOptions) -> Result<Tessellation> {
        let pending = self.start(batch, options)?;
        self.finish(pending)
    }

    /// Uploads `batch` and submits its work, returning before its last chunk is done. Chunks
    /// before the last are read back here, each while the next one runs.
    pub fn start(&mut self, batch: &CurveBatch, options: &TessellateOptions) -> Result<Pending> {
        options.validate()?;
        if options.spacing.is_some() {
            return self.start_spacing_piece(batch, options, None).map(|(pending, _)| pending);
        }
        if options.tolerance.is_some() && !batch.is_empty() {
            return self.start_adaptive(batch, options, None).map(|(pending, _)| pending);
        }
        let layout = Layout::new(batch, options)?;
        let dims = batch.dims();
        let mut positions = vec![0.0f32; layout.point_count() * dims.count()];
        let mut tangents = options.tangents.then(|| vec![0.0f32; positions.len()]);
        let mut in_flight = None;
        if !layout.segments().is_empty() {
            self.context.check()?;
            let device = self.context.device().clone();
            let result = scoped(&device, Probe::Always, || {
                let upload = Upload { batch, options, layout: &layout, drawable: false };
                let (device, queue) = (self.context.device(), self.context.queue());
                self.engine.upload(device, queue, &mut self.prepared, &upload)?;
                for chunk in 0..self.prepared.chunk_count() {
                    let next = self.submit_chunk(chunk, dims, options.tangents)?;
                    if let Some(done) = in_flight.replace(next) {
                        self.read_back(done, (&mut positions, tangents.as_deref_mut(), None))?;
                    }
                }
                Ok(())
            });
            self.context.check()?;
            result?;
        }
        Ok(Pending { dims, layout, positions, tangents, point_u: None, in_flight })
    }

    /// Spacing mode for a piece of a long curve: as [`start`](Self::start), with the batch's
    /// first curve starting at the arc length `start` where the piece before it ended; also
    /// returns the carry at the end of its last curve. As
    /// [`cpu::tessellate_spacing_piece`](crate::cpu::tessellate_spacing_piece) on the CPU, whose
    /// points and carries it gives bit for bit.
    pub fn start_spacing_piece(
        &mut self,
        batch: &CurveBatch,
        options: &TessellateOptions,
        start: Option<SpacingCarry>,
    ) -> Result<(Pending, SpacingCarry)> {
        options.validate()?;
        if options.spacing.is_none() {
            return Err(Error::InvalidSpacing(f32::NAN));
        }
        if batch.is_empty() {
            let layout = Layout::with_counts(batch, 1, Some(Vec::new()), 0)?;
            let (dims, point_u) = (batch.dims(), Some(Vec::new()));
            let tangents = options.tangents.then(Vec::new);
            let pending = Pending { dims, layout, positions: Vec::new(), tangents, point_u, in_flight: None };
            return Ok((pending, SpacingCarry(TwoFloat::ZERO)));
        }
        let (pending, end) = self.start_adaptive(batch, options, start.map(|s| s.0))?;
        Ok((pending, SpacingCarry(end)))
    }

    /// Tolerance or spacing mode on the engine's adaptive batch (kept in `adaptive`): its counts
    /// (tolerance mode's count pass, or spacing mode's arc lengths and marks, curve 0 from
    /// `start`), read back (the layout needs each segment's count: a few bytes a segment), then
    /// its scan and evaluate passes window by window into readback buffers, each window read back
    /// while the next one runs. Also returns spacing mode's arc length at the last curve's end.
    fn start_adaptive(
        &mut self,
        batch: &CurveBatch,
        options: &TessellateOptions,
        start: Option<TwoFloat>,
    ) -> Result<(Pending, TwoFloat)> {
        self.context.check()?;
        let (device, queue) = (self.context.device().clone(), self.context.queue().clone());
        let counted = scoped(&device, Probe::Always, || {
            self.engine.update(&device, &queue, &mut self.adaptive, batch, options)?;
            if options.spacing.is_some() {
                self.engine.set_spacing_start(&queue, &self.adaptive, options, start.unwrap_or(TwoFloat::ZERO))?;
            }
            self.engine.read_counts(&device, &queue, &self.adaptive)
        });
        self.context.check()?;
        let Counted { driver, counts, clamped, refused, end } = counted?;
        let layout = match options.spacing {
            Some(spacing) => {
                if let Some(curve) = refused {
                    return Err(Error::TooManySpacingPoints { curve, spacing, max: MAX_SPACING_POINTS });
                }
                Layout::with_counts(batch, 1, Some(counts), 0)?
            }
            None => Layout::with_counts(batch, options.samples, Some(counts), clamped)?,
        };
        let dims = batch.dims();
        let d = dims.count();
        let total = layout.point_count();
        let mut positions = vec![0.0f32; total * d];
        let mut tangents = options.tangents.then(|| vec![0.0f32; positions.len()]);
        let mut point_u = options.spacing.map(|_| vec![0.0f32; total]);
        let mut in_flight = None;
        if total > 0 {
            // Each adaptive chunk's first output point (and the total): a window evaluates the
            // chunks whose points meet it.
            let mut chunk_points: Vec<usize> = self
                .engine
                .adaptive_chunk_segments(&self.adaptive)
                .iter()
                .map(|s| layout.segments().get(s.start).map_or(total, |r| r.out_offset as usize))
                .collect();
            chunk_points.push(total);
            let windows = windows(&layout, self.window_points(d));
            let outputs = Outputs { tangents: options.tangents, u: point_u.is_some(), dims: d };
            let result = scoped(&device, Probe::Always, || {
                for (k, points) in windows.into_iter().enumerate() {
                    // Chunks c with chunk_points[c] < points.end and chunk_points[c + 1] > points.start.
                    let from = chunk_points.partition_point(|&p| p <= points.start).saturating_sub(1);
                    let to = chunk_points.partition_point(|&p| p < points.end).min(chunk_points.len() - 1);
                    let next = self.submit_window(&driver, points, d, outputs, k == 0, from..to)?;
                    if let Some(done) = in_flight.replace(next) {
                        let into = (&mut positions[..], tangents.as_deref_mut(), point_u.as_deref_mut());
                        self.read_back(done, into)?;
                    }
                }
                Ok(())
            });
            self.context.check()?;
            result?;
        }
        Ok((Pending { dims, layout, positions, tangents, point_u, in_flight }, end))
    }

    /// Points of `d` coordinates a readback window holds at most (or one segment's): within the device's binding and buffer
    /// limits and the chunk cap, as the engine's chunks are.
    fn window_points(&self, d: usize) -> usize {
        let limits = self.context.device().limits();
        let max_binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
        // Room for the readback set's growth past the window (a quarter, rounded to 256 bytes).
        let bytes = (max_binding / 5 * 4).saturating_sub(256).min(self.max_chunk_bytes);
        ((bytes / (d as u64 * 4)) as usize).max(1)
    }

    /// Records the evaluate passes of `points` of the adaptive batch into a free readback set
    /// (with `scan`, the scan first; `chunks`, the adaptive chunks whose points meet them), copies
    /// them out and submits, without waiting.
    fn submit_window(
        &mut self,
        driver: &GpuOutput,
        points: std::ops::Range<usize>,
        d: usize,
        outputs: Outputs,
        scan: bool,
        chunks: std::ops::Range<usize>,
    ) -> Result<InFlight> {
        let bytes = (points.len() * d * 4) as u64;
        let readback = self.take_readback(bytes.next_multiple_of(16), outputs);
        let (device, queue) = (self.context.device(), self.context.queue());
        let tangent_buffer = readback.tangents.as_ref().filter(|_| outputs.tangents).map(|t| &t.output);
        let u_buffer = readback.u.as_ref().filter(|_| outputs.u).map(|u| &u.output);
        let (first, count) = (points.start as u32, points.len() as u32);
        let window = self.engine.adaptive_window(
            device,
            queue,
            &self.adaptive,
            driver,
            &readback.positions.output,
            (tangent_buffer, u_buffer),
            first,
            count,
        )?;
        let mut encoder = device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("cardinal-tess headless encoder") });
        self.engine.record_window(&mut encoder, &self.adaptive, driver, &window, scan, chunks)?;
        readback.positions.copy_out(&mut encoder, bytes);
        if let (Some(t), true) = (&readback.tangents, outputs.tangents) {
            t.copy_out(&mut encoder, bytes);
        }
        if let (Some(u), true) = (&readback.u, outputs.u) {
            u.copy_out(&mut encoder, points.len() as u64 * 4);
        }
        queue.submit([encoder.finish()]);
        let range = points.start * d..points.end * d;
        let points = if outputs.u { points } else { 0..0 };
        Ok(InFlight { readback: Readback { bytes, ..readback }, range, points })
    }

    /// Waits for a started batch and reads its points back.
    pub fn finish(&mut self, mut pending: Pending) -> Result<Tessellation> {
        if let Some(done) = pending.in_flight.take() {
            let device = self.context.device().clone();
            let into = (&mut pending.positions[..], pending.tangents.as_deref_mut(), pending.point_u.as_deref_mut());
            let result = scoped(&device, Probe::Always, || self.read_back(done, into));
            self.context.check()?;
            result?;
        }
        let tessellation = Tessellation::from_layout(pending.dims, pending.layout, pending.positions, pending.tangents);
        Ok(tessellation.with_point_u(pending.point_u))
    }

    /// Records chunk `index` of the prepared batch into a free readback set, copies it out and
    /// submits, without waiting.
    fn submit_chunk(&mut self, index: usize, dims: Dims, tangents: bool) -> Result<InFlight> {
        let out = self.prepared.ready().map(|r| r.chunks[index].chunk.out.clone()).unwrap_or_default();
        let d = dims.count();
        let bytes = (out.len() * d * 4) as u64;
        let readback = self.take_readback(bytes.next_multiple_of(16), Outputs { tangents, u: false, dims: d });
        let (device, queue) = (self.context.device(), self.context.queue());
        let target = Target {
            buffer: &readback.positions.output,
            offset: 0,
            tangents: readback.tangents.as_ref().filter(|_| tangents).map(|t| &t.output),
        };
        let output = self.engine.bind_output(device, queue, &self.prepared, index..index + 1, &target)?;
        let mut encoder = device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("cardinal-tess headless encoder") });
        self.engine.record(&mut encoder, &self.prepared, &output)?;
        readback.positions.copy_out(&mut encoder, bytes);
        if let (Some(t), true) = (&readback.tangents, tangents) {
            t.copy_out(&mut encoder, bytes);
        }
        queue.submit([encoder.finish()]);
        Ok(InFlight { readback: Readback { bytes, ..readback }, range: out.start * d..out.end * d, points: 0..0 })
    }

    /// Waits for a submitted chunk, copies its points into the batch's (positions, tangents,
    /// spacing mode's u), and keeps its buffers.
    fn read_back(
        &mut self,
        done: InFlight,
        (positions, tangents, u): (&mut [f32], Option<&mut [f32]>, Option<&mut [f32]>),
    ) -> Result<()> {
        let device = self.context.device();
        let InFlight { readback, range, points } = done;
        read_into(device, readback.positions.readable(), readback.bytes, &mut positions[range.clone()])?;
        if let (Some(readable), Some(dst)) = (&readback.tangents, tangents) {
            read_into(device, readable.readable(), readback.bytes, &mut dst[range])?;
        }
        if let (Some(readable), Some(dst), false) = (&readback.u, u, points.is_empty()) {
            read_into(device, readable.readable(), points.len() as u64 * 4, &mut dst[points])?;
        }
        if self.pool.len() < POOL {
            self.pool.push(readback);
        }
        Ok(())
    }

    /// A readback set of at least `capacity` bytes with `outputs`: a kept one when one fits,
    /// else a new one grown a quarter past it (a kept one is dropped first, to free its memory).
    fn take_readback(&mut self, capacity: u64, outputs: Outputs) -> Readback {
        // A word a point: the positions' bytes over the dimension.
        let u_bytes = |capacity: u64| (capacity / outputs.dims as u64).next_multiple_of(256);
        let fits = |r: &Readback| {
            r.capacity >= capacity
                && (!outputs.tangents || r.tangents.is_some())
                && (!outputs.u || r.u.as_ref().is_some_and(|u| u.output.size() >= u_bytes(capacity)))
        };
        if let Some(i) = self.pool.iter().position(fits) {
            return self.pool.swap_remove(i);
        }
        let old = self.pool.pop().map_or(0, |r| r.capacity);
        let capacity = old.max((capacity + capacity / 4).next_multiple_of(256));
        let device = self.context.device();
        let direct = maps_outputs_directly(device, self.context.adapter_info());
        let output =
            |wanted: bool, label, capacity| wanted.then(|| ReadableOutput::new(device, label, capacity, direct));
        let u_capacity = u_bytes(capacity);
        Readback {
            capacity,
            bytes: 0,
            positions: ReadableOutput::new(device, "cardinal-tess output", capacity, direct),
            tangents: output(outputs.tangents, "cardinal-tess tangents", capacity),
            u: output(outputs.u, "cardinal-tess point u", u_capacity),
        }
    }
}

/// The batch's points cut into windows of whole segments, each of at most `cap` points or one
/// segment (as the engine's chunks are cut).
fn windows(layout: &Layout, cap: usize) -> Vec<std::ops::Range<usize>> {
    let mut windows = Vec::new();
    let mut start = 0;
    for record in layout.segments() {
        let (first, end) = (record.out_offset as usize, (record.out_offset + record.count) as usize);
        if end - start > cap && first > start {
            windows.push(start..first);
            start = first;
        }
    }
    if layout.point_count() > start {
        windows.push(start..layout.point_count());
    }
    windows
}

/// Output buffers the host reads: the points and, when asked for, the tangents.
#[derive(Debug)]
struct Readback {
    capacity: u64,
    /// Bytes of the chunk last submitted into it.
    bytes: u64,
    positions: ReadableOutput,
    tangents: Option<ReadableOutput>,
    /// Spacing mode's u (a word a point: the positions' capacity over the dimension).
    u: Option<ReadableOutput>,
}

/// Maps the first `bytes` of `readback`, copies them into `dst` and unmaps.
fn read_into(device: &wgpu::Device, readback: &wgpu::Buffer, bytes: u64, dst: &mut [f32]) -> Result<()> {
    if bytes == 0 {
        return Ok(());
    }
    let slice = readback.slice(..bytes);
    map_and_wait(device, &slice)?;
    {
        let view = slice.get_mapped_range().map_err(|e| Error::Readback(e.to_string()))?;
        dst.copy_from_slice(bytemuck::cast_slice(&view));
    }
    readback.unmap();
    Ok(())
}

/// An output the shader writes and the host reads: mapped directly where the device has
/// MAPPABLE_PRIMARY_BUFFERS and shares memory with the host, else through a staging copy.
#[derive(Debug)]
struct ReadableOutput {
    output: wgpu::Buffer,
    staging: Option<wgpu::Buffer>,
}

impl ReadableOutput {
    fn new(device: &wgpu::Device, label: &'static str, capacity: u64, direct: bool) -> Self {
        use wgpu::BufferUsages as U;
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: capacity,
                usage,
                mapped_at_creation: false,
            })
        };
        if direct {
            ReadableOutput { output: buffer(label, U::STORAGE | U::MAP_READ), staging: None }
        } else {
            let staging = buffer("cardinal-tess readback", U::MAP_READ | U::COPY_DST);
            ReadableOutput { output: buffer(label, U::STORAGE | U::COPY_SRC), staging: Some(staging) }
        }
    }

    /// Records the staging copy, if there is one.
    fn copy_out(&self, encoder: &mut wgpu::CommandEncoder, bytes: u64) {
        if let Some(staging) = &self.staging {
            encoder.copy_buffer_to_buffer(&self.output, 0, staging, 0, bytes.next_multiple_of(4));
        }
    }

    /// The buffer to map.
    fn readable(&self) -> &wgpu::Buffer {
        self.staging.as_ref().unwrap_or(&self.output)
    }
}

/// Whether outputs can be mapped directly: the feature, on memory the host shares.
fn maps_outputs_directly(device: &wgpu::Device, info: &wgpu::AdapterInfo) -> bool {
    device.features().contains(wgpu::Features::MAPPABLE_PRIMARY_BUFFERS)
        && matches!(info.device_type, wgpu::DeviceType::Cpu | wgpu::DeviceType::IntegratedGpu)
}
