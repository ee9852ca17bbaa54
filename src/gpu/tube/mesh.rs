//! The tube mesh made on the GPU: [`Tessellator::prepare_tube`] uploads a batch's control points
//! (the windows every backend reads) and its layout, and [`PreparedTube::record`] writes the
//! tube into a [`GpuTubeMesh`] inside the caller's encoder, with no submit, poll or readback.
//!
//! ## What runs where
//!
//! On the CPU, at prepare and at [`PreparedTube::update`]: the layout (samples per segment;
//! in tolerance mode each segment's n_i by the CPU's tolerance counts, the ones the CPU mesh
//! uses), so every curve's vertex and index offsets, and the ring table (cos, sin of 2 pi j / N),
//! written into buffers the tube keeps and grows only when a layout outgrows them. On the CPU
//! at [`PreparedTube::update_points`]: the window points; in tolerance mode also the moved
//! points' counts (a walk over the segments, into a copy of the batch kept for it) and, where
//! one changed, the layout again (written into the buffers when they hold it). On the GPU, at
//! each record, one compute pass (shaders/tube/mesh.wgsl, which composes shaders/tube/'s stages):
//! 1. the centre line, a segment per invocation, from the window points with the f32 math of
//!    [`crate::cpu`] (shaders/shared/cardinal.wgsl): positions and unit tangents;
//! 2. zero tangents (tension 0 stops at every control point) take the bisector of the nearest
//!    non-zero ones before and after, wrapping round closed curves: a curve per invocation finds
//!    each segment's neighbours over its segments, then a segment per invocation fixes its own;
//! 3. rotation-minimizing frames by double reflection, in parallel: a step is an
//!    orientation-preserving orthogonal map M with M t0 = t1, so a frame turned by theta about t0
//!    comes out turned by theta about t1. Each segment (an invocation) carries a frame from
//!    `perpendicular(t)` at its first sample across its samples and on to the next segment's
//!    first sample, and records the rotation by which it lands off that sample's
//!    `perpendicular(t)`. A curve per invocation then composes those rotations over its
//!    segments (each segment's starting rotation; as unit complex numbers, whose products keep
//!    f32's rounding where a sum of angles over thousands of segments loses bits) and sums the
//!    chord lengths (arc length at each segment's start); a closed curve's leftover rotation phi
//!    at the seam is spread along it in proportion to arc length, as
//!    the CPU's sweep (src/tube/sweep.rs) does. The curve walks go in blocks of 4096
//!    segments, a dispatch a block, carrying their state between blocks;
//! 4. the whole curves that fit the capacities (and come before the first degenerate curve);
//! 5. rings, a sample per invocation, and quads to the next ring; then a closed curve's seam
//!    ring (ring 0 copied bit for bit) and open curves' flat or round caps.
//!
//! The mesh is the CPU's ([`crate::tube::tessellate`]): the same vertex order, vertex and index
//! counts and indices; positions, normals and texture coordinates within f32 noise (the CPU
//! runs its frames in f64, one sample after another; the GPU in f32, per segment and turned).
//! A curve whose samples all coincide or whose tangents all vanish, which the CPU refuses, is
//! reported in [`Status::first_degenerate`](crate::gpu::Status::first_degenerate), and
//! neither it nor the curves after it are drawn.
//!
//! Limits: equal arc-length spacing is not on the GPU ([`Error::NotOnGpu`]); at most
//! [`MAX_SEGMENT_SAMPLES`] samples a segment ([`Error::GpuTubeLimit`]): an invocation walks a
//! segment's samples whole, and lavapipe ends an invocation after 65535 loop iterations (the
//! curve walks take any length: the longest curve's blocks are the walks' dispatches). In
//! tolerance mode the counts are the host's, not the GPU's: moving points costs a count on the
//! host, and a layout that outgrows the buffers needs [`PreparedTube::update`] (it has the
//! device to grow them), which [`PreparedTube::update_points`] says with
//! [`Error::OutputMismatch`].

