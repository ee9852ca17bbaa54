//! The one GPU engine: made once from a device, it prepares points, strokes and tubes (each then
//! its own product, with the same lifecycle), and here are the points' uploads, chunk bindings and
//! records. It never submits, polls or writes through the queue while recording, and stores no
//! Device or Queue. The headless [`GpuTessellator`](crate::gpu::GpuTessellator) is a client of it.

use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, OnceLock};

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
use crate::gpu::stroke::mesh::{GpuStroker, PreparedStroke};
use crate::gpu::stroke::output::GpuStrokeMesh;
use crate::gpu::tube::mesh::{PreparedTube, TubePipelines};
use crate::gpu::tube::output::GpuTubeMesh;
use crate::gpu_types::{ADAPTIVE_STATUS_SIZE, AdaptiveStatus, DrawCounts, OutputParams, Params, SegmentRecord};
use crate::layout::Layout;
use crate::spline::{CurveBatch, Dims, TessellateOptions};
use crate::stroke::StrokeOptions;
use crate::tube::TubeOptions;

/// Gives every tessellator, prepared batch and output an identity, to catch mixed-up use.
fn next_id() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

/// The engine: compiled once per device, it prepares every product (points, strokes, tubes),
/// each then updated, recorded into the caller's encoder and drawn by its own methods. The one
/// shape and an example are in the [`gpu`](crate::gpu) module's documentation.
///
/// A `Tessellator` is a handle: clones share its pipelines, and every prepared product keeps one
/// (so `update` and `record` are the product's own methods).
#[derive(Clone, Debug)]
pub struct Tessellator {
    id: u64,
    pipelines: Arc<TessellatePipelines>,
    /// Tolerance mode's passes, compiled with the first batch prepared in it (or in spacing mode).
    adaptive: Arc<OnceLock<AdaptivePipelines>>,
    /// Spacing mode's own passes, compiled with the first batch prepared in it.
    spacing: Arc<OnceLock<SpacingPipelines>>,
    /// The stroke passes (`gpu::stroke::engine`), compiled with the first stroke prepared.
    stroke: Arc<OnceLock<GpuStroker>>,
    /// The tube passes, compiled with the first tube prepared (`gpu::tube::mesh`).
    tube: Arc<OnceLock<TubePipelines>>,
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
    /// shaders, and indirect execution (the indirect draw arguments every product's `draw`
    /// uses). Limits [`required_limits`](crate::gpu::device::requirements::required_limits),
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
            pipelines: Arc::new(pipelines),
            adaptive: Arc::default(),
            spacing: Arc::default(),
            stroke: Arc::default(),
            tube: Arc::default(),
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

    /// Prepares the stroke of a 2D `batch` (shaped by `options`' tension, alpha and end modes;
    /// its sampling fields are not used: the stroke samples for its own tolerance) into `output`.
    /// The Béziers are made on the GPU from the control points at each record, in f32 (B0 and B3
    /// are the control points bit for bit), then stroked as [`GpuStroker::prepare`]'s are: the
    /// mesh is [`crate::stroke::tessellate`]'s. The output holds at most its capacities: the draw
    /// covers the whole curves that fit, and the status tells what the batch needs.
    pub fn prepare_stroke(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
        stroke: &StrokeOptions,
        output: &GpuStrokeMesh,
    ) -> Result<PreparedStroke> {
        let mut prepared = self.stroker(device)?.empty(Some(self.clone()));
        prepared.update(device, queue, batch, options, stroke, output)?;
        Ok(prepared)
    }

    /// Prepares the tube of `batch` (2D curves at z = 0; shaped by `options`' tension, alpha,
    /// end modes and samples, or in tolerance mode as [`TubeOptions::centre_line`] says) into
    /// `output`: the same mesh as [`crate::tube::tessellate`]. What runs on the CPU and what on
    /// the GPU is in the repository's docs/ALGORITHMS.md (Tubes).
    pub fn prepare_tube(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
        tube: &TubeOptions,
        output: &GpuTubeMesh,
    ) -> Result<PreparedTube> {
        let mut prepared = PreparedTube::empty(self.clone(), self.tube_pipelines(device)?, tube);
        prepared.update(device, queue, batch, options, tube, output)?;
        Ok(prepared)
    }

