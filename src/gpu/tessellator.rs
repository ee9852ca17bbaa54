//! The middleware, and the one GPU engine: create once from a device, `prepare`/`update` batches
//! (uploads), make outputs, and `record` their tessellation into the caller's encoder. It never
//! submits, polls or writes through the queue while recording, and stores no Device or Queue.
//! The headless [`GpuTessellator`](crate::gpu::GpuTessellator) is a client of it.

use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{Error, Result};
use crate::gpu::chunks::{SLOTS, Slot, plan_chunks};
use crate::gpu::errors::{Probe, scoped};
pub(crate) use crate::gpu::output::GpuOutput;
use crate::gpu::output::{bytes_needed, chunk_bindings};
use crate::gpu::pipeline::{Stores, TessellatePipelines, bind_group};
use crate::gpu::prepared::line_strip_indices;
use crate::gpu::prepared::{DRAW_ARGS_SIZE, DrawState, PreparedBatch, PreparedChunk, Ready, State, Topology};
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

/// One upload: the batch, its options and its layout (made once by the caller).
pub(crate) struct Upload<'a> {
    pub batch: &'a CurveBatch,
    pub options: &'a TessellateOptions,
    pub layout: &'a Layout,
    /// Whether the batch will be drawn (line-strip indices and indirect arguments), or only
    /// read back.
    pub drawable: bool,
}

/// Where an output's chunks write: a storage buffer from a byte offset, and the tangents.
pub(crate) struct Target<'a> {
    pub buffer: &'a wgpu::Buffer,
    pub offset: u64,
    /// The tangents buffer (written from byte 0) when the batch asks for tangents.
    pub tangents: Option<&'a wgpu::Buffer>,
}

impl Tessellator {
    /// Compiles the pipelines on `device` (once; keep the tessellator).
    pub fn new(device: &wgpu::Device) -> Result<Self> {
        // wgpu's GL backend never turns primitive restart on; draw_line_strips needs it.
        crate::gpu::context::enable_strip_restart(device);
        Ok(Tessellator { id: next_id(), pipelines: TessellatePipelines::new(device)?, max_chunk_bytes: u64::MAX })
    }

    /// Caps each chunk's bindings (its output, window points and records) at about `bytes`,
    /// below the device's binding limit, for batches prepared from now on. A chunk always takes
    /// at least one segment, and its output binding starts at an aligned offset and ends on a
    /// whole 16-byte vector, so it may exceed the cap by less than that.
    pub fn with_max_chunk_bytes(mut self, bytes: u64) -> Self {
        self.max_chunk_bytes = bytes.max(4);
        self
    }

    /// A batch with no topology yet, owned by this tessellator.
    pub(crate) fn empty_batch(&self) -> PreparedBatch {
        PreparedBatch::empty(self.id, next_id())
    }