use crate::error::{Error, Result};
use crate::gpu::device::chunks::dispatch_size;
use crate::gpu::device::errors::{Probe, scoped};
use crate::gpu::device::grow_buffer::GrowBuffer;
use crate::gpu::device::mesh_buffers::{DRAW_BYTES, MeshBuffers, mesh_product_methods};
use crate::gpu::points::pipeline::{
    READ, READ_WRITE, UNIFORM, bind_group, bind_group_at, bind_group_layout, compute_pipeline, entry, pipeline_layout,
    wgsl_module,
};
use crate::gpu::tessellator::Tessellator;

const NEVER_PREPARED: Error = Error::OutputMismatch("the tube was never prepared, or its last rebuild failed");
use crate::gpu::tube::output::GpuTubeMesh;
use crate::layout::Layout;
pub use crate::shaders::TUBE_SOURCE;
use crate::spline::{CurveBatch, Dims, Ends, TessellateOptions};
use crate::tube::{Along, TubeCap, TubeOptions};

/// The most samples a segment may have on the GPU (its end point included).
pub const MAX_SEGMENT_SAMPLES: u32 = 16385;
/// Segments of a curve one invocation of the curve walks takes (a dispatch a block); the
/// shader's `CURVE_BLOCK` (shaders/tube/blocks.wgsl).
#[doc(hidden)]
pub const CURVE_BLOCK: u64 = 4096;
/// Work words (vec4) a curve; the shader's `CURVE_WORDS` (shaders/tube/work.wgsl).
#[doc(hidden)]
pub const CURVE_WORDS: u64 = 5;
/// Work words a sample and a segment; the shader's `SAMPLE_WORDS` and `SEGMENT_WORDS`.
#[doc(hidden)]
pub const SAMPLE_WORDS: u64 = 3;
#[doc(hidden)]
pub const SEGMENT_WORDS: u64 = 6;
/// The most curves a batch may have on the GPU (one x dimension of workgroups of 64).
const MAX_CURVES: u64 = 65535 * 64;

/// `TubeParams` of shaders/tube/common.wgsl (public for tests/cpu/shader_layout.rs only).
#[doc(hidden)]
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, bytemuck::Pod, bytemuck::Zeroable)]
#[allow(missing_docs)]
pub struct TubeParams {
    pub radius: f32,
    pub radial: u32,
    pub latitudes: u32,
    pub caps: u32,
    pub along: u32,
    pub segments: u32,
    pub curves: u32,
    pub tension: f32,
    pub alpha: f32,
    pub segment_table: u32,
    pub curve_table: u32,
    pub around_table: u32,
    pub segment_work: u32,
    pub curve_work: u32,
    pub status_work: u32,
    pub vertex_capacity: u32,
    pub index_capacity: u32,
    pub samples: u32,
    pub blocks: u32,
    pub _pad: u32,
}

/// A curve record's flag: the curve is closed (1: the shader adds it to count the seam ring).
/// The tube's flags are shaders/tube/common.wgsl's (tests/cpu/shader_layout.rs checks them).
pub const CURVE_CLOSED: u32 = 1;
/// A segment record's flag: the last segment of an open curve.
pub const SEGMENT_LAST_OPEN: u32 = 2;
/// A curve record's flag: the curve has no segments.
pub const CURVE_DEGENERATE: u32 = 4;

/// The tube pipelines, compiled once per device (with the first tube prepared).
#[derive(Debug)]
pub(crate) struct TubePipelines {
    main_layout: wgpu::BindGroupLayout,
    status_layout: wgpu::BindGroupLayout,
    /// See [`Pass`].
    pipelines: [wgpu::ComputePipeline; PASSES],
}

