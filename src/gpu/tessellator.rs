//! The middleware, and the one GPU engine: create once from a device, `prepare`/`update` batches
//! (uploads), make outputs, and `record` their tessellation into the caller's encoder. It never
//! submits, polls or writes through the queue while recording, and stores no Device or Queue.
//! The headless [`GpuTessellator`](crate::gpu::GpuTessellator) is a client of it.

use std::ops::Range;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::cpu::spacing::{LongSum, TwoFloat};
use crate::error::{Error, Result};
use crate::gpu::device::chunks::{SLOTS, Slot, plan_chunks};
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::device::readback::{read_prefix, read_range};
use crate::gpu::points::adaptive::{self, AdaptiveDestination, AdaptiveWindow};
use crate::gpu::points::adaptive_pipelines::AdaptivePipelines;
pub(crate) use crate::gpu::points::output::GpuOutput;
use crate::gpu::points::output::{bytes_needed, chunk_bindings};
use crate::gpu::points::pipeline::{Stores, TessellatePipelines, bind_group};
use crate::gpu::points::prepared::line_strip_indices;
use crate::gpu::points::prepared::{DRAW_ARGS_SIZE, DrawState, PreparedBatch, PreparedChunk, Ready, State, Topology};
use crate::gpu::points::spacing::SpacingPipelines;
use crate::gpu_types::{
    ADAPTIVE_STATUS_SIZE, AdaptiveStatus, DRAW_INDEXED_ARGS_OFFSET, DrawCounts, OutputParams, Params, SegmentRecord,
};
use crate::layout::Layout;
use crate::spline::{CurveBatch, Dims, TessellateOptions};

