//! Tessellating a whole batch on the GPU and reading it back, chunk by chunk, with buffers
//! that are kept and reused between calls.

use crate::error::{Error, Result};
use crate::gpu::chunks::{Chunk, plan_chunks};
use crate::gpu::context::GpuContext;
use crate::gpu::errors::{Probe, scoped};
use crate::gpu::pipeline::{TessellatePipelines, bind_group};
use crate::gpu::readback::map_and_wait;
use crate::gpu_types::{OutputParams, Params, SegmentRecord};
use crate::layout::{self, Layout};
use crate::output::Tessellation;
use crate::spline::{CurveBatch, Dims, TessellateOptions};

/// Runs batches on one device and returns their points in host memory.
///
/// Work larger than one storage binding or one dispatch is split into chunks of whole segments.
/// [`start`](Self::start) and [`finish`](Self::finish) split one batch's work in two, so that a
/// stream of batches keeps the GPU busy: start the next batch (its upload and dispatch) before
/// finishing the previous one (waiting for it and copying its points out).
#[derive(Debug)]
pub struct GpuTessellator {
    context: GpuContext,
    pipelines: TessellatePipelines,
    max_chunk_bytes: u64,
    /// Buffer sets not in use, kept for the next chunks (at most [`POOL`]).
    pool: Vec<ChunkBuffers>,
}

/// Buffer sets kept between calls: one being read back while the next is computed.
const POOL: usize = 2;

/// A batch whose last chunk is still on the GPU; [`GpuTessellator::finish`] reads it back.
#[must_use = "a started batch gives its points only through GpuTessellator::finish"]
#[derive(Debug)]
pub struct Pending {
    dims: Dims,
    layout: Layout,
    positions: Vec<f32>,
    tangents: Option<Vec<f32>>,
    in_flight: Option<InFlight>,
}

/// A chunk submitted to the queue: its buffers and where its points go.
#[derive(Debug)]
struct InFlight {
    buffers: ChunkBuffers,
    /// Output floats of the chunk in the batch's positions (and tangents).
    range: std::ops::Range<usize>,
    bytes: u64,
}

/// Buffers sized for the largest chunk seen so far, with the bind group over them.
#[derive(Debug)]
struct ChunkBuffers {
    capacity: Sizes,
    params: wgpu::Buffer,
    points: wgpu::Buffer,
    segments: wgpu::Buffer,
    positions: ReadableOutput,
    /// Made only for batches that ask for tangents.
    tangents: Option<ReadableOutput>,
    inputs: wgpu::BindGroup,
    /// The output bound whole, its points starting at f32 0.
    output_group: wgpu::BindGroup,
}

impl GpuTessellator {
    /// Compiles the pipelines on the context's device.
    pub fn new(context: &GpuContext) -> Result<Self> {
        context.check()?;
        let pipelines = TessellatePipelines::new(context.device())?;
        let limits = context.device().limits();
        let max_chunk_bytes = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
        Ok(GpuTessellator { context: context.clone(), pipelines, max_chunk_bytes, pool: Vec::new() })
    }

    /// Caps each chunk's buffers at `bytes` (below the device's binding limit), to bound GPU memory.
    pub fn with_max_chunk_bytes(mut self, bytes: u64) -> Self {
        self.max_chunk_bytes = self.max_chunk_bytes.min(bytes.max(4));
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
        let layout = Layout::new(batch, options)?;
        let dims = batch.dims();
        let mut positions = vec![0.0f32; layout.point_count() * dims.count()];
        let mut tangents = options.tangents.then(|| vec![0.0f32; positions.len()]);
        let mut in_flight = None;
        if !layout.segments.is_empty() {
            self.context.check()?;
            let windows: Vec<f32> = layout::windows(batch);
            let chunks = plan_chunks(&layout.segments, dims.count(), options.samples, self.max_chunk_bytes);
            let device = self.context.device().clone();
            let result = scoped(&device, Probe::Always, || {
                for chunk in &chunks {
                    let next = self.submit_chunk(chunk, dims, options, &windows, &layout.segments);
                    if let Some(done) = in_flight.replace(next) {
                        self.read_back(done, &mut positions, tangents.as_deref_mut())?;
                    }
                }
                Ok(())
            });
            self.context.check()?;
            result?;
        }
        Ok(Pending { dims, layout, positions, tangents, in_flight })
    }

