//! The middleware: create once from a device, `prepare`/`update` batches (uploads), and
//! `record` their tessellation into the caller's encoder. It never submits, polls or writes
//! through the queue while recording, and stores no Device or Queue.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{Error, Result};
use crate::gpu::chunks::plan_chunks;
use crate::gpu::errors::{Probe, scoped};
use crate::gpu::pipeline::{TessellatePipelines, bind_group};
use crate::gpu::prepared::{DRAW_ARGS_SIZE, PreparedBatch, PreparedChunk, Topology, line_strip_indices};
use crate::gpu_types::{DRAW_INDEXED_ARGS_OFFSET, DrawCounts, OutputParams, Params, SegmentRecord};
use crate::layout::{self, Layout};
use crate::spline::{CurveBatch, Dims, TessellateOptions};

/// Gives every tessellator, prepared batch and output an identity, to catch mixed-up use.
fn next_id() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// Tessellates prepared batches into outputs, recording into the caller's command encoder.
///
/// ```no_run
/// # fn frame(device: &wgpu::Device, queue: &wgpu::Queue, batch: &cardinal_tess::CurveBatch) -> cardinal_tess::Result<()> {
/// use cardinal_tess::{TessellateOptions, gpu::Tessellator};
/// let tessellator = Tessellator::new(device)?;                          // once
/// let mut prepared = tessellator.prepare(device, queue, batch, &TessellateOptions::DEFAULT)?;
/// let output = tessellator.create_output(device, queue, &prepared)?;  // STORAGE | VERTEX
/// // each frame: update positions (same topology: no new buffers), record, draw, submit once
/// tessellator.update(device, queue, &mut prepared, batch, &TessellateOptions::DEFAULT)?;
/// let mut encoder = device.create_command_encoder(&Default::default());
/// tessellator.record(&mut encoder, &prepared, &output)?;
/// // ... a render pass drawing with cardinal_tess::gpu::draw_line_strips(&mut pass, &prepared, &output)
/// queue.submit([encoder.finish()]);
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct Tessellator {
    id: u64,
    pipelines: TessellatePipelines,
    max_chunk_bytes: u64,
}

/// Where the tessellated points go: the crate's own buffer or a range of the caller's.
#[derive(Debug)]
pub struct GpuOutput {
    owner: u64,
    prepared: u64,
    generation: u64,
    buffer: wgpu::Buffer,
    offset: u64,
    size: u64,
    /// dF/du beside the points (same layout, offset 0), when the batch asks for tangents.
    tangents: Option<wgpu::Buffer>,
    /// Per chunk: the output binding and where the chunk starts in it.
    groups: Vec<wgpu::BindGroup>,
    _params: wgpu::Buffer,
}

impl GpuOutput {
    /// The buffer the points are written to.
    pub fn buffer(&self) -> &wgpu::Buffer {
        &self.buffer
    }
    /// Byte offset of the first point in the buffer.
    pub fn offset(&self) -> u64 {
        self.offset
    }
    /// Bytes the points take from the offset.
    pub fn size(&self) -> u64 {
        self.size
    }
    /// The tangents buffer (the crate's own, offset 0, `dims` f32 per point), when the batch was
    /// prepared with tangents.
    pub fn tangent_buffer(&self) -> Option<&wgpu::Buffer> {
        self.tangents.as_ref()
    }
    /// The points as a vertex buffer slice (see [`vertex_buffer_layout`]); needs VERTEX usage.
    pub fn vertex_slice(&self) -> Result<wgpu::BufferSlice<'_>> {
        if !self.buffer.usage().contains(wgpu::BufferUsages::VERTEX) {
            return Err(Error::OutputUsage("VERTEX"));
        }
        // Never empty: `output_in` keeps a point's room even for an empty batch.
        Ok(self.buffer.slice(self.offset..self.offset + self.size.max(4)))
    }

    /// `Ok` when this output was made for `prepared` as it is now (same batch, same topology).
    fn check_fits(&self, prepared: &PreparedBatch) -> Result<()> {
        if self.prepared != prepared.id {
            return Err(Error::OutputMismatch("it was made for another prepared batch"));
        }
        if self.generation != prepared.generation || prepared.draw_args_group.is_none() {
            return Err(Error::OutputMismatch("the batch's topology changed since; make the output again"));
        }
        Ok(())
    }
}