    /// The stroke pipelines, compiled on first use.
    pub(crate) fn stroker(&self, device: &wgpu::Device) -> Result<&GpuStroker> {
        if self.stroke.get().is_none() {
            let _ = self.stroke.set(GpuStroker::new(device)?);
        }
        Ok(self.stroke.get().expect("set above"))
    }

    /// The tube pipelines, compiled on first use.
    pub(crate) fn tube_pipelines(&self, device: &wgpu::Device) -> Result<&TubePipelines> {
        if self.tube.get().is_none() {
            let _ = self.tube.set(TubePipelines::new(device)?);
        }
        Ok(self.tube.get().expect("set above"))
    }

    /// A batch with no topology yet, owned by this tessellator.
    pub(crate) fn empty_batch(&self) -> PreparedBatch {
        PreparedBatch::empty(self.id, next_id())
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
    pub(crate) fn update(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &mut PreparedBatch,
        batch: &CurveBatch,
        options: &TessellateOptions,
    ) -> Result<()> {
        debug_assert_eq!(prepared.owner, self.id, "a batch of another engine");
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

    /// Moves the points of `prepared` in place (`PreparedPoints::update_points`): checked, then
    /// their windows written, no GPU object made.
    pub(crate) fn move_points(&self, queue: &wgpu::Queue, prepared: &mut PreparedBatch, coords: &[f32]) -> Result<()> {
        let Some(ready) = prepared.ready() else {
            return Err(Error::OutputMismatch("the batch was never prepared"));
        };
        ready.topology.curves.check_moved(coords)?;
        write_points(queue, prepared, coords, None)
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

    /// Binds `prepared` into `buffer` from byte `offset`: a uniform-mode batch's own points
    /// (checked for room), or an adaptive batch's first `capacity` points at most.
    pub(crate) fn bind_points(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedBatch,
        buffer: &wgpu::Buffer,
        offset: u64,
        capacity: u32,
    ) -> Result<GpuOutput> {
        match prepared.ready().and_then(|r| r.adaptive.as_ref()) {
            Some(gpu) => self.adaptive_output(device, queue, prepared, gpu, buffer, offset, Some(capacity)),
            None => self.output_in(device, queue, prepared, buffer, offset),
        }
    }

    /// A uniform-mode batch's output in `buffer` from byte `offset` (a multiple of 4), checked
    /// for STORAGE usage and room, with a tangents buffer when the batch has tangents.
    pub(crate) fn output_in(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        prepared: &PreparedBatch,
        buffer: &wgpu::Buffer,
        offset: u64,
    ) -> Result<GpuOutput> {
        debug_assert_eq!(prepared.owner, self.id, "a batch of another engine");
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
        let max = device.limits().max_buffer_size;
        let tangent_bytes = (u64::from(capacity) * point_bytes).next_multiple_of(16);
        if tangents && tangent_bytes > max {
            return Err(Error::OutputTooLarge { what: "tangents", bytes: tangent_bytes, max });
        }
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
                tangents: tangent_buffer,
                chunks: 0..0,
                groups: Vec::new(),
                _params: params,
                adaptive: Some(out),
            })
        })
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
            tangents: tangents.cloned(),
            chunks,
            groups,
            _params: params,
            adaptive: None,
        })
    }

    /// Records the tessellation of `prepared` into `output`, and the indirect draw arguments,
    /// as one compute pass in `encoder` (see `PreparedPoints::record`).
    pub(crate) fn record(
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

    /// As `record`, into a compute pass the caller already has open.
    pub(crate) fn record_in_pass(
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
        debug_assert!(prepared.owner == self.id && output.owner == self.id, "a batch of another engine");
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