    /// Waits for a started batch and reads its points back.
    pub fn finish(&mut self, mut pending: Pending) -> Result<Tessellation> {
        if let Some(done) = pending.in_flight.take() {
            let device = self.context.device().clone();
            let (positions, tangents) = (&mut pending.positions, pending.tangents.as_deref_mut());
            let result = scoped(&device, Probe::Always, || self.read_back(done, positions, tangents));
            self.context.check()?;
            result?;
        }
        Ok(Tessellation::from_layout(pending.dims, pending.layout, pending.positions, pending.tangents))
    }

    /// Uploads one chunk into a free buffer set, dispatches it and submits, without waiting.
    fn submit_chunk(
        &mut self,
        chunk: &Chunk,
        dims: Dims,
        options: &TessellateOptions,
        windows: &[f32],
        records: &[SegmentRecord],
    ) -> InFlight {
        let d = dims.count();
        let out_bytes = (chunk.out.len() * d * 4) as u64;
        let needed = Sizes {
            points: (chunk.points.len() * d * 4) as u64,
            segments: (chunk.segments.len() * size_of::<SegmentRecord>()) as u64,
            output: out_bytes,
        };
        let buffers = self.take_buffers(needed, options.tangents);
        let (device, queue) = (self.context.device(), self.context.queue());

        let (params, [groups_x, groups_y]) = chunk.dispatch(options);
        queue.write_buffer(&buffers.params, 0, bytemuck::bytes_of(&params));
        queue.write_buffer(
            &buffers.points,
            0,
            bytemuck::cast_slice(&windows[chunk.points.start * d..chunk.points.end * d]),
        );
        queue.write_buffer(&buffers.segments, 0, bytemuck::cast_slice(&records[chunk.segments.clone()]));

        let mut encoder = device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("cardinal-tess headless encoder") });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("cardinal-tess tessellate pass"),
                timestamp_writes: None,
            });
            pass.set_pipeline(self.pipelines.tessellate(dims));
            pass.set_bind_group(0, &buffers.inputs, &[]);
            pass.set_bind_group(1, &buffers.output_group, &[]);
            pass.dispatch_workgroups(groups_x, groups_y, 1);
        }
        buffers.positions.copy_out(&mut encoder, out_bytes);
        if let (Some(tangents), true) = (&buffers.tangents, options.tangents) {
            tangents.copy_out(&mut encoder, out_bytes);
        }
        queue.submit([encoder.finish()]);
        InFlight { buffers, range: chunk.out.start * d..chunk.out.end * d, bytes: out_bytes }
    }

    /// Waits for a submitted chunk, copies its points into the batch's, and keeps its buffers.
    fn read_back(&mut self, done: InFlight, positions: &mut [f32], tangents: Option<&mut [f32]>) -> Result<()> {
        let device = self.context.device();
        let InFlight { buffers, range, bytes } = done;
        read_into(device, buffers.positions.readable(), bytes, &mut positions[range.clone()])?;
        if let (Some(readable), Some(dst)) = (&buffers.tangents, tangents) {
            read_into(device, readable.readable(), bytes, &mut dst[range])?;
        }
        if self.pool.len() < POOL {
            self.pool.push(buffers);
        }
        Ok(())
    }

    /// A buffer set that holds `needed`: a kept one when one fits, else a new one grown from a
    /// kept one (which is dropped first, to free its memory).
    fn take_buffers(&mut self, needed: Sizes, tangents: bool) -> ChunkBuffers {
        let fits = |b: &ChunkBuffers| b.capacity.holds(&needed) && (!tangents || b.tangents.is_some());
        if let Some(i) = self.pool.iter().position(fits) {
            return self.pool.swap_remove(i);
        }
        let old = self.pool.pop().map(|b| b.capacity);
        let device = self.context.device();
        let direct = maps_outputs_directly(device, self.context.adapter_info());
        let sizes = Sizes::grown(old, needed, self.max_chunk_bytes);
        ChunkBuffers::new(device, &self.pipelines, sizes, tangents, direct)
    }
}