    /// Uploads `batch` into new buffers for recording.
    pub fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
    ) -> Result<PreparedBatch> {
        let mut prepared = self.empty_batch();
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
        if prepared.ready().is_some_and(|r| r.topology.matches(batch, options)) {
            return scoped(device, Probe::OnError, || write_points(queue, prepared, batch, options));
        }
        let layout = Layout::new(batch, options)?;
        self.upload(device, queue, prepared, &Upload { batch, options, layout: &layout, drawable: true })
    }

    /// Uploads a batch whose layout the caller made: only its points when the topology is the
    /// same (and the batch as drawable as before), else a rebuild.
    pub(crate) fn upload(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &mut PreparedBatch,
        upload: &Upload,
    ) -> Result<()> {
        let same = prepared.ready().is_some_and(|r| {
            r.topology.matches(upload.batch, upload.options) && (r.draw.is_some() || !upload.drawable)
        });
        if same {
            return scoped(device, Probe::OnError, || write_points(queue, prepared, upload.batch, upload.options));
        }
        // Until the rebuild completes the batch records nothing and fits no output made before.
        prepared.state = State::Unprepared;
        prepared.generation += 1;
        let ready = scoped(device, Probe::Always, || self.rebuild(device, queue, prepared, upload))?;
        prepared.state = State::Ready(ready);
        Ok(())
    }

    /// Plans the chunks of a new topology, sizes the buffers, uploads records (and for drawing,
    /// indices), binds, then writes the points.
    fn rebuild(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &mut PreparedBatch,
        upload: &Upload,
    ) -> Result<Ready> {
        let Upload { batch, options, layout, drawable } = *upload;
        let limits = device.limits();
        let storage_align = u64::from(limits.min_storage_buffer_offset_alignment);
        let params_stride = uniform_stride(&limits, size_of::<Params>());
        let d = batch.dims().count();
        // Leave room to bind any chunk's output at an aligned-down offset, in whole vectors.
        let max_binding = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
        let cap = (max_binding - storage_align - 16).min(self.max_chunk_bytes);
        let plan = plan_chunks(layout.segments(), d, options.samples, cap);
        let (mut points_end, mut records_end) = (0u64, 0u64);
        let placed: Vec<_> = plan
            .into_iter()
            .map(|chunk| {
                // Each chunk's inputs start at an aligned binding offset.
                let points = points_end..points_end + (chunk.points.len() * d * 4) as u64;
                let records = records_end..records_end + (chunk.segments.len() * size_of::<SegmentRecord>()) as u64;
                points_end = points.end.next_multiple_of(storage_align);
                records_end = records.end.next_multiple_of(storage_align);
                (chunk, points, records)
            })
            .collect();
        let b = &mut prepared.buffers;
        let created = &mut prepared.buffers_created;
        b.points.ensure(device, points_end, created)?;
        b.records.ensure(device, records_end, created)?;
        // One parameter slot per kind of dispatch, per chunk.
        b.params.ensure(device, (SLOTS * placed.len()) as u64 * params_stride, created)?;
        let chunks = placed
            .into_iter()
            .enumerate()
            .map(|(i, (chunk, points, records))| {
                let own = &layout.segments()[chunk.segments.clone()];
                queue.write_buffer(b.records.get(), records.start, bytemuck::cast_slice(own));
                let params_offset = (SLOTS * i) as u64 * params_stride;
                let inputs = std::array::from_fn(|slot| {
                    let offset = params_offset + slot as u64 * params_stride;
                    let entries = [
                        (b.params.get(), offset, size_of::<Params>() as u64),
                        (b.points.get(), points.start, points.end - points.start),
                        (b.records.get(), records.start, records.end - records.start),
                    ];
                    bind_group(device, "cardinal-tess prepared inputs", &self.pipelines.inputs_layout, &entries)
                });
                PreparedChunk { chunk, params_offset, params_stride, points, inputs }
            })
            .collect();
        let draw = drawable.then(|| self.prepare_draw(device, queue, &mut prepared.buffers, created, layout, batch));
        let ready = Ready {
            topology: Topology::of(batch, options),
            point_count: layout.point_count(),
            chunks,
            draw: draw.transpose()?,
        };
        write_chunk_points(queue, &prepared.buffers, &ready.chunks, &mut prepared.windows, batch, options);
        prepared.options = *options;
        Ok(ready)
    }

    /// Uploads the line-strip indices and binds the pass that writes the indirect arguments.
    fn prepare_draw(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        b: &mut crate::gpu::prepared::BatchBuffers,
        created: &mut u64,
        layout: &Layout,
        batch: &CurveBatch,
    ) -> Result<DrawState> {
        let indices = line_strip_indices(layout, batch.ends());
        b.indices.ensure(device, (indices.len() * 4) as u64, created)?;
        b.counts.ensure(device, size_of::<DrawCounts>() as u64, created)?;
        b.draw_args.ensure(device, DRAW_ARGS_SIZE, created)?;
        queue.write_buffer(b.indices.get(), 0, bytemuck::cast_slice(&indices));
        let counts =
            DrawCounts { index_count: indices.len() as u32, vertex_count: layout.point_count() as u32, _pad: [0; 2] };
        queue.write_buffer(b.counts.get(), 0, bytemuck::bytes_of(&counts));
        let entries = [(b.counts.get(), 0, size_of::<DrawCounts>() as u64), (b.draw_args.get(), 0, DRAW_ARGS_SIZE)];
        let args_group = bind_group(device, "cardinal-tess draw args", &self.pipelines.draw_args_layout, &entries);
        Ok(DrawState { index_count: indices.len() as u32, args_group })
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
                size: prepared.output_bytes().next_multiple_of(16).max(16),
                usage: U::STORAGE | U::VERTEX | U::COPY_SRC,
                mapped_at_creation: false,
            }))
        })?;
        self.output_in(device, queue, prepared, &buffer, 0)
    }

    /// An output in the caller's `buffer` from byte `offset` (a multiple of 4), checked for
    /// STORAGE usage and capacity. Draw from it with VERTEX usage too. The kernel writes whole
    /// 16-byte vectors (of the points' own bytes only): where the buffer ends inside the last
    /// vector the points touch, that last chunk falls back to slower f32 stores, so leave up to
    /// 12 bytes of room past the points for full speed.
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
        let Some(ready) = prepared.ready() else {
            return Err(Error::OutputMismatch("the batch was never prepared"));
        };
        let tangents = ready.topology.tangents;
        let chunks = 0..ready.chunks.len();
        scoped(device, Probe::Always, || {
            let tangent_buffer = tangents.then(|| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("cardinal-tess tangents"),
                    size: prepared.output_bytes().next_multiple_of(16).max(16),
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                })
            });
            let target = Target { buffer, offset, tangents: tangent_buffer.as_ref() };
            self.bind_output(device, queue, prepared, chunks, &target)
        })
    }

    /// An output holding `chunks` of `prepared`, the first of them at the target's offset.
    pub(crate) fn bind_output(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedBatch,
        chunks: Range<usize>,
        target: &Target,
    ) -> Result<GpuOutput> {
        let Some(ready) = prepared.ready() else {
            return Err(Error::OutputMismatch("the batch was never prepared"));
        };
        let &Target { buffer, offset, tangents } = target;
        if !buffer.usage().contains(wgpu::BufferUsages::STORAGE) {
            return Err(Error::OutputUsage("STORAGE"));
        }
        if offset % 4 != 0 {
            return Err(Error::OutputMisaligned(offset));
        }
        let limits = device.limits();
        let storage_align = u64::from(limits.min_storage_buffer_offset_alignment);
        let bindings = chunk_bindings(prepared, chunks.clone(), offset, storage_align);
        let needed = bytes_needed(&bindings, offset);
        let available = buffer.size().saturating_sub(offset);
        if needed > available {
            return Err(Error::OutputTooSmall { needed, available });
        }
        let tangent_bindings = chunk_bindings(prepared, chunks.clone(), 0, storage_align);
        if let Some(t) = tangents
            && bytes_needed(&tangent_bindings, 0) > t.size()
        {
            return Err(Error::OutputTooSmall { needed: bytes_needed(&tangent_bindings, 0), available: t.size() });
        }
        let points: usize = ready.chunks[chunks.clone()].iter().map(|c| c.chunk.out.len()).sum();
        let size = (points * ready.topology.dims.count() * 4) as u64;
        let params_stride = uniform_stride(&limits, size_of::<OutputParams>());
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cardinal-tess output params"),
            size: (bindings.len() as u64 * params_stride).max(16),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let groups = bindings
            .iter()
            .zip(&tangent_bindings)
            .enumerate()
            .map(|(i, (b, t))| {
                // 16-byte stores where both bindings can cover whole vectors, else f32 stores.
                let vectors = b.vector_size(buffer.size());
                let tangent_vectors = tangents.map(|buffer| t.vector_size(buffer.size()));
                let (stores, size, tangent_size) = match (vectors, tangent_vectors) {
                    (Some(size), None) => (Stores::Vectors, size, 16),
                    (Some(size), Some(Some(tangent_size))) => (Stores::Vectors, size, tangent_size),
                    _ => (Stores::Scalars, b.end - b.bind, t.end - t.bind),
                };
                let shift = OutputParams {
                    float_offset: b.float_offset,
                    tangent_float_offset: if tangents.is_some() { t.float_offset } else { 0 },
                    _pad: [0; 2],
                };
                let params_offset = i as u64 * params_stride;
                queue.write_buffer(&params, params_offset, bytemuck::bytes_of(&shift));
                // Without tangents the shader never writes them: bind the placeholder whole.
                let tangent_entry = match tangents {
                    Some(buffer) => (buffer, t.bind, tangent_size),
                    None => (&self.pipelines.no_tangents, 0, 16),
                };
                let entries =
                    [(buffer, b.bind, size), (&params, params_offset, size_of::<OutputParams>() as u64), tangent_entry];
                // Whole-vector blocks need 2D (4D) points to start on 2 (4) floats.
                let starts_on = |float_offset: u32| match ready.topology.dims {
                    Dims::D2 => float_offset % 2 == 0,
                    Dims::D3 => true,
                    Dims::D4 => float_offset % 4 == 0,
                };
                let whole = starts_on(b.float_offset) && (tangents.is_none() || starts_on(t.float_offset));
                (bind_group(device, "cardinal-tess output", &self.pipelines.output_layout, &entries), stores, whole)
            })
            .collect();
        Ok(GpuOutput {
            owner: self.id,
            prepared: prepared.id,
            generation: prepared.generation,
            buffer: buffer.clone(),
            offset,
            size,
            tangents: tangents.cloned(),
            chunks,
            groups,
            _params: params,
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
        let ready = self.check_record(prepared, output)?;
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("cardinal-tess tessellate"),
            timestamp_writes: None,
        });
        self.record_ready(&mut pass, ready, output);
        Ok(())
    }

    /// As [`Tessellator::record`], into a compute pass the caller already has open (its pipeline
    /// and bind groups are changed).
    pub fn record_in_pass(
        &self,
        pass: &mut wgpu::ComputePass<'_>,
        prepared: &PreparedBatch,
        output: &GpuOutput,
    ) -> Result<()> {
        let ready = self.check_record(prepared, output)?;
        self.record_ready(pass, ready, output);
        Ok(())
    }

    /// The dispatches of the chunks `output` holds, then the indirect arguments' pass.
    fn record_ready(&self, pass: &mut wgpu::ComputePass<'_>, ready: &Ready, output: &GpuOutput) {
        let (dims, samples) = (ready.topology.dims, ready.topology.samples);
        let mut pipeline = None;
        for (chunk, (output_group, stores, whole_allowed)) in
            ready.chunks[output.chunks.clone()].iter().zip(&output.groups)
        {
            pass.set_bind_group(1, output_group, &[]);
            for dispatch in chunk.chunk.dispatches(samples, *whole_allowed).into_iter().flatten() {
                if pipeline != Some((*stores, dispatch.whole)) {
                    pass.set_pipeline(self.pipelines.tessellate(dims, *stores, dispatch.whole));
                    pipeline = Some((*stores, dispatch.whole));
                }
                pass.set_bind_group(0, &chunk.inputs[dispatch.slot as usize], &[]);
                let [x, y, z] = dispatch.groups;
                pass.dispatch_workgroups(x, y, z);
            }
        }
        if let Some(draw) = &ready.draw {
            pass.set_pipeline(self.pipelines.draw_args());
            pass.set_bind_group(0, &draw.args_group, &[]);
            pass.dispatch_workgroups(1, 1, 1);
        }
    }

    /// The batch and output are this tessellator's, and the output was made for the batch as it is.
    fn check_record<'p>(&self, prepared: &'p PreparedBatch, output: &GpuOutput) -> Result<&'p Ready> {
        if prepared.owner != self.id || output.owner != self.id {
            return Err(Error::ForeignTessellator);
        }
        output.check_fits(prepared)?;
        prepared.ready().ok_or(Error::OutputMismatch("the batch was never prepared"))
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
    if let State::Ready(ready) = &prepared.state {
        write_chunk_points(queue, &prepared.buffers, &ready.chunks, &mut prepared.windows, batch, options);
    }
    prepared.options = *options;
    Ok(())
}