/// The entry points, in the order of [`TubePipelines::pipelines`], and whether each binds the
/// status (draw) buffer instead of the mesh.
const ENTRY_POINTS: [(&str, bool); PASSES] = [
    ("clear_status", true),
    ("sample_segments", false),
    ("block_reset_forward", false),
    ("block_reset_backward", false),
    ("block_forward", false),
    ("block_backward", false),
    ("find_tangents", false),
    ("tangents_before", true),
    ("tangents_after", false),
    ("fix_tangents", false),
    ("segment_frames", false),
    ("curve_frames", false),
    ("finish_tube", true),
    ("write_rings", false),
    ("write_ends", false),
];
const PASSES: usize = 15;

/// Indices into [`ENTRY_POINTS`].
#[derive(Clone, Copy)]
enum Pass {
    Clear,
    Sample,
    ResetForward,
    ResetBackward,
    Forward,
    Backward,
    FindTangents,
    TangentsBefore,
    TangentsAfter,
    FixTangents,
    SegmentFrames,
    CurveFrames,
    Finish,
    Rings,
    Ends,
}

impl TubePipelines {
    pub(crate) fn new(device: &wgpu::Device) -> Result<Self> {
        scoped(device, Probe::Always, || {
            let layout = |label, entries: &[wgpu::BindGroupLayoutEntry]| bind_group_layout(device, label, entries);
            // Four storage buffers a stage at most: the status passes bind the draw buffer
            // instead of the mesh.
            let main_layout = layout(
                "cardinal-tess tube layout",
                &[entry(0, UNIFORM), entry(1, READ), entry(2, READ_WRITE), entry(3, READ_WRITE), entry(4, READ_WRITE)],
            );
            let status_layout = layout(
                "cardinal-tess tube status layout",
                &[entry(0, UNIFORM), entry(1, READ), entry(2, READ_WRITE), entry(5, READ_WRITE)],
            );
            let module = wgsl_module(device, "cardinal-tess tube shader", TUBE_SOURCE);
            let main = pipeline_layout(device, "cardinal-tess tube pipeline layout", &[Some(&main_layout)]);
            let status = pipeline_layout(device, "cardinal-tess tube status pipeline layout", &[Some(&status_layout)]);
            let pipelines = ENTRY_POINTS.map(|(name, status_layout)| {
                compute_pipeline(device, if status_layout { &status } else { &main }, &module, name, &[])
            });
            Ok(TubePipelines { main_layout, status_layout, pipelines })
        })
    }
}

/// A prepared tube batch: its buffers and bind groups, bound to one [`GpuTubeMesh`];
/// [`PreparedTube::record`] runs it.
#[derive(Debug)]
pub struct PreparedTube {
    engine: Tessellator,
    pipelines: [wgpu::ComputePipeline; PASSES],
    buffers: TubeBuffers,
    buffers_created: u64,
    /// `None` while an update that failed on the GPU leaves the tube unprepared.
    bound: Option<Bound>,
    /// The dispatch sizes of the layout written.
    sizes: Sizes,
    curves: TubeState,
}

/// The buffers a prepared tube keeps between updates (they grow and never shrink).
#[derive(Debug)]
struct TubeBuffers {
    uniforms: GrowBuffer,
    inputs: GrowBuffer,
    work: GrowBuffer,
}

/// The bind groups over [`TubeBuffers`] and one output.
#[derive(Debug)]
struct Bound {
    main: wgpu::BindGroup,
    status: wgpu::BindGroup,
    /// The output bound (its buffers shared).
    output: MeshBuffers,
}

/// What a record dispatches for the layout written.
#[derive(Clone, Copy, Debug, Default)]
struct Sizes {
    segment_groups: [u32; 3],
    curve_groups: [u32; 3],
    sample_groups: [u32; 3],
    end_groups: [u32; 3],
    segments: u32,
    /// Blocks of the longest curve's segments (the curve walks' dispatches).
    blocks: u32,
}