impl Tessellator {
    /// Compiles the pipelines on `device` (once; keep the tessellator).
    pub fn new(device: &wgpu::Device) -> Result<Self> {
        // wgpu's GL backend never turns primitive restart on; draw_line_strips needs it.
        crate::gpu::context::enable_strip_restart(device);
        Ok(Tessellator { id: next_id(), pipelines: TessellatePipelines::new(device)?, max_chunk_bytes: u64::MAX })
    }

    /// Caps each chunk's inputs and output at about `bytes` (below the device's binding limit;
    /// an output binding starts at an aligned offset, so it may exceed the cap by less than that
    /// alignment). Applies to batches prepared from now on.
    pub fn with_max_chunk_bytes(mut self, bytes: u64) -> Self {
        self.max_chunk_bytes = bytes.max(4);
        self
    }

    /// Uploads `batch` into new buffers for recording.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
    ) -> Result<PreparedBatch> {
        let mut prepared = PreparedBatch::empty(self.id, next_id());
        self.update(device, queue, &mut prepared, batch, options)?;
        Ok(prepared)
    }

    /// Uploads `batch` into `prepared`'s buffers, growing them only when they are too small.
    /// With the same topology (curve sizes, ends, samples, dimension, tangents) only the points
    /// and parameters are written: no layout is rebuilt, no GPU buffer is made, and outputs made
    /// for `prepared` stay valid. A new topology invalidates them (make them again). On a lost
    /// device this same-topology path does nothing and reports nothing (WebGPU raises no error
    /// for it, and it makes no GPU object that would reveal the loss): the device's lost callback
    /// says so; every call that makes GPU objects returns [`Error::DeviceLost`].
    pub fn update(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &mut PreparedBatch,
        batch: &CurveBatch,
        options: &TessellateOptions,
    ) -> Result<()> {
        if prepared.owner != self.id {
            return Err(Error::ForeignTessellator);
        }
        options.validate()?;
        if prepared.topology.matches(batch, options) {
            return scoped(device, Probe::OnError, || write_points(queue, prepared, batch, options));
        }
        let layout = Layout::new(batch, options)?;
        // Until the rebuild completes the batch matches no topology, records refuse it, and
        // outputs made before no longer fit it.
        prepared.topology = Topology::default();
        prepared.draw_args_group = None;
        prepared.generation += 1;
        scoped(device, Probe::Always, || self.rebuild(device, queue, prepared, batch, options, &layout))
    }

    /// Plans the chunks of a new topology, sizes the buffers, uploads records and indices,
    /// binds, then writes the points.
    fn rebuild(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &mut PreparedBatch,
        batch: &CurveBatch,
        options: &TessellateOptions,
        layout: &Layout,
    ) -> Result<()> {
        let limits = device.limits();
        let storage_align = u64::from(limits.min_storage_buffer_offset_alignment);
        let params_stride = uniform_stride(&limits, size_of::<Params>());
        let d = batch.dims().count();
        // Leave room to bind any chunk's output at an aligned-down offset.
        let max_binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
        let cap = (max_binding - storage_align).min(self.max_chunk_bytes);
        let (mut points_end, mut segments_end) = (0u64, 0u64);
        prepared.chunks = plan_chunks(layout.segments(), d, options.samples, cap)
            .into_iter()
            .enumerate()
            .map(|(i, chunk)| {
                let points_bytes = (chunk.points.len() * d * 4) as u64;
                let segments_bytes = (chunk.segments.len() * size_of::<SegmentRecord>()) as u64;
                let (_, groups) = chunk.dispatch(options);
                let c = PreparedChunk {
                    groups,
                    params_offset: i as u64 * params_stride,
                    points: points_end..points_end + points_bytes,
                    segments: segments_end..segments_end + segments_bytes,
                    inputs: None,
                    chunk,
                };
                points_end = c.points.end.next_multiple_of(storage_align);
                segments_end = c.segments.end.next_multiple_of(storage_align);
                c
            })
            .collect();
        let created = &mut prepared.buffers_created;
        prepared.points.ensure(device, points_end, created)?;
        prepared.segments.ensure(device, segments_end, created)?;
        prepared.params.ensure(device, prepared.chunks.len() as u64 * params_stride, created)?;
        prepared.counts.ensure(device, size_of::<DrawCounts>() as u64, created)?;
        prepared.draw_args.ensure(device, DRAW_ARGS_SIZE, created)?;
        let indices = line_strip_indices(layout, batch.ends());
        prepared.indices.ensure(device, (indices.len() * 4) as u64, created)?;

        queue.write_buffer(prepared.indices.get(), 0, bytemuck::cast_slice(&indices));
        prepared.index_count = indices.len() as u32;
        let counts =
            DrawCounts { index_count: indices.len() as u32, vertex_count: layout.point_count() as u32, _pad: [0; 2] };
        queue.write_buffer(prepared.counts.get(), 0, bytemuck::bytes_of(&counts));
        for c in prepared.chunks.iter_mut() {
            let records = &layout.segments()[c.chunk.segments.clone()];
            queue.write_buffer(prepared.segments.get(), c.segments.start, bytemuck::cast_slice(records));
            let entries = [
                (prepared.params.get(), c.params_offset, size_of::<Params>() as u64),
                (prepared.points.get(), c.points.start, c.points.end - c.points.start),
                (prepared.segments.get(), c.segments.start, c.segments.end - c.segments.start),
            ];
            c.inputs =
                Some(bind_group(device, "cardinal-tess prepared inputs", &self.pipelines.inputs_layout, &entries));
        }
        let entries =
            [(prepared.counts.get(), 0, size_of::<DrawCounts>() as u64), (prepared.draw_args.get(), 0, DRAW_ARGS_SIZE)];
        prepared.draw_args_group =
            Some(bind_group(device, "cardinal-tess draw args", &self.pipelines.draw_args_layout, &entries));
        prepared.dims = batch.dims();
        prepared.point_count = layout.point_count();
        write_points(queue, prepared, batch, options)?;
        prepared.topology = Topology::of(batch, options);
        Ok(())
    }

    /// A new output buffer (STORAGE | VERTEX | COPY_SRC) that fits `prepared`'s points.
    pub fn create_output(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedBatch,
    ) -> Result<GpuOutput> {
        use wgpu::BufferUsages as U;
        let buffer = scoped(device, Probe::Always, || {
            Ok(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("cardinal-tess output"),
                size: prepared.output_bytes().max(16),
                usage: U::STORAGE | U::VERTEX | U::COPY_SRC,
                mapped_at_creation: false,
            }))
        })?;
        self.output_in(device, queue, prepared, &buffer, 0)
    }

    /// An output in the caller's `buffer` from byte `offset` (a multiple of 4): checked for
    /// STORAGE usage and capacity. Draw from it with VERTEX usage too.
    pub fn output_in(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedBatch,
        buffer: &wgpu::Buffer,
        offset: u64,
    ) -> Result<GpuOutput> {
        if prepared.owner != self.id {
            return Err(Error::ForeignTessellator);
        }
        if !buffer.usage().contains(wgpu::BufferUsages::STORAGE) {
            return Err(Error::OutputUsage("STORAGE"));
        }
        if offset % 4 != 0 {
            return Err(Error::OutputMisaligned(offset));
        }
        if prepared.draw_args_group.is_none() {
            return Err(Error::OutputMismatch("the batch was never prepared"));
        }
        let needed = prepared.output_bytes();
        let available = buffer.size().saturating_sub(offset);
        // Even an empty output keeps a point's room, so it can still be bound as a vertex buffer.
        if needed.max(4) > available {
            return Err(Error::OutputTooSmall { needed: needed.max(4), available });
        }
        let limits = device.limits();
        let storage_align = u64::from(limits.min_storage_buffer_offset_alignment);
        let params_stride = uniform_stride(&limits, size_of::<OutputParams>());
        let point_bytes = (prepared.dims.count() * 4) as u64;
        scoped(device, Probe::Always, || {
            use wgpu::BufferUsages as U;
            let tangent_buffer = |size| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("cardinal-tess tangents"),
                    size,
                    usage: U::STORAGE | U::VERTEX | U::COPY_SRC,
                    mapped_at_creation: false,
                })
            };
            let tangents = prepared.topology.tangents.then(|| tangent_buffer(needed.max(16)));
            let tangent_binding = tangents.clone().unwrap_or_else(|| self.pipelines.no_tangents.clone());
            let params = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("cardinal-tess output params"),
                size: (prepared.chunks.len() as u64 * params_stride).max(16),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            let groups = prepared
                .chunks
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    // Bind from an aligned offset at or before the chunk and tell the shader the rest.
                    let start = offset + c.chunk.out.start as u64 * point_bytes;
                    let end = offset + c.chunk.out.end as u64 * point_bytes;
                    let bind = start - start % storage_align;
                    // The tangents buffer is the crate's, from 0: the same rule without the offset.
                    let (t_start, t_end) = (start - offset, end - offset);
                    let t_bind = if tangents.is_some() { t_start - t_start % storage_align } else { 0 };
                    let t_size = if tangents.is_some() { t_end - t_bind } else { 16 };
                    let shift = OutputParams {
                        float_offset: ((start - bind) / 4) as u32,
                        tangent_float_offset: ((t_start - t_bind) / 4) as u32 * u32::from(tangents.is_some()),
                        _pad: [0; 2],
                    };
                    let params_offset = i as u64 * params_stride;
                    queue.write_buffer(&params, params_offset, bytemuck::bytes_of(&shift));
                    let entries = [
                        (buffer, bind, end - bind),
                        (&params, params_offset, size_of::<OutputParams>() as u64),
                        (&tangent_binding, t_bind, t_size),
                    ];
                    bind_group(device, "cardinal-tess output", &self.pipelines.output_layout, &entries)
                })
                .collect();
            Ok(GpuOutput {
                owner: self.id,
                prepared: prepared.id,
                generation: prepared.generation,
                buffer: buffer.clone(),
                offset,
                size: needed,
                tangents,
                groups,
                _params: params,
            })
        })
    }

    /// Records the tessellation of `prepared` into `output`, and the indirect draw arguments,
    /// as one compute pass in `encoder`. Only records: no submit, poll or queue write, and no
    /// allocation in this crate (wgpu's own pass recording allocates a few times per pass).
    pub fn record(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        prepared: &PreparedBatch,
        output: &GpuOutput,
    ) -> Result<()> {
        self.check_record(prepared, output)?;
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("cardinal-tess tessellate"),
            timestamp_writes: None,
        });
        self.record_in_pass(&mut pass, prepared, output)
    }

    /// As [`Tessellator::record`], into a compute pass the caller already has open (its pipeline
    /// and bind groups are changed).
    pub fn record_in_pass(
        &self,
        pass: &mut wgpu::ComputePass<'_>,
        prepared: &PreparedBatch,
        output: &GpuOutput,
    ) -> Result<()> {
        self.check_record(prepared, output)?;
        let Some(draw_args_group) = &prepared.draw_args_group else {
            return Err(Error::OutputMismatch("the batch was never prepared"));
        };
        if !prepared.chunks.is_empty() {
            pass.set_pipeline(self.pipelines.tessellate(prepared.dims));
            for (chunk, output_group) in prepared.chunks.iter().zip(&output.groups) {
                pass.set_bind_group(0, chunk.inputs.as_ref(), &[]);
                pass.set_bind_group(1, output_group, &[]);
                pass.dispatch_workgroups(chunk.groups[0], chunk.groups[1], 1);
            }
        }
        pass.set_pipeline(self.pipelines.draw_args());
        pass.set_bind_group(0, draw_args_group, &[]);
        pass.dispatch_workgroups(1, 1, 1);
        Ok(())
    }

    /// The batch and output are this tessellator's, and the output was made for the batch as it is.
    fn check_record(&self, prepared: &PreparedBatch, output: &GpuOutput) -> Result<()> {
        if prepared.owner != self.id || output.owner != self.id {
            return Err(Error::ForeignTessellator);
        }
        output.check_fits(prepared)
    }
}

