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
#[derive(Debug)]
pub struct GpuTessellator {
    context: GpuContext,
    pipelines: TessellatePipelines,
    max_chunk_bytes: u64,
    buffers: Option<ChunkBuffers>,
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
        Ok(GpuTessellator { context: context.clone(), pipelines, max_chunk_bytes, buffers: None })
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
        let layout = Layout::new(batch, options)?;
        let dims = batch.dims();
        let mut positions = vec![0.0f32; layout.point_count() * dims.count()];
        let mut tangents = options.tangents.then(|| vec![0.0f32; positions.len()]);
        if !layout.segments.is_empty() {
            self.context.check()?;
            let windows: Vec<f32> = layout::windows(batch);
            let chunks = plan_chunks(&layout.segments, dims.count(), options.samples, self.max_chunk_bytes);
            let device = self.context.device().clone();
            let result = scoped(&device, Probe::Always, || {
                for chunk in &chunks {
                    let out = Outputs { positions: &mut positions, tangents: tangents.as_deref_mut() };
                    self.run_chunk(chunk, dims, options, &windows, &layout.segments, out)?;
                }
                Ok(())
            });
            self.context.check()?;
            result?;
        }
        Ok(Tessellation::from_layout(dims, layout, positions, tangents))
    }

    /// Uploads one chunk, dispatches it, and copies its points (and tangents) into `out`.
    fn run_chunk(
        &mut self,
        chunk: &Chunk,
        dims: Dims,
        options: &TessellateOptions,
        windows: &[f32],
        records: &[SegmentRecord],
        out: Outputs<'_>,
    ) -> Result<()> {
        let d = dims.count();
        let out_bytes = (chunk.out.len() * d * 4) as u64;
        let needed = Sizes {
            points: (chunk.points.len() * d * 4) as u64,
            segments: (chunk.segments.len() * size_of::<SegmentRecord>()) as u64,
            output: out_bytes,
        };
        let GpuTessellator { context, pipelines, max_chunk_bytes, buffers } = self;
        let (device, queue) = (context.device(), context.queue());
        let direct = maps_outputs_directly(device, context.adapter_info());
        let buffers =
            ChunkBuffers::ensure(buffers, device, pipelines, needed, *max_chunk_bytes, options.tangents, direct);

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
            pass.set_pipeline(pipelines.tessellate(dims));
            pass.set_bind_group(0, &buffers.inputs, &[]);
            pass.set_bind_group(1, &buffers.output_group, &[]);
            pass.dispatch_workgroups(groups_x, groups_y, 1);
        }
        buffers.positions.copy_out(&mut encoder, out_bytes);
        if let (Some(tangents), true) = (&buffers.tangents, options.tangents) {
            tangents.copy_out(&mut encoder, out_bytes);
        }
        queue.submit([encoder.finish()]);

        let range = chunk.out.start * d..chunk.out.end * d;
        read_into(device, buffers.positions.readable(), out_bytes, &mut out.positions[range.clone()])?;
        if let (Some(tangents), Some(dst)) = (&buffers.tangents, out.tangents) {
            read_into(device, tangents.readable(), out_bytes, &mut dst[range])?;
        }
        Ok(())
    }
}

/// Where a batch's results go on the host.
struct Outputs<'a> {
    positions: &'a mut [f32],
    tangents: Option<&'a mut [f32]>,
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
    /// The buffers in `slot`, remade (doubling, up to `max` bytes) when smaller than `needed`.
    fn ensure<'a>(
        slot: &'a mut Option<ChunkBuffers>,
        device: &wgpu::Device,
        pipelines: &TessellatePipelines,
        needed: Sizes,
        max: u64,
        tangents: bool,
        direct: bool,
    ) -> &'a ChunkBuffers {
        let old = slot.as_ref().map(|b| b.capacity);
        if slot.as_ref().is_some_and(|b| !b.capacity.holds(&needed) || (tangents && b.tangents.is_none())) {
            // Free the old buffers before making the new ones.
            *slot = None;
        }
        slot.get_or_insert_with(|| {
            ChunkBuffers::new(device, pipelines, Sizes::grown(old, needed, max), tangents, direct)
        })
    }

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