/// The curves prepared, which moving points keeps, and what re-laying them out needs.
#[derive(Debug)]
struct TubeState {
    shape: crate::gpu::device::curves::Curves,
    tube: TubeOptions,
    radial: u32,
    /// The output's capacities the parameters hold.
    capacity: (u32, u32),
    /// The window points, rebuilt by each move (kept to reuse the allocation).
    windows: Vec<f32>,
    widened: Vec<[u32; 4]>,
    /// Tolerance mode: the counts written and a copy of the batch the moved points are set
    /// into (made once), to count them again.
    host_counts: Option<Box<HostCounts>>,
}

/// A tolerance-mode batch's counts, and the batch they are made again from.
#[derive(Debug)]
struct HostCounts {
    batch: CurveBatch,
    centre: TessellateOptions,
    counts: Vec<u32>,
}

/// The host tables of a batch: inputs (windows, records, ring table) and the sizes.
struct Tables {
    inputs: Vec<[u32; 4]>,
    params: TubeParams,
    samples: u64,
    jobs: u32,
    /// Bytes of the inputs and of the work buffer.
    input_bytes: u64,
    work_bytes: u64,
}

impl Tables {
    fn sizes(&self) -> Sizes {
        let curve_groups = dispatch_size(u64::from(self.params.curves), 1);
        Sizes {
            segment_groups: dispatch_size(u64::from(self.params.segments), 1),
            curve_groups,
            sample_groups: dispatch_size(self.samples, 1),
            end_groups: [curve_groups[0], self.jobs, 1],
            segments: self.params.segments,
            blocks: self.params.blocks,
        }
    }
}

impl PreparedTube {
    /// A tube with no layout yet, for `engine` (whose tube pipelines are compiled).
    pub(crate) fn empty(engine: Tessellator, pipelines: &TubePipelines, tube: &TubeOptions) -> Self {
        use wgpu::BufferUsages as U;
        PreparedTube {
            engine,
            pipelines: pipelines.pipelines.clone(),
            buffers: TubeBuffers {
                uniforms: GrowBuffer::new("cardinal-tess tube params", U::UNIFORM | U::COPY_DST),
                inputs: GrowBuffer::new("cardinal-tess tube inputs", U::STORAGE | U::COPY_DST),
                work: GrowBuffer::new("cardinal-tess tube work", U::STORAGE),
            },
            buffers_created: 0,
            bound: None,
            sizes: Sizes::default(),
            curves: TubeState {
                shape: crate::gpu::device::curves::Curves::none(),
                tube: *tube,
                radial: 0,
                capacity: (0, 0),
                windows: Vec::new(),
                widened: Vec::new(),
                host_counts: None,
            },
        }
    }