/// Writes the window points and per-chunk parameters of `batch` into `prepared`'s buffers
/// (its chunks already fit the batch's topology).
fn write_points(
    queue: &wgpu::Queue,
    prepared: &mut PreparedBatch,
    batch: &CurveBatch,
    options: &TessellateOptions,
) -> Result<()> {
    let d = batch.dims().count();
    // Reused between updates: a same-topology update allocates nothing here.
    let mut windows = std::mem::take(&mut prepared.windows);
    layout::windows_into(batch, &mut windows);
    for c in &prepared.chunks {
        let (params, _) = c.chunk.dispatch(options);
        queue.write_buffer(prepared.params.get(), c.params_offset, bytemuck::bytes_of(&params));
        let points = &windows[c.chunk.points.start * d..c.chunk.points.end * d];
        queue.write_buffer(prepared.points.get(), c.points.start, bytemuck::cast_slice(points));
    }
    prepared.windows = windows;
    prepared.options = *options;
    Ok(())
}

/// Bytes between per-chunk uniforms of `size` bytes: the device's uniform offset alignment.
fn uniform_stride(limits: &wgpu::Limits, size: usize) -> u64 {
    (size as u64).next_multiple_of(u64::from(limits.min_uniform_buffer_offset_alignment))
}

const ATTRIBUTES: [[wgpu::VertexAttribute; 1]; 3] = [
    wgpu::vertex_attr_array![0 => Float32x2],
    wgpu::vertex_attr_array![0 => Float32x3],
    wgpu::vertex_attr_array![0 => Float32x4],
];
const XY_ATTRIBUTES: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![0 => Float32x2];

