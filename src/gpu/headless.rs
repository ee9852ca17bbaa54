//! Tessellating a whole batch on the GPU and reading it back, chunk by chunk, with buffers
//! that are kept and reused between calls.

use std::sync::mpsc;

use crate::error::{Error, Result};
use crate::gpu::chunks::{Chunk, plan_chunks};
use crate::gpu::context::GpuContext;
use crate::gpu::errors::scoped;
use crate::gpu::pipeline::TessellatePipelines;
use crate::gpu_types::{Params, SAMPLES_PER_INVOCATION, SegmentRecord, WORKGROUP_SIZE};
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
    capacity: u64,
    params: wgpu::Buffer,
    points: wgpu::Buffer,
    segments: wgpu::Buffer,
    output: wgpu::Buffer,
    readback: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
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
        if !layout.segments.is_empty() {
            self.context.check()?;
            let windows: Vec<f32> = layout::windows(batch);
            let chunks = plan_chunks(&layout.segments, dims.count(), options.samples, self.max_chunk_bytes);
            let device = self.context.device().clone();
            let result = scoped(&device, || {
                for chunk in &chunks {
                    self.run_chunk(chunk, dims, options, &windows, &layout.segments, &mut positions)?;
                }
                Ok(())
            });
            self.context.check()?;
            result?;
        }
        Ok(Tessellation::from_layout(dims, layout, positions))
    }

    /// Uploads one chunk, dispatches it, and copies its points into `positions`.
    fn run_chunk(
        &mut self,
        chunk: &Chunk,
        dims: Dims,
        options: &TessellateOptions,
        windows: &[f32],
        records: &[SegmentRecord],
        positions: &mut [f32],
    ) -> Result<()> {
        let d = dims.count();
        let out_bytes = (chunk.out.len() * d * 4) as u64;
        let needed = out_bytes
            .max((chunk.points.len() * d * 4) as u64)
            .max((chunk.segments.len() * size_of::<SegmentRecord>()) as u64);
        let GpuTessellator { context, pipelines, max_chunk_bytes, buffers } = self;
        let (device, queue) = (context.device(), context.queue());
        let buffers = ChunkBuffers::ensure(buffers, device, pipelines, needed, *max_chunk_bytes);

        let segment_count = chunk.segments.len() as u32;
        let blocks_per_segment = options.samples.div_ceil(SAMPLES_PER_INVOCATION);
        let (groups_x, groups_y) = dispatch_size(segment_count as u64 * blocks_per_segment as u64);
        let params = Params {
            tension: options.tension,
            samples: options.samples,
            segment_count,
            blocks_per_segment,
            point_base: chunk.points.start as u32,
            out_base: chunk.out.start as u32,
            row_width: groups_x * WORKGROUP_SIZE,
            _pad: 0,
        };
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
            pass.set_pipeline(pipelines.pipeline(dims));
            pass.set_bind_group(0, &buffers.bind_group, &[]);
            pass.dispatch_workgroups(groups_x, groups_y, 1);
        }
        encoder.copy_buffer_to_buffer(&buffers.output, 0, &buffers.readback, 0, out_bytes);
        queue.submit([encoder.finish()]);

        let slice = buffers.readback.slice(..out_bytes);
        let (sender, receiver) = mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = sender.send(r);
        });
        device.poll(wgpu::PollType::wait_indefinitely()).map_err(|e| Error::DeviceLost(e.to_string()))?;
        match receiver.try_recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => return Err(Error::Readback(e.to_string())),
            Err(_) => return Err(Error::Readback("the mapping never completed".into())),
        }
        {
            let view = slice.get_mapped_range().map_err(|e| Error::Readback(e.to_string()))?;
            positions[chunk.out.start * d..chunk.out.end * d].copy_from_slice(bytemuck::cast_slice(&view));
        }
        buffers.readback.unmap();
        Ok(())
    }
}

impl ChunkBuffers {
    /// The buffers in `slot`, remade (doubling, up to `max` bytes) when smaller than `needed`.
    fn ensure<'a>(
        slot: &'a mut Option<ChunkBuffers>,
        device: &wgpu::Device,
        pipelines: &TessellatePipelines,
        needed: u64,
        max: u64,
    ) -> &'a ChunkBuffers {
        if slot.as_ref().is_some_and(|b| b.capacity < needed) {
            *slot = None;
        }
        slot.get_or_insert_with(|| {
            let capacity = needed.next_power_of_two().min(max).max(needed);
            ChunkBuffers::new(device, pipelines, capacity)
        })
    }

    fn new(device: &wgpu::Device, pipelines: &TessellatePipelines, capacity: u64) -> Self {
        let buffer = |label, size, usage| {
            device.create_buffer(&wgpu::BufferDescriptor { label: Some(label), size, usage, mapped_at_creation: false })
        };
        use wgpu::BufferUsages as U;
        let params = buffer("cardinal-tess params", size_of::<Params>() as u64, U::UNIFORM | U::COPY_DST);
        let points = buffer("cardinal-tess points", capacity, U::STORAGE | U::COPY_DST);
        let segments = buffer("cardinal-tess segments", capacity, U::STORAGE | U::COPY_DST);
        let output = buffer("cardinal-tess output", capacity, U::STORAGE | U::COPY_SRC);
        let readback = buffer("cardinal-tess readback", capacity, U::MAP_READ | U::COPY_DST);
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cardinal-tess tessellate bind group"),
            layout: pipelines.bind_group_layout(),
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: params.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: points.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: segments.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: output.as_entire_binding() },
            ],
        });
        ChunkBuffers { capacity, params, points, segments, output, readback, bind_group }
    }
}

/// Workgroups in x and y for `invocations` (x at most 65535; the shader bounds-checks the rest).
pub fn dispatch_size(invocations: u64) -> (u32, u32) {
    let groups = invocations.div_ceil(WORKGROUP_SIZE as u64).max(1);
    let x = groups.min(65535);
    (x as u32, groups.div_ceil(x) as u32)
}