    /// Lays `batch` out into this tube again, for `options`, `tube` and `output` (any of
    /// them new, or the same): the host makes the layout (in tolerance mode the counts, as
    /// at prepare) and writes it with the points and parameters. The buffers are reused when
    /// they hold the new layout (no GPU buffer made; a new `output` makes two bind groups)
    /// and grow only when they do not. Bad input is refused before anything changes; an
    /// update that fails on the GPU leaves the tube unprepared (records record nothing) until
    /// an update succeeds.
    pub fn update(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        batch: &CurveBatch,
        options: &TessellateOptions,
        tube: &TubeOptions,
        output: &GpuTubeMesh,
    ) -> Result<()> {
        let radial = tube.radial_count()?;
        if batch.dims() == Dims::D4 {
            return Err(Error::TubeNeeds3d(4));
        }
        let centre = tube.centre_line(options);
        let layout = Layout::new(batch, &centre)?;
        let capacity = (output.vertex_capacity(), output.index_capacity());
        let tables = tables(batch, &centre, tube, radial, &layout, capacity)?;
        let max = device.limits().max_storage_buffer_binding_size;
        for (what, bytes) in [("inputs", tables.input_bytes), ("work buffer", tables.work_bytes)] {
            if bytes > max {
                return Err(Error::GpuTubeTooLarge { what, bytes, max });
            }
        }
        let engine = self.engine.clone();
        let pipelines = engine.tube_pipelines(device)?;
        let prepared = self;
        let curves = &mut prepared.curves;
        if !curves.shape.matches(batch) {
            curves.shape = crate::gpu::device::curves::Curves::of(batch);
        }
        (curves.tube, curves.radial, curves.capacity) = (*tube, radial, capacity);
        curves.host_counts = match (layout.segment_samples(), curves.host_counts.take()) {
            (None, _) => None,
            (Some(counts), Some(mut host)) if curves.shape.matches(&host.batch) => {
                host.batch.set_coords(batch.coords())?;
                host.centre = centre;
                host.counts.clear();
                host.counts.extend_from_slice(counts);
                Some(host)
            }
            (Some(counts), _) => Some(Box::new(HostCounts { batch: batch.clone(), centre, counts: counts.to_vec() })),
        };
        let bound = prepared.bound.take();
        let b = &prepared.buffers;
        let holds = |g: &GrowBuffer, bytes: u64| g.buffer().is_some_and(|g| g.size() >= bytes);
        let reuse = bound.as_ref().is_some_and(|g| g.output.draw == output.buffers.draw)
            && holds(&b.uniforms, size_of::<TubeParams>() as u64)
            && holds(&b.inputs, tables.input_bytes)
            && holds(&b.work, tables.work_bytes);
        // Only a layout that makes GPU objects probes for a lost device.
        let probe = if reuse { Probe::OnError } else { Probe::Always };
        let bound = scoped(device, probe, || {
            let (b, created) = (&mut prepared.buffers, &mut prepared.buffers_created);
            let bound = match bound {
                Some(bound) if reuse => bound,
                _ => {
                    b.uniforms.ensure(device, size_of::<TubeParams>() as u64, created)?;
                    b.inputs.ensure(device, tables.input_bytes, created)?;
                    b.work.ensure(device, tables.work_bytes, created)?;
                    bind(device, pipelines, b, output)
                }
            };
            write_layout(queue, b, &tables);
            Ok(bound)
        })?;
        prepared.sizes = tables.sizes();
        prepared.bound = Some(bound);
        prepared.pipelines = pipelines.pipelines.clone();
        Ok(())
    }
}

/// The two bind groups over `buffers` (whole: the shader bounds its reads by the parameters)
/// and `output`.
fn bind(device: &wgpu::Device, pipelines: &TubePipelines, b: &TubeBuffers, output: &GpuTubeMesh) -> Bound {
    let params_bytes = size_of::<TubeParams>() as u64;
    let (uniforms, inputs, work) = (b.uniforms.get(), b.inputs.get(), b.work.get());
    let main = bind_group(
        device,
        "cardinal-tess tube",
        &pipelines.main_layout,
        &[
            (uniforms, 0, params_bytes),
            (inputs, 0, inputs.size()),
            (work, 0, work.size()),
            output.buffers.vertex_binding(),
            output.buffers.index_binding(),
        ],
    );
    let status = bind_group_at(
        device,
        "cardinal-tess tube status",
        &pipelines.status_layout,
        &[
            (0, uniforms, 0, params_bytes),
            (1, inputs, 0, inputs.size()),
            (2, work, 0, work.size()),
            (5, &output.buffers.draw, 0, DRAW_BYTES),
        ],
    );
    Bound { main, status, output: output.buffers.clone() }
}

/// Writes a layout's parameters and inputs (the buffers hold them).
fn write_layout(queue: &wgpu::Queue, b: &TubeBuffers, tables: &Tables) {
    queue.write_buffer(b.uniforms.get(), 0, bytemuck::bytes_of(&tables.params));
    if !tables.inputs.is_empty() {
        queue.write_buffer(b.inputs.get(), 0, bytemuck::cast_slice(&tables.inputs));
    }
}