/// The vertex layout of an output: one `Float32x{dims}` position at location 0.
pub fn vertex_buffer_layout(dims: Dims) -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: (dims.count() * 4) as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRIBUTES[dims.count() - 2],
    }
}

/// The vertex layout that reads only (x, y) of each output point, as `Float32x2` at location 0.
pub fn vertex_buffer_layout_xy(dims: Dims) -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout { attributes: &XY_ATTRIBUTES, ..vertex_buffer_layout(dims) }
}

/// Draws every curve of `output` as line strips in one indirect indexed draw. The pass's
/// pipeline needs `PrimitiveTopology::LineStrip` with `strip_index_format: Some(Uint32)` and
/// a vertex layout from [`vertex_buffer_layout`] at slot 0.
pub fn draw_line_strips(pass: &mut wgpu::RenderPass<'_>, prepared: &PreparedBatch, output: &GpuOutput) -> Result<()> {
    output.check_fits(prepared)?;
    let (Some(indices), Some(args)) = (prepared.index_buffer(), prepared.indirect_buffer()) else {
        return Err(Error::OutputMismatch("the batch was never prepared"));
    };
    pass.set_vertex_buffer(0, output.vertex_slice()?);
    pass.set_index_buffer(indices.slice(..), wgpu::IndexFormat::Uint32);
    pass.draw_indexed_indirect(args, DRAW_INDEXED_ARGS_OFFSET);
    Ok(())
}