/// Per chunk: its parameters and window points, through `windows` (reused: a same-topology
/// update allocates nothing here).
fn write_chunk_points(
    queue: &wgpu::Queue,
    buffers: &crate::gpu::prepared::BatchBuffers,
    chunks: &[PreparedChunk],
    windows: &mut Vec<f32>,
    batch: &CurveBatch,
    options: &TessellateOptions,
) {
    let d = batch.dims().count();
    layout::windows_into(batch, windows);
    // Every slot's parameters in one write per chunk (each write_buffer allocates in wgpu).
    let mut slots = [0u8; SLOTS * 256];
    for c in chunks {
        let stride = c.params_stride as usize;
        let bytes = &mut slots[..SLOTS * stride];
        for (i, slot) in
            [Slot::AllPointByPoint, Slot::EdgeRecords, Slot::WholeBlocks, Slot::PartialBlocks].into_iter().enumerate()
        {
            let params = c.chunk.params(options, slot);
            bytes[i * stride..i * stride + size_of::<Params>()].copy_from_slice(bytemuck::bytes_of(&params));
        }
        queue.write_buffer(buffers.params.get(), c.params_offset, bytes);
        let points = &windows[c.chunk.points.start * d..c.chunk.points.end * d];
        queue.write_buffer(buffers.points.get(), c.points.start, bytemuck::cast_slice(points));
    }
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