/// The inputs and parameters of `batch` laid out as `layout`, for `output`'s capacities.
fn tables(
    batch: &CurveBatch,
    centre: &TessellateOptions,
    tube: &TubeOptions,
    radial: u32,
    layout: &Layout,
    (vertex_capacity, index_capacity): (u32, u32),
) -> Result<Tables> {
    let limit = |what, count: u64, max: u64| {
        if count > max { Err(Error::GpuTubeLimit { what, count, max }) } else { Ok(()) }
    };
    let curves = batch.len() as u64;
    limit("curves", curves, MAX_CURVES)?;
    let records = layout.segments();
    let largest = records.iter().map(|r| r.count).max().unwrap_or(0);
    limit("samples a segment", u64::from(largest), u64::from(MAX_SEGMENT_SAMPLES))?;
    let ring = u64::from(radial) + 1;
    let n = u64::from(radial);
    let latitudes = u64::from(radial.div_ceil(4).max(1));
    let (cap_vertices, cap_indices) = match tube.caps {
        TubeCap::None => (0, 0),
        TubeCap::Flat => (2 * (ring + 1), 2 * 3 * n),
        TubeCap::Round => (2 * ((latitudes - 1) * ring + 1), 2 * ((latitudes - 1) * 6 * n + 3 * n)),
    };
    let window: Vec<f32> = crate::layout::windows(batch);
    let d = batch.dims().count();
    let mut inputs: Vec<[u32; 4]> = window.chunks_exact(d).map(widen).collect();
    let segment_table = inputs.len() as u64;
    let curve_segments = layout.curve_segments();
    let curve_out = layout.curve_out();
    for (c, &ends) in batch.ends().iter().enumerate() {
        let (first, last) = (curve_segments[c], curve_segments[c + 1]);
        for (k, r) in records[first..last].iter().enumerate() {
            let last_open = ends.is_open() && first + k + 1 == last;
            let samples = r.count - u32::from(last_open);
            let flags = if last_open { SEGMENT_LAST_OPEN } else { 0 };
            inputs.push([r.first_point, c as u32, r.out_offset, r.count]);
            inputs.push([samples, k as u32, flags, 0]);
        }
    }
    let curve_table = inputs.len() as u64;
    let longest = curve_segments.windows(2).map(|w| w[1] - w[0]).max().unwrap_or(0) as u64;
    let (mut vertices, mut indices) = (0u64, 0u64);
    for (c, &ends) in batch.ends().iter().enumerate() {
        let closed = ends == Ends::Closed;
        let segments = (curve_segments[c + 1] - curve_segments[c]) as u32;
        let samples = (curve_out[c + 1] - curve_out[c]) as u64;
        let rings = samples + u64::from(closed);
        let mut flags = if closed { CURVE_CLOSED } else { 0 };
        if segments == 0 {
            flags |= CURVE_DEGENERATE;
        }
        inputs.push([curve_segments[c] as u32, segments, curve_out[c] as u32, samples as u32]);
        inputs.push([vertices as u32, indices as u32, flags, 0]);
        vertices += rings * ring + if closed { 0 } else { cap_vertices };
        indices += rings.saturating_sub(1) * 6 * n + if closed { 0 } else { cap_indices };
        if vertices > u64::from(u32::MAX) {
            return Err(Error::TubeTooLarge { vertices });
        }
        limit("indices", indices, u64::from(u32::MAX))?;
    }
    // The totals: where a curve after the last would start.
    inputs.push([0, 0, 0, 0]);
    inputs.push([vertices as u32, indices as u32, 0, 0]);
    let around_table = inputs.len() as u64;
    for j in 0..radial {
        let a = std::f64::consts::TAU * f64::from(j) / f64::from(radial);
        inputs.push([(a.cos() as f32).to_bits(), (a.sin() as f32).to_bits(), 0, 0]);
    }
    let samples = layout.point_count() as u64;
    let segments = records.len() as u64;
    let words = |v: u64| {
        u32::try_from(v).map_err(|_| Error::GpuTubeLimit { what: "table words", count: v, max: u64::from(u32::MAX) })
    };
    let params = TubeParams {
        radius: tube.radius,
        radial,
        latitudes: latitudes as u32,
        caps: match tube.caps {
            TubeCap::None => 0,
            TubeCap::Flat => 1,
            TubeCap::Round => 2,
        },
        along: match tube.along {
            Along::ArcLength => 0,
            Along::SegmentU => 1,
        },
        segments: segments as u32,
        curves: curves as u32,
        tension: centre.tension,
        alpha: centre.alpha,
        segment_table: words(segment_table)?,
        curve_table: words(curve_table)?,
        around_table: words(around_table)?,
        segment_work: words(SAMPLE_WORDS * samples)?,
        curve_work: words(SAMPLE_WORDS * samples + SEGMENT_WORDS * segments)?,
        status_work: words(SAMPLE_WORDS * samples + SEGMENT_WORDS * segments + CURVE_WORDS * curves)?,
        vertex_capacity,
        index_capacity,
        samples: words(samples)?,
        blocks: (longest.div_ceil(CURVE_BLOCK)).max(1) as u32,
        _pad: 0,
    };
    let jobs = match tube.caps {
        TubeCap::None | TubeCap::Flat => 2,
        TubeCap::Round => 2 * latitudes as u32,
    };
    let work_words = SAMPLE_WORDS * samples + SEGMENT_WORDS * segments + CURVE_WORDS * curves + 2;
    let input_bytes = inputs.len() as u64 * 16;
    Ok(Tables { inputs, params, samples, jobs, input_bytes, work_bytes: work_words * 16 })
}