/// Maps the first `bytes` of `readback`, copies them into `dst` and unmaps.
fn read_into(device: &wgpu::Device, readback: &wgpu::Buffer, bytes: u64, dst: &mut [f32]) -> Result<()> {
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
            encoder.copy_buffer_to_buffer(&self.output, 0, staging, 0, bytes);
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

/// A binding of all of `b`.
fn whole(b: &wgpu::Buffer) -> (&wgpu::Buffer, u64, u64) {
    (b, 0, b.size())
}

/// Bytes of each buffer: sized apart, since the output is many times the inputs.
#[derive(Clone, Copy, Debug)]
struct Sizes {
    points: u64,
    segments: u64,
    output: u64,
}

impl Sizes {
    fn holds(&self, needed: &Sizes) -> bool {
        self.points >= needed.points && self.segments >= needed.segments && self.output >= needed.output
    }

    /// Each size grown to hold `needed` with a quarter to spare (up to `max`), so that chunks of
    /// about one size rarely remake buffers and memory stays close to what a chunk uses.
    fn grown(old: Option<Sizes>, needed: Sizes, max: u64) -> Sizes {
        let grow = |old: u64, needed: u64| {
            if old >= needed { old } else { (needed + needed / 4).next_multiple_of(256).min(max).max(needed).max(4) }
        };
        let old = old.unwrap_or(Sizes { points: 0, segments: 0, output: 0 });
        Sizes {
            points: grow(old.points, needed.points),
            segments: grow(old.segments, needed.segments),
            output: grow(old.output, needed.output),
        }
    }
}

impl ChunkBuffers {
    fn new(
        device: &wgpu::Device,
        pipelines: &TessellatePipelines,
        capacity: Sizes,
        tangents: bool,
        direct: bool,
    ) -> Self {
        let buffer = |label, size, usage| {
            device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size, usage, mapped_at_creation: false })
        };
        use wgpu::BufferUsages as U;
        let params = buffer("cardinal-tess params", size_of::<Params>() as u64, U::UNIFORM | U::COPY_DST);
        let points = buffer("cardinal-tess points", capacity.points, U::STORAGE | U::COPY_DST);
        let segments = buffer("cardinal-tess segments", capacity.segments, U::STORAGE | U::COPY_DST);
        let positions = ReadableOutput::new(device, "cardinal-tess output", capacity.output, direct);
        // Zero-filled by wgpu: float_offset 0, the chunk's points start the binding.
        let output_params = buffer("cardinal-tess output params", size_of::<OutputParams>() as u64, U::UNIFORM);
        let tangents = tangents.then(|| ReadableOutput::new(device, "cardinal-tess tangents", capacity.output, direct));
        let tangent_binding = whole(tangents.as_ref().map_or(&pipelines.no_tangents, |t| &t.output));
        let inputs = bind_group(
            device,
            "cardinal-tess inputs",
            &pipelines.inputs_layout,
            &[whole(&params), whole(&points), whole(&segments)],
        );
        let output_group = bind_group(
            device,
            "cardinal-tess output",
            &pipelines.output_layout,
            &[whole(&positions.output), whole(&output_params), tangent_binding],
        );
        ChunkBuffers { capacity, params, points, segments, positions, tangents, inputs, output_group }
    }
}