/// Gives every tessellator, prepared batch and output an identity, to catch mixed-up use.
fn next_id() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// Tessellates prepared batches into outputs, recording into the caller's command encoder.
///
/// A whole frame loop with the caller's own device, queue, line-strip pipeline and target
/// (the device must meet [`Tessellator::new`]'s requirements):
///
/// ```no_run
/// use cardinal_tess::gpu::{Tessellator, draw_line_strips, vertex_buffer_layout};
/// use cardinal_tess::{CurveBatch, Ends, TessellateOptions};
///
/// # fn run(device: &wgpu::Device, queue: &wgpu::Queue, target: &wgpu::TextureView) -> cardinal_tess::Result<()> {
/// let curves = [[[0.0f32, 0.0], [0.5, 0.8], [1.0, 0.0], [1.5, 0.6]]];
/// let mut batch = CurveBatch::from_curves(curves, Ends::Reflect)?;
/// let options = TessellateOptions::DEFAULT;
///
/// // Once: the tessellator, the prepared batch, an output (STORAGE | VERTEX) and a pipeline.
/// let tessellator = Tessellator::new(device)?;
/// let mut prepared = tessellator.prepare(device, queue, &batch, &options)?;
/// let output = tessellator.create_output(device, queue, &prepared)?;
/// let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
///     label: Some("curves"),
///     source: wgpu::ShaderSource::Wgsl(
///         "@vertex fn vs(@location(0) p: vec2<f32>) -> @builtin(position) vec4<f32> {
///              return vec4<f32>(p - vec2<f32>(0.75, 0.3), 0.0, 1.0);
///          }
///          @fragment fn fs() -> @location(0) vec4<f32> { return vec4<f32>(1.0, 1.0, 1.0, 1.0); }"
///             .into(),
///     ),
/// });
/// let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
///     label: Some("curves"),
///     layout: None,
///     vertex: wgpu::VertexState {
///         module: &shader,
///         entry_point: Some("vs"),
///         compilation_options: Default::default(),
///         buffers: &[Some(vertex_buffer_layout(batch.dims()))],
///     },
///     primitive: wgpu::PrimitiveState {
///         topology: wgpu::PrimitiveTopology::LineStrip,
///         // Restart between curves: one draw for every curve.
///         strip_index_format: Some(wgpu::IndexFormat::Uint32),
///         ..Default::default()
///     },
///     depth_stencil: None,
///     multisample: Default::default(),
///     fragment: Some(wgpu::FragmentState {
///         module: &shader,
///         entry_point: Some("fs"),
///         compilation_options: Default::default(),
///         targets: &[Some(wgpu::TextureFormat::Rgba8Unorm.into())],
///     }),
///     multiview_mask: None,
///     cache: None,
/// });
///
/// // Each frame: move the points in place (no allocation, no new buffer), record, draw, submit.
/// let mut coords = batch.coords().to_vec();
/// for frame in 0..60 {
///     coords[1] = (frame as f32 * 0.1).sin() * 0.5;
///     tessellator.update_points(device, queue, &mut prepared, &coords)?;
///     let mut encoder = device.create_command_encoder(&Default::default());
///     tessellator.record(&mut encoder, &prepared, &output)?;
///     {
///         let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
///             color_attachments: &[Some(wgpu::RenderPassColorAttachment {
///                 view: target,
///                 depth_slice: None,
///                 resolve_target: None,
///                 ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::BLACK), store: wgpu::StoreOp::Store },
///             })],
///             ..Default::default()
///         });
///         pass.set_pipeline(&pipeline);
///         draw_line_strips(&mut pass, &prepared, &output)?; // sets vertex slot 0 and the index buffer
///     }
///     queue.submit([encoder.finish()]);
/// }
/// // Or keep a CurveBatch in step: `batch.set_coords(&coords)?` then `update(.., &batch, ..)`.
/// batch.set_coords(&coords)?;
/// tessellator.update(device, queue, &mut prepared, &batch, &options)?;
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct Tessellator {
    id: u64,
    pipelines: TessellatePipelines,
    /// Tolerance mode's passes, compiled with the first batch prepared in it (or in spacing mode).
    adaptive: OnceLock<AdaptivePipelines>,
    /// Spacing mode's own passes, compiled with the first batch prepared in it.
    spacing: OnceLock<SpacingPipelines>,
    /// The stroke passes (`gpu::stroke_engine`), compiled with the first stroke prepared.
    pub(super) stroke: OnceLock<crate::gpu::GpuStroker>,
    /// The tube passes, compiled with the first tube prepared (`gpu::tube::mesh`).
    pub(crate) tube: OnceLock<crate::gpu::tube::mesh::TubePipelines>,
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
    ///
    /// # Device requirements
    /// No optional `wgpu::Features`. Downlevel capabilities
    /// [`REQUIRED_DOWNLEVEL_FLAGS`](crate::gpu::device::requirements::REQUIRED_DOWNLEVEL_FLAGS): compute
    /// shaders, and indirect execution (the indirect draw arguments, and
    /// [`draw_line_strips`]). Limits [`required_limits`](crate::gpu::device::requirements::required_limits),
    /// which `wgpu::Limits::downlevel_defaults()` and `defaults()` meet (WebGL2's do not: no
    /// compute):
    /// - 2 bind groups; per compute stage 4 storage buffers (window points and segment records,
    ///   read; positions and tangents, written) and 2 uniform buffers (per-chunk parameters);
    /// - `max_storage_buffer_binding_size` of at least 2 MiB (batches are cut into chunks that
    ///   fit the device's binding size, each holding at least one segment);
    /// - workgroups of 64 invocations along x, and up to 65535 workgroups a dimension.
    ///
    /// Outputs are written as storage and read as vertex buffers; draws use the index buffer with
    /// primitive restart. `new` checks the device's limits and returns
    /// [`Error::DeviceTooLimited`] naming the first that falls short; the downlevel flags belong
    /// to the adapter, so check them before making the device with
    /// [`check_adapter`](crate::gpu::device::requirements::check_adapter).
    pub fn new(device: &wgpu::Device) -> Result<Self> {
        crate::gpu::device::requirements::check_limits(&device.limits())?;
        // wgpu's GL backend never turns primitive restart on; draw_line_strips needs it.
        crate::gpu::device::context::enable_strip_restart(device);
        let pipelines = TessellatePipelines::new(device)?;
        Ok(Tessellator {
            id: next_id(),
            pipelines,
            adaptive: OnceLock::new(),
            spacing: OnceLock::new(),
            stroke: OnceLock::new(),
            tube: OnceLock::new(),
            max_chunk_bytes: u64::MAX,
        })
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

    /// Uploads `batch` into new buffers for recording. In tolerance and spacing mode the batch
    /// is adaptive ([`PreparedBatch::is_adaptive`]): each record makes its counts on the GPU
    /// (spacing: every segment's arc length, each curve's two-float sums and marks, as the CPU's
    /// and the headless [`crate::gpu::GpuTessellator`]'s, whose points it gives bit for bit),
    /// scans them and writes the points that fit the output's capacity, with nothing read back.
    /// In spacing mode a curve past [`MAX_SPACING_POINTS`](crate::cpu::spacing::MAX_SPACING_POINTS)
    /// points, which the CPU refuses, is drawn empty and counted in the status's
    /// `clamped_segments`; a segment's marks are one invocation's loop (lavapipe ends an invocation
    /// after 65535 loop iterations: there a segment of many thousand marks is cut short).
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
    /// says so; every call that makes GPU objects returns [`Error::DeviceLost`]. In tolerance and
    /// spacing mode the counts are made on the GPU by each record, so the topology is the curves'
    /// alone: a new tolerance (or spacing D), tension or alpha only writes parameters. A batch
    /// prepared in one mode (uniform, tolerance, spacing) never shares a topology with another.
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
            return scoped(device, Probe::OnError, || write_points(queue, prepared, batch.coords(), Some(options)));
        }
        if options.tolerance.is_some() || options.spacing.is_some() {
            return self.upload_adaptive(device, queue, prepared, batch, options);
        }
        let layout = Layout::new(batch, options)?;
        self.upload(device, queue, prepared, &Upload { batch, options, layout: &layout, drawable: true })
    }

    /// Uploads a new topology in tolerance or spacing mode with GPU-made counts (see
    /// `gpu::points::adaptive` and `gpu::points::spacing`).
    fn upload_adaptive(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &mut PreparedBatch,
        batch: &CurveBatch,
        options: &TessellateOptions,
    ) -> Result<()> {
        prepared.state = State::Unprepared;
        prepared.generation += 1;
        let ready = scoped(device, Probe::Always, || {
            let build = adaptive::Build {
                device,
                queue,
                inputs_layout: &self.pipelines.inputs_layout,
                pipelines: self.adaptive_pipelines(device)?,
                cap: self.max_chunk_bytes,
                spacing: options.spacing.is_some(),
            };
            if options.spacing.is_some() {
                self.spacing_pipelines(device)?;
            }
            let gpu = adaptive::build(&build, &mut prepared.buffers, &mut prepared.buffers_created, batch)?;
            let ready = Ready {
                topology: Topology::of(batch, options, None),
                point_count: 0,
                chunks: Vec::new(),
                draw: None,
                adaptive: Some(Box::new(gpu)),
            };
            write_chunk_points(queue, &prepared.buffers, &mut prepared.windows, &ready, batch.coords(), Some(options));
            Ok(ready)
        })?;
        prepared.options = *options;
        prepared.state = State::Ready(ready);
        Ok(())
    }

    /// Tolerance mode's pipelines, compiled on first use.
    fn adaptive_pipelines(&self, device: &wgpu::Device) -> Result<&AdaptivePipelines> {
        if self.adaptive.get().is_none() {
            let pipelines = AdaptivePipelines::new(device, &self.pipelines.inputs_layout)?;
            let _ = self.adaptive.set(pipelines);
        }
        Ok(self.adaptive.get().expect("set above"))
    }

    /// Spacing mode's own pipelines, compiled on first use.
    fn spacing_pipelines(&self, device: &wgpu::Device) -> Result<&SpacingPipelines> {
        if self.spacing.get().is_none() {
            let adaptive = self.adaptive_pipelines(device)?;
            let pipelines = SpacingPipelines::new(device, &self.pipelines.inputs_layout, adaptive)?;
            let _ = self.spacing.set(pipelines);
        }
        Ok(self.spacing.get().expect("set above"))
    }

    /// Moves the points of `prepared` in place, the per-frame path for moving curves: `coords`
    /// are the batch's coordinates in its order (curve after curve, `dims` per point, as many as
    /// it holds), so its topology stays. They are checked as a batch's are (finite, within
    /// [`MAX_COORDINATE`](crate::MAX_COORDINATE); the error names the curve and point) before
    /// anything is written, then their windows are built straight into wgpu's staging memory
    /// (`Queue::write_buffer_with`), with no heap allocation in this crate and no GPU buffer made.
    /// Tension, alpha and samples stay as prepared (change them with [`Tessellator::update`]).
    /// Outputs made for `prepared` stay valid. The same lost-device rule as `update` applies.
    /// A batch prepared in tolerance or spacing mode moves too: each record counts its samples
    /// (or its arc lengths and marks) again on the GPU.
    pub fn update_points(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &mut PreparedBatch,
        coords: &[f32],
    ) -> Result<()> {
        if prepared.owner != self.id {
            return Err(Error::ForeignTessellator);
        }
        let Some(ready) = prepared.ready() else {
            return Err(Error::OutputMismatch("the batch was never prepared"));
        };
        ready.topology.curves.check_moved(coords)?;
        scoped(device, Probe::OnError, || write_points(queue, prepared, coords, None))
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
            r.topology.matches_upload(upload.batch, upload.options) && (r.draw.is_some() || !upload.drawable)
        });
        if same {
            let (coords, options) = (upload.batch.coords(), Some(upload.options));
            return scoped(device, Probe::OnError, || write_points(queue, prepared, coords, options));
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
            topology: Topology::of(batch, options, Some(layout)),
            point_count: layout.point_count(),
            chunks,
            draw: draw.transpose()?,
            adaptive: None,
        };
        write_chunk_points(queue, &prepared.buffers, &mut prepared.windows, &ready, batch.coords(), Some(options));
        prepared.options = *options;
        Ok(ready)
    }

    /// Uploads the line-strip indices and binds the pass that writes the indirect arguments.
    fn prepare_draw(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        b: &mut crate::gpu::points::prepared::BatchBuffers,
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

    /// A new output buffer (STORAGE | VERTEX | COPY_SRC) that fits `prepared`'s points. A batch
    /// prepared in tolerance or spacing mode needs a capacity: [`Tessellator::create_output_with_capacity`]
    /// (else [`Error::CapacityNeeded`]).
    pub fn create_output(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedBatch,
    ) -> Result<GpuOutput> {
        if prepared.is_adaptive() {
            return Err(Error::CapacityNeeded);
        }
        self.create_output_with_capacity(device, queue, prepared, prepared.point_count())
    }

    /// A new output buffer (STORAGE | VERTEX | COPY_SRC) of `points` points. A uniform-mode
    /// batch needs at least its [`PreparedBatch::point_count`] ([`Error::OutputTooSmall`]
    /// otherwise). A batch prepared in tolerance or spacing mode finds its count on the GPU at
    /// each record:
    /// the record writes no point past the capacity, its draw arguments cover the whole curves
    /// that fit, and the output's [status](GpuOutput::status_buffer) says how many points the
    /// batch needed, so an output grown to that draws everything. The output, its tangents and
    /// its line-strip indices (`points` plus two per curve) are each bound whole, so each must fit
    /// the device's `max_storage_buffer_binding_size` ([`Error::AdaptiveTooLarge`]).
    pub fn create_output_with_capacity(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedBatch,
        points: usize,
    ) -> Result<GpuOutput> {
        use wgpu::BufferUsages as U;
        let bytes = (points as u64).saturating_mul(prepared.dims().count() as u64 * 4);
        if !prepared.is_adaptive() && bytes < prepared.output_bytes() {
            return Err(Error::OutputTooSmall { needed: prepared.output_bytes(), available: bytes });
        }
        let buffer = scoped(device, Probe::Always, || {
            Ok(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("cardinal-tess output"),
                size: bytes.next_multiple_of(16).max(16),
                usage: U::STORAGE | U::VERTEX | U::COPY_SRC,
                mapped_at_creation: false,
            }))
        })?;
        match prepared.ready().and_then(|r| r.adaptive.as_ref()) {
            Some(gpu) => {
                let capacity = u32::try_from(points).unwrap_or(u32::MAX);
                self.adaptive_output(device, queue, prepared, gpu, &buffer, 0, Some(capacity))
            }
            None => self.output_in(device, queue, prepared, &buffer, 0),
        }
    }

    /// An output in the caller's `buffer` from byte `offset` (a multiple of 4), checked for
    /// STORAGE usage and capacity. Draw from it with VERTEX usage too. The kernel writes whole
    /// 16-byte vectors (of the points' own bytes only): where the buffer ends inside the last
    /// vector the points touch, that last chunk falls back to slower f32 stores, so leave up to
    /// 12 bytes of room past the points for full speed. For a batch prepared in tolerance or
    /// spacing mode the capacity is every whole point from `offset` to the buffer's end (see
    /// [`Tessellator::create_output_with_capacity`]).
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
        if let Some(gpu) = &ready.adaptive {
            return self.adaptive_output(device, queue, prepared, gpu, buffer, offset, None);
        }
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

    /// An adaptive batch's output in `buffer` from `offset` of `capacity` points (by default
    /// the whole points there).
    #[allow(clippy::too_many_arguments)]
    fn adaptive_output(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedBatch,
        gpu: &adaptive::AdaptiveBatch,
        buffer: &wgpu::Buffer,
        offset: u64,
        capacity: Option<u32>,
    ) -> Result<GpuOutput> {
        if !buffer.usage().contains(wgpu::BufferUsages::STORAGE) {
            return Err(Error::OutputUsage("STORAGE"));
        }
        if offset % 4 != 0 {
            return Err(Error::OutputMisaligned(offset));
        }
        let dims = prepared.dims();
        let point_bytes = (dims.count() * 4) as u64;
        let room = (buffer.size().saturating_sub(offset) / point_bytes).min(u64::from(u32::MAX)) as u32;
        let capacity = capacity.unwrap_or(room).min(room);
        let tangents = prepared.options.tangents;
        scoped(device, Probe::Always, || {
            let tangent_buffer = tangents.then(|| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("cardinal-tess tangents"),
                    size: (u64::from(capacity) * point_bytes).next_multiple_of(16).max(16),
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_SRC,
                    mapped_at_creation: false,
                })
            });
            let dest = AdaptiveDestination { buffer, offset, capacity, tangents: tangent_buffer.as_ref() };
            let pipelines = self.adaptive_pipelines(device)?;
            let spacing = match gpu.spacing {
                Some(_) => Some(self.spacing_pipelines(device)?),
                None => None,
            };
            let out = adaptive::output(device, queue, pipelines, spacing, &prepared.buffers, gpu, dims, &dest)?;
            let params = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("cardinal-tess output params"),
                size: 16,
                usage: wgpu::BufferUsages::UNIFORM,
                mapped_at_creation: false,
            });
            Ok(GpuOutput {
                owner: self.id,
                prepared: prepared.id,
                generation: prepared.generation,
                buffer: buffer.clone(),
                offset,
                size: u64::from(capacity) * point_bytes,
                point_bytes: point_bytes as usize,
                tangents: tangent_buffer,
                chunks: 0..0,
                groups: Vec::new(),
                _params: params,
                adaptive: Some(out),
            })
        })
    }

    /// Blocks until the GPU has run every record submitted so far that writes `output`'s status,
    /// then returns it (the headless use of an adaptive output: record, submit, read the status;
    /// grow the output to `needed_points` and record again if it did not fit). Submits a copy
    /// and polls the device. A uniform-mode output has no status ([`Error::OutputMismatch`]).
    pub fn read_status(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        output: &GpuOutput,
    ) -> Result<AdaptiveStatus> {
        if output.owner != self.id {
            return Err(Error::ForeignTessellator);
        }
        let Some(status) = output.status_buffer() else {
            return Err(Error::OutputMismatch(
                "only outputs of batches prepared in tolerance or spacing mode have a status",
            ));
        };
        let bytes = read_prefix::<u8>(device, queue, status, ADAPTIVE_STATUS_SIZE)?;
        Ok(*bytemuck::from_bytes(&bytes))
    }

    /// The headless tessellator's counts of an adaptive batch: records the clear and count
    /// passes into an output of no capacity (kept as the driver of its windows: its status and
    /// dispatch arguments), reads back each segment's n_i (a few bytes a segment) and the number
    /// clamped.
    pub(crate) fn read_counts(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedBatch,
    ) -> Result<Counted> {
        let Some(gpu) = prepared.ready().and_then(|r| r.adaptive.as_ref()) else {
            return Err(Error::OutputMismatch("the batch was not prepared in tolerance or spacing mode"));
        };
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cardinal-tess counts only"),
            size: 16,
            usage: wgpu::BufferUsages::STORAGE,
            mapped_at_creation: false,
        });
        let driver = self.adaptive_output(device, queue, prepared, gpu, &buffer, 0, Some(0))?;
        let out = driver.adaptive.as_ref().expect("an adaptive output");
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            let pipelines = self.adaptive.get().expect("compiled by the output");
            adaptive::record(&mut pass, pipelines, self.spacing.get(), gpu, out, prepared.dims(), true);
        }
        queue.submit([encoder.finish()]);
        let data = prepared.buffers.segment_points.get();
        let points: Vec<u32> = read_prefix(device, queue, data, u64::from(gpu.segments) * 4)?;
        let status: AdaptiveStatus =
            *bytemuck::from_bytes(&read_prefix::<u8>(device, queue, &out.status, ADAPTIVE_STATUS_SIZE)?);
        // Spacing mode: each curve's carry after its marks (its end's arc length, its last mark,
        // whether it fit), four words a curve.
        let carries: Vec<[u32; 4]> = match &gpu.spacing {
            Some(s) => read_range(device, queue, data, u64::from(s.carry_base) * 4, u64::from(gpu.curves) * 16)?,
            None => Vec::new(),
        };
        // An empty curve (its points written as none) counts no end point either.
        let counts =
            points.iter().zip(&gpu.end_points).map(|(&points, &end)| points.saturating_sub(u32::from(end))).collect();
        let refused = carries.iter().position(|c| c[3] == 0);
        let end =
            carries.last().map_or(TwoFloat::ZERO, |c| TwoFloat { hi: f32::from_bits(c[0]), lo: f32::from_bits(c[1]) });
        Ok(Counted { driver, counts, clamped: status.clamped_segments as usize, refused, end })
    }

    /// Curve 0 of a spacing batch starts at arc length `start` at its next record (a piece of a
    /// longer curve, for the headless tessellator) under `options`.
    pub(crate) fn set_spacing_start(
        &self,
        queue: &wgpu::Queue,
        prepared: &PreparedBatch,
        options: &TessellateOptions,
        start: TwoFloat,
    ) -> Result<()> {
        let Some(gpu) = prepared.ready().and_then(|r| r.adaptive.as_ref()).filter(|a| a.spacing.is_some()) else {
            return Err(Error::OutputMismatch("the batch was not prepared in spacing mode"));
        };
        crate::gpu::points::spacing::write_block_params(queue, &prepared.buffers, gpu, options, start);
        Ok(())
    }

    /// A window of `prepared`'s points for the headless tessellator: `capacity` points of the
    /// batch from `first_point` into `buffer` (and `tangents`, and in spacing mode each point's
    /// `u`) from offset 0, driven by `driver` (the output its counts were made with).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn adaptive_window(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedBatch,
        driver: &GpuOutput,
        buffer: &wgpu::Buffer,
        (tangents, u): (Option<&wgpu::Buffer>, Option<&wgpu::Buffer>),
        first_point: u32,
        capacity: u32,
    ) -> Result<AdaptiveWindow> {
        let (Some(gpu), Some(out)) = (prepared.ready().and_then(|r| r.adaptive.as_ref()), driver.adaptive.as_ref())
        else {
            return Err(Error::OutputMismatch("the batch was not prepared in tolerance or spacing mode"));
        };
        let dest = AdaptiveDestination { buffer, offset: 0, capacity, tangents };
        let pipelines = self.adaptive_pipelines(device)?;
        adaptive::window(device, queue, pipelines, &prepared.buffers, gpu, out, prepared.dims(), &dest, u, first_point)
    }

    /// The segments of each of `prepared`'s adaptive chunks (a window evaluates those whose
    /// points it holds).
    pub(crate) fn adaptive_chunk_segments(&self, prepared: &PreparedBatch) -> Vec<Range<usize>> {
        let chunks = prepared.ready().and_then(|r| r.adaptive.as_ref()).map(|a| a.chunks.as_slice());
        chunks.unwrap_or_default().iter().map(|c| c.segments.clone()).collect()
    }

    /// Records `window`'s evaluate passes over `chunks` after the counts `driver` holds (with
    /// `scan`, the scan and dispatch arguments first: once per batch, in its first window's
    /// submit).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn record_window(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        prepared: &PreparedBatch,
        driver: &GpuOutput,
        window: &AdaptiveWindow,
        scan: bool,
        chunks: Range<usize>,
    ) -> Result<()> {
        let (Some(gpu), Some(out)) = (prepared.ready().and_then(|r| r.adaptive.as_ref()), driver.adaptive.as_ref())
        else {
            return Err(Error::OutputMismatch("the batch was not prepared in tolerance or spacing mode"));
        };
        let pipelines = self.adaptive.get().expect("compiled by the driver");
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("cardinal-tess headless window"),
            timestamp_writes: None,
        });
        adaptive::record_window(
            &mut pass,
            pipelines,
            self.spacing.get(),
            gpu,
            out,
            window,
            prepared.dims(),
            scan,
            chunks,
        );
        Ok(())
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
        let size = (points * ready.topology.curves.dims.count() * 4) as u64;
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
                let starts_on = |float_offset: u32| match ready.topology.curves.dims {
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
            point_bytes: ready.topology.curves.dims.count() * 4,
            tangents: tangents.cloned(),
            chunks,
            groups,
            _params: params,
            adaptive: None,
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
        if let (Some(gpu), Some(out), Some(pipelines)) = (&ready.adaptive, &output.adaptive, self.adaptive.get()) {
            adaptive::record(pass, pipelines, self.spacing.get(), gpu, out, ready.topology.curves.dims, false);
            return;
        }
        let (dims, samples) = (ready.topology.curves.dims, ready.topology.samples);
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

/// Writes the window points of `coords` (and, with `options`, the per-chunk parameters) into
/// `prepared`'s buffers (its chunks already fit the topology).
fn write_points(
    queue: &wgpu::Queue,
    prepared: &mut PreparedBatch,
    coords: &[f32],
    options: Option<&TessellateOptions>,
) -> Result<()> {
    if let State::Ready(ready) = &prepared.state {
        write_chunk_points(queue, &prepared.buffers, &mut prepared.windows, ready, coords, options);
    }
    if let Some(options) = options {
        prepared.options = *options;
    }
    Ok(())
}

/// Per chunk: its parameters (when `options` are given) and its window points, built from
/// `coords` into `windows` (reused: no heap allocation in this crate once it has grown).
fn write_chunk_points(
    queue: &wgpu::Queue,
    buffers: &crate::gpu::points::prepared::BatchBuffers,
    windows: &mut Vec<f32>,
    ready: &Ready,
    coords: &[f32],
    options: Option<&TessellateOptions>,
) {
    let topology = &ready.topology;
    let d = topology.curves.dims.count();
    for c in &ready.chunks {
        if let Some(options) = options {
            // Every slot's parameters in one write per chunk (each write_buffer allocates in wgpu).
            let mut slots = [0u8; SLOTS * 256];
            let stride = c.params_stride as usize;
            let bytes = &mut slots[..SLOTS * stride];
            for (i, slot) in Slot::ALL.into_iter().enumerate() {
                let params = c.chunk.params(options, slot);
                bytes[i * stride..i * stride + size_of::<Params>()].copy_from_slice(bytemuck::bytes_of(&params));
            }
            queue.write_buffer(buffers.params.get(), c.params_offset, bytes);
        }
        // Built in a buffer the batch keeps (no allocation once it has grown), then one write:
        // measured faster than building into `Queue::write_buffer_with`'s staging view.
        let len = c.chunk.points.len() * d;
        if windows.len() < len {
            windows.resize(len, 0.0);
        }
        topology.curves.fill_windows(coords, c.chunk.points.clone(), &mut windows[..len]);
        queue.write_buffer(buffers.points.get(), c.points.start, bytemuck::cast_slice(&windows[..len]));
    }
    if let (Some(adaptive), Some(options)) = (&ready.adaptive, options) {
        crate::gpu::points::spacing::write_params(queue, buffers, adaptive, options);
    }
    for c in ready.adaptive.iter().flat_map(|a| &a.chunks) {
        if let Some(options) = options {
            queue.write_buffer(buffers.params.get(), c.params_offset, bytemuck::bytes_of(&c.params(options)));
        }
        let len = c.points.len() * d;
        if windows.len() < len {
            windows.resize(len, 0.0);
        }
        topology.curves.fill_windows(coords, c.points.clone(), &mut windows[..len]);
        queue.write_buffer(buffers.points.get(), c.point_bytes.start, bytemuck::cast_slice(&windows[..len]));
    }
}

/// An adaptive batch counted for the headless tessellator ([`Tessellator::read_counts`]).
pub(crate) struct Counted {
    /// The output of the counts-only record: its status and dispatch arguments drive the windows.
    pub driver: GpuOutput,
    /// Each segment's n_i.
    pub counts: Vec<u32>,
    /// Segments whose count was clamped.
    pub clamped: usize,
    /// Spacing mode: the first curve refused (past `MAX_SPACING_POINTS`, written as no points).
    pub refused: Option<usize>,
    /// Spacing mode: the arc length at the last curve's end.
    pub end: TwoFloat,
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

/// What [`draw_line_strips`] binds and draws, for callers who issue the draw themselves (for
/// instance with their own vertex slot, or alongside other vertex buffers).
#[derive(Debug)]
pub struct LineStripDraw<'a> {
    /// The output's positions, a vertex buffer (layout [`vertex_buffer_layout`]).
    pub vertices: wgpu::BufferSlice<'a>,
    /// The line-strip indices, with primitive restart between curves.
    pub indices: wgpu::BufferSlice<'a>,
    /// Always `wgpu::IndexFormat::Uint32`.
    pub index_format: wgpu::IndexFormat,
    /// The indirect arguments buffer ([`PreparedBatch::indirect_buffer`]).
    pub indirect: &'a wgpu::Buffer,
    /// Where its `wgpu::util::DrawIndexedIndirectArgs` are.
    pub indirect_offset: u64,
}

/// The pieces of the line-strip draw of `output`: checked as [`draw_line_strips`] checks them.
pub fn line_strip_draw<'a>(prepared: &'a PreparedBatch, output: &'a GpuOutput) -> Result<LineStripDraw<'a>> {
    output.check_fits(prepared)?;
    let own = (output.index_buffer(), output.indirect_buffer());
    let (Some(indices), Some(indirect)) = (own.0.or(prepared.index_buffer()), own.1.or(prepared.indirect_buffer()))
    else {
        return Err(Error::OutputMismatch("the batch was never prepared"));
    };
    Ok(LineStripDraw {
        vertices: output.vertex_slice()?,
        indices: indices.slice(..),
        index_format: wgpu::IndexFormat::Uint32,
        indirect,
        indirect_offset: DRAW_INDEXED_ARGS_OFFSET,
    })
}

/// Draws every curve of `output` as line strips in one indirect indexed draw. The pass's
/// pipeline needs `PrimitiveTopology::LineStrip` with `strip_index_format: Some(Uint32)` and
/// a vertex layout from [`vertex_buffer_layout`] at slot 0.
///
/// Pass state it changes: **vertex buffer slot 0** (the output's positions) and **the index
/// buffer** (the batch's line-strip indices, `Uint32`); rebind them before drawing anything else
/// that uses them in the same pass. It leaves the pipeline, bind groups, other vertex slots,
/// viewport, scissor and blend constant as they were. To draw with other slots, take the pieces
/// from [`line_strip_draw`] and issue the draw yourself.
///
/// The indirect arguments are written by [`Tessellator::record`] (or `record_in_pass`), so
/// record before this draw is executed, in the same submission or an earlier one. They depend
/// on the batch only: one batch recorded into several outputs draws each correctly.
pub fn draw_line_strips(pass: &mut wgpu::RenderPass<'_>, prepared: &PreparedBatch, output: &GpuOutput) -> Result<()> {
    let draw = line_strip_draw(prepared, output)?;
    pass.set_vertex_buffer(0, draw.vertices);
    pass.set_index_buffer(draw.indices, draw.index_format);
    pass.draw_indexed_indirect(draw.indirect, draw.indirect_offset);
    Ok(())
}