/// A window point of `d` coordinates as four f32 bit patterns (zeros after the last).
fn widen(p: &[f32]) -> [u32; 4] {
    std::array::from_fn(|i| p.get(i).map_or(0, |v| v.to_bits()))
}

impl PreparedTube {
    /// Records the tube passes into `encoder` (one compute pass); submitting is the caller's.
    /// A tube left unprepared by a failed update records nothing and returns
    /// [`Error::OutputMismatch`].
    pub fn record(&self, encoder: &mut wgpu::CommandEncoder) -> Result<()> {
        let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("cardinal-tess tube"),
            timestamp_writes: None,
        });
        self.record_in_pass(&mut pass)
    }

    /// The output bound, once prepared.
    fn mesh(&self) -> Result<&MeshBuffers> {
        Ok(&self.bound.as_ref().ok_or(NEVER_PREPARED)?.output)
    }

    mesh_product_methods!(layout: "tube");

    /// Records the tube's dispatches into a compute pass the caller has open; it leaves the
    /// pass's pipeline and bind group 0 changed. [`Error::OutputMismatch`] when the tube was
    /// never prepared or its last rebuild failed (as a stroke's).
    pub fn record_in_pass(&self, pass: &mut wgpu::ComputePass<'_>) -> Result<()> {
        let Some(Bound { main, status, .. }) = &self.bound else { return Err(NEVER_PREPARED) };
        let sizes = &self.sizes;
        let dispatch = |pass: &mut wgpu::ComputePass<'_>, which: Pass, [x, y, z]: [u32; 3]| {
            pass.set_pipeline(&self.pipelines[which as usize]);
            pass.set_bind_group(0, if ENTRY_POINTS[which as usize].1 { status } else { main }, &[]);
            pass.dispatch_workgroups(x, y, z);
        };
        // A curve walk: every curve's block 0, 1, .. (or the last first), the block stepped between.
        let walk = |pass: &mut wgpu::ComputePass<'_>, which: Pass, backward: bool| {
            let (reset, step) =
                if backward { (Pass::ResetBackward, Pass::Backward) } else { (Pass::ResetForward, Pass::Forward) };
            dispatch(pass, reset, [1, 1, 1]);
            for b in 0..sizes.blocks {
                if b > 0 {
                    dispatch(pass, step, [1, 1, 1]);
                }
                dispatch(pass, which, sizes.curve_groups);
            }
        };
        dispatch(pass, Pass::Clear, [1, 1, 1]);
        if sizes.segments > 0 {
            dispatch(pass, Pass::Sample, sizes.segment_groups);
            walk(pass, Pass::FindTangents, false);
            walk(pass, Pass::TangentsBefore, false);
            walk(pass, Pass::TangentsAfter, true);
            dispatch(pass, Pass::FixTangents, sizes.segment_groups);
            dispatch(pass, Pass::SegmentFrames, sizes.segment_groups);
            walk(pass, Pass::CurveFrames, false);
        }
        dispatch(pass, Pass::Finish, [1, 1, 1]);
        if sizes.segments > 0 {
            dispatch(pass, Pass::Rings, sizes.sample_groups);
            dispatch(pass, Pass::Ends, sizes.end_groups);
        }
        Ok(())
    }

    /// Moves the control points (the same curves, sizes and dimension; `coords` as
    /// [`CurveBatch::coords`] holds them), checked as a batch's are, through `queue`: no GPU
    /// object is made. With fixed counts it writes only the window points. In tolerance mode
    /// the host counts the moved points again (into a copy of the batch made at prepare, not
    /// a new one); where a count changed it writes the new layout too (the mesh's vertex and
    /// index offsets move with it), when the tube's buffers hold it, and otherwise changes
    /// nothing and returns [`Error::OutputMismatch`]: [`PreparedTube::update`] grows them.
    /// A moved count past [`MAX_SEGMENT_SAMPLES`] is [`Error::GpuTubeLimit`], nothing written.
    pub fn update_points(&mut self, queue: &wgpu::Queue, coords: &[f32]) -> Result<()> {
        if self.bound.is_none() {
            return Err(Error::OutputMismatch("the tube is unprepared: update it with PreparedTube::update"));
        }
        let c = &mut self.curves;
        c.shape.check_moved(coords)?;
        if let Some(host) = c.host_counts.as_deref_mut() {
            host.batch.set_coords(coords)?;
            let t = host.centre.tolerance.expect("tolerance mode");
            let (counts, clamped) = crate::cpu::tolerance::segment_counts(&host.batch, &host.centre, t);
            if counts != host.counts {
                let layout = Layout::with_counts(&host.batch, host.centre.samples, Some(counts), clamped)?;
                let tables = tables(&host.batch, &host.centre, &c.tube, c.radial, &layout, c.capacity)?;
                let b = &self.buffers;
                if tables.input_bytes > b.inputs.get().size() || tables.work_bytes > b.work.get().size() {
                    return Err(Error::OutputMismatch(
                        "the moved points' layout outgrows the tube's buffers: update it with PreparedTube::update",
                    ));
                }
                write_layout(queue, b, &tables);
                self.sizes = tables.sizes();
                host.counts.clear();
                host.counts.extend_from_slice(layout.segment_samples().expect("tolerance counts"));
                return Ok(());
            }
        }
        let (points, d) = (c.shape.window_points(), c.shape.dims.count());
        c.windows.resize(points * d, 0.0);
        c.shape.fill_windows(coords, 0..points, &mut c.windows);
        c.widened.clear();
        c.widened.extend(c.windows.chunks_exact(d).map(widen));
        if !c.widened.is_empty() {
            queue.write_buffer(self.buffers.inputs.get(), 0, bytemuck::cast_slice(&c.widened));
        }
        Ok(())
    }

    /// GPU buffers this tube has made (they grow and never shrink): a same-layout update
    /// makes none.
    pub fn buffers_created(&self) -> u64 {
        self.buffers_created
    }

    /// Segments in the batch.
    pub fn segment_count(&self) -> u32 {
        self.sizes.segments
    }
}
